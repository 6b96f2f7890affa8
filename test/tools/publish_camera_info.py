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

"""
Publish a sensor_msgs/CameraInfo with best-effort (sensor-data) QoS for a while (a test process).

Usage: publish_camera_info.py INFO.json TOPIC SECONDS

INFO.json holds the CameraInfo fields k, d, r, p, distortion_model, width, height. The message
is published at 20 Hz (a timer, the node spinning) for SECONDS once the topic has a
subscriber, then the process exits 0 (3 if no subscriber appears within 20 s). SECONDS is
the tool's window, not a wait for delivery: a best-effort subscriber acknowledges nothing, so
when the message arrived cannot be seen from here; the test checks the effect after the exit.
"""

import json
import sys
import time

import rclpy
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import CameraInfo
import tool_node


def main(node):
    with open(sys.argv[1]) as stream:
        fields = json.load(stream)
    topic, seconds = sys.argv[2], float(sys.argv[3])
    publisher = node.create_publisher(CameraInfo, topic, qos_profile_sensor_data)
    msg = CameraInfo()
    for key, value in fields.items():
        setattr(msg, key, value)
    if not tool_node.wait_for_subscribers(node, publisher):
        return tool_node.NO_SUBSCRIBER
    publisher.publish(msg)
    node.create_timer(0.05, lambda: publisher.publish(msg))
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=max(0.0, end - time.monotonic()))
    return 0


if __name__ == '__main__':
    tool_node.run('camera_info_script', main)
