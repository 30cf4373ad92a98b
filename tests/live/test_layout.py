"""The committed Foxglove layout (issue 28, item 3) is the one live/layout.py builds, and
every topic it reads is a channel of the live server or a topic of a bag."""

import json
import re

import pytest

from bearing_sim_ros.stream import contract

pytest.importorskip("foxglove")


def test_the_committed_layout_is_the_built_one():
    from bearing_sim_ros.live.layout import DEFAULT_PATH, build

    assert DEFAULT_PATH.read_text() == build(), (
        "regenerate it: python -m bearing_sim_ros.live.layout")


def test_every_path_names_a_served_or_recorded_topic():
    from bearing_sim_ros.live.layout import build

    text = build()
    json.loads(text)
    topics = set(re.findall(r'"(/[a-z_/]+?)(?:\.[a-z_\[\]:{}=0-9.]+)?"', text))
    topics = {t for t in topics if not t.endswith(("pause", "reset"))}
    node = "/bearing_sim"
    served = {s.absolute() for s in contract.PREVIEW + contract.SPECTRA
              + (contract.STREAM_INFO, contract.DIAGNOSTICS)} | {f"{node}/monitor"}
    assert topics and topics <= served, topics - served
    # the spectra are drawn over frequency from the latest message, curve and the five marks
    assert text.count('"xAxisVal": "currentCustom"') == 2
    for code in range(6):
        assert f"{{z=={code}}}.y" in text
