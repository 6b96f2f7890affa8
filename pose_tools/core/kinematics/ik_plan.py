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
The per-call constants of inverse kinematics: a chain's limits, wrap windows and weights.

``plan_of(chain, weights, tolerance)`` returns the :class:`Plan` the solvers of ``inverse``
read (cached per chain, which is immutable, and per weights and tolerance).
"""

import math
import operator
import weakref

import numpy as np

from .damped_steps import wrapped

__all__ = ['Limits', 'Plan', 'plan_of']

_TWO_PI = 2.0 * math.pi
_UNLIMITED_PRISMATIC = 1.0   # half-width [m] of the random range of an unlimited slider


class Limits:
    """Constants of a chain's limits: wrap windows and the random range (cached per chain)."""

    def __init__(self, chain):
        lower, upper = chain.lower_limits, chain.upper_limits
        revolute = ~chain._const.prismatic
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
        self.random_low = np.where(np.isfinite(lower), lower, middle - half)
        self.random_high = np.where(np.isfinite(upper), upper, middle + half)
        self.identity = np.eye(self.n)
        self.plans = {}   # (weights, tolerance) -> Plan
        zero = np.minimum(np.maximum(np.zeros(self.n), lower), upper)
        self.default_seed = np.where((zero == 0.0) | ~(low & high), zero, middle)
        # per joint, as floats for one configuration: the arguments of ``wrapped``, and a
        # range inside the limits and the window (1e-9 rad from its ends) that it leaves alone
        self.joints = list(zip(lower.tolist(), upper.tolist(), self.window_start.tolist(),
                               self.turn.tolist(), self.per_turn.tolist()))
        window_end = np.where(revolute, self.window_start + _TWO_PI - 1e-9, np.inf)
        self.untouched_low = np.maximum(lower, np.where(
            revolute, self.window_start + 1e-9, -np.inf)).tolist()
        self.untouched_high = np.minimum(upper, window_end).tolist()
        self.lower_list, self.upper_list = lower.tolist(), upper.tolist()


_LIMITS = weakref.WeakKeyDictionary()   # DHChain -> Limits (chains are immutable)


def plan_of(chain, weights, tolerance):
    """Return the _Plan of a chain, weights and tolerance (cached with the chain's limits)."""
    limits = _LIMITS.get(chain)
    if limits is None:
        limits = _LIMITS.setdefault(chain, Limits(chain))
    key = (tuple(weights.tolist()), tolerance)
    plan = limits.plans.get(key)
    if plan is None:
        if len(limits.plans) > 16:
            limits.plans.clear()
        plan = limits.plans[key] = Plan(chain, limits, weights, tolerance)
    return plan


class Plan:
    """The per-call constants: the chain, its limits, the weights and the tolerance."""

    def __init__(self, chain, limits, weights, tolerance):
        self._chain = weakref.ref(chain)  # cached with the chain's limits: no strong reference
        self.__dict__.update(limits.__dict__)
        del self.plans
        self.weights = weights
        self.weight_list = weights.tolist()
        self.unit_weights = all(w == 1.0 for w in self.weight_list)
        self.check_mask = [1.0 if w > 0.0 else 0.0 for w in self.weight_list]
        self.tolerance = tolerance
        self.tolerance_squared = tolerance * tolerance

    @property
    def chain(self):
        """Return the DHChain (held weakly: plans are cached with the chain)."""
        return self._chain()

    def wrap(self, q):
        """Wrap revolute angles into their window by whole turns, then clip into the limits."""
        return wrapped(q, self.lower, self.upper, self.window_start, self.turn, self.per_turn,
                       np.floor, np.maximum, np.minimum)

    def wrap_floats(self, q):
        """
        Return ``wrap`` of one configuration (a list of floats) as a list, and ``on_limit``.

        A configuration strictly inside the untouched ranges (which lie inside the limits)
        is returned as it is, and is on no limit.
        """
        if all(map(operator.lt, self.untouched_low, q)) and all(
                map(operator.lt, q, self.untouched_high)):
            return q, False  # what wrapped gives, without its calls
        floor = math.floor
        q = [v if low <= v < high else wrapped(v, *joint, floor, max, min)
             for v, low, high, joint in zip(q, self.untouched_low, self.untouched_high,
                                            self.joints)]
        return q, self.on_limit(q)

    def on_limit(self, q):
        """Tell whether a joint of one configuration (list of floats) is on a limit."""
        return any(map(operator.le, q, self.lower_list)) or any(
            map(operator.ge, q, self.upper_list))

    def random(self, rng, count=None):
        """Return configurations drawn uniformly inside the limits (windows where unlimited)."""
        size = self.n if count is None else (count, self.n)
        return self.wrap(rng.uniform(self.random_low, self.random_high, size))

    def cost(self, e):
        """Return ``e^T W e`` of a twist error (6 floats, or rows)."""
        w = self.weight_list
        return (w[0] * e[0] * e[0] + w[1] * e[1] * e[1] + w[2] * e[2] * e[2]
                + w[3] * e[3] * e[3] + w[4] * e[4] * e[4] + w[5] * e[5] * e[5])

    def converged(self, e):
        """Tell whether the checked position and rotation parts are within the tolerance."""
        m, tol2 = self.check_mask, self.tolerance_squared
        return ((m[0] * e[0] * e[0] + m[1] * e[1] * e[1] + m[2] * e[2] * e[2] <= tol2)
                & (m[3] * e[3] * e[3] + m[4] * e[4] * e[4] + m[5] * e[5] * e[5] <= tol2))

    def nearest_turn(self, q, reference):
        """Shift revolute angles by whole turns towards reference where the limits allow."""
        moved = q + self.turn * np.round((reference - q) * self.per_turn)
        return np.where((moved >= self.lower) & (moved <= self.upper), moved, q)
