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
Numerical inverse kinematics of a DH chain: damped least squares with random restarts.

Method
------
Levenberg-Marquardt on the twist error ``e = [p_t - p; log(R_t R^T)]`` (metres, and the
rotation vector in radians, both in the base frame), with the geometric Jacobian of
``evaluation``: the step ``h`` solves ``(J^T W J + lambda I) h = J^T W e``.
``W`` holds the row weights (default ``IK_DEFAULT_WEIGHTS``: a radian of orientation error
costs as much as 0.32 m of position error, which ends fewer runs in local minima). The damping
``lambda`` follows Nielsen's rule (lowered after a step that reduces ``e^T W e``, doubled
and doubled again after one that does not), so it falls to nothing near a solution and the
last steps are Gauss-Newton steps, which converge quadratically down to 1e-10 and below.
After every step revolute angles are wrapped by whole turns into the window of width 2 pi
centred on their range, then every joint is clipped into ``[lower_limits, upper_limits]``.
A run that stalls (the cost not 10% lower within 4 steps, or a next step that the linear
model expects to lower it by less than 5%: a local minimum, or joints held on a limit) or
reaches ``max_iterations`` restarts from a configuration drawn uniformly inside the limits.
When every run failed, a last run from the best point stalls only when the cost stops
falling (relative 1e-12), so an unreachable target gets its closest pose to ~1e-9 m.

One formula each: the pose and Jacobian come from the chain walker (floats for one target,
numpy rows for a batch), the orientation error from the rotation log map of
``rotations.axis_angle``; the normal matrix, the damping, the wrap, the limit rule and the
damping rule are the expressions of ``damped_steps``, which serve floats, one configuration
and rows alike; ``ik_plan`` holds the per-chain constants (limits, wrap windows) and
``ik_input`` the input checks.

Cost (issue #13): one target runs on Python floats except the normal matrix ``[J^T; e^T]
W [J^T; e^T]^T`` (one product, built only at accepted points) and the solve (LAPACK's
gufunc behind ``np.linalg.solve``, without its wrapper); joints on a limit that a step
pushes out are held still by a second solve (``freeze``), as in a batch. A batch keeps its
state as rows (configurations last; the normal matrices as their packed lower triangles,
2-D, which np.take and copyto handle 2-3x faster than 3-D), builds them with einsum, solves
them with a Cholesky on rows (``solve_rows``), evaluates the starts of restarts in the same
walk as the step (in a big batch, once they are 1/16 of its runs: every join copies all
the runs' state), and hands its last few runs to the float path.
A step of a few hundred rows costs mostly its fixed part (~1 ms), so while a batch has
fewer than ``_SPARE_ROWS`` runs, a failed run restarts several times at once and a run that
has gone on for ``_HEDGE_STEPS`` steps gets restarts beside it; a target's first success ends
its other runs. The hardest targets then take a few runs' time, not a chain of runs one after
another, and ``restarts`` still counts every run started (at most ``max_restarts``).

References
----------
K. Levenberg (1944), D. W. Marquardt (1963); H. B. Nielsen, "Damping parameter in
Marquardt's method", IMM-REP-1999-05 (the damping update). K. Madsen, H. B. Nielsen,
O. Tingleff, "Methods for non-linear least squares problems" (2004), section 3.2.

"""

import itertools
import math
import operator
import time
import typing

import numpy as np

from .chain import DHChain
from .damped_steps import (blocked_joints, damped, damping_of, damping_start, damping_update,
                           freeze, gain_ratio, model_decrease, normal_matrix, normal_rows,
                           packed_diagonal, solve, solve_rows, twist_error)
from .evaluation import jacobian_columns, pose_and_axes, pose_and_jacobian_columns
from .ik_input import check_options, seeds_of, targets_of
from .ik_plan import plan_of
from .._arrays import InputError
from ..rotations.axis_angle import log_map_floats, log_map_rows

__all__ = ['IKResult', 'inverse_kinematics', 'SOLUTION_TOLERANCE']

#: Two solutions closer than this in every joint (rad or m, after wrapping) are the same.
SOLUTION_TOLERANCE = 1e-6

_STALL_STEPS = 4         # steps without a 10% decrease of the cost end a run (measured)
_STALL_GAIN = 0.9
_FLAT_MODEL = 0.05       # a step predicted to lower the cost by less than this share ends a run
_STALL = (_STALL_GAIN, _STALL_STEPS, _FLAT_MODEL)
_POLISH = (1.0 - 1e-12, 8, 0.0)   # the stall rule of the last run from a failure's best point
_MAX_DAMPING = 1e12      # a run whose damping exceeds this (relative) has stalled too
_BLOCK = 16384           # targets solved together (the rows of one batch pass)
_SMALL_TAIL = 16         # a batch hands its last runs to the single-target path (measured)
_SPARE_ROWS = 256        # below this many runs spare rows go to restarts (128: 5% slower)
_MAX_COPIES = 8          # most runs one restarting target starts at once
_HEDGE_STEPS = 16        # a run this long starts restarts beside it when rows are spare
_JOIN_SHARE = 16         # restarts join a batch of more than _WAIT_ROWS runs when they are
_WAIT_ROWS = 2048        # 1/_JOIN_SHARE of its runs (each join copies every run's state)


class IKResult(typing.NamedTuple):
    """
    The outcome of :func:`inverse_kinematics` (single target, or (N,) arrays for a batch).

    Attributes
    ----------
    q : ndarray, shape (n_joints,) or (N, n_joints)
        The solution [rad, m] inside the limits, or when it failed the configuration of
        least weighted error found.
    success : bool or ndarray of bool, shape (N,)
        Whether the position error (and, unless ``position_only``, the orientation error)
        of the weighted axes is within ``tolerance``.
    position_error : float or ndarray, shape (N,)
        ``|p_target - p(q)|`` [m], all three axes.
    orientation_error : float or ndarray, shape (N,)
        Angle of ``R_target R(q)^T`` [rad], in [0, pi].
    iterations : int or ndarray of int, shape (N,)
        Steps taken, summed over all runs.
    restarts : int or ndarray of int, shape (N,)
        Runs started from random configurations.
    solutions : ndarray, shape (K, n_joints), or None
        With ``all_solutions``: the distinct solutions found, nearest to the seed first
        (``q`` is the first); None otherwise.

    """

    q: np.ndarray
    success: typing.Any
    position_error: typing.Any
    orientation_error: typing.Any
    iterations: typing.Any
    restarts: typing.Any
    solutions: typing.Any = None


# -- the solvers --------------------------------------------------------------------------------

def _log_map_floats(m):
    """Return ``log_map_floats`` with math.atan2 (the solver needs no bitwise match)."""
    return log_map_floats(m, math.atan2)


def _evaluate_one(plan, target, q):
    """Return ((end frame, joint axes), e, cost) at one configuration q (a list of floats)."""
    walk = pose_and_axes(plan.chain, q)
    e = twist_error(target, walk[0], _log_map_floats)
    return walk, e, plan.cost(e)


def _normal_one(plan, walk, e):
    """
    Return (A = J^T W J, g = J^T W e, g as a list) of the rows ``[J^T; e^T]``.

    ``walk`` is the (end frame, joint axes) of ``_evaluate_one``: the Jacobian is made only
    at the accepted points that need it (not at rejected or converged ones).
    """
    n = plan.n
    rows = jacobian_columns(plan.chain, *walk)
    rows.append(e)
    X = np.fromiter(itertools.chain.from_iterable(rows), np.float64, 6 * n + 6).reshape(n + 1, 6)
    G = normal_matrix(X, plan.weights, plan.unit_weights)
    g = G[:n, n]
    return G[:n, :n].copy(), g, g.tolist()  # (contiguous, A + damping I is ~1 us faster)


def _run_one(plan, target, q, budget, deadline, stall=_STALL):
    """
    Run LM from q (list); return (q, e, cost, steps, converged) of the best point of the run.

    The run stalls when the cost has not fallen below ``stall[0]`` times its value of
    ``stall[1]`` steps before, or when the next step is predicted to lower the cost by less
    than ``stall[2]`` times the cost (a local minimum, or joints held on a limit).
    """
    stall_gain, stall_steps, flat_share = stall
    converged = plan.converged
    walk, e, cost = _evaluate_one(plan, target, q)
    if converged(e):
        return q, e, cost, 0, True
    A, g, g_list = _normal_one(plan, walk, e)
    scale, mu = damping_start(float(A.diagonal().max()), cost)
    nu, window, quiet, steps = 2.0, cost, 0, 0
    identity = plan.identity
    on_limit = plan.on_limit(q)
    while steps < budget:  # (e changes only with an accepted step, where it is checked)
        if deadline is not None and time.perf_counter() > deadline:
            break
        damping = damping_of(mu, cost, scale)
        A_damped = damped(A, damping, identity)
        h = solve(A_damped, g).tolist()
        if on_limit:  # joints on a limit that h pushes out are held still, as in a batch
            blocked = list(map(blocked_joints, q, h, plan.lower_list, plan.upper_list))
            if any(blocked):
                h = solve(*freeze(A_damped, g, np.array(blocked, dtype=np.float64))).tolist()
        predicted = sum(map(model_decrease, h, [damping] * len(h), g_list))  # h_j = 0 held
        if predicted < flat_share * cost:
            break  # (NaN goes on to the finite check)
        steps += 1
        if not math.isfinite(sum(h)):
            break
        q_new, on_limit_new = plan.wrap_floats(list(map(operator.add, q, h)))
        walk_new, e_new, cost_new = _evaluate_one(plan, target, q_new)
        accepted = cost_new < cost
        mu, nu = damping_update(mu, nu, gain_ratio(cost, cost_new, predicted),
                                1.0 if accepted else 0.0)
        if accepted:
            q, e, cost, on_limit = q_new, e_new, cost_new, on_limit_new
            if converged(e):
                return q, e, cost, steps, True
            A, g, g_list = _normal_one(plan, walk_new, e)
        if cost < stall_gain * window:
            window, quiet = cost, 0
        else:
            quiet += 1
            if quiet >= stall_steps or damping > _MAX_DAMPING * scale:
                break
    return q, e, cost, steps, bool(converged(e))


def _errors(e):
    """Return (position error [m], orientation error [rad]) of a twist error."""
    return (math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]),
            math.sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]))


def _distinct(plan, found, q):
    """
    Tell whether q differs from every found solution by more than SOLUTION_TOLERANCE.

    Revolute differences are taken modulo a whole turn (so -pi and pi are one angle).
    """
    for other in found:
        d = q - other
        if np.abs(d - plan.turn * np.round(d * plan.per_turn)).max() <= SOLUTION_TOLERANCE:
            return False
    return True


def _generator(seed):
    return seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)


def _solve_one(plan, target, seed_q, given_seed, seed, options, first_budget=None):
    """
    Solve one target (12 floats) from seed_q (a list); return (IKResult, cost).

    The seed's run, then restarts.

    When every run failed, a last run from the best point polishes it (``_POLISH``):
    the closest pose of an unreachable target, not just where a run stalled.
    """
    max_iterations, max_restarts, deadline, all_solutions = options
    best = None
    iterations, restarts = 0, 0
    found = []
    q0, rng = seed_q, None
    reference = given_seed.tolist()
    budget = max_iterations if first_budget is None else first_budget
    while True:
        q, e, cost, steps, ok = _run_one(plan, target, q0, budget, deadline)
        near = ok and max(map(abs, map(operator.sub, reference, q))) < math.pi
        q = np.array(q)
        budget = max_iterations
        iterations += steps
        if ok:
            if not near:  # (every joint within half a turn of the seed: no turn to move)
                q = plan.nearest_turn(q, given_seed)
            if all_solutions:
                key = plan.wrap(q)
                if _distinct(plan, [k for k, _ in found], key):
                    found.append((key, q))
        if best is None or (ok and not best[3]) or (ok == best[3] and cost < best[2]):
            best = (q, e, cost, ok)
        timed_out = deadline is not None and time.perf_counter() > deadline
        if (ok and not all_solutions) or restarts >= max_restarts or timed_out:
            break
        restarts += 1
        if rng is None:
            rng = _generator(seed)  # made on the first restart only (it costs ~10 us)
        q0 = plan.random(rng).tolist()
    q, e, cost, ok = best
    if not ok and not (deadline is not None and time.perf_counter() > deadline):
        q_list, e, cost, steps, ok = _run_one(plan, target, q.tolist(), max_iterations,
                                              deadline, _POLISH)
        iterations += steps
        q = np.array(q_list)
        if ok:
            q = plan.nearest_turn(q, given_seed)
            if all_solutions:  # the one solution found (every run before it failed)
                found.append((plan.wrap(q), q))
        best = (q, e, cost, ok)
    position_error, orientation_error = _errors(e)
    solutions = None
    if all_solutions:
        solutions = sorted((s for _, s in found),
                           key=lambda s: float(np.linalg.norm(s - given_seed)))
        solutions = np.array(solutions).reshape(-1, plan.n)
        if len(solutions):
            q = solutions[0]
            position_error, orientation_error = _errors(
                _evaluate_one(plan, target, q.tolist())[1])
    return IKResult(q, ok, position_error, orientation_error, iterations, restarts,
                    solutions), best[2]


def _evaluate_rows(plan, targets, Q):
    """
    Return (G, e, cost) at configurations Q (M, n) for targets (12, M).

    G: the normal matrices of ``normal_matrix`` as packed rows ((n + 2)(n + 1) / 2, M) (2-D
    and each entry once, so that runs are taken and merged fast); e: the twist errors (6, M);
    cost: ``e^T W e`` (M,).
    """
    n, count = plan.n, Q.shape[0]
    end, columns = pose_and_jacobian_columns(plan.chain, np.ascontiguousarray(Q.T))
    columns.append(twist_error(targets, end, log_map_rows))
    X = np.empty((n + 1, 6, count))
    for j, column in enumerate(columns):
        for r in range(6):
            X[j, r] = column[r]
    e = X[n]
    return normal_matrix(X, plan.weights, plan.unit_weights), e, plan.cost(e)


_LAST_AXIS = ('targets', 'e', 'G')   # the run state kept as rows (configurations last)


class _Runs:
    """The state of the unfinished runs of a batch, compacted as runs finish."""

    def __init__(self, plan, index, targets, q, evaluated=None):
        """Start runs from q (M, n); ``evaluated``: their (G, e, cost) if already made."""
        self.index, self.targets, self.q = index, targets, q
        self.G, self.e, self.cost = evaluated or _evaluate_rows(plan, targets, q)
        n = plan.n
        self.scale, self.mu = damping_start(
            packed_diagonal(normal_rows(self.G, n)[0], n).max(axis=0), self.cost)
        self.nu = np.full(index.size, 2.0)
        self.window = self.cost.copy()
        self.quiet = np.zeros(index.size, dtype=np.intp)
        self.steps = np.zeros(index.size, dtype=np.intp)

    def keep(self, mask):
        """Drop the runs where mask is False (np.take of 2-D rows: 3x faster than a mask)."""
        kept = np.flatnonzero(mask)
        for name, value in vars(self).items():
            setattr(self, name, np.take(value, kept, axis=-1 if name in _LAST_AXIS else 0))

    def join(self, other):
        """Append the runs of another _Runs."""
        for name, value in vars(self).items():
            axis = -1 if name in _LAST_AXIS else 0
            setattr(self, name, np.concatenate([value, getattr(other, name)], axis=axis))


def _restart_copies(restarting, active, left):
    """
    Return how many runs each restarting target starts at once (at least 1, at most left).

    A step of a few hundred rows costs mostly its fixed part: spare rows go to the
    restarts, so that a hard target tries several random starts in one run's time rather
    than one after another (its first success ends the others).
    """
    spare = (_SPARE_ROWS - active) // max(restarting, 1)
    return np.clip(np.minimum(spare, _MAX_COPIES), 1, left)


def _step(plan, runs):
    """
    Return (damping, h (n, M), predicted decrease (M,)) of the next step of every run.

    Joints on a limit that h pushes out are held still by a second solve of the
    configurations with such a joint (``freeze``). (Its (n, n, M) systems are freed on
    return, before the evaluation: a lower peak of memory, ~2% faster on Panda.)
    """
    damping = damping_of(runs.mu, runs.cost, runs.scale)
    A, g = normal_rows(runs.G, plan.n)
    A = damped(A, damping)
    h = solve_rows(A, g)
    blocked = blocked_joints(np.ascontiguousarray(runs.q.T), h, plan.lower[:, None],
                             plan.upper[:, None])   # (3x faster than on strided rows)
    held = np.flatnonzero(blocked.any(axis=0))
    if held.size:  # solved again: only the configurations with a joint held
        A_held, g_held = freeze(  # (np.take: C-contiguous rows, unlike A[:, :, held])
            np.take(A, held, axis=2), np.take(g, held, axis=1),
            np.take(blocked, held, axis=1).astype(np.float64))
        h[:, held] = solve_rows(A_held, g_held)
    return damping, h, model_decrease(h, damping, g).sum(axis=0)   # (h_j = 0 where held)


def _solve_block(plan, targets, seeds, given, rng, options, stall=_STALL):
    """
    Solve a block of targets (12, M) from seeds (M, n), vectorized over the targets.

    A target whose run fails restarts from random configurations, several at once while the
    batch has few runs left (``_restart_copies``); the first success ends its other runs.
    Targets that every run failed get a last run from their best point (``_POLISH``), as
    ``_solve_one`` does.
    """
    stall_gain, stall_steps, flat_share = stall
    max_iterations, max_restarts, deadline = options[:3]
    count = targets.shape[1]
    runs = _Runs(plan, np.arange(count), targets, seeds.copy())
    iterations = np.zeros(count, dtype=np.intp)
    restarts = np.zeros(count, dtype=np.intp)
    best_q, best_e, best_cost = runs.q.copy(), runs.e.copy(), runs.cost.copy()
    success = np.zeros(count, dtype=bool)
    tail = None
    waiting = runs.index[:0]   # targets whose restarts wait to join (see _JOIN_SHARE)
    while runs.index.size or waiting.size:
        ok = plan.converged(runs.e)
        ended = ok | (runs.quiet >= stall_steps) | (runs.steps >= max_iterations)
        timed_out = deadline is not None and time.perf_counter() > deadline
        if timed_out:
            ended[:] = True
        if ended.any():
            # Each target's best finished run (successes first, then the lowest cost)
            # reports its point when it beats the target's best so far.
            where = np.flatnonzero(ended)
            where = where[np.lexsort((runs.cost[where], ~ok[where], runs.index[where]))]
            done, first = np.unique(runs.index[where], return_index=True)
            where = where[first]
            better = ok[where] | (~success[done] & (runs.cost[where] < best_cost[done]))
            take = where[better]
            best_q[done[better]] = runs.q[take]
            best_e[:, done[better]] = runs.e[:, take]
            best_cost[done[better]] = runs.cost[take]
            success[done[ok[where]]] = True
            again = ended & ~ok & ~success[runs.index] & (restarts[runs.index] < max_restarts)
            again &= not timed_out
            fresh = runs.index[again]
            runs.keep(~ended & ~success[runs.index])   # a success ends the target's other runs
        else:
            fresh = runs.index[:0]
        if runs.index.size < _SPARE_ROWS and not timed_out:
            # Spare rows: a run that has gone on for _HEDGE_STEPS steps gets company.
            long = (runs.steps == _HEDGE_STEPS) & (restarts[runs.index] < max_restarts)
            fresh = np.concatenate([fresh, runs.index[long]])
        if waiting.size and not timed_out:
            fresh = np.concatenate([waiting[~success[waiting]], fresh])
        waiting = fresh[:0]
        if fresh.size * _JOIN_SHARE < runs.index.size and runs.index.size > _WAIT_ROWS:
            waiting, fresh = fresh, waiting   # restarts wait to join many at once
        if fresh.size:
            fresh = np.unique(fresh)
            copies = _restart_copies(fresh.size, runs.index.size,
                                     max_restarts - restarts[fresh])
            restarts[fresh] += copies
            fresh = np.repeat(fresh, copies)
            fresh_q = plan.random(rng, fresh.size)
            fresh_targets = np.take(targets, fresh, axis=1)   # (C-contiguous rows)
        m = runs.index.size   # the runs that step now; the fresh ones join after the step
        if m + fresh.size <= _SMALL_TAIL:
            if fresh.size:
                runs.join(_Runs(plan, fresh, fresh_targets, fresh_q))
            tail = runs if runs.index.size else None
            break
        if not m:  # (every run ended: only restarts)
            runs = _Runs(plan, fresh, fresh_targets, fresh_q)
            continue
        damping, h, predicted = _step(plan, runs)
        flat = predicted < flat_share * runs.cost
        runs.steps += 1
        np.add.at(iterations, runs.index, 1)
        q_new = plan.wrap(runs.q + h.T)
        if fresh.size:  # one evaluation for the step and the restarts (one fixed cost)
            G_new, e_new, cost_new = _evaluate_rows(
                plan, np.concatenate([runs.targets, fresh_targets], axis=1),
                np.concatenate([q_new, fresh_q]))
            new = _Runs(plan, fresh, fresh_targets, fresh_q,
                        (G_new[:, m:], e_new[:, m:], cost_new[m:]))
            G_new, e_new, cost_new = G_new[:, :m], e_new[:, :m], cost_new[:m]
        else:
            G_new, e_new, cost_new = _evaluate_rows(plan, runs.targets, q_new)
        accepted = cost_new < runs.cost
        runs.mu, runs.nu = damping_update(runs.mu, runs.nu,
                                          gain_ratio(runs.cost, cost_new, predicted),
                                          accepted.astype(np.float64))
        rejected = np.flatnonzero(~accepted)   # (restored: 2-4x faster than a masked copy)
        q_new[rejected] = runs.q[rejected]
        G_new[:, rejected] = runs.G[:, rejected]
        e_new[:, rejected] = runs.e[:, rejected]
        cost_new[rejected] = runs.cost[rejected]
        runs.q, runs.G, runs.e, runs.cost = q_new, G_new, e_new, cost_new
        gained = runs.cost < stall_gain * runs.window
        np.copyto(runs.window, runs.cost, where=gained)
        runs.quiet = np.where(gained, 0, runs.quiet + 1)
        runs.quiet[flat | (damping > _MAX_DAMPING * runs.scale)] = stall_steps  # (step taken)
        if fresh.size:
            runs.join(new)
    best_q = plan.nearest_turn(best_q, given)
    position_error = np.sqrt(best_e[0] ** 2 + best_e[1] ** 2 + best_e[2] ** 2)
    orientation_error = np.sqrt(best_e[3] ** 2 + best_e[4] ** 2 + best_e[5] ** 2)
    if tail is not None:
        # The last few runs go on one by one on the float path (the same runs and formulas,
        # without the fixed cost of a numpy step for a handful of rows); of a target's
        # several runs, the first to succeed ends the others.
        for k, i in enumerate(tail.index.tolist()):
            if success[i]:
                continue
            result, cost = _solve_one(
                plan, tuple(tail.targets[:, k].tolist()), tail.q[k].tolist(), given[i], rng,
                (max_iterations, max(max_restarts - int(restarts[i]), 0), deadline, False),
                first_budget=max(max_iterations - int(tail.steps[k]), 1))
            iterations[i] += result.iterations
            restarts[i] += result.restarts
            if result.success or (not success[i] and cost < best_cost[i]):
                best_q[i], success[i] = result.q, result.success
                position_error[i] = result.position_error
                orientation_error[i] = result.orientation_error
    failed = np.flatnonzero(~success)
    if (stall is _STALL and failed.size
            and not (deadline is not None and time.perf_counter() > deadline)):
        out = _solve_block(plan, targets[:, failed], best_q[failed], given[failed], rng,
                           (max_iterations, 0, deadline), _POLISH)
        (best_q[failed], success[failed], position_error[failed],
         orientation_error[failed]) = out[:4]
        iterations[failed] += out[4]
    return best_q, success, position_error, orientation_error, iterations, restarts


def inverse_kinematics(chain, T_target, q_seed=None, *, position_only=False, weights=None,
                       tolerance=1e-10, max_iterations=100, max_restarts=20, seed=0,
                       timeout=None, all_solutions=False):
    """
    Find joint values that put the end effector at T_target (base frame), inside the limits.

    Parameters
    ----------
    chain : DHChain
        The chain; its limits bound every solution.
    T_target : array-like, shape (4, 4) or (N, 4, 4)
        Target poses ``T_base_ee`` (metres), rigid (the core's ``check_transform``).
    q_seed : array-like, shape (n_joints,) or (N, n_joints), optional
        Start of the first run [rad, m], moved into the limits as every iterate is. None:
        zeros clipped into the limits (the middle of a range that excludes 0).
    position_only : bool
        Solve the position rows only (sets the orientation weights to 0).
    weights : array-like, shape (6,), optional
        Weights ``(vx, vy, vz, wx, wy, wz)`` >= 0 of the error rows (base frame); axes of
        weight 0 are neither solved nor checked. Default ``IK_DEFAULT_WEIGHTS``,
        ``(1, 1, 1, 0.1, 0.1, 0.1)``: a radian of orientation error costs as much as 0.32 m
        of position error. The weights shape the search and the closest pose of an
        unreachable target; ``success`` does not depend on them.
    tolerance : float
        Success threshold, > 0, for the position error [m] and the orientation error [rad]
        of the weighted axes.
    max_iterations : int
        Steps per run (the seed's run and each restart's).
    max_restarts : int
        Runs from random configurations inside the limits after the first.
    seed : int or numpy.random.Generator
        Source of the random restarts (the same seed gives the same result).
    timeout : float, optional
        Wall-clock seconds; when exceeded no further step or restart is taken and the best
        configuration so far is returned.
    all_solutions : bool
        Single target only: run all ``max_restarts`` restarts and collect the distinct
        solutions (those apart by more than ``SOLUTION_TOLERANCE`` in some joint, revolute
        angles compared after wrapping by whole turns).

    Returns
    -------
    result : IKResult
        ``q``, ``success``, ``position_error``, ``orientation_error``, ``iterations``,
        ``restarts`` and ``solutions``; scalars for one target, (N,) arrays for a batch.
        An unreachable target is no error: ``success`` is False and ``q`` the closest
        configuration found. Revolute angles of a solution are shifted by whole turns
        towards the seed where the limits allow.

    Raises
    ------
    InputError
        Naming the field: ``chain``, ``T_target`` (shape, non-finite, not rigid),
        ``q_seed`` (length, non-finite, batch length), ``weights``, ``tolerance``,
        ``max_iterations``, ``max_restarts``, ``timeout``, ``seed``, ``all_solutions``
        (given with a batch).

    """
    if not isinstance(chain, DHChain):
        raise InputError('chain', f': expected a DHChain, got {type(chain).__name__}')
    tol, w = check_options(tolerance, weights, position_only, max_iterations, max_restarts,
                           timeout, seed)
    start = time.perf_counter()
    deadline = None if timeout is None else start + float(timeout)
    targets, single = targets_of(T_target)
    if all_solutions and not single:
        raise InputError('all_solutions', ': is for a single target (T_target of shape '
                         '(4, 4)); solve a batch without it')
    plan = plan_of(chain, w, tol)
    seeds, given = seeds_of(plan, q_seed, 1 if single else targets.shape[0], single)
    if single:
        return _solve_one(plan, targets, seeds, given, seed,
                          (max_iterations, max_restarts, deadline, bool(all_solutions)))[0]
    rng = _generator(seed)
    count = targets.shape[0]
    n = plan.n
    q = np.empty((count, n))
    success = np.zeros(count, dtype=bool)
    position_error, orientation_error = np.empty(count), np.empty(count)
    iterations, restarts = np.zeros(count, dtype=np.intp), np.zeros(count, dtype=np.intp)
    block_size = _BLOCK
    for begin in range(0, count, block_size):
        block = slice(begin, min(begin + block_size, count))
        with np.errstate(divide='ignore', invalid='ignore'):  # the log map's zero angles
            out = _solve_block(plan, np.ascontiguousarray(targets[block].T), seeds[block],
                               given[block], rng, (max_iterations, max_restarts, deadline))
        (q[block], success[block], position_error[block], orientation_error[block],
         iterations[block], restarts[block]) = out
    return IKResult(q, success, position_error, orientation_error, iterations, restarts, None)
