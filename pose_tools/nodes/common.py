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

"""Pieces every pose_tools node shares: service error handling and the ``main`` idiom."""

import sys
import time

import rclpy
from rclpy.event_handler import PublisherEventCallbacks
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

#: Event callbacks for high-rate publishers: none. rclpy's defaults add two QoS-event
#: handlers (incompatible QoS, incompatible type) per publisher, and its executor polls every
#: handler in Python on every wake-up: about 10 us each per message. The subscriber side of
#: an incompatible pairing still logs the same warning (the event fires on both ends), and
#: our own subscriptions keep their default handlers.
PUBLISHER_EVENTS = PublisherEventCallbacks(use_default_callbacks=False)


def serve(node, srv_type, handler):
    """
    Wrap ``handler(request, response)`` as a service callback that never raises ValueError.

    The handler fills the response and may raise ``ValueError`` for bad input; the wrapper
    then answers with a fresh response carrying ``success=False`` and the error text, and
    logs a throttled warning. Any other exception is a bug and propagates.
    """
    def callback(request, response):
        try:
            handler(request, response)
        except ValueError as err:
            response = srv_type.Response()
            response.success = False
            response.message = str(err)
            node.get_logger().warning(f'rejected request: {err}', throttle_duration_sec=1.0)
            return response
        response.success = True
        return response
    return callback


def _context_shut_down(within):
    """Tell whether the default context is shut down now or within ``within`` seconds."""
    deadline = time.monotonic() + within
    while rclpy.ok():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.005)
    return True


def run_node(node_class, args=None):
    """Create ``node_class()``, spin it until shutdown and exit cleanly (Jazzy idiom)."""
    run_nodes((node_class,), args)


def run_nodes(node_classes, args=None, default_args=()):
    """
    Spin one instance of each class on one executor until shutdown.

    ``default_args`` (e.g. ``--ros-args --params-file ...``) go before the command line's own
    arguments, so the command line wins. An invalid start-up configuration is printed with
    the parameter it names and the process exits with status 2; Ctrl-C exits with 0.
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
        except (ValueError, ParameterException) as err:
            # Only while constructing: an error raised by a callback while spinning is a bug,
            # not an invalid configuration, and must not be reported as one.
            print(f'[FATAL] {node_class.__name__}: invalid configuration: {err}',
                  file=sys.stderr)
            sys.exit(2)
        executor.spin()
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
        for node in nodes:
            node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown()
