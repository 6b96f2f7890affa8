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
URDF texts and the pinocchio reference shared by the URDF tests (test_urdf*.py).

pinocchio reads the same text with its own URDF parser (urdfdom), with ``mimic=False``: a
mimic joint is an ordinary joint there, so its value is set from the joint it mimics here,
independently of pose_tools' mimic resolution.
"""

import math
import pathlib

import numpy as np
import pinocchio as pin

DATA = pathlib.Path(__file__).resolve().parents[1] / 'data' / 'urdf'
MOVABLE = ('revolute', 'continuous', 'prismatic')


def read(name):
    """Return the text of a vendored URDF (test/data/urdf)."""
    return (DATA / name).read_text()


def robot(*elements, name='r'):
    """Return a URDF document of the given element texts."""
    return f'<robot name="{name}">' + ''.join(elements) + '</robot>'


def link(name):
    return f'<link name="{name}"/>'


def joint(name, kind, parent, child, extra=''):
    """Return a joint element; revolute and prismatic joints get a limit unless extra has one."""
    if kind in ('revolute', 'prismatic') and '<limit' not in extra:
        extra += '<limit lower="-1" upper="1" effort="1" velocity="1"/>'
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/>{extra}</joint>')


def two_links(extra='', kind='revolute'):
    """Return a robot with links a, b and the joint j (of kind, with extra children)."""
    return robot(link('a'), link('b'), joint('j', kind, 'a', 'b', extra))


def mimic_value(model, values, name):
    """Return the value of joint name: its own, or the mimic formula of the joint it mimics."""
    mimic = model.joint(name).mimic
    if mimic is None:
        return values[name]
    target, multiplier, offset = mimic
    return multiplier * mimic_value(model, values, target) + offset


def random_values(model, rng):
    """Return random values of every movable joint within its limits, mimic joints following."""
    values = {}
    for j in model.joints:
        if j.type in MOVABLE and j.mimic is None:
            low, high = (-2.0 * math.pi, 2.0 * math.pi) if j.type == 'continuous' else \
                (j.lower, j.upper)
            values[j.name] = float(rng.uniform(low, high))
    return {j.name: mimic_value(model, values, j.name) for j in model.joints
            if j.type in MOVABLE}


class Reference:
    """pinocchio's model of a URDF text: link placements and frame Jacobians at joint values."""

    def __init__(self, text):
        self.model = pin.buildModelFromXML(text)
        self.data = self.model.createData()

    def q(self, values):
        """Return pinocchio's configuration of joint values by name (cos, sin when nq = 2)."""
        q = pin.neutral(self.model)
        for i in range(1, self.model.njoints):
            j = self.model.joints[i]
            value = values[self.model.names[i]]
            if j.nq == 2:
                q[j.idx_q:j.idx_q + 2] = (math.cos(value), math.sin(value))
            else:
                q[j.idx_q] = value
        return q

    def frame(self, link_name):
        return self.model.getFrameId(link_name, pin.BODY)

    def placements(self, values, links):
        """Return {link: T_root_link (4, 4)} at the joint values."""
        pin.framesForwardKinematics(self.model, self.data, self.q(values))
        return {name: self.data.oMf[self.frame(name)].homogeneous for name in links}

    def jacobian(self, values, link_name):
        """Return the (6, nv) Jacobian of link's origin, world-aligned, linear rows first."""
        J = pin.computeFrameJacobian(self.model, self.data, self.q(values),
                                     self.frame(link_name), pin.LOCAL_WORLD_ALIGNED)
        return np.reshape(J, (6, self.model.nv))   # eigenpy gives a (6, 1) one as (6,)

    def velocity_index(self, joint_name):
        return self.model.joints[self.model.getJointId(joint_name)].idx_v


def variable_jacobian(reference, model, chain, values):
    """
    Return pinocchio's Jacobian of the chain tip in the chain's variables, in its base frame.

    The column of a variable sums multiplier times pinocchio's column of every joint it
    drives (through mimics); joints off the path have zero columns there.
    """
    J = reference.jacobian(values, chain.tip_frame)
    out = np.zeros((6, chain.n_joints))
    index = {name: k for k, name in enumerate(chain.joint_names)}
    for j in model.joints:
        if j.type not in MOVABLE:
            continue
        name, multiplier = j.name, 1.0
        while model.joint(name).mimic is not None:
            target, m, _ = model.joint(name).mimic
            name, multiplier = target, multiplier * m
        if name in index:
            out[:, index[name]] += multiplier * J[:, reference.velocity_index(j.name)]
    R = reference.placements(values, [chain.base_frame])[chain.base_frame][:3, :3]
    return np.vstack((R.T @ out[:3], R.T @ out[3:]))


def tree_placements(model, values):
    """Return {link: T_root_link} composed from joint_transforms and fixed_transforms."""
    step = {j.child: (j.parent, T) for j, T in
            model.joint_transforms(values) + model.fixed_transforms()}
    placed = {model.root: np.eye(4)}

    def place(name):
        if name not in placed:
            parent, T = step[name]
            placed[name] = place(parent) @ T
        return placed[name]

    for name in step:
        place(name)
    return placed
