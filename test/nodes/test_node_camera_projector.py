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
End-to-end tests of camera_projector: a real node process, a CameraInfo publisher process.

The node runs config/camera.yaml: 640 x 480, fx = fy = 525, optical frame at (2, 0, 0.5) in
base_link looking along -x (image up = +z).
"""

import json
import math
import re

from camera_node import call, camera_projector
import cv2
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Point, Pose, Quaternion
import numpy as np
from pose_tools_interfaces.srv import BackprojectPixels, GetCameraModel, ProjectPoints
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from ros_harness import NodeProcess, ScriptProcess
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import CameraInfo
from std_msgs.msg import String

K_DEFAULT = np.array([[525.0, 0.0, 319.5], [0.0, 525.0, 239.5], [0.0, 0.0, 1.0]])
# Optical frame in the world: columns x = +y_world, y = -z_world, z = -x_world.
R_WORLD_CAMERA = np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
T_WORLD_CAMERA = np.eye(4)
T_WORLD_CAMERA[:3, :3] = R_WORLD_CAMERA
T_WORLD_CAMERA[:3, 3] = [2.0, 0.0, 0.5]


@pytest.fixture(scope='module')
def ros(domain_id):
    with camera_projector(domain_id) as node_and_client:
        yield node_and_client


def points_msg(points):
    return [Point(x=float(p[0]), y=float(p[1]), z=float(p[2])) for p in points]


def camera_info(k, d=(), model='plumb_bob', width=640, height=480, p=None):
    msg = CameraInfo(width=width, height=height, distortion_model=model)
    msg.k = [float(v) for v in np.ravel(k)]
    msg.d = [float(v) for v in d]
    msg.r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    msg.p = [float(v) for v in (np.ravel(p) if p is not None else
                                np.hstack([np.reshape(k, (3, 3)), np.zeros((3, 1))]).ravel())]
    return msg


def opencv_pixels(points_world, K, d, T_world_camera):
    T_camera_world = np.linalg.inv(T_world_camera)
    rvec, _ = cv2.Rodrigues(T_camera_world[:3, :3])
    pixels, _ = cv2.projectPoints(np.asarray(points_world, float).reshape(-1, 1, 3), rvec,
                                  T_camera_world[:3, 3], np.asarray(K, float),
                                  np.asarray(d, float))
    return pixels.reshape(-1, 2)


def test_project_world_points_matches_opencv(ros):
    rng = np.random.default_rng(1)
    points = np.column_stack([rng.uniform(-0.5, 1.0, 20), rng.uniform(-0.8, 0.8, 20),
                              rng.uniform(0.0, 1.0, 20)])
    response = call(ros, ProjectPoints, 'project_points', points=points_msg(points))
    assert response.success, response.message
    expected = opencv_pixels(points, K_DEFAULT, np.zeros(5), T_WORLD_CAMERA)
    np.testing.assert_allclose(np.column_stack([response.u, response.v]), expected, atol=1e-9)
    np.testing.assert_allclose(response.depth, 2.0 - points[:, 0], atol=1e-12)
    assert all(response.in_front)
    inside = (expected[:, 0] >= 0) & (expected[:, 0] < 640) & (expected[:, 1] >= 0) & \
        (expected[:, 1] < 480)
    assert list(response.in_image) == inside.tolist()
    # A point on the optical axis lands on the principal point.
    axis = call(ros, ProjectPoints, 'project_points', points=points_msg([[1.0, 0.0, 0.5]]))
    np.testing.assert_allclose([axis.u[0], axis.v[0]], [319.5, 239.5], atol=1e-12)


def test_camera_frame_points_behind_and_edges(ros):
    # u = fx X / Z + cx: u = 639.5 is inside (< 640), u = 640 outside; Z <= 0 is behind.
    points = [[(639.5 - 319.5) / 525.0, 0.0, 1.0], [(640.0 - 319.5) / 525.0, 0.0, 1.0],
              [0.0, 0.0, 0.0], [0.1, 0.2, -1.0], [-319.5 / 525.0, -239.5 / 525.0, 1.0]]
    response = call(ros, ProjectPoints, 'project_points', points=points_msg(points),
                    points_frame='camera')
    assert response.success, response.message
    np.testing.assert_allclose(response.u[0], 639.5, atol=1e-12)
    assert list(response.in_image) == [True, False, False, False, True]
    assert list(response.in_front) == [True, True, False, False, True]
    assert math.isnan(response.u[2]) and math.isnan(response.v[3])
    np.testing.assert_allclose([response.u[4], response.v[4]], [0.0, 0.0], atol=1e-12)
    assert '2 behind' in response.message


def test_overrides_with_distortion_match_opencv(ros):
    K = np.array([[600.0, 0.0, 330.0], [0.0, 610.0, 250.0], [0.0, 0.0, 1.0]])
    d = [-0.25, 0.08, 0.001, -0.0005, -0.01]
    pose_matrix = np.eye(4)
    pose_matrix[:3, :3] = Rotation.from_euler('xyz', [0.1, -0.2, 0.3]).as_matrix()
    pose_matrix[:3, 3] = [0.2, -0.1, -1.5]
    q = Rotation.from_matrix(pose_matrix[:3, :3]).as_quat()
    pose = Pose(position=Point(x=0.2, y=-0.1, z=-1.5),
                orientation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]))
    rng = np.random.default_rng(2)
    points = rng.uniform(-0.4, 0.4, (15, 3))
    response = call(ros, ProjectPoints, 'project_points', points=points_msg(points),
                    use_camera_info=True, camera_info=camera_info(K, d),
                    use_camera_pose=True, camera_pose=pose)
    assert response.success, response.message
    expected = opencv_pixels(points, K, d, pose_matrix)
    np.testing.assert_allclose(np.column_stack([response.u, response.v]), expected, atol=1e-8)
    # Back-projection with the same overrides returns the world points.
    depth = response.depth
    back = call(ros, BackprojectPixels, 'backproject_pixels', u=response.u, v=response.v,
                depth=depth, output_frame='world', use_camera_info=True,
                camera_info=camera_info(K, d), use_camera_pose=True, camera_pose=pose)
    assert back.success, back.message
    np.testing.assert_allclose([[p.x, p.y, p.z] for p in back.points], points, atol=1e-8)
    assert all(back.converged)


def test_backproject_rays_range_and_undistort_reference(ros):
    u, v = [319.5, 100.0, 600.0], [239.5, 50.0, 400.0]
    rays = call(ros, BackprojectPixels, 'backproject_pixels', u=u, v=v)
    assert rays.success, rays.message
    vectors = np.array([[p.x, p.y, p.z] for p in rays.points])
    np.testing.assert_allclose(np.linalg.norm(vectors, axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(vectors[0], [0.0, 0.0, 1.0], atol=1e-12)
    normalized = (np.column_stack([u, v]) - [319.5, 239.5]) / 525.0
    reference = np.column_stack([normalized, np.ones(3)])
    np.testing.assert_allclose(vectors, reference / np.linalg.norm(reference, axis=1)[:, None],
                               atol=1e-12)
    ranged = call(ros, BackprojectPixels, 'backproject_pixels', u=u, v=v, depth=[2.0] * 3,
                  depth_type='range')
    np.testing.assert_allclose([math.dist((0, 0, 0), (p.x, p.y, p.z)) for p in ranged.points],
                               [2.0] * 3, atol=1e-12)
    world_rays = call(ros, BackprojectPixels, 'backproject_pixels', u=u, v=v,
                      output_frame='world')
    np.testing.assert_allclose([[p.x, p.y, p.z] for p in world_rays.points],
                               vectors @ R_WORLD_CAMERA.T, atol=1e-12)
    # Distorted undistortion against cv2.undistortPoints.
    K = np.array([[500.0, 0.0, 320.0], [0.0, 500.0, 240.0], [0.0, 0.0, 1.0]])
    d = [-0.3, 0.1, 0.0005, 0.0002, 0.0]
    pixels = np.array([[10.0, 20.0], [320.0, 240.0], [630.0, 470.0], [200.0, 400.0]])
    reference = cv2.undistortPoints(pixels.reshape(-1, 1, 2), K, np.array(d),
                                    criteria=(cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS,
                                              200, 1e-14)).reshape(-1, 2)
    response = call(ros, BackprojectPixels, 'backproject_pixels', u=pixels[:, 0].tolist(),
                    v=pixels[:, 1].tolist(), depth=[1.0] * 4, use_camera_info=True,
                    camera_info=camera_info(K, d))
    assert response.success, response.message
    np.testing.assert_allclose([[p.x, p.y] for p in response.points], reference, atol=1e-8)


def test_camera_model_properties(ros):
    response = call(ros, GetCameraModel, 'get_camera_model', pixel_pitch_x=0.0014,
                    pixel_pitch_y=0.0)
    assert response.success, response.message
    np.testing.assert_allclose(response.k, K_DEFAULT.ravel())
    assert (response.width, response.height) == (640, 480)
    # Edges as calibrationMatrixValues: atan(cx / fx) + atan((width - cx) / fx).
    fov_x = math.atan(319.5 / 525.0) + math.atan((640 - 319.5) / 525.0)
    fov_y = math.atan(239.5 / 525.0) + math.atan((480 - 239.5) / 525.0)
    np.testing.assert_allclose([response.fov_x, response.fov_y], [fov_x, fov_y], rtol=1e-12)
    np.testing.assert_allclose(response.ifov_x, 2 * math.atan(0.5 / 525.0), rtol=1e-12)
    np.testing.assert_allclose(response.ifov_x_approximate, fov_x / 640, rtol=1e-12)
    np.testing.assert_allclose(response.focal_length_mm_x, 525.0 * 0.0014, rtol=1e-12)
    assert response.focal_length_mm_y == 0.0
    np.testing.assert_allclose(np.reshape(response.world_to_camera, (4, 4)),
                               np.linalg.inv(T_WORLD_CAMERA), atol=1e-12)
    assert response.distortion_model == 'plumb_bob'
    np.testing.assert_allclose(response.d, [0.0] * 5)
    # opencv's calibrationMatrixValues agrees on the field of view (degrees).
    fovx_cv, fovy_cv, *_ = cv2.calibrationMatrixValues(K_DEFAULT, (640, 480), 0.0, 0.0)
    np.testing.assert_allclose([math.degrees(response.fov_x), math.degrees(response.fov_y)],
                               [fovx_cv, fovy_cv], rtol=1e-9)


@pytest.mark.parametrize('srv_type, name, fields, needle', [
    (ProjectPoints, 'project_points', {'points': points_msg([[0, 0, 1], [math.nan, 0, 1]])},
     'item 1: .*not finite'),
    (ProjectPoints, 'project_points', {'points': points_msg([[0, 0, 1]]),
                                       'points_frame': 'map'}, "points_frame: unknown .*'map'"),
    (ProjectPoints, 'project_points', {'points': points_msg([[0, 0, 1]]),
                                       'use_camera_info': True,
                                       'camera_info': camera_info(np.zeros(9))},
     'camera_info: .*uncalibrated'),
    (ProjectPoints, 'project_points', {'points': points_msg([[0, 0, 1]]),
                                       'use_camera_info': True,
                                       'camera_info': camera_info(K_DEFAULT, [0.1, 0.2])},
     'camera_info: .*5'),
    (ProjectPoints, 'project_points', {'points': points_msg([[0, 0, 1]]),
                                       'use_camera_pose': True, 'camera_pose': Pose(
                                           orientation=Quaternion(x=0.0, y=0.0, z=0.0,
                                                                  w=0.0))},
     'camera_pose: .*zero'),
    (BackprojectPixels, 'backproject_pixels', {'u': [1.0, 2.0], 'v': [1.0]},
     'u has 2 values but v has 1'),
    (BackprojectPixels, 'backproject_pixels', {'u': [1.0], 'v': [1.0], 'depth': [1.0, 2.0]},
     'depth has 2 values for 1 pixels'),
    (BackprojectPixels, 'backproject_pixels', {'u': [1.0], 'v': [1.0], 'depth': [-1.0]},
     'depth'),
    (BackprojectPixels, 'backproject_pixels', {'u': [1.0], 'v': [1.0], 'depth_type': 'disparity'},
     'depth_type'),
    (BackprojectPixels, 'backproject_pixels', {'u': [math.inf], 'v': [1.0]}, 'not finite'),
    (GetCameraModel, 'get_camera_model', {'pixel_pitch_x': -1.0}, 'pixel_pitch_x'),
])
def test_bad_requests_are_answered(ros, srv_type, name, fields, needle):
    response = call(ros, srv_type, name, **fields)
    assert not response.success
    assert re.search(needle, response.message), response.message
    assert call(ros, ProjectPoints, 'project_points', points=points_msg([[1, 0, 0.5]])).success


def test_camera_info_from_another_process_changes_answers(ros, tmp_path):
    node, client = ros
    K = [[800.0, 0.0, 400.0], [0.0, 800.0, 300.0], [0.0, 0.0, 1.0]]
    info = camera_info(K, width=800, height=600)
    bad = camera_info(np.zeros(9))
    try:
        for fields, seconds in ((bad, 1.5), (info, 1.5)):
            plan = tmp_path / 'info.json'
            plan.write_text(json.dumps({
                'k': list(fields.k), 'd': list(fields.d), 'r': list(fields.r),
                'p': list(fields.p), 'distortion_model': fields.distortion_model,
                'width': fields.width, 'height': fields.height}))
            publisher = ScriptProcess('publish_camera_info.py', client.context.get_domain_id(),
                                      [plan, node.name('camera_info'), seconds])
            assert publisher.finish() == 0, publisher.log()
            model = call(ros, GetCameraModel, 'get_camera_model')
            if fields is bad:
                # The invalid message is dropped: the answers still use the parameters.
                np.testing.assert_allclose(model.k, K_DEFAULT.ravel())
                assert 'dropped camera_info' in node.log()
            else:
                np.testing.assert_allclose(model.k, np.ravel(K))
                assert (model.width, model.height) == (800, 600)
                axis = call(ros, ProjectPoints, 'project_points',
                            points=points_msg([[1.0, 0.0, 0.5]]))
                np.testing.assert_allclose([axis.u[0], axis.v[0]], [400.0, 300.0], atol=1e-12)
    finally:
        restore = SetParameters.Request(parameters=[Parameter(
            name='fx', value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                            double_value=525.0))])
        client.call(SetParameters, node.name('camera_projector/set_parameters'), restore)


def _double_array(name, values):
    return Parameter(name=name, value=ParameterValue(
        type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=list(values)))


def test_bad_runtime_parameters_rejected(ros):
    node, client = ros
    set_name = node.name('camera_projector/set_parameters')
    client.wait_for_service(SetParameters, set_name)
    for parameter, needle in (
            (_double_array('distortion_coefficients', [0.1, 0.2, 0.3]), r'5|coefficient'),
            (_double_array('camera_pose', [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]), 'camera_pose'),
            (Parameter(name='fx', value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                       double_value=-5.0)), 'fx|range|bound')):
        result = client.call(SetParameters, set_name,
                             SetParameters.Request(parameters=[parameter]))
        assert not result.results[0].successful
        assert re.search(needle, result.results[0].reason), result.results[0].reason
    model = call(ros, GetCameraModel, 'get_camera_model')
    np.testing.assert_allclose(model.k, K_DEFAULT.ravel())
    result = client.call(SetParameters, set_name, SetParameters.Request(
        parameters=[_double_array('distortion_coefficients', [0.1, 0.0, 0.0, 0.0, 0.0])]))
    assert result.results[0].successful, result.results[0].reason
    assert list(call(ros, GetCameraModel, 'get_camera_model').d) == [0.1, 0.0, 0.0, 0.0, 0.0]
    client.call(SetParameters, set_name, SetParameters.Request(
        parameters=[_double_array('distortion_coefficients', [0.0] * 5)]))


def test_bad_parameter_file_fails_start_up(domain_id, tmp_path):
    params = tmp_path / 'bad_camera.yaml'
    params.write_text('/**:\n  ros__parameters:\n    distortion_model: fisheye_v9\n')
    node = NodeProcess('camera_projector', domain_id, ros_args=['--params-file', str(params)])
    code = node.wait(timeout=20)
    log = node.log()
    node.stop()
    assert code not in (None, 0), log
    assert 'fisheye_v9' in log and 'Traceback' not in log, log


def test_parameter_changes_reach_the_kept_projections(ros):
    """The node keeps a projection per frame and mode; a parameter change must replace it."""
    node, client = ros
    set_name = node.name('camera_projector/set_parameters')
    client.wait_for_service(SetParameters, set_name)
    world_point = [[0.0, 0.1, 0.6]]

    def answers():
        projected = call(ros, ProjectPoints, 'project_points', points=points_msg(world_point))
        back = call(ros, BackprojectPixels, 'backproject_pixels', u=[300.0], v=[200.0],
                    depth=[1.5], output_frame='world')
        assert projected.success and back.success, (projected.message, back.message)
        return [projected.u[0], projected.v[0]], [back.points[0].x, back.points[0].y,
                                                  back.points[0].z]

    def expected(K, T_world_camera):
        camera_point = np.linalg.inv(T_world_camera) @ np.append(world_point[0], 1.0)
        pixel = K @ (camera_point[:3] / camera_point[2])
        ray = np.linalg.inv(K) @ [300.0, 200.0, 1.0]
        back = T_world_camera @ np.append(ray * 1.5, 1.0)
        return pixel[:2], back[:3]

    pixel, back = answers()
    want_pixel, want_back = expected(K_DEFAULT, T_WORLD_CAMERA)
    np.testing.assert_allclose(pixel, want_pixel, atol=1e-9)
    np.testing.assert_allclose(back, want_back, atol=1e-9)
    moved = T_WORLD_CAMERA.copy()
    moved[:3, 3] = [2.5, 0.2, 0.4]
    K = K_DEFAULT.copy()
    K[0, 0] = 600.0
    try:
        results = client.call(SetParameters, set_name, SetParameters.Request(parameters=[
            _double_array('camera_pose', [2.5, 0.2, 0.4, -0.5, -0.5, 0.5, 0.5]),
            Parameter(name='fx', value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                      double_value=600.0))])).results
        assert all(result.successful for result in results), results
        pixel, back = answers()
        want_pixel, want_back = expected(K, moved)
        np.testing.assert_allclose(pixel, want_pixel, atol=1e-9)
        np.testing.assert_allclose(back, want_back, atol=1e-9)
    finally:
        client.call(SetParameters, set_name, SetParameters.Request(parameters=[
            _double_array('camera_pose', [2.0, 0.0, 0.5, -0.5, -0.5, 0.5, 0.5]),
            Parameter(name='fx', value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                      double_value=525.0))]))
    pixel, _ = answers()
    np.testing.assert_allclose(pixel, expected(K_DEFAULT, T_WORLD_CAMERA)[0], atol=1e-9)


def _camera_diagnostics(ros, timeout=5.0):
    """Return the next /diagnostics status of the camera node as a dict."""
    node, client = ros
    seen = []
    sub = client.node.create_subscription(DiagnosticArray, '/diagnostics', seen.append, 10)
    try:
        mine = lambda: [s for m in seen for s in m.status  # noqa: E731
                        if s.name.startswith(node.name('camera_projector:'))]
        assert client.spin_until(lambda: mine(), timeout), 'no diagnostics'
        return {kv.key: kv.value for kv in mine()[-1].values}
    finally:
        client.node.destroy_subscription(sub)


def test_camera_info_publisher_of_another_type_is_reported(ros):
    """The subscription has no QoS-event handlers: the diagnostics find unmatched publishers."""
    node, client = ros
    pub = client.node.create_publisher(String, node.name('camera_info'), 10)
    try:
        def reported():
            values = _camera_diagnostics(ros)
            return values['camera_info_publishers'] == '1' and \
                values['camera_info_matched'] == '0'
        assert client.spin_until(reported, 10.0)
        assert client.spin_until(lambda: 'are not matched: they offer an incompatible QoS or '
                                 'type' in node.log(), 10.0), node.log()
    finally:
        client.node.destroy_publisher(pub)
    good = client.node.create_publisher(CameraInfo, node.name('camera_info'), 10)
    try:
        assert client.spin_until(lambda: _camera_diagnostics(ros)['camera_info_matched'] == '1',
                                 10.0)
    finally:
        client.node.destroy_publisher(good)
