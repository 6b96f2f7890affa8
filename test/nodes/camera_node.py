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

"""A camera_projector process and a client for the camera node tests (test_node_camera_*)."""

import contextlib
import pathlib

from pose_tools_interfaces.srv import (BackprojectPixels, CalibrateHandEye, GetCameraModel,
                                       ProjectPoints)
from rcl_interfaces.srv import SetParameters
from ros_harness import serving

ROOT = pathlib.Path(__file__).resolve().parents[2]
CAMERA_YAML = ROOT / 'config' / 'camera.yaml'
SET_PARAMETERS = 'camera_projector/set_parameters'
SERVICES = ((ProjectPoints, 'project_points'), (BackprojectPixels, 'backproject_pixels'),
            (GetCameraModel, 'get_camera_model'), (CalibrateHandEye, 'calibrate_hand_eye'),
            (SetParameters, SET_PARAMETERS))


@contextlib.contextmanager
def camera_projector(domain_id, params_file=CAMERA_YAML, extra_params_files=()):
    """Yield (node, client) once every service is up; the node must exit cleanly after."""
    files = [params_file, *extra_params_files]
    with serving(domain_id, 'camera_projector', SERVICES,
                 ros_args=[arg for f in files for arg in ('--params-file', str(f))]) \
            as node_and_client:
        yield node_and_client


def call(ros, srv_type, name, **fields):
    """Call the service name of the node with a request built from fields."""
    node, client = ros
    return client.call(srv_type, node.name(name), srv_type.Request(**fields))


def set_parameters(ros, *parameters):
    """Set parameters of the node; return the SetParametersResult of each."""
    node, client = ros
    return client.call(SetParameters, node.name(SET_PARAMETERS),
                       SetParameters.Request(parameters=list(parameters))).results
