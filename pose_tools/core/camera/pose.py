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
Transforms are accepted as (4, 4) or (3, 4) matrices or as ``(R, t)`` pairs and checked by
``pose_tools.core.transforms`` (``check_transform``, ``transform_from``) at its default
tolerance 1e-6: ``max|R^T R - I| <= 1e-6``, ``det R > 0`` and, for a (4, 4) matrix, a bottom
row within 1e-6 of ``[0, 0, 0, 1]``. Inverses are ``invert_transform``'s. Quaternions go
through ``matrix_from_quaternion``: a tiny or huge one is rescaled, a zero or non-finite one
rejected, exactly as there. Errors are ``InputError`` instances whose ``field`` is the
argument name (``T_camera_world``, ``q_xyzw``, ...); the parts of an ``(R, t)`` pair are
``<name> rotation`` and ``<name> translation``. Conventions: docs/CONVENTIONS.md.
"""

import numpy as np

from .._arrays import InputError
from ..ranges import check_magnitude, MAX_LENGTH
from ..rotations.quaternions import matrix_from_quaternion
from ..transforms import check_transform, invert_transform, transform_from

__all__ = [
    'camera_pose_from_extrinsics',
    'camera_pose_from_translation_quat',
    'extrinsics_from_camera_pose',
    'extrinsics_from_rotation_translation',
    'rotation_translation_from_extrinsics',
]

_BOTTOM_ROW = np.array([[0.0, 0.0, 0.0, 1.0]])
_PARTS = {'R': 'rotation', 't': 'translation'}


def _single(matrix, name, what):
    """Return matrix (a result of the rotations or transforms builders) unless a batch."""
    if matrix.ndim == 3:
        raise InputError(name, f': expected one {what}, got a batch of {matrix.shape[0]}')
    return matrix


def _rigid_transform(transform, name):
    """
    Return a validated fresh (4, 4) transform from a (4, 4), (3, 4) or ``(R, t)`` input.

    InputError names ``name`` (``name rotation`` / ``name translation`` for a pair, ``name
    camera position`` for a camera farther than MAX_LENGTH along an axis of the world).
    """
    if isinstance(transform, (tuple, list)) and len(transform) == 2:
        try:
            matrix = transform_from(transform[0], transform[1])
        except InputError as err:
            raise err.renamed(f'{name} {_PARTS.get(err.field, err.field)}') from None
        return _check_position(_single(matrix, name, 'transform'), name)
    return _check_position(_matrix_transform(transform, name), name)


def _check_position(matrix, name):
    """Return matrix unless the camera position it holds is outside MAX_LENGTH (m)."""
    translation = matrix[:3, 3]
    position = translation if name == 'T_world_camera' else matrix[:3, :3].T @ -translation
    check_magnitude(position, MAX_LENGTH, f'{name} camera position', 'm')
    return matrix


def _matrix_transform(transform, name):
    """Return the checked (4, 4) transform of a (4, 4) or (3, 4) matrix input."""
    try:
        matrix = np.array(transform, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise InputError(name, f': cannot be read as numbers ({err})') from None
    if matrix.shape == (3, 4):
        matrix = np.concatenate([matrix, _BOTTOM_ROW])
    elif matrix.shape != (4, 4):
        raise InputError(name, ': expected a (4, 4) or (3, 4) matrix or an (R, t) pair, got '
                         f'shape {matrix.shape}')
    try:
        return check_transform(matrix)
    except InputError as err:
        raise err.renamed(name) from None


def _rotation_translation(transform, name):
    """Return fresh (R, t) arrays of a transform accepted by _rigid_transform."""
    matrix = _rigid_transform(transform, name)
    return matrix[:3, :3].copy(), matrix[:3, 3].copy()


def _row_dot(row, x, y, z):
    """Return row . (x, y, z) of a 3-float rotation row and numpy rows x, y, z (fixed order)."""
    a, b, c = row
    out = x * a
    out += y * b
    out += z * c
    return out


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
    return _rigid_transform((R_camera_world, t_camera_world), 'T_camera_world')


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
    return invert_transform(_rigid_transform(T_camera_world, 'T_camera_world'))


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
        ``[R^T | -R^T t]``, which maps world points into the camera frame.

    """
    return invert_transform(_rigid_transform(T_world_camera, 'T_world_camera'))


def camera_pose_from_translation_quat(translation, q_xyzw):
    """
    Build ``T_world_camera`` from a TF translation and quaternion.

    Parameters
    ----------
    translation : array-like, shape (3,)
        Optical-frame origin in the world.
    q_xyzw : array-like, shape (4,)
        Optical-frame orientation in the world, scalar last ``(x, y, z, w)``; normalized as
        ``matrix_from_quaternion`` does (any finite nonzero scale, 1e-170 or 1e200 too).

    Returns
    -------
    T_world_camera : ndarray, shape (4, 4)
        Camera pose; pass ``extrinsics_from_camera_pose`` of it to ``project_points``.

    Raises
    ------
    InputError
        Field ``q_xyzw`` for a zero, non-finite or misshapen quaternion, ``translation`` for
        a non-finite or misshapen translation (one pose only, no batches) or one outside
        ``MAX_LENGTH`` (m) along an axis (``pose_tools.core.ranges``).

    """
    rotation = _single(matrix_from_quaternion(q_xyzw), 'q_xyzw', 'quaternion')
    try:
        matrix = transform_from(rotation, translation)
    except InputError as err:
        raise err.renamed('translation') from None
    matrix = _single(matrix, 'translation', 'translation')
    check_magnitude(matrix[:3, 3], MAX_LENGTH, 'translation', 'm')
    return matrix
