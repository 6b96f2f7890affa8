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
Denavit-Hartenberg forward kinematics: chains, link poses, the geometric Jacobian, presets.

Conventions
-----------
- Units are metres and radians. Transforms are (4, 4) homogeneous matrices acting on column
  vectors; ``T_target_source`` maps points from frame ``source`` into frame ``target``.
- A chain has ``n_links`` rows ``(a, alpha, d, theta)``. Each row is one link with a joint type:
  ``revolute`` (the joint variable adds to ``theta``), ``prismatic`` (it adds to ``d``) or
  ``fixed`` (no variable). ``n_joints`` counts the movable links; a configuration ``q`` has
  one value per movable link, in chain order.
- ``standard`` DH: ``A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``; joint i moves about
  (or along) the z axis of frame i-1.
- ``modified`` DH (Craig): ``A_i = Rx(alpha_i) Tx(a_i) Rz(theta_i) Tz(d_i)``, where row i
  holds Craig's ``alpha_{i-1}, a_{i-1}, d_i, theta_i``; joint i moves about the z axis of
  frame i.
- ``A_i`` maps frame i into frame i-1, ``T_n^0 = A_1 ... A_n`` and the end effector is
  ``T_e^b(q) = T_0^b T_n^0(q) T_e^n`` with ``T_0^b = base_transform`` and
  ``T_e^n = tool_transform`` (both the identity by default).
- Every function accepts one configuration, shape ``(n_joints,)``, or a batch, shape
  ``(N, n_joints)``, and returns the matching single or batched result. Batches are
  vectorized over N (the only Python loop runs over the links).
- The Jacobian is geometric, shape ``(6, n_joints)``, rows ``[vx, vy, vz, wx, wy, wz]``: the
  linear velocity of the end-effector point (after ``tool_transform``) and the angular
  velocity, both expressed in the base frame (after ``base_transform``).
- Joint limits are reported by :func:`out_of_limits`, never enforced: poses are computed for
  any finite configuration.
- Invalid input raises ``InputError`` (a ValueError) naming the field in ``err.field`` and
  in its message (and, in a batch, the 0-based item as ``err.index`` and ``item 5: ...``).
  Inputs are never modified.

This module validates a DH table and compiles it into a plan (:class:`Link` rows) for the
walker of ``evaluation``; ``presets`` reads YAML presets and ROS-style parameter dicts.

References
----------
J. Denavit, R. S. Hartenberg, "A kinematic notation for lower-pair mechanisms based on
matrices", J. Appl. Mech. 22 (1955). J. J. Craig, "Introduction to Robotics: Mechanics and
Control", ch. 3 (modified convention). B. Siciliano et al., "Robotics: Modelling, Planning
and Control", sections 2.8-2.9 and 3.1 (standard convention, geometric Jacobian).

"""

import dataclasses
import math
import typing

import numpy as np

from .evaluation import (FIXED, forward_kinematics, jacobian, link_transforms, out_of_limits,
                         PRISMATIC, REVOLUTE, RX_180, RX_GENERAL, RX_MINUS_90, RX_NONE,
                         RX_PLUS_90, walk)
from .._arrays import batch_error, InputError
from ..ranges import check_magnitude, degrees_hint, MAX_DH_ANGLE, MAX_JOINT_ANGLE, MAX_LENGTH
from ..transforms import check_transform

__all__ = ['DH_CONVENTIONS', 'DH_JOINT_TYPES', 'DHChain']

DH_CONVENTIONS = ('standard', 'modified')
DH_JOINT_TYPES = ('revolute', 'prismatic', 'fixed')

# cos/sin of a link twist below this magnitude are set to exactly 0 (cos(pi/2) = 6e-17).
_TRIG_SNAP = 1e-15


def _readonly(arr):
    arr.flags.writeable = False
    return arr


def _read_floats(value, name):
    """Return value as a new float64 array, or raise InputError naming it."""
    try:
        return np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise InputError(name, f': cannot be read as numbers ({err})') from None


def float_vector(value, name):
    """Return value as a new 1-D float64 array, or raise InputError naming it."""
    if isinstance(value, (str, bytes)):
        raise InputError(name, ': expected a list of numbers, got a string')
    arr = _read_floats(value, name)
    if arr.ndim != 1:
        raise InputError(name, f': expected a 1-D list of numbers, got shape {arr.shape}')
    return arr


def check_all_finite(arr, name):
    """Raise InputError naming the first non-finite entry of the 1-D array arr."""
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        i = int(bad[0])
        raise InputError(name, f'[{i}] is not finite ({arr[i]})')


def _string_tuple(value, name):
    if isinstance(value, (str, bytes)) or not hasattr(value, '__iter__'):
        raise InputError(name, f': expected a list of strings, got {type(value).__name__}')
    items = tuple(value)
    for i, item in enumerate(items):
        if not isinstance(item, str):
            raise InputError(name, f'[{i}]: expected a string, got {type(item).__name__} '
                             f'{item!r}')
    return items


def _transform_field(value, name):
    """Return value as a read-only (4, 4) rigid transform (core.check_transform decides)."""
    if value is None:
        return _readonly(np.eye(4))
    arr = _read_floats(value, name)
    if arr.shape != (4, 4):
        raise InputError(name, f': expected a (4, 4) homogeneous transform, got shape '
                         f'{arr.shape}')
    try:
        check_transform(arr)
    except InputError as err:
        raise err.renamed(name) from None
    check_magnitude(arr[:3, 3], MAX_LENGTH, f'{name} translation', 'm')
    arr[3] = (0.0, 0.0, 0.0, 1.0)
    return _readonly(arr)


def _snap(value):
    value = float(value)
    return 0.0 if abs(value) < _TRIG_SNAP else value


def _rx_kind(ca, sa):
    if sa == 0.0:
        return RX_NONE if ca == 1.0 else RX_180 if ca == -1.0 else RX_GENERAL
    if ca == 0.0 and sa in (1.0, -1.0):
        return RX_PLUS_90 if sa == 1.0 else RX_MINUS_90
    return RX_GENERAL


class Link(typing.NamedTuple):
    """
    One step of a compiled chain: ``Rz(theta) Tz(d)``, then ``Tx(a) Rx(alpha)``.

    In the standard convention both halves are the link's own; in the modified one the
    ``Tx Rx`` half is the next link's (the first link's goes into the start frame).
    """

    kind: int          # REVOLUTE, PRISMATIC or FIXED
    joint: int         # index into q of the joint variable, -1 for a fixed link
    theta: float       # joint angle offset [rad]
    d: float           # offset along z [m]
    a: float           # length along x [m] of the Tx Rx half
    rx: int            # shape of its Rx(alpha): RX_NONE, RX_PLUS_90, ... RX_GENERAL
    cos_alpha: float   # cos and sin of its alpha (snapped to 0 below _TRIG_SNAP)
    sin_alpha: float
    cos_theta: float   # cos and sin of theta (used as they are by non-revolute links)
    sin_theta: float
    rotate_z: bool     # whether Rz(theta) is applied (not for a fixed identity rotation)
    shift_z: bool      # whether Tz(d) is applied (prismatic, or d != 0)


@dataclasses.dataclass(frozen=True)
class _Constants:
    """Per-chain values precomputed at construction for the hot paths."""

    links: tuple              # the Link of every row of the table, in chain order
    steps: tuple              # the same as plain tuples (they unpack faster in the walker)
    start: tuple              # 12 top-row floats of the frame the links act on
    modified: bool            # link frames fall after the Rz Tz half of a Link
    tool_rows: tuple          # 12 top-row floats of tool_transform, None for the identity
    joint_links: np.ndarray   # (n_joints,) link index of every movable joint
    prismatic: np.ndarray     # (n_joints,) True for prismatic joints
    prismatic_flags: tuple    # the same as Python bools
    limits: tuple             # (lower, upper) floats of every joint


def _compile(chain, types, joint_links):
    """Return the _Constants of a validated chain."""
    joint_of = {int(k): j for j, k in enumerate(joint_links)}
    modified = chain.convention == 'modified'
    alpha, a = chain.alpha.tolist(), chain.a.tolist()
    twists = [(x, _rx_kind(c, s), c, s) for x, c, s in
              ((a[k], _snap(math.cos(alpha[k])), _snap(math.sin(alpha[k])))
               for k in range(len(a)))]
    start = tuple(chain.base_transform[:3].ravel().tolist())
    if modified:  # Rx(alpha_1) Tx(a_1) acts on the base, every other one ends a link before
        first = Link(FIXED, -1, 0.0, 0.0, *twists[0], 1.0, 0.0, False, False)
        start = walk((first,), start, (), math.cos, math.sin)
        twists = twists[1:] + [(0.0, RX_NONE, 1.0, 0.0)]
    links = []
    for k, kind_name in enumerate(types):
        kind = DH_JOINT_TYPES.index(kind_name)
        theta = float(chain.theta[k])
        c, s = _snap(math.cos(theta)), _snap(math.sin(theta))
        d = float(chain.d[k])
        links.append(Link(kind, joint_of.get(k, -1), theta, d, *twists[k], c, s,
                          kind == REVOLUTE or c != 1.0 or s != 0.0, kind == PRISMATIC or d != 0.0))
    tool = chain.tool_transform
    prismatic = [types[k] == 'prismatic' for k in joint_links]
    return _Constants(
        links=tuple(links), steps=tuple(tuple(link) for link in links), start=start,
        modified=modified,
        tool_rows=None if np.array_equal(tool, np.eye(4)) else tuple(tool[:3].ravel().tolist()),
        joint_links=_readonly(joint_links),
        prismatic=_readonly(np.array(prismatic, dtype=bool)), prismatic_flags=tuple(prismatic),
        limits=tuple(zip(chain.lower_limits.tolist(), chain.upper_limits.tolist())))


@dataclasses.dataclass(frozen=True, eq=False)
class DHChain:
    """
    Describe a serial chain by its Denavit-Hartenberg table (validated on construction).

    Parameters
    ----------
    a, alpha, d, theta : array-like, shape (n_links,)
        The DH table: link lengths [m], twists [rad], offsets [m], joint angle offsets [rad].
    joint_types : sequence of str, length n_links
        ``'revolute'``, ``'prismatic'`` or ``'fixed'`` per link (case-insensitive).
    convention : str
        ``'standard'`` or ``'modified'`` (Craig), see the module docstring.
    base_transform, tool_transform : array-like, shape (4, 4), optional
        ``T_0^b`` and ``T_e^n``; rigid transforms, the identity when None.
    lower_limits, upper_limits : array-like, shape (n_joints,), optional
        Limits of the movable joints [rad or m]; None or empty means unlimited (+-inf).
    joint_names : sequence of str, length n_joints, optional
        Names of the movable joints; ``joint1`` ... ``jointN`` when None.

    Raises
    ------
    InputError
        Naming the field: lengths differ, unknown joint type or convention, non-finite
        values, lower > upper, duplicate names, base/tool not a rigid transform.

    Notes
    -----
    Arrays are stored as read-only float64 copies. Equality is identity (eq=False). The
    methods are those of ``evaluation`` (:func:`forward_kinematics` ...) with this chain.

    """

    a: np.ndarray
    alpha: np.ndarray
    d: np.ndarray
    theta: np.ndarray
    joint_types: tuple
    convention: str = 'standard'
    base_transform: np.ndarray = None
    tool_transform: np.ndarray = None
    lower_limits: np.ndarray = None
    upper_limits: np.ndarray = None
    joint_names: tuple = None
    _const: _Constants = dataclasses.field(init=False, repr=False, default=None)

    def __post_init__(self):
        def put(name, value):
            object.__setattr__(self, name, value)

        table = {}
        for name in ('a', 'alpha', 'd', 'theta'):
            table[name] = float_vector(getattr(self, name), name)
        n_links = table['a'].shape[0]
        if n_links == 0:
            raise InputError('a', ': a chain needs at least one link, got 0 values')
        for name in ('alpha', 'd', 'theta'):
            if table[name].shape[0] != n_links:
                raise InputError(name, f': has {table[name].shape[0]} values but a has '
                                 f'{n_links} (one per link)')
        for name, arr in table.items():
            check_all_finite(arr, name)
            if name in ('a', 'd'):
                check_magnitude(arr, MAX_LENGTH, name, 'm')
            else:
                check_magnitude(arr, MAX_DH_ANGLE, name, 'rad', hint=degrees_hint)
            put(name, _readonly(arr))

        types = _string_tuple(self.joint_types, 'joint_types')
        if len(types) != n_links:
            raise InputError('joint_types', f': has {len(types)} values but a has {n_links} '
                             '(one per link)')
        types = tuple(t.strip().lower() for t in types)
        for i, t in enumerate(types):
            if t not in DH_JOINT_TYPES:
                raise InputError('joint_types', f'[{i}]: unknown joint type '
                                 f'{self.joint_types[i]!r} (expected one of '
                                 f'{", ".join(DH_JOINT_TYPES)})')
        put('joint_types', types)

        if not isinstance(self.convention, str) or \
                self.convention.strip().lower() not in DH_CONVENTIONS:
            raise InputError('convention', f': unknown DH convention {self.convention!r} '
                             f'(expected one of {", ".join(DH_CONVENTIONS)})')
        put('convention', self.convention.strip().lower())
        put('base_transform', _transform_field(self.base_transform, 'base_transform'))
        put('tool_transform', _transform_field(self.tool_transform, 'tool_transform'))

        joint_links = np.array([i for i, t in enumerate(types) if t != 'fixed'], dtype=np.intp)
        n_joints = joint_links.shape[0]
        self._init_names(n_joints)
        self._init_limits(n_joints)
        put('_const', _compile(self, types, joint_links))

    def _init_names(self, n_joints):
        if self.joint_names is None:
            names = tuple(f'joint{j + 1}' for j in range(n_joints))
        else:
            names = _string_tuple(self.joint_names, 'joint_names')
            if len(names) != n_joints:
                raise InputError('joint_names', f': expected {n_joints} names (one per movable '
                                 f'joint), got {len(names)}')
            seen = set()
            for j, name in enumerate(names):
                if not name:
                    raise InputError('joint_names', f'[{j}] is empty')
                if name in seen:
                    raise InputError('joint_names', f'[{j}]: duplicate name {name!r}')
                seen.add(name)
        object.__setattr__(self, 'joint_names', names)

    def _init_limits(self, n_joints):
        limits = {}
        for name, sign in (('lower_limits', -1.0), ('upper_limits', 1.0)):
            value = getattr(self, name)
            arr = None if value is None else float_vector(value, name)
            if arr is None or arr.shape[0] == 0:
                arr = np.full(n_joints, sign * np.inf)
            if arr.shape[0] != n_joints:
                raise InputError(name, f': expected {n_joints} values (one per movable joint) '
                                 f'or none, got {arr.shape[0]}')
            nan = np.flatnonzero(np.isnan(arr))
            if nan.size:
                raise InputError(name, f'[{int(nan[0])}] is NaN')
            wrong = np.flatnonzero(arr == -sign * np.inf)
            if wrong.size:
                raise InputError(name, f'[{int(wrong[0])}] is {arr[wrong[0]]} (no joint value '
                                 'could satisfy it)')
            limits[name] = arr
        lower, upper = limits['lower_limits'], limits['upper_limits']
        bad = np.flatnonzero(lower > upper)
        if bad.size:
            j = int(bad[0])
            raise InputError('lower_limits', f'[{j}] = {lower[j]:g} is greater than '
                             f'upper_limits[{j}] = {upper[j]:g} (joint {self.joint_names[j]})')
        object.__setattr__(self, 'lower_limits', _readonly(lower))
        object.__setattr__(self, 'upper_limits', _readonly(upper))

    @property
    def n_links(self):
        """Return the number of links (rows of the DH table), fixed ones included."""
        return self.a.shape[0]

    @property
    def n_joints(self):
        """Return the number of movable (revolute or prismatic) joints: the length of q."""
        return self._const.joint_links.shape[0]

    @property
    def joint_link_indices(self):
        """Return the link index (0-based row of the DH table) of every movable joint."""
        return self._const.joint_links.copy()

    # -- input check ---------------------------------------------------------------------------

    def _joint_values(self, q):
        """
        Check q and return (q as a float64 ndarray, its values as a list or None).

        The list is given for one configuration (shape (n_joints,)) and None for a batch.
        """
        try:
            arr = np.asarray(q, dtype=np.float64)
        except (TypeError, ValueError) as err:
            raise InputError('q', f': cannot be read as numbers ({err})') from None
        n = self._const.joint_links.shape[0]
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
        if arr.ndim in (1, 2):
            got = f'{arr.shape[-1]} values (shape {arr.shape})'
        else:
            got = f'shape {arr.shape}'
        raise InputError('q', f': expected {n} joint values (shape ({n},) or (N, {n})), '
                         f'got {got}')

    def _check_batch(self, batch):
        """
        Raise the InputError of the first bad joint value of a 2-D batch, if any.

        Non-finite values first, then the ranges: MAX_LENGTH (m) for prismatic joints and
        MAX_JOINT_ANGLE (rad) for revolute ones.
        """
        bad = ~np.isfinite(batch)
        if bad.any():
            item = int(np.argmax(bad.any(axis=1)))
            j = int(np.argmax(bad[item]))
            raise batch_error('q', f'[{j}] (joint {self.joint_names[j]}) is not finite '
                              f'({batch[item, j]})', item, len(batch))
        prismatic = self._const.prismatic_flags
        check_magnitude(batch, np.array([MAX_LENGTH if p else MAX_JOINT_ANGLE for p in prismatic]),
                        'q', ['m' if p else 'rad' for p in prismatic], batch=True,
                        labels=[f'joint {name}' for name in self.joint_names])

    # -- evaluation (see the module ``evaluation``) --------------------------------------------

    def forward_kinematics(self, q):
        """Return the end-effector pose at q, shape (4, 4) or (N, 4, 4)."""
        return forward_kinematics(self, q)

    def link_transforms(self, q):
        """Return the frames after every link, then the end effector, in the base frame."""
        return link_transforms(self, q)

    def jacobian(self, q):
        """Return the geometric Jacobian at q, shape (6, n_joints) or (N, 6, n_joints)."""
        return jacobian(self, q)

    def out_of_limits(self, q):
        """Return True for every joint value of q outside the limits (not clamped)."""
        return out_of_limits(self, q)
