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
and dh_pose_publisher is driven at fixed rates to find the highest it sustains. The service
scaling section times one request of N items (1 to 100,000) against the same-type peer.
Writes bench/results/nodes.md and bench/service_scaling.png (or into --out) and prints the
tables; ``--quick`` runs tiny sizes so a test can check the code (its numbers mean nothing).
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
from sensor_msgs.msg import PointCloud2, PointField
from std_srvs.srv import Trigger

HERE = pathlib.Path(__file__).resolve().parent
RUN = os.getpid()  # every node of this run lives under /bench_<pid>_...: no leftover answers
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
        """
        Return the round-trip time of one answered call.

        A new client can see the service before the server's response writer has matched it
        (a DDS discovery race), and that first response is lost: such a call is sent again,
        up to twice, and only the answered one is timed.
        """
        for _ in range(3):
            begin = time.perf_counter()
            future = client.call_async(request)
            self.executor.spin_until_future_complete(future, timeout_sec=10.0)
            if future.done():
                return time.perf_counter() - begin
            client.remove_pending_request(future)
            self.lost += 1
            print(f'bench: {name} lost a response; sending again', file=sys.stderr)
        raise SystemExit(f'bench: {name} did not answer')

    def answer(self, srv_type, name, request):
        """Return the response of one call (a new client, as round_trips uses)."""
        client = self.node.create_client(srv_type, name)
        if not self.spin_until(client.service_is_ready, 30.0):
            raise SystemExit(f'bench: {name} did not appear')
        future = client.call_async(request)
        self.spin_until(future.done, 30.0)
        self.node.destroy_client(client)
        if not future.done():
            raise SystemExit(f'bench: {name} did not answer')
        return future.result()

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
    ours_ns, peer_ns = f'/bench_{RUN}_ours', f'/bench_{RUN}_peer'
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
        warmup = min(100, calls)
        trigger = bench.round_trips(Trigger, f'{peer_ns}/trigger', Trigger.Request(), calls,
                                    warmup)
        t_med, t_p99 = stats(trigger)
        rows.append(('std_srvs/Trigger (bare peer)', t_med, t_p99, 1.0, None))
        for label, (srv_type, name, request) in requests().items():
            ours = stats(bench.round_trips(srv_type, f'{ours_ns}/{name}', request, calls,
                                           warmup))
            bare = stats(bench.round_trips(srv_type, f'{peer_ns}/{name}', request, calls,
                                           warmup))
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


def topic_benchmarks(bench, seconds, rates, repeats):
    ns = {'echo': f'/bench_{RUN}_echo', 'ours': f'/bench_{RUN}_ours_topics',
          'pose_only': f'/bench_{RUN}_pose_only'}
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
        for _ in range(repeats):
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


def cloud_markdown(count, rows, equal, rounds):
    cloud, points, bare = (median for _, _, median in rows[:3])
    lines = ['## Point clouds in project_points', '',
             f'One request of {count:,} camera-frame points: a `sensor_msgs/PointCloud2` '
             "(PCL's PointXYZ layout, FLOAT32 x, y, z and 4 bytes of padding, 16 bytes a "
             'point) or the same points as `geometry_msgs/Point[]`, and the bare '
             '`ProjectPoints` server of bench/peers/bare_same_type.py answering the same cloud '
             f'with zeros of the same sizes; {rounds} interleaved round(s), median round '
             'trip of all calls. The cloud and Point[] answers are '
             f'{"bitwise equal" if equal else "NOT equal"}. The last two rows split the bare '
             'round trip into moving the request and moving the answer.', '',
             '| request | calls | median round trip (ms) | points/s |',
             '| --- | ---: | ---: | ---: |']
    for label, calls, median in rows:
        lines.append(f'| {label} | {calls} | {median * 1e3:,.1f} | {count / median:,.0f} |')
    speedup, overhead = points / cloud, cloud / bare
    met = {True: 'met', False: 'not met'}
    lines += ['',
              f'- cloud / Point[] points per second: {speedup:.1f}x (goal >= '
              f'{CLOUD_GOAL_VS_POINTS:g}x: {met[speedup >= CLOUD_GOAL_VS_POINTS]}).',
              f'- cloud / bare server round trip: {overhead:.2f}x (goal <= '
              f'{CLOUD_GOAL_VS_BARE:g}x: {met[overhead <= CLOUD_GOAL_VS_BARE]}).', '']
    return '\n'.join(lines)


LATENCY_REPEATS = 9
# A backlog shows as latency far above the hop's ~1 ms: the queue holds up to 1000 messages.
BACKLOG_US = 20000.0


def sustains(run):
    """Return whether a fixed-rate run delivered >= 99.5% with no backlog building up."""
    return (run['fraction'] >= 0.995 and run['latency_median_us'] < BACKLOG_US
            and run['last_tenth_us'] < BACKLOG_US)


LABELS = {'echo': 'bare echo peer', 'ours': 'dh_pose_publisher, all outputs (pose, link_poses, '
          '/tf, markers)', 'pose_only': 'dh_pose_publisher, end_effector_pose only'}


def markdown(service_rows, latency, sustained, calls, seconds, repeats):
    lines = ['## Nodes (real processes on loopback)', '',
             f'Service round trips from a separate rclpy process, {calls} calls each after '
             f'{min(100, calls)} warm-up calls (EventsExecutor client). `ratio vs Trigger` is '
             'our median over the bare Trigger median; `vs same type` is over a bare service of '
             'the same type that answers without math (the pure message cost).', '',
             '| call | median (us) | p99 (us) | ratio vs Trigger | ratio vs same type |',
             '| --- | ---: | ---: | ---: | ---: |']
    for label, median, p99, ratio, same in service_rows:
        same_text = '' if same is None else f'{same:.2f}'
        lines.append(f'| {label} | {median:.0f} | {p99:.0f} | {ratio:.2f} | {same_text} |')
    echo = latency['echo']['latency_median_us']
    lines += ['', 'joint_states -> end_effector_pose latency at 200 Hz (median, stamp to '
              'receipt, includes the publisher-to-node hop; UR5e; the median run of '
              f'{repeats} interleaved 3 s runs):', '',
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
    parser.add_argument('--calls', type=int, default=None, help='service calls (2000)')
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
    args = parser.parse_args()
    calls = args.calls or (20 if args.quick else 2000)
    seconds = args.seconds or (1.0 if args.quick else 10.0)
    rates = args.rates or ([200] if args.quick else [500, 1000, 1500, 2000])
    repeats = 1 if args.quick else LATENCY_REPEATS
    results_dir, plot_dir = (args.out, args.out) if args.out else (HERE / 'results', HERE)
    results_dir.mkdir(parents=True, exist_ok=True)
    bench = Bench()
    if args.cloud_only:
        try:
            text = cloud_markdown(*cloud_benchmarks(bench, args.quick))
        finally:
            bench.close()
        print(text)
        if args.out:
            (args.out / 'nodes_cloud.md').write_text(text)
        return
    try:
        service_rows = service_benchmarks(bench, calls)
        scaling_rows = service_scaling(bench, args.quick)
        latency, sustained = topic_benchmarks(bench, seconds, rates, repeats)
        clouds = cloud_benchmarks(bench, args.quick)
    finally:
        bench.close()
    text = markdown(service_rows, latency, sustained, calls, seconds, repeats) + '\n' + \
        scaling_markdown(scaling_rows, scaling_plot(scaling_rows, plot_dir)) + '\n' + \
        cloud_markdown(*clouds) + '\n' + \
        (f'Calls sent again after a lost response (a DDS discovery race on a new client, '
         f'not timed): {bench.lost}.\n')
    (results_dir / 'nodes.md').write_text(text)
    print(text)
    print(f'wrote {results_dir / "nodes.md"}')


if __name__ == '__main__':
    main()
