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
The checks of hand-eye samples: pose lists, their lengths, and motions that determine X.

``check_method`` checks a name against its choices (a setup, a method). ``read_pose_lists``
reads two lists of (N, 4, 4) transforms, each checked by
``check_transform`` (finite, bottom row ``[0, 0, 0, 1]`` and a rotation block within 1e-6)
and orthonormalized. ``check_motions`` refuses samples whose relative rotations cannot
determine the answer: all too small (``MIN_PAIR_ROTATION``) or all about nearly one axis
(``MIN_AXIS_SPREAD``); it returns the axis spread of the verdict. Errors are ``InputError``
naming the list (``item K:`` for a pose).
"""

import math

import numpy as np

from .._arrays import format_values, InputError
from ..rotations import rotation_vector_from_matrix
from ..transforms import check_transform, orthonormalize_transform

__all__ = ['check_method', 'check_motions', 'GOOD_AXIS_SPREAD', 'MAX_SAMPLES', 'MIN_AXIS_SPREAD',
           'MIN_PAIR_ROTATION', 'MIN_SAMPLES', 'read_pose_lists']

#: Fewest samples: two relative motions with different axes need three poses (as OpenCV).
MIN_SAMPLES = 3

#: Most samples: the closed forms use the motion of every pair (N (N - 1) / 2 of them), so
#: 100 samples take about 0.1 s here, 200 about 0.4 s; hand-eye sets have 10 to 50.
MAX_SAMPLES = 100

#: Smallest relative rotation (rad, 5 deg) of a pair of samples that counts as a motion:
#: with 0.1 deg of pose noise, a smaller one leaves its axis uncertain by over a degree
#: and ``(I - R)`` of the translation equations under 0.09, ten times the noise in metres.
MIN_PAIR_ROTATION = math.radians(5.0)

#: Smallest spread (rad, 5 deg) of the rotation axes of those motions: all within it of one
#: axis, the rotation about that axis and the position along it are left to the noise.
MIN_AXIS_SPREAD = math.radians(5.0)

#: Axis spread (rad, 30 deg) of a well-posed set: below it the verdict warns, and the
#: refusal of ``MIN_AXIS_SPREAD`` asks for an axis at least this far from the common one.
GOOD_AXIS_SPREAD = math.radians(30.0)


def check_method(method, known, field='method'):
    """Return method unless it is not one of the names known (InputError listing them)."""
    if not isinstance(method, str) or method not in known:
        listing = ', '.join(repr(name) for name in known)
        raise InputError(field, f': unknown {field} {method!r}; expected one of {listing}')
    return method


def _poses(value, name):
    """Return value as a checked, orthonormalized (N, 4, 4) float64 array of transforms."""
    try:
        poses = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise InputError(name, f': cannot be read as numbers ({err})') from None
    if poses.ndim != 3 or poses.shape[1:] != (4, 4):
        raise InputError(name, f': expected shape (N, 4, 4), got shape {poses.shape}')
    try:
        return orthonormalize_transform(check_transform(poses))
    except InputError as err:
        raise err.renamed(name) from None


def read_pose_lists(first, second, first_name, second_name):
    """
    Return the two pose lists as checked (N, 4, 4) arrays of the same length N >= 3.

    ``InputError`` for a list that is no (N, 4, 4) array of rigid transforms (naming the
    first bad item), lengths that differ, fewer than ``MIN_SAMPLES`` or more than
    ``MAX_SAMPLES`` samples.
    """
    first, second = _poses(first, first_name), _poses(second, second_name)
    if len(first) > MAX_SAMPLES:
        raise InputError(first_name, f': {len(first)} samples; at most {MAX_SAMPLES} (the '
                         'closed forms use the motion of every pair of samples)')
    if len(first) != len(second):
        raise InputError(second_name, f': has {len(second)} poses but {first_name} has '
                         f'{len(first)}; give one pose of each per sample, in the same order')
    if len(first) < MIN_SAMPLES:
        raise InputError(first_name, f': needs at least {MIN_SAMPLES} samples, got '
                         f'{len(first)}')
    return first, second


def _dominant_axis(axes):
    """Return the unit axis nearest to all unit axes (K, 3) as lines (sign-free)."""
    vectors = np.linalg.eigh(axes.T @ axes)[1]
    axis = vectors[:, 2]
    return axis * (1.0 if axis[np.argmax(np.abs(axis))] > 0.0 else -1.0)


def _axis_angles(axes, axis):
    """Return the angles (K,) in [0, pi/2] between unit axes as lines and a unit axis."""
    cross = np.linalg.norm(np.cross(axes, axis), axis=1)
    return np.arctan2(cross, np.abs(axes @ axis))


def check_motions(relative, name, frame):
    """
    Refuse the motions (K, 4, 4) of all pairs of samples if they cannot fix X; return the spread.

    The spread (rad) is the largest angle between the axis of a motion rotating at least
    ``MIN_PAIR_ROTATION`` and their dominant axis (lines, so at most pi/2). ``InputError``
    about name when no motion rotates that much (naming the pair that rotates most) or when
    the spread is below ``MIN_AXIS_SPREAD``; frame names the frame of the axes.
    """
    rotation_vectors = rotation_vector_from_matrix(relative[:, :3, :3])
    angles = np.linalg.norm(rotation_vectors, axis=1)
    moving = angles >= MIN_PAIR_ROTATION
    if not moving.any():
        i, j = np.triu_indices(round(math.sqrt(2 * len(angles) + 0.25) + 0.5), 1)
        best = int(np.argmax(angles))
        raise InputError(name, f': the rotations between samples are too small to determine '
                         f'the camera pose: the largest, between samples {i[best]} and '
                         f'{j[best]}, is {math.degrees(angles[best]):.3g} deg; add samples '
                         f'rotated by at least {math.degrees(MIN_PAIR_ROTATION):g} deg '
                         'from the others, about different axes')
    axes = rotation_vectors[moving] / angles[moving, None]
    axis = _dominant_axis(axes)
    spread = float(_axis_angles(axes, axis).max())
    if spread < MIN_AXIS_SPREAD:
        shown = format_values(np.round(axis, 3) + 0.0)
        raise InputError(name, f': the rotations between samples all turn about nearly one '
                         f'axis, {shown} in the {frame} frame (within '
                         f'{math.degrees(spread):.1f} deg), which leaves the rotation about it '
                         'and the position along it undetermined; rotate the gripper about an '
                         f'axis at least ~{math.degrees(GOOD_AXIS_SPREAD):g} deg away from '
                         f'{shown}')
    return spread
