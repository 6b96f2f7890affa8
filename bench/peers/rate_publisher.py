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
Benchmark load: publish joint states at a fixed rate, stamped with the send time.

Usage: rate_publisher.py TOPIC RATE_HZ SECONDS [JOINTS]. Waits for a subscriber, publishes
RATE_HZ * SECONDS messages on a fixed schedule (it sleeps to each deadline; a message that is
late goes out at once), then prints one JSON line {"sent": n, "names": [...],
"last_position": [...], "last_stamp": [sec, nanosec], "elapsed": s}. JOINTS is a
comma-separated list of ``name[:center[:amplitude]]`` (defaults 0 and 0.5): joint k moves as
``center + amplitude * sin(phase + k)``; without it, the six UR5e joints.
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


def joints(spec):
    """Return (names, centers, amplitudes) of a JOINTS argument (None: the UR5e joints)."""
    entries = [entry.split(':') for entry in spec.split(',')] if spec else [[n] for n in NAMES]
    names = [entry[0] for entry in entries]
    centers = [float(entry[1]) if len(entry) > 1 else 0.0 for entry in entries]
    amplitudes = [float(entry[2]) if len(entry) > 2 else 0.5 for entry in entries]
    return names, centers, amplitudes


def main():
    topic, rate, seconds = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    names, centers, amplitudes = joints(sys.argv[4] if len(sys.argv) > 4 else None)
    moves = list(enumerate(zip(centers, amplitudes)))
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
    msg = JointState(name=names)
    for i in range(count):
        target = start + i * period
        delay = target - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        phase = 2.0 * math.pi * i / count
        msg.position = [center + amplitude * math.sin(phase + k)
                        for k, (center, amplitude) in moves]
        msg.header.stamp = clock.now().to_msg()
        publisher.publish(msg)
    time.sleep(1.0)
    print(json.dumps({'sent': count, 'names': names, 'last_position': list(msg.position),
                      'last_stamp': [msg.header.stamp.sec, msg.header.stamp.nanosec],
                      'elapsed': time.monotonic() - start}))
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
