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
Camera extrinsics: ``T_camera_world`` (world to optical frame) and the camera pose.

``T_camera_world = [R | t]`` maps world points into the camera frame, ``p_camera = R p_world
+ t``; its inverse ``T_world_camera`` is the optical frame's pose in the world (a TF lookup).
Transforms are accepted as (4, 4) or (3, 4) matrices or as ``(R, t)`` pairs; R must be a
rotation within 1e-6.
"""

import math

import numpy as np

from .model import _check_rotation, _EXACT_TOLERANCE, _matrix, _ROTATION_TOLERANCE
from .._arrays import as_batch, format_values
from ..rotations._kernels import matrix_entries

__all__ = [
    'camera_pose_from_extrinsics',
    'camera_pose_from_translation_quat',
    'extrinsics_from_camera_pose',
    'extrinsics_from_rotation_translation',
    'rotation_translation_from_extrinsics',
]


def _rotation_translation(transform, name):
    """Return (R, t) from a 4 x 4 / 3 x 4 rigid transform or an (R, t) pair, validated."""
    if isinstance(transform, (tuple, list)) and len(transform) == 2:
        rotation = _matrix(transform[0], f'{name} rotation', (3, 3))
        try:
            translation = np.array(transform[1], dtype=np.float64).reshape(-1)
        except (TypeError, ValueError) as err:
            raise ValueError(f'{name} translation: cannot be read as numbers ({err})') from None
        if translation.shape != (3,):
            raise ValueError(f'{name} translation: expected 3 values, got {translation.size}')
        if not np.isfinite(translation).all():
            raise ValueError(f'{name} translation is not finite '
                             f'({format_values(translation)})')
    else:
        try:
            matrix = np.array(transform, dtype=np.float64)
        except (TypeError, ValueError) as err:
            raise ValueError(f'{name}: cannot be read as numbers ({err})') from None
        if matrix.shape not in ((4, 4), (3, 4)):
            raise ValueError(f'{name}: expected a (4, 4) or (3, 4) matrix or an (R, t) pair, '
                             f'got shape {matrix.shape}')
        if not np.isfinite(matrix).all():
            raise ValueError(f'{name} is not finite ({format_values(matrix)})')
        if matrix.shape == (4, 4) and np.any(
                np.abs(matrix[3] - [0.0, 0.0, 0.0, 1.0]) > _EXACT_TOLERANCE):
            raise ValueError(f'{name}: bottom row must be [0, 0, 0, 1], got '
                             f'{format_values(matrix[3])}')
        rotation, translation = matrix[:3, :3].copy(), matrix[:3, 3].copy()
    _check_rotation(rotation, name, _ROTATION_TOLERANCE)
    return rotation, translation


def _homogeneous(rotation, translation):
    """Stack R (3, 3) and t (3,) into a fresh 4 x 4 transform."""
    matrix = np.eye(4)
    matrix[:3, :3] = rotation
    matrix[:3, 3] = translation
    return matrix


def extrinsics_from_rotation_translation(R_camera_world, t_camera_world):
    """
    Build the 4 x 4 extrinsic matrix ``T_camera_world = [R | t]``.

    Parameters
    ----------
    R_camera_world : array-like, shape (3, 3)
        Rotation of world vectors into the camera frame (within 1e-6 of a rotation).
    t_camera_world : array-like, shape (3,)
        World origin expressed in the camera frame.

    Returns
    -------
    T_camera_world : ndarray, shape (4, 4)
        Maps world points into the camera frame.

    """
    rotation, translation = _rotation_translation((R_camera_world, t_camera_world),
                                                  'T_camera_world')
    return _homogeneous(rotation, translation)


def rotation_translation_from_extrinsics(T_camera_world):
    """
    Split an extrinsic matrix into R and t.

    Parameters
    ----------
    T_camera_world : array-like, shape (4, 4) or (3, 4)
        Rigid transform ``[R | t]``.

    Returns
    -------
    R_camera_world : ndarray, shape (3, 3)
        Rotation part.
    t_camera_world : ndarray, shape (3,)
        Translation part.

    """
    return _rotation_translation(T_camera_world, 'T_camera_world')


def _invert(transform, name):
    rotation, translation = _rotation_translation(transform, name)
    return _homogeneous(rotation.T, -(rotation.T @ translation))


def camera_pose_from_extrinsics(T_camera_world):
    """
    Invert the extrinsics into the camera pose in the world.

    Parameters
    ----------
    T_camera_world : array-like, shape (4, 4) or (3, 4), or an (R, t) pair
        World to camera (optical frame) transform.

    Returns
    -------
    T_world_camera : ndarray, shape (4, 4)
        ``[R^T | -R^T t]``: the optical frame's pose in the world, as a TF lookup of
        (world, camera_optical) returns it.

    """
    return _invert(T_camera_world, 'T_camera_world')


def extrinsics_from_camera_pose(T_world_camera):
    """
    Invert the camera pose in the world into the extrinsics.

    Parameters
    ----------
    T_world_camera : array-like, shape (4, 4) or (3, 4), or an (R, t) pair
        Pose of the optical frame in the world (a TF lookup of the optical frame).

    Returns
    -------
    T_camera_world : ndarray, shape (4, 4)
        Maps world points into the camera frame.

    """
    return _invert(T_world_camera, 'T_world_camera')


def _matrix_from_quat_xyzw(q_xyzw):
    """Return the rotation matrix of a quaternion (x, y, z, w), normalized first."""
    x, y, z, w = (float(c) for c in q_xyzw)
    squared = x * x + y * y + z * z + w * w
    if squared == 0.0:
        raise ValueError('q_xyzw: zero quaternion is not a rotation')
    if not 1e-280 < squared < 1e280:  # rescale (exactly) so the squares cannot under/overflow
        scale = 2.0 ** -math.frexp(max(abs(x), abs(y), abs(z), abs(w)))[1]
        x, y, z, w = x * scale, y * scale, z * scale, w * scale
        squared = x * x + y * y + z * z + w * w
    return np.array(matrix_entries(x, y, z, w, 2.0 / squared)).reshape(3, 3)


def camera_pose_from_translation_quat(translation, q_xyzw):
    """
    Build ``T_world_camera`` from a TF translation and quaternion.

    Parameters
    ----------
    translation : array-like, shape (3,)
        Optical-frame origin in the world.
    q_xyzw : array-like, shape (4,)
        Optical-frame orientation in the world, scalar last ``(x, y, z, w)``; normalized,
        zero rejected.

    Returns
    -------
    T_world_camera : ndarray, shape (4, 4)
        Camera pose; pass ``extrinsics_from_camera_pose`` of it to ``project_points``.

    """
    quat, _ = as_batch(q_xyzw, 'q_xyzw', (4,))
    position, _ = as_batch(translation, 'translation', (3,))
    if quat.shape[0] != 1 or position.shape[0] != 1:
        raise ValueError('camera_pose_from_translation_quat takes one pose')
    return _homogeneous(_matrix_from_quat_xyzw(quat[0]), position[0])
