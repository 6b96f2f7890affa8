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
Benchmark peer: the barest joint-state consumer, republishing each message as a pose.

It subscribes ``joint_states`` and publishes ``end_effector_pose`` with the same QoS as
dh_pose_publisher (depth 1000 in, reliable depth 10 out), copying the stamp and the first
position: the cost of receiving and publishing without any kinematics.
"""

from geometry_msgs.msg import PoseStamped
from peer_main import run
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState


def setup(node):
    publisher = node.create_publisher(PoseStamped, 'end_effector_pose', 10)

    def echo(msg):
        pose = PoseStamped()
        pose.header = msg.header
        pose.pose.position.x = msg.position[0] if msg.position else 0.0
        pose.pose.orientation.w = 1.0
        publisher.publish(pose)

    node.create_subscription(JointState, 'joint_states', echo, QoSProfile(depth=1000))


def main():
    run('bare_echo', setup)


if __name__ == '__main__':
    main()
