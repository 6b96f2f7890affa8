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
camera_projector names the parameter or request field of every error the core reports.

The core's InputError carries its field (``D``, ``K``, ``uv``, ...); the node maps it to the
name the caller used (``distortion_coefficients``, ``camera_info: k``, ``(u, v)``, ...).
"""

import math
import re

from camera_node import call, camera_projector, set_parameters
from geometry_msgs.msg import Point
import numpy as np
from pose_tools_interfaces.srv import BackprojectPixels, GetCameraModel, ProjectPoints
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from sensor_msgs.msg import CameraInfo

K_DEFAULT = [525.0, 0.0, 319.5, 0.0, 525.0, 239.5, 0.0, 0.0, 1.0]


@pytest.fixture(scope='module')
def ros(domain_id):
    with camera_projector(domain_id) as node_and_client:
        yield node_and_client


def camera_info(k=K_DEFAULT, d=(0.0,) * 5, model='plumb_bob', r=None, roi_width=0):
    msg = CameraInfo(width=640, height=480, distortion_model=model)
    msg.k = [float(v) for v in k]
    msg.d = [float(v) for v in d]
    msg.r = [float(v) for v in (np.eye(3).ravel() if r is None else r)]
    msg.p = [0.0] * 12
    msg.roi.width, msg.roi.height = roi_width, 10 if roi_width else 0
    return msg


def parameter(name, value):
    if isinstance(value, str):
        return Parameter(name=name, value=ParameterValue(type=ParameterType.PARAMETER_STRING,
                                                         string_value=value))
    return Parameter(name=name, value=ParameterValue(
        type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=list(value)))


@pytest.mark.parametrize('name, value, needle', [
    ('distortion_coefficients', [0.1, 0.2, 0.3],
     r"^distortion_coefficients: distortion_model 'plumb_bob' needs 5 coefficients"),
    ('distortion_coefficients', [0.1, math.nan, 0.0, 0.0, 0.0],
     r'^distortion_coefficients is not finite \(\[0.1, nan, 0, 0, 0\]\)'),
    ('distortion_model', 'fisheye_v9', "^distortion_model: unknown model 'fisheye_v9'"),
    ('camera_frame', '', '^camera_frame: must not be empty'),
])
def test_bad_parameter_reason_names_the_parameter(ros, name, value, needle):
    result, = set_parameters(ros, parameter(name, value))
    assert not result.successful
    assert re.search(needle, result.reason), result.reason
    model = call(ros, GetCameraModel, 'get_camera_model')
    assert model.success and list(model.k) == K_DEFAULT and list(model.d) == [0.0] * 5


@pytest.mark.parametrize('info, needle', [
    (camera_info(k=[0.0] * 9), r'^camera_info: k is all zero \(an uncalibrated camera\)'),
    (camera_info(k=[-1.0, 0, 0, 0, 1, 0, 0, 0, 1]), '^camera_info: k: fx must be positive'),
    (camera_info(d=[0.1, 0.2]), "^camera_info: d: distortion_model 'plumb_bob' needs 5"),
    (camera_info(model='fisheye_v9'), '^camera_info: distortion_model: unknown model'),
    (camera_info(r=np.diag([1.0, 1.0, -1.0]).ravel()), '^camera_info: r is a reflection'),
    (camera_info(roi_width=700), '^camera_info: roi: .*does not fit'),
])
def test_bad_camera_info_request_names_the_message_field(ros, info, needle):
    for srv_type, name, fields in (
            (ProjectPoints, 'project_points', {'points': [Point(x=0.0, y=0.0, z=1.0)]}),
            (BackprojectPixels, 'backproject_pixels', {'u': [1.0], 'v': [2.0]}),
            (GetCameraModel, 'get_camera_model', {})):
        response = call(ros, srv_type, name, use_camera_info=True, camera_info=info, **fields)
        assert not response.success
        assert re.search(needle, response.message), response.message


@pytest.mark.parametrize('srv_type, name, fields, needle', [
    (ProjectPoints, 'project_points',
     {'points': [Point(x=0.0, y=0.0, z=1.0), Point(x=math.nan, y=0.0, z=1.0)]},
     r'^item 1: points is not finite \(\[nan, 0, 1\]\)'),
    (ProjectPoints, 'project_points', {'points': [], 'points_frame': 'map'},
     "^points_frame: unknown value 'map'"),
    (BackprojectPixels, 'backproject_pixels', {'u': [1.0, math.inf], 'v': [1.0, 2.0]},
     r'^item 1: \(u, v\) is not finite \(\[inf, 2\]\)'),
    (BackprojectPixels, 'backproject_pixels', {'u': [1.0, 2.0], 'v': [1.0]},
     '^u has 2 values but v has 1'),
    (BackprojectPixels, 'backproject_pixels', {'u': [1.0, 2.0], 'v': [1.0, 2.0],
                                               'depth': [1.0, -2.0]},
     '^item 1: depth must be positive, got -2'),
    (BackprojectPixels, 'backproject_pixels', {'u': [1.0], 'v': [1.0], 'depth': [math.nan]},
     r'^depth is not finite \(\[nan\]\)'),
    (BackprojectPixels, 'backproject_pixels', {'u': [1.0], 'v': [1.0], 'depth_type': 'disp'},
     "^depth_type: unknown value 'disp'"),
    (GetCameraModel, 'get_camera_model', {'pixel_pitch_y': math.nan}, '^pixel_pitch_y: must'),
])
def test_bad_request_message_names_the_field(ros, srv_type, name, fields, needle):
    response = call(ros, srv_type, name, **fields)
    assert not response.success
    assert re.search(needle, response.message), response.message
