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
Euler angles and ROS roll-pitch-yaw (the conventions are those of ``pose_tools.core.rotations``).

Sequences (``euler_sequences``): three letters from x, y, z with no axis twice in a row,
lowercase extrinsic (``'xyz'``: ``R = Rz(a3) Ry(a2) Rx(a1)``), uppercase intrinsic
(``'XYZ'``: ``R = Rx(a1) Ry(a2) Rz(a3)``), or tf_transformations' ``'sxyz'`` / ``'rxyz'``.
Each function runs one formula on one item's floats or a batch's rows (``_arrays.evaluate``);
sines, cosines and arctangents are numpy's routines for both, so an item gives the same bits
alone and in any batch.

Principal solution: Tait-Bryan middle angle in [-pi/2, pi/2], proper Euler middle angle in
[0, pi], outer angles in (-pi, pi]. Alternative: Tait-Bryan ``(a1 + pi, pi - a2, a3 + pi)``,
proper Euler ``(a1 + pi, -a2, a3 + pi)``, wrapped (the alternative outer angle of
``arctan2(y, x)`` is ``arctan2(-y, -x)``).
Gimbal lock: the middle angle within ``GIMBAL_LOCK_TOLERANCE`` of its singular value; then
the third angle is 0, the first carries the sum or difference and the alternative equals the
principal solution.
"""

import functools
import math

import numpy as np


from . import _kernels as rb
from .euler_sequences import (describe_euler_sequence, EULER_SEQUENCES, parse_euler_sequence,
                              sequence)
from .. import _arrays as ar

__all__ = [
    'EULER_SEQUENCES', 'GIMBAL_LOCK_TOLERANCE', 'parse_euler_sequence', 'describe_euler_sequence',
    'matrix_from_euler', 'quaternion_from_euler', 'euler_from_matrix', 'euler_from_quaternion',
    'quaternion_from_rpy', 'rpy_from_quaternion',
]

GIMBAL_LOCK_TOLERANCE = 1e-7
_TWO_PI = 2.0 * math.pi
_RPY_PLAN = sequence('xyz').product  # roll-pitch-yaw is 'xyz'


# --------------------------------------------------------------------------- formulas
#
# Each takes components as ``_arrays.components`` gives them: floats or numpy rows.

def _quaternion_formula(angles, plan, degrees):
    """
    Return the canonical quaternion (x, y, z, w) of Euler angles, a ProductPlan's product.

    ``q = q_i(x) q_j(y) q_k(z)`` with ``q_a(t) = (sin(t/2) e_a, cos(t/2))``.
    """
    a1, a2, a3 = angles
    if degrees:
        a1, a2, a3 = (a1 * ar.RADIANS_PER_DEGREE, a2 * ar.RADIANS_PER_DEGREE,
                      a3 * ar.RADIANS_PER_DEGREE)
    hx, hy, hz = (0.5 * a1, 0.5 * a2, 0.5 * a3) if plan.intrinsic else \
        (0.5 * a3, 0.5 * a2, 0.5 * a1)
    c1, c2, c3 = ar.cos(hx), ar.cos(hy), ar.cos(hz)
    s1, s2, s3 = ar.sin(hx), ar.sin(hy), ar.sin(hz)
    # q_i(x) q_j(y) = (v, w0) with v = s1 c2 e_i + c1 s2 e_j + sign s1 s2 e_n.
    v = (s1 * c2, c1 * s2, s1 * s2 if plan.sign > 0.0 else 0.0 - s1 * s2)
    w0 = c1 * c2
    # times q_k(z): with (k, p, r) cyclic, v x e_k = v_r e_p - v_p e_r.
    rk, rp, rr = plan.roles
    vk, vp, vr = v[rk], v[rp], v[rr]
    out = (c3 * vk + s3 * w0, c3 * vp + s3 * vr, c3 * vr - s3 * vp)
    ox, oy, oz = plan.order
    return rb.canonical(out[ox], out[oy], out[oz], c3 * w0 - s3 * vk)


def _signed(m, argument):
    """Return the signed entry of an argument, with -0.0 turned into 0.0."""
    index, sign = argument
    return m[index] + 0.0 if sign > 0.0 else 0.0 - m[index]


def _wrapped(angle):
    """Return angle, or angle + 2 pi where it is -pi (arctan2(-tiny, -1) rounds to -pi)."""
    low = angle <= -math.pi
    return ar.where(low, angle + _TWO_PI, angle) if ar.any_true(low) else angle


def _angles_formula(m, plan, degrees):
    """
    Return the principal and the alternative angles and the gimbal-lock flag of 9 entries.

    Column k of R is R_i(x) R_j(y) e_k and row i is e_i^T R_j(y) R_k(z), which give the
    middle and the outer angles (see AnglePlan). No y argument is -0.0, so every outer angle
    lies in (-pi, pi]; the alternative outer angle of ``atan2(y, x)`` is ``atan2(-y, -x)``,
    the Tait-Bryan alternative middle angle ``atan2(y, -x)`` and the proper Euler one the
    negated middle angle. At gimbal lock the third angle is 0 and the first is read from
    the lock pair; the alternative is then the principal solution.
    """
    a, b = plan.hypotenuse
    root = ar.sqrt(m[a] * m[a] + m[b] * m[b])
    (y1, x1), (y3, x3) = ([_signed(m, argument) for argument in pair]
                          for pair in (plan.first, plan.third))
    term = _signed(m, plan.middle)
    if plan.tait_bryan:
        first, third, alt_first, alt_third, middle, alt_middle = ar.each(
            np.arctan2, (y1, y3, 0.0 - y1, 0.0 - y3, term, term),
            (x1, x3, 0.0 - x1, 0.0 - x3, root, 0.0 - root))
        lock = abs(0.5 * math.pi - abs(middle)) <= GIMBAL_LOCK_TOLERANCE
    else:
        first, third, alt_first, alt_third, middle = ar.each(
            np.arctan2, (y1, y3, 0.0 - y1, 0.0 - y3, root), (x1, x3, 0.0 - x1, 0.0 - x3, term))
        alt_middle = 0.0 - middle
        lock = (middle <= GIMBAL_LOCK_TOLERANCE) | (middle >= math.pi - GIMBAL_LOCK_TOLERANCE)
    if ar.any_true(lock):
        y, x = (_signed(m, argument) for argument in plan.lock)
        first = ar.where(lock, ar.arctan2(y, x), first)
        third = ar.where(lock, 0.0, third)
        alt_first, alt_middle, alt_third = (ar.where(lock, principal, other) for principal, other
                                            in ((first, alt_first), (middle, alt_middle),
                                                (third, alt_third)))
    # The middle angles lie in [-pi/2, pi/2] and [0, pi]; the others may round to -pi.
    solutions = [_wrapped(first), middle, _wrapped(third), _wrapped(alt_first),
                 _wrapped(alt_middle), _wrapped(alt_third)]
    if degrees:
        solutions = [angle * ar.DEGREES_PER_RADIAN for angle in solutions]
    return solutions[:3], solutions[3:], (lock,)


def _solutions(outputs):
    """Return evaluate's outputs of _angles_formula with the flags as bools."""
    angles, alternative, lock = outputs
    if angles.ndim == 1:
        return angles, alternative, bool(lock)
    return angles, alternative, lock != 0.0


_SOLUTION_SHAPES = ((3,), (3,), ())


# --------------------------------------------------------------------------- public

def matrix_from_euler(angles, seq, degrees=False):
    """
    Return the rotation matrices of Euler angles.

    Parameters
    ----------
    angles : array-like, shape (3,) or (N, 3)
        Angles in the order of the letters of seq (radians unless degrees).
    seq : str
        Euler sequence: ``'xyz'`` extrinsic gives ``R = Rz(a3) Ry(a2) Rx(a1)``, ``'XYZ'``
        intrinsic gives ``R = Rx(a1) Ry(a2) Rz(a3)``; tf spelling ``'sxyz'``/``'rxyz'``.
    degrees : bool
        Whether angles are in degrees.

    Returns
    -------
    R : ndarray, shape (3, 3) or (N, 3, 3)
        The matrix of ``quaternion_from_euler``'s quaternion.

    Raises
    ------
    InputError
        For an unknown seq (field ``seq``), a non-finite angle or a wrong shape.

    """
    formula = functools.partial(_quaternion_formula, plan=sequence(seq).product, degrees=degrees)
    return ar.evaluate(lambda a: rb.quaternion_matrix_entries(formula(a)),
                       [(angles, 'angles', (3,))], (3, 3))


def quaternion_from_euler(angles, seq, degrees=False):
    """
    Return the canonical unit quaternions (``w >= 0``), (4,) or (N, 4), of Euler angles.

    ``q = q_i(a) q_j(b) q_k(c)`` of the sequence's elementary quaternions. The arguments and
    errors are those of ``matrix_from_euler``.

    """
    formula = functools.partial(_quaternion_formula, plan=sequence(seq).product, degrees=degrees)
    return ar.evaluate(formula, [(angles, 'angles', (3,))], (4,))


def euler_from_matrix(R, seq, degrees=False, tolerance=ar.DEFAULT_TOLERANCE):
    """
    Return both Euler angle solutions of rotation matrices and the gimbal-lock flags.

    Parameters
    ----------
    R : array-like, shape (3, 3) or (N, 3, 3)
        Rotation matrices.
    seq : str
        Euler sequence (see ``matrix_from_euler``).
    degrees : bool
        Whether to return degrees.
    tolerance : float
        Orthonormality tolerance of the validation.

    Returns
    -------
    angles : ndarray, shape (3,) or (N, 3)
        Principal solution: Tait-Bryan middle angle in [-pi/2, pi/2], proper Euler middle
        angle in [0, pi], outer angles in (-pi, pi].
    alternative : ndarray, shape (3,) or (N, 3)
        The other solution, Tait-Bryan ``(a1 + pi, pi - a2, a3 + pi)`` or proper Euler
        ``(a1 + pi, -a2, a3 + pi)``, wrapped to (-pi, pi]; equal to angles at gimbal lock.
    gimbal_lock : bool or ndarray of bool, shape (N,)
        True where the middle angle is within 1e-7 rad of its singular value; then the third
        angle is 0 and the first carries the sum or difference of the outer angles.

    Raises
    ------
    ValueError
        If seq is unknown or R is not a rotation matrix.

    Examples
    --------
    A proper Euler sequence locks at a middle angle of 0: the third angle is 0 and the first
    carries the sum.

    >>> angles, alternative, lock = euler_from_matrix(
    ...     matrix_from_euler([0.3, 0.0, 0.2], 'zyz'), 'zyz')
    >>> print(angles.round(6), lock)
    [0.5 0.  0. ] True

    """
    plan = sequence(seq).angles
    tol = ar.check_tolerance(tolerance)
    return _solutions(ar.evaluate(
        lambda m: _angles_formula(rb.checked_rotation(m, tol, 'R'), plan, degrees),
        [(R, 'R', (3, 3))], _SOLUTION_SHAPES))


def euler_from_quaternion(q_xyzw, seq, degrees=False):
    """
    Return both Euler angle solutions of quaternions and the gimbal-lock flags.

    q_xyzw, (4,) or (N, 4), is normalized first (``InputError`` names a zero or non-finite
    one); seq and degrees, and the three results, are those of ``euler_from_matrix``.

    """
    plan = sequence(seq).angles
    return _solutions(ar.evaluate(
        lambda q: _angles_formula(rb.quaternion_matrix(q), plan, degrees),
        [(q_xyzw, 'q_xyzw', (4,))], _SOLUTION_SHAPES))


def quaternion_from_rpy(roll, pitch, yaw):
    """
    Return the quaternions of ROS roll, pitch, yaw angles (REP 103, URDF ``rpy``).

    roll, pitch and yaw are radians about the fixed x, y and z axes,
    ``R = Rz(yaw) Ry(pitch) Rx(roll)``, i.e. Euler sequence ``'xyz'``: floats, or (N,)
    arrays of which any may be a single value paired with each of N. The result is the
    canonical unit quaternion, (4,) or (N, 4). ``InputError`` for a non-finite value or
    batch lengths that differ.

    """
    return ar.evaluate(
        lambda r, p, y: _quaternion_formula((r[0], p[0], y[0]), _RPY_PLAN, False),
        [(roll, 'roll', ()), (pitch, 'pitch', ()), (yaw, 'yaw', ())], (4,))


def rpy_from_quaternion(q_xyzw):
    """
    Return ROS roll, pitch, yaw angles of quaternions (REP 103, sequence ``'xyz'``).

    Parameters
    ----------
    q_xyzw : array-like, shape (4,) or (N, 4)
        Rotations (x, y, z, w), scalar last; normalized before use.

    Returns
    -------
    roll, pitch, yaw : float or ndarray, shape (N,)
        Principal solution in radians: pitch in [-pi/2, pi/2], roll and yaw in (-pi, pi];
        at gimbal lock (pitch = +-pi/2) yaw is 0 and roll carries the combined angle
        (use ``euler_from_quaternion`` to get the flag).

    Raises
    ------
    ValueError
        If a quaternion is zero or not finite.

    Examples
    --------
    At pitch = pi/2 only roll - yaw is defined: yaw is 0 and roll is 0.3 - 0.2.

    >>> roll, pitch, yaw = rpy_from_quaternion(quaternion_from_rpy(0.3, math.pi / 2, 0.2))
    >>> print(f'{roll:.6f} {pitch:.6f} {yaw:.6f}')
    0.100000 1.570796 0.000000

    """
    angles, _, _ = euler_from_quaternion(q_xyzw, 'xyz')
    roll, pitch, yaw = angles.T
    return roll, pitch, yaw
