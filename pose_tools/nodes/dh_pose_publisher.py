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
Node ``dh_pose_publisher``: Denavit-Hartenberg forward kinematics from joint states.

Subscribes ``joint_states`` and publishes ``end_effector_pose``, ``link_poses``,
``robot_markers``, ``/diagnostics`` and (when tf2_msgs is installed) the moving hops of the
TF chain on ``/tf``, the fixed links and the tool on ``/tf_static``; serves ``compute_fk``
and ``compute_ik`` (module ``inverse_kinematics``, solved on a worker thread).
The DH table comes from a preset (``robot_model``) whose values fill the table parameters, or
from the parameters themselves.
"""

import math
import time

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Point, Pose, PoseArray, PoseStamped, TransformStamped
import numpy as np
from pose_tools import core
from pose_tools.nodes import inverse_kinematics as ik
from pose_tools.nodes.common import (brief, brief_list, create_service, create_worker_service,
                                     DiagnosticsTimer, guard_parameters, Health, PUBLISHER_EVENTS,
                                     run_node, SequenceGaps, Worker)
from pose_tools.nodes.limits import (check_distinct_frames, check_frame_name,
                                     check_parameter_sizes, declare_limits, LIMIT_RANGE,
                                     limit_values, SizeCheck)
from pose_tools.nodes.serialized import SerializedMessage
from pose_tools.nodes.static_tf import StaticBroadcaster, TFMessage
from pose_tools.ros_conversions import (fill_pose_msg, pose_msgs_from_matrices,
                                        quaternions_translations, row_major,
                                        transform_msgs_from_matrices)
from pose_tools_interfaces.srv import ComputeForwardKinematics, ComputeInverseKinematics
from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.event_handler import SubscriptionEventCallbacks
import rclpy.node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.qos_overriding_options import QoSOverridingOptions
from sensor_msgs.msg import JointState
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

# joint_states queue: these machines stall for 5-90 ms a few times a second; 100 messages
# hold a 1 kHz publisher through a 90 ms stall (override with qos_overrides.<topic>.depth).
# With the default limits a message the node accepts has at most 1000 names of 256
# characters (about 290 kB), so a flood of the largest accepted messages holds at most
# about 30 MB in the queue.
JOINT_STATES_DEPTH = 100
# Defaults of the limits: a compute_fk request of 100,000 joint names is answered in about
# 0.2 s here; a table of 1000 links is applied in about 0.2 s and evaluated in about 8 ms per
# joint state.
DEFAULT_MAX_ITEMS = 100_000
DEFAULT_MAX_LINKS = 1000
# FINITE_BY_RANGES: poses need no finite check. The core refuses joint values and DH lengths
# outside their ranges (core/ranges.py: 1e6 rad, 1e4 m), so a chain of any number of links
# moves a frame by at most 2e4 m per link, far below overflow.
TABLE_PARAMETERS = core.PARAMETER_KEYS
# The core's names of fields that are parameters under another name here.
_PARAMETER_OF_FIELD = {'convention': 'dh_convention', 'name': 'robot_model'}
_TYPES = {
    'dh_convention': Parameter.Type.STRING,
    'joint_names': Parameter.Type.STRING_ARRAY,
    'joint_types': Parameter.Type.STRING_ARRAY,
}
_DESCRIPTIONS = {
    'robot_model': 'DH preset whose table fills the table parameters (read-only), one of '
                   f'{", ".join(core.preset_names())}; empty: give the table parameters.',
    'dh_convention': 'standard: A = Rz(theta) Tz(d) Tx(a) Rx(alpha); modified (Craig): '
                     'A = Rx(alpha) Tx(a) Rz(theta) Tz(d).',
    'joint_names': 'One name per movable joint, matched against joint_states by name.',
    'joint_types': 'One per link: revolute, prismatic or fixed.',
    'a': f'Link lengths a_i (m, |a| <= {core.MAX_LENGTH:g}), one per link.',
    'alpha': f'Link twists alpha_i (rad, |alpha| <= {core.MAX_DH_ANGLE:.4f}), one per link.',
    'd': f'Link offsets d_i (m, |d| <= {core.MAX_LENGTH:g}), one per link; a prismatic joint '
         'adds its position.',
    'theta': f'Joint angle offsets theta_i (rad, |theta| <= {core.MAX_DH_ANGLE:.4f}), one per '
             'link; a revolute joint adds its position (joint values: revolute |q| <= '
             f'{core.MAX_JOINT_ANGLE:g} rad, prismatic |q| <= {core.MAX_LENGTH:g} m).',
    'base_transform': 'Pose of the DH base frame in base_frame: x y z qx qy qz qw '
                      f'(|x|, |y|, |z| <= {core.MAX_LENGTH:g} m).',
    'tool_transform': 'Pose of the end effector in the last DH frame: x y z qx qy qz qw '
                      f'(|x|, |y|, |z| <= {core.MAX_LENGTH:g} m).',
    'lower_limits': 'Lower joint limits, one per movable joint (rad or m); empty: none.',
    'upper_limits': 'Upper joint limits, one per movable joint (rad or m); empty: none.',
    'base_frame': 'frame_id of every published pose (a frame name: non-empty, no whitespace, '
                  'no leading "/", at most 256 characters, distinct from the other frames).',
    'end_effector_frame': 'TF child frame of the end effector (a frame name, distinct).',
    'link_frame_prefix': 'TF frames of the links are <prefix>1 ... <prefix>n (frame names, '
                         'distinct from base_frame and end_effector_frame).',
    'publish_link_poses': 'Publish link_poses (geometry_msgs/PoseArray).',
    'publish_markers': 'Publish robot_markers (visualization_msgs/MarkerArray) for RViz.',
    'publish_tf': 'Broadcast base_frame -> links -> end effector: the moving links on /tf, '
                  'the fixed links and the tool on /tf_static (needs tf2_msgs).',
    'markers_max_rate': 'Highest rate of robot_markers (Hz); joint states come faster.',
    'stale_timeout': 'A joint not updated for this long (s) is reported stale.',
    'max_links': 'Most links of the DH table, and most names in one joint_states message.',
    **ik.DESCRIPTIONS,
}
# Unknown joint names kept for the diagnostics (the first ones seen).
MAX_UNKNOWN_NAMES = 32
_DYNAMIC = ('base_frame', 'end_effector_frame', 'link_frame_prefix', 'publish_link_poses',
            'publish_markers', 'publish_tf', 'markers_max_rate', 'stale_timeout',
            'max_links') + tuple(ik.DEFAULTS)
_DEFAULTS = {'base_frame': 'base_link', 'end_effector_frame': 'tool0',
             'link_frame_prefix': 'dh_link', 'publish_link_poses': True,
             'publish_markers': True, 'publish_tf': True, 'markers_max_rate': 20.0,
             'stale_timeout': 1.0, 'max_links': DEFAULT_MAX_LINKS, **ik.DEFAULTS}
#: Highest markers_max_rate and stale_timeout (Hz, s).
MAX_RATE, MAX_TIMEOUT = 1000.0, 3600.0
#: The ranges rclpy enforces (the descriptors); Config checks them too, and the rest.
_RANGES = {'max_links': {'integer_range': [LIMIT_RANGE]}, **{
    name: ({'integer_range': [IntegerRange(from_value=low, to_value=high, step=1)]}
           if isinstance(ik.DEFAULTS[name], int) else
           {'floating_point_range': [FloatingPointRange(from_value=low, to_value=high)]})
    for name, (low, high) in ik.RANGES.items()}}


def parameter_error(err):
    """Return a core InputError about the parameter that holds its field."""
    return err.renamed(_PARAMETER_OF_FIELD.get(err.field, err.field))


def check_settings(values):
    """Raise InputError naming the first non-table parameter of ``values`` that is invalid."""
    for name, high in (('markers_max_rate', MAX_RATE), ('stale_timeout', MAX_TIMEOUT)):
        if not (math.isfinite(values[name]) and 0 < values[name] <= high):
            raise core.InputError(name, f': must be in (0, {high:g}], got {values[name]}')
    for name in ('base_frame', 'end_effector_frame'):
        check_frame_name(values[name], name)
    ik.check_settings(values)


def check_table_size(values):
    """Raise InputError when the table has more links than max_links (before building it)."""
    links = max(len(values[name]) for name in ('a', 'alpha', 'd', 'theta', 'joint_types'))
    if links > values['max_links']:
        raise core.InputError('a', f': {links} links exceed the limit of {values["max_links"]} '
                                   '(parameter max_links raises it)')


def check_frames(values, n_links, joint_names):
    """
    Raise InputError unless every TF frame and joint name of the configuration is usable.

    The frames are base_frame, <link_frame_prefix>1 ... <prefix>n and end_effector_frame; they
    must be distinct so that /tf never loops. Linear in the number of links.
    """
    prefix = values['link_frame_prefix']
    check_frame_name(f'{prefix}{n_links}', 'link_frame_prefix')
    for name in ('base_frame', 'end_effector_frame'):
        rest = values[name][len(prefix):] if values[name].startswith(prefix) else ''
        if rest.isdigit() and rest[0] != '0' and int(rest) <= n_links:
            raise core.InputError(name, f': {values[name]!r} is also the frame of link {rest} '
                                  '(link_frame_prefix); the frames of a node must be distinct '
                                  '(a TF tree cannot loop)')
    check_distinct_frames([(name, values[name]) for name in ('base_frame', 'end_effector_frame')])
    for index, name in enumerate(joint_names):
        if len(name) > MAX_JOINT_NAME or any(c.isspace() for c in name):
            raise core.InputError('joint_names', f'[{index}]: {brief(name, 40)!r} is not a '
                                  f'joint name (at most {MAX_JOINT_NAME} characters, no '
                                  'whitespace)')


#: Longest joint name (characters).
MAX_JOINT_NAME = 256
#: The parameters ``Config`` validates (max_items and max_string_length have their ranges).
_VALIDATED = frozenset(('robot_model',) + TABLE_PARAMETERS + _DYNAMIC)


class Config:
    """
    The validated configuration the node works with (replaced whole on every change).

    The one validation of the parameters: at start-up, at run time and for every change.
    """

    def __init__(self, values):
        try:
            check_settings(values)
            check_table_size(values)
            table = {key: values[key] for key in TABLE_PARAMETERS}
            self.chain = core.chain_from_parameters(table)
            self.joint_names = list(self.chain.joint_names)
            check_frames(values, self.chain.n_links, self.joint_names)
        except core.InputError as err:
            raise parameter_error(err) from None
        self.values = dict(values)


def frame_names(values, n_frames):
    """Return the TF frames of a chain of ``n_frames`` hops: base, links, end effector."""
    return ([values['base_frame']]
            + [f'{values["link_frame_prefix"]}{i}' for i in range(1, n_frames)]
            + [values['end_effector_frame']])


def moving_hops(chain):
    """
    Return the hops of the TF chain that move with q (the others are static).

    Hop k is frame k+1 in frame k (``base_frame`` is frame 0, the end effector frame n+1):
    link k+1's transform, with the base transform in hop 0; it moves iff link k+1 is a joint.
    The last hop, the tool transform, never moves.
    """
    return chain.joint_link_indices


def static_hops(chain, hops):
    """
    Return the (len(hops), 4, 4) transforms of hops of a chain that do not move (fixed links).

    Each is the forward kinematics of a one-link chain of its own DH row (the core's formula,
    with the base transform for hop 0), and the last hop is the tool transform: not taken
    from the frames in the base frame, so a value depends on nothing else of the table and
    is as exact as its row.
    """
    matrices = np.empty((len(hops), 4, 4))
    for index, k in enumerate(hops):
        if k == chain.n_links:
            matrices[index] = chain.tool_transform
            continue
        row = {name: [float(getattr(chain, name)[k])] for name in ('a', 'alpha', 'd', 'theta')}
        link = core.DHChain(**row, joint_types=['fixed'], convention=chain.convention,
                            base_transform=chain.base_transform if k == 0 else None)
        matrices[index] = link.forward_kinematics(np.zeros(0))
    return matrices


class Outputs:
    """The messages published for every joint state, serialized once per configuration."""

    def __init__(self, values, n_frames, moving=None):
        """Build the messages; ``moving`` lists the hops on /tf (None: all ``n_frames``)."""
        base = values['base_frame']
        self.header = Header(frame_id=base)
        pose = PoseStamped(header=Header(frame_id=base))
        self.pose = SerializedMessage(pose, [pose.header.stamp], [pose.pose])
        links = PoseArray(header=Header(frame_id=base), poses=[Pose() for _ in range(n_frames)])
        self.links = SerializedMessage(links, [links.header.stamp], links.poses)
        names = frame_names(values, n_frames)
        self.moving = np.arange(n_frames) if moving is None else np.asarray(moving, np.intp)
        self.tf = None
        if TFMessage is not None and len(self.moving):
            tf = TFMessage(transforms=[
                TransformStamped(header=Header(frame_id=names[k]), child_frame_id=names[k + 1])
                for k in self.moving.tolist()])
            self.tf = SerializedMessage(tf, [t.header.stamp for t in tf.transforms],
                                        [t.transform for t in tf.transforms])


def relative_frames(frames, hops=None):
    """
    Return each of ``frames`` relative to the one before it (the first relative to the base).

    ``frames`` (n, 4, 4) are poses in the base frame; frame i relative to frame i-1 is what
    TF wants: ``[[Rp^T R, Rp^T (t - tp)], [0, 0, 0, 1]]``, the rigid inverse of the parent
    times the child (``core.invert_transform``), without its validation: the chain builds
    rigid frames. ``hops`` (indices into ``frames``) picks the frames returned; None: all.
    """
    hops = np.arange(len(frames)) if hops is None else np.asarray(hops, np.intp)
    rotations, translations = frames[hops, :3, :3], frames[hops, :3, 3]
    parents = np.concatenate([np.eye(4)[np.newaxis], frames])[hops]
    parent_rotations, parent_translations = parents[:, :3, :3], parents[:, :3, 3]
    relative = np.zeros((len(hops), 4, 4))
    transposed = parent_rotations.transpose(0, 2, 1)
    relative[:, :3, :3] = transposed @ rotations
    relative[:, :3, 3] = (transposed @ (translations - parent_translations)[:, :, np.newaxis])[
        :, :, 0]
    relative[:, 3, 3] = 1.0
    return relative


def stamp_is_zero(stamp):
    """Return whether a builtin_interfaces/Time is zero (unset)."""
    return stamp.sec == 0 and stamp.nanosec == 0


class DHPosePublisher(rclpy.node.Node):
    """DH forward kinematics from joint states to poses, markers, TF and diagnostics."""

    def __init__(self):
        super().__init__('dh_pose_publisher')
        self.health = Health(self)
        self._starting = True
        self._candidate = None
        guard_parameters(self, self.health, self._check_parameters, self._apply_parameters)
        self._declare_parameters()
        self.config = Config(self._parameter_values())
        self._starting = False
        self._reset_joint_state()
        self._stats = {'received': 0, 'published': 0, 'dropped': 0,
                       'without_configured_joints': 0, 'middleware_lost': 0}
        self._gaps = SequenceGaps(lambda: self.count_publishers('joint_states'))
        self._rate_mark = (time.monotonic(), 0)
        self._last_drop_reason = ''
        self._last_marker_time = 0.0
        self._state_check = SizeCheck(JointState)

        # No QoS-event handlers on the publishers (see PUBLISHER_EVENTS).
        self.pose_pub = self.create_publisher(PoseStamped, 'end_effector_pose', 10,
                                              event_callbacks=PUBLISHER_EVENTS)
        self.links_pub = self.create_publisher(PoseArray, 'link_poses', 10,
                                               event_callbacks=PUBLISHER_EVENTS)
        self.markers_pub = self.create_publisher(MarkerArray, 'robot_markers', 10,
                                                 event_callbacks=PUBLISHER_EVENTS)
        self.tf_pub = None
        if TFMessage is not None:
            self.tf_pub = self.create_publisher(TFMessage, '/tf', QoSProfile(depth=100),
                                                event_callbacks=PUBLISHER_EVENTS)
        self.static_tf = StaticBroadcaster(self)
        self._publish_static_tf()
        self.create_subscription(
            JointState, 'joint_states',
            self.health.guard('joint_states', self._on_joint_state),
            QoSProfile(depth=JOINT_STATES_DEPTH),
            qos_overriding_options=QoSOverridingOptions.with_default_policies(),
            event_callbacks=SubscriptionEventCallbacks(message_lost=self.health.guard(
                'message lost event', self._on_message_lost)))
        create_service(self, ComputeForwardKinematics, 'compute_fk', self._compute_fk,
                       self.health, SizeCheck(ComputeForwardKinematics.Request))
        create_worker_service(self, ComputeInverseKinematics, 'compute_ik', lambda _: ik.bound(
            self.config, self._joints, self.get_clock().now().to_msg()), self.health,
            Worker('compute_ik'), SizeCheck(ComputeInverseKinematics.Request))
        self.diagnostics = DiagnosticsTimer(self, self.health, self._diagnostic_status)
        self.get_logger().info(
            f'dh_pose_publisher ready: {self.config.values["robot_model"] or "custom"} '
            f'({self.config.chain.convention} DH, {self.config.chain.n_joints} joints: '
            f'{", ".join(self.config.joint_names)})')

    # -- parameters ---------------------------------------------------------------------

    def _declare_parameters(self):
        robot_model = self.declare_parameter(
            'robot_model', core.DEFAULT_DH_PRESET,
            ParameterDescriptor(description=_DESCRIPTIONS['robot_model'], read_only=True)).value
        try:
            preset = core.load_preset(robot_model) if robot_model else {}
        except core.InputError as err:
            raise parameter_error(err) from None
        for name in TABLE_PARAMETERS:
            default = preset.get(name)
            if default is None and name == 'dh_convention':
                default = 'standard'
            if default is None or (isinstance(default, list) and not default):
                default = _TYPES.get(name, Parameter.Type.DOUBLE_ARRAY)
            self.declare_parameter(name, default,
                                   ParameterDescriptor(description=_DESCRIPTIONS[name]))
        for name in _DYNAMIC:
            self.declare_parameter(name, _DEFAULTS[name], ParameterDescriptor(
                description=_DESCRIPTIONS[name], **_RANGES.get(name, {})))
        declare_limits(self, DEFAULT_MAX_ITEMS)

    def _parameter_values(self, changes=()):
        values = {}
        for name in ('robot_model',) + TABLE_PARAMETERS + _DYNAMIC:
            parameter = self.get_parameter_or(name, Parameter(name, Parameter.Type.NOT_SET))
            values[name] = parameter.value
        for parameter in changes:
            if parameter.name in values:
                values[parameter.name] = parameter.value
        for name in TABLE_PARAMETERS:
            if values[name] is None:
                values[name] = [] if name != 'dh_convention' else 'standard'
            elif not isinstance(values[name], str):
                values[name] = list(values[name])
        return values

    def _check_parameters(self, parameters):
        """
        Accept a change when the whole configuration it makes is valid (``Config``).

        While declaring, single parameters pass: the constructor then checks the complete
        start-up configuration with the same ``Config``, so start-up and run time apply the
        same rules. The checked configuration is kept for ``_apply_parameters``.
        """
        if self._starting or not any(p.name in _VALIDATED for p in parameters):
            return SetParametersResult(successful=True)
        try:
            check_parameter_sizes(self, parameters)
            self._candidate = Config(self._parameter_values(parameters))
        except ValueError as err:
            reason = brief(err, 1000)
            self.get_logger().warning(f'rejected parameter update: {brief(reason)}')
            return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)

    def _apply_parameters(self, parameters):
        if self._starting or not any(p.name in _VALIDATED for p in parameters):
            return
        candidate, self._candidate = self._candidate, None
        values = self._parameter_values()
        self.config = candidate if candidate is not None and candidate.values == values \
            else Config(values)
        if any(p.name in TABLE_PARAMETERS for p in parameters):
            self._reset_joint_state()
        else:
            self._out = self._outputs()
        self._publish_static_tf()
        self.get_logger().info('parameters updated: ' + brief(
            ', '.join(p.name for p in parameters)))

    def _outputs(self):
        chain = self.config.chain
        return Outputs(self.config.values, chain.n_links + 1, moving_hops(chain))

    def _publish_static_tf(self):
        """Send the hops that do not move on /tf_static (again only when they changed)."""
        values, chain = self.config.values, self.config.chain
        hops = np.setdiff1d(np.arange(chain.n_links + 1), moving_hops(chain)).tolist()
        names = frame_names(values, chain.n_links + 1)
        self.static_tf.update(
            [(names[k], names[k + 1], transform) for k, transform in
             zip(hops, transform_msgs_from_matrices(static_hops(chain, hops)))],
            enabled=values['publish_tf'])

    def _reset_joint_state(self):
        self._out = self._outputs()
        self._joints = core.JointStateMerger(self.config.joint_names, MAX_UNKNOWN_NAMES)

    # -- joint states -------------------------------------------------------------------

    def _drop(self, reason):
        self._stats['dropped'] += 1
        self._last_drop_reason = brief(reason)
        self.get_logger().warning(f'dropped joint_states message: {brief(reason)}',
                                  throttle_duration_sec=2.0)

    def _on_message_lost(self, info):
        self._stats['middleware_lost'] = info.total_count

    def _on_joint_state(self, msg, info):
        self._stats['received'] += 1
        self._gaps.update(info)
        now = time.monotonic()
        try:
            self._state_check.check(msg, self.config.values['max_links'],
                                    limit_values(self)[1])
            complete = self._joints.update(msg.name, msg.position, now)
        except core.InputError as err:
            if err.field == 'name' and self._joints.matched == 0:
                self._stats['without_configured_joints'] += 1
            return self._drop(str(err))
        if complete:
            try:  # finite poses: see FINITE_BY_RANGES
                frames = self._frames(self._joints.positions)
            except core.InputError as err:
                self._joints.revert()
                return self._drop(str(err.renamed('position')))
            self._publish_state(frames, msg.header.stamp, now)

    def _wants_links(self, now):
        values = self.config.values
        return (values['publish_link_poses'] or (values['publish_tf'] and self._out.tf is not None)
                or self._markers_due(now))

    def _markers_due(self, now):
        values = self.config.values
        return values['publish_markers'] and \
            now - self._last_marker_time >= 1.0 / values['markers_max_rate']

    def _frames(self, q):
        """Return the link frames and end effector, or just the end effector when that is all."""
        if self._wants_links(time.monotonic()):
            return self.config.chain.link_transforms(q)
        return self.config.chain.forward_kinematics(q)[np.newaxis]

    def _publish_state(self, frames, stamp, now):
        """Publish the outputs of one joint state, rewriting the messages of ``self._out``."""
        values, out = self.config.values, self._out
        # The end-effector pose goes out first: the other outputs must not delay it.
        (quaternion,), (translation,) = quaternions_translations(frames[-1:])
        out.pose.set_stamps(stamp)
        out.pose.set_pose(0, quaternion, translation)
        self.pose_pub.publish(out.pose.data())
        self._stats['published'] += 1
        if len(frames) == 1:
            return
        if values['publish_link_poses']:
            out.links.set_stamps(stamp)
            quaternions, translations = quaternions_translations(frames[:-1])
            for index, (q, t) in enumerate(zip(quaternions + [quaternion],
                                               translations + [translation])):
                out.links.set_pose(index, q, t)
            self.links_pub.publish(out.links.data())
        if values['publish_tf'] and out.tf is not None:
            out.tf.set_stamps(stamp)
            for index, (q, t) in enumerate(zip(*quaternions_translations(
                    relative_frames(frames, out.moving)))):
                out.tf.set_pose(index, q, t)
            self.tf_pub.publish(out.tf.data())
        if self._markers_due(now):
            self._last_marker_time = now
            out.header.stamp = stamp
            self.markers_pub.publish(robot_markers(out.header, frames,
                                                   self.get_fully_qualified_name()))

    # -- compute_fk ---------------------------------------------------------------------

    def _joint_vector(self, joint_state):
        """Return (q, unknown names) for a compute_fk request; InputError names the field."""
        try:
            return core.configuration_from_joint_state(self.config.joint_names, joint_state.name,
                                                       joint_state.position)
        except core.InputError as err:
            raise err.renamed(f'joint_state.{err.field}') from None

    def _compute_fk(self, request, response):
        config = self.config
        chain = config.chain
        q, unknown = self._joint_vector(request.joint_state)
        try:  # finite poses: see FINITE_BY_RANGES
            frames = chain.link_transforms(q) if request.include_link_poses else \
                chain.forward_kinematics(q)[np.newaxis]
        except core.InputError as err:  # the core's q is the request's positions
            raise err.renamed('joint_state.position') if err.field == 'q' else err from None
        matrix = frames[-1].ravel().tolist()
        # The response's own messages are filled (by name): no message built for one pose.
        header = response.end_effector_pose.header
        stamp = request.joint_state.header.stamp
        if stamp_is_zero(stamp):  # now, written into the response's own stamp
            header.stamp.sec, header.stamp.nanosec = self.get_clock().now().seconds_nanoseconds()
        else:
            header.stamp = stamp
        header.frame_id = config.values['base_frame']
        fill_pose_msg(response.end_effector_pose.pose, frames[-1])
        response.matrix = matrix
        if request.include_link_poses:
            response.link_poses = [PoseStamped(header=header, pose=link)
                                   for link in pose_msgs_from_matrices(frames)]
        if request.include_jacobian:
            response.jacobian = row_major(chain.jacobian(q))
        response.joint_names = config.joint_names
        response.out_of_limits = limits = chain.out_of_limits(q).tolist()
        notes = []
        if any(limits):
            notes.append('out of limits: ' + ', '.join(
                name for name, bad in zip(config.joint_names, limits) if bad))
        if unknown:
            notes.append('ignored unknown joint(s): ' + brief_list(unknown))
        response.message = '; '.join(notes) if notes else 'ok'

    # -- diagnostics --------------------------------------------------------------------

    def _diagnostic_status(self):
        now = time.monotonic()
        mark_time, mark_count = self._rate_mark
        rate = (self._stats['received'] - mark_count) / max(now - mark_time, 1e-9)
        self._rate_mark = (now, self._stats['received'])
        config, joints = self.config, self._joints
        names = config.joint_names
        missing = joints.missing()
        stale = joints.stale(now, config.values['stale_timeout'])
        limits = np.zeros(len(names), dtype=bool)
        if joints.complete:
            limits = config.chain.out_of_limits(joints.positions)
        out = [n for n, bad in zip(names, limits) if bad]
        level, problems = DiagnosticStatus.OK, []
        if missing:
            level = DiagnosticStatus.WARN
            problems.append('missing joints')
        if stale:
            level = DiagnosticStatus.WARN
            problems.append('stale joints')
        if out:
            level = DiagnosticStatus.WARN
            problems.append('joints out of limits')
        if joints.unknown:
            problems.append('unknown joints ignored')
        if self._gaps.lost:
            problems.append('joint states lost before the callback')
        stats = self._stats
        status = self.health.status(
            'joint states', ', '.join(problems) if problems else 'ok',
            ('input_rate_hz', f'{rate:.1f}'),
            ('received', stats['received']),
            ('published', stats['published']),
            ('dropped', stats['dropped']),
            ('without_configured_joints', stats['without_configured_joints']),
            ('lost_before_callback', self._gaps.lost),
            ('middleware_message_lost', stats['middleware_lost']),
            ('last_drop_reason', self._last_drop_reason),
            ('unknown_joints', brief_list(joints.unknown)),
            ('missing_joints', brief_list(missing)),
            ('stale_joints', brief_list(stale)),
            ('out_of_limits_joints', brief_list(out)), level=level)
        status.hardware_id = brief(config.values['robot_model'] or 'custom DH chain', 64)
        return status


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


def main(args=None):
    """Run the ``dh_pose_publisher`` node."""
    run_node(DHPosePublisher, args)


if __name__ == '__main__':
    main()
