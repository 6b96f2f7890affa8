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
"""

import math

import numpy as np

from ._validation import as_batch, first_bad, format_values, item_prefix, unbatch

__all__ = [
    'matrix_about_x', 'matrix_about_y', 'matrix_about_z',
    'is_rotation_matrix', 'check_rotation_matrix', 'nearest_rotation_matrix',
    'quaternion_multiply', 'quaternion_conjugate', 'quaternion_norm', 'quaternion_inverse',
    'quaternion_normalize', 'quaternion_canonical', 'rotate_vectors',
    'quaternion_angular_distance', 'matrix_angular_distance',
    'matrix_from_quaternion', 'quaternion_from_matrix',
    'EULER_SEQUENCES', 'GIMBAL_LOCK_TOLERANCE', 'parse_euler_sequence', 'describe_euler_sequence',
    'matrix_from_euler', 'quaternion_from_euler', 'euler_from_matrix', 'euler_from_quaternion',
    'quaternion_from_rpy', 'rpy_from_quaternion',
    'matrix_from_axis_angle', 'axis_angle_from_matrix', 'quaternion_from_axis_angle',
    'axis_angle_from_quaternion',
    'matrix_from_rotation_vector', 'rotation_vector_from_matrix',
    'quaternion_from_rotation_vector', 'rotation_vector_from_quaternion',
    'quaternion_wxyz_from_xyzw', 'quaternion_xyzw_from_wxyz',
]

#: The 12 Euler axis sequences (6 Tait-Bryan, then 6 proper Euler), lowercase.
EULER_SEQUENCES = ('xyz', 'xzy', 'yxz', 'yzx', 'zxy', 'zyx',
                   'xyx', 'xzx', 'yxy', 'yzy', 'zxz', 'zyz')

GIMBAL_LOCK_TOLERANCE = 1e-7
_DEFAULT_TOLERANCE = 1e-6
_HALF_PI = 0.5 * math.pi
_TWO_PI = 2.0 * math.pi
# Vectors with larger components or smaller squared norms are rescaled before normalizing.
_SAFE_ABS_HIGH = 1e150
_SAFE_SQUARED_LOW = 1e-280


# --------------------------------------------------------------------------- helpers
#
# Internally every batch is component-major: a C-contiguous (K, N) array whose rows are
# the components (x, y, z, w of quaternions; r00, r01, ..., r22 of matrices), so that each
# formula reads and writes contiguous rows. _cm and _rm convert at the API boundary.

def _check_tolerance(tolerance):
    value = float(tolerance)
    if not math.isfinite(value) or value < 0.0:
        raise ValueError(f'tolerance must be a finite number >= 0, got {tolerance!r}')
    return value


def _shaped_batch(value, name, item_shape):
    """Like as_batch, but let non-finite values through (for predicates)."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        return as_batch(value, name, item_shape)  # raises the standard message
    if arr.shape == item_shape:
        return arr.reshape((1,) + item_shape), True
    if arr.ndim == len(item_shape) + 1 and arr.shape[1:] == item_shape:
        return arr, False
    return as_batch(arr, name, item_shape)  # raises the standard shape message


def _cm(batch):
    """Return a C-contiguous component-major (K, N) copy of an (N, ...) batch."""
    return np.ascontiguousarray(batch.reshape(batch.shape[0], math.prod(batch.shape[1:])).T)


def _rm(comp, item_shape):
    """Return the C-contiguous (N,) + item_shape array of a component-major (K, N) array."""
    return np.ascontiguousarray(comp.T).reshape((comp.shape[1],) + tuple(item_shape))


def _batch_cm(value, name, item_shape):
    batch, single = as_batch(value, name, item_shape)
    return _cm(batch), single


def _common_count(*counts_and_names):
    """Return the broadcast batch length of (count, name) pairs (each N or 1)."""
    total = 1
    for count, _ in counts_and_names:
        if count != 1:
            if total not in (1, count):
                listing = ', '.join(f'{name} has {n} items' for n, name in counts_and_names)
                raise ValueError(f'batch lengths do not match: {listing} '
                                 '(expected equal lengths, or one item for all)')
            total = count
    return total


def _sum_squares(comp):
    """Return the column sums of squares of (K, N), summed row by row (batch-independent)."""
    total = comp[0] * comp[0]
    for row in comp[1:]:
        total += row * row
    return total


def _norms(comp):
    """Return the Euclidean norms of the columns of (K, N), free of under/overflow."""
    if not comp.size:
        return np.zeros(comp.shape[1])
    if np.abs(comp).max() < _SAFE_ABS_HIGH:  # squares cannot overflow
        squared = _sum_squares(comp)
        if squared.min() > _SAFE_SQUARED_LOW:  # nor underflow
            return np.sqrt(squared)
    scale = np.abs(comp).max(axis=0)
    scaled = comp / np.where(scale > 0.0, scale, 1.0)
    return np.sqrt(_sum_squares(scaled)) * scale


def _normalized(comp, name, what):
    """Return (K, N) divided by its column norms; a zero column raises ValueError."""
    norms = _norms(comp)
    bad = first_bad(norms == 0.0)
    if bad is not None:
        raise ValueError(f'{item_prefix(bad, comp.shape[1])}{name} is zero '
                         f'({format_values(comp[:, bad])}); {what} must be nonzero')
    return comp / norms


def _quaternion_cm(q_xyzw, name):
    """Return validated unit quaternions (4, N) and the single flag."""
    comp, single = _batch_cm(q_xyzw, name, (4,))
    return _normalized(comp, name, 'a rotation quaternion'), single


def _canonicalize(q):
    """Flip columns of a fresh (4, N) array in place to w >= 0 (w == 0: first nonzero > 0)."""
    w = q[3]
    flip = w < 0.0
    zero_w = w == 0.0
    if zero_w.any():
        vec = q[:3, zero_w]
        first = vec[np.argmax(vec != 0.0, axis=0), np.arange(vec.shape[1])]
        flip[zero_w] = first < 0.0
    if flip.any():
        q *= np.where(flip, -1.0, 1.0)
    q += 0.0  # turn -0.0 into 0.0
    return q


def _multiply(q1, q2):
    """Return the Hamilton products of broadcastable (4, N) xyzw arrays."""
    x1, y1, z1, w1 = q1
    x2, y2, z2, w2 = q2
    return np.stack([
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
    ])


def _conjugate(q):
    out = 0.0 - q
    out[3] = q[3]
    return out


def _matrix_from_unit(q):
    """Return the (9, N) matrices of unit (4, N) xyzw quaternions."""
    x, y, z, w = q
    x2, y2, z2 = x + x, y + y, z + z
    xx, yy, zz = x * x2, y * y2, z * z2
    xy, xz, yz = x * y2, x * z2, y * z2
    wx, wy, wz = w * x2, w * y2, w * z2
    m = np.empty((9, q.shape[1]))
    for row, (a, b) in enumerate(((yy, zz), (xx, zz), (xx, yy))):
        diagonal = m[4 * row]
        np.add(a, b, out=diagonal)
        np.subtract(1.0, diagonal, out=diagonal)
    np.subtract(xy, wz, out=m[1])
    np.add(xz, wy, out=m[2])
    np.add(xy, wz, out=m[3])
    np.subtract(yz, wx, out=m[5])
    np.subtract(xz, wy, out=m[6])
    np.add(yz, wx, out=m[7])
    return m


def _quaternion_from_valid_matrix(m):
    """
    Return canonical unit quaternions (4, N) of (9, N) rotation matrices (Shepperd's method).

    K = 4 q q^T is built from the matrix entries; its column with the largest diagonal
    entry is 4 q_c q with |q_c| >= 1/2, so normalizing it is well conditioned everywhere,
    exact at 180 degrees (where w = 0 and the axis comes from the symmetric part R + R^T).
    Reference: S. W. Shepperd, "Quaternion from rotation matrix", J. Guidance and Control
    1(3), 1978.
    """
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = m
    trace = r00 + r11 + r22
    xx, yy, zz = 1.0 + 2.0 * r00 - trace, 1.0 + 2.0 * r11 - trace, 1.0 + 2.0 * r22 - trace
    ww = 1.0 + trace
    xy, xz, xw = r01 + r10, r02 + r20, r21 - r12
    yz, yw, zw = r12 + r21, r02 - r20, r10 - r01
    # Exclusive 0/1 weights of the branch with the largest diagonal entry (ties: x, y, z, w).
    use_x = (xx >= yy) & (xx >= zz) & (xx >= ww)
    use_y = ~use_x & (yy >= zz) & (yy >= ww)
    use_z = ~use_x & ~use_y & (zz >= ww)
    use_w = ~(use_x | use_y | use_z)
    fx, fy, fz, fw = (use.astype(np.float64) for use in (use_x, use_y, use_z, use_w))
    q = np.stack([fx * xx + fy * xy + fz * xz + fw * xw,
                  fx * xy + fy * yy + fz * yz + fw * yw,
                  fx * xz + fy * yz + fz * zz + fw * zw,
                  fx * xw + fy * yw + fz * zw + fw * ww])
    q /= np.sqrt(_sum_squares(q))
    return _canonicalize(q)


def _determinants(m):
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = m
    return (r00 * (r11 * r22 - r12 * r21) - r01 * (r10 * r22 - r12 * r20)
            + r02 * (r10 * r21 - r11 * r20))


def _orthonormality_errors(m):
    """Return max|R^T R - I| of each (9, N) matrix (NaN for non-finite items)."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = m
    errors = np.abs(r00 * r00 + r10 * r10 + r20 * r20 - 1.0)
    for entry in (r01 * r01 + r11 * r11 + r21 * r21 - 1.0,
                  r02 * r02 + r12 * r12 + r22 * r22 - 1.0,
                  r00 * r01 + r10 * r11 + r20 * r21,
                  r00 * r02 + r10 * r12 + r20 * r22,
                  r01 * r02 + r11 * r12 + r21 * r22):
        np.maximum(errors, np.abs(entry), out=errors)
    return errors


def _check_rotation(m, tolerance, name):
    """Raise ValueError for the first matrix of a finite (9, N) array that is no rotation."""
    errors = _orthonormality_errors(m)
    dets = _determinants(m)
    bad = first_bad(~(errors <= tolerance) | ~(dets > 0.0))
    if bad is None:
        return m
    prefix = item_prefix(bad, m.shape[1])
    error, det = errors[bad], dets[bad]
    orthonormal = error <= tolerance
    if det <= 0.0:
        kind = 'a reflection' if det < 0.0 else 'singular'
        detail = '' if orthonormal else (f'; also max|R^T R - I| = {error:.3g} exceeds the '
                                         f'tolerance {tolerance:g}')
        raise ValueError(f'{prefix}{name} is {kind}, not a rotation: det = {det:.6g} '
                         f'(a rotation has det = +1){detail}')
    raise ValueError(f'{prefix}{name} is not orthonormal: max|R^T R - I| = {error:.3g} '
                     f'exceeds the tolerance {tolerance:g}')


def _rotation_cm(R, tolerance, name):
    """Return validated rotation matrices (9, N) and the single flag."""
    comp, single = _batch_cm(R, name, (3, 3))
    return _check_rotation(comp, _check_tolerance(tolerance), name), single


def _angles_from_unit(q):
    """Return the rotation angles in [0, pi] of unit (4, N) quaternions."""
    return 2.0 * np.arctan2(np.sqrt(_sum_squares(q[:3])), np.abs(q[3]))


def _wrap(angles):
    """Wrap angles in (-3 pi, 3 pi] to (-pi, pi]."""
    angles = np.where(angles > math.pi, angles - _TWO_PI, angles)
    return np.where(angles <= -math.pi, angles + _TWO_PI, angles)


# --------------------------------------------------------------------------- matrices

def _elementary(angle, axis):
    comp, single = _batch_cm(angle, 'angle', ())
    c, s = np.cos(comp[0]), np.sin(comp[0])
    i, j = (axis + 1) % 3, (axis + 2) % 3
    m = np.zeros((9, comp.shape[1]))
    m[4 * axis] = 1.0
    m[4 * i] = c
    m[4 * j] = c
    m[3 * i + j] = -s
    m[3 * j + i] = s
    return unbatch(_rm(m, (3, 3)), single)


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
    tolerance = _check_tolerance(tolerance)
    batch, single = _shaped_batch(R, 'R', (3, 3))
    m = _cm(batch)
    with np.errstate(all='ignore'):
        ok = (_orthonormality_errors(m) <= tolerance) & (_determinants(m) > 0.0)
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
    batch, single = as_batch(R, name, (3, 3))
    _check_rotation(_cm(batch), _check_tolerance(tolerance), name)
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
    dets = _determinants(_cm(M))
    bad = first_bad(~(dets > 0.0))
    if bad is not None:
        kind = 'a reflection' if dets[bad] < 0.0 else 'singular'
        raise ValueError(f'{item_prefix(bad, M.shape[0])}{name} is {kind} (det = '
                         f'{dets[bad]:.6g}); only matrices with det > 0 can be '
                         'orthonormalized to a rotation')
    u, _, vt = np.linalg.svd(M)
    R = np.matmul(u, vt)
    flip = _determinants(_cm(R)) < 0.0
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
    m1, s1 = _rotation_cm(R1, tolerance, 'R1')
    m2, s2 = _rotation_cm(R2, tolerance, 'R2')
    _common_count((m1.shape[1], 'R1'), (m2.shape[1], 'R2'))
    # R1^T R2, entry (a, b) = sum_k R1[k, a] R2[k, b].
    relative = np.stack([m1[a] * m2[b] + m1[3 + a] * m2[3 + b] + m1[6 + a] * m2[6 + b]
                         for a in range(3) for b in range(3)])
    return unbatch(_angles_from_unit(_quaternion_from_valid_matrix(relative)), s1 and s2)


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
    q1, s1 = _batch_cm(q1_xyzw, 'q1_xyzw', (4,))
    q2, s2 = _batch_cm(q2_xyzw, 'q2_xyzw', (4,))
    _common_count((q1.shape[1], 'q1_xyzw'), (q2.shape[1], 'q2_xyzw'))
    return unbatch(_rm(_multiply(q1, q2), (4,)), s1 and s2)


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
    comp, single = _batch_cm(q_xyzw, 'q_xyzw', (4,))
    return unbatch(_norms(comp), single)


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
    comp, single = _batch_cm(q_xyzw, 'q_xyzw', (4,))
    norms = _norms(comp)
    unit = _normalized(comp, 'q_xyzw', 'a quaternion to invert')
    return unbatch(_rm(_conjugate(unit) / norms, (4,)), single)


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
    q, single = _quaternion_cm(q_xyzw, 'q_xyzw')
    return unbatch(_rm(q, (4,)), single)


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
    comp, single = _batch_cm(q_xyzw, 'q_xyzw', (4,))
    return unbatch(_rm(_canonicalize(comp), (4,)), single)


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
    q, sq = _quaternion_cm(q_xyzw, 'q_xyzw')
    vecs, sv = as_batch(v, 'v', (3,))
    _common_count((q.shape[1], 'q_xyzw'), (vecs.shape[0], 'v'))
    m = _matrix_from_unit(q)
    if q.shape[1] == 1:
        out = vecs @ m[:, 0].reshape(3, 3).T
    else:
        x, y, z = vecs.T
        out = _rm(np.stack([m[3 * a] * x + m[3 * a + 1] * y + m[3 * a + 2] * z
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
    q1, s1 = _quaternion_cm(q1_xyzw, 'q1_xyzw')
    q2, s2 = _quaternion_cm(q2_xyzw, 'q2_xyzw')
    _common_count((q1.shape[1], 'q1_xyzw'), (q2.shape[1], 'q2_xyzw'))
    return unbatch(_angles_from_unit(_multiply(_conjugate(q1), q2)), s1 and s2)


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
    q, single = _quaternion_cm(q_xyzw, 'q_xyzw')
    return unbatch(_rm(_matrix_from_unit(q), (3, 3)), single)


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
    m, single = _rotation_cm(R, tolerance, 'R')
    return unbatch(_rm(_quaternion_from_valid_matrix(m), (4,)), single)


# --------------------------------------------------------------------------- Euler angles

def _build_sequence_table():
    table = {}
    for axes in EULER_SEQUENCES:
        ints = tuple('xyz'.index(letter) for letter in axes)
        for spelling, intrinsic in ((axes, False), (axes.upper(), True),
                                    ('s' + axes, False), ('r' + axes, True)):
            table[spelling] = (axes, intrinsic, ints)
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
        raise ValueError(f'seq: unknown Euler sequence {seq!r}; {_VALID_FORMS}')
    return entry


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
    axes, intrinsic, _ = _sequence(seq)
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
    axes, intrinsic, _ = _sequence(seq)
    scipy_name = axes.upper() if intrinsic else axes
    name = seq if seq == scipy_name else f'{seq} (= {scipy_name})'
    factors = [f'R{letter}(a{n})' for n, letter in enumerate(axes, start=1)]
    if intrinsic:
        steps = f"{axes[0]}, then {axes[1]}', then {axes[2]}''"
        return f'{name}: intrinsic (rotating axes) {steps}; R = {" ".join(factors)}'
    steps = f'{axes[0]}, then {axes[1]}, then {axes[2]}'
    return f'{name}: extrinsic (fixed axes) {steps}; R = {" ".join(reversed(factors))}'


def _product_form(ints, intrinsic):
    """Return the axes (i, j, k) of the product form R = R_i(x) R_j(y) R_k(z) of a sequence."""
    return ints if intrinsic else ints[::-1]


def _euler_angles_cm(angles, degrees):
    comp, single = _batch_cm(angles, 'angles', (3,))
    if degrees:
        comp = np.deg2rad(comp)
    return comp, single


def _quaternion_from_euler_angles(angles, ints, intrinsic):
    """Return canonical unit quaternions (4, N) of Euler angles (3, N) in radians."""
    i, j, k = _product_form(ints, intrinsic)
    x, y, z = angles if intrinsic else angles[::-1]
    parts = []
    for axis, angle in ((i, x), (j, y), (k, z)):
        q = np.zeros((4, angles.shape[1]))
        half = 0.5 * angle
        q[axis] = np.sin(half)
        q[3] = np.cos(half)
        parts.append(q)
    return _canonicalize(_multiply(_multiply(parts[0], parts[1]), parts[2]))


def _sign(a, b):
    """Return the sign of the permutation (a, b, 3 - a - b) of (0, 1, 2)."""
    return 1.0 if (b - a) % 3 == 1 else -1.0


def _euler_from_valid_matrix(m, ints, intrinsic):
    """
    Return (principal, alternative, lock) Euler angles (3, N) in radians of (9, N) rotations.

    Works in the product form R = R_i(x) R_j(y) R_k(z): intrinsic angles are (x, y, z),
    extrinsic ones (z, y, x) with the axes reversed. Column k of R is R_i(x) R_j(y) e_k and
    row i is e_i^T R_j(y) R_k(z), which give y and the outer angles. At gimbal lock the
    third angle of the sequence (z when intrinsic, x when extrinsic) is set to 0 and the
    other outer angle is read from column j (R e_j = R_i(x) e_j) or row j.
    """
    def entry(row, column):
        return m[3 * row + column]

    i, j, k = _product_form(ints, intrinsic)
    n = 3 - i - j
    s = _sign(i, j)
    if i != k:  # Tait-Bryan
        y = np.arctan2(s * entry(i, k), np.hypot(entry(i, i), entry(i, j)))
        lock = np.abs(_HALF_PI - np.abs(y)) <= GIMBAL_LOCK_TOLERANCE
        x = np.arctan2(-s * entry(j, k), entry(k, k))
        z = np.arctan2(-s * entry(i, j), entry(i, i))
    else:  # proper Euler
        y = np.arctan2(np.hypot(entry(i, j), entry(i, n)), entry(i, i))
        lock = (y <= GIMBAL_LOCK_TOLERANCE) | (y >= math.pi - GIMBAL_LOCK_TOLERANCE)
        x = np.arctan2(entry(j, i), -s * entry(n, i))
        z = np.arctan2(entry(i, j), s * entry(i, n))
    if lock.any():
        if intrinsic:
            x[lock] = np.arctan2(s * entry(n, j)[lock], entry(j, j)[lock])
            z[lock] = 0.0
        else:
            sign = s if i != k else -s
            column = i if i != k else n
            z[lock] = np.arctan2(sign * entry(j, column)[lock], entry(j, j)[lock])
            x[lock] = 0.0
    first, third = (x, z) if intrinsic else (z, x)
    first, third = _wrap(first), _wrap(third)
    principal = np.stack([first, y, third]) + 0.0  # + 0.0 turns -0.0 into 0.0
    middle = _wrap(math.pi - y) if i != k else -y
    alternative = np.stack([_wrap(first + math.pi), middle, _wrap(third + math.pi)])
    alternative[:, lock] = principal[:, lock]
    return principal, alternative, lock


def _euler_result(principal, alternative, lock, single, degrees):
    if degrees:
        principal, alternative = np.rad2deg(principal), np.rad2deg(alternative)
    principal, alternative = _rm(principal, (3,)), _rm(alternative, (3,))
    if single:
        return principal[0], alternative[0], bool(lock[0])
    return principal, alternative, lock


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
        Rotation matrices.

    Raises
    ------
    ValueError
        If seq is unknown or angles are not finite or have the wrong shape.

    """
    _, intrinsic, ints = _sequence(seq)
    angles_c, single = _euler_angles_cm(angles, degrees)
    q = _quaternion_from_euler_angles(angles_c, ints, intrinsic)
    return unbatch(_rm(_matrix_from_unit(q), (3, 3)), single)


def quaternion_from_euler(angles, seq, degrees=False):
    """
    Return the canonical unit quaternions of Euler angles.

    Parameters
    ----------
    angles : array-like, shape (3,) or (N, 3)
        Angles in the order of the letters of seq (radians unless degrees).
    seq : str
        Euler sequence (see ``matrix_from_euler``).
    degrees : bool
        Whether angles are in degrees.

    Returns
    -------
    q_xyzw : ndarray, shape (4,) or (N, 4)
        Unit quaternions (x, y, z, w), scalar last, ``w >= 0``.

    Raises
    ------
    ValueError
        If seq is unknown or angles are not finite or have the wrong shape.

    """
    _, intrinsic, ints = _sequence(seq)
    angles_c, single = _euler_angles_cm(angles, degrees)
    return unbatch(_rm(_quaternion_from_euler_angles(angles_c, ints, intrinsic), (4,)), single)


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

    """
    _, intrinsic, ints = _sequence(seq)
    m, single = _rotation_cm(R, tolerance, 'R')
    return _euler_result(*_euler_from_valid_matrix(m, ints, intrinsic), single, degrees)


def euler_from_quaternion(q_xyzw, seq, degrees=False):
    """
    Return both Euler angle solutions of quaternions and the gimbal-lock flags.

    Parameters
    ----------
    q_xyzw : array-like, shape (4,) or (N, 4)
        Rotations (x, y, z, w), scalar last; normalized before use.
    seq : str
        Euler sequence (see ``matrix_from_euler``).
    degrees : bool
        Whether to return degrees.

    Returns
    -------
    angles, alternative, gimbal_lock
        As ``euler_from_matrix``.

    Raises
    ------
    ValueError
        If seq is unknown or a quaternion is zero or not finite.

    """
    _, intrinsic, ints = _sequence(seq)
    q, single = _quaternion_cm(q_xyzw, 'q_xyzw')
    return _euler_result(*_euler_from_valid_matrix(_matrix_from_unit(q), ints, intrinsic),
                         single, degrees)


def quaternion_from_rpy(roll, pitch, yaw):
    """
    Return the quaternions of ROS roll, pitch, yaw angles (REP 103, URDF ``rpy``).

    Parameters
    ----------
    roll, pitch, yaw : float or array-like, shape (N,)
        Radians about the fixed x, y and z axes: ``R = Rz(yaw) Ry(pitch) Rx(roll)``,
        i.e. Euler sequence ``'xyz'``. One value pairs with each of N.

    Returns
    -------
    q_xyzw : ndarray, shape (4,) or (N, 4)
        Unit quaternions (x, y, z, w), scalar last, ``w >= 0``.

    Raises
    ------
    ValueError
        If a value is not finite or the batch lengths differ.

    """
    names = ('roll', 'pitch', 'yaw')
    parts = [as_batch(value, name, ()) for value, name in zip((roll, pitch, yaw), names)]
    count = _common_count(*((batch.shape[0], name) for (batch, _), name in zip(parts, names)))
    angles = np.empty((3, count))
    for row, (batch, _) in enumerate(parts):
        angles[row] = batch
    single = all(part_single for _, part_single in parts)
    return unbatch(_rm(_quaternion_from_euler_angles(angles, (0, 1, 2), False), (4,)), single)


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
        at gimbal lock (pitch = +-pi/2) roll is 0 and yaw carries the combined angle
        (use ``euler_from_quaternion`` to get the flag).

    Raises
    ------
    ValueError
        If a quaternion is zero or not finite.

    """
    angles, _, _ = euler_from_quaternion(q_xyzw, 'xyz')
    roll, pitch, yaw = angles.T
    return roll, pitch, yaw


# --------------------------------------------------------------------------- axis-angle

def _quaternion_from_axis_angle(axis, angle, degrees):
    """Return canonical unit quaternions (4, N) of axis-angle input and the single flag."""
    axes, single_axis = _batch_cm(axis, 'axis', (3,))
    angles, single_angle = _batch_cm(angle, 'angle', ())
    count = _common_count((axes.shape[1], 'axis'), (angles.shape[1], 'angle'))
    unit = _normalized(axes, 'axis', 'a rotation axis')
    half = 0.5 * (np.deg2rad(angles[0]) if degrees else angles[0])
    q = np.empty((4, count))
    q[:3] = unit * np.sin(half)
    q[3] = np.cos(half)
    return _canonicalize(q), single_axis and single_angle


def _axis_angle_from_unit(q):
    """Return axes (3, N) and angles (N,) of unit (4, N) quaternions; z axis at angle 0."""
    q = _canonicalize(q.copy())
    norms = np.sqrt(_sum_squares(q[:3]))
    angles = 2.0 * np.arctan2(norms, q[3])
    zero = norms == 0.0
    axes = q[:3] / np.where(zero, 1.0, norms)
    axes[2, zero] = 1.0
    return axes, angles


def _axis_angle_result(axes, angles, single, degrees):
    if degrees:
        angles = np.rad2deg(angles)
    return unbatch(_rm(axes, (3,)), single), unbatch(angles, single)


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
    ValueError
        If an axis is zero or a value is not finite, or the batch lengths differ.

    """
    q, single = _quaternion_from_axis_angle(axis, angle, degrees)
    return unbatch(_rm(q, (4,)), single)


def matrix_from_axis_angle(axis, angle, degrees=False):
    """
    Return the rotation matrices of axis-angle rotations.

    Parameters
    ----------
    axis : array-like, shape (3,) or (N, 3)
        Rotation axes; normalized before use.
    angle : float or array-like, shape (N,)
        Angles (radians unless degrees), right-hand rule about axis.
    degrees : bool
        Whether angle is in degrees.

    Returns
    -------
    R : ndarray, shape (3, 3) or (N, 3, 3)
        Rotation matrices.

    Raises
    ------
    ValueError
        If an axis is zero or a value is not finite, or the batch lengths differ.

    """
    q, single = _quaternion_from_axis_angle(axis, angle, degrees)
    return unbatch(_rm(_matrix_from_unit(q), (3, 3)), single)


def axis_angle_from_quaternion(q_xyzw, degrees=False):
    """
    Return the axis and angle of quaternions.

    Parameters
    ----------
    q_xyzw : array-like, shape (4,) or (N, 4)
        Rotations (x, y, z, w), scalar last; normalized before use.
    degrees : bool
        Whether to return the angle in degrees.

    Returns
    -------
    axis : ndarray, shape (3,) or (N, 3)
        Unit axes. At angle 0 the axis is arbitrary and returned as (0, 0, 1); at angle pi
        the sign follows the canonical quaternion (first nonzero component positive).
    angle : float or ndarray, shape (N,)
        Angles in [0, pi] (radians unless degrees).

    Raises
    ------
    ValueError
        If a quaternion is zero or not finite.

    """
    q, single = _quaternion_cm(q_xyzw, 'q_xyzw')
    return _axis_angle_result(*_axis_angle_from_unit(q), single, degrees)


def axis_angle_from_matrix(R, degrees=False, tolerance=_DEFAULT_TOLERANCE):
    """
    Return the axis and angle of rotation matrices.

    Goes through the Shepperd quaternion, so at angle pi the axis comes from the
    symmetric part (R + I) and is exact, and tiny angles keep full relative accuracy.

    Parameters
    ----------
    R : array-like, shape (3, 3) or (N, 3, 3)
        Rotation matrices.
    degrees : bool
        Whether to return the angle in degrees.
    tolerance : float
        Orthonormality tolerance of the validation.

    Returns
    -------
    axis : ndarray, shape (3,) or (N, 3)
        Unit axes; (0, 0, 1) at angle 0; at angle pi the first nonzero component is positive.
    angle : float or ndarray, shape (N,)
        Angles in [0, pi] (radians unless degrees).

    Raises
    ------
    ValueError
        If R is not a rotation matrix.

    """
    m, single = _rotation_cm(R, tolerance, 'R')
    return _axis_angle_result(*_axis_angle_from_unit(_quaternion_from_valid_matrix(m)),
                              single, degrees)


# --------------------------------------------------------------------------- rotation vectors

def _quaternion_from_rotvec(rotvec):
    """Return canonical unit quaternions (4, N) of rotation vectors and the single flag."""
    comp, single = _batch_cm(rotvec, 'rotvec', (3,))
    angles = np.sqrt(_sum_squares(comp))
    small = angles < 1e-4
    # sin(angle / 2) / angle, with its Taylor series 1/2 - angle^2/48 + angle^4/3840 near 0.
    squared = angles * angles
    scale = np.where(small, 0.5 - squared / 48.0 + squared * squared / 3840.0,
                     np.sin(0.5 * angles) / np.where(small, 1.0, angles))
    q = np.empty((4, comp.shape[1]))
    q[:3] = comp * scale
    q[3] = np.cos(0.5 * angles)
    return _canonicalize(q), single


def _rotvec_from_unit(q):
    """Return rotation vectors (3, N), norm in [0, pi], of unit (4, N) quaternions."""
    q = _canonicalize(q.copy())
    norms = np.sqrt(_sum_squares(q[:3]))
    angles = 2.0 * np.arctan2(norms, q[3])
    # angle / |vec| -> 2 / w as |vec| -> 0 (w > 0 there), so the ratio stays accurate.
    zero = norms == 0.0
    scale = np.where(zero, 2.0 / np.where(zero, q[3], 1.0),
                     angles / np.where(zero, 1.0, norms))
    return q[:3] * scale


def quaternion_from_rotation_vector(rotvec):
    """
    Return the canonical unit quaternions of rotation vectors.

    Parameters
    ----------
    rotvec : array-like, shape (3,) or (N, 3)
        ``axis * angle`` in radians (never degrees).

    Returns
    -------
    q_xyzw : ndarray, shape (4,) or (N, 4)
        Unit quaternions (x, y, z, w), scalar last, ``w >= 0``; accurate for tiny angles
        (series for ``sin(angle/2)/angle``).

    Raises
    ------
    ValueError
        If a value is not finite or the shape is wrong.

    """
    q, single = _quaternion_from_rotvec(rotvec)
    return unbatch(_rm(q, (4,)), single)


def matrix_from_rotation_vector(rotvec):
    """
    Return the rotation matrices of rotation vectors.

    Parameters
    ----------
    rotvec : array-like, shape (3,) or (N, 3)
        ``axis * angle`` in radians.

    Returns
    -------
    R : ndarray, shape (3, 3) or (N, 3, 3)
        Rotation matrices.

    Raises
    ------
    ValueError
        If a value is not finite or the shape is wrong.

    """
    q, single = _quaternion_from_rotvec(rotvec)
    return unbatch(_rm(_matrix_from_unit(q), (3, 3)), single)


def rotation_vector_from_quaternion(q_xyzw):
    """
    Return the rotation vectors of quaternions.

    Parameters
    ----------
    q_xyzw : array-like, shape (4,) or (N, 4)
        Rotations (x, y, z, w), scalar last; normalized before use.

    Returns
    -------
    rotvec : ndarray, shape (3,) or (N, 3)
        ``axis * angle`` with the angle in [0, pi] radians (``2 atan2(|vec|, w)``, accurate
        for tiny angles); at pi the sign follows the canonical quaternion.

    Raises
    ------
    ValueError
        If a quaternion is zero or not finite.

    """
    q, single = _quaternion_cm(q_xyzw, 'q_xyzw')
    return unbatch(_rm(_rotvec_from_unit(q), (3,)), single)


def rotation_vector_from_matrix(R, tolerance=_DEFAULT_TOLERANCE):
    """
    Return the rotation vectors of rotation matrices.

    Parameters
    ----------
    R : array-like, shape (3, 3) or (N, 3, 3)
        Rotation matrices.
    tolerance : float
        Orthonormality tolerance of the validation.

    Returns
    -------
    rotvec : ndarray, shape (3,) or (N, 3)
        ``axis * angle`` with the angle in [0, pi] radians.

    Raises
    ------
    ValueError
        If R is not a rotation matrix.

    """
    m, single = _rotation_cm(R, tolerance, 'R')
    return unbatch(_rm(_rotvec_from_unit(_quaternion_from_valid_matrix(m)), (3,)), single)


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
