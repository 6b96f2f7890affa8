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
Tests of pose_tools.core.rotations.matrices against hand values, scipy and properties.

Elementary rotations, the rotation check, the nearest rotation.
"""

import math

import numpy as np
from pose_tools.core import rotations as rot
import pytest
from rotation_samples import (
    assert_matrix_equal, assert_so3, DIRECTIONS, rng, sample_matrices,
)
from scipy.spatial.transform import Rotation


# ------------------------------------------------------------------ elementary rotations

def test_elementary_matrices_match_textbook_form():
    """Rz, Ry, Rx as in the notes' equations (2)-(4), checked at 30 degrees."""
    c, s = math.cos(math.pi / 6), 0.5
    assert_matrix_equal(rot.matrix_about_z(math.pi / 6), [[c, -s, 0], [s, c, 0], [0, 0, 1]],
                        atol=1e-15)
    assert_matrix_equal(rot.matrix_about_y(math.pi / 6), [[c, 0, s], [0, 1, 0], [-s, 0, c]],
                        atol=1e-15)
    assert_matrix_equal(rot.matrix_about_x(math.pi / 6), [[1, 0, 0], [0, c, -s], [0, s, c]],
                        atol=1e-15)


@pytest.mark.parametrize('func, letter', [(rot.matrix_about_x, 'x'),
                                          (rot.matrix_about_y, 'y'),
                                          (rot.matrix_about_z, 'z')])
def test_elementary_matrices_match_scipy_in_batches(func, letter):
    angles = rng().uniform(-7, 7, size=20)
    batch = func(angles)
    assert batch.shape == (20, 3, 3)
    assert_matrix_equal(batch, Rotation.from_euler(letter, angles[:, None]).as_matrix(),
                        atol=1e-15)
    assert_matrix_equal(func(angles[3]), batch[3], atol=0)


# ------------------------------------------------------------------ rotation check

def test_is_rotation_matrix():
    good = Rotation.from_quat(rng().normal(size=(4, 4))).as_matrix()
    assert rot.is_rotation_matrix(good[0]) is True
    assert rot.is_rotation_matrix(np.diag([1.0, 1.0, -1.0])) is False
    assert rot.is_rotation_matrix(2 * np.eye(3)) is False
    assert rot.is_rotation_matrix(np.full((3, 3), np.nan)) is False
    batch = good.copy()
    batch[1, 0, 0] += 1e-3
    batch[2] = -batch[2]
    batch[3, 1, 1] = np.inf
    np.testing.assert_array_equal(rot.is_rotation_matrix(batch), [True, False, False, False])


def test_rotation_tolerance_boundary():
    """A matrix is a rotation when max|R^T R - I| <= tolerance (CONVENTIONS)."""
    R = np.eye(3)
    R[0, 0] = 1.0 + 4e-7  # (R^T R - I)[0, 0] = 8e-7 + 1.6e-13
    assert rot.is_rotation_matrix(R) is True
    assert rot.is_rotation_matrix(R, tolerance=5e-7) is False
    rot.check_rotation_matrix(R)
    with pytest.raises(ValueError, match=r'max\|R\^T R - I\| = 8e-07 exceeds the tolerance '
                                         r'5e-07'):
        rot.check_rotation_matrix(R, tolerance=5e-7)
    with pytest.raises(ValueError, match='tolerance'):
        rot.check_rotation_matrix(R, tolerance=-1.0)


def test_check_rotation_matrix_returns_float_copy():
    R = np.eye(3, dtype=int)
    out = rot.check_rotation_matrix(R)
    assert out.dtype == np.float64 and out.shape == (3, 3)
    assert not np.shares_memory(out, R)
    batch = sample_matrices()[:5]
    np.testing.assert_array_equal(rot.check_rotation_matrix(batch), batch)


def test_check_rotation_matrix_messages():
    with pytest.raises(ValueError, match=r'matrix is a reflection.*det = -1'):
        rot.check_rotation_matrix(np.diag([1.0, -1, 1]))
    with pytest.raises(ValueError, match=r'^R is singular.*det = 0'):
        rot.check_rotation_matrix(np.zeros((3, 3)), name='R')
    with pytest.raises(ValueError, match='not orthonormal'):
        rot.check_rotation_matrix(1.1 * np.eye(3))
    with pytest.raises(ValueError, match='not finite'):
        rot.check_rotation_matrix([[1, 0, 0], [0, 1, 0], [0, 0, np.nan]])
    with pytest.raises(ValueError, match=r'expected shape \(3, 3\)'):
        rot.check_rotation_matrix(np.eye(4))
    batch = np.stack([np.eye(3)] * 4)
    batch[2] = np.diag([-1.0, -1, -1])
    with pytest.raises(ValueError, match='^item 2: matrix is a reflection'):
        rot.check_rotation_matrix(batch)


# ------------------------------------------------------------------ nearest rotation

def test_nearest_rotation_matrix_of_noisy_matrix():
    generator = rng()
    R = Rotation.from_quat(generator.normal(size=(50, 4))).as_matrix()
    noisy = R + generator.normal(scale=1e-3, size=R.shape)
    nearest = rot.nearest_rotation_matrix(noisy)
    assert_so3(nearest)
    assert np.abs(nearest - R).max() < 1e-2
    # Frobenius optimality: small rotations of the result are never closer to the input.
    base = np.linalg.norm(noisy - nearest, axis=(1, 2))
    for rotvec in 1e-4 * DIRECTIONS:
        other = nearest @ Rotation.from_rotvec(rotvec).as_matrix()
        assert (np.linalg.norm(noisy - other, axis=(1, 2)) >= base).all()


def test_nearest_rotation_matrix_polar_factor():
    """For M = R P with P symmetric positive definite the nearest rotation is R."""
    R = Rotation.from_rotvec([0.3, -1.2, 2.0]).as_matrix()
    P = np.array([[2.0, 0.3, 0.1], [0.3, 1.5, -0.2], [0.1, -0.2, 0.7]])
    assert_matrix_equal(rot.nearest_rotation_matrix(R @ P), R, atol=1e-14)
    assert_matrix_equal(rot.nearest_rotation_matrix(R), R, atol=1e-15)


def test_nearest_rotation_matrix_rejects_reflections_and_nan():
    with pytest.raises(ValueError, match=r'reflection \(det = -1\)'):
        rot.nearest_rotation_matrix(np.diag([1.0, 1, -1]))
    with pytest.raises(ValueError, match='singular'):
        rot.nearest_rotation_matrix(np.diag([1.0, 1, 0]))
    with pytest.raises(ValueError, match='not finite'):
        rot.nearest_rotation_matrix(np.full((3, 3), np.inf))
    batch = np.stack([np.eye(3)] * 3)
    batch[2, 0, 0] = -1.0
    with pytest.raises(ValueError, match='^item 2: M is a reflection'):
        rot.nearest_rotation_matrix(batch)
    with pytest.raises(ValueError, match=r'reflection \(det = -8e-06\)'):
        rot.nearest_rotation_matrix(np.diag([0.02, 0.02, -0.02]))  # the input's det


def test_nearest_rotation_matrix_of_huge_and_tiny_matrices():
    """Scale does not matter: det M neither overflows nor underflows into 'singular'."""
    R = rot.matrix_about_x(0.3) @ rot.matrix_about_z(1.1)
    noisy = R + 1e-3 * rng().normal(size=(3, 3))
    expected = rot.nearest_rotation_matrix(noisy)
    for scale in (1e200, 1e-200, 1e-300):
        np.testing.assert_allclose(rot.nearest_rotation_matrix(noisy * scale), expected,
                                   atol=1e-15)
    with pytest.raises(ValueError, match='reflection'):
        rot.nearest_rotation_matrix(np.diag([1e200, 1e200, -1e200]))


# ------------------------------------------------------------------ errors

@pytest.mark.parametrize('call, pattern', [
    (lambda: rot.matrix_about_z(np.nan), 'angle is not finite'),
    (lambda: rot.matrix_angular_distance(np.eye(3), 2 * np.eye(3)), 'R2 is not orthonormal'),
    (lambda: rot.matrix_about_x('a'), 'cannot be read as numbers'),
])
def test_invalid_input_raises_value_error(call, pattern):
    with pytest.raises(ValueError, match=pattern):
        call()
