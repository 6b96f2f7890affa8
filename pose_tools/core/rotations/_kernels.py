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
Private formulas of the rotation modules, written once for one item and for a batch.

Each formula takes components as ``_arrays.components`` gives them: Python floats for one
item, numpy rows (a (K, N) array, or K rows) for a batch, and serves both unchanged (see
``_arrays``, section "one path"). Quaternions are (x, y, z, w), matrices their 9 row-major
entries r00, r01, ..., r22.

Validation
    A quaternion whose squared norm could have under- or overflowed (outside ``SAFE_LOW``,
    ``SAFE_HIGH``) is first scaled by an exact power of two, which changes no direction; a
    zero one raises. A matrix is a rotation when ``max|R^T R - I| <= tolerance`` and
    ``det R > 0``; the first item that fails raises the message of ``rotation_problem``.
"""

import numpy as np

from .. import _arrays as ar

# Squared norms outside this range could have under- or overflowed: rescale first.
SAFE_LOW = 1e-280
SAFE_HIGH = 1e280


# --------------------------------------------------------------------------- norms

def sum_of_squares(values):
    """Return the sum of the squares of values, summed in their order (floats or rows)."""
    total = values[0] * values[0]
    for value in values[1:]:
        total = total + value * value
    return total


def squared_norm(x, y, z, w):
    """Return x^2 + y^2 + z^2 + w^2, summed in this order (floats or rows)."""
    return x * x + y * y + z * z + w * w


def scaled(values):
    """
    Return (values, n, exponents): values rescaled where needed, n their sum of squares.

    An item whose n could have under- or overflowed (outside (SAFE_LOW, SAFE_HIGH)) is
    multiplied by 2^-e (e its exponent: its largest magnitude goes to [0.5, 1)), an exact
    scaling; the others keep e = 0 (exponents is None when no item needed it). A zero item stays
    zero (n == 0). Floats or rows.
    """
    n = sum_of_squares(values)
    unsafe = (n <= SAFE_LOW) | (n >= SAFE_HIGH)
    if not ar.any_true(unsafe):
        return values, n, None
    rows = np.array(values, dtype=np.float64).reshape(len(values), -1)
    _, exponents = np.frexp(np.abs(rows).max(axis=0))
    exponents = np.where(unsafe, exponents, 0)
    rows = np.ldexp(rows, -exponents)
    if ar.one_item(n):
        return rows[:, 0].tolist(), sum_of_squares(rows[:, 0].tolist()), int(exponents[0])
    return rows, sum_of_squares(rows), exponents


def scaled_quaternion(q):
    """Return (x, y, z, w, n) of quaternion components q as ``scaled`` rescales them."""
    (x, y, z, w), n, _ = scaled(q)
    return x, y, z, w, n


def length(values):
    """Return the Euclidean length of values (floats or rows), free of under- and overflow."""
    values, n, exponents = scaled(values)
    if exponents is None:
        return ar.sqrt(n)
    with np.errstate(over='ignore'):  # a length beyond the float range is inf
        lengths = np.ldexp(np.sqrt(n), exponents)
    return float(lengths) if ar.one_item(n) else lengths


def _raise_zero(values, n, name, what):
    """Raise InputError for the first item of values whose sum of squares n is zero."""
    def problem(index):
        return (f' is zero ({ar.format_values(ar.item_values(values, index))}); {what} must '
                'be nonzero')

    ar.raise_for(n == 0.0, name, problem, ar.one_item(n))


def unit_vector(values, name, what):
    """
    Return values (floats or rows) divided by their length.

    A zero item raises InputError: ``name is zero ([...]); what must be nonzero``.
    """
    scaled_values, n, exponents = scaled(values)
    if exponents is not None:  # else every n is safe, so nonzero
        _raise_zero(values, n, name, what)
    norm = ar.sqrt(n)
    return tuple([value / norm for value in scaled_values])


def unit_quaternion(q, name='q_xyzw', what='a rotation quaternion'):
    """Return the unit (x, y, z, w) of quaternion components q; a zero one raises."""
    return unit_vector(q, name, what)


def canonical(x, y, z, w):
    """Return q or -q, whichever has w > 0 (w == 0: first nonzero of x, y, z > 0); no -0.0."""
    flip = w < 0.0
    zero = w == 0.0
    if ar.any_true(zero):  # (rare: half turns)
        flip = flip | (zero & ((x < 0.0) | ((x == 0.0) & ((y < 0.0) | ((y == 0.0) & (z < 0.0))))))
    sign = ar.where(flip, -1.0, 1.0)
    return x * sign + 0.0, y * sign + 0.0, z * sign + 0.0, w * sign + 0.0


# --------------------------------------------------------------------------- quaternions

def hamilton(q1, q2):
    """Return the 4 components (x, y, z, w) of the Hamilton product q1 q2 (floats or rows)."""
    x1, y1, z1, w1 = q1
    x2, y2, z2, w2 = q2
    return (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2)


def matrix_entries(x, y, z, w, s):
    """
    Return the 9 row-major entries of the rotation matrix of quaternion (x, y, z, w).

    s is ``2 / (x^2 + y^2 + z^2 + w^2)``, so the quaternion need not be unit. Floats or rows.
    """
    xs, ys, zs = x * s, y * s, z * s
    xx, yy, zz = x * xs, y * ys, z * zs
    xy, xz, yz = x * ys, x * zs, y * zs
    wx, wy, wz = w * xs, w * ys, w * zs
    return (1.0 - (yy + zz), xy - wz, xz + wy,
            xy + wz, 1.0 - (xx + zz), yz - wx,
            xz - wy, yz + wx, 1.0 - (xx + yy))


def quaternion_matrix_entries(q):
    """Return the 9 row-major matrix entries of a safe nonzero xyzw quaternion (unchecked)."""
    x, y, z, w = q
    return matrix_entries(x, y, z, w, 2.0 / squared_norm(x, y, z, w))


def nonzero_quaternion(q):
    """Return (x, y, z, w, n) of ``scaled_quaternion(q)``; a zero quaternion raises InputError."""
    (x, y, z, w), n, exponents = scaled(q)
    if exponents is not None:  # else every n is safe, so nonzero
        _raise_zero(q, n, 'q_xyzw', 'a rotation quaternion')
    return x, y, z, w, n


def quaternion_matrix(q):
    """
    Return the 9 matrix entries of quaternion components q, which need not be unit.

    Tiny and huge quaternions are rescaled exactly first; a zero one raises InputError.
    """
    x, y, z, w, n = nonzero_quaternion(q)
    return matrix_entries(x, y, z, w, 2.0 / n)


def rotation_angle(x, y, z, w):
    """Return the angle in [0, pi] of a unit quaternion: ``2 atan2(|(x, y, z)|, |w|)``."""
    return 2.0 * ar.arctan2(ar.sqrt(x * x + y * y + z * z), abs(w))


# --------------------------------------------------------------------------- matrices

def orthonormality_terms(m):
    """Return the 6 distinct entries of R^T R - I of 9 row-major entries (floats or rows)."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = m
    return (r00 * r00 + r10 * r10 + r20 * r20 - 1.0,
            r01 * r01 + r11 * r11 + r21 * r21 - 1.0,
            r02 * r02 + r12 * r12 + r22 * r22 - 1.0,
            r00 * r01 + r10 * r11 + r20 * r21,
            r00 * r02 + r10 * r12 + r20 * r22,
            r01 * r02 + r11 * r12 + r21 * r22)


def determinant(m):
    """Return det R of 9 row-major entries (floats or rows)."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = m
    return (r00 * (r11 * r22 - r12 * r21) - r01 * (r10 * r22 - r12 * r20)
            + r02 * (r10 * r21 - r11 * r20))


def is_rotation(m, tolerance):
    """Tell whether 9 entries form a rotation: max|R^T R - I| <= tolerance, det R > 0."""
    ok = determinant(m) > 0.0
    for term in orthonormality_terms(m):
        ok = ok & (abs(term) <= tolerance)
    return ok


def rotation_problem(values, tolerance, part=''):
    """Return the problem text of the 9 entries (floats) of a matrix that is no rotation."""
    error = float(np.max(np.abs(np.array(orthonormality_terms(values), dtype=np.float64))))
    det = float(determinant(values))
    if det > 0.0:
        return (f'{part} is not orthonormal: max|R^T R - I| = {error:.3g} exceeds the '
                f'tolerance {tolerance:g}')
    kind = 'a reflection' if det < 0.0 else 'singular'
    detail = '' if error <= tolerance else (f'; also max|R^T R - I| = {error:.3g} exceeds the '
                                            f'tolerance {tolerance:g}')
    return f'{part} is {kind}, not a rotation: det = {det:.6g} (a rotation has det = +1){detail}'


def checked_rotation(m, tolerance, name, part=''):
    """
    Return the 9 row-major entries m after checking that each item is a rotation.

    The first item that fails ``is_rotation`` (NaN fails) raises InputError naming name,
    with the problem of ``rotation_problem`` (part names the block checked: ' rotation
    block'). Floats or rows.
    """
    ok = is_rotation(m, tolerance)
    ar.raise_for(ar.not_(ok), name, lambda index: rotation_problem(
        ar.item_values(m, index), tolerance, part), ar.one_item(ok))
    return m


def shepperd_terms(m):
    """
    Return the entries of K = 4 q q^T of a rotation matrix (Shepperd's method).

    Returns ``(xx, yy, zz, ww, xy, xz, xw, yz, yw, zw)``, each four times the product of
    the two components. Floats or rows.
    """
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = m
    trace = r00 + r11 + r22
    return (1.0 + 2.0 * r00 - trace, 1.0 + 2.0 * r11 - trace, 1.0 + 2.0 * r22 - trace,
            1.0 + trace, r01 + r10, r02 + r20, r21 - r12, r12 + r21, r02 - r20, r10 - r01)


def shepperd(m):
    """
    Return the canonical unit quaternion (x, y, z, w) of 9 row-major rotation entries.

    K = 4 q q^T is built from the entries; its column with the largest diagonal entry
    (ties to x, then y, then z) is 4 q_c q with |q_c| >= 1/2, so normalizing it is well
    conditioned everywhere, exact at 180 degrees. Reference: S. W. Shepperd, "Quaternion
    from rotation matrix", J. Guidance and Control 1(3), 1978. Floats or rows.
    """
    xx, yy, zz, ww, xy, xz, xw, yz, yw, zw = shepperd_terms(m)
    q = ar.where(zz >= ww, (xz, yz, zz, zw), (xw, yw, zw, ww))
    q = ar.where((yy >= zz) & (yy >= ww), (xy, yy, yz, yw), q)
    a, b, c, d = ar.where((xx >= yy) & (xx >= zz) & (xx >= ww), (xx, xy, xz, xw), q)
    norm = ar.sqrt(a * a + b * b + c * c + d * d)
    return canonical(a / norm, b / norm, c / norm, d / norm)
