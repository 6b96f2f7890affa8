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
URDF text of any :class:`Chain` (DH chains included), for robot_state_publisher and RViz.

Layout: a link for the base frame, one for every frame of ``chain.frames`` and one for the
end effector, joined by one URDF joint per chain joint. A URDF joint turns about an axis
through its child link's origin, so a frame taken before a joint's motion (``(k, False)``,
as standard DH gives) is a link of its own: a fixed joint ``<joint>_origin`` leads to it,
then the moving joint, with an identity origin, to an intermediate link ``<frame>_motion``.
The base transform is folded into the first joint's origin, the tool transform is the fixed
joint ``<tip>_joint``.

Variables: the first joint a variable drives with multiplier +-1 is the URDF joint named
after the variable (its offset folded into the origin, a multiplier -1 into the axis), so
a JointState of the chain's ``joint_names`` drives the URDF. Every other joint of the
variable is a ``<mimic>`` of it with the chain's multiplier and offset. A variable without
such a joint gets a massless helper joint of its name on the base link (child link
``<variable>_virtual``) that all its joints mimic.

Limits: the chain's; an unlimited revolute joint is ``continuous``, and an infinite limit
of a prismatic joint (or one side of a revolute one) is written as +-``MAX_LENGTH`` m
(+-``MAX_JOINT_ANGLE`` rad), since URDF has no infinite limits. Effort and velocity limits
are not modelled (written as 0). Visuals: a small sphere at every frame link and a thin
cylinder along every joint offset.
"""

import math
from xml.sax.saxutils import quoteattr

import numpy as np

from .chain import Chain
from .urdf import motion
from .._arrays import InputError
from ..ranges import MAX_JOINT_ANGLE, MAX_LENGTH

__all__ = ['rpy_from_matrix', 'urdf_from_chain']

SPHERE_RADIUS = 0.02
CYLINDER_RADIUS = 0.008
MATERIAL = 'pose_tools_link'


def rpy_from_matrix(R):
    """
    Return the URDF (roll, pitch, yaw) of a rotation: ``R = Rz(yaw) Ry(pitch) Rx(roll)``.

    Yaw comes from the first column, pitch from that column turned back by yaw, and roll
    from what is left, so the angles give back R to round-off also at pitch +-pi/2 (where
    only yaw - roll or yaw + roll is defined).
    """
    yaw = math.atan2(R[1][0], R[0][0])
    cy, sy = math.cos(yaw), math.sin(yaw)
    pitch = math.atan2(-R[2][0], cy * R[0][0] + sy * R[1][0])
    roll = math.atan2(sy * R[0][2] - cy * R[1][2], cy * R[1][1] - sy * R[0][1])
    return roll, pitch, yaw


def _z_to(u):
    """Return a rotation (3, 3) taking the z axis to the unit vector u."""
    x, y, z = u
    if z < -1.0 + 1e-12:
        return np.diag((1.0, -1.0, -1.0))
    k = 1.0 / (1.0 + z)
    return np.array([[1.0 - k * x * x, -k * x * y, x], [-k * x * y, 1.0 - k * y * y, y],
                     [-x, -y, z]])


def _num(values):
    return ' '.join(repr(float(v) + 0.0) for v in values)


def _origin_xml(T):
    return (f'<origin xyz="{_num(T[:3, 3])}" rpy="{_num(rpy_from_matrix(T[:3, :3]))}"/>')


def _as_chain(chain):
    if isinstance(chain, Chain):
        return chain
    inner = getattr(chain, 'chain', None)
    if isinstance(inner, Chain):
        return inner
    raise InputError('chain', f': expected a Chain or a DHChain, got {type(chain).__name__}')


def _link_names(chain, frame_names):
    """Return the base, frame and tip link names, and whether the tip is the last frame."""
    given = {} if frame_names is None else frame_names
    if not isinstance(given, dict) or set(given) - {'base', 'frames', 'tip'}:
        raise InputError('frame_names', ": expected a dict with the keys 'base', 'frames' "
                         f"and 'tip', got {frame_names!r}")
    base = given.get('base', chain.base_frame)
    tip = given.get('tip', chain.tip_frame)
    frames = list(given.get('frames', chain.frame_names[:-1]))
    if len(frames) != len(chain.frames):
        raise InputError('frame_names', f"['frames']: expected {len(chain.frames)} names (one "
                         f'per frame of the chain), got {len(frames)}')
    for name in [base, tip] + frames:
        if not isinstance(name, str) or not name:
            raise InputError('frame_names', f': link names must be non-empty strings, got '
                             f'{name!r}')
    tip_is_frame = bool(frames) and frames[-1] == tip and \
        chain.frames[-1] == (len(chain.joints) - 1, True) and \
        np.array_equal(chain.tool_transform, np.eye(4))
    names = [base] + (frames[:-1] if tip_is_frame else frames) + [tip]
    dup = next((n for i, n in enumerate(names) if n in names[:i]), None)
    if dup is not None:
        raise InputError('frame_names', f': the link name {dup!r} is used twice (pass '
                         'frame_names to rename the frames)')
    return base, frames, tip, tip_is_frame


class _Writer:
    """The links and joints of the URDF being written, with unique names."""

    def __init__(self, link_names, joint_names):
        self.links = {}   # name -> list of visual elements
        self.joints = []
        self.used_links, self.used_joints = set(link_names), set(joint_names)

    @staticmethod
    def _unique(name, used):
        candidate, i = name, 1
        while candidate in used:
            candidate, i = f'{name}_{i}', i + 1
        used.add(candidate)
        return candidate

    def new_link(self, name):
        return self._unique(name, self.used_links)

    def new_joint(self, name):
        return self._unique(name, self.used_joints)

    def link(self, name, visual=True):
        sphere = f'<geometry><sphere radius="{SPHERE_RADIUS}"/></geometry>'
        self.links.setdefault(name, [sphere] if visual else [])

    def joint(self, name, kind, parent, child, origin, axis=None, limits=None, mimic=None,
              visual=True):
        self.link(parent)
        self.link(child, visual)
        t = origin[:3, 3]
        length = float(np.linalg.norm(t))
        if visual and length > 1e-9:
            T = np.eye(4)
            T[:3, :3], T[:3, 3] = _z_to(t / length), t / 2.0
            self.links[parent].append(
                f'{_origin_xml(T)}<geometry><cylinder radius="{CYLINDER_RADIUS}" '
                f'length="{length!r}"/></geometry>')
        lines = [f'<parent link={quoteattr(parent)}/>', f'<child link={quoteattr(child)}/>',
                 _origin_xml(origin)]
        if kind != 'fixed':
            lines.append(f'<axis xyz="{_num(axis)}"/>')
            lower, upper = limits
            limit = '' if kind == 'continuous' else \
                f'lower="{_num([lower])}" upper="{_num([upper])}" '
            lines.append(f'<limit {limit}effort="0" velocity="0"/>')
        if mimic is not None:
            lines.append(f'<mimic joint={quoteattr(mimic[0])} multiplier="{_num(mimic[1:2])}" '
                         f'offset="{_num(mimic[2:])}"/>')
        body = ''.join(f'\n    {line}' for line in lines)
        self.joints.append(f'  <joint name={quoteattr(name)} type="{kind}">{body}\n  </joint>')

    def text(self, robot_name):
        out = ['<?xml version="1.0"?>', '<!-- Written by pose_tools urdf_from_chain -->',
               f'<robot name={quoteattr(robot_name)}>',
               f'  <material name="{MATERIAL}"><color rgba="0.75 0.75 0.78 1"/></material>']
        for name, visuals in self.links.items():
            body = ''.join(f'\n    <visual>{v}<material name="{MATERIAL}"/></visual>'
                           for v in visuals)
            out.append(f'  <link name={quoteattr(name)}>{body}\n  </link>' if body else
                       f'  <link name={quoteattr(name)}/>')
        return '\n'.join(out + self.joints + ['</robot>', ''])


def _kind_and_limits(prismatic, lower, upper):
    """Return the URDF type and finite (lower, upper) of a joint with these limits."""
    if not prismatic and lower == -math.inf and upper == math.inf:
        return 'continuous', (lower, upper)
    bound = MAX_LENGTH if prismatic else MAX_JOINT_ANGLE
    return ('prismatic' if prismatic else 'revolute'), (max(lower, -bound), min(upper, bound))


def _mimic_limits(joint, lower, upper):
    if joint.multiplier == 0.0:
        return joint.offset, joint.offset
    ends = sorted((joint.multiplier * lower + joint.offset,
                   joint.multiplier * upper + joint.offset))
    return ends[0], ends[1]


def _leaders(chain):
    """Return {variable: index of the first joint driving it with multiplier +-1}."""
    leaders = {}
    for k, joint in enumerate(chain.joints):
        if joint.kind != 'fixed' and abs(joint.multiplier) == 1.0:
            leaders.setdefault(joint.variable, k)
    return leaders


def _write_motion(writer, chain, k, parent, child, origin, leaders):
    """Write the moving URDF joint of chain joint k (a leader or a mimic)."""
    joint = chain.joints[k]
    var = joint.variable
    prismatic = joint.kind == 'prismatic'
    lower, upper = float(chain.lower_limits[var]), float(chain.upper_limits[var])
    if leaders.get(var) == k:
        origin = origin @ motion(prismatic, joint.axis, joint.offset)
        axis = [joint.multiplier * a for a in joint.axis]
        kind, limits = _kind_and_limits(prismatic, lower, upper)
        writer.joint(chain.joint_names[var], kind, parent, child, origin, axis, limits)
        return
    kind, limits = _kind_and_limits(prismatic, *_mimic_limits(joint, lower, upper))
    writer.joint(writer.new_joint(joint.name), kind, parent, child, origin, joint.axis,
                 limits, (chain.joint_names[var], joint.multiplier, joint.offset))


def _write_joint(writer, chain, k, current, origin, frame_at, leaders):
    """Write chain joint k after the link current; return the link after it."""
    joint = chain.joints[k]
    before, after = frame_at.get((k, False)), frame_at.get((k, True))
    fixed = joint.kind == 'fixed'
    if before is not None:
        name = joint.name if fixed else f'{joint.name}_origin'
        writer.joint(writer.new_joint(name), 'fixed', current, before, origin)
        current, origin = before, np.eye(4)
        if fixed and after is None:
            return current
    if after is not None:
        child = after
    elif before is not None:
        child = writer.new_link(f'{before}_motion')
    elif np.array_equal(origin, np.eye(4)) and not fixed:
        child = writer.new_link(f'{current}_motion')
    else:
        child = writer.new_link(joint.child or f'{joint.name}_link')
    if fixed:
        writer.joint(writer.new_joint(joint.name), 'fixed', current, child, origin)
    else:
        _write_motion(writer, chain, k, current, child, origin, leaders)
    return child


def urdf_from_chain(chain, robot_name='robot', frame_names=None):
    """
    Write URDF text equivalent to a chain (see the module docstring for the layout).

    Parameters
    ----------
    chain : Chain or DHChain
        The chain (a DHChain is written as its equivalent ``chain``).
    robot_name : str, optional
        The ``<robot name>``.
    frame_names : dict, optional
        Link names: ``'base'`` (default ``chain.base_frame``), ``'frames'`` (one per entry
        of ``chain.frames``, default ``chain.frame_names[:-1]``) and ``'tip'`` (default
        ``chain.tip_frame``); any key may be left out.

    Returns
    -------
    urdf : str
        ``parse_urdf(urdf).chain(base, tip)`` has the forward kinematics of the chain at
        every frame and at the tip, and the chain's variables, limits aside (see above).

    Raises
    ------
    InputError
        ``chain``: not a chain; ``frame_names``: wrong keys, count, empty or repeated names;
        ``robot_name``: not a non-empty string.

    """
    chain = _as_chain(chain)
    if not isinstance(robot_name, str) or not robot_name:
        raise InputError('robot_name', f': expected a non-empty string, got {robot_name!r}')
    base, frames, tip, tip_is_frame = _link_names(chain, frame_names)
    frame_at = dict(zip(chain.frames, frames))
    writer = _Writer([base, tip] + frames, chain.joint_names)
    writer.link(base)
    leaders = _leaders(chain)
    for var, name in enumerate(chain.joint_names):
        if var not in leaders:
            kind, limits = _kind_and_limits(bool(chain.prismatic[var]),
                                            float(chain.lower_limits[var]),
                                            float(chain.upper_limits[var]))
            writer.joint(name, kind, base, writer.new_link(f'{name}_virtual'), np.eye(4),
                         (0.0, 0.0, 1.0), limits, visual=False)
    current, pending = base, np.array(chain.base_transform)
    for k, joint in enumerate(chain.joints):
        current = _write_joint(writer, chain, k, current, pending @ joint.origin, frame_at,
                               leaders)
        pending = np.eye(4)
    if not tip_is_frame:
        writer.joint(writer.new_joint(f'{tip}_joint'), 'fixed', current, tip,
                     pending @ chain.tool_transform)
    return writer.text(robot_name)
