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
Smoke runs of bench/bench_core.py, bench_nodes.py and bench_ik.py --quick: the code cannot rot.

Only the report's structure is checked (tables with ratios, plots written), never a timing:
the numbers of a quick run on a shared machine mean nothing.
"""

import pathlib
import re
import subprocess
import sys

from ros_harness import ros_env

ROOT = pathlib.Path(__file__).resolve().parents[2]
TIME_BUDGET = 60.0  # seconds; the quick run takes ~10 s, the rest is slack for a busy machine


def quick_run(script, out, timeout=TIME_BUDGET, env=None):
    """Run bench/<script> --quick --out <out>; return its finished process (exit 0 checked)."""
    result = subprocess.run([sys.executable, str(ROOT / 'bench' / script), '--quick',
                             '--out', str(out)], cwd=ROOT, capture_output=True, text=True,
                            timeout=timeout, env=env)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-4000:]
    return result


def test_bench_core_quick_writes_tables_with_ratios(tmp_path):
    result = quick_run('bench_core.py', tmp_path)
    report = (tmp_path / 'core.md').read_text()
    for heading in ('## Machine', '## Targets', '## Rotations, batch',
                    '## Rotations, one per call', '## Forward kinematics', '## FK scaling',
                    '## Camera projection', '## Projection scaling'):
        assert heading in report, heading
    # The batch table: one row per conversion with a numeric ratio and its target.
    rows = re.findall(r'^\| quaternion -> matrix \| [\d,.]+ \| [\d,.]+ \| ([\d.]+) \| <= 1\.0 \|$',
                      report, re.MULTILINE)
    assert len(rows) == 1 and float(rows[0]) > 0.0, report
    # Every target row names what was measured, the goal and whether it was met.
    targets = re.findall(r'^\| (batch|single|FK|projection) .* \| (yes|\*\*no\*\*) \|$', report,
                         re.MULTILINE)
    assert len(targets) >= 15, report
    assert re.search(r'\| [\d.]+x faster \| >= 10x \|', report)
    # The URDF chains against pinocchio: single and batch ratios, both goals in the targets.
    urdf = report.split('## Forward kinematics of URDF chains (vs pinocchio)')[1].split('\n## ')[0]
    rows = re.findall(r'^\| (panda|ur5|xarm7|kinova) \(\d-DOF, [^|]+\) \| [\d,.]+ \| [\d,.]+ \| '
                      r'([\d.]+) \| [\d,.]+ \| [\d,.]+ \| ([\d.]+) \| ([\d.e+-]+) \|$', urdf,
                      re.MULTILINE)
    assert [row[0] for row in rows] == ['panda', 'ur5', 'xarm7', 'kinova'], urdf
    assert all(float(a) > 0 and float(b) > 0 and float(error) < 1e-12 for _, a, b, error in rows)
    assert len(re.findall(r'^\| FK (single|batch) \w+ URDF.* \| (yes|\*\*no\*\*) \|$', report,
                          re.MULTILINE)) == 8, report
    assert 'transforms3d' in report and 'roboticstoolbox' in report
    for plot in ('fk_scaling.png', 'projection_scaling.png'):
        assert (tmp_path / plot).read_bytes()[:8] == b'\x89PNG\r\n\x1a\n', plot
    # A quick run never touches the committed results.
    assert str(tmp_path) in result.stdout


def test_bench_ik_quick_writes_tables_and_the_plot(tmp_path):
    result = quick_run('bench_ik.py', tmp_path)
    report = (tmp_path / 'ik.md').read_text()
    for heading in ('# Inverse kinematics', '## Targets', '### ur5e', '### panda',
                    '## Scaling with the number of joints'):
        assert heading in report, heading
    for preset in ('ur5e', 'panda'):
        # Our rows and rtb's in the preset's own table, each with success rates.
        section = report.split(f'### {preset} ')[1].split('\n#')[0]
        for solver in ('pose_tools, one target per call', 'pose_tools, one batch of 30',
                       'rtb ets.ik_LM, ETS built once (defaults: tol 1e-6)',
                       'rtb robot.ets().ik_LM (ETS built each call, 10 targets, interleaved '
                       'with ours)'):
            assert re.search(rf'^\| {re.escape(solver)} \| \d+ \| [\d.]+% \| [\d.]+% \|',
                             section, re.MULTILINE), (preset, solver)
    targets = re.findall(r'^\| IK (ur5e|panda) .* \| (yes|\*\*no\*\*) \|$', report,
                         re.MULTILINE)
    assert len(targets) == 6, report
    assert len(re.findall(r'^\| IK .* built once \| [\d.]+x \| \(reference\) \|  \|$',
                          report, re.MULTILINE)) == 2, report
    # the goal ratio is timed interleaved; the ratio of ours timed apart is shown beside it
    assert len(re.findall(r'^\| IK .* \(interleaved, 10 targets\) \| [\d.]+x \| <= 0.5x \| ',
                          report, re.MULTILINE)) == 2, report
    assert len(re.findall(r'^\| IK .* timed apart\) \| [\d.]+x \| \(drifts\) \|  \|$',
                          report, re.MULTILINE)) == 2, report
    assert (tmp_path / 'ik_scaling.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    assert str(tmp_path) in result.stdout


def test_bench_nodes_quick_writes_every_section(tmp_path, domain_id):
    """Real node processes and peers on this module's domain; only the structure is checked."""
    result = quick_run('bench_nodes.py', tmp_path, timeout=240, env=ros_env(domain_id))
    report = (tmp_path / 'nodes.md').read_text()
    for heading in ('## Nodes (real processes on loopback)',
                    '## Service call scaling with the batch size'):
        assert heading in report, heading
    for label in ('std_srvs/Trigger (bare peer)', 'convert_rotation (1 quaternion)',
                  'compute_fk (UR5e)', 'project_points (10,000 points)'):
        assert re.search(rf'^\| {re.escape(label)} \| \d+ \| \d+ \| [\d.]+ \|', report,
                         re.MULTILINE), label
    # Every service at 1 and 10 items (compute_fk and get_camera_model: one row), against its
    # interleaved same-type and Trigger peers, with the server CPU and the 1.2x goal marked.
    rows = re.findall(r'^\| ([a-z_]+)(?: \(([\d,]+|UR5e)[^|]*\))? \| \d+ \| \d+ \| [\d.]+ \| '
                      r'([\d.]+) \| \d+ \| \d+ \| \d+ \| \d+ \| \d+ \| [\d.]* \| '
                      r'(met|\*\*not met\*\*|) \|$', report, re.MULTILINE)
    assert [(service, count, goal != '') for service, count, _, goal in rows] == [
        ('convert_rotation', '1', True), ('convert_rotation', '10', True),
        ('compose_transforms', '1', True), ('compose_transforms', '10', True),
        ('compute_fk', 'UR5e', True), ('project_points', '1', True),
        ('project_points', '10', True), ('project_points', '10,000', False),
        ('backproject_pixels', '1', True), ('backproject_pixels', '10', True),
        ('get_camera_model', '', True)], report
    assert all(float(ratio) > 0.0 for _, _, ratio, _ in rows)
    assert re.search(r'^- services within 1\.2x of the same-type bare server .*: \d+ of 10 rows',
                     report, re.MULTILINE), report
    # One scaling row per service and size, with a positive ratio to the same-type peer.
    rows = re.findall(r'^\| (convert_rotation|project_points) \| ([\d,]+) \| 10 \| [\d,]+ \| '
                      r'[\d,]+ \| [\d,.]+ \| ([\d.]+) \|$', report, re.MULTILINE)
    assert [(service, count) for service, count, _ in rows] == [
        ('convert_rotation', '1'), ('convert_rotation', '100'), ('project_points', '1'),
        ('project_points', '100')], report
    assert all(float(ratio) > 0.0 for _, _, ratio in rows)
    # The quick 200 Hz runs produced poses, the last one matching the last joint state sent.
    for label in ('dh_pose_publisher, all outputs', 'dh_pose_publisher, end_effector_pose only',
                  'dh_pose_publisher, Panda URDF (7 joints), all outputs'):
        match = re.search(rf'^\| {re.escape(label)}[^|]* \| 200 \| (\d+) \| (\d+) \|'
                          r'.* \| 0\.0e\+00 \| True \|$', report, re.MULTILINE)
        assert match and int(match.group(2)) > 0, label
    assert re.search(r'^- Highest sustained rate, every output on: Panda URDF .* Hz, UR5e DH '
                     r'preset \d+ Hz \(goal: the same rate; ', report, re.MULTILINE), report
    assert (tmp_path / 'service_scaling.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    assert 'wrote ' + str(tmp_path) in result.stdout
