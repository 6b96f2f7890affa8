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
The services and the diagnostics of ``dh_pose_publisher``: compute_fk, compute_ik, status.

Every handler reads the node's configuration of the moment (``node.config``, replaced whole
on every change); a URDF robot that has no description yet answers ``success: false``
saying so (field ``robot_description``).
"""

import time

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped
import numpy as np
from pose_tools import core
from pose_tools.nodes import inverse_kinematics as ik
from pose_tools.nodes.robot_description import waiting_reason
from pose_tools.nodes.text import brief, brief_list
from pose_tools.ros_conversions import fill_pose_msg, pose_msgs_from_matrices, row_major


def stamp_is_zero(stamp):
    """Return whether a builtin_interfaces/Time is zero (unset)."""
    return stamp.sec == 0 and stamp.nanosec == 0


def robot_of(node, config):
    """Return the robot of ``config``; InputError (robot_description) while there is none."""
    if config.robot is None:
        raise core.InputError('robot_description', f': {waiting_reason(node)}')
    return config.robot


def joint_vector(robot, joint_state):
    """Return (q, unknown names) for a compute_fk request; InputError names the field."""
    try:
        q, unknown = core.configuration_from_joint_state(robot.joint_names, joint_state.name,
                                                         joint_state.position)
    except core.InputError as err:
        raise err.renamed(f'joint_state.{err.field}') from None
    if robot.known is not None:   # a URDF tree's joints off the chain are not unknown
        unknown = [name for name in unknown if name not in robot.known]
    return q, unknown


def compute_fk(node, request, response):
    """Answer one compute_fk request of ``node`` (see the README)."""
    config = node.config
    robot = robot_of(node, config)
    chain = robot.chain
    q, unknown = joint_vector(robot, request.joint_state)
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
        header.stamp.sec, header.stamp.nanosec = node.get_clock().now().seconds_nanoseconds()
    else:
        header.stamp = stamp
    header.frame_id = robot.frame_id
    fill_pose_msg(response.end_effector_pose.pose, frames[-1])
    response.matrix = matrix
    if request.include_link_poses:
        response.link_poses = [PoseStamped(header=header, pose=link)
                               for link in pose_msgs_from_matrices(frames)]
    if request.include_jacobian:
        response.jacobian = row_major(chain.jacobian(q))
    names = list(robot.joint_names)
    response.joint_names = names
    response.out_of_limits = limits = chain.out_of_limits(q).tolist()
    notes = []
    if any(limits):
        notes.append('out of limits: ' + ', '.join(
            name for name, bad in zip(names, limits) if bad))
    if unknown:
        notes.append('ignored unknown joint(s): ' + brief_list(unknown))
    response.message = '; '.join(notes) if notes else 'ok'


def bind_ik(node):
    """Return the compute_ik handler of one request (on a copy of the node's joint state)."""
    config = node.config
    chain = robot_of(node, config).chain
    if chain.n_joints == 0:
        raise core.InputError('end_effector_frame', ': the chain to the end effector has no '
                              'movable joint: there is nothing to solve')
    return ik.Bound(config, node.joint_states.seed(), node.get_clock().now().to_msg())


def _problems(node, missing, stale, out):
    """Return (level, problems) of the joint-states status."""
    level, problems = DiagnosticStatus.OK, []
    if node.config.robot is None:
        level = DiagnosticStatus.WARN
        problems.append('waiting for robot_description')
    for names, problem in ((missing, 'missing joints'), (stale, 'stale joints'),
                           (out, 'joints out of limits')):
        if names:
            level = DiagnosticStatus.WARN
            problems.append(problem)
    if node.joint_states is not None and node.joint_states.merger.unknown:
        problems.append('unknown joints ignored')
    if node.gaps.lost:
        problems.append('joint states lost before the callback')
    if node.description_error:
        level = DiagnosticStatus.WARN
        problems.append('robot_description refused')
    return level, problems


def diagnostic_status(node):
    """Return the DiagnosticStatus of ``node`` (joint states, counts, robot_description)."""
    now = time.monotonic()
    mark_time, mark_count = node.rate_mark
    stats = node.stats
    rate = (stats['received'] - mark_count) / max(now - mark_time, 1e-9)
    node.rate_mark = (now, stats['received'])
    config, joints = node.config, node.joint_states
    missing, stale, out, unknown = [], [], [], []
    if joints is not None:
        robot = config.robot
        missing = joints.missing()
        stale = joints.stale(now, config.values['stale_timeout'])
        unknown = joints.merger.unknown
        if joints.pose_ready:
            limits = robot.chain.out_of_limits(robot.chain_q(joints.merger.positions))
            out = [n for n, bad in zip(robot.joint_names, limits) if bad]
    level, problems = _problems(node, missing, stale, out)
    pairs = [('input_rate_hz', f'{rate:.1f}'), ('received', stats['received']),
             ('published', node.outputs.published), ('dropped', stats['dropped']),
             ('without_configured_joints', stats['without_configured_joints']),
             ('lost_before_callback', node.gaps.lost),
             ('middleware_message_lost', stats['middleware_lost']),
             ('last_drop_reason', node.last_drop_reason),
             ('unknown_joints', brief_list(unknown)), ('missing_joints', brief_list(missing)),
             ('stale_joints', brief_list(stale)), ('out_of_limits_joints', brief_list(out))]
    if config.values['robot_model'] == 'urdf':
        description = config.description
        pairs += [('robot_description', 'none yet' if description is None
                   else description.summary()),
                  ('last_description_error', node.description_error)]
    status = node.health.status('joint states', ', '.join(problems) if problems else 'ok',
                                *pairs, level=level)
    label = config.robot.label if config.robot is not None else 'urdf (no robot yet)'
    status.hardware_id = brief(label, 64)
    return status
