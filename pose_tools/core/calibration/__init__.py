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
Hand-eye calibration: where a camera sits on a robot, from gripper and target poses.

Frames are ``T_<to>_<from>`` (``T_base_gripper`` maps gripper coordinates into the base),
lengths metres, angles radians. Conventions of the whole core: docs/CONVENTIONS.md.

Modules
-------
``hand_eye``
    ``calibrate_hand_eye`` (eye-in-hand and eye-to-hand), its result, verdict and refusals.
``hand_eye_closed_forms``
    OpenCV's five AX = XB closed forms and its two robot-world AX = ZB ones.
``hand_eye_refine``
    Loop residuals and their Levenberg-Marquardt refinement (``ROTATION_WEIGHT``).
``hand_eye_inputs``
    The checks of pose lists and of motions that determine the answer.
``robot_world``
    ``calibrate_robot_world``: ``cv2.calibrateRobotWorldHandEye`` in ``T_<to>_<from>`` names.
"""

from .hand_eye import (calibrate_hand_eye, DISAGREEMENT_ROTATION, DISAGREEMENT_TRANSLATION,
                       GOOD_SAMPLE_COUNT, HAND_EYE_METHODS, HAND_EYE_SETUPS,
                       HandEyeCalibration, IMPLAUSIBLE_ROTATION_RESIDUAL,
                       IMPLAUSIBLE_TRANSLATION_RESIDUAL, LARGE_ROTATION_RESIDUAL,
                       LARGE_TRANSLATION_RESIDUAL)
from .hand_eye_inputs import (GOOD_AXIS_SPREAD, MAX_SAMPLES, MIN_AXIS_SPREAD, MIN_PAIR_ROTATION,
                              MIN_SAMPLES)
from .hand_eye_refine import ROTATION_WEIGHT
from .robot_world import calibrate_robot_world, ROBOT_WORLD_METHODS, RobotWorldCalibration

__all__ = [
    'calibrate_hand_eye', 'DISAGREEMENT_ROTATION', 'DISAGREEMENT_TRANSLATION',
    'GOOD_SAMPLE_COUNT', 'HAND_EYE_METHODS', 'HAND_EYE_SETUPS', 'HandEyeCalibration',
    'IMPLAUSIBLE_ROTATION_RESIDUAL', 'IMPLAUSIBLE_TRANSLATION_RESIDUAL',
    'LARGE_ROTATION_RESIDUAL', 'LARGE_TRANSLATION_RESIDUAL', 'GOOD_AXIS_SPREAD', 'MAX_SAMPLES',
    'MIN_AXIS_SPREAD', 'MIN_PAIR_ROTATION', 'MIN_SAMPLES', 'ROTATION_WEIGHT',
    'calibrate_robot_world', 'ROBOT_WORLD_METHODS', 'RobotWorldCalibration',
]
