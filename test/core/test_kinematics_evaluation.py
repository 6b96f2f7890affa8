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
Tests of pose_tools.core.kinematics.evaluation: forward kinematics, link frames, Jacobian, limits.

Independent references: hand-derived poses, closed forms, a textbook product of elementary
matrices, the product of exponentials with hand-derived screw axes (scipy rotations), and,
when installed (requirements-test-extra.txt), roboticstoolbox-python's DHRobot.
"""

import dataclasses
import math

from hypothesis import given, settings, strategies as st
from kinematics_samples import (HALF_PI, L1, L2, L3, PANDA, PI, random_rigid, rot_x, rot_z,
                                textbook_frames, trans, UR5E)
import numpy as np
from pose_tools.core import kinematics as kin
from pose_tools.core.kinematics import DHChain
import pytest
from scipy.spatial.transform import Rotation


PROPERTY = settings(max_examples=60, deadline=None)


# -- independent references ------------------------------------------------------------------

def screw_exp(axis, point, angle):
    """Return exp([S] angle) for a revolute screw: rotation about axis through point."""
    T = np.eye(4)
    R = Rotation.from_rotvec(np.asarray(axis, float) * angle).as_matrix()
    T[:3, :3] = R
    T[:3, 3] = (np.eye(3) - R) @ np.asarray(point, float)
    return T


def product_of_exponentials(axes, home, q):
    """Return T(q) = exp([S1] q1) ... exp([Sn] qn) M (space-frame screws)."""
    T = np.eye(4)
    for (axis, point), angle in zip(axes, q):
        T = T @ screw_exp(axis, point, angle)
    return T @ home


def home_pose(R_columns, p):
    T = np.eye(4)
    T[:3, :3] = np.array(R_columns, float).T
    T[:3, 3] = p
    return T


# Screw axes (unit axis, point on it) at q = 0 and the home pose M, derived by hand from the
# DH tables (see test_ur5e_home_pose and test_panda_zero_pose for the frame-by-frame walk).
D1, A2, A3, D4, D5, D6 = 0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996
UR5E_SCREWS = [((0, 0, 1), (0, 0, 0)), ((0, -1, 0), (0, 0, D1)), ((0, -1, 0), (A2, 0, D1)),
               ((0, -1, 0), (A2 + A3, 0, D1)), ((0, 0, -1), (A2 + A3, -D4, D1)),
               ((0, -1, 0), (A2 + A3, -D4 - D6, D1 - D5))]
UR5E_HOME = home_pose([(1, 0, 0), (0, 0, 1), (0, -1, 0)], (A2 + A3, -D4 - D6, D1 - D5))
PANDA_SCREWS = [((0, 0, 1), (0, 0, 0)), ((0, 1, 0), (0, 0, 0.333)), ((0, 0, 1), (0, 0, 0)),
                ((0, -1, 0), (0.0825, 0, 0.649)), ((0, 0, 1), (0, 0, 0)),
                ((0, -1, 0), (0, 0, 1.033)), ((0, 0, -1), (0.088, 0, 0))]
PANDA_HOME = home_pose([(1, 0, 0), (0, -1, 0), (0, 0, -1)], (0.088, 0, 0.926))
THREE_LINK_SCREWS = [((0, 0, 1), (0, 0, 0)), ((0, -1, 0), (0, 0, L1)),
                     ((0, -1, 0), (L2, 0, L1))]
THREE_LINK_HOME = home_pose([(1, 0, 0), (0, 0, 1), (0, -1, 0)], (L2 + L3, 0, L1))
POE = {'ur5e': (UR5E_SCREWS, UR5E_HOME), 'panda': (PANDA_SCREWS, PANDA_HOME),
       'three_link': (THREE_LINK_SCREWS, THREE_LINK_HOME)}


def assert_rotation(R, atol=1e-12):
    R = np.asarray(R)
    eye = np.broadcast_to(np.eye(3), R.shape)
    np.testing.assert_allclose(np.swapaxes(R, -1, -2) @ R, eye, atol=atol)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=atol)


# -- hypothesis strategies -------------------------------------------------------------------

ANGLES = st.one_of(st.sampled_from([0.0, HALF_PI, -HALF_PI, PI, -PI]),
                   st.floats(-PI, PI, allow_nan=False))
LENGTHS = st.one_of(st.just(0.0), st.floats(-1.0, 1.0, allow_nan=False))


@st.composite
def rigid_transforms(draw):
    if draw(st.booleans()):
        return np.eye(4)
    quat = draw(st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4)
                .filter(lambda v: np.linalg.norm(v) > 0.1))
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(quat).as_matrix()
    T[:3, 3] = draw(st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3))
    return T


@st.composite
def dh_tables(draw, types=st.sampled_from(kin.DH_JOINT_TYPES), max_links=7):
    """Draw a DHChain keyword dict with random table, types, convention, base and tool."""
    n = draw(st.integers(1, max_links))
    table = {key: draw(st.lists(ANGLES if key in ('alpha', 'theta') else LENGTHS,
                                min_size=n, max_size=n))
             for key in ('a', 'alpha', 'd', 'theta')}
    table['joint_types'] = draw(st.lists(types, min_size=n, max_size=n))
    table['convention'] = draw(st.sampled_from(kin.DH_CONVENTIONS))
    table['base_transform'] = draw(rigid_transforms())
    table['tool_transform'] = draw(rigid_transforms())
    return table


def joint_values(data, chain, batch=None):
    shape = (chain.n_joints,) if batch is None else (batch, chain.n_joints)
    values = data.draw(st.lists(st.floats(-2 * PI, 2 * PI), min_size=int(np.prod(shape)),
                                max_size=int(np.prod(shape))))
    return np.array(values, dtype=float).reshape(shape)


# -- preset poses against independent values ------------------------------------------------

def test_ur5e_home_pose():
    # Standard DH at q = 0, frame by frame (A_i = Tz(d_i) Tx(a_i) Rx(alpha_i)):
    # A1: up d1 = 0.1625, then Rx(pi/2): z1 = -y0.         o1 = (0, 0, 0.1625)
    # A2: a2 = -0.425 along x1 = x0.                        o2 = (-0.425, 0, 0.1625)
    # A3: a3 = -0.3922 along x0.                            o3 = (-0.8172, 0, 0.1625)
    # A4: d4 = 0.1333 along z3 = -y0, then Rx(pi/2): z4 = -z0.  o4 = (-0.8172, -0.1333, ...)
    # A5: d5 = 0.0997 along z4 = -z0, then Rx(-pi/2): z5 = -y0. z = 0.1625 - 0.0997 = 0.0628
    # A6: d6 = 0.0996 along z5 = -y0.                       y = -0.1333 - 0.0996 = -0.2329
    # Orientation Rx(pi/2): x6 = x0, y6 = z0, z6 = -y0.
    T = kin.chain_from_preset('ur5e').forward_kinematics(np.zeros(6))
    np.testing.assert_allclose(T[:3, 3], [-0.8172, -0.2329, 0.0628], atol=1e-12)
    np.testing.assert_allclose(T[:3, :3], [[1, 0, 0], [0, 0, -1], [0, 1, 0]], atol=1e-12)
    np.testing.assert_array_equal(T[3], [0, 0, 0, 1])


def test_panda_zero_pose():
    # Modified DH at q = 0 (A_i = Rx(alpha) Tx(a) Tz(d)): the z translations 0.333 + 0.316
    # + 0.384 go up; joint 4 and 5 move +0.0825 then -0.0825 along x; joint 7 adds a = 0.088;
    # after the twists (sum of alphas = pi about x) the flange z points down, so d = 0.107
    # goes down: (0.088, 0, 0.333 + 0.316 + 0.384 - 0.107) = (0.088, 0, 0.926).
    T = kin.chain_from_preset('panda').forward_kinematics(np.zeros(7))
    np.testing.assert_allclose(T[:3, 3], [0.088, 0.0, 0.926], atol=1e-12)
    np.testing.assert_allclose(T[:3, :3], np.diag([1.0, -1.0, -1.0]), atol=1e-12)


@PROPERTY
@given(q=st.lists(st.floats(-2 * PI, 2 * PI), min_size=3, max_size=3))
def test_three_link_closed_form(q):
    q1, q2, q3 = q
    T = kin.chain_from_preset('three_link').forward_kinematics(q)
    reach = L2 * math.cos(q2) + L3 * math.cos(q2 + q3)
    expected = [math.cos(q1) * reach, math.sin(q1) * reach,
                L1 + L2 * math.sin(q2) + L3 * math.sin(q2 + q3)]
    np.testing.assert_allclose(T[:3, 3], expected, atol=1e-12)
    # x_e along the last link, z_e along the (horizontal) joint 2 and 3 axes.
    c23, s23 = math.cos(q2 + q3), math.sin(q2 + q3)
    np.testing.assert_allclose(T[:3, 0], [math.cos(q1) * c23, math.sin(q1) * c23, s23],
                               atol=1e-12)
    np.testing.assert_allclose(T[:3, 2], [math.sin(q1), -math.cos(q1), 0.0], atol=1e-12)


@pytest.mark.parametrize('name', ['ur5e', 'panda', 'three_link'])
def test_presets_match_product_of_exponentials(name):
    chain = kin.chain_from_preset(name)
    screws, home = POE[name]
    rng = np.random.default_rng(7)
    Q = rng.uniform(-PI, PI, (40, chain.n_joints))
    T = chain.forward_kinematics(Q)
    for i, q in enumerate(Q):
        np.testing.assert_allclose(T[i], product_of_exponentials(screws, home, q), atol=1e-12)


# -- roboticstoolbox reference (test-only, requirements-test-extra.txt) ----------------------

def rtb_robot(rtb, name):
    if name == 'ur5e':
        links = [rtb.RevoluteDH(a=a, d=d, alpha=al)
                 for a, d, al in zip(UR5E['a'], UR5E['d'], UR5E['alpha'])]
        return rtb.DHRobot(links)
    if name == 'three_link':
        return rtb.DHRobot([rtb.RevoluteDH(d=L1, alpha=HALF_PI), rtb.RevoluteDH(a=L2),
                            rtb.RevoluteDH(a=L3)])
    from spatialmath import SE3
    links = [rtb.RevoluteMDH(a=a, d=d, alpha=al)
             for a, d, al in zip(PANDA['a'][:7], PANDA['d'][:7], PANDA['alpha'][:7])]
    return rtb.DHRobot(links, tool=SE3(0.0, 0.0, PANDA['d'][7]))


@pytest.mark.parametrize('name', ['ur5e', 'panda', 'three_link'])
def test_presets_match_roboticstoolbox(name):
    rtb = pytest.importorskip('roboticstoolbox')
    robot = rtb_robot(rtb, name)
    chain = kin.chain_from_preset(name)
    rng = np.random.default_rng(11)
    Q = rng.uniform(-PI, PI, (50, chain.n_joints))
    T = chain.forward_kinematics(Q)
    J = chain.jacobian(Q)
    for i, q in enumerate(Q):
        np.testing.assert_allclose(T[i], robot.fkine(q).A, atol=1e-12)
        np.testing.assert_allclose(J[i], robot.jacob0(q), atol=1e-12)


@pytest.mark.parametrize('convention', kin.DH_CONVENTIONS)
def test_random_chains_with_prismatic_joints_match_roboticstoolbox(convention):
    rtb = pytest.importorskip('roboticstoolbox')
    from spatialmath import SE3
    rng = np.random.default_rng(5 if convention == 'standard' else 6)
    for _ in range(5):
        n = 6
        a, d = rng.uniform(-1, 1, n), rng.uniform(-1, 1, n)
        alpha, theta = rng.uniform(-PI, PI, n), rng.uniform(-PI, PI, n)
        types = rng.choice(['revolute', 'prismatic'], n).tolist()
        base, tool = random_rigid(rng), random_rigid(rng)
        chain = DHChain(a, alpha, d, theta, types, convention, base, tool)
        revolute = rtb.RevoluteDH if convention == 'standard' else rtb.RevoluteMDH
        prismatic = rtb.PrismaticDH if convention == 'standard' else rtb.PrismaticMDH
        links = [revolute(a=a[i], alpha=alpha[i], d=d[i], offset=theta[i]) if t == 'revolute'
                 else prismatic(a=a[i], alpha=alpha[i], theta=theta[i], offset=d[i])
                 for i, t in enumerate(types)]
        robot = rtb.DHRobot(links, base=SE3(base), tool=SE3(tool))
        for q in rng.uniform(-1.5, 1.5, (10, n)):
            np.testing.assert_allclose(chain.forward_kinematics(q), robot.fkine(q).A,
                                       atol=1e-12)
            np.testing.assert_allclose(chain.jacobian(q), robot.jacob0(q), atol=1e-12)


# -- general chains ----------------------------------------------------------------------------

@PROPERTY
@given(params=dh_tables(), data=st.data())
def test_random_chains_match_the_textbook_product(params, data):
    chain = DHChain(**params)
    q = joint_values(data, chain)
    frames = textbook_frames(params, q)
    np.testing.assert_allclose(chain.link_transforms(q), frames, atol=1e-12)
    np.testing.assert_allclose(chain.forward_kinematics(q), frames[-1], atol=1e-12)


def modified_from_standard(params):
    """
    Rewrite a standard-DH chain in modified DH (one fixed link more).

    prod Rz(th_i) Tz(d_i) [Tx(a_i) Rx(al_i)] regroups as prod [Rx(al_{i-1}) Tx(a_{i-1})]
    Rz(th_i) Tz(d_i), then a fixed link Rx(al_n) Tx(a_n) (Tx and Rx commute).
    """
    out = dict(params, convention='modified')
    out['a'] = [0.0] + list(params['a'])
    out['alpha'] = [0.0] + list(params['alpha'])
    out['d'] = list(params['d']) + [0.0]
    out['theta'] = list(params['theta']) + [0.0]
    out['joint_types'] = list(params['joint_types']) + ['fixed']
    return out


@PROPERTY
@given(params=dh_tables(), data=st.data())
def test_standard_and_modified_descriptions_agree(params, data):
    params = dict(params, convention='standard')
    standard = DHChain(**params)
    modified = DHChain(**modified_from_standard(params))
    assert modified.n_joints == standard.n_joints
    q = joint_values(data, standard, batch=3)
    np.testing.assert_allclose(modified.forward_kinematics(q), standard.forward_kinematics(q),
                               atol=1e-12)
    np.testing.assert_allclose(modified.jacobian(q), standard.jacobian(q), atol=1e-12)
    # Frame i of the standard chain is frame i + 1 of the modified one after its own Rx Tx
    # step, so only the end effectors coincide; check the last link frame too.
    np.testing.assert_allclose(modified.link_transforms(q)[:, -1],
                               standard.link_transforms(q)[:, -1], atol=1e-12)


def test_three_link_in_modified_dh_matches_the_preset():
    # Craig's table of the same arm: joint 1 up l1, twist pi/2 before joint 2, a = l2 before
    # joint 3, and the tip a = l3 as a fixed link.
    modified = DHChain(a=[0.0, 0.0, L2, L3], alpha=[0.0, HALF_PI, 0.0, 0.0],
                       d=[L1, 0.0, 0.0, 0.0], theta=[0.0] * 4,
                       joint_types=['revolute'] * 3 + ['fixed'], convention='modified')
    standard = kin.chain_from_preset('three_link')
    Q = np.random.default_rng(3).uniform(-PI, PI, (25, 3))
    np.testing.assert_allclose(modified.forward_kinematics(Q), standard.forward_kinematics(Q),
                               atol=1e-12)


@PROPERTY
@given(params=dh_tables(), data=st.data())
def test_batch_equals_loop_of_singles(params, data):
    chain = DHChain(**params)
    Q = joint_values(data, chain, batch=4)
    T, L, J = chain.forward_kinematics(Q), chain.link_transforms(Q), chain.jacobian(Q)
    assert T.shape == (4, 4, 4) and L.shape == (4, chain.n_links + 1, 4, 4)
    assert J.shape == (4, 6, chain.n_joints)
    for i, q in enumerate(Q):
        np.testing.assert_allclose(T[i], chain.forward_kinematics(q), rtol=0, atol=1e-13)
        np.testing.assert_allclose(L[i], chain.link_transforms(q), rtol=0, atol=1e-13)
        np.testing.assert_allclose(J[i], chain.jacobian(q), rtol=0, atol=1e-13)
        np.testing.assert_array_equal(chain.out_of_limits(Q)[i], chain.out_of_limits(q))


def test_many_rows_match_single_configurations():
    """A batch of many rows (cos and sin from the half-angle tangent) matches one at a time."""
    chain = kin.chain_from_preset('panda')
    Q = np.random.default_rng(7).uniform(-7.0, 7.0, (600, chain.n_joints))
    Q[:8] = [[0.0], [PI], [-PI], [HALF_PI], [-HALF_PI], [2 * PI], [1e-9], [PI - 1e-9]]
    T, J = chain.forward_kinematics(Q), chain.jacobian(Q)
    for i in list(range(20)) + list(range(20, 600, 29)):
        np.testing.assert_allclose(T[i], chain.forward_kinematics(Q[i]), rtol=0, atol=1e-14)
        np.testing.assert_allclose(J[i], chain.jacobian(Q[i]), rtol=0, atol=1e-14)


def test_module_functions_equal_methods():
    chain = kin.chain_from_preset('ur5e')
    q = np.random.default_rng(1).uniform(-PI, PI, 6)
    np.testing.assert_array_equal(kin.forward_kinematics(chain, q), chain.forward_kinematics(q))
    np.testing.assert_array_equal(kin.link_transforms(chain, q), chain.link_transforms(q))
    np.testing.assert_array_equal(kin.jacobian(chain, q), chain.jacobian(q))
    np.testing.assert_array_equal(kin.out_of_limits(chain, q), chain.out_of_limits(q))


def test_lists_tuples_and_empty_batches():
    chain = kin.chain_from_preset('three_link')
    q = [0.1, 0.2, 0.3]
    np.testing.assert_array_equal(chain.forward_kinematics(q),
                                  chain.forward_kinematics(np.array(q)))
    np.testing.assert_array_equal(chain.forward_kinematics(tuple(q)),
                                  chain.forward_kinematics(np.array(q)))
    empty = np.zeros((0, 3))
    assert chain.forward_kinematics(empty).shape == (0, 4, 4)
    assert chain.link_transforms(empty).shape == (0, 4, 4, 4)
    assert chain.jacobian(empty).shape == (0, 6, 3)
    assert chain.out_of_limits(empty).shape == (0, 3)


@PROPERTY
@given(params=dh_tables(), data=st.data())
def test_every_rotation_block_is_a_rotation(params, data):
    chain = DHChain(**params)
    L = chain.link_transforms(joint_values(data, chain, batch=3))
    assert_rotation(L[..., :3, :3], atol=1e-12)
    np.testing.assert_array_equal(L[..., 3, :], np.broadcast_to([0, 0, 0, 1.0], L.shape[:-1]))


@pytest.mark.parametrize('name', ['ur5e', 'panda', 'three_link'])
def test_preset_rotations_are_rotations(name):
    chain = kin.chain_from_preset(name)
    Q = np.random.default_rng(2).uniform(-10, 10, (200, chain.n_joints))
    assert_rotation(chain.link_transforms(Q)[..., :3, :3], atol=1e-12)
    assert_rotation(chain.forward_kinematics(Q)[:, :3, :3], atol=1e-12)


def test_link_transforms_order_and_base_tool():
    rng = np.random.default_rng(9)
    base, tool = random_rigid(rng), random_rigid(rng)
    plain = kin.chain_from_preset('ur5e')
    chain = dataclasses.replace(plain, base_transform=base, tool_transform=tool)
    q = rng.uniform(-PI, PI, 6)
    L, L0 = chain.link_transforms(q), plain.link_transforms(q)
    assert L.shape == (7, 4, 4)
    np.testing.assert_allclose(L[:6], base @ L0[:6], atol=1e-12)
    np.testing.assert_allclose(L[6], base @ L0[5] @ tool, atol=1e-12)
    np.testing.assert_allclose(L[6], chain.forward_kinematics(q), atol=1e-12)
    np.testing.assert_allclose(L0[0], rot_z(q[0]) @ trans(z=D1) @ rot_x(HALF_PI), atol=1e-15)


# -- Jacobian ----------------------------------------------------------------------------------

def finite_difference_jacobian(chain, q, h=1e-6):
    """Return [dp/dq; w] with w from R_dot R^T, by central differences of the FK."""
    R = chain.forward_kinematics(q)[:3, :3]
    J = np.empty((6, chain.n_joints))
    for j in range(chain.n_joints):
        dq = np.zeros(chain.n_joints)
        dq[j] = h
        plus, minus = chain.forward_kinematics(q + dq), chain.forward_kinematics(q - dq)
        J[:3, j] = (plus[:3, 3] - minus[:3, 3]) / (2 * h)
        W = (plus[:3, :3] - minus[:3, :3]) / (2 * h) @ R.T
        J[3:, j] = 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])
    return J


@PROPERTY
@given(params=dh_tables(types=st.sampled_from(['revolute', 'prismatic', 'revolute', 'fixed'])),
       data=st.data())
def test_jacobian_matches_finite_differences(params, data):
    chain = DHChain(**params)
    q = joint_values(data, chain)
    np.testing.assert_allclose(chain.jacobian(q), finite_difference_jacobian(chain, q),
                               atol=2e-8)


@pytest.mark.parametrize('convention', kin.DH_CONVENTIONS)
def test_jacobian_with_base_tool_revolute_and_prismatic(convention):
    rng = np.random.default_rng(21)
    chain = DHChain(a=rng.uniform(-1, 1, 5), alpha=rng.uniform(-PI, PI, 5),
                    d=rng.uniform(-1, 1, 5), theta=rng.uniform(-PI, PI, 5),
                    joint_types=['revolute', 'prismatic', 'fixed', 'revolute', 'prismatic'],
                    convention=convention, base_transform=random_rigid(rng),
                    tool_transform=random_rigid(rng))
    for q in rng.uniform(-2, 2, (10, 4)):
        J = chain.jacobian(q)
        np.testing.assert_allclose(J, finite_difference_jacobian(chain, q), atol=2e-8)
        # Prismatic columns have no angular part; revolute ones have unit axes.
        np.testing.assert_array_equal(J[3:, [1, 3]], 0.0)
        np.testing.assert_allclose(np.linalg.norm(J[3:, [0, 2]], axis=0), 1.0, atol=1e-12)


def test_ur5e_home_jacobian_by_hand():
    # At q = 0 joint 1 turns about +z through the origin and the tool is at p = (-0.8172,
    # -0.2329, 0.0628): v1 = z x p = (0.2329, -0.8172, 0). Joint 6 is about -y through p: 0.
    J = kin.chain_from_preset('ur5e').jacobian(np.zeros(6))
    np.testing.assert_allclose(J[:, 0], [0.2329, -0.8172, 0, 0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(J[:, 5], [0, 0, 0, 0, -1, 0], atol=1e-12)
    # Joint 2 about -y through (0, 0, d1): v = -y x (p - o) = (-(z - d1), 0, x).
    np.testing.assert_allclose(J[:, 1], [0.0997, 0, -0.8172, 0, -1, 0], atol=1e-12)


# -- limits --------------------------------------------------------------------------------------

def test_limits_are_reported_not_clamped():
    chain = kin.chain_from_preset('ur5e')
    q = np.array([7.0, 0.0, -3.5, 0.0, 2 * PI, -2 * PI])   # the last two exactly at a limit
    np.testing.assert_array_equal(chain.out_of_limits(q), [True, False, True, False, False,
                                                           False])
    # The pose is the one at q itself, not at a clamped q.
    np.testing.assert_allclose(chain.forward_kinematics(q),
                               product_of_exponentials(UR5E_SCREWS, UR5E_HOME, q), atol=1e-12)
    batch = np.array([q, np.zeros(6)])
    np.testing.assert_array_equal(chain.out_of_limits(batch)[1], [False] * 6)
    np.testing.assert_array_equal(chain.out_of_limits(batch)[0], chain.out_of_limits(q))


def test_panda_zero_configuration_is_outside_joint4_range():
    # Franka: joint 4 in [-3.0718, -0.0698], so q4 = 0 is out of limits; the others are in.
    flags = kin.chain_from_preset('panda').out_of_limits(np.zeros(7))
    np.testing.assert_array_equal(flags, [False, False, False, True, False, False, False])


def test_unlimited_and_half_open_limits():
    chain = DHChain([0.1, 0.2], [0, 0], [0, 0], [0, 0], ['revolute', 'prismatic'],
                    lower_limits=[-np.inf, 0.0], upper_limits=[1.0, np.inf])
    np.testing.assert_array_equal(chain.out_of_limits([[-1e6, 5.0], [1.5, -0.1]]),
                                  [[False, False], [True, True]])
    free = DHChain([0.1], [0], [0], [0], ['revolute'])
    assert not free.out_of_limits([1e6]).any()


def test_results_are_independent_arrays():
    chain = DHChain([0.3], [0.0], [0.0], [0.0], ['revolute'])    # one link, no base or tool
    T = chain.forward_kinematics([0.5])
    T[:] = 0.0
    np.testing.assert_allclose(chain.forward_kinematics([0.5])[:3, 3],
                               [0.3 * math.cos(0.5), 0.3 * math.sin(0.5), 0.0], atol=1e-15)
    L = chain.link_transforms([0.5])
    L[0, 0, 0] = 7.0
    assert L[1, 0, 0] != 7.0


def test_out_of_limits_of_one_configuration_equals_its_batch_row():
    """A value equal to a limit is inside; one configuration (floats) answers as the batch."""
    chain = kin.chain_from_preset('ur5e')
    lower, upper = chain.lower_limits, chain.upper_limits
    rows = np.array([lower, upper, np.nextafter(lower, -np.inf), np.nextafter(upper, np.inf),
                     (lower + upper) / 2, np.where(np.arange(6) % 2, lower - 1.0, upper + 1.0)])
    batch = chain.out_of_limits(rows)
    assert batch.dtype == bool and batch[:2].sum() == 0 and batch[2:4].all()
    assert not batch[4].any() and batch[5].all()
    for row, flags in zip(rows, batch):
        single = chain.out_of_limits(row)
        assert single.dtype == bool and single.shape == (6,)
        np.testing.assert_array_equal(single, flags)
        np.testing.assert_array_equal(chain.out_of_limits(row.tolist()), flags)
