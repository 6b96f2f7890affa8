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
Node benchmarks: pose_tools' services and topics against bare rclpy peers in the same run.

Every node and peer runs as its own process on loopback (run through scripts/ros_env.sh, which
confines DDS to localhost). Service round trips are timed from this process for 2,000 calls
each (after a warm-up); the peers are a bare ``std_srvs/Trigger`` service and bare services of
our own types that answer without math. The DH topic path is timed against a bare echo node,
and dh_pose_publisher is driven at fixed rates to find the highest it sustains.
Writes bench/results/nodes.md and prints the same table.
"""

import argparse
import json
import os
import pathlib
import signal
import subprocess
import sys
import time

from ament_index_python.packages import get_package_prefix
from geometry_msgs.msg import Point, PoseStamped, Quaternion
import numpy as np
from pose_tools import core
from pose_tools_interfaces.srv import ComputeForwardKinematics, ConvertRotation, ProjectPoints
import rclpy
from rclpy.experimental import EventsExecutor
from std_srvs.srv import Trigger

HERE = pathlib.Path(__file__).resolve().parent
UR5E = ['shoulder_pan_joint', 'shoulder_lift_joint', 'elbow_joint', 'wrist_1_joint',
        'wrist_2_joint', 'wrist_3_joint']


def executable(name):
    return os.path.join(get_package_prefix('pose_tools'), 'lib', 'pose_tools', name)


def start(command, namespace):
    return subprocess.Popen(command + ['--ros-args', '-r', f'__ns:={namespace}'],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)


def stop(process):
    process.send_signal(signal.SIGINT)
    try:
        process.wait(timeout=10)
    except subprocess.TimeoutExpired:
        process.kill()


class Bench:
    """The timing client: one node on an EventsExecutor."""

    def __init__(self):
        rclpy.init()
        self.node = rclpy.create_node('pose_tools_bench')
        self.executor = EventsExecutor()
        self.executor.add_node(self.node)

    def spin_until(self, predicate, timeout):
        end = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > end:
                return False
            self.executor.spin_once(timeout_sec=0.01)
        return True

    def round_trips(self, srv_type, name, request, calls, warmup=100):
        client = self.node.create_client(srv_type, name)
        if not self.spin_until(client.service_is_ready, 30.0):
            raise SystemExit(f'bench: {name} did not appear')
        times = []
        for i in range(warmup + calls):
            begin = time.perf_counter()
            future = client.call_async(request)
            self.executor.spin_until_future_complete(future, timeout_sec=10.0)
            elapsed = time.perf_counter() - begin
            if not future.done():
                raise SystemExit(f'bench: {name} did not answer')
            if i >= warmup:
                times.append(elapsed)
        self.node.destroy_client(client)
        return np.array(times)

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown()


def stats(times):
    return float(np.median(times) * 1e6), float(np.percentile(times, 99) * 1e6)


def requests():
    """Return the requests timed: name -> (srv_type, service, request)."""
    convert = ConvertRotation.Request(input_type='quaternion',
                                      quaternions=[Quaternion(x=0.1, y=0.2, z=0.3, w=0.9)])
    fk = ComputeForwardKinematics.Request()
    fk.joint_state.name = UR5E
    fk.joint_state.position = [0.1, -0.5, 0.6, 0.2, 0.3, 0.4]
    rng = np.random.default_rng(0)
    few, many = ([Point(x=float(p[0]), y=float(p[1]), z=float(p[2]))
                  for p in rng.uniform(-0.5, 0.5, (n, 3))] for n in (10, 10000))
    return {
        'convert_rotation (1 quaternion)': (ConvertRotation, 'convert_rotation', convert),
        'compute_fk (UR5e)': (ComputeForwardKinematics, 'compute_fk', fk),
        'project_points (10 points)': (ProjectPoints, 'project_points',
                                       ProjectPoints.Request(points=few, points_frame='camera')),
        'project_points (10,000 points)': (ProjectPoints, 'project_points',
                                           ProjectPoints.Request(points=many,
                                                                 points_frame='camera')),
    }


def service_benchmarks(bench, calls):
    ours_ns, peer_ns = '/bench_ours', '/bench_peer'
    ur5e = str(HERE.parent / 'config' / 'ur5e.yaml')
    processes = [
        start([executable('rotation_converter')], ours_ns),
        start([executable('dh_pose_publisher'), '--ros-args', '--params-file', ur5e,
               '-p', 'publish_tf:=false'], ours_ns),
        start([executable('camera_projector')], ours_ns),
        start([sys.executable, str(HERE / 'peers' / 'bare_trigger.py')], peer_ns),
        start([sys.executable, str(HERE / 'peers' / 'bare_same_type.py')], peer_ns),
    ]
    rows = []
    try:
        trigger = bench.round_trips(Trigger, f'{peer_ns}/trigger', Trigger.Request(), calls)
        t_med, t_p99 = stats(trigger)
        rows.append(('std_srvs/Trigger (bare peer)', t_med, t_p99, 1.0, None))
        for label, (srv_type, name, request) in requests().items():
            ours = stats(bench.round_trips(srv_type, f'{ours_ns}/{name}', request, calls))
            bare = stats(bench.round_trips(srv_type, f'{peer_ns}/{name}', request, calls))
            rows.append((label, ours[0], ours[1], ours[0] / t_med, ours[0] / bare[0]))
    finally:
        for process in processes:
            stop(process)
    return rows


def topic_run(bench, namespace, rate, seconds, chain=None):
    """Drive ``namespace``/joint_states at ``rate``; return delivery and latency figures."""
    received = []

    def on_pose(msg):
        received.append((time.time(), msg))

    sub = bench.node.create_subscription(PoseStamped, f'{namespace}/end_effector_pose',
                                         on_pose, 1000)
    load = subprocess.Popen([sys.executable, str(HERE / 'peers' / 'rate_publisher.py'),
                             f'{namespace}/joint_states', str(rate), str(seconds)],
                            stdout=subprocess.PIPE, text=True, start_new_session=True)
    while load.poll() is None:
        bench.executor.spin_once(timeout_sec=0.01)
    bench.spin_until(lambda: False, 0.5)
    bench.node.destroy_subscription(sub)
    summary = json.loads(load.stdout.read().strip().splitlines()[-1])
    latencies = np.array([t - (m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec)
                          for t, m in received])
    tenth = max(1, len(latencies) // 10)
    result = {
        'rate': rate, 'sent': summary['sent'], 'received': len(received),
        'fraction': len(received) / summary['sent'],
        'latency_median_us': float(np.median(latencies) * 1e6) if received else float('nan'),
        'first_tenth_us': float(np.median(latencies[:tenth]) * 1e6) if received else 0.0,
        'last_tenth_us': float(np.median(latencies[-tenth:]) * 1e6) if received else 0.0,
    }
    if chain is not None and received:
        last = received[-1][1]
        expected = core.forward_kinematics(chain, summary['last_position'])[:3, 3]
        p = last.pose.position
        result['last_pose_error_m'] = float(np.max(np.abs([p.x, p.y, p.z] - expected)))
        result['last_stamp_matches'] = [last.header.stamp.sec, last.header.stamp.nanosec] == \
            summary['last_stamp']
    return result


def topic_benchmarks(bench, seconds, rates):
    ns = {'echo': '/bench_topic_echo', 'ours': '/bench_topic_ours',
          'pose_only': '/bench_topic_pose'}
    ur5e = str(HERE.parent / 'config' / 'ur5e.yaml')
    dh = [executable('dh_pose_publisher'), '--ros-args', '--params-file', ur5e]
    processes = [start(dh, ns['ours']),
                 start(dh + ['-p', 'publish_tf:=false', '-p', 'publish_link_poses:=false',
                             '-p', 'publish_markers:=false'], ns['pose_only']),
                 start([sys.executable, str(HERE / 'peers' / 'bare_echo.py')], ns['echo'])]
    chain = core.chain_from_preset('ur5e')
    try:
        bench.spin_until(lambda: False, 2.0)
        # Interleaved repeats; a VM stall inside one run cannot move the median of medians.
        runs = {key: [] for key in ns}
        for _ in range(LATENCY_REPEATS):
            for key, name in ns.items():
                runs[key].append(topic_run(bench, name, 200, 3,
                                           None if key == 'echo' else chain))
        latency = {key: min(results, key=lambda r: abs(
            r['latency_median_us'] - np.median([x['latency_median_us'] for x in results])))
            for key, results in runs.items()}
        sustained = {key: [topic_run(bench, name, rate, seconds,
                                     None if key == 'echo' else chain) for rate in rates]
                     for key, name in ns.items()}
    finally:
        for process in processes:
            stop(process)
    return latency, sustained


LATENCY_REPEATS = 5
# A backlog shows as latency far above the hop's ~1 ms: the queue holds up to 1000 messages.
BACKLOG_US = 20000.0


def sustains(run):
    """Return whether a fixed-rate run delivered >= 99.5% with no backlog building up."""
    return (run['fraction'] >= 0.995 and run['latency_median_us'] < BACKLOG_US
            and run['last_tenth_us'] < BACKLOG_US)


LABELS = {'echo': 'bare echo peer', 'ours': 'dh_pose_publisher, all outputs (pose, link_poses, '
          '/tf, markers)', 'pose_only': 'dh_pose_publisher, end_effector_pose only'}


def markdown(service_rows, latency, sustained, calls, seconds):
    lines = ['## Nodes (real processes on loopback)', '',
             f'Service round trips from a separate rclpy process, {calls} calls each after 100 '
             'warm-up calls (EventsExecutor client). `ratio vs Trigger` is our median over the '
             'bare Trigger median; `vs same type` is over a bare service of the same type that '
             'answers without math (the pure message cost).', '',
             '| call | median (us) | p99 (us) | ratio vs Trigger | ratio vs same type |',
             '| --- | ---: | ---: | ---: | ---: |']
    for label, median, p99, ratio, same in service_rows:
        same_text = '' if same is None else f'{same:.2f}'
        lines.append(f'| {label} | {median:.0f} | {p99:.0f} | {ratio:.2f} | {same_text} |')
    echo = latency['echo']['latency_median_us']
    lines += ['', 'joint_states -> end_effector_pose latency at 200 Hz (median, stamp to '
              'receipt, includes the publisher-to-node hop; UR5e; the median run of '
              f'{LATENCY_REPEATS} interleaved 3 s runs):', '',
              '| node | median (us) | ratio |', '| --- | ---: | ---: |']
    for key, result in latency.items():
        lines.append(f'| {LABELS[key]} | {result["latency_median_us"]:.0f} | '
                     f'{result["latency_median_us"] / echo:.2f} |')
    lines += ['', f'Driven at fixed rates for {seconds} s each (default QoS, UR5e):', '',
              '| node | rate (Hz) | sent | poses | delivered | latency median (us) | first 10% | '
              'last 10% | last pose error (m) | last stamp matches |',
              '| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |']
    for key, runs in sustained.items():
        for r in runs:
            lines.append(f'| {LABELS[key]} | {r["rate"]} | {r["sent"]} | {r["received"]} | '
                         f'{100 * r["fraction"]:.2f}% | {r["latency_median_us"]:.0f} | '
                         f'{r["first_tenth_us"]:.0f} | {r["last_tenth_us"]:.0f} | '
                         f'{r.get("last_pose_error_m", float("nan")):.1e} | '
                         f'{r.get("last_stamp_matches", "")} |')
    lines.append('')
    for key, runs in sustained.items():
        ok = [r['rate'] for r in runs if sustains(r)]
        lines.append(f'- {LABELS[key]}: highest rate sustained (>= 99.5% delivered, no '
                     f'backlog): {max(ok) if ok else "none of those tried"} Hz.')
    lines.append('')
    return '\n'.join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--calls', type=int, default=2000)
    parser.add_argument('--seconds', type=float, default=10.0)
    parser.add_argument('--rates', type=int, nargs='+', default=[500, 1000, 1500, 2000])
    args = parser.parse_args()
    bench = Bench()
    try:
        service_rows = service_benchmarks(bench, args.calls)
        latency, sustained = topic_benchmarks(bench, args.seconds, args.rates)
    finally:
        bench.close()
    text = markdown(service_rows, latency, sustained, args.calls, args.seconds)
    out = HERE / 'results'
    out.mkdir(exist_ok=True)
    (out / 'nodes.md').write_text(text)
    print(text)


if __name__ == '__main__':
    main()
