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
Inverse kinematics benchmarks: pose_tools.core.inverse_kinematics against roboticstoolbox.

For each preset (UR5e, Panda): random reachable targets (the forward kinematics of random
configurations inside the joint limits), solved from random seeds inside the limits by
ours one at a time, by ours as one batch, by roboticstoolbox-python's C++ ``ets().ik_LM``
and, on a subset, by its Python ``DHRobot.ikine_LM``. Every solution is checked the same
way: position error |p - p_target| [m], orientation error = angle of R_target^T R [rad], and
whether the joint values lie inside the limits. Writes bench/results/ik.md and
bench/ik_scaling.png (time and success against the number of joints).
"""

import math
import pathlib
import statistics
import sys
import time

from bench_core import arguments, random_chain, rtb_robot, source_core, table

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent

SIZES = {
    'full': {'targets': 10_000, 'per_call': 1000, 'ikine': 300, 'scaling_targets': 1000,
             'joints': (3, 4, 5, 6, 7, 8, 10), 'batch_repeats': 3, 'timeout_calls': 20},
    'quick': {'targets': 30, 'per_call': 10, 'ikine': 5, 'scaling_targets': 10,
              'joints': (3, 6), 'batch_repeats': 1, 'timeout_calls': 2},
}
#: Goals of issue #13.
SUCCESS_GOAL = 0.999
ERROR_GOAL = 1e-10
RATIO_GOAL = 0.5
BATCH_GOAL = 50e-6
#: Joint range of random targets and seeds for joints whose limits are infinite [rad, m].
OPEN_RANGE = math.pi


def sample_inside(chain, rng, count):
    """Return (count, n_joints) configurations drawn uniformly inside the joint limits."""
    lower = np.maximum(chain.lower_limits, -OPEN_RANGE)
    upper = np.minimum(chain.upper_limits, OPEN_RANGE)
    return rng.uniform(lower, upper, (count, chain.n_joints))


def pose_errors(chain, q, targets):
    """Return position [m] and orientation [rad] errors of FK(q) against the targets (scipy)."""
    from scipy.spatial.transform import Rotation
    reached = chain.forward_kinematics(q)
    position = np.linalg.norm(reached[..., :3, 3] - targets[..., :3, 3], axis=-1)
    relative = np.einsum('...ji,...jk->...ik', targets[..., :3, :3], reached[..., :3, :3])
    return position, Rotation.from_matrix(relative.reshape(-1, 3, 3)).magnitude()


def inside(chain, q):
    """Tell, per configuration, whether every joint value lies inside the limits."""
    return ((q >= chain.lower_limits) & (q <= chain.upper_limits)).all(axis=-1)


def summary(label, times, q, claimed, chain, targets, position_only=False):
    """Return one table row: success judged by the errors and the limits, times, errors."""
    position, orientation = pose_errors(chain, q, targets)
    within = inside(chain, q)
    solved = claimed & within & (position <= ERROR_GOAL) & \
        (position_only | (orientation <= ERROR_GOAL))
    times = np.asarray(times)
    ok_position = position[claimed] if claimed.any() else position
    ok_orientation = orientation[claimed] if claimed.any() else orientation
    return {
        'label': label, 'count': len(q), 'claimed': float(np.mean(claimed)),
        'solved': float(np.mean(solved)), 'inside': float(np.mean(within)),
        'median': float(np.median(times)), 'p99': float(np.percentile(times, 99)),
        'position': float(np.median(ok_position)), 'orientation': float(np.median(ok_orientation)),
        'max_position': float(np.max(ok_position)),
        'max_orientation': float(np.max(ok_orientation)),
    }


def ours_single(core, chain, targets, seeds, position_only=False):
    """Solve the targets one call each; return (times, q, success claimed)."""
    times, q, claimed = [], np.empty_like(seeds), np.empty(len(seeds), dtype=bool)
    for i in range(len(seeds)):
        begin = time.perf_counter()
        result = core.inverse_kinematics(chain, targets[i], seeds[i],
                                         position_only=position_only, seed=i)
        times.append(time.perf_counter() - begin)
        q[i], claimed[i] = result.q, result.success
    return times, q, claimed


def ours_batch(core, chain, targets, seeds, repeats, solver='auto'):
    """
    Solve the targets in one batch call, ``repeats`` times; return (seconds, q, success).

    The seconds are the median of the repeats (one call of ~0.5 s can meet a stall of the
    machine); every repeat gives the same answer (``seed=0``). ``solver`` is the core's.
    """
    elapsed = []
    for _ in range(repeats):
        begin = time.perf_counter()
        result = core.inverse_kinematics(chain, targets, seeds, seed=0, solver=solver)
        elapsed.append(time.perf_counter() - begin)
    return float(np.median(elapsed)), np.asarray(result.q), np.asarray(result.success,
                                                                       dtype=bool)


def solution(answer):
    """Return (q, success) of a roboticstoolbox IKSolution."""
    return answer.q, bool(answer.success)


def rtb_single(solve, targets, seeds, n_joints):
    """Time solve(T, seed) -> (q, success) per target; return (times, q, success)."""
    times, q, claimed = [], np.empty((len(seeds), n_joints)), np.empty(len(seeds), dtype=bool)
    for i in range(len(seeds)):
        begin = time.perf_counter()
        q[i], claimed[i] = solve(targets[i], seeds[i])
        times.append(time.perf_counter() - begin)
    return times, q, claimed


#: Targets a solver takes in a row before the other solver's turn in ``interleaved``.
CHUNK = 50


def interleaved(core, chain, solve, targets, seeds):
    """
    Time ours and solve(T, seed) -> (q, success) in turns of CHUNK targets, on the same ones.

    Return (our times, its times, its q, its success). The machine's speed drifts (here up to
    1.5x within a minute), and turns of ~20 ms make a drift move both alike, so their ratio
    is the same moment's; which goes first alternates. Turns, not single calls: one call of
    the other solver between two of ours leaves their caches cold (ours 10-15% slower).
    """
    ours, times, q = [], [], np.empty_like(seeds)
    claimed = np.empty(len(seeds), dtype=bool)
    for turn, begin in enumerate(range(0, len(seeds), CHUNK)):
        chunk = range(begin, min(begin + CHUNK, len(seeds)))
        for peer_turn in ((True, False) if turn % 2 else (False, True)):
            for i in chunk:
                start = time.perf_counter()
                if peer_turn:
                    q[i], claimed[i] = solve(targets[i], seeds[i])
                    times.append(time.perf_counter() - start)
                else:
                    core.inverse_kinematics(chain, targets[i], seeds[i], seed=i)
                    ours.append(time.perf_counter() - start)
    return ours, times, q, claimed


def preset_section(core, rtb, preset, sizes, rng, targets_out):
    """Time every solver on one preset; append its goal rows; return its markdown."""
    chain = core.chain_from_preset(preset)
    robot, ets = rtb_robot(rtb, chain)
    n = sizes['targets']
    targets = chain.forward_kinematics(sample_inside(chain, rng, n))
    seeds = sample_inside(chain, rng, n)
    rows = []
    times, q, claimed = ours_single(core, chain, targets, seeds)
    rows.append(summary('pose_tools, one target per call', times, q, claimed, chain, targets))
    solver = core.inverse_kinematics(chain, targets[0], seeds[0]).solver
    elapsed, q, claimed = ours_batch(core, chain, targets, seeds, sizes['batch_repeats'])
    rows.append(summary(f'pose_tools, one batch of {n:,} ({solver})', [elapsed / n], q,
                        claimed, chain, targets))
    elapsed, q, claimed = ours_batch(core, chain, targets, seeds, sizes['batch_repeats'],
                                     'numerical')
    batch = summary(f"pose_tools, one batch of {n:,} (solver='numerical')", [elapsed / n], q,
                    claimed, chain, targets)
    rows.append(batch)
    times, q, claimed = rtb_single(lambda T, q0: solution(ets.ik_LM(T, q0=q0)), targets, seeds,
                                   chain.n_joints)
    rows.append(summary('rtb ets.ik_LM, ETS built once (defaults: tol 1e-6)', times, q, claimed,
                        chain, targets))
    lm = rows[-1]
    times, q, claimed = rtb_single(lambda T, q0: solution(ets.ik_LM(T, q0=q0, tol=1e-20)), targets,
                                   seeds, chain.n_joints)
    rows.append(summary('rtb ets.ik_LM, ETS built once (tol 1e-20)', times, q, claimed, chain,
                        targets))
    paired = sizes['per_call']
    ours_paired, times, q, claimed = interleaved(
        core, chain, lambda T, q0: solution(robot.ets().ik_LM(T, q0=q0)), targets[:paired],
        seeds[:paired])
    rows.append(summary(f'rtb robot.ets().ik_LM (ETS built each call, {paired:,} targets, '
                        'interleaved with ours)', times, q, claimed, chain, targets[:paired]))
    per_call = rows[-1]
    k = sizes['ikine']
    times, q, claimed = rtb_single(lambda T, q0: solution(robot.ikine_LM(T, q0=q0)),
                                   targets[:k], seeds[:k], chain.n_joints)
    rows.append(summary(f'rtb DHRobot.ikine_LM (defaults, {k} targets)', times, q, claimed,
                        chain, targets[:k]))
    ours = rows[0]
    targets_out.append((f'IK {preset} success (errors <= 1e-10, inside limits)',
                        f'{ours["solved"]:.2%}', f'>= {SUCCESS_GOAL:.1%}',
                        ours['solved'] >= SUCCESS_GOAL))
    ratio = float(np.median(ours_paired)) / per_call['median']
    targets_out.append((f'IK {preset} single median vs robot.ets().ik_LM (interleaved, '
                        f'{paired:,} targets)', f'{ratio:.2f}x', f'<= {RATIO_GOAL}x',
                        ratio <= RATIO_GOAL))
    ratio = ours['median'] / per_call['median']
    targets_out.append((f'IK {preset} single median vs robot.ets().ik_LM ({n:,} of ours, '
                        'timed apart)', f'{ratio:.2f}x', '(drifts)', None))
    ratio = ours['median'] / lm['median']
    targets_out.append((f'IK {preset} single median vs ets.ik_LM, ETS built once',
                        f'{ratio:.2f}x', '(reference)', None))
    targets_out.append((f"IK {preset} batch of {n:,} per target (solver='numerical')",
                        f'{batch["median"] * 1e6:.1f} us', f'<= {BATCH_GOAL * 1e6:.0f} us',
                        batch['median'] <= BATCH_GOAL and batch['solved'] >= SUCCESS_GOAL))
    return f'### {preset} ({chain.n_joints} joints, {n:,} targets)\n\n' + rows_table(rows)


def rows_table(rows):
    """Return the markdown table of summary rows."""
    return table(('solver', 'targets', 'success claimed', 'solved (<= 1e-10, in limits)',
                  'inside limits', 'median (us)', 'p99 (us)', 'median pos. error (m)',
                  'median rot. error (rad)', 'max pos. error (m)'),
                 [(r['label'], f'{r["count"]:,}', f'{r["claimed"]:.2%}', f'{r["solved"]:.2%}',
                   f'{r["inside"]:.2%}', f'{r["median"] * 1e6:,.1f}', f'{r["p99"] * 1e6:,.1f}',
                   f'{r["position"]:.1e}', f'{r["orientation"]:.1e}',
                   f'{r["max_position"]:.1e}') for r in rows])


def scaling(core, rtb, sizes, rng):
    """Random revolute chains of n joints: position only below 6 joints, full pose above."""
    results = []
    for joints in sizes['joints']:
        chain = random_chain(core, joints, rng)
        _, ets = rtb_robot(rtb, chain)
        count = sizes['scaling_targets']
        targets = chain.forward_kinematics(sample_inside(chain, rng, count))
        seeds = sample_inside(chain, rng, count)
        position_only = joints < 6
        mask = np.array([1, 1, 1, 0, 0, 0], dtype=float) if position_only else None
        ours = summary('ours', *ours_single(core, chain, targets, seeds, position_only), chain,
                       targets, position_only)
        lm = summary('ik_LM', *rtb_single(lambda T, q0: solution(ets.ik_LM(T, q0=q0, mask=mask)),
                                          targets, seeds, joints), chain, targets,
                     position_only)
        results.append((joints, position_only, ours, lm))
    return results


def scaling_markdown(results):
    """Return the markdown table of the scaling results."""
    rows = [(joints, 'position' if position_only else 'pose', f'{ours["median"] * 1e6:,.1f}',
             f'{lm["median"] * 1e6:,.1f}', f'{ours["median"] / lm["median"]:.2f}',
             f'{ours["solved"]:.1%}', f'{lm["claimed"]:.1%}')
            for joints, position_only, ours, lm in results]
    return table(('joints', 'target', 'ours median (us)', 'ik_LM median (us)', 'ratio',
                  'ours solved (<= 1e-10)', 'ik_LM success (its tol 1e-6)'), rows)


def scaling_plot(results, out_dir):
    """Write ik_scaling.png: median time and success against the number of joints."""
    import matplotlib
    matplotlib.use('Agg')
    from matplotlib import pyplot
    joints = [r[0] for r in results]
    figure, (left, right) = pyplot.subplots(1, 2, figsize=(10, 4))
    left.plot(joints, [r[2]['median'] * 1e6 for r in results], 'o-', label='pose_tools')
    left.plot(joints, [r[3]['median'] * 1e6 for r in results], 's--', label='rtb ik_LM')
    left.set_xlabel('joints')
    left.set_ylabel('median time per solve (us)')
    left.set_yscale('log')
    left.legend()
    right.plot(joints, [r[2]['solved'] * 100 for r in results], 'o-',
               label='pose_tools (errors <= 1e-10)')
    right.plot(joints, [r[3]['claimed'] * 100 for r in results], 's--',
               label='rtb ik_LM (its tol 1e-6)')
    right.set_xlabel('joints')
    right.set_ylabel('success (%)')
    right.legend()
    figure.suptitle('IK of random revolute DH chains (position only below 6 joints)')
    figure.tight_layout()
    figure.savefig(out_dir / 'ik_scaling.png', dpi=100)
    pyplot.close(figure)


def timeout_section(core, sizes):
    """
    Return the table of how long an unreachable target takes against the timeout it was given.

    The target lies 10 m from the UR5e base (out of reach), so every restart fails and only the
    timeout ends the search (max_restarts 10^6); the time is the call's, median of the calls.
    """
    chain = core.chain_from_preset('ur5e')
    target = np.eye(4)
    target[0, 3] = 10.0
    seed = np.zeros(chain.n_joints)
    rows = []
    for timeout in (0.005, 0.05, 0.5):
        times = []
        for i in range(sizes['timeout_calls']):
            begin = time.perf_counter()
            result = core.inverse_kinematics(chain, target, seed, timeout=timeout,
                                             max_restarts=1_000_000, seed=i)
            times.append(time.perf_counter() - begin)
            assert not result.success
        median = statistics.median(times)
        rows.append((f'{timeout * 1e3:g}', f'{median * 1e3:.2f}', f'{median / timeout:.2f}',
                     f'{max(times) * 1e3:.2f}'))
    return table(('timeout (ms)', 'median call (ms)', 'median / timeout', 'max call (ms)'),
                 rows)


def main(argv=None):
    """Run every section and write ik.md and ik_scaling.png."""
    args = arguments(__doc__.splitlines()[1], 'ik.md and ik_scaling.png', argv)
    sizes = SIZES['quick' if args.quick else 'full']
    core = source_core()
    import roboticstoolbox as rtb
    started = time.perf_counter()
    rng = np.random.default_rng(13)
    goals = []
    sections = [preset_section(core, rtb, preset, sizes, rng, goals)
                for preset in ('ur5e', 'panda')]
    results = scaling(core, rtb, sizes, rng)
    results_dir, plot_dir = (args.out, args.out) if args.out else (HERE / 'results', HERE)
    results_dir.mkdir(parents=True, exist_ok=True)
    scaling_plot(results, plot_dir)
    elapsed = time.perf_counter() - started
    text = '\n'.join([
        '# Inverse kinematics', '',
        f'Generated by `bench/bench_ik.py{" --quick" if args.quick else ""}` in {elapsed:.0f} s '
        f'with roboticstoolbox-python {rtb.__version__}. Targets are the poses of random '
        'configurations inside the joint limits, seeds are random configurations inside the '
        'limits; every solver gets the same targets and seeds. `solved` is judged here, the '
        'same way for every solver: position error <= 1e-10 m, orientation error (angle of '
        'R_target^T R) <= 1e-10 rad and every joint inside its limits. Times are per target '
        f'(the batch row: the whole batch over its size, the median of '
        f'{sizes["batch_repeats"]} call(s)). Medians of the errors are over the answers that '
        'claimed success. `ik_LM` is the C++ solver of an ETS built once '
        '(`ets = robot.ets()`, then `ets.ik_LM(T, q0=seed)`); `robot.ets().ik_LM` builds the '
        'ETS in Python on every call: the call issue #13 names (`ets().ik_LM`, 0.6 ms UR5e, '
        '1.3 ms Panda there) and the one its goal is measured against. The prebuilt ETS is '
        'the C++ solver alone, about ten times faster, which a Python solver does not reach; '
        'its ratio is shown for reference. Both get the same joint limits (`qlim`). The goal '
        f'ratio times ours and `robot.ets().ik_LM` on the same targets in turns of {CHUNK}, '
        "which goes first alternating: the machine's speed drifts (here up to 1.5x within "
        'a minute) and would otherwise move one side alone; the ratio of our 10,000-target '
        'median, timed apart, is shown beside it.', '',
        '## Targets', '',
        table(('target', 'measured', 'goal', 'met'),
              [(row, measured, goal, '' if met is None else 'yes' if met else '**no**')
               for row, measured, goal, met in goals]), '',
        '## Presets', '', *sections, '',
        '## Scaling with the number of joints', '',
        f'Random revolute standard-DH chains, {sizes["scaling_targets"]:,} targets each, '
        'single solves, ik_LM on an ETS built once. Below 6 joints the targets are positions '
        '(ours `position_only`, ik_LM `mask=[1, 1, 1, 0, 0, 0]`). Plot: `ik_scaling.png`.', '',
        scaling_markdown(results), '',
        '## Timeout', '',
        'An unreachable UR5e target (10 m away): only the timeout ends the search. The time '
        "of a call against the timeout it was given (the tests check the solver's own "
        'counts: which clock reading ended it, restarts and iterations).', '',
        timeout_section(core, sizes), ''])
    (results_dir / 'ik.md').write_text(text)
    print(text)
    print(f'wrote {results_dir / "ik.md"}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
