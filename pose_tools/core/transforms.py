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
from ._arrays import as_batch, first_bad, format_values, unbatch
from .rotations import _kernels as rb
from .rotations.matrices import _nearest_rotation_batch
from .rotations.quaternions import matrix_from_quaternion

__all__ = [
    'transform_from', 'transform_from_quaternion', 'rotation_translation_from_transform',
    'quaternion_translation_from_transform', 'check_transform', 'orthonormalize_transform',
    'invert_transform', 'compose_transforms', 'apply_transform',
]

_DEFAULT_TOLERANCE = 1e-6
_BOTTOM_ROW = np.array([0.0, 0.0, 0.0, 1.0])


# Rows of the component-major (16, N) form of (N, 4, 4) transforms.
_ROTATION_ROWS = [0, 1, 2, 4, 5, 6, 8, 9, 10]
_TRANSLATION_ROWS = [3, 7, 11]


def _check_transform(c, tolerance, name, check_rotation=True):
    """Raise ValueError for the first invalid transform of a finite (16, N) array."""
    bottom = c[12:16]
    row_errors = np.abs(bottom - _BOTTOM_ROW[:, None]).max(axis=0, initial=0.0)
    bad = first_bad(row_errors > tolerance)
    if bad is not None:
        raise ar.batch_error(name, f' bottom row must be [0, 0, 0, 1] (within {tolerance:g}),'
                             f' got {format_values(bottom[:, bad])}', bad, c.shape[1])
    if check_rotation:
        rb.check_rotation(c[_ROTATION_ROWS], tolerance, name, ' rotation block')
    return c


def _transform_cm(T, tolerance, name):
    """Return the validated (N, 4, 4) batch, its (16, N) components and the single flag."""
    batch, single = as_batch(T, name, (4, 4))
    c = _check_transform(ar.cm(batch), ar.check_tolerance(tolerance), name)
    return batch, c, single


def _valid_floats(T, tolerance):
    """
    Return the 16 floats of one float64 (4, 4) transform that passes the check, else None.

    Decides exactly as _check_transform does; None sends every other input (and every
    invalid one) to the reference path, which raises its message.
    """
    c, key = _TRANSFORMS.recall(T, tolerance)
    if c is not None:
        return c
    tol = ar.fast_tolerance(tolerance)
    c = ar.finite_floats(T, ar.floats16)
    if c is None or tol is None:
        return None
    if max(abs(c[12]), abs(c[13]), abs(c[14]), abs(c[15] - 1.0)) > tol:
        return None
    if not rb.is_rotation_floats(_rotation_block(c), tol):
        return None
    return _TRANSFORMS.store(key, tolerance, c)


_TRANSFORMS = ar.CheckMemo()  # the last single transform that passed _valid_floats


def transform_floats(T, tolerance=_DEFAULT_TOLERANCE):
    """
    Return the 16 row-major floats of one float64 (4, 4) transform that passes the check.

    The float path of ``check_transform`` for callers that work on floats; None for every
    other input (a batch, a list, an invalid transform), which ``check_transform`` decides.
    """
    return _valid_floats(T, tolerance)


def _inverse_entries(c):
    """Return the top 12 row-major entries of the inverse of a transform (floats or rows)."""
    r00, r01, r02, x, r10, r11, r12, y, r20, r21, r22, z = c[:12]
    return (r00, r10, r20, -(r00 * x + r10 * y + r20 * z),
            r01, r11, r21, -(r01 * x + r11 * y + r21 * z),
            r02, r12, r22, -(r02 * x + r12 * y + r22 * z))


def _mapped_point(c, x, y, z):
    """Return ``R p + t`` of a transform's entries and a point (floats or rows)."""
    return (c[0] * x + c[1] * y + c[2] * z + c[3], c[4] * x + c[5] * y + c[6] * z + c[7],
            c[8] * x + c[9] * y + c[10] * z + c[11])


def _rotation_block(c):
    """Return the 9 rotation entries of the 16 floats of a transform."""
    return [c[row] for row in _ROTATION_ROWS]


def _pack_transform(out, offset, m, t):
    """Write the transform of 9 rotation floats and 3 translation floats at byte offset of out."""
    ar.PACK16(out, offset, m[0], m[1], m[2], t[0], m[3], m[4], m[5], t[1], m[6], m[7], m[8],
              t[2], 0.0, 0.0, 0.0, 1.0)


def _transform_floats(m, t):
    """Return a new (4, 4) array from 9 rotation floats and 3 translation floats."""
    T = np.empty((4, 4))
    _pack_transform(T, 0, m, t)
    return T


def _assemble(m, t):
    """Return (N, 4, 4) transforms from broadcastable (9, N) rotations and (3, N) translations."""
    c = np.zeros((16, max(m.shape[1], t.shape[1])))
    c[_ROTATION_ROWS] = m
    c[_TRANSLATION_ROWS] = t
    c[15] = 1.0
    return ar.rm(c, (4, 4))


def transform_from(R, t, tolerance=_DEFAULT_TOLERANCE):
    """
    Return homogeneous transforms ``[[R, t], [0, 0, 0, 1]]``, (4, 4) or (N, 4, 4).

    R, (3, 3) or (N, 3, 3), is validated as ``check_rotation_matrix`` does with tolerance;
    t is (3,) or (N, 3); one R pairs with each of N translations and vice versa.
    ``InputError`` for a non-rotation, a non-finite translation, a wrong shape or batch
    lengths that differ.

    """
    m, vector = rb.rotation_floats(R, tolerance), ar.finite_floats(t, ar.floats3)
    if m is not None and vector is not None:
        return _transform_floats(m, vector)
    m, single_r = rb.rotation_cm(R, tolerance, 'R')
    translations, single_t = as_batch(t, 't', (3,))
    ar.common_count((m.shape[1], 'R'), (translations.shape[0], 't'))
    return unbatch(_assemble(m, ar.cm(translations)), single_r and single_t)


def transform_from_quaternion(q_xyzw, t):
    """
    Return homogeneous transforms ``[[R(q), t], [0, 0, 0, 1]]`` of quaternions and translations.

    R(q) is ``matrix_from_quaternion`` of q_xyzw, (4,) or (N, 4), bit for bit (tiny and
    huge quaternions rescaled, a zero one rejected); t and the pairing are as in
    ``transform_from``.

    """
    m, vector = rb.matrix_floats(q_xyzw), ar.finite_floats(t, ar.floats3)
    if m is not None and vector is not None:
        return _transform_floats(m, vector)
    quaternions, translations = ar.small_items(q_xyzw, (4,)), ar.small_items(t, (3,))
    if quaternions is not None and translations is not None \
            and len(quaternions) == len(translations):  # item by item, on floats
        out = np.empty((len(quaternions), 4, 4))
        for index, (q, vector) in enumerate(zip(quaternions, translations)):
            m, vector = rb.matrix_floats(q), ar.finite_floats(vector, ar.floats3)
            if m is None or vector is None:
                break  # the batch path below rescales or raises
            _pack_transform(out, 128 * index, m, vector)
        else:
            return out
    R = matrix_from_quaternion(q_xyzw)  # the one quaternion -> matrix path, rescaling included
    single_q = R.ndim == 2
    translations, single_t = as_batch(t, 't', (3,))
    R = R.reshape(-1, 3, 3)
    ar.common_count((R.shape[0], 'q_xyzw'), (translations.shape[0], 't'))
    return unbatch(_assemble(ar.cm(R), ar.cm(translations)), single_q and single_t)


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
    if _valid_floats(T, tolerance) is not None:
        return T.copy()
    batch, _, single = _transform_cm(T, tolerance, 'T')
    return unbatch(batch, single)


def orthonormalize_transform(T, tolerance=_DEFAULT_TOLERANCE):
    """
    Replace the rotation block of transforms by the nearest rotation matrix.

    T, (4, 4) or (N, 4, 4), has a rotation block that is only approximately orthonormal
    (noise, accumulated round-off); its bottom row must be within tolerance of
    ``[0, 0, 0, 1]``. The block becomes ``nearest_rotation_matrix`` of it, the translation
    is kept and the bottom row is exact. ``InputError`` for non-finite values, another
    bottom row or a block with ``det <= 0``.

    """
    batch, single = as_batch(T, 'T', (4, 4))
    c = _check_transform(ar.cm(batch), ar.check_tolerance(tolerance), 'T', check_rotation=False)
    rotations = _nearest_rotation_batch(batch[:, :3, :3], 'T', ' rotation block')
    return unbatch(_assemble(ar.cm(rotations), c[_TRANSLATION_ROWS]), single)


def rotation_translation_from_transform(T, tolerance=_DEFAULT_TOLERANCE):
    """
    Split valid transforms (see ``check_transform``) into rotation blocks and translations.

    Returns R, (3, 3) or (N, 3, 3), and t, (3,) or (N, 3).

    """
    if _valid_floats(T, tolerance) is not None:
        return T[:3, :3].copy(), T[:3, 3].copy()
    batch, c, single = _transform_cm(T, tolerance, 'T')
    return (unbatch(ar.rm(c[_ROTATION_ROWS], (3, 3)), single),
            unbatch(ar.rm(c[_TRANSLATION_ROWS], (3,)), single))


def quaternion_translation_from_transform(T, tolerance=_DEFAULT_TOLERANCE):
    """
    Split valid transforms into canonical unit quaternions (``w >= 0``) and translations.

    Returns q_xyzw, (4,) or (N, 4), by Shepperd's method, and t, (3,) or (N, 3); T is
    validated as ``check_transform`` does with tolerance.

    """
    c = _valid_floats(T, tolerance)
    if c is not None:
        return ar.vector4(rb.shepperd_floats(_rotation_block(c))), T[:3, 3].copy()
    batch, c, single = _transform_cm(T, tolerance, 'T')
    q = rb.quaternion_from_valid_matrix(c[_ROTATION_ROWS])
    return unbatch(ar.rm(q, (4,)), single), unbatch(ar.rm(c[_TRANSLATION_ROWS], (3,)), single)


def invert_transform(T, tolerance=_DEFAULT_TOLERANCE):
    """
    Return the inverse transforms ``[[R^T, -R^T t], [0, 0, 0, 1]]``: ``T_b_a = invert(T_a_b)``.

    This is the exact inverse of a rigid transform (not the transpose of T, and cheaper and
    better conditioned than a general matrix inverse), so ``T_inv @ T = I``. T is (4, 4)
    or (N, 4, 4), validated as ``check_transform`` does with tolerance.

    """
    c = _valid_floats(T, tolerance)
    if c is not None:
        out = np.empty((4, 4))
        ar.PACK16(out, 0, *_inverse_entries(c), 0.0, 0.0, 0.0, 1.0)
        return out
    _, c, single = _transform_cm(T, tolerance, 'T')
    inverse = np.zeros_like(c)
    for row, entry in enumerate(_inverse_entries(c)):
        inverse[row] = entry
    inverse[15] = 1.0
    return unbatch(ar.rm(inverse, (4, 4)), single)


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
        batch, _, _ = _transform_cm(transforms, tolerance, 'transforms')
    else:
        batch, _ = ar.read_items(transforms, 'transforms', (4, 4))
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
    c, point = _valid_floats(T, tolerance), ar.finite_floats(points, ar.floats3)
    if c is not None and point is not None:
        out = np.empty(3)
        ar.PACK3(out, 0, *_mapped_point(c, *point))
        return out
    batch, c, single_t = _transform_cm(T, tolerance, 'T')
    pts, single_p = as_batch(points, 'points', (3,))
    ar.common_count((batch.shape[0], 'T'), (pts.shape[0], 'points'))
    if batch.shape[0] == 1 and pts.shape[0] > 1:
        # One transform, many points: a matrix product (rows may differ from one-by-one calls
        # in the last bit).
        out = pts @ batch[0, :3, :3].T + batch[0, :3, 3]
    else:
        out = ar.rm(np.stack(_mapped_point(c, *pts.T)), (3,))
    return unbatch(out, single_t and single_p)
