"""Read ROS 2 parameter files (``<node>: ros__parameters: {...}``) as flat dotted names.

The CLI and the node read the same files from config/; nested mappings become
dotted names (``defect: {length: 1e-3}`` -> ``defect.length``). :func:`update_parameter_file`
changes values in such a file in place, its comments and order kept.
"""

from __future__ import annotations

import re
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


#: a block-mapping line ``key: value  # comment`` (the value and comment optional)
_KEY_LINE = re.compile(r"^(?P<indent> *)(?P<key>[^\s#:'\"-][^:#]*?):(?:\s+(?P<rest>.*))?$")


def _scalar(value: Any) -> str:
    """``value`` as a YAML scalar on one line."""
    return yaml.safe_dump(value, default_flow_style=True).strip().removesuffix("...").strip()


def _set_in_lines(lines: list[str], path: list[str], value: Any, node: str
                  ) -> list[str] | None:
    """``lines`` with the mapping key at ``path`` (under the last section for ``node``) set to
    ``value``: its line rewritten (an inline comment kept), or new lines for the missing part
    of the path after the last line of its deepest existing ancestor; None without a section
    line for ``node`` this line editor reads."""
    stack: list[tuple[int, str]] = []
    found: tuple[int, re.Match] | None = None
    last: dict[tuple[str, ...], int] = {}
    child_indent: dict[tuple[str, ...], int] = {}
    own_indent: dict[tuple[str, ...], int] = {}
    for i, line in enumerate(lines):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        m = _KEY_LINE.match(line)
        if not m:
            continue
        indent, key = len(m["indent"]), m["key"].strip()
        while stack and stack[-1][0] >= indent:
            stack.pop()
        stack.append((indent, key))
        if not applies_to(stack[0][1], node):
            continue
        rel = tuple(k for _, k in stack[1:])
        for d in range(len(rel) + 1):
            if rel[:d] == tuple(path[:d]):
                last[rel[:d]] = i
        if rel and rel[:-1] == tuple(path[:len(rel) - 1]):
            child_indent.setdefault(rel[:-1], indent)
        if rel == tuple(path[:len(rel)]):
            own_indent[rel] = indent
        if list(rel) == path:
            found = (i, m)
    out = list(lines)
    if found is not None:
        i, m = found
        rest = m["rest"] or ""
        c = re.search(r"\s+#", rest)
        comment = rest[c.start():] if c else ""
        out[i] = f"{m['indent']}{m['key'].strip()}: {_scalar(value)}{comment}"
        return out
    if () not in last:
        return None
    depth = max(d for d in range(len(path) + 1) if tuple(path[:d]) in last)
    anchor = tuple(path[:depth])
    indent = child_indent.get(anchor, own_indent.get(anchor, -2) + 2)
    new = []
    for k, key in enumerate(path[depth:]):
        leaf = depth + k == len(path) - 1
        new.append(" " * (indent + 2 * k) + (f"{key}: {_scalar(value)}" if leaf else f"{key}:"))
    at = last[anchor] + 1
    return out[:at] + new + out[at:]


def update_parameter_file(path: str | Path, values: Mapping[str, Any],
                          node: str = NODE_NAME) -> None:
    """Set the dotted ``values`` in the parameter file ``path`` for ``node`` in place: each
    existing key's line rewritten (its inline comment kept), a missing one added under its
    group; a value equal to the file's is left as it is spelled; every other line (comments,
    order, other sections) unchanged. The result is read
    back before it replaces the file: if it does not give the file's parameters with
    ``values`` set (a layout this line editor does not handle, as flow style), the file is
    left as it was and ConfigFileError names it."""
    p = Path(path)
    before = read_parameter_file(p, node)
    changed = {k: v for k, v in values.items() if k not in before or before[k] != v}
    if not changed:
        return
    refused = ConfigFileError(f"parameter file {p}: cannot update {sorted(changed)} in place "
                              "(block-style mappings are expected); the file is unchanged")
    lines: list[str] | None = p.read_text(encoding="utf-8").splitlines()
    for name, value in changed.items():
        lines = _set_in_lines(lines, ["ros__parameters", *name.split(".")], value, node)
        if lines is None:
            raise refused
    tmp = p.with_name(p.name + ".update.tmp")
    tmp.write_text("\n".join(lines) + "\n", encoding="utf-8")
    try:
        try:
            after = read_parameter_file(tmp, node)
        except ConfigFileError:
            after = None
        if after != {**before, **values}:
            raise refused
        tmp.replace(p)
    finally:
        tmp.unlink(missing_ok=True)
