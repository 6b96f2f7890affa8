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
dh_pose_publisher with ``serialize_outputs`` on (the default) and off: the same messages.

Two nodes of the UR5e preset in namespaces of their own get the same joint states; every
output (end_effector_pose, link_poses, /tf) of the one publishing rewritten bytes must equal
that of the one publishing messages field by field.
"""

import json

from geometry_msgs.msg import PoseArray, PoseStamped
from pose_tools_interfaces.srv import ComputeForwardKinematics
from ros_harness import NodeProcess, running, ScriptProcess
from test_node_dh_pose_publisher import state, UR5E, UR5E_PARAMS
from tf2_msgs.msg import TFMessage


def test_serialized_and_field_by_field_outputs_are_the_same_messages(domain_id, tmp_path):
    nodes = {flag: NodeProcess('dh_pose_publisher', domain_id, namespace=f'/serialize_{flag}',
                               ros_args=UR5E_PARAMS + ['-p', f'serialize_outputs:={flag}'])
             for flag in ('true', 'false')}
    services = [(ComputeForwardKinematics, node.name('compute_fk')) for node in nodes.values()]
    with running(domain_id, nodes, services) as ros:   # the nodes are up
        client = ros.client
        received = {flag: {'pose': [], 'links': [], 'tf': []} for flag in nodes}
        for flag, node in nodes.items():
            got = received[flag]
            client.node.create_subscription(PoseStamped, node.name('end_effector_pose'),
                                            got['pose'].append, 100)
            client.node.create_subscription(PoseArray, node.name('link_poses'),
                                            got['links'].append, 100)
        # /tf is shared: the frames of both nodes are the same, so tell them by the stamps.
        tf = []
        client.node.create_subscription(TFMessage, '/tf', tf.append, 100)
        client.spin_for(1.0)
        positions = [[0.1 * k, -0.5, 0.6, 0.2, 0.3 * k, 0.4] for k in range(5)]
        for flag, node in nodes.items():
            plan = tmp_path / f'{flag}.json'
            second = 0 if flag == 'true' else 1000
            plan.write_text(json.dumps({'messages': [
                state(UR5E, q, (second + k, 7 * k), 0.05) for k, q in enumerate(positions)],
                'linger': 1.0}))
            publisher = ScriptProcess('publish_joint_states.py', domain_id,
                                      [plan, node.name('joint_states')])
            assert publisher.finish() == 0, publisher.log()
        assert client.spin_until(lambda: all(len(received[f]['pose']) >= 5 and
                                             len(received[f]['links']) >= 5
                                             for f in nodes), 10.0)
        assert client.spin_until(lambda: len(tf) >= 10, 5.0)
    for kind in ('pose', 'links'):
        on, off = received['true'][kind][-5:], received['false'][kind][-5:]
        for a, b in zip(on, off):
            assert a.header.stamp.sec + 1000 == b.header.stamp.sec
            b.header.stamp.sec -= 1000
            assert a == b
    by_stamp = {}
    for message in tf:
        stamp = message.transforms[0].header.stamp
        by_stamp[(stamp.sec, stamp.nanosec)] = message
    for k in range(5):
        a, b = by_stamp[(k, 7 * k)], by_stamp[(1000 + k, 7 * k)]
        for t in b.transforms:
            t.header.stamp.sec -= 1000
        assert a == b
