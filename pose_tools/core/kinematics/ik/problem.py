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
The one description of an inverse kinematics problem: a single target is a problem of one row.

:func:`problem_of` checks the arguments of ``inverse_kinematics`` (each ``InputError`` names
its field) and returns a :class:`Problem`: the chain and its :class:`Limits` (limits, wrap
windows, random ranges; cached per chain, which is immutable), the targets as rows of their
top 12 entries, the weights and the tolerance, the seeds moved into the limits and as given,
and the budgets (steps per run, restarts, deadline).
"""

import math
import numbers
import time
import typing
import weakref

import numpy as np

from ..chain import Chain
from ..dh import DHChain
from ..._arrays import InputError
from ...transforms import check_transform

__all__ = ['DEFAULT_TOLERANCE', 'IK_DEFAULT_WEIGHTS', 'Limits', 'limits_of', 'Problem',
           'problem_of', 'SOLUTION_TOLERANCE']

#: The default weights of the rows ``(vx, vy, vz, wx, wy, wz)``: a radian of orientation error
#: costs as much as 0.32 m of position error (0.1 = 0.32^2). From random seeds fewer runs end in
#: a local minimum than with unit weights (UR5e 13% instead of 17%, Panda 38% instead of 41%)
#: and they take fewer steps: the median solve is 6% (UR5e) and 14% (Panda) faster (3,000 and
#: 2,000 targets; 0.05, 0.2, 0.3 and 0.5 measured slower). KDL's LMA solver weights the
#: orientation down too (0.1 on the error, 0.01 in the cost).
IK_DEFAULT_WEIGHTS = np.array([1.0, 1.0, 1.0, 0.1, 0.1, 0.1])
IK_DEFAULT_WEIGHTS.flags.writeable = False

#: The default success threshold of the position [m] and orientation [rad] errors.
DEFAULT_TOLERANCE = 1e-10
#: Two solutions closer than this in every joint (rad or m, after wrapping) are the same.
SOLUTION_TOLERANCE = 1e-6

_TWO_PI = 2.0 * math.pi
_UNTIL_THE_TIMEOUT = 2 ** 62  # the restarts of ``nearest`` with a timeout
_UNLIMITED_PRISMATIC = 1.0   # half-width [m] of the random range of an unlimited slider
_WINDOW_MARGIN = 1e-9        # the wrap leaves angles this far inside their window alone


class Limits:
    """
    A chain's limits as the solver uses them: wrap windows, random ranges, the default seed.

    Revolute angles are moved by whole turns into the window of width 2 pi centred on their
    range (``[-pi, pi)`` when unlimited), then every joint is clipped into the limits.
    """

    def __init__(self, chain):
        lower, upper = chain.lower_limits, chain.upper_limits
        revolute = ~chain._plan.prismatic
        low, high = np.isfinite(lower), np.isfinite(upper)
        middle = 0.5 * (np.where(low, lower, 0.0) + np.where(high, upper, 0.0))
        centre = np.where(low & high, middle, np.where(low, lower + math.pi,
                                                       np.where(high, upper - math.pi, 0.0)))
        self.n = chain.n_joints
        self.lower, self.upper = lower, upper
        self.window_start = np.where(revolute, centre - math.pi, 0.0)
        self.turn = np.where(revolute, _TWO_PI, 0.0)
        self.per_turn = np.where(revolute, 1.0 / _TWO_PI, 0.0)
        half = np.where(revolute, math.pi, _UNLIMITED_PRISMATIC)
        middle = np.where(revolute, centre, 0.0)
        self.random_low = np.where(low, lower, middle - half)
        self.random_span = np.where(high, upper, middle + half) - self.random_low
        zero = np.minimum(np.maximum(np.zeros(self.n), lower), upper)
        self.default_seed = np.where((zero == 0.0) | ~(low & high), zero, middle)
        # the range inside the limits and the window that the wrap leaves as it is
        inner_low = np.maximum(lower, np.where(
            revolute, self.window_start + _WINDOW_MARGIN, -np.inf))
        inner_high = np.minimum(upper, np.where(
            revolute, self.window_start + _TWO_PI - _WINDOW_MARGIN, np.inf))
        # the same per joint as columns (n, 1), for configurations as rows (n, M)
        self.rows = tuple(a[:, None] for a in (
            inner_low, inner_high, self.window_start, self.turn, self.per_turn, lower, upper))

    def wrap(self, q):
        """
        Return (q wrapped by whole turns into the windows and clipped into the limits, edge).

        q is (n, M), a configuration per column; ``edge`` tells whether a joint is on a limit.
        """
        inner_low, inner_high, start, turn, per_turn, lower, upper = self.rows
        if np.count_nonzero((q > inner_low) & (q < inner_high)) == q.size:
            return q, False   # (inside the range that the wrap leaves alone)
        q = q - turn * np.floor((q - start) * per_turn)
        q = np.minimum(np.maximum(q, lower), upper)
        return q, self.on_limit(q)

    def on_limit(self, q):
        """Tell whether a joint of q (n, M) is on a limit."""
        return np.count_nonzero((q <= self.rows[5]) | (q >= self.rows[6])) > 0

    def nearest_turn(self, q, reference):
        """Shift revolute angles of q (..., n) by whole turns towards reference, within limits."""
        moved = q + self.turn * np.round((reference - q) * self.per_turn)
        return np.where((moved >= self.lower) & (moved <= self.upper), moved, q)

    def same(self, a, b, tolerance):
        """Tell whether a and b (n,) differ by at most tolerance in every joint, modulo turns."""
        d = a - b
        return np.abs(d - self.turn * np.round(d * self.per_turn)).max() <= tolerance


_LIMITS = weakref.WeakKeyDictionary()   # chain -> Limits (chains are immutable)


def limits_of(chain):
    """Return the :class:`Limits` of a chain (cached)."""
    limits = _LIMITS.get(chain)
    if limits is None:
        limits = _LIMITS.setdefault(chain, Limits(chain))
    return limits


class Problem(typing.NamedTuple):
    """
    The description of one call: every target is a row (a single target: one row).

    ``targets`` (N, 12) are the top rows of ``T_base_ee`` row-major, ``target_rows`` the
    same as rows (12, N) and ``target_lists`` as lists of floats; ``seeds`` (n, N) (a column
    per target) lie inside the limits, ``given`` (N, n) are the seeds as given (the
    reference of whole turns and of the order of solutions). ``weights`` (6,) weight the
    error rows (``weight_list``: as floats); ``check`` (6, 1) is 1.0 on the checked rows
    (those of weight > 0), the position and rotation parts that ``tolerance`` judges.
    """

    chain: typing.Any
    limits: Limits
    targets: np.ndarray
    target_rows: np.ndarray
    target_lists: list
    weights: np.ndarray
    weight_list: list
    check: np.ndarray
    tolerance: float
    seeds: np.ndarray
    given: np.ndarray
    max_iterations: int
    max_restarts: int
    deadline: typing.Any
    all_solutions: bool
    seed: typing.Any
    single: bool

    @property
    def n(self):
        """Return the number of joint variables."""
        return self.limits.n

    @property
    def largest_weight(self):
        """Return the largest of the weights."""
        return max(self.weight_list)

    def timed_out(self):
        """Tell whether the deadline has passed."""
        return self.deadline is not None and time.perf_counter() > self.deadline


def _count(value, name, minimum):
    if type(value) is int and value >= minimum:  # the common case, without the ABC checks
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise InputError(name, f' must be an integer >= {minimum}, got {value!r}')
    return int(value)


def _number(value):
    """Return value as a float (NaN when it is no number, or a bool)."""
    if isinstance(value, bool):
        return math.nan
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def _weights(weights, position_only):
    """Return the checked weights (6,) (a copy: position_only zeroes the rotation rows)."""
    if weights is None:
        w = np.ones(6) if position_only else IK_DEFAULT_WEIGHTS.copy()
    else:
        try:
            w = np.array(weights, dtype=np.float64)
        except (TypeError, ValueError) as err:
            raise InputError('weights', f': cannot be read as numbers ({err})') from None
        if w.shape != (6,):
            raise InputError('weights', f': expected 6 values [vx, vy, vz, wx, wy, wz], got '
                             f'shape {w.shape}')
        if not np.isfinite(w).all() or (w < 0.0).any():
            raise InputError('weights', f': every weight must be finite and >= 0, got {w}')
    if position_only:
        w[3:] = 0.0
    if not (w > 0.0).any():
        raise InputError('weights', ': at least one weight must be > 0')
    return w


def _options(tolerance, max_iterations, max_restarts, timeout, seed):
    """Check the scalar options; return (tolerance, deadline)."""
    tol = _number(tolerance)
    if not (math.isfinite(tol) and tol > 0.0):
        raise InputError('tolerance', f' must be a finite number > 0, got {tolerance!r}')
    _count(max_iterations, 'max_iterations', 1)
    _count(max_restarts, 'max_restarts', 0)
    deadline = None
    if timeout is not None:
        limit = _number(timeout)
        if not limit >= 0.0:
            raise InputError('timeout', f' must be None or a number of seconds >= 0, got '
                             f'{timeout!r}')
        deadline = time.perf_counter() + limit
    if not (type(seed) is int and seed >= 0) and not isinstance(seed, np.random.Generator):
        if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
            raise InputError('seed', f' must be an integer >= 0 or a numpy Generator, got '
                             f'{seed!r}')
    return tol, deadline


def _targets(T_target):
    """Return the checked targets as (N, 12) top rows, as lists, and whether one was given."""
    try:
        T = check_transform(T_target)
    except InputError as err:
        raise err.renamed('T_target') from None
    rows = T[..., :3, :].reshape(-1, 12)
    return rows, rows.tolist(), T.ndim == 2


def _seeds(chain, limits, q_seed, count, single):
    """Return the seeds moved into the limits as rows (n, count), and as given (count, n)."""
    if q_seed is None:
        given = limits.default_seed
    else:
        try:
            given = chain._plan.joint_values(q_seed)[0]
        except InputError as err:
            raise err.renamed('q_seed') from None
        if given.ndim == 2 and (single or given.shape[0] != count):
            raise InputError('q_seed', f': expected shape ({limits.n},) or ({count}, '
                             f'{limits.n}) (one seed for every target), got {given.shape}')
    given = given.reshape(1, limits.n) if single else np.broadcast_to(given, (count, limits.n))
    return limits.wrap(np.ascontiguousarray(given.T))[0], given


def problem_of(chain, T_target, q_seed, options):
    """
    Check the arguments of ``inverse_kinematics`` and return their :class:`Problem`.

    ``options`` is the dict of its keyword arguments (``position_only``, ``weights``,
    ``tolerance``, ``max_iterations``, ``max_restarts``, ``seed``, ``timeout``,
    ``all_solutions``, ``nearest``: it collects the solutions as ``all_solutions``, with
    restarts until the timeout when there is one). Raises ``InputError`` naming the field.
    """
    if not isinstance(chain, (Chain, DHChain)):
        raise InputError('chain', f': expected a Chain or DHChain, got '
                         f'{type(chain).__name__}')
    weights = _weights(options['weights'], options['position_only'])
    tol, deadline = _options(options['tolerance'], options['max_iterations'],
                             options['max_restarts'], options['timeout'], options['seed'])
    targets, target_lists, single = _targets(T_target)
    for name in ('all_solutions', 'nearest'):
        if options[name] and not single:
            raise InputError(name, ': is for a single target (T_target of shape (4, 4)); '
                             'solve a batch without it')
    restarts = options['max_restarts']
    if options['nearest'] and deadline is not None:
        restarts = _UNTIL_THE_TIMEOUT
    limits = limits_of(chain)
    seeds, given = _seeds(chain, limits, q_seed, len(targets), single)
    return Problem(chain, limits, targets, np.ascontiguousarray(targets.T), target_lists,
                   weights, weights.tolist(), (weights[:, None] > 0.0) * 1.0, tol, seeds,
                   given, options['max_iterations'], restarts, deadline,
                   bool(options['all_solutions'] or options['nearest']), options['seed'],
                   single)
