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
Tests of pose_tools.core.kinematics.presets: the preset files and ROS-style parameter dicts.

The presets are checked against the published tables, and the parameters (pose7 base and
tool transforms of any quaternion scale, overrides, defaults) against what they must build.
"""

import math
import re

from kinematics_samples import HALF_PI, L1, L2, L3, PANDA, PI, trans, UR5E
import numpy as np
from pose_tools.core import (InputError, kinematics as kin, matrix_from_quaternion,
                             transform_from_quaternion)
import pytest
from scipy.spatial.transform import Rotation


# -- presets against independent values ------------------------------------------------------

def test_preset_names_and_default():
    assert kin.preset_names() == ['panda', 'three_link', 'ur5e']
    assert kin.DEFAULT_DH_PRESET == 'three_link'
    assert kin.chain_from_preset().joint_names == ('joint1', 'joint2', 'joint3')


def test_preset_files_cite_their_source():
    for name in kin.preset_names():
        text = (kin.presets.PRESET_DIR / f'{name}.yaml').read_text(encoding='utf-8')
        comments = '\n'.join(line for line in text.splitlines() if line.startswith('#'))
        assert 'Source' in comments, name


def test_ur5e_preset_matches_the_published_table():
    params = kin.load_preset('ur5e')
    assert params['dh_convention'] == 'standard'
    for key in ('a', 'd', 'alpha'):
        np.testing.assert_allclose(params[key], UR5E[key], rtol=0, atol=1e-15)
    assert params['theta'] == [0.0] * 6
    assert params['joint_names'] == ['shoulder_pan_joint', 'shoulder_lift_joint', 'elbow_joint',
                                     'wrist_1_joint', 'wrist_2_joint', 'wrist_3_joint']
    chain = kin.chain_from_preset('ur5e')
    # ur_description joint_limits.yaml: +-2 pi, the elbow +-pi.
    limits = np.array([2 * PI, 2 * PI, PI, 2 * PI, 2 * PI, 2 * PI])
    np.testing.assert_array_equal(chain.upper_limits, limits)
    np.testing.assert_array_equal(chain.lower_limits, -limits)
    np.testing.assert_array_equal(chain.base_transform, np.eye(4))
    np.testing.assert_array_equal(chain.tool_transform, np.eye(4))


def test_panda_preset_matches_the_published_table():
    params = kin.load_preset('panda')
    assert params['dh_convention'] == 'modified'
    for key in ('a', 'd', 'alpha'):
        np.testing.assert_allclose(params[key], PANDA[key], rtol=0, atol=1e-15)
    assert params['joint_types'] == ['revolute'] * 7 + ['fixed']
    assert params['joint_names'] == [f'panda_joint{i}' for i in range(1, 8)]
    chain = kin.chain_from_preset('panda')
    assert (chain.n_links, chain.n_joints) == (8, 7)
    # Franka documentation, "Limits for Panda".
    np.testing.assert_array_equal(
        chain.lower_limits, [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973])
    np.testing.assert_array_equal(
        chain.upper_limits, [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])


def test_three_link_preset_is_the_errata_table():
    params = kin.load_preset('three_link')
    assert params['a'] == [0.0, L2, L3]       # ERRATA 5: a2 = l2, a3 = l3
    assert params['d'] == [L1, 0.0, 0.0]
    assert params['alpha'] == [HALF_PI, 0.0, 0.0]
    assert params['joint_types'] == ['revolute'] * 3
    chain = kin.chain_from_preset('three_link')
    assert np.isinf(chain.upper_limits).all() and np.isinf(chain.lower_limits).all()


# -- parameters --------------------------------------------------------------------------------

def test_chain_from_parameters_pose7_transforms():
    params = kin.load_preset('three_link')
    quat = [0.1, -0.4, 0.3, 0.8]
    params['base_transform'] = [0.5, -0.2, 0.1] + [2 * v for v in quat]   # normalized
    params['tool_transform'] = [0.0, 0.0, 0.15, 0.0, 0.0, 0.0, 1.0]
    chain = kin.chain_from_parameters(params)
    base = np.eye(4)
    base[:3, :3] = Rotation.from_quat(quat).as_matrix()     # scipy: scalar last (x, y, z, w)
    base[:3, 3] = (0.5, -0.2, 0.1)
    np.testing.assert_allclose(chain.base_transform, base, atol=1e-15)
    np.testing.assert_allclose(chain.tool_transform, trans(z=0.15), atol=1e-15)
    q = [0.3, -0.2, 0.9]
    plain = kin.chain_from_preset('three_link')
    np.testing.assert_allclose(chain.forward_kinematics(q),
                               base @ plain.forward_kinematics(q) @ trans(z=0.15), atol=1e-12)


def test_chain_from_preset_overrides():
    chain = kin.chain_from_preset('ur5e', tool_transform=[0, 0, 0.1, 0, 0, 0, 1],
                                  lower_limits=[], upper_limits=[])
    T0 = kin.chain_from_preset('ur5e').forward_kinematics(np.zeros(6))
    T = chain.forward_kinematics(np.zeros(6))
    np.testing.assert_allclose(T[:3, 3], T0[:3, 3] + 0.1 * T0[:3, 2], atol=1e-12)
    assert not chain.out_of_limits([100.0] * 6).any()
    assert chain.joint_names[0] == 'shoulder_pan_joint'


def test_parameter_defaults():
    chain = kin.chain_from_parameters({'a': [1.0], 'alpha': [0.0], 'd': [0.0], 'theta': [0.0],
                                       'joint_types': ['revolute'], 'joint_names': [],
                                       'base_transform': [], 'lower_limits': []})
    assert chain.convention == 'standard' and chain.joint_names == ('joint1',)
    np.testing.assert_array_equal(chain.base_transform, np.eye(4))
    np.testing.assert_allclose(chain.forward_kinematics([HALF_PI])[:3, 3], [0, 1, 0],
                               atol=1e-15)


def test_load_preset_returns_a_fresh_dict():
    first = kin.load_preset('panda')
    first['a'][0] = 99.0
    first['joint_names'].append('extra')
    again = kin.load_preset('panda')
    assert again['a'][0] == 0.0 and len(again['joint_names']) == 7
    assert all(isinstance(v, float) for key in ('a', 'alpha', 'd', 'theta', 'lower_limits')
               for v in again[key])


@pytest.mark.parametrize('change, match', [
    ({'base_transform': [0.0] * 7}, r'^base_transform: the quaternion .* is zero'),
    ({'tool_transform': [0.0, 0.0, 1.0]}, r'^tool_transform: expected 7 values'),
    ({'tool_transform': [0, 0, 0, 0, 0, 0, math.nan]},
     r'^tool_transform: the quaternion \[qx, qy, qz, qw\] is not finite'),
    ({'lower_limit': [0.0]}, r'^parameters: unknown DH parameter\(s\) lower_limit \(expected '),
    ({'dh_convention': 'craig'}, r"^convention: unknown DH convention 'craig'"),
])
def test_invalid_parameters(change, match):
    params = dict(kin.load_preset('three_link'), **change)
    with pytest.raises(InputError, match=match) as info:
        kin.chain_from_parameters(params)
    assert info.value.field == re.match(r'\^(\w+)', match).group(1)


def test_missing_parameters_and_non_mappings():
    params = kin.load_preset('three_link')
    del params['theta'], params['d']
    with pytest.raises(ValueError, match=r'^parameters: missing DH parameter\(s\) d, theta'):
        kin.chain_from_parameters(params)
    with pytest.raises(ValueError, match=r'^parameters: expected a mapping'):
        kin.chain_from_parameters([('a', [1.0])])


def test_unknown_preset_lists_the_available_ones():
    match = r"^name: unknown preset 'ur10' \(available: panda, three_link, ur5e\)"
    with pytest.raises(ValueError, match=match):
        kin.load_preset('ur10')
    with pytest.raises(ValueError, match=match):
        kin.chain_from_preset('ur10')
    with pytest.raises(ValueError, match=r'unknown preset \'../ur5e\''):
        kin.chain_from_preset('../ur5e')


def test_parameter_dicts_are_not_modified():
    params = kin.load_preset('ur5e')
    params['base_transform'] = [0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0]
    snapshot = {key: list(value) if isinstance(value, list) else value
                for key, value in params.items()}
    kin.chain_from_parameters(params)
    kin.chain_from_preset('ur5e', **{'tool_transform': params['base_transform']})
    assert params == snapshot


# -- quaternions of base_transform and tool_transform (the core's one conversion) ---------------

@pytest.mark.parametrize('field', ['base_transform', 'tool_transform'])
@pytest.mark.parametrize('quaternion', [[0.0, 0.0, 0.0, 1e-13], [0.0, 0.0, 0.0, 1e-170],
                                        [0.0, 0.0, 0.0, 1e200], [0.0, 0.0, -1e-300, 0.0]])
def test_tiny_and_huge_quaternions_are_rescaled(field, quaternion):
    chain = kin.chain_from_preset('three_link', **{field: [0.1, -0.2, 0.3] + quaternion})
    T = getattr(chain, field)
    np.testing.assert_array_equal(T, transform_from_quaternion(quaternion, [0.1, -0.2, 0.3]))
    expected = np.eye(3) if quaternion[2] == 0.0 else np.diag([-1.0, -1.0, 1.0])
    np.testing.assert_allclose(T[:3, :3], expected, rtol=0, atol=1e-15)
    np.testing.assert_allclose(T[:3, :3], matrix_from_quaternion(quaternion), rtol=0, atol=1e-15)
    if quaternion[2] == 0.0:
        np.testing.assert_array_equal(T[:3, :3], matrix_from_quaternion(quaternion))
    np.testing.assert_array_equal(T[3], [0.0, 0.0, 0.0, 1.0])
    assert np.isfinite(chain.forward_kinematics([0.2, 0.4, -0.6])).all()


@pytest.mark.parametrize('field', ['base_transform', 'tool_transform'])
def test_tiny_quaternions_keep_their_rotation(field):
    tiny = [1e-170, 0.0, 0.0, 1e-170]   # 90 degrees about x
    chain = kin.chain_from_preset('three_link', **{field: [0.0] * 3 + tiny})
    np.testing.assert_array_equal(getattr(chain, field)[:3, :3], matrix_from_quaternion(tiny))
    np.testing.assert_allclose(getattr(chain, field)[:3, :3],
                               Rotation.from_quat([1.0, 0.0, 0.0, 1.0]).as_matrix(), atol=1e-15)


@pytest.mark.parametrize('field', ['base_transform', 'tool_transform'])
@pytest.mark.parametrize('pose7, problem', [
    ([0.0] * 7, r'the quaternion \[qx, qy, qz, qw\] is zero'),
    ([1.0, 2.0, 3.0, 0.0, 0.0, 0.0, -0.0], r'the quaternion \[qx, qy, qz, qw\] is zero'),
    ([0.0] * 6 + [math.nan], r'the quaternion \[qx, qy, qz, qw\] is not finite'),
    ([0.0] * 3 + [math.inf, 0.0, 0.0, 1.0], r'the quaternion \[qx, qy, qz, qw\] is not finite'),
    ([0.0] * 3 + [1e200, 1e200, 1e200, 1e308], r'the quaternion \[qx, qy, qz, qw\]'),
    ([math.nan, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], r'the translation \[x, y, z\] is not finite'),
])
def test_zero_and_non_finite_pose7_are_rejected_with_the_field(field, pose7, problem):
    finite = all(math.isfinite(v) for v in pose7)
    if finite and max(pose7) == 1e308:   # finite but huge: rescaled, accepted
        chain = kin.chain_from_preset('three_link', **{field: pose7})
        np.testing.assert_array_equal(getattr(chain, field)[:3, :3],
                                      matrix_from_quaternion(pose7[3:]))
        return
    with pytest.raises(InputError, match=f'^{field}: {problem}') as info:
        kin.chain_from_preset('three_link', **{field: pose7})
    assert info.value.field == field and info.value.index is None
