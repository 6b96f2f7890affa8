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
dh_pose_publisher: quaternions of base_transform and tool_transform, end to end.

The node's chain takes them through the core's one quaternion conversion: tiny and huge
quaternions are rescaled (accepted), zero and non-finite ones are refused naming the
parameter; compute_fk shows which chain is live.
"""

import math

import numpy as np
from pose_tools import core
from pose_tools_interfaces.srv import ComputeForwardKinematics
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from ros_harness import serving

IDENTITY = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
Q = [0.3, -0.5, 0.7]    # three_link preset: joint1 ... joint3
SERVICES = ((ComputeForwardKinematics, 'compute_fk'),
            (SetParameters, 'dh_pose_publisher/set_parameters'))


@pytest.fixture(scope='module')
def ros(domain_id):
    with serving(domain_id, 'dh_pose_publisher', SERVICES) as node_and_client:
        yield node_and_client


def set_parameter(ros, name, value):
    node, client = ros
    kind = ParameterType.PARAMETER_STRING if isinstance(value, str) else \
        ParameterType.PARAMETER_DOUBLE_ARRAY
    parameter = Parameter(name=name, value=ParameterValue(
        type=kind, **({'string_value': value} if isinstance(value, str) else
                      {'double_array_value': [float(v) for v in value]})))
    result = client.call(SetParameters, node.name('dh_pose_publisher/set_parameters'),
                         SetParameters.Request(parameters=[parameter]))
    return result.results[0]


def fk_matrix(ros):
    node, client = ros
    request = ComputeForwardKinematics.Request()
    request.joint_state.name = ['joint1', 'joint2', 'joint3']
    request.joint_state.position = Q
    response = client.call(ComputeForwardKinematics, node.name('compute_fk'), request)
    assert response.success, response.message
    return np.reshape(response.matrix, (4, 4))


@pytest.mark.parametrize('field', ['base_transform', 'tool_transform'])
@pytest.mark.parametrize('quaternion', [[0.0, 0.0, 0.0, 1e-13], [0.0, 0.0, 0.0, 1e-170],
                                        [0.0, 0.0, 0.0, 1e200], [1e-170, 0.0, 0.0, 1e-170]])
def test_tiny_and_huge_quaternions_are_accepted(ros, field, quaternion):
    pose7 = [0.05, -0.1, 0.2] + quaternion
    try:
        result = set_parameter(ros, field, pose7)
        assert result.successful, result.reason
        expected = core.forward_kinematics(core.chain_from_preset('three_link', **{field: pose7}),
                                           Q)
        np.testing.assert_allclose(fk_matrix(ros), expected, rtol=0, atol=1e-12)
        if quaternion[0] == 0.0:   # the identity rotation, only translated
            plain = core.forward_kinematics(core.chain_from_preset('three_link'), Q)
            shift = np.eye(4)
            shift[:3, 3] = pose7[:3]
            expected = shift @ plain if field == 'base_transform' else plain @ shift
            np.testing.assert_allclose(fk_matrix(ros), expected, rtol=0, atol=1e-12)
    finally:
        assert set_parameter(ros, field, IDENTITY).successful


@pytest.mark.parametrize('field', ['base_transform', 'tool_transform'])
@pytest.mark.parametrize('pose7, problem', [
    ([0.0] * 7, 'the quaternion [qx, qy, qz, qw] is zero'),
    ([0.0] * 6 + [math.nan], 'the quaternion [qx, qy, qz, qw] is not finite'),
    ([0.0] * 3 + [math.inf, 0.0, 0.0, 1.0], 'the quaternion [qx, qy, qz, qw] is not finite'),
    ([0.0, math.nan, 0.0, 0.0, 0.0, 0.0, 1.0], 'the translation [x, y, z] is not finite'),
])
def test_zero_and_non_finite_quaternions_are_refused(ros, field, pose7, problem):
    before = fk_matrix(ros)
    result = set_parameter(ros, field, pose7)
    assert not result.successful
    assert result.reason.startswith(f'{field}: {problem}'), result.reason
    np.testing.assert_array_equal(fk_matrix(ros), before)


def test_core_field_names_become_parameter_names(ros):
    result = set_parameter(ros, 'dh_convention', 'craig')
    assert not result.successful
    assert result.reason.startswith("dh_convention: unknown DH convention 'craig'"), \
        result.reason
    result = set_parameter(ros, 'alpha', [0.0, 0.0])
    assert not result.successful
    assert result.reason.startswith('alpha: has 2 values but a has 3'), result.reason
