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
Smoke run of bench/fuzz.py with 20 inputs per target: the code cannot rot.

Only the report's structure is checked (every target listed, the counts add up), never the
failures: the fuzzer is a report, and the nodes' failures are what it is there to find.
"""

import pathlib
import re
import subprocess
import sys

from ros_harness import ros_env

ROOT = pathlib.Path(__file__).resolve().parents[2]
COUNT = 20
TIME_BUDGET = 300.0  # seconds; the run takes ~30 s, the rest is slack for a busy machine
ROW = re.compile(r'^\| (.+?) \| (service|topic|parameter) \| ([\d,]+) \| ([\d,]+) \| ([\d,]+) \| '
                 r'\**([\d,]+)\** \| ([\d.]+) \| ([^|]+) \|$', re.MULTILINE)
SERVICES = ('convert_rotation', 'compose_transforms', 'compute_fk', 'compute_ik', 'project_points',
            'backproject_pixels', 'get_camera_model')
# A few parameters of every node that exist now; any parameter found at run time is listed too.
PARAMETERS = ('rotation_converter.default_euler_sequence', 'dh_pose_publisher.robot_model',
              'dh_pose_publisher.joint_names', 'camera_projector.fx',
              'camera_projector.camera_pose')


def number(text):
    return int(text.replace(',', ''))


def test_fuzz_tiny_run_lists_every_target_and_the_counts_add_up(tmp_path, domain_id):
    env = dict(ros_env(domain_id), FUZZ_COUNT=str(COUNT), FUZZ_SEED='11')
    result = subprocess.run([sys.executable, str(ROOT / 'bench' / 'fuzz.py'), '--out',
                             str(tmp_path)], cwd=ROOT, capture_output=True, text=True,
                            timeout=TIME_BUDGET, env=env)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-4000:]
    assert 'seed 11 (FUZZ_SEED)' in result.stdout
    assert re.search(r'^fuzz: \d+ failures in \d+ inputs', result.stdout, re.MULTILINE)
    report = (tmp_path / 'fuzz.md').read_text()
    assert report.startswith('## Fuzzing (make fuzz)'), report[:200]
    rows = {match.group(1): match for match in ROW.finditer(report)}
    expected = set()
    for prefix in ('', 'pose_tools_suite: '):
        expected.update(prefix + service for service in SERVICES)
        expected.update(prefix + 'topic ' + topic for topic in ('joint_states', 'camera_info'))
        expected.update(prefix + parameter for parameter in PARAMETERS)
    missing = expected - set(rows)
    assert not missing, (sorted(missing), report[:3000])
    for target, row in rows.items():
        inputs, accepted, rejected, failures = (number(row.group(i)) for i in (3, 4, 5, 6))
        assert inputs >= COUNT, (target, inputs)
        assert accepted + rejected + failures == inputs, row.group(0)
    # Every parameter a node declares is a target of its own (found at run time).
    assert sum(row.group(2) == 'parameter' for row in rows.values()) >= 2 * len(PARAMETERS)
    # A tiny run never touches the committed results.
    assert str(tmp_path) in result.stdout
