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
The closed forms of hand-eye calibration, as OpenCV's ``calibration_handeye.cpp`` has them.

AX = XB (``cv2.calibrateHandEye``): ``gripper`` is (N, 4, 4) ``T_base_gripper`` (OpenCV's
gripper2base), ``target`` (N, 4, 4) ``T_camera_target`` (target2cam); each returns X =
``T_gripper_camera`` (cam2gripper). Every pair of samples i < j gives one relative motion,
``A_ij = inv(gripper_j) gripper_i`` and ``B_ij = target_j inv(target_i)``, with
``A_ij X = X B_ij`` (``relative_motions``). Robot-world AX = ZB
(``cv2.calibrateRobotWorldHandEye``): from ``T_camera_world`` and ``T_gripper_base`` per
sample, ``T_camera_world T_world_base = T_camera_gripper T_gripper_base``; each returns
``(T_world_base, T_camera_gripper)``. Least squares are OpenCV's ``DECOMP_SVD`` solves, and
a solved 3 x 3 block becomes a rotation as OpenCV's ``normalizeRotation`` does it.

Quaternions are the canonical ``quaternion_from_matrix`` (``w >= 0``), as recent OpenCV
makes them (5.1; 4.6.0's ``rot2quat`` may give ``w < 0`` beyond 120 degrees, and wrong
equations). Recent OpenCV's Tsai also drops the pairs whose rotation is under 17 or over
116 degrees; this one, like 4.6.0's, keeps every pair (the same when none is outside).

Inputs are checked by the caller (``hand_eye_inputs``); these functions never raise on
values, and a closed form without a real solution returns NaN.
"""

import numpy as np

from ..rotations import (matrix_from_quaternion, nearest_rotation_matrix,
                         quaternion_conjugate, quaternion_from_matrix, quaternion_multiply,
                         quaternion_wxyz_from_xyzw, quaternion_xyzw_from_wxyz,
                         rotation_vector_from_matrix)
from ..transforms import invert_transform

__all__ = ['CLOSED_FORMS', 'relative_motions', 'ROBOT_WORLD_FORMS', 'skew']

_I3 = np.eye(3)


# --------------------------------------------------------------------------- helpers

def skew(v):
    """Return the cross-product matrices ``[v]x`` (N, 3, 3) of vectors v, (N, 3)."""
    x, y, z = v[:, 0], v[:, 1], v[:, 2]
    zero = np.zeros_like(x)
    return np.stack([zero, -z, y, z, zero, -x, -y, x, zero], axis=1).reshape(-1, 3, 3)


def relative_motions(gripper, target):
    """Return ``(A, B)``, (K, 4, 4) each: the motions of all pairs i < j, OpenCV's order."""
    i, j = np.triu_indices(len(gripper), 1)
    return (np.matmul(invert_transform(gripper)[j], gripper[i]),
            np.matmul(target[j], invert_transform(target)[i]))


def _solve(matrix, rhs):
    """Return the least-squares solution of ``matrix x = rhs`` (OpenCV's DECOMP_SVD)."""
    return np.linalg.lstsq(matrix, rhs, rcond=None)[0]


def _rotation(M):
    """
    Return the rotation OpenCV's ``normalizeRotation`` makes of a 3 x 3 matrix M.

    That is the nearest rotation to ``sign(det M) M`` (OpenCV scales by a cube root of the
    signed determinant first); NaN for a singular or non-finite M.
    """
    det = np.linalg.det(M) if np.isfinite(M).all() else 0.0
    if not det:
        return np.full((3, 3), np.nan)
    return nearest_rotation_matrix(np.copysign(1.0, det) * M)


def _transform(R, t):
    """Return ``[[R, t], [0, 0, 0, 1]]`` of a (3, 3) block and a (3,) vector, unchecked."""
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def _pair_translation(A, B, R):
    """Return t solving ``(I - R_A) t = t_A - R t_B`` over all pairs (Tsai, Park, Horaud)."""
    lhs = (_I3 - A[:, :3, :3]).reshape(-1, 3)
    rhs = (A[:, :3, 3] - B[:, :3, 3] @ R.T).reshape(-1)
    return _transform(R, _solve(lhs, rhs))


# --------------------------------------------------------------------------- AX = XB

def tsai(A, B):
    """
    Return X by Tsai and Lenz (1989): ``skew(P_A + P_B) P' = P_B - P_A``.

    ``P = 2 sin(angle / 2) axis`` of each relative rotation (its quaternion's vector part,
    doubled); the rotation is the quaternion ``(P', 1)`` normalized, the translation the
    least-squares ``(R_A - I) t = R t_B - t_A``.
    """
    pa = 2.0 * quaternion_from_matrix(A[:, :3, :3])[:, :3]
    pb = 2.0 * quaternion_from_matrix(B[:, :3, :3])[:, :3]
    p = _solve(skew(pa + pb).reshape(-1, 3), (pb - pa).reshape(-1))
    return _pair_translation(A, B, matrix_from_quaternion(np.append(p, 1.0)))


def park(A, B):
    """
    Return X by Park and Martin (1994): the rotation fitting ``log R_A = R log R_B``.

    With ``M = sum log(R_B) log(R_A)^T`` the rotation is ``(M^T M)^(-1/2) M^T``, the
    orthogonal factor of M^T (its nearest rotation); the translation as ``tsai``.
    """
    a = rotation_vector_from_matrix(A[:, :3, :3])
    b = rotation_vector_from_matrix(B[:, :3, :3])
    M = b.T @ a
    return _pair_translation(A, B, _rotation(M.T))


def horaud(A, B):
    """
    Return X by Horaud and Dornaika (1995): ``q_A q = q q_B`` in quaternions.

    The rotation quaternion is the eigenvector of the least eigenvalue of
    ``sum (Q(q_A) - W(q_B))^T (Q(q_A) - W(q_B))``, Q and W the left and right product
    matrices; the translation as ``tsai``.
    """
    w, x, y, z = quaternion_wxyz_from_xyzw(quaternion_from_matrix(A[:, :3, :3])).T
    left = np.stack([w, -x, -y, -z, x, w, -z, y, y, z, w, -x, z, -y, x, w], axis=1)
    w, x, y, z = quaternion_wxyz_from_xyzw(quaternion_from_matrix(B[:, :3, :3])).T
    right = np.stack([w, -x, -y, -z, x, w, z, -y, y, -z, w, x, z, y, -x, w], axis=1)
    D = (left - right).reshape(-1, 4, 4)
    _, vectors = np.linalg.eigh(np.einsum('kji,kjl->il', D, D))
    return _pair_translation(A, B, matrix_from_quaternion(quaternion_xyzw_from_wxyz(
        vectors[:, 0])))


def andreff(A, B):
    """
    Return X by Andreff, Horaud and Espiau (1999): one linear system of R and t.

    Per pair ``(I9 - R_A (x) R_B) vec(R) = 0`` and ``(I3 (x) t_B^T) vec(R) + (I3 - R_A) t =
    t_A`` (row-major vec, (x) the Kronecker product); the 3 x 3 block solved for R is made
    a rotation as OpenCV does.
    """
    count = len(A)
    rows = np.zeros((count, 12, 12))
    rows[:, :9, :9] = np.eye(9) - np.einsum('kpq,krs->kprqs', A[:, :3, :3],
                                            B[:, :3, :3]).reshape(count, 9, 9)
    rows[:, 9:, :9] = np.einsum('pq,ks->kpqs', _I3, B[:, :3, 3]).reshape(count, 3, 9)
    rows[:, 9:, 9:] = _I3 - A[:, :3, :3]
    rhs = np.zeros((count, 12))
    rhs[:, 9:] = A[:, :3, 3]
    solution = _solve(rows.reshape(-1, 12), rhs.reshape(-1))
    return _transform(_rotation(solution[:9].reshape(3, 3)), solution[9:])


def _dual_quaternions(T):
    """Return the rotation and dual vector parts (K, 3) each of the dual quaternions of T."""
    q = quaternion_from_matrix(T[:, :3, :3])
    pure = np.concatenate([T[:, :3, 3], np.zeros((len(T), 1))], axis=1)
    return q[:, :3], 0.5 * quaternion_multiply(pure, q)[:, :3]


def daniilidis(A, B):
    """
    Return X by Daniilidis (1999): the dual quaternion in the null space of the pair system.

    Each pair gives 6 rows of ``[a - b, [a + b]x, 0, 0; a' - b', [a' + b']x, a - b,
    [a + b]x]`` on the dual quaternion ``(q, q')`` (scalars first); the two least right
    singular vectors span the candidates, combined so that ``|q| = 1`` and ``q . q' = 0``.
    NaN when that quadratic has no real root.
    """
    a, a_dual = _dual_quaternions(A)
    b, b_dual = _dual_quaternions(B)
    rows = np.zeros((len(A), 6, 8))
    rows[:, :3, 0] = rows[:, 3:, 4] = a - b
    rows[:, :3, 1:4] = rows[:, 3:, 5:] = skew(a + b)
    rows[:, 3:, 0] = a_dual - b_dual
    rows[:, 3:, 1:4] = skew(a_dual + b_dual)
    v = np.linalg.svd(rows.reshape(-1, 8), full_matrices=False)[2].T
    u1, v1, u2, v2 = v[:4, 6], v[4:, 6], v[:4, 7], v[4:, 7]
    qa, qb, qc = u1 @ v1, u1 @ v2 + u2 @ v1, u2 @ v2
    with np.errstate(invalid='ignore', divide='ignore'):
        roots = (-qb + np.array([1.0, -1.0]) * np.sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa)
        values = roots * roots * (u1 @ u1) + 2.0 * roots * (u1 @ u2) + u2 @ u2
        s = roots[0] if values[0] > values[1] else roots[1]
        lambda2 = np.sqrt(1.0 / max(values[0], values[1]))
    if not np.isfinite(s * lambda2):
        return np.full((4, 4), np.nan)
    dual = s * lambda2 * v[:, 6] + lambda2 * v[:, 7]
    q_xyzw, dual_xyzw = quaternion_xyzw_from_wxyz(dual[:4]), quaternion_xyzw_from_wxyz(dual[4:])
    translation = 2.0 * quaternion_multiply(dual_xyzw, quaternion_conjugate(q_xyzw))[:3]
    return _transform(matrix_from_quaternion(q_xyzw), translation)


# --------------------------------------------------------------------------- AX = ZB

def shah(camera_world, gripper_base):
    """
    Return ``(T_world_base, T_camera_gripper)`` by Shah (2013), the Kronecker product.

    Both rotations come from the leading singular vectors of ``sum R_gripper_base (x)
    R_camera_world`` (column-major vec), the translations from the least-squares
    ``-R_camera_world t_X + t_Z = t_camera_world - R_Z t_gripper_base``.
    """
    K = np.einsum('kpq,krs->prqs', gripper_base[:, :3, :3],
                  camera_world[:, :3, :3]).reshape(9, 9)
    u, _, vt = np.linalg.svd(K)
    rotation_x = _rotation(vt[0].reshape(3, 3).T)
    rotation_z = _rotation(u[:, 0].reshape(3, 3).T)
    return _robot_world_translations(camera_world, gripper_base, rotation_x, rotation_z)


def _robot_world_translations(camera_world, gripper_base, rotation_x, rotation_z):
    """Return the transforms of the rotations X and Z and their least-squares translations."""
    count = len(camera_world)
    lhs = np.zeros((count, 3, 6))
    lhs[:, :, :3], lhs[:, :, 3:] = -camera_world[:, :3, :3], _I3
    rhs = camera_world[:, :3, 3] - gripper_base[:, :3, 3] @ rotation_z.T
    t = _solve(lhs.reshape(-1, 6), rhs.reshape(-1))
    return _transform(rotation_x, t[:3]), _transform(rotation_z, t[3:])


def li(camera_world, gripper_base):
    """
    Return ``(T_world_base, T_camera_gripper)`` by Li, Wang and Wu (2010): one linear system.

    Per sample ``(R_camera_world (x) I3) vec(R_X) - (I3 (x) R_gripper_base^T) vec(R_Z) = 0``
    and ``(I3 (x) t_gripper_base^T) vec(R_Z) - R_camera_world t_X + t_Z = t_camera_world``
    (row-major vec) in the 24 unknowns; the blocks become rotations as OpenCV does.
    """
    count = len(camera_world)
    rows = np.zeros((count, 12, 24))
    rows[:, :9, :9] = np.einsum('kpq,rs->kprqs', camera_world[:, :3, :3],
                                _I3).reshape(count, 9, 9)
    rows[:, :9, 9:18] = -np.einsum('pq,ksr->kprqs', _I3,
                                   gripper_base[:, :3, :3]).reshape(count, 9, 9)
    rows[:, 9:, 9:18] = np.einsum('pq,ks->kpqs', _I3,
                                  gripper_base[:, :3, 3]).reshape(count, 3, 9)
    rows[:, 9:, 18:21], rows[:, 9:, 21:] = -camera_world[:, :3, :3], _I3
    rhs = np.zeros((count, 12))
    rhs[:, 9:] = camera_world[:, :3, 3]
    x = _solve(rows.reshape(-1, 24), rhs.reshape(-1))
    return (_transform(_rotation(x[:9].reshape(3, 3)), x[18:21]),
            _transform(_rotation(x[9:18].reshape(3, 3)), x[21:]))


#: The AX = XB closed forms by OpenCV's names, each ``f(A, B) -> X`` of the pair motions.
CLOSED_FORMS = {'tsai': tsai, 'park': park, 'horaud': horaud, 'andreff': andreff,
                'daniilidis': daniilidis}

#: The AX = ZB closed forms, each ``f(T_camera_world, T_gripper_base) -> (X, Z)``.
ROBOT_WORLD_FORMS = {'shah': shah, 'li': li}
