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
Rotations: matrices, quaternions (x, y, z, w), Euler angles, axis-angle, rotation vectors.

Conventions (order, frames, Euler ranges, gimbal lock, validation): docs/CONVENTIONS.md.

Modules
-------
``matrices``
    Elementary rotations, the rotation check, the nearest rotation, matrix distances.
``quaternions``
    Quaternion algebra, quaternion <-> matrix (Shepperd), scalar-first/last reordering.
``euler``
    Euler angles of every sequence, roll-pitch-yaw.
``euler_sequences``
    The Euler sequences: spellings, descriptions and the plans of the Euler formulas.
``axis_angle``
    Axis-angle and rotation vectors.
``representations``
    Every representation of matrices or quaternions in one call.
``_kernels``
    The shared formulas, each written once for one item's floats and a batch's rows alike.
"""

from .axis_angle import (axis_angle_from_matrix, axis_angle_from_quaternion,
                         matrix_from_axis_angle, matrix_from_rotation_vector,
                         quaternion_from_axis_angle, quaternion_from_rotation_vector,
                         rotation_vector_from_matrix, rotation_vector_from_quaternion)
from .euler import (describe_euler_sequence, euler_from_matrix, euler_from_quaternion,
                    EULER_SEQUENCES, GIMBAL_LOCK_TOLERANCE, matrix_from_euler,
                    parse_euler_sequence, quaternion_from_euler, quaternion_from_rpy,
                    rpy_from_quaternion)
from .matrices import (check_rotation_matrix, is_rotation_matrix, matrix_about_x, matrix_about_y,
                       matrix_about_z, matrix_angular_distance, nearest_rotation_matrix)
from .quaternions import (matrix_from_quaternion, quaternion_angular_distance,
                          quaternion_canonical, quaternion_conjugate, quaternion_from_matrix,
                          quaternion_inverse, quaternion_multiply, quaternion_norm,
                          quaternion_normalize, quaternion_wxyz_from_xyzw,
                          quaternion_xyzw_from_wxyz, rotate_vectors)
from .representations import (Representations, representations_from_matrix,
                              representations_from_quaternion)

__all__ = [
    'axis_angle_from_matrix', 'axis_angle_from_quaternion', 'matrix_from_axis_angle',
    'matrix_from_rotation_vector', 'quaternion_from_axis_angle', 'quaternion_from_rotation_vector',
    'rotation_vector_from_matrix', 'rotation_vector_from_quaternion', 'describe_euler_sequence',
    'euler_from_matrix', 'euler_from_quaternion', 'EULER_SEQUENCES', 'GIMBAL_LOCK_TOLERANCE',
    'matrix_from_euler', 'parse_euler_sequence', 'quaternion_from_euler', 'quaternion_from_rpy',
    'rpy_from_quaternion', 'check_rotation_matrix', 'is_rotation_matrix', 'matrix_about_x',
    'matrix_about_y', 'matrix_about_z', 'matrix_angular_distance', 'nearest_rotation_matrix',
    'matrix_from_quaternion', 'quaternion_angular_distance', 'quaternion_canonical',
    'quaternion_conjugate', 'quaternion_from_matrix', 'quaternion_inverse', 'quaternion_multiply',
    'quaternion_norm', 'quaternion_normalize', 'quaternion_wxyz_from_xyzw',
    'quaternion_xyzw_from_wxyz', 'rotate_vectors', 'Representations',
    'representations_from_matrix', 'representations_from_quaternion',
]
