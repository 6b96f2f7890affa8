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
Every representation of rotations at once, from matrices or quaternions (``convert_rotation``).

Conventions: those of ``pose_tools.core.rotations`` (docs/CONVENTIONS.md). From matrices the
result is, bit for bit, the canonical quaternion ``q = quaternion_from_matrix(R)`` and
``euler_from_quaternion(q)``, ``axis_angle_from_quaternion(q)`` and
``rotation_vector_from_quaternion(q)``. From quaternions each representation is the
conversion of the given quaternion itself, bit for bit: ``matrix_from_quaternion``,
``quaternion_canonical(quaternion_normalize(q))``, ``euler_from_quaternion``,
``axis_angle_from_quaternion`` and ``rotation_vector_from_quaternion`` (no round trip
through the matrix). One item and batches of up to ``SMALL_BATCH`` run the float kernels of
those functions item by item in one pass, with a single numpy arctan2 call for every angle of
the batch (numpy's arctan2 gives the same bits on any array length, unlike the math
module's); larger batches call the functions themselves.
"""

import collections
import math

import numpy as np

from . import _kernels as rb
from .axis_angle import (_axis_angle_parts, _axis_of, _rotvec_parts, _rotvec_scaled,
                         axis_angle_from_quaternion, rotation_vector_from_quaternion)
from .euler import _arguments, _euler_plan, _euler_solution, euler_from_quaternion
from .quaternions import (matrix_from_quaternion, quaternion_canonical, quaternion_from_matrix,
                          quaternion_normalize)
from .. import _arrays as ar

__all__ = ['Representations', 'representations_from_matrix', 'representations_from_quaternion']

Representations = collections.namedtuple('Representations', (
    'matrices', 'q_xyzw', 'euler_angles', 'euler_alternative', 'gimbal_lock', 'axes', 'angles',
    'rotation_vectors'))
Representations.__doc__ = """\
The representations of rotations, each (N, ...) for a batch or one item's for one.

``matrices`` (N, 3, 3); ``q_xyzw`` (N, 4) canonical unit quaternions; ``euler_angles`` and
``euler_alternative`` (N, 3) and ``gimbal_lock`` (N,) as ``euler_from_quaternion`` gives
them; ``axes`` (N, 3) and ``angles`` (N,) as ``axis_angle_from_quaternion``;
``rotation_vectors`` (N, 3), radians. With ``as_lists=True`` every field is instead a flat
Python list of the same values in row-major order (``gimbal_lock`` a list of bools), N items
also for one: what a message adapter writes, without a numpy call per field.
"""

#: Item shapes of the fields of Representations (gimbal_lock, index 4, holds bools).
_SHAPES = ((3, 3), (4,), (3,), (3,), (), (3,), (), (3,))
_LOCK = 4
#: arctan2 arguments per item: six of the Euler solutions, the axis angle, the rotation vector.
_ATAN_PER_ITEM = 8


def _matrix_item(m):
    """
    Return the parts _rows takes of one rotation matrix of 9 floats (a rotation, checked).

    ``(m, q, Euler matrix, unit q of the axis angle, source q)``: q is
    ``quaternion_from_matrix``'s and the source of its Euler angles and rotation vector.
    """
    q = rb.shepperd_floats(m)  # quaternion_from_matrix's float path
    return m, q, rb.quaternion_matrix_entries(q), rb.unit_floats(q), q


def _quaternion_item(q, m):
    """
    Return the parts _rows takes of one quaternion of 4 floats and its matrix ``m``.

    m is ``matrix_floats(q)``, which is also the matrix ``euler_from_quaternion(q)`` solves;
    the output quaternion is the canonical unit q, as quaternion_canonical(quaternion_normalize)
    gives it, and the axis angle and rotation vector are those of q.
    """
    unit = rb.unit_floats(q)
    return m, rb.canonical_floats(*unit), m, unit, q


def _rows(items, plan, seq, degrees):
    """
    Return the Representations of N rotations' parts as flat lists (see ``as_lists``).

    items are ``_matrix_item`` or ``_quaternion_item`` tuples. An item at gimbal lock (or
    with an Euler angle rounded to -pi) gets its Euler angles from the batch path of
    ``euler_from_quaternion`` (with all the items' source quaternions).
    """
    parts, ys, xs = [], [], []
    for m, q, euler_m, unit, source in items:
        # euler_from_quaternion's float path: the six arctan2 pairs of its matrix.
        euler_y, euler_x = _arguments(euler_m, plan, math.sqrt)
        axis_parts = _axis_angle_parts(unit)  # axis_angle_from_quaternion's
        rotvec_parts = _rotvec_parts(source)  # rotation_vector_from_quaternion's
        ys += euler_y
        xs += euler_x
        ys += (axis_parts[4], rotvec_parts[4])
        xs += (axis_parts[3], rotvec_parts[3])
        parts.append((m, q, axis_parts, rotvec_parts))
    atan = np.arctan2(np.array(ys), np.array(xs)).tolist()
    matrices, quaternions, euler, alternative, axes, angles, rotvecs = [], [], [], [], [], [], []
    locked = False
    for index, (m, q, (x, y, z, _, norm), rotvec_parts) in enumerate(parts):
        start = _ATAN_PER_ITEM * index
        solution = _euler_solution(atan[start:start + 6], plan, degrees)
        if solution is None:
            locked = True
            solution = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))  # replaced below
        matrices += m
        quaternions += q
        euler += solution[0]
        alternative += solution[1]
        axes += _axis_of(x, y, z, norm)
        angles.append(2.0 * atan[start + 6])
        rotvecs += _rotvec_scaled(*rotvec_parts, atan[start + 7])
    if degrees:
        angles = np.rad2deg(angles).tolist()
    lock = [False] * len(parts)
    if locked:
        euler, alternative, lock = (np.ravel(part).tolist() for part in euler_from_quaternion(
            [item[4] for item in items], seq, degrees))
    return Representations(matrices, quaternions, euler, alternative, lock, axes, angles,
                           rotvecs)


def _finish(lists, single, as_lists):
    """Return _rows' lists as they are (as_lists), or as arrays: (N, ...) or one item's."""
    if as_lists:
        return lists
    count = len(lists.angles)
    parts = [np.array(values, dtype=bool if index == _LOCK else np.float64).reshape(
        (count,) + shape) for index, (values, shape) in enumerate(zip(lists, _SHAPES))]
    if single:
        parts = [part[0] for part in parts]
        parts[_LOCK] = bool(parts[_LOCK])  # a flag, as euler_from_quaternion gives it
    return Representations(*parts)


def _batch_result(parts, as_lists):
    """Return the Representations of the batch path's arrays, as flat lists when as_lists."""
    if as_lists:
        return Representations(*(np.ravel(part).tolist() for part in parts))
    return Representations(*parts)


def representations_from_matrix(R, seq, degrees=False, tolerance=ar.DEFAULT_TOLERANCE,
                                as_lists=False):
    """
    Return every representation of rotation matrices: quaternion, Euler, axis-angle, vector.

    Parameters
    ----------
    R : array-like, shape (3, 3) or (N, 3, 3)
        Rotation matrices, validated as ``check_rotation_matrix`` does with tolerance.
    seq : str
        Euler sequence of the Euler angles (see ``matrix_from_euler``).
    degrees : bool
        Whether the Euler angles and the axis angles are in degrees (rotation vectors are
        always radians).
    tolerance : float
        Largest accepted ``max|R^T R - I|``.
    as_lists : bool
        Return every field as a flat list of floats (see ``Representations``).

    Returns
    -------
    representations : Representations
        ``matrices`` (a copy of R), then ``q_xyzw = quaternion_from_matrix(R)`` and
        ``euler_from_quaternion``, ``axis_angle_from_quaternion`` and
        ``rotation_vector_from_quaternion`` of it (``euler_angles``, ``euler_alternative``,
        ``gimbal_lock``, ``axes``, ``angles``, ``rotation_vectors``), bit for bit.

    Raises
    ------
    InputError
        For an unknown seq (field ``seq``) or a matrix that is no rotation (field ``R``, as
        ``quaternion_from_matrix`` names it).

    """
    plan = _euler_plan(seq)
    tol = ar.fast_tolerance(tolerance)
    if tol is not None:
        small = ar.small_batch(R, (3, 3))
        if small is not None:
            matrices = [a + b + c for a, b, c in small.tolist()]
            for m in matrices:
                if not rb.is_rotation_floats(m, tol):
                    break  # the batch path below raises for the first bad matrix
            else:
                return _finish(_rows([_matrix_item(m) for m in matrices], plan, seq, degrees),
                               False, as_lists)
        else:
            m = rb.rotation_floats(R, tolerance)
            if m is not None:
                return _finish(_rows([_matrix_item(m)], plan, seq, degrees), True, as_lists)
    q = quaternion_from_matrix(R, tolerance)
    angles, alternative, lock = euler_from_quaternion(q, seq, degrees)
    axes, axis_angles = axis_angle_from_quaternion(q, degrees)
    matrices, single = ar.as_batch(R, 'R', (3, 3))
    return _batch_result((ar.unbatch(matrices, single), q, angles, alternative, lock, axes,
                          axis_angles, rotation_vector_from_quaternion(q)), as_lists)


def representations_from_quaternion(q_xyzw, seq, degrees=False, as_lists=False):
    """
    Return every representation of the rotations of quaternions, each converted from them.

    q_xyzw, (4,) or (N, 4) (a list of up to ``SMALL_BATCH`` 4-float tuples runs without a
    numpy call on the input), need not be unit (tiny and huge ones are rescaled exactly; a
    zero or non-finite one raises ``InputError`` naming ``q_xyzw``). The result is, bit for
    bit, ``matrix_from_quaternion(q_xyzw)``, the canonical unit quaternions
    ``quaternion_canonical(quaternion_normalize(q_xyzw))``, then ``euler_from_quaternion``,
    ``axis_angle_from_quaternion`` and ``rotation_vector_from_quaternion`` of q_xyzw (its
    quaternions equal the canonical ones of the matrices within rounding). ``as_lists``: every
    field as a flat list of floats (see ``Representations``).

    """
    plan = _euler_plan(seq)
    values = ar.floats4(q_xyzw)  # one quaternion as 4 floats, else None
    m = rb.matrix_floats(values)
    if m is not None:
        return _finish(_rows([_quaternion_item(values, m)], plan, seq, degrees), True, as_lists)
    items = ar.small_items(q_xyzw, (4,))
    if items is not None:
        matrices = [rb.matrix_floats(q) for q in items]
        if None not in matrices:
            return _finish(_rows([_quaternion_item(q, m) for q, m in zip(items, matrices)],
                                 plan, seq, degrees), False, as_lists)
    matrices = matrix_from_quaternion(q_xyzw)  # raises for the first bad quaternion
    angles, alternative, lock = euler_from_quaternion(q_xyzw, seq, degrees)
    axes, axis_angles = axis_angle_from_quaternion(q_xyzw, degrees)
    return _batch_result((matrices, quaternion_canonical(quaternion_normalize(q_xyzw)), angles,
                          alternative, lock, axes, axis_angles,
                          rotation_vector_from_quaternion(q_xyzw)), as_lists)
