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
Tests of the batch machinery (pose_tools.core._arrays) through the rotations.

Batches read by the one input reader: rows independent of their neighbours and of block
boundaries, empty batches, errors naming the bad item, inputs never modified or aliased.
That a single item equals its batch row is test_single_equals_batch.py.
"""

import math

from hypothesis import example, given, strategies as st
import numpy as np
from pose_tools.core import _arrays as ar, InputError, rotations as rot, transforms
import pytest
from rotation_samples import assert_input_unchanged_and_not_aliased, rng
from scipy.spatial.transform import Rotation


# ------------------------------------------------------------------ batches

def test_a_row_does_not_depend_on_its_neighbours():
    """Huge and tiny items in a batch leave the bits of the ordinary items unchanged."""
    from pose_tools.core import transforms
    from pose_tools.core.rotations import axis_angle
    generator = rng()
    q, other = generator.normal(size=(2, 6, 4))
    q[1] *= 1e200  # rescaled on its own
    q[3] *= 1e-200
    v = generator.normal(size=(6, 3))
    w = v.copy()
    w[1] *= 1e200
    w[3] *= 1e-200
    scales = np.array([1.0, 1e200, 1.0, 1e-200, 1.0, 1.0])
    noisy = rot.matrix_from_quaternion(other) + 1e-3 * generator.normal(size=(6, 3, 3))
    calls = [lambda s: rot.quaternion_norm(q[s]), lambda s: rot.quaternion_normalize(q[s]),
             lambda s: rot.quaternion_inverse(q[s]), lambda s: rot.quaternion_canonical(q[s]),
             lambda s: rot.rotate_vectors(q[s], v[s]),
             lambda s: rot.quaternion_angular_distance(q[s], other[s]),
             lambda s: rot.quaternion_multiply(q[s], other[s]),
             lambda s: axis_angle.axis_angle_from_quaternion(q[s]),
             lambda s: axis_angle.quaternion_from_axis_angle(q[s, :3], q[s, 3]),
             lambda s: transforms.transform_from_quaternion(q[s], v[s]),
             lambda s: rot.matrix_from_quaternion(q[s]),
             lambda s: rot.euler_from_quaternion(q[s], 'zxz'),
             lambda s: axis_angle.rotation_vector_from_quaternion(q[s]),
             lambda s: axis_angle.quaternion_from_rotation_vector(w[s]),
             lambda s: rot.quaternion_from_euler(v[s], 'ZYX'),
             lambda s: rot.nearest_rotation_matrix(scales[s, None, None] * noisy[s])]
    for call in calls:
        whole = call(slice(None))
        for index in (0, 2, 4, 5):
            alone = call(slice(index, index + 1))
            for mine, rows in zip(alone if isinstance(alone, tuple) else (alone,),
                                  whole if isinstance(whole, tuple) else (whole,)):
                np.testing.assert_array_equal(mine[0], rows[index])


def test_batches_do_not_depend_on_block_boundaries():
    q = rng().normal(size=(20000, 4))
    for func in (rot.matrix_from_quaternion, lambda x: rot.euler_from_quaternion(x, 'zyz')[1],
                 rot.rotation_vector_from_quaternion):
        whole = func(q)
        np.testing.assert_array_equal(np.concatenate([func(q[:8191]), func(q[8191:])]), whole)


def test_empty_batches_give_empty_results():
    empty_q, empty_R = np.zeros((0, 4)), np.zeros((0, 3, 3))
    assert rot.matrix_from_quaternion(empty_q).shape == (0, 3, 3)
    assert rot.quaternion_from_matrix(empty_R).shape == (0, 4)
    angles, alternative, lock = rot.euler_from_matrix(empty_R, 'xyz')
    assert angles.shape == alternative.shape == (0, 3) and lock.shape == (0,)
    assert rot.matrix_from_euler(np.zeros((0, 3)), 'ZYZ').shape == (0, 3, 3)
    assert rot.rotation_vector_from_matrix(empty_R).shape == (0, 3)
    assert rot.nearest_rotation_matrix(empty_R).shape == (0, 3, 3)
    assert rot.is_rotation_matrix(empty_R).shape == (0,)
    assert rot.quaternion_canonical(empty_q).shape == (0, 4)
    assert rot.rotate_vectors(empty_q, np.zeros((0, 3))).shape == (0, 3)


# ------------------------------------------------------------------ errors

def test_batch_errors_name_the_item():
    q = np.tile([0.0, 0.0, 0.0, 1.0], (4, 1))
    q[2] = 0.0
    with pytest.raises(ValueError, match='^item 2: q_xyzw is zero'):
        rot.matrix_from_quaternion(q)
    q[2] = [0.0, np.nan, 0.0, 1.0]
    with pytest.raises(ValueError, match='^item 2: q_xyzw is not finite'):
        rot.euler_from_quaternion(q, 'zyz')
    R = np.stack([np.eye(3)] * 3)
    R[2, 1, 1] = 1.01
    with pytest.raises(ValueError, match='^item 2: R is not orthonormal'):
        rot.euler_from_matrix(R, 'XYZ')
    axes = np.eye(3)
    axes[2] = 0.0
    with pytest.raises(ValueError, match='^item 2: axis is zero'):
        rot.matrix_from_axis_angle(axes, 0.1)
    angles = np.zeros((3, 3))
    angles[2, 0] = np.inf
    with pytest.raises(ValueError, match='^item 2: angles is not finite'):
        rot.quaternion_from_euler(angles, 'sxyz')


def test_small_batches_name_the_bad_item():
    q = rng().normal(size=(5, 4))
    R = rot.matrix_from_quaternion(q)
    q[3] = [0.0, float('nan'), 0.0, 1.0]
    with pytest.raises(ValueError, match='^item 3: q_xyzw is not finite'):
        rot.matrix_from_quaternion(q)
    q[3] = 0.0
    with pytest.raises(ValueError, match='^item 3: q_xyzw is zero'):
        rot.matrix_from_quaternion(q)
    R[2, 2] *= -1.0
    with pytest.raises(ValueError, match='^item 2: R'):
        rot.quaternion_from_matrix(R)
    R[2] = np.eye(3) * 1.001
    with pytest.raises(ValueError, match='^item 2: R'):
        rot.quaternion_from_matrix(R)
    with pytest.raises(ValueError, match='^item 2: R'):
        rot.quaternion_from_matrix(R, tolerance=1e-9)
    assert rot.quaternion_from_matrix(R, tolerance=0.01).shape == (5, 4)


# ------------------------------------------------------------------ inputs

def _array_calls():
    generator = rng()
    q = generator.normal(size=(5, 4)) * 3.0
    q[:, 3] = -np.abs(q[:, 3])  # negative w: canonicalization would flip these in place
    q[2, 3] = 0.0
    R = Rotation.from_quat(q).as_matrix()
    noisy = R + 1e-4
    angles = generator.uniform(-3, 3, size=(5, 3))
    angles[1, 1] = math.pi / 2
    vectors = generator.normal(size=(5, 3)) * 2.0
    scalars = generator.uniform(-3, 3, size=5)
    return [
        (rot.matrix_about_x, (scalars,)), (rot.matrix_about_y, (scalars,)),
        (rot.matrix_about_z, (scalars,)), (rot.is_rotation_matrix, (noisy,)),
        (rot.check_rotation_matrix, (R,)), (rot.nearest_rotation_matrix, (noisy,)),
        (rot.quaternion_multiply, (q, q[::-1].copy())), (rot.quaternion_conjugate, (q,)),
        (rot.quaternion_norm, (q,)), (rot.quaternion_inverse, (q,)),
        (rot.quaternion_normalize, (q,)), (rot.quaternion_canonical, (q,)),
        (rot.rotate_vectors, (q, vectors)), (rot.quaternion_angular_distance, (q, q[::-1].copy())),
        (rot.matrix_angular_distance, (R, R[::-1].copy())), (rot.matrix_from_quaternion, (q,)),
        (rot.quaternion_from_matrix, (R,)), (rot.matrix_from_euler, (angles, 'xyz', True)),
        (rot.quaternion_from_euler, (angles, 'ZYZ', True)),
        (rot.euler_from_matrix, (R, 'xyz', True)), (rot.euler_from_quaternion, (q, 'rzyx')),
        (rot.quaternion_from_rpy, (scalars, scalars[::-1].copy(), scalars + 1)),
        (rot.rpy_from_quaternion, (q,)),
        (rot.matrix_from_axis_angle, (vectors, scalars * 50, True)),
        (rot.axis_angle_from_matrix, (R, True)),
        (rot.quaternion_from_axis_angle, (vectors, scalars * 50, True)),
        (rot.axis_angle_from_quaternion, (q, True)),
        (rot.matrix_from_rotation_vector, (vectors,)), (rot.rotation_vector_from_matrix, (R,)),
        (rot.quaternion_from_rotation_vector, (vectors,)),
        (rot.rotation_vector_from_quaternion, (q,)),
        (rot.quaternion_wxyz_from_xyzw, (q,)), (rot.quaternion_xyzw_from_wxyz, (q,)),
    ]


@pytest.mark.parametrize('func, args', _array_calls(),
                         ids=[func.__name__ for func, _ in _array_calls()])
def test_input_unchanged_and_not_aliased(func, args):
    """Regression guard: transforms3d PR #48 and ros/geometry#238 modified inputs in place."""
    assert_input_unchanged_and_not_aliased(func, args)


# ------------------------------------------------------------------ no hidden state

def test_a_matrix_changed_in_place_after_a_valid_call_is_checked_again():
    R = Rotation.from_rotvec([0.1, 0.2, 0.3]).as_matrix()
    np.testing.assert_array_equal(rot.check_rotation_matrix(R), R)
    R[0, 0] += 0.1  # the caller's array now holds no rotation
    with pytest.raises(InputError, match='not orthonormal'):
        rot.check_rotation_matrix(R)
    T = transforms.transform_from(Rotation.from_rotvec([0.3, 0.0, 0.1]).as_matrix(), [1, 2, 3])
    np.testing.assert_array_equal(transforms.apply_transform(T, [0.0, 0.0, 0.0]), [1, 2, 3])
    T[3, 0] = 1.0
    with pytest.raises(InputError, match='bottom row'):
        transforms.apply_transform(T, [0.0, 0.0, 0.0])
    T[3, 0] = 0.0
    T[:3, :3] *= 1.001
    with pytest.raises(InputError, match='not orthonormal'):
        transforms.invert_transform(T)


def test_a_stricter_tolerance_is_checked_again():
    R = Rotation.from_rotvec([0.1, 0.2, 0.3]).as_matrix() * (1.0 + 1e-9)
    rot.quaternion_from_matrix(R)  # valid at the default 1e-6
    with pytest.raises(InputError, match='not orthonormal'):
        rot.quaternion_from_matrix(R, tolerance=1e-12)


def test_errors_name_the_item_of_the_whole_batch_or_none_for_one_item():
    q = np.tile([0.0, 0.0, 0.0, 1.0], (8193, 1))  # two blocks, the second of one item
    q[8192] = 0.0
    with pytest.raises(InputError, match='^item 8192: q_xyzw is zero'):
        rot.matrix_from_quaternion(q)
    with pytest.raises(InputError, match='^item 8192: q2_xyzw is zero'):
        rot.quaternion_angular_distance([0.0, 0.0, 0.0, 1.0], q)
    # A bad single item paired with a batch: its error has no item prefix.
    with pytest.raises(InputError, match='^q1_xyzw is zero'):
        rot.quaternion_angular_distance([0.0, 0.0, 0.0, 0.0], q[:3])
    with pytest.raises(InputError, match='^q_xyzw is zero'):
        transforms.transform_from_quaternion([0.0, 0.0, 0.0, 0.0], np.zeros((3, 3)))
    with pytest.raises(InputError, match=r'^R is a reflection'):
        transforms.transform_from(np.diag([1.0, 1.0, -1.0]), np.zeros((3, 3)))


def _first_item_error(function, batch):
    """Return the message of the first item of batch that function refuses alone, or None."""
    for index, item in enumerate(batch):
        try:
            function(item)
        except InputError as err:
            return f'item {index}: {err}'
    return None


@given(st.lists(st.sampled_from(['good', 'bottom', 'rotation', 'reflection']), min_size=2,
                max_size=6),
       st.sampled_from([0, 3, ar.BLOCK - 2]))
def test_a_batch_error_is_its_first_bad_items_error_alone(kinds, offset):
    """The first bad item wins even when a later item fails an earlier check (bottom row)."""
    T = np.tile(np.eye(4), (offset + len(kinds) + 1, 1, 1))
    for index, kind in enumerate(kinds, start=offset):
        if kind == 'bottom':
            T[index, 3, 0] = 0.5
        elif kind == 'rotation':
            T[index, 0, 0] = 1.1
        elif kind == 'reflection':
            T[index, 2, 2] = -1.0
    expected = _first_item_error(transforms.invert_transform, T)
    if expected is None:
        assert transforms.invert_transform(T).shape == T.shape
        return
    with pytest.raises(InputError) as raised:
        transforms.invert_transform(T)
    assert str(raised.value) == expected


def test_a_later_item_failing_an_earlier_check_does_not_win():
    T = np.tile(np.eye(4), (5, 1, 1))
    T[1, 0, 0] = 1.1  # rotation block: the second check
    T[3, 3, 0] = 0.5  # bottom row: the first check
    with pytest.raises(InputError, match=r'^item 1: T rotation block is not orthonormal'):
        transforms.invert_transform(T)


@given(st.floats(-1e6, 1e6, allow_nan=False))
@example(0.0)
@example(-0.0)
@example(math.pi)
@example(1e-300)
def test_sin_and_cos_of_floats_are_numpys(x):
    """One item's sine and cosine (math's) are numpy's of rows, bit for bit."""
    assert ar.sin(x) == np.sin(np.array([x, 0.5]))[0]
    assert ar.cos(x) == np.cos(np.array([x, 0.5]))[0]
    assert math.copysign(1.0, ar.sin(x)) == math.copysign(1.0, np.sin(np.array([x]))[0])
