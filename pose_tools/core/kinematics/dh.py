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

This module validates a DH table and compiles it into the one chain model of ``chain``
(:meth:`DHChain.chain`): a modified-DH row is one joint (fixed ``Rx(alpha) Tx(a) Rz(theta)
Tz(d)``, then the motion about or along z); in standard DH the motion comes first, so row i's
``Rz(theta) Tz(d) Tx(a) Rx(alpha)`` is the fixed transform in front of joint i+1 (or of a
last fixed joint before the tool). ``presets`` reads YAML presets and ROS-style parameter
dicts.

References
----------
J. Denavit, R. S. Hartenberg, "A kinematic notation for lower-pair mechanisms based on
matrices", J. Appl. Mech. 22 (1955). J. J. Craig, "Introduction to Robotics: Mechanics and
Control", ch. 3 (modified convention). B. Siciliano et al., "Robotics: Modelling, Planning
and Control", sections 2.8-2.9 and 3.1 (standard convention, geometric Jacobian).

"""

import dataclasses
import math

import numpy as np

from .chain import Chain, ChainJoint, check_limits, rigid_transform
from .._arrays import InputError
from ..ranges import check_magnitude, degrees_hint, MAX_DH_ANGLE, MAX_LENGTH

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


def _snap(value):
    value = float(value)
    return 0.0 if abs(value) < _TRIG_SNAP else value


def _rz_tz(theta, d):
    c, s = _snap(math.cos(theta)), _snap(math.sin(theta))
    T = np.eye(4)
    T[:2, :2] = ((c, -s), (s, c))
    T[2, 3] = d
    return T


def _tx_rx(a, alpha):
    c, s = _snap(math.cos(alpha)), _snap(math.sin(alpha))
    T = np.eye(4)
    T[1:3, 1:3] = ((c, -s), (s, c))
    T[0, 3] = a
    return T


def _equivalent_chain(dh, types, joint_links):
    """Return the Chain of a validated DH table (see the module docstring)."""
    variable = {int(k): j for j, k in enumerate(joint_links)}
    rows = [(_rz_tz(float(dh.theta[k]), float(dh.d[k])),
             _tx_rx(float(dh.a[k]), float(dh.alpha[k]))) for k in range(len(types))]
    joints = []
    standard = dh.convention == 'standard'
    previous = np.eye(4)
    for k, kind in enumerate(types):
        rz_tz, tx_rx = rows[k]
        origin = previous if standard else tx_rx @ rz_tz
        name = dh.joint_names[variable[k]] if k in variable else f'fixed_link{k + 1}'
        joints.append(ChainJoint(name, kind, origin, variable=variable.get(k, -1),
                                 child=f'link{k + 1}' + ('_motion' if standard else '')))
        previous = rz_tz @ tx_rx
    if standard:   # the last row's fixed part, as a fixed joint before the tool
        joints.append(ChainJoint('last_link', 'fixed', previous, child=f'link{len(types)}'))
        frames = [(k, False) for k in range(1, len(joints))]
    else:
        frames = [(k, True) for k in range(len(joints))]
    return Chain(joints, dh.joint_names, dh.lower_limits, dh.upper_limits, dh.base_transform,
                 dh.tool_transform, frames, base_frame='base', tip_frame='tool')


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
    chain: Chain = dataclasses.field(init=False, repr=False, default=None)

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
        put('base_transform', _readonly(rigid_transform(self.base_transform, 'base_transform')))
        put('tool_transform', _readonly(rigid_transform(self.tool_transform, 'tool_transform')))

        joint_links = np.array([i for i, t in enumerate(types) if t != 'fixed'], dtype=np.intp)
        n_joints = joint_links.shape[0]
        self._init_names(n_joints)
        self._init_limits(n_joints)
        put('_joint_links', joint_links)
        put('chain', _equivalent_chain(self, types, joint_links))
        put('_plan', self.chain._plan)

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
        given = [None if value is None else float_vector(value, name) for name, value in
                 (('lower_limits', self.lower_limits), ('upper_limits', self.upper_limits))]
        lower, upper = check_limits(*given, self.joint_names)
        object.__setattr__(self, 'lower_limits', _readonly(lower))
        object.__setattr__(self, 'upper_limits', _readonly(upper))

    @property
    def n_links(self):
        """Return the number of links (rows of the DH table), fixed ones included."""
        return self.a.shape[0]

    @property
    def n_joints(self):
        """Return the number of movable (revolute or prismatic) joints: the length of q."""
        return self._joint_links.shape[0]

    @property
    def joint_link_indices(self):
        """Return the link index (0-based row of the DH table) of every movable joint."""
        return self._joint_links.copy()

    # -- evaluation: Chain's methods, on the plan of the equivalent chain ----------------------

    forward_kinematics = Chain.forward_kinematics
    link_transforms = Chain.link_transforms
    jacobian = Chain.jacobian
    out_of_limits = Chain.out_of_limits
