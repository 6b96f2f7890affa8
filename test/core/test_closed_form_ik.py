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

"""Closed-form IK: the geometry detected from the chain, every branch (eaik the reference)."""

import math
import pathlib
import xml.etree.ElementTree as ET

from eaik.IK_DH import DhRobot
from eaik.IK_URDF import UrdfRobot
from hypothesis import given, settings, strategies as st
import numpy as np
from pose_tools.core import InputError
from pose_tools.core.kinematics import (Chain, chain_from_preset, closed_form_of,
                                        closed_form_solutions, DHChain, inverse_kinematics,
                                        parse_urdf)
import pytest
from scipy.optimize import brentq
from scipy.spatial.transform import Rotation

PI = math.pi
DATA = pathlib.Path(__file__).resolve().parents[1] / 'data' / 'urdf'
#: name: (file, base link, tip link, the closed form)
URDF_ARMS = {
    'ur5': ('ur5_robot.urdf', 'base_link', 'tool0', 'UR-type'),
    'z1': ('z1.urdf', 'link00', 'link06', 'UR-type'),
    'kinova': ('kinova.urdf', 'j2s6s200_link_base', 'j2s6s200_end_effector', 'spherical wrist'),
    'panda-7': ('panda.urdf', 'panda_link0', 'panda_hand', 'spherical wrist'),
}
EXACT = 1e-12
NEAR_SINGULAR = 1e-9
TURN = 2.0 * PI


def urdf_chain(name):
    file, base, tip, _ = URDF_ARMS[name]
    return parse_urdf((DATA / file).read_text()).chain(base, tip)


def pose_errors(T_a, T_b):
    """Return (|t_a - t_b|, angle of R_a R_b^T) by numpy and scipy."""
    return (float(np.linalg.norm(T_a[:3, 3] - T_b[:3, 3])),
            float(Rotation.from_matrix(T_a[:3, :3] @ T_b[:3, :3].T).magnitude()))


def random_inside(rng, chain):
    low = np.where(np.isfinite(chain.lower_limits), chain.lower_limits, -PI)
    high = np.where(np.isfinite(chain.upper_limits), chain.upper_limits, PI)
    return rng.uniform(low, high)


def same_branch(a, b, tolerance=1e-6):
    d = np.asarray(a) - np.asarray(b)
    return np.abs(d - TURN * np.round(d / TURN)).max() <= tolerance


def contains(solutions, q, tolerance=1e-6):
    return any(same_branch(s, q, tolerance) for s in solutions)


def assert_solutions(chain, result, T):
    """
    Every solution reaches T exactly (by numpy and scipy), inside the limits, once.

    Exactly: within EXACT, or NEAR_SINGULAR for a target the closed form calls singular (an
    angle within ~1e-9 of a singular one is not resolved by its cosine: 1 - 5e-19 is 1).
    """
    assert np.isfinite(result.q).all()
    exact = NEAR_SINGULAR if result.singular else EXACT
    for k, q in enumerate(result.q):
        assert np.all(q >= chain.lower_limits) and np.all(q <= chain.upper_limits)
        position, angle = pose_errors(chain.forward_kinematics(q), T)
        assert position <= exact and angle <= exact
        assert result.position_error[k] == pytest.approx(position, abs=1e-14)
        assert not contains(result.q[:k], q)


# -- geometry, detected from the chain --------------------------------------------------------

def dh(a, alpha, d, **limits):
    return DHChain(a=a, alpha=alpha, d=d, theta=[0.0] * len(a), joint_types=['revolute'] * len(a),
                   **limits)


#: UR10 (Universal Robots' published DH table), a PUMA-like arm (axes 2, 3 parallel, the wrist
#: offset 0), an arm whose axes 1 and 2 meet and axes 2 and 3 do not, one whose axes 2 and 3 meet.
UR10 = ([0, -0.612, -0.5723, 0, 0, 0], [PI / 2, 0, 0, PI / 2, -PI / 2, 0],
        [0.1273, 0, 0, 0.163941, 0.1157, 0.0922])
PUMA = ([0, 0.4318, 0, 0, 0, 0], [PI / 2, 0, PI / 2, -PI / 2, PI / 2, 0],
        [0.6, 0, 0, 0.4318, 0, 0])
MEET_12 = ([0, 0.3, 0.05, 0, 0, 0], [PI / 2, -PI / 3, PI / 2, -PI / 2, PI / 2, 0],
           [0.4, 0.1, 0.02, 0.35, 0, 0.08])
MEET_23 = ([0.1, 0, 0.05, 0, 0, 0], [PI / 2, PI / 2, PI / 2, -PI / 2, PI / 2, 0],
           [0.4, 0.1, 0.3, 0.35, 0, 0.08])


@pytest.mark.parametrize('chain, kind, shoulder', [
    (chain_from_preset('ur5e'), 'UR-type', ''),
    (dh(*UR10), 'UR-type', ''),
    (dh(*PUMA), 'spherical wrist', 'parallel 2 3'),
    (dh(*MEET_12), 'spherical wrist', 'meet 1 2'),
    (dh(*MEET_23), 'spherical wrist', 'meet 2 3'),
    (urdf_chain('ur5'), 'UR-type', ''),
    (urdf_chain('z1'), 'UR-type', ''),
    (urdf_chain('kinova'), 'spherical wrist', 'parallel 2 3'),
], ids=['ur5e', 'ur10', 'puma', 'meet12', 'meet23', 'ur5-urdf', 'z1-urdf', 'kinova-urdf'])
def test_the_geometry_is_detected_from_the_chain(chain, kind, shoulder):
    closed = closed_form_of(chain)
    assert (closed.kind, closed.form.shoulder, closed.from_tip, closed.locked) == (
        kind, shoulder, False, -1)
    assert closed.label == f'closed form ({kind})'


def xarm7():
    """Return the xArm7 URDF's chain: its axes meet within ~2e-6 m (angles of 5 digits)."""
    return parse_urdf((DATA / 'xarm7.urdf').read_text()).chain('link_base', 'link_eef')


def panda_without_joint_7():
    """Return the Panda URDF's chain with joint 7 fixed at 0: its first three axes meet."""
    text = (DATA / 'panda.urdf').read_text().replace(
        '<joint name="panda_joint7" type="revolute">', '<joint name="panda_joint7" type="fixed">')
    return parse_urdf(text).chain('panda_link0', 'panda_hand')


@pytest.mark.parametrize('chain, label', [
    (panda_without_joint_7(), 'closed form (spherical wrist, from the tip)'),
    (chain_from_preset('panda'), 'closed form (spherical wrist, from the tip, joint 7 searched)'),
    (urdf_chain('panda-7'), 'closed form (spherical wrist, from the tip, joint 7 searched)'),
    (xarm7(), 'closed form (spherical wrist, from the tip, joint 7 searched)'),
], ids=['panda-6', 'panda-dh', 'panda-urdf', 'xarm7-urdf'])
def test_a_spherical_shoulder_is_a_spherical_wrist_from_the_tip(chain, label):
    assert closed_form_of(chain).label == label


def test_chains_without_that_geometry_have_no_closed_form():
    a, alpha, d = (list(v) for v in UR10)
    alpha[2] = 0.1  # axis 3 no longer parallel to 2 and 4
    assert closed_form_of(dh(a, alpha, d)) is None
    a, alpha, d = (list(v) for v in PUMA)
    a[4] = 0.01  # the wrist axes miss each other by 1 cm
    assert closed_form_of(dh(a, alpha, d)) is None
    assert closed_form_of(chain_from_preset('three_link')) is None  # 3 joints
    prismatic = DHChain(a=UR10[0], alpha=UR10[1], d=UR10[2], theta=[0.0] * 6,
                        joint_types=['prismatic'] + ['revolute'] * 5)
    assert closed_form_of(prismatic) is None


# -- every branch ----------------------------------------------------------------------------

ARMS = {'ur5e': lambda: chain_from_preset('ur5e'), 'ur10': lambda: dh(*UR10),
        'puma': lambda: dh(*PUMA), 'meet12': lambda: dh(*MEET_12),
        'meet23': lambda: dh(*MEET_23), 'ur5-urdf': lambda: urdf_chain('ur5'),
        'z1-urdf': lambda: urdf_chain('z1'), 'kinova-urdf': lambda: urdf_chain('kinova'),
        'panda-6': panda_without_joint_7}


@pytest.mark.parametrize('name', ARMS)
def test_every_branch_reaches_the_target_and_the_true_configuration_is_one(name):
    chain = ARMS[name]()
    rng = np.random.default_rng(7)
    for _ in range(40):
        q_true = random_inside(rng, chain)
        T = chain.forward_kinematics(q_true)
        result = closed_form_solutions(chain, T, random_inside(rng, chain))
        assert_solutions(chain, result, T)
        assert contains(result.q, q_true)
        assert result.singular == ''


def cropped_urdf(name, path):
    """Write the chain of URDF arm name alone (no meshes) to path, as eaik reads a URDF."""
    file, base, tip, _ = URDF_ARMS[name]
    root = ET.fromstring((DATA / file).read_text())
    joints = {j.find('child').get('link'): j for j in root.findall('joint')}
    links, keep = [tip], []
    while links[-1] != base:
        keep.append(joints[links[-1]])
        links.append(keep[-1].find('parent').get('link'))
    for element in list(root):
        if not (element.tag == 'link' and element.get('name') in links or element in keep):
            root.remove(element)
    for link in root.findall('link'):
        for shape in link.findall('visual') + link.findall('collision'):
            link.remove(shape)
    ET.ElementTree(root).write(path)


class Eaik:
    """eaik's robot for six of our joints: fk(q) and ik(T) -> (Q, least squares flags)."""

    def __init__(self, robot, locked=False):
        self.robot, self.locked = robot, locked  # locked: a 7th joint fixed at 0 (its column)

    def fk(self, q):
        return self.robot.fwdKin(np.append(q, 0.0) if self.locked else np.asarray(q))

    def ik(self, T):
        solution = self.robot.IK(T)
        Q = np.asarray(solution.Q, dtype=np.float64).reshape(-1, 7 if self.locked else 6)
        return Q[:, :6], solution.is_LS


def eaik_solver(name, tmp_path):
    """Return (our chain, eaik's robot, B): eaik's pose of q is ours times B."""
    if name.endswith('-urdf') or name == 'panda-6':
        file = name[:-len('-urdf')] if name != 'panda-6' else 'panda-7'
        path = tmp_path / f'{file}.urdf'
        cropped_urdf(file, path)
        if name == 'panda-6':  # eaik's lock of joint 7 at 0, as panda_without_joint_7
            chain, robot = panda_without_joint_7(), Eaik(UrdfRobot(str(path), fixed_axes=[
                (6, 0.0)]), locked=True)
        else:
            chain, robot = urdf_chain(file), Eaik(UrdfRobot(str(path)))
    else:
        chain = ARMS[name]()
        robot = Eaik(DhRobot(np.array(chain.alpha), np.array(chain.a), np.array(chain.d)))
    zero = np.zeros(6)
    B = np.linalg.inv(chain.forward_kinematics(zero)) @ robot.fk(zero)
    q = np.linspace(-1.0, 1.0, 6)
    np.testing.assert_allclose(chain.forward_kinematics(q) @ B, robot.fk(q), atol=1e-9)
    return chain, robot, B


@pytest.mark.parametrize('name', ['ur5e', 'ur10', 'puma', 'meet12', 'ur5-urdf', 'z1-urdf',
                                  'kinova-urdf', 'panda-6'])
def test_the_branches_are_those_of_eaik(name, tmp_path):
    """Every exact solution of eaik inside the limits is one of ours, and ours are all its."""
    chain, robot, B = eaik_solver(name, tmp_path)
    rng = np.random.default_rng(11)
    for _ in range(40):
        T = chain.forward_kinematics(random_inside(rng, chain))
        ours = closed_form_solutions(chain, T, np.zeros(6)).q
        reference = []
        for q, least_squares in zip(*robot.ik(T @ B)):
            q = np.asarray(q, dtype=np.float64)
            position, angle = pose_errors(chain.forward_kinematics(q), T)
            if least_squares or max(position, angle) > 1e-9:
                continue
            shifted = q[:, None] + TURN * np.arange(-3, 4)  # each joint, some turns
            fits = (shifted >= chain.lower_limits[:, None]) & (
                shifted <= chain.upper_limits[:, None])
            if fits.any(axis=1).all() and not contains(reference, q):
                reference.append(q)  # (some turns put it inside the limits)
        assert all(contains(ours, q) for q in reference)
        assert all(contains(reference, q) for q in ours)


@pytest.mark.parametrize('name', ['ur5e', 'kinova-urdf'])
def test_the_numerical_solvers_answer_is_one_of_the_branches(name):
    chain = ARMS[name]()
    rng = np.random.default_rng(3)
    for _ in range(10):
        T = chain.forward_kinematics(random_inside(rng, chain))
        seed = random_inside(rng, chain)
        numerical = inverse_kinematics(chain, T, seed, solver='numerical', tolerance=1e-12)
        assert numerical.success and numerical.solver == 'numerical'
        assert contains(closed_form_solutions(chain, T, seed).q, numerical.q, 1e-8)


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(['ur10', 'puma', 'meet12', 'meet23']),
       st.lists(st.floats(-PI, PI), min_size=6, max_size=6),
       st.lists(st.floats(0.05, 0.6), min_size=6, max_size=6))
def test_any_chain_of_the_geometry_is_solved(kind, q_true, lengths):
    """Random lengths of each solvable geometry: detected, and the true configuration found."""
    a, alpha, d = (np.array(v, dtype=np.float64) for v in {
        'ur10': UR10, 'puma': PUMA, 'meet12': MEET_12, 'meet23': MEET_23}[kind])
    scale = np.array(lengths)
    chain = dh(a * scale, alpha, d * scale[::-1])
    assert closed_form_of(chain) is not None
    T = chain.forward_kinematics(q_true)
    result = closed_form_solutions(chain, T, np.zeros(6))
    assert_solutions(chain, result, T)
    # A singular target's solutions are a family, one of them returned; within ~1e-3 rad of
    # the wrist singularity (q5 = 0 or pi in these tables) the branches are ill-conditioned.
    if not result.singular and abs(math.sin(q_true[4])) > 1e-3:
        assert contains(result.q, q_true, 1e-5)
    assert len(result.q) > 0


#: KUKA iiwa-like (SRS) DH tables: axes 1-2 and 2-3 meet at the shoulder, 5-6-7 at the wrist;
#: with axes 2 and 3, and 3 and 4, 5 and 3 cm apart only joint 3, between the others, can be
#: searched (without it axes 1 and 2 meet: a spherical shoulder, axis 4 the elbow).
IIWA = ([0.0] * 7, [-PI / 2, PI / 2, PI / 2, -PI / 2, -PI / 2, PI / 2, 0.0],
        [0.36, 0.0, 0.42, 0.0, 0.4, 0.0, 0.126])
IIWA_LIMITS = np.radians([170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 175.0])


def iiwa(a=IIWA[0]):
    return dh(a, IIWA[1], IIWA[2], lower_limits=list(-IIWA_LIMITS),
              upper_limits=list(IIWA_LIMITS))


def offset_iiwa():
    return iiwa([0.0, 0.05, 0.03, 0.0, 0.0, 0.0, 0.0])


def test_an_srs_arm_searches_its_first_or_its_middle_joint():
    assert closed_form_of(iiwa()).label == 'closed form (spherical wrist, joint 1 searched)'
    closed = closed_form_of(offset_iiwa())
    assert (closed.label, closed.locked, closed.lock_at) == (
        'closed form (spherical wrist, joint 3 searched)', 2, 2)


SEVEN = {'panda-dh': lambda: chain_from_preset('panda'),
         'panda-urdf': lambda: urdf_chain('panda-7'), 'xarm7-urdf': xarm7, 'iiwa-dh': iiwa,
         'offset-iiwa-dh': offset_iiwa}


@pytest.mark.parametrize('name', SEVEN)
def test_a_seven_joint_arm_is_solved_through_its_searched_joint(name):
    """The searched joint takes values until the six others have solutions in the limits."""
    chain = SEVEN[name]()
    locked = closed_form_of(chain).locked
    rng = np.random.default_rng(17)
    middle = 0.5 * (chain.lower_limits + chain.upper_limits)
    for _ in range(40):
        q_true = random_inside(rng, chain)
        T = chain.forward_kinematics(q_true)
        result = closed_form_solutions(chain, T, middle)
        assert len(result.q) > 0
        assert_solutions(chain, result, T)
        assert np.ptp(result.q[:, locked]) <= 1e-4  # one value of it (polished: within 1e-4)
        # From the true configuration the searched joint's first value is its own: the true
        # configuration is one of the branches there (not so the xArm7's near form: its
        # polish moves all seven joints, along the arm's self-motion, by up to a few 1e-3).
        if name != 'xarm7-urdf':
            assert contains(closed_form_solutions(chain, T, q_true).q, q_true, 1e-8)
    first = closed_form_solutions(chain, T, middle, nearest_only=True)
    np.testing.assert_array_equal(first.q, result.q[:1])


# -- singular targets, limits, whole turns -------------------------------------------------------

def test_a_wrist_singular_target_keeps_the_free_joint_at_the_seed():
    chain = chain_from_preset('ur5e')
    q = np.array([0.3, -1.0, 1.2, 0.4, 0.0, 0.6])  # q5 = 0: axis 6 parallel to axes 2-4
    T = chain.forward_kinematics(q)
    seed = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 1.5])
    result = closed_form_solutions(chain, T, seed)
    assert len(result.q) and 'joint(s) 6' in result.singular
    assert_solutions(chain, result, T)
    assert np.any(np.isclose(result.q[:, 5], 1.5))


def test_a_wrist_singular_target_the_seeds_free_angle_cannot_reach_is_solved():
    """At q5 = 0 joint 6 is free for the orientation but not for the arm: another is found."""
    a, alpha, d = (np.array(v) for v in UR10)
    scale = np.array([0.49911228, 0.26151064, 0.29541998, 0.11072003, 0.52233829, 0.56103106])
    chain = dh(a * scale, alpha, d * scale[::-1])
    q = np.array([-0.97532409, 2.62652332, 0.40157511, -2.42533535, 0.0, -0.37026304])
    T = chain.forward_kinematics(q)
    result = closed_form_solutions(chain, T, np.zeros(6))
    assert len(result.q) and 'joint(s) 6' in result.singular
    assert_solutions(chain, result, T)


def test_a_stretched_arm_has_the_solutions_that_exist():
    chain = chain_from_preset('ur5e')
    q = np.array([0.3, -1.0, 0.0, 0.4, 0.5, 0.6])  # q3 = 0: the elbow straight
    T = chain.forward_kinematics(q)
    result = closed_form_solutions(chain, T, np.zeros(6))
    assert_solutions(chain, result, T)
    assert contains(result.q, q, 1e-5)
    assert 0 < len(result.q) < 8  # the elbow-up and elbow-down branches of q are one


def test_a_wrist_centre_on_the_first_axis_keeps_joint_1_at_the_seed():
    chain = dh(*PUMA)
    q3 = 0.7

    def off_axis(q2):  # the wrist centre's distance from axis 1 (signed), at q1 = 0
        return chain.link_transforms([0.0, q2, q3, 0.0, 0.0, 0.0])[3][0, 3]

    q2 = brentq(off_axis, 0.0, PI, xtol=1e-300)
    q = np.array([0.0, q2, q3, 0.4, 0.5, 0.6])
    T = chain.forward_kinematics(q)
    seed = np.array([0.9, 0.0, 0.0, 0.0, 0.0, 0.0])
    result = closed_form_solutions(chain, T, seed)
    assert 'joint(s) 1' in result.singular
    assert_solutions(chain, result, T)
    assert len(result.q) and np.allclose(result.q[:, 0], 0.9)


def test_solutions_stay_inside_the_limits_and_move_towards_the_seed_by_whole_turns():
    a, alpha, d = (np.array(v) for v in UR10)
    lower, upper = np.full(6, -2 * TURN), np.full(6, 2 * TURN)
    chain = dh(a, alpha, d, lower_limits=lower, upper_limits=upper)
    q = np.array([0.3, -1.0, 1.2, 0.4, 0.5, 0.6])
    T = chain.forward_kinematics(q)
    seed = q + TURN * np.array([1, -1, 0, 1, 0, -1])
    result = closed_form_solutions(chain, T, seed)
    np.testing.assert_allclose(result.q[0], seed, atol=1e-9)
    narrow = dh(a, alpha, d, lower_limits=q - 0.1, upper_limits=q + 0.1)
    inside = closed_form_solutions(narrow, T, q)
    assert len(inside.q) == 1 and same_branch(inside.q[0], q)
    assert len(closed_form_solutions(dh(a, alpha, d, lower_limits=q + 0.1,
                                        upper_limits=q + 0.2), T, q).q) == 0


# -- through inverse_kinematics ----------------------------------------------------------------

def test_inverse_kinematics_answers_from_the_closed_form():
    chain = urdf_chain('kinova')
    rng = np.random.default_rng(5)
    T = np.stack([chain.forward_kinematics(random_inside(rng, chain)) for _ in range(4)])
    seeds = np.stack([random_inside(rng, chain) for _ in range(4)])
    batch = inverse_kinematics(chain, T, seeds)
    for k in range(4):
        one = inverse_kinematics(chain, T[k], seeds[k])
        assert one.solver == 'closed form (spherical wrist)' == batch.solver[k]
        assert one.success and one.iterations == 0 and one.restarts == 0 and one.note == ''
        np.testing.assert_array_equal(one.q, batch.q[k])
        every = closed_form_solutions(chain, T[k], seeds[k])
        np.testing.assert_array_equal(one.q, every.q[0])  # the branch nearest the seed
        everything = inverse_kinematics(chain, T[k], seeds[k], all_solutions=True)
        np.testing.assert_array_equal(everything.solutions, every.q)


def test_the_numerical_solver_answers_what_the_closed_form_does_not():
    chain = chain_from_preset('ur5e')
    T = chain.forward_kinematics(np.full(6, 0.4))
    far = T.copy()
    far[0, 3] += 5.0  # out of reach
    result = inverse_kinematics(chain, np.stack([T, far]), max_restarts=2)
    assert list(result.solver) == ['closed form (UR-type)', 'numerical']
    assert list(result.success) == [True, False] and result.position_error[1] > 3.0
    assert result.iterations[1] > 0
    assert inverse_kinematics(chain, T, position_only=True).solver == 'numerical'
    assert inverse_kinematics(chain, T, solver='numerical').solver == 'numerical'
    with pytest.raises(InputError, match="^solver: expected 'auto', 'numerical' or 'closed form'"):
        inverse_kinematics(chain, T, solver='analytic')


def test_the_closed_form_alone_answers_an_unsolved_target_with_the_seed():
    chain = chain_from_preset('ur5e')
    T = chain.forward_kinematics(np.full(6, 0.4))
    far = T.copy()
    far[0, 3] += 5.0
    seed = np.full(6, 0.1)
    result = inverse_kinematics(chain, np.stack([T, far]), seed, solver='closed form')
    assert list(result.success) == [True, False]
    assert list(result.solver) == ['closed form (UR-type)'] * 2
    assert result.note[1].startswith('no closed-form solution') and result.iterations[1] == 0
    np.testing.assert_array_equal(result.q[1], seed)
    position, angle = pose_errors(chain.forward_kinematics(seed), far)
    assert result.position_error[1] == pytest.approx(position, abs=1e-12)
    assert result.orientation_error[1] == pytest.approx(angle, abs=1e-9)
    with pytest.raises(InputError, match="^solver: 'closed form' needs a chain with one"):
        inverse_kinematics(chain_from_preset('three_link'), T, solver='closed form')
    with pytest.raises(InputError, match="^solver: 'closed form' needs"):
        inverse_kinematics(chain, T, solver='closed form', position_only=True)


def test_antiparallel_axes_base_tool_and_offsets_keep_the_closed_form():
    """Axes pointing either way (URDF <axis> signs), other base and tool frames, offsets."""
    text = (DATA / 'ur5_robot.urdf').read_text()
    elbow = text.index('<joint name="elbow_joint"')
    axis = text.index('<axis xyz="0 1 0"', elbow)
    flipped = text[:axis] + '<axis xyz="0 -1 0"' + text[axis + len('<axis xyz="0 1 0"'):]
    rng = np.random.default_rng(23)
    base = np.eye(4)
    base[:3, :3], base[:3, 3] = Rotation.from_rotvec([0.3, -0.2, 1.0]).as_matrix(), [1, 2, 0.5]
    arms = [parse_urdf(flipped).chain('base_link', 'tool0')]
    for name in ('ur5', 'kinova', 'panda-7'):
        chain = urdf_chain(name)
        joints = [joint if joint.kind == 'fixed' else joint._replace(
            axis=tuple(-np.asarray(joint.axis)), multiplier=-joint.multiplier,
            offset=float(rng.uniform(-1.0, 1.0))) if k % 2 else joint
            for k, joint in enumerate(chain.joints)]
        arms.append(Chain(joints, chain.joint_names, chain.lower_limits, chain.upper_limits,
                          base, chain.tool_transform))
    for chain in arms:
        assert closed_form_of(chain) is not None
        for _ in range(15):
            q_true = random_inside(rng, chain)
            T = chain.forward_kinematics(q_true)
            result = closed_form_solutions(chain, T, random_inside(rng, chain))
            assert_solutions(chain, result, T)
            assert len(result.q) > 0
            if chain.n_joints == 6:
                assert contains(result.q, q_true)
