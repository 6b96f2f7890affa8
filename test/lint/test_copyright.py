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
Every Python file carries the project's license header.

ament_copyright has no PyPI wheel, so this is its check done by hand: the header text in
scripts/license_header.txt must open every tracked .py file except setup.py (which
ament_copyright skips too).
"""

import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.mark.linter
def test_copyright():
    header = (ROOT / 'scripts' / 'license_header.txt').read_text()
    listed = subprocess.run(['git', 'ls-files', '--cached', '--others', '--exclude-standard',
                             '*.py'], cwd=ROOT, capture_output=True, text=True, check=True)
    files = [ROOT / name for name in listed.stdout.split() if name != 'setup.py']
    assert files, 'no Python files found'
    missing = [str(path.relative_to(ROOT)) for path in files
               if not path.read_text().startswith(header)]
    assert not missing, f'files without the license header: {missing}'
