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
Tests of pose_tools.core.camera against closed forms, hand values and OpenCV.

OpenCV (opencv-python-headless) is a test-only reference. Its projectPoints and undistortPoints
ignore skew, so the references below add skew themselves (CONVENTIONS, Camera).
"""

import dataclasses
import math
import warnings

import cv2
import numpy as np
from pose_tools.core import camera as cam
import pytest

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
        out = cv2.undistortPoints(plain, skew_free(camera), camera.D, criteria=CRITERIA)
    return out.reshape(-1, 2)


# Hand values and closed forms -----------------------------------------------------------


def test_pinhole_hand_value():
    camera = cam.camera_from_intrinsics(500.0, 400.0, 320.0, 240.0, WIDTH, HEIGHT)
    # u = fx X / Z + cx = 500 * 0.2 / 2 + 320; v = fy Y / Z + cy = 400 * -0.1 / 2 + 240.
    uv, depth, in_front, in_image = cam.project_points(camera, [0.2, -0.1, 2.0])
    np.testing.assert_allclose(uv, [370.0, 220.0], rtol=0, atol=1e-12)
    assert depth == 2.0 and in_front is True and in_image is True


def test_skew_hand_value():
    camera = cam.camera_from_intrinsics(500.0, 400.0, 320.0, 240.0, WIDTH, HEIGHT, skew=10.0)
    uv, _, _, _ = cam.project_points(camera, [0.2, -0.1, 2.0])
    # u = fx x + skew y + cx with x = 0.1, y = -0.05.
    np.testing.assert_allclose(uv, [370.0 - 0.5, 220.0], rtol=0, atol=1e-12)


def test_plumb_bob_hand_value():
    camera = cam.camera_from_intrinsics(100.0, 100.0, 50.0, 40.0, WIDTH, HEIGHT,
                                        d=[0.1, 0.0, 0.01, 0.02, 0.0])
    uv, _, _, _ = cam.project_points(camera, [0.5, 0.0, 1.0])
    # x = 0.5, y = 0, r2 = 0.25: x' = 0.5 (1 + 0.025) + p2 (r2 + 2 x^2) = 0.5125 + 0.015,
    # y' = p1 (r2 + 2 y^2) = 0.0025.
    np.testing.assert_allclose(uv, [50.0 + 52.75, 40.0 + 0.25], rtol=0, atol=1e-12)


def test_pixel_mm_conversion():
    assert cam.focal_length_mm_from_pixels(1000.0, 0.0032) == pytest.approx(3.2)
    assert cam.focal_length_pixels_from_mm(3.2, 0.0032) == pytest.approx(1000.0)
    np.testing.assert_allclose(cam.focal_length_pixels_from_mm([4.0, 8.0], 0.002), [2000, 4000])
    with pytest.raises(ValueError, match='pixel_pitch_mm'):
        cam.focal_length_mm_from_pixels(1000.0, 0.0)
    with pytest.raises(ValueError, match='f_mm'):
        cam.focal_length_pixels_from_mm(-1.0, 0.003)


def test_field_of_view_centred_matches_closed_form_and_mm():
    pitch = 0.005
    camera = cam.camera_from_intrinsics(800.0, 600.0, WIDTH / 2, HEIGHT / 2, WIDTH, HEIGHT)
    fov_x, fov_y = cam.field_of_view(camera)
    assert fov_x == pytest.approx(2.0 * math.atan(WIDTH / 1600.0), abs=1e-15)
    assert fov_y == pytest.approx(2.0 * math.atan(HEIGHT / 1200.0), abs=1e-15)
    # The same lens in mm: f = fx * pitch, sensor = width * pitch (ERRATA 3.1).
    fov_mm = cam.field_of_view_from_mm([800.0 * pitch, 600.0 * pitch],
                                       [WIDTH * pitch, HEIGHT * pitch])
    np.testing.assert_allclose(fov_mm, [fov_x, fov_y], rtol=1e-14)
    assert cam.field_of_view_from_mm(4.0, 6.4) == pytest.approx(2.0 * math.atan(0.8))


def test_field_of_view_off_centre_matches_opencv():
    camera = cam.camera_from_intrinsics(500.0, 520.0, 100.0, 400.0, WIDTH, HEIGHT)
    fov_x, fov_y = cam.field_of_view(camera)
    # Left and right half-angles differ: atan(cx / fx) + atan((width - cx) / fx).
    assert fov_x == pytest.approx(math.atan(100.0 / 500.0) + math.atan(540.0 / 500.0))
    assert fov_y == pytest.approx(math.atan(400.0 / 520.0) + math.atan(80.0 / 520.0))
    assert fov_x < 2.0 * math.atan(WIDTH / 1000.0)  # the centred formula would be wrong
    ref_x, ref_y, _, _, _ = cv2.calibrationMatrixValues(camera.K, (WIDTH, HEIGHT), 1.0, 1.0)
    assert math.degrees(fov_x) == pytest.approx(ref_x, rel=1e-12)
    assert math.degrees(fov_y) == pytest.approx(ref_y, rel=1e-12)


def test_field_of_view_rectified_uses_p():
    camera = cam.CameraModel(K=[[500, 0, 320], [0, 500, 240], [0, 0, 1]], width=WIDTH,
                             height=HEIGHT, P=[[400, 0, 300, 0], [0, 410, 250, 0], [0, 0, 1, 0]])
    fov_x, fov_y = cam.field_of_view(camera, rectified=True)
    assert fov_x == pytest.approx(math.atan(300 / 400) + math.atan(340 / 400))
    assert fov_y == pytest.approx(math.atan(250 / 410) + math.atan(230 / 410))


def test_ifov_exact_and_approximate():
    camera = cam.camera_from_intrinsics(300.0, 310.0, 320.0, 240.0, WIDTH, HEIGHT)
    ifov_x, ifov_y = cam.ifov(camera)
    assert ifov_x == pytest.approx(2.0 * math.atan(0.5 / 300.0), rel=1e-15)
    assert ifov_y == pytest.approx(2.0 * math.atan(0.5 / 310.0), rel=1e-15)
    # The pixel at u = cx spans exactly u in [cx - 0.5, cx + 0.5].
    left, right = (cam.backproject_pixels(camera, [[319.5, 240.0], [320.5, 240.0]])[0])
    assert math.acos(left @ right) == pytest.approx(ifov_x, rel=1e-9)
    approx_x, approx_y = cam.ifov_approximate(camera)
    fov_x, fov_y = cam.field_of_view(camera)
    assert (approx_x, approx_y) == pytest.approx((fov_x / WIDTH, fov_y / HEIGHT))
    # A wide lens: the centre pixel sees more than the average pixel.
    assert ifov_x > approx_x * 1.05 and ifov_y > approx_y * 1.05


# Against OpenCV ---------------------------------------------------------------------------


@pytest.mark.parametrize('model', MODELS)
def test_project_matches_opencv(model):
    rng = np.random.default_rng(11)
    for _ in range(20):
        camera = random_camera(rng, model)
        T_world_camera = random_pose(rng)
        T_camera_world = cam.extrinsics_from_camera_pose(T_world_camera)
        points_camera = random_camera_points(rng, 200, spread=0.7)
        points_world = points_camera @ T_world_camera[:3, :3].T + T_world_camera[:3, 3]
        uv, depth, in_front, _ = cam.project_points(camera, points_world, T_camera_world)
        np.testing.assert_allclose(uv, opencv_project(camera, points_world, T_camera_world),
                                   rtol=0, atol=1e-9)
        np.testing.assert_allclose(depth, points_camera[:, 2], rtol=1e-12)
        assert in_front.all()


@pytest.mark.parametrize('model', ['plumb_bob', 'rational_polynomial', 'equidistant'])
def test_backproject_matches_opencv_undistort(model):
    rng = np.random.default_rng(12)
    for _ in range(20):
        camera = random_camera(rng, model)
        uv, _, _, _ = cam.project_points(camera, random_camera_points(rng, 200))
        rays, converged = cam.backproject_pixels(camera, uv)
        assert converged.all()
        np.testing.assert_allclose(rays[:, :2] / rays[:, 2:], opencv_undistort(camera, uv),
                                   rtol=0, atol=1e-10)


def test_rectified_projection_matches_opencv_undistort_with_r_and_p():
    rng = np.random.default_rng(13)
    camera0 = random_camera(rng, 'plumb_bob', skew=False)
    rect, _ = cv2.Rodrigues(np.array([0.02, -0.03, 0.01]))
    p_matrix = [[450.0, 0.0, 310.0, 0.0], [0.0, 450.0, 245.0, 0.0], [0.0, 0.0, 1.0, 0.0]]
    camera = dataclasses.replace(camera0, R=rect, P=p_matrix)
    points = random_camera_points(rng, 300)
    uv_raw, _, _, _ = cam.project_points(camera, points)
    uv_rect, depth, _, _ = cam.project_points(camera, points, rectified=True)
    reference = cv2.undistortPoints(uv_raw.reshape(-1, 1, 2), camera.K, camera.D, R=rect,
                                    P=np.array(p_matrix), criteria=CRITERIA).reshape(-1, 2)
    np.testing.assert_allclose(uv_rect, reference, rtol=0, atol=1e-8)
    np.testing.assert_allclose(depth, (points @ rect.T)[:, 2], rtol=1e-12)


# Round trips ------------------------------------------------------------------------------


@pytest.mark.parametrize('model', MODELS)
def test_round_trip_world_frame(model):
    rng = np.random.default_rng(21)
    for _ in range(10):
        camera = random_camera(rng, model)
        T_world_camera = random_pose(rng)
        T_camera_world = cam.extrinsics_from_camera_pose(T_world_camera)
        points_camera = random_camera_points(rng, 300)
        points_world = points_camera @ T_world_camera[:3, :3].T + T_world_camera[:3, 3]
        uv, depth, _, _ = cam.project_points(camera, points_world, T_camera_world)
        back, converged = cam.backproject_pixels(camera, uv, depth,
                                                 T_world_camera=T_world_camera)
        assert converged.all()
        np.testing.assert_allclose(back, points_world, rtol=0, atol=1e-9)
        ranges = np.linalg.norm(points_camera, axis=1)
        back, _ = cam.backproject_pixels(camera, uv, ranges, depth_type='range',
                                         T_world_camera=T_world_camera)
        np.testing.assert_allclose(back, points_world, rtol=0, atol=1e-9)
        # Rays are unit vectors, rotated into the world but not translated.
        rays, _ = cam.backproject_pixels(camera, uv, T_world_camera=T_world_camera)
        np.testing.assert_allclose(np.linalg.norm(rays, axis=1), 1.0, rtol=1e-14)
        expected = (points_world - T_world_camera[:3, 3]) / ranges[:, None]
        np.testing.assert_allclose(rays, expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize('model', MODELS)
def test_round_trip_camera_frame(model):
    rng = np.random.default_rng(22)
    camera = random_camera(rng, model)
    points = random_camera_points(rng, 500)
    uv, depth, _, _ = cam.project_points(camera, points)
    back, converged = cam.backproject_pixels(camera, uv, depth)
    assert converged.all()
    np.testing.assert_allclose(back, points, rtol=0, atol=1e-10)
    rays, _ = cam.backproject_pixels(camera, uv)
    np.testing.assert_allclose(rays * np.linalg.norm(points, axis=1)[:, None], points,
                               rtol=0, atol=1e-10)


def test_round_trip_rectified_with_stereo_baseline():
    rng = np.random.default_rng(23)
    rect, _ = cv2.Rodrigues(np.array([-0.01, 0.04, 0.02]))
    # A right stereo camera: Tx = -fx' * baseline, and a Ty and skew for generality.
    p_matrix = [[450.0, 1.5, 310.0, -450.0 * 0.12], [0.0, 455.0, 245.0, 3.0],
                [0.0, 0.0, 1.0, 0.0]]
    camera = dataclasses.replace(random_camera(rng, 'rational_polynomial'), R=rect, P=p_matrix)
    T_world_camera = random_pose(rng)
    points_camera = random_camera_points(rng, 300)
    points_world = points_camera @ T_world_camera[:3, :3].T + T_world_camera[:3, 3]
    uv, depth, _, _ = cam.project_points(camera, points_world,
                                         cam.extrinsics_from_camera_pose(T_world_camera),
                                         rectified=True)
    homogeneous = np.column_stack([points_camera @ rect.T, np.ones(300)]) @ np.array(p_matrix).T
    np.testing.assert_allclose(uv, homogeneous[:, :2] / homogeneous[:, 2:], rtol=0, atol=1e-9)
    back, converged = cam.backproject_pixels(camera, uv, depth, T_world_camera=T_world_camera,
                                             rectified=True)
    assert converged.all()
    np.testing.assert_allclose(back, points_world, rtol=0, atol=1e-9)
    # Range and rays are measured from the projection centre c, where P [c; 1] = 0.
    centre_rect = -np.linalg.solve(np.array(p_matrix)[:, :3], np.array(p_matrix)[:, 3])
    offsets = points_camera @ rect.T - centre_rect
    ranges = np.linalg.norm(offsets, axis=1)
    back, _ = cam.backproject_pixels(camera, uv, ranges, 'range', T_world_camera, True)
    np.testing.assert_allclose(back, points_world, rtol=0, atol=1e-9)
    rays, _ = cam.backproject_pixels(camera, uv, T_world_camera=T_world_camera, rectified=True)
    expected = (offsets / ranges[:, None]) @ rect @ T_world_camera[:3, :3].T
    np.testing.assert_allclose(rays, expected, rtol=0, atol=1e-12)


def test_rectified_with_rounded_r():
    # Calibration files print R with 6 decimals: R is then orthonormal to ~1e-6 only.
    rect, _ = cv2.Rodrigues(np.array([0.3, -0.2, 0.1]))
    rect = np.round(rect, 6)
    assert np.abs(rect.T @ rect - np.eye(3)).max() > 1e-8
    camera = dataclasses.replace(random_camera(np.random.default_rng(26), 'plumb_bob'), R=rect)
    points = random_camera_points(np.random.default_rng(27), 100)
    uv, depth, _, _ = cam.project_points(camera, points, rectified=True)
    back, _ = cam.backproject_pixels(camera, uv, depth, rectified=True)
    np.testing.assert_allclose(back, points, rtol=0, atol=1e-12)
    rays, _ = cam.backproject_pixels(camera, uv, rectified=True)
    np.testing.assert_allclose(np.linalg.norm(rays, axis=1), 1.0, rtol=0, atol=1e-14)


@pytest.mark.parametrize('model, d, spread', [
    ('rational_polynomial', [-0.4, 0.15, 0.001, -0.001, -0.02, 0.1, 0.02, 0.001], 1.0),
    ('equidistant', [0.1, -0.05, 0.01, -0.002], 8.0),
])
def test_strong_distortion_round_trip(model, d, spread, monkeypatch):
    # A wide lens to the image corners (fisheye: up to 83 degrees off axis). Newton converges
    # quadratically, so 10 iterations suffice (a fixed-point scheme needs dozens).
    monkeypatch.setattr(cam, 'MAX_UNDISTORT_ITERATIONS', 10)
    camera = cam.camera_from_intrinsics(300.0, 300.0, 320.0, 240.0, WIDTH, HEIGHT,
                                        distortion_model=model, d=d)
    rng = np.random.default_rng(24)
    points = random_camera_points(rng, 2000, spread=spread)
    uv, depth, _, _ = cam.project_points(camera, points)
    back, converged = cam.backproject_pixels(camera, uv, depth)
    assert converged.all()
    np.testing.assert_allclose(back, points, rtol=1e-10, atol=1e-10)


def test_many_points_cross_chunks():
    # More points than one internal block, with behind-camera points mixed in.
    rng = np.random.default_rng(25)
    camera = random_camera(rng, 'plumb_bob')
    points = random_camera_points(rng, 40000)
    points[::7, 2] *= -1.0
    uv, depth, in_front, _ = cam.project_points(camera, points)
    np.testing.assert_array_equal(in_front, points[:, 2] > 0)
    ok = in_front
    np.testing.assert_allclose(uv[ok], opencv_project(camera, points[ok], np.eye(4)),
                               rtol=0, atol=1e-9)
    back, converged = cam.backproject_pixels(camera, uv[ok], depth[ok])
    assert converged.all()
    np.testing.assert_allclose(back, points[ok], rtol=0, atol=1e-9)


# Flags, degenerate points, shapes ---------------------------------------------------------


@pytest.mark.parametrize('model', MODELS)
@pytest.mark.parametrize('rectified', [False, True])
def test_behind_camera_is_nan_without_warnings(model, rectified):
    camera = random_camera(np.random.default_rng(31), model)
    points = [[0.1, 0.2, 0.0], [0.0, 0.0, 0.0], [0.3, -0.1, -2.0], [1.0, 1.0, 1e-300],
              [0.1, 0.1, 1.0]]
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        uv, depth, in_front, in_image = cam.project_points(camera, points, rectified=rectified)
    assert np.isnan(uv[:3]).all()
    np.testing.assert_array_equal(depth[:3], [0.0, 0.0, -2.0])
    np.testing.assert_array_equal(in_front, [False, False, False, True, True])
    np.testing.assert_array_equal(in_image[:3], [False, False, False])
    assert in_image[4] and np.isfinite(uv[4]).all()
    if model == 'equidistant' and not rectified:
        # Z = 1e-300 is 90 degrees off axis: theta_d = theta (1 + k1 theta^2 + ...) at
        # theta = pi / 2, along the 45-degree direction (x / z would overflow here).
        theta = math.pi / 2
        theta_d = theta * (1.0 + sum(k * theta ** (2 * i + 2) for i, k in enumerate(camera.D)))
        x_d = y_d = theta_d / math.sqrt(2.0)
        np.testing.assert_allclose(uv[3], [camera.fx * x_d + camera.skew * y_d + camera.cx,
                                           camera.fy * y_d + camera.cy], rtol=1e-12)
    else:
        assert not in_image[3]


def test_in_image_edges():
    # fx = fy = 1, cx = cy = 0 and Z = 1 make u = X and v = Y exactly.
    camera = cam.camera_from_intrinsics(1.0, 1.0, 0.0, 0.0, 10, 8)
    u_values = [0.0, 9.0, 9.999, 10.0, -0.5, -1e-12]
    points = [[u, 4.0, 1.0] for u in u_values] + [[5.0, v, 1.0] for v in (0.0, 7.0, 8.0, -0.5)]
    uv, _, in_front, in_image = cam.project_points(camera, points)
    np.testing.assert_array_equal(uv[:6, 0], u_values)
    np.testing.assert_array_equal(
        in_image, [True, True, True, False, False, False, True, True, False, False])
    assert in_front.all()


def test_single_and_empty_shapes():
    camera = random_camera(np.random.default_rng(32), 'plumb_bob')
    uv, depth, in_front, in_image = cam.project_points(camera, [0.0, 0.0, 1.0])
    assert uv.shape == (2,) and isinstance(depth, float)
    assert isinstance(in_front, bool) and isinstance(in_image, bool)
    np.testing.assert_allclose(uv, [camera.cx, camera.cy])
    point, converged = cam.backproject_pixels(camera, uv, 2.0)
    assert point.shape == (3,) and converged is True
    np.testing.assert_allclose(point, [0.0, 0.0, 2.0], atol=1e-12)
    uv, depth, in_front, in_image = cam.project_points(camera, np.zeros((0, 3)))
    assert uv.shape == (0, 2) and depth.shape == in_front.shape == in_image.shape == (0,)
    rays, converged = cam.backproject_pixels(camera, np.zeros((0, 2)))
    assert rays.shape == (0, 3) and converged.shape == (0,)


def test_scalar_depth_broadcasts():
    camera = random_camera(np.random.default_rng(33), 'equidistant')
    uv = [[100.0, 100.0], [300.0, 200.0], [600.0, 400.0]]
    points, _ = cam.backproject_pixels(camera, uv, 2.5)
    np.testing.assert_allclose(points[:, 2], 2.5, rtol=1e-15)


# Non-convergence -------------------------------------------------------------------------


def test_no_preimage_does_not_converge():
    # r (1 - 0.5 r^2) peaks at 0.544 (r = 0.816): a distorted radius of 1 has no solution.
    camera = cam.camera_from_intrinsics(100.0, 100.0, 320.0, 240.0, WIDTH, HEIGHT,
                                        d=[-0.5, 0.0, 0.0, 0.0, 0.0])
    uv = [[320.0 + 30.0, 240.0], [320.0 + 100.0, 240.0], [320.0, 240.0 - 100.0]]
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        rays, converged = cam.backproject_pixels(camera, uv)
        points, converged_z = cam.backproject_pixels(camera, uv, [1.0, 1.0, 1.0])
    np.testing.assert_array_equal(converged, [True, False, False])
    np.testing.assert_array_equal(converged_z, converged)
    assert np.isnan(rays[1:]).all() and np.isnan(points[1:]).all()
    assert np.isfinite(rays[0]).all()
    # r (1 - 0.3 r^2 - 0.1 r^4) peaks at 0.62; for x' = -1.5 Newton finds x = +1.75, a root
    # on the folded branch (through the origin), which must not be returned.
    folded = cam.camera_from_intrinsics(100.0, 100.0, 320.0, 240.0, WIDTH, HEIGHT,
                                        d=[-0.3, -0.1, 0.0, 0.0, 0.0])
    rays_folded, converged_folded = cam.backproject_pixels(folded, [[170.0, 240.0],
                                                                    [260.0, 240.0]])
    np.testing.assert_array_equal(converged_folded, [False, True])
    assert np.isnan(rays_folded[0]).all()
    message = cam.unconverged_message(converged)
    assert message.startswith('2 of 3 pixels did not converge') and 'items 1, 2' in message
    assert cam.unconverged_message([True, True]) == ''


def test_equidistant_beyond_90_degrees_does_not_converge():
    camera = cam.camera_from_intrinsics(100.0, 100.0, 320.0, 240.0, WIDTH, HEIGHT,
                                        distortion_model='equidistant')
    # theta_d = 2 rad > pi / 2 with zero coefficients: the ray would point backwards.
    rays, converged = cam.backproject_pixels(camera, [[320.0 + 200.0, 240.0],
                                                      [320.0 + 150.0, 240.0]])
    np.testing.assert_array_equal(converged, [False, True])
    assert np.isnan(rays[0]).all()
    np.testing.assert_allclose(rays[1], [math.sin(1.5), 0.0, math.cos(1.5)], atol=1e-12)


def test_iteration_cap(monkeypatch):
    camera = random_camera(np.random.default_rng(41), 'plumb_bob')
    uv = [[camera.cx, camera.cy], [camera.cx + 200.0, camera.cy + 150.0]]
    _, converged = cam.backproject_pixels(camera, uv)
    assert converged.all()
    monkeypatch.setattr(cam, 'MAX_UNDISTORT_ITERATIONS', 1)
    rays, converged = cam.backproject_pixels(camera, uv)
    # The principal point needs no update; the corner needs more than one Newton step.
    np.testing.assert_array_equal(converged, [True, False])
    assert np.isnan(rays[1]).all()


# Construction and validation -------------------------------------------------------------


def test_camera_info_roi_and_binning():
    k = [600.0, 0.0, 320.0, 0.0, 610.0, 240.0, 0.0, 0.0, 1.0]
    p = [500.0, 0.0, 330.0, -60.0, 0.0, 505.0, 250.0, 4.0, 0.0, 0.0, 1.0, 0.0]
    camera = cam.camera_from_camera_info_fields(
        k, [0.1, -0.05, 0.001, 0.002, 0.0], [0.0] * 9, p, 'plumb_bob', WIDTH, HEIGHT,
        binning_x=2, binning_y=4, roi=(100, 40, 200, 300, False))
    # cx = (320 - 100) / 2, cy = (240 - 40) / 4; size = ROI size / binning.
    np.testing.assert_allclose(camera.K, [[300.0, 0.0, 110.0], [0.0, 152.5, 50.0],
                                          [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(camera.P, [[250.0, 0.0, 115.0, -30.0], [0.0, 126.25, 52.5, 1.0],
                                          [0.0, 0.0, 1.0, 0.0]])
    assert (camera.width, camera.height) == (150, 50)
    np.testing.assert_array_equal(camera.R, np.eye(3))
    np.testing.assert_array_equal(camera.D, [0.1, -0.05, 0.001, 0.002, 0.0])


def test_camera_info_defaults():
    k = [600.0, 0.0, 320.0, 0.0, 610.0, 240.0, 0.0, 0.0, 1.0]
    camera = cam.camera_from_camera_info_fields(k, [], [0.0] * 9, [0.0] * 12, 'plumb_bob',
                                                WIDTH, HEIGHT, roi=(0, 0, 0, 0, False))
    # Binning 0 means 1, an all-zero ROI the full image, all-zero P means [K | 0].
    np.testing.assert_array_equal(camera.K, np.reshape(k, (3, 3)))
    np.testing.assert_array_equal(camera.P, np.hstack([camera.K, np.zeros((3, 1))]))
    np.testing.assert_array_equal(camera.D, np.zeros(5))
    assert (camera.width, camera.height) == (WIDTH, HEIGHT)
    uncalibrated = cam.camera_from_camera_info_fields(k, [], [0.0] * 9, [0.0] * 12, '',
                                                      WIDTH, HEIGHT)
    assert uncalibrated.distortion_model == 'none' and uncalibrated.D.shape == (0,)


@pytest.mark.parametrize('roi, binning, match', [
    ((600, 0, 100, 100, False), (0, 0), 'roi'),
    ((0, 0, 480, 0, False), (0, 0), 'roi'),
    ((-1, 0, 10, 10, False), (0, 0), 'roi'),
    ((0, 0, 0, 0), (-2, 0), 'binning_x'),
    ((0, 0, 0, 0), (0, 1000), 'binning_y'),
])
def test_camera_info_bad_roi_or_binning(roi, binning, match):
    k = [600.0, 0.0, 320.0, 0.0, 610.0, 240.0, 0.0, 0.0, 1.0]
    with pytest.raises(ValueError, match=match):
        cam.camera_from_camera_info_fields(k, [], [0.0] * 9, [0.0] * 12, 'plumb_bob', WIDTH,
                                           HEIGHT, binning_x=binning[0], binning_y=binning[1],
                                           roi=roi)


def test_empty_d_means_zeros():
    for model, count in (('plumb_bob', 5), ('rational_polynomial', 8), ('equidistant', 4)):
        camera = cam.camera_from_intrinsics(500, 500, 320, 240, WIDTH, HEIGHT,
                                            distortion_model=model)
        np.testing.assert_array_equal(camera.D, np.zeros(count))
    plain = cam.camera_from_intrinsics(500, 500, 320, 240, WIDTH, HEIGHT)
    assert not plain.has_distortion
    # Zero equidistant coefficients are still a fisheye (theta_d = atan(r)), as in OpenCV.
    fisheye = cam.camera_from_intrinsics(500, 500, 320, 240, WIDTH, HEIGHT,
                                         distortion_model='equidistant')
    point = np.array([[0.5, 0.2, 1.0]])
    uv, _, _, _ = cam.project_points(fisheye, point)
    np.testing.assert_allclose(uv, opencv_project(fisheye, point, np.eye(4)), atol=1e-10)
    assert abs(uv[0, 0] - 570.0) > 1.0


@pytest.mark.parametrize('kwargs, match', [
    ({'fx': 0.0}, 'fx'),
    ({'fx': float('nan')}, 'fx'),
    ({'fy': -1.0}, 'fy'),
    ({'cx': float('inf')}, 'cx'),
    ({'width': 0}, 'width'),
    ({'height': -480}, 'height'),
    ({'width': 640.5}, 'width'),
    ({'distortion_model': 'fisheye'}, 'distortion_model'),
    ({'d': [0.1, 0.0, 0.0, 0.0]}, r'D: .*5 coefficients'),
    ({'distortion_model': 'rational_polynomial', 'd': [0.1] * 5}, r'D: .*8 coefficients'),
    ({'distortion_model': 'equidistant', 'd': [0.1] * 5}, r'D: .*4 coefficients'),
    ({'distortion_model': 'none', 'd': [0.1, 0, 0, 0, 0]}, 'D'),
    ({'d': [0.1, float('nan'), 0, 0, 0]}, 'D is not finite'),
])
def test_intrinsics_validation(kwargs, match):
    args = {'fx': 500.0, 'fy': 500.0, 'cx': 320.0, 'cy': 240.0, 'width': WIDTH,
            'height': HEIGHT}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        cam.camera_from_intrinsics(**args)


@pytest.mark.parametrize('fields, match', [
    ({'K': np.zeros((3, 3))}, 'uncalibrated'),
    ({'K': [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 0]]}, '^K: expected'),
    ({'K': [[1.0, 0, 0], [1.0, 1.0, 0], [0, 0, 1]]}, '^K: expected'),
    ({'K': [[-1.0, 0, 0], [0, 1.0, 0], [0, 0, 1]]}, '^K: fx'),
    ({'K': np.eye(4)}, '^K: expected shape'),
    ({'R': np.diag([1.0, 1.0, -1.0])}, '^R is not a rotation'),
    ({'R': 2.0 * np.eye(3)}, '^R is not a rotation'),
    ({'P': [[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 1.0]]}, '^P: expected'),
    ({'P': [[0.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 0]]}, "^P: fx'"),
])
def test_camera_model_validation(fields, match):
    args = {'K': np.diag([500.0, 500.0, 1.0]), 'width': WIDTH, 'height': HEIGHT}
    args.update(fields)
    with pytest.raises(ValueError, match=match):
        cam.CameraModel(**args)


def test_camera_model_normalizes_and_is_immutable():
    k_matrix = np.array([[500.0, 0.0, 320.0], [0.0, 500.0, 240.0], [0.0, 0.0, 1.0]])
    camera = cam.CameraModel(K=k_matrix.ravel(), width=640.0, height=480, R=np.zeros(9),
                             P=np.zeros((3, 4)))
    np.testing.assert_array_equal(camera.R, np.eye(3))
    np.testing.assert_array_equal(camera.P[:, :3], k_matrix)
    assert camera.width == 640 and isinstance(camera.width, int)
    assert camera.distortion_model == 'none'
    with pytest.raises(dataclasses.FrozenInstanceError):
        camera.width = 10
    with pytest.raises(ValueError):
        camera.K[0, 0] = 1.0
    same = cam.camera_from_intrinsics(500, 500, 320, 240, 640, 480, distortion_model='')
    assert same == camera and hash(same) == hash(camera)
    assert same != dataclasses.replace(camera, width=641)


@pytest.mark.parametrize('kwargs, match', [
    ({'depth': [1.0, float('nan')]}, 'item 1: depth is not finite'),
    ({'depth': [1.0, -2.0]}, 'item 1: depth must be positive'),
    ({'depth': [1.0, 0.0]}, 'item 1: depth must be positive'),
    ({'depth': [1.0, 2.0, 3.0]}, 'depth: expected one value or 2'),
    ({'depth': 1.0, 'depth_type': 'euclidean'}, 'depth_type'),
    ({'T_world_camera': np.diag([1.0, 1.0, -1.0, 1.0])}, 'T_world_camera is not a rotation'),
    ({'T_world_camera': np.ones((2, 2))}, 'T_world_camera: expected'),
])
def test_backproject_validation(kwargs, match):
    camera = random_camera(np.random.default_rng(51), 'plumb_bob')
    with pytest.raises(ValueError, match=match):
        cam.backproject_pixels(camera, [[10.0, 20.0], [30.0, 40.0]], **kwargs)


def test_project_validation():
    camera = random_camera(np.random.default_rng(52), 'plumb_bob')
    with pytest.raises(ValueError, match='item 2: points is not finite'):
        cam.project_points(camera, [[0, 0, 1], [0, 0, 2], [0, np.nan, 3]])
    with pytest.raises(ValueError, match=r'points: expected shape \(3,\)'):
        cam.project_points(camera, [[0, 0], [1, 1]])
    with pytest.raises(ValueError, match='uv: expected'):
        cam.backproject_pixels(camera, [1.0, 2.0, 3.0])
    bad_bottom = np.eye(4)
    bad_bottom[3, 0] = 1.0
    with pytest.raises(ValueError, match='T_camera_world: bottom row'):
        cam.project_points(camera, [0, 0, 1], bad_bottom)
    with pytest.raises(TypeError, match='CameraModel'):
        cam.project_points(camera.K, [0, 0, 1])


# Extrinsics ------------------------------------------------------------------------------


def test_extrinsics_helpers():
    rng = np.random.default_rng(61)
    T_world_camera = random_pose(rng)
    T_camera_world = cam.extrinsics_from_camera_pose(T_world_camera)
    np.testing.assert_allclose(T_camera_world @ T_world_camera, np.eye(4), atol=1e-12)
    np.testing.assert_allclose(cam.camera_pose_from_extrinsics(T_camera_world), T_world_camera,
                               atol=1e-12)
    rotation, translation = cam.rotation_translation_from_extrinsics(T_camera_world)
    np.testing.assert_array_equal(cam.extrinsics_from_rotation_translation(rotation,
                                                                           translation),
                                  T_camera_world)
    # The camera centre maps to the camera origin.
    centre = T_world_camera[:3, 3]
    np.testing.assert_allclose(rotation @ centre + translation, 0.0, atol=1e-12)
    # (R, t) pairs and 3 x 4 matrices give the same projection as the 4 x 4 matrix.
    camera = random_camera(rng, 'plumb_bob')
    points = random_camera_points(rng, 20) @ T_world_camera[:3, :3].T + centre
    uv = cam.project_points(camera, points, T_camera_world)[0]
    np.testing.assert_array_equal(cam.project_points(camera, points,
                                                     (rotation, translation))[0], uv)
    np.testing.assert_array_equal(cam.project_points(camera, points,
                                                     T_camera_world[:3])[0], uv)


def test_optical_frame_quaternion_hand_value():
    # The usual camera_link -> camera_optical_frame rotation, rpy (-pi/2, 0, -pi/2):
    # q_xyzw = (-0.5, 0.5, -0.5, 0.5); optical z is body x, optical x is body -y.
    T_body_optical = cam.camera_pose_from_translation_quat([0.1, 0.0, 0.2],
                                                           [-0.5, 0.5, -0.5, 0.5])
    np.testing.assert_allclose(T_body_optical[:3, :3], cam.R_BODY_OPTICAL, atol=1e-15)
    np.testing.assert_array_equal(T_body_optical[:3, 3], [0.1, 0.0, 0.2])
    # Not normalized on input: scaled quaternions give the same rotation.
    scaled = cam.camera_pose_from_translation_quat([0, 0, 0], [-1.0, 1.0, -1.0, 1.0])
    np.testing.assert_allclose(scaled[:3, :3], cam.R_BODY_OPTICAL, atol=1e-15)
    with pytest.raises(ValueError, match='q_xyzw'):
        cam.camera_pose_from_translation_quat([0, 0, 0], [0, 0, 0, 0])
    # A point 2 m ahead of a camera_link at the origin lands on the principal point.
    camera = cam.camera_from_intrinsics(500, 500, 320, 240, WIDTH, HEIGHT)
    uv, depth, _, _ = cam.project_points(camera, [2.1, 0.0, 0.2],
                                         cam.extrinsics_from_camera_pose(T_body_optical))
    np.testing.assert_allclose(uv, [320.0, 240.0], atol=1e-12)
    assert depth == pytest.approx(2.0)


# Inputs are never modified -----------------------------------------------------------------


def test_inputs_unchanged():
    rng = np.random.default_rng(71)
    k = np.array([600.0, 1.0, 320.0, 0.0, 610.0, 240.0, 0.0, 0.0, 1.0])
    d = np.array([0.1, -0.05, 0.001, 0.002, 0.0])
    r = np.zeros(9)
    p = np.zeros(12)
    originals = [a.copy() for a in (k, d, r, p)]
    camera = cam.camera_from_camera_info_fields(k, d, r, p, 'plumb_bob', WIDTH, HEIGHT,
                                                binning_x=2, binning_y=2,
                                                roi=(10, 10, 400, 600, False))
    for array, original in zip((k, d, r, p), originals):
        np.testing.assert_array_equal(array, original)
    k[0] = 1.0  # the camera holds its own copy
    assert camera.fx == 300.0

    T_world_camera = random_pose(rng)
    T_camera_world = cam.extrinsics_from_camera_pose(T_world_camera)
    points = random_camera_points(rng, 50) @ T_world_camera[:3, :3].T + T_world_camera[:3, 3]
    saved = [points.copy(), T_world_camera.copy(), T_camera_world.copy()]
    uv, depth, _, _ = cam.project_points(camera, points, T_camera_world)
    uv_rect, _, _, _ = cam.project_points(camera, points, T_camera_world, rectified=True)
    uv_saved, depth_saved = uv.copy(), depth.copy()
    cam.backproject_pixels(camera, uv, depth, T_world_camera=T_world_camera)
    cam.backproject_pixels(camera, uv, depth, 'range', T_world_camera)
    cam.backproject_pixels(camera, uv_rect, depth, T_world_camera=T_world_camera,
                           rectified=True)
    cam.backproject_pixels(camera, uv)
    cam.camera_pose_from_extrinsics(T_camera_world)
    np.testing.assert_array_equal(points, saved[0])
    np.testing.assert_array_equal(T_world_camera, saved[1])
    np.testing.assert_array_equal(T_camera_world, saved[2])
    np.testing.assert_array_equal(uv, uv_saved)
    np.testing.assert_array_equal(depth, depth_saved)
    # Outputs do not alias the input.
    pinhole = cam.camera_from_intrinsics(500, 500, 320, 240, WIDTH, HEIGHT)
    out = cam.project_points(pinhole, points)
    assert not any(np.shares_memory(points, o) for o in out)
