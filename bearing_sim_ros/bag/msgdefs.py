"""Full message definitions for MCAP schemas, built from the ament index like rosbag2.

rosbag2's MCAP storage stores, for type ``pkg/msg/Type``, the text of its ``.msg``
file followed by every dependency, depth first in sorted order, each introduced by a
line of 80 '=' and ``MSG: pkg/Type``. Dependencies are the non-primitive field types
(a bare ``Type`` refers to the same package).
"""

from __future__ import annotations

import os
import re
import sys
from functools import lru_cache
from pathlib import Path

from ..errors import BearingSimError

_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_TYPENAME = re.compile(r"^([a-zA-Z][a-zA-Z0-9_]*)/(?:(msg|srv)/)?([a-zA-Z][a-zA-Z0-9_]*)$")
PRIMITIVES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
              "int32", "uint32", "int64", "uint64", "string", "wstring"}
DELIMITER = "=" * 80 + "\n"


class DefinitionNotFound(BearingSimError):
    pass


def _prefixes() -> list[Path]:
    """AMENT_PREFIX_PATH (a sourced workspace), then this Python's prefix (the venv, where
    the ROS wheels install their ament index)."""
    env = [Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    return env + [Path(sys.prefix)]


def _share_dir(package: str) -> Path:
    for prefix in _prefixes():
        if (prefix / "share/ament_index/resource_index/packages" / package).is_file():
            return prefix / "share" / package
    raise DefinitionNotFound(f"package '{package}' is not in the ament index under "
                             f"{', '.join(map(str, _prefixes()))}")


@lru_cache(maxsize=None)
def _load(name: str) -> tuple[str, tuple[str, ...]]:
    m = _TYPENAME.match(name)
    if not m:
        raise DefinitionNotFound(f"type name '{name}' is not pkg/msg/Type")
    package, sub, typ = m.group(1), m.group(2) or "msg", m.group(3)
    path = _share_dir(package) / sub / f"{typ}.msg"
    if not path.is_file():
        raise DefinitionNotFound(f"no definition {path}")
    text = path.read_text()
    deps = set()
    for t in _FIELD_TYPE.findall(text):
        if t in PRIMITIVES:
            continue
        deps.add(t if "/" in t else f"{package}/{t}")
    return text, tuple(sorted(deps))


def full_definition(type_name: str) -> str:
    """The ``ros2msg`` schema text of ``type_name`` (e.g. ``sensor_msgs/msg/PointCloud2``)."""
    seen: set[str] = set()

    def rec(name: str, depth: int) -> str:
        if depth <= 0:
            raise DefinitionNotFound(f"definition of {type_name} nests too deeply")
        text, deps = _load(name)
        out = text
        for dep in deps:
            if dep not in seen:
                seen.add(dep)
                out += "\n" + DELIMITER + f"MSG: {dep}\n" + rec(dep, depth - 1)
        return out

    return rec(type_name, 50)


@lru_cache(maxsize=None)
def type_hash(type_name: str) -> str:
    """The RIHS01 type description hash of ``type_name`` (``RIHS01_<sha256>``), from the
    ament index's ``share/<pkg>/msg/<Type>.json`` as rosidl generates it; "" if absent."""
    import json

    m = _TYPENAME.match(type_name)
    if not m:
        raise DefinitionNotFound(f"type name '{type_name}' is not pkg/msg/Type")
    package, sub, typ = m.group(1), m.group(2) or "msg", m.group(3)
    try:
        path = _share_dir(package) / sub / f"{typ}.json"
        doc = json.loads(path.read_text())
    except (DefinitionNotFound, OSError, ValueError):
        return ""
    full = f"{package}/{sub}/{typ}"
    for entry in doc.get("type_hashes", []):
        if entry.get("type_name") == full:
            return str(entry.get("hash_string", ""))
    return ""
