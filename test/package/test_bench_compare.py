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

"""bench/compare.py: the before/after table of make bench, on small made-up reports."""

import importlib.util
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location('compare', ROOT / 'bench' / 'compare.py')
compare = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(compare)


def report(ratio, speed_up, target):
    return f"""# Core benchmarks

## Targets

| target | measured | goal | met |
| --- | ---: | ---: | ---: |
| batch q -> m | {target} | <= 1.0x | yes |

## Rotations

| conversion | ours (ns/item) | scipy (ns/item) | ratio |
| --- | ---: | ---: | ---: |
| q -> m | 50.0 | 60.0 | {ratio} |

## More

| function | ours (us) | peer | peer (us) | speed-up |
| --- | ---: | ---: | ---: | ---: |
| invert | 1.0 | numpy | 3.0 | {speed_up} |
"""


def run(tmp_path, capsys, before, after):
    paths = {}
    for side, reports in (('before', before), ('after', after)):
        paths[side] = []
        for index, text in enumerate(reports):
            path = tmp_path / f'{side}{index}.md'
            path.write_text(text)
            paths[side].append(str(path))
    compare.main(['--before', *paths['before'], '--after', *paths['after']])
    return capsys.readouterr().out.rstrip('\n')


def test_unchanged_reports_have_no_worse_ratio(tmp_path, capsys):
    text = report('0.83', '3.0x', '0.98x scipy')
    out = run(tmp_path, capsys, [text], [text])
    assert out.endswith('No ratio is more than 10% worse.')
    assert '| q -> m | 50.0 | 60.0 | 0.83 |' in out


def test_a_ratio_more_than_ten_percent_worse_is_marked(tmp_path, capsys):
    out = run(tmp_path, capsys, [report('0.80', '3.0x', '0.98x scipy')],
              [report('0.95', '2.5x', '1.20x scipy')])
    assert '| q -> m | 50.0 | 60.0 | 0.80 -> 0.95 **WORSE** |' in out
    assert '3.0x -> 2.5x **WORSE**' in out  # a speed-up: lower is worse
    assert '0.98x scipy -> 1.20x scipy **WORSE**' in out
    assert out.endswith('3 ratio(s) more than 10% worse.')


def test_rounding_and_better_figures_are_not_marked(tmp_path, capsys):
    out = run(tmp_path, capsys, [report('0.18', '2.0x', '0.98x scipy')],
              [report('0.20', '4.0x', '0.50x scipy')])  # 0.18 may be 0.185, 0.20 0.195
    assert 'WORSE' not in out.split('\n', 3)[3]


def test_each_side_takes_its_median_run(tmp_path, capsys):
    before = [report(r, '3.0x', '0.98x scipy') for r in ('0.80', '0.50', '0.81')]
    after = [report(r, '3.0x', '0.98x scipy') for r in ('0.82', '0.84', '1.50')]
    out = run(tmp_path, capsys, before, after)
    assert '| q -> m | 50.0 | 60.0 | 0.80 -> 0.84 |' in out  # outliers 0.50 and 1.50 dropped
    assert out.endswith('No ratio is more than 10% worse.')
