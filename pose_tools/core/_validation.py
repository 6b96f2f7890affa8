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
Input checks shared by the core modules.

Every public core function accepts one item or an (N, ...) batch. The helpers here turn
the input into a fresh float64 array (never a view of the caller's data), check its trailing
shape and finiteness, and raise ValueError with a message that names the argument and,
for batches, the 0-based index of the first bad item (item 5: ...).
"""

import numpy as np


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
        raise ValueError(f'{name}: cannot be read as numbers ({err})') from None
    item_shape = tuple(item_shape)
    if arr.shape == item_shape:
        single = True
        arr = arr.reshape((1,) + item_shape)
    elif arr.ndim == len(item_shape) + 1 and arr.shape[1:] == item_shape:
        single = False
    else:
        raise ValueError(
            f'{name}: expected shape {item_shape} or (N, {", ".join(map(str, item_shape))})'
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
        raise ValueError(f'{item_prefix(index, batch.shape[0])}{name} is not finite '
                         f'({format_values(batch[index])})')


def first_bad(mask):
    """Return the index of the first True in a 1-D boolean mask, or None."""
    mask = np.asarray(mask, dtype=bool)
    if mask.any():
        return int(np.argmax(mask))
    return None


def item_prefix(index, count):
    """Return 'item 5: ' for batches of more than one item, else an empty string."""
    return f'item {index}: ' if count > 1 else ''


def format_values(values):
    """Format an array compactly for an error message."""
    flat = np.asarray(values, dtype=np.float64).ravel()
    return '[' + ', '.join(f'{v:.6g}' for v in flat) + ']'


def unbatch(batch, single):
    """Return batch[0] when the input was a single item, else batch."""
    return batch[0] if single else batch
