"""Default output paths of the offline commands and the recorder node."""

from __future__ import annotations

import time
from pathlib import Path


def default_bag_path(scenario: str) -> Path:
    """``bags/<scenario>_<YYYYmmdd_HHMMSS>``, the default name of a new bag; ``_2``, ``_3``, ...
    appended when that exists (two records in the same second)."""
    base = Path("bags") / f"{scenario}_{time.strftime('%Y%m%d_%H%M%S')}"
    path, n = base, 1
    while path.exists():
        n += 1
        path = base.with_name(f"{base.name}_{n}")
    return path
