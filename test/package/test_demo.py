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

"""``make demo`` (scripts/demo.py) runs end to end and prints correct answers."""

import math
import pathlib
import re
import subprocess
import sys

from ros_harness import ros_env

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_demo_prints_correct_conversions_poses_and_pixels(domain_id):
    env = ros_env(domain_id)
    result = subprocess.run([sys.executable, str(ROOT / 'scripts' / 'demo.py')], env=env,
                            capture_output=True, text=True, timeout=180, cwd=ROOT)
    out = result.stdout
    assert result.returncode == 0, out + result.stderr
    assert 'Traceback' not in out + result.stderr
    assert out.count('success: true') == 5, out
    # 10, 20, 30 degrees roll, pitch, yaw come back as the principal solution.
    first = out.split('response:', 1)[1]
    angles = re.search(r'euler_angles:\n- (\S+)\n- (\S+)\n- (\S+)', first).groups()
    assert [round(float(a), 9) for a in angles] == [10.0, 20.0, 30.0]
    # Three-link arm at (0, 0.3, 0): x = (l2 + l3) cos 0.3, z = l1 + (l2 + l3) sin 0.3; the
    # camera at (2, 0, 0.5) looking along -x sees it at v = cy - f (z - 0.5) / (2 - x).
    x, z = 0.7 * math.cos(0.3), 0.5 + 0.7 * math.sin(0.3)
    v = 239.5 - 525.0 * (z - 0.5) / (2.0 - x)
    row = re.search(r'^\s+0\.000\s+0\.300\s+0\.000 \|.*$', out, re.M)
    assert row, out
    numbers = [float(n) for n in re.findall(r'-?\d+\.\d+', row.group(0))]
    assert numbers[3:8] == [round(x, 3), 0.0, round(z, 3), 319.5, round(v, 2)], numbers
    assert row.group(0).endswith('True')
