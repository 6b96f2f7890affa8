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

from .problem import DEFAULT_TOLERANCE, problem_of
from .record import Record
from .restarts import Restarts
from .runs import POLISH, SEARCH, started, Starting, step

__all__ = ['IKResult', 'inverse_kinematics', 'SOLUTION_TOLERANCE']

#: Two solutions closer than this in every joint (rad or m, after wrapping) are the same.
SOLUTION_TOLERANCE = 1e-6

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

    """

    q: np.ndarray
    success: typing.Any
    position_error: typing.Any
    orientation_error: typing.Any
    iterations: typing.Any
    restarts: typing.Any
    solutions: typing.Any = None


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


def inverse_kinematics(chain, T_target, q_seed=None, *, position_only=False, weights=None,
                       tolerance=DEFAULT_TOLERANCE, max_iterations=100, max_restarts=20,
                       seed=0, timeout=None, all_solutions=False):
    """
    Find joint values that put the end effector at T_target (base frame), inside the limits.

    Parameters
    ----------
    chain : Chain or DHChain
        The chain; its limits bound every solution.
    T_target : array-like, shape (4, 4) or (N, 4, 4)
        Target poses ``T_base_ee`` (metres), rigid (the core's ``check_transform``).
    q_seed : array-like, shape (n_joints,) or (N, n_joints), optional
        Start of the first run [rad, m], moved into the limits. None: zeros clipped into the
        limits (the middle of a range that excludes 0).
    position_only : bool
        Solve the position rows only (sets the orientation weights to 0).
    weights : array-like, shape (6,), optional
        Weights ``(vx, vy, vz, wx, wy, wz)`` >= 0 of the error rows (base frame); axes of
        weight 0 are neither solved nor checked. Default ``IK_DEFAULT_WEIGHTS``,
        ``(1, 1, 1, 0.1, 0.1, 0.1)``: a radian of orientation error costs as much as 0.32 m
        of position error. The weights shape the search and the closest pose of an
        unreachable target; ``success`` does not depend on them.
    tolerance : float
        Success threshold > 0 of the position [m] and orientation [rad] errors (weighted axes).
    max_iterations : int
        Steps per run (the seed's run, each restart's and the closest-pose run's).
    max_restarts : int
        Runs from random configurations inside the limits after the first.
    seed : int or numpy.random.Generator
        Source of the random restarts: the same seed, the same result (per target).
    timeout : float, optional
        Wall-clock seconds; then no further step or restart, the best point so far.
    all_solutions : bool
        Single target only: run every restart, collect the distinct solutions (apart by more
        than ``SOLUTION_TOLERANCE`` in a joint, angles compared modulo whole turns).

    Returns
    -------
    result : IKResult
        ``q``, ``success``, ``position_error``, ``orientation_error``, ``iterations``,
        ``restarts`` and ``solutions``; scalars for one target, (N,) arrays for a batch.
        An unreachable target is no error: ``success`` is False, ``q`` the closest pose
        found. Revolute angles are shifted by whole turns towards the seed within limits.

    Raises
    ------
    InputError
        Naming the field: ``chain``, ``T_target`` (shape, non-finite, not rigid), ``q_seed``
        (length, non-finite, batch length), ``weights``, ``tolerance``, ``max_iterations``,
        ``max_restarts``, ``timeout``, ``seed``, ``all_solutions`` (with a batch).

    """
    problem = problem_of(chain, T_target, q_seed, {
        'position_only': position_only, 'weights': weights, 'tolerance': tolerance,
        'seed': seed, 'max_iterations': max_iterations, 'max_restarts': max_restarts,
        'timeout': timeout, 'all_solutions': all_solutions})
    with np.errstate(divide='ignore', invalid='ignore', over='ignore'):  # (see the module)
        record = _search(problem)
    return _result(problem, record)
