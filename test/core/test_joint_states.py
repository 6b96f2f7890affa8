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


"""Tests of pose_tools.core.kinematics.joint_states: merging partial joint states by name."""

import array
import math

import numpy as np
from pose_tools import core
from pose_tools.core import InputError, JointStateMerger
import pytest

NAMES = ('j1', 'j2', 'j3', 'j4')


def test_exported_from_the_core():
    assert core.JointStateMerger is JointStateMerger
    assert core.kinematics.joint_states.JointStateMerger is JointStateMerger


def test_nothing_seen_yet():
    merger = JointStateMerger(NAMES)
    assert merger.joint_names == NAMES
    assert not merger.complete
    assert merger.missing() == list(NAMES)
    assert merger.stale(100.0, 1.0) == []   # a joint never seen is missing, not stale
    assert merger.unknown == []
    np.testing.assert_array_equal(merger.positions, np.zeros(4))


def test_partial_publishers_complete_the_configuration():
    merger = JointStateMerger(NAMES)
    assert merger.update(['j1', 'j2'], [0.1, 0.2], 10.0) is False
    assert merger.missing() == ['j3', 'j4']
    np.testing.assert_array_equal(merger.positions, [0.1, 0.2, 0.0, 0.0])
    assert merger.update(['j3', 'j4'], [0.3, 0.4], 10.5) is True
    assert merger.complete and merger.missing() == []
    np.testing.assert_array_equal(merger.positions, [0.1, 0.2, 0.3, 0.4])
    # A later partial message replaces only the joints it names.
    merger.update(['j2'], [-2.0], 11.0)
    np.testing.assert_array_equal(merger.positions, [0.1, -2.0, 0.3, 0.4])


def test_out_of_order_names_go_to_their_joints():
    merger = JointStateMerger(NAMES)
    merger.update(['j4', 'j2', 'j1', 'j3'], np.array([4.0, 2.0, 1.0, 3.0]), 0.0)
    np.testing.assert_array_equal(merger.positions, [1.0, 2.0, 3.0, 4.0])


def test_unknown_names_are_ignored_and_listed():
    merger = JointStateMerger(NAMES)
    assert merger.update(['gripper', 'j1', 'j2', 'j3', 'j4', 'camera_tilt'],
                         [9.0, 1.0, 2.0, 3.0, 4.0, 8.0], 0.0)
    np.testing.assert_array_equal(merger.positions, [1.0, 2.0, 3.0, 4.0])
    assert merger.unknown == ['camera_tilt', 'gripper']
    assert merger.matched == 4
    with pytest.raises(InputError, match=r'^name: none of the 4 joints') as info:
        merger.update(['gripper', 'lift'], [7.0, 6.0], 1.0)   # only unknown names: refused
    assert info.value.field == 'name' and merger.matched == 0
    assert merger.unknown == ['camera_tilt', 'gripper', 'lift']   # still noted
    np.testing.assert_array_equal(merger.positions, [1.0, 2.0, 3.0, 4.0])
    assert merger.stale(1.5, 1.0) == ['j1', 'j2', 'j3', 'j4']     # not an update of any joint


def test_unknown_names_are_bounded():
    merger = JointStateMerger(NAMES, max_unknown=3)
    merger.update([f'extra{i}' for i in range(10)] + ['j1'], [0.0] * 11, 0.0)
    assert merger.unknown == ['extra0', 'extra1', 'extra2']


def test_stale_after_the_timeout():
    merger = JointStateMerger(NAMES)
    merger.update(['j1', 'j2'], [0.0, 0.0], 10.0)
    merger.update(['j3'], [0.0], 10.8)
    assert merger.stale(11.0, 1.0) == []
    assert merger.stale(11.0 + 1e-9, 1.0) == ['j1', 'j2']      # more than the timeout
    assert merger.stale(12.0, 1.0) == ['j1', 'j2', 'j3']
    merger.update(['j2'], [0.5], 12.0)
    assert merger.stale(12.5, 1.0) == ['j1', 'j3']
    assert merger.stale(12.5, 0.25) == ['j1', 'j2', 'j3']
    assert merger.missing() == ['j4']                          # never seen: not stale


@pytest.mark.parametrize('bad', [math.nan, math.inf, -math.inf])
def test_non_finite_positions_are_rejected_whole(bad):
    merger = JointStateMerger(NAMES)
    merger.update(NAMES, [1.0, 2.0, 3.0, 4.0], 0.0)
    with pytest.raises(InputError, match=r'^position\[1\] \(joint j3\) is not finite') as info:
        merger.update(['j1', 'j3'], [9.0, bad], 5.0)
    assert info.value.field == 'position' and info.value.index is None
    np.testing.assert_array_equal(merger.positions, [1.0, 2.0, 3.0, 4.0])   # j1 unchanged
    assert merger.stale(1.5, 1.0) == list(NAMES)                            # times unchanged


def test_mismatched_lengths_and_no_names():
    merger = JointStateMerger(NAMES)
    with pytest.raises(InputError, match=r'^position: 2 names but 1 positions$') as info:
        merger.update(['j1', 'j2'], [0.0], 0.0)
    assert info.value.field == 'position'
    with pytest.raises(InputError, match=r'^position: 1 names but 2 positions$'):
        merger.update(['j1'], [0.0, 1.0], 0.0)
    with pytest.raises(InputError, match=r'^name is empty') as info:
        merger.update([], [], 0.0)
    assert info.value.field == 'name'
    assert merger.missing() == list(NAMES)


def test_revert_restores_the_positions_of_before_the_last_update():
    merger = JointStateMerger(NAMES)
    merger.update(NAMES, [1.0, 2.0, 3.0, 4.0], 0.0)
    merger.update(['j2'], [1e308], 1.0)
    merger.revert()
    np.testing.assert_array_equal(merger.positions, [1.0, 2.0, 3.0, 4.0])
    assert merger.complete


def test_positions_are_a_copy():
    merger = JointStateMerger(NAMES)
    merger.update(NAMES, [1.0, 2.0, 3.0, 4.0], 0.0)
    merger.positions[:] = 0.0
    np.testing.assert_array_equal(merger.positions, [1.0, 2.0, 3.0, 4.0])


def test_drives_a_chain():
    chain = core.chain_from_preset('ur5e')
    merger = JointStateMerger(chain.joint_names)
    q = np.linspace(-1.0, 1.0, 6)
    merger.update(chain.joint_names[3:], q[3:], 0.0)
    merger.update(chain.joint_names[:3][::-1], q[:3][::-1], 0.0)
    np.testing.assert_array_equal(chain.forward_kinematics(merger.positions),
                                  chain.forward_kinematics(q))


# ------------------------------------------------------------------ one complete joint state

def test_configuration_matches_names_in_any_order_and_lists_the_unknown():
    q, unknown = core.configuration_from_joint_state(
        NAMES, ['j3', 'gripper', 'j1', 'j4', 'j2', 'camera'], [3.0, 9.0, 1.0, 4.0, 2.0, 8.0])
    np.testing.assert_array_equal(q, [1.0, 2.0, 3.0, 4.0])
    assert unknown == ['gripper', 'camera']


def test_configuration_without_names_is_in_the_configured_order():
    q, unknown = core.configuration_from_joint_state(NAMES, [], [0.1, 0.2, 0.3, 0.4])
    np.testing.assert_array_equal(q, [0.1, 0.2, 0.3, 0.4])
    assert unknown == []
    with pytest.raises(InputError, match=r'^position has 3 values; expected 4 \(configured '
                                         r'order: j1, j2, j3, j4\) or give names$') as info:
        core.configuration_from_joint_state(NAMES, [], [0.1, 0.2, 0.3])
    assert info.value.field == 'position'


@pytest.mark.parametrize('names, positions, field, message', [
    (['j1', 'j2', 'j4'], [0.0, 0.0, 0.0], 'name', r'^name: missing joint\(s\) j3$'),
    (['j1', 'j2'], [0.0], 'position', r'^position: 2 names but 1 positions$'),
    (list(NAMES), [0.0, math.nan, 0.0, 0.0], 'position',
     r'^position\[1\] \(joint j2\) is not finite \(nan\)$'),
    (list(NAMES), [0.0, 0.0, 0.0, -math.inf], 'position',
     r'^position\[3\] \(joint j4\) is not finite \(-inf\)$'),
])
def test_an_incomplete_or_bad_joint_state_names_the_field(names, positions, field, message):
    with pytest.raises(InputError, match=message) as info:
        core.configuration_from_joint_state(NAMES, names, positions)
    assert info.value.field == field


@pytest.mark.parametrize('kind', (list, tuple, lambda v: array.array('d', v), np.array))
@pytest.mark.parametrize('values', ([1.0, -2.0, 3.5, 0.25], [1e308, 1e308, -0.0, 5e-324],
                                    [0.0, math.nan, 0.0, 0.0], [0.0, 0.0, math.inf, 0.0],
                                    [1, 2, 3, 4], [0.5, 0.5, 0.5]))
def test_positions_of_any_sequence_give_the_same_answer(kind, values):
    """A message's array('d') and lists take a float path; the answer is numpy's either way."""
    names = ['j4', 'j2', 'j1', 'j3'][:len(values)]
    try:
        expected = np.asarray(values, dtype=np.float64)
        if len(values) != 4 or not np.isfinite(expected).all():
            raise ValueError('rejected')
    except ValueError:
        with pytest.raises(InputError) as mine:
            core.configuration_from_joint_state(NAMES, names, kind(values))
        with pytest.raises(InputError) as theirs:
            core.configuration_from_joint_state(NAMES, names, np.array(values, dtype=float))
        assert str(mine.value) == str(theirs.value)
        return
    q, unknown = core.configuration_from_joint_state(NAMES, names, kind(values))
    assert q.dtype == np.float64 and unknown == []
    assert q.tobytes() == expected[[2, 1, 3, 0]].tobytes()
    merger = JointStateMerger(NAMES)
    merger.update(names, kind(values), 0.0)
    assert merger.positions.tobytes() == q.tobytes()
