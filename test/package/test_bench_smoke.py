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
Smoke runs of the benchmark scripts (--quick): the code cannot rot.

bench/bench_core.py, bench_nodes.py, bench_ik.py, bench_ik_protocol.py and bench_hand_eye.py.

The reports' tables are read as tables (a row is a dict by column name) and their numbers
checked: every row measured, ratios positive, errors against the references small, every
target met or not. Never a timing: the numbers of a quick run on a shared machine mean nothing.
"""

import pathlib
import re
import subprocess
import sys

from ros_harness import ros_env

ROOT = pathlib.Path(__file__).resolve().parents[2]
TIME_BUDGET = 60.0  # seconds; the quick run takes ~10 s, the rest is slack for a busy machine
PNG = b'\x89PNG\r\n\x1a\n'


def quick_run(script, out, timeout=TIME_BUDGET, env=None):
    """Run bench/<script> --quick --out <out>; return its finished process (exit 0 checked)."""
    result = subprocess.run([sys.executable, str(ROOT / 'bench' / script), '--quick',
                             '--out', str(out)], cwd=ROOT, capture_output=True, text=True,
                            timeout=timeout, env=env)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-4000:]
    return result


def tables(report):
    """Return {heading: [rows]} of a markdown report, a row a dict by column name."""
    found, heading, header = {}, '', None
    lines = report.splitlines()
    for line, following in zip(lines, lines[1:] + ['']):
        if line.startswith('#'):
            heading, header = line.lstrip('#').strip(), None
        elif line.startswith('| ') and following.startswith('| ---'):
            header = cells(line)
        elif line.startswith('| ') and header and not line.startswith('| ---'):
            found.setdefault(heading, []).append(dict(zip(header, cells(line))))
        elif not line.startswith('|'):
            header = None
    return found


def cells(line):
    """Return the cells of a table line (a cell may hold '|', as 'max |diff|' does)."""
    return [cell.strip() for cell in line.strip()[1:-1].split(' | ')]


def number(cell):
    """Return the first number of a cell ('1,234.5 us', '0.98x', '**no**' has none: None)."""
    match = re.search(r'-?\d[\d,]*(?:\.\d+)?(?:e[+-]?\d+)?', cell)
    return float(match.group(0).replace(',', '')) if match else None


def section(found, prefix):
    """Return the rows of the one table whose heading starts with prefix."""
    names = [name for name in found if name.startswith(prefix)]
    assert len(names) == 1, (prefix, list(found))
    return found[names[0]]


def check_targets(rows, minimum):
    """Check a Targets table: at least minimum rows, each measured and met or not."""
    assert len(rows) >= minimum, rows
    for row in rows:
        assert number(row['measured']) is not None and number(row['measured']) >= 0, row
        assert row['met'] in ('yes', '**no**', ''), row
    return rows


def test_bench_core_quick_writes_tables_with_ratios(tmp_path):
    result = quick_run('bench_core.py', tmp_path)
    found = tables((tmp_path / 'core.md').read_text())
    for prefix in ('Machine', 'Rotations, batch', 'Rotations, one per call',
                   'Forward kinematics (vs', 'FK scaling', 'Camera projection',
                   'Projection scaling'):
        assert section(found, prefix), prefix
    batch = {row['conversion']: row for row in section(found, 'Rotations, batch')}
    assert number(batch['quaternion -> matrix']['ratio']) > 0.0
    assert number(batch['quaternion -> matrix']['target']) == 1.0, batch
    targets = check_targets(section(found, 'Targets'), 15)
    # The URDF chains against pinocchio: single and batch ratios and their agreement.
    urdf = section(found, 'Forward kinematics of URDF chains')
    assert [row['chain'].split()[0] for row in urdf] == ['panda', 'ur5', 'xarm7', 'kinova']
    for row in urdf:
        ratios = [number(value) for name, value in row.items() if name == 'ratio']
        assert number(row['ours single (us)']) > 0 and number(row['pinocchio single (us)']) > 0
        assert all(ratio > 0 for ratio in ratios) and number(row['max |diff|']) < 1e-12, row
    assert sum(row['target'].startswith('FK ') and 'URDF' in row['target']
               for row in targets) == 8, targets
    # The peers were measured: transforms3d single calls, roboticstoolbox FK.
    assert all(number(row['transforms3d (us)']) > 0
               for row in section(found, 'Rotations, one per call')), found
    assert all(number(row['ets (us)']) > 0 for row in section(found, 'Forward kinematics (vs')
               if 'ets (us)' in row), found
    for plot in ('fk_scaling.png', 'projection_scaling.png'):
        assert (tmp_path / plot).read_bytes()[:8] == PNG, plot
    # A quick run never touches the committed results.
    assert str(tmp_path) in result.stdout


def test_bench_ik_quick_writes_tables_and_the_plot(tmp_path):
    result = quick_run('bench_ik.py', tmp_path)
    found = tables((tmp_path / 'ik.md').read_text())
    targets = check_targets(section(found, 'Targets'), 10)
    for preset in ('ur5e', 'panda'):
        rows = {row['solver']: row for row in section(found, preset + ' ')}
        ours = rows['pose_tools, one target per call']
        assert number(ours['targets']) > 0 and number(ours['solved (<= 1e-10, in limits)']) >= 0
        batches = [row for name, row in rows.items() if name.startswith('pose_tools, one batch')]
        assert len(batches) == 2 and all(number(row['median (us)']) > 0 for row in batches)
        assert "pose_tools, one batch of 30 (solver='numerical')" in rows, rows
        for row in rows.values():  # every solver measured, rates in 0..100 %
            rates = [number(row[name]) for name in ('success claimed', 'inside limits')]
            assert number(row['targets']) > 0 and all(0 <= r <= 100 for r in rates), row
        assert any(name.startswith('rtb ') for name in rows), rows
        mine = [row for row in targets if row['target'].startswith(f'IK {preset} ')]
        assert len(mine) == 5 and all(number(row['measured']) > 0 for row in mine), mine
        assert sum(row['met'] != '' for row in mine) == 3, mine  # success, interleaved, batch
    assert section(found, 'Scaling with the number of joints')
    assert (tmp_path / 'ik_scaling.png').read_bytes()[:8] == PNG
    assert str(tmp_path) in result.stdout


def test_bench_ik_protocol_quick_measures_every_solver_on_every_arm(tmp_path, domain_id):
    """TRAC-IK, ik_LM, the core and compute_ik (a node process) on each arm; rates 0..100 %."""
    result = quick_run('bench_ik_protocol.py', tmp_path, timeout=240, env=ros_env(domain_id))
    found = tables((tmp_path / 'ik_protocol.md').read_text())
    arms = [heading for heading in found if 'joints' in heading and 'targets' in heading]
    assert len(arms) == 7, list(found)
    for heading in arms:
        rows = {row['solver'].split(' (')[0]: row for row in found[heading]}
        for name in ('pose_tools core', 'TRAC-IK', 'rtb ik_LM, ETS built once',
                     'pose_tools compute_ik service'):
            assert 0 <= number(rows[name]['solved']) <= 100, (heading, rows[name])
            assert number(rows[name]['mean (ms)']) > 0, (heading, rows[name])
        assert number(rows['bare compute_ik of the same type']['median (ms)']) > 0
    solvers = ' '.join(arms)
    kinds = ('closed form (UR-type)', 'closed form (spherical wrist)', 'joint 7 searched')
    assert all(kind in solvers for kind in kinds), arms
    goals = section(found, 'Targets')
    assert len(goals) == 7 * 5 and all(row['met'] in ('yes', '**no**') for row in goals)
    assert 'wrote ' + str(tmp_path) in result.stdout


def test_bench_nodes_quick_writes_every_section(tmp_path, domain_id):
    """Real node processes and peers on this module's domain; only the numbers' sanity."""
    result = quick_run('bench_nodes.py', tmp_path, timeout=240, env=ros_env(domain_id))
    found = tables((tmp_path / 'nodes.md').read_text())
    calls = {row['call']: row for row in section(found, 'Nodes (real processes on loopback)')
             if 'call' in row}
    for label in ('std_srvs/Trigger (bare peer)', 'convert_rotation (1 quaternion)',
                  'compute_fk (UR5e)', 'project_points (10,000 points)'):
        assert number(calls[label]['median (us)']) > 0, label
    # Every service at 1 and 10 items (compute_fk and get_camera_model: one row), against its
    # interleaved same-type peer, with the server CPU and the 1.2x goal marked.
    services = [re.sub(r' \(.*', '', name) for name in calls if 'bare peer' not in name]
    assert sorted(set(services)) == ['backproject_pixels', 'compose_transforms', 'compute_fk',
                                     'convert_rotation', 'get_camera_model', 'project_points']
    for name, row in calls.items():
        if 'bare peer' in name:
            continue
        assert number(row['ratio vs same type']) > 0 and number(row['CPU ours (us)']) > 0, row
        goal = row['goal <= 1.2x same type']
        assert goal in (('',) if '10,000' in name else ('met', '**not met**')), row
    # One scaling row per service and size, with a positive ratio to the same-type peer.
    scaling = section(found, 'Service call scaling')
    assert [(row['service'], number(row['N'])) for row in scaling] == [
        ('convert_rotation', 1), ('convert_rotation', 100), ('project_points', 1),
        ('project_points', 100)], scaling
    assert all(number(row['ratio']) > 0 for row in scaling)
    # The quick 200 Hz runs produced poses, the last one matching the last joint state sent.
    rates = [row for rows in found.values() for row in rows if 'rate (Hz)' in row]
    for label in ('dh_pose_publisher, all outputs', 'dh_pose_publisher, end_effector_pose only',
                  'dh_pose_publisher, Panda URDF (7 joints), all outputs'):
        mine = [row for row in rates if row['node'].startswith(label)
                and number(row['rate (Hz)']) == 200]
        assert mine and all(number(row['poses']) > 0 and number(row['last pose error (m)']) == 0
                            and row['last stamp matches'] == 'True' for row in mine), label
    assert (tmp_path / 'service_scaling.png').read_bytes()[:8] == PNG
    assert 'wrote ' + str(tmp_path) in result.stdout


def test_bench_hand_eye_quick_compares_every_method_with_opencv(tmp_path, domain_id):
    """Each method against cv2's on both noise models; the same closed forms agree with it."""
    result = quick_run('bench_hand_eye.py', tmp_path, timeout=120, env=ros_env(domain_id))
    text = (tmp_path / 'hand_eye.md').read_text()
    found = tables(text)
    models = [heading for heading in found if heading.startswith('Noise')]
    assert len(models) == 2, list(found)
    for heading in models:
        rows = {row['pose_tools method']: row for row in found[heading]}
        assert set(rows) == {'pose_tools refined (default)'} | {
            f'pose_tools {m}' for m in ('tsai', 'park', 'horaud', 'andreff', 'daniilidis')}
        for name, row in rows.items():
            assert number(row['ms']) > 0 and number(row['time vs peer']) > 0, row
            if 'refined' in name:
                continue
            assert row['peer'] == name.replace('pose_tools', 'cv2'), row
            if 'tsai' not in name:  # (OpenCV 5's Tsai drops pairs under 17 deg; ours keeps them)
                assert abs(number(row['error (mm)']) - number(row['peer error (mm)'])) < 0.01
    service = re.search(r'service \(default method, (\d+) calls, one set each\): mean (\S+) ms',
                        text)
    assert service and int(service.group(1)) == 3 and float(service.group(2)) > 0, text
    assert str(tmp_path) in result.stdout
