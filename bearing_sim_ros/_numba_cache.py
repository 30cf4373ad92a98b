"""Where numba caches the compiled kernels: a directory named after the sources' hash.

numba's on-disk cache checks the source file of each compiled function, not the files of
the functions it inlines: after an edit of ``kernels/equations.py`` alone, a cached
``kernels/rk4.py`` kernel would keep the old equations. Caching under a hash of every
source file that holds compiled code makes any change of them a fresh cache. Set before
numba is imported (``bearing_sim_ros/__init__.py``); ``NUMBA_CACHE_DIR`` given by the user
wins. Old directories of the same parent are removed.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import sys
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
#: the packages whose modules hold numba-compiled functions
_COMPILED = ("physics", "daq")


def sources_hash() -> str:
    h = hashlib.sha256()
    for sub in _COMPILED:
        for f in sorted((_PACKAGE / sub).rglob("*.py")):
            h.update(str(f.relative_to(_PACKAGE)).encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:16]


def _writable(d: Path) -> bool:
    try:
        d.mkdir(parents=True, exist_ok=True)
        probe = d / ".probe"
        probe.write_text("")
        probe.unlink()
        return True
    except OSError:
        return False


def configure() -> None:
    if "NUMBA_CACHE_DIR" in os.environ or "numba" in sys.modules:
        return
    name = f"numba-{sources_hash()}"
    home = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "bearing_sim_ros"
    for parent in (_PACKAGE / "__pycache__", home):
        if _writable(parent / name):
            for old in parent.glob("numba-*"):
                if old.name != name:
                    shutil.rmtree(old, ignore_errors=True)
            os.environ["NUMBA_CACHE_DIR"] = str(parent / name)
            return
