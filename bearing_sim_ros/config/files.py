"""Read ROS 2 parameter files (``<node>: ros__parameters: {...}``) as flat dotted names.

The CLI and the node read the same files from config/; nested mappings become
dotted names (``defect: {length: 1e-3}`` -> ``defect.length``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Iterable, Mapping

import yaml

from ..errors import ConfigFileError
from ..stream.contract import NODE_NAME


def flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in tree.items():
        if not isinstance(key, str):
            raise ConfigFileError(f"parameter name {prefix}{key!r} is not a string")
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.update(flatten(value, name + "."))
        else:
            out[name] = value
    return out


#: names rclpy and rcl declare on every node (not the package's: the offline commands, which
#: run on simulated time anyway, accept and ignore them)
RCL_NAMES = ("use_sim_time",)
RCL_PREFIXES = ("qos_overrides.",)


def applies_to(key: str, node: str) -> bool:
    """Whether a section key of a parameter file applies to ``node`` in some namespace, as rcl
    matches it: ``/**``, ``node``, ``/node``, ``/**/node``, ``/ns/node``, ``ns/node``."""
    if key in ("/**", "/**/" + node):
        return True
    parts = [p for p in str(key).split("/") if p]
    return bool(parts) and parts[-1] == node and "*" not in "".join(parts[:-1]).replace("**", "")


def without_rcl_names(flat: Mapping[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in flat.items()
            if k not in RCL_NAMES and not k.startswith(RCL_PREFIXES)}


def read_parameter_file(path: str | Path, node: str = NODE_NAME) -> dict[str, Any]:
    """Parameters for ``node`` from one file, as rcl reads it: ``/**`` wildcards and
    namespaced node names apply too (in file order, later sections override)."""
    p = Path(path)
    try:
        doc = yaml.safe_load(p.read_bytes().decode("utf-8"))
    except OSError as e:
        raise ConfigFileError(f"cannot read parameter file {p}: {e.strerror}") from None
    except UnicodeDecodeError:
        raise ConfigFileError(f"parameter file {p} is not text (UTF-8): a YAML file of the "
                              f"ROS layout '{node}: ros__parameters: ...' is expected") from None
    except yaml.YAMLError as e:
        raise ConfigFileError(f"parameter file {p} is not valid YAML: {e}") from None
    if not isinstance(doc, Mapping):
        raise ConfigFileError(f"parameter file {p}: expected '{node}: ros__parameters: ...'")
    out: dict[str, Any] = {}
    found = False
    for key, section in doc.items():
        if not applies_to(str(key), node) or section is None:
            continue
        if not isinstance(section, Mapping) or "ros__parameters" not in section:
            raise ConfigFileError(f"parameter file {p}: section '{key}' has no ros__parameters")
        params = section["ros__parameters"] or {}
        if not isinstance(params, Mapping):
            raise ConfigFileError(f"parameter file {p}: '{key}: ros__parameters' holds "
                                  f"{type(params).__name__} {params!r}, not name: value pairs")
        out.update(flatten(params))
        found = True
    if not found:
        raise ConfigFileError(f"parameter file {p} has no section for node '{node}' "
                              f"(top-level keys: {', '.join(map(str, doc)) or 'none'})")
    return out


def read_parameter_files(paths: Iterable[str | Path], node: str = NODE_NAME) -> dict[str, Any]:
    """Later files override earlier ones."""
    out: dict[str, Any] = {}
    for p in paths:
        out.update(read_parameter_file(p, node))
    return out


def parse_assignment(text: str) -> tuple[str, Any]:
    """``name=value`` with the value typed as YAML would (``true``, ``1e-3``, ``hertz``)."""
    name, sep, raw = text.partition("=")
    if not sep or not name.strip():
        raise ConfigFileError(f"--set expects name=value, got {text!r}")
    try:
        value = yaml.safe_load(raw) if raw.strip() else raw
    except yaml.YAMLError:
        value = raw
    return name.strip(), value
