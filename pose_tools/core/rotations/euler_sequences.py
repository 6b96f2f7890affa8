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
Euler sequences: their spellings, their descriptions and the plans of the Euler formulas.

A sequence is three letters from x, y, z with no axis twice in a row, lowercase extrinsic
(``'xyz'``: ``R = Rz(a3) Ry(a2) Rx(a1)``), uppercase intrinsic (``'XYZ'``:
``R = Rx(a1) Ry(a2) Rz(a3)``), or tf_transformations' ``'sxyz'`` / ``'rxyz'``. The formulas
(``euler``) use a sequence in its product form ``R = R_i(x) R_j(y) R_k(z)``: intrinsic
angles are (x, y, z), extrinsic ones (z, y, x) with the axes reversed. Each spelling is
parsed once, into the table ``sequence`` reads.
"""

import collections

from .._arrays import InputError

__all__ = ['EULER_SEQUENCES', 'describe_euler_sequence', 'parse_euler_sequence']

#: The 12 Euler axis sequences (6 Tait-Bryan, then 6 proper Euler), lowercase.
EULER_SEQUENCES = ('xyz', 'xzy', 'yxz', 'yzx', 'zxy', 'zyx',
                   'xyx', 'xzx', 'yxy', 'yzy', 'zxz', 'zyz')

#: A parsed sequence: its axes and kind, and the plans of its two formulas.
Sequence = collections.namedtuple('Sequence', 'axes intrinsic angles product')

#: Where the arctan2 arguments of ``euler.euler_from_matrix`` come from. Each argument is
#: (entry index of R's row-major entries, sign); ``hypotenuse`` is the two entries whose root
#: sum square is the middle angle's x (Tait-Bryan) or y (proper Euler) argument; ``middle`` is
#: its other argument; ``first``, ``third`` and ``lock`` are (y, x) argument pairs.
AnglePlan = collections.namedtuple('AnglePlan', 'tait_bryan hypotenuse middle first third lock')

#: The product ``q = q_i(x) q_j(y) q_k(z)``: sign is that of the permutation (i, j, n) with n
#: the third axis; roles says where v_k, v_p, v_r sit in (v_i, v_j, v_n) for the cyclic
#: (k, p, r); order where the x, y, z components sit in (k, p, r).
ProductPlan = collections.namedtuple('ProductPlan', 'sign intrinsic roles order')


def _entry(row, column, sign=1.0):
    return (3 * row + column, sign)


def _angle_plan(ints, intrinsic):
    """
    Return the AnglePlan of a sequence of axis numbers.

    ``R = R_i(x) R_j(y) R_k(z)``; n is the axis other than i and j, s the sign of the
    permutation (i, j, n) of (0, 1, 2).
    """
    i, j, k = ints if intrinsic else ints[::-1]
    n = 3 - i - j
    s = 1.0 if (j - i) % 3 == 1 else -1.0
    if i != k:  # Tait-Bryan: middle = atan2(s r_ik, hypot(r_ii, r_ij))
        hypotenuse, middle = (4 * i, 3 * i + j), _entry(i, k, s)
        x_angle = (_entry(j, k, -s), _entry(k, k))
        z_angle = (_entry(i, j, -s), _entry(i, i))
    else:  # proper Euler: middle = atan2(hypot(r_ij, r_in), r_ii)
        hypotenuse, middle = (3 * i + j, 3 * i + n), _entry(i, i)
        x_angle = (_entry(j, i), _entry(n, i, -s))
        z_angle = (_entry(i, j), _entry(i, n, s))
    first, third = (x_angle, z_angle) if intrinsic else (z_angle, x_angle)
    # At gimbal lock the third angle of the sequence (z when intrinsic, x when extrinsic) is 0
    # and the other outer angle is read from column j (R e_j = R_i(x) e_j) or row j.
    if intrinsic:
        lock = (_entry(n, j, s), _entry(j, j))
    elif i != k:
        lock = (_entry(j, i, s), _entry(j, j))
    else:
        lock = (_entry(j, n, -s), _entry(j, j))
    return AnglePlan(i != k, hypotenuse, middle, first, third, lock)


def _product_plan(ints, intrinsic):
    """Return the ProductPlan of a sequence of axis numbers."""
    i, j, k = ints if intrinsic else ints[::-1]
    n = 3 - i - j
    p, r = (k + 1) % 3, (k + 2) % 3
    by_axis = {i: 0, j: 1, n: 2}
    return ProductPlan(1.0 if (j - i) % 3 == 1 else -1.0, intrinsic,
                       (by_axis[k], by_axis[p], by_axis[r]),
                       tuple((k, p, r).index(axis) for axis in range(3)))


def _build_table():
    table = {}
    for axes in EULER_SEQUENCES:
        ints = tuple('xyz'.index(letter) for letter in axes)
        for spelling, intrinsic in ((axes, False), (axes.upper(), True),
                                    ('s' + axes, False), ('r' + axes, True)):
            table[spelling] = Sequence(axes, intrinsic, _angle_plan(ints, intrinsic),
                                       _product_plan(ints, intrinsic))
    return table


_TABLE = _build_table()
_VALID_FORMS = (
    'expected 3 letters from x, y, z with no axis twice in a row: lowercase for extrinsic '
    "(fixed axes, e.g. 'xyz'), uppercase for intrinsic (rotating axes, e.g. 'ZYX'), never "
    "mixed, or the tf_transformations spelling with 's' (static = extrinsic, 'sxyz') or 'r' "
    "(rotating = intrinsic, 'rzyz') in front; the 12 sequences are "
    + ', '.join(EULER_SEQUENCES))


def sequence(seq):
    """Return the Sequence of a spelling; InputError (field ``seq``) for anything else."""
    entry = _TABLE.get(seq) if isinstance(seq, str) else None
    if entry is None:
        raise InputError('seq', f': unknown Euler sequence {seq!r}; {_VALID_FORMS}')
    return entry


def parse_euler_sequence(seq):
    """
    Parse an Euler sequence in scipy or tf_transformations spelling.

    Parameters
    ----------
    seq : str
        ``'xyz'`` (extrinsic), ``'XYZ'`` (intrinsic), ``'sxyz'`` (= ``'xyz'``) or
        ``'rxyz'`` (= ``'XYZ'``), for any of the 12 axis sequences.

    Returns
    -------
    axes : str
        The three axis letters, lowercase, in the order of the angles, e.g. ``'zyz'``.
    intrinsic : bool
        True for rotating (current) axes, False for fixed (static) axes.

    Raises
    ------
    ValueError
        For anything else (mixed case, an axis twice in a row, wrong length, empty, not a
        string); the message lists the valid forms.

    """
    parsed = sequence(seq)
    return parsed.axes, parsed.intrinsic


def describe_euler_sequence(seq):
    """
    Describe an Euler sequence in words and as a matrix product.

    Parameters
    ----------
    seq : str
        Euler sequence (see ``parse_euler_sequence``).

    Returns
    -------
    text : str
        E.g. ``"xyz: extrinsic (fixed axes) x, then y, then z; R = Rz(a3) Ry(a2) Rx(a1)"``.

    """
    axes, intrinsic = parse_euler_sequence(seq)
    scipy_name = axes.upper() if intrinsic else axes
    name = seq if seq == scipy_name else f'{seq} (= {scipy_name})'
    factors = [f'R{letter}(a{n})' for n, letter in enumerate(axes, start=1)]
    if intrinsic:
        steps = f"{axes[0]}, then {axes[1]}', then {axes[2]}''"
        return f'{name}: intrinsic (rotating axes) {steps}; R = {" ".join(factors)}'
    steps = f'{axes[0]}, then {axes[1]}, then {axes[2]}'
    return f'{name}: extrinsic (fixed axes) {steps}; R = {" ".join(reversed(factors))}'
