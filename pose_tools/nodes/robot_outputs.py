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
The outputs of ``dh_pose_publisher`` for every joint state: poses, link poses, /tf, markers.

The messages are serialized once per robot and configuration (``Outputs``) and rewritten in
place for every joint state (``serialized``; the read-only parameter ``serialize_outputs``
turns that off). The end-effector pose goes out first; the
other outputs follow it. ``/tf_static`` and ``robot_description`` change with the
configuration only (the node sends them).
"""

from geometry_msgs.msg import Point, Pose, PoseArray, PoseStamped, TransformStamped
import numpy as np
from pose_tools.nodes.qos import PUBLISHER_EVENTS
from pose_tools.nodes.robot_frames import frame_names
from pose_tools.nodes.serialized import SerializedMessage
from pose_tools.ros_conversions import quaternions_translations
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.qos import QoSProfile
from std_msgs.msg import ColorRGBA, Header
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

#: Subsets of a URDF tree's /tf message kept serialized (joints without values yet).
MAX_PARTIAL_MESSAGES = 8


SERIALIZE_DESCRIPTION = ('Publish end_effector_pose, link_poses and /tf as CDR bytes '
                         'serialized once and rewritten in place (3-6 us a message); false: '
                         'as messages converted field by field (8-60 us).')


def _tf_message(pairs, serialize=True):
    """Return the SerializedMessage of a TFMessage of ``pairs`` (parent, child), or None."""
    if not pairs:
        return None
    tf = TFMessage(transforms=[
        TransformStamped(header=Header(frame_id=parent), child_frame_id=child)
        for parent, child in pairs])
    return SerializedMessage(tf, [t.header.stamp for t in tf.transforms],
                             [t.transform for t in tf.transforms], serialize)


class Outputs:
    """The messages published for every joint state, serialized once per configuration."""

    def __init__(self, values, n_frames, moving=None, pairs=None, serialize=True):
        """
        Build the messages of a chain of ``n_frames`` link poses (the last: end effector).

        ``values`` gives ``base_frame`` (the poses' frame_id) and, for the DH hops,
        ``link_frame_prefix`` and ``end_effector_frame``: ``moving`` lists the hops on /tf
        (None: all ``n_frames``). ``pairs`` gives the (parent, child) of /tf instead.
        ``serialize=False``: the messages are filled and published as they are.
        """
        base = values['base_frame']
        self.header = Header(frame_id=base)
        pose = PoseStamped(header=Header(frame_id=base))
        self.serialize = serialize
        self.pose = SerializedMessage(pose, [pose.header.stamp], [pose.pose], serialize)
        links = PoseArray(header=Header(frame_id=base), poses=[Pose() for _ in range(n_frames)])
        self.links = SerializedMessage(links, [links.header.stamp], links.poses, serialize)
        self.moving = np.arange(n_frames) if moving is None else np.asarray(moving, np.intp)
        if pairs is None:
            names = frame_names(values, n_frames)
            pairs = [(names[k], names[k + 1]) for k in self.moving.tolist()]
        self.pairs = list(pairs)
        self.tf = _tf_message(self.pairs, serialize)
        self._partial = {}

    @classmethod
    def of_robot(cls, robot, extras=False, serialize=True):
        """Return the Outputs of a Robot (``extras``: a DH robot's URDF leaves on /tf)."""
        return cls({'base_frame': robot.frame_id}, robot.n_poses,
                   pairs=robot.tf_pairs(extras), serialize=serialize)

    def partial_tf(self, has):
        """Return the /tf message of the transforms flagged in ``has`` (cached, bounded)."""
        key = has.tobytes()
        message = self._partial.get(key)
        if message is None:
            if len(self._partial) >= MAX_PARTIAL_MESSAGES:
                self._partial.clear()
            message = self._partial[key] = _tf_message(
                [pair for pair, flag in zip(self.pairs, has.tolist()) if flag], self.serialize)
        return message


def robot_markers(header, frames, namespace):
    """
    Return RViz markers of a chain: a line through the frame origins and RGB frame axes.

    ``frames`` are (n, 4, 4) poses in ``header.frame_id``, the base frame first implied at the
    origin; no URDF is needed to see the arm.
    """
    origins = [Point()] + [Point(x=float(f[0, 3]), y=float(f[1, 3]), z=float(f[2, 3]))
                           for f in frames]
    chain = Marker(header=header, ns=namespace, id=0, type=Marker.LINE_STRIP,
                   action=Marker.ADD, points=origins,
                   color=ColorRGBA(r=0.9, g=0.9, b=0.9, a=1.0))
    chain.scale.x = 0.01
    chain.pose.orientation.w = 1.0
    axes = Marker(header=header, ns=namespace, id=1, type=Marker.LINE_LIST, action=Marker.ADD)
    axes.scale.x = 0.005
    axes.pose.orientation.w = 1.0
    colours = (ColorRGBA(r=1.0, a=1.0), ColorRGBA(g=1.0, a=1.0), ColorRGBA(b=1.0, a=1.0))
    for frame in frames:
        origin = frame[:3, 3]
        for axis in range(3):
            tip = origin + 0.05 * frame[:3, axis]
            axes.points += [Point(x=float(origin[0]), y=float(origin[1]), z=float(origin[2])),
                            Point(x=float(tip[0]), y=float(tip[1]), z=float(tip[2]))]
            axes.colors += [colours[axis], colours[axis]]
    return MarkerArray(markers=[chain, axes])


class Publishers:
    """The publishers of the per-joint-state outputs and the messages of the current robot."""

    def __init__(self, node):
        self._node = node
        self.serialize = node.declare_parameter('serialize_outputs', True, ParameterDescriptor(
            description=SERIALIZE_DESCRIPTION, read_only=True)).value
        # No QoS-event handlers on the publishers (see PUBLISHER_EVENTS).
        self.pose_pub = node.create_publisher(PoseStamped, 'end_effector_pose', 10,
                                              event_callbacks=PUBLISHER_EVENTS)
        self.links_pub = node.create_publisher(PoseArray, 'link_poses', 10,
                                               event_callbacks=PUBLISHER_EVENTS)
        self.markers_pub = node.create_publisher(MarkerArray, 'robot_markers', 10,
                                                 event_callbacks=PUBLISHER_EVENTS)
        self.tf_pub = node.create_publisher(TFMessage, '/tf', QoSProfile(depth=100),
                                            event_callbacks=PUBLISHER_EVENTS)
        self.out = None
        self.extras = False
        self.published = 0
        self._last_marker_time = 0.0

    def reset(self, robot, extras=False):
        """Build the messages of ``robot`` (None: no robot, nothing to publish)."""
        self.extras = extras
        self.out = None if robot is None else Outputs.of_robot(robot, extras, self.serialize)

    def tf_on(self, values):
        """Tell whether /tf is published (publish_tf, and transforms to publish)."""
        return values['publish_tf'] and self.out.tf is not None

    def markers_due(self, values, now):
        """Tell whether the markers are due (publish_markers, markers_max_rate)."""
        return values['publish_markers'] and \
            now - self._last_marker_time >= 1.0 / values['markers_max_rate']

    def wants_links(self, values, robot, now):
        """Tell whether a joint state needs the link frames, not only the end effector."""
        return (values['publish_link_poses'] or (robot.needs_frames and self.tf_on(values))
                or self.markers_due(values, now))

    def publish(self, config, q, frames, tree, stamp, now):
        """
        Publish the outputs of one joint state, rewriting the messages of ``self.out``.

        ``frames`` are the chain's link frames (or the end effector alone when no output
        needs the others; None when the pose is not ready), ``q`` its configuration, and
        ``tree`` a URDF robot's (joint values, which have one) for /tf.
        """
        values, out = config.values, self.out
        if frames is not None:
            # The end-effector pose goes out first: the other outputs must not delay it.
            (quaternion,), (translation,) = quaternions_translations(frames[-1:])
            self.pose_pub.publish(out.pose.write(stamp, (quaternion,), (translation,)))
            self.published += 1
            if len(frames) > 1 and values['publish_link_poses']:
                quaternions, translations = quaternions_translations(frames[:-1])
                self.links_pub.publish(out.links.write(stamp, quaternions + [quaternion],
                                                       translations + [translation]))
        if self.tf_on(values):
            self._publish_tf(config.robot, q, frames, tree, stamp)
        if frames is not None and len(frames) > 1 and self.markers_due(values, now):
            self._last_marker_time = now
            out.header.stamp = stamp
            self.markers_pub.publish(robot_markers(out.header, frames,
                                                   self._node.get_fully_qualified_name()))

    def _publish_tf(self, robot, q, frames, tree, stamp):
        if robot.needs_frames:
            if frames is not None and len(frames) > 1:
                self.tf_pub.publish(self.out.tf.write(stamp,
                                                      *robot.tf_poses(q, frames, self.extras)))
            return
        values, has = tree
        if has is None:
            self.tf_pub.publish(self.out.tf.write(stamp, *robot.motions.poses(values)))
            return
        rows = np.flatnonzero(has)
        if len(rows):
            self.tf_pub.publish(self.out.partial_tf(has).write(
                stamp, *robot.motions.poses(values, rows)))
