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
The URDF elements of ``urdf_xml`` read into joints and checked as one tree, as urdfdom does.

Numbers are read strictly (whitespace-separated decimals; ``nan``, ``inf`` and anything
else unreadable are refused naming the attribute). A joint's ``<origin xyz rpy>`` becomes
its (4, 4) transform with ``R = Rz(yaw) Ry(pitch) Rx(roll)``, its ``<axis xyz>`` (default
``1 0 0``) is normalized, a revolute or prismatic joint needs ``<limit>`` (``lower`` and
``upper`` default 0), and ``<mimic>`` is ``(joint, multiplier, offset)`` (defaults 1, 0).
The tree checks: every parent and child link is known, no link has two parents, one root,
no cycle; the mimic checks: a known, movable, acyclic mimicked joint. Errors are
``InputError`` of the field ``robot_description`` naming the joint or link.
"""

import difflib
import math
import re
import typing

import numpy as np

from .urdf_xml import FIELD
from .._arrays import InputError
from ..ranges import MAX_LENGTH

__all__ = ['check_tree', 'MOVABLE', 'read_joints', 'read_links', 'resolve_mimics',
           'rpy_matrix', 'UNSUPPORTED', 'URDF_JOINT_TYPES', 'URDFJoint']

URDF_JOINT_TYPES = ('revolute', 'continuous', 'prismatic', 'fixed', 'floating', 'planar')
MOVABLE = ('revolute', 'continuous', 'prismatic')
UNSUPPORTED = ('floating', 'planar')
_NUMBER = re.compile(r'[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?')


class URDFJoint(typing.NamedTuple):
    """
    One URDF joint, as read (see the module docstring).

    ``origin`` is the read-only (4, 4) child-joint frame in the parent link; ``axis`` the unit
    axis in that frame; ``lower`` and ``upper`` the limits (+-inf for continuous, floating
    and planar joints); ``mimic`` None or ``(joint, multiplier, offset)`` as written.
    """

    name: str
    type: str  # noqa: A003 - the URDF attribute's name
    parent: str
    child: str
    origin: typing.Any
    axis: tuple
    lower: float
    upper: float
    mimic: typing.Any


def rpy_matrix(roll, pitch, yaw):
    """Return the (3, 3) rotation ``Rz(yaw) Ry(pitch) Rx(roll)`` of URDF rpy angles."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _numbers(text, count, where):
    """Return the count numbers of an attribute's text, or raise InputError naming it."""
    parts = str(text).split()
    if len(parts) != count:
        raise InputError(FIELD, f': {where}: expected {count} number'
                         f'{"s" if count > 1 else ""}, got {text!r}')
    values = []
    for part in parts:
        if _NUMBER.fullmatch(part):
            value = float(part)
            if math.isfinite(value):
                values.append(value)
                continue
        elif part.lower().lstrip('+-') not in ('nan', 'inf', 'infinity'):
            raise InputError(FIELD, f': {where}: cannot read {part!r} as a number')
        raise InputError(FIELD, f': {where}: {part!r} is not a finite number')
    return values


def _first(element, tag):
    return next((child for child in element.children if child.tag == tag), None)


def _origin(element, where):
    """Return the (4, 4) transform of a joint's ``<origin>`` (identity when absent)."""
    T = np.eye(4)
    origin = _first(element, 'origin')
    if origin is None:
        return T
    xyz = _numbers(origin.attrs.get('xyz', '0 0 0'), 3, f'{where}: <origin xyz>')
    rpy = _numbers(origin.attrs.get('rpy', '0 0 0'), 3, f'{where}: <origin rpy>')
    big = next((v for v in xyz if abs(v) > MAX_LENGTH), None)
    if big is not None:
        raise InputError(FIELD, f': {where}: <origin xyz> {big:g} is outside '
                         f'[-{MAX_LENGTH:g}, {MAX_LENGTH:g}] m')
    T[:3, :3], T[:3, 3] = rpy_matrix(*rpy), xyz
    return T


def _axis(element, kind, where):
    axis = _first(element, 'axis')
    if axis is None or kind == 'fixed':
        return (1.0, 0.0, 0.0)
    xyz = _numbers(axis.attrs.get('xyz', '1 0 0'), 3, f'{where}: <axis xyz>')
    norm = math.sqrt(sum(v * v for v in xyz))
    if norm < 1e-9:
        if kind == 'floating':
            return (1.0, 0.0, 0.0)
        raise InputError(FIELD, f': {where}: <axis xyz> {axis.attrs.get("xyz")!r} is zero')
    return tuple(v / norm for v in xyz)


def _limits(element, kind, where):
    if kind not in ('revolute', 'prismatic'):
        return -math.inf, math.inf
    limit = _first(element, 'limit')
    if limit is None:
        raise InputError(FIELD, f': {where}: a {kind} joint needs a <limit> element '
                         '(lower and upper; urdfdom refuses it too)')
    lower, = _numbers(limit.attrs.get('lower', '0'), 1, f'{where}: <limit lower>')
    upper, = _numbers(limit.attrs.get('upper', '0'), 1, f'{where}: <limit upper>')
    if lower > upper:
        raise InputError(FIELD, f': {where}: <limit> lower {lower:g} is greater than '
                         f'upper {upper:g}')
    return lower, upper


def _mimic(element, where):
    mimic = _first(element, 'mimic')
    if mimic is None:
        return None
    if not mimic.attrs.get('joint'):
        raise InputError(FIELD, f': {where}: <mimic> names no joint')
    mult, = _numbers(mimic.attrs.get('multiplier', '1'), 1, f'{where}: <mimic multiplier>')
    offset, = _numbers(mimic.attrs.get('offset', '0'), 1, f'{where}: <mimic offset>')
    return (mimic.attrs['joint'], mult, offset)


def _link_of(element, tag, where):
    child = _first(element, tag)
    name = None if child is None else child.attrs.get('link')
    if not name:
        raise InputError(FIELD, f': {where}: no <{tag} link="..."/>')
    return name


def _read_joint(element):
    """Return the URDFJoint of a ``<joint>`` element (links are checked by the tree)."""
    name = element.attrs.get('name')
    if not name:
        raise InputError(FIELD, f': line {element.line}: a <joint> without a name')
    where = f'joint {name!r}'
    kind = element.attrs.get('type')
    if kind not in URDF_JOINT_TYPES:
        got = 'no type' if kind is None else f'unknown type {kind!r}'
        raise InputError(FIELD, f': {where}: {got} (expected one of '
                         f'{", ".join(URDF_JOINT_TYPES)})')
    parent, child = _link_of(element, 'parent', where), _link_of(element, 'child', where)
    origin = _origin(element, where)
    origin.flags.writeable = False
    lower, upper = _limits(element, kind, where)
    return URDFJoint(name, kind, parent, child, origin, _axis(element, kind, where),
                     lower, upper, _mimic(element, where))


def read_links(robot):
    links, lines = [], {}
    for element in robot.children:
        if element.tag != 'link':
            continue
        name = element.attrs.get('name')
        if not name:
            raise InputError(FIELD, f': line {element.line}: a <link> without a name')
        if name in lines:
            raise InputError(FIELD, f': link {name!r} is defined twice (lines {lines[name]} '
                             f'and {element.line})')
        lines[name] = element.line
        links.append(name)
    if not links:
        raise InputError(FIELD, ': no <link> elements (a robot needs at least one link)')
    return links


def read_joints(robot):
    joints, lines = [], {}
    for element in robot.children:
        if element.tag == 'joint':
            joint = _read_joint(element)
            if joint.name in lines:
                raise InputError(FIELD, f': joint {joint.name!r} is defined twice (lines '
                                 f'{lines[joint.name]} and {element.line})')
            lines[joint.name] = element.line
            joints.append(joint)
    return joints


def check_tree(links, joints):
    """Return {link: index of its parent joint} and the root, or raise InputError."""
    known = set(links)
    parent_of = {}
    for j, joint in enumerate(joints):
        for role, link in (('parent', joint.parent), ('child', joint.child)):
            if link not in known:
                close = difflib.get_close_matches(link, links, 1)
                hint = f' (did you mean {close[0]!r}?)' if close else ''
                raise InputError(FIELD, f': joint {joint.name!r}: unknown {role} link '
                                 f'{link!r}{hint}')
        if joint.child in parent_of:
            other = joints[parent_of[joint.child]]
            raise InputError(FIELD, f': link {joint.child!r} has two parents: joint '
                             f'{other.name!r} (from {other.parent!r}) and joint '
                             f'{joint.name!r} (from {joint.parent!r})')
        parent_of[joint.child] = j
    roots = [link for link in links if link not in parent_of]
    if len(roots) > 1:
        raise InputError(FIELD, f': {len(roots)} root links (links without a parent joint): '
                         f'{", ".join(map(repr, roots))}; a URDF is one tree')
    reached = set(roots)
    for link in links:   # walk up from every link; a walk that never reaches a root loops
        path, on_path = [], set()
        while link not in reached and link not in on_path:
            path.append(link)
            on_path.add(link)
            link = joints[parent_of[link]].parent
        if link not in reached:
            loop = path[path.index(link):]
            names = ' -> '.join(repr(joints[parent_of[name]].name) for name in loop[::-1])
            raise InputError(FIELD, f': the joints {names} form a cycle (links '
                             f'{", ".join(map(repr, loop[::-1]))})')
        reached.update(path)
    return parent_of, roots[0]


def resolve_mimics(joints):
    """Return {joint: (driver, multiplier, offset)} of every movable joint, and notes."""
    by_name = {joint.name: joint for joint in joints}
    notes, drivers = [], {}
    for joint in joints:
        if joint.type not in MOVABLE:
            if joint.mimic is not None:
                notes.append(f'joint {joint.name!r} is {joint.type}: its <mimic> is ignored')
            continue
        mult, offset, seen, current = 1.0, 0.0, [joint.name], joint
        while current.mimic is not None:
            target, m, o = current.mimic
            if target not in by_name:
                raise InputError(FIELD, f': joint {current.name!r}: mimics unknown joint '
                                 f'{target!r}')
            if by_name[target].type not in MOVABLE:
                raise InputError(FIELD, f': joint {current.name!r}: mimics joint {target!r}, '
                                 f'which is {by_name[target].type} (only revolute, continuous '
                                 'and prismatic joints can be mimicked)')
            if target in seen:
                loop = seen[seen.index(target):] + [target]
                raise InputError(FIELD, ': mimic cycle: joint ' +
                                 ' -> '.join(map(repr, loop)))
            mult, offset = mult * m, mult * o + offset
            seen.append(target)
            current = by_name[target]
        drivers[joint.name] = (current.name, mult, offset)
    return drivers, notes
