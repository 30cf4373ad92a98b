"""Declarative parameters: frozen dataclass fields that carry their own spec.

A field made with :func:`param` has a default, a unit, a valid range, a description
and the source of its default. :func:`parameter_specs` flattens nested dataclasses to
dotted names; :func:`from_flat` builds a validated instance from such names. The
physics model, the DAQ and the node all declare their parameters this way, so the
ROS node can declare every parameter from one source of truth.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, field
from typing import Any, Mapping

from .errors import ParameterError, UnknownParameterError


@dataclass(frozen=True)
class Spec:
    """Metadata of one parameter field."""

    description: str
    unit: str
    minimum: float | None = None
    maximum: float | None = None
    source: str = ""
    choices: tuple[str, ...] = ()
    min_exclusive: bool = False

    def describe_range(self) -> str:
        if self.choices:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        lo = "(" if self.min_exclusive else "["
        unit = f" {self.unit}" if self.unit and self.unit != "1" else ""
        return f"{lo}{self.minimum:g}, {self.maximum:g}]{unit}"


def param(default: Any, description: str, unit: str, lo: float | None = None,
       hi: float | None = None, source: str = "", *, lo_open: bool = False,
       choices: tuple[str, ...] = ()) -> Any:
    spec = Spec(description, unit, lo, hi, source, choices, lo_open)
    return field(default=default, metadata={"spec": spec})


@dataclass(frozen=True)
class ParameterEntry:
    """One parameter as seen from outside: flat name, default, type and spec."""

    name: str
    default: Any
    type: type
    spec: Spec


_TYPES = {"float": float, "int": int, "bool": bool, "str": str, "tuple[str, ...]": tuple}


def parameter_specs(cls: type, prefix: str = "") -> list[ParameterEntry]:
    """Every leaf parameter of ``cls``, depth first, with dotted names."""
    return list(_specs(cls, prefix))


@functools.lru_cache(maxsize=None)
def _specs(cls: type, prefix: str) -> tuple[ParameterEntry, ...]:
    """parameter_specs, once per class (a change is validated on the way to the stream:
    this walk was a third of it)."""
    out: list[ParameterEntry] = []
    for f in dataclasses.fields(cls):
        if "spec" in f.metadata:
            typ = _TYPES[f.type] if isinstance(f.type, str) else f.type
            out.append(ParameterEntry(prefix + f.name, f.default, typ, f.metadata["spec"]))
        else:
            sub = f.default_factory  # type: ignore[misc]
            out.extend(_specs(sub, prefix + f.name + "."))
    return tuple(out)


def get_flat(obj: Any, name: str) -> Any:
    for part in name.split("."):
        obj = getattr(obj, part)
    return obj


def coerce(entry: ParameterEntry, value: Any) -> Any:
    """Convert ``value`` to the entry's type, or raise a ParameterError."""
    typ = entry.type
    if typ is tuple:
        items = value if isinstance(value, (list, tuple)) else None
        if items is None or not all(isinstance(v, str) for v in items):
            raise ParameterError(entry.name, value, "a list of strings")
        return tuple(items)
    if typ is bool:
        if isinstance(value, bool):
            return value
        if isinstance(value, str) and value.lower() in ("true", "false", "1", "0", "yes", "no"):
            return value.lower() in ("true", "1", "yes")
        if isinstance(value, int) and value in (0, 1):
            return bool(value)
        raise ParameterError(entry.name, value, "true or false")
    if typ is str:
        if not isinstance(value, str):
            raise ParameterError(entry.name, value, entry.spec.describe_range())
        return value
    if isinstance(value, bool):
        raise ParameterError(entry.name, value, f"a number in {entry.spec.describe_range()}")
    try:
        if typ is int:
            f = float(value)
            if not f.is_integer():
                raise ValueError
            return int(f)
        return float(value)
    except (TypeError, ValueError):
        raise ParameterError(entry.name, value,
                             f"a number in {entry.spec.describe_range()}") from None


def from_flat(values: Mapping[str, Any], cls: type) -> Any:
    """Build a validated instance from ``{dotted_name: value}``; missing names keep defaults."""
    entries = {e.name: e for e in parameter_specs(cls)}
    for name in values:
        if name not in entries:
            raise UnknownParameterError(name, sorted(entries))
    return _build(cls, "", {k: coerce(entries[k], v) for k, v in values.items()})


def _build(cls: type, prefix: str, values: Mapping[str, Any]) -> Any:
    kwargs: dict[str, Any] = {}
    for f in dataclasses.fields(cls):
        name = prefix + f.name
        if "spec" in f.metadata:
            if name in values:
                kwargs[f.name] = values[name]
        else:
            sub = _build_group(f.default_factory, name + ".", values)  # type: ignore[misc]
            kwargs[f.name] = sub
    return cls(**kwargs)


def _build_group(cls: type, prefix: str, values: Mapping[str, Any]) -> Any:
    kwargs = {f.name: values[prefix + f.name] for f in dataclasses.fields(cls)
              if prefix + f.name in values}
    return cls(**kwargs)


def check_range(entry: ParameterEntry, value: Any) -> None:
    spec = entry.spec
    expected = entry.type
    if expected is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if not isinstance(value, expected) or (expected is not bool and isinstance(value, bool)):
        raise ParameterError(entry.name, value, f"a value of type {expected.__name__}")
    if expected is tuple:
        if not all(isinstance(v, str) for v in value):
            raise ParameterError(entry.name, value, "a list of strings")
        return
    if spec.choices:
        if value not in spec.choices:
            raise ParameterError(entry.name, value, spec.describe_range())
        return
    if spec.minimum is None or isinstance(value, bool):
        return
    if isinstance(value, float) and not math.isfinite(value):
        raise ParameterError(entry.name, value, spec.describe_range())
    too_low = value <= spec.minimum if spec.min_exclusive else value < spec.minimum
    if too_low or value > spec.maximum:
        raise ParameterError(entry.name, value, spec.describe_range())


def validate_ranges(obj: Any) -> None:
    """Check every leaf of a parameter dataclass instance against its spec."""
    for entry in parameter_specs(type(obj)):
        check_range(entry, get_flat(obj, entry.name))


def to_flat(obj: Any) -> dict[str, Any]:
    """All leaves of a parameter dataclass instance as ``{dotted_name: value}``."""
    return {e.name: get_flat(obj, e.name) for e in parameter_specs(type(obj))}


def with_updates(obj: Any, updates: Mapping[str, Any]) -> Any:
    """A new validated instance of ``type(obj)`` with the given flat names changed."""
    flat = to_flat(obj)
    for name, value in updates.items():
        if name not in flat:
            raise UnknownParameterError(name, sorted(flat))
        flat[name] = value
    return from_flat(flat, type(obj))
