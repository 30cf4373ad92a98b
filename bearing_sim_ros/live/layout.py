"""The Foxglove layout of the live view and of bags: foxglove/bearing_sim_layout.json.

    python -m bearing_sim_ros.live.layout [OUT.json] [--node /bearing_sim]

Built with the Foxglove SDK's layout model (foxglove.layouts), so the file is what the
Foxglove app imports (Layouts, Import from file). Every path is a field of the ROS message
of its topic (live/schemas.py mirrors them), so the same layout reads a live connection
and a bag of ``bearing-sim record --set preview_rate=1000 --set spectrum_period=0.5`` or
of the recorder. The left column: the waveform (the preview of housing and shaft
acceleration and the peak of each preview interval), the spectrum and the envelope
spectrum as curves over frequency (the latest message), each fault frequency marked; the
right column: the monitor's level and fault, the parameters, pause/reset and the node's
diagnostics. tests/live/test_layout.py checks that the committed file is this module's.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..monitor.live_view import MARKS

#: the committed layout
DEFAULT_PATH = Path(__file__).resolve().parents[2] / "foxglove" / "bearing_sim_layout.json"
#: mark colours (1X, FTF, BPFO, BPFI, 2xBSF)
MARK_COLORS = ("#9e9e9e", "#8d6e63", "#e53935", "#1e88e5", "#43a047")


def _spectrum_panel(fl, topic: str, title: str):
    pts = f"{topic}.polygon.points[:]"
    series = [fl.PlotSeries(value=f"{pts}{{z==0}}.y", x_value_path=f"{pts}{{z==0}}.x",
                            label="amplitude", color="#3949ab", line_size=1)]
    for (code, label, _name, _mult), color in zip(MARKS, MARK_COLORS):
        series.append(fl.PlotSeries(value=f"{pts}{{z=={code}}}.y",
                                    x_value_path=f"{pts}{{z=={code}}}.x", label=label,
                                    color=color, show_line=False))
    return fl.PlotPanel(title=title, config=fl.PlotConfig(
        paths=series, x_axis_val="currentCustom", time_range="latest",
        x_axis_path=fl.PlotXAxisPath(value=f"{pts}{{z==0}}.x"),
        x_axis_label="frequency (Hz)", y_axis_label="m/s^2", show_legend=True,
        legend_display="floating"))


def build(node: str = "/bearing_sim") -> str:
    """The layout's JSON text for a node of fully qualified name ``node``."""
    from ..live.server import sdk

    sdk()
    import foxglove.layouts as fl

    acc, peak = f"{node}/preview/accel", f"{node}/preview/peak"
    waveform = fl.PlotPanel(title="Waveform (preview)", config=fl.PlotConfig(
        paths=[fl.PlotSeries(value=f"{acc}.vector.x", label="housing (m/s^2)"),
               fl.PlotSeries(value=f"{acc}.vector.y", label="shaft (m/s^2)"),
               fl.PlotSeries(value=f"{peak}.vector.x", label="housing peak |a|",
                             line_style="dotted")],
        x_axis_val="timestamp", time_window_mode="sliding", following_view_width=2.0,
        show_legend=True, legend_display="floating", y_axis_label="m/s^2"))
    level = fl.IndicatorPanel(title="Monitor", config=fl.IndicatorConfig(
        path=f"{node}/monitor.level_name", style="background", rules=[
            fl.IndicatorRule(operator="=", raw_value="OK", color="#2e7d32", label="OK"),
            fl.IndicatorRule(operator="=", raw_value="WARN", color="#f9a825", label="WARN"),
            fl.IndicatorRule(operator="=", raw_value="ERROR", color="#c62828",
                             label="ERROR")],
        fallback_color="#757575", fallback_label="no report yet"))
    report = fl.RawMessagesPanel(title="Fault and evidence", config=fl.RawMessagesConfig(
        topic_path=f"{node}/monitor", expansion="none"))
    info = fl.RawMessagesPanel(title="stream_info", config=fl.RawMessagesConfig(
        topic_path=f"{node}/stream_info.info", expansion="none"))
    services = fl.SplitContainer(direction="row", items=[
        fl.SplitItem(content=fl.ServiceCallPanel(title="Pause", config=fl.ServiceCallConfig(
            service_name=f"{node}/pause", request_payload='{"data": true}',
            button_text="Pause"))),
        fl.SplitItem(content=fl.ServiceCallPanel(title="Resume", config=fl.ServiceCallConfig(
            service_name=f"{node}/pause", request_payload='{"data": false}',
            button_text="Resume"))),
        fl.SplitItem(content=fl.ServiceCallPanel(title="Reset", config=fl.ServiceCallConfig(
            service_name=f"{node}/reset", request_payload="{}", button_text="Reset")))])
    right = fl.SplitContainer(direction="column", items=[
        fl.SplitItem(proportion=0.6, content=level),
        fl.SplitItem(proportion=2, content=fl.TabContainer(tabs=[
            fl.TabItem(title="Fault", content=report),
            fl.TabItem(title="Parameters", content=fl.ParametersPanel()),
            fl.TabItem(title="Diagnostics", content=fl.DiagnosticsSummaryPanel(
                config=fl.DiagnosticsSummaryConfig(topic_to_render="/diagnostics"))),
            fl.TabItem(title="stream_info", content=info)])),
        fl.SplitItem(proportion=0.6, content=services)])
    left = fl.SplitContainer(direction="column", items=[
        fl.SplitItem(content=waveform),
        fl.SplitItem(content=_spectrum_panel(fl, f"{node}/spectrum", "Spectrum")),
        fl.SplitItem(content=_spectrum_panel(fl, f"{node}/envelope_spectrum",
                                             "Envelope spectrum"))])
    layout = fl.Layout(content=fl.SplitContainer(direction="row", items=[
        fl.SplitItem(proportion=2, content=left), fl.SplitItem(proportion=1, content=right)]))
    return json.dumps(json.loads(layout.to_json()), indent=1) + "\n"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m bearing_sim_ros.live.layout",
                                description="write the Foxglove layout")
    p.add_argument("out", nargs="?", default=str(DEFAULT_PATH))
    p.add_argument("--node", default="/bearing_sim", help="the node's fully qualified name")
    a = p.parse_args(argv)
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(build(a.node))
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
