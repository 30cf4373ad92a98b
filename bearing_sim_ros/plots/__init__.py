"""matplotlib figures (an optional extra): the paper's simulated figures and a plot of
any recording.

- ``paper``: ``bearing-sim figures`` (make_all);
- ``recording``: ``bearing-sim plot`` (load_recording, plot_recording);
- ``common``: what both draw with.
"""

__all__ = ["common", "paper", "recording"]
