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
One point or pixel gives its batch row, bit for bit, and a bad one raises the batch's error.

``project_points`` and ``backproject_pixels`` (and the ``PointProjection`` and
``PixelBackprojection`` they build) take one item as a batch of one: every value of a single
call, and of every small batch, must be the row of the whole batch, and every error of a
single item the batch's message without its ``item K: `` prefix. The batches are longer than
one block of the projection loop, so rows on both sides of a block boundary are compared.
"""

import math

from camera_samples import MODELS, random_camera, random_camera_points, random_pose
import numpy as np
from pose_tools.core import camera as cam
from pose_tools.core import InputError
import pytest

#: More than one block of the projection loop (16,384 points).
LARGE = 20000
#: The items compared one by one: the first few, both sides of the block boundary, the last.
ITEMS = (0, 1, 2, 3, 4, 5, 6, 7, 16383, 16384, LARGE - 1)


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
    if count > 16384:
        points[16384, 2] = -1.0   # behind, first of the second block
    return points


def _assert_row(single, whole, index):
    """Assert that a single call's results are row index of the batch's, bit for bit."""
    assert len(single) == len(whole)
    for part, rows in zip(single, whole):
        got, expected = np.asarray(part), rows[index]
        assert got.dtype == expected.dtype and got.shape == expected.shape
        assert got.tobytes() == expected.tobytes(), f'item {index}: {got!r} != {expected!r}'


@pytest.mark.parametrize('name, camera, rectified', CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize('posed', [False, True])
def test_one_point_is_its_batch_row(name, camera, rectified, posed):
    rng = np.random.default_rng(5)
    pose = cam.extrinsics_from_camera_pose(random_pose(rng)) if posed else None
    points = _points(rng, LARGE)
    whole = cam.project_points(camera, points, pose, rectified)
    projection = cam.PointProjection(camera, pose, rectified)
    for index in ITEMS:
        for form in (points[index], points[index].tolist(), tuple(points[index].tolist())):
            single = cam.project_points(camera, form, pose, rectified)
            assert type(single[1]) is float and type(single[2]) is bool
            assert type(single[3]) is bool
            _assert_row(single, whole, index)
        _assert_row(projection.project(points[index]), whole, index)
    for start, stop in ((0, 3), (16380, 16390)):
        part = projection.project(points[start:stop])
        for offset in range(stop - start):
            _assert_row(tuple(p[offset] for p in part), whole, start + offset)


@pytest.mark.parametrize('bad, message', [
    ((0.1, math.nan, 1.0), 'points is not finite'),
    ((0.1, 0.2, 2e12), 'points'),
    ((-math.inf, 0.2, 1.0), 'points is not finite'),
])
def test_one_bad_point_raises_the_batch_error(bad, message):
    camera = cam.camera_from_intrinsics(500.0, 500.0, 320.0, 240.0, 640, 480)
    points = np.array([(0.0, 0.0, 1.0)] * LARGE)
    for index in (1, 16384):
        spoiled = points.copy()
        spoiled[index] = bad
        with pytest.raises(InputError) as batch:
            cam.project_points(camera, spoiled)
        assert str(batch.value).startswith(f'item {index}: {message}')
        assert (batch.value.field, batch.value.index) == ('points', index)
        with pytest.raises(InputError) as single:
            cam.project_points(camera, list(bad))
        assert str(single.value) == str(batch.value)[len(f'item {index}: '):]
        assert single.value.index is None
    with pytest.raises(InputError, match=r'^points: expected shape \(3,\)'):
        cam.project_points(camera, [(0.0, 0.0)])


def test_zero_rational_denominator_is_its_batch_row():
    # 1 + k4 r2 = 0 at r2 = 1: the rational term divides by zero (inf or NaN, no warning).
    camera = cam.camera_from_intrinsics(500.0, 500.0, 320.0, 240.0, 640, 480,
                                        distortion_model='rational_polynomial',
                                        d=[0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0])
    whole = cam.project_points(camera, np.array([[1.0, 0.0, 1.0]] * 40))
    single = cam.project_points(camera, (1.0, 0.0, 1.0))
    _assert_row(single, whole, 0)
    assert not np.isfinite(single[0][0]) and single[2] and not single[3]


def test_projection_is_project_points():
    rng = np.random.default_rng(8)
    camera = random_camera(rng, 'plumb_bob')
    pose = cam.extrinsics_from_camera_pose(random_pose(rng))
    points = _points(rng, 40)
    projection = cam.PointProjection(camera, pose)
    for first, second in zip(projection.project(points),
                             cam.project_points(camera, points, T_camera_world=pose)):
        np.testing.assert_array_equal(first, second)
    assert not hasattr(projection, 'project_floats')
    with pytest.raises(InputError, match='^T_camera_world'):
        cam.PointProjection(camera, np.zeros((4, 4)))


def _pixels(rng, count):
    return np.column_stack([rng.uniform(-50.0, 690.0, count), rng.uniform(-50.0, 530.0, count)])


@pytest.mark.parametrize('name, camera, rectified', CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize('posed', [False, True])
@pytest.mark.parametrize('depth_type', [None, 'z', 'range'])
def test_one_pixel_is_its_batch_row(name, camera, rectified, posed, depth_type):
    rng = np.random.default_rng(6)
    pose = random_pose(rng) if posed else None
    count = 200
    pixels = _pixels(rng, count)
    depth = None if depth_type is None else rng.uniform(0.5, 5.0, count)
    kind = depth_type or 'z'
    whole = cam.backproject_pixels(camera, pixels, depth=depth, depth_type=kind,
                                   T_world_camera=pose, rectified=rectified)
    backprojection = cam.PixelBackprojection(camera, pose, rectified)
    for index in (0, 1, 2, 3, 99, count - 1):
        one = None if depth is None else depth[index]
        for form in (pixels[index], pixels[index].tolist()):
            single = cam.backproject_pixels(camera, form, depth=one, depth_type=kind,
                                            T_world_camera=pose, rectified=rectified)
            assert type(single[1]) is bool
            _assert_row(single, whole, index)
        _assert_row(backprojection.backproject(pixels[index], depth=one, depth_type=kind),
                    whole, index)
    part = backprojection.backproject(pixels[:3], None if depth is None else depth[:3], kind)
    for offset in range(3):
        _assert_row(tuple(p[offset] for p in part), whole, offset)


@pytest.mark.parametrize('u, depth, message', [
    (math.inf, None, 'uv is not finite'),
    (2e7, None, 'uv'),
    (10.0, [1.0, -2.0], 'depth must be positive'),
    (10.0, [1.0, math.nan], 'depth'),
])
def test_one_bad_pixel_raises_the_batch_error(u, depth, message):
    camera = cam.camera_from_intrinsics(500.0, 500.0, 320.0, 240.0, 640, 480)
    with pytest.raises(InputError) as batch:
        cam.backproject_pixels(camera, np.array([[1.0, 2.0], [u, 3.0]]),
                               depth=None if depth is None else np.array(depth))
    assert str(batch.value).startswith(f'item 1: {message}')
    with pytest.raises(InputError) as single:
        cam.backproject_pixels(camera, [u, 3.0], depth=None if depth is None else depth[1])
    assert str(single.value) == str(batch.value)[len('item 1: '):]
    backprojection = cam.PixelBackprojection(camera)
    assert not hasattr(backprojection, 'backproject_floats')
    with pytest.raises(InputError, match='^depth_type'):
        backprojection.backproject([1.0, 2.0], depth_type='norm')
    with pytest.raises(InputError, match=r'^uv: expected shape \(2,\)'):
        backprojection.backproject([1.0, 2.0, 3.0])
