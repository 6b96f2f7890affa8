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
Random cameras, points and poses and the OpenCV references shared by the camera tests.

OpenCV (opencv-python-headless) is a test-only reference. Its projectPoints and undistortPoints
ignore skew, so the references below add skew themselves (see the camera package docstring).
"""

import math

import cv2
import numpy as np
from pose_tools.core import camera as cam

MODELS = ('none', 'plumb_bob', 'rational_polynomial', 'equidistant')
WIDTH, HEIGHT = 640, 480
CRITERIA = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 200, 1e-15)


def random_coefficients(rng, model):
    """Return moderate random coefficients of a model (the lens map stays unfolded)."""
    if model == 'none':
        return []
    if model == 'equidistant':
        return list(rng.uniform([-0.05, -0.01, -0.002, -0.001], [0.05, 0.01, 0.002, 0.001]))
    coeffs = list(rng.uniform([-0.3, -0.1, -0.002, -0.002, -0.01],
                              [0.3, 0.1, 0.002, 0.002, 0.01]))
    if model == 'rational_polynomial':
        coeffs += list(rng.uniform([-0.05, -0.02, -0.005], [0.05, 0.02, 0.005]))
    return coeffs


def random_camera(rng, model, skew=True):
    """Return a random 640 x 480 camera of a model, with skew unless told otherwise."""
    fx = rng.uniform(300.0, 900.0)
    return cam.camera_from_intrinsics(
        fx, fx * rng.uniform(0.9, 1.1), rng.uniform(0.3, 0.7) * WIDTH,
        rng.uniform(0.3, 0.7) * HEIGHT, WIDTH, HEIGHT,
        skew=rng.uniform(-2.0, 2.0) if skew else 0.0, distortion_model=model,
        d=random_coefficients(rng, model))


def random_camera_points(rng, count, spread=0.5):
    """Return camera-frame points with |x/z|, |y/z| <= spread and z in [0.5, 10]."""
    z = rng.uniform(0.5, 10.0, count)
    xy = rng.uniform(-spread, spread, (count, 2)) * z[:, None]
    return np.column_stack([xy, z])


def random_pose(rng):
    """Return a random T_world_camera (rotation from a random rotation vector)."""
    rotation, _ = cv2.Rodrigues(rng.uniform(-math.pi, math.pi, 3) / math.sqrt(3.0))
    return cam.extrinsics_from_rotation_translation(rotation, rng.uniform(-5.0, 5.0, 3))


def random_scene(rng, model, count, spread=0.5):
    """Return a random camera, T_world_camera, T_camera_world and its points (camera, world)."""
    camera = random_camera(rng, model)
    T_world_camera = random_pose(rng)
    points_camera = random_camera_points(rng, count, spread=spread)
    points_world = points_camera @ T_world_camera[:3, :3].T + T_world_camera[:3, 3]
    return (camera, T_world_camera, cam.extrinsics_from_camera_pose(T_world_camera),
            points_camera, points_world)


def skew_free(camera):
    """Return K without skew, as OpenCV's projectPoints/undistortPoints use it."""
    k_matrix = camera.K.copy()
    k_matrix[0, 1] = 0.0
    return k_matrix


def opencv_project(camera, points_world, T_camera_world):
    """Project with OpenCV and add the skew term ``skew * y'`` that projectPoints ignores."""
    rvec, _ = cv2.Rodrigues(T_camera_world[:3, :3])
    tvec = T_camera_world[:3, 3].copy()
    objects = points_world.reshape(-1, 1, 3)
    if camera.distortion_model == 'equidistant':
        # cv2.fisheye applies skew itself as u = fx (x' + alpha y') + cx.
        uv, _ = cv2.fisheye.projectPoints(objects, rvec, tvec, skew_free(camera), camera.D,
                                          alpha=camera.skew / camera.fx)
        return uv.reshape(-1, 2)
    uv, _ = cv2.projectPoints(objects, rvec, tvec, skew_free(camera), camera.D)
    uv = uv.reshape(-1, 2)
    y_distorted = (uv[:, 1] - camera.cy) / camera.fy
    uv[:, 0] += camera.skew * y_distorted
    return uv


def opencv_undistort(camera, uv):
    """Return OpenCV's undistorted normalized coordinates of skewed pixels."""
    y_distorted = (uv[:, 1] - camera.cy) / camera.fy
    plain = uv.copy()
    plain[:, 0] -= camera.skew * y_distorted  # the pixel the skew-free camera would give
    plain = plain.reshape(-1, 1, 2)
    if camera.distortion_model == 'equidistant':
        out = cv2.fisheye.undistortPoints(plain, skew_free(camera), camera.D,
                                          criteria=CRITERIA)
    else:
        out = undistort_points(plain, skew_free(camera), camera.D)
    return out.reshape(-1, 2)


def undistort_points(src, k_matrix, d, R=None, P=None):
    """
    Return cv2.undistortPoints of src with CRITERIA, in every OpenCV version.

    OpenCV 4.x (4.6 on Ubuntu 24.04) takes the criteria in ``undistortPointsIter`` only,
    OpenCV 5 only as ``undistortPoints(..., criteria=)``; both run the same iteration.
    """
    if hasattr(cv2, 'undistortPointsIter'):
        return cv2.undistortPointsIter(src, k_matrix, d, R, P, CRITERIA)
    return cv2.undistortPoints(src, k_matrix, d, R=R, P=P, criteria=CRITERIA)
