"""The life cycle shared by the package's nodes: create, spin until a signal, close.

Exit status (errors.py): 2 for bad parameters at start-up, 1 for a failure while
running, 0 after SIGINT/SIGTERM. Should the middleware's own shutdown hang (Fast DDS 2.14
can spin in its participant's deletion while a discovery callback runs, a core at 100 %:
eProsima/Fast-DDS#6513), the process exits with 1 after SHUTDOWN_GRACE seconds, the
Python stacks on stderr, instead of never. A node whose own close has nothing to save (the
simulator nodes: their views' thread and the live server) gives ``close_grace``: the same
watchdog then covers its close too.
"""

from __future__ import annotations

import faulthandler
import signal
import sys
from typing import Callable

import rclpy
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from ..errors import EXIT_BAD_INPUT, BearingSimError

#: seconds the node's destruction and rclpy's shutdown may take once the node is closed
SHUTDOWN_GRACE = 5.0
#: seconds the simulator nodes' close may take (their views' thread, the live server's stop)
CLOSE_GRACE = 10.0


def _rcl_message(e: Exception) -> str:
    text = str(e).split(", at /")[0]  # rcl appends the C source locations
    return text.replace("failed to initialize rcl: ", "") + (
        " (a parameter file must be YAML of the ROS layout '<node>: ros__parameters: ...')"
        if "params file" in text else "")


def run(prog: str, factory: Callable[[], Node], args: list[str] | None,
        done: Callable[[Node], bool] = lambda n: False,
        close: Callable[[Node], int] = lambda n: 0,
        close_grace: float | None = None) -> int:
    """Create the node (a bad parameter: message on stderr, its exit status), spin it until
    SIGINT/SIGTERM or ``done(node)``, then ``close(node)`` gives the exit status; with
    ``close_grace`` (s) a close that takes longer dumps the stacks and exits with 1."""
    stop = {"flag": False}

    def on_signal(signum, frame):  # noqa: ARG001
        stop["flag"] = True

    # our handlers, not rclpy's, from before rclpy.init: a SIGTERM while the node is still
    # being built (its first start compiles the kernels) must stop it cleanly, not invalidate
    # its context (one before this point, during the module's imports, still ends the process)
    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except Exception as e:  # noqa: BLE001 - rclpy raises its C layer's RCLError here
        # a malformed --params-file or argument: rcl says which, not where in our terms
        print(f"{prog}: error: {_rcl_message(e)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        node = factory()
    except BearingSimError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        rclpy.try_shutdown()
        return e.exit_status
    except rclpy.exceptions.ParameterException as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        rclpy.try_shutdown()
        return EXIT_BAD_INPUT
    code = 0
    executor = _executor(getattr(node, "executor_kind", "waitset"), node)
    try:
        while rclpy.ok() and not stop["flag"] and not done(node):
            if executor is None:
                rclpy.spin_once(node, timeout_sec=0.05)
            else:
                executor.spin_once(timeout_sec=0.05)
    except KeyboardInterrupt:
        pass
    finally:
        if close_grace is not None:
            faulthandler.dump_traceback_later(close_grace, exit=True)
        try:
            code = close(node)
        finally:
            _shutdown(node, executor)  # re-arms the watchdog, then cancels it
    return code


def _shutdown(node: Node, executor) -> None:
    """Destroy the node and shut rclpy down, within SHUTDOWN_GRACE seconds: a watchdog of
    faulthandler's (a thread of its own that needs no GIL: the hang is inside the
    middleware's C++) dumps the stacks and exits with 1 if they take longer."""
    faulthandler.dump_traceback_later(SHUTDOWN_GRACE, exit=True)
    try:
        if executor is not None:
            executor.remove_node(node)
        node.destroy_node()
        rclpy.try_shutdown()
    finally:
        faulthandler.cancel_dump_traceback_later()


def _executor(kind: str, node: Node):
    """The executor that spins ``node``: 'events' rclpy's EventsExecutor (experimental in
    Jazzy, fewer Python calls per wake: the simulator nodes at 2 MHz, docs/benchmarks.md);
    otherwise None, rclpy.spin_once's global wait-set executor (the recorder's generic
    subscriptions need it: the EventsExecutor fails on them)."""
    if kind != "events":
        return None
    from rclpy.experimental import EventsExecutor

    executor = EventsExecutor()
    executor.add_node(node)
    return executor
