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
The step of damped least squares (Levenberg-Marquardt) for inverse kinematics.

Each formula serves one configuration (floats, or an (n, n) system) and a batch kept as
rows (configurations last) alike: the twist error, the normal matrix ``[J^T; e^T] W [J^T;
e^T]^T``, the damping and its rule (Nielsen; Madsen, Nielsen and Tingleff 2004, section
3.2), joints held on a limit, the wrap into the limits, and the solves of the damped normal
equations. ``inverse`` runs them.
"""

import functools

import numpy as np

__all__ = ['blocked_joints', 'damped', 'damping_of', 'damping_start', 'damping_update',
           'freeze', 'gain_ratio', 'model_decrease', 'normal_matrix', 'normal_rows',
           'packed_diagonal', 'solve', 'solve_rows', 'twist_error', 'wrapped']

_TAU = 1e-1              # initial damping, relative to the largest diagonal of J^T W J
_MIN_DAMPING = 1e-12     # the damping never falls below this (relative)
_DELTA = 1
_SLOWEST_FALL = 0.6      # the damping falls at most to this fraction a step (Nielsen: 1/3)
_FEW_ROWS = 256          # fewer systems than this: solve_rows calls LAPACK (measured)
_MANY_ROWS = 300         # from this many rows normal_matrix makes the lower triangle alone


def twist_error(target, current, log_map):
    """
    Return the 6 entries ``[p_t - p; log(R_t R^T)]`` of two frames given as 12-tuples.

    Entries are floats or rows (a batch); ``log_map`` is ``log_map_floats`` or
    ``log_map_rows`` of the rotation-vector module. Position in metres, rotation in radians,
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


def normal_matrix(X, weights, unit_weights):
    """
    Return ``G = X W X^T`` of ``X = [J^T; e^T]``, shape (n + 1, 6) or rows (n + 1, 6, M).

    One product gives the normal equations: ``G[:n, :n] = J^T W J``, ``G[:n, n] = J^T W e``
    (and ``G[n, n] = e^T W e``); ``weights`` (6,), skipped when ``unit_weights``. G is
    (n + 1, n + 1); rows give its lower triangle packed row by row, ((n + 2)(n + 1) / 2, M)
    (the batch keeps the configurations last and no entry twice; see :func:`normal_rows`).
    """
    if X.ndim == 2:
        return (X if unit_weights else X * weights).dot(X.T)
    XW = X if unit_weights else X * weights[:, None]
    size, count = X.shape[0], X.shape[2]
    if count < _MANY_ROWS:
        return np.take(np.einsum('irm,jrm->ijm', XW, X).reshape(size * size, count),
                       _packed(size)[1], axis=0)
    G = np.empty((size * (size + 1) // 2, count))
    start = 0   # many rows: row i of the lower triangle at once (2x faster than the whole G)
    for i in range(size):
        np.einsum('rm,jrm->jm', XW[i], X[:i + 1], out=G[start:start + i + 1])
        start += i + 1
    return G


@functools.lru_cache(maxsize=None)
def _packed(size):
    """
    Return the indices of a symmetric (size, size) matrix's lower triangle packed row by row.

    (The packed row of every entry, flat (size^2,); the flat index of every packed entry.)
    """
    row = np.array([[max(i, j) * (max(i, j) + 1) // 2 + min(i, j) for j in range(size)]
                    for i in range(size)])
    return row.ravel(), np.array([i * size + j for i in range(size) for j in range(i + 1)])


def normal_rows(G, n):
    """
    Return (A, g), views of packed rows G of :func:`normal_matrix` (n joints).

    A: the lower triangle of ``J^T W J`` packed row by row ((n + 1) n / 2, M); g: ``J^T W e``
    (n, M).
    """
    size = n * (n + 1) // 2
    return G[:size], G[size:size + n]


def packed_diagonal(A, n):
    """Return the diagonal (n, M) of a packed lower triangle A of :func:`normal_rows`."""
    return np.take(A, [i * (i + 3) // 2 for i in range(n)], axis=0)


def _diagonal(A):
    """Return a view of the diagonal of a contiguous A (n, n) or (n, n, M): (n,) or (n, M)."""
    n = A.shape[0]
    return A.reshape((n * n,) + A.shape[2:])[::n + 1]


def damped(A, damping, identity=None):
    """
    Return ``A + damping I``: A (n, n) with ``identity`` (n, n), or rows and damping (M,).

    Rows: A is the packed lower triangle of :func:`normal_rows`; the result is (n, n, M), a
    copy with damping added to its diagonal (2x faster than adding ``identity * damping``;
    no identity needed). One configuration adds ``identity * damping`` (0.5 us faster on
    6 x 6 than the copy and the strided add).
    """
    if identity is not None:
        return A + identity * damping
    n = int(round((8 * A.shape[0] + 1) ** 0.5 - 1)) // 2
    A = np.take(A, _packed(n)[0], axis=0).reshape(n, n, -1)
    _diagonal(A)[...] += damping
    return A


def freeze(A, g, blocked):
    """
    Return A and g with the joints where ``blocked`` (0/1 floats) is 1 held still.

    Their rows and columns of A become those of the identity and their entries of g zero.
    One configuration: A (n, n), g and blocked (n,); rows: A (n, n, M), g and blocked (n, M).
    """
    keep = 1.0 - blocked
    A = A * (keep[:, None] * keep[None, :])
    _diagonal(A)[...] += blocked
    return A, g * keep


try:  # the gufunc behind np.linalg.solve, without its per-call checks (~5 us on 6x6)
    from numpy.linalg._umath_linalg import solve1 as _solve1
except ImportError:  # pragma: no cover - other numpy layouts
    def _solve1(A, g):
        return np.linalg.solve(A, g[..., None])[..., 0]


def solve(A, g):
    """Return h with ``A h = g`` of one configuration: A (n, n) positive definite, g (n,)."""
    return _solve1(A, g)


def solve_rows(A, g):
    """
    Return h (n, M) with ``A h = g`` for rows: A (n, n, M) positive definite, g (n, M).

    Cholesky ``A = L L^T`` entry by entry on rows of M systems, then the two triangular
    solves; some 250 numpy operations on M values each instead of M LAPACK calls (about 6
    times faster for 7 x 7 systems). Below ``_FEW_ROWS`` systems the LAPACK calls are faster.
    """
    n, count = g.shape
    if count < _FEW_ROWS:
        return _solve1(A.transpose(2, 0, 1), g.T).T
    product = np.empty(count)   # (every s - a * b in place: ~12% faster at 10,000 rows)

    def minus_products(s, pairs):
        for a, b in pairs:
            np.subtract(s, np.multiply(a, b, out=product), out=s)
        return s

    L = [[None] * n for _ in range(n)]
    inverse_diagonal = [None] * n
    for j in range(n):
        Lj = L[j]
        inverse_diagonal[j] = 1.0 / np.sqrt(minus_products(A[j, j].copy(), zip(Lj[:j], Lj)))
        for i in range(j + 1, n):
            Li = L[i]
            Li[j] = minus_products(A[i, j].copy(), zip(Li[:j], Lj))
            Li[j] *= inverse_diagonal[j]
    y = [None] * n
    for i in range(n):
        y[i] = minus_products(g[i].copy(), zip(L[i][:i], y))
        y[i] *= inverse_diagonal[i]
    h = np.empty(g.shape)
    for i in range(n - 1, -1, -1):
        s = minus_products(y[i], ((L[k][i], h[k]) for k in range(i + 1, n)))
        np.multiply(s, inverse_diagonal[i], out=h[i])
    return h


def blocked_joints(q, h, lower, upper):
    """Tell the joints on a limit that the step h would push out of it (one joint, or arrays)."""
    return ((q <= lower) & (h < 0.0)) | ((q >= upper) & (h > 0.0))


def wrapped(q, lower, upper, start, turn, per_turn, floor, larger, smaller):
    """
    Return q moved by whole turns into ``[start, start + turn)``, then clipped into the limits.

    Floats (math.floor, max, min: one joint) or arrays (numpy's: broadcast over joints and
    configurations); ``turn`` and ``per_turn`` are 0 for prismatic joints.
    """
    return smaller(larger(q - turn * floor((q - start) * per_turn), lower), upper)


def model_decrease(h, damping, g):
    """
    Return the terms of ``h^T (damping h + g)``, the decrease the linear model predicts.

    The decrease of ``e^T W e`` for the step h (Madsen et al., eq. 3.14, for twice their F);
    floats (one joint) or arrays.
    """
    return h * (damping * h + g)


def damping_update(mu, nu, gain, accepted):
    """
    Return the next (mu, nu) of Nielsen's rule from the gain ratio of the last step.

    Accepted (``accepted`` 1.0): ``mu * max(_SLOWEST_FALL, 1 - (2 gain - 1)^3)`` and nu = 2;
    rejected (0.0): ``mu * nu`` and nu doubled. Floats or arrays alike (no branches). Nielsen
    bounds the factor by 1/3; 0.6 takes fewer steps from random seeds (measured, 3000
    targets: median 10 instead of 11 (UR5e), 13 instead of 14 (Panda)).
    """
    factor = _larger(1.0 - (2.0 * gain - 1.0) ** 3, _SLOWEST_FALL)
    return (mu * (accepted * factor + (1.0 - accepted) * nu),
            2.0 * (accepted + (1.0 - accepted) * nu))


def _larger(a, b):
    """Return max(a, b) of floats or arrays: ``(a + b + |a - b|) / 2``."""
    return 0.5 * (a + b + abs(a - b))


def damping_start(largest_diagonal, cost):
    """
    Return (scale, mu) of a new run from the largest diagonal entry of ``J^T W J``.

    The damping of a step is ``mu |e|_W^_DELTA`` (at least ``_MIN_DAMPING scale``), so it
    vanishes with the error and the last steps converge quadratically (Fan and Yuan); mu
    starts at ``_TAU scale / |e|_W^_DELTA`` and follows Nielsen's rule.
    """
    scale = _larger(largest_diagonal, 1e-12)
    return scale, _TAU * scale / (cost + 1e-300) ** (0.5 * _DELTA)


def damping_of(mu, cost, scale):
    """Return the damping ``max(mu |e|_W^_DELTA, _MIN_DAMPING scale)`` of a step."""
    return _larger(mu * cost ** (0.5 * _DELTA), _MIN_DAMPING * scale)


def gain_ratio(cost, cost_new, predicted):
    """Return the actual over the predicted decrease of the cost, for Nielsen's rule."""
    return (cost - cost_new) / (predicted + 1e-300)
