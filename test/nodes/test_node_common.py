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
The shared node pieces on a real rclpy node: guards, the resilient spin, limits, frame names.

No ROS piece is mocked: the node, its timers and the messages are rclpy's own, in a context
of this test module's domain (nothing is published across processes here).
"""

import os
import subprocess
import sys
import textwrap
import threading
import time

from pose_tools.core import InputError
from pose_tools.nodes.health import Health
from pose_tools.nodes.limits import (check_distinct_frames, check_frame_name, declare_limits,
                                     limit_values, SizeCheck)
from pose_tools.nodes.running import CLEANUP_SECONDS, spin
from pose_tools.nodes.sequence_gaps import SequenceGaps
from pose_tools.nodes.text import brief, brief_list
from pose_tools_interfaces.srv import ComputeForwardKinematics, ConvertRotation, ProjectPoints
import pytest
import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.parameter import Parameter
from sensor_msgs.msg import CameraInfo, JointState


@pytest.fixture
def node(domain_id):
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id)
    node = rclpy.create_node('common_test', context=context)
    yield node
    node.destroy_node()
    rclpy.try_shutdown(context=context)


def test_guard_counts_logs_once_and_returns_the_fallback(node):
    health = Health(node)

    def broken(value):
        raise ZeroDivisionError(f'bad {value}')

    guarded = health.guard('joint_states', broken, fallback=lambda err: f'fell back: {err}')
    assert guarded(1) == 'fell back: bad 1'
    assert guarded(2) == 'fell back: bad 2'
    assert health.counts['callback_failures'] == 2
    assert health.last['callback_failures'].startswith(
        'joint_states: ZeroDivisionError: bad 2 at test_node_common.py:')
    status = health.status('joint states', 'ok')
    assert status.level == status.ERROR and status.message == 'callbacks failed'
    values = {kv.key: kv.value for kv in status.values}
    assert values['callback_failures'] == '2'


def test_guard_keeps_the_signature_rclpy_reads(node):
    """The guard keeps the two parameters rclpy needs to see to pass the message info."""
    health = Health(node)
    seen = []
    sub = node.create_subscription(JointState, 'x', health.guard(
        'x', lambda msg, info: seen.append(info)), 10)
    assert sub._callback_type == sub.CallbackType.WithMessageInfo


def test_spin_goes_on_after_a_callback_raises(node):
    """An exception out of an (unguarded) callback must not end the spin of the process."""
    changed = threading.Condition()
    ticks, failures = [], []

    def failing():
        with changed:
            failures.append(1)
            changed.notify_all()
        raise RuntimeError('a bug')

    def tick():
        with changed:
            ticks.append(1)
            changed.notify_all()

    def reached(tick_count, failure_count):
        """Wait (30 s at most) until both counts are reached; return whether they were."""
        with changed:
            return changed.wait_for(lambda: len(ticks) >= tick_count and
                                    len(failures) >= failure_count, timeout=30.0)

    node.create_timer(0.01, failing)
    node.create_timer(0.01, tick)
    executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    ended = []

    def run():
        try:
            spin(executor, [node])
        except ExternalShutdownException:   # how run_nodes learns of the shutdown
            pass
        ended.append(True)

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    assert reached(10, 10), (len(ticks), len(failures))
    assert thread.is_alive()
    with changed:
        count, failed = len(ticks), len(failures)
    assert reached(count + 10, failed + 10), (count, failed, len(ticks), len(failures))
    assert thread.is_alive() and not ended
    rclpy.try_shutdown(context=node.context)
    thread.join(5.0)
    assert not thread.is_alive() and ended
    executor.shutdown()


# A node whose destroy_node hangs (as a DDS teardown stuck in C++ would), in a process that
# runs it by run_node and shuts rclpy down from a timer once spinning.
_STUCK_TEARDOWN = textwrap.dedent("""
    import time
    from pose_tools.nodes.running import run_node
    import rclpy
    from rclpy.node import Node

    class Stuck(Node):
        def __init__(self):
            super().__init__('stuck_teardown', namespace='/stuck_teardown_test')
            self.create_timer(0.1, rclpy.try_shutdown)

        def destroy_node(self):
            time.sleep(60.0)

    run_node(Stuck)
""")


def test_a_teardown_that_hangs_prints_the_stacks_and_exits(domain_id):
    """A stuck clean-up ends the process within CLEANUP_SECONDS, status 1, its stack printed."""
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id))
    start = time.monotonic()
    done = subprocess.run([sys.executable, '-c', _STUCK_TEARDOWN], env=env, timeout=40.0,
                          capture_output=True, text=True)
    elapsed = time.monotonic() - start
    assert done.returncode == 1, (done.returncode, done.stderr[-2000:])
    assert 'Timeout (0:00:03)!' in done.stderr, done.stderr[-2000:]
    assert 'in destroy_node' in done.stderr and 'in clean_up' in done.stderr, done.stderr
    # Not the 60 s of the sleep: the process start (rclpy re-executes Python) plus the limit.
    assert CLEANUP_SECONDS <= elapsed < CLEANUP_SECONDS + 25.0, elapsed


def test_limit_values_follow_accepted_updates_only(node):
    """limit_values keeps the last good limits: an accepted update, never a refused one."""
    declare_limits(node, 1234)
    assert limit_values(node) == (1234, 256)
    assert node.set_parameters([Parameter('max_items', value=5)])[0].successful
    assert limit_values(node) == (5, 256)
    refused = node.set_parameters([Parameter('max_items', value=0),
                                   Parameter('max_string_length', value=7)])
    assert not refused[0].successful and refused[1].successful
    assert limit_values(node) == (5, 7)
    assert node.get_parameter('max_items').value == 5


def test_size_check_names_the_field_the_limit_and_the_parameter():
    check = SizeCheck(ComputeForwardKinematics.Request)
    request = ComputeForwardKinematics.Request(joint_state=JointState(
        name=['a', 'b' * 300], position=[0.0, 0.0]))
    with pytest.raises(InputError) as info:
        check.check(request, 10, 256)
    assert str(info.value) == ('joint_state.name[1]: 300 characters exceed the limit of 256 '
                               '(parameter max_string_length raises it)')
    request.joint_state.name = ['a'] * 11
    with pytest.raises(InputError, match=r'^joint_state.name: 11 items exceed the limit of 10 '
                                         r'items \(parameter max_items raises it\)$'):
        check.check(request, 10, 256)
    request.joint_state.name = ['a'] * 10
    request.joint_state.position = [0.0] * 10
    check.check(request, 10, 256)


def test_size_check_counts_items_of_flat_arrays_by_their_width():
    check = SizeCheck(ConvertRotation.Request, {'matrices': 9})
    check.check(ConvertRotation.Request(matrices=[0.0] * 90), 10, 256)
    with pytest.raises(InputError, match=r'^matrices: 99 values \(11 items of 9\) exceed the '
                                         r'limit of 10 items'):
        check.check(ConvertRotation.Request(matrices=[0.0] * 99), 10, 256)


def test_size_check_reaches_nested_messages():
    check = SizeCheck(ProjectPoints.Request)
    request = ProjectPoints.Request(camera_info=CameraInfo(distortion_model='x' * 257))
    with pytest.raises(InputError, match=r'^camera_info.distortion_model: 257 characters'):
        check.check(request, 10, 256)
    request = ProjectPoints.Request()
    request.camera_info.header.frame_id = 'f' * 300
    with pytest.raises(InputError, match=r'^camera_info.header.frame_id: 300 characters'):
        check.check(request, 10, 256)
    with pytest.raises(InputError, match=r'^camera_info.d: 11 items'):
        check.check(ProjectPoints.Request(camera_info=CameraInfo(d=[0.0] * 11)), 10, 256)


@pytest.mark.parametrize('name, needle', [
    ('', 'must not be empty'),
    ('base link', 'contains whitespace'),
    ('base\tlink', 'contains whitespace'),
    ('/base_link', 'starts with "/"'),
    ('b' * 257, '257 characters; a frame name has at most 256'),
])
def test_bad_frame_names(name, needle):
    with pytest.raises(InputError) as info:
        check_frame_name(name, 'base_frame')
    assert info.value.field == 'base_frame' and needle in str(info.value)


def test_good_frame_names_and_distinct_frames():
    for name in ('base_link', 'b' * 256, 'robot/tool0', 'dh_link1'):
        check_frame_name(name, 'base_frame')
    check_distinct_frames([('world_frame', 'map'), ('camera_frame', 'camera')])
    with pytest.raises(InputError, match=r"^camera_frame: 'map' is also world_frame"):
        check_distinct_frames([('world_frame', 'map'), ('camera_frame', 'map')])


def test_sequence_gaps_count_what_one_publisher_lost():
    gaps = SequenceGaps(lambda: 1)
    for number in (1, 2, 3, 7, 8, 20):
        gaps.update({'publication_sequence_number': number})
    assert gaps.lost == 3 + 11
    gaps.update({'publication_sequence_number': 1})   # a new publisher replaced the old one
    gaps.update({'publication_sequence_number': 2})
    assert gaps.lost == 14
    gaps.update(None)                                 # no message info: nothing to count
    assert gaps.lost == 14


def test_sequence_gaps_follow_two_publishers_apart():
    gaps = SequenceGaps(lambda: 2)
    for a, b in zip(range(100, 110), range(5, 15)):
        gaps.update({'publication_sequence_number': a})
        gaps.update({'publication_sequence_number': b})
    assert gaps.lost == 0
    gaps.update({'publication_sequence_number': 115})  # 110 ... 114 lost
    assert gaps.lost == 5


def test_brief_texts():
    assert brief('x' * 10, 20) == 'x' * 10
    assert brief('x' * 400) == 'x' * 260 + '... (140 more characters)'
    for length in (301, 10**6):
        assert len(brief('x' * length)) <= 300
        assert len(brief('x' * length, 1000)) <= 1000
    assert brief_list(['a', 'b']) == 'a, b'
    text = brief_list([f'name{i}' for i in range(1000)], limit=50)
    assert len(text) < 80 and text.endswith('more)')
    assert len(brief_list(['n' * 10**6])) < 100
