"""Default output paths of the offline commands and the recorder node."""

from __future__ import annotations

import time
from pathlib import Path


def default_bag_path(scenario: str) -> Path:
    """``bags/<scenario>_<YYYYmmdd_HHMMSS>``, the default name of a new bag."""
    return Path("bags") / f"{scenario}_{time.strftime('%Y%m%d_%H%M%S')}"
