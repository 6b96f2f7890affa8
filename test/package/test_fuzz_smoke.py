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
bench/fuzz.py: a smoke run of 20 inputs per target (the code cannot rot), and its verdicts.

The run's numbers (fuzz.json, written beside fuzz.md) are checked, never its failures: the
fuzzer is a report, and the nodes' failures are what it is there to find. Its verdicts are
checked on made-up answers: a wrong result, a silent or unnamed refusal is a failure.
"""

import importlib.util
import json
import math
import pathlib
import subprocess
import sys

from geometry_msgs.msg import Quaternion, Vector3
from pose_tools_interfaces.srv import ConvertRotation
import pytest
from ros_harness import ros_env
from strategies.properties import Setup

ROOT = pathlib.Path(__file__).resolve().parents[2]
COUNT = 20
TIME_BUDGET = 300.0  # seconds; the run takes ~60 s, the rest is slack for a busy machine
SERVICES = ('convert_rotation', 'compose_transforms', 'compute_fk', 'compute_ik', 'project_points',
            'backproject_pixels', 'get_camera_model')
# A few parameters of every node that exist now; any parameter found at run time is listed too.
PARAMETERS = ('rotation_converter.default_euler_sequence', 'dh_pose_publisher.robot_model',
              'dh_pose_publisher.joint_names', 'camera_projector.fx',
              'camera_projector.camera_pose')


@pytest.fixture(scope='module')
def fuzz():
    spec = importlib.util.spec_from_file_location('fuzz', ROOT / 'bench' / 'fuzz.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_fuzz_tiny_run_lists_every_target_and_the_counts_add_up(tmp_path, domain_id):
    env = dict(ros_env(domain_id), FUZZ_COUNT=str(COUNT), FUZZ_SEED='11')
    result = subprocess.run([sys.executable, str(ROOT / 'bench' / 'fuzz.py'), '--out',
                             str(tmp_path)], cwd=ROOT, capture_output=True, text=True,
                            timeout=TIME_BUDGET, env=env)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-4000:]
    run = json.loads((tmp_path / 'fuzz.json').read_text())
    assert (run['seed'], run['count']) == (11, COUNT)
    assert (tmp_path / 'fuzz.md').read_text().startswith('## Fuzzing (make fuzz)')
    rows = {row['target']: row for row in run['results']}
    expected = set()
    for prefix in ('', 'pose_tools_suite: '):
        expected.update(prefix + service for service in SERVICES)
        expected.update(prefix + 'topic ' + topic for topic in ('joint_states', 'camera_info'))
        expected.update(prefix + parameter for parameter in PARAMETERS)
    missing = expected - set(rows)
    assert not missing, (sorted(missing), run['not_fuzzed'])
    for target, row in rows.items():
        assert row['inputs'] >= COUNT, (target, row['inputs'])
        assert row['accepted'] + row['rejected'] + row['failures'] == row['inputs'], row
    assert run['failures'] == sum(row['failures'] for row in rows.values())
    # Every parameter a node declares is a target of its own (found at run time).
    assert sum(row['kind'] == 'parameter' for row in rows.values()) >= 2 * len(PARAMETERS)
    # Valid inputs dominate: most service inputs are answered with success=True somewhere.
    assert all(rows[s]['accepted'] > 0 for s in SERVICES if s != 'compute_ik'), rows
    # A tiny run never touches the committed results.
    assert str(tmp_path) in result.stdout


def rotation(w=1.0):
    return ConvertRotation.Request(input_type='quaternion', quaternions=[Quaternion(w=w)])


def answer(**fields):
    """Return the right answer to rotation(): the identity in every representation."""
    half_turns = [math.pi] * 3  # the other xyz angles of the identity
    response = ConvertRotation.Response(
        success=True, quaternions=[Quaternion(w=1.0)], matrices=[1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0],
        euler_angles=[0.0] * 3, euler_angles_alternative=half_turns, gimbal_lock=[False],
        axes=[Vector3(z=1.0)], angles=[0.0], rotation_vectors=[Vector3()])
    for name, value in fields.items():
        setattr(response, name, value)
    return response


def test_the_verdicts_are_the_properties_of_the_test_suite(fuzz):
    assert fuzz.judge(ConvertRotation, Setup(), rotation(), answer()) == ('accepted', '')
    outcome, problem = fuzz.judge(ConvertRotation, Setup(), rotation(), answer(
        matrices=[1.0, 0, 0, 0, 0, -1.0, 0, 1.0, 0]))  # a rotation, not the one asked for
    assert outcome == 'failure' and 'success=True' in problem
    refused = ConvertRotation.Response(success=False, message='quaternions[0] has norm 0')
    assert fuzz.judge(ConvertRotation, Setup(), rotation(0.0), refused) == ('rejected', '')
    for message in ('', 'x' * 1001, 'something went wrong'):
        refused.message = message
        assert fuzz.judge(ConvertRotation, Setup(), rotation(0.0), refused)[0] == 'failure'
