"""The Node.js client of tests/live/client (``@foxglove/ws-protocol``) as a Python object:
commands go to its stdin, its events are collected by a thread."""

from __future__ import annotations

import json
import shutil
import socket
import subprocess
import threading
import time
from pathlib import Path

CLIENT = Path(__file__).parent / "client"


def free_port() -> int:
    """A port of 127.0.0.1 free now (for a server the test starts)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def available() -> str | None:
    """Why the client cannot run here (None: it can)."""
    if shutil.which("node") is None:
        return "Node.js is not installed"
    if not (CLIENT / "node_modules" / "@foxglove" / "ws-protocol").is_dir():
        return f"npm ci --prefix {CLIENT} has not run (make venv runs it)"
    return None


class Probe:
    def __init__(self, url: str, subprotocol: str = "foxglove.sdk.v1") -> None:
        self.proc = subprocess.Popen(["node", str(CLIENT / "probe.mjs"), url, subprotocol],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True, bufsize=1)
        self.events: list[dict] = []
        self._lock = threading.Lock()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            ev = json.loads(line)
            if "raw" in ev:
                ev["data"] = json.loads(ev.pop("raw"))
            with self._lock:
                self.events.append(ev)

    def send(self, **cmd) -> None:
        self.proc.stdin.write(json.dumps(cmd) + "\n")
        self.proc.stdin.flush()

    def of(self, event: str, **match) -> list[dict]:
        with self._lock:
            return [e for e in self.events if e["event"] == event
                    and all(e.get(k) == v for k, v in match.items())]

    def messages(self, topic: str) -> list[dict]:
        return self.of("message", topic=topic)

    def wait(self, what, timeout: float = 20.0, what_for: str = ""):
        """Until ``what()`` is truthy (its value), or AssertionError with the stderr."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            v = what()
            if v:
                return v
            if self.proc.poll() is not None and not what():
                break
            time.sleep(0.05)
        raise AssertionError(f"the Foxglove client waited in vain for {what_for or what}: "
                             f"events {[e['event'] for e in self.events][-20:]}, "
                             f"stderr {self.stderr()}")

    def stderr(self) -> str:
        if self.proc.poll() is None:
            return ""
        return self.proc.stderr.read()

    def channels(self) -> dict[str, dict]:
        return {c["topic"]: c for e in self.of("advertise") for c in e["channels"]}

    def close(self) -> None:
        if self.proc.poll() is None:
            try:
                self.send(cmd="close")
                self.proc.wait(timeout=5)
            except (OSError, subprocess.TimeoutExpired):
                self.proc.kill()
                self.proc.wait()

    def kill(self) -> None:
        self.proc.kill()
        self.proc.wait()
