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
The pinhole camera model: intrinsics, distortion coefficients, rectification.

Conventions: see the ``pose_tools.core.camera`` package docstring and docs/CONVENTIONS.md.
``CameraModel`` is immutable and validated on construction; its CameraInfo constructor lives
in ``camera.camera_info``, focal lengths and fields of view in ``camera.optics``, projection
in ``camera.projection`` and ``camera.backprojection``, the lens maps in
``camera._distortion`` and the extrinsics helpers in ``camera.pose``. Invalid input raises
``InputError`` (a ``ValueError``) whose ``field`` is the argument or CameraModel field it
names.
"""

from dataclasses import dataclass
import math

import numpy as np

from .._arrays import format_values, InputError
from ..ranges import (check_magnitude, check_range, FOCAL_LENGTH_RANGE, IMAGE_SIZE_RANGE,
                      MAX_BASELINE_TERM, MAX_DISTORTION, MAX_PIXEL_COORDINATE)
from ..rotations.matrices import check_rotation_matrix

__all__ = [
    'DISTORTION_COEFFICIENTS',
    'R_BODY_OPTICAL',
    'UNDISTORT_TOLERANCE',
    'CameraModel',
    'camera_from_intrinsics',
]

#: Coefficient names of each distortion model, in CameraInfo ``d`` order.
DISTORTION_COEFFICIENTS = {
    'none': (),
    'plumb_bob': ('k1', 'k2', 'p1', 'p2', 'k3'),
    'rational_polynomial': ('k1', 'k2', 'p1', 'p2', 'k3', 'k4', 'k5', 'k6'),
    'equidistant': ('k1', 'k2', 'k3', 'k4'),
}

#: The default ``tolerance`` of ``backproject_pixels``: undistortion stops when the Newton
#: update in normalized coordinates is below it. Read only: pass ``tolerance=`` to change it.
UNDISTORT_TOLERANCE = 1e-12

#: Rotation taking optical-frame vectors (z forward, x right, y down) into the REP 103 body
#: frame (x forward, y left, z up): ``v_body = R_BODY_OPTICAL @ v_optical``.
R_BODY_OPTICAL = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
R_BODY_OPTICAL.setflags(write=False)

_RECTIFICATION_TOLERANCE = 1e-5  # calibration files often print R with 6 decimals
_EXACT_TOLERANCE = 1e-9  # structural zeros and ones of K, P and homogeneous rows


def _entry_ranges(entries, size):
    """Return (labels, lows, highs, units) of a flat K or P from {index: (label, kind)}."""
    bounds = {'focal': FOCAL_LENGTH_RANGE, 'pixel': (-MAX_PIXEL_COORDINATE, MAX_PIXEL_COORDINATE),
              'baseline': (-MAX_BASELINE_TERM, MAX_BASELINE_TERM)}
    labels, lows, highs, units = [''] * size, [-np.inf] * size, [np.inf] * size, [''] * size
    for index, (label, kind) in entries.items():
        labels[index] = label
        lows[index], highs[index] = bounds[kind]
        units[index] = 'pixels m' if kind == 'baseline' else 'pixels'
    return tuple(labels), np.array(lows), np.array(highs), tuple(units)


#: Ranges of the entries of a flat K and P (structural zeros and ones are checked exactly).
_RANGES = {
    'K': _entry_ranges({0: ('fx', 'focal'), 1: ('skew', 'pixel'), 2: ('cx', 'pixel'),
                        4: ('fy', 'focal'), 5: ('cy', 'pixel')}, 9),
    'P': _entry_ranges({0: ("fx'", 'focal'), 1: ("s'", 'pixel'), 2: ("cx'", 'pixel'),
                        3: ('Tx', 'baseline'), 5: ("fy'", 'focal'), 6: ("cy'", 'pixel'),
                        7: ('Ty', 'baseline')}, 12),
}


def _check_matrix_ranges(matrix, name):
    """Raise InputError naming ``K[4] (fy)`` ... when an entry of K or P is out of range."""
    labels, lows, highs, units = _RANGES[name]
    check_range(matrix.ravel(), lows, highs, name, units, labels=labels)


def _matrix(value, name, shape):
    """Return value as a fresh finite float64 matrix of shape, also accepting it flattened."""
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise InputError(name, f': cannot be read as numbers ({err})') from None
    if arr.shape == (shape[0] * shape[1],):
        arr = arr.reshape(shape)
    if arr.shape != shape:
        raise InputError(name, f': expected shape {shape} or ({shape[0] * shape[1]},), '
                         f'got shape {arr.shape}')
    if not np.isfinite(arr).all():
        raise InputError(name, f' is not finite ({format_values(arr)})')
    return arr


def _number(value):
    """Return value as a float, or None when it cannot be read as one."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def _positive_int(value, name):
    """Return value as a positive int (integral floats too) or raise InputError naming it."""
    number = None if isinstance(value, (bool, np.bool_)) else _number(value)
    if number is None or not math.isfinite(number) or number != int(number) or number <= 0:
        raise InputError(name, f' must be a positive integer, got {value!r}')
    return int(number)


def _image_size(value, name):
    """Return a width or height as an int in IMAGE_SIZE_RANGE or raise InputError naming it."""
    size = _positive_int(value, name)
    check_range(size, *IMAGE_SIZE_RANGE, name, 'pixels')
    return size


def _positive_float(value, name):
    """Return value as a positive finite float or raise InputError naming it."""
    number = _number(value)
    if number is None or not math.isfinite(number) or number <= 0.0:
        raise InputError(name, f' must be a positive finite number, got {value!r}')
    return number


def _read_k(value):
    """Return K read by _matrix; all zero (an uncalibrated camera) raises InputError."""
    k_matrix = _matrix(value, 'K', (3, 3))
    if not np.any(k_matrix):
        raise InputError('K', ' is all zero (an uncalibrated camera)')
    return k_matrix


def _read_p(value, k_matrix):
    """Return P read by _matrix, ``[K | 0]`` when value is None or all zero."""
    p_matrix = np.zeros((3, 4)) if value is None else _matrix(value, 'P', (3, 4))
    return p_matrix if np.any(p_matrix) else np.hstack([k_matrix, np.zeros((3, 1))])


def _check_upper_triangular(matrix, name, labels, layout):
    """Raise InputError unless the focal lengths are > 0 and the structural entries exact."""
    for label, value in zip(labels, (matrix[0, 0], matrix[1, 1])):
        if not value > 0.0:
            raise InputError(name, f': {label} must be positive, got {value:.6g}')
    # K[1][0], K[2][0], K[2][1], K[2][2] - 1 (and P[2][3] for P) must be zero.
    structure = np.concatenate([matrix[1:, 0], matrix[2, 1:2], matrix[2, 2:3] - 1.0,
                                matrix[2, 3:]])
    if np.any(np.abs(structure) > _EXACT_TOLERANCE):
        raise InputError(name, f': expected {layout}, got {format_values(matrix)}')


def _distortion_coefficients(model, coefficients):
    """Return (model, D) normalized and checked; see CameraModel."""
    if model is None or model == '':
        model = 'none'
    if not isinstance(model, str) or model not in DISTORTION_COEFFICIENTS:
        known = ', '.join(repr(m) for m in DISTORTION_COEFFICIENTS)
        raise InputError('distortion_model',
                         f': unknown model {model!r}; expected one of {known}')
    try:
        coeffs = np.array(coefficients, dtype=np.float64).ravel()
    except (TypeError, ValueError) as err:
        raise InputError('D', f': cannot be read as numbers ({err})') from None
    if not np.isfinite(coeffs).all():
        raise InputError('D', f' is not finite ({format_values(coeffs)})')
    names = DISTORTION_COEFFICIENTS[model]
    if model == 'none':
        if np.any(coeffs != 0.0):
            raise InputError('D', ": distortion_model 'none' takes no coefficients, got "
                             f'{format_values(coeffs)}')
        return model, np.zeros(0)
    if coeffs.size == 0:
        return model, np.zeros(len(names))
    if coeffs.size != len(names):
        raise InputError('D', f': distortion_model {model!r} needs {len(names)} coefficients '
                         f'({", ".join(names)}), got {coeffs.size}')
    check_magnitude(coeffs, MAX_DISTORTION, 'D', labels=names)
    return model, coeffs


def _k_entry(row, column, doc):
    """Return the read-only property K[row][column] as a Python float."""
    return property(lambda camera: float(camera.K[row, column]), doc=doc)


@dataclass(frozen=True, eq=False)
class CameraModel:
    """
    Immutable pinhole camera with lens distortion and rectification.

    Build it with ``camera_from_intrinsics`` or ``camera_from_camera_info_fields``; direct
    construction validates and normalizes the same way.

    Attributes
    ----------
    K : ndarray, shape (3, 3)
        ``[[fx, skew, cx], [0, fy, cy], [0, 0, 1]]`` in pixels; fx, fy > 0. All zero (an
        uncalibrated camera) is rejected. A flat (9,) CameraInfo ``k`` is accepted. fx, fy
        within ``FOCAL_LENGTH_RANGE``, cx, cy, skew within ``MAX_PIXEL_COORDINATE``
        (``pose_tools.core.ranges``; errors name ``K[4] (fy)`` ..., P's likewise).
    width, height : int
        Image size in pixels, within ``IMAGE_SIZE_RANGE`` (1 to 65536).
    distortion_model : str
        ``'plumb_bob'``, ``'rational_polynomial'``, ``'equidistant'`` or ``'none'`` (``''``
        and None become ``'none'``).
    D : ndarray, shape (0,), (4,), (5,) or (8,)
        Coefficients in CameraInfo order (see ``DISTORTION_COEFFICIENTS``). Empty with a named
        model means all zeros; any other wrong length is rejected. Each within
        ``MAX_DISTORTION`` (1e4; errors name ``D[1] (k2)``).
    R : ndarray, shape (3, 3)
        Rectification rotation (camera frame to rectified frame). None or all zero means the
        identity. Must be a rotation within 1e-5.
    P : ndarray, shape (3, 4)
        Rectified projection ``[[fx', s', cx', Tx], [0, fy', cy', Ty], [0, 0, 1, 0]]``. None or
        all zero means ``[K | 0]``.

    Raises
    ------
    InputError
        A ValueError whose ``field`` is the bad field: non-finite or non-positive fx/fy, a K
        that is not upper triangular with ``K[2][2] = 1`` (this covers a singular K), a bad
        width or height, an unknown model, a wrong coefficient count, a non-rotation R or a
        malformed P.

    """

    K: np.ndarray
    width: int
    height: int
    distortion_model: str = 'none'
    D: np.ndarray = ()
    R: np.ndarray = None
    P: np.ndarray = None

    def __post_init__(self):
        """Validate and normalize every field (arrays become read-only float64 copies)."""
        k_matrix = _read_k(self.K)
        _check_upper_triangular(k_matrix, 'K', ('fx', 'fy'),
                                '[[fx, skew, cx], [0, fy, cy], [0, 0, 1]]')
        _check_matrix_ranges(k_matrix, 'K')
        width = _image_size(self.width, 'width')
        height = _image_size(self.height, 'height')
        model, d_coeffs = _distortion_coefficients(self.distortion_model, self.D)

        if self.R is None:
            r_matrix = np.eye(3)
        else:
            r_matrix = _matrix(self.R, 'R', (3, 3))
            if not np.any(r_matrix):
                r_matrix = np.eye(3)
            r_matrix = check_rotation_matrix(r_matrix, _RECTIFICATION_TOLERANCE, 'R')

        p_matrix = _read_p(self.P, k_matrix)
        _check_upper_triangular(p_matrix, 'P', ("fx'", "fy'"),
                                "[[fx', s', cx', Tx], [0, fy', cy', Ty], [0, 0, 1, 0]]")
        _check_matrix_ranges(p_matrix, 'P')

        for arr in (k_matrix, d_coeffs, r_matrix, p_matrix):
            arr.setflags(write=False)
        for field, value in (('K', k_matrix), ('width', width), ('height', height),
                             ('distortion_model', model), ('D', d_coeffs), ('R', r_matrix),
                             ('P', p_matrix)):
            object.__setattr__(self, field, value)

    def __eq__(self, other):
        """Compare all fields exactly."""
        if not isinstance(other, CameraModel):
            return NotImplemented
        return (self.width == other.width and self.height == other.height
                and self.distortion_model == other.distortion_model
                and all(np.array_equal(a, b) for a, b in zip(
                    (self.K, self.D, self.R, self.P), (other.K, other.D, other.R, other.P))))

    def __hash__(self):
        """Hash all fields (consistent with __eq__)."""
        return hash((self.width, self.height, self.distortion_model, self.K.tobytes(),
                     self.D.tobytes(), self.R.tobytes(), self.P.tobytes()))

    fx = _k_entry(0, 0, 'Focal length along x in pixels, K[0][0].')
    fy = _k_entry(1, 1, 'Focal length along y in pixels, K[1][1].')
    cx = _k_entry(0, 2, 'Principal point u in pixels, K[0][2].')
    cy = _k_entry(1, 2, 'Principal point v in pixels, K[1][2].')
    skew = _k_entry(0, 1, 'Skew K[0][1] in pixels (u = fx x + skew y + cx).')

    @property
    def has_distortion(self):
        """Tell whether the lens map differs from a pinhole (equidistant always does)."""
        return self.distortion_model == 'equidistant' or bool(np.any(self.D))


def camera_from_intrinsics(fx, fy, cx, cy, width, height, skew=0.0, distortion_model='plumb_bob',
                           d=()):
    """
    Build a CameraModel from focal lengths, principal point and image size.

    Parameters
    ----------
    fx, fy : float
        Focal lengths in pixels, within ``FOCAL_LENGTH_RANGE`` (1e-3 to 1e7).
    cx, cy : float
        Principal point in pixels (may lie outside the image), within
        ``MAX_PIXEL_COORDINATE`` (1e7) like skew.
    width, height : int
        Image size in pixels (> 0).
    skew : float, optional
        K[0][1] in pixels.
    distortion_model : str, optional
        See CameraModel; the default ``'plumb_bob'`` with an empty ``d`` is distortion free.
    d : array-like, optional
        Distortion coefficients in CameraInfo order; empty means all zeros.

    Returns
    -------
    camera : CameraModel
        With ``R = I`` and ``P = [K | 0]``.

    Raises
    ------
    InputError
        A ValueError naming the bad argument (``fx``, ``cx``, ``D``, ...; see CameraModel).

    """
    fx = _positive_float(fx, 'fx')
    fy = _positive_float(fy, 'fy')
    for label, value in (('fx', fx), ('fy', fy)):
        check_range(value, *FOCAL_LENGTH_RANGE, label, 'pixels')
    finite = {}
    for label, value in (('cx', cx), ('cy', cy), ('skew', skew)):
        finite[label] = _number(value)
        if finite[label] is None or not math.isfinite(finite[label]):
            raise InputError(label, f' must be a finite number, got {value!r}')
        check_magnitude(finite[label], MAX_PIXEL_COORDINATE, label, 'pixels')
    k_matrix = np.array([[fx, finite['skew'], finite['cx']], [0.0, fy, finite['cy']],
                         [0.0, 0.0, 1.0]])
    return CameraModel(K=k_matrix, width=width, height=height,
                       distortion_model=distortion_model, D=d)


def _check_camera(camera):
    """Raise TypeError unless camera is a CameraModel."""
    if not isinstance(camera, CameraModel):
        raise TypeError(f'camera: expected a CameraModel, got {type(camera).__name__}')
