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
Inverse kinematics by TRAC-IK's protocol: pose_tools (core and compute_ik), TRAC-IK, ik_LM.

TRAC-IK's README reports its solve rates and times by one protocol, run here on every arm
for every solver on the same targets: random configurations inside the joint limits (+-pi
where a joint has none), the target their forward kinematics, the seed the middle of the
limits (0 where a joint has none), a timeout of 5 ms, an error of at most 1e-5. A target
counts as solved when the position error is <= 1e-5 m, the rotation angle <= 1e-5 rad (the
norms, judged here the same way for every solver) and every joint inside the limits; times
are per target, failures included (mean and median).

Solvers: ``pose_tools.core.inverse_kinematics`` (tolerance 1e-5, timeout 5 ms), the
``compute_ik`` service of ``dh_pose_publisher`` on the same chain (request tolerance 1e-5,
timeout 0.005, the seed by name; an EventsExecutor client in this process), TRAC-IK (pytracik
0.0.3, Speed mode, 5 ms, 1e-5; its KDL parser gets a dummy root link above the URDF's root,
and our joint limits) and the robotics toolbox's C++ ``ik_LM`` on an ETS built once from the
chain (tolerance 1e-11 on its residual 1/2 e^T e, its default iteration and search limits).
Writes bench/results/ik_protocol.md.
"""

import math
import os
import pathlib
import statistics
import sys
import tempfile
import time

from bench_core import arguments, rtb_robot, source_core, table, write_results
from bench_ik import inside, pose_errors
import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
URDF_DIR = HERE.parent / 'test' / 'data' / 'urdf'

#: name, then a DH preset's name or a URDF file with its chain's base and tip links.
ARMS = (('ur5e (DH preset)', 'ur5e'), ('panda (DH preset)', 'panda'),
        ('ur5 (URDF)', 'ur5_robot.urdf', 'base_link', 'tool0'),
        ('panda (URDF)', 'panda.urdf', 'panda_link0', 'panda_hand'),
        ('xarm7 (URDF)', 'xarm7.urdf', 'link_base', 'link_eef'),
        ('kinova j2s6s200 (URDF)', 'kinova.urdf', 'j2s6s200_link_base',
         'j2s6s200_end_effector'),
        ('unitree z1 (URDF)', 'z1.urdf', 'link00', 'link06'))
SIZES = {'full': {'targets': 10_000, 'service': 2_000, 'bare': 1_000},
         'quick': {'targets': 20, 'service': 10, 'bare': 10}}
TOLERANCE = 1e-5
TIMEOUT = 0.005
SOLVED_GOAL = 0.999
MEAN_GOAL = 0.3e-3
OPEN_RANGE = math.pi


# -- the arms ------------------------------------------------------------------------------

def load_arm(core, spec):
    """Return (chain, URDF text, base link, tip link, node parameters) of an ARMS entry."""
    if len(spec) == 2:  # the node's parameters of config/<preset>.yaml
        import yaml
        parameters = yaml.safe_load((HERE.parent / 'config' / f'{spec[1]}.yaml').read_text())[
            '/**']['ros__parameters']
        chain = core.chain_from_preset(spec[1])
        base, tip = parameters['base_frame'], parameters['end_effector_frame']
        text = core.urdf_from_chain(chain, frame_names={'base': base, 'tip': tip})
    else:
        text = (URDF_DIR / spec[1]).read_text()
        base, tip = spec[2], spec[3]
        chain = core.parse_urdf(text).chain(base, tip)
        parameters = {'robot_model': 'urdf', 'robot_description': text, 'base_frame': base,
                      'end_effector_frame': tip}
    return chain, text, base, tip, parameters


def bounds(chain):
    """Return the sampling range (lower, upper) and the seed (the middle) of a chain."""
    lower = np.maximum(chain.lower_limits, -OPEN_RANGE)
    upper = np.minimum(chain.upper_limits, OPEN_RANGE)
    return lower, upper, 0.5 * (lower + upper)


def judged(chain, q, targets):
    """Return the solved flags of configurations q (N, n; NaN: no answer), by bench_ik's errors."""
    finite = np.isfinite(q).all(axis=1)
    safe = np.where(finite[:, None], q, 0.0)
    position, angle = pose_errors(chain, safe, targets)
    return finite & inside(chain, safe) & (position <= TOLERANCE) & (angle <= TOLERANCE)


def timed(solve, targets, n_joints):
    """Return (seconds per target, q (N, n); NaN where solve answered None)."""
    times, q = np.empty(len(targets)), np.full((len(targets), n_joints), np.nan)
    for i, T in enumerate(targets):
        begin = time.perf_counter()
        answer = solve(T)
        times[i] = time.perf_counter() - begin
        if answer is not None:
            q[i] = answer
    return times, q


# -- the solvers -----------------------------------------------------------------------------

def ours(core, chain, seed):
    def solve(T):
        return core.inverse_kinematics(chain, T, seed, tolerance=TOLERANCE,
                                       timeout=TIMEOUT).q
    return solve


def with_dummy_root(text):
    """Return URDF text with a link above its root link (KDL ignores a root's inertia)."""
    import xml.etree.ElementTree as ET
    robot = ET.fromstring(text)
    children = {j.find('child').get('link') for j in robot.findall('joint')}
    root = next(link.get('name') for link in robot.findall('link')
                if link.get('name') not in children)
    ET.SubElement(robot, 'link', name='bench_dummy_root')
    joint = ET.SubElement(robot, 'joint', name='bench_dummy_joint', type='fixed')
    ET.SubElement(joint, 'parent', link='bench_dummy_root')
    ET.SubElement(joint, 'child', link=root)
    return ET.tostring(robot, encoding='unicode')


def trac_ik(pytracik, chain, text, base, tip, seed):
    """Return TRAC-IK's solve (None: no solution) with our joint limits (+-2 pi if none)."""
    from scipy.spatial.transform import Rotation
    solver = pytracik.TRAC_IK(base, tip, with_dummy_root(text), TIMEOUT, TOLERANCE,
                              pytracik.SolveType.Speed)
    if pytracik.get_num_joints(solver) != chain.n_joints:
        raise SystemExit(f'bench: TRAC-IK found {pytracik.get_num_joints(solver)} joints '
                         f'from {base} to {tip}, expected {chain.n_joints}')
    pytracik.set_joint_limits(solver, np.maximum(chain.lower_limits, -2 * math.pi).tolist(),
                              np.minimum(chain.upper_limits, 2 * math.pi).tolist())

    def solve(T):
        x, y, z, w = Rotation.from_matrix(T[:3, :3]).as_quat()
        answer = pytracik.ik(solver, seed, T[0, 3], T[1, 3], T[2, 3], x, y, z, w)
        return answer[1:] if answer[0] >= 0 else None
    return solve


def ets_of(rtb, core, chain):
    """Return the ETS of a chain, built once (a DH chain's by the robotics toolbox's DH)."""
    from spatialmath import SE3
    if isinstance(chain, core.DHChain):
        return rtb_robot(rtb, chain)[1]
    elementary = {(0, 1.0): rtb.ET.Rx, (1, 1.0): rtb.ET.Ry, (2, 1.0): rtb.ET.Rz}
    ets = rtb.ETS([rtb.ET.SE3(SE3(chain.base_transform, check=False))])
    for joint in chain.joints:
        ets = ets * rtb.ET.SE3(SE3(np.asarray(joint.origin), check=False))
        if joint.kind == 'fixed':
            continue
        axis = np.asarray(joint.axis)
        k = int(np.argmax(np.abs(axis)))
        if joint.kind != 'revolute' or abs(abs(axis[k]) - 1.0) > 1e-12 or \
                joint.offset != 0.0 or joint.multiplier != 1.0:
            raise SystemExit(f'bench: joint {joint.name} is not a plain principal-axis one')
        j = joint.variable
        limits = [float(chain.lower_limits[j]), float(chain.upper_limits[j])]
        if not all(map(math.isfinite, limits)):
            limits = [-2 * math.pi, 2 * math.pi]
        ets = ets * elementary[(k, 1.0)](flip=bool(axis[k] < 0), qlim=limits)
    return ets * rtb.ET.SE3(SE3(chain.tool_transform, check=False))


def ik_lm(ets, seed):
    def solve(T):
        answer = ets.ik_LM(T, q0=seed, tol=1e-11)
        return answer.q if answer.success else None
    return solve


# -- the service -----------------------------------------------------------------------------

def service_times(core, chain, parameters, targets, seed, bare_calls):
    """Return (seconds per target, q, bare same-type round trips) through compute_ik."""
    import yaml
    from bench_nodes import Bench, executable, start, stop
    from geometry_msgs.msg import Point, Pose, PoseStamped, Quaternion
    from pose_tools_interfaces.srv import ComputeInverseKinematics
    from sensor_msgs.msg import JointState
    from scipy.spatial.transform import Rotation
    run = os.getpid()
    with tempfile.TemporaryDirectory() as scratch:
        path = pathlib.Path(scratch) / 'arm.yaml'
        path.write_text(yaml.safe_dump({'/**': {'ros__parameters': parameters}}))
        node = start([executable('dh_pose_publisher'), '--ros-args', '--params-file',
                      str(path)], f'/ik_protocol_{run}')
        bare = start([sys.executable, str(HERE / 'peers' / 'bare_same_type.py')],
                     f'/ik_protocol_bare_{run}')
        bench = Bench()
        try:
            names = list(chain.joint_names)
            requests = []
            for T in targets:
                x, y, z, w = Rotation.from_matrix(T[:3, :3]).as_quat().tolist()
                target = PoseStamped(pose=Pose(
                    position=Point(x=float(T[0, 3]), y=float(T[1, 3]), z=float(T[2, 3])),
                    orientation=Quaternion(x=x, y=y, z=z, w=w)))
                target.header.frame_id = parameters['base_frame']
                requests.append(ComputeInverseKinematics.Request(
                    target=target, seed=JointState(name=names, position=seed.tolist()),
                    tolerance=TOLERANCE, timeout=TIMEOUT))
            times, q = bench.ik_calls(ComputeInverseKinematics,
                                      f'/ik_protocol_{run}/compute_ik', requests)
            trips = bench.round_trips(ComputeInverseKinematics,
                                      f'/ik_protocol_bare_{run}/compute_ik', requests[0],
                                      bare_calls)
        finally:
            bench.close()
            stop(node)
            stop(bare)
    return times, q, trips


# -- the report ------------------------------------------------------------------------------

def row(label, times, solved):
    return (label, f'{np.mean(solved):.2%}', f'{np.mean(times) * 1e3:.3f}',
            f'{np.median(times) * 1e3:.3f}')


def arm_section(core, libraries, spec, sizes, rng, goals):
    """Run every solver on one arm; append its goal rows; return its markdown."""
    pytracik, rtb = libraries
    chain, text, base, tip, parameters = load_arm(core, spec)
    lower, upper, seed = bounds(chain)
    n = sizes['targets']
    targets = chain.forward_kinematics(rng.uniform(lower, upper, (n, chain.n_joints)))
    solver = core.inverse_kinematics(chain, targets[0], seed, tolerance=TOLERANCE).solver
    rows, results = [], {}
    solvers = (('pose_tools core', ours(core, chain, seed)),
               ('TRAC-IK (pytracik, Speed)', trac_ik(pytracik, chain, text, base, tip, seed)),
               ('rtb ik_LM, ETS built once (C++)', ik_lm(ets_of(rtb, core, chain), seed)))
    for label, solve in solvers:
        times, q = timed(solve, targets, chain.n_joints)
        results[label] = (times, judged(chain, q, targets))
        rows.append(row(label, *results[label]))
    k = sizes['service']
    times, q, trips = service_times(core, chain, parameters, targets[:k], seed, sizes['bare'])
    service = (times, judged(chain, q, targets[:k]))
    rows.append(row(f'pose_tools compute_ik service ({k:,} targets)', *service))
    rows.append((f'bare compute_ik of the same type (round trip, {sizes["bare"]:,} calls)', '',
                 f'{np.mean(trips) * 1e3:.3f}', f'{np.median(trips) * 1e3:.3f}'))
    name = spec[0]
    core_times, core_solved = results['pose_tools core']
    lm_times = results['rtb ik_LM, ETS built once (C++)'][0]
    mean = float(np.mean(core_times))
    goals += [
        (f'{name}: solved (core)', f'{np.mean(core_solved):.2%}', f'>= {SOLVED_GOAL:.1%}',
         np.mean(core_solved) >= SOLVED_GOAL),
        (f'{name}: solved (compute_ik)', f'{np.mean(service[1]):.2%}',
         f'>= {SOLVED_GOAL:.1%}', np.mean(service[1]) >= SOLVED_GOAL),
        (f'{name}: core mean', f'{mean * 1e3:.3f} ms', f'<= {MEAN_GOAL * 1e3:.1f} ms',
         mean <= MEAN_GOAL),
        (f'{name}: core mean vs ik_LM mean', f'{mean / np.mean(lm_times):.2f}x', '<= 1x',
         mean <= np.mean(lm_times)),
        (f'{name}: compute_ik mean vs core mean + bare round trip',
         f'{np.mean(service[0]) * 1e3:.3f} vs {(mean + np.mean(trips)) * 1e3:.3f} ms',
         '<=', np.mean(service[0]) <= mean + np.mean(trips))]
    header = (f'### {name}: {chain.n_joints} joints, {n:,} targets, pose_tools answers '
              f'with the {solver} solver')
    return header + '\n\n' + table(('solver', 'solved', 'mean (ms)', 'median (ms)'), rows)


def main(argv=None):
    args = arguments(__doc__.splitlines()[1], 'ik_protocol.md', argv)
    sizes = SIZES['quick' if args.quick else 'full']
    core = source_core()
    import pytracik
    import roboticstoolbox as rtb
    began = time.perf_counter()
    rng = np.random.default_rng(2026)
    goals, sections = [], []
    for spec in ARMS:
        sections.append(arm_section(core, (pytracik, rtb), spec, sizes, rng, goals))
        print(f'bench_ik_protocol: {spec[0]} done', flush=True)
    rows = [(name, measured, goal, 'yes' if met else '**no**')
            for name, measured, goal, met in goals]
    met = statistics.mean(1.0 if row[3] == 'yes' else 0.0 for row in rows)
    text = '\n\n'.join([
        "## Inverse kinematics by TRAC-IK's protocol",
        f'Generated by `bench/bench_ik_protocol.py` in {time.perf_counter() - began:.0f} s. '
        + ' '.join(__doc__.split('\n\n')[1].split()),
        ' '.join(__doc__.split('\n\n')[2].split()),
        '### Targets', table(('target', 'measured', 'goal', 'met'), rows),
        f'{met:.0%} of the goals met.', *sections]) + '\n'
    write_results(args, 'ik_protocol.md', text)


if __name__ == '__main__':
    main()
