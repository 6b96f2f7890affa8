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
The random restarts: configurations drawn uniformly inside the limits, per target.

Restart k of a target starts from ``random_low + random_span * u`` (then wrapped), where the
uniforms u in [0, 1) are splitmix64 (Steele, Lea and Flood, "Fast splittable pseudorandom
number generators", OOPSLA 2014) of a counter: the key of the call (one 64-bit draw of the
``seed`` Generator, or of ``default_rng(seed)``), mixed with a hash of the target's own data
(its pose and its seed as given), restart k and the joint. So the restarts of a target depend
on that target and ``seed`` alone, not on the other targets of a batch, nor on the order in
which they ask: a batch gives each of its targets what a call with that target alone gives.
"""

import numpy as np

__all__ = ['Restarts']

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX_1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX_2 = np.uint64(0x94D049BB133111EB)
_SHIFTS = (np.uint64(30), np.uint64(27), np.uint64(31))
_MANTISSA = np.uint64(11)   # the top 53 bits of a draw make its double in [0, 1)
_UNIT = 2.0 ** -53


def _mixed(x):
    """Return splitmix64's finalizer of a uint64 array (x is overwritten)."""
    x ^= x >> _SHIFTS[0]
    x *= _MIX_1
    x ^= x >> _SHIFTS[1]
    x *= _MIX_2
    x ^= x >> _SHIFTS[2]
    return x


def _key(seed):
    """Return the 64-bit key (a (1,) uint64 array) of an int seed or a numpy Generator."""
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    return rng.integers(0, 2 ** 64, size=1, dtype=np.uint64, endpoint=False)


class Restarts:
    """
    The restart configurations of one problem (the key is drawn at the first restart).

    ``draw(limits, targets, counts)`` returns configurations as rows (n, M): restart
    ``counts[i]`` of target ``targets[i]``.
    """

    def __init__(self, problem):
        self.problem = problem
        self.keys = None

    def _target_keys(self):
        """Return a uint64 key per target: the call's key mixed with its pose and seed."""
        problem = self.problem
        data = np.ascontiguousarray(np.concatenate([problem.targets, problem.given], axis=1))
        bits = data.view(np.uint64)
        odd = _mixed(np.arange(1, bits.shape[1] + 1, dtype=np.uint64) * _GOLDEN)
        odd |= np.uint64(1)
        folded = (bits * odd).sum(axis=1, dtype=np.uint64)   # (wraps modulo 2^64)
        return _mixed(folded ^ _mixed(_key(problem.seed)))

    def draw(self, limits, targets, counts):
        """Return the configurations (n, M), wrapped into the windows and the limits."""
        if self.keys is None:
            self.keys = self._target_keys()
        n = limits.n
        counter = (counts.astype(np.uint64)[:, None] * np.uint64(n)
                   + np.arange(1, n + 1, dtype=np.uint64))
        x = _mixed(self.keys[targets][:, None] + counter * _GOLDEN)
        u = (x >> _MANTISSA).astype(np.float64) * _UNIT
        return limits.wrap(np.ascontiguousarray((limits.random_low + limits.random_span * u).T))[0]
