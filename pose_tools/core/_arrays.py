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
    item_shape = tuple(item_shape)
    arr, single = _read(value, name, item_shape, np.array)
    arr = arr.reshape((-1,) + item_shape)
    check_finite(arr, name)
    return arr, single


def _read(value, name, item_shape, convert=np.asarray):
    """
    Return (convert(value) as float64, single): one item of item_shape or a batch of them.

    ``InputError`` for what numpy cannot read as numbers and for any other shape.
    """
    try:
        arr = convert(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise InputError(name, f': cannot be read as numbers ({err})') from None
    if arr.shape == item_shape:
        return arr, True
    if arr.ndim == len(item_shape) + 1 and arr.shape[1:] == item_shape:
        return arr, False
    raise InputError(
        name, f': expected shape {item_shape} or (N, {", ".join(map(str, item_shape))})'
        f', got shape {arr.shape}')


def read_items(value, name, item_shape):
    """
    Return value as a float64 (N,) + item_shape array and the single flag (one item: N = 1).

    Only the shape is checked (``as_batch``'s messages), for callers that check the values
    in their own pass; no copy when possible, so never write into the result.
    """
    arr, single = _read(value, name, item_shape)
    return arr.reshape((-1,) + item_shape), single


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


# --------------------------------------------------------------------------- one path

# Every public function reads each argument with ``components``, runs its one formula on the
# components and returns its result, usually through ``evaluate``. One item gives Python
# floats, a batch gives numpy rows (a (K, N) array), and the formula is the same code for
# both: ``+ - * /``, ``abs`` and comparisons with ``&`` and ``|`` behave alike on floats and
# rows, and ``sqrt``, ``where``, the numpy routines below, ``not_``, ``any_true`` and
# ``raise_for`` are the few operations that need a word for each (never ``not``, ``~``,
# ``and``, ``or`` or ``if`` on values). IEEE arithmetic is correctly rounded and nothing is
# fused, so an item gives bitwise the same result alone and in any batch.

_PYFLOAT = float
_isfinite = math.isfinite


def components(value, name, item_shape, finite=True):
    """
    Return (components, single) of one item of item_shape or an (N,) + item_shape batch.

    components are the item's K = prod(item_shape) values as a list of Python floats, or,
    for a batch, a (K, N) float64 array whose rows are the components (iterating it yields
    the rows; a view of the caller's array when possible: never write into it). Every value
    is checked finite unless finite is False; ``InputError`` names the argument, the
    expected shape, and a batch's first bad item.
    """
    if type(value) is _PYFLOAT and item_shape == ():  # a float needs no array
        if finite and not _isfinite(value):
            raise InputError(name, f' is not finite ({format_values(value)})')
        return [value], True
    arr, single = _read(value, name, item_shape)
    if single:
        values = arr.ravel().tolist()
        if finite:
            total = sum(values)
            if total - total != 0.0 and not all(map(_isfinite, values)):  # inf - inf, NaN
                raise InputError(name, f' is not finite ({format_values(arr)})')
        return values, True
    if finite:
        check_finite(arr, name)
    return arr.reshape(arr.shape[0], math.prod(item_shape)).T, False


def result(entries, item_shape):
    """
    Return a new item_shape float64 array of one item's K entries (floats) from a formula.

    A float64 scalar when item_shape is () (K = 1).
    """
    if item_shape == ():
        return _FLOAT64_SCALAR(entries[0])
    out = _EMPTY(item_shape)
    _PACKERS[len(entries)](out, 0, *entries)
    return out


def evaluate(formula, inputs, shapes):
    """
    Run formula on the components of inputs, item by item or block by block; return its result.

    inputs is a sequence of (value, name, item_shape); formula takes the components of each
    (floats for one item, rows for a batch) and returns the K entries of each output: one
    sequence for the one item shape ``shapes``, or a tuple of them for a tuple of shapes
    (several outputs, returned as a tuple). An input of one item pairs with each item of the
    others. A batch of one runs as its one item (and gets its batch axis back); a larger
    one runs in blocks of ``BLOCK`` rows, so temporaries stay in cache, with numpy's warnings
    off. The error about a batch is its first bad item's: what the item alone raises, with
    its index (``item 5: ...``); shapes and finiteness of every input are checked first. An
    error about an input of one item is raised as it is.
    """
    read = [components(value, name, shape) for value, name, shape in inputs]
    several = bool(shapes) and type(shapes[0]) is tuple
    count = None  # every input is one item
    for comps, single in read:
        if not single:
            count = common_count(*[(1 if single else comps.shape[1], name)
                                   for (comps, single), (_, name, _) in zip(read, inputs)])
            break
    if count is None:
        out = formula(*[comps for comps, _ in read])
        return tuple(map(result, out, shapes)) if several else result(out, shapes)
    out_shapes = shapes if several else (shapes,)
    if count == 1:
        outputs = _itemwise(formula, inputs, read, range(count), count)
        outputs = [np.array(entries, dtype=np.float64).reshape((count,) + shape)
                   for entries, shape in zip(zip(*outputs) if several else (outputs,),
                                             out_shapes)]
    else:
        outputs = _blockwise(formula, inputs, read, out_shapes, several, count)
    return tuple(outputs) if several else outputs[0]


def _itemwise(formula, inputs, read, indices, count):
    """Return formula's output for each item in indices, run on floats; raise the first error."""
    items = [(comps, True) if single else (comps[:, indices].T.tolist(), False)
             for comps, single in read]
    outputs = []
    for position, index in enumerate(indices):
        try:
            outputs.append(formula(*[comps if single else comps[position]
                                     for comps, single in items]))
        except InputError as err:
            if err.index is not None or any(
                    single and name == err.field
                    for (_, single), (_, name, _) in zip(read, inputs)):
                raise  # about an input of one item, paired with every item
            raise batch_error(err.field, err.problem, index, count) from None
    return outputs


def _blockwise(formula, inputs, read, out_shapes, several, count):
    """Return the (count, ...) outputs of formula run on blocks of rows of read."""
    outputs = [np.empty((count, math.prod(shape))) for shape in out_shapes]
    scratch = np.empty((max(out.shape[1] for out in outputs), min(count, BLOCK)))
    with np.errstate(all='ignore'):
        for part in blocks(count):
            try:
                # Contiguous rows: numpy 1.26's SIMD routines may fall back to other bits for
                # strided operands near the end of a buffer (arctan2 at a block's end).
                out = formula(*[comps if single else np.ascontiguousarray(comps[:, part])
                                for comps, single in read])
            except InputError as err:
                if err.index is None:
                    raise
                # The block's first bad item may fail a later check than the one that raised:
                # run the items up to the one named on floats, to raise the first one's error.
                _itemwise(formula, inputs, read, range(part.start, part.start + err.index + 1),
                          count)
                raise batch_error(err.field, err.problem, part.start + err.index,
                                  count) from None
            for target, entries in zip(outputs, out if several else (out,)):
                # The K rows into a component-major scratch block (a float broadcasts), then
                # one transposing copy into the (N, K) output.
                block = scratch[:len(entries), :part.stop - part.start]
                for row, entry in zip(block, entries):
                    row[...] = entry
                target[part] = block.T
    return [o.reshape((count,) + shape) for o, shape in zip(outputs, out_shapes)]


#: struct's pack_into of K float64 values, by K: writes one item's floats into its array.
_PACKERS = {count: struct.Struct(f'{count}d').pack_into for count in range(1, 65)}


def sqrt(x):
    """Return the square root of a float or of numpy rows (both correctly rounded)."""
    return math.sqrt(x) if type(x) is _PYFLOAT else np.sqrt(x)


def _numpy_routine(ufunc):
    """
    Return ufunc for floats (giving a float) or rows: numpy's routine either way.

    The math module's routines may differ from numpy's in the last bit, and an item must
    give the same bits alone and in a batch.
    """
    def routine(*args):
        value = ufunc(*args)
        return float(value) if value.ndim == 0 else value

    routine.__name__ = routine.__qualname__ = ufunc.__name__
    return routine


tan, arctan2 = map(_numpy_routine, (np.tan, np.arctan2))


def sin(x):
    """Return the sine of a float (math's, numpy's bit for bit: tested) or of numpy rows."""
    return math.sin(x) if type(x) is _PYFLOAT else np.sin(x)


def cos(x):
    """Return the cosine of a float (math's, numpy's bit for bit: tested) or of numpy rows."""
    return math.cos(x) if type(x) is _PYFLOAT else np.cos(x)


def each(ufunc, *arguments):
    """
    Return the list of ufunc of each value of arguments (sequences of K floats or rows).

    ``each(np.arctan2, (y1, y2), (x1, x2))`` is ``[arctan2(y1, x1), arctan2(y2, x2)]``:
    numpy's routine either way, in one numpy call for one item's floats.
    """
    for values in arguments:
        for value in values:
            if type(value) is _NDARRAY:
                return [ufunc(*values) for values in zip(*arguments)]
    return ufunc(*arguments).tolist()


#: Degrees to radians and back, as numpy's deg2rad and rad2deg multiply (the same bits).
RADIANS_PER_DEGREE = math.pi / 180.0
DEGREES_PER_RADIAN = 180.0 / math.pi


def where(condition, a, b):
    """
    Return a where condition holds, else b: for one item's bool, or elementwise for rows.

    a and b may be tuples of K values (floats or rows): the K values of a or b, for one item,
    or a (K, N) array, for rows.
    """
    if type(condition) is _NDARRAY:
        return np.where(condition, a, b)
    return a if condition else b


def any_true(mask):
    """Tell whether a bool (one item) or a boolean row (a batch) holds any True."""
    return bool(mask) if type(mask) is bool else bool(mask.any())


def not_(mask):
    """Return the negation of a bool (one item) or of a boolean row (a batch)."""
    if type(mask) is bool or isinstance(mask, np.bool_):
        return not mask
    return ~mask


def one_item(value):
    """Tell whether a formula's value is of one item (a float or bool), not numpy rows."""
    return type(value) is not _NDARRAY


def item_values(comps, index):
    """Return the K values of item index of components (floats, or rows, or both mixed)."""
    return [value[index] if isinstance(value, np.ndarray) else value for value in comps]


def first_true(mask):
    """Return the 0-based item of the first True of a bool or boolean row, or None."""
    if type(mask) is bool or isinstance(mask, np.bool_):
        return 0 if mask else None
    return first_bad(mask)


def raise_for(mask, name, problem, single):
    """
    Raise the InputError of the first item where mask (a bool, or a boolean row) holds.

    problem is a string, or a function of the item index returning the string (for details
    such as the bad values: ``item_values``). single tells one item (floats) from rows: the
    error about rows carries the 0-based item of the block, which ``evaluate`` turns into
    the item of the whole batch; the error about one item has no index.
    """
    index = first_true(mask)
    if index is None:
        return
    text = problem(index) if callable(problem) else problem
    raise InputError(name, text, None if single else index)


def one_and_many(one, one_ndim, many, many_ndim):
    """
    Tell whether one is one item (one_ndim dimensions) and many a batch of over one item.

    For the documented matrix product of one rotation or transform with many vectors; any
    input that numpy cannot read gives False (``evaluate`` then raises its message).
    """
    try:
        return np.ndim(one) == one_ndim and np.ndim(many) == many_ndim and len(many) > 1
    except (TypeError, ValueError):
        return False


#: Items per block of ``evaluate`` (one float64 row of a block is 64 KiB).
BLOCK = 8192
DEFAULT_TOLERANCE = 1e-6

_NDARRAY = np.ndarray
_EMPTY = np.empty
_FLOAT64_SCALAR = np.float64


# --------------------------------------------------------------------------- input

def check_tolerance(tolerance):
    """Return tolerance as a float, or raise ValueError unless it is finite and >= 0."""
    value = float(tolerance)
    if not math.isfinite(value) or value < 0.0:
        raise InputError('tolerance', f' must be a finite number >= 0, got {tolerance!r}')
    return value


def blocks(count):
    """Yield the slices of consecutive blocks of at most BLOCK items covering range(count)."""
    for start in range(0, count, BLOCK):
        yield slice(start, min(start + BLOCK, count))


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
