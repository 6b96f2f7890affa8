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
Private kernels of the rotation modules: layouts, blocks, validation and shared formulas.

Layouts
    A batch is handled component-major: the rows of a (K, N) array (or K separate rows) are
    the components, x, y, z, w of quaternions and r00, r01, ..., r22 of matrices, so every
    formula reads and writes whole rows. Large batches run in blocks of ``BLOCK`` items, so
    the temporaries stay in cache, and results go straight into the output array.
Formulas
    Each formula is written once with ``+ - * /`` and ``sqrt`` only, so it runs unchanged on
    Python floats (the single-item fast paths) and on numpy rows (batches) and gives bitwise
    the same result both ways: IEEE arithmetic is correctly rounded and nothing is fused.
    ``arctan2`` goes through numpy in both paths, because numpy's vectorized routine may
    differ from the math module's in the last bit.
Validation
    A fast path validates by computing: a quaternion whose squared norm is not within
    (``SAFE_LOW``, ``SAFE_HIGH``) or a matrix that fails the rotation test is handed to the
    reference checks, which raise the documented message for the first bad item (or, for
    huge or tiny but valid quaternions, the block is rescaled by exact powers of two).
"""

import math

import numpy as np

from .. import _arrays as ar
from .._arrays import first_bad, format_values

# Squared norms outside this range could have under- or overflowed: rescale or reject.
SAFE_LOW = 1e-280
SAFE_HIGH = 1e280


def sum_squares(comp):
    """Return the column sums of squares of (K, N), summed row by row (batch-independent)."""
    total = comp[0] * comp[0]
    for row in comp[1:]:
        total += row * row
    return total


def norms(comp):
    """
    Return the Euclidean norms of the columns of (K, N), free of under/overflow.

    Each column stands alone: one whose squared norm leaves (SAFE_LOW, SAFE_HIGH) is
    rescaled by its largest magnitude, the others are not, so a column's norm does not
    depend on the rest of the batch (an item gives the same bits alone or in any batch).
    """
    with np.errstate(over='ignore', under='ignore', invalid='ignore'):
        squared = sum_squares(comp)
    lengths = np.sqrt(squared)
    unsafe = ~((squared > SAFE_LOW) & (squared < SAFE_HIGH))
    if unsafe.any():
        part = comp[:, unsafe]
        scale = np.abs(part).max(axis=0)
        with np.errstate(invalid='ignore'):
            scaled = part / np.where(scale > 0.0, scale, 1.0)
        with np.errstate(over='ignore'):  # a norm beyond the float range is inf
            lengths[unsafe] = np.sqrt(sum_squares(scaled)) * scale
    return lengths


def norm_floats(values):
    """
    Return (x, y, z, w, norm) of one float quaternion as ``norms`` gives it, or None.

    None when the input is no single float quaternion or its norm needs rescaling (or it is
    zero or not finite): the batch path then decides, with the reference messages.
    """
    values = ar.floats4(values)
    if values is None:
        return None
    x, y, z, w = values
    squared = x * x + y * y + z * z + w * w  # sum_squares
    if not SAFE_LOW < squared < SAFE_HIGH:
        return None
    return x, y, z, w, math.sqrt(squared)


def unit_floats(values):
    """Return the 4 floats of one quaternion divided by its norm as ``normalized`` does."""
    values = norm_floats(values)
    if values is None:
        return None
    x, y, z, w, length = values
    return x / length, y / length, z / length, w / length


def normalized(comp, name, what):
    """Return (K, N) divided by its column norms; a zero column raises ValueError."""
    lengths = norms(comp)
    bad = first_bad(lengths == 0.0)
    if bad is not None:
        raise ar.batch_error(name, f' is zero ({format_values(comp[:, bad])}); {what} must '
                             'be nonzero', bad, comp.shape[1])
    return comp / lengths


def quaternion_cm(q_xyzw, name):
    """Return validated unit quaternions (4, N) and the single flag (the reference checks)."""
    comp, single = ar.batch_cm(q_xyzw, name, (4,))
    return normalized(comp, name, 'a rotation quaternion'), single


def canonicalize(q):
    """Flip columns of a fresh (4, N) array in place to w >= 0 (w == 0: first nonzero > 0)."""
    w = q[3]
    flip = w < 0.0
    zero_w = w == 0.0
    if zero_w.any():
        vec = q[:3, zero_w]
        first = vec[np.argmax(vec != 0.0, axis=0), np.arange(vec.shape[1])]
        flip[zero_w] = first < 0.0
    if flip.any():
        np.negative(q, out=q, where=flip)
    q += 0.0  # turn -0.0 into 0.0
    return q


def canonical_floats(x, y, z, w):
    """Return the canonical sign of one quaternion of floats, as canonicalize does (a tuple)."""
    if w > 0.0:  # the common case: no flip, and w + 0.0 is w
        return x + 0.0, y + 0.0, z + 0.0, w
    if w < 0.0 or (w == 0.0 and (x < 0.0 or (x == 0.0 and (y < 0.0 or (
            y == 0.0 and z < 0.0))))):
        return -x + 0.0, -y + 0.0, -z + 0.0, -w + 0.0
    return x + 0.0, y + 0.0, z + 0.0, w + 0.0


def hamilton(q1, q2):
    """Return the 4 components (x, y, z, w) of the Hamilton product q1 q2 (floats or rows)."""
    x1, y1, z1, w1 = q1
    x2, y2, z2, w2 = q2
    return (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2)


def multiply(q1, q2):
    """Return the Hamilton products of broadcastable (4, N) xyzw arrays."""
    return np.stack(hamilton(q1, q2))


def conjugate(q):
    """Return (-x, -y, -z, w) of a (4, N) array as a new array."""
    out = 0.0 - q
    out[3] = q[3]
    return out


# --------------------------------------------------------------------------- quaternion blocks

def squared_norm(x, y, z, w):
    """Return x^2 + y^2 + z^2 + w^2, summed in this order (floats or rows)."""
    return x * x + y * y + z * z + w * w


def quaternion_block(arr, block, name, state):
    """
    Return the rows x, y, z, w of arr[block] (an (N, 4) array) and their squared norms.

    A block with a squared norm outside (SAFE_LOW, SAFE_HIGH) is checked against the whole
    input once (raising the reference message for a non-finite or zero quaternion); a valid
    one is then rescaled by exact powers of two, which changes no result.
    state is a dict shared by the blocks of one call.
    """
    x, y, z, w = arr[block].T
    n = squared_norm(x, y, z, w)
    if n.min() > SAFE_LOW and n.max() < SAFE_HIGH:
        return x, y, z, w, n
    if not state.get('checked'):
        quaternion_cm(arr, name)  # raises for the first bad item of the whole input
        state['checked'] = True
    rows = arr[block].T
    _, exponents = np.frexp(np.abs(rows).max(axis=0))
    x, y, z, w = np.ldexp(rows, -exponents)
    return x, y, z, w, squared_norm(x, y, z, w)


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
    """Return the 9 row-major matrix entries of a nonzero xyzw quaternion (floats or rows)."""
    x, y, z, w = q
    return matrix_entries(x, y, z, w, 2.0 / squared_norm(x, y, z, w))


def matrix_floats(values):
    """
    Return the 9 matrix entries of one quaternion given as 4 floats, or None.

    The float path of ``matrix_from_quaternion``: None when values are no 4 floats or the
    squared norm needs rescaling (tiny, huge, zero, not finite), which the batch path decides.
    """
    values = ar.floats4(values)
    if values is None:
        return None
    x, y, z, w = values
    n = x * x + y * y + z * z + w * w  # squared_norm, inlined
    if SAFE_LOW < n < SAFE_HIGH:
        return matrix_entries(x, y, z, w, 2.0 / n)
    return None


def matrix_from_unit(q):
    """Return the (9, N) matrices of nonzero (4, N) xyzw quaternions."""
    return np.stack(quaternion_matrix_entries(q))


def matrix_from_floats(q):
    """Return a new (3, 3) array: matrix_from_unit of one nonzero quaternion of 4 floats."""
    R = np.empty((3, 3))
    ar.PACK9(R, 0, *quaternion_matrix_entries(q))
    return R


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


def orthonormality_errors(m):
    """Return max|R^T R - I| of each (9, N) matrix (NaN for non-finite items)."""
    terms = orthonormality_terms(m)
    errors = np.abs(terms[0])
    for term in terms[1:]:
        np.maximum(errors, np.abs(term), out=errors)
    return errors


def is_rotation_floats(m, tolerance):
    """Tell whether 9 floats form a rotation, deciding exactly as check_rotation does."""
    for term in orthonormality_terms(m):
        if not -tolerance <= term <= tolerance:
            return False
    return determinant(m) > 0.0


def rotation_floats(R, tolerance):
    """
    Return the 9 floats of one float rotation matrix that passes the check, else None.

    None for any other input, an invalid tolerance or a matrix that fails (NaN and inf fail):
    the reference path then decides, with its messages.
    """
    m, key = _ROTATIONS.recall(R, tolerance)
    if m is not None:
        return m
    m, tol = ar.floats9(R), ar.fast_tolerance(tolerance)
    if m is not None and tol is not None and is_rotation_floats(m, tol):
        return _ROTATIONS.store(key, tolerance, m)
    return None


_ROTATIONS = ar.CheckMemo()  # the last single matrix that passed rotation_floats


def rotation_block_ok(m, tolerance):
    """Tell whether every matrix of 9 rows passes check_rotation (False for NaN or inf)."""
    with np.errstate(invalid='ignore', over='ignore'):
        return bool(((orthonormality_errors(m) <= tolerance)
                     & (determinant(m) > 0.0)).all())


def check_rotation(m, tolerance, name, part=''):
    """
    Raise InputError for the first matrix of a finite (9, N) array that is no rotation.

    part names the block of the field checked (' rotation block'), so ``field`` stays name.
    """
    errors = orthonormality_errors(m)
    dets = determinant(m)
    bad = first_bad(~(errors <= tolerance) | ~(dets > 0.0))
    if bad is None:
        return m
    error, det = errors[bad], dets[bad]
    orthonormal = error <= tolerance
    if det <= 0.0:
        kind = 'a reflection' if det < 0.0 else 'singular'
        detail = '' if orthonormal else (f'; also max|R^T R - I| = {error:.3g} exceeds the '
                                         f'tolerance {tolerance:g}')
        raise ar.batch_error(name, f'{part} is {kind}, not a rotation: det = {det:.6g} '
                             f'(a rotation has det = +1){detail}', bad, m.shape[1])
    raise ar.batch_error(name, f'{part} is not orthonormal: max|R^T R - I| = {error:.3g} exceeds '
                         f'the tolerance {tolerance:g}', bad, m.shape[1])


def rotation_cm(R, tolerance, name):
    """Return validated rotation matrices (9, N) and the single flag (the reference checks)."""
    comp, single = ar.batch_cm(R, name, (3, 3))
    return check_rotation(comp, ar.check_tolerance(tolerance), name), single


def rotation_rows(arr, block, tolerance, name, full):
    """
    Return the 9 rows of the (N, 9) matrices arr[block], validated as rotations.

    On failure the whole input full is checked by the reference path, which raises.
    """
    m = arr[block].T
    if not rotation_block_ok(m, tolerance):
        rotation_cm(full, tolerance, name)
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


def shepperd_floats(m):
    """Return the canonical unit quaternion of 9 floats of a valid rotation (as the rows do)."""
    xx, yy, zz, ww, xy, xz, xw, yz, yw, zw = shepperd_terms(m)
    if xx >= yy and xx >= zz and xx >= ww:
        a, b, c, d = xx, xy, xz, xw
    elif yy >= zz and yy >= ww:
        a, b, c, d = xy, yy, yz, yw
    elif zz >= ww:
        a, b, c, d = xz, yz, zz, zw
    else:
        a, b, c, d = xw, yw, zw, ww
    norm = math.sqrt(a * a + b * b + c * c + d * d)
    return canonical_floats(a / norm, b / norm, c / norm, d / norm)


def shepperd_rows(m):
    """
    Return canonical unit quaternions (4, N) of rotation matrices given as 9 rows.

    K = 4 q q^T is built from the matrix entries; its column with the largest diagonal
    entry is 4 q_c q with |q_c| >= 1/2, so normalizing it is well conditioned everywhere,
    exact at 180 degrees (where w = 0 and the axis comes from the symmetric part R + R^T).
    Ties go to x, then y, then z. Reference: S. W. Shepperd, "Quaternion from rotation
    matrix", J. Guidance and Control 1(3), 1978.
    """
    xx, yy, zz, ww, xy, xz, xw, yz, yw, zw = shepperd_terms(m)
    q = np.stack([xw, yw, zw, ww])  # the w column, then overwritten by larger diagonals
    use_z = zz >= ww
    np.copyto(q, np.stack([xz, yz, zz, zw]), where=use_z)
    use_y = (yy >= zz) & (yy >= ww)
    np.copyto(q, np.stack([xy, yy, yz, yw]), where=use_y)
    use_x = (xx >= yy) & (xx >= zz) & (xx >= ww)
    np.copyto(q, np.stack([xx, xy, xz, xw]), where=use_x)
    q /= np.sqrt(sum_squares(q))
    return canonicalize(q)


def angles_from_unit(q):
    """Return the rotation angles in [0, pi] of unit (4, N) quaternions."""
    return 2.0 * np.arctan2(np.sqrt(sum_squares(q[:3])), np.abs(q[3]))


def quaternion_from_valid_matrix(m):
    """Return canonical unit quaternions (4, N) of (9, N) rotation matrices."""
    return shepperd_rows(m)
