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
The one chain model (core.kinematics.chain): walks against the plain product of matrices.

The reference multiplies ``B O_1 M_1 ... O_n M_n T`` with scipy's rotations, never the
compiled plan: quarter turns about each axis, other signed permutations, general rotations,
coordinate and oblique axes, fixed and prismatic joints, mimic joints and frames taken
before or after a motion.
"""

import itertools

from hypothesis import given, settings, strategies as st
from kinematics_samples import random_rigid, rot_x, rot_z, trans
import numpy as np
from pose_tools.core import Chain, ChainJoint, InputError, kinematics as kin
import pytest
from scipy.spatial.transform import Rotation

# Every proper signed permutation (24) and the quarter turns among them.
SIGNED_PERMUTATIONS = [
    P for perm in itertools.permutations(range(3))
    for signs in itertools.product((1, -1), repeat=3)
    if np.linalg.det(P := np.eye(3)[list(perm)] * np.array(signs)[:, None]) > 0]
AXES = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, 0, 0), (0, -1, 0), (0, 0, -1), (0.6, 0.0, 0.8),
        (0.2, -0.3, 0.9)]


def homogeneous(R, t=(0.0, 0.0, 0.0)):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def motion(joint, value):
    axis = np.asarray(joint.axis, float) / np.linalg.norm(joint.axis)
    if joint.kind == 'revolute':
        return homogeneous(Rotation.from_rotvec(axis * value).as_matrix())
    if joint.kind == 'prismatic':
        return homogeneous(np.eye(3), axis * value)
    return np.eye(4)


def reference(chain, q):
    """Return every (joint frame, child frame) and the tip: the plain product of matrices."""
    T = chain.base_transform.copy()
    frames = []
    for joint in chain.joints:
        T = T @ joint.origin
        before = T.copy()
        if joint.kind != 'fixed':
            T = T @ motion(joint, joint.multiplier * q[joint.variable] + joint.offset)
        frames.append((before, T.copy()))
    return frames, T @ chain.tool_transform


def test_dh_rows_compile_into_origins_and_motions_about_z():
    # standard: row i's Rz(theta) Tz(d) Tx(a) Rx(alpha) is the origin of joint i + 1 (the
    # last one of a fixed joint), the DH frames are taken before the motions.
    dh = kin.chain_from_preset('ur5e')
    joints = dh.chain.joints
    assert [j.kind for j in joints] == ['revolute'] * 6 + ['fixed']
    assert [j.variable for j in joints] == list(range(6)) + [-1]
    np.testing.assert_array_equal(joints[0].origin, np.eye(4))
    for i in range(6):
        row = rot_z(dh.theta[i]) @ trans(z=dh.d[i]) @ trans(x=dh.a[i]) @ rot_x(dh.alpha[i])
        np.testing.assert_allclose(joints[i + 1].origin, row, rtol=0, atol=1e-16)
    assert dh.chain.frames == tuple((k, False) for k in range(1, 7))
    # modified: row i is joint i's origin Rx(alpha) Tx(a) Rz(theta) Tz(d), frames after.
    dh = kin.chain_from_preset('panda')
    joints = dh.chain.joints
    assert [j.kind for j in joints] == ['revolute'] * 7 + ['fixed']
    for i, joint in enumerate(joints):
        row = rot_x(dh.alpha[i]) @ trans(x=dh.a[i]) @ rot_z(dh.theta[i]) @ trans(z=dh.d[i])
        np.testing.assert_allclose(joint.origin, row, rtol=0, atol=1e-16)
    assert dh.chain.frames == tuple((k, True) for k in range(8))
    assert dh.chain.joint_names == dh.joint_names


@pytest.mark.parametrize('P', SIGNED_PERMUTATIONS)
@pytest.mark.parametrize('axis', AXES)
def test_every_signed_permutation_and_axis_walks_as_the_matrix_product(P, axis):
    rng = np.random.default_rng(7)
    joints = [ChainJoint('a', 'revolute', homogeneous(P, rng.normal(size=3)), axis, 0,
                         child='l1'),
              ChainJoint('b', 'fixed', homogeneous(P.T, rng.normal(size=3)), child='l2'),
              ChainJoint('c', 'prismatic', homogeneous(P @ P, rng.normal(size=3)), axis, 1,
                         child='l3')]
    frames = [(0, False), (0, True), (1, True), (2, False), (2, True)]
    chain = Chain(joints, ['a', 'c'], frames=frames,
                  base_transform=random_rigid(rng), tool_transform=homogeneous(P, (0, 0, 1)))
    q = rng.uniform(-2, 2, 2)
    frames, tip = reference(chain, q)
    expected = [frames[k][after] for k, after in chain.frames] + [tip]
    np.testing.assert_allclose(chain.link_transforms(q), expected, rtol=0, atol=1e-13)
    np.testing.assert_allclose(chain.forward_kinematics(q), tip, rtol=0, atol=1e-13)


def finite_difference_jacobian(chain, q, h=1e-6):
    """Return the geometric Jacobian by central differences of the reference product."""
    T = reference(chain, q)[1]
    J = np.empty((6, len(q)))
    for j in range(len(q)):
        dq = np.zeros(len(q))
        dq[j] = h
        plus, minus = reference(chain, q + dq)[1], reference(chain, q - dq)[1]
        J[:3, j] = (plus[:3, 3] - minus[:3, 3]) / (2 * h)
        W = (plus[:3, :3] - minus[:3, :3]) / (2 * h) @ T[:3, :3].T
        J[3:, j] = (W[2, 1], W[0, 2], W[1, 0])
    return J


joint_kinds = st.sampled_from(['revolute', 'prismatic', 'fixed'])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(joint_kinds, st.integers(0, len(AXES) - 1),
                          st.integers(0, len(SIGNED_PERMUTATIONS)), st.booleans()),
                min_size=1, max_size=7),
       st.integers(0, 2**32 - 1))
def test_random_chains_with_mimic_joints_walk_as_the_matrix_product(spec, seed):
    rng = np.random.default_rng(seed)
    joints, names = [], []
    for k, (kind, axis, rotation, mimic) in enumerate(spec):
        R = SIGNED_PERMUTATIONS[rotation] if rotation < len(SIGNED_PERMUTATIONS) else \
            Rotation.random(random_state=rng.integers(2**32)).as_matrix()
        origin = homogeneous(R, rng.normal(size=3))
        if kind == 'fixed':
            joints.append(ChainJoint(f'j{k}', 'fixed', origin, child=f'l{k}'))
        elif mimic and names:   # follows an earlier variable
            joints.append(ChainJoint(f'j{k}', kind, origin, AXES[axis],
                                     int(rng.integers(len(names))), rng.uniform(-2, 2),
                                     rng.uniform(-1, 1), f'l{k}'))
        else:
            names.append(f'j{k}')
            joints.append(ChainJoint(f'j{k}', kind, origin, AXES[axis], len(names) - 1,
                                     child=f'l{k}'))
    chain = Chain(joints, names, frames=[(k, after) for k in range(len(joints))
                                         for after in (False, True)],
                  base_transform=random_rigid(rng), tool_transform=random_rigid(rng))
    q = rng.uniform(-2, 2, len(names))
    frames, tip = reference(chain, q)
    np.testing.assert_allclose(chain.link_transforms(q),
                               [f for pair in frames for f in pair] + [tip], rtol=0, atol=1e-12)
    np.testing.assert_allclose(chain.forward_kinematics(q), tip, rtol=0, atol=1e-12)
    np.testing.assert_allclose(chain.jacobian(q), finite_difference_jacobian(chain, q),
                               rtol=0, atol=1e-7)
    batch = np.array([q, q * 0.5])
    np.testing.assert_allclose(chain.forward_kinematics(batch)[0], tip, rtol=0, atol=1e-12)
    np.testing.assert_allclose(chain.jacobian(batch)[0], chain.jacobian(q), rtol=0, atol=1e-15)
    np.testing.assert_allclose(chain.link_transforms(batch)[0], chain.link_transforms(q),
                               rtol=0, atol=1e-15)


def test_a_mimic_joint_adds_its_multiplier_times_its_column():
    # Two parallel z joints 1 m apart, the second following the first with multiplier 2:
    # at q = 0 the tip (1 m further) moves by 1 * w (first) + 2 * 1 * w (second) along y.
    joints = [ChainJoint('a', 'revolute', np.eye(4), (0, 0, 1), 0, child='l1'),
              ChainJoint('b', 'revolute', trans(x=1.0), (0, 0, 1), 0, 2.0, 0.5, 'l2')]
    chain = Chain(joints, ['a'], tool_transform=trans(x=1.0))
    J = chain.jacobian([0.0])
    c, s = np.cos(0.5), np.sin(0.5)
    # the second joint is at (1, 0), the tip at (1 + c, s): columns z x (p - o)
    np.testing.assert_allclose(J[:, 0], [-(s) - 2 * s, (1 + c) + 2 * c, 0, 0, 0, 3],
                               rtol=0, atol=1e-15)


@pytest.mark.parametrize('joints, names, field, fragment', [
    ([ChainJoint('a', 'revolute', np.eye(4), (0, 0, 0), 0)], ['a'], 'joints[0] (a) axis',
     'non-zero 3-vector'),
    ([ChainJoint('a', 'twisting', np.eye(4), (0, 0, 1), 0)], ['a'], 'joints[0] (a)',
     "unknown joint type 'twisting'"),
    ([ChainJoint('a', 'revolute', np.eye(4), (0, 0, 1), 1)], ['a'], 'joints[0] (a)',
     'variable 1 is not an index'),
    ([ChainJoint('a', 'revolute', np.eye(4), (0, 0, 1), 0)], ['a', 'b'], 'joint_names',
     '[1] (b) drives no joint'),
    ([ChainJoint('a', 'revolute', np.diag([1.0, 1.0, -1.0, 1.0]), (0, 0, 1), 0)], ['a'],
     'joints[0] (a) origin', ''),
])
def test_invalid_chains_are_refused_naming_the_field(joints, names, field, fragment):
    with pytest.raises(InputError) as info:
        Chain(joints, names)
    assert info.value.field == field
    assert fragment in str(info.value)


def test_chains_are_read_only():
    chain = kin.chain_from_preset('three_link').chain
    with pytest.raises(AttributeError):
        chain.joints = ()
    assert not chain.lower_limits.flags.writeable
