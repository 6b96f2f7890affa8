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
Reliability: flood dh_pose_publisher with joint states from a separate publisher process.

Two floods of 20,000 messages each, as fast as one process publishes (reliable, depth 100):
the node must stay alive, its memory (VmRSS) must not grow without bound (a generous bound for
the first flood, next to nothing for the second) and its last pose must be the forward
kinematics of the last (distinctive) joint state. A third flood, paced at 400 Hz so the node
(about 2.5 ms per message with TF and link poses on) takes most messages, adds a never-seen
joint name to each: what the node keeps about unknown names must stay bounded too.
"""

import pathlib

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
import numpy as np
from pose_tools import core
from pose_tools_interfaces.srv import ComputeForwardKinematics
import pytest
from rclpy.qos import QoSProfile
from ros_harness import (NodeProcess, params_file, pose_matrix, report, running, ScriptProcess,
                         UR5E)

FLOOD = 20_000
MB = 1024 * 1024


def rss(pid):
    """Return the resident set size of a process in bytes."""
    for line in pathlib.Path(f'/proc/{pid}/status').read_text().splitlines():
        if line.startswith('VmRSS:'):
            return int(line.split()[1]) * 1024
    raise AssertionError(f'no VmRSS for {pid}')


class Latest:
    """Keep the count and the last few messages of a topic (not all 20,000)."""

    def __init__(self, client, msg_type, topic):
        self.count = 0
        self.last = []
        self._sub = client.node.create_subscription(msg_type, topic, self._on, QoSProfile(
            depth=100))

    def _on(self, msg):
        self.count += 1
        self.last = (self.last + [msg])[-5:]


@pytest.fixture(scope='module')
def ros(domain_id):
    node = NodeProcess('dh_pose_publisher', domain_id, ros_args=params_file('ur5e.yaml'))
    with running(domain_id, {'dh_pose_publisher': node},
                 [(ComputeForwardKinematics, node.name('compute_fk'))],
                 'reliability_flood_client') as ros:
        yield node, ros.client


def flood(ros, poses, count, first, final, unknown=False):
    """Run one flood process; spin meanwhile; return its output once the final pose is in."""
    node, client = ros
    args = [node.name('joint_states'), count, first, ','.join(UR5E),
            ','.join(repr(float(v)) for v in final)]
    if unknown:
        args += ['--unknown-names', '--rate', 400]
    script = ScriptProcess('flood_joint_states.py', client.context.get_domain_id(), args)
    while script.process.poll() is None:
        client.spin_for(0.1)
    code = script.finish()
    output = script.log_path.read_text()
    assert code == 0, output
    last_stamp = first + count - 1

    def final_pose_arrived():
        return any(m.header.stamp.sec == last_stamp for m in poses.last)

    assert client.spin_until(final_pose_arrived, 30.0), (
        f'no pose for the final joint state (stamp {last_stamp}); last poses here: '
        f'{[m.header.stamp.sec for m in poses.last]}; node alive: '
        f'{node.process.poll() is None}; {output}\n{node.log()[-3000:]}')
    client.spin_for(0.5)  # nothing may come after the final pose
    last = poses.last[-1]
    assert last.header.stamp.sec == last_stamp, 'the last pose is not the last joint state'
    expected = core.forward_kinematics(core.chain_from_preset('ur5e'), np.asarray(final))
    np.testing.assert_allclose(pose_matrix(last.pose), expected, atol=1e-9)
    node.assert_alive(' after the flood')
    return output.strip()


def node_status(ros, diagnostics):
    """Return the values of the node's next diagnostics message."""
    node, client = ros
    start = diagnostics.count

    def fresh():
        return diagnostics.count >= start + 1 and any(
            s.name.startswith(node.namespace) for m in diagnostics.last[-1:] for s in m.status)

    assert client.spin_until(fresh, 10.0), 'no diagnostics'
    mine = [s for m in diagnostics.last for s in m.status if s.name.startswith(node.namespace)]
    return {kv.key: kv.value for kv in mine[-1].values}


def test_flood_memory_and_last_pose(ros, capsys):
    node, client = ros
    poses = Latest(client, PoseStamped, node.name('end_effector_pose'))
    diagnostics = Latest(client, DiagnosticArray, '/diagnostics')
    pid = node.process.pid
    floods = [  # (count, first stamp, final configuration, unknown names)
        (1000, 1, [0.1, -0.2, 0.3, -0.4, 0.5, -0.6], False),
        (FLOOD, 10_000, [0.31, -1.12, 1.73, -0.44, 0.95, 2.56], False),
        (FLOOD, 100_000, [-2.1, 0.7, -1.3, 2.2, -0.1, 3.0], False),
        (1000, 200_000, [1.5, -0.5, 2.5, 0.25, -2.75, -1.0], True),
    ]
    memory, outputs, statuses, sent = [], [], [], 0
    failures = 0
    try:
        for count, first, final, unknown in floods:
            outputs.append(flood(ros, poses, count, first, final, unknown))
            sent += count
            memory.append(rss(pid))
            statuses.append(node_status(ros, diagnostics))
        warm, first, second, third = (m / MB for m in memory)
        assert first - warm < 100, f'VmRSS grew {first - warm:.1f} MB in the first flood'
        assert second - first < 10, f'VmRSS grew {second - first:.1f} MB in the second flood'
        assert third - second < 10, f'VmRSS grew {third - second:.1f} MB in the third flood'
        received = [int(status['received']) for status in statuses]
        assert received[-1] <= sent
        taken = received[-1] - received[-2]
        assert taken > 200, f'the node took only {taken} messages of the paced flood'
        unknown = statuses[-1]['unknown_joints'].split(', ')
        assert len(unknown) <= 100, (
            f'the node keeps every unknown joint name: {len(unknown)} names of {taken}')
        node.assert_clean_log()
    except BaseException:
        failures += 1
        raise
    finally:
        last = statuses[-1] if statuses else {}
        report(capsys, f'flooded {sent} joint states into dh_pose_publisher '
                       f'({"; ".join(outputs)}); VmRSS '
                       f'{" -> ".join(f"{m / MB:.1f}" for m in memory)} MB; node received '
                       f'{last.get("received")}, published {last.get("published")}, dropped '
                       f'{last.get("dropped")}; {failures} failures')
