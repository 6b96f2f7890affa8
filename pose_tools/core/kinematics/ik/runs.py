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
The runs of Levenberg-Marquardt, as rows, and the one rule that ends a run.

:class:`Runs` holds the state of the runs under way, one row per run (a single target's run
is a batch of one); :func:`step` takes one damped step of every run and applies the stopping
rule. A run ends when it has **converged** (the checked errors within the tolerance), when it
has **stalled** (:class:`StopRule`: the cost not below ``gain`` times its value ``steps``
steps before, a step predicted to lower the cost by less than ``flat`` times it, or a
damping beyond ``MAX_DAMPING`` times its scale), or when it has used its **budget** of
steps; the solver ends every run at the **timeout**. A search run stops early (``SEARCH``:
a restart is cheaper than a crawl); the last run of a target that every search failed
(``POLISH``) goes on while the cost falls at all, to its closest pose.
"""

import typing

import numpy as np

from .linear import held_step, solve
from .steps import converged, damping_start, evaluate, nielsen

__all__ = ['MAX_DAMPING', 'MIN_DAMPING', 'POLISH', 'Runs', 'SEARCH', 'started', 'Starting',
           'step', 'StopRule']

#: The damping never falls below this times the run's scale.
MIN_DAMPING = 1e-12
#: A run whose damping exceeds this times its scale has stalled.
MAX_DAMPING = 1e12


class StopRule(typing.NamedTuple):
    """When a run has stalled (see the module docstring)."""

    gain: float   # the cost must fall below gain times its value of `steps` steps before
    steps: int
    flat: float   # a step predicted to lower the cost by less than flat * cost ends the run


#: The rule of the seed's run and the restarts: 10% lower within 4 steps (measured).
SEARCH = StopRule(0.9, 4, 0.05)
#: The rule of the last run of a target that every search failed: any decrease in 8 steps.
POLISH = StopRule(1.0 - 1e-12, 8, 0.0)

# the first values of (nu, gain, stall, flat, quiet, window - cost) of a run of each rule
_START = {rule: np.array([[2.0], [rule.gain], [rule.steps], [rule.flat], [0.0], [0.0]])
          for rule in (SEARCH, POLISH)}

_ROW_FIELDS = ('target', 'number', 'q', 'e', 'G', 'cost', 'ok', 'floor', 'cap', 'mu', 'nu',
               'window', 'quiet', 'steps', 'gain', 'stall', 'flat', 'done')


class Starting(typing.NamedTuple):
    """Runs about to start: their targets (M,), configurations (n, M), rule and numbers."""

    targets: np.ndarray
    q: np.ndarray
    rule: StopRule
    numbers: np.ndarray


def started(problem, starting, evaluated=None):
    """
    Return the Runs of a list of :class:`Starting`, or None when it is empty.

    ``evaluated`` is (e, G) of all their configurations in order, when already made.
    """
    runs, begin = None, 0
    for part in starting:
        end = begin + len(part.targets)
        new = Runs.start(problem, part, None if evaluated is None else (
            evaluated[0][:, begin:end], evaluated[1][..., begin:end]))
        runs, begin = (new if runs is None else runs.joined(new)), end
    return runs


class Runs:
    """
    The runs under way, configurations last: the last axis of every field is the run.

    ``target`` indexes the problem's targets and ``number`` numbers the run among the
    target's (``record``); ``q`` (n, M), ``e`` (6, M), ``G`` (see
    ``steps.evaluate``) and ``cost`` are those of the run's best point; ``ok`` tells it
    converged; ``floor`` and ``cap`` bound the damping, ``mu`` and ``nu`` set it; ``window``
    and ``quiet`` are the cost and the steps since it last fell enough; ``gain``, ``stall``
    and ``flat`` are the run's :class:`StopRule`; ``done`` tells it ended. ``edge`` (one
    bool) is False when no joint of any run is on a limit (then none is held).
    """

    def __init__(self, fields, edge):
        self.__dict__.update(fields)
        self.edge = edge

    @classmethod
    def start(cls, problem, starting, evaluated=None):
        """Start the runs of a :class:`Starting`; ``evaluated``: their (e, G) if made."""
        targets, q, rule, numbers = starting
        e, G = evaluate(problem, targets, q) if evaluated is None else evaluated
        scale, mu = damping_start(G)
        cost, count = G[-1, -1], len(targets)
        ok = converged(problem, e, cost)
        nu, gain, stall, flat, quiet, window = np.repeat(_START[rule], count, axis=1)
        window += cost
        return cls({
            'target': targets, 'number': numbers, 'q': q, 'e': e, 'G': G, 'cost': cost,
            'ok': ok, 'floor': MIN_DAMPING * scale, 'cap': MAX_DAMPING * scale, 'mu': mu,
            'nu': nu, 'window': window, 'quiet': quiet,
            'steps': np.zeros(count, dtype=np.intp), 'gain': gain, 'stall': stall,
            'flat': flat, 'done': ok}, problem.limits.on_limit(q))

    def __len__(self):
        """Return the number of runs."""
        return len(self.target)

    def kept(self, rows):
        """Return the runs of the given rows (indices)."""
        return Runs({name: np.take(getattr(self, name), rows, axis=-1)
                     for name in _ROW_FIELDS}, self.edge)

    def joined(self, other):
        """Return these runs followed by another's."""
        if not len(self):
            return other
        return Runs({name: np.concatenate([getattr(self, name), getattr(other, name)],
                                          axis=-1) for name in _ROW_FIELDS},
                    self.edge or other.edge)

    def _accept(self, accepted, q, e, G, edge):
        """Move the accepted runs to their new point (the others keep theirs)."""
        count = np.count_nonzero(accepted)
        if count == len(accepted):
            self.q, self.e, self.G, self.cost, self.edge = q, e, G, G[-1, -1], edge
        elif count:   # (the rejected restored: 2-4x faster than a copy with np.where)
            rejected = np.flatnonzero(~accepted)
            for new, old in ((q, self.q), (e, self.e), (G, self.G)):
                new[..., rejected] = old[..., rejected]
            self.q, self.e, self.G, self.cost = q, e, G, G[-1, -1]
            self.edge = self.edge or edge


def step(problem, runs, starting=()):
    """
    Take one damped step of every run (in place), apply the stopping rule; start runs.

    The step solves ``(J^T W J + damping I) h = J^T W e``, holding still the joints on a
    limit that it pushes out, and is accepted where it lowers the cost; the damping
    follows Nielsen's rule either way. A run whose step the linear model expects to lower
    the cost by less than ``flat`` times it (or by NaN) ends without it. ``runs.done`` then
    tells which runs ended (the timeout aside). The runs ``starting`` (a list of
    :class:`Starting`) are evaluated with the step, in one walk; return them (or None).
    """
    limits, cost, n = problem.limits, runs.cost, problem.n
    damping = np.maximum(runs.mu * np.sqrt(cost), runs.floor)
    A, g = runs.G[:n, :n].copy(), runs.G[:n, n]
    A.reshape(n * n, len(cost))[::n + 1] += damping
    h = solve(A, g)
    if runs.edge:
        h = held_step(A, g, h, runs.q, *limits.rows[-2:])
    predicted = (h * (damping * h + g)).sum(axis=0)   # the decrease of the linear model
    flat = ~(predicted >= runs.flat * cost) | (damping > runs.cap)
    taken = len(flat) - np.count_nonzero(flat)
    q, edge = limits.wrap(runs.q + h) if taken else (runs.q, runs.edge)
    fresh = None
    if starting:   # (one walk for the step and the runs that start)
        e, G = evaluate(problem, np.concatenate(
            [runs.target] * bool(taken) + [part.targets for part in starting]),
            np.concatenate([q] * bool(taken) + [part.q for part in starting], axis=1))
        m = len(flat) if taken else 0
        fresh = started(problem, starting, (e[:, m:], G[..., m:]))
        e, G = e[:, :m], G[..., :m]
    elif taken:
        e, G = evaluate(problem, runs.target, q)
    if taken:
        accepted = nielsen(runs, cost, G[n, n], predicted)
        if taken < len(flat):
            accepted &= ~flat
            runs.steps += ~flat
        else:
            runs.steps += 1
        runs._accept(accepted, q, e, G, edge)
        runs.ok = converged(problem, runs.e, runs.cost)
        gained = runs.cost < runs.gain * runs.window
        np.copyto(runs.window, runs.cost, where=gained)
        runs.quiet += 1.0
        np.copyto(runs.quiet, 0.0, where=gained)
    runs.done = (runs.ok | flat | (runs.quiet >= runs.stall)
                 | (runs.steps >= problem.max_iterations))
    return fresh
