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

"""The README says what the code does: its Python example runs, its names exist."""

import pathlib
import re
import subprocess
import sys

import yaml

ROOT = pathlib.Path(__file__).resolve().parents[2]
README = (ROOT / 'README.md').read_text()


def test_readme_opens_with_the_two_commands():
    first_block = README.split('```sh', 1)[1].split('```', 1)[0].split('\n')
    commands = [line.split('#')[0].strip() for line in first_block if line.strip()]
    assert commands == ['make demo', 'make test']


def test_readme_python_example_runs_without_ros():
    block = README.split('```python', 1)[1].split('```', 1)[0]
    code = block + '\nimport sys\nassert "rclpy" not in sys.modules\n'
    result = subprocess.run([sys.executable, '-c', code], cwd=ROOT, capture_output=True,
                            text=True)
    assert result.returncode == 0, result.stderr


def test_readme_executables_are_installed_entry_points():
    setup = (ROOT / 'setup.py').read_text()
    installed = set(re.findall(r"'(\w+) = pose_tools\.nodes", setup))
    documented = set(re.findall(r'ros2 run pose_tools (\w+)', README))
    assert documented == installed


def test_readme_service_fields_exist():
    srv = ROOT / 'pose_tools_interfaces' / 'srv'
    for name, fields in (('ConvertRotation', ['input_type', 'euler_angles_alternative',
                                              'gimbal_lock', 'conventions', 'orthonormalize']),
                         ('ComputeForwardKinematics', ['include_jacobian', 'out_of_limits']),
                         ('GetCameraModel', ['ifov_x_approximate', 'world_to_camera']),
                         ('CalibrateHandEye', ['setup', 'gripper_poses', 'target_poses',
                                               'method', 'parent_frame', 'apply',
                                               'output_file', 'rotation_residuals',
                                               'translation_residuals', 'spread_rotation',
                                               'verdict'])):
        text = (srv / f'{name}.srv').read_text()
        for field in fields:
            assert re.search(rf'\s{field}\s*$', text, re.M), (name, field)
            assert f'`{field}`' in README, field


def test_parameter_files_parse_and_name_known_parameters():
    for path in (ROOT / 'config').glob('*.yaml'):
        data = yaml.safe_load(path.read_text())
        params = data['/**']['ros__parameters']
        assert params, path
        for name in params:
            assert f'`{name}`' in README or name in README, (path, name)
