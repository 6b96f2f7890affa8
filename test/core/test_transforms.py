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

"""Tests of pose_tools.core.transforms: 4x4 homogeneous transforms."""

import math

from hypothesis import given
from hypothesis import strategies as st
import numpy as np
from pose_tools.core import transforms as tf
import pytest
from rotation_samples import (
    assert_input_unchanged_and_not_aliased, assert_matrix_equal, assert_quat_equal, assert_so3,
    rng, sample_rotations, SETTINGS,
)
from scipy.spatial.transform import Rotation
from strategies.values import batches, floats, QUATERNION_BATCHES


def random_transforms(count, generator):
    """Return (count, 4, 4) transforms built with scipy (independent of pose_tools)."""
    T = np.zeros((count, 4, 4))
    if count:  # scipy < 1.13 (Ubuntu 24.04: 1.11) holds no zero-length Rotation
        T[:, :3, :3] = Rotation.from_quat(generator.normal(size=(count, 4))).as_matrix()
    T[:, :3, 3] = generator.normal(scale=3.0, size=(count, 3))
    T[:, 3, 3] = 1.0
    return T


TRANSFORM_BATCHES = st.tuples(QUATERNION_BATCHES, batches((3,), floats(-100.0, 100.0))).map(
    lambda pair: _assemble_with_scipy(*pair))


def _assemble_with_scipy(q, t):
    n = min(len(q), len(t))
    T = np.zeros((n, 4, 4))
    T[:, :3, :3] = Rotation.from_quat(q[:n]).as_matrix()
    T[:, :3, 3] = t[:n]
    T[:, 3, 3] = 1.0
    return T


# ------------------------------------------------------------------ reference values

def test_inverse_of_half_turn_about_x_plus_1_in_x():
    """
    (1, 2, 3) through the inverse of '180 deg about x, +1 m in x' is (0, -2, -3).

    Reference: the tf2_geometry_msgs test (ros2/geometry2) uses these numbers.
    """
    T = tf.transform_from_quaternion([1, 0, 0, 0], [1, 0, 0])
    np.testing.assert_allclose(tf.apply_transform(T, [1, 2, 3]), [2, -2, -3], atol=1e-15)
    np.testing.assert_allclose(tf.apply_transform(tf.invert_transform(T), [1, 2, 3]),
                               [0, -2, -3], atol=1e-15)


def test_transform_layout():
    R = Rotation.from_rotvec([0.1, 0.2, 0.3]).as_matrix()
    T = tf.transform_from(R, [4, 5, 6])
    assert T.shape == (4, 4)
    np.testing.assert_array_equal(T[:3, :3], R)
    np.testing.assert_array_equal(T[:3, 3], [4, 5, 6])
    np.testing.assert_array_equal(T[3], [0, 0, 0, 1])


# ------------------------------------------------------------------ construction and split

@SETTINGS
@given(QUATERNION_BATCHES, batches((3,), floats(-100.0, 100.0)))
def test_build_and_split_round_trip_matches_scipy(q, t):
    n = min(len(q), len(t))
    q, t = q[:n], t[:n]
    T = tf.transform_from_quaternion(q, t)
    assert T.shape == (n, 4, 4)
    assert_matrix_equal(T[:, :3, :3], Rotation.from_quat(q).as_matrix(), atol=1e-14)
    np.testing.assert_array_equal(T[:, :3, 3], t)
    np.testing.assert_array_equal(T[:, 3], np.tile([0, 0, 0, 1], (n, 1)))
    R, t_out = tf.rotation_translation_from_transform(T)
    assert_so3(R, atol=1e-14)
    np.testing.assert_array_equal(t_out, t)
    np.testing.assert_array_equal(tf.transform_from(R, t), T)
    q_out, t_out = tf.quaternion_translation_from_transform(T)
    assert_quat_equal(q_out, Rotation.from_quat(q).as_quat(), atol=1e-14)
    assert (q_out[:, 3] >= 0).all()
    np.testing.assert_array_equal(t_out, t)


def test_single_and_broadcast_shapes():
    R = Rotation.from_rotvec([0.5, 0, 0]).as_matrix()
    translations = rng().normal(size=(4, 3))
    T = tf.transform_from(R, translations)
    assert T.shape == (4, 4, 4)
    for index in range(4):
        np.testing.assert_array_equal(T[index], tf.transform_from(R, translations[index]))
    q = Rotation.from_quat(rng().normal(size=(4, 4))).as_quat()
    assert tf.transform_from_quaternion(q, [1, 2, 3]).shape == (4, 4, 4)
    R_out, t_out = tf.rotation_translation_from_transform(T[0])
    assert R_out.shape == (3, 3) and t_out.shape == (3,)
    q_out, t_out = tf.quaternion_translation_from_transform(T[0])
    assert q_out.shape == (4,) and t_out.shape == (3,)


# ------------------------------------------------------------------ inverse

@SETTINGS
@given(TRANSFORM_BATCHES)
def test_invert_transform(T):
    inverse = tf.invert_transform(T)
    identity = np.broadcast_to(np.eye(4), T.shape)
    assert_matrix_equal(inverse @ T, identity, atol=1e-12)
    assert_matrix_equal(T @ inverse, identity, atol=1e-12)
    assert_matrix_equal(inverse, np.linalg.inv(T), atol=1e-11)
    np.testing.assert_array_equal(inverse[:, 3], np.tile([0, 0, 0, 1], (len(T), 1)))
    assert_matrix_equal(tf.invert_transform(inverse), T, atol=1e-12)


def test_inverse_is_not_the_transpose():
    T = tf.transform_from(np.eye(3), [1, 2, 3])
    inverse = tf.invert_transform(T)
    np.testing.assert_array_equal(inverse[:3, 3], [-1, -2, -3])
    assert not np.allclose(inverse, T.T)


# ------------------------------------------------------------------ composition

@SETTINGS
@given(st.integers(0, 9), st.integers(0, 2 ** 32 - 1))
def test_compose_matches_explicit_products_in_both_orders(length, seed):
    chain = random_transforms(length, np.random.default_rng(seed))
    current, fixed = np.eye(4), np.eye(4)
    for A in chain:
        current = current @ A   # post-multiply: A1 A2 ... An
        fixed = A @ fixed       # pre-multiply: An ... A1
    assert_matrix_equal(tf.compose_transforms(chain), current, atol=1e-11)
    assert_matrix_equal(tf.compose_transforms(chain, fixed_frame=True), fixed, atol=1e-11)
    assert_matrix_equal(tf.compose_transforms(list(chain)), current, atol=1e-11)
    if length >= 2:
        assert not np.allclose(current, fixed)


def test_compose_empty_single_and_frames():
    np.testing.assert_array_equal(tf.compose_transforms([]), np.eye(4))
    np.testing.assert_array_equal(tf.compose_transforms(np.zeros((0, 4, 4))), np.eye(4))
    T = random_transforms(1, rng())[0]
    np.testing.assert_array_equal(tf.compose_transforms(T), T)
    np.testing.assert_array_equal(tf.compose_transforms([T], fixed_frame=True), T)
    # T_a_b @ T_b_c == T_a_c: mapping a point through the composition equals mapping twice.
    T_a_b, T_b_c = random_transforms(2, rng())
    p_c = np.array([0.3, -2.0, 5.0])
    np.testing.assert_allclose(
        tf.apply_transform(tf.compose_transforms([T_a_b, T_b_c]), p_c),
        tf.apply_transform(T_a_b, tf.apply_transform(T_b_c, p_c)), atol=1e-12)


@pytest.mark.parametrize('length', (1, 2, 7, 16, 17, 40))
def test_compose_unchecked_gives_the_bits_of_the_checked(length):
    """check=False (transforms valid by construction) skips only the check."""
    generator = rng()
    q = generator.normal(size=(length, 4))
    chain = tf.transform_from_quaternion(q, generator.normal(size=(length, 3)))
    chain[::3] = tf.invert_transform(chain[::3])
    for fixed_frame in (False, True):
        checked = tf.compose_transforms(chain, fixed_frame=fixed_frame)
        unchecked = tf.compose_transforms(chain, fixed_frame=fixed_frame, check=False)
        assert unchecked.tobytes() == checked.tobytes()
    with pytest.raises(ValueError, match='shape'):
        tf.compose_transforms(np.zeros((2, 3, 3)), check=False)


@pytest.mark.parametrize('length', (1, 5, 16, 17))
def test_transform_from_quaternion_reads_lists_of_float_tuples(length):
    """Lists of float tuples (as messages are read) give the bits of arrays, and its errors."""
    generator = rng()
    q, t = generator.normal(size=(length, 4)), generator.normal(size=(length, 3))
    q[0] *= 1e-200  # rescaled by the batch path
    as_lists = ([tuple(v) for v in q.tolist()], [tuple(v) for v in t.tolist()])
    assert tf.transform_from_quaternion(*as_lists).tobytes() == \
        tf.transform_from_quaternion(q, t).tobytes()
    for spoil, name in ((lambda: q.__setitem__(length - 1, 0.0), 'q_xyzw'),
                        (lambda: t.__setitem__((length - 1, 1), math.inf), 't')):
        spoil()
        with pytest.raises(ValueError) as expected:
            tf.transform_from_quaternion(q, t)
        with pytest.raises(ValueError) as got:
            tf.transform_from_quaternion([tuple(v) for v in q.tolist()],
                                         [tuple(v) for v in t.tolist()])
        assert str(got.value) == str(expected.value) and got.value.field == name
        q, t = generator.normal(size=(length, 4)), generator.normal(size=(length, 3))


def test_compose_current_frame_example():
    """Translate 1 along x, then turn 90 deg about the new z, then translate 1 along new x."""
    move = tf.transform_from(np.eye(3), [1, 0, 0])
    turn = tf.transform_from(Rotation.from_rotvec([0, 0, math.pi / 2]).as_matrix(), [0, 0, 0])
    T = tf.compose_transforms([move, turn, move])
    np.testing.assert_allclose(T[:3, 3], [1, 1, 0], atol=1e-15)
    T = tf.compose_transforms([move, turn, move], fixed_frame=True)
    np.testing.assert_allclose(T[:3, 3], [1, 1, 0], atol=1e-15)
    T = tf.compose_transforms([turn, move], fixed_frame=True)  # turn, then the fixed x move
    np.testing.assert_allclose(T[:3, 3], [1, 0, 0], atol=1e-15)
    T = tf.compose_transforms([turn, move])  # move along the turned x, i.e. the fixed y
    np.testing.assert_allclose(T[:3, 3], [0, 1, 0], atol=1e-15)


# ------------------------------------------------------------------ applying

@SETTINGS
@given(TRANSFORM_BATCHES, st.integers(1, 6))
def test_apply_transform_matches_homogeneous_product(T, n_points):
    generator = np.random.default_rng(len(T) * 7 + n_points)
    points = generator.normal(scale=10.0, size=(n_points, 3))
    homogeneous = np.column_stack([points, np.ones(n_points)])
    # One transform, N points.
    np.testing.assert_allclose(tf.apply_transform(T[0], points),
                               (homogeneous @ T[0].T)[:, :3], atol=1e-12)
    # N transforms, one point each; N transforms, one shared point.
    many = generator.normal(size=(len(T), 3))
    expected = np.einsum('nij,nj->ni', T, np.column_stack([many, np.ones(len(T))]))[:, :3]
    np.testing.assert_allclose(tf.apply_transform(T, many), expected, atol=1e-12)
    np.testing.assert_allclose(tf.apply_transform(T, points[0]),
                               (T @ homogeneous[0])[:, :3], atol=1e-12)
    assert tf.apply_transform(T[0], points[0]).shape == (3,)


# ------------------------------------------------------------------ validation

def test_check_transform_accepts_and_copies():
    T = random_transforms(3, rng())
    out = tf.check_transform(T)
    np.testing.assert_array_equal(out, T)
    assert not np.shares_memory(out, T)
    assert tf.check_transform(np.eye(4, dtype=int)).dtype == np.float64


def test_bottom_row_must_be_0001():
    T = np.eye(4)
    T[3, 0] = 0.5
    with pytest.raises(ValueError, match=r'bottom row must be \[0, 0, 0, 1\].*\[0.5, 0, 0, 1\]'):
        tf.check_transform(T)
    T = np.eye(4)
    T[3, 3] = 2.0
    for func in (tf.check_transform, tf.invert_transform, tf.rotation_translation_from_transform,
                 tf.quaternion_translation_from_transform, tf.orthonormalize_transform):
        with pytest.raises(ValueError, match='bottom row'):
            func(T)
    with pytest.raises(ValueError, match='bottom row'):
        tf.apply_transform(T, [1, 2, 3])
    with pytest.raises(ValueError, match='bottom row'):
        tf.compose_transforms([np.eye(4), T])
    T[3, 3] = 1.0 + 1e-9
    tf.check_transform(T)  # within the tolerance


def test_rotation_block_is_validated():
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, 1.0, -1.0])
    with pytest.raises(ValueError, match='T rotation block is a reflection'):
        tf.check_transform(T)
    T[:3, :3] = 1.01 * np.eye(3)
    with pytest.raises(ValueError, match=r'T rotation block is not orthonormal.*tolerance 1e-06'):
        tf.invert_transform(T)
    with pytest.raises(ValueError, match='R is a reflection'):
        tf.transform_from(np.diag([-1.0, 1, 1]), [0, 0, 0])
    with pytest.raises(ValueError, match='q_xyzw is zero'):
        tf.transform_from_quaternion([0, 0, 0, 0], [0, 0, 0])


def test_batch_errors_name_the_item():
    T = random_transforms(4, rng())
    T[2, 3, 1] = 1.0
    with pytest.raises(ValueError, match='^item 2: T bottom row'):
        tf.invert_transform(T)
    T[2, 3, 1] = 0.0
    T[2, 0, 0] += 0.1
    with pytest.raises(ValueError, match='^item 2: transforms rotation block is not orth'):
        tf.compose_transforms(T)
    T[2, 0, 0] = np.nan
    with pytest.raises(ValueError, match='^item 2: T is not finite'):
        tf.apply_transform(T, [0, 0, 0])
    points = np.zeros((4, 3))
    points[2, 1] = np.inf
    with pytest.raises(ValueError, match='^item 2: points is not finite'):
        tf.apply_transform(np.eye(4), points)


@pytest.mark.parametrize('call, pattern', [
    (lambda: tf.check_transform(np.eye(3)), r'expected shape \(4, 4\)'),
    (lambda: tf.apply_transform(np.eye(4), [1, 2]), 'points: expected shape'),
    (lambda: tf.apply_transform(np.tile(np.eye(4), (2, 1, 1)), np.zeros((3, 3))),
     'batch lengths do not match'),
    (lambda: tf.transform_from(np.eye(3), [1, 2, np.nan]), 't is not finite'),
    (lambda: tf.transform_from(np.eye(3), [1, 2]), 't: expected shape'),
    (lambda: tf.compose_transforms([np.eye(4), np.eye(3)]), 'cannot be read as numbers'),
    (lambda: tf.compose_transforms(np.eye(3)), r'expected shape \(4, 4\)'),
])
def test_invalid_input_raises_value_error(call, pattern):
    with pytest.raises(ValueError, match=pattern):
        call()


# ------------------------------------------------------------------ orthonormalization

def test_noisy_transform_is_orthonormalized():
    generator = rng()
    T = random_transforms(20, generator)
    noisy = T.copy()
    noisy[:, :3, :3] += generator.normal(scale=1e-4, size=(20, 3, 3))
    with pytest.raises(ValueError, match='not orthonormal'):
        tf.check_transform(noisy)
    fixed = tf.orthonormalize_transform(noisy)
    tf.check_transform(fixed, tolerance=1e-12)
    assert_so3(fixed[:, :3, :3], atol=1e-14)
    np.testing.assert_array_equal(fixed[:, :3, 3], T[:, :3, 3])
    np.testing.assert_array_equal(fixed[:, 3], np.tile([0, 0, 0, 1], (20, 1)))
    assert np.abs(fixed - T).max() < 1e-3
    # The SVD projection is the polar factor: R P with P symmetric positive definite -> R.
    P = np.diag([1.2, 0.9, 1.05])
    stretched = T[0].copy()
    stretched[:3, :3] = T[0, :3, :3] @ P
    assert_matrix_equal(tf.orthonormalize_transform(stretched), T[0], atol=1e-14)


def test_orthonormalize_rejects_reflection_block():
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match=r'T rotation block is a reflection \(det = -1\)'):
        tf.orthonormalize_transform(T)


# ------------------------------------------------------------------ inputs

def _array_calls():
    generator = rng()
    T = random_transforms(5, generator)
    noisy = T + np.pad(np.full((5, 3, 3), 1e-4), ((0, 0), (0, 1), (0, 1)))
    q = -3.0 * sample_rotations()[1:6].as_quat()  # non-unit, some w < 0
    points = generator.normal(size=(5, 3))
    return [
        (tf.transform_from, (T[:, :3, :3].copy(), points)),
        (tf.transform_from_quaternion, (q, points)),
        (tf.rotation_translation_from_transform, (T,)),
        (tf.quaternion_translation_from_transform, (T,)),
        (tf.check_transform, (T,)),
        (tf.orthonormalize_transform, (noisy,)),
        (tf.invert_transform, (T,)),
        (tf.compose_transforms, (T,)),
        (tf.compose_transforms, (T[:1],)),
        (tf.apply_transform, (T, points)),
        (tf.apply_transform, (T[0], points)),
    ]


@pytest.mark.parametrize('func, args', _array_calls(),
                         ids=[func.__name__ for func, _ in _array_calls()])
def test_input_unchanged_and_not_aliased(func, args):
    assert_input_unchanged_and_not_aliased(func, args)


def test_empty_batches():
    empty = np.zeros((0, 4, 4))
    assert tf.invert_transform(empty).shape == (0, 4, 4)
    assert tf.apply_transform(empty, np.zeros((0, 3))).shape == (0, 3)
    assert tf.transform_from(np.zeros((0, 3, 3)), np.zeros((0, 3))).shape == (0, 4, 4)
    assert tf.quaternion_translation_from_transform(empty)[0].shape == (0, 4)
