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
Tests of pose_tools.core.kinematics.chain: DHChain, its table check and its joint-value check.

The chain refuses a bad table or bad joint values naming the field, copies its inputs, is
frozen, and compiles the table into the links its evaluation walks.
"""

import dataclasses
import math
import re

from kinematics_samples import HALF_PI, random_rigid, textbook_frames
import numpy as np
from pose_tools.core import InputError, kinematics as kin
from pose_tools.core.kinematics import DHChain
import pytest


# -- errors --------------------------------------------------------------------------------------

def test_wrong_joint_count():
    chain = kin.chain_from_preset('ur5e')
    for function in (kin.forward_kinematics, kin.link_transforms, kin.jacobian,
                     kin.out_of_limits):
        with pytest.raises(ValueError, match=r'q: expected 6 joint values .* got 5 values'):
            function(chain, np.zeros(5))
        with pytest.raises(ValueError, match=r'expected 6 joint values .* got 7 values'):
            function(chain, np.zeros((3, 7)))
        with pytest.raises(ValueError, match=r'expected 6 joint values .* got shape \(2, 2, 6\)'):
            function(chain, np.zeros((2, 2, 6)))
        with pytest.raises(ValueError, match=r'got shape \(\)'):
            function(chain, 0.0)


@pytest.mark.parametrize('bad', [math.nan, math.inf, -math.inf])
def test_non_finite_joint_values_name_the_joint(bad):
    chain = kin.chain_from_preset('ur5e')
    q = np.zeros(6)
    q[2] = bad
    for function in (kin.forward_kinematics, kin.link_transforms, kin.jacobian,
                     kin.out_of_limits):
        with pytest.raises(ValueError, match=r'^q\[2\] \(joint elbow_joint\) is not finite'):
            function(chain, q)
        batch = np.zeros((5, 6))
        batch[3, 4] = bad
        with pytest.raises(InputError,
                           match=r'^item 3: q\[4\] \(joint wrist_2_joint\) is not finite') as info:
            function(chain, batch)
        assert (info.value.field, info.value.index) == ('q', 3)


def test_huge_finite_joint_values_are_refused_by_range():
    # Finite, but far outside MAX_LENGTH (issue #11): refused naming the first joint, not
    # reported as non-finite although their sum overflows.
    chain = DHChain([0.0] * 3, [0.0] * 3, [0.0] * 3, [0.0] * 3, ['prismatic'] * 3)
    with pytest.raises(InputError, match=r'^q\[0\] \(joint joint1\) = 1e\+308 is outside'):
        chain.forward_kinematics([1e308, 1e308, -1e308])


def test_bad_joint_value_types():
    chain = kin.chain_from_preset('three_link')
    with pytest.raises(ValueError, match='q: cannot be read as numbers'):
        chain.forward_kinematics(['a', 'b', 'c'])
    with pytest.raises(ValueError, match='q: cannot be read as numbers'):
        chain.forward_kinematics([{}, 1.0, 2.0])
    with pytest.raises(ValueError, match='q: '):
        chain.forward_kinematics(None)


TABLE = {'a': [0.0, 0.4, 0.3], 'alpha': [HALF_PI, 0.0, 0.0], 'd': [0.5, 0.0, 0.0],
         'theta': [0.0, 0.0, 0.0], 'joint_types': ['revolute'] * 3}


@pytest.mark.parametrize('change, match', [
    ({'alpha': [0.0, 0.0]}, r'^alpha: has 2 values but a has 3'),
    ({'d': [0.0] * 4}, r'^d: has 4 values but a has 3'),
    ({'theta': [0.0]}, r'^theta: has 1 values but a has 3'),
    ({'joint_types': ['revolute'] * 2}, r'^joint_types: has 2 values but a has 3'),
    ({'joint_types': ['revolute', 'rotary', 'fixed']},
     r"^joint_types\[1\]: unknown joint type 'rotary' \(expected one of revolute, prismatic"),
    ({'joint_types': 'revolute'}, r'^joint_types: expected a list of strings'),
    ({'joint_types': ['revolute', 1, 'fixed']}, r'^joint_types\[1\]: expected a string'),
    ({'convention': 'craig'},
     r"^convention: unknown DH convention 'craig' \(expected one of standard, modified\)"),
    ({'convention': None}, r'^convention: unknown DH convention None'),
    ({'d': [0.5, math.nan, 0.0]}, r'^d\[1\] is not finite'),
    ({'a': [0.0, 0.4, math.inf]}, r'^a\[2\] is not finite'),
    ({'theta': [[0.0, 0.0, 0.0]]}, r'^theta: expected a 1-D list'),
    ({'alpha': 'abc'}, r'^alpha: expected a list of numbers'),
    ({'a': ['x', 1.0, 2.0]}, r'^a: cannot be read as numbers'),
    ({'a': [], 'alpha': [], 'd': [], 'theta': [], 'joint_types': []},
     r'^a: a chain needs at least one'),
    ({'lower_limits': [0.0, 0.0]}, r'^lower_limits: expected 3 values .* got 2'),
    ({'lower_limits': [0.0, 1.0, 0.0], 'upper_limits': [1.0, 0.5, 1.0]},
     r'^lower_limits\[1\] = 1 is greater than upper_limits\[1\] = 0.5 \(joint joint2\)'),
    ({'upper_limits': [1.0, math.nan, 1.0]}, r'^upper_limits\[1\] is NaN'),
    ({'upper_limits': [1.0, -math.inf, 1.0]}, r'^upper_limits\[1\] is -inf'),
    ({'joint_names': ['a', 'b']}, r'^joint_names: expected 3 names .* got 2'),
    ({'joint_names': ['a', 'b', 'a']}, r"^joint_names\[2\]: duplicate name 'a'"),
    ({'joint_names': ['a', '', 'c']}, r'^joint_names\[1\] is empty'),
    ({'base_transform': np.eye(3)}, r'^base_transform: expected a \(4, 4\)'),
    ({'base_transform': np.diag([1.0, 1.0, -1.0, 1.0])},
     r'^base_transform rotation block is a reflection'),
    ({'tool_transform': np.diag([1.0, 2.0, 1.0, 1.0])},
     r'^tool_transform rotation block is not orthonormal'),
    ({'tool_transform': np.vstack([np.eye(4)[:3], [0, 0, 1, 1]])},
     r'^tool_transform bottom row must be \[0, 0, 0, 1\]'),
    ({'base_transform': np.full((4, 4), math.nan)}, r'^base_transform is not finite'),
])
def test_invalid_chains_name_the_field(change, match):
    with pytest.raises(InputError, match=match) as info:
        DHChain(**dict(TABLE, **change))
    assert info.value.field == re.match(r'\^(\w+)', match).group(1)
    assert info.value.index is None


# -- immutability --------------------------------------------------------------------------------

def test_inputs_are_not_modified():
    rng = np.random.default_rng(4)
    table = {key: rng.uniform(-1, 1, 4) for key in ('a', 'alpha', 'd', 'theta')}
    base, tool = random_rigid(rng), random_rigid(rng)
    limits = (np.full(3, -1.0), np.full(3, 1.0))
    originals = [v.copy() for v in (*table.values(), base, tool, *limits)]
    chain = DHChain(**table, joint_types=['revolute', 'fixed', 'prismatic', 'revolute'],
                    base_transform=base, tool_transform=tool, lower_limits=limits[0],
                    upper_limits=limits[1])
    q, Q = rng.uniform(-1, 1, 3), rng.uniform(-1, 1, (5, 3))
    q0, Q0 = q.copy(), Q.copy()
    for function in (kin.forward_kinematics, kin.link_transforms, kin.jacobian,
                     kin.out_of_limits):
        function(chain, q)
        function(chain, Q)
    np.testing.assert_array_equal(q, q0)
    np.testing.assert_array_equal(Q, Q0)
    for value, original in zip((*table.values(), base, tool, *limits), originals):
        np.testing.assert_array_equal(value, original)
    # The chain holds copies: changing the caller's arrays does not change it.
    T = chain.forward_kinematics(q)
    table['a'][:] = 5.0
    base[:3, 3] = 9.0
    np.testing.assert_array_equal(chain.forward_kinematics(q), T)


def test_chain_is_frozen_and_read_only():
    chain = kin.chain_from_preset('ur5e')
    with pytest.raises(dataclasses.FrozenInstanceError):
        chain.a = np.zeros(6)
    for name in ('a', 'alpha', 'd', 'theta', 'base_transform', 'tool_transform',
                 'lower_limits', 'upper_limits'):
        with pytest.raises(ValueError, match='read-only'):
            getattr(chain, name)[0] = 1.0
    assert chain.joint_types == ('revolute',) * 6


def test_case_and_whitespace_of_names_are_normalized():
    chain = DHChain([0.1], [0.0], [0.0], [0.0], [' Revolute'], convention='Modified')
    assert chain.joint_types == ('revolute',) and chain.convention == 'modified'


def test_all_fixed_chain_has_no_joints():
    chain = DHChain([0.1, 0.2], [0.3, 0.0], [0.0, 0.4], [HALF_PI, 0.0], ['fixed', 'fixed'])
    assert chain.n_joints == 0
    T = chain.forward_kinematics([])
    np.testing.assert_allclose(T, textbook_frames(dict(TABLE, a=[0.1, 0.2], alpha=[0.3, 0.0],
                                                       d=[0.0, 0.4], theta=[HALF_PI, 0.0],
                                                       joint_types=['fixed', 'fixed']),
                                                  [])[-1], atol=1e-15)
    assert chain.jacobian([]).shape == (6, 0)
