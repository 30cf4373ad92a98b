"""Errors raised by bearing_sim_ros: one base class, specific subclasses, one exit rule.

Every message names the offending field, the bad value and what would have been
valid, so a user can fix the input without reading the source.

Exit status of every command and node (README, DEVELOPERS.md):
  0  done (a node stopped by SIGINT/SIGTERM included);
  1  a failure while running (a write error, a full disk, a process that died);
  2  bad input: an argument, a parameter, a parameter file, a path, a recording that cannot
     be read. Nothing already written is lost.
"""

from __future__ import annotations

from typing import Any

EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT = 0, 1, 2


class BearingSimError(Exception):
    """Base class of every error this package raises on purpose."""

    #: the exit status a command or node ends with when this error stops it
    exit_status = EXIT_BAD_INPUT


class ParameterError(BearingSimError, ValueError):
    """A parameter is out of its valid range or inconsistent with another."""

    def __init__(self, field: str, value: Any, valid: str, reason: str = "") -> None:
        self.field = field
        self.value = value
        self.valid = valid
        self.reason = reason
        text = f"parameter '{field}' = {value!r} is invalid: valid is {valid}"
        if reason:
            text += f" ({reason})"
        super().__init__(text)


class DefectModelError(ParameterError):
    """The defect is outside what the paper's single-impact model can represent."""


class UnknownParameterError(BearingSimError, KeyError):
    """A parameter name that the model does not declare."""

    def __init__(self, name: str, known: list[str]) -> None:
        import difflib

        self.name = name
        close = difflib.get_close_matches(name, known, n=3)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        super().__init__(f"unknown parameter '{name}'{hint}")

    def __str__(self) -> str:  # KeyError would quote the message otherwise
        return str(self.args[0])


class ConfigFileError(BearingSimError):
    """A parameter file cannot be read or does not have the ROS layout."""


class LiveServerError(BearingSimError):
    """The live (Foxglove) server cannot start: its SDK is not installed, its port is
    taken."""


class StreamError(BearingSimError):
    """A recording does not hold a readable bearing_sim stream."""


class BagError(BearingSimError):
    """A bag cannot be created, read or written."""


class WriteError(BagError):
    """Writing failed while running (a full disk, an I/O error): not the input's fault."""

    exit_status = EXIT_FAILURE
