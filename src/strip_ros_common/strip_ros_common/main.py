"""The Jazzy-form ``main()`` shared by the graph's nodes.

rclpy.init without rclpy's own signal handlers (SIGINT/SIGTERM end the spin loop between
callbacks, so no KeyboardInterrupt is raised inside a callback), an EventsExecutor driven
by a loop of ``spin_once`` (its ``spin()`` burns a core and never fires timers in these
wheels), a bad configuration reported in one line with exit status 2, and
``destroy_node`` / ``rclpy.try_shutdown`` on the way out.
"""

from __future__ import annotations

import signal
import sys

import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.signals import SignalHandlerOptions


def run_node(name: str, make_node, run=None, args=None) -> int:
    """Create the node, spin it until SIGINT/SIGTERM or shutdown; the process exit code.

    ``run(node, executor, keep_running)`` replaces the default spin loop (the plant runs
    its own clocked loop); ``keep_running()`` turns False when a stop signal came.
    """
    stop = []
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.append(True))
    node = None
    try:
        node = make_node()
        executor = EventsExecutor()
        executor.add_node(node)
        if run is None:
            while rclpy.ok() and not stop:
                executor.spin_once(timeout_sec=0.1)
        else:
            run(node, executor, lambda: not stop)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ValueError, ParameterException) as exc:  # bad configuration: one line, exit 2
        print(f'{name}: {exc}', file=sys.stderr)
        return 2
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
