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
The formulas of a damped least-squares step, on rows: configurations last, one per run.

:func:`evaluate` gives, at configurations q (n, M), the twist error e (6, M) of each run and
``G = X W X^T`` (n + 1, n + 1, M) of ``X = [J^T; e^T]`` (per run (n + 1, 6)): the normal equations
``G[:n, :n] = J^T W J``, ``G[:n, n] = J^T W e`` and the cost ``G[n, n] = e^T W e``, in one
product. The damping follows Nielsen's rule (Madsen, Nielsen and Tingleff 2004, section 3.2).
"""

import itertools

import numpy as np

from .linear import MANY_SYSTEMS
from ..evaluation import pose_and_jacobian_columns
from ...rotations.axis_angle import log_map

__all__ = ['converged', 'damping_start', 'evaluate', 'FLOAT_ROWS', 'nielsen', 'twist_error']

_TAU = 1e-1              # initial damping, relative to the largest diagonal of J^T W J
_MIN_SCALE = 1e-12       # the scale of the damping is at least this
_SLOWEST_FALL = 0.6      # the damping falls at most to this fraction a step (Nielsen: 1/3)
_TINY = 1e-300           # keeps the first damping of a run at its target finite
_NEAR = 4.0              # a cost above _NEAR tol^2 max(w) is not converged (2 with rounding)
#: Fewer runs than this are walked one by one on Python floats, the rest as numpy rows (the
#: same walk and twist error, the same bits): one run on floats costs ~8 us, rows ~200 us
#: whatever their number up to ~24 (UR5e, Panda); one run as rows, ~85 us. A single target
#: has up to three runs under way (``solver._LOOKAHEAD``).
FLOAT_ROWS = 20


def twist_error(target, current):
    """
    Return the 6 entries ``[p_t - p; log(R_t R^T)]`` of two frames given as 12-tuples.

    Entries are floats (one configuration) or rows (one entry per configuration), as
    ``rotations.axis_angle.log_map`` takes them. Position in metres, rotation in radians,
    both in the base frame (the frame of the Jacobian's rows).
    """
    a0, a1, a2, ap, a3, a4, a5, aq, a6, a7, a8, ar_ = target
    b0, b1, b2, bp, b3, b4, b5, bq, b6, b7, b8, br = current
    wx, wy, wz = log_map((a0 * b0 + a1 * b1 + a2 * b2, a0 * b3 + a1 * b4 + a2 * b5,
                          a0 * b6 + a1 * b7 + a2 * b8, a3 * b0 + a4 * b1 + a5 * b2,
                          a3 * b3 + a4 * b4 + a5 * b5, a3 * b6 + a4 * b7 + a5 * b8,
                          a6 * b0 + a7 * b1 + a8 * b2, a6 * b3 + a7 * b4 + a8 * b5,
                          a6 * b6 + a7 * b7 + a8 * b8))
    return (ap - bp, aq - bq, ar_ - br, wx, wy, wz)


def _walked_floats(problem, targets, q):
    """Return X (M, n + 1, 6) of few runs, each walked on Python floats."""
    chain, lists = problem.chain, problem.target_lists
    values = []
    for t, row in zip(targets.tolist(), q.T.tolist()):
        end, columns = pose_and_jacobian_columns(chain, row)
        values.extend(itertools.chain.from_iterable(columns))
        values.extend(twist_error(lists[t], end))
    return np.array(values).reshape(len(targets), problem.n + 1, 6)


def _walked_rows(problem, targets, q):
    """Return X (n + 1, 6, M) of many runs, walked as numpy rows."""
    end, columns = pose_and_jacobian_columns(problem.chain, q)
    columns.append(twist_error(problem.target_rows[:, targets], end))
    X = np.empty((len(columns), 6, len(targets)))
    for j, column in enumerate(columns):
        for r, entry in enumerate(column):   # (an entry that q does not move is a float)
            X[j, r] = entry
    return X


def _normal_rows(X, weights):
    """
    Return ``G = X W X^T`` (n + 1, n + 1, M) of X (n + 1, 6, M), for many runs.

    The lower triangle row by row, mirrored: 1.6x faster than the whole product at once.
    """
    size = len(X)
    XW = X * weights[:, None]
    G = np.empty((size, size, X.shape[2]))
    for i in range(size):
        np.einsum('rm,jrm->jm', XW[i], X[:i + 1], out=G[i, :i + 1])
        G[:i, i] = G[i, :i]
    return G


def evaluate(problem, targets, q):
    """
    Return (e, G) of runs at configurations q (n, M) for their targets (indices (M,)).

    e (6, M) is the twist error, ``G = X W X^T`` (n + 1, n + 1, M) (see the module
    docstring), both possibly views. Few runs are walked on floats, many as rows
    (``FLOAT_ROWS``): the same walk, the same bits. Below ``linear.MANY_SYSTEMS`` runs, G is
    one matrix product per run (``np.matmul`` on the stack), so that a run's bits do not
    depend on the other runs; from there on, ``einsum`` on the rows (3x faster).
    """
    if len(targets) < FLOAT_ROWS:
        X = _walked_floats(problem, targets, q)
    else:
        X = _walked_rows(problem, np.ascontiguousarray(targets), q)
        if len(targets) >= MANY_SYSTEMS:
            return X[-1], _normal_rows(X, problem.weights)
        X = np.ascontiguousarray(X.transpose(2, 0, 1))
    G = np.matmul(X * problem.weights, X.transpose(0, 2, 1))
    return X[:, -1].T, G.transpose(1, 2, 0)


def converged(problem, e, cost):
    """
    Tell, per run, whether the checked position and rotation errors are within tolerance.

    A run whose cost exceeds ``_NEAR`` times the weighted tolerance has not (the cost is at
    most the largest weight times the two checked parts), and none needs its errors summed.
    """
    tolerance_squared = problem.tolerance * problem.tolerance
    near = cost <= _NEAR * tolerance_squared * problem.largest_weight
    if not np.count_nonzero(near):
        return near
    parts = (e * e * problem.check).reshape(2, 3, -1).sum(axis=1)
    return parts.max(axis=0) <= tolerance_squared


def damping_start(G):
    """
    Return (scale, mu) of new runs from their normal matrices G (n + 1, n + 1, M).

    ``scale`` is the largest diagonal entry of ``J^T W J`` (at least ``_MIN_SCALE``); the
    damping of a step is ``mu |e|_W`` (at least a tiny share of the scale, ``runs``), so it
    vanishes with the error and the last steps converge quadratically (Fan and Yuan); mu
    starts at ``_TAU scale / |e|_W`` and follows Nielsen's rule (:func:`nielsen`).
    """
    n = len(G) - 1
    diagonal = np.diagonal(G[:n, :n])   # (M, n)
    scale = np.maximum(diagonal.max(axis=1, initial=0.0), _MIN_SCALE)
    return scale, _TAU * scale / np.sqrt(G[n, n] + _TINY)


def nielsen(runs, cost, cost_new, predicted):
    """
    Update ``runs.mu`` and ``runs.nu`` by Nielsen's rule after a step; return accepted.

    The step is accepted when it lowers the cost; the gain ratio is the actual over the
    predicted decrease. Accepted: ``mu * max(_SLOWEST_FALL, 1 - (2 gain - 1)^3)`` and nu = 2;
    rejected: ``mu * nu`` and nu doubled. Nielsen bounds the factor by 1/3; 0.6 takes fewer
    steps from random seeds (measured, 3000 targets: median 10 instead of 11 (UR5e), 13
    instead of 14 (Panda)).
    """
    accepted = cost_new < cost
    count = np.count_nonzero(accepted)
    if count:
        t = 2.0 * (cost - cost_new) / predicted - 1.0
        factor = np.maximum(1.0 - t * t * t, _SLOWEST_FALL)
    if count == len(accepted):
        runs.mu *= factor
        runs.nu.fill(2.0)
        return accepted
    if count:
        np.copyto(factor, runs.nu, where=~accepted)
    runs.mu *= factor if count else runs.nu
    runs.nu += runs.nu
    np.copyto(runs.nu, 2.0, where=accepted)
    return accepted
