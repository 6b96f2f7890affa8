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
URDF robots: the kinematic tree of a ``robot_description`` and its serial chains.

:func:`parse_urdf` reads the text (safely, see ``urdf_xml``) into a :class:`URDFModel`:
links, joints (``<origin xyz rpy>``, ``<axis>``, ``<limit>``, ``<mimic>``) and the checks of
urdfdom (one tree, one root, known links, ``<limit>`` on revolute and prismatic joints).
Everything else (visual, collision, inertial, gazebo, transmission, ros2_control) is
ignored. :meth:`URDFModel.chain` compiles the path between two links into the one model of
``chain``; :meth:`URDFModel.joint_transforms` and :meth:`URDFModel.fixed_transforms` give
the parent-to-child transforms of the whole tree, as robot_state_publisher broadcasts them.

URDF conventions: ``rpy`` are fixed-axis angles, X then Y then Z:
``R = Rz(yaw) Ry(pitch) Rx(roll)``; the axis (default ``1 0 0``) is in the joint frame and
normalized; a ``continuous`` joint is a revolute joint without limits; a mimic joint's value
is ``multiplier * value(joint) + offset`` (defaults 1 and 0), resolved through mimics of
mimics. ``floating`` and ``planar`` joints are refused on a chain and skipped (listed in
:attr:`URDFModel.unsupported_joints` and :attr:`URDFModel.notes`) elsewhere. Every refusal
is an ``InputError`` of the field ``robot_description`` naming the joint or link (chain
selection: ``base_frame`` or ``end_effector_frame``).
"""

import difflib
import math

import numpy as np

from .chain import Chain, ChainJoint
from .urdf_read import (check_tree, MOVABLE, read_joints, read_links, resolve_mimics,
                        UNSUPPORTED, URDFJoint)
from .urdf_xml import DEFAULT_MAX_URDF_BYTES, FIELD, read_robot
from .._arrays import InputError

__all__ = ['DEFAULT_MAX_URDF_BYTES', 'parse_urdf', 'URDFJoint', 'URDFModel']


def motion(prismatic, axis, value):
    """Return the (4, 4) motion by value along (prismatic) or about a unit axis."""
    M = np.eye(4)
    x, y, z = axis
    if prismatic:
        M[:3, 3] = (value * x, value * y, value * z)
        return M
    c, s = math.cos(value), math.sin(value)
    t = 1.0 - c
    M[:3, :3] = ((t * x * x + c, t * x * y - s * z, t * x * z + s * y),
                 (t * x * y + s * z, t * y * y + c, t * y * z - s * x),
                 (t * x * z - s * y, t * y * z + s * x, t * z * z + c))
    return M


def parse_urdf(xml, max_bytes=DEFAULT_MAX_URDF_BYTES, max_joints=1000):
    """
    Read a URDF document into a :class:`URDFModel` (see the module docstring).

    Parameters
    ----------
    xml : str or bytes
        The expanded URDF (xacro already run), e.g. the ``robot_description`` parameter.
    max_bytes : int, optional
        The largest accepted text, in bytes of UTF-8 (default 16 MiB).
    max_joints : int, optional
        The most joints accepted (default 1000).

    Returns
    -------
    model : URDFModel

    Raises
    ------
    InputError
        Field ``robot_description``, naming the joint or link: malformed XML (line,
        column), no ``<robot>`` root, DTDs or entities, unexpanded xacro, unknown or missing
        parent or child links, a link with two parents, a cycle, several roots, no links,
        duplicate names, unknown joint types, a revolute or prismatic joint without
        ``<limit>``, unknown or cyclic mimics, numbers that are unreadable or not finite,
        too large a text or too many joints.

    """
    robot = read_robot(xml, max_bytes, max_joints)
    name = robot.attrs.get('name')
    if not name:
        raise InputError(FIELD, ': the <robot> element has no name')
    links = read_links(robot)
    joints = read_joints(robot)
    parent_of, root = check_tree(links, joints)
    drivers, notes = resolve_mimics(joints)
    return URDFModel(name, links, joints, parent_of, root, drivers, notes)


class URDFModel:
    """
    The kinematic tree of a URDF robot (read-only; built by :func:`parse_urdf`).

    Attributes
    ----------
    name : str
        The robot's name.
    root : str
        The root link.
    links : tuple of str
        Every link, in document order.
    joints : tuple of URDFJoint
        Every joint, in document order.
    leaves : tuple of str
        The links without children, in document order.
    movable_joint_names : tuple of str
        The revolute, continuous and prismatic joints that are not mimic joints.
    unsupported_joints : tuple of str
        The floating and planar joints (refused on a chain).
    notes : tuple of str
        What was read but is not modelled (unsupported joints, ignored mimics).
    drivers : dict
        The joint driving every movable joint, with the mimic multiplier and offset.

    """

    def __init__(self, name, links, joints, parent_of, root, drivers, notes):
        children = {}
        for joint in joints:
            children.setdefault(joint.parent, []).append(joint)
        unsupported = tuple(j.name for j in joints if j.type in UNSUPPORTED)
        notes = [f'joint {j.name!r} is {j.type}: not supported on a chain, not in '
                 'joint_transforms' for j in joints if j.type in UNSUPPORTED] + notes
        self.__dict__.update(
            name=name, root=root, links=tuple(links), joints=tuple(joints),
            leaves=tuple(link for link in links if link not in children),
            movable_joint_names=tuple(j.name for j in joints
                                      if j.type in MOVABLE and j.mimic is None),
            unsupported_joints=unsupported, notes=tuple(notes),
            _by_name={joint.name: joint for joint in joints}, _children=children,
            _parent={link: joints[j] for link, j in parent_of.items()}, _drivers=drivers)

    def __setattr__(self, name, value):
        raise AttributeError(f'{type(self).__name__} is read-only')

    def __repr__(self):
        return (f'URDFModel({self.name!r}: {len(self.links)} links, {len(self.joints)} joints, '
                f'root {self.root!r})')

    @property
    def drivers(self):
        """
        Return ``{movable joint: (driver, multiplier, offset)}`` (a new dict, document order).

        The driver is the joint a mimic joint follows through mimics of mimics (its value is
        ``multiplier * value(driver) + offset``); any other movable joint drives itself.
        """
        return dict(self._drivers)

    def joint(self, name):
        """Return the URDFJoint called name, or raise InputError (robot_description)."""
        if name not in self._by_name:
            raise InputError(FIELD, f': no joint {name!r} in robot {self.name!r}')
        return self._by_name[name]

    def parent_joint(self, link):
        """Return the URDFJoint whose child is link (None for the root)."""
        self._link(link, FIELD)
        return self._parent.get(link)

    def _link(self, link, field):
        if not isinstance(link, str) or link not in self._parent and link != self.root:
            close = difflib.get_close_matches(str(link), self.links, 1)
            hint = f' (did you mean {close[0]!r}?)' if close else ''
            raise InputError(field, f': no link {link!r} in robot {self.name!r}{hint}')
        return link

    def _below(self, base):
        """Return the links of the subtree of base (base included), in document order."""
        found, stack = {base}, [base]
        while stack:
            for joint in self._children.get(stack.pop(), ()):
                found.add(joint.child)
                stack.append(joint.child)
        return [link for link in self.links if link in found]

    def _path(self, base, tip):
        """Return the joints from base to tip, or raise InputError when tip is not below."""
        path, link = [], tip
        while link != base:
            joint = self._parent.get(link)
            if joint is None:
                raise InputError('end_effector_frame', f': link {tip!r} is not below '
                                 f'base_frame {base!r} in robot {self.name!r}')
            path.append(joint)
            link = joint.parent
        return path[::-1]

    def chain(self, base_link=None, tip_link=None):
        """
        Return the :class:`Chain` of the joints from base_link to tip_link.

        Parameters
        ----------
        base_link : str, optional
            The chain's base frame (poses are in it); default the root link.
        tip_link : str, optional
            The end effector; default the only leaf below base_link.

        Returns
        -------
        chain : Chain
            Identity base and tool transforms, one ChainJoint per URDF joint on the path
            (``child`` the child link). Its variables are the movable non-mimic joints, base
            to tip; a mimic joint is driven by the variable of the joint it mimics
            (resolved through mimics of mimics), which is a variable itself (at its first
            mimic joint) when it is off the chain. Limits are the URDF ones.

        Raises
        ------
        InputError
            ``base_frame`` / ``end_effector_frame``: an unknown link, several leaves and
            no tip given, a tip not below the base; ``robot_description``: a floating or
            planar joint on the path.

        """
        base = self.root if base_link is None else self._link(base_link, 'base_frame')
        if tip_link is None:
            leaves = [link for link in self._below(base) if link not in self._children]
            if len(leaves) != 1:
                raise InputError('end_effector_frame', f': robot {self.name!r} has '
                                 f'{len(leaves)} leaf links below {base!r}, so the tip must '
                                 f'be given: {", ".join(map(repr, leaves))}')
            tip = leaves[0]
        else:
            tip = self._link(tip_link, 'end_effector_frame')
        return self._chain_of(self._path(base, tip), base, tip)

    def _chain_of(self, path, base, tip):
        variables, joints = {}, []
        for joint in path:
            if joint.type in UNSUPPORTED:
                raise InputError(FIELD, f': joint {joint.name!r} on the chain from {base!r} '
                                 f'to {tip!r} is {joint.type}, which a chain does not '
                                 'support (revolute, continuous, prismatic, fixed)')
            if joint.type == 'fixed':
                joints.append(ChainJoint(joint.name, 'fixed', joint.origin, child=joint.child))
                continue
            driver, mult, offset = self._drivers[joint.name]
            var = variables.setdefault(driver, len(variables))
            kind = 'prismatic' if joint.type == 'prismatic' else 'revolute'
            joints.append(ChainJoint(joint.name, kind, joint.origin, joint.axis, var, mult,
                                     offset, joint.child))
        names = list(variables)
        return Chain(joints, names, [self._by_name[n].lower for n in names],
                     [self._by_name[n].upper for n in names], base_frame=base, tip_frame=tip)

    def joint_transforms(self, positions):
        """
        Return ``(joint, T_parent_child)`` of every movable joint with a value.

        Parameters
        ----------
        positions : mapping of str to float
            Joint values by name [rad or m] (a JointState's); other names are ignored.

        Returns
        -------
        transforms : list of (URDFJoint, ndarray (4, 4))
            In document order: ``origin * motion(value)`` of every revolute, continuous and
            prismatic joint that has a value. A mimic joint's value follows the joint it
            (transitively) mimics when that one has a value, else its own if given.

        Raises
        ------
        InputError
            Field ``positions``: a value that is not a finite number.

        """
        out = []
        for joint in self.joints:
            if joint.type not in MOVABLE:
                continue
            driver, mult, offset = self._drivers[joint.name]
            if driver in positions:
                value = mult * _position(positions, driver) + offset
            elif joint.name in positions and driver != joint.name:
                value = _position(positions, joint.name)
            else:
                continue
            M = motion(joint.type == 'prismatic', joint.axis, value)
            out.append((joint, joint.origin @ M))
        return out

    def fixed_transforms(self):
        """Return ``(joint, T_parent_child)`` of every fixed joint, in document order."""
        return [(joint, joint.origin) for joint in self.joints if joint.type == 'fixed']


def _position(positions, name):
    try:
        value = float(positions[name])
    except (TypeError, ValueError) as err:
        raise InputError('positions', f'[{name!r}]: cannot be read as a number ({err})') \
            from None
    if not math.isfinite(value):
        raise InputError('positions', f'[{name!r}] is not finite ({value})')
    return value
