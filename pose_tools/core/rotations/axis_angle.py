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

import functools

from . import _kernels as rb
from .. import _arrays as ar

__all__ = [
    'matrix_from_axis_angle', 'axis_angle_from_matrix', 'quaternion_from_axis_angle',
    'axis_angle_from_quaternion',
    'matrix_from_rotation_vector', 'rotation_vector_from_matrix',
    'quaternion_from_rotation_vector', 'rotation_vector_from_quaternion',
]

_AXIS_ANGLE_SHAPES = ((3,), ())


# --------------------------------------------------------------------------- axis-angle

def _axis_angle_quaternion(axis, angle, degrees):
    """Return the canonical unit quaternion of axis components and an angle (floats or rows)."""
    x, y, z = rb.unit_vector(axis, 'axis', 'a rotation axis')
    half = 0.5 * (angle[0] * ar.RADIANS_PER_DEGREE if degrees else angle[0])
    sin = ar.sin(half)
    return rb.canonical(x * sin, y * sin, z * sin, ar.cos(half))


def _axis_angle_inputs(axis, angle):
    return [(axis, 'axis', (3,)), (angle, 'angle', ())]


def _axis_angle(x, y, z, w, degrees):
    """Return the unit axis and the angle of a canonical unit quaternion: z axis at angle 0."""
    norm = rb.length((x, y, z))
    angle = 2.0 * ar.arctan2(norm, w)
    zero = norm == 0.0
    safe = ar.where(zero, 1.0, norm)
    axis = x / safe, y / safe, ar.where(zero, 1.0, z / safe)
    return axis, (angle * ar.DEGREES_PER_RADIAN if degrees else angle,)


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
    formula = functools.partial(_axis_angle_quaternion, degrees=degrees)
    return ar.evaluate(formula, _axis_angle_inputs(axis, angle), (4,))


def matrix_from_axis_angle(axis, angle, degrees=False):
    """
    Return the rotation matrices, (3, 3) or (N, 3, 3), of axis-angle rotations.

    The arguments and errors are those of ``quaternion_from_axis_angle``; the matrix is the
    one of that quaternion.

    """
    def formula(a, t):
        return rb.quaternion_matrix_entries(_axis_angle_quaternion(a, t, degrees))

    return ar.evaluate(formula, _axis_angle_inputs(axis, angle), (3, 3))


def axis_angle_from_quaternion(q_xyzw, degrees=False):
    """
    Return the unit axes, (3,) or (N, 3), and the angles in [0, pi] of quaternions.

    q_xyzw, (4,) or (N, 4), is normalized first; angles are radians unless degrees. At
    angle 0 the axis is arbitrary and returned as (0, 0, 1); at angle pi its sign follows
    the canonical quaternion (first nonzero component positive). ``InputError`` names a zero
    or non-finite quaternion.

    """
    def formula(q):
        return _axis_angle(*rb.canonical(*rb.unit_quaternion(q)), degrees)

    return ar.evaluate(formula, [(q_xyzw, 'q_xyzw', (4,))], _AXIS_ANGLE_SHAPES)


def axis_angle_from_matrix(R, degrees=False, tolerance=ar.DEFAULT_TOLERANCE):
    """
    Return the unit axes and the angles in [0, pi] of rotation matrices.

    Goes through the Shepperd quaternion, so at angle pi the axis comes from the symmetric
    part (R + I) and is exact, and tiny angles keep full relative accuracy. R is (3, 3) or
    (N, 3, 3), validated with tolerance as ``check_rotation_matrix`` does; the results are
    as ``axis_angle_from_quaternion`` gives them.

    """
    tolerance = ar.check_tolerance(tolerance)

    def formula(m):
        return _axis_angle(*rb.shepperd(rb.checked_rotation(m, tolerance, 'R')), degrees)

    return ar.evaluate(formula, [(R, 'R', (3, 3))], _AXIS_ANGLE_SHAPES)


# --------------------------------------------------------------------------- rotation vectors

def _rotvec_quaternion(rotvec):
    """
    Return the canonical unit quaternion of rotation vector components (floats or rows).

    ``sin(angle/2)`` and ``cos(angle/2)`` come from one tangent, ``t = tan(angle/4)``:
    ``2 t / (1 + t^2)`` and ``(1 - t^2) / (1 + t^2)``. ``sin(angle/2) / angle`` uses its
    Taylor series ``1/2 - angle^2/48 + angle^4/3840`` below 1e-4 rad.
    """
    x, y, z = rotvec
    angle = rb.length(rotvec)
    t = ar.tan(0.25 * angle)
    t_squared = t * t
    denominator = 1.0 + t_squared
    small = angle < 1e-4
    tiny = angle * angle
    scale = ar.where(small, 0.5 - tiny / 48.0 + tiny * tiny / 3840.0,
                     (t + t) / (denominator * ar.where(small, 1.0, angle)))
    return rb.canonical(x * scale, y * scale, z * scale, (1.0 - t_squared) / denominator)


def _rotvec(x, y, z, w):
    """
    Return the rotation vector, norm in [0, pi], of a canonical quaternion (need not be unit).

    ``v (2 atan2(|v|, w) / |v|)`` is scale free, and ``angle / |v| -> 2 / w`` as
    ``|v| -> 0`` keeps tiny angles accurate.
    """
    length = ar.sqrt(x * x + y * y + z * z)
    zero = length == 0.0
    scale = ar.where(zero, 2.0, 2.0 * ar.arctan2(length, w)) / ar.where(zero, w, length)
    return x * scale, y * scale, z * scale


#: Below this ``c = (tr R - 1) / 2 = cos(angle)`` (angles above 120 degrees) the log map takes
#: the axis from Shepperd's quaternion; above it from the antisymmetric part of R, whose length
#: ``sin(angle)`` is then at least 0.87 (so within 2.5 ulp of the axis).
_ANTISYMMETRIC_COS = -0.5


def log_map(m):
    """
    Return the rotation vector (angle in [0, pi]) of a valid rotation's 9 entries, unchecked.

    The log map of SO(3), floats or rows: ``v = vee(R - R^T) / 2`` has length
    ``sin(angle)`` and ``c = (tr R - 1) / 2`` is ``cos(angle)``, so the vector is
    ``v atan2(|v|, c) / |v|``; from 120 degrees on (``c < -1/2``), where ``|v|`` falls to 0
    at 180, Shepperd's quaternion gives the axis (``2 atan2(|u|, w) u / |u|``).
    """
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = m
    x, y, z = 0.5 * (r21 - r12), 0.5 * (r02 - r20), 0.5 * (r10 - r01)
    c = 0.5 * (r00 + r11 + r22 - 1.0)
    sine = ar.sqrt(x * x + y * y + z * z)
    identity = sine == 0.0
    scale = ar.where(identity, 1.0, ar.arctan2(sine, c) / ar.where(identity, 1.0, sine))
    near = x * scale, y * scale, z * scale
    far = c < _ANTISYMMETRIC_COS
    if not ar.any_true(far):
        return near
    return tuple([ar.where(far, a, b) for a, b in zip(_rotvec(*rb.shepperd(m)), near)])


def quaternion_from_rotation_vector(rotvec):
    """
    Return the canonical unit quaternions (``w >= 0``) of rotation vectors.

    rotvec, (3,) or (N, 3), is ``axis * angle`` in radians (never degrees); the result is
    (4,) or (N, 4), accurate for tiny angles (a series for ``sin(angle/2) / angle``) and for
    huge vectors (rescaled norms). ``InputError`` for a non-finite value or a wrong shape.

    """
    return ar.evaluate(_rotvec_quaternion, [(rotvec, 'rotvec', (3,))], (4,))


def matrix_from_rotation_vector(rotvec):
    """
    Return the rotation matrices, (3, 3) or (N, 3, 3), of rotation vectors (radians).

    The matrix of ``quaternion_from_rotation_vector``, with its errors.

    """
    return ar.evaluate(lambda v: rb.quaternion_matrix_entries(_rotvec_quaternion(v)),
                       [(rotvec, 'rotvec', (3,))], (3, 3))


def rotation_vector_from_quaternion(q_xyzw):
    """
    Return the rotation vectors ``axis * angle``, (3,) or (N, 3), of quaternions.

    The angle is in [0, pi] radians, ``2 atan2(|vec|, w)`` (accurate for tiny angles); at pi
    the sign follows the canonical quaternion. ``InputError`` names a zero or non-finite
    quaternion.

    """
    return ar.evaluate(lambda q: _rotvec(*rb.canonical(*rb.nonzero_quaternion(q)[:4])),
                       [(q_xyzw, 'q_xyzw', (4,))], (3,))


def rotation_vector_from_matrix(R, tolerance=ar.DEFAULT_TOLERANCE):
    """
    Return the rotation vectors ``axis * angle`` (angle in [0, pi]) of rotation matrices.

    R is (3, 3) or (N, 3, 3), validated with tolerance as ``check_rotation_matrix`` does.

    """
    tolerance = ar.check_tolerance(tolerance)
    return ar.evaluate(lambda m: log_map(rb.checked_rotation(m, tolerance, 'R')),
                       [(R, 'R', (3, 3))], (3,))
