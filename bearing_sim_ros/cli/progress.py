"""Progress bars for long commands (tqdm): on a terminal only, never when piped or --quiet."""

from __future__ import annotations

import sys
from contextlib import contextmanager
from typing import Callable, Iterator


def wanted(quiet: bool) -> bool:
    return not quiet and sys.stderr.isatty()


@contextmanager
def fraction_bar(desc: str, quiet: bool, unit: str = "%") -> Iterator[Callable[[float], None]]:
    """A callback taking the fraction done (0..1), drawing a bar on stderr if wanted."""
    if not wanted(quiet):
        yield lambda fraction: None
        return
    from tqdm import tqdm

    bar = tqdm(total=100, desc=desc, unit=unit, leave=False, file=sys.stderr,
               bar_format="{desc}: {percentage:3.0f}%|{bar}| {elapsed}<{remaining}")
    state = {"shown": 0}

    def update(fraction: float) -> None:
        n = int(round(100 * min(max(fraction, 0.0), 1.0)))
        if n > state["shown"]:
            bar.update(n - state["shown"])
            state["shown"] = n

    try:
        yield update
    finally:
        bar.close()


def add_quiet_option(p) -> None:
    p.add_argument("--quiet", action="store_true", help="no progress bar (there is none when "
                                                        "the output is not a terminal)")
