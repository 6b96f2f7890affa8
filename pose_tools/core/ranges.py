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
The physical ranges of every input the core accepts, and the one range checker.

Finite is not enough: a DH ``theta = 1e308`` overflows ``q + theta`` and a focal length of
1e-300 pixels overflows every projection. Each input below has a range that holds any real
robot or camera with a wide margin, and every result computed from inputs inside the ranges
is finite (tested in test/core/test_ranges.py). Inputs outside are refused up front with an
``InputError`` naming the field and the first bad entry::

    alpha[1] = 90 is outside [-6.283, 6.283] rad (degrees given?)

Bounds are inclusive. The table (also in docs/CONVENTIONS.md, "Ranges"):

- ``MAX_LENGTH`` (m): DH ``a`` and ``d``, base/tool transform translations, prismatic joint
  values, the camera position in the world (and the extrinsics' translation).
- ``MAX_DH_ANGLE`` (rad): DH ``alpha`` and ``theta`` (one turn either way).
- ``MAX_JOINT_ANGLE`` (rad): revolute joint values (continuous joints accumulate turns).
- ``FOCAL_LENGTH_RANGE`` (pixels): fx, fy (of K and of P).
- ``MAX_PIXEL_COORDINATE`` (pixels): cx, cy, skew (of K and of P) and the pixels given to
  ``backproject_pixels``.
- ``MAX_BASELINE_TERM`` (pixels times metres): P's ``Tx`` and ``Ty`` (``-fx' * baseline``).
- ``IMAGE_SIZE_RANGE`` (pixels): width and height (also CameraInfo's full resolution).
- ``MAX_DISTORTION``: each distortion coefficient (dimensionless).
- ``MAX_COORDINATE`` (m): each coordinate of the points given to ``project_points`` and the
  depths given to ``backproject_pixels``.

Points with ``0 < Z`` far below the lateral offsets (``|x| / Z`` near 1e290) still give
pixels beyond the float range (inf, reported outside the image), as the projection
documents; a point at Z >= 1e-6 m inside the ranges always projects to finite pixels,
except on a pole of a ``rational_polynomial`` lens (``1 + k4 r^2 + k5 r^4 + k6 r^6 = 0``).
"""

import math

import numpy as np

from ._arrays import batch_error, InputError

__all__ = ['FOCAL_LENGTH_RANGE', 'IMAGE_SIZE_RANGE', 'MAX_BASELINE_TERM', 'MAX_COORDINATE',
           'MAX_DH_ANGLE', 'MAX_DISTORTION', 'MAX_JOINT_ANGLE', 'MAX_LENGTH',
           'MAX_PIXEL_COORDINATE', 'MAX_PIXEL_PITCH', 'check_range']

#: Largest |length| in metres: DH a and d, base/tool translations, prismatic joint values,
#: the camera position.
MAX_LENGTH = 1.0e4
#: Largest |DH alpha| and |DH theta| in radians (one turn; 90 would be degrees by mistake).
MAX_DH_ANGLE = 2.0 * math.pi
#: Largest |revolute joint value| in radians (continuous joints accumulate turns).
MAX_JOINT_ANGLE = 1.0e6
#: (lowest, highest) focal length fx, fy in pixels.
FOCAL_LENGTH_RANGE = (1.0e-3, 1.0e7)
#: Largest |cx|, |cy|, |skew| and |pixel coordinate| given to back-projection, in pixels.
MAX_PIXEL_COORDINATE = 1.0e7
#: Largest |Tx|, |Ty| of a rectified projection P (``-fx' * baseline``: pixels times metres).
MAX_BASELINE_TERM = FOCAL_LENGTH_RANGE[1] * MAX_LENGTH
#: (smallest, largest) image width and height in pixels.
IMAGE_SIZE_RANGE = (1, 65536)
#: Largest |distortion coefficient|.
MAX_DISTORTION = 1.0e4
#: Largest physical pixel size in millimetres (sensor pixels are microns to tens of microns).
MAX_PIXEL_PITCH = 10.0
#: Largest |coordinate| of a point to project and largest back-projection depth, in metres.
MAX_COORDINATE = 1.0e12

_DEGREES_HINT = ' (degrees given?)'


def degrees_hint(value):
    """Return the hint of a DH angle that looks like degrees (7 <= |value| <= 360), else ''."""
    return _DEGREES_HINT if 7.0 <= abs(value) <= 360.0 else ''


def check_range(values, low, high, field, unit='', batch=False, labels=None, hint=None):
    """
    Raise InputError naming the first entry of values outside [low, high]; else return.

    Parameters
    ----------
    values : float or array-like
        One number, a 1-D list (entries named ``field[i]``) or, with ``batch``, an (N,) or
        (N, K) batch whose first axis is the item (``item 5: field[i]`` for N > 1).
        NaN counts as outside; callers check finiteness first for their own wording.
    low, high : float or array-like
        Inclusive bounds, broadcast against values (a bound per entry: ``MAX_LENGTH`` for
        prismatic joints, ``MAX_JOINT_ANGLE`` for revolute ones).
    field : str
        The argument or parameter name (``InputError.field``).
    unit : str or sequence of str, optional
        Unit named after the bounds (``'m'``, ``'rad'``, ``'pixels'``; '' for none), or one
        per entry of an item.
    batch : bool, optional
        Whether the first axis of values is the batch item.
    labels : sequence of str, optional
        A label per entry, shown after the index: ``q[2] (joint elbow) = ...``.
    hint : str or callable, optional
        Appended to the message; a callable gets the bad value and returns the text.

    Raises
    ------
    InputError
        ``field[i] = value is outside [low, high] unit`` (``field = value ...`` for one
        number), with ``index`` the batch item when batch is True.

    """
    arr = np.asarray(values, dtype=np.float64)
    inside = (arr >= low) & (arr <= high)
    if inside.all():
        return
    lows = np.broadcast_to(np.asarray(low, dtype=np.float64), arr.shape)
    highs = np.broadcast_to(np.asarray(high, dtype=np.float64), arr.shape)
    count, item = None, None
    if batch:
        count = arr.shape[0]
        item = int(np.argmin(inside.reshape(count, -1).all(axis=1)))
        arr, inside, lows, highs = arr[item], inside[item], lows[item], highs[item]
    entry = int(np.argmin(inside.ravel()))
    value, low, high = (float(a.ravel()[entry]) for a in (arr, lows, highs))
    if arr.ndim == 0:
        where = ''
    else:
        where = f'[{entry}]' if labels is None else f'[{entry}] ({labels[entry]})'
    if not isinstance(unit, str):
        unit = unit[entry]
    extra = hint(value) if callable(hint) else (hint or '')
    problem = (f'{where} = {_number(value, 6)} is outside [{_number(low, 4)}, {_number(high, 4)}]'
               f'{" " + unit if unit else ""}{extra}')
    if batch:
        raise batch_error(field, problem, item, count)
    raise InputError(field, problem)


def _number(value, digits):
    """Format value with digits significant digits, an integer exactly (65536, not 6.554e+04)."""
    text = f'{value:.{digits}g}'
    if abs(value) < 1e15 and value == int(value) and float(text) != value:
        return str(int(value))
    return text


def check_magnitude(values, bound, field, unit='', **options):
    """Check ``|value| <= bound`` for every value: ``check_range(values, -bound, bound, ...)``."""
    check_range(values, -bound, bound, field, unit, **options)
