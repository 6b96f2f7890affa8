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
Tests of pose_tools.core.kinematics.urdf: what parse_urdf reads, the model and its chains.

The refusals of bad documents are in test_urdf_refusals.py, the agreement with pinocchio in
test_urdf_pinocchio.py and the URDF writer in test_urdf_export.py.
"""

import math

import numpy as np
from pose_tools.core import InputError
from pose_tools.core.kinematics.urdf import parse_urdf
import pytest
from scipy.spatial.transform import Rotation
from urdf_samples import joint, link, read, robot, two_links

LIMIT = '<limit lower="-1" upper="2" effort="1" velocity="1"/>'


def test_panda_as_read():
    model = parse_urdf(read('panda.urdf'))
    assert model.name == 'panda' and model.root == 'panda_link0'
    assert model.links[:3] == ('panda_link0', 'panda_link1', 'panda_link2')
    assert len(model.links) == 13 and len(model.joints) == 12
    assert model.leaves == ('panda_hand_tcp', 'panda_leftfinger', 'panda_rightfinger')
    j1 = model.joint('panda_joint1')
    assert (j1.type, j1.parent, j1.child) == ('revolute', 'panda_link0', 'panda_link1')
    np.testing.assert_array_equal(j1.origin, [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.333],
                                              [0, 0, 0, 1]])
    assert j1.axis == (0.0, 0.0, 1.0)
    assert (j1.lower, j1.upper, j1.mimic) == (-2.8973, 2.8973, None)
    finger = model.joint('panda_finger_joint2')
    assert finger.type == 'prismatic' and finger.axis == (0.0, -1.0, 0.0)
    assert finger.mimic == ('panda_finger_joint1', 1.0, 0.0)
    assert model.movable_joint_names == tuple(f'panda_joint{i}' for i in range(1, 8)) + (
        'panda_finger_joint1',)
    assert model.parent_joint('panda_link1') is j1 and model.parent_joint('panda_link0') is None
    assert model.unsupported_joints == () and model.notes == ()
    assert repr(model) == "URDFModel('panda': 13 links, 12 joints, root 'panda_link0')"
    assert not j1.origin.flags.writeable
    with pytest.raises(AttributeError):
        model.root = 'x'


def test_origin_rpy_is_fixed_axis_x_then_y_then_z():
    model = parse_urdf(two_links('<origin xyz="0.1 -0.2 3e-1" rpy="0.3 -1.2 2.5"/>'))
    T = model.joint('j').origin
    expected = Rotation.from_euler('xyz', [0.3, -1.2, 2.5]).as_matrix()   # extrinsic x, y, z
    np.testing.assert_allclose(T[:3, :3], expected, rtol=0, atol=1e-15)
    assert T[:3, 3].tolist() == [0.1, -0.2, 0.3]
    assert T[3].tolist() == [0, 0, 0, 1]


def test_defaults_of_origin_axis_limit_and_mimic():
    text = robot(link('a'), link('b'), link('c'),
                 joint('j', 'revolute', 'a', 'b', '<limit effort="1" velocity="1"/>'),
                 joint('k', 'prismatic', 'b', 'c', '<origin/><axis xyz="0 3 4"/>'
                       '<mimic joint="j"/>'))
    model = parse_urdf(text)
    j, k = model.joints
    np.testing.assert_array_equal(j.origin, np.eye(4))
    np.testing.assert_array_equal(k.origin, np.eye(4))
    assert j.axis == (1.0, 0.0, 0.0)
    assert (j.lower, j.upper) == (0.0, 0.0)   # urdfdom's defaults of lower and upper
    assert k.axis == (0.0, 0.6, 0.8)
    assert k.mimic == ('j', 1.0, 0.0)


def test_continuous_joints_are_unlimited_and_fixed_joints_ignore_their_axis():
    model = parse_urdf(robot(link('a'), link('b'), link('c'),
                             joint('j', 'continuous', 'a', 'b', LIMIT),
                             joint('f', 'fixed', 'b', 'c', '<axis xyz="0 0 0"/>')))
    assert (model.joint('j').lower, model.joint('j').upper) == (-math.inf, math.inf)
    assert model.joint('f').axis == (1.0, 0.0, 0.0)


def test_ignored_elements_and_bytes_input():
    text = ('<?xml version="1.0" encoding="utf-8"?>\n<robot name="r" '
            'xmlns:gazebo="http://gazebo"><link name="a"><visual><origin xyz="1 2 3"/>'
            '<geometry><mesh filename="package://x/y.dae"/></geometry></visual><inertial>'
            '<mass value="1"/></inertial></link><link name="b"/><gazebo reference="a">'
            '<joint name="not_a_joint"/></gazebo><transmission name="t"><joint name="j"/>'
            '</transmission><ros2_control name="c"><joint name="j"/></ros2_control>'
            '<joint name="j" type="continuous"><parent link="a"/><child link="b"/>'
            '<dynamics damping="1"/><safety_controller k_velocity="1"/></joint>'
            '<gazebo:thing/></robot>')
    for xml in (text, text.encode()):
        model = parse_urdf(xml)
        assert [j.name for j in model.joints] == ['j'] and model.links == ('a', 'b')


def test_chain_of_panda_hand():
    model = parse_urdf(read('panda.urdf'))
    chain = model.chain('panda_link0', 'panda_hand_tcp')
    assert chain.joint_names == tuple(f'panda_joint{i}' for i in range(1, 8))
    assert [j.name for j in chain.joints] == [f'panda_joint{i}' for i in range(1, 9)] + [
        'panda_hand_joint', 'panda_hand_tcp_joint']
    assert chain.joints[7].kind == 'fixed'
    assert chain.frame_names == ('panda_link1', 'panda_link2', 'panda_link3', 'panda_link4',
                                 'panda_link5', 'panda_link6', 'panda_link7', 'panda_link8',
                                 'panda_hand', 'panda_hand_tcp', 'panda_hand_tcp')
    assert (chain.base_frame, chain.tip_frame) == ('panda_link0', 'panda_hand_tcp')
    assert chain.lower_limits[3] == -3.0718 and chain.upper_limits[3] == -0.0698
    np.testing.assert_array_equal(chain.base_transform, np.eye(4))
    np.testing.assert_array_equal(chain.tool_transform, np.eye(4))


def test_a_mimic_joint_off_the_chain_becomes_the_variable_at_its_first_mimic():
    model = parse_urdf(read('panda.urdf'))
    chain = model.chain('panda_link0', 'panda_rightfinger')
    assert chain.joint_names[-1] == 'panda_finger_joint1'
    last = chain.joints[-1]
    assert (last.name, last.kind, last.variable) == ('panda_finger_joint2', 'prismatic', 7)
    assert (chain.lower_limits[7], chain.upper_limits[7]) == (0.0, 0.04)
    assert chain.prismatic.tolist() == [False] * 7 + [True]


def mimic_tree():
    """Links a-b-c-d-e and a-x: m1 mimics v (off the a..e path), m2 mimics m1, m3 mimics w."""
    return robot(*map(link, 'abcdex'),
                 joint('v', 'revolute', 'a', 'x', LIMIT),
                 joint('m1', 'revolute', 'a', 'b', '<mimic joint="v" multiplier="2" '
                       'offset="0.5"/>'),
                 joint('w', 'prismatic', 'c', 'd', LIMIT),
                 joint('m2', 'continuous', 'b', 'c', '<mimic joint="m1" multiplier="-3" '
                       'offset="0.25"/>'),
                 joint('m3', 'revolute', 'd', 'e', '<mimic joint="w" multiplier="0.5"/>'))


def test_mimics_of_mimics_compose_and_order_the_variables():
    model = parse_urdf(mimic_tree())
    assert model.drivers == {'v': ('v', 1.0, 0.0), 'm1': ('v', 2.0, 0.5), 'w': ('w', 1.0, 0.0),
                             'm2': ('v', -6.0, -1.25), 'm3': ('w', 0.5, 0.0)}
    assert list(model.drivers) == ['v', 'm1', 'w', 'm2', 'm3']
    chain = model.chain('a', 'e')
    assert chain.joint_names == ('v', 'w')
    by_name = {j.name: j for j in chain.joints}
    assert (by_name['m1'].variable, by_name['m1'].multiplier, by_name['m1'].offset) == \
        (0, 2.0, 0.5)
    # m2 = -3 m1 + 0.25 = -3 (2 v + 0.5) + 0.25 = -6 v - 1.25
    assert (by_name['m2'].variable, by_name['m2'].multiplier, by_name['m2'].offset) == \
        (0, -6.0, -1.25)
    assert (by_name['w'].variable, by_name['w'].multiplier) == (1, 1.0)
    assert (by_name['m3'].variable, by_name['m3'].multiplier, by_name['m3'].offset) == \
        (1, 0.5, 0.0)
    assert chain.lower_limits.tolist() == [-1.0, -1.0]
    T = chain.forward_kinematics([0.3, 0.2])
    angle = 2 * 0.3 + 0.5 - 6 * 0.3 - 1.25 + 0.5 * 0.2   # all axes are x, no offsets
    np.testing.assert_allclose(T[:3, :3], Rotation.from_rotvec([angle, 0, 0]).as_matrix(),
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(T[:3, 3], [0.2, 0, 0], rtol=0, atol=1e-15)


def test_default_chain_is_root_to_the_only_leaf():
    model = parse_urdf(read('xarm7.urdf'))
    chain = model.chain()
    assert (chain.base_frame, chain.tip_frame) == ('world', 'link_eef')
    assert chain.joint_names == tuple(f'joint{i}' for i in range(1, 8))
    below = parse_urdf(robot(*map(link, 'abcd'), joint('j', 'fixed', 'a', 'b'),
                             joint('k', 'fixed', 'b', 'c'), joint('l', 'fixed', 'a', 'd')))
    assert below.chain('b').tip_frame == 'c'   # the only leaf below b


def test_chain_selection_errors():
    model = parse_urdf(read('ur5_robot.urdf'))
    with pytest.raises(InputError) as err:
        model.chain()
    assert err.value.field == 'end_effector_frame'
    assert str(err.value) == ("end_effector_frame: robot 'ur5' has 3 leaf links below "
                              "'world', so the tip must be given: 'ee_link', 'base', 'tool0'")
    with pytest.raises(InputError, match=r"^base_frame: no link 'base_lnk' in robot 'ur5' "
                       r"\(did you mean 'base_link'\?\)$") as err:
        model.chain('base_lnk', 'tool0')
    assert err.value.field == 'base_frame'
    with pytest.raises(InputError, match=r"^end_effector_frame: no link 'nowhere'") as err:
        model.chain('world', 'nowhere')
    assert err.value.field == 'end_effector_frame'
    with pytest.raises(InputError, match=r"^end_effector_frame: link 'base_link' is not "
                       r"below base_frame 'tool0' in robot 'ur5'$"):
        model.chain('tool0', 'base_link')
    with pytest.raises(InputError, match=r"^base_frame: no link 5 in robot 'ur5'$"):
        model.chain(5, 'tool0')
    with pytest.raises(InputError, match=r"^robot_description: no joint 'elbow' in robot"):
        model.joint('elbow')
    with pytest.raises(InputError, match=r"^robot_description: no link 'x' in robot"):
        model.parent_joint('x')


def test_a_chain_of_one_link_has_no_joints():
    chain = parse_urdf(read('ur5_robot.urdf')).chain('tool0', 'tool0')
    assert chain.joints == () and chain.joint_names == ()
    np.testing.assert_array_equal(chain.forward_kinematics([]), np.eye(4))


@pytest.mark.parametrize('kind', ['floating', 'planar'])
def test_floating_and_planar_joints_are_refused_on_a_chain_and_reported_elsewhere(kind):
    text = robot(*map(link, 'abcd'), joint('j', 'revolute', 'a', 'b'),
                 joint('odd', kind, 'a', 'c', '<axis xyz="0 0 1"/>'),
                 joint('k', 'fixed', 'c', 'd'))
    model = parse_urdf(text)
    assert model.unsupported_joints == ('odd',)
    assert model.notes == (f"joint 'odd' is {kind}: not supported on a chain, not in "
                           'joint_transforms',)
    assert model.chain('a', 'b').joint_names == ('j',)
    with pytest.raises(InputError) as err:
        model.chain('a', 'd')
    assert err.value.field == 'robot_description'
    assert str(err.value) == (f"robot_description: joint 'odd' on the chain from 'a' to 'd' "
                              f'is {kind}, which a chain does not support (revolute, '
                              'continuous, prismatic, fixed)')
    assert [j.name for j, _ in model.joint_transforms({'j': 0.1, 'odd': 0.2})] == ['j']
    assert [j.name for j, _ in model.fixed_transforms()] == ['k']
    assert model.movable_joint_names == ('j',)


def test_a_mimic_on_a_fixed_joint_is_noted_and_ignored():
    model = parse_urdf(robot(*map(link, 'abc'), joint('j', 'revolute', 'a', 'b'),
                             joint('f', 'fixed', 'b', 'c', '<mimic joint="j"/>')))
    assert model.notes == ("joint 'f' is fixed: its <mimic> is ignored",)
    assert model.chain('a', 'c').joint_names == ('j',)


def test_joint_transforms_follow_mimics_and_skip_joints_without_values():
    model = parse_urdf(mimic_tree())
    out = model.joint_transforms({'v': 0.3, 'unknown': 5.0})
    assert [j.name for j, _ in out] == ['v', 'm1', 'm2']
    expected = {'v': 0.3, 'm1': 2 * 0.3 + 0.5, 'm2': -6 * 0.3 - 1.25}
    for j, T in out:
        np.testing.assert_allclose(T[:3, :3], Rotation.from_rotvec(
            [expected[j.name], 0, 0]).as_matrix(), rtol=0, atol=1e-15)
    # A mimic joint without its parent's value takes its own, if given; prismatic: along x.
    out = {j.name: T for j, T in model.joint_transforms({'m3': 0.7, 'w': 0.4})}
    assert sorted(out) == ['m3', 'w']
    np.testing.assert_allclose(out['m3'][:3, :3], Rotation.from_rotvec([0.2, 0, 0])
                               .as_matrix(), rtol=0, atol=1e-15)
    assert out['w'][:3, 3].tolist() == [0.4, 0.0, 0.0]
    assert model.joint_transforms({}) == []
    with pytest.raises(InputError, match=r"^positions\['v'\] is not finite \(nan\)$") as err:
        model.joint_transforms({'v': math.nan})
    assert err.value.field == 'positions'
    with pytest.raises(InputError, match=r"^positions\['w'\]: cannot be read as a number"):
        model.joint_transforms({'w': 'x'})


def test_joint_transforms_are_origin_times_motion():
    model = parse_urdf(read('z1.urdf'))
    values = {name: 0.1 * (i + 1) for i, name in enumerate(model.movable_joint_names)}
    for j, T in model.joint_transforms(values):
        motion = np.eye(4)
        motion[:3, :3] = Rotation.from_rotvec(np.multiply(j.axis, values[j.name])).as_matrix()
        np.testing.assert_allclose(T, j.origin @ motion, rtol=0, atol=1e-15)
    fixed = model.fixed_transforms()
    assert [j.type for j, _ in fixed] == ['fixed', 'fixed']
    assert all(T is j.origin for j, T in fixed)


def test_pr2_tree():
    model = parse_urdf(read('pr2.urdf'))
    assert (len(model.links), len(model.joints), model.root) == (82, 81, 'base_footprint')
    types = [j.type for j in model.joints]
    assert (types.count('continuous'), types.count('revolute'), types.count('prismatic'),
            types.count('fixed')) == (4, 25, 1, 51)
    assert len(model.leaves) == 34
    mimics = [j.name for j in model.joints if j.mimic is not None]
    assert len(mimics) == 10
    assert len(model.movable_joint_names) == 30 - 10
    chain = model.chain('torso_lift_link', 'r_gripper_r_finger_tip_link')
    assert chain.joint_names[-1] == 'r_gripper_l_finger_joint'   # off the chain
    assert [(j.name, j.variable, j.multiplier) for j in chain.joints[-2:]] == [
        ('r_gripper_r_finger_joint', 7, 1.0), ('r_gripper_r_finger_tip_joint', 7, 1.0)]
    parallel = model.chain('torso_lift_link', 'r_gripper_r_parallel_link')
    assert (parallel.joints[-1].variable, parallel.joints[-1].multiplier) == (7, -1.0)
