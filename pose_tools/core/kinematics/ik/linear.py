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
The damped normal equations of a step, solved for every run: rows, configurations last.

``A`` is (n, n, M) symmetric positive definite (``J^T W J + lambda I``), ``g`` is (n, M).
Few systems go to LAPACK through ``np.linalg.solve`` (one call for the stack); from
``MANY_SYSTEMS`` on, a Cholesky factorization written on rows of M values is faster (some
250 numpy operations on M values each instead of M LAPACK calls: 3-6 times faster for 6 x 6
and 7 x 7 systems at 10,000 rows, measured).
"""

import numpy as np

__all__ = ['held_step', 'MANY_SYSTEMS', 'solve']

#: From this many runs on, :func:`solve` factorizes on rows and ``steps.evaluate`` multiplies
#: on rows (faster); below, each run's bits are those it has alone (LAPACK, ``np.matmul``).
MANY_SYSTEMS = 256


def _cholesky_solve(A, g):
    """Return h (n, M) with ``A h = g``: ``A = L L^T`` entry by entry, then two substitutions."""
    n, count = g.shape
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


def solve(A, g):
    """Return h (n, M) with ``A h = g`` for every run: A (n, n, M) positive definite."""
    if g.shape[1] >= MANY_SYSTEMS:
        return _cholesky_solve(A, g)
    return np.linalg.solve(A.transpose(2, 0, 1), g.T[:, :, None])[:, :, 0].T


def held_step(A, g, h, q, lower, upper):
    """
    Return h with the joints on a limit that h pushes out of it held still.

    For the runs with such a joint, its row and column of A become the identity's and its
    entry of g zero, and the system is solved again. q and h are (n, M), the limits (n, 1).
    """
    blocked = ((q <= lower) & (h < 0.0)) | ((q >= upper) & (h > 0.0))
    runs = np.flatnonzero(blocked.any(axis=0))
    if runs.size:
        n = len(g)
        blocked = blocked[:, runs]
        keep = 1.0 - blocked
        A_held = A[:, :, runs] * (keep[:, None] * keep[None, :])
        A_held.reshape(n * n, runs.size)[::n + 1] += blocked
        h[:, runs] = solve(A_held, g[:, runs] * keep)
    return h
