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
Pure-numpy pose mathematics: rotations, transforms, kinematics of DH and URDF chains, camera.

No module below this package imports rclpy or any message package (a test enforces it).
Conventions, shared by every module: quaternions are (x, y, z, w) (scalar last), angles
are radians unless a degrees flag says otherwise, rotations are active and act on column
vectors, frames are right-handed (REP 103). T_target_source maps points from frame
source into frame target. The full page: docs/CONVENTIONS.md.

Subpackages (each lists its names in ``__all__``; every name is defined in one module):
``rotations`` (matrices, quaternions, euler, axis_angle), ``transforms``, ``kinematics``
(chain, dh, urdf, evaluation, ik, presets, joint_states), ``camera`` (model, camera_info,
optics, pose, projection, backprojection) and ``calibration`` (hand_eye, hand_eye_closed_forms,
hand_eye_refine, hand_eye_inputs, robot_world); the module ``ranges`` holds the physical range
of every input and the one range checker.
"""

from ._arrays import InputError
from .calibration import (calibrate_hand_eye, calibrate_robot_world, DISAGREEMENT_ROTATION,
                          DISAGREEMENT_TRANSLATION, GOOD_AXIS_SPREAD, GOOD_SAMPLE_COUNT,
                          HAND_EYE_METHODS, HAND_EYE_SETUPS, HandEyeCalibration,
                          IMPLAUSIBLE_ROTATION_RESIDUAL, IMPLAUSIBLE_TRANSLATION_RESIDUAL,
                          LARGE_ROTATION_RESIDUAL, LARGE_TRANSLATION_RESIDUAL, MAX_SAMPLES,
                          MIN_AXIS_SPREAD, MIN_PAIR_ROTATION, MIN_SAMPLES, ROBOT_WORLD_METHODS,
                          RobotWorldCalibration, ROTATION_WEIGHT)
from .camera import (backproject_pixels, camera_from_camera_info_fields, camera_from_intrinsics,
                     camera_pose_from_extrinsics, camera_pose_from_translation_quat, CameraModel,
                     DISTORTION_COEFFICIENTS, extrinsics_from_camera_pose,
                     extrinsics_from_rotation_translation, field_of_view, field_of_view_from_mm,
                     focal_length_mm_from_pixels, focal_length_pixels_from_mm,
                     ifov, ifov_approximate, PixelBackprojection, PointProjection,
                     project_points, R_BODY_OPTICAL,
                     rotation_translation_from_extrinsics, unconverged_message,
                     UNDISTORT_TOLERANCE)
from .kinematics import (Chain, chain_from_parameters, chain_from_preset, CHAIN_JOINT_KINDS,
                         ChainJoint, closed_form_of, closed_form_solutions, ClosedForm,
                         ClosedFormSolutions, configuration_from_joint_state, DEFAULT_DH_PRESET,
                         DEFAULT_MAX_URDF_BYTES, DH_CONVENTIONS, DH_JOINT_TYPES, DHChain,
                         forward_kinematics, IK_DEFAULT_WEIGHTS, IKResult, inverse_kinematics,
                         jacobian, JointStateMerger, link_transforms, load_preset, out_of_limits,
                         PARAMETER_KEYS, parse_urdf, preset_names, SOLUTION_TOLERANCE,
                         urdf_from_chain, URDFJoint, URDFModel)
from .ranges import (check_range, FOCAL_LENGTH_RANGE, IMAGE_SIZE_RANGE, MAX_BASELINE_TERM,
                     MAX_COORDINATE, MAX_DH_ANGLE, MAX_DISTORTION, MAX_JOINT_ANGLE, MAX_LENGTH,
                     MAX_PIXEL_COORDINATE, MAX_PIXEL_PITCH)
from .rotations import (axis_angle_from_matrix, axis_angle_from_quaternion, check_rotation_matrix,
                        describe_euler_sequence, euler_from_matrix, euler_from_quaternion,
                        EULER_SEQUENCES, GIMBAL_LOCK_TOLERANCE, is_rotation_matrix, matrix_about_x,
                        matrix_about_y, matrix_about_z, matrix_angular_distance,
                        matrix_from_axis_angle, matrix_from_euler, matrix_from_quaternion,
                        matrix_from_rotation_vector, nearest_rotation_matrix, parse_euler_sequence,
                        quaternion_angular_distance, quaternion_canonical, quaternion_conjugate,
                        quaternion_from_axis_angle, quaternion_from_euler, quaternion_from_matrix,
                        quaternion_from_rotation_vector, quaternion_from_rpy, quaternion_inverse,
                        quaternion_multiply, quaternion_norm, quaternion_normalize,
                        quaternion_wxyz_from_xyzw, quaternion_xyzw_from_wxyz, Representations,
                        representations_from_matrix, representations_from_quaternion,
                        rotate_vectors, rotation_vector_from_matrix,
                        rotation_vector_from_quaternion, rpy_from_quaternion)
from .transforms import (apply_transform, check_transform, compose_transforms, invert_transform,
                         orthonormalize_transform, quaternion_translation_from_transform,
                         rotation_translation_from_transform, transform_from,
                         transform_from_quaternion)

__all__ = [
    'InputError', 'calibrate_hand_eye', 'calibrate_robot_world', 'DISAGREEMENT_ROTATION',
    'DISAGREEMENT_TRANSLATION', 'GOOD_AXIS_SPREAD', 'GOOD_SAMPLE_COUNT', 'HAND_EYE_METHODS',
    'HAND_EYE_SETUPS', 'HandEyeCalibration', 'IMPLAUSIBLE_ROTATION_RESIDUAL',
    'IMPLAUSIBLE_TRANSLATION_RESIDUAL', 'LARGE_ROTATION_RESIDUAL', 'LARGE_TRANSLATION_RESIDUAL',
    'MAX_SAMPLES', 'MIN_AXIS_SPREAD', 'MIN_PAIR_ROTATION', 'MIN_SAMPLES', 'ROBOT_WORLD_METHODS',
    'RobotWorldCalibration', 'ROTATION_WEIGHT',
    'backproject_pixels', 'camera_from_camera_info_fields', 'camera_from_intrinsics',
    'camera_pose_from_extrinsics', 'camera_pose_from_translation_quat', 'CameraModel',
    'DISTORTION_COEFFICIENTS', 'extrinsics_from_camera_pose',
    'extrinsics_from_rotation_translation', 'field_of_view', 'field_of_view_from_mm',
    'focal_length_mm_from_pixels', 'focal_length_pixels_from_mm', 'ifov', 'ifov_approximate',
    'PixelBackprojection', 'PointProjection', 'project_points', 'R_BODY_OPTICAL',
    'rotation_translation_from_extrinsics',
    'unconverged_message', 'UNDISTORT_TOLERANCE', 'Chain', 'CHAIN_JOINT_KINDS', 'ChainJoint',
    'chain_from_parameters', 'chain_from_preset', 'closed_form_of', 'closed_form_solutions',
    'ClosedForm', 'ClosedFormSolutions', 'configuration_from_joint_state', 'DEFAULT_DH_PRESET',
    'DH_CONVENTIONS', 'DH_JOINT_TYPES',
    'DHChain', 'forward_kinematics', 'IK_DEFAULT_WEIGHTS', 'IKResult', 'inverse_kinematics',
    'jacobian',
    'JointStateMerger', 'link_transforms', 'load_preset', 'out_of_limits', 'PARAMETER_KEYS',
    'preset_names', 'SOLUTION_TOLERANCE',
    'DEFAULT_MAX_URDF_BYTES', 'parse_urdf', 'URDFJoint', 'URDFModel', 'urdf_from_chain',
    'check_range',
    'FOCAL_LENGTH_RANGE', 'IMAGE_SIZE_RANGE', 'MAX_BASELINE_TERM', 'MAX_COORDINATE',
    'MAX_DH_ANGLE', 'MAX_DISTORTION', 'MAX_JOINT_ANGLE', 'MAX_LENGTH', 'MAX_PIXEL_COORDINATE',
    'MAX_PIXEL_PITCH',
    'axis_angle_from_matrix',
    'axis_angle_from_quaternion', 'check_rotation_matrix', 'describe_euler_sequence',
    'euler_from_matrix', 'euler_from_quaternion', 'EULER_SEQUENCES', 'GIMBAL_LOCK_TOLERANCE',
    'is_rotation_matrix', 'matrix_about_x', 'matrix_about_y', 'matrix_about_z',
    'matrix_angular_distance', 'matrix_from_axis_angle', 'matrix_from_euler',
    'matrix_from_quaternion', 'matrix_from_rotation_vector', 'nearest_rotation_matrix',
    'parse_euler_sequence', 'quaternion_angular_distance', 'quaternion_canonical',
    'quaternion_conjugate', 'quaternion_from_axis_angle', 'quaternion_from_euler',
    'quaternion_from_matrix', 'quaternion_from_rotation_vector', 'quaternion_from_rpy',
    'quaternion_inverse', 'quaternion_multiply', 'quaternion_norm', 'quaternion_normalize',
    'quaternion_wxyz_from_xyzw', 'quaternion_xyzw_from_wxyz', 'Representations',
    'representations_from_matrix', 'representations_from_quaternion', 'rotate_vectors',
    'rotation_vector_from_matrix', 'rotation_vector_from_quaternion', 'rpy_from_quaternion',
    'apply_transform', 'check_transform', 'compose_transforms', 'invert_transform',
    'orthonormalize_transform', 'quaternion_translation_from_transform',
    'rotation_translation_from_transform', 'transform_from', 'transform_from_quaternion',
]
