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
Put core benchmark reports side by side: before (another revision) and after (this tree).

Usage: python bench/compare.py --before A1.md [A2.md ...] --after B1.md [B2.md ...]
[--label REV] > bench/results/before_after.md

``make bench`` runs the two revisions alternately (before, after, before, after, ...), so
both meet the same machine states; each side's row is its median run (ordered by the row's
ratio). A ratio more than 10% worse after, beyond its rounding, is marked WORSE.
"""

import argparse
import re

NUMBER = re.compile(r'-?[\d,]*\.?\d+')
WORSE = 1.10


def tables(text):
    """Return {(section title, table number): (header, {row label: cells})} of a report."""
    found, title, header, number = {}, None, None, 0
    for line in text.splitlines():
        if line.startswith('## '):
            # "(..., no targets)" was dropped from a title when its rows got goals.
            title, header, number = line[3:].strip().replace(', no targets)', ')'), None, 0
        elif line.startswith('|') and title:
            cells = [cell.strip() for cell in line.strip().strip('|').split('|')]
            if header is None:
                header, number = cells, number + 1
                found[(title, number)] = (header, {})
            elif not set(''.join(cells)) <= set('-: '):
                found[(title, number)][1][cells[0]] = cells[1:]
        else:
            header = None
    return found


def value(cell):
    """Return the first number of a cell, or None."""
    match = NUMBER.search(cell.replace('**', ''))
    return float(match.group().replace(',', '')) if match else None


def higher_is_better(column, cell):
    """Tell the direction of a figure: True (speed-up), False (time, ours/peer), None."""
    if value(cell) is None or column in ('goal', 'target', 'met', 'max |diff|'):
        return None
    if 'faster' in cell or 'as fast' in cell or 'speed-up' in column or column.startswith('vs '):
        return True
    return False


def is_ratio(column, cell):
    """Tell whether a cell is a ratio of ours and a peer (the figures that must hold)."""
    return ('faster' in cell or 'as fast' in cell or 'speed-up' in column
            or column.startswith('vs ')
            or 'ratio' in column or cell.rstrip().endswith(('x scipy', 'x ets().eval(Q)')))


def half_unit(cell):
    """Return half a unit of the last printed digit of a cell's number (its rounding)."""
    match = NUMBER.search(cell.replace('**', ''))
    digits = match.group().split('.')[1] if match and '.' in match.group() else ''
    return 0.5 * 10.0 ** -len(digits)


def worse(column, before, after):
    """Tell whether a ratio got more than 10% worse, beyond its rounding (False otherwise)."""
    b, a = value(before), value(after)
    if not is_ratio(column, after) or not b or not a or b <= 0 or a <= 0:
        return False
    if higher_is_better(column, after):  # b / a, with the rounding in a's favour
        return (b - half_unit(before)) / (a + half_unit(after)) > WORSE
    return (a - half_unit(after)) / (b + half_unit(before)) > WORSE


def median_row(header, rows):
    """
    Return the median of several runs' cells of one row, as one run's whole row.

    The runs are ordered by the row's first ratio (else its first number), from best to
    worst, and the middle one is taken (the better middle one of an even count), so a row's
    figures always come from one run.
    """
    for i, column in enumerate(header[1:]):
        if rows[0][i:] and is_ratio(column, rows[0][i]) and value(rows[0][i]) is not None:
            break
    else:
        i = next((k for k, cell in enumerate(rows[0]) if value(cell) is not None), None)
        if i is None:
            return rows[0]
        column = header[1 + i]
    usable = [row for row in rows if len(row) > i and value(row[i]) is not None]
    best_first = bool(higher_is_better(column, usable[0][i]))
    usable.sort(key=lambda row: value(row[i]), reverse=best_first)
    return usable[(len(usable) - 1) // 2]


def merged(paths):
    """Return the tables of several runs of one revision, each row its median run."""
    runs = [tables(open(path, encoding='utf-8').read()) for path in paths]
    out = {}
    for key, (header, rows) in runs[0].items():
        out[key] = (header, {
            label: median_row(header, [cells] + [run[key][1][label] for run in runs[1:]
                                                 if key in run and label in run[key][1]])
            for label, cells in rows.items()})
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--before', nargs='+', required=True)
    parser.add_argument('--after', nargs='+', required=True)
    parser.add_argument('--label', default='the baseline revision')
    args = parser.parse_args(argv)
    before, after = merged(args.before), merged(args.after)
    runs = 'one run each'
    if len(args.before) + len(args.after) > 2:
        runs = (f'{len(args.before)} and {len(args.after)} runs, each row the median run of '
                'its side (ordered by the row ratio)')
    out = ['## Core before and after (issue #23), one `make bench`', '',
           f'Before: `{args.label}`, the tree before issue #23 simplified the core; after: '
           f'this tree; {runs}, before -> after. WORSE marks a ratio (ours vs a peer of the '
           'same run) more than 10% worse.', '']
    marked = 0
    for key, (header, rows_after) in after.items():
        title, number = key
        if key not in before or title == 'Machine':
            continue
        rows_before = before[key][1]
        common = [label for label in rows_after if label in rows_before]
        if not common:
            continue
        if number == 1:
            out += [f'### {title}', '']
        out += ['| ' + ' | '.join(header) + ' |', '| --- |' + ' ---: |' * (len(header) - 1)]
        for label in common:
            cells = []
            for column, b, a in zip(header[1:], rows_before[label], rows_after[label]):
                flag = worse(column, b, a)
                marked += flag
                cells.append(f'{b} -> {a}' + (' **WORSE**' if flag else '') if b != a else a)
            out.append('| ' + ' | '.join([label] + cells) + ' |')
        out.append('')
    out.append(f'{marked} ratio(s) more than 10% worse.' if marked
               else 'No ratio is more than 10% worse.')
    print('\n'.join(out))


if __name__ == '__main__':
    main()
