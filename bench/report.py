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
Assemble bench/RESULTS.md from the machine description, bench/results/*.md and bench/NOTES.md.

Run by ``make bench`` after the benchmark scripts and by ``make fuzz`` after bench/fuzz.py;
each script writes its own section (fuzz.md: the fuzzing report of ``make fuzz``).
"""

import datetime
import os
import pathlib
import platform

HERE = pathlib.Path(__file__).resolve().parent
SECTIONS = ('core.md', 'before_after.md', 'nodes.md', 'ik.md', 'ik_protocol.md', 'hand_eye.md',
            'fuzz.md')


def cpu_model(default):
    """Return the CPU model named in /proc/cpuinfo, or ``default`` when it names none."""
    try:
        for line in pathlib.Path('/proc/cpuinfo').read_text().splitlines():
            if line.startswith('model name'):
                return line.split(':', 1)[1].strip()
    except OSError:
        pass
    return default


def machine():
    """Describe the machine the figures were measured on."""
    model = cpu_model('unknown CPU')
    memory = ''
    try:
        kib = int(pathlib.Path('/proc/meminfo').read_text().split()[1])
        memory = f', {kib / 2 ** 20:.0f} GiB'
    except (OSError, ValueError, IndexError):
        pass
    return (f'{model}, {os.cpu_count()} cores{memory}, Python {platform.python_version()}, '
            f'{platform.system()} {platform.release()}')


def main():
    parts = ['# pose_tools benchmark results', '',
             f'Measured {datetime.date.today().isoformat()} on {machine()}. Every figure '
             'compares pose_tools with a peer in the same run; medians of repeats, ratios are '
             'ours / peer (below 1 is faster). Regenerate with `make bench` (the fuzzing section '
             'with `make fuzz`).', '']
    for name in SECTIONS:
        path = HERE / 'results' / name
        parts.append(path.read_text().rstrip() + '\n' if path.exists()
                     else f'_{name} not measured in this run._\n')
    notes = HERE / 'NOTES.md'
    if notes.exists():
        parts.append(notes.read_text().rstrip() + '\n')
    (HERE / 'RESULTS.md').write_text('\n'.join(parts))
    print(f'wrote {HERE / "RESULTS.md"}')


if __name__ == '__main__':
    main()
