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
Put two core benchmark reports side by side: before (another revision) and after (this tree).

Usage: python bench/compare.py BEFORE.md AFTER.md > bench/results/before_after.md

Every table row that both reports have is shown with each figure before and after. A ratio
(ours / peer, or "x faster" / speed-up, peer / ours) more than 10% worse after is marked.
Both reports come from one ``make bench``, so the two runs share the machine's state.
"""

import re
import sys

NUMBER = re.compile(r'-?[\d,]*\.?\d+')
WORSE = 1.10


def tables(text):
    """Return {section title: (header cells, {row label: cells})} of a markdown report."""
    found, title, header = {}, None, None
    for line in text.splitlines():
        if line.startswith('## '):
            title, header = line[3:].strip(), None
        elif line.startswith('|') and title:
            cells = [cell.strip() for cell in line.strip().strip('|').split('|')]
            if header is None:
                header = cells
                found[title] = (header, {})
            elif not set(''.join(cells)) <= set('-: '):
                found[title][1][cells[0]] = cells[1:]
    return found


def value(cell):
    """Return the first number of a cell, or None."""
    match = NUMBER.search(cell.replace('**', ''))
    return float(match.group().replace(',', '')) if match else None


def worse(column, before, after):
    """Tell whether a ratio figure got more than 10% worse; None when it is no ratio."""
    b, a = value(before), value(after)
    if b is None or a is None or b <= 0 or a <= 0:
        return None
    if 'faster' in after or 'speed-up' in column or column.startswith('vs '):
        return b / a > WORSE  # peer / ours: higher is better
    if 'ratio' in column or after.rstrip().endswith(('x scipy', 'x ets().eval(Q)')):
        return a / b > WORSE  # ours / peer: lower is better
    return None


def main(argv):
    before, after = (tables(open(path, encoding='utf-8').read()) for path in argv[1:3])
    out = ['## Core before and after (issue #10), same `make bench`', '',
           f'Before: `{argv[3] if len(argv) > 3 else argv[1]}`; after: this tree. Each cell '
           'is before -> after; WORSE marks a ratio more than 10% worse.', '']
    marked = 0
    for title, (header, rows_after) in after.items():
        if title not in before or title == 'Machine':
            continue
        rows_before = before[title][1]
        common = [label for label in rows_after if label in rows_before]
        if not common:
            continue
        out += [f'### {title}', '', '| ' + ' | '.join(header) + ' |',
                '| --- |' + ' ---: |' * (len(header) - 1)]
        for label in common:
            cells = []
            for column, b, a in zip(header[1:], rows_before[label], rows_after[label]):
                flag = worse(column, b, a)
                marked += bool(flag)
                cells.append(f'{b} -> {a}' + (' **WORSE**' if flag else '') if b != a else a)
            out.append('| ' + ' | '.join([label] + cells) + ' |')
        out.append('')
    out.append(f'{marked} ratio(s) more than 10% worse.' if marked
               else 'No ratio is more than 10% worse.')
    print('\n'.join(out))


if __name__ == '__main__':
    main(sys.argv)
