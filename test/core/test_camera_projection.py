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

"""Tests of projection and back-projection (and the lens maps) against closed forms and OpenCV."""

import dataclasses
import math
import warnings

from camera_samples import (HEIGHT, MODELS, opencv_project, opencv_undistort, random_camera,
                            random_camera_points, random_pose, random_scene, undistort_points,
                            WIDTH)
import cv2
import numpy as np
from pose_tools.core import camera as cam
from pose_tools.core import InputError
import pytest


# Hand values ----------------------------------------------------------------------------------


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


# Against OpenCV -------------------------------------------------------------------------------


@pytest.mark.parametrize('model', MODELS)
def test_project_matches_opencv(model):
    rng = np.random.default_rng(11)
    for _ in range(20):
        camera, _, T_camera_world, points_camera, points_world = random_scene(
            rng, model, 200, spread=0.7)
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
    reference = undistort_points(uv_raw.reshape(-1, 1, 2), camera.K, camera.D, R=rect,
                                 P=np.array(p_matrix)).reshape(-1, 2)
    np.testing.assert_allclose(uv_rect, reference, rtol=0, atol=1e-8)
    np.testing.assert_allclose(depth, (points @ rect.T)[:, 2], rtol=1e-12)


# Round trips ----------------------------------------------------------------------------------


@pytest.mark.parametrize('model', MODELS)
def test_round_trip_world_frame(model):
    rng = np.random.default_rng(21)
    for _ in range(10):
        camera, T_world_camera, T_camera_world, points_camera, points_world = random_scene(
            rng, model, 300)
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
def test_strong_distortion_round_trip(model, d, spread):
    # A wide lens to the image corners (fisheye: up to 83 degrees off axis). Newton converges
    # quadratically, so 10 iterations suffice (a fixed-point scheme needs dozens).
    camera = cam.camera_from_intrinsics(300.0, 300.0, 320.0, 240.0, WIDTH, HEIGHT,
                                        distortion_model=model, d=d)
    rng = np.random.default_rng(24)
    points = random_camera_points(rng, 2000, spread=spread)
    uv, depth, _, _ = cam.project_points(camera, points)
    back, converged = cam.backproject_pixels(camera, uv, depth, max_iterations=10)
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


# Flags, degenerate points, shapes -------------------------------------------------------------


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


# Non-convergence and the Newton keywords ------------------------------------------------------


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


def test_iteration_cap():
    camera = random_camera(np.random.default_rng(41), 'plumb_bob')
    uv = [[camera.cx, camera.cy], [camera.cx + 200.0, camera.cy + 150.0]]
    _, converged = cam.backproject_pixels(camera, uv)
    assert converged.all()
    rays, converged = cam.backproject_pixels(camera, uv, max_iterations=1)
    # The principal point needs no update; the corner needs more than one Newton step.
    np.testing.assert_array_equal(converged, [True, False])
    assert np.isnan(rays[1]).all() and np.isfinite(rays[0]).all()
    message = cam.unconverged_message(converged, max_iterations=1)
    assert message == ('1 of 2 pixels did not converge in undistortion (1 iterations, '
                       'tolerance 1e-12): items 1')
    assert '(100 iterations, tolerance 1e-12)' in cam.unconverged_message(converged)
    # Depth and the equidistant model take the same keywords.
    points, converged_z = cam.backproject_pixels(camera, uv, [1.0, 2.0], max_iterations=1)
    np.testing.assert_array_equal(converged_z, converged)
    assert np.isnan(points[1]).all()
    fisheye = random_camera(np.random.default_rng(42), 'equidistant')
    corner = [[fisheye.cx + 250.0, fisheye.cy + 200.0]]
    assert not cam.backproject_pixels(fisheye, corner, max_iterations=1)[1].any()
    assert cam.backproject_pixels(fisheye, corner, max_iterations=20)[1].all()


def test_tolerance_keyword():
    camera = random_camera(np.random.default_rng(43), 'rational_polynomial')
    uv = [[camera.cx + 250.0, camera.cy - 200.0]]
    exact, converged = cam.backproject_pixels(camera, uv)
    assert converged.all()
    # A loose tolerance stops after the first Newton step, which is not yet the root.
    loose, converged = cam.backproject_pixels(camera, uv, tolerance=1.0, max_iterations=1)
    assert converged.all()
    assert 1e-9 < np.abs(loose - exact).max() < 1e-1
    message = cam.unconverged_message([False], tolerance=0.5, max_iterations=3)
    assert '(3 iterations, tolerance 0.5)' in message


@pytest.mark.parametrize('kwargs, field', [
    ({'tolerance': 0.0}, 'tolerance'),
    ({'tolerance': -1e-12}, 'tolerance'),
    ({'tolerance': float('nan')}, 'tolerance'),
    ({'tolerance': 'tight'}, 'tolerance'),
    ({'max_iterations': 0}, 'max_iterations'),
    ({'max_iterations': 2.5}, 'max_iterations'),
    ({'max_iterations': True}, 'max_iterations'),
    ({'max_iterations': None}, 'max_iterations'),
])
def test_newton_keywords_are_validated(kwargs, field):
    # Checked on every call, also when the camera has no distortion to invert.
    for model in ('none', 'plumb_bob'):
        camera = random_camera(np.random.default_rng(44), model)
        with pytest.raises(InputError, match=f'^{field} must be a positive') as err:
            cam.backproject_pixels(camera, [[10.0, 20.0]], **kwargs)
        assert err.value.field == field


# Validation and inputs ------------------------------------------------------------------------


@pytest.mark.parametrize('kwargs, field, index, match', [
    ({'depth': [1.0, float('nan')]}, 'depth', 1, '^item 1: depth is not finite'),
    ({'depth': [1.0, -2.0]}, 'depth', 1, '^item 1: depth must be positive'),
    ({'depth': [1.0, 0.0]}, 'depth', 1, '^item 1: depth must be positive'),
    ({'depth': [1.0, 2.0, 3.0]}, 'depth', None, '^depth: expected one value or 2'),
    ({'depth': 1.0, 'depth_type': 'euclidean'}, 'depth_type', None, '^depth_type must be'),
    ({'T_world_camera': np.diag([1.0, 1.0, -1.0, 1.0])}, 'T_world_camera', None,
     '^T_world_camera rotation block is a reflection, not a rotation'),
    ({'T_world_camera': np.ones((2, 2))}, 'T_world_camera', None, '^T_world_camera: expected'),
])
def test_backproject_validation(kwargs, field, index, match):
    camera = random_camera(np.random.default_rng(51), 'plumb_bob')
    with pytest.raises(InputError, match=match) as err:
        cam.backproject_pixels(camera, [[10.0, 20.0], [30.0, 40.0]], **kwargs)
    assert (err.value.field, err.value.index) == (field, index)


def test_project_validation():
    camera = random_camera(np.random.default_rng(52), 'plumb_bob')
    with pytest.raises(InputError, match='^item 2: points is not finite') as err:
        cam.project_points(camera, [[0, 0, 1], [0, 0, 2], [0, np.nan, 3]])
    assert (err.value.field, err.value.index) == ('points', 2)
    with pytest.raises(InputError, match=r'^points: expected shape \(3,\)'):
        cam.project_points(camera, [[0, 0], [1, 1]])
    with pytest.raises(InputError, match='^uv: expected'):
        cam.backproject_pixels(camera, [1.0, 2.0, 3.0])
    with pytest.raises(InputError, match='^item 1: uv is not finite') as err:
        cam.backproject_pixels(camera, [[1.0, 2.0], [np.inf, 3.0]])
    assert (err.value.field, err.value.index) == ('uv', 1)
    bad_bottom = np.eye(4)
    bad_bottom[3, 0] = 1.0
    with pytest.raises(InputError, match=r'^T_camera_world bottom row must be \[0, 0, 0, 1\]'):
        cam.project_points(camera, [0, 0, 1], bad_bottom)
    with pytest.raises(TypeError, match='CameraModel'):
        cam.project_points(camera.K, [0, 0, 1])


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
