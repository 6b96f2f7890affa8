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
One behaviour for tiny, huge, zero and non-finite quaternions through rotation_converter.

The core rescales a quaternion whose squared norm could under- or overflow, so tiny and huge
ones are their rotation; a zero or non-finite one is refused, naming the request field.
"""

import math

from geometry_msgs.msg import Quaternion, Transform, Vector3
import numpy as np
from pose_tools import core
from pose_tools_interfaces.srv import ComposeTransforms, ConvertRotation
import pytest
from ros_harness import serving

REQ = ConvertRotation.Request
SCALES = (1e-170, 1e-13, 1.0, 1e200)
Q_90_Z = (0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5))
SERVICES = ((ConvertRotation, 'convert_rotation'), (ComposeTransforms, 'compose_transforms'))


@pytest.fixture(scope='module')
def ros(domain_id):
    with serving(domain_id, 'rotation_converter', SERVICES) as node_and_client:
        yield node_and_client


def quaternion(values):
    return Quaternion(x=values[0], y=values[1], z=values[2], w=values[3])


def call_convert(ros, quaternions):
    node, client = ros
    request = REQ(input_type=REQ.QUATERNION, quaternions=[quaternion(q) for q in quaternions])
    return client.call(ConvertRotation, node.name('convert_rotation'), request)


def call_compose(ros, rotations):
    node, client = ros
    transforms = [Transform(translation=Vector3(x=1.0), rotation=quaternion(q))
                  for q in rotations]
    return client.call(ComposeTransforms, node.name('compose_transforms'),
                       ComposeTransforms.Request(transforms=transforms))


@pytest.mark.parametrize('scale', SCALES)
def test_scaled_quaternions_are_their_rotation(ros, scale):
    scaled = [c * scale for c in Q_90_Z]
    response = call_convert(ros, [scaled, [0.0, 0.0, 0.0, scale]])
    assert response.success, response.message
    expected = np.concatenate([core.matrix_from_quaternion(Q_90_Z).ravel(), np.eye(3).ravel()])
    np.testing.assert_array_equal(np.array(response.matrices),
                                  np.concatenate([core.matrix_from_quaternion(scaled).ravel(),
                                                  core.matrix_from_quaternion(
                                                      [0.0, 0.0, 0.0, scale]).ravel()]))
    np.testing.assert_allclose(response.matrices, expected, atol=1e-15)
    composed = call_compose(ros, [scaled])
    assert composed.success, composed.message
    np.testing.assert_allclose(np.array(composed.matrix).reshape(4, 4),
                               core.transform_from_quaternion(Q_90_Z, [1.0, 0.0, 0.0]),
                               atol=1e-15)


@pytest.mark.parametrize('bad, problem', [
    ((0.0, 0.0, 0.0, 0.0), 'is zero'),
    ((0.0, math.nan, 0.0, 1.0), 'is not finite'),
    ((0.0, 0.0, math.inf, 1.0), 'is not finite'),
])
def test_zero_and_non_finite_quaternions_are_refused_naming_the_field(ros, bad, problem):
    response = call_convert(ros, [Q_90_Z, bad])
    assert not response.success
    assert response.message.startswith(f'item 1: quaternions {problem}'), response.message
    composed = call_compose(ros, [Q_90_Z, bad])
    assert not composed.success
    assert composed.message.startswith(f'item 1: transforms[1].rotation {problem}'), \
        composed.message
    assert call_convert(ros, [Q_90_Z]).success  # the node keeps serving
