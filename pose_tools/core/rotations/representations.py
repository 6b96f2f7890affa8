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
through the matrix).
"""

import collections
import functools

from . import _kernels as rb
from .axis_angle import _axis_angle, _rotvec
from .euler import _angles_formula, _SOLUTION_SHAPES, _solutions
from .euler_sequences import sequence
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
``rotation_vectors`` (N, 3), radians.
"""


#: The item shapes of the fields of Representations.
_SHAPES = ((3, 3), (4,)) + _SOLUTION_SHAPES + ((3,), (), (3,))


def _of_quaternion(q, plan, degrees):
    """
    Return the entries of every field of a quaternion's components, each its function's.

    ``matrix_from_quaternion``, ``quaternion_canonical(quaternion_normalize)``,
    ``euler_from_quaternion``, ``axis_angle_from_quaternion`` and
    ``rotation_vector_from_quaternion``: the same formulas on the same components.
    """
    m = rb.quaternion_matrix(q)  # raises for a zero quaternion, as matrix_from_quaternion
    unit = rb.canonical(*rb.unit_quaternion(q))
    axis, angle = _axis_angle(*unit, degrees)
    return (m, unit, *_angles_formula(m, plan, degrees), axis, angle,
            _rotvec(*rb.canonical(*rb.nonzero_quaternion(q)[:4])))


def _of_matrix(m, plan, degrees, tolerance):
    """Return the entries of every field of a rotation's 9 entries, through its quaternion."""
    q = rb.shepperd(rb.checked_rotation(m, tolerance, 'R'))  # quaternion_from_matrix's
    return (m, q) + _of_quaternion(q, plan, degrees)[2:]


def _representations(outputs):
    """Return Representations of evaluate's outputs, with the gimbal-lock flags as bools."""
    matrices, q, *euler, axes, angles, rotation_vectors = outputs
    return Representations(matrices, q, *_solutions(euler), axes, angles, rotation_vectors)


def representations_from_matrix(R, seq, degrees=False, tolerance=ar.DEFAULT_TOLERANCE):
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
    formula = functools.partial(_of_matrix, plan=sequence(seq).angles, degrees=degrees,
                                tolerance=ar.check_tolerance(tolerance))
    return _representations(ar.evaluate(formula, [(R, 'R', (3, 3))], _SHAPES))


def representations_from_quaternion(q_xyzw, seq, degrees=False):
    """
    Return every representation of the rotations of quaternions, each converted from them.

    q_xyzw, (4,) or (N, 4), need not be unit (tiny and huge ones are rescaled exactly; a
    zero or non-finite one raises ``InputError`` naming ``q_xyzw``). The result is, bit for
    bit, ``matrix_from_quaternion(q_xyzw)``, the canonical unit quaternions
    ``quaternion_canonical(quaternion_normalize(q_xyzw))``, then ``euler_from_quaternion``,
    ``axis_angle_from_quaternion`` and ``rotation_vector_from_quaternion`` of q_xyzw (its
    quaternions equal the canonical ones of the matrices within rounding).

    """
    formula = functools.partial(_of_quaternion, plan=sequence(seq).angles, degrees=degrees)
    return _representations(ar.evaluate(formula, [(q_xyzw, 'q_xyzw', (4,))], _SHAPES))
