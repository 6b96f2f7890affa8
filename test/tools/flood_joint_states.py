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
Publish sensor_msgs/JointState messages as fast as one process can, then exit (a test process).

Usage: flood_joint_states.py TOPIC COUNT FIRST_STAMP NAMES FINAL [--unknown-names] [--rate HZ]
       [--handshake]

NAMES and FINAL are comma-separated joint names and the final positions. Message i (0-based)
has stamp sec FIRST_STAMP + i; messages 0 .. COUNT-2 carry varying positions, the last one
FINAL, so the final state is distinctive. With --unknown-names every message also carries a
joint name never seen before (``extra_<stamp>``). With --rate the messages are paced at HZ
instead of as fast as possible. The publisher is reliable with depth 100.
The process waits for a subscriber; with --handshake it publishes the first message and waits
until it is acknowledged (the subscriber then knows this publisher: before that, messages that
the history of 100 no longer holds when the subscriber matches would be lost unseen, so no
count of lost messages could be exact); it publishes (the rest), waits until the subscriber
acknowledged what the history holds, prints ``flooded COUNT messages in T s`` and exits 0
1 s later; it exits 3 if no subscriber appears within 20 s, 4 if the first message is not
acknowledged within 30 s.

The last second is the one wait on no condition: an acknowledged message is in the
subscriber's queue, not yet taken by its callback, and Fast DDS drops the untaken messages of
a writer that goes away; when the callback has taken them cannot be seen from this process.
"""

import math
import sys
import time

from rclpy.duration import Duration
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState
import tool_node


def main(node):
    topic, count, first = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    names = sys.argv[4].split(',')
    final = [float(v) for v in sys.argv[5].split(',')]
    options = sys.argv[6:]
    unknown = '--unknown-names' in options
    rate = float(options[options.index('--rate') + 1]) if '--rate' in options else None
    handshake = '--handshake' in options
    publisher = node.create_publisher(JointState, topic, QoSProfile(depth=100))
    if not tool_node.wait_for_subscribers(node, publisher):
        return tool_node.NO_SUBSCRIBER
    msg = JointState()
    start = time.monotonic()
    for i in range(count):
        msg.header.stamp.sec = first + i
        positions = final if i == count - 1 else [
            math.sin(0.001 * i + j) for j in range(len(names))]
        if unknown:
            msg.name = names + [f'extra_{first + i}']
            msg.position = positions + [0.0]
        else:
            msg.name = names
            msg.position = positions
        publisher.publish(msg)
        acked = Duration(seconds=tool_node.ACK_TIMEOUT)
        if i == 0 and handshake and not publisher.wait_for_all_acked(acked):
            return tool_node.NOT_ACKNOWLEDGED
        if rate:
            ahead = start + (i + 1) / rate - time.monotonic()
            if ahead > 0:
                time.sleep(ahead)
    elapsed = time.monotonic() - start
    # Stay until the subscriber has what the history still holds (the last message included),
    # then a while longer for its callback to take it (see the module docstring).
    acked = publisher.wait_for_all_acked(Duration(seconds=tool_node.ACK_TIMEOUT))
    print(f'flooded {count} messages in {elapsed:.2f} s ({count / elapsed:.0f} per s)'
          f'{"" if acked else f", NOT all acknowledged within {tool_node.ACK_TIMEOUT} s"}',
          flush=True)
    time.sleep(1.0)
    return 0


if __name__ == '__main__':
    tool_node.run('joint_state_flood', main)
