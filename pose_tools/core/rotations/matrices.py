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
Rotation matrices: elementary rotations, the rotation check, the nearest rotation, distances.

Conventions: see ``pose_tools.core.rotations`` and docs/CONVENTIONS.md.
"""

import numpy as np

from . import _kernels as rb
from .. import _arrays as ar

__all__ = [
    'matrix_about_x', 'matrix_about_y', 'matrix_about_z',
    'is_rotation_matrix', 'check_rotation_matrix', 'nearest_rotation_matrix',
    'matrix_angular_distance',
]


def _elementary(angle, axis):
    """Return the rotation matrices by angle (radians) about the x, y or z axis (0, 1, 2)."""
    i, j = (axis + 1) % 3, (axis + 2) % 3

    def formula(a):
        c, s = ar.cos(a[0]), ar.sin(a[0])
        m = [0.0] * 9
        m[4 * axis] = 1.0
        m[4 * i] = m[4 * j] = c
        m[3 * i + j], m[3 * j + i] = -s, s
        return m

    return ar.evaluate(formula, [(angle, 'angle', ())], (3, 3))


def matrix_about_x(angle):
    """
    Return the rotation by angle about the x axis: ``[[1, 0, 0], [0, c, -s], [0, s, c]]``.

    angle is in radians (right-hand rule): a float gives R of shape (3, 3), an (N,) array
    gives (N, 3, 3).

    """
    return _elementary(angle, 0)


def matrix_about_y(angle):
    """
    Return the rotation by angle about the y axis: ``[[c, 0, s], [0, 1, 0], [-s, 0, c]]``.

    Radians, one angle or N; see ``matrix_about_x``.

    """
    return _elementary(angle, 1)


def matrix_about_z(angle):
    """
    Return the rotation by angle about the z axis: ``[[c, -s, 0], [s, c, 0], [0, 0, 1]]``.

    Radians, one angle or N; see ``matrix_about_x``.

    """
    return _elementary(angle, 2)


def is_rotation_matrix(R, tolerance=ar.DEFAULT_TOLERANCE):
    """
    Tell whether R is a rotation matrix, deciding as ``check_rotation_matrix`` does.

    Parameters
    ----------
    R : array-like, shape (3, 3) or (N, 3, 3)
        Candidate matrices; NaN and inf are allowed (they give False).
    tolerance : float
        Largest accepted ``max|R^T R - I|``.

    Returns
    -------
    ok : bool or ndarray of bool, shape (N,)
        True where R is finite, orthonormal within tolerance and ``det R > 0``.

    Raises
    ------
    InputError
        For a shape other than (3, 3) or (N, 3, 3), or an invalid tolerance.

    """
    tolerance = ar.check_tolerance(tolerance)
    m, single = ar.components(R, 'R', (3, 3), finite=False)  # NaN and inf give False
    with np.errstate(all='ignore'):
        return rb.is_rotation(m if single else np.ascontiguousarray(m), tolerance)


def check_rotation_matrix(R, tolerance=ar.DEFAULT_TOLERANCE, name='matrix'):
    """
    Validate rotation matrices and return them as a float64 copy.

    Parameters
    ----------
    R : array-like, shape (3, 3) or (N, 3, 3)
        Candidate matrices.
    tolerance : float
        Largest accepted ``max|R^T R - I|`` (the message quotes it).
    name : str
        The field named in error messages.

    Returns
    -------
    R : ndarray, shape (3, 3) or (N, 3, 3)
        A new float64 array, the layout of the input.

    Raises
    ------
    InputError
        For a wrong shape, a non-finite value, ``max|R^T R - I|`` above the tolerance or
        ``det <= 0`` (a reflection); batch messages start with ``item K: ``.

    """
    tolerance = ar.check_tolerance(tolerance)
    return ar.evaluate(lambda m: rb.checked_rotation(m, tolerance, name),
                       [(R, name, (3, 3))], (3, 3))


def nearest_rotation_matrix(M):
    """
    Return the rotation matrix nearest to M in the Frobenius norm.

    Uses the SVD ``M = U S V^T`` and returns ``U diag(1, 1, det(U V^T)) V^T`` (the
    orthogonal Procrustes solution with the determinant corrected). M, of shape (3, 3) or
    (N, 3, 3), is an approximately orthonormal matrix (an accumulated product, a noisy
    estimate); the result has its layout. Each matrix is first scaled by a power of two, so
    huge and tiny ones work. ``InputError`` for non-finite values or ``det M <= 0`` (a
    reflection or singular matrix has no meaningful nearest rotation).

    """
    return ar.evaluate(lambda m: nearest_rotation(m, 'M'), [(M, 'M', (3, 3))], (3, 3))


def nearest_rotation(m, name, part=''):
    """
    Return the 9 entries of the nearest rotations of 9 entries (floats or rows).

    The formula of ``nearest_rotation_matrix``, through numpy's batched SVD either way; a
    matrix with ``det <= 0`` raises InputError naming name (part: ' rotation block').
    """
    single = ar.one_item(m[0])
    M = np.array(m, dtype=np.float64).reshape(3, 3, -1).transpose(2, 0, 1)
    # The nearest rotation does not depend on the scale: each matrix is scaled by a power of
    # two (exactly) so that its determinant neither overflows nor underflows.
    _, exponents = np.frexp(np.abs(M).max(axis=(1, 2)))
    M = np.ldexp(M, -exponents[:, None, None])
    dets = rb.determinant(M.reshape(-1, 9).T)

    def problem(index):
        kind = 'a reflection' if dets[index] < 0.0 else 'singular'
        with np.errstate(over='ignore', under='ignore'):
            det = float(np.ldexp(dets[index], 3 * exponents[index]))  # of the input
        return (f'{part} is {kind} (det = {det:.6g}); only matrices with det > 0 can be '
                'orthonormalized to a rotation')

    ar.raise_for(~(dets > 0.0), name, problem, single)
    u, _, vt = np.linalg.svd(M)
    R = np.matmul(u, vt)
    flip = rb.determinant(R.reshape(-1, 9).T) < 0.0
    if flip.any():  # defensive: det M > 0 already implies det(U V^T) = +1
        u[flip, :, 2] *= -1.0
        R[flip] = np.matmul(u[flip], vt[flip])
    entries = R.reshape(-1, 9).T
    return entries[:, 0].tolist() if single else entries


def _angular_distance(m1, m2, tolerance):
    m1 = rb.checked_rotation(m1, tolerance, 'R1')
    m2 = rb.checked_rotation(m2, tolerance, 'R2')
    # R1^T R2, entry (a, b) = sum_k R1[k, a] R2[k, b].
    relative = [m1[a] * m2[b] + m1[3 + a] * m2[3 + b] + m1[6 + a] * m2[6 + b]
                for a in range(3) for b in range(3)]
    return (rb.rotation_angle(*rb.shepperd(relative)),)


def matrix_angular_distance(R1, R2, tolerance=ar.DEFAULT_TOLERANCE):
    """
    Return the angle of the rotation ``R1^T R2`` between two orientations, in [0, pi].

    R1 and R2 are rotation matrices, (3, 3) or (N, 3, 3) (one pairs with each of N),
    validated with tolerance; the result is a float or an (N,) array of radians.
    ``InputError`` if a matrix is no rotation or the batch lengths differ.

    """
    tolerance = ar.check_tolerance(tolerance)
    return ar.evaluate(lambda m1, m2: _angular_distance(m1, m2, tolerance),
                       [(R1, 'R1', (3, 3)), (R2, 'R2', (3, 3))], ())
