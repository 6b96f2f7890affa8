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
Robot-world hand-eye calibration, AX = ZB: ``cv2.calibrateRobotWorldHandEye`` in numpy.

Each sample gives ``T_camera_world`` (OpenCV's world2cam: the calibration target, the
"world", seen by the camera) and ``T_gripper_base`` (base2gripper: the inverse of the
robot's ``T_base_gripper``), and the two unknowns close every loop:
``T_camera_world T_world_base = T_camera_gripper T_gripper_base``. The results are
``T_world_base`` (base2world) and ``T_camera_gripper`` (gripper2cam), in metres.
"""

import typing

import numpy as np

from .hand_eye_closed_forms import relative_motions, ROBOT_WORLD_FORMS
from .hand_eye_inputs import check_method, check_motions, read_pose_lists
from .hand_eye_refine import residuals
from ..transforms import invert_transform

__all__ = ['calibrate_robot_world', 'ROBOT_WORLD_METHODS', 'RobotWorldCalibration']

#: The methods of ``calibrate_robot_world``: OpenCV's CALIB_ROBOT_WORLD_HAND_EYE_SHAH, _LI.
ROBOT_WORLD_METHODS = tuple(ROBOT_WORLD_FORMS)


class RobotWorldCalibration(typing.NamedTuple):
    """
    The outcome of :func:`calibrate_robot_world`.

    Attributes
    ----------
    T_world_base : ndarray, shape (4, 4)
        The robot base in the world (target) frame (OpenCV's R_base2world, t_base2world).
    T_camera_gripper : ndarray, shape (4, 4)
        The gripper in the camera frame (OpenCV's R_gripper2cam, t_gripper2cam).
    rotation_residuals : ndarray, shape (N,)
        Per sample, the angle (rad) between ``T_world_base`` and its loop
        ``inv(T_camera_world_i) T_camera_gripper T_gripper_base_i``.
    translation_residuals : ndarray, shape (N,)
        Per sample, the distance (m) between their translations.
    method : str
        ``'shah'`` or ``'li'``.

    """

    T_world_base: np.ndarray
    T_camera_gripper: np.ndarray
    rotation_residuals: np.ndarray
    translation_residuals: np.ndarray
    method: str


def calibrate_robot_world(T_camera_world, T_gripper_base, method='shah'):
    """
    Solve ``T_camera_world_i T_world_base = T_camera_gripper T_gripper_base_i`` in closed form.

    Parameters
    ----------
    T_camera_world : array-like, shape (N, 4, 4)
        The world (calibration target) in the camera frame per sample (OpenCV's
        R_world2cam, t_world2cam), metres.
    T_gripper_base : array-like, shape (N, 4, 4)
        The robot base in the gripper frame per sample (R_base2gripper, t_base2gripper):
        the inverses of the robot's ``T_base_gripper``.
    method : str
        ``'shah'`` (Shah 2013) or ``'li'`` (Li, Wang and Wu 2010), as OpenCV's.

    Returns
    -------
    RobotWorldCalibration
        ``T_world_base``, ``T_camera_gripper`` and the per-sample loop residuals.

    Raises
    ------
    InputError
        For an unknown method, a list that is no (N, 4, 4) array of rigid transforms,
        lengths that differ, fewer than 3 samples, or gripper rotations too small or all
        about one axis (``hand_eye_inputs.check_motions``).

    """
    check_method(method, ROBOT_WORLD_METHODS)
    camera_world, gripper_base = read_pose_lists(T_camera_world, T_gripper_base,
                                                 'T_camera_world', 'T_gripper_base')
    base_gripper = invert_transform(gripper_base)
    check_motions(relative_motions(base_gripper, camera_world)[0], 'T_gripper_base',
                  'gripper')
    world_base, camera_gripper = ROBOT_WORLD_FORMS[method](camera_world, gripper_base)
    rotation, translation = residuals(invert_transform(camera_world), camera_gripper,
                                      gripper_base, world_base)
    return RobotWorldCalibration(world_base, camera_gripper, rotation, translation, method)
