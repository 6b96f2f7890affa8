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
- Invalid input raises ValueError naming the field (and, in a batch, the 0-based item as
  ``item 5: ...``). Inputs are never modified.

Presets are YAML files in ``pose_tools/presets`` whose keys match the ROS parameters read by
:func:`chain_from_parameters`; :func:`preset_names` lists them.

References
----------
J. Denavit, R. S. Hartenberg, "A kinematic notation for lower-pair mechanisms based on
matrices", J. Appl. Mech. 22 (1955). J. J. Craig, "Introduction to Robotics: Mechanics and
Control", ch. 3 (modified convention). B. Siciliano et al., "Robotics: Modelling, Planning
and Control", sections 2.8-2.9 and 3.1 (standard convention, geometric Jacobian).

"""

import dataclasses
import math
import pathlib
import struct

import numpy as np
import yaml

from .._arrays import format_values, item_prefix

__all__ = [
    'DEFAULT_DH_PRESET',
    'DH_CONVENTIONS',
    'DH_JOINT_TYPES',
    'DHChain',
    'chain_from_parameters',
    'chain_from_preset',
    'forward_kinematics',
    'jacobian',
    'link_transforms',
    'load_preset',
    'out_of_limits',
    'preset_names',
]

DH_CONVENTIONS = ('standard', 'modified')
DH_JOINT_TYPES = ('revolute', 'prismatic', 'fixed')
DEFAULT_DH_PRESET = 'three_link'

PRESET_DIR = pathlib.Path(__file__).resolve().parents[2] / 'presets'

# Keys of a parameter dict (ROS parameter names); 'description' is informative only.
PARAMETER_KEYS = ('dh_convention', 'joint_names', 'joint_types', 'a', 'alpha', 'd', 'theta',
                  'base_transform', 'tool_transform', 'lower_limits', 'upper_limits')
_REQUIRED_KEYS = ('joint_types', 'a', 'alpha', 'd', 'theta')

# Tolerance of the rigid-transform check for base_transform and tool_transform.
TRANSFORM_TOLERANCE = 1e-6

# Configurations per block of the batch paths (their (3, BLOCK) columns stay in cache).
_BLOCK = 2048
# The 16 floats of a single pose go into np.empty((4, 4)) (faster than np.array + reshape).
_PACK16 = struct.Struct('16d').pack_into

# cos/sin of a link twist below this magnitude are set to exactly 0 (cos(pi/2) = 6e-17).
_TRIG_SNAP = 1e-15


def _readonly(arr):
    arr.flags.writeable = False
    return arr


def _float_vector(value, name):
    """Return value as a new 1-D float64 array, or raise ValueError naming it."""
    if isinstance(value, (str, bytes)):
        raise ValueError(f'{name}: expected a list of numbers, got a string')
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ValueError(f'{name}: cannot be read as numbers ({err})') from None
    if arr.ndim != 1:
        raise ValueError(f'{name}: expected a 1-D list of numbers, got shape {arr.shape}')
    return arr


def _check_all_finite(arr, name):
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        i = int(bad[0])
        raise ValueError(f'{name}[{i}] is not finite ({arr[i]})')


def _string_tuple(value, name):
    if isinstance(value, (str, bytes)) or not hasattr(value, '__iter__'):
        raise ValueError(f'{name}: expected a list of strings, got {type(value).__name__}')
    items = tuple(value)
    for i, item in enumerate(items):
        if not isinstance(item, str):
            raise ValueError(f'{name}[{i}]: expected a string, got {type(item).__name__} '
                             f'{item!r}')
    return items


def _rigid_transform(value, name):
    """Return value as a read-only (4, 4) float64 rigid transform, or raise ValueError."""
    if value is None:
        return _readonly(np.eye(4))
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ValueError(f'{name}: cannot be read as numbers ({err})') from None
    if arr.shape != (4, 4):
        raise ValueError(f'{name}: expected a (4, 4) homogeneous transform, got shape '
                         f'{arr.shape}')
    if not np.isfinite(arr).all():
        raise ValueError(f'{name} is not finite ({format_values(arr)})')
    bottom = np.abs(arr[3] - (0.0, 0.0, 0.0, 1.0)).max()
    if bottom > TRANSFORM_TOLERANCE:
        raise ValueError(f'{name}: bottom row must be [0, 0, 0, 1], got '
                         f'{format_values(arr[3])}')
    rot = arr[:3, :3]
    err = np.abs(rot.T @ rot - np.eye(3)).max()
    if err > TRANSFORM_TOLERANCE:
        raise ValueError(f'{name}: rotation block is not orthonormal (max |R^T R - I| = '
                         f'{err:.3g} > {TRANSFORM_TOLERANCE:g})')
    if np.linalg.det(rot) <= 0.0:
        raise ValueError(f'{name}: rotation block has det <= 0 (a reflection, not a rotation)')
    arr[3] = (0.0, 0.0, 0.0, 1.0)
    return _readonly(arr)


def _snap(value):
    value = float(value)
    return 0.0 if abs(value) < _TRIG_SNAP else value


# Link kinds (indices into DH_JOINT_TYPES) and the shapes of the Rx(alpha) step of a plan.
_REVOLUTE, _PRISMATIC, _FIXED = 0, 1, 2
_RX_NONE, _RX_PLUS_90, _RX_MINUS_90, _RX_180, _RX_GENERAL = range(5)


def _rx_kind(ca, sa):
    if sa == 0.0:
        return _RX_NONE if ca == 1.0 else _RX_180 if ca == -1.0 else _RX_GENERAL
    if ca == 0.0 and sa in (1.0, -1.0):
        return _RX_PLUS_90 if sa == 1.0 else _RX_MINUS_90
    return _RX_GENERAL


def _rotate_x(rx, ca, sa, y, z):
    """Return the y and z columns of T Rx(alpha) (arrays of shape (3, N) or (3, 1))."""
    if rx == _RX_PLUS_90:
        return z, -y
    if rx == _RX_MINUS_90:
        return -z, y
    if rx == _RX_GENERAL:
        return ca * y + sa * z, ca * z - sa * y
    if rx == _RX_180:
        return -y, -z
    return y, z


def _put_frame(out, cols):
    """Write columns x, y, z, p (each (3, N) or (3, 1)) into out, shape (N, 4, 4)."""
    for i, col in enumerate(cols):
        out[:, :3, i] = col.T
    out[:, 3] = (0.0, 0.0, 0.0, 1.0)


@dataclasses.dataclass(frozen=True)
class _Constants:
    """Per-chain values precomputed at construction for the hot paths."""

    # One tuple per link: (kind, joint index or -1, row in the batch cos/sin arrays or -1,
    # theta, d, a, Rx kind, cos alpha, sin alpha, cos theta, sin theta, rotate about z).
    plan: tuple
    modified: bool
    base_rows: tuple          # the 12 floats of base_transform[:3], row by row
    base_cols: tuple          # its columns x, y, z, p as read-only (3, 1) arrays
    tool: object              # tool_transform, or None for the identity
    tool_rows: tuple          # the 12 floats of tool_transform[:3], row by row
    rev_joints: np.ndarray    # (n_revolute,) joint index of every revolute joint
    rev_theta: np.ndarray     # (n_revolute, 1) their theta offsets
    joint_links: np.ndarray   # (n_joints,) link index of every movable joint
    prismatic: np.ndarray     # (n_joints,) True for prismatic joints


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
    ValueError
        Naming the field: lengths differ, unknown joint type or convention, non-finite
        values, lower > upper, duplicate names, base/tool not a rigid transform.

    Notes
    -----
    Arrays are stored as read-only float64 copies. Equality is identity (eq=False).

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
            table[name] = _float_vector(getattr(self, name), name)
        n_links = table['a'].shape[0]
        if n_links == 0:
            raise ValueError('a: a chain needs at least one link, got 0 values')
        for name in ('alpha', 'd', 'theta'):
            if table[name].shape[0] != n_links:
                raise ValueError(f'{name}: has {table[name].shape[0]} values but a has '
                                 f'{n_links} (one per link)')
        for name, arr in table.items():
            _check_all_finite(arr, name)
            put(name, _readonly(arr))

        types = _string_tuple(self.joint_types, 'joint_types')
        if len(types) != n_links:
            raise ValueError(f'joint_types: has {len(types)} values but a has {n_links} '
                             '(one per link)')
        types = tuple(t.strip().lower() for t in types)
        for i, t in enumerate(types):
            if t not in DH_JOINT_TYPES:
                raise ValueError(f'joint_types[{i}]: unknown joint type '
                                 f'{self.joint_types[i]!r} (expected one of '
                                 f'{", ".join(DH_JOINT_TYPES)})')
        put('joint_types', types)

        if not isinstance(self.convention, str) or \
                self.convention.strip().lower() not in DH_CONVENTIONS:
            raise ValueError(f'convention: unknown DH convention {self.convention!r} '
                             f'(expected one of {", ".join(DH_CONVENTIONS)})')
        convention = self.convention.strip().lower()
        put('convention', convention)
        put('base_transform', _rigid_transform(self.base_transform, 'base_transform'))
        put('tool_transform', _rigid_transform(self.tool_transform, 'tool_transform'))

        joint_links = np.array([i for i, t in enumerate(types) if t != 'fixed'], dtype=np.intp)
        n_joints = joint_links.shape[0]
        self._init_names(n_joints)
        self._init_limits(n_joints)
        put('_const', self._precompute(convention, types, joint_links))

    def _init_names(self, n_joints):
        if self.joint_names is None:
            names = tuple(f'joint{j + 1}' for j in range(n_joints))
        else:
            names = _string_tuple(self.joint_names, 'joint_names')
            if len(names) != n_joints:
                raise ValueError(f'joint_names: expected {n_joints} names (one per movable '
                                 f'joint), got {len(names)}')
            seen = set()
            for j, name in enumerate(names):
                if not name:
                    raise ValueError(f'joint_names[{j}] is empty')
                if name in seen:
                    raise ValueError(f'joint_names[{j}]: duplicate name {name!r}')
                seen.add(name)
        object.__setattr__(self, 'joint_names', names)

    def _init_limits(self, n_joints):
        limits = {}
        for name, sign in (('lower_limits', -1.0), ('upper_limits', 1.0)):
            value = getattr(self, name)
            arr = None if value is None else _float_vector(value, name)
            if arr is None or arr.shape[0] == 0:
                arr = np.full(n_joints, sign * np.inf)
            if arr.shape[0] != n_joints:
                raise ValueError(f'{name}: expected {n_joints} values (one per movable joint) '
                                 f'or none, got {arr.shape[0]}')
            nan = np.flatnonzero(np.isnan(arr))
            if nan.size:
                raise ValueError(f'{name}[{int(nan[0])}] is NaN')
            wrong = np.flatnonzero(arr == -sign * np.inf)
            if wrong.size:
                raise ValueError(f'{name}[{int(wrong[0])}] is {arr[wrong[0]]} (no joint value '
                                 'could satisfy it)')
            limits[name] = arr
        lower, upper = limits['lower_limits'], limits['upper_limits']
        bad = np.flatnonzero(lower > upper)
        if bad.size:
            j = int(bad[0])
            raise ValueError(f'lower_limits[{j}] = {lower[j]:g} is greater than '
                             f'upper_limits[{j}] = {upper[j]:g} (joint {self.joint_names[j]})')
        object.__setattr__(self, 'lower_limits', _readonly(lower))
        object.__setattr__(self, 'upper_limits', _readonly(upper))

    def _precompute(self, convention, types, joint_links):
        joint_of = {int(k): j for j, k in enumerate(joint_links)}
        plan, rev_joints = [], []
        for k, kind_name in enumerate(types):
            kind = DH_JOINT_TYPES.index(kind_name)
            ca, sa = _snap(math.cos(self.alpha[k])), _snap(math.sin(self.alpha[k]))
            theta = float(self.theta[k])
            c, s = _snap(math.cos(theta)), _snap(math.sin(theta))
            row = -1
            if kind == _REVOLUTE:
                row = len(rev_joints)
                rev_joints.append(joint_of[k])
            rotate_z = kind == _REVOLUTE or c != 1.0 or s != 0.0
            plan.append((kind, joint_of.get(k, -1), row, theta, float(self.d[k]),
                         float(self.a[k]), _rx_kind(ca, sa), ca, sa, c, s, rotate_z))
        rev_joints = np.array(rev_joints, dtype=np.intp)
        base, tool = self.base_transform, self.tool_transform
        return _Constants(
            plan=tuple(plan), modified=convention == 'modified',
            base_rows=tuple(base[:3].ravel().tolist()),
            base_cols=tuple(_readonly(base[:3, i:i + 1].copy()) for i in range(4)),
            tool=None if np.array_equal(tool, np.eye(4)) else tool,
            tool_rows=tuple(tool[:3].ravel().tolist()),
            rev_joints=rev_joints,
            rev_theta=_readonly(self.theta[joint_links[rev_joints]][:, None].copy()),
            joint_links=_readonly(joint_links),
            prismatic=_readonly(np.array([types[k] == 'prismatic' for k in joint_links],
                                         dtype=bool)))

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
            raise ValueError(f'q: cannot be read as numbers ({err})') from None
        n = self._const.joint_links.shape[0]
        if arr.ndim == 1 and arr.shape[0] == n:
            vals = arr.tolist()
            # Cheap check first; an overflowing sum of finite values falls through to the
            # exact check, which then finds nothing.
            if not math.isfinite(sum(vals)):
                self._raise_not_finite(arr[None], True)
            return arr, vals
        if arr.ndim == 2 and arr.shape[1] == n:
            if not np.isfinite(arr).all():
                self._raise_not_finite(arr, False)
            return arr, None
        if arr.ndim in (1, 2):
            got = f'{arr.shape[-1]} values (shape {arr.shape})'
        else:
            got = f'shape {arr.shape}'
        raise ValueError(f'q: expected {n} joint values (shape ({n},) or (N, {n})), got {got}')

    def _raise_not_finite(self, batch, single):
        bad = ~np.isfinite(batch)
        if not bad.any():
            return
        item = int(np.argmax(bad.any(axis=1)))
        j = int(np.argmax(bad[item]))
        prefix = '' if single else item_prefix(item, batch.shape[0])
        raise ValueError(f'{prefix}q[{j}] (joint {self.joint_names[j]}) is not finite '
                         f'({batch[item, j]})')

    # -- kinematics ----------------------------------------------------------------------------

    def _walk(self, vals, frames=None, axes=None):
        """
        Chain the links of one configuration in plain floats (the single-q fast path).

        Each link updates the columns x, y, z, p of the running transform: Rz(theta) mixes x
        and y, Rx(alpha) mixes y and z, Tz(d) and Tx(a) move p along z and x. vals is the
        list of joint values. Returns the 12 floats of the last link frame's top three rows
        (before tool_transform), row by row. When frames and axes are lists they receive that
        12-tuple after every link and, for every movable joint, its z axis and a point on
        it, (zx, zy, zz, ox, oy, oz), in the base frame.
        """
        cst = self._const
        x0, y0, z0, p0, x1, y1, z1, p1, x2, y2, z2, p2 = cst.base_rows
        modified = cst.modified
        record = frames is not None
        cos, sin = math.cos, math.sin
        for kind, j, _, theta, d, a, rx, ca, sa, c, s, rotate_z in cst.plan:
            if kind == _REVOLUTE:
                theta += vals[j]
                c = cos(theta)
                s = sin(theta)
            elif kind == _PRISMATIC:
                d += vals[j]
            if modified:
                # Rx(alpha) Tx(a) first (they commute).
                if rx == _RX_PLUS_90:
                    y0, y1, y2, z0, z1, z2 = z0, z1, z2, -y0, -y1, -y2
                elif rx == _RX_MINUS_90:
                    y0, y1, y2, z0, z1, z2 = -z0, -z1, -z2, y0, y1, y2
                elif rx == _RX_GENERAL:
                    y0, y1, y2, z0, z1, z2 = (ca * y0 + sa * z0, ca * y1 + sa * z1,
                                              ca * y2 + sa * z2, ca * z0 - sa * y0,
                                              ca * z1 - sa * y1, ca * z2 - sa * y2)
                elif rx == _RX_180:
                    y0, y1, y2, z0, z1, z2 = -y0, -y1, -y2, -z0, -z1, -z2
                if a:
                    p0 += a * x0
                    p1 += a * x1
                    p2 += a * x2
            if record and kind != _FIXED:
                # The joint moves about (along) the current z axis: frame i-1 (standard) or
                # frame i (modified, whose z and origin line Rz Tz leave unchanged).
                axes.append((z0, z1, z2, p0, p1, p2))
            if rotate_z:
                x0, x1, x2, y0, y1, y2 = (c * x0 + s * y0, c * x1 + s * y1, c * x2 + s * y2,
                                          c * y0 - s * x0, c * y1 - s * x1, c * y2 - s * x2)
            if d:
                p0 += d * z0
                p1 += d * z1
                p2 += d * z2
            if not modified:
                # Tx(a) Rx(alpha) last.
                if a:
                    p0 += a * x0
                    p1 += a * x1
                    p2 += a * x2
                if rx == _RX_PLUS_90:
                    y0, y1, y2, z0, z1, z2 = z0, z1, z2, -y0, -y1, -y2
                elif rx == _RX_MINUS_90:
                    y0, y1, y2, z0, z1, z2 = -z0, -z1, -z2, y0, y1, y2
                elif rx == _RX_GENERAL:
                    y0, y1, y2, z0, z1, z2 = (ca * y0 + sa * z0, ca * y1 + sa * z1,
                                              ca * y2 + sa * z2, ca * z0 - sa * y0,
                                              ca * z1 - sa * y1, ca * z2 - sa * y2)
                elif rx == _RX_180:
                    y0, y1, y2, z0, z1, z2 = -y0, -y1, -y2, -z0, -z1, -z2
            if record:
                frames.append((x0, y0, z0, p0, x1, y1, z1, p1, x2, y2, z2, p2))
        return (x0, y0, z0, p0, x1, y1, z1, p1, x2, y2, z2, p2)

    def _walk_batch(self, q, frames=None, axes=None):
        """
        Chain the links of a batch, shape (N, n_joints), in structure-of-arrays form.

        The same column updates as :meth:`_walk` on arrays of shape (3, N) (or (3, 1) while
        a column is still the base's). Returns the columns x, y, z, p of the last link frame;
        frames and axes, when lists, receive (x, y, z, p) after every link and (z, o) of
        every movable joint.
        """
        cst = self._const
        qt = q.T
        if cst.rev_joints.size:
            angles = qt[cst.rev_joints] + cst.rev_theta
            cos_all, sin_all = np.cos(angles), np.sin(angles)
        x, y, z, p = cst.base_cols
        modified = cst.modified
        for kind, j, row, _, d, a, rx, ca, sa, c, s, rotate_z in cst.plan:
            if kind == _REVOLUTE:
                c, s = cos_all[row], sin_all[row]
            elif kind == _PRISMATIC:
                d = d + qt[j]
            if modified:
                y, z = _rotate_x(rx, ca, sa, y, z)
                if a:
                    p = p + a * x
            if axes is not None and kind != _FIXED:
                axes.append((z, p))
            if rotate_z:
                x, y = c * x + s * y, c * y - s * x
            if kind == _PRISMATIC or d:
                p = p + d * z
            if not modified:
                if a:
                    p = p + a * x
                y, z = _rotate_x(rx, ca, sa, y, z)
            if frames is not None:
                frames.append((x, y, z, p))
        return x, y, z, p

    def _apply_tool_batch(self, x, y, z, p):
        t = self._const.tool_rows
        return (x * t[0] + y * t[4] + z * t[8], x * t[1] + y * t[5] + z * t[9],
                x * t[2] + y * t[6] + z * t[10], p + x * t[3] + y * t[7] + z * t[11])

    def forward_kinematics(self, q):
        """
        Compute the end-effector pose T_e^b(q) = T_0^b T_n^0(q) T_e^n.

        Parameters
        ----------
        q : array-like, shape (n_joints,) or (N, n_joints)
            Joint values [rad for revolute, m for prismatic joints], in chain order.

        Returns
        -------
        T_base_ee : ndarray, shape (4, 4) or (N, 4, 4)
            The end-effector pose in the base frame.

        Raises
        ------
        ValueError
            If q has the wrong number of joints or a non-finite value.

        """
        q, vals = self._joint_values(q)
        tool = self._const.tool
        if vals is not None:
            T = np.empty((4, 4))
            _PACK16(T, 0, *self._walk(vals), 0.0, 0.0, 0.0, 1.0)
            return T if tool is None else T.dot(tool)
        out = np.empty((q.shape[0], 4, 4))
        for start in range(0, q.shape[0], _BLOCK):  # blocks keep the columns in cache
            block = slice(start, start + _BLOCK)
            cols = self._walk_batch(q[block])
            if tool is not None:
                cols = self._apply_tool_batch(*cols)
            _put_frame(out[block], cols)
        return out

    def link_transforms(self, q):
        """
        Compute the pose of the frame after every link, then of the end effector.

        Parameters
        ----------
        q : array-like, shape (n_joints,) or (N, n_joints)
            Joint values in chain order.

        Returns
        -------
        T_base_frames : ndarray, shape (n_links + 1, 4, 4) or (N, n_links + 1, 4, 4)
            ``T_0^b A_1 ... A_i`` for i = 1 ... n_links, then the end effector (after
            ``tool_transform``), all in the base frame.

        Raises
        ------
        ValueError
            If q has the wrong number of joints or a non-finite value.

        """
        q, vals = self._joint_values(q)
        n_links = self.a.shape[0]
        tool = self._const.tool
        frames = []
        if vals is not None:
            self._walk(vals, frames, [])
            out = np.empty((n_links + 1, 4, 4))
            out[:n_links, :3] = np.array(frames).reshape(n_links, 3, 4)
            out[:, 3] = (0.0, 0.0, 0.0, 1.0)
            out[n_links] = out[n_links - 1] if tool is None else out[n_links - 1].dot(tool)
            return out
        self._walk_batch(q, frames)
        frames.append(frames[-1] if tool is None else self._apply_tool_batch(*frames[-1]))
        out = np.empty((q.shape[0], n_links + 1, 4, 4))
        for k, cols in enumerate(frames):
            _put_frame(out[:, k], cols)
        return out

    def jacobian(self, q):
        """
        Compute the geometric Jacobian at the end-effector point, in the base frame.

        Parameters
        ----------
        q : array-like, shape (n_joints,) or (N, n_joints)
            Joint values in chain order.

        Returns
        -------
        J : ndarray, shape (6, n_joints) or (N, 6, n_joints)
            Rows ``[vx, vy, vz, wx, wy, wz]``: ``[v; w] = J dq``. A revolute joint with unit
            axis z through o contributes ``[z x (p_e - o); z]``, a prismatic one ``[z; 0]``.

        Raises
        ------
        ValueError
            If q has the wrong number of joints or a non-finite value.

        """
        q, vals = self._joint_values(q)
        cst = self._const
        n_joints = cst.joint_links.shape[0]
        axes = []
        if vals is not None:
            rows = self._walk(vals, [], axes)
            p_e = np.array((rows[3], rows[7], rows[11]))
            if cst.tool is not None:
                p_e = p_e + np.array(rows).reshape(3, 4)[:, :3].dot(cst.tool[:3, 3])
            zo = np.array(axes).reshape(n_joints, 6)
            z, r = zo[:, :3], p_e - zo[:, 3:]
            v = np.stack((z[:, 1] * r[:, 2] - z[:, 2] * r[:, 1],
                          z[:, 2] * r[:, 0] - z[:, 0] * r[:, 2],
                          z[:, 0] * r[:, 1] - z[:, 1] * r[:, 0]), axis=1)
            prismatic = cst.prismatic[:, None]
            J = np.empty((6, n_joints))
            J[:3] = np.where(prismatic, z, v).T
            J[3:] = np.where(prismatic, 0.0, z).T
            return J
        cols = self._walk_batch(q, None, axes)
        if cst.tool is not None:
            cols = self._apply_tool_batch(*cols)
        p_e = cols[3]
        J = np.zeros((q.shape[0], 6, n_joints))
        for j, (z, o) in enumerate(axes):
            if cst.prismatic[j]:
                J[:, :3, j] = z.T
                continue
            r = p_e - o
            J[:, 0, j] = z[1] * r[2] - z[2] * r[1]
            J[:, 1, j] = z[2] * r[0] - z[0] * r[2]
            J[:, 2, j] = z[0] * r[1] - z[1] * r[0]
            J[:, 3:, j] = z.T
        return J

    def out_of_limits(self, q):
        """
        Flag the joints outside [lower_limits, upper_limits] (the values are not clamped).

        Parameters
        ----------
        q : array-like, shape (n_joints,) or (N, n_joints)
            Joint values in chain order.

        Returns
        -------
        flags : ndarray of bool, shape (n_joints,) or (N, n_joints)
            True where ``q < lower`` or ``q > upper``; a value equal to a limit is inside.

        Raises
        ------
        ValueError
            If q has the wrong number of joints or a non-finite value.

        """
        q = self._joint_values(q)[0]
        return (q < self.lower_limits) | (q > self.upper_limits)


def forward_kinematics(chain, q):
    """
    Compute the end-effector pose of chain at q (see :meth:`DHChain.forward_kinematics`).

    Returns
    -------
    T_base_ee : ndarray, shape (4, 4) or (N, 4, 4)
        The end-effector pose in the base frame.

    """
    return chain.forward_kinematics(q)


def link_transforms(chain, q):
    """
    Compute every link frame, then the end effector (see :meth:`DHChain.link_transforms`).

    Returns
    -------
    T_base_frames : ndarray, shape (n_links + 1, 4, 4) or (N, n_links + 1, 4, 4)
        Frames after each link, then the end effector, in the base frame.

    """
    return chain.link_transforms(q)


def jacobian(chain, q):
    """
    Compute the geometric Jacobian of chain at q (see :meth:`DHChain.jacobian`).

    Returns
    -------
    J : ndarray, shape (6, n_joints) or (N, 6, n_joints)
        Rows ``[vx, vy, vz, wx, wy, wz]`` in the base frame, at the end-effector point.

    """
    return chain.jacobian(q)


def out_of_limits(chain, q):
    """
    Flag the joints of q outside the limits of chain (see :meth:`DHChain.out_of_limits`).

    Returns
    -------
    flags : ndarray of bool, shape (n_joints,) or (N, n_joints)
        True for a joint outside its limits.

    """
    return chain.out_of_limits(q)


# -- parameters and presets ------------------------------------------------------------------

def _transform_from_pose7(value, name):
    """
    Build a (4, 4) transform from [x, y, z, qx, qy, qz, qw] (quaternion scalar last).

    The quaternion is normalized; an empty list means the identity.

    Raises
    ------
    ValueError
        If there are not 7 finite numbers or the quaternion is zero.

    """
    if value is None:
        return np.eye(4)
    arr = _float_vector(value, name)
    if arr.shape[0] == 0:
        return np.eye(4)
    if arr.shape[0] != 7:
        raise ValueError(f'{name}: expected 7 values [x, y, z, qx, qy, qz, qw], got '
                         f'{arr.shape[0]}')
    _check_all_finite(arr, name)
    norm = math.sqrt(float(arr[3:].dot(arr[3:])))
    if norm < 1e-12:
        raise ValueError(f'{name}: the quaternion [qx, qy, qz, qw] is zero '
                         f'({format_values(arr[3:])})')
    x, y, z, w = (arr[3:] / norm).tolist()
    T = np.eye(4)
    T[:3, :3] = (
        (1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)),
        (2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)),
        (2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)),
    )
    T[:3, 3] = arr[:3]
    return T


def chain_from_parameters(params):
    """
    Build a DHChain from a dict keyed like the ROS parameters.

    Parameters
    ----------
    params : mapping
        Required: ``joint_types``, ``a``, ``alpha``, ``d``, ``theta`` (one per link).
        Optional: ``dh_convention`` (``'standard'``), ``joint_names`` (one per movable
        joint; empty or absent gives ``joint1`` ...), ``base_transform`` and
        ``tool_transform`` as ``[x, y, z, qx, qy, qz, qw]`` (metres, quaternion scalar last,
        normalized; empty or absent is the identity), ``lower_limits`` and ``upper_limits``
        (one per movable joint; empty or absent is unlimited). ``description`` is ignored.

    Returns
    -------
    chain : DHChain
        The validated chain.

    Raises
    ------
    ValueError
        For a missing or unknown key, or any value DHChain rejects.

    """
    if not hasattr(params, 'keys'):
        raise ValueError(f'parameters: expected a mapping, got {type(params).__name__}')
    unknown = sorted(set(params) - set(PARAMETER_KEYS) - {'description'})
    if unknown:
        raise ValueError(f'unknown DH parameter(s) {", ".join(map(str, unknown))} (expected '
                         f'{", ".join(PARAMETER_KEYS)})')
    missing = [key for key in _REQUIRED_KEYS if key not in params]
    if missing:
        raise ValueError(f'missing DH parameter(s) {", ".join(missing)}')
    names = params.get('joint_names')
    if names is not None and not isinstance(names, str) and len(names) == 0:
        names = None
    return DHChain(
        a=params['a'], alpha=params['alpha'], d=params['d'], theta=params['theta'],
        joint_types=params['joint_types'],
        convention=params.get('dh_convention', 'standard'),
        base_transform=_transform_from_pose7(params.get('base_transform'), 'base_transform'),
        tool_transform=_transform_from_pose7(params.get('tool_transform'), 'tool_transform'),
        lower_limits=params.get('lower_limits'), upper_limits=params.get('upper_limits'),
        joint_names=names)


def preset_names():
    """
    List the available presets.

    Returns
    -------
    names : list of str
        Sorted names of the YAML files in ``pose_tools/presets``.

    """
    return sorted(path.stem for path in PRESET_DIR.glob('*.yaml'))


def load_preset(name):
    """
    Read one preset file into a fresh parameter dict.

    Parameters
    ----------
    name : str
        A name from :func:`preset_names`, e.g. ``'ur5e'``.

    Returns
    -------
    params : dict
        Keys ``description``, ``dh_convention``, ``joint_names``, ``joint_types``, ``a``,
        ``alpha``, ``d``, ``theta``, ``base_transform``, ``tool_transform``,
        ``lower_limits``, ``upper_limits``; numbers are floats.

    Raises
    ------
    ValueError
        If there is no such preset (the message lists the available ones).

    """
    names = preset_names()
    if not isinstance(name, str) or name not in names:
        raise ValueError(f'unknown preset {name!r} (available: {", ".join(names)})')
    with open(PRESET_DIR / f'{name}.yaml', 'r', encoding='utf-8') as stream:
        data = yaml.safe_load(stream)
    if not isinstance(data, dict):
        raise ValueError(f'preset {name!r}: the file does not hold a mapping')
    for key in ('a', 'alpha', 'd', 'theta', 'base_transform', 'tool_transform',
                'lower_limits', 'upper_limits'):
        if key in data and data[key] is not None:
            data[key] = [float(v) for v in data[key]]
    return data


def chain_from_preset(name=DEFAULT_DH_PRESET, **overrides):
    """
    Build the DHChain of a preset, with some parameters replaced.

    Parameters
    ----------
    name : str
        A name from :func:`preset_names` (default ``'three_link'``).
    **overrides
        Parameter values (keys as in :func:`chain_from_parameters`) that replace the
        preset's, e.g. ``tool_transform=[0, 0, 0.1, 0, 0, 0, 1]``.

    Returns
    -------
    chain : DHChain
        The validated chain.

    Raises
    ------
    ValueError
        For an unknown preset or parameter, or an invalid value.

    """
    params = load_preset(name)
    params.update(overrides)
    return chain_from_parameters(params)
