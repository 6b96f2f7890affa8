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
Homogeneous 4x4 transforms in pure numpy.

Conventions
-----------
Glossary
    ``transform`` / ``T``: homogeneous transform, shape (4, 4), row-major numpy,
    ``T = [[R, t], [0, 0, 0, 1]]`` with a rotation ``R`` (3, 3) and translation ``t`` (3,).
    ``q_xyzw``: quaternion (x, y, z, w), scalar last (see ``pose_tools.core.rotations``).
    ``points``: (3,) or (N, 3) positions.
Frames
    ``T_target_source`` maps points from frame ``source`` into frame ``target``:
    ``p_target = R p_source + t``, and ``T_a_b @ T_b_c == T_a_c`` (indices cancel), as in
    tf2's ``lookup_transform(target_frame, source_frame)``. Rotations are active, vectors
    are columns, frames right-handed (REP 103), lengths in the caller's unit (metres in ROS).
Composition
    Current-frame (post-multiply) composition of ``A1, ..., An`` is ``A1 A2 ... An``: each
    transform is expressed in the frame produced by the ones before it (a DH chain
    ``T_0_n = A_1^0 A_2^1 ... A_n^{n-1}``). Fixed-frame (pre-multiply) composition is
    ``An ... A2 A1``: each transform is expressed in the original fixed frame.
Validation
    A transform is valid when it is finite, its bottom row is ``[0, 0, 0, 1]`` within the
    tolerance and its rotation block is a rotation (``max|R^T R - I| <= tolerance``,
    ``det R > 0``). Every function accepts one item or an (N, ...) batch and returns the same
    layout; inputs are never modified. Bad input raises ``ValueError`` naming the argument,
    prefixed ``item K: `` (0-based) for a batch item.
"""

import numpy as np

from . import _arrays as ar
from .rotations import _kernels as rb
from .rotations.matrices import nearest_rotation

__all__ = [
    'transform_from', 'transform_from_quaternion', 'rotation_translation_from_transform',
    'quaternion_translation_from_transform', 'check_transform', 'orthonormalize_transform',
    'invert_transform', 'compose_transforms', 'apply_transform',
]

_DEFAULT_TOLERANCE = ar.DEFAULT_TOLERANCE
_T = (4, 4)
_ROTATION_ROWS = (0, 1, 2, 4, 5, 6, 8, 9, 10)  # of the 16 row-major entries of a transform


# --------------------------------------------------------------------------- formulas
# Each takes the 16 row-major entries c of a transform (floats or rows).

def _rotation(c):
    """Return the 9 entries of the rotation block."""
    return [c[row] for row in _ROTATION_ROWS]


def _translation(c):
    """Return the 3 entries of the translation."""
    return c[3], c[7], c[11]


def _checked(c, tolerance, name, rotation=True):
    """Return c after checking its bottom row and (when rotation) its rotation block."""
    bad = (abs(c[12]) > tolerance) | (abs(c[13]) > tolerance) | (abs(c[14]) > tolerance) \
        | (abs(c[15] - 1.0) > tolerance)

    def problem(index):
        bottom = ar.format_values(ar.item_values(c[12:16], index))
        return f' bottom row must be [0, 0, 0, 1] (within {tolerance:g}), got {bottom}'

    ar.raise_for(bad, name, problem, ar.one_item(bad))
    if rotation:
        rb.checked_rotation(_rotation(c), tolerance, name, ' rotation block')
    return c


def _assembled(m, t):
    """Return the 16 entries of ``[[R, t], [0, 0, 0, 1]]`` of 9 rotation and 3 translation ones."""
    return (m[0], m[1], m[2], t[0], m[3], m[4], m[5], t[1], m[6], m[7], m[8], t[2],
            0.0, 0.0, 0.0, 1.0)


def _inverse(c):
    """Return the 16 entries of the inverse ``[[R^T, -R^T t], [0, 0, 0, 1]]``."""
    r00, r01, r02, x, r10, r11, r12, y, r20, r21, r22, z = c[:12]
    return (r00, r10, r20, -(r00 * x + r10 * y + r20 * z),
            r01, r11, r21, -(r01 * x + r11 * y + r21 * z),
            r02, r12, r22, -(r02 * x + r12 * y + r22 * z), 0.0, 0.0, 0.0, 1.0)


def _mapped(c, p):
    """Return ``R p + t`` of a point's 3 entries."""
    x, y, z = p
    return (c[0] * x + c[1] * y + c[2] * z + c[3], c[4] * x + c[5] * y + c[6] * z + c[7],
            c[8] * x + c[9] * y + c[10] * z + c[11])


def _of_transforms(T, tolerance, formula, shapes, name='T'):
    """Return formula of the checked entries of transforms T, (4, 4) or (N, 4, 4)."""
    tolerance = ar.check_tolerance(tolerance)
    return ar.evaluate(lambda c: formula(_checked(c, tolerance, name)), [(T, name, _T)], shapes)


# --------------------------------------------------------------------------- public

def transform_from(R, t, tolerance=_DEFAULT_TOLERANCE):
    """
    Return homogeneous transforms ``[[R, t], [0, 0, 0, 1]]``, (4, 4) or (N, 4, 4).

    R, (3, 3) or (N, 3, 3), is validated as ``check_rotation_matrix`` does with tolerance;
    t is (3,) or (N, 3); one R pairs with each of N translations and vice versa.
    ``InputError`` for a non-rotation, a non-finite translation, a wrong shape or batch
    lengths that differ.

    """
    tolerance = ar.check_tolerance(tolerance)
    return ar.evaluate(lambda m, v: _assembled(rb.checked_rotation(m, tolerance, 'R'), v),
                       [(R, 'R', (3, 3)), (t, 't', (3,))], _T)


def transform_from_quaternion(q_xyzw, t):
    """
    Return homogeneous transforms ``[[R(q), t], [0, 0, 0, 1]]`` of quaternions and translations.

    R(q) is ``matrix_from_quaternion`` of q_xyzw, (4,) or (N, 4), bit for bit (tiny and
    huge quaternions rescaled, a zero one rejected); t and the pairing are as in
    ``transform_from``.

    """
    return ar.evaluate(lambda q, v: _assembled(rb.quaternion_matrix(q), v),
                       [(q_xyzw, 'q_xyzw', (4,)), (t, 't', (3,))], _T)


def check_transform(T, tolerance=_DEFAULT_TOLERANCE):
    """
    Validate homogeneous transforms and return them as a float64 copy of the same layout.

    T is (4, 4) or (N, 4, 4). It is valid when finite, its bottom row is within tolerance
    of ``[0, 0, 0, 1]`` and its rotation block passes ``check_rotation_matrix`` with the
    same tolerance. This is the one rigid-transform check of the core: the camera pose and
    the DH base and tool transforms use it. ``InputError`` names the first bad item
    (``item K: T ...``) and what is wrong (shape, finiteness, bottom row, orthonormality,
    reflection).

    """
    return _of_transforms(T, tolerance, lambda c: c, _T)


def orthonormalize_transform(T, tolerance=_DEFAULT_TOLERANCE):
    """
    Replace the rotation block of transforms by the nearest rotation matrix.

    T, (4, 4) or (N, 4, 4), has a rotation block that is only approximately orthonormal
    (noise, accumulated round-off); its bottom row must be within tolerance of
    ``[0, 0, 0, 1]``. The block becomes ``nearest_rotation_matrix`` of it, the translation
    is kept and the bottom row is exact. ``InputError`` for non-finite values, another
    bottom row or a block with ``det <= 0``.

    """
    tolerance = ar.check_tolerance(tolerance)

    def formula(c):
        c = _checked(c, tolerance, 'T', rotation=False)
        return _assembled(nearest_rotation(_rotation(c), 'T', ' rotation block'),
                          _translation(c))

    return ar.evaluate(formula, [(T, 'T', _T)], _T)


def rotation_translation_from_transform(T, tolerance=_DEFAULT_TOLERANCE):
    """
    Split valid transforms (see ``check_transform``) into rotation blocks and translations.

    Returns R, (3, 3) or (N, 3, 3), and t, (3,) or (N, 3).

    """
    return _of_transforms(T, tolerance, lambda c: (_rotation(c), _translation(c)),
                          ((3, 3), (3,)))


def quaternion_translation_from_transform(T, tolerance=_DEFAULT_TOLERANCE):
    """
    Split valid transforms into canonical unit quaternions (``w >= 0``) and translations.

    Returns q_xyzw, (4,) or (N, 4), by Shepperd's method, and t, (3,) or (N, 3); T is
    validated as ``check_transform`` does with tolerance.

    """
    return _of_transforms(T, tolerance, lambda c: (rb.shepperd(_rotation(c)), _translation(c)),
                          ((4,), (3,)))


def invert_transform(T, tolerance=_DEFAULT_TOLERANCE):
    """
    Return the inverse transforms ``[[R^T, -R^T t], [0, 0, 0, 1]]``: ``T_b_a = invert(T_a_b)``.

    This is the exact inverse of a rigid transform (not the transpose of T, and cheaper and
    better conditioned than a general matrix inverse), so ``T_inv @ T = I``. T is (4, 4)
    or (N, 4, 4), validated as ``check_transform`` does with tolerance.

    """
    return _of_transforms(T, tolerance, _inverse, _T)


def compose_transforms(transforms, fixed_frame=False, tolerance=_DEFAULT_TOLERANCE, check=True):
    """
    Compose a chain of transforms into one (4, 4) transform.

    Parameters
    ----------
    transforms : sequence of array-like (4, 4), or array-like, shape (N, 4, 4)
        The chain A1, ..., An in application order, each validated as ``check_transform``
        does with tolerance (the message names the item, ``item K: ``). A single (4, 4)
        array is a chain of one; an empty sequence composes to the identity.
    fixed_frame : bool
        False (default): current-frame, post-multiplied, ``A1 A2 ... An`` (each transform
        relative to the frame the previous ones produced, as in a DH chain). True:
        fixed-frame, pre-multiplied, ``An ... A2 A1`` (each relative to the fixed frame).
    tolerance : float
        The tolerance of the check.
    check : bool
        False skips the check, for float64 transforms valid by construction (those of
        ``transform_from_quaternion`` and their inverses): the same result without the
        check, which costs more than the product of a short chain. Only the shape is read.

    """
    try:
        empty = len(transforms) == 0
    except TypeError:
        empty = False
    if empty:
        return np.eye(4)
    if check:
        batch = _of_transforms(transforms, tolerance, lambda c: c, _T, 'transforms')
    else:
        batch = np.asarray(ar.components(transforms, 'transforms', _T, finite=False)[0])
    batch = batch.reshape(-1, 4, 4) if check else batch.T.reshape(-1, 4, 4)
    if fixed_frame:
        batch = batch[::-1]
    # Pairwise (tree) reduction keeps the order and needs only log2(N) vectorized products.
    while batch.shape[0] > 1:
        paired = np.matmul(batch[0:-1:2], batch[1::2])
        if batch.shape[0] % 2:
            paired = np.concatenate([paired, batch[-1:]])
        batch = paired
    return batch[0].copy()


def apply_transform(T, points, tolerance=_DEFAULT_TOLERANCE):
    """
    Map points through transforms ``T_target_source``: ``p' = R p + t``.

    Parameters
    ----------
    T : array-like, shape (4, 4) or (N, 4, 4)
        Transforms, validated as ``check_transform`` does with tolerance.
    points : array-like, shape (3,) or (N, 3)
        Points in the source frame. One transform maps each of N points (a matrix product:
        rows may differ from one-by-one calls in the last bit), N transforms map one point
        each (or all the same single point).
    tolerance : float
        The tolerance of the check.

    Returns
    -------
    points : ndarray, shape (3,) or (N, 3)
        Points in the target frame. ``InputError`` for an invalid transform, a non-finite
        point, a wrong shape or batch lengths that differ.

    """
    if ar.one_and_many(T, 2, points, 2):
        T = check_transform(T, tolerance)
        pts, _ = ar.components(points, 'points', (3,))
        return pts.T @ T[:3, :3].T + T[:3, 3]  # one transform, many points: a matrix product
    tolerance = ar.check_tolerance(tolerance)
    return ar.evaluate(lambda c, p: _mapped(_checked(c, tolerance, 'T'), p),
                       [(T, 'T', _T), (points, 'points', (3,))], (3,))
