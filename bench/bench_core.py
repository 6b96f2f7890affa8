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
Core benchmarks: pose_tools.core against scipy, transforms3d, roboticstoolbox, pinocchio, OpenCV.

A report, never a pass/fail test. Every comparison runs ours and the peer in the same
process, interleaved (ours, peer, ours, peer, ...), and reports the median of the repeats and
the ratio of the medians (ours / peer; below 1 means faster). Single-call rows time a loop
of calls per repeat. Writes bench/results/core.md and the plots bench/fk_scaling.png and
bench/projection_scaling.png (or into --out), and prints the tables.

Usage: python bench/bench_core.py [--quick] [--out DIR]
"""

import argparse
import datetime
import importlib
import itertools
import math
import os
import pathlib
import platform
import statistics
import sys
import time
import warnings

import numpy as np
from report import cpu_model

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent

# Full run and --quick (a smoke run of the same code on small sizes).
SIZES = {
    'full': {'batch': 1_000_000, 'loop': 10_000, 'repeats': 9, 'fk_batch': 100_000,
             'cam': 1_000_000, 'backproject': 100_000, 'links': (2, 4, 6, 8, 10, 15, 20, 25, 30),
             'fk_scaling_batch': 10_000, 'fk_loop': 2_000,
             'projection': (10, 100, 1_000, 10_000, 100_000, 1_000_000, 10_000_000)},
    'quick': {'batch': 5_000, 'loop': 200, 'repeats': 3, 'fk_batch': 2_000, 'cam': 5_000,
              'backproject': 500, 'links': (2, 6), 'fk_scaling_batch': 200, 'fk_loop': 50,
              'projection': (10, 1_000)},
}
PROJECTION_CHUNK = 1_000_000  # larger N is timed as chunks of this many points (memory)
CV2_MAX_REPEATED = 1_000_000  # cv2 above this N runs once (it takes seconds)

EXPLANATIONS = {
    'batch quaternion -> matrix': (
        'Blocks of 8192 items keep the temporaries in cache and a scratch + one transposing '
        'copy writes the (N, 3, 3) output; what remains is ~24 numpy passes of the formula '
        'and the first touch of the 72 MB result, which scipy pays too. The ratio sits near '
        "0.85-1.0 and moves with the machine's noise."),
    'projection pinhole': (
        'About 16 numpy passes per block of 16384 points (depth copy, reciprocal, two '
        'multiplies and adds per pixel coordinate, 7 comparisons for in_image) plus the '
        'first touch of 26 MB of fresh output; ~9 ns/point in an isolated run, 10-11 in '
        'the full run after the other sections have churned memory (transparent huge '
        'pages with direct compaction). At 10,000-100,000 points it is ~5.5 ns/point.'),
    'FK single UR5e': (
        'One configuration runs the float path of the one walker (evaluation.walk: per link a '
        'cos, a sin and ~20 float operations, ~0.45 us a link in CPython) and builds the '
        '(4, 4) result (~0.7 us); ~4.3 us in a quiet run, ~5.3-5.6 us on a slower day (as on '
        '2026-12-16, before and after #10 alike).'),
}


# --------------------------------------------------------------------------- timing

def interleaved(contenders, repeats, number=1):
    """Time each callable `number` times per repeat, interleaved; return median seconds/call."""
    samples = {name: [] for name in contenders}
    names = list(contenders)
    for repeat in range(repeats):
        order = names if repeat % 2 == 0 else names[::-1]
        for name in order:
            func = contenders[name]
            start = time.perf_counter()
            for _ in range(number):
                func()
            samples[name].append((time.perf_counter() - start) / number)
    return {name: statistics.median(values) for name, values in samples.items()}


def fmt_ns(seconds):
    return f'{seconds * 1e9:,.1f}'


def fmt_us(seconds):
    return f'{seconds * 1e6:,.2f}'


def table(header, rows):
    lines = ['| ' + ' | '.join(header) + ' |',
             '| ' + ' | '.join('---' if i == 0 else '---:' for i in range(len(header))) + ' |']
    lines += ['| ' + ' | '.join(str(cell) for cell in row) + ' |' for row in rows]
    return '\n'.join(lines)


class Report:
    """Collect the markdown sections and the target summary."""

    def __init__(self):
        self.sections = []
        self.targets = []  # (row, measured, target text, met)

    def add(self, title, text):
        self.sections.append(f'## {title}\n\n{text}\n')
        print(f'\n## {title}\n\n{text}')

    def target(self, row, measured, goal, met):
        self.targets.append((row, measured, goal, 'yes' if met else '**no**'))


# --------------------------------------------------------------------------- machine

def machine_section(libraries):
    cpu = cpu_model(platform.processor() or 'unknown')
    rows = [('CPU', cpu), ('cores', os.cpu_count()), ('Python', platform.python_version()),
            ('date', datetime.datetime.now().strftime('%Y-%m-%d %H:%M'))]
    for name, module in libraries.items():
        rows.append((name, getattr(module, '__version__', 'installed') if module else
                     'not installed'))
    if os.environ.get('OPENBLAS_CORETYPE'):
        rows.append(('OPENBLAS_CORETYPE', os.environ['OPENBLAS_CORETYPE']))
    return table(('item', 'value'), rows)


# --------------------------------------------------------------------------- rotations

def random_quaternions(rng, count):
    q = rng.normal(size=(count, 4))
    return q / np.linalg.norm(q, axis=1)[:, None]


def rotation_batches(core, scipy_rotation, sizes, report):
    rng = np.random.default_rng(1)
    count = sizes['batch']
    q = random_quaternions(rng, count)
    rotations = scipy_rotation.from_quat(q)
    R, rotvec, angles = rotations.as_matrix(), rotations.as_rotvec(), rotations.as_euler('xyz')
    cases = [
        ('quaternion -> matrix', 1.0, lambda: core.matrix_from_quaternion(q),
         lambda: scipy_rotation.from_quat(q).as_matrix()),
        ('matrix -> quaternion', 0.5, lambda: core.quaternion_from_matrix(R),
         lambda: scipy_rotation.from_matrix(R).as_quat()),
        ('quaternion -> Euler xyz', 0.5, lambda: core.euler_from_quaternion(q, 'xyz'),
         lambda: scipy_rotation.from_quat(q).as_euler('xyz')),
        ('quaternion -> Euler ZYZ', 0.5, lambda: core.euler_from_quaternion(q, 'ZYZ'),
         lambda: scipy_rotation.from_quat(q).as_euler('ZYZ')),
        ('Euler xyz -> quaternion', 0.2, lambda: core.quaternion_from_euler(angles, 'xyz'),
         lambda: scipy_rotation.from_euler('xyz', angles).as_quat()),
        ('rotation vector -> quaternion', 1.0,
         lambda: core.quaternion_from_rotation_vector(rotvec),
         lambda: scipy_rotation.from_rotvec(rotvec).as_quat()),
        ('quaternion -> rotation vector', 1.0,
         lambda: core.rotation_vector_from_quaternion(q),
         lambda: scipy_rotation.from_quat(q).as_rotvec()),
    ]
    rows = []
    for name, goal, ours, peer in cases:
        with warnings.catch_warnings():
            warnings.simplefilter('ignore', UserWarning)  # scipy's gimbal-lock warning
            medians = interleaved({'ours': ours, 'scipy': peer}, sizes['repeats'])
        ratio = medians['ours'] / medians['scipy']
        rows.append((name, fmt_ns(medians['ours'] / count), fmt_ns(medians['scipy'] / count),
                     f'{ratio:.2f}', f'<= {goal}'))
        report.target(f'batch {name}', f'{ratio:.2f}x scipy', f'<= {goal}x', ratio <= goal)
    report.add(f'Rotations, batch of N = {count:,} (vs scipy.spatial.transform.Rotation)',
               'Times per item, median of {} interleaved repeats; scipy validates (normalizes '
               'quaternions, checks matrices) as we do.\n\n'.format(sizes['repeats'])
               + table(('conversion', 'ours (ns/item)', 'scipy (ns/item)', 'ratio',
                        'target'), rows))


def rotation_singles(core, scipy_rotation, t3d, sizes, report):
    rng = np.random.default_rng(2)
    q = random_quaternions(rng, 1)[0]
    R = scipy_rotation.from_quat(q).as_matrix()
    q_wxyz = np.array([q[3], q[0], q[1], q[2]])
    cases = [
        ('q -> m', 'quaternion -> matrix', lambda: core.matrix_from_quaternion(q),
         lambda: scipy_rotation.from_quat(q).as_matrix(),
         (lambda: t3d.quaternions.quat2mat(q_wxyz)) if t3d else None, 'quat2mat'),
        ('m -> q', 'matrix -> quaternion', lambda: core.quaternion_from_matrix(R),
         lambda: scipy_rotation.from_matrix(R).as_quat(),
         (lambda: t3d.quaternions.mat2quat(R)) if t3d else None, 'mat2quat'),
        ('q -> Euler', 'quaternion -> Euler xyz', lambda: core.euler_from_quaternion(q, 'xyz'),
         lambda: scipy_rotation.from_quat(q).as_euler('xyz'),
         (lambda: t3d.euler.quat2euler(q_wxyz, 'sxyz')) if t3d else None, 'quat2euler'),
    ]
    rows = []
    for key, name, ours, scipy_call, t3d_call, t3d_name in cases:
        contenders = {'ours': ours, 'scipy': scipy_call}
        if t3d_call:
            contenders['t3d'] = t3d_call
        medians = interleaved(contenders, sizes['repeats'], sizes['loop'])
        vs_scipy = medians['scipy'] / medians['ours']
        vs_t3d = medians['t3d'] / medians['ours'] if t3d_call else None
        rows.append((name, fmt_us(medians['ours']), fmt_us(medians['scipy']),
                     f'{vs_scipy:.1f}x',
                     f'{fmt_us(medians["t3d"])} ({t3d_name})' if t3d_call else 'n/a',
                     f'{vs_t3d:.1f}x' if t3d_call else 'n/a'))
    report.add(f'Rotations, one per call (loop of {sizes["loop"]:,} calls)',
               'A (4,) / (3, 3) float64 array per call; median of {} interleaved repeats. '
               'Speed-ups are peer / ours.\n\n'.format(sizes['repeats'])
               + table(('conversion', 'ours (us)', 'scipy (us)', 'vs scipy',
                        'transforms3d (us)', 'vs transforms3d'), rows))


def more_singles(core, scipy_rotation, t3d, sizes, report):
    """One call of the other everyday functions against the closest peer call (no target)."""
    rng = np.random.default_rng(3)
    q, q2 = random_quaternions(rng, 2)
    R = scipy_rotation.from_quat(q).as_matrix()
    wxyz, wxyz2 = (np.array([p[3], p[0], p[1], p[2]]) for p in (q, q2))
    v, axis = rng.normal(size=3), np.array([0.0, 0.6, 0.8])
    T = core.transform_from(R, v)
    point = np.append(v, 1.0)
    cases = [  # (ours, what, peer, peer call)
        ('quaternion_multiply', lambda: core.quaternion_multiply(q, q2), 'transforms3d qmult',
         (lambda: t3d.quaternions.qmult(wxyz, wxyz2)) if t3d else None),
        ('quaternion_inverse', lambda: core.quaternion_inverse(q), 'transforms3d qinverse',
         (lambda: t3d.quaternions.qinverse(wxyz)) if t3d else None),
        ('rotate_vectors', lambda: core.rotate_vectors(q, v), 'transforms3d rotate_vector',
         (lambda: t3d.quaternions.rotate_vector(v, wxyz)) if t3d else None),
        ('quaternion_from_rpy', lambda: core.quaternion_from_rpy(0.1, 0.2, 0.3),
         'transforms3d euler2quat', (lambda: t3d.euler.euler2quat(0.1, 0.2, 0.3, 'sxyz'))
         if t3d else None),
        ('euler_from_matrix xyz', lambda: core.euler_from_matrix(R, 'xyz'),
         'transforms3d mat2euler', (lambda: t3d.euler.mat2euler(R, 'sxyz')) if t3d else None),
        ('axis_angle_from_matrix', lambda: core.axis_angle_from_matrix(R),
         'transforms3d mat2axangle', (lambda: t3d.axangles.mat2axangle(R)) if t3d else None),
        ('quaternion_from_axis_angle', lambda: core.quaternion_from_axis_angle(axis, 0.3),
         'transforms3d axangle2quat', (lambda: t3d.quaternions.axangle2quat(axis, 0.3))
         if t3d else None),
        ('matrix_from_rotation_vector', lambda: core.matrix_from_rotation_vector(v),
         'scipy from_rotvec().as_matrix()',
         lambda: scipy_rotation.from_rotvec(v).as_matrix()),
        ('quaternion_angular_distance', lambda: core.quaternion_angular_distance(q, q2),
         'scipy (inv(a) * b).magnitude()',
         lambda: (scipy_rotation.from_quat(q).inv() * scipy_rotation.from_quat(q2)).magnitude()),
        ('invert_transform', lambda: core.invert_transform(T), 'numpy linalg.inv',
         lambda: np.linalg.inv(T)),
        ('apply_transform', lambda: core.apply_transform(T, v), 'numpy T @ [p, 1]',
         lambda: (T @ point)[:3]),
    ]
    # A new matrix every call (kept beside the same-matrix rows for the before/after).
    fresh_T = [core.transform_from(scipy_rotation.random(random_state=k).as_matrix(), v)
               for k in range(64)]
    fresh_R = [T_k[:3, :3].copy() for T_k in fresh_T]
    fresh = {'T': itertools.cycle(fresh_T), 'R': itertools.cycle(fresh_R)}
    cases += [
        ('quaternion_from_matrix, a new R each call',
         lambda: core.quaternion_from_matrix(next(fresh['R'])), 'transforms3d mat2quat',
         (lambda: t3d.quaternions.mat2quat(next(fresh['R']))) if t3d else None),
        ('invert_transform, a new T each call', lambda: core.invert_transform(next(fresh['T'])),
         'numpy linalg.inv', lambda: np.linalg.inv(next(fresh['T']))),
        ('apply_transform, a new T each call',
         lambda: core.apply_transform(next(fresh['T']), v), 'numpy T @ [p, 1]',
         lambda: (next(fresh['T']) @ point)[:3]),
    ]
    rows = []
    for name, ours, peer_name, peer in cases:
        if peer is None:
            continue
        medians = interleaved({'ours': ours, 'peer': peer}, sizes['repeats'], sizes['loop'])
        speed_up = medians['peer'] / medians['ours']
        rows.append((name, fmt_us(medians['ours']), peer_name, fmt_us(medians['peer']),
                     f'{speed_up:.2f}x'))
    report.add(f'More functions, one per call (loop of {sizes["loop"]:,} calls)',
               'Everyday single calls against the closest call of a peer; ours validate their '
               'input (the peers mostly do not) and return the same bits as a batch row. '
               'Speed-ups are peer / ours. Every call checks its input; the rows "a new R / T '
               'each call" cycle through 64 matrices (before issue #23 a repeated matrix skipped '
               'its check). The single-call goals against transforms3d are retired (issue #23): '
               'a single call is a batch of one through the same formula.\n\n'
               + table(('function', 'ours (us)', 'peer', 'peer (us)', 'speed-up'), rows))


# --------------------------------------------------------------------------- kinematics

def rtb_robot(rtb, chain):
    """Build a roboticstoolbox DHRobot of a chain (trailing fixed links become its tool)."""
    from spatialmath import SE3
    modified = chain.convention == 'modified'
    links, tool = [], np.eye(4)
    kinds = list(chain.joint_types)
    last_movable = max(i for i, kind in enumerate(kinds) if kind != 'fixed')
    for i, kind in enumerate(kinds):
        a, alpha, d, theta = (float(chain.a[i]), float(chain.alpha[i]), float(chain.d[i]),
                              float(chain.theta[i]))
        if kind == 'fixed':
            if i < last_movable:
                raise ValueError('only trailing fixed links are supported')
            fixed = type(chain)(a=[a], alpha=[alpha], d=[d], theta=[theta],
                                joint_types=['fixed'], convention=chain.convention)
            tool = tool @ fixed.forward_kinematics(np.zeros(0))
            continue
        j = len(links)
        limits = (float(chain.lower_limits[j]), float(chain.upper_limits[j]))
        qlim = limits if all(map(math.isfinite, limits)) else None  # the IK bench uses them
        if kind == 'revolute':
            cls = rtb.RevoluteMDH if modified else rtb.RevoluteDH
            links.append(cls(a=a, alpha=alpha, d=d, offset=theta, qlim=qlim))
        else:
            cls = rtb.PrismaticMDH if modified else rtb.PrismaticDH
            links.append(cls(a=a, alpha=alpha, theta=theta, offset=d, qlim=qlim))
    robot = rtb.DHRobot(links, base=SE3(chain.base_transform, check=False),
                        tool=SE3(tool @ chain.tool_transform, check=False))
    return robot, robot.ets()


def kinematics(core, rtb, sizes, report):
    rng = np.random.default_rng(3)
    rows, batch_rows = [], []
    for preset in ('ur5e', 'panda'):
        chain = core.chain_from_preset(preset)
        robot, ets = rtb_robot(rtb, chain)
        q = rng.uniform(-1.5, 1.5, chain.n_joints)
        Q = rng.uniform(-1.5, 1.5, (sizes['fk_batch'], chain.n_joints))
        error = max(np.abs(robot.fkine(q).A - chain.forward_kinematics(q)).max(),
                    np.abs(ets.eval(Q[:100]) - chain.forward_kinematics(Q[:100])).max())
        medians = interleaved({'ours': lambda: chain.forward_kinematics(q),
                               'ets': lambda: ets.eval(q),
                               'fkine': lambda: robot.fkine(q)},
                              sizes['repeats'], sizes['fk_loop'])
        rows.append((f'{preset} ({chain.n_joints}-DOF)', fmt_us(medians['ours']),
                     fmt_us(medians['ets']), f'{medians["ets"] / medians["ours"]:.1f}x',
                     fmt_us(medians['fkine']), f'{medians["fkine"] / medians["ours"]:.0f}x',
                     f'{error:.1e}'))
        if preset == 'ur5e':
            report.target('FK single UR5e', f'{fmt_us(medians["ours"])} us', '<= 5 us',
                          medians['ours'] <= 5e-6)
        batch = interleaved({'ours': lambda: chain.forward_kinematics(Q),
                             'ets': lambda: ets.eval(Q)}, sizes['repeats'])
        ratio = batch['ours'] / batch['ets']
        batch_rows.append((f'{preset}, N = {len(Q):,}', fmt_ns(batch['ours'] / len(Q)),
                           fmt_ns(batch['ets'] / len(Q)), f'{ratio:.2f}'))
        report.target(f'FK batch {preset} per configuration', f'{ratio:.2f}x ets().eval(Q)',
                      '<= 1.0x', ratio <= 1.0)
    report.add('Forward kinematics (vs roboticstoolbox-python on the same DH tables)',
               f'One configuration per call (loop of {sizes["fk_loop"]:,}); `ets` is '
               "rtb's C `ets().eval(q)`, `fkine` its Python `DHRobot.fkine(q)`. Max "
               'difference from rtb over the test configurations in the last column.\n\n'
               + table(('chain', 'ours (us)', 'ets (us)', 'vs ets', 'fkine (us)', 'vs fkine',
                        'max |diff|'), rows)
               + '\n\nBatches, time per configuration (ratio ours / ets):\n\n'
               + table(('batch', 'ours (ns/config)', 'ets (ns/config)', 'ratio'), batch_rows))


#: The URDF chains of the vendored robots (test/data/urdf): (label, file, base, tip).
URDF_CHAINS = (('panda', 'panda.urdf', 'panda_link0', 'panda_hand'),
               ('ur5', 'ur5_robot.urdf', 'base_link', 'tool0'),
               ('xarm7', 'xarm7.urdf', 'link_base', 'link_eef'),
               ('kinova', 'kinova.urdf', 'j2s6s200_link_base', 'j2s6s200_end_effector'))
URDF_DIR = ROOT / 'test' / 'data' / 'urdf'
#: Goals of the issue "URDF robots": ours / pinocchio at most these.
URDF_GOAL_SINGLE, URDF_GOAL_BATCH = 2.0, 0.5


def urdf_configurations(chain, rng, count):
    """Return (count, n_joints) joint values within the limits (+-pi where unlimited)."""
    low = np.where(np.isfinite(chain.lower_limits), chain.lower_limits, -math.pi)
    high = np.where(np.isfinite(chain.upper_limits), chain.upper_limits, math.pi)
    return rng.uniform(low, high, (count, chain.n_joints))


class PinocchioChain:
    """
    pinocchio's model of a URDF file, fed the joint values of our chain of it.

    pin.buildModelFromUrdf reads mimic joints as ordinary joints (its default mimic=False):
    their values are set from the mimic formula. A continuous joint is (cos, sin) in q.
    Joints that drive nothing on the chain keep pin.neutral's value.
    """

    def __init__(self, pin, path, model, chain):
        self.pin, self.model = pin, pin.buildModelFromUrdf(str(path))
        self.data = self.model.createData()
        self.base, self.tip = (self.model.getFrameId(name, pin.BODY) for name in
                               (chain.base_frame, chain.tip_frame))
        variable = {name: k for k, name in enumerate(chain.joint_names)}
        drivers = model.drivers
        self.columns = []  # (idx_q, nq, chain variable, multiplier, offset)
        for i in range(1, self.model.njoints):
            joint = self.model.joints[i]
            driver, mult, offset = drivers.get(self.model.names[i], (None, 1.0, 0.0))
            if joint.nq and driver in variable:  # nq 0: a JointModelMimic (mimic=True)
                self.columns.append((joint.idx_q, joint.nq, variable[driver], mult, offset))

    def configurations(self, Q):
        """Return pinocchio's (N, nq) configurations of our (N, n_joints) joint values."""
        out = np.tile(self.pin.neutral(self.model), (len(Q), 1))
        for index, nq, k, mult, offset in self.columns:
            value = mult * Q[:, k] + offset
            if nq == 2:
                out[:, index], out[:, index + 1] = np.cos(value), np.sin(value)
            else:
                out[:, index] = value
        return out

    def single(self, q):
        """Return the timed call: the tip placement (4, 4) in the world at pinocchio's q."""
        model, data, tip = self.model, self.data, self.tip
        forward, update, placements = self.pin.forwardKinematics, \
            self.pin.updateFramePlacement, data.oMf

        def call():
            forward(model, data, q)
            update(model, data, tip)
            return placements[tip].homogeneous
        return call

    def loop(self, qs, out):
        """Write the tip placement of every configuration of qs into out (N, 4, 4)."""
        pin, model, data, tip = self.pin, self.model, self.data, self.tip
        forward, update, placements = pin.forwardKinematics, pin.updateFramePlacement, data.oMf
        for k, q in enumerate(qs):
            forward(model, data, q)
            update(model, data, tip)
            out[k] = placements[tip].homogeneous
        return out

    def in_base(self, q):
        """Return the tip in the chain's base frame at pinocchio's q (for the difference)."""
        self.pin.framesForwardKinematics(self.model, self.data, q)
        placements = self.data.oMf
        return np.linalg.solve(placements[self.base].homogeneous,
                               placements[self.tip].homogeneous)


def urdf_timings(chain, peer, sizes, rng):
    """Return (single medians, batch medians, max |diff|) of our chain and pinocchio's."""
    Q = urdf_configurations(chain, rng, sizes['fk_batch'])
    pin_Q = peer.configurations(Q)
    q, pin_q = Q[0].copy(), pin_Q[0].copy()
    qs, out = list(pin_Q), np.empty((len(Q), 4, 4))
    checked = min(len(Q), 100)
    ours = chain.forward_kinematics(Q[:checked])
    error = max(float(np.abs(ours[k] - peer.in_base(pin_Q[k])).max()) for k in range(checked))
    single = interleaved({'ours': lambda: chain.forward_kinematics(q),
                          'pinocchio': peer.single(pin_q)},
                         sizes['repeats'], sizes['fk_loop'])
    batch = interleaved({'ours': lambda: chain.forward_kinematics(Q),
                         'pinocchio': lambda: peer.loop(qs, out)}, sizes['repeats'])
    return single, {name: value / len(Q) for name, value in batch.items()}, error


def urdf_kinematics(core, pin, sizes, report):
    """FK of the vendored URDF chains against pinocchio, single calls and batches."""
    if pin is None:
        report.add('Forward kinematics of URDF chains (vs pinocchio)',
                   'pinocchio (`pip install pin`) is not installed: not measured.')
        return
    rng = np.random.default_rng(8)
    rows = []
    for label, name, base, tip in URDF_CHAINS:
        path = URDF_DIR / name
        model = core.parse_urdf(path.read_text())
        chain = model.chain(base, tip)
        single, batch, error = urdf_timings(chain, PinocchioChain(pin, path, model, chain),
                                            sizes, rng)
        single_ratio = single['ours'] / single['pinocchio']
        batch_ratio = batch['ours'] / batch['pinocchio']
        rows.append((f'{label} ({chain.n_joints}-DOF, {base} -> {tip})', fmt_us(single['ours']),
                     fmt_us(single['pinocchio']), f'{single_ratio:.2f}', fmt_ns(batch['ours']),
                     fmt_ns(batch['pinocchio']), f'{batch_ratio:.2f}', f'{error:.1e}'))
        report.target(f'FK single {label} URDF', f'{single_ratio:.2f}x pinocchio single',
                      f'<= {URDF_GOAL_SINGLE:g}x', single_ratio <= URDF_GOAL_SINGLE)
        report.target(f'FK batch {label} URDF per configuration',
                      f'{batch_ratio:.2f}x pinocchio loop', f'<= {URDF_GOAL_BATCH:g}x',
                      batch_ratio <= URDF_GOAL_BATCH)
    report.add('Forward kinematics of URDF chains (vs pinocchio)',
               'Our `parse_urdf(text).chain(base, tip)` against pinocchio '
               f'{pin.__version__} (`buildModelFromUrdf(path)`; per configuration '
               '`forwardKinematics`, `updateFramePlacement` of the tip frame and '
               '`oMf[tip].homogeneous`) on the vendored URDFs of test/data/urdf. Single: one '
               f'configuration per call (loop of {sizes["fk_loop"]:,}); batch: ours one '
               f'`forward_kinematics(Q)` of N = {sizes["fk_batch"]:,} configurations, '
               'pinocchio a Python loop over them writing each pose into an (N, 4, 4) array '
               '(its q converted beforehand: continuous joints as cos, sin; mimic joints set '
               f'from their formula); median of {sizes["repeats"]} interleaved repeats, ratios '
               f'ours / pinocchio (goals <= {URDF_GOAL_SINGLE:g}x single, '
               f'<= {URDF_GOAL_BATCH:g}x batch). Max difference of the tip pose in the base '
               'frame over 100 configurations in the last column.\n\n'
               + table(('chain', 'ours single (us)', 'pinocchio single (us)', 'ratio',
                        'ours batch (ns/config)', 'pinocchio loop (ns/config)', 'ratio',
                        'max |diff|'), rows))


def random_chain(core, links, rng):
    return core.DHChain(a=rng.uniform(-0.5, 0.5, links),
                        alpha=rng.uniform(-math.pi, math.pi, links),
                        d=rng.uniform(-0.5, 0.5, links), theta=rng.uniform(-1, 1, links),
                        joint_types=['revolute'] * links)


def fk_scaling(core, rtb, sizes, report):
    rng = np.random.default_rng(4)
    results = []
    for links in sizes['links']:
        chain = random_chain(core, links, rng)
        _, ets = rtb_robot(rtb, chain)
        q = rng.uniform(-3, 3, links)
        Q = rng.uniform(-3, 3, (sizes['fk_scaling_batch'], links))
        single = interleaved({'ours': lambda: chain.forward_kinematics(q),
                              'ets': lambda: ets.eval(q)}, sizes['repeats'], sizes['fk_loop'])
        batch = interleaved({'ours': lambda: chain.forward_kinematics(Q),
                             'ets': lambda: ets.eval(Q)}, sizes['repeats'])
        results.append((links, single['ours'], single['ets'], batch['ours'] / len(Q),
                        batch['ets'] / len(Q)))
    rows = [(links, fmt_us(a), fmt_us(b), f'{a / b:.2f}', fmt_ns(c), fmt_ns(d), f'{c / d:.2f}')
            for links, a, b, c, d in results]
    report.add('FK scaling with the number of links (random revolute standard-DH chains)',
               f'Single call (loop of {sizes["fk_loop"]:,}) and batch of '
               f'{sizes["fk_scaling_batch"]:,} configurations; ratios ours / rtb ets.\n\n'
               + table(('links', 'ours single (us)', 'ets single (us)', 'ratio',
                        'ours batch (ns/config)', 'ets batch (ns/config)', 'ratio'), rows))
    return results


# --------------------------------------------------------------------------- camera

def cameras(core):
    kwargs = {'fx': 600.0, 'fy': 590.0, 'cx': 320.0, 'cy': 240.0, 'width': 640, 'height': 480}
    return {
        'pinhole': core.camera_from_intrinsics(**kwargs, distortion_model='none'),
        'plumb_bob': core.camera_from_intrinsics(**kwargs, d=[-0.2, 0.05, 1e-3, -1e-3, 0.01]),
        'rational_polynomial': core.camera_from_intrinsics(
            **kwargs, distortion_model='rational_polynomial',
            d=[-0.2, 0.05, 1e-3, -1e-3, 0.01, 0.02, 0.005, 0.001]),
        'equidistant': core.camera_from_intrinsics(**kwargs, distortion_model='equidistant',
                                                   d=[0.02, -0.005, 1e-3, -1e-4]),
    }


def camera_points(rng, count):
    points = rng.uniform(-0.4, 0.4, (count, 3))
    points[:, 2] = rng.uniform(1.0, 5.0, count)
    points[:, :2] *= points[:, 2:]
    return points


def cv2_projector(cv2, camera):
    K = np.array(camera.K)
    zero = np.zeros(3)
    if camera.distortion_model == 'equidistant':
        D = np.array(camera.D)
        return lambda pts: cv2.fisheye.projectPoints(pts.reshape(-1, 1, 3), zero, zero, K, D)
    D = np.array(camera.D) if camera.distortion_model != 'none' else np.zeros(5)
    return lambda pts: cv2.projectPoints(pts, zero, zero, K, D)


def cv2_undistorter(cv2, camera):
    K = np.array(camera.K)
    criteria = (cv2.TERM_CRITERIA_COUNT + cv2.TERM_CRITERIA_EPS, 100, 1e-12)
    if camera.distortion_model == 'equidistant':
        D = np.array(camera.D)
        return lambda uv: cv2.fisheye.undistortPoints(uv.reshape(-1, 1, 2), K, D,
                                                      criteria=criteria)
    D = np.array(camera.D) if camera.distortion_model != 'none' else np.zeros(5)
    return lambda uv: cv2.undistortPoints(uv.reshape(-1, 1, 2), K, D, criteria=criteria)


def camera_section(core, cv2, sizes, report):
    rng = np.random.default_rng(5)
    count = sizes['cam']
    points = camera_points(rng, count)
    T = np.eye(4)
    T[:3, 3] = (0.05, -0.02, 0.1)
    goals = {'pinhole': 10.0, 'plumb_bob': 50.0}
    rows = []
    for name, camera in cameras(core).items():
        project = cv2_projector(cv2, camera)
        ours = core.project_points(camera, points)[0]
        theirs = project(points)[0].reshape(-1, 2)
        error = np.abs(ours - theirs).max()
        medians = interleaved({'ours': lambda: core.project_points(camera, points),
                               'cv2': lambda: project(points)}, sizes['repeats'])
        per_point = medians['ours'] / count
        rows.append((name, fmt_ns(per_point), fmt_ns(medians['cv2'] / count),
                     f'{medians["ours"] / medians["cv2"]:.3f}', f'{error:.1e}',
                     f'<= {goals[name]:g}' if name in goals else ''))
        if name in goals:
            report.target(f'projection {name}', f'{per_point * 1e9:.1f} ns/point',
                          f'<= {goals[name]:g} ns/point', per_point * 1e9 <= goals[name])
    pinhole = cameras(core)['pinhole']
    with_t = interleaved({'ours': lambda: core.project_points(pinhole, points, T)},
                         sizes['repeats'])['ours']
    rows.append(('pinhole, world points + T_camera_world', fmt_ns(with_t / count), '', '', '',
                 ''))
    back_rows = []
    pixels_count = sizes['backproject']
    for name, camera in cameras(core).items():
        uv = core.project_points(camera, camera_points(rng, pixels_count))[0]
        undistort = cv2_undistorter(cv2, camera)
        rays = core.backproject_pixels(camera, uv)[0]
        theirs = undistort(uv).reshape(-1, 2)
        error = np.abs(rays[:, :2] / rays[:, 2:] - theirs).max()
        medians = interleaved({'ours': lambda: core.backproject_pixels(camera, uv),
                               'cv2': lambda: undistort(uv)}, sizes['repeats'])
        back_rows.append((name, fmt_ns(medians['ours'] / pixels_count),
                          fmt_ns(medians['cv2'] / pixels_count),
                          f'{medians["ours"] / medians["cv2"]:.3f}', f'{error:.1e}'))
    report.add(f'Camera projection, N = {count:,} points (vs cv2.projectPoints)',
               'Camera-frame points, ours `project_points(camera, points)` (pixels, depth, '
               'in_front, in_image) vs `cv2.projectPoints(points, 0, 0, K, D)` '
               '(`cv2.fisheye.projectPoints` for equidistant; OpenCV ignores skew, here 0). '
               f'Median of {sizes["repeats"]} interleaved repeats; max pixel difference in '
               'the last but one column.\n\n'
               + table(('model', 'ours (ns/point)', 'cv2 (ns/point)', 'ratio', 'max |du|',
                        'target'), rows)
               + f'\n\nBack-projection to unit rays with undistortion, N = {pixels_count:,} '
               'pixels: ours `backproject_pixels(camera, uv)` (Newton to 1e-12, at most 100 '
               'iterations) vs `cv2.undistortPoints` with the same criteria '
               '(`cv2.fisheye.undistortPoints` for equidistant, whose epsilon is on the angle); '
               'the difference is in normalized coordinates.\n\n'
               + table(('model', 'ours (ns/pixel)', 'cv2 (ns/pixel)', 'ratio',
                        'max |diff|'), back_rows))


def projection_scaling(core, cv2, sizes, report):
    rng = np.random.default_rng(6)
    models = cameras(core)
    chosen = ('pinhole', 'plumb_bob')
    base = camera_points(rng, min(max(sizes['projection']), PROJECTION_CHUNK))
    results = []
    for count in sizes['projection']:
        chunks = max(1, count // PROJECTION_CHUNK)
        points = base[:min(count, PROJECTION_CHUNK)]
        number = max(1, 100_000 // count)
        contenders = {}
        for name in chosen:
            camera = models[name]
            contenders[name] = (lambda camera=camera: [core.project_points(camera, points)
                                                       for _ in range(chunks)])
        project = cv2_projector(cv2, models['plumb_bob'])
        cv2_call = (lambda: [project(points) for _ in range(chunks)])
        repeats = sizes['repeats'] if count <= CV2_MAX_REPEATED else 3
        medians = interleaved(contenders, repeats, number)
        medians['cv2'] = interleaved({'cv2': cv2_call},
                                     repeats if count <= CV2_MAX_REPEATED else 1,
                                     number)['cv2']
        results.append((count, {name: value / count for name, value in medians.items()}))
    rows = [(f'{count:,}', *(fmt_ns(values[name]) for name in chosen + ('cv2',)))
            for count, values in results]
    report.add('Projection scaling with N',
               f'ns per point; N above {PROJECTION_CHUNK:,} is projected as chunks of '
               f'{PROJECTION_CHUNK:,} points (memory); cv2 (plumb_bob) above '
               f'{CV2_MAX_REPEATED:,} points runs once.\n\n'
               + table(('N', 'ours pinhole', 'ours plumb_bob', 'cv2 plumb_bob'), rows))
    return results


# --------------------------------------------------------------------------- plots

def plots(fk_results, projection_results, out_dir):
    try:
        import matplotlib
        matplotlib.use('Agg')
        from matplotlib import pyplot
    except ImportError:
        return 'matplotlib is not installed: no plots.'
    figure, (left, right) = pyplot.subplots(1, 2, figsize=(10, 4))
    links = [r[0] for r in fk_results]
    left.plot(links, [r[1] * 1e6 for r in fk_results], 'o-', label='pose_tools')
    left.plot(links, [r[2] * 1e6 for r in fk_results], 's--', label='rtb ets().eval(q)')
    left.set(xlabel='links', ylabel='us per call', title='FK, one configuration')
    right.plot(links, [r[3] * 1e9 for r in fk_results], 'o-', label='pose_tools')
    right.plot(links, [r[4] * 1e9 for r in fk_results], 's--', label='rtb ets().eval(Q)')
    right.set(xlabel='links', ylabel='ns per configuration', title='FK, batch')
    for axes in (left, right):
        axes.grid(True, alpha=0.3)
        axes.legend()
    figure.tight_layout()
    figure.savefig(out_dir / 'fk_scaling.png', dpi=100)
    pyplot.close(figure)
    figure, axes = pyplot.subplots(figsize=(6, 4))
    counts = [r[0] for r in projection_results]
    for name, style in (('pinhole', 'o-'), ('plumb_bob', 's-'), ('cv2', '^--')):
        label = 'cv2.projectPoints (plumb_bob)' if name == 'cv2' else f'pose_tools {name}'
        axes.loglog(counts, [r[1][name] * 1e9 for r in projection_results], style, label=label)
    axes.set(xlabel='points per call (N)', ylabel='ns per point', title='Projection')
    axes.grid(True, which='both', alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(out_dir / 'projection_scaling.png', dpi=100)
    pyplot.close(figure)
    return 'Plots: `fk_scaling.png`, `projection_scaling.png`.'


# --------------------------------------------------------------------------- main

def optional(name):
    try:
        return importlib.import_module(name)
    except ImportError:
        return None


def arguments(description, written, argv=None):
    """Parse ``--quick`` and ``--out`` of a benchmark script that writes ``written``."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument('--quick', action='store_true', help='a short smoke run (small sizes)')
    parser.add_argument('--out', type=pathlib.Path, default=None,
                        help=f'directory of {written} (default: bench/results and bench/)')
    return parser.parse_args(argv)


def write_results(args, name, text):
    """Write a report ``name`` into ``--out`` (default bench/results) and say where."""
    out = args.out or HERE / 'results'
    out.mkdir(parents=True, exist_ok=True)
    (out / name).write_text(text)
    print(f'wrote {out / name}')


def source_core():
    """Import pose_tools.core of the source tree this bench/ belongs to."""
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    return importlib.import_module('pose_tools.core')


def main(argv=None):
    args = arguments(__doc__.splitlines()[1], 'core.md and the plots', argv)
    sizes = SIZES['quick' if args.quick else 'full']
    core = source_core()
    import cv2
    import roboticstoolbox as rtb
    import scipy
    from scipy.spatial.transform import Rotation
    t3d, pin = optional('transforms3d'), optional('pinocchio')
    libraries = {'numpy': np, 'scipy': scipy, 'opencv (cv2)': cv2, 'roboticstoolbox-python': rtb,
                 'transforms3d': t3d, 'pinocchio': pin}
    started = time.perf_counter()
    report = Report()
    report.add('Machine', machine_section(libraries))
    rotation_batches(core, Rotation, sizes, report)
    rotation_singles(core, Rotation, t3d, sizes, report)
    more_singles(core, Rotation, t3d, sizes, report)
    kinematics(core, rtb, sizes, report)
    urdf_kinematics(core, pin, sizes, report)
    fk_results = fk_scaling(core, rtb, sizes, report)
    camera_section(core, cv2, sizes, report)
    projection_results = projection_scaling(core, cv2, sizes, report)
    results_dir = args.out or HERE / 'results'
    plot_dir = args.out or HERE
    results_dir.mkdir(parents=True, exist_ok=True)
    plot_note = plots(fk_results, projection_results, plot_dir)
    missed = [row for row, _, _, met in report.targets if met != 'yes']
    notes = [f'- **{key}**: {text}' for key, text in EXPLANATIONS.items()
             if any(row.startswith(key) for row in missed)]
    summary = table(('target', 'measured', 'goal', 'met'), report.targets)
    if notes:
        summary += '\n\nMissed targets, what was done and why they remain:\n\n' + '\n'.join(notes)
    elapsed = time.perf_counter() - started
    head = ('# Core benchmarks\n\nGenerated by `bench/bench_core.py{}` in {:.0f} s. Ratios are '
            'ours / peer in the same run (interleaved, medians of repeats) unless a column '
            'says "faster". The machine is noisy (stalls of 5-90 ms), so rows near their '
            'goal may flip between runs. {}\n').format(' --quick' if args.quick else '',
                                                       elapsed, plot_note)
    sections = [report.sections[0], f'## Targets\n\n{summary}\n'] + report.sections[1:]
    (results_dir / 'core.md').write_text(head + '\n' + '\n'.join(sections))
    print(f'\n## Targets\n\n{summary}\n\nwrote {results_dir / "core.md"} in {elapsed:.0f} s')
    return 0


if __name__ == '__main__':
    sys.exit(main())
