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
pose_tools' URDF chains and tree against pinocchio's, on the vendored and on random robots.

Link frames, the end effector and the geometric Jacobian of every chain, and the
parent-to-child transforms of the whole tree (robot_state_publisher's TF), agree with
pinocchio's frame placements and frame Jacobians to 1e-12 at random joint values.
"""

import math

from hypothesis import given, settings, strategies as st
import numpy as np
from pose_tools.core.kinematics.urdf import parse_urdf
import pytest
from urdf_samples import (random_values, read, Reference, robot, tree_placements,
                          variable_jacobian)

TOL = 1e-12
CHAINS = [
    ('ur5_robot.urdf', 'base_link', 'tool0'),
    ('ur5_robot.urdf', 'world', 'ee_link'),
    ('panda.urdf', 'panda_link0', 'panda_hand_tcp'),
    ('panda.urdf', 'panda_link0', 'panda_leftfinger'),
    ('panda.urdf', 'panda_link0', 'panda_rightfinger'),     # the mimic finger
    ('panda.urdf', 'panda_link3', 'panda_rightfinger'),
    ('xarm7.urdf', None, None),
    ('kinova.urdf', 'base', 'j2s6s200_end_effector'),
    ('kinova.urdf', 'j2s6s200_link_base', 'j2s6s200_link_finger_tip_1'),
    ('z1.urdf', None, None),
    ('pr2.urdf', 'base_footprint', 'r_gripper_tool_frame'),
    ('pr2.urdf', 'torso_lift_link', 'l_gripper_r_parallel_link'),   # mimic, multiplier -1
    ('pr2.urdf', 'base_footprint', 'l_gripper_l_finger_tip_frame'),
    ('pr2.urdf', 'base_link', 'high_def_optical_frame'),
    ('pr2.urdf', 'base_footprint', 'laser_tilt_link'),
    ('double_pendulum_continuous.urdf', None, None),
    # A tree of 129 joints (101 movable: the hands' fingers mimic), both arms.
    ('tiago_dual.urdf', 'base_footprint', 'hand_left_tool_link'),
    ('tiago_dual.urdf', 'torso_lift_link', 'hand_right_tool_link'),
]
FILES = sorted({name for name, _, _ in CHAINS})
_CACHE = {}


def loaded(name):
    """Return (text, our model, pinocchio reference) of a vendored URDF, read once."""
    if name not in _CACHE:
        text = read(name)
        _CACHE[name] = (text, parse_urdf(text), Reference(text))
    return _CACHE[name]


def check_chain(model, reference, chain, values):
    """Assert the chain's frames, pose and Jacobian equal pinocchio's at the joint values."""
    q = [values[name] for name in chain.joint_names]
    frames = chain.link_transforms(q)
    placed = reference.placements(values, set(chain.frame_names) | {chain.base_frame})
    base_inverse = np.linalg.inv(placed[chain.base_frame])
    assert len(frames) == len(chain.frame_names)
    for name, T in zip(chain.frame_names, frames):
        np.testing.assert_allclose(T, base_inverse @ placed[name], rtol=0, atol=TOL,
                                   err_msg=name)
    # FK folds the fixed joints into the next step (link_transforms stops at each): the same
    # products in another order, within rounding.
    np.testing.assert_allclose(chain.forward_kinematics(q), frames[-1], rtol=0, atol=1e-15)
    np.testing.assert_allclose(chain.jacobian(q),
                               variable_jacobian(reference, model, chain, values), rtol=0,
                               atol=TOL)


@pytest.mark.parametrize('name, base, tip', CHAINS)
def test_vendored_chains_agree_with_pinocchio(name, base, tip):
    _, model, reference = loaded(name)
    chain = model.chain(base, tip)
    assert chain.n_joints > 0
    rng = np.random.default_rng(7)
    for _ in range(8):
        check_chain(model, reference, chain, random_values(model, rng))


def test_the_mimic_finger_is_driven_through_its_mimic():
    _, model, reference = loaded('panda.urdf')
    chain = model.chain('panda_link0', 'panda_rightfinger')
    values = random_values(model, np.random.default_rng(3))
    values['panda_finger_joint1'] = values['panda_finger_joint2'] = 0.03
    J = chain.jacobian([values[n] for n in chain.joint_names])
    # The right finger slides along -y of the hand: its column is that axis, in the base.
    hand = reference.placements(values, ['panda_hand'])['panda_hand']
    np.testing.assert_allclose(J[:, -1], np.r_[-hand[:3, 1], 0, 0, 0], rtol=0, atol=TOL)
    check_chain(model, reference, chain, values)


@pytest.mark.parametrize('name', FILES)
def test_the_whole_tree_agrees_with_pinocchio(name):
    _, model, reference = loaded(name)
    rng = np.random.default_rng(11)
    for _ in range(4):
        values = random_values(model, rng)
        drivers = {n: values[n] for n in model.movable_joint_names}   # mimics follow
        placed = tree_placements(model, drivers)
        assert sorted(placed) == sorted(model.links)
        expected = reference.placements(values, model.links)
        for link in model.links:
            np.testing.assert_allclose(placed[link], expected[link], rtol=0, atol=TOL,
                                       err_msg=link)


@pytest.mark.parametrize('kind, axis', [
    ('revolute', '0 1 1e-9'), ('prismatic', '1 3e-8 0'), ('continuous', '-1e-10 0 -1')])
def test_nearly_coordinate_axes_are_not_rounded_to_coordinate_axes(kind, axis):
    # An axis within 1e-15 of norm 1 in one component may still have components up to
    # ~4.5e-8 in the others (1 - sqrt(1 - e^2) ~ e^2 / 2): they must not be dropped.
    text = robot('<link name="a"/><link name="b"/>', f'<joint name="j" type="{kind}">'
                 f'<parent link="a"/><child link="b"/><origin xyz="0.1 0.2 0.3"/>'
                 f'<axis xyz="{axis}"/><limit lower="-2" upper="2" effort="1" velocity="1"/>'
                 '</joint>')
    model, reference = parse_urdf(text), Reference(text)
    check_chain(model, reference, model.chain('a', 'b'), {'j': 1.5})


# -- random trees -------------------------------------------------------------------------------

COORDINATE_AXES = [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (-1.0, 0.0, 0.0),
                   (0.0, -1.0, 0.0), (0.0, 0.0, -1.0)]
FLOATS = st.floats(-1.0, 1.0, allow_subnormal=False)
ANGLES = st.one_of(st.sampled_from([0.0, math.pi / 2, -math.pi / 2, math.pi]),
                   st.floats(-math.pi, math.pi, allow_subnormal=False))


@st.composite
def unit_axes(draw):
    if draw(st.booleans()):
        return draw(st.sampled_from(COORDINATE_AXES))
    v = np.array(draw(st.lists(FLOATS, min_size=3, max_size=3)
                      .filter(lambda v: np.linalg.norm(v) > 0.1)))
    # Nearly coordinate axes have their own test (test_nearly_coordinate_axes_...).
    v[np.abs(v) < 1e-6] = 0.0
    return tuple((v / np.linalg.norm(v)).tolist())


def _num(values):
    return ' '.join(repr(float(v)) for v in values)


@st.composite
def urdf_trees(draw, max_joints=8):
    """Draw the text of a random URDF tree: any axes, origins, types and mimics."""
    n = draw(st.integers(1, max_joints))
    joints, movable = [], []
    for k in range(n):
        parent = draw(st.integers(0, k))
        kind = draw(st.sampled_from(['revolute', 'continuous', 'prismatic', 'fixed']))
        xyz = draw(st.lists(FLOATS, min_size=3, max_size=3))
        rpy = draw(st.lists(ANGLES, min_size=3, max_size=3))
        body = (f'<parent link="l{parent}"/><child link="l{k + 1}"/>'
                f'<origin xyz="{_num(xyz)}" rpy="{_num(rpy)}"/>')
        if kind != 'fixed':
            body += f'<axis xyz="{_num(draw(unit_axes()))}"/>'
            if kind != 'continuous':
                bound = 3.5 if kind == 'revolute' else 2.0
                body += f'<limit lower="{-bound}" upper="{bound}" effort="1" velocity="1"/>'
            if movable and draw(st.booleans()):
                target = draw(st.sampled_from(movable))
                body += (f'<mimic joint="{target}" multiplier="{draw(st.floats(-2, 2))!r}" '
                         f'offset="{draw(st.floats(-1, 1))!r}"/>')
            movable.append(f'j{k}')
        joints.append(f'<joint name="j{k}" type="{kind}">{body}</joint>')
    links = [f'<link name="l{i}"/>' for i in range(n + 1)]
    order = draw(st.permutations(links + joints))   # document order is free in URDF
    return robot(*order, name='random')


@settings(max_examples=40, deadline=None, database=None, derandomize=True)
@given(text=urdf_trees(), seed=st.integers(0, 2**32 - 1))
def test_random_trees_agree_with_pinocchio(text, seed):
    model, reference = parse_urdf(text), Reference(text)
    values = random_values(model, np.random.default_rng(seed))
    for leaf in model.leaves:
        check_chain(model, reference, model.chain(model.root, leaf), values)
    placed = tree_placements(model, {n: values[n] for n in model.movable_joint_names})
    expected = reference.placements(values, model.links)
    for link in model.links:
        np.testing.assert_allclose(placed[link], expected[link], rtol=0, atol=TOL)
