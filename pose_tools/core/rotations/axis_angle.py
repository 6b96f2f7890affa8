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
Axis-angle and rotation-vector conversions (conventions of ``pose_tools.core.rotations``).

``axis, angle``: unit axis, shape (3,), and angle (radians unless ``degrees=True``); the
axis is normalized on input and a zero axis is rejected. ``rotvec``: ``axis * angle``,
shape (3,), always radians. Outputs use the canonical quaternion (``w >= 0``), so returned
angles lie in [0, pi] and at pi the axis sign follows the canonical rule.
"""

import math

import numpy as np

from . import _kernels as rb
from .. import _arrays as ar
from .._arrays import as_batch, unbatch

__all__ = [
    'matrix_from_axis_angle', 'axis_angle_from_matrix', 'quaternion_from_axis_angle',
    'axis_angle_from_quaternion',
    'matrix_from_rotation_vector', 'rotation_vector_from_matrix',
    'quaternion_from_rotation_vector', 'rotation_vector_from_quaternion',
]


# --------------------------------------------------------------------------- axis-angle

def _quaternion_from_axis_angle(axis, angle, degrees):
    """Return canonical unit quaternions (4, N) of axis-angle input and the single flag."""
    axes, single_axis = ar.batch_cm(axis, 'axis', (3,))
    angles, single_angle = ar.batch_cm(angle, 'angle', ())
    count = ar.common_count((axes.shape[1], 'axis'), (angles.shape[1], 'angle'))
    unit = rb.normalized(axes, 'axis', 'a rotation axis')
    half = 0.5 * (np.deg2rad(angles[0]) if degrees else angles[0])
    q = np.empty((4, count))
    q[:3] = unit * np.sin(half)
    q[3] = np.cos(half)
    return rb.canonicalize(q), single_axis and single_angle


def _axis_angle_floats(axis, angle, degrees):
    """
    Return the canonical quaternion of one float axis and angle as the batch row, or None.

    None for anything else (and for zero, tiny, huge or non-finite values): the batch path
    then decides, with the reference messages.
    """
    values = ar.floats3(axis)
    if values is None or not isinstance(angle, float):
        return None
    x, y, z = values
    squared = x * x + y * y + z * z  # rb.norms of a column that needs no rescaling
    if not rb.SAFE_LOW < squared < rb.SAFE_HIGH:
        return None
    norm = math.sqrt(squared)
    half = 0.5 * (float(np.deg2rad(angle)) if degrees else angle)
    if not math.isfinite(half):
        return None
    sin = math.sin(half)  # math's sin and cos are numpy's bit for bit (tested)
    return rb.canonical_floats(x / norm * sin, y / norm * sin, z / norm * sin, math.cos(half))


def _axis_angle_parts(unit):
    """
    Return (x, y, z, w, norm) of a unit quaternion of 4 floats: canonical, norm = |(x, y, z)|.

    The float path of _axis_angle_from_unit up to its arctan2: the angle is
    ``2 atan2(norm, w)``, the axis ``_axis_of(x, y, z, norm)``.
    """
    x, y, z, w = rb.canonical_floats(*unit)
    squared = x * x + y * y + z * z
    if squared > rb.SAFE_LOW:
        return x, y, z, w, math.sqrt(squared)
    scale = max(abs(x), abs(y), abs(z))  # as the rows rescale a tiny vector
    safe = scale if scale > 0.0 else 1.0
    return x, y, z, w, math.sqrt((x / safe) * (x / safe) + (y / safe) * (y / safe)
                                 + (z / safe) * (z / safe)) * scale


def _axis_of(x, y, z, norm):
    """Return the unit axis (3 floats) of _axis_angle_parts: (0, 0, 1) at angle 0."""
    return (x / norm, y / norm, z / norm) if norm != 0.0 else (0.0, 0.0, 1.0)


def _axis_angle_floats_of_unit(unit, degrees):
    """Return the (3,) axis and the angle of a unit quaternion of 4 floats, as the rows do."""
    x, y, z, w, norm = _axis_angle_parts(unit)
    angle = 2.0 * float(np.arctan2(norm, w))
    angle = np.rad2deg(angle) if degrees else angle
    return ar.vector3(_axis_of(x, y, z, norm)), np.float64(angle)


def _axis_angle_from_unit(q):
    """Return axes (3, N) and angles (N,) of unit (4, N) quaternions; z axis at angle 0."""
    q = rb.canonicalize(q.copy())
    squared = rb.sum_squares(q[:3])
    norms = np.sqrt(squared)
    tiny = squared <= rb.SAFE_LOW  # underflowed (|vec| < ~1e-140) or zero: rescale each
    if tiny.any():
        vec = q[:3, tiny]
        scale = np.abs(vec).max(axis=0)
        norms[tiny] = np.sqrt(rb.sum_squares(vec / np.where(scale > 0.0, scale, 1.0))) * scale
    angles = 2.0 * np.arctan2(norms, q[3])
    zero = norms == 0.0
    axes = q[:3] / np.where(zero, 1.0, norms)
    axes[2, zero] = 1.0
    return axes, angles


def _axis_angle_result(axes, angles, single, degrees):
    if degrees:
        angles = np.rad2deg(angles)
    return unbatch(ar.rm(axes, (3,)), single), unbatch(angles, single)


def quaternion_from_axis_angle(axis, angle, degrees=False):
    """
    Return the canonical unit quaternions of axis-angle rotations.

    Parameters
    ----------
    axis : array-like, shape (3,) or (N, 3)
        Rotation axes; normalized before use.
    angle : float or array-like, shape (N,)
        Angles (radians unless degrees), right-hand rule about axis. One axis pairs with
        each of N angles and vice versa.
    degrees : bool
        Whether angle is in degrees.

    Returns
    -------
    q_xyzw : ndarray, shape (4,) or (N, 4)
        ``(axis sin(angle/2), cos(angle/2))``, sign-flipped to ``w >= 0``.

    Raises
    ------
    InputError
        For a zero axis, a non-finite value or batch lengths that differ.

    """
    q = _axis_angle_floats(axis, angle, degrees)
    if q is not None:
        return ar.vector4(q)
    q, single = _quaternion_from_axis_angle(axis, angle, degrees)
    return unbatch(ar.rm(q, (4,)), single)


def matrix_from_axis_angle(axis, angle, degrees=False):
    """
    Return the rotation matrices, (3, 3) or (N, 3, 3), of axis-angle rotations.

    The arguments and errors are those of ``quaternion_from_axis_angle``; the matrix is the
    one of that quaternion.

    """
    q = _axis_angle_floats(axis, angle, degrees)
    if q is not None:
        return rb.matrix_from_floats(q)
    q, single = _quaternion_from_axis_angle(axis, angle, degrees)
    return unbatch(ar.rm(rb.matrix_from_unit(q), (3, 3)), single)


def axis_angle_from_quaternion(q_xyzw, degrees=False):
    """
    Return the unit axes, (3,) or (N, 3), and the angles in [0, pi] of quaternions.

    q_xyzw, (4,) or (N, 4), is normalized first; angles are radians unless degrees. At
    angle 0 the axis is arbitrary and returned as (0, 0, 1); at angle pi its sign follows
    the canonical quaternion (first nonzero component positive). ``InputError`` names a zero
    or non-finite quaternion.

    """
    unit = rb.unit_floats(q_xyzw)
    if unit is not None:
        return _axis_angle_floats_of_unit(unit, degrees)
    q, single = rb.quaternion_cm(q_xyzw, 'q_xyzw')
    return _axis_angle_result(*_axis_angle_from_unit(q), single, degrees)


def axis_angle_from_matrix(R, degrees=False, tolerance=ar.DEFAULT_TOLERANCE):
    """
    Return the unit axes and the angles in [0, pi] of rotation matrices.

    Goes through the Shepperd quaternion, so at angle pi the axis comes from the symmetric
    part (R + I) and is exact, and tiny angles keep full relative accuracy. R is (3, 3) or
    (N, 3, 3), validated with tolerance as ``check_rotation_matrix`` does; the results are
    as ``axis_angle_from_quaternion`` gives them.

    """
    m = rb.rotation_floats(R, tolerance)
    if m is not None:
        return _axis_angle_floats_of_unit(rb.shepperd_floats(m), degrees)
    m, single = rb.rotation_cm(R, tolerance, 'R')
    return _axis_angle_result(*_axis_angle_from_unit(rb.quaternion_from_valid_matrix(m)),
                              single, degrees)


# --------------------------------------------------------------------------- rotation vectors

def _quaternion_rows_from_rotvec(x, y, z):
    """
    Return canonical unit quaternions (4, b) of rotation vectors given as 3 rows.

    ``sin(angle/2)`` and ``cos(angle/2)`` come from one tangent, ``t = tan(angle/4)``:
    ``2 t / (1 + t^2)`` and ``(1 - t^2) / (1 + t^2)``. ``sin(angle/2) / angle`` uses its
    Taylor series ``1/2 - angle^2/48 + angle^4/3840`` below 1e-4 rad.
    """
    squared = x * x + y * y + z * z
    if squared.max() < rb.SAFE_HIGH:
        angles = np.sqrt(squared)
    else:  # some squares overflowed: rb.norms rescales those columns
        angles = rb.norms(np.stack([x, y, z]))
    scale, w = _half_angle_parts(angles, np.tan(0.25 * angles))
    small = angles < 1e-4
    if small.any():
        scale[small] = _small_angle_scale(angles[small])
    q = np.empty((4, x.shape[0]))
    np.multiply(x, scale, out=q[0])
    np.multiply(y, scale, out=q[1])
    np.multiply(z, scale, out=q[2])
    q[3] = w
    return rb.canonicalize(q)


def _half_angle_parts(angle, t):
    """
    Return ``sin(angle/2) / angle`` and ``cos(angle/2)`` from ``t = tan(angle/4)``.

    ``sin(angle/2) = 2 t / (1 + t^2)`` and ``cos(angle/2) = (1 - t^2) / (1 + t^2)``: one
    tangent gives both. Floats or numpy rows.
    """
    t_squared = t * t
    denominator = 1.0 + t_squared
    return (t + t) / (denominator * angle), (1.0 - t_squared) / denominator


def _small_angle_scale(angle):
    """Return ``sin(angle/2) / angle`` by its Taylor series, for angles below 1e-4 rad."""
    tiny = angle * angle
    return 0.5 - tiny / 48.0 + tiny * tiny / 3840.0


def _rotvec_floats(rotvec):
    """
    Return the canonical quaternion of one float rotation vector as its batch row, or None.

    The float path of _quaternion_rows_from_rotvec; tan goes through numpy (math.tan differs
    in the last bit for about 0.5% of angles). None for a non-float input or a vector whose
    squared norm overflows or is not finite (the batch path decides).
    """
    values = ar.floats3(rotvec)
    if values is None:
        return None
    x, y, z = values
    squared = x * x + y * y + z * z
    if not squared < rb.SAFE_HIGH:
        return None
    angle = math.sqrt(squared)
    small = angle < 1e-4
    scale, w = _half_angle_parts(1.0 if small else angle, float(np.tan(0.25 * angle)))
    if small:
        scale = _small_angle_scale(angle)
    return rb.canonical_floats(x * scale, y * scale, z * scale, w)


def _quaternions_from_rotvecs(rotvec):
    """Return canonical unit quaternions (N, 4) of rotation vectors and the single flag."""
    arr, single = ar.read_items(rotvec, 'rotvec', (3,))
    out = np.empty((arr.shape[0], 4))
    with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
        for block in ar.blocks(arr.shape[0]):
            rows = arr[block].T
            if not np.isfinite(rows).all():
                as_batch(rotvec, 'rotvec', (3,))  # raises for the first bad item
            out[block] = _quaternion_rows_from_rotvec(*rows).T
    return out, single


def _rotvec_parts(q):
    """
    Return (x, y, z, w, length) of one quaternion of 4 floats: canonical, |(x, y, z)|.

    The float path of _rotvec_rows up to its arctan2; ``_rotvec_scaled`` finishes it.
    """
    x, y, z, w = rb.canonical_floats(*q)
    return x, y, z, w, math.sqrt(x * x + y * y + z * z)


def _rotvec_scaled(x, y, z, w, length, atan):
    """Return the rotation vector (3 floats) of _rotvec_parts and ``atan = atan2(length, w)``."""
    scale = 2.0 * atan / length if length != 0.0 else 2.0 / w
    return x * scale, y * scale, z * scale


def _arctan2(y, x, atan2):
    """Return arctan2(y, x) of floats: numpy's when ``atan2`` is None (the bits of the rows)."""
    return float(np.arctan2(y, x)) if atan2 is None else atan2(y, x)


def _rotvec_entries(q, atan2=None):
    """
    Return the 3 floats of the rotation vector of one quaternion of 4 floats (as the rows).

    ``atan2``: None for numpy's arctan2 (the bits of the rows), or e.g. ``math.atan2``.
    """
    x, y, z, w, length = _rotvec_parts(q)
    return _rotvec_scaled(x, y, z, w, length, _arctan2(length, w, atan2))


def _rotvec_of_floats(q):
    """Return the (3,) rotation vector of one quaternion of 4 floats (_rotvec_rows' float path)."""
    return ar.vector3(_rotvec_entries(q))


def _rotvec_rows(q):
    """
    Return rotation vectors (3, b), norm in [0, pi], of a fresh (4, b) array of quaternions.

    The quaternions need not be unit: ``v (2 atan2(|v|, w) / |v|)`` is scale free, and
    ``angle / |v| -> 2 / w`` as ``|v| -> 0`` keeps tiny angles accurate.
    """
    q = rb.canonicalize(q)
    lengths = np.sqrt(rb.sum_squares(q[:3]))
    angles = 2.0 * np.arctan2(lengths, q[3])
    zero = lengths == 0.0
    scale = angles / lengths
    if zero.any():
        scale[zero] = 2.0 / q[3, zero]
    return q[:3] * scale


#: Below this ``c = (tr R - 1) / 2 = cos(angle)`` (angles above 120 degrees) the log map takes
#: the axis from Shepperd's quaternion; above it from the antisymmetric part of R, whose length
#: ``sin(angle)`` is then at least 0.87 (so within 2.5 ulp of the axis).
_ANTISYMMETRIC_COS = -0.5


def _antisymmetric_parts(m):
    """Return (x, y, z, c) of 9 entries of R: ``vee(R - R^T) / 2`` and ``(tr R - 1) / 2``."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = m
    return (0.5 * (r21 - r12), 0.5 * (r02 - r20), 0.5 * (r10 - r01),
            0.5 * (r00 + r11 + r22 - 1.0))


def log_map_floats(m, atan2=None):
    """
    Return the rotation vector (3 floats, angle in [0, pi]) of a valid rotation's 9 floats.

    The log map of SO(3), unchecked: the float path of :func:`rotation_vector_from_matrix`.
    ``v = vee(R - R^T) / 2`` has length ``sin(angle)`` and ``c = (tr R - 1) / 2`` is
    ``cos(angle)``, so the vector is ``v atan2(|v|, c) / |v|``; from 120 degrees on
    (``c < -1/2``), where ``|v|`` falls to 0 at 180, Shepperd's quaternion gives the axis
    (``2 atan2(|u|, w) u / |u|``). numpy's arctan2 when ``atan2`` is None (the bits of the
    rows); a caller that needs no bitwise match with the rows may pass ``math.atan2``
    (within 1 ulp, ~1 us faster).
    """
    x, y, z, c = _antisymmetric_parts(m)
    if c < _ANTISYMMETRIC_COS:
        return _rotvec_entries(rb.shepperd_floats(m), atan2)
    sine = math.sqrt(x * x + y * y + z * z)
    if sine == 0.0:
        return x, y, z   # (the identity)
    scale = _arctan2(sine, c, atan2) / sine
    return x * scale, y * scale, z * scale


def log_map_rows(m):
    """Return the rotation vectors (3, b) of valid rotations given as 9 rows (unchecked)."""
    x, y, z, c = _antisymmetric_parts(m)
    sine = np.sqrt(x * x + y * y + z * z)
    scale = np.arctan2(sine, c) / sine
    scale[sine == 0.0] = 1.0   # (the identity)
    out = np.stack([x * scale, y * scale, z * scale])
    far = np.flatnonzero(c < _ANTISYMMETRIC_COS)
    if far.size:
        out[:, far] = _rotvec_rows(rb.shepperd_rows([row[far] for row in m]))
    return out


def quaternion_from_rotation_vector(rotvec):
    """
    Return the canonical unit quaternions (``w >= 0``) of rotation vectors.

    rotvec, (3,) or (N, 3), is ``axis * angle`` in radians (never degrees); the result is
    (4,) or (N, 4), accurate for tiny angles (a series for ``sin(angle/2) / angle``) and for
    huge vectors (rescaled norms). ``InputError`` for a non-finite value or a wrong shape.

    """
    q = _rotvec_floats(rotvec)
    if q is not None:
        return ar.vector4(q)
    q, single = _quaternions_from_rotvecs(rotvec)
    return unbatch(q, single)


def matrix_from_rotation_vector(rotvec):
    """
    Return the rotation matrices, (3, 3) or (N, 3, 3), of rotation vectors (radians).

    The matrix of ``quaternion_from_rotation_vector``, with its errors.

    """
    q = _rotvec_floats(rotvec)
    if q is not None:
        return rb.matrix_from_floats(q)
    q, single = _quaternions_from_rotvecs(rotvec)
    return unbatch(ar.rm(rb.matrix_from_unit(q.T), (3, 3)), single)


def rotation_vector_from_quaternion(q_xyzw):
    """
    Return the rotation vectors ``axis * angle``, (3,) or (N, 3), of quaternions.

    The angle is in [0, pi] radians, ``2 atan2(|vec|, w)`` (accurate for tiny angles); at pi
    the sign follows the canonical quaternion. ``InputError`` names a zero or non-finite
    quaternion.

    """
    values = rb.norm_floats(q_xyzw)
    if values is not None:
        return _rotvec_of_floats(values[:4])
    arr, single = ar.read_items(q_xyzw, 'q_xyzw', (4,))
    out = np.empty((arr.shape[0], 3))
    state = {}
    with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
        for block in ar.blocks(arr.shape[0]):
            x, y, z, w, _ = rb.quaternion_block(arr, block, 'q_xyzw', state)
            out[block] = _rotvec_rows(np.stack([x, y, z, w])).T
    return unbatch(out, single)


def rotation_vector_from_matrix(R, tolerance=ar.DEFAULT_TOLERANCE):
    """
    Return the rotation vectors ``axis * angle`` (angle in [0, pi]) of rotation matrices.

    R is (3, 3) or (N, 3, 3), validated with tolerance as ``check_rotation_matrix`` does.

    """
    m = rb.rotation_floats(R, tolerance)
    if m is not None:
        return ar.vector3(log_map_floats(m))
    tol = ar.fast_tolerance(tolerance)
    if tol is None:
        rb.rotation_cm(R, tolerance, 'R')  # raises in the reference order
    arr, single = ar.read_items(R, 'R', (3, 3))
    flat = arr.reshape(-1, 9)
    out = np.empty((arr.shape[0], 3))
    with np.errstate(divide='ignore', invalid='ignore'):
        for block in ar.blocks(arr.shape[0]):
            m = rb.rotation_rows(flat, block, tol, 'R', arr)
            out[block] = log_map_rows(m).T
    return unbatch(out, single)
