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
confines DDS to localhost). Service round trips are timed from this process: every service
at 1 and 10 items, 2,000 calls each (after a warm-up), interleaved in chunks with a bare
``std_srvs/Trigger`` service and a bare service of our own type that answers without math,
with the CPU time each server process spends per call. The DH topic path is timed against a
bare echo node, and dh_pose_publisher is driven at fixed rates to find the highest it
sustains, on the UR5e DH preset and on a 7-joint URDF arm (the Panda, every output on). The
service scaling section times one request of N items (1 to 100,000) against the same-type
peer.
Every process of the run (this client, our nodes, the peers) uses pose_tools' Fast DDS profile
(config/fastdds.xml: a 16 MiB shared-memory segment, see pose_tools/nodes/dds_profile.py), as
the README recommends for large messages; the cloud section is also run (in child runs) with
the profile in the node only and with Fast DDS' defaults in every process, and shows all three.
Writes bench/results/nodes.md and bench/service_scaling.png (or into --out) and prints the
tables; ``--quick`` runs tiny sizes so a test can check the code (its numbers mean nothing).
"""

import argparse
import json
import math
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

from ament_index_python.packages import get_package_prefix
from geometry_msgs.msg import Point, PoseStamped, Quaternion, Transform, Vector3
import numpy as np
from pose_tools import core
from pose_tools.nodes import dds_profile
from pose_tools_interfaces.srv import (BackprojectPixels, ComposeTransforms,
                                       ComputeForwardKinematics, ConvertRotation, GetCameraModel,
                                       ProjectPoints)
import rclpy
from rclpy.experimental import EventsExecutor
from sensor_msgs.msg import PointCloud2, PointField
from std_srvs.srv import Trigger

HERE = pathlib.Path(__file__).resolve().parent
RUN = os.getpid()  # every node of this run lives under /bench_<pid>_...: no leftover answers
UR5E = ['shoulder_pan_joint', 'shoulder_lift_joint', 'elbow_joint', 'wrist_1_joint',
        'wrist_2_joint', 'wrist_3_joint']
#: The 7-joint URDF arm of the sustained-rate runs, its chain and its joint states: rate
#: publisher specs name:center:amplitude, within the joint limits (the finger, which the mimic
#: finger follows, is off the chain but on /tf).
PANDA_URDF = HERE.parent / 'test' / 'data' / 'urdf' / 'panda.urdf'
PANDA_CHAIN = ('panda_link0', 'panda_hand')
PANDA_JOINTS = ('panda_joint1', 'panda_joint2', 'panda_joint3', 'panda_joint4:-1.5',
                'panda_joint5', 'panda_joint6:1.5', 'panda_joint7',
                'panda_finger_joint1:0.02:0.02')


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
        self.lost = 0  # calls sent again after a lost response

    def spin_until(self, predicate, timeout):
        end = time.monotonic() + timeout
        while not predicate() and time.monotonic() <= end:
            self.executor.spin_once(timeout_sec=0.01)
        return predicate()

    def round_trips(self, srv_type, name, request, calls, warmup=100):
        client = self.node.create_client(srv_type, name)
        if not self.spin_until(client.service_is_ready, 30.0):
            raise SystemExit(f'bench: {name} did not appear')
        times = []
        for i in range(warmup + calls):
            elapsed = self._call(client, request, name)
            if i >= warmup:
                times.append(elapsed)
        self.node.destroy_client(client)
        return np.array(times)

    def _call(self, client, request, name):
        """Return the round-trip time of one answered call (see ``_send``)."""
        return self._send(client, request, name)[0]

    def _send(self, client, request, name):
        """
        Return (round-trip time, response) of one answered call.

        A new client can see the service before the server's response writer has matched it
        (a DDS discovery race), and that first response is lost: such a call is sent again,
        up to twice, and only the answered one is timed.
        """
        for _ in range(3):
            begin = time.perf_counter()
            future = client.call_async(request)
            self.executor.spin_until_future_complete(future, timeout_sec=10.0)
            if future.done():
                return time.perf_counter() - begin, future.result()
            client.remove_pending_request(future)
            self.lost += 1
            print(f'bench: {name} lost a response; sending again', file=sys.stderr)
        raise SystemExit(f'bench: {name} did not answer')

    def answer(self, srv_type, name, request):
        """Return the response of one call (a new client, as round_trips uses)."""
        client = self.node.create_client(srv_type, name)
        if not self.spin_until(client.service_is_ready, 30.0):
            raise SystemExit(f'bench: {name} did not appear')
        response = self._send(client, request, name)[1]
        self.node.destroy_client(client)
        return response

    def calls(self, srv_type, name, requests, warmup=20):
        """Return (seconds per call, responses) of one call per request, on one client."""
        client = self.node.create_client(srv_type, name)
        if not self.spin_until(client.service_is_ready, 30.0):
            raise SystemExit(f'bench: {name} did not appear')
        for request in requests[:warmup]:
            self._send(client, request, name)
        answered = [self._send(client, request, name) for request in requests]
        self.node.destroy_client(client)
        return np.array([elapsed for elapsed, _ in answered]), [r for _, r in answered]

    def ik_calls(self, srv_type, name, requests, warmup=20):
        """Return (seconds per call, solutions (N, n)) of one compute_ik call per request."""
        times, responses = self.calls(srv_type, name, requests, warmup)
        q = [response.solution.position if response.success else
             [math.nan] * len(request.seed.name)
             for request, response in zip(requests, responses)]
        return times, np.array(q, dtype=np.float64)

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown()


def stats(times):
    return float(np.median(times) * 1e6), float(np.percentile(times, 99) * 1e6)


#: Goal of issue #12: every service within 1.2x of a bare server of its own type (1, 10 items).
SERVICE_GOAL_VS_SAME = 1.2
#: 40 rounds of 50 calls: identical servers measured within 1.2% of each other (10 rounds of
#: 200 calls: within 4.5%), since each round pairs the servers at the same machine state.
SERVICE_ROUNDS, SERVICE_ROUNDS_QUICK = 40, 2
#: The service rows: (service, srv_type, item counts (None: items do not apply)).
SERVICE_SIZES = (('convert_rotation', ConvertRotation, (1, 10)),
                 ('compose_transforms', ComposeTransforms, (1, 10)),
                 ('compute_fk', ComputeForwardKinematics, (None,)),
                 ('project_points', ProjectPoints, (1, 10, 10000)),
                 ('backproject_pixels', BackprojectPixels, (1, 10)),
                 ('get_camera_model', GetCameraModel, (None,)))
#: Items of a row that has no 1.2x goal (the issue asks for 1 and 10 items).
NO_GOAL_COUNT = 10000
_NOUNS = {'convert_rotation': 'quaternion', 'compose_transforms': 'transform',
          'project_points': 'point', 'backproject_pixels': 'pixel'}
_SCHEDSTAT = os.path.exists('/proc/self/schedstat')


def cpu_seconds(pid):
    """
    Return the CPU time (user + system, s) the live threads of process ``pid`` have used.

    From each thread's /proc/<pid>/task/<tid>/schedstat (nanoseconds), else /proc/<pid>/stat's
    utime + stime, whose clock ticks (10 ms) are too coarse for a chunk of fast calls.
    """
    if _SCHEDSTAT:
        total = 0
        for task in os.listdir(f'/proc/{pid}/task'):
            try:
                with open(f'/proc/{pid}/task/{task}/schedstat') as stat:
                    total += int(stat.read().split()[0])
            except FileNotFoundError:  # the thread just ended
                pass
        return total * 1e-9
    with open(f'/proc/{pid}/stat') as stat:
        fields = stat.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def service_label(service, count):
    if service == 'compute_fk':
        return 'compute_fk (UR5e)'
    if count is None:
        return service
    noun = _NOUNS[service] + ('' if count == 1 else 's')
    return f'{service} ({count:,} {noun})'


def service_request(service, count, rng):
    """Return the request of one ``service`` call carrying ``count`` items."""
    if service == 'convert_rotation':
        return scaling_request(service, count, rng)[1]
    if service == 'compose_transforms':
        q = rng.normal(size=(count, 4))
        q /= np.linalg.norm(q, axis=1)[:, None]
        t = rng.uniform(-1.0, 1.0, (count, 3))
        return ComposeTransforms.Request(transforms=[
            Transform(translation=Vector3(x=float(a), y=float(b), z=float(c)),
                      rotation=Quaternion(x=float(x), y=float(y), z=float(z), w=float(w)))
            for (a, b, c), (x, y, z, w) in zip(t, q)])
    if service == 'compute_fk':
        fk = ComputeForwardKinematics.Request()
        fk.joint_state.name = UR5E
        fk.joint_state.position = [0.1, -0.5, 0.6, 0.2, 0.3, 0.4]
        return fk
    if service == 'project_points':
        return scaling_request(service, count, rng)[1]
    if service == 'backproject_pixels':
        return BackprojectPixels.Request(u=rng.uniform(0.0, 640.0, count).tolist(),
                                         v=rng.uniform(0.0, 480.0, count).tolist(),
                                         depth=rng.uniform(1.0, 3.0, count).tolist())
    return GetCameraModel.Request()


def interleaved(bench, targets, rounds, chunk, warmup):
    """
    Time ``targets`` [(key, srv_type, name, request, pid)] in alternating chunks.

    Each target gets one client, ``warmup`` untimed calls, then ``rounds`` chunks of ``chunk``
    calls, the targets taking turns (in reverse order every other round, so neither drift nor
    position favours one). Returns {key: (round-trip times (s), server CPU s per call of each
    chunk)}; the CPU is read from the server process before and after its chunk.
    """
    clients = {}
    try:
        for key, srv_type, name, request, _ in targets:
            clients[key] = bench.node.create_client(srv_type, name)
            if not bench.spin_until(clients[key].service_is_ready, 30.0):
                raise SystemExit(f'bench: {name} did not appear')
            for _ in range(warmup):
                bench._call(clients[key], request, name)
        times = {key: [] for key, *_ in targets}
        cpu = {key: [] for key, *_ in targets}
        for index in range(rounds):
            for key, _, name, request, pid in targets[::1 if index % 2 == 0 else -1]:
                before = cpu_seconds(pid)
                for _ in range(chunk):
                    times[key].append(bench._call(clients[key], request, name))
                cpu[key].append((cpu_seconds(pid) - before) / chunk)
    finally:
        for client in clients.values():
            bench.node.destroy_client(client)
    return {key: (np.array(times[key]), np.array(cpu[key])) for key in times}


def service_benchmarks(bench, calls, rounds):
    """
    Time every service against its same-type bare peer and the bare Trigger, interleaved.

    Returns (rows, Trigger row): rows of (label, count, ours, same type, Trigger), each a
    (times, cpu per call) pair; the Trigger row pools every row's Trigger chunks.
    """
    ours_ns, peer_ns = f'/bench_{RUN}_ours', f'/bench_{RUN}_peer'
    ur5e = str(HERE.parent / 'config' / 'ur5e.yaml')
    rotation = start([executable('rotation_converter')], ours_ns)
    dh = start([executable('dh_pose_publisher'), '--ros-args', '--params-file', ur5e,
                '-p', 'publish_tf:=false'], ours_ns)
    camera = start([executable('camera_projector')], ours_ns)
    trigger = start([sys.executable, str(HERE / 'peers' / 'bare_trigger.py')], peer_ns)
    same = start([sys.executable, str(HERE / 'peers' / 'bare_same_type.py')], peer_ns)
    server = {'convert_rotation': rotation, 'compose_transforms': rotation, 'compute_fk': dh,
              'project_points': camera, 'backproject_pixels': camera,
              'get_camera_model': camera}
    chunk = max(1, calls // rounds)
    rng = np.random.default_rng(3)
    rows = []
    try:
        for service, srv_type, counts in SERVICE_SIZES:
            for count in counts:
                request = service_request(service, count, rng)
                big = count is not None and count >= 1000
                # A 10,000-point call takes ~70 ms: a fortieth of the calls (0.4 s a chunk).
                size = max(1, chunk // 40) if big else chunk
                result = interleaved(bench, [
                    ('ours', srv_type, f'{ours_ns}/{service}', request, server[service].pid),
                    ('same', srv_type, f'{peer_ns}/{service}', request, same.pid),
                    ('trigger', Trigger, f'{peer_ns}/trigger', Trigger.Request(), trigger.pid)],
                    rounds, size, min(3 if big else 100, calls))
                rows.append((service_label(service, count), count, result['ours'],
                             result['same'], result['trigger']))
    finally:
        for process in (rotation, dh, camera, trigger, same):
            stop(process)
    pooled = tuple(np.concatenate([row[4][i] for row in rows]) for i in range(2))
    return rows, pooled


def _has_goal(count):
    return count != NO_GOAL_COUNT


def services_markdown(result, calls, rounds):
    rows, trigger = result
    chunk = max(1, calls // rounds)
    met = {True: 'met', False: '**not met**'}
    lines = ['## Nodes (real processes on loopback)', '',
             'Service round trips from a separate rclpy process (EventsExecutor client). Each '
             'row times three servers of the same run, interleaved: ours, a bare service of '
             'the same type that answers without math with zeros of the same sizes (the pure '
             'message cost, bench/peers/bare_same_type.py) and a bare `std_srvs/Trigger`; one '
             f'client each, {min(100, calls)} warm-up calls, then {rounds} rounds of {chunk} '
             'calls per server taking turns (the order reversed every other round; the '
             f'10,000-point row: chunks of {max(1, chunk // 40)} calls after 3 warm-ups). '
             'Medians and p99 are of all timed calls; `ratio vs Trigger` and `ratio vs same '
             'type` are our median over the median of the Trigger or same-type calls of the '
             "same row (the Trigger row pools every row's Trigger calls). `CPU` is the "
             "median, over the chunks, of the server process's CPU time per call (user + "
             'system of all its threads, read from /proc before and after its chunk: '
             'schedstat, else stat): what the server spends on a call, which other processes '
             'and VM stalls barely move, unlike the round trip; `CPU ratio` is ours over the '
             f"same-type server's. Goal (issue #12): within {SERVICE_GOAL_VS_SAME:g}x the "
             'same-type round trip at 1 and 10 items. `compute_fk` takes one UR5e joint state '
             '(six joints; items do not apply) and `get_camera_model` has no items: one row '
             'each.', '',
             '| call | median (us) | p99 (us) | ratio vs Trigger | ratio vs same type | '
             'same type (us) | Trigger (us) | CPU ours (us) | CPU same type (us) | '
             f'CPU Trigger (us) | CPU ratio | goal <= {SERVICE_GOAL_VS_SAME:g}x same type |',
             '| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |']
    t_med, t_p99 = stats(trigger[0])
    t_cpu = float(np.median(trigger[1]) * 1e6)
    lines.append(f'| std_srvs/Trigger (bare peer) | {t_med:.0f} | {t_p99:.0f} | 1.00 |  |  | '
                 f'{t_med:.0f} |  |  | {t_cpu:.0f} |  |  |')
    missed, goals = [], 0
    for label, count, ours, same, trig in rows:
        median, p99 = stats(ours[0])
        same_med, trig_med = stats(same[0])[0], stats(trig[0])[0]
        cpu_ours, cpu_same, cpu_trig = (float(np.median(x[1]) * 1e6) for x in (ours, same, trig))
        ratio = median / same_med
        goal = ''
        if _has_goal(count):
            goals += 1
            goal = met[ratio <= SERVICE_GOAL_VS_SAME]
            if ratio > SERVICE_GOAL_VS_SAME:
                missed.append(f'{label} {ratio:.2f}x')
        cpu_ratio = f'{cpu_ours / cpu_same:.2f}' if cpu_same > 0 else ''
        lines.append(f'| {label} | {median:.0f} | {p99:.0f} | {median / trig_med:.2f} | '
                     f'{ratio:.2f} | {same_med:.0f} | {trig_med:.0f} | {cpu_ours:.0f} | '
                     f'{cpu_same:.0f} | {cpu_trig:.0f} | {cpu_ratio} | {goal} |')
    lines += ['', f'- services within {SERVICE_GOAL_VS_SAME:g}x of the same-type bare server '
              f'(round-trip medians, 1 and 10 items): {goals - len(missed)} of {goals} rows'
              + (f'; not met: {", ".join(missed)}.' if missed else ' (goal met).'), '']
    return '\n'.join(lines)


def topic_run(bench, namespace, rate, seconds, chain=None, joints=None):
    """
    Drive ``namespace``/joint_states at ``rate``; return delivery and latency figures.

    ``joints`` is the rate publisher's JOINTS argument (None: the UR5e joints); the last pose
    is checked against the chain's FK at the last joint state sent, matched by name.
    """
    received = []

    def on_pose(msg):
        received.append((time.time(), msg))

    sub = bench.node.create_subscription(PoseStamped, f'{namespace}/end_effector_pose',
                                         on_pose, 1000)
    load = subprocess.Popen([sys.executable, str(HERE / 'peers' / 'rate_publisher.py'),
                             f'{namespace}/joint_states', str(rate), str(seconds)]
                            + ([','.join(joints)] if joints else []),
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
        sent = dict(zip(summary['names'], summary['last_position']))
        expected = chain.forward_kinematics([sent[name] for name in chain.joint_names])[:3, 3]
        p = last.pose.position
        result['last_pose_error_m'] = float(np.max(np.abs([p.x, p.y, p.z] - expected)))
        result['last_stamp_matches'] = [last.header.stamp.sec, last.header.stamp.nanosec] == \
            summary['last_stamp']
    return result


def urdf_parameters(directory):
    """Write the parameters file of dh_pose_publisher on the Panda URDF; return its path."""
    import yaml
    path = pathlib.Path(directory) / 'panda_urdf.yaml'
    values = {'robot_model': 'urdf', 'robot_description': PANDA_URDF.read_text(),
              'base_frame': PANDA_CHAIN[0], 'end_effector_frame': PANDA_CHAIN[1],
              'publish_link_poses': True, 'publish_markers': True, 'publish_tf': True}
    path.write_text(yaml.safe_dump({'/**': {'ros__parameters': values}}))
    return str(path)


def urdf_support(process):
    """Return why the URDF node cannot be measured (None when it can)."""
    if process.poll() is not None:
        return (f'dh_pose_publisher with robot_model urdf exited at start-up (exit code '
                f'{process.returncode}): it does not run URDF robots (yet)')
    return None


def topic_benchmarks(bench, seconds, rates, repeats):
    """
    Return (latency, sustained, URDF skip reason) of the topic path.

    The latency runs (200 Hz) cover the echo peer and the UR5e DH node; the sustained runs
    also the Panda URDF node, every output on (``sustained['urdf']`` is empty, and the
    reason says why, when the node cannot run it).
    """
    ns = {'echo': f'/bench_{RUN}_echo', 'ours': f'/bench_{RUN}_ours_topics',
          'pose_only': f'/bench_{RUN}_pose_only', 'urdf': f'/bench_{RUN}_urdf_topics'}
    ur5e = str(HERE.parent / 'config' / 'ur5e.yaml')
    dh = [executable('dh_pose_publisher'), '--ros-args', '--params-file', ur5e]
    chains = {'echo': None, 'ours': core.chain_from_preset('ur5e'),
              'pose_only': core.chain_from_preset('ur5e'),
              'urdf': core.parse_urdf(PANDA_URDF.read_text()).chain(*PANDA_CHAIN)}
    joints = {'urdf': PANDA_JOINTS}
    with tempfile.TemporaryDirectory() as scratch:
        processes = [start(dh, ns['ours']),
                     start(dh + ['-p', 'publish_tf:=false', '-p', 'publish_link_poses:=false',
                                 '-p', 'publish_markers:=false'], ns['pose_only']),
                     start([sys.executable, str(HERE / 'peers' / 'bare_echo.py')], ns['echo']),
                     start([executable('dh_pose_publisher'), '--ros-args', '--params-file',
                            urdf_parameters(scratch)], ns['urdf'])]
        try:
            bench.spin_until(lambda: False, 2.0)
            skipped = urdf_support(processes[-1])
            if skipped:
                print(f'bench: skipping the URDF rows: {skipped}', file=sys.stderr)
            # Interleaved repeats; a VM stall inside one run cannot move the median of medians.
            runs = {key: [] for key in ns if key != 'urdf'}
            for _ in range(repeats):
                for key in runs:
                    runs[key].append(topic_run(bench, ns[key], 200, 3, chains[key]))
            latency = {key: min(results, key=lambda r: abs(
                r['latency_median_us'] - np.median([x['latency_median_us'] for x in results])))
                for key, results in runs.items()}
            sustained = {key: [] if key == 'urdf' and skipped else
                         [topic_run(bench, name, rate, seconds, chains[key], joints.get(key))
                          for rate in rates] for key, name in ns.items()}
        finally:
            for process in processes:
                stop(process)
    return latency, sustained, skipped


SCALING_SIZES = {'convert_rotation': (1, 10, 100, 1000, 10000),
                 'project_points': (1, 10, 100, 1000, 10000, 100000)}
SCALING_SIZES_QUICK = {'convert_rotation': (1, 100), 'project_points': (1, 100)}


def scaling_calls(count, quick):
    """Return the calls timed for a batch of count items (fewer for big ones, up to ~0.4 s)."""
    if quick:
        return 10
    return max(10, min(500, 200000 // count))


def scaling_request(service, count, rng):
    """Return (srv_type, request) of one call carrying count items."""
    if service == 'convert_rotation':
        q = rng.normal(size=(count, 4))
        q /= np.linalg.norm(q, axis=1)[:, None]
        return ConvertRotation, ConvertRotation.Request(
            input_type='quaternion', quaternions=[
                Quaternion(x=float(x), y=float(y), z=float(z), w=float(w)) for x, y, z, w in q])
    points = rng.uniform(-0.5, 0.5, (count, 3)) + [0.0, 0.0, 2.0]
    return ProjectPoints, ProjectPoints.Request(
        points=[Point(x=float(x), y=float(y), z=float(z)) for x, y, z in points],
        points_frame='camera')


def service_scaling(bench, quick):
    """Time round trips of one request of N items, ours and the same-type bare peer."""
    ours_ns, peer_ns = f'/bench_{RUN}_scaling_ours', f'/bench_{RUN}_scaling_peer'
    processes = [start([executable('rotation_converter')], ours_ns),
                 start([executable('camera_projector')], ours_ns),
                 start([sys.executable, str(HERE / 'peers' / 'bare_same_type.py')], peer_ns)]
    rng = np.random.default_rng(5)
    rows = []
    try:
        for service, sizes in (SCALING_SIZES_QUICK if quick else SCALING_SIZES).items():
            for count in sizes:
                srv_type, request = scaling_request(service, count, rng)
                calls = scaling_calls(count, quick)
                warmup = min(20, calls)
                ours = stats(bench.round_trips(srv_type, f'{ours_ns}/{service}', request, calls,
                                               warmup))[0]
                bare = stats(bench.round_trips(srv_type, f'{peer_ns}/{service}', request, calls,
                                               warmup))[0]
                rows.append((service, count, calls, ours, bare))
    finally:
        for process in processes:
            stop(process)
    return rows


def scaling_markdown(rows, plot_note):
    lines = ['## Service call scaling with the batch size', '',
             'One request carrying N quaternions (`convert_rotation`, every representation '
             'back) or N camera-frame points (`project_points`); median round trip of the '
             'calls shown (10 to 500, after up to 20 warm-up calls). `same type` is the bare '
             'service answering zeros of the same sizes: the cost of moving the messages '
             'through rclpy, which grows with N as ours does. ' + plot_note, '',
             '| service | N | calls | ours (us) | same type (us) | ours per item (us) | ratio |',
             '| --- | ---: | ---: | ---: | ---: | ---: | ---: |']
    for service, count, calls, ours, bare in rows:
        lines.append(f'| {service} | {count:,} | {calls} | {ours:,.0f} | {bare:,.0f} | '
                     f'{ours / count:,.2f} | {ours / bare:.2f} |')
    lines.append('')
    return '\n'.join(lines)


def scaling_plot(rows, out_dir):
    """Write service_scaling.png; return the sentence naming it (or why there is none)."""
    try:
        import matplotlib
        matplotlib.use('Agg')
        from matplotlib import pyplot
    except ImportError:
        return 'matplotlib is not installed: no plot.'
    figure, axes = pyplot.subplots(figsize=(6, 4))
    for service, style in (('convert_rotation', 'o'), ('project_points', 's')):
        mine = [r for r in rows if r[0] == service]
        counts = [r[1] for r in mine]
        axes.loglog(counts, [r[3] for r in mine], style + '-', label=f'{service} (pose_tools)')
        axes.loglog(counts, [r[4] for r in mine], style + '--',
                    label=f'{service} (bare, same type)')
    axes.set(xlabel='items per request (N)', ylabel='round trip (us, median)',
             title='Service call against batch size')
    axes.grid(True, which='both', alpha=0.3)
    axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(out_dir / 'service_scaling.png', dpi=100)
    pyplot.close(figure)
    return 'Plot: `service_scaling.png`.'


CLOUD_POINTS = 100_000
#: Goals of issue #12: a cloud round trip carries at least 20x the points per second of the
#: Point[] path and takes at most 2x the time of a bare server of the same type.
CLOUD_GOAL_VS_POINTS, CLOUD_GOAL_VS_BARE = 20.0, 2.0
CLOUD_ROUNDS = 3


def cloud_requests(count, rng):
    """Return (cloud request, Point[] request) of the same count camera-frame points."""
    # PCL's PointXYZ layout: x, y, z FLOAT32 and 4 bytes of padding, 16 bytes a point.
    packed = np.zeros((count, 4), dtype='<f4')
    packed[:, :3] = rng.uniform(-0.5, 0.5, (count, 3)) + [0.0, 0.0, 2.0]
    cloud = PointCloud2(height=1, width=count, point_step=16, row_step=16 * count,
                        is_bigendian=False, is_dense=True, data=packed.tobytes(), fields=[
                            PointField(name=name, offset=4 * i, datatype=PointField.FLOAT32,
                                       count=1) for i, name in enumerate('xyz')])
    cloud.header.frame_id = 'camera_optical_frame'  # the node's default camera_frame
    points = [Point(x=x, y=y, z=z) for x, y, z in packed[:, :3].astype(float).tolist()]
    return (ProjectPoints.Request(cloud=cloud),
            ProjectPoints.Request(points=points, points_frame='camera'))


def _same_answers(first, second):
    return all(np.array_equal(np.asarray(getattr(first, name)),
                              np.asarray(getattr(second, name)), equal_nan=True)
               for name in ('u', 'v', 'depth', 'in_front', 'in_image'))


def cloud_benchmarks(bench, quick):
    """
    Time project_points with a cloud, with the same points as Point[], and a bare server.

    The three are timed in CLOUD_ROUNDS interleaved rounds (a VM stall moves one round, not
    the median); returns (count, rows of (label, calls, median s), answers equal).
    """
    ours_ns, peer_ns = f'/bench_{RUN}_cloud_ours', f'/bench_{RUN}_cloud_peer'
    processes = [start([executable('camera_projector')], ours_ns),
                 start([sys.executable, str(HERE / 'peers' / 'bare_same_type.py')], peer_ns)]
    count = 100 if quick else CLOUD_POINTS
    cloud, points = cloud_requests(count, np.random.default_rng(7))
    # The two halves of the bare round trip: the cloud with width 0 (answered empty), and an
    # empty cloud of width count (answered in full).
    request_only, answer_only = cloud_requests(count, np.random.default_rng(7))[0], \
        ProjectPoints.Request(cloud=PointCloud2(width=count, height=1))
    request_only.cloud.width = 0
    calls = 3 if quick else 30
    peer = f'{peer_ns}/project_points'
    runs = [('project_points, cloud', f'{ours_ns}/project_points', cloud, calls),
            ('project_points, Point[]', f'{ours_ns}/project_points', points, 2 if quick else 4),
            ('bare ProjectPoints server, cloud', peer, cloud, calls),
            ('bare server, the cloud request only (empty answer)', peer, request_only, calls),
            ('bare server, the answer only (empty request)', peer, answer_only, calls)]
    times = {label: [] for label, *_ in runs}
    try:
        equal = _same_answers(bench.answer(ProjectPoints, runs[0][1], cloud),
                              bench.answer(ProjectPoints, runs[1][1], points))
        for _ in range(1 if quick else CLOUD_ROUNDS):
            for label, name, request, calls in runs:
                times[label].extend(bench.round_trips(ProjectPoints, name, request, calls,
                                                      warmup=1 if quick else 3))
    finally:
        for process in processes:
            stop(process)
    return count, [(label, len(times[label]), float(np.median(times[label])))
                   for label, *_ in runs], equal, 1 if quick else CLOUD_ROUNDS


#: The middleware configurations of the cloud section: every process with pose_tools' Fast DDS
#: profile (the goals are judged on it); the node alone with it (as it starts by itself: this
#: client and the bare peer on Fast DDS' defaults); every process with Fast DDS' defaults.
DDS_CONFIGS = {'profile': "pose_tools' Fast DDS profile",
               'nodes': 'the profile in the node only',
               'default': "Fast DDS' defaults"}


def use_dds_config(config, environ=os.environ):
    """Set ``environ`` so that this process and the ones it starts run on ``config``."""
    for name in ('FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE'):
        environ.pop(name, None)
    environ.pop(dds_profile.OPT_OUT, None)
    if config == 'default':
        environ[dds_profile.OPT_OUT] = 'none'
        return
    if config == 'nodes':  # pose_tools' executables take the bundled profile by themselves
        return
    if dds_profile.bundled_profile() is None:
        raise SystemExit('bench: config/fastdds.xml is not installed (make build)')
    dds_profile.use_bundled_profile(environ)


def cloud_child(config, quick):
    """Run the cloud section in a child process on ``config``; return its cloud results."""
    with tempfile.TemporaryDirectory() as scratch:
        path = pathlib.Path(scratch) / 'cloud.json'
        command = [sys.executable, str(pathlib.Path(__file__).resolve()), '--cloud-config',
                   config, '--cloud-json', str(path)] + (['--quick'] if quick else [])
        subprocess.run(command, check=True, timeout=1800)
        return json.loads(path.read_text())


def cloud_sections(bench, quick):
    """Return {config: cloud results}: this process's config and the defaults in a child."""
    results = {'profile': cloud_benchmarks(bench, quick)}
    for config in ('nodes', 'default'):
        results[config] = cloud_child(config, quick)
    return results


def cloud_markdown(results):
    """Return the cloud section of {config: (count, rows, equal, rounds)} (see DDS_CONFIGS)."""
    count, _, _, rounds = results['profile']
    lines = ['## Point clouds in project_points', '',
             f'One request of {count:,} camera-frame points: a `sensor_msgs/PointCloud2` '
             "(PCL's PointXYZ layout, FLOAT32 x, y, z and 4 bytes of padding, 16 bytes a "
             'point) or the same points as `geometry_msgs/Point[]`, and the bare '
             '`ProjectPoints` server of bench/peers/bare_same_type.py answering the same cloud '
             f'with zeros of the same sizes; {rounds} interleaved round(s), median round '
             'trip of all calls. The last two rows of a configuration split the bare round '
             'trip into moving the request and moving the answer. Three middleware '
             "configurations: every process on pose_tools' Fast DDS profile (config/fastdds.xml, "
             'a 16 MiB shared-memory segment; what the nodes use by themselves and the README '
             'recommends to clients of large messages); the profile in the node only (this '
             "client and the bare peer on Fast DDS' defaults, as a client that has not set it); "
             "and every process on Fast DDS' defaults (a 512 KiB segment: a message larger "
             'than its free part goes out in pieces, 15-20 ms late). The goals are judged on '
             'the first.', '',
             '| middleware | request | calls | median round trip (ms) | points/s |',
             '| --- | --- | ---: | ---: | ---: |']
    for config, (count, rows, _, _) in results.items():
        for label, calls, median in rows:
            lines.append(f'| {DDS_CONFIGS[config]} | {label} | {calls} | {median * 1e3:,.1f} | '
                         f'{count / median:,.0f} |')
    met = {True: 'met', False: 'not met'}
    lines.append('')
    for config, (_, rows, equal, _) in results.items():
        cloud, points, bare = (median for _, _, median in rows[:3])
        speedup, overhead = points / cloud, cloud / bare
        goals = config == 'profile'
        lines += [f'- {DDS_CONFIGS[config]}: cloud / Point[] points per second {speedup:.1f}x'
                  + (f' (goal >= {CLOUD_GOAL_VS_POINTS:g}x: '
                     f'{met[speedup >= CLOUD_GOAL_VS_POINTS]})' if goals else '')
                  + f'; cloud / bare server round trip {overhead:.2f}x'
                  + (f' (goal <= {CLOUD_GOAL_VS_BARE:g}x: {met[overhead <= CLOUD_GOAL_VS_BARE]})'
                     if goals else '')
                  + f'; the cloud and Point[] answers are '
                  f'{"bitwise equal" if equal else "NOT equal"}.']
    lines.append('')
    return '\n'.join(lines)


LATENCY_REPEATS = 9
# A backlog shows as latency far above the hop's ~1 ms: the queue holds up to 1000 messages.
BACKLOG_US = 20000.0


def sustains(run):
    """Return whether a fixed-rate run delivered >= 99.5% with no backlog building up."""
    return (run['fraction'] >= 0.995 and run['latency_median_us'] < BACKLOG_US
            and run['last_tenth_us'] < BACKLOG_US)


LABELS = {'echo': 'bare echo peer', 'ours': 'dh_pose_publisher, all outputs (pose, link_poses, '
          '/tf, markers)', 'pose_only': 'dh_pose_publisher, end_effector_pose only',
          'urdf': 'dh_pose_publisher, Panda URDF (7 joints), all outputs'}


def highest_sustained(runs):
    """Return the highest rate of runs that sustains (None: none)."""
    ok = [r['rate'] for r in runs if sustains(r)]
    return max(ok) if ok else None


def _hz(rate):
    return f'{rate} Hz' if rate is not None else 'none of the rates tried'


def urdf_comparison(sustained, skipped):
    """Return the line comparing the highest sustained rates of the URDF and the DH node."""
    if skipped:
        return f'- Panda URDF against the UR5e DH preset: not measured ({skipped}).'
    urdf, dh = highest_sustained(sustained['urdf']), highest_sustained(sustained['ours'])
    if dh is None:
        verdict = 'the DH preset sustained none of the rates tried'
    else:
        verdict = 'goal met' if urdf is not None and urdf >= dh else '**goal not met**'
    return ('- Highest sustained rate, every output on: Panda URDF (7 joints, '
            f'{PANDA_CHAIN[0]} -> {PANDA_CHAIN[1]}, plus the finger on /tf) {_hz(urdf)}, UR5e '
            f'DH preset {_hz(dh)} (goal: the same rate; {verdict}).')


def markdown(services, latency, sustained, skipped, seconds, repeats):
    lines = [services.rstrip('\n')]
    echo = latency['echo']['latency_median_us']
    lines += ['', 'joint_states -> end_effector_pose latency at 200 Hz (median, stamp to '
              'receipt, includes the publisher-to-node hop; UR5e; the median run of '
              f'{repeats} interleaved 3 s runs):', '',
              '| node | median (us) | ratio |', '| --- | ---: | ---: |']
    for key, result in latency.items():
        lines.append(f'| {LABELS[key]} | {result["latency_median_us"]:.0f} | '
                     f'{result["latency_median_us"] / echo:.2f} |')
    lines += ['', f'Driven at fixed rates for {seconds} s each (default QoS; UR5e DH preset, '
              'and the Panda URDF as `robot_description` with `robot_model: urdf`, chain '
              f'{PANDA_CHAIN[0]} -> {PANDA_CHAIN[1]}, joint states of its 7 joints and the '
              'finger):', '',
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
        if key == 'urdf' and skipped:
            continue
        best = highest_sustained(runs)
        lines.append(f'- {LABELS[key]}: highest rate sustained (>= 99.5% delivered, no '
                     f'backlog): {best if best is not None else "none of those tried"} Hz.')
    lines += [urdf_comparison(sustained, skipped), '']
    return '\n'.join(lines)


def lost_text(bench):
    return ('Calls sent again after a lost response (a DDS discovery race on a new client, '
            f'not timed): {bench.lost}.\n')


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--calls', type=int, default=None,
                        help='service calls per server and row (2000: 40 rounds of 50)')
    parser.add_argument('--seconds', type=float, default=None, help='per rate (10 s)')
    parser.add_argument('--rates', type=int, nargs='+', default=None,
                        help='joint-state rates in Hz (500 1000 1500 2000)')
    parser.add_argument('--quick', action='store_true',
                        help='tiny sizes, to check that the code runs (numbers mean nothing)')
    parser.add_argument('--out', type=pathlib.Path, default=None,
                        help='directory for nodes.md and service_scaling.png '
                             '(default bench/results and bench/)')
    parser.add_argument('--cloud-only', action='store_true',
                        help='only the point-cloud section; prints it and writes '
                             'nodes_cloud.md into --out if given (never bench/results)')
    parser.add_argument('--cloud-config', choices=sorted(DDS_CONFIGS), default=None,
                        help=argparse.SUPPRESS)  # with --cloud-json: a child of cloud_child
    parser.add_argument('--cloud-json', type=pathlib.Path, default=None, help=argparse.SUPPRESS)
    parser.add_argument('--services-only', action='store_true',
                        help='only the service table; prints it and writes nodes_services.md '
                             'into --out if given (never bench/results)')
    args = parser.parse_args()
    calls = args.calls or (20 if args.quick else 2000)
    seconds = args.seconds or (1.0 if args.quick else 10.0)
    rates = args.rates or ([200] if args.quick else [500, 1000, 1500, 2000])
    repeats = 1 if args.quick else LATENCY_REPEATS
    rounds = SERVICE_ROUNDS_QUICK if args.quick else SERVICE_ROUNDS
    results_dir, plot_dir = (args.out, args.out) if args.out else (HERE / 'results', HERE)
    results_dir.mkdir(parents=True, exist_ok=True)
    use_dds_config(args.cloud_config or 'profile')  # before rclpy.init; inherited
    bench = Bench()
    if args.cloud_json:  # a child run of cloud_child
        try:
            args.cloud_json.write_text(json.dumps(cloud_benchmarks(bench, args.quick)))
        finally:
            bench.close()
        return
    if args.cloud_only:
        try:
            text = cloud_markdown(cloud_sections(bench, args.quick))
        finally:
            bench.close()
        print(text)
        if args.out:
            (args.out / 'nodes_cloud.md').write_text(text)
        return
    if args.services_only:
        try:
            text = services_markdown(service_benchmarks(bench, calls, rounds), calls, rounds)
        finally:
            bench.close()
        text += f'\n{lost_text(bench)}'
        print(text)
        if args.out:
            (args.out / 'nodes_services.md').write_text(text)
        return
    try:
        services = services_markdown(service_benchmarks(bench, calls, rounds), calls, rounds)
        scaling_rows = service_scaling(bench, args.quick)
        latency, sustained, skipped = topic_benchmarks(bench, seconds, rates, repeats)
        clouds = cloud_sections(bench, args.quick)
    finally:
        bench.close()
    text = markdown(services, latency, sustained, skipped, seconds, repeats) + '\n' + \
        scaling_markdown(scaling_rows, scaling_plot(scaling_rows, plot_dir)) + '\n' + \
        cloud_markdown(clouds) + '\n' + lost_text(bench)
    (results_dir / 'nodes.md').write_text(text)
    print(text)
    print(f'wrote {results_dir / "nodes.md"}')


if __name__ == '__main__':
    main()
