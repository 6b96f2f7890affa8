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
Every representation in one call (``representations``) gives the bits of the four functions.

One item and batches must equal, bit for bit, ``quaternion_from_matrix`` followed by
``euler_from_quaternion``, ``axis_angle_from_quaternion`` and
``rotation_vector_from_quaternion`` of its quaternion (matrices), or every conversion of the
given quaternion itself (quaternions), including half turns, tiny angles, gimbal lock and
rescaled quaternions.
"""

import math

import numpy as np
from pose_tools import core
import pytest
from scipy.spatial.transform import Rotation

SEQUENCES = ('xyz', 'ZYX', 'rzxz', 'yxy', 'sxzy')
SIZES = (1, 2, 10, 17, 40)


def quaternions(count, seed):
    """Return an (N, 4) batch, not unit, with half turns, the identity and tiny angles."""
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(count, 4)) * rng.uniform(0.5, 2.0, size=(count, 1))
    specials = [(0.0, 0.0, 0.0, 1.0), (1.0, 0.0, 0.0, 0.0), (0.0, -1.0, 0.0, 0.0),
                (0.0, 0.0, 0.0, -3.0), (1e-9, 0.0, 0.0, 1.0), (0.5, 0.5, 0.5, 0.5),
                (0.0, math.sqrt(0.5), 0.0, math.sqrt(0.5)), (-0.0, 0.0, -0.0, 1.0)]
    for index in range(0, count, 3):
        q[index] = specials[(index // 3) % len(specials)]
    return q


def reference(R, seq, degrees):
    """Return the four functions' answer, as representations_from_matrix gives it."""
    q = core.quaternion_from_matrix(R)
    angles, alternative, lock = core.euler_from_quaternion(q, seq, degrees)
    axes, axis_angles = core.axis_angle_from_quaternion(q, degrees)
    return (np.array(R, dtype=np.float64), q, angles, alternative, lock, axes, axis_angles,
            core.rotation_vector_from_quaternion(q))


def reference_of_quaternions(q, seq, degrees):
    """Return the conversions of the quaternions themselves (representations_from_quaternion)."""
    angles, alternative, lock = core.euler_from_quaternion(q, seq, degrees)
    axes, axis_angles = core.axis_angle_from_quaternion(q, degrees)
    unit = core.quaternion_canonical(core.quaternion_normalize(q))
    return (core.matrix_from_quaternion(q), unit, angles, alternative, lock, axes, axis_angles,
            core.rotation_vector_from_quaternion(q))


def assert_same_bits(got, expected):
    assert len(got) == len(expected)
    for name, mine, theirs in zip(core.Representations._fields, got, expected):
        mine, theirs = np.asarray(mine), np.asarray(theirs)
        assert (mine.dtype, mine.shape) == (theirs.dtype, theirs.shape), name
        assert mine.tobytes() == theirs.tobytes(), f'{name}: {mine!r} != {theirs!r}'


@pytest.mark.parametrize('count', SIZES)
@pytest.mark.parametrize('seq', SEQUENCES)
@pytest.mark.parametrize('degrees', (False, True))
def test_matrices_give_the_bits_of_the_four_conversions(count, seq, degrees):
    R = Rotation.from_quat(quaternions(count, count)).as_matrix()
    assert_same_bits(core.representations_from_matrix(R, seq, degrees), reference(R, seq, degrees))
    assert_same_bits(core.representations_from_matrix(R[0], seq, degrees),
                     reference(R[0], seq, degrees))


@pytest.mark.parametrize('count', SIZES)
@pytest.mark.parametrize('seq', ('xyz', 'rzyz'))
@pytest.mark.parametrize('degrees', (False, True))
@pytest.mark.parametrize('rescaled', (False, True))
def test_quaternions_give_the_conversions_of_themselves(count, seq, degrees, rescaled):
    q = quaternions(count, 7 * count)
    if rescaled:
        q[count // 2] *= 1e-200  # rescaled before use
    expected = reference_of_quaternions(q, seq, degrees)
    assert_same_bits(core.representations_from_quaternion(q, seq, degrees), expected)
    # A list of float tuples (as the node reads messages) gives the same bits.
    as_tuples = [tuple(item) for item in q.tolist()]
    assert_same_bits(core.representations_from_quaternion(as_tuples, seq, degrees), expected)
    for index in {0, count - 1}:
        for given in (q[index], tuple(q[index].tolist())):
            assert_same_bits(core.representations_from_quaternion(given, seq, degrees),
                             reference_of_quaternions(q[index], seq, degrees))


def test_quaternions_come_back_canonical_unit_and_equal_to_their_matrices_within_rounding():
    q = quaternions(40, 2)
    unit = q / np.linalg.norm(q, axis=1)[:, None]
    first = [next((value for value in item if value != 0.0), 0.0) for item in unit.tolist()]
    flip = (unit[:, 3] < 0.0) | ((unit[:, 3] == 0.0) & (np.array(first) < 0.0))
    expected = unit * np.where(flip, -1.0, 1.0)[:, None]
    for count in (1, 10, 40):
        result = core.representations_from_quaternion(q[:count], 'ZYX')
        np.testing.assert_allclose(result.q_xyzw, expected[:count], rtol=0.0, atol=4e-16)
        np.testing.assert_allclose(result.q_xyzw, core.quaternion_from_matrix(result.matrices),
                                   rtol=0.0, atol=1e-15)


def test_gimbal_lock_items_of_a_batch():
    angles = np.array([[0.3, math.pi / 2, 0.2], [0.1, 0.2, 0.3], [0.4, -math.pi / 2, -0.2]])
    q = core.quaternion_from_euler(angles, 'xyz')
    result = core.representations_from_quaternion(q, 'xyz')
    assert result.gimbal_lock.tolist() == [True, False, True]
    assert result.euler_angles[0, 2] == 0.0 and result.euler_angles[2, 2] == 0.0
    assert_same_bits(result, reference_of_quaternions(q, 'xyz', False))
    R = core.matrix_from_quaternion(q)
    assert_same_bits(core.representations_from_matrix(R, 'xyz'), reference(R, 'xyz', False))


@pytest.mark.parametrize('count', (3, 20))
def test_errors_name_the_field_and_item(count):
    q = quaternions(count, 3)
    q[2] = 0.0
    with pytest.raises(core.InputError) as info:
        core.matrix_from_quaternion(q)
    for given in (q, [tuple(item) for item in q.tolist()]):
        with pytest.raises(core.InputError) as mine:
            core.representations_from_quaternion(given, 'xyz')
        assert str(mine.value) == str(info.value)
        assert (mine.value.field, mine.value.index) == ('q_xyzw', 2)
    R = Rotation.from_quat(quaternions(count, 4)).as_matrix()
    R[1] *= 1.01
    with pytest.raises(core.InputError) as info:
        core.quaternion_from_matrix(R)
    with pytest.raises(core.InputError) as mine:
        core.representations_from_matrix(R, 'xyz')
    assert str(mine.value) == str(info.value) and mine.value.field == 'R'
    with pytest.raises(core.InputError) as mine:
        core.representations_from_quaternion(quaternions(2, 5), 'xxy')
    assert mine.value.field == 'seq'


def test_empty_batches_and_fresh_outputs():
    for result in (core.representations_from_quaternion(np.empty((0, 4)), 'xyz'),
                   core.representations_from_matrix(np.empty((0, 3, 3)), 'ZYZ')):
        assert [len(part) for part in result] == [0] * len(result)
    q = quaternions(5, 9)
    before = q.copy()
    result = core.representations_from_quaternion(q, 'xyz')
    np.testing.assert_array_equal(q, before)
    for part in result:
        assert part.flags.writeable and not np.shares_memory(part, q)


@pytest.mark.parametrize('degrees', (False, True))
def test_one_item_gives_arrays_and_a_flag(degrees):
    q = quaternions(3, 13)
    R = core.matrix_from_quaternion(q)
    shapes = ((3, 3), (4,), (3,), (3,), (), (3,), (), (3,))
    for function, batch in ((core.representations_from_quaternion, q),
                            (core.representations_from_matrix, R)):
        whole = function(batch, 'ZXZ', degrees)
        one = function(batch[1], 'ZXZ', degrees)
        for name, part, row, shape in zip(core.Representations._fields, one, whole, shapes):
            assert np.shape(part) == shape and np.shape(row) == (3,) + shape, name
            if name == 'gimbal_lock':
                assert type(part) is bool and row.dtype == bool
            else:
                assert isinstance(part, (np.ndarray, np.float64)), name
                assert part.dtype == np.float64 and row.dtype == np.float64, name
        assert_same_bits(tuple(part[1] for part in whole), one)
