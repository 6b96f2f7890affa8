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
Quaternions (x, y, z, w), scalar last: algebra, quaternion <-> matrix, order helpers.

Conventions: docs/CONVENTIONS.md. One quaternion or matrix given as a (4,) / (3, 3) float64
array or as plain floats takes the float path of the same formula (``_kernels``), with bitwise
the result of its batch row.
"""

import math

import numpy as np

from . import _kernels as rb
from .. import _arrays as ar
from .._arrays import as_batch, unbatch

__all__ = [
    'quaternion_multiply', 'quaternion_conjugate', 'quaternion_norm', 'quaternion_inverse',
    'quaternion_normalize', 'quaternion_canonical', 'rotate_vectors',
    'quaternion_angular_distance', 'matrix_from_quaternion', 'quaternion_from_matrix',
    'quaternion_wxyz_from_xyzw', 'quaternion_xyzw_from_wxyz',
]

_DEFAULT_TOLERANCE = ar.DEFAULT_TOLERANCE
_floats4 = ar.floats4
_matrix_entries, _shepperd_floats = rb.matrix_entries, rb.shepperd_floats
_is_rotation_floats, _fast_tolerance = rb.is_rotation_floats, ar.fast_tolerance
_vector4, _small_batch = ar.vector4, ar.small_batch
_pack4, _pack9, _empty = ar.PACK4, ar.PACK9, np.empty


def quaternion_multiply(q1_xyzw, q2_xyzw):
    """
    Return the Hamilton product ``q1 * q2`` (apply q2 first, then q1).

    Parameters
    ----------
    q1_xyzw, q2_xyzw : array-like, shape (4,) or (N, 4)
        Quaternions (x, y, z, w); one quaternion pairs with each of N.

    Returns
    -------
    q_xyzw : ndarray, shape (4,) or (N, 4)
        The product, not normalized, sign as computed: ``i^2 = j^2 = k^2 = ijk = -1`` and
        ``w = w1 w2 - x1 x2 - y1 y2 - z1 z2``. ``InputError`` for a wrong shape, a
        non-finite value or batch lengths that differ.

    """
    a, b = _floats4(q1_xyzw), _floats4(q2_xyzw)
    if a is not None and b is not None:
        product = rb.hamilton(a, b)
        if math.isfinite(sum(product)):  # else a value was not finite or the product overflowed
            return _vector4(product)
    q1, s1 = ar.batch_cm(q1_xyzw, 'q1_xyzw', (4,))
    q2, s2 = ar.batch_cm(q2_xyzw, 'q2_xyzw', (4,))
    ar.common_count((q1.shape[1], 'q1_xyzw'), (q2.shape[1], 'q2_xyzw'))
    return unbatch(ar.rm(rb.multiply(q1, q2), (4,)), s1 and s2)


def quaternion_conjugate(q_xyzw):
    """
    Return the conjugates (-x, -y, -z, w) of (4,) or (N, 4) quaternions, same layout.

    For a unit quaternion the conjugate is the inverse rotation.

    """
    batch, single = as_batch(q_xyzw, 'q_xyzw', (4,))
    batch[:, :3] = 0.0 - batch[:, :3]
    return unbatch(batch, single)


def quaternion_norm(q_xyzw):
    """
    Return the Euclidean norms ``sqrt(x^2 + y^2 + z^2 + w^2)`` of (4,) or (N, 4) quaternions.

    A float for one quaternion, an (N,) array for a batch; huge and tiny quaternions are
    rescaled first, so the norm neither overflows nor underflows on the way: it is inf only
    when the norm itself exceeds the largest float (about 1.8e308), without a warning.

    """
    values = rb.norm_floats(q_xyzw)
    if values is not None:
        return np.float64(values[4])
    comp, single = ar.batch_cm(q_xyzw, 'q_xyzw', (4,))
    return unbatch(rb.norms(comp), single)


def quaternion_inverse(q_xyzw):
    """
    Return the multiplicative inverses ``conj(q) / |q|^2``, so that ``q * inverse(q) = 1``.

    q_xyzw is one (4,) or an (N, 4) batch of nonzero quaternions; the result has its layout.
    ``InputError`` names a zero or non-finite quaternion.

    """
    values = rb.norm_floats(q_xyzw)
    if values is not None:  # the float path of the rows below
        x, y, z, w, n = values
        return _vector4(((0.0 - x / n) / n, (0.0 - y / n) / n, (0.0 - z / n) / n,
                         (w / n) / n))
    comp, single = ar.batch_cm(q_xyzw, 'q_xyzw', (4,))
    norms = rb.norms(comp)
    unit = rb.normalized(comp, 'q_xyzw', 'a quaternion to invert')
    return unbatch(ar.rm(rb.conjugate(unit) / norms, (4,)), single)


def quaternion_normalize(q_xyzw):
    """
    Return quaternions scaled to unit norm, keeping their sign.

    One (4,) or an (N, 4) batch, same layout out; ``InputError`` names a zero or non-finite
    quaternion.

    """
    unit = rb.unit_floats(q_xyzw)
    if unit is not None:
        return _vector4(unit)
    q, single = rb.quaternion_cm(q_xyzw, 'q_xyzw')
    return unbatch(ar.rm(q, (4,)), single)


def quaternion_canonical(q_xyzw):
    """
    Return q or -q, whichever has ``w > 0`` (if ``w == 0``, a positive first nonzero of x, y, z).

    q and -q are the same rotation, so this picks one representative deterministically; the
    norm is kept and the zero quaternion stays zero. One (4,) or an (N, 4) batch.

    """
    values = ar.finite_floats(q_xyzw, _floats4)
    if values is not None:
        return _vector4(rb.canonical_floats(*values))
    comp, single = ar.batch_cm(q_xyzw, 'q_xyzw', (4,))
    return unbatch(ar.rm(rb.canonicalize(comp), (4,)), single)


def rotate_vectors(q_xyzw, v):
    """
    Rotate vectors by quaternions: ``v' = q v q^-1 = R(q) @ v``.

    Parameters
    ----------
    q_xyzw : array-like, shape (4,) or (N, 4)
        Rotations, normalized before use.
    v : array-like, shape (3,) or (N, 3)
        Vectors. One quaternion rotates each of N vectors (a matrix product: its rows may
        differ from one-by-one calls in the last bit), N quaternions rotate one vector each
        or all the same single vector.

    Returns
    -------
    v_rotated : ndarray, shape (3,) or (N, 3)
        ``InputError`` for a zero quaternion, a non-finite value, a wrong shape or batch
        lengths that differ.

    """
    unit, vector = rb.unit_floats(q_xyzw), ar.floats3(v)
    if unit is not None and vector is not None and math.isfinite(sum(vector)):
        m = rb.quaternion_matrix_entries(unit)  # the rows below, as floats
        x, y, z = vector
        return ar.vector3([m[3 * a] * x + m[3 * a + 1] * y + m[3 * a + 2] * z
                           for a in range(3)])
    q, sq = rb.quaternion_cm(q_xyzw, 'q_xyzw')
    vecs, sv = as_batch(v, 'v', (3,))
    ar.common_count((q.shape[1], 'q_xyzw'), (vecs.shape[0], 'v'))
    m = rb.matrix_from_unit(q)
    if q.shape[1] == 1 and vecs.shape[0] > 1:
        # One rotation, many vectors: a matrix product (about 9x faster on large clouds; its
        # rows may differ from one-by-one calls in the last bit).
        out = vecs @ m[:, 0].reshape(3, 3).T
    else:
        x, y, z = vecs.T
        out = ar.rm(np.stack([m[3 * a] * x + m[3 * a + 1] * y + m[3 * a + 2] * z
                              for a in range(3)]), (3,))
    return unbatch(out, sq and sv)


def quaternion_angular_distance(q1_xyzw, q2_xyzw):
    """
    Return the angle in [0, pi] of the rotation between two orientations given as quaternions.

    Computed as ``2 atan2(|vec(r)|, |w(r)|)`` with ``r = conj(q1) q2``, which is accurate
    near 0 and near pi (unlike ``2 acos(|q1 . q2|)``). q1_xyzw and q2_xyzw are (4,) or
    (N, 4) (one pairs with each of N), normalized first; q and -q give the same result.

    """
    u1, u2 = rb.unit_floats(q1_xyzw), rb.unit_floats(q2_xyzw)
    if u1 is not None and u2 is not None:  # the rows below, as floats
        x, y, z, w = rb.hamilton((0.0 - u1[0], 0.0 - u1[1], 0.0 - u1[2], u1[3]), u2)
        return np.float64(2.0 * float(np.arctan2(math.sqrt(x * x + y * y + z * z), abs(w))))
    q1, s1 = rb.quaternion_cm(q1_xyzw, 'q1_xyzw')
    q2, s2 = rb.quaternion_cm(q2_xyzw, 'q2_xyzw')
    ar.common_count((q1.shape[1], 'q1_xyzw'), (q2.shape[1], 'q2_xyzw'))
    return unbatch(rb.angles_from_unit(rb.multiply(rb.conjugate(q1), q2)), s1 and s2)


def matrix_from_quaternion(q_xyzw):
    """
    Return the rotation matrices, (3, 3) or (N, 3, 3), of (4,) or (N, 4) quaternions.

    The quaternion need not be unit (the formula divides by its squared norm, after exact
    rescaling of tiny and huge ones); q and -q give the same matrix. ``InputError`` names a
    zero or non-finite quaternion or a wrong shape.

    """
    m = rb.matrix_floats(q_xyzw)
    if m is not None:
        R = _empty((3, 3))
        _pack9(R, 0, *m)
        return R
    small = _small_batch(q_xyzw, (4,))
    if small is not None:
        out = _empty((small.shape[0], 3, 3))
        for index, item in enumerate(small.tolist()):
            m = rb.matrix_floats(item)
            if m is None:
                break  # the block loop below raises or rescales
            _pack9(out, 72 * index, *m)
        else:
            return out
    arr, single = ar.read_items(q_xyzw, 'q_xyzw', (4,))
    out = np.empty((arr.shape[0], 9))
    scratch = np.empty((9, min(arr.shape[0], ar.BLOCK)))
    state = {}
    with np.errstate(over='ignore', invalid='ignore'):
        for block in ar.blocks(arr.shape[0]):
            x, y, z, w, n = rb.quaternion_block(arr, block, 'q_xyzw', state)
            ar.put(out[block], _matrix_entries(x, y, z, w, 2.0 / n), scratch)
    return unbatch(out.reshape(-1, 3, 3), single)


def quaternion_from_matrix(R, tolerance=_DEFAULT_TOLERANCE):
    """
    Return the canonical unit quaternions (``w >= 0``) of rotation matrices.

    Uses Shepperd's largest-diagonal method, exact at 180 degrees (where the
    sign-of-difference formulas of the lecture notes lose a component). R is (3, 3) or
    (N, 3, 3) and is validated as ``check_rotation_matrix`` does with tolerance; the result
    is (4,) or (N, 4).

    """
    m = rb.rotation_floats(R, tolerance)
    if m is not None:
        return _vector4(_shepperd_floats(m))
    tol = _fast_tolerance(tolerance)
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
    arr, single = ar.read_items(R, 'R', (3, 3))
    flat = arr.reshape(-1, 9)
    out = np.empty((arr.shape[0], 4))
    for block in ar.blocks(arr.shape[0]):
        out[block] = rb.shepperd_rows(rb.rotation_rows(flat, block, tol, 'R', arr)).T
    return unbatch(out, single)


# --------------------------------------------------------------------------- order helpers

def quaternion_wxyz_from_xyzw(q_xyzw):
    """
    Reorder quaternions from scalar-last (x, y, z, w) to scalar-first (w, x, y, z).

    For transforms3d, pytransform3d and the lecture notes; (4,) or (N, 4), same layout.

    """
    batch, single = as_batch(q_xyzw, 'q_xyzw', (4,))
    return unbatch(batch[:, [3, 0, 1, 2]], single)


def quaternion_xyzw_from_wxyz(q_wxyz):
    """
    Reorder quaternions from scalar-first (w, x, y, z) to scalar-last (x, y, z, w), ROS order.

    The inverse of ``quaternion_wxyz_from_xyzw``.

    """
    batch, single = as_batch(q_wxyz, 'q_wxyz', (4,))
    return unbatch(batch[:, [1, 2, 3, 0]], single)
