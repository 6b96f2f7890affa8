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
The ``/tf_static`` broadcaster of dh_pose_publisher and camera_projector.

Transforms that do not change are sent as tf2_ros' ``StaticTransformBroadcaster`` sends them:
on ``/tf_static`` with its QoS (depth 1, keep last, reliable, transient local), so a listener
that starts later still receives them. All static transforms of a node go in one
``TFMessage`` (a depth-1 transient-local writer keeps only its last message), stamped with the
time of publication, and the message is sent again only when its content changes.
"""

from geometry_msgs.msg import TransformStamped
from pose_tools.nodes.qos import PUBLISHER_EVENTS
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Header
from tf2_msgs.msg import TFMessage

#: tf2_ros' StaticBroadcasterQoS (rclcpp) and the default of its Python broadcaster.
STATIC_QOS = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                        reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.TRANSIENT_LOCAL)
STATIC_TOPIC = '/tf_static'


class StaticBroadcaster:
    """Publish a node's static transforms on /tf_static in one message, when they change."""

    def __init__(self, node):
        self._node = node
        self._sent = None
        self.publisher = node.create_publisher(TFMessage, STATIC_TOPIC, STATIC_QOS,
                                               event_callbacks=PUBLISHER_EVENTS)

    def update(self, transforms, enabled=True):
        """
        Publish ``transforms`` unless they are what was sent last; return whether it published.

        ``transforms`` lists ``(parent frame, child frame, geometry_msgs/Transform)``, the
        pose of the child in the parent. When disabled nothing is sent (what was sent stays
        with the transient-local writer) and the next enabled update publishes again.
        """
        if not enabled:
            self._sent = None
            return False
        content = [(parent, child, transform) for parent, child, transform in transforms]
        if content == self._sent:
            return False
        stamp = self._node.get_clock().now().to_msg()
        self.publisher.publish(TFMessage(transforms=[
            TransformStamped(header=Header(stamp=stamp, frame_id=parent), child_frame_id=child,
                             transform=transform) for parent, child, transform in content]))
        self._sent = content
        return True
