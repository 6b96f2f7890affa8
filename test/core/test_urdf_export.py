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
Tests of urdf_from_chain: the written URDF, read back, is the chain it was written from.

Read back by parse_urdf (and by pinocchio, as a check that urdfdom accepts the text), the
chain from the base link to the tip link has the variables of the original and the same
pose at every frame of ``chain.frames`` and at the end effector, to 1e-12.
"""

import math

from hypothesis import given, settings, strategies as st
import numpy as np
from pose_tools.core import InputError, kinematics as kin
from pose_tools.core.kinematics import Chain, ChainJoint, DHChain
from pose_tools.core.kinematics.urdf import parse_urdf
from pose_tools.core.kinematics.urdf_export import rpy_from_matrix, urdf_from_chain
from pose_tools.core.kinematics.urdf_read import rpy_matrix
from pose_tools.core.ranges import MAX_JOINT_ANGLE, MAX_LENGTH
import pytest
from scipy.spatial.transform import Rotation
from urdf_samples import read, Reference

TOL = 1e-12
HALF_PI = math.pi / 2


def node_names(chain, base='base_link', prefix='link', tip='tool0'):
    """Return the frame_names the node passes: base_frame, <prefix>1..n, end_effector_frame."""
    chain = getattr(chain, 'chain', chain)
    return {'base': base, 'frames': [f'{prefix}{i + 1}' for i in range(len(chain.frames))],
            'tip': tip}


def limits_as_written(chain):
    """Return the limits a URDF holds: infinite ones as +-MAX_LENGTH / +-MAX_JOINT_ANGLE."""
    out = []
    for j in range(chain.n_joints):
        low, high = chain.lower_limits[j], chain.upper_limits[j]
        if not chain.prismatic[j] and low == -math.inf and high == math.inf:
            out.append((low, high))
            continue
        bound = MAX_LENGTH if chain.prismatic[j] else MAX_JOINT_ANGLE
        out.append((max(low, -bound), min(high, bound)))
    return out


def assert_round_trip(chain, names=None, configurations=5, seed=0, pinocchio=True):
    """Write chain, read it back; assert variables, limits and every frame agree."""
    inner = getattr(chain, 'chain', chain)
    names = names or {'base': inner.base_frame, 'frames': list(inner.frame_names[:-1]),
                      'tip': inner.tip_frame}
    text = urdf_from_chain(chain, 'round_trip', names)
    model = parse_urdf(text)
    back = model.chain(names['base'], names['tip'])
    assert back.joint_names == inner.joint_names
    assert list(zip(back.lower_limits, back.upper_limits)) == limits_as_written(inner)
    assert back.prismatic.tolist() == inner.prismatic.tolist()
    reference = Reference(text) if pinocchio else None
    rng = np.random.default_rng(seed)
    for _ in range(configurations):
        q = rng.uniform(-3.0, 3.0, inner.n_joints)
        frames = inner.link_transforms(q)
        found = dict(zip(back.frame_names, back.link_transforms(q)))
        for name, T in zip(names['frames'] + [names['tip']], frames):
            np.testing.assert_allclose(found[name], T, rtol=0, atol=TOL, err_msg=name)
        np.testing.assert_allclose(back.forward_kinematics(q), chain.forward_kinematics(q),
                                   rtol=0, atol=TOL)
        if reference is not None:
            values = dict(zip(inner.joint_names, q))
            for j in model.joints:
                if j.mimic is not None:
                    values[j.name] = j.mimic[1] * values[j.mimic[0]] + j.mimic[2]
            placed = reference.placements(values, names['frames'] + [names['tip']])
            for name, T in zip(names['frames'] + [names['tip']], frames):
                np.testing.assert_allclose(placed[name], T, rtol=0, atol=TOL, err_msg=name)
    return text, model


@pytest.mark.parametrize('preset', ['ur5e', 'panda', 'three_link'])
def test_presets_round_trip(preset):
    dh = kin.chain_from_preset(preset)
    text, model = assert_round_trip(dh, node_names(dh))
    assert model.name == 'round_trip' and model.root == 'base_link'
    assert model.movable_joint_names == dh.joint_names


def test_the_layout_of_a_standard_dh_chain():
    dh = kin.chain_from_preset('three_link')   # standard DH: frames before the motions
    text, model = assert_round_trip(dh, node_names(dh))
    assert model.links == ('base_link', 'base_link_motion', 'link1', 'link1_motion', 'link2',
                           'link2_motion', 'link3', 'tool0')
    assert [(j.name, j.type, j.parent, j.child) for j in model.joints] == [
        ('joint1', 'continuous', 'base_link', 'base_link_motion'),
        ('joint2_origin', 'fixed', 'base_link_motion', 'link1'),
        ('joint2', 'continuous', 'link1', 'link1_motion'),
        ('joint3_origin', 'fixed', 'link1_motion', 'link2'),
        ('joint3', 'continuous', 'link2', 'link2_motion'),
        ('last_link', 'fixed', 'link2_motion', 'link3'),
        ('tool0_joint', 'fixed', 'link3', 'tool0')]
    np.testing.assert_array_equal(model.joint('joint2').origin, np.eye(4))
    assert '<cylinder radius="0.008" length="0.4"/>' in text
    assert text.count('<sphere radius="0.02"/>') == len(model.links)


ANGLES = st.one_of(st.sampled_from([0.0, HALF_PI, -HALF_PI, math.pi]),
                   st.floats(-math.pi, math.pi))
LENGTHS = st.one_of(st.just(0.0), st.floats(-1.0, 1.0, allow_subnormal=False))


@st.composite
def rigid(draw):
    if draw(st.booleans()):
        return None
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(draw(st.lists(st.floats(-3, 3), min_size=3,
                                                   max_size=3))).as_matrix()
    T[:3, 3] = draw(st.lists(st.floats(-1, 1), min_size=3, max_size=3))
    return T


@st.composite
def dh_chains(draw):
    n = draw(st.integers(1, 7))
    table = {key: draw(st.lists(ANGLES if key in ('alpha', 'theta') else LENGTHS,
                                min_size=n, max_size=n)) for key in ('a', 'alpha', 'd', 'theta')}
    types = draw(st.lists(st.sampled_from(['revolute', 'prismatic', 'fixed']), min_size=n,
                          max_size=n).filter(lambda t: t.count('fixed') < len(t)))
    m = n - types.count('fixed')
    limits = st.one_of(st.just(None), st.lists(st.sampled_from([0.5, 2.0, math.inf]),
                                               min_size=m, max_size=m))
    lower, upper = draw(limits), draw(limits)
    return DHChain(**table, joint_types=types, convention=draw(st.sampled_from(['standard',
                                                                               'modified'])),
                   base_transform=draw(rigid()), tool_transform=draw(rigid()),
                   lower_limits=None if lower is None else [-v for v in lower],
                   upper_limits=upper)


@settings(max_examples=40, deadline=None, database=None, derandomize=True)
@given(dh=dh_chains(), node=st.booleans())
def test_random_dh_tables_round_trip(dh, node):
    assert_round_trip(dh, node_names(dh) if node else None, configurations=3)


def test_a_chain_of_a_urdf_round_trips_with_its_mimic_finger():
    model = parse_urdf(read('panda.urdf'))
    chain = model.chain('panda_link0', 'panda_rightfinger')
    text, back = assert_round_trip(chain)
    assert back.links == ('panda_link0',) + chain.frame_names[:-1]   # the tip is the last
    # The finger (mimic 1, 0 of panda_finger_joint1) is written under its variable's name.
    finger = back.parent_joint('panda_rightfinger')
    assert (finger.name, finger.mimic, finger.axis) == ('panda_finger_joint1', None,
                                                        (0.0, -1.0, 0.0))


@pytest.mark.parametrize('name, base, tip', [
    ('pr2.urdf', 'torso_lift_link', 'l_gripper_r_parallel_link'),
    ('pr2.urdf', 'base_footprint', 'r_gripper_tool_frame'),
    ('kinova.urdf', 'base', 'j2s6s200_link_finger_tip_1'),
    ('ur5_robot.urdf', 'world', 'tool0'),
])
def test_chains_of_the_vendored_urdfs_round_trip(name, base, tip):
    assert_round_trip(parse_urdf(read(name)).chain(base, tip))


def general_chain():
    """Return a chain with what DH and URDF chains lack: odd multipliers, both frames."""
    rng = np.random.default_rng(5)

    def origin():
        T = np.eye(4)
        T[:3, :3] = Rotation.random(random_state=rng).as_matrix()
        T[:3, 3] = rng.uniform(-0.5, 0.5, 3)
        return T

    joints = [
        ChainJoint('a', 'revolute', origin(), (0.0, 0.6, 0.8), 0, 2.0, 0.3),    # no +-1: virtual
        ChainJoint('b', 'revolute', origin(), (1.0, 0.0, 0.0), 1, -1.0, 0.7),   # leader of 1
        ChainJoint('c', 'prismatic', origin(), (0.0, 0.0, -1.0), 2, 1.0, -0.1, 'c_link'),
        ChainJoint('f', 'fixed', origin(), child='f_link'),
        ChainJoint('d', 'revolute', origin(), (0.0, 1.0, 0.0), 1, 0.5, -0.2),   # mimic of 1
        ChainJoint('e', 'revolute', origin(), (0.0, 0.0, 1.0), 0, 0.0, 0.4),    # constant
    ]
    frames = [(0, False), (0, True), (1, True), (3, False), (3, True), (4, False), (5, True)]
    return Chain(joints, ['v0', 'v1', 'v2'], [-1.0, -2.0, -0.5], [1.0, math.inf, 0.5],
                 origin(), origin(), frames, base_frame='root', tip_frame='end')


def test_a_general_chain_round_trips():
    chain = general_chain()
    text, model = assert_round_trip(chain, node_names(chain), configurations=8)
    kinds = {j.name: (j.type, j.mimic) for j in model.joints}
    assert kinds['v0'] == ('revolute', None) and model.joint('v0').parent == 'base_link'
    assert model.joint('v0').child == 'v0_virtual'
    assert kinds['a'] == ('revolute', ('v0', 2.0, 0.3))
    assert kinds['v1'] == ('revolute', None)          # b, written under its variable's name
    assert model.joint('v1').axis == (-1.0, 0.0, 0.0)
    assert kinds['d'] == ('revolute', ('v1', 0.5, -0.2))
    assert kinds['e'] == ('revolute', ('v0', 0.0, 0.4))
    assert kinds['v2'] == ('prismatic', None)
    assert (model.joint('v1').lower, model.joint('v1').upper) == (-2.0, MAX_JOINT_ANGLE)
    assert model.movable_joint_names == ('v0', 'v1', 'v2')


def test_unlimited_joints():
    dh = DHChain(a=[0.1, 0.2], alpha=[0, 0], d=[0, 0], theta=[0, 0],
                 joint_types=['revolute', 'prismatic'], convention='modified')
    text, model = assert_round_trip(dh)
    assert model.joint('joint1').type == 'continuous'
    assert (model.joint('joint2').lower, model.joint('joint2').upper) == (-MAX_LENGTH,
                                                                          MAX_LENGTH)
    assert text.count('effort="0" velocity="0"') == 2


def test_names_are_escaped():
    dh = kin.chain_from_preset('three_link')
    names = node_names(dh, base='b&"<', prefix="l'", tip='t>')
    text, model = assert_round_trip(dh, names, configurations=1, pinocchio=False)
    assert model.root == 'b&"<' and 't>' in model.links
    assert parse_urdf(urdf_from_chain(dh, 'a "robot" & co')).name == 'a "robot" & co'


@pytest.mark.parametrize('frame_names, message', [
    ({'tips': 'x'}, "frame_names: expected a dict with the keys 'base', 'frames' and 'tip'"),
    (['base'], "frame_names: expected a dict with the keys 'base', 'frames' and 'tip'"),
    ({'frames': ['a', 'b']}, "frame_names['frames']: expected 3 names (one per frame of the "
     'chain), got 2'),
    ({'base': ''}, "frame_names: link names must be non-empty strings, got ''"),
    ({'frames': ['a', 'b', 7]}, 'frame_names: link names must be non-empty strings, got 7'),
    ({'frames': ['a', 'b', 'a']}, "frame_names: the link name 'a' is used twice"),
    ({'tip': 'base'}, "frame_names: the link name 'base' is used twice"),
])
def test_frame_names_are_checked(frame_names, message):
    with pytest.raises(InputError) as err:
        urdf_from_chain(kin.chain_from_preset('three_link'), frame_names=frame_names)
    assert err.value.field == 'frame_names' and str(err.value).startswith(message)


def test_other_arguments_are_checked():
    with pytest.raises(InputError, match=r'^chain: expected a Chain or a DHChain, got str$'):
        urdf_from_chain('ur5e')
    with pytest.raises(InputError, match=r"^robot_name: expected a non-empty string, got ''"):
        urdf_from_chain(kin.chain_from_preset('ur5e'), '')


def test_rpy_from_matrix_gives_the_rotation_back_also_at_gimbal_lock():
    rng = np.random.default_rng(1)
    rotations = list(Rotation.random(200, random_state=rng).as_matrix())
    for pitch in (HALF_PI, -HALF_PI):
        for delta in (0.0, 1e-9, -1e-7, 1e-12):
            for _ in range(20):
                roll, yaw = rng.uniform(-math.pi, math.pi, 2)
                rotations.append(rpy_matrix(roll, pitch + delta, yaw))
    for R in rotations:
        roll, pitch, yaw = rpy_from_matrix(R)
        assert abs(pitch) <= HALF_PI
        np.testing.assert_allclose(rpy_matrix(roll, pitch, yaw), R, rtol=0, atol=2e-15)
    assert rpy_from_matrix(np.eye(3)) == (0.0, 0.0, 0.0)
    np.testing.assert_allclose(rpy_from_matrix(rpy_matrix(0.1, -0.2, 0.3)), (0.1, -0.2, 0.3),
                               rtol=0, atol=1e-15)
