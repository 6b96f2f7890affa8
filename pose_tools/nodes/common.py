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

import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException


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


def run_node(node_class, args=None):
    """Create ``node_class()``, spin it until shutdown and exit cleanly (Jazzy idiom)."""
    rclpy.init(args=args)
    node = None
    try:
        node = node_class()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ValueError, ParameterException) as err:
        # Invalid start-up configuration: name the parameter and exit non-zero.
        print(f'[FATAL] {node_class.__name__}: invalid configuration: {err}', file=sys.stderr)
        sys.exit(2)
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
