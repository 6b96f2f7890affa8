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

"""Tests of pose_tools.core.camera.model: construction, validation, CameraInfo, field of view."""

import dataclasses
import math

from camera_samples import HEIGHT, opencv_project, WIDTH
import cv2
import numpy as np
from pose_tools.core import camera as cam
from pose_tools.core import InputError
import pytest


# Field of view and focal lengths --------------------------------------------------------------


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


# Construction and validation ------------------------------------------------------------------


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


@pytest.mark.parametrize('roi, binning, field, match', [
    ((600, 0, 100, 100, False), (0, 0), 'roi', 'roi: .*does not fit'),
    ((0, 0, 480, 0, False), (0, 0), 'roi', 'roi: .*does not fit'),
    ((-1, 0, 10, 10, False), (0, 0), 'roi', 'roi: .*non-negative'),
    ((0, 0, 0, 0), (-2, 0), 'binning_x', 'binning_x must be a positive integer'),
    ((0, 0, 0, 0), (0, 1000), 'binning_x', r'binning_x and binning_y \(1, 1000\) leave no'),
])
def test_camera_info_bad_roi_or_binning(roi, binning, field, match):
    k = [600.0, 0.0, 320.0, 0.0, 610.0, 240.0, 0.0, 0.0, 1.0]
    with pytest.raises(InputError, match=match) as err:
        cam.camera_from_camera_info_fields(k, [], [0.0] * 9, [0.0] * 12, 'plumb_bob', WIDTH,
                                           HEIGHT, binning_x=binning[0], binning_y=binning[1],
                                           roi=roi)
    assert err.value.field == field and err.value.index is None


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
    ({'fx': 0.0}, '^fx must be a positive'),
    ({'fx': float('nan')}, '^fx'),
    ({'fx': 'wide'}, '^fx'),
    ({'fy': -1.0}, '^fy'),
    ({'cx': float('inf')}, '^cx must be a finite number'),
    ({'skew': None}, '^skew'),
    ({'width': 0}, '^width'),
    ({'height': -480}, '^height'),
    ({'width': 640.5}, '^width'),
    ({'width': True}, '^width'),
    ({'distortion_model': 'fisheye'}, '^distortion_model'),
    ({'d': [0.1, 0.0, 0.0, 0.0]}, r'^D: .*5 coefficients'),
    ({'distortion_model': 'rational_polynomial', 'd': [0.1] * 5}, r'^D: .*8 coefficients'),
    ({'distortion_model': 'equidistant', 'd': [0.1] * 5}, r'^D: .*4 coefficients'),
    ({'distortion_model': 'none', 'd': [0.1, 0, 0, 0, 0]}, '^D'),
    ({'d': [0.1, float('nan'), 0, 0, 0]}, '^D is not finite'),
    ({'d': ['a', 0, 0, 0, 0]}, '^D: cannot be read'),
])
def test_intrinsics_validation(kwargs, match):
    args = {'fx': 500.0, 'fy': 500.0, 'cx': 320.0, 'cy': 240.0, 'width': WIDTH,
            'height': HEIGHT}
    args.update(kwargs)
    with pytest.raises(InputError, match=match) as err:
        cam.camera_from_intrinsics(**args)
    # The field is the argument name ('D' for d), as the message starts.
    assert str(err.value).startswith(err.value.field) and err.value.index is None
    assert err.value.field in ('D', *kwargs)


@pytest.mark.parametrize('fields, match', [
    ({'K': np.zeros((3, 3))}, '^K is all zero .*uncalibrated'),
    ({'K': [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 0]]}, '^K: expected'),
    ({'K': [[1.0, 0, 0], [1.0, 1.0, 0], [0, 0, 1]]}, '^K: expected'),
    ({'K': [[-1.0, 0, 0], [0, 1.0, 0], [0, 0, 1]]}, '^K: fx'),
    ({'K': np.eye(4)}, '^K: expected shape'),
    ({'R': np.diag([1.0, 1.0, -1.0])}, '^R is a reflection, not a rotation'),
    ({'R': 2.0 * np.eye(3)}, '^R is not orthonormal'),
    ({'R': [[1.0, 0, 0], [0, 1.0, 0], [0, 0, np.nan]]}, '^R is not finite'),
    ({'P': [[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 1.0]]}, '^P: expected'),
    ({'P': [[0.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 0]]}, "^P: fx'"),
])
def test_camera_model_validation(fields, match):
    args = {'K': np.diag([500.0, 500.0, 1.0]), 'width': WIDTH, 'height': HEIGHT}
    args.update(fields)
    with pytest.raises(InputError, match=match) as err:
        cam.CameraModel(**args)
    assert err.value.field == next(iter(fields)) and err.value.index is None


def test_rectification_tolerance():
    # R is accepted within 1e-5 of a rotation (calibration files print 6 decimals).
    near = np.diag([1.0 + 4e-6, 1.0, 1.0])
    camera = cam.CameraModel(K=np.diag([500.0, 500.0, 1.0]), width=WIDTH, height=HEIGHT, R=near)
    np.testing.assert_array_equal(camera.R, near)
    with pytest.raises(InputError, match='R is not orthonormal'):
        cam.CameraModel(K=np.diag([500.0, 500.0, 1.0]), width=WIDTH, height=HEIGHT,
                        R=np.diag([1.0 + 6e-6, 1.0, 1.0]))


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
