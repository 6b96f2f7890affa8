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
Loop residuals of a hand-eye solution and their Levenberg-Marquardt refinement.

Every sample closes the loop ``Y = A_i X B_i``: eye-in-hand ``T_base_target =
T_base_gripper_i T_gripper_camera T_camera_target_i``, eye-to-hand ``T_gripper_target =
inv(T_base_gripper_i) T_base_camera T_camera_target_i``. A sample's residual is the
rotation vector ``log(R_Y^T R_P)`` (rad) times ``ROTATION_WEIGHT`` (m/rad) and the
translation ``t_P - t_Y`` (m, in Y's parent frame) of its loop pose ``P = A_i X B_i``.
``refine`` minimizes their sum of squares over X and Y with the update ``R <- R exp(w)``,
``t <- t + v`` of both (12 parameters), each sample's six residuals whitened by their
first-order covariance under pose noise (``_whitening``): a maximum-likelihood fit when the
poses' rotation and translation noise are in the ratio of the weight.
"""

import math

import numpy as np

from .hand_eye_closed_forms import skew
from ..rotations import (matrix_angular_distance, matrix_from_rotation_vector,
                         nearest_rotation_matrix, rotation_vector_from_matrix)

__all__ = ['loop_poses', 'mean_pose', 'refine', 'residuals', 'ROTATION_WEIGHT',
           'weighted_cost']

#: Metres per radian of the rotation residuals (0.573 m/rad): the ratio of the translation
#: noise to the rotation noise of typical poses, 1 mm to 0.1 deg (a robot's repeatability,
#: and a calibration target's pose seen from about a metre). ``refine`` assumes it of both
#: poses of every sample.
ROTATION_WEIGHT = 0.001 / math.radians(0.1)

#: Most Levenberg-Marquardt iterations of ``refine`` (it converges in under ten).
MAX_ITERATIONS = 100

#: A step of ``refine`` below this (rad, and metres per ``ROTATION_WEIGHT``) ends it.
STEP_TOLERANCE = 1e-10

_SMALL_ANGLE = 1e-3  # rad: below it, the series of the Jacobian's coefficient


def loop_poses(A, X, B):
    """Return the loop poses ``A_i X B_i``, (N, 4, 4), of A and B (N, 4, 4) and X (4, 4)."""
    return np.matmul(np.matmul(A, X), B)


def mean_pose(poses):
    """Return the rigid average of poses (N, 4, 4): the nearest rotation to the mean, mean t."""
    mean = np.eye(4)
    rotation = poses[:, :3, :3].mean(axis=0)
    if np.linalg.det(rotation) > 0.0:
        mean[:3, :3] = nearest_rotation_matrix(rotation)
    else:  # poses spread over more than a half turn: no average
        mean[:3, :3] = np.nan
    mean[:3, 3] = poses[:, :3, 3].mean(axis=0)
    return mean


def residuals(A, X, B, Y):
    """
    Return the per-sample loop discrepancies ``(rotation (N,) rad, translation (N,) m)``.

    The rotation is the angle between ``R_Y`` and ``R_P`` (``matrix_angular_distance``:
    Shepperd's quaternion and an arctangent, so exact loops give about 1e-16), the
    translation ``|t_P - t_Y|``.
    """
    P = loop_poses(A, X, B)
    rotation = matrix_angular_distance(Y[:3, :3], P[:, :3, :3])
    return np.atleast_1d(rotation), np.linalg.norm(P[:, :3, 3] - Y[:3, 3], axis=1)


def _residual_vector(A, X, B, Y, weight):
    """Return the loop poses and the stacked residuals (N, 6): weighted log rotation, t."""
    P = loop_poses(A, X, B)
    relative = np.matmul(Y[:3, :3].T, P[:, :3, :3])
    rotation = rotation_vector_from_matrix(relative).reshape(-1, 3)
    return P, np.concatenate([weight * rotation, P[:, :3, 3] - Y[:3, 3]], axis=1)


def weighted_cost(A, X, B, Y, weight=ROTATION_WEIGHT):
    """Return the refined cost ``sum(weight^2 |log R|^2 + |t|^2)`` of a solution (m^2)."""
    return float(np.sum(_residual_vector(A, X, B, Y, weight)[1] ** 2))


def _inverse_jacobians(phi):
    """Return the inverse right and left Jacobians of SO(3), (N, 3, 3), at rotation vectors."""
    angle = np.linalg.norm(phi, axis=1)
    small = angle < _SMALL_ANGLE
    safe = np.where(small, 1.0, angle)
    coefficient = np.where(small, 1.0 / 12.0 + angle * angle / 720.0,
                           1.0 / (safe * safe) - 0.5 / (safe * np.tan(0.5 * safe)))
    hat = skew(phi)
    square = coefficient[:, None, None] * np.matmul(hat, hat)
    return np.eye(3) + 0.5 * hat + square, np.eye(3) - 0.5 * hat + square


def _jacobian(A, X, B, Y, weight):
    """Return the residuals (6N,) and their Jacobian (6N, 12) in (w_X, v_X, w_Y, v_Y)."""
    P, stacked = _residual_vector(A, X, B, Y, weight)
    count = len(A)
    right, left = _inverse_jacobians(stacked[:, :3] / weight)
    J = np.zeros((count, 6, 12))
    J[:, :3, 0:3] = weight * np.matmul(right, np.swapaxes(B[:, :3, :3], 1, 2))
    J[:, :3, 6:9] = -weight * left
    rotation_ax = np.matmul(A[:, :3, :3], X[:3, :3])
    J[:, 3:, 0:3] = -np.matmul(rotation_ax, skew(B[:, :3, 3]))
    J[:, 3:, 3:6] = A[:, :3, :3]
    J[:, 3:, 9:12] = -np.eye(3)
    return stacked.reshape(-1), J.reshape(-1, 12)


def _updated(T, step):
    """Return T with ``R exp(step[:3])`` and ``t + step[3:]``."""
    out = T.copy()
    out[:3, :3] = T[:3, :3] @ matrix_from_rotation_vector(step[:3])
    out[:3, 3] += step[3:]
    return out


def _whitening(A, X, B, weight):
    """
    Return the (N, 6, 6) matrices that whiten each sample's residuals under pose noise.

    Both poses of a sample are perturbed as ``R exp(r)``, ``t + d`` with isotropic ``r`` and
    ``d`` of standard deviations ``s / weight`` (rad) and ``s`` (m); to first order the
    residuals move by ``G_A (r_A, d_A) + G_B (r_B, d_B)``, so their covariance is
    ``s^2 S`` and ``L^-1`` (``S = L L^T``) whitens them. A gripper rotation error moves the
    loop by the lever arm ``u = R_X t_B + t_X``, the target's origin in the gripper frame.
    """
    count = len(A)
    rotation_xb = np.matmul(X[:3, :3], B[:, :3, :3])
    lever = np.matmul(X[:3, :3], B[:, :3, 3:]).reshape(-1, 3) + X[:3, 3]
    G_A, G_B = np.zeros((count, 6, 6)), np.zeros((count, 6, 6))
    G_A[:, :3, :3] = weight * np.swapaxes(rotation_xb, 1, 2)
    G_A[:, 3:, :3] = -np.matmul(A[:, :3, :3], skew(lever))
    G_A[:, 3:, 3:] = np.eye(3)
    G_B[:, :3, :3] = weight * np.eye(3)
    G_B[:, 3:, 3:] = np.matmul(A[:, :3, :3], X[:3, :3])
    noise = np.diag([weight ** -2] * 3 + [1.0] * 3)
    S = G_A @ noise @ np.swapaxes(G_A, 1, 2) + G_B @ noise @ np.swapaxes(G_B, 1, 2)
    return np.linalg.inv(np.linalg.cholesky(S))


def _whitened(whitening, r, J=None):
    """Return the whitened residuals (6N,) and, if J is given, Jacobian (6N, 12)."""
    r = np.matmul(whitening, r.reshape(-1, 6, 1)).reshape(-1)
    if J is None:
        return r
    return r, np.matmul(whitening, J.reshape(-1, 6, 12)).reshape(-1, 12)


def refine(A, X, B, Y, weight=ROTATION_WEIGHT):
    """
    Return ``(X, Y, iterations)`` minimizing the whitened loop residuals from a start (X, Y).

    Levenberg-Marquardt on the 12-parameter update, damping the diagonal of the normal
    equations, each sample's residuals whitened by ``_whitening`` at the current X (so a
    long lever arm weighs its translation less); a step is taken only when it lowers the
    cost, and the loop ends when a step falls below ``STEP_TOLERANCE``.
    """
    damping, iterations = 1e-6, 0
    scale = np.array([1.0] * 3 + [1.0 / weight] * 3 + [1.0] * 3 + [1.0 / weight] * 3)
    while iterations < MAX_ITERATIONS and damping < 1e12:
        whitening = _whitening(A, X, B, weight)
        r, J = _whitened(whitening, *_jacobian(A, X, B, Y, weight))
        normal = J.T @ J
        step = np.linalg.solve(normal + damping * np.diag(np.diag(normal) + 1e-300), -J.T @ r)
        new_X, new_Y = _updated(X, step[:6]), _updated(Y, step[6:])
        new_r = _whitened(whitening, _residual_vector(A, new_X, B, new_Y, weight)[1])
        if new_r @ new_r <= r @ r:
            iterations += 1
            X, Y = new_X, new_Y
            damping = max(damping / 10.0, 1e-12)
        else:
            damping *= 10.0
        if math.sqrt(np.sum((step * scale) ** 2)) < STEP_TOLERANCE:
            break
    return X, Y, iterations
