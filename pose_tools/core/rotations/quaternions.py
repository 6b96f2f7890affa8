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

Conventions: docs/CONVENTIONS.md. Each function runs one formula (``_kernels``) on one item
or a batch (``_arrays.evaluate``), so one item gives bitwise its batch row.
"""

import functools

from . import _kernels as rb
from .. import _arrays as ar

__all__ = [
    'quaternion_multiply', 'quaternion_conjugate', 'quaternion_norm', 'quaternion_inverse',
    'quaternion_normalize', 'quaternion_canonical', 'rotate_vectors',
    'quaternion_angular_distance', 'matrix_from_quaternion', 'quaternion_from_matrix',
    'quaternion_wxyz_from_xyzw', 'quaternion_xyzw_from_wxyz',
]

_Q = (4,)


def _one(formula, q_xyzw, shape=_Q, name='q_xyzw'):
    """Return formula evaluated on quaternions q_xyzw, (4,) or (N, 4)."""
    return ar.evaluate(formula, [(q_xyzw, name, _Q)], shape)


def _two(formula, q1_xyzw, q2_xyzw, shape):
    """Return formula evaluated on pairs of quaternions (one pairs with each of N)."""
    return ar.evaluate(formula, [(q1_xyzw, 'q1_xyzw', _Q), (q2_xyzw, 'q2_xyzw', _Q)], shape)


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
    return _two(rb.hamilton, q1_xyzw, q2_xyzw, _Q)


def _conjugate(q):
    x, y, z, w = q
    return 0.0 - x, 0.0 - y, 0.0 - z, w


def quaternion_conjugate(q_xyzw):
    """
    Return the conjugates (-x, -y, -z, w) of (4,) or (N, 4) quaternions, same layout.

    For a unit quaternion the conjugate is the inverse rotation.

    """
    return _one(_conjugate, q_xyzw)


def quaternion_norm(q_xyzw):
    """
    Return the Euclidean norms ``sqrt(x^2 + y^2 + z^2 + w^2)`` of (4,) or (N, 4) quaternions.

    A float for one quaternion, an (N,) array for a batch; huge and tiny quaternions are
    rescaled first, so the norm neither overflows nor underflows on the way: it is inf only
    when the norm itself exceeds the largest float (about 1.8e308), without a warning.

    """
    return _one(lambda q: (rb.length(q),), q_xyzw, ())


def _inverse(q):
    n = rb.length(q)
    x, y, z, w = rb.unit_vector(q, 'q_xyzw', 'a quaternion to invert')
    return (0.0 - x) / n, (0.0 - y) / n, (0.0 - z) / n, w / n


def quaternion_inverse(q_xyzw):
    """
    Return the multiplicative inverses ``conj(q) / |q|^2``, so that ``q * inverse(q) = 1``.

    q_xyzw is one (4,) or an (N, 4) batch of nonzero quaternions; the result has its layout.
    ``InputError`` names a zero or non-finite quaternion.

    """
    return _one(_inverse, q_xyzw)


def quaternion_normalize(q_xyzw):
    """
    Return quaternions scaled to unit norm, keeping their sign.

    One (4,) or an (N, 4) batch, same layout out; ``InputError`` names a zero or non-finite
    quaternion.

    """
    return _one(rb.unit_quaternion, q_xyzw)


def quaternion_canonical(q_xyzw):
    """
    Return q or -q, whichever has ``w > 0`` (if ``w == 0``, a positive first nonzero of x, y, z).

    q and -q are the same rotation, so this picks one representative deterministically; the
    norm is kept and the zero quaternion stays zero. One (4,) or an (N, 4) batch.

    """
    return _one(lambda q: rb.canonical(*q), q_xyzw)


def _unit_matrix(q):
    """Return the 9 matrix entries of the normalized quaternion q (a zero one raises)."""
    return rb.quaternion_matrix_entries(rb.unit_quaternion(q))


def _rotated(q, v):
    m = _unit_matrix(q)
    x, y, z = v
    return tuple([m[3 * a] * x + m[3 * a + 1] * y + m[3 * a + 2] * z for a in range(3)])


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
    if ar.one_and_many(q_xyzw, 1, v, 2):
        R = _one(_unit_matrix, q_xyzw, (3, 3))
        vectors, _ = ar.components(v, 'v', (3,))
        return vectors.T @ R.T  # one rotation, many vectors: a matrix product
    return ar.evaluate(_rotated, [(q_xyzw, 'q_xyzw', _Q), (v, 'v', (3,))], (3,))


def _distance(q1, q2):
    x, y, z, w = rb.unit_vector(q1, 'q1_xyzw', 'a rotation quaternion')
    r = rb.hamilton((0.0 - x, 0.0 - y, 0.0 - z, w),
                    rb.unit_vector(q2, 'q2_xyzw', 'a rotation quaternion'))
    return (rb.rotation_angle(*r),)


def quaternion_angular_distance(q1_xyzw, q2_xyzw):
    """
    Return the angle in [0, pi] of the rotation between two orientations given as quaternions.

    Computed as ``2 atan2(|vec(r)|, |w(r)|)`` with ``r = conj(q1) q2``, which is accurate
    near 0 and near pi (unlike ``2 acos(|q1 . q2|)``). q1_xyzw and q2_xyzw are (4,) or
    (N, 4) (one pairs with each of N), normalized first; q and -q give the same result.

    """
    return _two(_distance, q1_xyzw, q2_xyzw, ())


def matrix_from_quaternion(q_xyzw):
    """
    Return the rotation matrices, (3, 3) or (N, 3, 3), of (4,) or (N, 4) quaternions.

    The quaternion need not be unit (the formula divides by its squared norm, after exact
    rescaling of tiny and huge ones); q and -q give the same matrix. ``InputError`` names a
    zero or non-finite quaternion or a wrong shape.

    """
    return _one(rb.quaternion_matrix, q_xyzw, (3, 3))


def _quaternion_of_matrix(m, tolerance):
    return rb.shepperd(rb.checked_rotation(m, tolerance, 'R'))


def quaternion_from_matrix(R, tolerance=ar.DEFAULT_TOLERANCE):
    """
    Return the canonical unit quaternions (``w >= 0``) of rotation matrices.

    Uses Shepperd's largest-diagonal method, exact at 180 degrees (where the
    sign-of-difference formulas of the lecture notes lose a component). R is (3, 3) or
    (N, 3, 3) and is validated as ``check_rotation_matrix`` does with tolerance; the result
    is (4,) or (N, 4).

    """
    formula = functools.partial(_quaternion_of_matrix, tolerance=ar.check_tolerance(tolerance))
    return ar.evaluate(formula, [(R, 'R', (3, 3))], _Q)


# --------------------------------------------------------------------------- order helpers

def quaternion_wxyz_from_xyzw(q_xyzw):
    """
    Reorder quaternions from scalar-last (x, y, z, w) to scalar-first (w, x, y, z).

    For transforms3d, pytransform3d and the lecture notes; (4,) or (N, 4), same layout.

    """
    return _one(lambda q: (q[3], q[0], q[1], q[2]), q_xyzw)


def quaternion_xyzw_from_wxyz(q_wxyz):
    """
    Reorder quaternions from scalar-first (w, x, y, z) to scalar-last (x, y, z, w), ROS order.

    The inverse of ``quaternion_wxyz_from_xyzw``.

    """
    return _one(lambda q: (q[1], q[2], q[3], q[0]), q_wxyz, name='q_wxyz')
