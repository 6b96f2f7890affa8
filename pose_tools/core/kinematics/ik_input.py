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
The input checks of :func:`inverse.inverse_kinematics`: options, targets and seeds.

Each raises ``InputError`` naming the field; each gives one target (a 4 x 4 transform and an
(n,) seed) as Python floats for the float solver, and a batch as arrays.
"""

import math
import numbers

import numpy as np

from .._arrays import InputError
from ..transforms import check_transform, transform_floats

__all__ = ['IK_DEFAULT_WEIGHTS', 'check_options', 'seeds_of', 'targets_of']

#: The default weights of the rows ``(vx, vy, vz, wx, wy, wz)``: a radian of orientation error
#: costs as much as 0.32 m of position error (0.1 = 0.32^2). From random seeds fewer runs end in
#: a local minimum than with unit weights (UR5e 13% instead of 17%, Panda 38% instead of 41%)
#: and they take fewer steps: the median solve is 6% (UR5e) and 14% (Panda) faster (3,000 and
#: 2,000 targets; 0.05, 0.2, 0.3 and 0.5 measured slower). KDL's LMA solver weights the
#: orientation down too (0.1 on the error, 0.01 in the cost).
IK_DEFAULT_WEIGHTS = np.array([1.0, 1.0, 1.0, 0.1, 0.1, 0.1])
IK_DEFAULT_WEIGHTS.flags.writeable = False


def _positive_int(value, name, minimum):
    if type(value) is int and value >= minimum:  # the common case, without the ABC checks
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise InputError(name, f' must be an integer >= {minimum}, got {value!r}')
    return int(value)


def check_options(tolerance, weights, position_only, max_iterations, max_restarts, timeout,
                  seed):
    """Check the options of inverse_kinematics; return (tolerance, weights (6,))."""
    try:
        tol = float(tolerance)
    except (TypeError, ValueError):
        tol = math.nan
    if not (math.isfinite(tol) and tol > 0.0) or isinstance(tolerance, bool):
        raise InputError('tolerance', f' must be a finite number > 0, got {tolerance!r}')
    if weights is None:
        w = np.ones(6) if position_only else IK_DEFAULT_WEIGHTS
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
    if weights is not None and not (w[:3] > 0.0).any() and not (w[3:] > 0.0).any():
        raise InputError('weights', ': at least one weight must be > 0')
    _positive_int(max_iterations, 'max_iterations', 1)
    _positive_int(max_restarts, 'max_restarts', 0)
    if timeout is not None:
        try:
            limit = float(timeout)
        except (TypeError, ValueError):
            limit = math.nan
        if not limit >= 0.0 or isinstance(timeout, bool):
            raise InputError('timeout', f' must be None or a number of seconds >= 0, got '
                             f'{timeout!r}')
    fast_seed = type(seed) is int and seed >= 0
    if not fast_seed and not isinstance(seed, np.random.Generator) and (
            isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0):
        raise InputError('seed', f' must be an integer >= 0 or a numpy Generator, got {seed!r}')
    return tol, w


def targets_of(T_target):
    """Return the validated targets: 12 floats (one target), or (N, 12) top rows; single."""
    floats = transform_floats(T_target)
    if floats is None:
        try:
            T = check_transform(T_target)
        except InputError as err:
            raise err.renamed('T_target') from None
        if T.ndim == 3:
            return T[:, :3, :].reshape(-1, 12), False
        floats = T.ravel().tolist()
    return tuple(floats[:12]), True


def seeds_of(plan, q_seed, count, single):
    """Return the seeds moved into the limits (one target: a list), and the seeds as given."""
    if q_seed is None:
        given, values = plan.default_seed, None
    else:
        try:
            given, values = plan.chain._joint_values(q_seed)
        except InputError as err:
            raise err.renamed('q_seed') from None
        if given.ndim == 2 and (single or given.shape[0] != count):
            raise InputError('q_seed', f': expected shape ({plan.n},) or ({count}, {plan.n}) '
                             f'(one seed for every target), got {given.shape}')
    if single:
        return plan.wrap_floats(given.tolist() if values is None else values)[0], given
    given = np.broadcast_to(given, (count, plan.n))
    return plan.wrap(given), given
