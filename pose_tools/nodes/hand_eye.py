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
camera_projector's ``calibrate_hand_eye`` service: the core's hand-eye calibration.

The answer can be adopted as the node's camera pose (its ``world_frame``, ``camera_frame``
and ``camera_pose`` parameters, so on ``/tf_static`` when ``publish_tf``) and written as a
parameter file that the launch files load at start-up (argument ``calibration_file``).
"""

import datetime
import math
import os

import numpy as np
from pose_tools import core
from pose_tools.core import InputError
from pose_tools.nodes.limits import check_distinct_frames, check_frame_name, SizeCheck
from pose_tools.nodes.services import create_service
from pose_tools.nodes.text import brief
from pose_tools.ros_conversions import (fill_pose_msg, matrices_from_pose_msgs,
                                        quaternions_translations)
from pose_tools_interfaces.srv import CalibrateHandEye
from rclpy.parameter import Parameter


def camera_pose_values(T):
    """Return the camera_pose parameter [x, y, z, qx, qy, qz, qw] of a 4x4 transform."""
    (q_xyzw,), (translation,) = quaternions_translations(T)
    return translation + q_xyzw


def parameter_file_text(result, setup, parent, camera, samples):
    """Return a camera_projector parameter file (YAML) of a calibration, residuals as comments."""
    rotation, translation = result.rotation_residuals, result.translation_residuals
    values = ', '.join(repr(v) for v in camera_pose_values(result.camera_pose))
    stamp = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')
    return '\n'.join([
        f'# pose_tools hand-eye calibration ({setup}, method {result.method}, {samples} '
        f'samples), {stamp}',
        f'# camera_pose: T_{parent}_{camera}; residuals median / max: '
        f'{1e3 * float(np.median(translation)):.3f} / {1e3 * float(np.max(translation)):.3f} '
        f'mm, {math.degrees(float(np.median(rotation))):.4f} / '
        f'{math.degrees(float(np.max(rotation))):.4f} deg',
        f'# verdict: {result.verdict}',
        '/**:',
        '  ros__parameters:',
        f'    world_frame: {parent}',
        f'    camera_frame: {camera}',
        f'    camera_pose: [{values}]',
        ''])


class HandEyeService:
    """The ``calibrate_hand_eye`` service of a camera_projector node."""

    def __init__(self, node):
        self.node = node
        self.service = create_service(node, CalibrateHandEye, 'calibrate_hand_eye',
                                      self._calibrate, node.health,
                                      SizeCheck(CalibrateHandEye.Request))

    def _frames(self, request):
        """Return (parent frame, camera frame): the request's, else the node's parameters."""
        if not request.parent_frame and request.setup != 'eye_to_hand':
            raise InputError('parent_frame', ': empty; apply and output_file of eye_in_hand '
                             "need the gripper's frame (the frame camera_pose is in)")
        parent = request.parent_frame or self.node.get_parameter('world_frame').value
        camera = request.camera_frame or self.node.get_parameter('camera_frame').value
        check_frame_name(parent, 'parent_frame')
        check_frame_name(camera, 'camera_frame')
        check_distinct_frames([('parent_frame', parent), ('camera_frame', camera)])
        return parent, camera

    def _calibrate(self, request, response):
        frames = self._frames(request) if request.apply or request.output_file else None
        gripper = matrices_from_pose_msgs(request.gripper_poses, 'gripper_poses')
        target = matrices_from_pose_msgs(request.target_poses, 'target_poses')
        result = core.calibrate_hand_eye(gripper, target, setup=request.setup,
                                         method=request.method)
        fill_pose_msg(response.camera_pose, result.camera_pose)
        fill_pose_msg(response.target_pose, result.target_pose)
        response.rotation_residuals = result.rotation_residuals.tolist()
        response.translation_residuals = result.translation_residuals.tolist()
        response.method = result.method
        response.spread_rotation = float(result.spread_rotation)
        response.spread_translation = float(result.spread_translation)
        response.verdict = result.verdict
        response.message = (f'{result.method} from {len(gripper)} samples (rotation residuals '
                            f'weighted {core.ROTATION_WEIGHT:g} m/rad): {result.verdict}')
        done = []
        if request.apply:
            done.append(self._apply(result, frames))
        if request.output_file:
            done.append(self._write(request, result, frames, len(gripper)))
        if done:
            response.message += '; ' + '; '.join(done)

    def _write(self, request, result, frames, samples):
        """Write the parameter file; return what was done (ValueError when it cannot be)."""
        path = os.path.expanduser(request.output_file)
        text = parameter_file_text(result, request.setup or 'eye_in_hand', *frames, samples)
        try:
            with open(path, 'w') as stream:
                stream.write(text)
        except OSError as err:
            raise InputError('output_file', f': cannot write {brief(repr(path), 300)}: '
                             f'{err.strerror or err}') from None
        return f'written to {path}'

    def _apply(self, result, frames):
        """Make the result the node's camera pose; return what was done."""
        parent, camera = frames
        outcome = self.node.set_parameters_atomically([
            Parameter('world_frame', value=parent), Parameter('camera_frame', value=camera),
            Parameter('camera_pose', value=camera_pose_values(result.camera_pose))])
        if not outcome.successful:
            raise InputError('apply', f': the node refused the result: {outcome.reason}')
        published = self.node.get_parameter('publish_tf').value
        return (f'applied: camera_pose in {parent}' +
                (f', {parent} -> {camera} on /tf_static' if published else
                 ' (publish_tf is false: not on /tf_static)'))
