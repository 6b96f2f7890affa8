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
The compiled form of a chain (:class:`Plan`) that the walker of ``evaluation`` runs.

Compilation turns every joint axis into the z axis of a rotated frame (``O_k C_k`` with
``C_k z = axis``, a signed permutation for a coordinate axis), so the walker only ever turns
about or slides along z, and classifies every fixed rotation as the identity, a quarter
turn about x, y or z, another signed permutation or general, so that sparse ones cost no
products. A walk that needs no link frames folds the fixed joints into the next step.
``Plan.joint_values`` is the one check of joint values q.
"""

import math
import typing

import numpy as np

from .._arrays import batch_error, InputError
from ..ranges import check_magnitude, MAX_JOINT_ANGLE, MAX_LENGTH

__all__ = ['CHAIN_JOINT_KINDS', 'Plan', 'Step']

CHAIN_JOINT_KINDS = ('revolute', 'prismatic', 'fixed')
REVOLUTE, PRISMATIC, FIXED = 0, 1, 2
# Rotation kinds of a fixed step (see _fixed_step): quarter turns about x, y or z are kinds
# of their own (the walker swaps two columns), other signed permutations and general ones.
ROT_IDENTITY, ROT_PERMUTATION, ROT_GENERAL, ROT_X, ROT_Y, ROT_Z = range(6)
#: The signed permutation ((source column, sign) per new column) of a quarter turn.
_QUARTER_TURN_OF = {
    ((0, 1.0), (2, 1.0), (1, -1.0)): (ROT_X, 1), ((0, 1.0), (2, -1.0), (1, 1.0)): (ROT_X, -1),
    ((2, -1.0), (1, 1.0), (0, 1.0)): (ROT_Y, 1), ((2, 1.0), (1, 1.0), (0, -1.0)): (ROT_Y, -1),
    ((1, 1.0), (0, -1.0), (2, 1.0)): (ROT_Z, 1), ((1, -1.0), (0, 1.0), (2, 1.0)): (ROT_Z, -1),
}
# Entries within this of 0 or +-1 make a rotation a signed permutation (cos(pi/2) = 6e-17).
_SNAP = 1e-15


def _alignment(axis):
    """Return a rotation C (3, 3) with C @ z = axis: a signed permutation for +-x, +-y, +-z."""
    u = np.asarray(axis, dtype=np.float64)
    k = int(np.argmax(np.abs(u)))
    if np.all(np.abs(np.delete(u, k)) <= _SNAP):
        sign = 1.0 if u[k] > 0 else -1.0
        i, j = (k + 1) % 3, (k + 2) % 3   # a right-handed (e_i, e_j, sign e_k) with det 1
        C = np.zeros((3, 3))
        C[k, 2] = sign
        C[i, 0] = 1.0
        C[j, 1] = sign
        return C
    # Rodrigues rotation taking z to u (u is not +-z here).
    v = np.cross((0.0, 0.0, 1.0), u)
    s, c = np.linalg.norm(v), u[2]
    K = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]]) / s
    return np.eye(3) + s * K + (1.0 - c) * (K @ K)


def _fixed_step(T):
    """
    Return a fixed transform (4, 4) as the walker's ``(kind, rotation, translation)``.

    ``rotation`` is None (identity), the direction (1 or -1) of a quarter turn ``ROT_X``,
    ``ROT_Y``, ``ROT_Z``, three ``(source column, sign)`` pairs (another signed
    permutation: new column j is sign times old column source) or the 9 entries of R, row
    major; ``translation`` the 3 entries of t, or None when t = 0.
    """
    R, t = T[:3, :3], T[:3, 3]
    trans = None if not t.any() else tuple(t.tolist())
    rounded = np.where(np.abs(R) <= _SNAP, 0.0, np.where(np.abs(np.abs(R) - 1.0) <= _SNAP,
                                                         np.sign(R), R))
    if np.array_equal(rounded, np.eye(3)):
        return (ROT_IDENTITY, None, trans)
    if np.all(np.isin(rounded, (-1.0, 0.0, 1.0))) and np.all(np.abs(rounded).sum(0) == 1):
        pairs = tuple((int(np.flatnonzero(rounded[:, j])[0]),
                       float(rounded[np.flatnonzero(rounded[:, j])[0], j])) for j in range(3))
        return (*_QUARTER_TURN_OF.get(pairs, (ROT_PERMUTATION, pairs)), trans)
    return (ROT_GENERAL, tuple(R.ravel().tolist()), trans)


_IDENTITY_STEP = (ROT_IDENTITY, None, None)


def _homogeneous(R, t=(0.0, 0.0, 0.0)):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


class Step(typing.NamedTuple):
    """One joint of a compiled chain: a fixed transform, then a motion about or along z."""

    fixed: tuple        # _fixed_step of the transform before the motion, None: identity
    kind: int           # REVOLUTE, PRISMATIC or FIXED
    variable: int       # index into q, -1 for FIXED
    mimic: tuple        # None (the value is q[variable]) or (multiplier, offset)
    before: typing.Any  # None (no frame), () (the frame as it is) or the fixed step C_k^T
    after: typing.Any   # the same, after the motion


def _steps(chain, marks):
    """
    Return the steps of a chain, the tool last; fixed joints without a frame in ``marks`` fold.

    ``acc`` maps the walker's frame after the last step into the chain's true frame there:
    ``C^T`` after a moving joint whose axis was turned onto z, times the fixed joints since.
    """
    acc = np.eye(4)
    steps = []
    for k, joint in enumerate(chain.joints):
        before, after = (k, False) in marks, (k, True) in marks
        if joint.kind == 'fixed' and not (before or after):
            acc = acc @ joint.origin
            continue
        C = _homogeneous(np.eye(3) if joint.kind == 'fixed' else _alignment(joint.axis))
        fixed = _fixed_step(acc @ joint.origin @ C)
        correction = () if np.array_equal(C, np.eye(4)) else _fixed_step(C.T)
        mimic = (joint.multiplier, joint.offset)
        steps.append(Step(None if fixed == _IDENTITY_STEP else fixed,
                          CHAIN_JOINT_KINDS.index(joint.kind), joint.variable,
                          None if mimic == (1.0, 0.0) else mimic,
                          correction if before else None, correction if after else None))
        acc = C.T
    tool = _fixed_step(acc @ chain.tool_transform)
    if tool != _IDENTITY_STEP:   # the tool transform, as a last fixed step
        steps.append(Step(tool, CHAIN_JOINT_KINDS.index('fixed'), -1, None, None, None))
    return tuple(steps)


class Plan:
    """
    The compiled chain that ``evaluation`` walks (built once per chain).

    ``steps`` walk to the end effector (fixed joints folded into the next step);
    ``frame_steps`` also stop at every link frame of the chain.
    """

    def __init__(self, chain):
        self.steps = _steps(chain, set())
        self.frame_steps = _steps(chain, set(chain.frames))
        B = chain.base_transform
        self.start = tuple(B[:3, :].ravel().tolist())   # the top rows (see evaluation)
        self.names = chain.joint_names
        prismatic = [False] * len(chain.joint_names)
        for joint in chain.joints:
            if joint.kind == 'prismatic':
                prismatic[joint.variable] = True
        self.prismatic_flags = tuple(prismatic)
        self.prismatic = np.array(prismatic, dtype=bool)
        self.prismatic.flags.writeable = False
        self.limits = tuple(zip(chain.lower_limits.tolist(), chain.upper_limits.tolist()))
        self.lower, self.upper = chain.lower_limits, chain.upper_limits
        self.n_frames = len(chain.frames) + 1
        # Variable j drives the j-th moving joint alone, as itself (no mimic joints).
        moving = [step for step in self.steps if step.kind != FIXED]
        self.one_joint_per_variable = [step.variable for step in moving] == \
            list(range(len(self.names))) and all(step.mimic is None for step in moving)

    def joint_values(self, q):
        """
        Check q and return (q as a float64 ndarray, its values as a list or None).

        The list is given for one configuration (shape (n_joints,)) and None for a batch.
        """
        try:
            arr = np.asarray(q, dtype=np.float64)
        except (TypeError, ValueError) as err:
            raise InputError('q', f': cannot be read as numbers ({err})') from None
        n = len(self.names)
        if arr.ndim == 1 and arr.shape[0] == n:
            vals = arr.tolist()
            # Cheap check first: finite (NaN slips through min and max, not through the sum)
            # and inside the smaller bound; anything else takes the exact per-joint check.
            if n and not (math.isfinite(sum(vals)) and min(vals) >= -MAX_LENGTH
                          and max(vals) <= MAX_LENGTH):
                self._check_batch(arr[None])
            return arr, vals
        if arr.ndim == 2 and arr.shape[1] == n:
            if arr.size and not (np.isfinite(arr).all() and arr.min() >= -MAX_LENGTH
                                 and arr.max() <= MAX_LENGTH):
                self._check_batch(arr)
            return arr, None
        got = f'{arr.shape[-1]} values (shape {arr.shape})' if arr.ndim in (1, 2) else \
            f'shape {arr.shape}'
        raise InputError('q', f': expected {n} joint values (shape ({n},) or (N, {n})), '
                         f'got {got}')

    def _check_batch(self, batch):
        """Raise the InputError of the first non-finite or out-of-range joint value."""
        bad = ~np.isfinite(batch)
        if bad.any():
            item = int(np.argmax(bad.any(axis=1)))
            j = int(np.argmax(bad[item]))
            raise batch_error('q', f'[{j}] (joint {self.names[j]}) is not finite '
                              f'({batch[item, j]})', item, len(batch))
        flags = self.prismatic_flags
        check_magnitude(batch, np.array([MAX_LENGTH if p else MAX_JOINT_ANGLE for p in flags]),
                        'q', ['m' if p else 'rad' for p in flags], batch=True,
                        labels=[f'joint {name}' for name in self.names])
