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
Tests of pose_tools.core.kinematics.ik: IK reaches FK's poses, inside the limits.

The reference is forward kinematics itself (FK of random in-limit configurations gives
reachable targets) and, for the position and orientation errors, numpy and scipy formulas
written here (distance of translations, angle of the relative rotation).
"""

import math
import types
import warnings

from hypothesis import given, settings, strategies as st
from kinematics_samples import L1, L2, L3, PI, random_rigid
import numpy as np
from pose_tools import core
from pose_tools.core.kinematics import DHChain, IKResult, inverse_kinematics
from pose_tools.core.kinematics.chain import Chain, ChainJoint
from pose_tools.core.kinematics.ik import problem as ik_problem
import pytest
from scipy.spatial.transform import Rotation

TOL = 1e-10


def pose_errors(T_a, T_b):
    """Return (|t_a - t_b|, angle of R_a R_b^T) by numpy and scipy."""
    position = float(np.linalg.norm(T_a[:3, 3] - T_b[:3, 3]))
    angle = float(Rotation.from_matrix(T_a[:3, :3] @ T_b[:3, :3].T).magnitude())
    return position, angle


def random_inside(rng, chain, count=None):
    """Draw configurations uniformly inside the limits (+-pi, +-1 m where unlimited)."""
    prismatic = np.array([t == 'prismatic' for t in np.array(chain.joint_types)[
        chain.joint_link_indices]])
    span = np.where(prismatic, 1.0, PI)
    low = np.where(np.isfinite(chain.lower_limits), chain.lower_limits, -span)
    high = np.where(np.isfinite(chain.upper_limits), chain.upper_limits, span)
    return rng.uniform(low, high, None if count is None else (count, chain.n_joints))


def assert_solution(chain, result, T, tolerance=TOL, position_only=False):
    assert result.success
    assert np.all(result.q >= chain.lower_limits) and np.all(result.q <= chain.upper_limits)
    position, angle = pose_errors(chain.forward_kinematics(result.q), T)
    assert position <= tolerance
    assert result.position_error == pytest.approx(position, abs=1e-13)
    if not position_only:
        assert angle <= tolerance * 1.0001 + 1e-15
        assert result.orientation_error == pytest.approx(angle, abs=1e-12)


# -- presets -----------------------------------------------------------------------------------

@pytest.mark.parametrize('name', ['ur5e', 'panda'])
def test_presets_reach_random_reachable_targets(name):
    chain = core.chain_from_preset(name)
    rng = np.random.default_rng(13)
    for q_true in random_inside(rng, chain, 60):
        T = chain.forward_kinematics(q_true)
        result = inverse_kinematics(chain, T, random_inside(rng, chain), solver='numerical')
        assert isinstance(result, IKResult)
        assert_solution(chain, result, T)
        assert result.iterations >= 1 and result.restarts >= 0 and result.solutions is None


def test_default_seed_is_zero_or_the_middle_of_the_range():
    chain = core.chain_from_preset('panda')   # q4 = 0 is outside [-3.0718, -0.0698]
    T = chain.forward_kinematics([0.1, 0.2, 0.3, -1.5, 0.5, 1.0, 0.7])
    result = inverse_kinematics(chain, T)
    assert_solution(chain, result, T)
    seeded = inverse_kinematics(chain, T, [0, 0, 0, -(3.0718 + 0.0698) / 2, 0, 0, 0])
    np.testing.assert_array_equal(result.q, seeded.q)
    assert result.iterations == seeded.iterations


def test_three_link_position_only_reaches_positions():
    chain = core.chain_from_preset('three_link')
    rng = np.random.default_rng(3)
    for q_true in rng.uniform(-PI, PI, (40, 3)):
        T = chain.forward_kinematics(q_true)
        T_wrong = T.copy()
        T_wrong[:3, :3] = Rotation.random(random_state=rng).as_matrix()  # ignored
        seed = rng.uniform(-PI, PI, 3)
        result = inverse_kinematics(chain, T_wrong, seed, position_only=True)
        assert_solution(chain, result, T_wrong, position_only=True)
        # closed form of the preset (its YAML): the position of the solution
        q1, q2, q3 = result.q
        r = L2 * math.cos(q2) + L3 * math.cos(q2 + q3)
        np.testing.assert_allclose([r * math.cos(q1), r * math.sin(q1),
                                    L1 + L2 * math.sin(q2) + L3 * math.sin(q2 + q3)],
                                   T[:3, 3], atol=1e-10)
        assert np.all(np.abs(result.q - seed) <= PI)   # unlimited: the turn nearest the seed


def test_weights_select_the_checked_axes():
    """three_link, position and the rotation about the base z (yaw = q1) only."""
    chain = core.chain_from_preset('three_link')
    rng = np.random.default_rng(4)
    for q_true in rng.uniform(-PI, PI, (20, 3)):
        T = chain.forward_kinematics(q_true)
        result = inverse_kinematics(chain, T, rng.uniform(-PI, PI, 3),
                                    weights=[1, 1, 1, 0, 0, 0])
        assert_solution(chain, result, T, position_only=True)
        heavy = inverse_kinematics(chain, T, rng.uniform(-PI, PI, 3),
                                   weights=[10, 10, 10, 0, 0, 0])
        assert_solution(chain, heavy, T, position_only=True)


def test_default_weights_are_orientation_light_and_success_ignores_them():
    """Default (1, 1, 1, 0.1, 0.1, 0.1): the same runs as given; success is judged unweighted."""
    np.testing.assert_array_equal(core.IK_DEFAULT_WEIGHTS, [1, 1, 1, 0.1, 0.1, 0.1])
    with pytest.raises(ValueError):
        core.IK_DEFAULT_WEIGHTS[3] = 1.0   # read-only: no caller can change the default
    chain = core.chain_from_preset('ur5e')
    rng = np.random.default_rng(21)
    lower, upper = np.maximum(chain.lower_limits, -PI), np.minimum(chain.upper_limits, PI)
    differ = 0
    for _ in range(20):
        T = chain.forward_kinematics(rng.uniform(lower, upper))
        seed = rng.uniform(lower, upper)
        default = inverse_kinematics(chain, T, seed, seed=3, solver='numerical')
        given_weights = inverse_kinematics(chain, T, seed, seed=3, solver='numerical',
                                           weights=[1, 1, 1, 0.1, 0.1, 0.1])
        unit = inverse_kinematics(chain, T, seed, seed=3, weights=np.ones(6),
                                  solver='numerical')
        np.testing.assert_array_equal(default.q, given_weights.q)
        assert default.iterations == given_weights.iterations
        for result in (default, unit):   # both parts within 1e-10 whatever the weights
            assert_solution(chain, result, T)
        differ += default.iterations != unit.iterations
    assert differ >= 10   # the weights shape the search: other steps than unit weights


def test_solutions_of_limited_joints_stay_inside_and_unlimited_ones_wrap():
    chain = core.chain_from_preset('ur5e')
    rng = np.random.default_rng(8)
    for _ in range(20):
        q_true = rng.uniform(-PI, PI, 6)
        T = chain.forward_kinematics(q_true)
        # one turn away where the +-2 pi limits allow it; the elbow (+-pi) has no other turn
        seed = q_true - np.sign(q_true) * 2 * PI + rng.normal(0, 0.05, 6)
        seed[2] = q_true[2] + rng.normal(0, 0.05)
        result = inverse_kinematics(chain, T, seed)
        assert_solution(chain, result, T)
        # near the seed: the solution is the true one shifted by the seed's turns
        np.testing.assert_allclose(result.q, q_true + np.round((seed - q_true) / (2 * PI))
                                   * 2 * PI, atol=1e-8)


def test_narrow_limits_are_respected():
    chain = core.chain_from_preset('ur5e', lower_limits=[-1.0] * 6, upper_limits=[1.0] * 6)
    rng = np.random.default_rng(9)
    for q_true in rng.uniform(-1.0, 1.0, (20, 6)):
        T = chain.forward_kinematics(q_true)
        result = inverse_kinematics(chain, T, rng.uniform(-1.0, 1.0, 6))
        assert_solution(chain, result, T)


# -- random chains -----------------------------------------------------------------------------

@st.composite
def random_chains(draw):
    """Draw a 6-joint DHChain: random table, revolute and prismatic joints, base and tool."""
    seed = draw(st.integers(0, 2 ** 32 - 1))
    rng = np.random.default_rng(seed)
    n = 6
    types = ['prismatic' if rng.random() < 0.3 else 'revolute' for _ in range(n)]
    if draw(st.booleans()):
        types.append('fixed')
    m = len(types)
    chain = DHChain(a=rng.uniform(-0.5, 0.5, m), alpha=rng.uniform(-PI, PI, m),
                    d=rng.uniform(-0.5, 0.5, m), theta=rng.uniform(-PI, PI, m),
                    joint_types=types,
                    convention=draw(st.sampled_from(['standard', 'modified'])),
                    base_transform=random_rigid(rng), tool_transform=random_rigid(rng, 0.2),
                    lower_limits=[-0.5 if t == 'prismatic' else -PI for t in types[:n]],
                    upper_limits=[0.5 if t == 'prismatic' else PI for t in types[:n]])
    return chain, rng


# Derandomized: about 1 random chain in 3,000 needs more than 40 restarts (its targets are
# reached by under 10% of the runs), so fresh examples every run would fail now and then.
@settings(max_examples=40, deadline=None, derandomize=True, database=None)
@given(sample=random_chains())
def test_random_chains_reach_fk_targets(sample):
    chain, rng = sample
    q_true = random_inside(rng, chain)
    T = chain.forward_kinematics(q_true)
    result = inverse_kinematics(chain, T, random_inside(rng, chain), max_restarts=40)
    assert_solution(chain, result, T)


def test_prismatic_only_chain_is_solved_exactly():
    """Three orthogonal sliders: the error is linear in q, a few damped steps solve it."""
    chain = DHChain(a=[0, 0, 0], alpha=[-PI / 2, -PI / 2, 0], d=[0, 0, 0],
                    theta=[0, -PI / 2, 0], joint_types=['prismatic'] * 3,
                    lower_limits=[-1, -1, -1], upper_limits=[1, 1, 1])
    T = chain.forward_kinematics([0.3, -0.2, 0.7])
    result = inverse_kinematics(chain, T, position_only=True)
    assert_solution(chain, result, T, position_only=True)
    np.testing.assert_allclose(result.q, [0.3, -0.2, 0.7], atol=1e-12)
    assert result.iterations <= 6 and result.restarts == 0


def test_chain_without_variables_gives_its_one_pose():
    """A chain of fixed joints only (a URDF tip rigidly on its base): q is empty."""
    origin = np.eye(4)
    origin[:3, 3] = (0.1, 0.2, 0.3)
    chain = Chain([ChainJoint('f', 'fixed', origin)], [])
    at = inverse_kinematics(chain, origin)
    assert at.success and at.q.shape == (0,) and at.position_error == 0.0
    away = inverse_kinematics(chain, np.stack([np.eye(4), origin]), max_restarts=2)
    np.testing.assert_array_equal(away.success, [False, True])
    np.testing.assert_allclose(away.position_error, [math.sqrt(0.14), 0.0])


# -- unreachable targets -----------------------------------------------------------------------

def test_target_beyond_reach_gives_the_closest_pose():
    """three_link: beyond reach, the arm points straight at the target (l2 + l3 from joint 2)."""
    chain = core.chain_from_preset('three_link')
    target = np.eye(4)
    target[:3, 3] = (3.0, 4.0, L1)       # in the shoulder plane, 5 m from the shoulder
    result = inverse_kinematics(chain, target, [0.5, 0.1, 0.1], position_only=True,
                                max_restarts=3)
    assert result.success is False or result.success == np.False_
    T = chain.forward_kinematics(result.q)
    position, _ = pose_errors(T, target)
    assert result.position_error == pytest.approx(position, abs=1e-12)
    # the failed runs end in a polishing run from the best point: the closest pose, not
    # just where a run stalled
    assert position == pytest.approx(5.0 - (L2 + L3), abs=1e-9)
    np.testing.assert_allclose(T[:3, 3], [0.6 * (L2 + L3), 0.8 * (L2 + L3), L1], atol=1e-6)
    assert result.restarts == 3


def test_targets_beyond_reach_in_a_batch_give_the_closest_poses():
    """The batch polishes its failures as the single path does (three_link, as above)."""
    chain = core.chain_from_preset('three_link')
    targets = np.stack([np.eye(4)] * 20)
    angles = np.linspace(-3.0, 3.0, 20)
    targets[:, 0, 3] = 5 * np.cos(angles)
    targets[:, 1, 3] = 5 * np.sin(angles)
    targets[:, 2, 3] = L1
    result = inverse_kinematics(chain, targets, position_only=True, max_restarts=2)
    assert not result.success.any()
    reached = chain.forward_kinematics(result.q)[:, :3, 3]
    np.testing.assert_allclose(np.linalg.norm(reached - targets[:, :3, 3], axis=1),
                               5.0 - (L2 + L3), atol=1e-9)
    np.testing.assert_allclose(result.position_error, 5.0 - (L2 + L3), atol=1e-9)
    np.testing.assert_allclose(reached[:, :2] * 5 / (L2 + L3), targets[:, :2, 3], atol=1e-5)


def test_unreachable_orientation_reports_its_error():
    """three_link cannot turn its tool about its own x axis (no wrist)."""
    chain = core.chain_from_preset('three_link')
    T = chain.forward_kinematics([0.2, 0.3, 0.4])
    target = T @ np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1.0]])
    result = inverse_kinematics(chain, target, max_restarts=2)
    assert not result.success
    position, angle = pose_errors(chain.forward_kinematics(result.q), target)
    assert result.position_error == pytest.approx(position, abs=1e-12)
    assert result.orientation_error == pytest.approx(angle, abs=1e-12)
    assert angle > 0.1


@pytest.mark.parametrize('name', ['three_link', 'ur5e', 'panda'])
def test_hostile_valid_input_raises_no_floating_point_warning(name):
    """Targets from 1e-12 m to 1e4 m or at the seed, far seeds, zero weights: no warning."""
    chain = core.chain_from_preset(name)
    rng = np.random.default_rng(17)
    T = np.stack([np.eye(4)] * 12)
    T[:, :3, :3] = Rotation.random(12, random_state=17).as_matrix()
    T[:, :3, 3] = rng.normal(size=(12, 3)) * np.logspace(-12, 4, 12)[:, None]
    weights = [None, (1.0, 1.0, 1.0, 0.0, 0.0, 0.0), (1e3, 0.0, 1e-6, 1.0, 0.0, 1.0)]
    with warnings.catch_warnings(), np.errstate(all='raise'):
        warnings.simplefilter('error')
        for k, w in enumerate(weights):
            seeds = rng.uniform(-1e3, 1e3, (12, chain.n_joints))
            seeds[1] = 0.0
            T[1] = chain.forward_kinematics(seeds[1])   # reached at the seed: zero error
            options = {'weights': w, 'max_restarts': 2, 'max_iterations': 30,
                       'tolerance': 10.0 ** -(5 + 5 * k)}
            batch = inverse_kinematics(chain, T, seeds, **options)
            single = inverse_kinematics(chain, T[k], seeds[k], **options)
            assert np.isfinite(batch.q).all() and np.isfinite(single.q).all()
            assert np.isfinite(batch.position_error).all()


@pytest.mark.parametrize('count', [3, 40])
def test_normal_equations_of_few_and_many_runs(count):
    """G = X W X^T holds J^T W J, J^T W e and e^T W e of each run (floats and rows alike)."""
    from pose_tools.core.kinematics.ik import problem, steps
    chain = core.chain_from_preset('panda')
    rng = np.random.default_rng(3)
    Q = random_inside(rng, chain, count)
    T = chain.forward_kinematics(random_inside(rng, chain, count))
    weights = rng.uniform(0.5, 2.0, 6)
    options = {'position_only': False, 'weights': weights, 'tolerance': TOL,
               'max_iterations': 100, 'max_restarts': 0, 'seed': 0, 'timeout': None,
               'all_solutions': False, 'nearest': False}
    described = problem.problem_of(chain, T, Q, options)
    e, G = steps.evaluate(described, np.arange(count), np.ascontiguousarray(Q.T))
    n = chain.n_joints
    for k in (0, count // 2, count - 1):
        reached = chain.forward_kinematics(Q[k])
        rotation = Rotation.from_matrix(T[k, :3, :3] @ reached[:3, :3].T).as_rotvec()
        twist = np.concatenate([T[k, :3, 3] - reached[:3, 3], rotation])
        np.testing.assert_allclose(e[:, k], twist, atol=1e-12)
        J = chain.jacobian(Q[k])
        np.testing.assert_allclose(G[:n, :n, k], J.T @ np.diag(weights) @ J, atol=1e-12)
        np.testing.assert_allclose(G[:n, n, k], J.T @ (weights * twist), atol=1e-12)
        np.testing.assert_allclose(G[n, n, k], twist @ (weights * twist), atol=1e-12)


def test_single_target_is_a_batch_of_one():
    """A (4, 4) target and the same target as a batch of one give the same bits."""
    chain = core.chain_from_preset('panda')
    rng = np.random.default_rng(11)
    T = chain.forward_kinematics(random_inside(rng, chain, 8))
    far = np.eye(4)
    far[:3, 3] = (3.0, 0.0, 0.0)
    for target in [*T, far]:
        seed = random_inside(rng, chain)
        single = inverse_kinematics(chain, target, seed, seed=5)
        batch = inverse_kinematics(chain, target[None], seed[None], seed=5)
        np.testing.assert_array_equal(single.q, batch.q[0])
        assert (single.success, single.iterations, single.restarts) == (
            batch.success[0], batch.iterations[0], batch.restarts[0])
        assert single.position_error == batch.position_error[0]
        assert single.orientation_error == batch.orientation_error[0]
        assert isinstance(single.success, bool) and isinstance(single.iterations, int)


@pytest.mark.parametrize('name', ['three_link', 'ur5e', 'panda'])
def test_a_batch_gives_each_target_its_single_result(name):
    """
    One stopping rule and per-target restarts: a target ends in a batch as it does alone.

    Reachable targets (some need restarts) and unreachable ones, in a batch and one call
    each with the same seeds: the same success, iterations, restarts and configurations
    (the same bits in a batch of fewer than 256 runs).
    """
    chain = core.chain_from_preset(name)
    rng = np.random.default_rng(5)
    T = chain.forward_kinematics(random_inside(rng, chain, 40))
    far = np.stack([np.eye(4)] * 2)
    far[:, :3, 3] = [(3.0, 0.5, 0.2), (-0.1, 4.0, 1.0)]
    T = np.concatenate([T, far])
    seeds = random_inside(rng, chain, len(T))
    batch = inverse_kinematics(chain, T, seeds, seed=4, max_restarts=5, solver='numerical')
    singles = [inverse_kinematics(chain, T[i], seeds[i], seed=4, max_restarts=5,
                                  solver='numerical')
               for i in range(len(T))]
    np.testing.assert_array_equal(batch.success, [s.success for s in singles])
    np.testing.assert_array_equal(batch.iterations, [s.iterations for s in singles])
    np.testing.assert_array_equal(batch.restarts, [s.restarts for s in singles])
    np.testing.assert_array_equal(batch.q, [s.q for s in singles])
    assert (batch.restarts[:40] > 0).any() and not batch.success[40:].any()
    # reordered, the batch gives each target the same answer
    order = rng.permutation(len(T))
    shuffled = inverse_kinematics(chain, T[order], seeds[order], seed=4, max_restarts=5,
                                  solver='numerical')
    np.testing.assert_array_equal(shuffled.q, batch.q[order])
    np.testing.assert_array_equal(shuffled.iterations, batch.iterations[order])


def test_restarts_run_ahead_without_changing_any_result(monkeypatch):
    """Restarts that run before their turn (rows to spare) change the time, nothing else."""
    from pose_tools.core.kinematics.ik import solver
    chain = core.chain_from_preset('panda')
    rng = np.random.default_rng(9)
    T = chain.forward_kinematics(random_inside(rng, chain, 30))
    far = np.eye(4)
    far[:3, 3] = (3.0, 0.0, 0.0)
    T = np.concatenate([T, far[None]])
    seeds = random_inside(rng, chain, len(T))
    ahead = inverse_kinematics(chain, T, seeds, max_restarts=8, solver='numerical')
    one = inverse_kinematics(chain, T[-1], seeds[-1], max_restarts=8, all_solutions=True,
                             solver='numerical')
    monkeypatch.setattr(solver, '_SPARE_ROWS', 0)   # every restart waits for its turn
    in_turn = inverse_kinematics(chain, T, seeds, max_restarts=8, solver='numerical')
    for field in ('q', 'success', 'position_error', 'iterations', 'restarts'):
        np.testing.assert_array_equal(getattr(ahead, field), getattr(in_turn, field))
    assert (ahead.restarts >= 2).sum() >= 2
    again = inverse_kinematics(chain, T[-1], seeds[-1], max_restarts=8, all_solutions=True,
                               solver='numerical')
    np.testing.assert_array_equal(one.q, again.q)
    assert (one.iterations, one.restarts) == (again.iterations, again.restarts)


def _unit(v):
    return np.asarray(v, dtype=float) / np.linalg.norm(v)


def mimic_chain():
    """
    Return a URDF-style Chain: arbitrary axes, a fixed joint, a slider and a mimic joint.

    Six variables; the last revolute joint follows variable 1 (``0.5 q1 + 0.2``).
    """
    rng = np.random.default_rng(21)
    axes = [_unit(rng.normal(size=3)) for _ in range(6)]
    joints = [
        ChainJoint('j0', 'revolute', random_rigid(rng, 0.3), axes[0], 0, child='l0'),
        ChainJoint('j1', 'revolute', random_rigid(rng, 0.3), axes[1], 1, child='l1'),
        ChainJoint('j2', 'prismatic', random_rigid(rng, 0.3), axes[2], 2, child='l2'),
        ChainJoint('f', 'fixed', random_rigid(rng, 0.3), child='lf'),
        ChainJoint('j3', 'revolute', random_rigid(rng, 0.3), axes[3], 3, child='l3'),
        ChainJoint('j4', 'revolute', random_rigid(rng, 0.3), axes[4], 4, child='l4'),
        ChainJoint('j5', 'revolute', random_rigid(rng, 0.3), axes[5], 5, child='l5'),
        ChainJoint('m', 'revolute', random_rigid(rng, 0.3), (0.0, 0.0, 1.0), 1, 0.5, 0.2,
                   child='lm'),
    ]
    return Chain(joints, ['q0', 'q1', 'q2', 'q3', 'q4', 'q5'],
                 lower_limits=[-PI, -2.0, -0.3, -PI, -2.5, -np.inf],
                 upper_limits=[PI, 2.0, 0.4, PI, 2.5, np.inf],
                 tool_transform=random_rigid(rng, 0.1))


def test_urdf_style_chain_with_a_mimic_joint_is_solved():
    chain = mimic_chain()
    rng = np.random.default_rng(8)
    lower = np.maximum(chain.lower_limits, -PI)
    upper = np.minimum(chain.upper_limits, PI)
    Q = rng.uniform(lower, upper, (15, chain.n_joints))
    T = chain.forward_kinematics(Q)
    seeds = rng.uniform(lower, upper, (15, chain.n_joints))
    batch = inverse_kinematics(chain, T, seeds, max_restarts=40)
    assert batch.success.all()
    for i in range(15):
        single = inverse_kinematics(chain, T[i], seeds[i], max_restarts=40)
        assert_solution(chain, single, T[i])
        np.testing.assert_array_equal(single.q, batch.q[i])


# -- batches -----------------------------------------------------------------------------------

@pytest.mark.parametrize('name', ['ur5e', 'panda'])
def test_batch_matches_singles(name):
    chain = core.chain_from_preset(name)
    rng = np.random.default_rng(21)
    Q = random_inside(rng, chain, 40)
    T = chain.forward_kinematics(Q)
    far = np.eye(4)
    far[:3, 3] = (5.0, 0.0, 0.0)
    T = np.concatenate([T, far[None]])
    seeds = random_inside(rng, chain, len(T))
    batch = inverse_kinematics(chain, T, seeds)
    assert batch.q.shape == (41, chain.n_joints) and batch.success.shape == (41,)
    singles = [inverse_kinematics(chain, T[i], seeds[i]) for i in range(41)]
    np.testing.assert_array_equal(batch.success, [s.success for s in singles])
    assert batch.success[:40].all() and not batch.success[40]
    assert batch.restarts[40] == 20 and singles[40].restarts == 20
    for i in range(41):
        position, angle = pose_errors(chain.forward_kinematics(batch.q[i]), T[i])
        assert batch.position_error[i] == pytest.approx(position, abs=1e-12)
        assert batch.orientation_error[i] == pytest.approx(angle, abs=1e-12)
        assert np.all(batch.q[i] >= chain.lower_limits)
        assert np.all(batch.q[i] <= chain.upper_limits)
    assert batch.position_error[:40].max() <= TOL
    assert batch.orientation_error[:40].max() <= TOL
    # the far target's closest pose is about as far as the single solve's (other restarts
    # may end in another local minimum)
    assert batch.position_error[40] == pytest.approx(singles[40].position_error, abs=1e-2)


def test_batch_restarts_stay_within_max_restarts():
    """
    A target whose run fails restarts, up to max_restarts times.

    Every target makes at most max_restarts restarts (an unreachable one exactly that
    many), and each reachable one ends with a success.
    """
    chain = core.chain_from_preset('panda')
    rng = np.random.default_rng(5)
    T = chain.forward_kinematics(random_inside(rng, chain, 30))
    far = np.eye(4)
    far[:3, 3] = (3.0, 0.0, 0.0)
    T = np.concatenate([T, np.stack([far] * 3)])
    for max_restarts in (0, 1, 7):
        result = inverse_kinematics(chain, T, random_inside(rng, chain, len(T)),
                                    max_restarts=max_restarts, solver='numerical')
        assert result.restarts.max() <= max_restarts
        np.testing.assert_array_equal(result.restarts[30:], max_restarts)
        assert not result.success[30:].any()
        assert np.all(result.iterations >= result.restarts + 1)
        if max_restarts == 7:
            assert result.success[:30].all()
            assert result.position_error[:30].max() <= TOL
            assert result.orientation_error[:30].max() <= TOL
    reached = chain.forward_kinematics(result.q[30:])
    # the closest poses of the far target: the arm stretched towards it
    np.testing.assert_allclose(result.position_error[30:],
                               np.linalg.norm(reached[:, :3, 3] - far[:3, 3], axis=1),
                               atol=1e-12)


def test_big_batch_restarts_that_wait_to_join_all_run():
    """
    In a batch of more than 2048 runs, restarts wait to join until they are many.

    None is lost while it waits: every target ends solved or with all max_restarts restarts
    made, an unreachable one with its closest pose.
    """
    chain = core.chain_from_preset('ur5e')
    rng = np.random.default_rng(8)
    count = 3000  # > _WAIT_ROWS (2048) runs at the start
    T = chain.forward_kinematics(random_inside(rng, chain, count))
    far = np.eye(4)
    far[:3, 3] = (3.0, 0.0, 0.0)
    T = np.concatenate([T, np.stack([far] * 5)])
    result = inverse_kinematics(chain, T, random_inside(rng, chain, len(T)), solver='numerical')
    assert (result.success | (result.restarts == 20)).all()  # 20: the default max_restarts
    assert result.restarts.max() <= 20 and (result.restarts[:count] > 0).any()
    assert result.success[:count].mean() >= 0.999
    solved = result.success
    assert result.position_error[solved].max() <= TOL
    assert result.orientation_error[solved].max() <= TOL
    assert (result.q >= chain.lower_limits).all() and (result.q <= chain.upper_limits).all()
    assert not result.success[count:].any()
    reached = chain.forward_kinematics(result.q[count:])
    np.testing.assert_allclose(result.position_error[count:],
                               np.linalg.norm(reached[:, :3, 3] - far[:3, 3], axis=1),
                               atol=1e-12)


def test_batch_with_one_seed_and_without_seed():
    chain = core.chain_from_preset('ur5e')
    Q = random_inside(np.random.default_rng(2), chain, 10)
    T = chain.forward_kinematics(Q)
    for seed in (None, np.zeros(6)):
        result = inverse_kinematics(chain, T, seed)
        assert result.success.all()
        np.testing.assert_allclose(chain.forward_kinematics(result.q), T, atol=1e-9)


def test_same_seed_same_result_and_generator_seeds():
    chain = core.chain_from_preset('panda')
    T = chain.forward_kinematics(random_inside(np.random.default_rng(5), chain, 8))
    a = inverse_kinematics(chain, T, seed=7)
    b = inverse_kinematics(chain, T, seed=7)
    np.testing.assert_array_equal(a.q, b.q)
    c = inverse_kinematics(chain, T, seed=np.random.default_rng(7))
    np.testing.assert_array_equal(a.q, c.q)


# -- all solutions -----------------------------------------------------------------------------

def test_all_solutions_are_distinct_sorted_and_solve_the_target():
    chain = core.chain_from_preset('ur5e', lower_limits=[-PI] * 6, upper_limits=[PI] * 6)
    q_true = np.array([0.3, -1.0, 1.2, -0.5, 1.1, 0.4])
    T = chain.forward_kinematics(q_true)
    seed = q_true + 0.05
    result = inverse_kinematics(chain, T, seed, all_solutions=True, max_restarts=60,
                                solver='numerical')
    sols = result.solutions
    assert sols.ndim == 2 and sols.shape[1] == 6
    assert 2 <= len(sols) <= 8          # a UR arm has at most 8 solutions per pose
    distances = np.linalg.norm(sols - seed, axis=1)
    assert np.all(np.diff(distances) >= 0.0)
    np.testing.assert_array_equal(result.q, sols[0])
    np.testing.assert_allclose(sols[0], q_true, atol=1e-8)   # the seed's own solution
    for i, q in enumerate(sols):
        position, angle = pose_errors(chain.forward_kinematics(q), T)
        assert position <= TOL and angle <= TOL * 1.0001
        for other in sols[:i]:
            difference = np.abs((q - other + PI) % (2 * PI) - PI)
            assert difference.max() > core.SOLUTION_TOLERANCE
    assert result.restarts == 60


def test_all_solutions_include_a_solution_only_the_last_run_found():
    """
    A success of the polishing run alone is the answer's one solution.

    Every run failed and the last one from the best point met the tolerance (make fuzz
    found such an answer with success and no solutions).
    """
    chain = core.chain_from_preset('three_link')
    target = np.eye(4)
    target[:3, 3] = (0.2961672497384696, 0.14479191578039316, 0.7611717859869739)
    for tolerance in (1e-300, 1e-15, 1e-10):
        result = inverse_kinematics(chain, target, position_only=True, tolerance=tolerance,
                                    max_restarts=2, all_solutions=True)
        assert result.success
        assert len(result.solutions) >= 1
        np.testing.assert_array_equal(result.q, result.solutions[0])
        assert result.position_error <= tolerance


def test_all_solutions_count_angles_a_whole_turn_apart_once():
    """The README's UR5e pose has wrist joints at +-pi: each solution once, modulo 2 pi."""
    chain = core.chain_from_preset('ur5e')
    T = np.array([[0.0, 1.0, 0.0, -0.4919], [1.0, 0.0, 0.0, -0.1333],
                  [0.0, 0.0, -1.0, 0.4879], [0.0, 0.0, 0.0, 1.0]])
    seed = np.array([0.0, -1.5, 1.5, -1.5, -1.5, 0.0])
    result = inverse_kinematics(chain, T, seed, all_solutions=True, max_restarts=100)
    sols = result.solutions
    assert 2 <= len(sols) <= 8, sols
    for i, q in enumerate(sols):
        for other in sols[:i]:
            difference = np.abs((q - other + PI) % (2 * PI) - PI)
            assert difference.max() > core.SOLUTION_TOLERANCE, (q, other)


def test_all_solutions_of_a_batch_is_refused():
    chain = core.chain_from_preset('ur5e')
    T = chain.forward_kinematics(np.zeros((2, 6)))
    with pytest.raises(core.InputError) as info:
        inverse_kinematics(chain, T, all_solutions=True)
    assert info.value.field == 'all_solutions'


# -- timeout -----------------------------------------------------------------------------------

class _Clock:
    """
    The solver's clock, read through ``time.perf_counter`` of ik/problem.py.

    It reads 0 for the deadline and the first ``checks`` checks, then infinity: the
    timeout is over after exactly ``checks`` checks, whatever the machine's speed.
    """

    def __init__(self, checks):
        self.reads, self.checks = 0, checks

    def perf_counter(self):
        self.reads += 1
        return 0.0 if self.reads <= self.checks + 1 else math.inf


def _timed_solve(monkeypatch, checks, target, **options):
    """Solve with a timeout that ends after ``checks`` checks; return (result, clock)."""
    clock = _Clock(checks)
    monkeypatch.setattr(ik_problem, 'time',
                        types.SimpleNamespace(perf_counter=clock.perf_counter))
    options.setdefault('solver', 'numerical')
    result = inverse_kinematics(core.chain_from_preset('panda'), target, timeout=0.01,
                                **options)
    monkeypatch.undo()
    return result, clock


def test_timeout_ends_the_search_with_the_best_so_far(monkeypatch):
    chain = core.chain_from_preset('panda')
    far = np.eye(4)
    far[:3, 3] = (3.0, 0.0, 0.0)   # out of reach: without a timeout, all 200 restarts run
    seed = np.array([0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0])
    assert inverse_kinematics(chain, far, seed, max_restarts=200).restarts == 200
    seed_error, _ = pose_errors(chain.forward_kinematics(seed), far)
    steps = []
    for checks in (0, 20, 100):
        result, clock = _timed_solve(monkeypatch, checks, far, q_seed=seed, max_restarts=200)
        assert clock.reads == checks + 2   # the deadline, the checks, the one past it: no more
        assert not result.success and result.restarts < 200
        position, _ = pose_errors(chain.forward_kinematics(result.q), far)
        assert result.position_error == pytest.approx(position, abs=1e-12)
        steps.append(result.iterations)
        if checks == 0:   # over before the first step: the seed, untouched
            assert result.restarts == 0
            np.testing.assert_array_equal(result.q, seed)
            assert result.position_error == pytest.approx(seed_error, abs=1e-12)
    assert 0 == steps[0] < steps[1] < steps[2]   # the search goes on until the timeout


def test_timeout_ends_a_batch_search(monkeypatch):
    far = np.eye(4)
    far[:3, 3] = (3.0, 0.0, 0.0)
    batch, clock = _timed_solve(monkeypatch, 20, np.stack([far] * 50), max_restarts=200)
    assert clock.reads == 22
    assert not batch.success.any()
    assert (batch.restarts < 200).all() and (batch.iterations > 0).all()


# -- bad input ---------------------------------------------------------------------------------

def _bad_cases():
    T = np.eye(4)
    not_rigid = np.eye(4)
    not_rigid[0, 0] = 2.0
    nan = np.eye(4)
    nan[0, 3] = math.nan
    bottom = np.eye(4)
    bottom[3, 0] = 1.0
    return [
        ('T_target', {'T_target': nan}),
        ('T_target', {'T_target': not_rigid}),
        ('T_target', {'T_target': bottom}),
        ('T_target', {'T_target': np.eye(3)}),
        ('T_target', {'T_target': 'pose'}),
        ('q_seed', {'T_target': T, 'q_seed': [0.0] * 5}),
        ('q_seed', {'T_target': T, 'q_seed': [0.0, 0.0, math.nan, 0.0, 0.0, 0.0]}),
        ('q_seed', {'T_target': T, 'q_seed': np.zeros((2, 6))}),
        ('q_seed', {'T_target': np.stack([T] * 3), 'q_seed': np.zeros((2, 6))}),
        ('weights', {'T_target': T, 'weights': [1, 1, 1]}),
        ('weights', {'T_target': T, 'weights': [1, 1, 1, 1, 1, -1]}),
        ('weights', {'T_target': T, 'weights': [1, 1, 1, 1, math.inf, 1]}),
        ('weights', {'T_target': T, 'weights': [0] * 6}),
        ('weights', {'T_target': T, 'weights': [0, 0, 0, 1, 1, 1], 'position_only': True}),
        ('tolerance', {'T_target': T, 'tolerance': 0.0}),
        ('tolerance', {'T_target': T, 'tolerance': math.nan}),
        ('tolerance', {'T_target': T, 'tolerance': 'small'}),
        ('max_iterations', {'T_target': T, 'max_iterations': 0}),
        ('max_iterations', {'T_target': T, 'max_iterations': 2.5}),
        ('max_restarts', {'T_target': T, 'max_restarts': -1}),
        ('timeout', {'T_target': T, 'timeout': -1.0}),
        ('timeout', {'T_target': T, 'timeout': math.nan}),
        ('seed', {'T_target': T, 'seed': 'x'}),
        ('seed', {'T_target': T, 'seed': -3}),
    ]


@pytest.mark.parametrize('field, kwargs', _bad_cases())
def test_bad_input_names_the_field(field, kwargs):
    chain = core.chain_from_preset('ur5e')
    with pytest.raises(core.InputError) as info:
        inverse_kinematics(chain, **kwargs)
    assert info.value.field == field
    assert str(info.value).startswith(field) or str(info.value).startswith('item')


def test_bad_chain_and_batch_item_are_named():
    with pytest.raises(core.InputError) as info:
        inverse_kinematics('ur5e', np.eye(4))
    assert info.value.field == 'chain'
    chain = core.chain_from_preset('ur5e')
    T = np.stack([np.eye(4)] * 3)
    T[2, 1, 3] = math.inf
    with pytest.raises(core.InputError) as info:
        inverse_kinematics(chain, T)
    assert info.value.field == 'T_target' and info.value.index == 2


def test_inputs_are_not_modified():
    chain = core.chain_from_preset('ur5e')
    T = chain.forward_kinematics([0.1] * 6)
    seed = np.full(6, 7.0)        # outside the window, inside the limits
    T_copy, seed_copy = T.copy(), seed.copy()
    result = inverse_kinematics(chain, T, seed)
    np.testing.assert_array_equal(T, T_copy)
    np.testing.assert_array_equal(seed, seed_copy)
    assert result.success


# -- nearest to the seed (TRAC-IK's Distance mode) ----------------------------------------

def test_nearest_returns_the_collected_solution_nearest_the_seed():
    chain = core.chain_from_preset('panda')
    rng = np.random.default_rng(21)
    T = chain.forward_kinematics(random_inside(rng, chain))
    seed = random_inside(rng, chain)
    first = inverse_kinematics(chain, T, seed, max_restarts=30, solver='numerical')
    every = inverse_kinematics(chain, T, seed, max_restarts=30, all_solutions=True,
                               solver='numerical')
    nearest = inverse_kinematics(chain, T, seed, max_restarts=30, nearest=True,
                                 solver='numerical')
    assert nearest.success and nearest.solutions is None
    np.testing.assert_array_equal(nearest.q, every.solutions[0])
    distances = np.linalg.norm(every.solutions - seed, axis=1)
    assert np.all(np.diff(distances) >= 0.0)
    assert np.linalg.norm(nearest.q - seed) <= np.linalg.norm(first.q - seed)
    assert nearest.restarts == 30  # every restart ran


def test_nearest_with_a_timeout_restarts_until_it(monkeypatch):
    T = core.chain_from_preset('panda').forward_kinematics(np.full(7, 0.3))
    result, clock = _timed_solve(monkeypatch, 400, T, q_seed=np.zeros(7), nearest=True,
                                 max_restarts=2)
    assert clock.reads == 402  # the timeout ended it, not max_restarts
    assert result.success and result.restarts > 2
    with pytest.raises(core.InputError, match='^nearest: is for a single target'):
        inverse_kinematics(core.chain_from_preset('panda'), np.stack([T, T]), nearest=True)
