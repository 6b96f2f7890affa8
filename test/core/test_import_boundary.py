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

"""The core imports numpy only: no rclpy and no message package may sneak in."""

import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_core_imports_no_ros():
    code = ('import sys; import pose_tools.core; '
            'bad = sorted(m for m in sys.modules if m.split(".")[0] in '
            '("rclpy", "rcl_interfaces", "geometry_msgs", "sensor_msgs", "std_msgs", '
            '"builtin_interfaces", "pose_tools_interfaces", "rosidl_runtime_py") '
            'or m.endswith("_msgs")); '
            'print(bad); sys.exit(1 if bad else 0)')
    result = subprocess.run([sys.executable, '-c', code], cwd=ROOT, capture_output=True,
                            text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_core_sources_do_not_mention_ros_imports():
    for path in (ROOT / 'pose_tools' / 'core').glob('*.py'):
        for line in path.read_text().splitlines():
            stripped = line.strip()
            if stripped.startswith(('import ', 'from ')):
                assert 'rclpy' not in stripped and '_msgs' not in stripped, (path, line)
