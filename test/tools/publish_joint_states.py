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
Publish a scripted sequence of sensor_msgs/JointState messages, then exit (a test process).

Usage: publish_joint_states.py PLAN.json TOPIC

PLAN.json holds {"wait_for_subscribers": 1, "messages": [{"name": [...], "position": [...],
"stamp": [sec, nanosec], "sleep": seconds}, ...], "linger": seconds}. Positions may be the
strings "nan" or "inf". The process waits until the topic has the given number of subscribers,
publishes every message in order (pausing after each as told: the pace is part of the plan),
waits until every subscriber has acknowledged every message, stays ``linger`` seconds more
(default 0.5) and exits 0. It exits 3 if no subscriber appears within 20 s, 4 if the messages
are not acknowledged within 30 s.

The linger is the one wait on no condition: an acknowledged message is in the subscriber's
queue, not yet taken by its callback, and Fast DDS drops the untaken messages of a writer that
goes away; when the callback has taken them cannot be seen from this process.
"""

import json
import sys
import time

from rclpy.duration import Duration
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState
import tool_node


def main(node):
    with open(sys.argv[1]) as stream:
        plan = json.load(stream)
    topic = sys.argv[2]
    publisher = node.create_publisher(JointState, topic, QoSProfile(depth=1000))
    if not tool_node.wait_for_subscribers(node, publisher, plan.get('wait_for_subscribers', 1)):
        return tool_node.NO_SUBSCRIBER
    for item in plan['messages']:
        msg = JointState()
        msg.header.stamp.sec, msg.header.stamp.nanosec = item.get('stamp', [0, 0])
        msg.name = list(item['name'])
        msg.position = [float(v) for v in item['position']]
        publisher.publish(msg)
        if item.get('sleep'):
            time.sleep(item['sleep'])
    if not publisher.wait_for_all_acked(Duration(seconds=tool_node.ACK_TIMEOUT)):
        print(f'messages not acknowledged within {tool_node.ACK_TIMEOUT} s', flush=True)
        return tool_node.NOT_ACKNOWLEDGED
    time.sleep(plan.get('linger', 0.5))
    return 0


if __name__ == '__main__':
    tool_node.run('joint_state_script', main)
