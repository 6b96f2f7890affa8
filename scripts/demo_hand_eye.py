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
The hand-eye part of ``make demo``: calibrate_hand_eye on simulated samples.

A camera on a UR5e's flange (the DH preset's forward kinematics at 15 random joint
configurations) looks at a target on the table; each sample's poses get 1 mm and 0.1 degree
of noise. The service answers the camera pose with each sample's residual and a verdict; the
same samples with the gripper turned about one axis only are refused with the reason.
"""

import math

import numpy as np
from pose_tools import core
from pose_tools.ros_conversions import matrix_from_pose_msg, pose_msg_from_matrix
from pose_tools_interfaces.srv import CalibrateHandEye

SAMPLES = 15
NOISE_M, NOISE_DEG = 1e-3, 0.1
#: The truth: the camera's optical frame on the flange, the target on the table.
CAMERA_ON_FLANGE = core.transform_from(core.matrix_from_rotation_vector([0.0, 0.0, 0.5 * math.pi]),
                                       [0.04, -0.06, 0.05])
TARGET_IN_BASE = core.transform_from(core.matrix_from_rotation_vector([math.pi, 0.0, 0.0]),
                                     [0.45, 0.15, 0.0])


def _noisy(T, rng):
    turn = core.matrix_from_rotation_vector(rng.normal(0.0, math.radians(NOISE_DEG), 3))
    return core.transform_from(turn @ T[:3, :3], T[:3, 3] + rng.normal(0.0, NOISE_M, 3))


def samples(rng):
    """Return (T_base_gripper list, T_camera_target list): noisy views of the target."""
    chain = core.chain_from_preset('ur5e')
    middle = np.array([0.0, -1.9, 1.9, -1.6, -1.57, 0.0])
    grippers = [core.forward_kinematics(chain, middle + rng.uniform(-0.35, 0.35, 6))
                for _ in range(SAMPLES)]
    targets = [np.linalg.inv(G @ CAMERA_ON_FLANGE) @ TARGET_IN_BASE for G in grippers]
    return [_noisy(G, rng) for G in grippers], [_noisy(T, rng) for T in targets]


def hand_eye_demo(call, node, out_dir):
    """Calibrate the simulated camera through the suite's calibrate_hand_eye; print it."""
    rng = np.random.default_rng(7)
    grippers, targets = samples(rng)
    path = out_dir / 'hand_eye_calibration.yaml'
    print(f'Hand-eye calibration: a camera on a UR5e flange, {SAMPLES} samples (gripper poses '
          f'from its forward kinematics, target poses as a marker detector gives them), '
          f'{NOISE_M * 1e3:g} mm and {NOISE_DEG:g} deg of noise on each pose:')
    request = CalibrateHandEye.Request(
        setup='eye_in_hand', gripper_poses=[pose_msg_from_matrix(G) for G in grippers],
        target_poses=[pose_msg_from_matrix(T) for T in targets], parent_frame='tool0',
        output_file=str(path))
    print(f'$ ros2 service call .../calibrate_hand_eye pose_tools_interfaces/srv/'
          f'CalibrateHandEye "{{setup: eye_in_hand, gripper_poses: [...{SAMPLES}], '
          f'target_poses: [...{SAMPLES}], parent_frame: tool0, output_file: {path}}}"')
    answer = call(node, CalibrateHandEye, 'calibrate_hand_eye', request, quiet=True)
    _print_answer(answer)
    found = matrix_from_pose_msg(answer.camera_pose)
    error = np.linalg.norm(found[:3, 3] - CAMERA_ON_FLANGE[:3, 3])
    angle = core.matrix_angular_distance(found[:3, :3], CAMERA_ON_FLANGE[:3, :3])
    print(f'Against the truth: {error * 1e3:.3f} mm and {math.degrees(angle):.4f} deg off. '
          f'The parameter file ({path}), for the launch argument calibration_file:=...:')
    print(path.read_text())
    flat = [pose_msg_from_matrix(core.transform_from(
        core.matrix_from_rotation_vector([0.0, 0.0, 0.2 * k]), G[:3, 3]))
        for k, G in enumerate(grippers)]
    print('The same samples with every gripper pose turned about the base z axis only:')
    refused = call(node, CalibrateHandEye, 'calibrate_hand_eye', CalibrateHandEye.Request(
        setup='eye_in_hand', gripper_poses=flat, target_poses=request.target_poses),
        quiet=True)
    print(f'success: {refused.success}\nmessage: {refused.message}\n')
    return answer.success and not refused.success


def _print_answer(answer):
    """Print a calibrate_hand_eye answer: the poses, residuals in mm and degrees, verdict."""
    for name in ('camera_pose', 'target_pose'):
        pose = getattr(answer, name)
        p, o = pose.position, pose.orientation
        print(f'{name}: position ({p.x:.5f}, {p.y:.5f}, {p.z:.5f}) m, orientation '
              f'({o.x:.5f}, {o.y:.5f}, {o.z:.5f}, {o.w:.5f})')
    print('translation_residuals (mm): ' + ' '.join(
        f'{1e3 * r:.2f}' for r in answer.translation_residuals))
    print('rotation_residuals (deg):   ' + ' '.join(
        f'{math.degrees(r):.3f}' for r in answer.rotation_residuals))
    print(f'method: {answer.method}; spread of the closed forms: '
          f'{math.degrees(answer.spread_rotation):.4f} deg, '
          f'{1e3 * answer.spread_translation:.3f} mm')
    print(f'success: {answer.success}\nmessage: {answer.message}')
