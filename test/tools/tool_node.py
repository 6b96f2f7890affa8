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

"""What the test tools share: one rclpy node per process, and waiting for subscribers."""

import sys
import time

import rclpy

NO_SUBSCRIBER = 3  # the exit code of a tool whose topic got no subscriber in time
NOT_ACKNOWLEDGED = 4  # ... and of one whose reliable messages were not acknowledged in time
ACK_TIMEOUT = 30.0  # seconds a tool waits for its subscribers to acknowledge its messages


def wait_for_subscribers(node, publisher, count=1, timeout=20.0):
    """Spin until publisher has count subscribers; return whether that happened in time."""
    deadline = time.monotonic() + timeout
    while publisher.get_subscription_count() < count:
        if time.monotonic() > deadline:
            return False
        rclpy.spin_once(node, timeout_sec=0.05)
    return True


def run(node_name, main):
    """Call main(node) with a new rclpy node, shut rclpy down and exit with main's code."""
    rclpy.init()
    node = rclpy.create_node(node_name)
    try:
        code = main(node)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    sys.exit(code)
