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
The solver: every target's runs, one after another, all targets' runs stepped together.

Each target runs from its seed; a run that ends without converging is followed by a restart
from a random configuration inside the limits (``restarts``), up to ``max_restarts``; when
every run of a target failed, a last run from its best point (``runs.POLISH``) finds its
closest pose. With ``all_solutions`` a success does not end the target: every restart runs
and the distinct solutions are collected. The runs of all targets under way are the rows of
one :class:`runs.Runs`, stepped together (a single target: a batch of one).
"""

import typing

import numpy as np

from .closed_form import closed_form_solutions
from .closed_form_geometry import closed_form_of
from .problem import DEFAULT_TOLERANCE, problem_of, SOLUTION_TOLERANCE
from .record import Record
from .restarts import Restarts
from .runs import POLISH, SEARCH, started, Starting, step
from .steps import twist_error
from ..evaluation import pose_and_axes
from ..._arrays import InputError

__all__ = ['IKResult', 'inverse_kinematics', 'SOLUTION_TOLERANCE']

NUMERICAL = 'numerical'
CLOSED_FORM = 'closed form'
#: The note of a target that the closed form alone (``solver='closed form'``) does not solve.
NO_CLOSED_FORM_SOLUTION = 'no closed-form solution inside the limits: the seed'

_WAIT_ROWS = 2048   # a batch of more runs than this lets the runs that start wait, until they
_JOIN_SHARE = 16    # are 1 / _JOIN_SHARE of the runs under way
_SPARE_ROWS = 256   # while fewer runs are under way, restarts run ahead of their turn ...
_LOOKAHEAD = 2      # ... up to this many beyond a target's current run, from its run _HARD on
_HARD = 2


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
    solver : str or ndarray of str, shape (N,)
        Which solver answered: ``'numerical'``, ``'closed form (UR-type)'`` or
        ``'closed form (spherical wrist)'``.
    note : str or ndarray of str, shape (N,)
        '' or, for a singular target of the closed form, which joints kept their seed value.

    """

    q: np.ndarray
    success: typing.Any
    position_error: typing.Any
    orientation_error: typing.Any
    iterations: typing.Any
    restarts: typing.Any
    solutions: typing.Any = None
    solver: typing.Any = NUMERICAL
    note: typing.Any = ''


def _starting(problem, restarts, again, numbers, polish, best):
    """Return the runs to start: restarts ``numbers`` of targets ``again``, polishes."""
    starting = []
    if again.size:
        q = restarts.draw(problem.limits, again, numbers - 1)
        starting.append(Starting(again, q, SEARCH, numbers))
    if polish.size:
        starting.append(Starting(polish, np.ascontiguousarray(best[polish].T), POLISH,
                                 np.full(polish.size, problem.max_restarts + 1)))
    return starting


def _ahead(problem, record, targets):
    """
    Return (targets, numbers) of the restarts that start before their turn.

    While fewer than ``_SPARE_ROWS`` runs are under way (a step of a few hundred rows costs
    mostly its fixed part), a hard target (its seed's run and first restart failed) runs up
    to ``_LOOKAHEAD`` restarts beside its current one, so that it takes a few runs' time, not
    a chain of runs one after another; what it gets is unchanged (``record``). (An easy
    restart succeeds alone: running more beside it would cost more than it saves.)
    ``targets`` are those whose current run has just changed (distinct).
    """
    targets = targets[(record.current[targets] >= _HARD) & ~record.finished[targets]]
    last = np.minimum(record.current[targets] + _LOOKAHEAD, problem.max_restarts)
    count = np.maximum(last - record.started[targets], 0)
    first = record.started[targets] + 1
    record.started[targets] = np.maximum(last, record.started[targets])
    offsets = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
    return np.repeat(targets, count), np.repeat(first, count) + offsets


def _ended(record, runs, ended, timed_out):
    """Record the ended runs; return (the runs that go on or None, the targets that go on)."""
    rows = None if ended == len(runs) or timed_out else np.flatnonzero(runs.done)
    take = (lambda x: x) if rows is None else (lambda x: np.take(x, rows, axis=-1))
    targets, numbers = take(runs.target), take(runs.number)
    turn = numbers == record.current[targets]
    q, e, cost, ok, steps = (take(runs.q), take(runs.e), take(runs.cost), take(runs.ok),
                             take(runs.steps))
    if not timed_out:
        for r in np.flatnonzero(~turn).tolist():   # look-ahead runs that ended early
            record.park(int(targets[r]), int(numbers[r]),
                        (q[:, r].copy(), e[:, r].copy(), cost[r], ok[r], steps[r]))
    going = record.record(targets[turn], q[:, turn], e[:, turn], cost[turn], ok[turn],
                          steps[turn])
    if timed_out:
        return None, going[:0]
    going = record.unpark(going)
    if rows is None:
        return None, going
    kept = np.flatnonzero(~runs.done & ~record.finished[runs.target])
    return (runs.kept(kept) if kept.size else None), going


def _search(problem):
    """
    Run every target's runs to their end; return the Record.

    Runs that start are walked with the next step of the runs under way. In a batch of
    many runs, they wait until they are ``1 / _JOIN_SHARE`` of the runs under way (each join
    copies every run's state); they start later, not otherwise: the restarts of a target do
    not depend on when they run.
    """
    record, restarts = Record(problem), Restarts(problem)
    count = len(problem.targets)
    runs = started(problem, [Starting(np.arange(count), problem.seeds, SEARCH,
                                      np.zeros(count, dtype=np.intp))])
    pending = runs.target[:0]   # the targets that go on, whose next run waits to start
    while True:
        timed_out, starting, going = problem.timed_out(), [], None
        ended = 0 if runs is None else np.count_nonzero(runs.done)
        if ended or timed_out:
            runs, going = _ended(record, runs, ended, timed_out)
            if timed_out:
                return record
            pending = np.concatenate([pending, going]) if pending.size else going
        under_way = 0 if runs is None else len(runs)
        if pending.size and (under_way <= _WAIT_ROWS or pending.size * _JOIN_SHARE >= under_way):
            starting = _starting(problem, restarts, *record.to_start(pending), record.q)
            pending = pending[:0]
        if going is not None and going.size and under_way + sum(
                len(part.targets) for part in starting) < _SPARE_ROWS:
            targets, numbers = _ahead(problem, record, going)
            if targets.size:
                starting += _starting(problem, restarts, targets, numbers, targets[:0],
                                      record.q)
        if runs is None:
            if not starting:
                return record
            runs = started(problem, starting)
            continue
        fresh = step(problem, runs, starting)
        if fresh is not None:
            runs = runs.joined(fresh)


def _errors(e):
    """Return (position error [m], orientation error [rad]) of twist errors (N, 6)."""
    norms = np.sqrt((e * e).reshape(-1, 2, 3).sum(axis=2))
    return norms[:, 0], norms[:, 1]


def _solutions(problem, found):
    """Return the distinct solutions (K, n), nearest the seed first, and their errors (K, 6)."""
    limits, reference = problem.limits, problem.given[0]
    distinct = []
    for q, e in found:
        q = limits.nearest_turn(q, reference)
        if not any(limits.same(q, other, SOLUTION_TOLERANCE) for other, _ in distinct):
            distinct.append((q, e))
    distinct.sort(key=lambda item: float(np.linalg.norm(item[0] - reference)))
    return (np.array([q for q, _ in distinct]).reshape(-1, problem.n),
            np.array([e for _, e in distinct]).reshape(-1, 6))


def _result(problem, record):
    """Return the IKResult of a finished search."""
    q = problem.limits.nearest_turn(record.q, problem.given)
    e = record.e
    solutions = None
    if problem.all_solutions:
        solutions, errors = _solutions(problem, record.found)
        if len(solutions):
            q, e = solutions[:1], errors[:1]
    position_error, orientation_error = _errors(e)
    if not problem.single:
        return IKResult(q, record.success, position_error, orientation_error,
                        record.iterations, record.restarts, None)
    return IKResult(q[0], bool(record.success[0]), float(position_error[0]),
                    float(orientation_error[0]), int(record.iterations[0]),
                    int(record.restarts[0]), solutions)


def _closed_form(problem, fallback=True):
    """
    Return the IKResult of the closed form, the numerical solver answering its failures.

    A target without a closed-form solution within the tolerance inside the limits (out of
    reach, or every branch outside the limits) is solved numerically, which finds its
    closest pose; its solver is then ``'numerical'``. Without ``fallback`` it is answered
    with the seed (``success`` False, the seed's errors, note ``NO_CLOSED_FORM_SOLUTION``).
    """
    tol, n = problem.tolerance, problem.n
    bottom = np.array([0.0, 0.0, 0.0, 1.0])
    answers = [closed_form_solutions(problem.chain, np.vstack([row.reshape(3, 4), bottom]),
                                     given, nearest_only=not problem.all_solutions,
                                     deadline=problem.deadline)
               for row, given in zip(problem.targets, problem.given)]
    ok = np.array([len(a.q) > 0 and a.position_error[0] <= tol and a.orientation_error[0] <= tol
                   for a in answers], dtype=bool)
    count = len(answers)
    q, e = problem.given.copy(), np.zeros((count, 2))
    kind = answers[0].kind if count else NUMERICAL
    solver, note = np.full(count, kind, dtype=object), np.full(count, '', dtype=object)
    iterations, restarts = np.zeros(count, dtype=np.intp), np.zeros(count, dtype=np.intp)
    for k in np.flatnonzero(ok):
        q[k] = answers[k].q[0]
        e[k] = answers[k].position_error[0], answers[k].orientation_error[0]
        note[k] = answers[k].singular
    rest = np.flatnonzero(~ok)
    if rest.size and not fallback:
        q[rest] = problem.seeds.T[rest]
        e[rest] = np.column_stack(_errors(_seed_errors(problem, rest)))
        note[rest] = NO_CLOSED_FORM_SOLUTION
        rest = rest[:0]
    success, solutions = ok.copy(), answers[0].q if count and ok[0] else np.zeros((0, n))
    if rest.size:
        numeric = _numerical(_subproblem(problem, rest))
        q[rest], solver[rest] = numeric.q, NUMERICAL
        e[rest] = np.column_stack([numeric.position_error, numeric.orientation_error])
        iterations[rest], restarts[rest] = numeric.iterations, numeric.restarts
        success[rest] = numeric.success
        solutions = solutions if ok[0] else numeric.solutions
    if problem.single:
        return IKResult(q[0], bool(success[0]), float(e[0, 0]), float(e[0, 1]),
                        int(iterations[0]), int(restarts[0]),
                        solutions if problem.all_solutions else None, solver[0], note[0])
    return IKResult(q, success, e[:, 0], e[:, 1], iterations, restarts, None, solver, note)


def _closed_form_solves(solver, problem):
    """Tell whether the closed form answers (``inverse_kinematics``'s solver); check solver."""
    if solver not in ('auto', NUMERICAL, CLOSED_FORM):
        raise InputError('solver', f": expected 'auto', 'numerical' or 'closed form', got "
                         f'{solver!r}')
    closed = solver != NUMERICAL and problem.check.all() and \
        closed_form_of(problem.chain) is not None
    if solver == CLOSED_FORM and not closed:
        raise InputError('solver', ": 'closed form' needs a chain with one and a full pose")
    return closed


def _seed_errors(problem, rows):
    """Return the twist errors (K, 6) of the seeds (inside the limits) of the targets rows."""
    return np.array([twist_error(problem.target_lists[k],
                                 pose_and_axes(problem.chain, problem.seeds[:, k].tolist())[0])
                     for k in rows]).reshape(-1, 6)


def _subproblem(problem, rows):
    """Return the problem of the targets rows (indices) of problem."""
    targets = problem.targets[rows]
    return problem._replace(
        targets=targets, target_rows=np.ascontiguousarray(targets.T),
        target_lists=targets.tolist(), seeds=np.ascontiguousarray(problem.seeds[:, rows]),
        given=problem.given[rows])


def _numerical(problem):
    """Return the IKResult of the numerical solver."""
    with np.errstate(divide='ignore', invalid='ignore', over='ignore'):  # (see the module)
        record = _search(problem)
    return _result(problem, record)


def inverse_kinematics(chain, T_target, q_seed=None, *, position_only=False, weights=None,
                       tolerance=DEFAULT_TOLERANCE, max_iterations=100, max_restarts=20,
                       seed=0, timeout=None, all_solutions=False, nearest=False, solver='auto'):
    """
    Find joint values that put the end effector at T_target (base frame), inside the limits.

    Parameters
    ----------
    chain : Chain or DHChain
        The chain (its limits bound every solution).
    T_target : array-like, shape (4, 4) or (N, 4, 4)
        Target poses ``T_base_ee`` [m], rigid.
    q_seed : array-like, shape (n_joints,) or (N, n_joints), optional
        Start [rad, m], moved into the limits; None: 0, or the middle of a range without 0.
    position_only : bool
        Solve the position rows only.
    weights : array-like, shape (6,), optional
        Weights ``(vx, vy, vz, wx, wy, wz)`` >= 0 of the error rows (base frame; 0: neither
        solved nor checked), default ``IK_DEFAULT_WEIGHTS``; ``success`` ignores them.
    tolerance : float
        Success threshold > 0 of the position [m] and orientation [rad] errors.
    max_iterations, max_restarts : int
        Steps per run; runs from random configurations inside the limits after the first.
    seed : int or numpy.random.Generator
        Source of the random restarts.
    timeout : float, optional
        Wall-clock seconds; then no further step or restart: the best point so far.
    all_solutions : bool
        Single target only: run every restart, collect the distinct solutions (modulo turns).
    nearest : bool
        Single target only: the solution nearest the seed (TRAC-IK's Distance mode), not the
        first found: restarts until the timeout (``max_restarts`` without one).
    solver : str
        ``'auto'``: the closed form where the chain's geometry has one (``closed_form_of``,
        not ``position_only``; its targets without a solution go to the numerical solver),
        else the numerical solver; ``'numerical'``; ``'closed form'`` alone (a target without
        a solution is answered with the seed, ``success`` False).

    Returns
    -------
    result : IKResult
        Scalars for one target, (N,) arrays for a batch; an unreachable target gets its
        closest pose found (``success`` False). Angles move by whole turns towards the seed.

    Raises
    ------
    InputError
        Naming the argument (``T_target``: shape, non-finite, not rigid; ``all_solutions``
        and ``nearest``: with a batch; ...).

    """
    problem = problem_of(chain, T_target, q_seed, {
        'position_only': position_only, 'weights': weights, 'tolerance': tolerance,
        'seed': seed, 'max_iterations': max_iterations, 'max_restarts': max_restarts,
        'timeout': timeout, 'all_solutions': all_solutions, 'nearest': nearest})
    if _closed_form_solves(solver, problem):
        result = _closed_form(problem, fallback=solver == 'auto')
    else:
        result = _numerical(problem)
    return result._replace(solutions=None) if nearest and not all_solutions else result
