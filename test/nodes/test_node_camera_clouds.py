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
End-to-end tests of project_points with a ``sensor_msgs/PointCloud2`` cloud: a real node.

The node runs config/camera.yaml (camera_frame ``camera_optical_frame``, world_frame
``base_link``, the optical frame at (2, 0, 0.5) looking along -x). Every cloud answer is
compared with the ``Point[]`` path's answer on the same points (exactly for FLOAT64 clouds)
and with cv2.projectPoints.
"""

import math
import re

from camera_node import call, camera_projector, set_parameters
from cloud_samples import cloud_msg, layout
import numpy as np
from pose_tools_interfaces.srv import ProjectPoints
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import Header
from test_node_camera_projector import (camera_info, K_DEFAULT, opencv_pixels, points_msg,
                                        T_WORLD_CAMERA)

F32, F64 = PointField.FLOAT32, PointField.FLOAT64
CAMERA_FRAME, WORLD_FRAME = 'camera_optical_frame', 'base_link'
RNG = np.random.default_rng(11)
# World points in front of the camera (x < 2), some outside the image, and camera-frame points
# (one behind the camera).
WORLD_POINTS = np.column_stack([RNG.uniform(-1.0, 1.5, 24), RNG.uniform(-1.5, 1.5, 24),
                                RNG.uniform(-0.5, 1.5, 24)])
CAMERA_POINTS = np.vstack([RNG.uniform(-0.5, 0.5, (23, 3)) + [0.0, 0.0, 2.0],
                           [[0.1, 0.2, -1.0]]])


@pytest.fixture(scope='module')
def ros(domain_id):
    with camera_projector(domain_id) as node_and_client:
        yield node_and_client


def answers(response):
    """Return (u, v, depth, in_front, in_image) as arrays."""
    return (np.array(response.u), np.array(response.v), np.array(response.depth),
            np.array(response.in_front, dtype=bool), np.array(response.in_image, dtype=bool))


def assert_same_answers(cloud_response, points_response):
    assert cloud_response.success, cloud_response.message
    assert points_response.success, points_response.message
    for got, expected in zip(answers(cloud_response), answers(points_response)):
        assert got.shape == expected.shape
        assert np.array_equal(got, expected, equal_nan=True)


def as_read(points, datatype):
    return np.asarray(points, float).astype(np.float32).astype(float) if datatype == F32 \
        else np.asarray(points, float)


@pytest.mark.parametrize('datatype', [F32, F64])
@pytest.mark.parametrize('bigendian', [False, True])
@pytest.mark.parametrize('extra, pad, row_pad, height', [
    (False, 0, 0, 1), (True, 4, 0, 1), (True, 3, 11, 4), (False, 0, 5, 24)])
@pytest.mark.parametrize('frame_id, frame', [('', 'world'), (WORLD_FRAME, 'world'),
                                             (CAMERA_FRAME, 'camera')])
def test_cloud_answers_equal_the_point_path(ros, datatype, bigendian, extra, pad, row_pad,
                                            height, frame_id, frame):
    points = WORLD_POINTS if frame == 'world' else CAMERA_POINTS
    fields, step = layout(datatype, extra, pad)
    cloud = cloud_msg(points, fields, step, height, row_pad, bigendian, frame_id)
    response = call(ros, ProjectPoints, 'project_points', cloud=cloud)
    # The Point[] path on the points as the cloud holds them (float32 widened exactly).
    read = as_read(points, datatype)
    reference = call(ros, ProjectPoints, 'project_points', points=points_msg(read),
                     points_frame=frame)
    assert_same_answers(response, reference)
    width = len(points) // height
    assert response.message.startswith(
        f'projected 24 cloud point(s) ({width} x {height}, frame_id {frame_id!r}) from the '
        f'{frame} frame'), response.message
    # OpenCV's projection of the same points.
    T_world_camera = T_WORLD_CAMERA if frame == 'world' else np.eye(4)
    front = np.array(response.in_front)
    expected = opencv_pixels(read[front], K_DEFAULT, np.zeros(5), T_world_camera)
    np.testing.assert_allclose(np.column_stack([response.u, response.v])[front], expected,
                               atol=1e-9)
    assert front.sum() == (24 if frame == 'world' else 23)


def test_rectified_and_overrides_apply_to_clouds(ros):
    fields, step = layout(F64)
    cloud = cloud_msg(WORLD_POINTS, fields, step, 2, 8, frame_id=WORLD_FRAME)
    K = [[600.0, 0.0, 330.0], [0.0, 610.0, 250.0], [0.0, 0.0, 1.0]]
    info = camera_info(K, [-0.25, 0.08, 0.001, -0.0005, -0.01])
    for extra in ({'rectified': True}, {'use_camera_info': True, 'camera_info': info}):
        response = call(ros, ProjectPoints, 'project_points', cloud=cloud, **extra)
        reference = call(ros, ProjectPoints, 'project_points', points=points_msg(WORLD_POINTS),
                         **extra)
        assert_same_answers(response, reference)
    expected = opencv_pixels(WORLD_POINTS, K, info.d, T_WORLD_CAMERA)
    np.testing.assert_allclose(np.column_stack([response.u, response.v]), expected, atol=1e-8)


def test_nan_points_are_answered_nan_not_in_front(ros):
    # An organized 4 x 6 cloud as a depth camera sends it: holes are NaN (one partly NaN, one
    # infinite), the rest projected as the Point[] path projects them.
    points = CAMERA_POINTS.copy()
    holes = [0, 5, 6, 13, 22]
    points[holes] = math.nan
    points[7, 1] = math.nan
    points[9, 2] = math.inf
    unmeasured = sorted(holes + [7, 9])
    fields, step = layout(F32, True, 4)
    cloud = cloud_msg(points, fields, step, 4, 6, frame_id=CAMERA_FRAME)
    response = call(ros, ProjectPoints, 'project_points', cloud=cloud)
    assert response.success, response.message
    u, v, depth, in_front, in_image = answers(response)
    assert np.isnan(u[unmeasured]).all() and np.isnan(v[unmeasured]).all()
    assert np.isnan(depth[unmeasured]).all()
    assert not in_front[unmeasured].any() and not in_image[unmeasured].any()
    measured = [i for i in range(24) if i not in unmeasured]
    reference = call(ros, ProjectPoints, 'project_points', points_frame='camera',
                     points=points_msg(as_read(points[measured], F32)))
    for got, expected in zip(answers(response), answers(reference)):
        assert np.array_equal(got[measured], expected, equal_nan=True)
    behind = int(np.count_nonzero(~np.array(reference.in_front)))
    assert behind == 1
    assert f'{behind} behind the camera, 7 without a finite position' in response.message
    # A cloud of NaN points only: all answered NaN.
    empty = cloud_msg(np.full((3, 3), math.nan), fields, step, frame_id=CAMERA_FRAME)
    response = call(ros, ProjectPoints, 'project_points', cloud=empty)
    assert response.success, response.message
    assert np.isnan(response.u).all() and not any(response.in_front)
    assert '3 without a finite position' in response.message


def test_points_win_over_a_cloud_and_empty_clouds_are_no_input(ros):
    fields, step = layout(F64)
    cloud = cloud_msg(CAMERA_POINTS, fields, step, frame_id='map')  # the frame is not used
    response = call(ros, ProjectPoints, 'project_points', cloud=cloud,
                    points=points_msg(WORLD_POINTS[:2]))
    reference = call(ros, ProjectPoints, 'project_points', points=points_msg(WORLD_POINTS[:2]))
    assert_same_answers(response, reference)
    assert 'the cloud was ignored (points given)' in response.message
    nothing = call(ros, ProjectPoints, 'project_points', cloud=cloud_msg([], fields, step))
    assert nothing.success and list(nothing.u) == []
    assert nothing.message.startswith('projected 0 point(s)'), nothing.message


def _cloud(**changes):
    fields, step = layout(F32, True)
    msg = cloud_msg(CAMERA_POINTS[:6], fields, step, 2, frame_id=CAMERA_FRAME)
    for name, value in changes.items():
        setattr(msg, name, value)
    return msg


def _without_z():
    msg = _cloud()
    msg.fields = [f for f in msg.fields if f.name != 'z']
    return msg


def _uint8_x():
    msg = _cloud()
    msg.fields[1].datatype = PointField.UINT8
    return msg


def _far_point():
    # Index 4 of the cloud is beyond the 1e12 m range; index 1 before it is NaN.
    points = CAMERA_POINTS[:6].copy()
    points[1] = math.nan
    points[4, 2] = 1e13
    fields, step = layout(F64)
    return cloud_msg(points, fields, step, 3, frame_id=CAMERA_FRAME)


@pytest.mark.parametrize('cloud, needle', [
    (_without_z(), r"^cloud\.fields: no field z \(the cloud has 'intensity', 'x', 'rgb', "
                   r"'y'\); expected x, y and z"),
    (_uint8_x(), r"^cloud\.fields: field 'x' has datatype 2 \(UINT8\); expected FLOAT32"),
    (_cloud(point_step=19), r"^cloud\.point_step: 19 bytes, but field 'y'"),
    (_cloud(row_step=59), r'^cloud\.row_step: 59 bytes is less than width \* point_step'),
    (_cloud(data=b'\0' * 119), r'^cloud\.data: 119 bytes; expected height \* row_step = '
                               r'2 \* 60 = 120'),
    (_cloud(height=3), r'^cloud\.data: 120 bytes; expected height \* row_step = 3 \* 60'),
    (_cloud(header=Header(frame_id='map')),
     r"^cloud\.header\.frame_id: frame 'map' is neither camera_frame 'camera_optical_frame' "
     r"\(camera coordinates\) nor world_frame 'base_link' \(or empty: world coordinates\)"),
    (_far_point(), r'^item 4: cloud.*1e\+?12'),
])
def test_bad_clouds_are_refused_naming_the_field(ros, cloud, needle):
    response = call(ros, ProjectPoints, 'project_points', cloud=cloud)
    assert not response.success
    assert re.search(needle, response.message), response.message
    assert list(response.u) == []
    # The node goes on serving clouds.
    assert call(ros, ProjectPoints, 'project_points', cloud=_cloud()).success


def _max_items(value):
    return Parameter(name='max_items', value=ParameterValue(
        type=ParameterType.PARAMETER_INTEGER, integer_value=value))


def test_cloud_points_count_against_max_items(ros):
    assert set_parameters(ros, _max_items(10))[0].successful
    try:
        fields, step = layout(F32, False)
        at_limit = cloud_msg(CAMERA_POINTS[:10], fields, step, 2, frame_id=CAMERA_FRAME)
        assert call(ros, ProjectPoints, 'project_points', cloud=at_limit).success
        over = cloud_msg(CAMERA_POINTS[:12], fields, step, 3, frame_id=CAMERA_FRAME)
        response = call(ros, ProjectPoints, 'project_points', cloud=over)
        assert not response.success
        assert response.message == ('cloud: 12 points (4 x 3) exceed the limit of 10 items '
                                    '(parameter max_items raises it)'), response.message
        # cloud.data may hold max_items points of up to 256 bytes (padding included).
        fat = PointCloud2(width=1, height=1, point_step=12, row_step=2561,
                          fields=at_limit.fields, data=b'\0' * 2561)
        response = call(ros, ProjectPoints, 'project_points', cloud=fat)
        assert not response.success
        assert re.match(r'cloud\.data: 2561 values .* exceed the limit of 10 items '
                        r'\(parameter max_items raises it\)', response.message), \
            response.message
        fat.row_step = fat.point_step = 2560
        fat.data = b'\0' * 2560
        assert call(ros, ProjectPoints, 'project_points', cloud=fat).success
    finally:
        assert set_parameters(ros, _max_items(100_000))[0].successful
