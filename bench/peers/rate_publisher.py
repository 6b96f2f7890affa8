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
Benchmark load: publish UR5e joint states at a fixed rate, stamped with the send time.

Usage: rate_publisher.py TOPIC RATE_HZ SECONDS. Waits for a subscriber, publishes
RATE_HZ * SECONDS messages on a fixed schedule (it sleeps to each deadline; a message that is
late goes out at once), then prints one JSON line {"sent": n, "last_position": [...],
"last_stamp": [sec, nanosec], "elapsed": s}.
"""

import json
import math
import sys
import time

import rclpy
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState

NAMES = ['shoulder_pan_joint', 'shoulder_lift_joint', 'elbow_joint', 'wrist_1_joint',
         'wrist_2_joint', 'wrist_3_joint']


def main():
    topic, rate, seconds = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    rclpy.init()
    node = rclpy.create_node('rate_publisher')
    publisher = node.create_publisher(JointState, topic, QoSProfile(depth=100))
    deadline = time.monotonic() + 20.0
    while publisher.get_subscription_count() == 0:
        if time.monotonic() > deadline:
            return 3
        rclpy.spin_once(node, timeout_sec=0.05)
    time.sleep(0.5)
    count = int(rate * seconds)
    period = 1.0 / rate
    start = time.monotonic()
    clock = node.get_clock()
    msg = JointState(name=NAMES)
    for i in range(count):
        target = start + i * period
        delay = target - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        phase = 2.0 * math.pi * i / count
        msg.position = [0.5 * math.sin(phase + k) for k in range(6)]
        msg.header.stamp = clock.now().to_msg()
        publisher.publish(msg)
    time.sleep(1.0)
    print(json.dumps({'sent': count, 'last_position': list(msg.position),
                      'last_stamp': [msg.header.stamp.sec, msg.header.stamp.nanosec],
                      'elapsed': time.monotonic() - start}))
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
