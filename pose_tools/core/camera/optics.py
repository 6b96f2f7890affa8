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
Optics of the camera model: focal lengths in pixels and millimetres, fields of view, IFOV.

Angles are in radians, sensor sizes and pixel pitches in millimetres. Scalar inputs give
floats, arrays broadcast and give arrays; invalid input raises ``InputError`` naming the
argument. ``field_of_view`` and ``ifov`` read the pinhole intrinsics of a ``CameraModel``
(K, or P when rectified) and ignore distortion and skew.
"""

import math

import numpy as np

from .model import _check_camera
from .._arrays import format_values, InputError
from ..ranges import check_range, MAX_PIXEL_PITCH

__all__ = [
    'field_of_view',
    'field_of_view_from_mm',
    'focal_length_mm_from_pixels',
    'focal_length_pixels_from_mm',
    'ifov',
    'ifov_approximate',
]


def focal_length_mm_from_pixels(f_px, pixel_pitch_mm):
    """
    Convert a focal length from pixels to millimetres: ``f_mm = f_px * pixel_pitch_mm``.

    Parameters
    ----------
    f_px : float or array-like
        Focal length(s) in pixels (> 0).
    pixel_pitch_mm : float or array-like
        Physical pixel size on the sensor in mm (> 0, at most ``MAX_PIXEL_PITCH``),
        broadcast against f_px.

    Returns
    -------
    f_mm : float or ndarray
        Focal length(s) in mm.

    """
    return _with_pitch(f_px, 'f_px', pixel_pitch_mm, np.multiply)


def focal_length_pixels_from_mm(f_mm, pixel_pitch_mm):
    """
    Convert a focal length from millimetres to pixels: ``f_px = f_mm / pixel_pitch_mm``.

    The inverse of ``focal_length_mm_from_pixels``: f_mm (> 0) and the pixel pitch in mm
    (> 0) broadcast against each other, and a float comes back for scalar inputs, else an
    ndarray. InputError names ``f_mm`` or ``pixel_pitch_mm``.
    """
    return _with_pitch(f_mm, 'f_mm', pixel_pitch_mm, np.divide)


def _with_pitch(value, name, pixel_pitch_mm, operation):
    """Return operation(value, pixel_pitch_mm) of checked positive inputs (float for 0-d)."""
    value = _positive_array(value, name)
    pitch = _positive_array(pixel_pitch_mm, 'pixel_pitch_mm')
    check_range(pitch, 0.0, MAX_PIXEL_PITCH, 'pixel_pitch_mm', 'mm')
    return _scalar_or_array(operation(value, pitch))


def _positive_array(value, name):
    """Return value as a float64 array of positive finite numbers or raise InputError."""
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise InputError(name, f': cannot be read as numbers ({err})') from None
    if not (np.isfinite(arr).all() and (arr > 0).all()):
        raise InputError(name, f' must be positive and finite, got {format_values(arr)}')
    return arr


def _scalar_or_array(arr):
    """Return a Python float for 0-d arrays, else the array."""
    return float(arr) if arr.ndim == 0 else arr


def _intrinsics(camera, rectified):
    """Return (fx, fy, cx, cy) of K, or of P when rectified."""
    _check_camera(camera)
    matrix = camera.P if rectified else camera.K
    return (float(matrix[0, 0]), float(matrix[1, 1]), float(matrix[0, 2]),
            float(matrix[1, 2]))


def field_of_view(camera, rectified=False):
    """
    Compute the horizontal and vertical field of view from the pinhole intrinsics.

    Uses the image edges of ``calibrationMatrixValues`` (u = 0 and u = width), so the two
    half-angles differ when the principal point is off centre:
    ``fov_x = atan(cx / fx) + atan((width - cx) / fx)``, likewise for y. Distortion and skew
    are ignored.

    Parameters
    ----------
    camera : CameraModel
        The camera.
    rectified : bool, optional
        Use P (the rectified image) instead of K.

    Returns
    -------
    fov_x, fov_y : float
        Field of view in radians.

    """
    fx, fy, cx, cy = _intrinsics(camera, rectified)
    fov_x = math.atan2(cx, fx) + math.atan2(camera.width - cx, fx)
    fov_y = math.atan2(cy, fy) + math.atan2(camera.height - cy, fy)
    return fov_x, fov_y


def field_of_view_from_mm(f_mm, sensor_mm):
    """
    Compute the field of view from a focal length and sensor size in mm (centred lens).

    ``fov = 2 atan(sensor_mm / (2 f_mm))``, with the sensor size in mm (not in pixels).

    Parameters
    ----------
    f_mm : float or array-like
        Focal length(s) in mm (> 0).
    sensor_mm : float or array-like
        Sensor width and/or height in mm (> 0), broadcast against f_mm.

    Returns
    -------
    fov : float or ndarray
        Field of view in radians.

    """
    f_mm = _positive_array(f_mm, 'f_mm')
    sensor = _positive_array(sensor_mm, 'sensor_mm')
    return _scalar_or_array(2.0 * np.arctan(sensor / (2.0 * f_mm)))


def ifov(camera, rectified=False):
    """
    Compute the exact angle subtended by the pixel at the principal point.

    ``ifov = 2 atan(0.5 / f)``. Off-centre pixels subtend less (``atan`` differences), most
    visibly on wide lenses; ``ifov_approximate`` gives the notes' ``fov / pixels``.

    Parameters
    ----------
    camera : CameraModel
        The camera.
    rectified : bool, optional
        Use P instead of K.

    Returns
    -------
    ifov_x, ifov_y : float
        Angles in radians.

    """
    fx, fy, _, _ = _intrinsics(camera, rectified)
    return 2.0 * math.atan(0.5 / fx), 2.0 * math.atan(0.5 / fy)


def ifov_approximate(camera, rectified=False):
    """
    Compute the mean angle per pixel, ``fov / pixels`` (the notes' approximation).

    Returns ``(fov_x / width, fov_y / height)`` in radians, with ``field_of_view(camera,
    rectified)``; the arguments are those of ``ifov``, which gives the exact angle of the
    pixel at the principal point.
    """
    fov_x, fov_y = field_of_view(camera, rectified)
    return fov_x / camera.width, fov_y / camera.height
