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
Rotations in pure numpy: matrices, quaternions, Euler angles, axis-angle, rotation vectors.

Conventions
-----------
Glossary
    ``matrix`` / ``R``: rotation matrix, shape (3, 3), ``R @ R.T = I`` and ``det(R) = +1``.
    ``q_xyzw``: quaternion, shape (4,), order (x, y, z, w), scalar LAST, the field order of
    ``geometry_msgs/Quaternion``. Use ``quaternion_wxyz_from_xyzw`` /
    ``quaternion_xyzw_from_wxyz`` to talk to scalar-first libraries.
    ``axis, angle``: unit axis, shape (3,), and angle (radians unless ``degrees=True``).
    ``rotvec``: rotation vector ``axis * angle``, shape (3,), always radians.
    ``angles, seq``: three Euler angles, in the order of the letters of ``seq``.
Frames and vectors
    Rotations are active and act on column vectors: ``v_rotated = R @ v``. Frames are
    right-handed (REP 103: x forward, y left, z up). Angles are radians unless a
    ``degrees=True`` flag says otherwise (Euler and axis-angle angles only).
Quaternions
    ``q`` and ``-q`` are the same rotation (double cover). Every conversion that returns a
    quaternion returns the canonical unit one: ``w >= 0``, and when ``w == 0`` the first
    nonzero of x, y, z is positive. Non-unit input quaternions are normalized; a zero
    quaternion is rejected. The algebra functions (multiply, conjugate, inverse, normalize)
    keep the sign they compute.
Euler sequences (scipy spelling, also accepted in tf_transformations spelling)
    Three letters from x, y, z, no axis twice in a row: 6 Tait-Bryan (xyz, ...) and
    6 proper Euler (zyz, ...) sequences. Lowercase ``'xyz'`` is extrinsic (fixed axes):
    rotate about x, then about the fixed y, then the fixed z, so
    ``R = Rz(a3) Ry(a2) Rx(a1)``. Uppercase ``'XYZ'`` is intrinsic (rotating axes):
    ``R = Rx(a1) Ry(a2) Rz(a3)``. tf_transformations' ``'sxyz'`` (static) equals ``'xyz'``
    and ``'rzyz'`` (rotating) equals ``'ZYZ'``, with the same angle order.
    ROS roll-pitch-yaw (REP 103, URDF ``rpy``) is ``'xyz'`` = ``'ZYX'`` with reversed
    angles: ``R = Rz(yaw) Ry(pitch) Rx(roll)``.
Euler solution ranges
    Principal solution: Tait-Bryan middle angle in [-pi/2, pi/2], proper Euler middle angle
    in [0, pi], outer angles in (-pi, pi]. The alternative solution is Tait-Bryan
    ``(a1 + pi, pi - a2, a3 + pi)`` and proper Euler ``(a1 + pi, -a2, a3 + pi)``, wrapped.
    Gimbal lock: the middle angle is within 1e-7 rad of its singular value (+-pi/2, or
    0 / pi); then the third angle is 0, the first carries the sum or difference, the
    alternative equals the principal solution and the flag is True.
Validation
    A matrix is a rotation when ``max|R^T R - I| <= tolerance`` (1e-6 by default) and
    ``det R > 0``. Every function accepts one item or an (N, ...) batch and returns the
    same layout; inputs are never modified. Bad input raises ``ValueError`` naming the
    argument, prefixed ``item K: `` (0-based) for a batch item.
Modules
    This module holds matrices, quaternion algebra and the quaternion <-> matrix
    conversions, and re-exports ``pose_tools.core.euler`` (Euler angles, roll-pitch-yaw) and
    ``pose_tools.core.axis_angle`` (axis-angle, rotation vectors), so its ``__all__`` is the
    whole rotation API. Batches run blockwise in numpy; one quaternion or matrix given as a
    (4,) / (3, 3) float64 array or as plain floats takes a float fast path with bitwise the
    same result (see ``_rotation_base``), and so do the items of a float64 batch of at most
    16 (``SMALL_BATCH``) in the quaternion <-> matrix conversions.
"""

import math

import numpy as np

from . import _rotation_base as rb
from ._validation import as_batch, first_bad, item_prefix, unbatch
from .axis_angle import *  # noqa: F401,F403
from .axis_angle import __all__ as _AXIS_ANGLE_NAMES
from .euler import *  # noqa: F401,F403
from .euler import __all__ as _EULER_NAMES

__all__ = [
    'matrix_about_x', 'matrix_about_y', 'matrix_about_z',
    'is_rotation_matrix', 'check_rotation_matrix', 'nearest_rotation_matrix',
    'quaternion_multiply', 'quaternion_conjugate', 'quaternion_norm', 'quaternion_inverse',
    'quaternion_normalize', 'quaternion_canonical', 'rotate_vectors',
    'quaternion_angular_distance', 'matrix_angular_distance',
    'matrix_from_quaternion', 'quaternion_from_matrix',
    'quaternion_wxyz_from_xyzw', 'quaternion_xyzw_from_wxyz',
] + list(_EULER_NAMES) + list(_AXIS_ANGLE_NAMES)

_DEFAULT_TOLERANCE = rb.DEFAULT_TOLERANCE
_SAFE_LOW, _SAFE_HIGH = rb.SAFE_LOW, rb.SAFE_HIGH
_floats4, _floats9 = rb.floats4, rb.floats9
_matrix_entries, _shepperd_floats = rb.matrix_entries, rb.shepperd_floats
_is_rotation_floats, _fast_tolerance = rb.is_rotation_floats, rb.fast_tolerance
_vector4, _small_batch = rb.vector4, rb.small_batch
_pack4, _pack9, _empty = rb.PACK4, rb.PACK9, np.empty


def _angles_from_unit(q):
    """Return the rotation angles in [0, pi] of unit (4, N) quaternions."""
    return 2.0 * np.arctan2(np.sqrt(rb.sum_squares(q[:3])), np.abs(q[3]))


# --------------------------------------------------------------------------- matrices

def _elementary(angle, axis):
    comp, single = rb.batch_cm(angle, 'angle', ())
    c, s = np.cos(comp[0]), np.sin(comp[0])
    i, j = (axis + 1) % 3, (axis + 2) % 3
    m = np.zeros((9, comp.shape[1]))
    m[4 * axis] = 1.0
    m[4 * i] = c
    m[4 * j] = c
    m[3 * i + j] = -s
    m[3 * j + i] = s
    return unbatch(rb.rm(m, (3, 3)), single)


def matrix_about_x(angle):
    """
    Return the elementary rotation about the x axis.

    Parameters
    ----------
    angle : float or array-like, shape (N,)
        Rotation angle in radians (right-hand rule).

    Returns
    -------
    R : ndarray, shape (3, 3) or (N, 3, 3)
        ``[[1, 0, 0], [0, c, -s], [0, s, c]]``.

    """
    return _elementary(angle, 0)


def matrix_about_y(angle):
    """
    Return the elementary rotation about the y axis.

    Parameters
    ----------
    angle : float or array-like, shape (N,)
        Rotation angle in radians (right-hand rule).

    Returns
    -------
    R : ndarray, shape (3, 3) or (N, 3, 3)
        ``[[c, 0, s], [0, 1, 0], [-s, 0, c]]``.

    """
    return _elementary(angle, 1)


def matrix_about_z(angle):
    """
    Return the elementary rotation about the z axis.

    Parameters
    ----------
    angle : float or array-like, shape (N,)
        Rotation angle in radians (right-hand rule).

    Returns
    -------
    R : ndarray, shape (3, 3) or (N, 3, 3)
        ``[[c, -s, 0], [s, c, 0], [0, 0, 1]]``.

    """
    return _elementary(angle, 2)


def is_rotation_matrix(R, tolerance=_DEFAULT_TOLERANCE):
    """
    Test whether R is a rotation matrix.

    Parameters
    ----------
    R : array-like, shape (3, 3) or (N, 3, 3)
        Candidate matrices.
    tolerance : float
        Largest accepted ``max|R^T R - I|``.

    Returns
    -------
    ok : bool or ndarray of bool, shape (N,)
        True where R is finite, orthonormal within tolerance and ``det R > 0``.

    Raises
    ------
    ValueError
        If R does not have shape (3, 3) or (N, 3, 3), or tolerance is invalid.

    """
    m, tol = _floats9(R), rb.fast_tolerance(tolerance)
    if m is not None and tol is not None:
        return rb.is_rotation_floats(m, tol)  # as the rows below decide (False for NaN)
    tolerance = rb.check_tolerance(tolerance)
    batch, single = rb.read_items(R, 'R', (3, 3))  # non-finite values pass: a predicate
    m = rb.cm(batch)
    with np.errstate(all='ignore'):
        ok = (rb.orthonormality_errors(m) <= tolerance) & (rb.determinant(m) > 0.0)
    return bool(ok[0]) if single else ok


def check_rotation_matrix(R, tolerance=_DEFAULT_TOLERANCE, name='matrix'):
    """
    Validate rotation matrices and return them as a float64 copy.

    Parameters
    ----------
    R : array-like, shape (3, 3) or (N, 3, 3)
        Candidate matrices.
    tolerance : float
        Largest accepted ``max|R^T R - I|``.
    name : str
        Name used in error messages.

    Returns
    -------
    R : ndarray, shape (3, 3) or (N, 3, 3)
        A new float64 array (same layout as the input).

    Raises
    ------
    ValueError
        If R has the wrong shape, is not finite, is not orthonormal within tolerance (the
        message quotes ``max|R^T R - I|`` and the tolerance) or has ``det <= 0`` (a
        reflection). Batch messages start with ``item K: ``.

    """
    m = rb.rotation_floats(R, tolerance)
    if m is not None:
        out = _empty((3, 3))
        _pack9(out, 0, *m)
        return out
    batch, single = as_batch(R, name, (3, 3))
    rb.check_rotation(rb.cm(batch), rb.check_tolerance(tolerance), name)
    return unbatch(batch, single)


def nearest_rotation_matrix(M):
    """
    Return the rotation matrix nearest to M in the Frobenius norm.

    Uses the SVD ``M = U S V^T`` and returns ``U diag(1, 1, det(U V^T)) V^T`` (the
    orthogonal Procrustes solution with the determinant corrected).

    Parameters
    ----------
    M : array-like, shape (3, 3) or (N, 3, 3)
        Approximately orthonormal matrices, e.g. accumulated products or noisy estimates.

    Returns
    -------
    R : ndarray, shape (3, 3) or (N, 3, 3)
        Rotation matrices.

    Raises
    ------
    ValueError
        If M is not finite or has ``det M <= 0`` (a reflection or singular matrix has no
        meaningful nearest rotation).

    """
    batch, single = as_batch(M, 'M', (3, 3))
    return unbatch(_nearest_rotation_batch(batch, 'M'), single)


def _nearest_rotation_batch(M, name):
    # The nearest rotation does not depend on the scale: each matrix is scaled by a power of
    # two (exactly) so that its determinant neither overflows nor underflows.
    _, exponents = np.frexp(np.abs(M).max(axis=(1, 2)))
    M = np.ldexp(M, -exponents[:, None, None])
    dets = rb.determinant(rb.cm(M))
    bad = first_bad(~(dets > 0.0))
    if bad is not None:
        kind = 'a reflection' if dets[bad] < 0.0 else 'singular'
        with np.errstate(over='ignore', under='ignore'):
            det = float(np.ldexp(dets[bad], 3 * exponents[bad]))  # of the input
        raise ValueError(f'{item_prefix(bad, M.shape[0])}{name} is {kind} (det = '
                         f'{det:.6g}); only matrices with det > 0 can be '
                         'orthonormalized to a rotation')
    u, _, vt = np.linalg.svd(M)
    R = np.matmul(u, vt)
    flip = rb.determinant(rb.cm(R)) < 0.0
    if flip.any():  # defensive: det M > 0 already implies det(U V^T) = +1
        u[flip, :, 2] *= -1.0
        R[flip] = np.matmul(u[flip], vt[flip])
    return R


def matrix_angular_distance(R1, R2, tolerance=_DEFAULT_TOLERANCE):
    """
    Return the angle of the rotation ``R1^T R2`` between two orientations.

    Parameters
    ----------
    R1, R2 : array-like, shape (3, 3) or (N, 3, 3)
        Rotation matrices; one matrix is compared with each of N.
    tolerance : float
        Orthonormality tolerance of the validation.

    Returns
    -------
    angle : float or ndarray, shape (N,)
        Radians in [0, pi].

    Raises
    ------
    ValueError
        If a matrix is not a rotation or the batch lengths differ.

    """
    m1, s1 = rb.rotation_cm(R1, tolerance, 'R1')
    m2, s2 = rb.rotation_cm(R2, tolerance, 'R2')
    rb.common_count((m1.shape[1], 'R1'), (m2.shape[1], 'R2'))
    # R1^T R2, entry (a, b) = sum_k R1[k, a] R2[k, b].
    relative = np.stack([m1[a] * m2[b] + m1[3 + a] * m2[3 + b] + m1[6 + a] * m2[6 + b]
                         for a in range(3) for b in range(3)])
    return unbatch(_angles_from_unit(rb.quaternion_from_valid_matrix(relative)), s1 and s2)


# --------------------------------------------------------------------------- quaternions

def quaternion_multiply(q1_xyzw, q2_xyzw):
    """
    Return the Hamilton product ``q1 * q2`` (apply q2 first, then q1).

    Parameters
    ----------
    q1_xyzw, q2_xyzw : array-like, shape (4,) or (N, 4)
        Quaternions (x, y, z, w), scalar last; one quaternion pairs with each of N.

    Returns
    -------
    q_xyzw : ndarray, shape (4,) or (N, 4)
        Product (x, y, z, w); not normalized, sign as computed. ``i^2 = j^2 = k^2 = ijk
        = -1`` and ``w = w1 w2 - x1 x2 - y1 y2 - z1 z2``.

    Raises
    ------
    ValueError
        If a shape is wrong, a value is not finite or the batch lengths differ.

    """
    a, b = _floats4(q1_xyzw), _floats4(q2_xyzw)
    if a is not None and b is not None:
        product = rb.hamilton(a, b)
        if math.isfinite(sum(product)):  # else a value was not finite or the product overflowed
            return _vector4(product)
    q1, s1 = rb.batch_cm(q1_xyzw, 'q1_xyzw', (4,))
    q2, s2 = rb.batch_cm(q2_xyzw, 'q2_xyzw', (4,))
    rb.common_count((q1.shape[1], 'q1_xyzw'), (q2.shape[1], 'q2_xyzw'))
    return unbatch(rb.rm(rb.multiply(q1, q2), (4,)), s1 and s2)


def quaternion_conjugate(q_xyzw):
    """
    Return the conjugate quaternion (-x, -y, -z, w).

    Parameters
    ----------
    q_xyzw : array-like, shape (4,) or (N, 4)
        Quaternions (x, y, z, w), scalar last.

    Returns
    -------
    q_xyzw : ndarray, shape (4,) or (N, 4)
        Conjugates; for a unit quaternion this is the inverse rotation.

    """
    batch, single = as_batch(q_xyzw, 'q_xyzw', (4,))
    batch[:, :3] = 0.0 - batch[:, :3]
    return unbatch(batch, single)


def quaternion_norm(q_xyzw):
    """
    Return the Euclidean norm of quaternions.

    Parameters
    ----------
    q_xyzw : array-like, shape (4,) or (N, 4)
        Quaternions (x, y, z, w), scalar last.

    Returns
    -------
    norm : float or ndarray, shape (N,)
        ``sqrt(x^2 + y^2 + z^2 + w^2)``, computed without overflow or underflow.

    """
    values = rb.norm_floats(q_xyzw)
    if values is not None:
        return np.float64(values[4])
    comp, single = rb.batch_cm(q_xyzw, 'q_xyzw', (4,))
    return unbatch(rb.norms(comp), single)


def quaternion_inverse(q_xyzw):
    """
    Return the multiplicative inverse ``conj(q) / |q|^2``.

    Parameters
    ----------
    q_xyzw : array-like, shape (4,) or (N, 4)
        Nonzero quaternions (x, y, z, w), scalar last.

    Returns
    -------
    q_xyzw : ndarray, shape (4,) or (N, 4)
        Inverses, so that ``q * inverse(q) = (0, 0, 0, 1)``.

    Raises
    ------
    ValueError
        If a quaternion is zero or not finite.

    """
    values = rb.norm_floats(q_xyzw)
    if values is not None:  # the float path of the rows below
        x, y, z, w, n = values
        return _vector4(((0.0 - x / n) / n, (0.0 - y / n) / n, (0.0 - z / n) / n,
                         (w / n) / n))
    comp, single = rb.batch_cm(q_xyzw, 'q_xyzw', (4,))
    norms = rb.norms(comp)
    unit = rb.normalized(comp, 'q_xyzw', 'a quaternion to invert')
    return unbatch(rb.rm(rb.conjugate(unit) / norms, (4,)), single)


def quaternion_normalize(q_xyzw):
    """
    Return quaternions scaled to unit norm (the sign is kept).

    Parameters
    ----------
    q_xyzw : array-like, shape (4,) or (N, 4)
        Nonzero quaternions (x, y, z, w), scalar last.

    Returns
    -------
    q_xyzw : ndarray, shape (4,) or (N, 4)
        Unit quaternions.

    Raises
    ------
    ValueError
        If a quaternion is zero or not finite.

    """
    unit = rb.unit_floats(q_xyzw)
    if unit is not None:
        return _vector4(unit)
    q, single = rb.quaternion_cm(q_xyzw, 'q_xyzw')
    return unbatch(rb.rm(q, (4,)), single)


def quaternion_canonical(q_xyzw):
    """
    Return the sign-canonical form of quaternions (the norm is kept).

    The rule: ``w > 0``; if ``w == 0``, the first nonzero of x, y, z is positive. q and -q
    are the same rotation, so this picks one representative deterministically.

    Parameters
    ----------
    q_xyzw : array-like, shape (4,) or (N, 4)
        Quaternions (x, y, z, w), scalar last.

    Returns
    -------
    q_xyzw : ndarray, shape (4,) or (N, 4)
        q or -q, whichever satisfies the rule (the zero quaternion stays zero).

    """
    values = rb.finite_floats(q_xyzw, _floats4)
    if values is not None:
        return _vector4(rb.canonical_floats(*values))
    comp, single = rb.batch_cm(q_xyzw, 'q_xyzw', (4,))
    return unbatch(rb.rm(rb.canonicalize(comp), (4,)), single)


def rotate_vectors(q_xyzw, v):
    """
    Rotate vectors by quaternions: ``v' = q v q^-1 = R(q) @ v``.

    Parameters
    ----------
    q_xyzw : array-like, shape (4,) or (N, 4)
        Rotations (x, y, z, w), scalar last; normalized before use.
    v : array-like, shape (3,) or (N, 3)
        Vectors. One quaternion rotates each of N vectors, N quaternions rotate one vector
        each (or all the same single vector).

    Returns
    -------
    v_rotated : ndarray, shape (3,) or (N, 3)
        Rotated vectors.

    Raises
    ------
    ValueError
        If a quaternion is zero, a value is not finite, a shape is wrong or the batch
        lengths differ.

    """
    unit, vector = rb.unit_floats(q_xyzw), rb.floats3(v)
    if unit is not None and vector is not None and math.isfinite(sum(vector)):
        m = rb.quaternion_matrix_entries(unit)  # the rows below, as floats
        x, y, z = vector
        return rb.vector3([m[3 * a] * x + m[3 * a + 1] * y + m[3 * a + 2] * z
                           for a in range(3)])
    q, sq = rb.quaternion_cm(q_xyzw, 'q_xyzw')
    vecs, sv = as_batch(v, 'v', (3,))
    rb.common_count((q.shape[1], 'q_xyzw'), (vecs.shape[0], 'v'))
    m = rb.matrix_from_unit(q)
    if q.shape[1] == 1 and vecs.shape[0] > 1:
        # One rotation, many vectors: a matrix product (about 9x faster on large clouds; its
        # rows may differ from one-by-one calls in the last bit).
        out = vecs @ m[:, 0].reshape(3, 3).T
    else:
        x, y, z = vecs.T
        out = rb.rm(np.stack([m[3 * a] * x + m[3 * a + 1] * y + m[3 * a + 2] * z
                              for a in range(3)]), (3,))
    return unbatch(out, sq and sv)


def quaternion_angular_distance(q1_xyzw, q2_xyzw):
    """
    Return the angle of the rotation between two orientations given as quaternions.

    Computed as ``2 atan2(|vec(r)|, |w(r)|)`` with ``r = conj(q1) q2``, which is accurate
    near 0 and near pi (unlike ``2 acos(|q1 . q2|)``).

    Parameters
    ----------
    q1_xyzw, q2_xyzw : array-like, shape (4,) or (N, 4)
        Rotations (x, y, z, w), scalar last; normalized; q and -q give the same result.

    Returns
    -------
    angle : float or ndarray, shape (N,)
        Radians in [0, pi].

    Raises
    ------
    ValueError
        If a quaternion is zero or not finite, or the batch lengths differ.

    """
    u1, u2 = rb.unit_floats(q1_xyzw), rb.unit_floats(q2_xyzw)
    if u1 is not None and u2 is not None:  # the rows below, as floats
        x, y, z, w = rb.hamilton((0.0 - u1[0], 0.0 - u1[1], 0.0 - u1[2], u1[3]), u2)
        return np.float64(2.0 * float(np.arctan2(math.sqrt(x * x + y * y + z * z), abs(w))))
    q1, s1 = rb.quaternion_cm(q1_xyzw, 'q1_xyzw')
    q2, s2 = rb.quaternion_cm(q2_xyzw, 'q2_xyzw')
    rb.common_count((q1.shape[1], 'q1_xyzw'), (q2.shape[1], 'q2_xyzw'))
    return unbatch(_angles_from_unit(rb.multiply(rb.conjugate(q1), q2)), s1 and s2)


def matrix_from_quaternion(q_xyzw):
    """
    Return the rotation matrices of quaternions.

    Parameters
    ----------
    q_xyzw : array-like, shape (4,) or (N, 4)
        Quaternions (x, y, z, w), scalar last; normalized before use.

    Returns
    -------
    R : ndarray, shape (3, 3) or (N, 3, 3)
        Rotation matrices (q and -q give the same matrix).

    Raises
    ------
    ValueError
        If a quaternion is zero or not finite, or the shape is wrong.

    """
    values = _floats4(q_xyzw)
    if values is not None:
        x, y, z, w = values
        n = x * x + y * y + z * z + w * w  # rb.squared_norm, inlined
        if _SAFE_LOW < n < _SAFE_HIGH:
            R = _empty((3, 3))
            _pack9(R, 0, *_matrix_entries(x, y, z, w, 2.0 / n))
            return R
    small = _small_batch(q_xyzw, (4,))
    if small is not None:
        out = _empty((small.shape[0], 3, 3))
        for index, (x, y, z, w) in enumerate(small.tolist()):
            n = x * x + y * y + z * z + w * w
            if not _SAFE_LOW < n < _SAFE_HIGH:
                break  # the block loop below raises or rescales
            _pack9(out, 72 * index, *_matrix_entries(x, y, z, w, 2.0 / n))
        else:
            return out
    arr, single = rb.read_items(q_xyzw, 'q_xyzw', (4,))
    out = np.empty((arr.shape[0], 9))
    scratch = np.empty((9, min(arr.shape[0], rb.BLOCK)))
    state = {}
    with np.errstate(over='ignore', invalid='ignore'):
        for block in rb.blocks(arr.shape[0]):
            x, y, z, w, n = rb.quaternion_block(arr, block, 'q_xyzw', state)
            rb.put(out[block], _matrix_entries(x, y, z, w, 2.0 / n), scratch)
    return unbatch(out.reshape(-1, 3, 3), single)


def quaternion_from_matrix(R, tolerance=_DEFAULT_TOLERANCE):
    """
    Return the canonical unit quaternions of rotation matrices.

    Uses Shepperd's largest-diagonal method, which is exact at 180 degrees (where the
    sign-of-difference formulas of the lecture notes lose a component).

    Parameters
    ----------
    R : array-like, shape (3, 3) or (N, 3, 3)
        Rotation matrices.
    tolerance : float
        Orthonormality tolerance of the validation.

    Returns
    -------
    q_xyzw : ndarray, shape (4,) or (N, 4)
        Unit quaternions (x, y, z, w), scalar last, canonical (``w >= 0``).

    Raises
    ------
    ValueError
        If R is not a rotation matrix (see ``check_rotation_matrix``).

    """
    tol = _fast_tolerance(tolerance)
    m = _floats9(R)
    if m is not None and tol is not None and _is_rotation_floats(m, tol):
        return _vector4(_shepperd_floats(m))
    small = _small_batch(R, (3, 3)) if tol is not None else None
    if small is not None:
        out = _empty((small.shape[0], 4))
        for index, (a, b, c) in enumerate(small.tolist()):
            m = a + b + c
            if not _is_rotation_floats(m, tol):
                break  # the block loop below raises for the first bad matrix
            _pack4(out, 32 * index, *_shepperd_floats(m))
        else:
            return out
    if tol is None:
        rb.rotation_cm(R, tolerance, 'R')  # raises in the reference order
    arr, single = rb.read_items(R, 'R', (3, 3))
    flat = arr.reshape(-1, 9)
    out = np.empty((arr.shape[0], 4))
    for block in rb.blocks(arr.shape[0]):
        out[block] = rb.shepperd_rows(rb.rotation_rows(flat, block, tol, 'R', arr)).T
    return unbatch(out, single)


# --------------------------------------------------------------------------- order helpers

def quaternion_wxyz_from_xyzw(q_xyzw):
    """
    Reorder quaternions from scalar-last (x, y, z, w) to scalar-first (w, x, y, z).

    Parameters
    ----------
    q_xyzw : array-like, shape (4,) or (N, 4)
        Quaternions, scalar last (ROS, scipy default).

    Returns
    -------
    q_wxyz : ndarray, shape (4,) or (N, 4)
        The same quaternions, scalar first (transforms3d, pytransform3d, the lecture notes).

    """
    batch, single = as_batch(q_xyzw, 'q_xyzw', (4,))
    return unbatch(batch[:, [3, 0, 1, 2]], single)


def quaternion_xyzw_from_wxyz(q_wxyz):
    """
    Reorder quaternions from scalar-first (w, x, y, z) to scalar-last (x, y, z, w).

    Parameters
    ----------
    q_wxyz : array-like, shape (4,) or (N, 4)
        Quaternions, scalar first.

    Returns
    -------
    q_xyzw : ndarray, shape (4,) or (N, 4)
        The same quaternions, scalar last (ROS order).

    """
    batch, single = as_batch(q_wxyz, 'q_wxyz', (4,))
    return unbatch(batch[:, [1, 2, 3, 0]], single)
