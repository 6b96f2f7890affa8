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

Sequences: three letters from x, y, z with no axis twice in a row, lowercase extrinsic
(``'xyz'``: ``R = Rz(a3) Ry(a2) Rx(a1)``), uppercase intrinsic (``'XYZ'``:
``R = Rx(a1) Ry(a2) Rz(a3)``), or tf_transformations' ``'sxyz'`` / ``'rxyz'``. Internally a
sequence is used in its product form ``R = R_i(x) R_j(y) R_k(z)``: intrinsic angles are
(x, y, z), extrinsic ones (z, y, x) with the axes reversed.

Principal solution: Tait-Bryan middle angle in [-pi/2, pi/2], proper Euler middle angle in
[0, pi], outer angles in (-pi, pi]. Alternative: Tait-Bryan ``(a1 + pi, pi - a2, a3 + pi)``,
proper Euler ``(a1 + pi, -a2, a3 + pi)``, wrapped; both come from one ``arctan2`` call on six
argument pairs (the alternative outer angle of ``arctan2(y, x)`` is ``arctan2(-y, -x)``).
Gimbal lock: the middle angle within ``GIMBAL_LOCK_TOLERANCE`` of its singular value; then
the third angle is 0, the first carries the sum or difference and the alternative equals the
principal solution.
"""

import math

import numpy as np

from . import _kernels as rb
from .. import _arrays as ar
from .._arrays import as_batch, InputError, unbatch

__all__ = [
    'EULER_SEQUENCES', 'GIMBAL_LOCK_TOLERANCE', 'parse_euler_sequence', 'describe_euler_sequence',
    'matrix_from_euler', 'quaternion_from_euler', 'euler_from_matrix', 'euler_from_quaternion',
    'quaternion_from_rpy', 'rpy_from_quaternion',
]

#: The 12 Euler axis sequences (6 Tait-Bryan, then 6 proper Euler), lowercase.
EULER_SEQUENCES = ('xyz', 'xzy', 'yxz', 'yzx', 'zxy', 'zyx',
                   'xyx', 'xzx', 'yxy', 'yzy', 'zxz', 'zyz')

GIMBAL_LOCK_TOLERANCE = 1e-7
_HALF_PI = 0.5 * math.pi
_TWO_PI = 2.0 * math.pi
_DEGREES = 180.0 / math.pi
_RADIANS = math.pi / 180.0
_sqrt, _array, _arctan2 = math.sqrt, np.array, np.arctan2
_sin, _cos = math.sin, math.cos
_DEFAULT_TOLERANCE = ar.DEFAULT_TOLERANCE


# --------------------------------------------------------------------------- sequences

def _plan(ints, intrinsic):
    """
    Return the product-form plan of a sequence: where each arctan2 argument comes from.

    ``R = R_i(x) R_j(y) R_k(z)``; n is the axis other than i and j, s the sign of the
    permutation (i, j, n) of (0, 1, 2). The plan is ``(tait_bryan, hypotenuse, middle,
    first_y, first_x, third_y, third_x, lock_y, lock_x)``, flattened but for the lock pairs:
    ``hypotenuse`` is the two entries whose root sum square is the middle angle's x
    (Tait-Bryan) or y (proper Euler) argument, every other argument is an entry index of R's
    row-major entries and its sign.
    """
    i, j, k = ints if intrinsic else ints[::-1]
    n = 3 - i - j
    s = 1.0 if (j - i) % 3 == 1 else -1.0

    def entry(row, column, sign=1.0):
        return (3 * row + column, sign)

    if i != k:  # Tait-Bryan: middle = atan2(s r_ik, hypot(r_ii, r_ij))
        hypotenuse = (4 * i, 3 * i + j)
        middle = entry(i, k, s)
        x_angle = (entry(j, k, -s), entry(k, k))
        z_angle = (entry(i, j, -s), entry(i, i))
    else:  # proper Euler: middle = atan2(hypot(r_ij, r_in), r_ii)
        hypotenuse = (3 * i + j, 3 * i + n)
        middle = entry(i, i)
        x_angle = (entry(j, i), entry(n, i, -s))
        z_angle = (entry(i, j), entry(i, n, s))
    first, third = (x_angle, z_angle) if intrinsic else (z_angle, x_angle)
    # At gimbal lock the third angle of the sequence (z when intrinsic, x when extrinsic) is 0
    # and the other outer angle is read from column j (R e_j = R_i(x) e_j) or row j.
    if intrinsic:
        lock = (entry(n, j, s), entry(j, j))
    elif i != k:
        lock = (entry(j, i, s), entry(j, j))
    else:
        lock = (entry(j, n, -s), entry(j, j))
    return (i != k,) + hypotenuse + middle + first[0] + first[1] + third[0] + third[1] + lock


def _product_plan(i, j, k, intrinsic):
    """
    Return the plan of ``q = q_i(x) q_j(y) q_k(z)`` for _quaternion_rows.

    ``(sign, intrinsic, rk, rp, rr, ox, oy, oz)``: sign is that of the permutation (i, j, n)
    with n the third axis; the roles rk, rp, rr say where v_k, v_p, v_r sit in
    (v_i, v_j, v_n) for the cyclic (k, p, r); the order ox, oy, oz where the x, y, z
    components sit in (k, p, r).
    """
    n = 3 - i - j
    p, r = (k + 1) % 3, (k + 2) % 3
    by_axis = {i: 0, j: 1, n: 2}
    roles = (by_axis[k], by_axis[p], by_axis[r])
    order = tuple((k, p, r).index(axis) for axis in range(3))
    return (1.0 if (j - i) % 3 == 1 else -1.0, intrinsic) + roles + order


def _build_sequence_table():
    table = {}
    for axes in EULER_SEQUENCES:
        ints = tuple('xyz'.index(letter) for letter in axes)
        for spelling, intrinsic in ((axes, False), (axes.upper(), True),
                                    ('s' + axes, False), ('r' + axes, True)):
            i, j, k = ints if intrinsic else ints[::-1]
            table[spelling] = (axes, intrinsic, _plan(ints, intrinsic),
                               _product_plan(i, j, k, intrinsic))
    return table


_SEQUENCE_TABLE = _build_sequence_table()
_VALID_FORMS = (
    'expected 3 letters from x, y, z with no axis twice in a row: lowercase for extrinsic '
    "(fixed axes, e.g. 'xyz'), uppercase for intrinsic (rotating axes, e.g. 'ZYX'), never "
    "mixed, or the tf_transformations spelling with 's' (static = extrinsic, 'sxyz') or 'r' "
    "(rotating = intrinsic, 'rzyz') in front; the 12 sequences are "
    + ', '.join(EULER_SEQUENCES))


def _sequence(seq):
    entry = _SEQUENCE_TABLE.get(seq) if isinstance(seq, str) else None
    if entry is None:
        raise InputError('seq', f': unknown Euler sequence {seq!r}; {_VALID_FORMS}')
    return entry


def _euler_plan(seq):
    """Return the arctan2 plan of seq (see _plan); raises like _sequence for a bad seq."""
    try:
        return _SEQUENCE_TABLE[seq][2]
    except (KeyError, TypeError):
        return _sequence(seq)[2]


def _quaternion_plan(seq):
    """Return the product plan of seq (see _product_plan)."""
    return _sequence(seq)[3]


def parse_euler_sequence(seq):
    """
    Parse an Euler sequence in scipy or tf_transformations spelling.

    Parameters
    ----------
    seq : str
        ``'xyz'`` (extrinsic), ``'XYZ'`` (intrinsic), ``'sxyz'`` (= ``'xyz'``) or
        ``'rxyz'`` (= ``'XYZ'``), for any of the 12 axis sequences.

    Returns
    -------
    axes : str
        The three axis letters, lowercase, in the order of the angles, e.g. ``'zyz'``.
    intrinsic : bool
        True for rotating (current) axes, False for fixed (static) axes.

    Raises
    ------
    ValueError
        For anything else (mixed case, an axis twice in a row, wrong length, empty, not a
        string); the message lists the valid forms.

    """
    axes, intrinsic = _sequence(seq)[:2]
    return axes, intrinsic


def describe_euler_sequence(seq):
    """
    Describe an Euler sequence in words and as a matrix product.

    Parameters
    ----------
    seq : str
        Euler sequence (see ``parse_euler_sequence``).

    Returns
    -------
    text : str
        E.g. ``"xyz: extrinsic (fixed axes) x, then y, then z; R = Rz(a3) Ry(a2) Rx(a1)"``.

    """
    axes, intrinsic = _sequence(seq)[:2]
    scipy_name = axes.upper() if intrinsic else axes
    name = seq if seq == scipy_name else f'{seq} (= {scipy_name})'
    factors = [f'R{letter}(a{n})' for n, letter in enumerate(axes, start=1)]
    if intrinsic:
        steps = f"{axes[0]}, then {axes[1]}', then {axes[2]}''"
        return f'{name}: intrinsic (rotating axes) {steps}; R = {" ".join(factors)}'
    steps = f'{axes[0]}, then {axes[1]}, then {axes[2]}'
    return f'{name}: extrinsic (fixed axes) {steps}; R = {" ".join(reversed(factors))}'


# --------------------------------------------------------------------------- formulas
#
# Each takes the 9 row-major entries of a rotation matrix as floats or as numpy rows.

def _signed(m, argument):
    """Return the signed entry of an argument, with -0.0 turned into 0.0 (floats or rows)."""
    index, sign = argument
    return m[index] + 0.0 if sign > 0.0 else 0.0 - m[index]


def _arguments(m, plan, sqrt):
    """
    Return the arctan2 arguments (ys, xs) of both solutions, six pairs, lock ignored.

    The pairs give the principal (first, middle, third) and the alternative (first, middle,
    third) angles. Column k of R is R_i(x) R_j(y) e_k and row i is e_i^T R_j(y) R_k(z),
    which give the middle and the outer angles. No y argument is -0.0, so every outer angle
    lies in (-pi, pi]; the alternative outer angle of ``atan2(y, x)`` is ``atan2(-y, -x)``
    and the Tait-Bryan alternative middle angle ``atan2(y, -x)``. For proper Euler
    sequences the alternative middle angle is replaced by the negated middle angle after
    the call.
    """
    tait_bryan, a, b, mid, mid_sign, y1, y1_sign, x1, x1_sign, y3, y3_sign, x3, x3_sign, \
        _, _ = plan
    root = sqrt(m[a] * m[a] + m[b] * m[b])
    # Signed entries inline (as _signed does, without a call per argument).
    if tait_bryan:
        y_mid = m[mid] + 0.0 if mid_sign > 0.0 else 0.0 - m[mid]
        x_mid, alt_x_mid = root, 0.0 - root
    else:
        y_mid, x_mid = root, m[mid]
        alt_x_mid = x_mid
    y1 = m[y1] + 0.0 if y1_sign > 0.0 else 0.0 - m[y1]
    x1 = m[x1] + 0.0 if x1_sign > 0.0 else 0.0 - m[x1]
    y3 = m[y3] + 0.0 if y3_sign > 0.0 else 0.0 - m[y3]
    x3 = m[x3] + 0.0 if x3_sign > 0.0 else 0.0 - m[x3]
    return ((y1, y_mid, y3, 0.0 - y1, y_mid, 0.0 - y3),
            (x1, x_mid, x3, 0.0 - x1, alt_x_mid, 0.0 - x3))


def _locked(middle, tait_bryan):
    """Tell whether a middle angle (float or row) is at gimbal lock."""
    if tait_bryan:
        return abs(_HALF_PI - abs(middle)) <= GIMBAL_LOCK_TOLERANCE
    return (middle <= GIMBAL_LOCK_TOLERANCE) | (middle >= math.pi - GIMBAL_LOCK_TOLERANCE)


class _EulerOutput:
    """The output arrays of a batch and the scratch rows of its blocks."""

    def __init__(self, count, degrees):
        self.angles = np.empty((count, 3))
        self.alternative = np.empty((count, 3))
        self.lock = np.empty(count, dtype=bool)
        self.degrees = degrees

    def write(self, block, m, plan):
        """Solve the 9 rows m of the items of block and write the results."""
        angles, alternative = self.angles[block], self.alternative[block]
        columns = (angles[:, 0], angles[:, 1], angles[:, 2],
                   alternative[:, 0], alternative[:, 1], alternative[:, 2])
        y_args, x_args = _arguments(m, plan, np.sqrt)
        for column, y, x in zip(columns, y_args, x_args):
            # Elementwise, straight into the output: the values of one call on all pairs.
            np.arctan2(y, x, out=column)
        middle = columns[1]
        tait_bryan = plan[0]
        if not tait_bryan:
            np.subtract(0.0, middle, out=columns[4])
        lock = _locked(middle, tait_bryan)
        if lock.any():
            y, x = _signed(m, plan[13]), _signed(m, plan[14])
            columns[0][lock] = np.arctan2(y[lock], x[lock])
            columns[2][lock] = 0.0
            alternative[lock] = angles[lock]
        for solution in (angles, alternative):
            low = solution <= -math.pi  # arctan2(-tiny, -1) rounds to -pi: wrap to pi
            if low.any():
                solution[low] += _TWO_PI
            if self.degrees:
                solution *= _DEGREES
        self.lock[block] = lock

    def result(self, single):
        if single:
            return self.angles[0], self.alternative[0], bool(self.lock[0])
        return self.angles, self.alternative, self.lock


def _euler_solution(values, plan, degrees):
    """
    Return the principal and the alternative angles (two 3-tuples) of one item, or None.

    values are the six arctan2 results of the item's ``_arguments`` (floats); the fix-ups
    are those of ``_EulerOutput.write``. None at gimbal lock and when an angle rounded to
    -pi: the batch path decides those.
    """
    first, middle, third, alt_first, alt_middle, alt_third = values
    tait_bryan = plan[0]
    if _locked(middle, tait_bryan) or first <= -math.pi or third <= -math.pi \
            or alt_first <= -math.pi or alt_middle <= -math.pi or alt_third <= -math.pi:
        return None
    if not tait_bryan:
        alt_middle = 0.0 - middle
    if degrees:
        return ((first * _DEGREES, middle * _DEGREES, third * _DEGREES),
                (alt_first * _DEGREES, alt_middle * _DEGREES, alt_third * _DEGREES))
    return (first, middle, third), (alt_first, alt_middle, alt_third)


def _euler_floats(m, plan, degrees):
    """
    Return the Euler solution of 9 floats as the batch rows give it, or None (rare cases).

    One numpy arctan2 call on the six pairs (as in the batch), then ``_euler_solution``.
    """
    y_args, x_args = _arguments(m, plan, _sqrt)
    solution = _euler_solution(_arctan2(_array(y_args), _array(x_args)).tolist(), plan, degrees)
    if solution is None:
        return None
    return ar.vector3(solution[0]), ar.vector3(solution[1]), False


def _quaternion_rows(a1, a2, a3, plan, sin, cos):
    """
    Return the quaternion (x, y, z, w) of Euler angles in radians, not yet canonical.

    ``q = q_i(x) q_j(y) q_k(z)`` with ``q_a(t) = (sin(t/2) e_a, cos(t/2))``. Works on floats
    (sin and cos from math) and rows (from numpy); the two agree bitwise (the C library's).
    """
    sign, intrinsic, rk, rp, rr, ox, oy, oz = plan
    x, y, z = (a1, a2, a3) if intrinsic else (a3, a2, a1)
    hx, hy, hz = 0.5 * x, 0.5 * y, 0.5 * z
    c1, s1, c2, s2, c3, s3 = cos(hx), sin(hx), cos(hy), sin(hy), cos(hz), sin(hz)
    # q_i(x) q_j(y) = (v, w0) with v = s1 c2 e_i + c1 s2 e_j + sign s1 s2 e_n.
    v = (s1 * c2, c1 * s2, s1 * s2 if sign > 0.0 else 0.0 - s1 * s2)
    w0 = c1 * c2
    # times q_k(z): with (k, p, r) cyclic, v x e_k = v_r e_p - v_p e_r.
    vk, vp, vr = v[rk], v[rp], v[rr]
    out = (c3 * vk + s3 * w0, c3 * vp + s3 * vr, c3 * vr - s3 * vp)
    return out[ox], out[oy], out[oz], c3 * w0 - s3 * vk


_RPY_PLAN = _quaternion_plan('xyz')  # roll-pitch-yaw is 'xyz'


def _quaternion_floats(angles, plan, degrees):
    """Return the canonical quaternion of 3 float angles, or None (the batch path decides)."""
    a1, a2, a3 = angles
    if degrees:
        a1, a2, a3 = a1 * _RADIANS, a2 * _RADIANS, a3 * _RADIANS
    if not math.isfinite(a1 + a2 + a3):
        return None
    return rb.canonical_floats(*_quaternion_rows(a1, a2, a3, plan, _sin, _cos))


def _angles_block(arr, block, full):
    """Return the 3 rows of arr[block] (radians or degrees), checked finite."""
    rows = arr[block].T
    if not np.isfinite(rows).all():
        as_batch(full, 'angles', (3,))  # raises for the first bad item
    return rows


def _quaternions_from_angles(angles, seq, degrees):
    """Return the canonical quaternions (N, 4) of Euler angles and the single flag."""
    plan = _quaternion_plan(seq)
    arr, single = ar.read_items(angles, 'angles', (3,))
    out = np.empty((arr.shape[0], 4))
    for block in ar.blocks(arr.shape[0]):
        a1, a2, a3 = _angles_block(arr, block, angles)
        if degrees:
            a1, a2, a3 = a1 * _RADIANS, a2 * _RADIANS, a3 * _RADIANS
        rows = _quaternion_rows(a1, a2, a3, plan, np.sin, np.cos)
        out[block] = rb.canonicalize(np.stack(rows)).T
    return out, single


def _quaternion_of_euler(angles, seq, degrees):
    """Return the 4 floats of one item's quaternion and None, or the (N, 4) batch, single."""
    values = ar.floats3(angles)
    if values is not None:
        q = _quaternion_floats(values, _quaternion_plan(seq), degrees)
        if q is not None:
            return q, None
    return _quaternions_from_angles(angles, seq, degrees)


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
    q, single = _quaternion_of_euler(angles, seq, degrees)
    if single is None:
        return rb.matrix_from_floats(q)
    return unbatch(ar.rm(rb.matrix_from_unit(q.T), (3, 3)), single)


def quaternion_from_euler(angles, seq, degrees=False):
    """
    Return the canonical unit quaternions (``w >= 0``), (4,) or (N, 4), of Euler angles.

    ``q = q_i(a) q_j(b) q_k(c)`` of the sequence's elementary quaternions. The arguments and
    errors are those of ``matrix_from_euler``.

    """
    q, single = _quaternion_of_euler(angles, seq, degrees)
    return np.array(q) if single is None else unbatch(q, single)


def euler_from_matrix(R, seq, degrees=False, tolerance=_DEFAULT_TOLERANCE):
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
    plan = _euler_plan(seq)
    m = rb.rotation_floats(R, tolerance)
    if m is not None:
        result = _euler_floats(m, plan, degrees)
        if result is not None:
            return result
    tol = ar.fast_tolerance(tolerance)
    if tol is None:
        rb.rotation_cm(R, tolerance, 'R')  # raises in the reference order
    arr, single = ar.read_items(R, 'R', (3, 3))
    flat = arr.reshape(-1, 9)
    out = _EulerOutput(arr.shape[0], degrees)
    for block in ar.blocks(arr.shape[0]):
        out.write(block, rb.rotation_rows(flat, block, tol, 'R', arr), plan)
    return out.result(single)


def euler_from_quaternion(q_xyzw, seq, degrees=False):
    """
    Return both Euler angle solutions of quaternions and the gimbal-lock flags.

    q_xyzw, (4,) or (N, 4), is normalized first (``InputError`` names a zero or non-finite
    one); seq and degrees, and the three results, are those of ``euler_from_matrix``.

    """
    plan = _euler_plan(seq)
    values = ar.floats4(q_xyzw)
    if values is not None:
        x, y, z, w = values
        n = x * x + y * y + z * z + w * w  # rb.squared_norm, inlined
        if rb.SAFE_LOW < n < rb.SAFE_HIGH:
            result = _euler_floats(rb.matrix_entries(x, y, z, w, 2.0 / n), plan, degrees)
            if result is not None:
                return result
    arr, single = ar.read_items(q_xyzw, 'q_xyzw', (4,))
    out = _EulerOutput(arr.shape[0], degrees)
    state = {}
    with np.errstate(over='ignore', invalid='ignore'):
        for block in ar.blocks(arr.shape[0]):
            x, y, z, w, n = rb.quaternion_block(arr, block, 'q_xyzw', state)
            out.write(block, rb.matrix_entries(x, y, z, w, 2.0 / n), plan)
    return out.result(single)


def quaternion_from_rpy(roll, pitch, yaw):
    """
    Return the quaternions of ROS roll, pitch, yaw angles (REP 103, URDF ``rpy``).

    roll, pitch and yaw are radians about the fixed x, y and z axes,
    ``R = Rz(yaw) Ry(pitch) Rx(roll)``, i.e. Euler sequence ``'xyz'``: floats, or (N,)
    arrays of which any may be a single value paired with each of N. The result is the
    canonical unit quaternion, (4,) or (N, 4). ``InputError`` for a non-finite value or
    batch lengths that differ.

    """
    if isinstance(roll, float) and isinstance(pitch, float) and isinstance(yaw, float):
        q = _quaternion_floats((roll, pitch, yaw), _RPY_PLAN, False)  # np.float64 too
        if q is not None:
            return ar.vector4(q)
    names = ('roll', 'pitch', 'yaw')
    parts = [as_batch(value, name, ()) for value, name in zip((roll, pitch, yaw), names)]
    count = ar.common_count(*((batch.shape[0], name) for (batch, _), name in zip(parts, names)))
    angles = np.empty((count, 3))
    for column, (batch, _) in enumerate(parts):
        angles[:, column] = batch
    single = all(part_single for _, part_single in parts)
    q, _ = _quaternions_from_angles(angles, 'xyz', False)
    return unbatch(q, single)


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
