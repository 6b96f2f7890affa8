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
The one input reader of the core: arrays, tolerances, batch layout and the error type.

Every public core function accepts one item or an (N, ...) batch. The helpers here turn
the input into a float64 array, check its trailing shape and finiteness, and raise
``InputError`` (a ``ValueError``) whose message names the argument and, for batches, the
0-based index of the first bad item (``item 5: ...``); ``field`` and ``index`` carry the
same facts as attributes, so callers relabel errors without reading the text.
"""

import math
import struct

import numpy as np

__all__ = ['InputError']


class InputError(ValueError):
    """
    Invalid input to a core function: a ValueError that carries its field and item.

    ``str(err)`` is ``'item 5: q_xyzw is zero (...)'``: the item prefix (batches of more
    than one item only), the field name, then the problem. ``field`` is the argument or
    parameter name, ``index`` the 0-based batch item (None for a single item or a whole
    argument) and ``problem`` the text after the field name.
    """

    def __init__(self, field, problem, index=None):
        self.field, self.problem, self.index = field, problem, index
        prefix = '' if index is None else f'item {index}: '
        super().__init__(f'{prefix}{field}{problem}')

    def renamed(self, field):
        """Return the same error about another field name (a ROS parameter, a request field)."""
        return InputError(field, self.problem, self.index)


def batch_error(field, problem, index, count):
    """Return the InputError of item index of a batch of count items (no prefix when 1)."""
    return InputError(field, problem, index if count > 1 else None)


def as_batch(value, name, item_shape):
    """
    Convert value to a float64 batch of items of item_shape.

    Parameters
    ----------
    value : array-like
        One item of shape item_shape or a batch of shape (N,) + item_shape.
    name : str
        Argument name used in error messages.
    item_shape : tuple of int
        Shape of one item, e.g. (4,) for a quaternion or (3, 3) for a matrix.

    Returns
    -------
    batch : ndarray, shape (N,) + item_shape
        A new float64 array (the input is never aliased).
    single : bool
        True when value was one item; callers return batch[0] then.

    Raises
    ------
    ValueError
        If the shape does not match or a value is not finite.

    """
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise InputError(name, f': cannot be read as numbers ({err})') from None
    item_shape = tuple(item_shape)
    if arr.shape == item_shape:
        single = True
        arr = arr.reshape((1,) + item_shape)
    elif arr.ndim == len(item_shape) + 1 and arr.shape[1:] == item_shape:
        single = False
    else:
        raise InputError(
            name, f': expected shape {item_shape} or (N, {", ".join(map(str, item_shape))})'
            f', got shape {arr.shape}')
    check_finite(arr, name)
    return arr, single


def check_finite(batch, name):
    """
    Raise ValueError naming the first item of batch that holds NaN or inf.

    batch has the item index on its first axis.
    """
    if batch.size and not np.isfinite(batch).all():
        bad = ~np.isfinite(batch.reshape(batch.shape[0], -1)).all(axis=1)
        index = int(np.argmax(bad))
        raise batch_error(name, f' is not finite ({format_values(batch[index])})', index,
                          batch.shape[0])


def first_bad(mask):
    """Return the index of the first True in a 1-D boolean mask, or None."""
    mask = np.asarray(mask, dtype=bool)
    if mask.any():
        return int(np.argmax(mask))
    return None


def format_values(values):
    """Format an array compactly for an error message."""
    flat = np.asarray(values, dtype=np.float64).ravel()
    return '[' + ', '.join(f'{v:.6g}' for v in flat) + ']'


def unbatch(batch, single):
    """Return batch[0] when the input was a single item, else batch."""
    return batch[0] if single else batch


#: Items per block of the batch loops (one float64 row of a block is 64 KiB).
BLOCK = 8192
DEFAULT_TOLERANCE = 1e-6

_NDARRAY = np.ndarray
_FLOAT64 = np.dtype(np.float64)
_FLOAT = float
_EMPTY = np.empty
PACK3 = struct.Struct('3d').pack_into
PACK4 = struct.Struct('4d').pack_into
PACK9 = struct.Struct('9d').pack_into
PACK16 = struct.Struct('16d').pack_into
#: Batches of at most this many items take the float path item by item (same bits, and
#: faster than the block loop's fixed cost of about 60 us).
SMALL_BATCH = 16


# --------------------------------------------------------------------------- input

def check_tolerance(tolerance):
    """Return tolerance as a float, or raise ValueError unless it is finite and >= 0."""
    value = float(tolerance)
    if not math.isfinite(value) or value < 0.0:
        raise InputError('tolerance', f' must be a finite number >= 0, got {tolerance!r}')
    return value


def fast_tolerance(tolerance):
    """Return a valid tolerance as a float, or None (the reference path then raises)."""
    if tolerance is DEFAULT_TOLERANCE:
        return tolerance
    try:
        return check_tolerance(tolerance)
    except (TypeError, ValueError):
        return None


class CheckMemo:
    """
    The last float64 array that passed a check, recognised again by its shape and bytes.

    A single-item fast path asks ``recall`` first: the same matrix given again (a transform
    applied to one point after another) is not checked again. The check is a pure function
    of the bytes and the tolerance, so the answer is the same; a changed array has other
    bytes. One entry, replaced whole (safe across threads).
    """

    __slots__ = ('_entry',)

    def __init__(self):
        self._entry = (None, None, None, None)

    def recall(self, value, tolerance):
        """Return (floats, key) for value: floats remembered for it (else None), its key."""
        if type(value) is not _NDARRAY or value.dtype is not _FLOAT64:
            return None, None
        key = (value.shape, value.tobytes())
        shape, data, tol, floats = self._entry
        if tol is tolerance and shape == key[0] and data == key[1]:
            return floats, key
        return None, key

    def store(self, key, tolerance, floats):
        """
        Remember that the array of key passed the check with tolerance; return the floats.

        They are kept, and returned, as a tuple: no caller can change what is remembered.
        """
        floats = tuple(floats)
        if key is not None and type(tolerance) is _FLOAT:
            self._entry = (key[0], key[1], tolerance, floats)
        return floats


def read_items(value, name, item_shape):
    """
    Return value as a float64 (N,) + item_shape array (no copy when possible), single flag.

    Only the shape is checked here; the values are checked by the callers' formulas.
    Never write into the result: it may be the caller's array.
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        return as_batch(value, name, item_shape)  # raises the standard message
    if arr.shape == item_shape:
        return arr.reshape((1,) + item_shape), True
    if arr.ndim == len(item_shape) + 1 and arr.shape[1:] == item_shape:
        return arr, False
    return as_batch(arr, name, item_shape)  # raises the standard shape message


def floats4(value):
    """Return the 4 floats of a (4,) float64 array or a 4-sequence of floats, else None."""
    kind = type(value)
    if kind is _NDARRAY:
        if value.dtype is not _FLOAT64 or value.size != 4:
            return None
        values = value.tolist()
        return values if type(values[0]) is _FLOAT else None  # else not of shape (4,)
    if (kind is list or kind is tuple) and len(value) == 4:
        x, y, z, w = value
        if type(x) is _FLOAT and type(y) is _FLOAT and type(z) is _FLOAT \
                and type(w) is _FLOAT:
            return value
    return None


def floats16(value):
    """Return the 16 floats of a (4, 4) float64 array, else None."""
    if type(value) is _NDARRAY and value.shape == (4, 4) and value.dtype is _FLOAT64:
        a, b, c, d = value.tolist()
        return a + b + c + d
    return None


def finite_floats(value, reader):
    """Return reader(value) (a list of floats, or None) when it is not None and all finite."""
    values = reader(value)
    if values is None or not math.isfinite(sum(values)):
        return None  # a non-finite value (or an overflowing sum): the reference path decides
    return values


def floats3(value):
    """Return the 3 floats of a (3,) float64 array or a 3-sequence of floats, else None."""
    kind = type(value)
    if kind is _NDARRAY:
        if value.shape != (3,) or value.dtype is not _FLOAT64:
            return None
        return value.tolist()
    if (kind is list or kind is tuple) and len(value) == 3:
        x, y, z = value
        if type(x) is _FLOAT and type(y) is _FLOAT and type(z) is _FLOAT:
            return value
    return None


def floats9(value):
    """Return the 9 floats of a (3, 3) float64 array or nested 3x3 float lists, else None."""
    kind = type(value)
    if kind is _NDARRAY:
        if value.shape != (3, 3) or value.dtype is not _FLOAT64:
            return None
        a, b, c = value.tolist()
        return a + b + c
    if (kind is list or kind is tuple) and len(value) == 3:
        rows = []
        for row in value:
            if (type(row) is not list and type(row) is not tuple) or len(row) != 3:
                return None
            for entry in row:
                if type(entry) is not _FLOAT:
                    return None
            rows.extend(row)
        return rows
    return None


def vector3(values):
    """Return a new (3,) float64 array holding 3 floats (bit for bit; faster than np.array)."""
    out = _EMPTY(3)
    PACK3(out, 0, *values)
    return out


def vector4(values):
    """Return a new (4,) float64 array holding 4 floats (bit for bit; faster than np.array)."""
    out = _EMPTY(4)
    PACK4(out, 0, *values)
    return out


def small_batch(value, item_shape):
    """Return a float64 (N,) + item_shape ndarray with 1 <= N <= SMALL_BATCH, else None."""
    if type(value) is _NDARRAY and value.dtype is _FLOAT64 \
            and value.ndim == len(item_shape) + 1 and value.shape[1:] == item_shape \
            and 1 <= value.shape[0] <= SMALL_BATCH:
        return value
    return None


def small_items(value, item_shape):
    """
    Return the items of a batch of 1 to SMALL_BATCH items as a list, else None.

    A float64 (N,) + item_shape ndarray gives its rows as nested lists of floats; a list of
    1 to SMALL_BATCH items is returned as it is, for the caller's float reader (``floats4``
    ...) to accept or refuse each item (no numpy call: a list of message values stays a list).
    """
    if type(value) is list:
        return value if 1 <= len(value) <= SMALL_BATCH else None
    small = small_batch(value, item_shape)
    return None if small is None else small.tolist()


def blocks(count):
    """Yield the slices of consecutive blocks of at most BLOCK items covering range(count)."""
    for start in range(0, count, BLOCK):
        yield slice(start, min(start + BLOCK, count))


def put(out, rows, scratch):
    """Write K component rows into out, shape (b, K), through a (K, BLOCK) scratch array."""
    block = scratch[:, :out.shape[0]]
    for index, row in enumerate(rows):
        block[index] = row
    out[...] = block.T  # one transposing copy beats K strided column writes


# --------------------------------------------------------------------------- component-major

def cm(batch):
    """Return a C-contiguous component-major (K, N) copy of an (N, ...) batch."""
    return np.ascontiguousarray(batch.reshape(batch.shape[0], math.prod(batch.shape[1:])).T)


def rm(comp, item_shape):
    """Return the C-contiguous (N,) + item_shape array of a component-major (K, N) array."""
    return np.ascontiguousarray(comp.T).reshape((comp.shape[1],) + tuple(item_shape))


def batch_cm(value, name, item_shape):
    """Return the validated component-major (K, N) copy of value and the single flag."""
    batch, single = as_batch(value, name, item_shape)
    return cm(batch), single


def common_count(*counts_and_names):
    """Return the broadcast batch length of (count, name) pairs (each N or 1)."""
    total = 1
    for count, name in counts_and_names:
        if count != 1:
            if total not in (1, count):
                listing = ', '.join(f'{name} has {n} items' for n, name in counts_and_names)
                raise InputError(name, f': batch lengths do not match: {listing} '
                                 '(expected equal lengths, or one item for all)')
            total = count
    return total
