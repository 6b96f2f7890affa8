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
The one kinematic model of a serial chain, which DH tables and URDF files both compile into.

Model
-----
``T_base_tip(q) = B * O_1 M_1(q) * O_2 M_2(q) * ... * O_n M_n(q) * T``: a base transform
``B``, then per joint a fixed transform ``O_k`` (the joint frame in the frame before it, a
URDF joint's ``<origin>``) and a motion ``M_k``: a rotation by the joint value about the unit
``axis`` (``revolute``; a URDF ``continuous`` joint is a revolute joint without limits), a
translation along it (``prismatic``), or nothing (``fixed``), then a tool transform ``T``.
The frame after ``M_k`` is the joint's ``child`` (a URDF child link).

The joint value of joint k is ``multiplier * q[variable] + offset``: ``variable`` indexes the
chain's variables ``joint_names`` (base to tip), so a mimic joint follows its parent, and a
chain joint that mimics a joint off the chain makes that joint a variable. The geometric
Jacobian column of a variable sums ``multiplier`` times the columns of the joints it drives.
Limits are per variable (a mimic joint's own limits are not checked, as in
robot_state_publisher).

Units: metres and radians; transforms are (4, 4) homogeneous matrices acting on column
vectors. ``frames`` picks the link frames :func:`evaluation.link_transforms` returns: pairs
``(k, after_motion)``, the frame of joint k before (``False``) or after (``True``) its motion;
by default every joint's child. Invalid input raises ``InputError`` naming the field.

Compilation (:class:`Plan`) turns every axis into the z axis of a rotated frame (``O_k C_k``
with ``C_k z = axis``, a signed permutation for a coordinate axis), so the walker of
``evaluation`` only ever turns about or slides along z, and classifies every fixed rotation
as the identity, a signed permutation or general, so that sparse ones cost no products.
"""

import math
import typing

import numpy as np

from .._arrays import batch_error, InputError
from ..ranges import check_magnitude, MAX_JOINT_ANGLE, MAX_LENGTH
from ..transforms import check_transform

__all__ = ['Chain', 'ChainJoint', 'CHAIN_JOINT_KINDS']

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


class ChainJoint(typing.NamedTuple):
    """
    One joint of a :class:`Chain` (see the module docstring).

    ``origin`` is the (4, 4) joint frame in the frame before it; ``axis`` a unit 3-vector in
    the joint frame (any for ``fixed``); ``variable`` the index into q (-1 for ``fixed``);
    ``multiplier`` and ``offset`` map q[variable] to the joint value; ``child`` names the
    frame after the motion.
    """

    name: str
    kind: str
    origin: typing.Any
    axis: typing.Any = (0.0, 0.0, 1.0)
    variable: int = -1
    multiplier: float = 1.0
    offset: float = 0.0
    child: str = ''


def rigid_transform(value, name):
    """Return value as a new (4, 4) float64 rigid transform, or raise InputError naming it."""
    if value is None:
        return np.eye(4)
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise InputError(name, f': cannot be read as numbers ({err})') from None
    if arr.shape != (4, 4):
        raise InputError(name, f': expected a (4, 4) homogeneous transform, got shape '
                         f'{arr.shape}')
    try:
        check_transform(arr)
    except InputError as err:
        raise err.renamed(name) from None
    check_magnitude(arr[:3, 3], MAX_LENGTH, f'{name} translation', 'm')
    arr[3] = (0.0, 0.0, 0.0, 1.0)
    return arr


def _unit_axis(value, name):
    arr = np.array(value, dtype=np.float64).reshape(-1)
    norm = float(np.linalg.norm(arr)) if arr.shape == (3,) else 0.0
    if arr.shape != (3,) or not np.isfinite(arr).all() or norm < 1e-9:
        raise InputError(name, f': expected a finite non-zero 3-vector, got {value!r}')
    return arr / norm


def _readonly(arr):
    arr = np.array(arr, dtype=np.float64)
    arr.flags.writeable = False
    return arr


class Chain:
    """
    A serial chain in the one model of this module (validated on construction, read-only).

    Parameters
    ----------
    joints : sequence of ChainJoint
        Base to tip.
    joint_names : sequence of str
        The variables (the entries of q), base to tip; every ``variable`` indexes them.
    lower_limits, upper_limits : array-like, shape (n_joints,), optional
        Limits of the variables [rad or m]; None or empty: unlimited (+-inf).
    base_transform, tool_transform : array-like, shape (4, 4), optional
        ``B`` and ``T`` of the model; the identity when None.
    frames : sequence of (int, bool), optional
        The link frames of ``link_transforms``, in walk order: ``(k, after_motion)``.
        Default: the child of every joint.
    base_frame, tip_frame : str
        Names of the base frame and of the end effector (after the tool transform).

    """

    def __init__(self, joints, joint_names, lower_limits=None, upper_limits=None,
                 base_transform=None, tool_transform=None, frames=None,
                 base_frame='base', tip_frame='tip'):
        names = tuple(str(name) for name in joint_names)
        if len(set(names)) != len(names):
            dup = next(n for i, n in enumerate(names) if n in names[:i])
            raise InputError('joint_names', f': duplicate name {dup!r}')
        checked = tuple(_checked_joint(joint, k, len(names)) for k, joint in enumerate(joints))
        driven = {joint.variable for joint in checked if joint.kind != 'fixed'}
        idle = [j for j in range(len(names)) if j not in driven]
        if idle:
            raise InputError('joint_names', f'[{idle[0]}] ({names[idle[0]]}) drives no joint')
        if frames is None:
            frames = tuple((k, True) for k in range(len(checked)))
        frames = tuple((int(k), bool(after)) for k, after in frames)
        if list(frames) != sorted(frames) or any(not 0 <= k < len(checked) for k, _ in frames):
            raise InputError('frames', ': expected (joint index, after_motion) pairs in walk '
                             'order')
        self.__dict__.update(
            joints=checked, joint_names=names, frames=frames,
            base_transform=_readonly(rigid_transform(base_transform, 'base_transform')),
            tool_transform=_readonly(rigid_transform(tool_transform, 'tool_transform')),
            base_frame=str(base_frame), tip_frame=str(tip_frame))
        lower, upper = check_limits(lower_limits, upper_limits, names)
        self.__dict__.update(lower_limits=_readonly(lower), upper_limits=_readonly(upper))
        self.__dict__['_plan'] = Plan(self)

    def __setattr__(self, name, value):
        raise AttributeError(f'{type(self).__name__} is read-only')

    @property
    def n_joints(self):
        """Return the number of variables: the length of q."""
        return len(self.joint_names)

    @property
    def frame_names(self):
        """Return the names of the frames of ``link_transforms`` (the last: ``tip_frame``)."""
        return tuple(self.joints[k].child if after else self.joints[k].name + '_frame'
                     for k, after in self.frames) + (self.tip_frame,)

    @property
    def prismatic(self):
        """Return, per variable, whether it drives a prismatic joint (read-only array)."""
        return self._plan.prismatic

    def forward_kinematics(self, q):
        """Return the end-effector pose at q, shape (4, 4) or (N, 4, 4)."""
        from .evaluation import forward_kinematics
        return forward_kinematics(self, q)

    def link_transforms(self, q):
        """Return the link frames (``frames``), then the end effector, in the base frame."""
        from .evaluation import link_transforms
        return link_transforms(self, q)

    def jacobian(self, q):
        """Return the geometric Jacobian at q, shape (6, n_joints) or (N, 6, n_joints)."""
        from .evaluation import jacobian
        return jacobian(self, q)

    def out_of_limits(self, q):
        """Return True for every joint value of q outside the limits (not clamped)."""
        from .evaluation import out_of_limits
        return out_of_limits(self, q)


def _checked_joint(joint, k, n_variables):
    label = f'joints[{k}] ({joint.name})'
    kind = str(joint.kind).strip().lower()
    if kind not in CHAIN_JOINT_KINDS:
        raise InputError(label, f': unknown joint type {joint.kind!r} (expected one of '
                         f'{", ".join(CHAIN_JOINT_KINDS)})')
    origin = rigid_transform(joint.origin, f'{label} origin')
    if kind == 'fixed':
        return joint._replace(kind=kind, origin=origin, axis=(0.0, 0.0, 1.0), variable=-1)
    axis = _unit_axis(joint.axis, f'{label} axis')
    variable = int(joint.variable)
    if not 0 <= variable < n_variables:
        raise InputError(label, f': variable {variable} is not an index of joint_names '
                         f'({n_variables} names)')
    mult, offset = float(joint.multiplier), float(joint.offset)
    if not (math.isfinite(mult) and math.isfinite(offset)):
        raise InputError(label, f': multiplier {mult} and offset {offset} must be finite')
    return joint._replace(kind=kind, origin=origin, axis=tuple(axis.tolist()),
                          variable=variable, multiplier=mult, offset=offset)


def check_limits(lower_limits, upper_limits, names):
    """
    Return the (lower, upper) limits of the variables ``names`` as float64 arrays.

    None or an empty list means unlimited (+-inf); raises InputError naming the field for a
    wrong length, NaN, a limit no value satisfies (lower +inf, upper -inf) or lower > upper.
    """
    n = len(names)
    out = []
    for name, value, sign in (('lower_limits', lower_limits, -1.0),
                              ('upper_limits', upper_limits, 1.0)):
        arr = np.full(n, sign * np.inf) if value is None else np.array(value, np.float64)
        if arr.ndim != 1 or arr.shape[0] not in (0, n):
            raise InputError(name, f': expected {n} values (one per movable joint) or none, '
                             f'got {arr.size}')
        if arr.shape[0] == 0:
            arr = np.full(n, sign * np.inf)
        for j in np.flatnonzero(np.isnan(arr))[:1]:
            raise InputError(name, f'[{j}] is NaN')
        for j in np.flatnonzero(arr == -sign * np.inf)[:1]:
            raise InputError(name, f'[{j}] is {arr[j]} (no joint value could satisfy it)')
        out.append(arr)
    bad = np.flatnonzero(out[0] > out[1])
    if bad.size:
        j = int(bad[0])
        raise InputError('lower_limits', f'[{j}] = {out[0][j]:g} is greater than '
                         f'upper_limits[{j}] = {out[1][j]:g} (joint {names[j]})')
    return out


# -- compilation --------------------------------------------------------------------------------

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
