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
Floats, arrays and strings: the building blocks of every strategy (numpy and hypothesis only).

Two families: finite, normal values for the core's properties (``floats``, ``batches`` and the
rotation batches), and values of a fuzzed request (``numbers``, ``flat_values``, ``items``,
``strings``): moderate ones, and when not clean also the specials (signed zeros, subnormals,
the largest float, NaN, inf). Large arrays come from a seeded numpy generator, so a request of
thousands of items costs hypothesis one integer.
"""

import math

from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
import numpy as np

# -- values of the core's properties ---------------------------------------------------------

ADVERSARIAL_ANGLES = (0.0, 1e-12, -1e-12, 1e-8, -1e-8, math.pi, -math.pi, math.pi / 2,
                      -math.pi / 2, math.pi / 2 + 1e-9, math.pi / 2 - 1e-9,
                      math.pi / 2 + 1e-6, -math.pi / 2 + 1e-6, math.pi - 1e-9, 1e-9,
                      2 * math.pi, -1.5 * math.pi)
TINY_ANGLES = (1e-12, 1e-8, 1e-6, 1e-4)


def floats(low, high):
    """Return a strategy of finite, normal floats in [low, high]."""
    return st.floats(low, high, allow_nan=False, allow_infinity=False,
                     allow_subnormal=False)


ANGLE = st.one_of(floats(-7.0, 7.0), st.sampled_from(ADVERSARIAL_ANGLES))


def batches(item_shape, elements, max_items=8):
    """Return a strategy of (N,) + item_shape float arrays, N in 1..max_items."""
    shape = st.integers(1, max_items).map(lambda n: (n,) + tuple(item_shape))
    return hnp.arrays(np.float64, shape, elements=elements)


def _nonzero_rows(q, fallback):
    q = q.copy()
    q[np.linalg.norm(q, axis=1) < 1e-3] = fallback
    return q


def unit_rows(arr):
    """Return the rows of a 2-D array scaled to norm 1."""
    return arr / np.linalg.norm(arr, axis=1)[:, None]


DIRECTIONS = unit_rows(np.array([
    [1, 0, 0], [0, 1, 0], [0, 0, 1], [-1, 0, 0], [0, -1, 0], [0, 0, -1],
    [1, 1, 0], [1, 0, 1], [0, 1, 1], [1, -1, 0], [-1, 0, 1], [0, 1, -1],
    [1, 1, 1], [-1, 1, 1], [1, -1, 1], [1, 1, -1], [1, 2, 3], [-3, 0.5, 2],
], dtype=float))

EULER_ANGLE_BATCHES = batches((3,), ANGLE)
QUATERNION_BATCHES = st.tuples(
    batches((4,), st.one_of(floats(-1.0, 1.0), st.sampled_from((0.0, 1.0, -1.0, 1e-9)))),
    st.sampled_from((1.0, 1e-3, 7.5, 1e3)),
).map(lambda pair: _nonzero_rows(pair[0], (0.3, -0.2, 0.1, -0.9)) * pair[1])
AXIS_BATCHES = batches((3,), st.one_of(floats(-2.0, 2.0), st.sampled_from((0.0, 1.0)))).map(
    lambda axes: _nonzero_rows(axes, (0.0, 0.0, 1.0)))
ROTVEC_BATCHES = st.one_of(
    batches((3,), floats(-6.0, 6.0)),
    st.tuples(st.sampled_from(DIRECTIONS.tolist()),
              st.sampled_from(ADVERSARIAL_ANGLES + TINY_ANGLES)).map(
        lambda pair: np.array([pair[0]]) * pair[1]),
)

# -- values of a fuzzed request ----------------------------------------------------------------

LARGEST = 1.7976931348623157e308
SPECIAL = (0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, -1e-300, 5e-324, -5e-324, 2.2250738585072014e-308,
           1e-170, 1e154, 1e300, -1e300, 2.0 ** 1023, 4.5e15, LARGEST, -LARGEST, math.pi,
           math.nan, math.inf, -math.inf)
UNICODE = 'é ß 漢字 🙂 Ω \u200b \u202e a\u0301 \t \n ｘ \U0001f916 \ufeff / .. * %s {} \\ " \''
cleanliness = st.sampled_from((True, True, False))


def numbers(clean):
    """Return moderate floats, or (not clean) also the specials, NaN, inf and any float."""
    moderate = st.floats(-10.0, 10.0)
    if clean:
        return moderate
    return st.one_of(moderate, moderate, st.sampled_from(SPECIAL), st.floats())


def bulk(seed, size, clean):
    """Return size floats from a seeded generator (a few specials when not clean)."""
    rng = np.random.default_rng(seed)
    values = rng.normal(0.0, 3.0, size)
    if not clean and size:
        picks = rng.integers(0, size, 3)
        values[picks] = rng.choice(np.array(SPECIAL), 3)
    return values.tolist()


@st.composite
def flat_values(draw, width, clean, max_items=6):
    """Return a float list of whole items of width values (wrong lengths when not clean)."""
    extra = 0 if clean else draw(st.sampled_from((0, 0, 0, 1, -1, width + 1)))
    if draw(st.integers(0, 11)) == 0:
        size = max(0, draw(st.sampled_from((1000, 3000))) * width + extra)
        return bulk(draw(st.integers(0, 2 ** 32 - 1)), size, clean)
    size = max(0, draw(st.integers(0, max_items)) * width + extra)
    return draw(st.lists(numbers(clean), min_size=size, max_size=size))


@st.composite
def items(draw, width, clean=None):
    """Return an (N, width) array (N may be 0): a few specials in it when not clean."""
    clean = draw(cleanliness) if clean is None else clean
    arr = np.reshape(draw(flat_values(width, True)), (-1, width))
    if not clean and arr.size:
        flat = arr.ravel()
        for _ in range(draw(st.integers(1, 3))):
            flat[draw(st.integers(0, flat.size - 1))] = draw(numbers(False))
    return arr


def sized_lists(elements, size):
    """Return lists of exactly size (at least 0) elements."""
    return st.lists(elements, min_size=max(0, size), max_size=max(0, size))


_text = st.text(st.characters(codec='utf-8', exclude_categories=('Cs',)), max_size=12)
_long = st.tuples(st.sampled_from(('x', 'é', '漢', '🙂', 'ab ')), st.integers(100, 10_000)).map(
    lambda pair: pair[0] * pair[1])
#: Any text: short and unicode mostly, sometimes 100 to 10,000 characters.
strings = st.integers(0, 15).flatmap(lambda i: _long if i == 0 else _text)


def mostly(valid, odd=()):
    """Return one of the valid strings 9 times in 10, else an odd one or any text."""
    odd = tuple(odd) + tuple(UNICODE.split(' ')) + tuple(v.upper() for v in valid if v)
    return st.integers(0, 9).flatmap(
        lambda i: st.sampled_from(valid) if i else st.sampled_from(odd) | strings)


uint32 = st.one_of(st.sampled_from((0, 1, 2, 3, 480, 640, 2 ** 16, 2 ** 20 + 1, 2 ** 31,
                                    2 ** 32 - 1)),
                   st.integers(0, 2 ** 32 - 1))
int64 = st.one_of(st.sampled_from((0, 1, -1, 2, 3, 7, 100, 640, 2 ** 31, 2 ** 63 - 1, -2 ** 63)),
                  st.integers(-2 ** 63, 2 ** 63 - 1))
