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
The robot of ``dh_pose_publisher``, built once per configuration: chain, names and TF.

A :class:`Robot` holds what every joint state needs, precomputed when the robot is set:
the chain (FK, IK), the joints the node tracks by name and the TF layout.

- DH robot: the TF chain ``base_frame -> <prefix>1 -> ... -> <prefix>n -> end_effector_frame``.
  Hop k is frame k+1 in frame k; the hops of joints are on /tf (from the chain's link
  frames), the others on /tf_static. Its URDF (``urdf_from_chain``) has an intermediate
  link per standard-DH row; with ``extras`` those links are TF leaves too.
- URDF robot: robot_state_publisher's TF, every movable joint of the tree (parent link to
  child link, ``frame_prefix`` in front) on /tf, every fixed joint on /tf_static. The
  joints' transforms come from :class:`JointMotions`, one numpy pass for all of them.
"""

import numpy as np
from pose_tools import core
from pose_tools.nodes.limits import check_frame_name
from pose_tools.ros_conversions import quaternions_translations

#: Joint values beyond these are refused (rad, m): the core's ranges.
_BOUND = {False: core.MAX_JOINT_ANGLE, True: core.MAX_LENGTH}


def frame_names(values, n_frames):
    """Return the TF frames of a chain of ``n_frames`` hops: base, links, end effector."""
    return ([values['base_frame']]
            + [f'{values["link_frame_prefix"]}{i}' for i in range(1, n_frames)]
            + [values['end_effector_frame']])


def moving_hops(chain):
    """
    Return the hops of the TF chain that move with q (the others are static).

    Hop k is frame k+1 in frame k (``base_frame`` is frame 0, the end effector frame n+1):
    link k+1's transform, with the base transform in hop 0; it moves iff link k+1 is a joint.
    The last hop, the tool transform, never moves.
    """
    return chain.joint_link_indices


def static_hops(chain, hops):
    """
    Return the (len(hops), 4, 4) transforms of hops of a chain that do not move (fixed links).

    Each is the forward kinematics of a one-link chain of its own DH row (the core's formula,
    with the base transform for hop 0), and the last hop is the tool transform: not taken
    from the frames in the base frame, so a value depends on nothing else of the table and
    is as exact as its row.
    """
    matrices = np.empty((len(hops), 4, 4))
    for index, k in enumerate(hops):
        if k == chain.n_links:
            matrices[index] = chain.tool_transform
            continue
        row = {name: [float(getattr(chain, name)[k])] for name in ('a', 'alpha', 'd', 'theta')}
        link = core.DHChain(**row, joint_types=['fixed'], convention=chain.convention,
                            base_transform=chain.base_transform if k == 0 else None)
        matrices[index] = link.forward_kinematics(np.zeros(0))
    return matrices


def relative_frames(frames, hops=None):
    """
    Return each of ``frames`` relative to the one before it (the first relative to the base).

    ``frames`` (n, 4, 4) are poses in the base frame; frame i relative to frame i-1 is what
    TF wants: ``[[Rp^T R, Rp^T (t - tp)], [0, 0, 0, 1]]``, the rigid inverse of the parent
    times the child (``core.invert_transform``), without its validation: the chain builds
    rigid frames. ``hops`` (indices into ``frames``) picks the frames returned; None: all.
    """
    hops = np.arange(len(frames)) if hops is None else np.asarray(hops, np.intp)
    rotations, translations = frames[hops, :3, :3], frames[hops, :3, 3]
    parents = np.concatenate([np.eye(4)[np.newaxis], frames])[hops]
    parent_rotations, parent_translations = parents[:, :3, :3], parents[:, :3, 3]
    relative = np.zeros((len(hops), 4, 4))
    transposed = parent_rotations.transpose(0, 2, 1)
    relative[:, :3, :3] = transposed @ rotations
    relative[:, :3, 3] = (transposed @ (translations - parent_translations)[:, :, np.newaxis])[
        :, :, 0]
    relative[:, 3, 3] = 1.0
    return relative


class JointMotions:
    """
    The poses ``origin @ motion(value)`` of several movable joints at once (one numpy pass).

    ``joints`` are URDFJoints (revolute, continuous or prismatic) and ``sources`` their
    ``(index, multiplier, offset)``: joint j's value is ``multiplier * positions[index] +
    offset``. A turn by ``v`` about the unit axis ``a`` is the quaternion ``(a sin(v/2),
    cos(v/2))``, composed with the origin's ``p`` (xyzw) as ``xyz = sin(v/2) (p_w a + p_xyz x
    a) + cos(v/2) p_xyz``, ``w = cos(v/2) p_w - sin(v/2) p_xyz . a``: no matrix and no matrix
    conversion per message. A slide by ``v`` adds ``v R a`` to the origin's translation.
    """

    def __init__(self, joints, sources):
        count = len(joints)
        origins = np.array([j.origin for j in joints], dtype=np.float64).reshape(count, 4, 4)
        axes = np.array([j.axis for j in joints], dtype=np.float64).reshape(count, 3)
        self.prismatic = np.array([j.type == 'prismatic' for j in joints], dtype=bool)
        p = np.zeros((0, 4)) if not count else \
            np.asarray(core.quaternion_from_matrix(origins[:, :3, :3])).reshape(count, 4)
        self._xyz, self._w = p[:, :3], p[:, 3]
        self._u = self._w[:, None] * axes + np.cross(self._xyz, axes)
        self._pa = (self._xyz * axes).sum(axis=1)
        self._t = origins[:, :3, 3]
        self._Ra = (origins[:, :3, :3] @ axes[:, :, np.newaxis])[:, :, 0]
        self._halves = np.where(self.prismatic, 0.0, 0.5)
        self._slides = self.prismatic.astype(float)
        self.index = np.array([s[0] for s in sources], dtype=np.intp)
        self.multiplier = np.array([s[1] for s in sources], dtype=np.float64)
        self.offset = np.array([s[2] for s in sources], dtype=np.float64)
        self.bounds = np.array([_BOUND[bool(p)] for p in self.prismatic], dtype=np.float64)
        self.names = [j.name for j in joints]

    def values(self, positions):
        """Return the joint values of merged ``positions`` (a joint's driver's, mapped)."""
        return self.multiplier * positions[self.index] + self.offset

    def check(self, values):
        """Raise InputError naming the first joint value out of range (or NaN)."""
        inside = np.abs(values) <= self.bounds
        if not inside.all():
            j = int(np.argmin(inside))
            unit = 'm' if self.prismatic[j] else 'rad'
            raise core.InputError('position', f': joint {self.names[j]} = {values[j]:.6g} is '
                                  f'outside [-{self.bounds[j]:g}, {self.bounds[j]:g}] {unit}')
        return values

    def poses(self, values, rows=None):
        """
        Return (xyzw lists, translation lists) of the joints at ``values`` (``rows``: those).

        Quaternions are unit with ``w >= 0``, as the core's conversions give them.
        """
        xyz, w, u, pa, t, Ra = self._xyz, self._w, self._u, self._pa, self._t, self._Ra
        halves, slides = self._halves, self._slides
        if rows is not None:
            xyz, w, u, pa, t, Ra = xyz[rows], w[rows], u[rows], pa[rows], t[rows], Ra[rows]
            values, halves, slides = values[rows], halves[rows], slides[rows]
        angles = values * halves
        s, c = np.sin(angles), np.cos(angles)
        q = np.empty((len(values), 4))
        q[:, :3] = s[:, None] * u + c[:, None] * xyz
        q[:, 3] = c * w - s * pa
        q[q[:, 3] < 0.0] *= -1.0
        return q.tolist(), (t + (values * slides)[:, None] * Ra).tolist()


class Robot:
    """
    What the node computes with for one robot (see the module docstring).

    ``chain`` (DHChain or Chain) and its ``joint_names`` serve FK and IK; ``state_names``
    are the joints merged from joint_states (a URDF robot's: every movable joint of the
    tree) and ``chain_index`` picks the chain's from them (None: the same); ``known`` are
    the joint names compute_fk does not call unknown (None: the chain's); ``frame_id`` is
    the frame of the poses, ``n_poses`` the number of link poses (the end effector last);
    ``tf_pairs`` gives the (parent, child) of every /tf transform.
    """

    kind = 'dh'
    needs_frames = True   # /tf comes from the chain's link frames

    def __init__(self, chain, frame_id, label, state_names=None):
        self.chain, self.frame_id, self.label = chain, frame_id, label
        self.joint_names = tuple(chain.joint_names)
        self.state_names = self.joint_names if state_names is None else tuple(state_names)
        self.chain_index = None
        self.known = None
        # link_transforms' frames: the chain's frames, then the end effector
        self.n_poses = len(getattr(chain, 'chain', chain).frames) + 1

    def chain_q(self, positions):
        """Return the chain's configuration of merged ``positions`` (state order)."""
        return positions if self.chain_index is None else positions[self.chain_index]


class DHRobot(Robot):
    """A DH table's robot: TF hops of the table, and the URDF of its chain."""

    def __init__(self, values, chain):
        super().__init__(chain, values['base_frame'], values['robot_model'] or 'custom DH chain')
        self.frames = frame_names(values, chain.n_links + 1)
        self.moving = moving_hops(chain)
        self.static = np.setdiff1d(np.arange(chain.n_links + 1), self.moving).tolist()
        self._description = self._leaves = None

    def tf_pairs(self, extras=False):
        """Return the (parent, child) of the /tf transforms (``extras``: the URDF leaves)."""
        pairs = [(self.frames[k], self.frames[k + 1]) for k in self.moving.tolist()]
        return pairs + (self.leaves()[0] if extras else [])

    def tf_poses(self, positions, frames, extras=False):
        """Return (xyzw lists, translation lists) of /tf (``frames``: the link frames)."""
        quaternions, translations = quaternions_translations(relative_frames(frames,
                                                                             self.moving))
        motions = self.leaves()[1] if extras else None
        if motions is None:
            return quaternions, translations
        leaf_q, leaf_t = motions.poses(motions.check(motions.values(positions)))
        return quaternions + leaf_q, translations + leaf_t

    def static_transforms(self, extras=False):
        """Return the (parent, child, 4x4) of /tf_static: fixed links, tool, URDF leaves."""
        hops = static_hops(self.chain, self.static)
        pairs = [(self.frames[k], self.frames[k + 1], T) for k, T in zip(self.static, hops)]
        return pairs + (self.leaves()[2] if extras else [])

    def description(self):
        """Return the URDF text of the chain: the node's joint names and frames as links."""
        if self._description is None:
            self._description = self._urdf()
        return self._description

    def _urdf(self):
        return core.urdf_from_chain(self.chain, robot_name=self.label.replace(' ', '_'),
                                    frame_names={'base': self.frames[0],
                                                 'frames': self.frames[1:-1],
                                                 'tip': self.frames[-1]})

    def leaves(self):
        """
        Return the URDF links that are not frames of the node, as TF leaves.

        ``(moving pairs, their JointMotions or None, static (parent, child, 4x4))``: the
        intermediate links of standard DH (after each joint's motion), whose parents are
        frames of the node, so RViz's RobotModel of the URDF finds every link in TF.
        """
        if self._leaves is None:
            self._leaves = self._urdf_leaves()
        return self._leaves

    def _urdf_leaves(self):
        model = core.parse_urdf(self.description(), max_bytes=2 ** 31 - 1,
                                max_joints=4 * len(self.frames) + len(self.joint_names) + 8)
        ours, by_driver = set(self.frames), model.drivers
        index = {name: j for j, name in enumerate(self.joint_names)}
        moving, sources, static = [], [], []
        for joint in model.joints:
            if joint.child in ours:
                continue
            if joint.type == 'fixed':
                static.append((joint.parent, joint.child, np.array(joint.origin)))
            elif joint.name in by_driver:
                driver, mult, offset = by_driver[joint.name]
                moving.append(joint)
                sources.append((index[driver], mult, offset))
        pairs = [(j.parent, j.child) for j in moving]
        return pairs, JointMotions(moving, sources) if moving else None, static


class URDFRobot(Robot):
    """A URDF robot: the chain from base_frame to end_effector_frame, TF of the whole tree."""

    kind = 'urdf'
    needs_frames = False   # /tf comes from the joint values

    def __init__(self, values, description):
        model = description.model
        prefix = values['frame_prefix']
        for link in model.links:
            try:
                check_frame_name(prefix + link, 'robot_description')
            except core.InputError as err:
                raise core.InputError('robot_description', f': link {link[:64]!r}'
                                      f'{err.problem}') from None
        chain = model.chain(values['base_frame'] or None, values['end_effector_frame'] or None)
        if chain.base_frame == chain.tip_frame:
            raise core.InputError('end_effector_frame', f': {chain.tip_frame!r} is the '
                                  'base_frame; the end effector must be another link')
        by_driver = model.drivers
        movable = [j for j in model.joints if j.name in by_driver]
        super().__init__(chain, prefix + chain.base_frame, f'urdf {model.name}',
                         [j.name for j in movable])
        index = {name: j for j, name in enumerate(self.state_names)}
        self.chain_index = np.array([index[n] for n in self.joint_names], dtype=np.intp)
        self.known = frozenset(self.state_names)
        self.model, self.prefix = model, prefix
        self.motions = JointMotions(movable, [
            (index[by_driver[j.name][0]],) + by_driver[j.name][1:] for j in movable])
        self.drivers = np.array(sorted({index[by_driver[j.name][0]] for j in movable}),
                                dtype=np.intp)
        self.mimics = frozenset(j.name for j in movable if by_driver[j.name][0] != j.name)
        self._pairs = [(prefix + j.parent, prefix + j.child) for j in movable]

    def tf_pairs(self, extras=False):
        """Return the (parent, child) of every movable joint, prefixed, in document order."""
        return list(self._pairs)

    def joint_values(self, positions, seen=None):
        """
        Return (joint values, which joints have one) of merged positions; InputError names one.

        A joint has a value when its driver has been seen; a mimic joint whose driver has
        not, but which has been named itself, takes its own value (robot_state_publisher's
        and ``URDFModel.joint_transforms``' rule). ``seen`` None: every driver has been
        seen (every joint has a value: the second result is None).
        """
        motions = self.motions
        values = motions.values(positions)
        has = None
        if seen is not None:
            has = seen[motions.index]
            own = ~has & seen
            if own.any():
                values = np.where(own, positions, values)
                has = has | own
        return motions.check(values), has

    def static_transforms(self, extras=False):
        """Return the (parent, child, 4x4) of every fixed joint, prefixed."""
        return [(self.prefix + joint.parent, self.prefix + joint.child, np.array(T))
                for joint, T in self.model.fixed_transforms()]


class JointStates:
    """
    The joint states merged for one robot: its JointStateMerger and what has been seen.

    A DH robot's pose is ready once every joint has a value (the merger is complete). A
    URDF robot's merger tracks every movable joint of the tree, mimic joints too (never
    required): the pose is ready once the chain's joints have values, and every joint has a
    value once every joint that drives one has (``seen()`` is then None). Until then the
    names of each message are noted, work of the message's size, not the tree's.
    """

    def __init__(self, robot, max_unknown):
        self.robot = robot
        self.merger = core.JointStateMerger(robot.state_names, max_unknown)
        self.pose_ready = False
        self._index = self._seen = None
        self._all = robot.kind != 'urdf'
        if not self._all:
            self._seen = np.zeros(len(robot.state_names), dtype=bool)
            self._index = {name: j for j, name in enumerate(robot.state_names)}

    def update(self, names, positions, now):
        """Merge one joint state (InputError: refused, nothing merged); return pose_ready."""
        complete = self.merger.update(names, positions, now)
        if self._index is None:
            self.pose_ready = complete
        elif not self._all:
            seen, index = self._seen, self._index
            for name in names:
                j = index.get(name)
                if j is not None:
                    seen[j] = True
            if not self.pose_ready:
                self.pose_ready = bool(seen[self.robot.chain_index].all())
            self._all = bool(seen[self.robot.drivers].all())
        return self.pose_ready

    def retarget(self, robot):
        """Keep the merged joint states for a new robot of the same joints (a new chain)."""
        self.robot = robot
        if self._index is None:
            self.pose_ready = self.merger.complete
        else:
            self.pose_ready = self._all or bool(self._seen[robot.chain_index].all())

    def seen(self):
        """Return which state joints have been named; None once every joint has a value."""
        return None if self._all else self._seen

    def required(self, names):
        """Return ``names`` without the mimic joints (computed, never required)."""
        mimics = getattr(self.robot, 'mimics', ())
        return [name for name in names if name not in mimics] if mimics else list(names)

    def missing(self):
        """Return the joints no message has named yet (mimic joints aside)."""
        return self.required(self.merger.missing())

    def stale(self, now, timeout):
        """Return the joints not updated for more than ``timeout`` s (mimic joints aside)."""
        return self.required(self.merger.stale(now, timeout))

    def seed(self):
        """Return what a compute_ik seed reads: ``positions`` and ``missing()`` of the chain."""
        if self.robot.chain_index is None:
            return self.merger
        missing = set(self.merger.missing())
        return ChainSeed(self.robot.chain_q(self.merger.positions),
                         [name for name in self.robot.joint_names if name in missing])


class ChainSeed:
    """The chain's merged joint state as ``inverse_kinematics.request_seed`` reads it."""

    def __init__(self, positions, missing):
        self.positions, self._missing = positions, list(missing)

    def missing(self):
        """Return the chain joints not received yet."""
        return list(self._missing)


def dh_robot(values, chain):
    """Return the Robot of a DH configuration (checked values, its DHChain)."""
    return DHRobot(dict(values), chain)


def urdf_robot(values, description):
    """Return the Robot of a URDF configuration; InputError names the parameter or element."""
    return URDFRobot(values, description)
