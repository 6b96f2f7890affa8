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

Every chain is compiled once into the plan of ``plan`` that ``evaluation`` walks.
"""

import math
import typing

import numpy as np

from .evaluation import forward_kinematics, jacobian, link_transforms, out_of_limits
from .plan import CHAIN_JOINT_KINDS, Plan
from .._arrays import InputError
from ..ranges import check_magnitude, MAX_LENGTH
from ..transforms import check_transform

__all__ = ['Chain', 'ChainJoint', 'CHAIN_JOINT_KINDS']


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
        return forward_kinematics(self, q)

    def link_transforms(self, q):
        """Return the link frames (``frames``), then the end effector, in the base frame."""
        return link_transforms(self, q)

    def jacobian(self, q):
        """Return the geometric Jacobian at q, shape (6, n_joints) or (N, 6, n_joints)."""
        return jacobian(self, q)

    def out_of_limits(self, q):
        """Return True for every joint value of q outside the limits (not clamped)."""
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
