# Copyright 2026 The pose_tools Authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""The ``main`` of every pose_tools executable: start the nodes, spin until shutdown, exit."""

import faulthandler
import sys
import time

from pose_tools.nodes.text import brief
import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

#: Seconds the clean-up after the spin (destroying the nodes, shutting rclpy down) may take,
#: about 50 ms normally. Past that, every thread's stack is printed and the process exits with
#: status 1: Ctrl-C must end the process before ``ros2 launch`` escalates (SIGTERM at 5 s),
#: and a teardown stuck in C++ holds the interpreter, so nothing in Python could end it.
CLEANUP_SECONDS = 3.0


def _context_shut_down(within):
    """Tell whether the default context is shut down now or within ``within`` seconds."""
    deadline = time.monotonic() + within
    while rclpy.ok():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.005)
    return True


def spin(executor, nodes):
    """
    Spin until shutdown; an exception out of one callback is logged and the spin goes on.

    Every pose_tools callback is guarded (``Health.guard``, ``serve``), so this is the last
    line: rclpy's own ``spin`` would end on the first exception and take every node of the
    process (the suite) with it.
    """
    failures = 0
    while rclpy.ok(context=executor.context):
        try:
            # No timeout: a shutdown wakes the executor, and rclpy builds an rcl timer for
            # every wake-up of a spin_once with a timeout (about 10 us a request).
            executor.spin_once()
        except (KeyboardInterrupt, ExternalShutdownException):
            raise
        except Exception as err:  # noqa: B902 - see the docstring
            if not rclpy.ok(context=executor.context):
                break
            failures += 1
            if failures == 1 and nodes:
                nodes[0].get_logger().error(
                    f'a callback failed outside the guards: {type(err).__name__}: '
                    f'{brief(err)}; spinning on')


def run_node(node_class, args=None, note=None):
    """Create ``node_class()``, spin it until shutdown and exit cleanly (Jazzy idiom)."""
    run_nodes((node_class,), args, note=note)


def run_nodes(node_classes, args=None, default_args=(), note=None):
    """
    Spin one instance of each class on one executor until shutdown.

    ``default_args`` (e.g. ``--ros-args --params-file ...``) go before the command line's own
    arguments, so the command line wins. ``note`` (a sentence, e.g. which Fast DDS profile
    the entry point chose) is logged by the first node. An invalid start-up configuration is
    printed with the parameter it names and the process exits with status 2; Ctrl-C exits
    with 0.
    """
    argv = list(sys.argv if args is None else args)
    rclpy.init(args=argv[:1] + list(default_args) + argv[1:])
    executor = SingleThreadedExecutor()
    nodes = []
    node_class = node_classes[0]
    try:
        try:
            for node_class in node_classes:
                nodes.append(node_class())
                executor.add_node(nodes[-1])
            if note:
                nodes[0].get_logger().info(note)
        except (ValueError, ParameterException) as err:
            # Only while constructing: an error raised by a callback while spinning is a bug,
            # not an invalid configuration, and must not be reported as one.
            print(f'[FATAL] {node_class.__name__}: invalid configuration: {err}',
                  file=sys.stderr)
            sys.exit(2)
        spin(executor, nodes)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        # SIGINT can land in the middle of a callback or of the start-up: rclpy's handler shuts
        # the context down, so the next publish or create fails, and a KeyboardInterrupt inside
        # a message conversion in C++ comes out as a SystemError or RuntimeError. That is
        # Ctrl-C, not a bug. rclpy shuts the context down from its own signal thread, which
        # can be a few milliseconds behind the interrupt: give it that time.
        if not _context_shut_down(within=0.5):
            raise
    finally:
        clean_up(executor, nodes)


def clean_up(executor, nodes, within=CLEANUP_SECONDS):
    """Destroy ``nodes``, shut ``executor`` and rclpy down; exit with 1 if that hangs."""
    # faulthandler's watchdog is a C thread: it needs no interpreter lock to dump and exit.
    faulthandler.dump_traceback_later(within, exit=True)
    try:
        for node in nodes:
            node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown()
    finally:
        faulthandler.cancel_dump_traceback_later()
