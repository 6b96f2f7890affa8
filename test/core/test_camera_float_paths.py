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
The camera's float paths (a few points or pixels on Python floats) against its array path.

``PointProjection`` and ``PixelBackprojection`` compute up to ``FLOAT_ITEMS`` items on Python
floats with the formulas of the array path: every value must be the array path's, bit for
bit, and every error its message.
"""

import math

from camera_samples import MODELS, random_camera, random_camera_points, random_pose
import numpy as np
from pose_tools.core import camera as cam
from pose_tools.core import InputError
import pytest

#: Far more than FLOAT_ITEMS: these batches take the array path.
LARGE = 200


def _rectified_camera(rng):
    """Return a camera with a rectification rotation and a P with Tx, Ty and skew."""
    base = random_camera(rng, 'plumb_bob')
    p_matrix = np.hstack([base.K, [[-30.0], [4.0], [0.0]]])
    p_matrix[0, 1] = 1.5
    angle = 0.05
    r_matrix = [[math.cos(angle), -math.sin(angle), 0.0],
                [math.sin(angle), math.cos(angle), 0.0], [0.0, 0.0, 1.0]]
    return cam.CameraModel(K=base.K, width=base.width, height=base.height,
                           distortion_model='plumb_bob', D=base.D, R=r_matrix, P=p_matrix)


def _cases():
    rng = np.random.default_rng(41)
    cases = []
    for model in MODELS:
        cases.append((f'{model} skewed', random_camera(rng, model), False))
        cases.append((f'{model} plain', random_camera(rng, model, skew=False), False))
    rational = random_camera(rng, 'rational_polynomial')
    cases.append(('rectified', _rectified_camera(rng), True))
    cases.append(('rational rectified', rational, True))
    return cases


CASES = _cases()


def _points(rng, count):
    """Camera-frame points with some behind the camera, on the image plane and far off."""
    points = random_camera_points(rng, count, spread=0.8)
    points[::5, 2] *= -1.0
    points[1::7, 2] = 0.0
    return points


def _assert_same(first, second):
    for a, b in zip(first, second):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))


@pytest.mark.parametrize('name, camera, rectified', CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize('posed', [False, True])
def test_projection_floats_equal_array_rows(name, camera, rectified, posed):
    rng = np.random.default_rng(5)
    pose = cam.extrinsics_from_camera_pose(random_pose(rng)) if posed else None
    projection = cam.PointProjection(camera, pose, rectified)
    points = _points(rng, LARGE)
    uv, depth, in_front, in_image = projection.project(points)
    for count in (1, 3, cam.FLOAT_ITEMS):
        u, v, z, front, image = projection.project_floats(
            [tuple(p) for p in points[:count].tolist()])
        _assert_same((u, v, z, front, image),
                     (uv[:count, 0], uv[:count, 1], depth[:count], in_front[:count],
                      in_image[:count]))
        assert all(type(value) is float for value in u + v + z)
        assert all(type(flag) is bool for flag in front + image)
        # The array API's small batches (float path) give the same rows.
        _assert_same(projection.project(points[:count]),
                     (uv[:count], depth[:count], in_front[:count], in_image[:count]))
    single = cam.project_points(camera, points[0], pose, rectified)
    _assert_same(single, (uv[0], depth[0], in_front[0], in_image[0]))
    assert type(single[1]) is float and type(single[2]) is bool


@pytest.mark.parametrize('bad, message', [
    ((0.1, math.nan, 1.0), r'^item 1: points is not finite'),
    ((0.1, 0.2, 2e12), r'^item 1: points'),
])
def test_projection_floats_raise_the_array_errors(bad, message):
    camera = cam.camera_from_intrinsics(500.0, 500.0, 320.0, 240.0, 640, 480)
    projection = cam.PointProjection(camera)
    points = [(0.0, 0.0, 1.0), bad, (0.0, 0.0, 2.0)]
    with pytest.raises(InputError, match=message) as floats:
        projection.project_floats(points)
    with pytest.raises(InputError) as arrays:
        projection.project(np.array(points + [(0.0, 0.0, 1.0)] * LARGE))
    assert str(floats.value) == str(arrays.value)
    with pytest.raises(InputError, match=r'^points'):
        projection.project_floats([(0.0, 0.0)])


def test_zero_rational_denominator_takes_the_array_path():
    # 1 + k4 r2 = 0 at r2 = 1: the float path would divide by zero; rows give inf or NaN.
    camera = cam.camera_from_intrinsics(500.0, 500.0, 320.0, 240.0, 640, 480,
                                        distortion_model='rational_polynomial',
                                        d=[0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0])
    projection = cam.PointProjection(camera)
    u, v, depth, in_front, in_image = projection.project_floats([(1.0, 0.0, 1.0)])
    uv, *_ = projection.project(np.array([[1.0, 0.0, 1.0]] * LARGE))
    np.testing.assert_array_equal([u[0], v[0]], uv[0])
    assert in_front == [True] and in_image == [False]


def test_projection_is_project_points():
    rng = np.random.default_rng(8)
    camera = random_camera(rng, 'plumb_bob')
    pose = cam.extrinsics_from_camera_pose(random_pose(rng))
    points = _points(rng, 40)
    _assert_same(cam.PointProjection(camera, pose).project(points),
                 cam.project_points(camera, points, T_camera_world=pose))
    with pytest.raises(InputError, match='^T_camera_world'):
        cam.PointProjection(camera, np.zeros((4, 4)))


def _pixels(rng, count):
    return np.column_stack([rng.uniform(-50.0, 690.0, count), rng.uniform(-50.0, 530.0, count)])


@pytest.mark.parametrize('name, camera, rectified', CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize('posed', [False, True])
@pytest.mark.parametrize('depth_type', [None, 'z', 'range'])
def test_backprojection_floats_equal_array_rows(name, camera, rectified, posed, depth_type):
    rng = np.random.default_rng(6)
    pose = random_pose(rng) if posed else None
    backprojection = cam.PixelBackprojection(camera, pose, rectified)
    pixels = _pixels(rng, LARGE)
    depth = None if depth_type is None else rng.uniform(0.5, 5.0, LARGE)
    kind = depth_type or 'z'
    points, converged = backprojection.backproject(pixels, depth=depth, depth_type=kind)
    for count in (1, 3, cam.FLOAT_ITEMS):
        floats, flags = backprojection.backproject_floats(
            pixels[:count, 0].tolist(), pixels[:count, 1].tolist(),
            None if depth is None else depth[:count].tolist(), kind)
        np.testing.assert_array_equal(np.array(floats).reshape(-1, 3), points[:count])
        assert flags == converged[:count].tolist()
        assert all(type(value) is float for point in floats for value in point)
    reference = cam.backproject_pixels(camera, pixels, depth=depth, depth_type=kind,
                                       T_world_camera=pose, rectified=rectified)
    np.testing.assert_array_equal(reference[0], points)


@pytest.mark.parametrize('u, depth, message', [
    (math.inf, None, r'^item 1: uv is not finite'),
    (2e7, None, r'^item 1: uv'),
    (10.0, [1.0, -2.0], r'^item 1: depth must be positive'),
    (10.0, [1.0, math.nan], r'^item 1: depth'),
])
def test_backprojection_floats_raise_the_array_errors(u, depth, message):
    camera = cam.camera_from_intrinsics(500.0, 500.0, 320.0, 240.0, 640, 480)
    backprojection = cam.PixelBackprojection(camera)
    with pytest.raises(InputError, match=message) as floats:
        backprojection.backproject_floats([1.0, u], [2.0, 3.0], depth)
    with pytest.raises(InputError) as arrays:
        backprojection.backproject(np.array([[1.0, 2.0], [u, 3.0]]),
                                   depth=None if depth is None else np.array(depth))
    assert str(floats.value) == str(arrays.value)
    with pytest.raises(InputError, match='^depth_type'):
        backprojection.backproject_floats([1.0], [2.0], depth_type='norm')
    with pytest.raises(InputError, match='^uv'):
        backprojection.backproject_floats([1.0], [2.0, 3.0])
