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
Node ``dh_pose_publisher``: forward kinematics from joint states, for DH or URDF robots.

Subscribes ``joint_states`` and publishes ``end_effector_pose``, ``link_poses``,
``robot_markers``, ``/diagnostics`` and (when tf2_msgs is installed) ``/tf`` and
``/tf_static``; serves ``compute_fk`` and ``compute_ik`` (module ``inverse_kinematics``,
solved on a worker thread). The robot is a DH table (a preset, ``robot_model``, whose values
fill the table parameters, or the parameters themselves; its URDF goes out on
``robot_description``) or, with ``robot_model: urdf``, the URDF of ``robot_description``
(parameter or topic). The jobs live in their modules: ``robot_parameters`` (parameters and
``Config``), ``robot_frames`` (the robot and its TF), ``robot_outputs`` (the per-joint-state
messages), ``robot_description`` (the URDF source and publisher), ``robot_services``
(compute_fk, compute_ik, diagnostics); this module ties them to the node's callbacks.
"""

import os
import time

from pose_tools import core
from pose_tools.nodes.dds_profile import use_bundled_profile
from pose_tools.nodes.health import DiagnosticsTimer, Health
from pose_tools.nodes.limits import check_parameter_sizes, limit_values, SizeCheck
from pose_tools.nodes.parameter_guard import guard_parameters
from pose_tools.nodes.robot_description import (DescriptionPublisher, parse_description,
                                                subscribe, waiting_reason)
from pose_tools.nodes.robot_frames import (JointStates, moving_hops, relative_frames,
                                           static_hops)
from pose_tools.nodes.robot_outputs import Outputs, Publishers
from pose_tools.nodes.robot_parameters import (_DEFAULTS, Config, declare, is_urdf,
                                               parameter_values, TABLE_PARAMETERS, VALIDATED)
from pose_tools.nodes.robot_services import bind_ik, compute_fk, diagnostic_status
from pose_tools.nodes.running import run_node
from pose_tools.nodes.sequence_gaps import SequenceGaps
from pose_tools.nodes.services import create_service, create_worker_service, Worker
from pose_tools.nodes.static_tf import StaticBroadcaster
from pose_tools.nodes.text import brief
from pose_tools.ros_conversions import transform_msgs_from_matrices
from pose_tools_interfaces.srv import ComputeForwardKinematics, ComputeInverseKinematics
from rcl_interfaces.msg import SetParametersResult
from rclpy.event_handler import SubscriptionEventCallbacks
import rclpy.node
from rclpy.qos import QoSProfile
from rclpy.qos_overriding_options import QoSOverridingOptions
from sensor_msgs.msg import JointState

# Names of the modules of the node's jobs, kept importable from here (tests, the suite).
__all__ = ['DHPosePublisher', 'main', 'moving_hops', 'Outputs', 'relative_frames',
           'static_hops', '_DEFAULTS']
# joint_states queue: these machines stall for 5-90 ms a few times a second; 100 messages
# hold a 1 kHz publisher through a 90 ms stall (override with qos_overrides.<topic>.depth).
# With the default limits a message the node accepts has at most 1000 names of 256
# characters (about 290 kB), so a flood of the largest accepted messages holds at most
# about 30 MB in the queue.
JOINT_STATES_DEPTH = 100
# FINITE_BY_RANGES: poses need no finite check. The core refuses joint values and DH lengths
# outside their ranges (core/ranges.py: 1e6 rad, 1e4 m), so a chain of any number of links
# moves a frame by at most 2e4 m per link, far below overflow; a URDF tree's joint values
# are checked against the same ranges (robot_frames.JointMotions.check).
#: Unknown joint names kept for the diagnostics (the first ones seen).
MAX_UNKNOWN_NAMES = 32
#: How often a DH robot checks whether its URDF has readers (s): then its leaves go on TF.
LEAVES_CHECK_PERIOD = 1.0


class DHPosePublisher(rclpy.node.Node):
    """Forward kinematics from joint states to poses, markers, TF and diagnostics."""

    def __init__(self):
        super().__init__('dh_pose_publisher')
        self.health = Health(self)
        self._starting = True
        self._candidate = None
        self._topic_description = None   # the latest valid robot_description of the topic
        self.description_error = ''
        guard_parameters(self, self.health, self._check_parameters, self._apply_parameters)
        self.urdf = is_urdf(declare(self))
        self.config = Config(parameter_values(self))
        self._starting = False
        self.stats = {'received': 0, 'dropped': 0, 'without_configured_joints': 0,
                      'middleware_lost': 0}
        self.gaps = SequenceGaps(lambda: self.count_publishers('joint_states'))
        self.rate_mark = (time.monotonic(), 0)
        self.last_drop_reason = ''
        self._state_check = SizeCheck(JointState)
        self.outputs = Publishers(self)
        self.static_tf = StaticBroadcaster(self)
        self.description_pub = None if self.urdf else DescriptionPublisher(self)
        self._extras = False   # a DH robot's URDF leaves on TF (while the URDF has readers)
        self.joint_states = None
        self._robot_changed(reset=True)
        self._create_interfaces()
        self.diagnostics = DiagnosticsTimer(self, self.health, lambda: diagnostic_status(self))
        self.get_logger().info(f'dh_pose_publisher ready: {self._robot_text()}')

    def _create_interfaces(self):
        self.create_subscription(
            JointState, 'joint_states',
            self.health.guard('joint_states', self._on_joint_state),
            QoSProfile(depth=JOINT_STATES_DEPTH),
            qos_overriding_options=QoSOverridingOptions.with_default_policies(),
            event_callbacks=SubscriptionEventCallbacks(message_lost=self.health.guard(
                'message lost event', self._on_message_lost)))
        if self.urdf:
            subscribe(self, self.health.guard('robot_description', self._on_description))
        else:
            self.create_timer(LEAVES_CHECK_PERIOD,
                              self.health.guard('robot_description readers', self._check_leaves))
        create_service(self, ComputeForwardKinematics, 'compute_fk',
                       lambda request, response: compute_fk(self, request, response),
                       self.health, SizeCheck(ComputeForwardKinematics.Request))
        create_worker_service(self, ComputeInverseKinematics, 'compute_ik',
                              lambda _: bind_ik(self), self.health, Worker('compute_ik'),
                              SizeCheck(ComputeInverseKinematics.Request))

    def _robot_text(self):
        robot, values = self.config.robot, self.config.values
        if robot is None:
            return f'robot_model urdf, {waiting_reason(self)}'
        chain = robot.chain
        names = ', '.join(robot.joint_names)
        if robot.kind == 'dh':
            return (f'{values["robot_model"] or "custom"} ({chain.convention} DH, '
                    f'{chain.n_joints} joints: {names})')
        return (f'{robot.label} from the {self.config.description.summary()}; chain '
                f'{chain.base_frame} -> {chain.tip_frame} ({chain.n_joints} joints: {names})')

    # -- parameters ---------------------------------------------------------------------

    def _check_parameters(self, parameters):
        """
        Accept a change when the whole configuration it makes is valid (``Config``).

        While declaring, single parameters pass: the constructor then checks the complete
        start-up configuration with the same ``Config``, so start-up and run time apply the
        same rules. The checked configuration is kept for ``_apply_parameters``.
        """
        if self._starting or not any(p.name in VALIDATED for p in parameters):
            return SetParametersResult(successful=True)
        try:   # robot_description's size limit is max_description_bytes (in Config)
            check_parameter_sizes(self, [p for p in parameters
                                         if p.name != 'robot_description'])
            self._candidate = Config(parameter_values(self, parameters),
                                     self._topic_description, self.config)
        except ValueError as err:
            reason = brief(err, 1000)
            self.get_logger().warning(f'rejected parameter update: {brief(reason)}')
            if any(p.name == 'robot_description' for p in parameters):
                self._refused_description(reason)
            return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)

    def _apply_parameters(self, parameters):
        if self._starting or not any(p.name in VALIDATED for p in parameters):
            return
        candidate, self._candidate = self._candidate, None
        values = parameter_values(self)
        old = self.config
        self.config = candidate if candidate is not None and candidate.values == values \
            else Config(values, self._topic_description, old)
        new_description = self.config.description is not old.description
        self._robot_changed(reset=new_description or any(
            p.name in TABLE_PARAMETERS for p in parameters))
        if new_description:
            self._accepted_description()
        self.get_logger().info('parameters updated: ' + brief(
            ', '.join(p.name for p in parameters)))

    # -- the robot ----------------------------------------------------------------------

    def _robot_changed(self, reset):
        """Follow a new configuration: joint states (``reset``: start over), messages, TF."""
        robot = self.config.robot
        states = self.joint_states
        if robot is None:
            self.joint_states = None
        elif reset or states is None or states.robot.state_names != robot.state_names:
            self.joint_states = JointStates(robot, MAX_UNKNOWN_NAMES)
        else:
            states.retarget(robot)
        if self._extras and not (self.config.values['publish_robot_description']
                                 and self._leaves_readable(robot)):
            self._extras = False
        self.outputs.reset(robot, self._extras)
        self._publish_static_tf()
        self._publish_description()

    def _publish_static_tf(self):
        """Send the transforms that do not move on /tf_static (again only when they changed)."""
        robot = self.config.robot
        if robot is None:
            return
        static = robot.static_transforms(self._extras)
        messages = transform_msgs_from_matrices([T for _, _, T in static]) if static else []
        self.static_tf.update([(parent, child, transform) for (parent, child, _), transform in
                               zip(static, messages)],
                              enabled=self.config.values['publish_tf'])

    def _publish_description(self):
        """Publish a DH robot's URDF on robot_description (publish_robot_description)."""
        if self.description_pub is None:
            return
        enabled = self.config.values['publish_robot_description']
        text = None
        if enabled:
            try:
                text = self.config.robot.description()
            except core.InputError as err:   # a bug of the URDF writer: logged, not fatal
                self.get_logger().error(f'cannot write the URDF of the chain: {brief(err)}')
        self.description_pub.update(text, enabled)

    def _leaves_readable(self, robot):
        """Tell whether a DH robot's URDF leaves can be computed (else log why, once)."""
        try:
            robot.leaves()
        except core.InputError as err:   # a bug of the URDF writer or reader
            self.get_logger().error(f'cannot read the URDF of the chain: {brief(err)}',
                                    once=True)
            return False
        return True

    def _check_leaves(self):
        """Put a DH robot's URDF leaves on TF while its URDF has readers (RViz), else not."""
        wanted = bool(self.config.values['publish_robot_description']
                      and self.description_pub.subscribed())
        if wanted == self._extras or (wanted and not self._leaves_readable(self.config.robot)):
            return
        self._extras = wanted
        self.outputs.reset(self.config.robot, wanted)
        self._publish_static_tf()

    def _on_description(self, text):
        """Take a robot_description from the topic: a new robot, or refused with the reason."""
        current = self._topic_description
        if current is not None and current.text == text:
            return
        values = self.config.values
        try:
            description = parse_description(text, 'topic', values)
            if values['robot_description']:   # the parameter wins; the topic's is kept
                self._topic_description = description
                self.get_logger().info('robot_description on the topic kept for later: the '
                                       'parameter robot_description is set and wins')
                return
            config = Config(values, description, self.config)
        except core.InputError as err:
            self._refused_description(f'robot_description (topic) refused: {err}', log=True)
            return
        self._topic_description = description
        self.config = config
        self._robot_changed(reset=True)
        self._accepted_description()

    def _refused_description(self, reason, log=False):
        self.description_error = brief(reason, 1000)
        self.health.count('rejected_descriptions', reason)
        if log:
            self.get_logger().warning(f'{brief(reason)}; the robot stays as it was',
                                      throttle_duration_sec=1.0)

    def _accepted_description(self):
        self.description_error = ''
        self.get_logger().info(f'new robot: {self._robot_text()}')

    # -- joint states -------------------------------------------------------------------

    def _drop(self, reason):
        self.stats['dropped'] += 1
        self.last_drop_reason = brief(reason)
        self.get_logger().warning(f'dropped joint_states message: {brief(reason)}',
                                  throttle_duration_sec=2.0)

    def _on_message_lost(self, info):
        self.stats['middleware_lost'] = info.total_count

    def _on_joint_state(self, msg, info):
        self.stats['received'] += 1
        self.gaps.update(info)
        now = time.monotonic()
        config, states = self.config, self.joint_states
        if states is None:
            return self._drop(waiting_reason(self))
        robot = config.robot
        try:
            self._state_check.check(msg, config.values['max_links'], limit_values(self)[1])
            ready = states.update(msg.name, msg.position, now)
        except core.InputError as err:
            if err.field == 'name' and states.merger.matched == 0:
                self.stats['without_configured_joints'] += 1
            return self._drop(str(err))
        positions = states.merger.positions
        q = robot.chain_q(positions)
        try:  # finite poses: see FINITE_BY_RANGES
            tree = None if robot.needs_frames else robot.joint_values(positions, states.seen())
            frames = None
            if ready:
                frames = (robot.chain.link_transforms(q)
                          if self.outputs.wants_links(config.values, robot, now) else
                          robot.chain.forward_kinematics(q)[None])
        except core.InputError as err:
            states.merger.revert()
            return self._drop(str(err.renamed('position')))
        self.outputs.publish(config, q, frames, tree, msg.header.stamp, now)


def main(args=None):
    """Run the ``dh_pose_publisher`` node, on pose_tools' Fast DDS profile (see dds_profile)."""
    run_node(DHPosePublisher, args, use_bundled_profile(os.environ))


if __name__ == '__main__':
    main()
