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
The pinhole camera model: intrinsics, distortion coefficients, rectification, field of view.

Conventions: see the ``pose_tools.core.camera`` package docstring and docs/CONVENTIONS.md.
``CameraModel`` is immutable and validated on construction; projection lives in
``camera.projection`` and ``camera.backprojection``, the lens maps in ``camera._distortion``
and the extrinsics helpers in ``camera.pose``. Invalid input raises ``InputError`` (a
``ValueError``) whose ``field`` is the argument or CameraModel field it names.
"""

from dataclasses import dataclass
import math

import numpy as np

from .._arrays import format_values, InputError
from ..ranges import (check_magnitude, check_range, FOCAL_LENGTH_RANGE, IMAGE_SIZE_RANGE,
                      MAX_BASELINE_TERM, MAX_DISTORTION, MAX_PIXEL_COORDINATE, MAX_PIXEL_PITCH)
from ..rotations.matrices import check_rotation_matrix

__all__ = [
    'DISTORTION_COEFFICIENTS',
    'R_BODY_OPTICAL',
    'UNDISTORT_TOLERANCE',
    'CameraModel',
    'camera_from_camera_info_fields',
    'camera_from_intrinsics',
    'field_of_view',
    'field_of_view_from_mm',
    'focal_length_mm_from_pixels',
    'focal_length_pixels_from_mm',
    'ifov',
    'ifov_approximate',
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


def camera_from_camera_info_fields(k, d, r, p, distortion_model, width, height, binning_x=0,
                                   binning_y=0, roi=None):
    """
    Build the CameraModel of the published image from sensor_msgs/CameraInfo fields.

    ROI and binning are applied as ``image_geometry`` does: the ROI offset is subtracted from
    cx, cy (in K and P), then rows 0 and 1 of K and P are divided by binning_x and binning_y
    (fx, skew, cx, Tx and fy, cy, Ty). The size becomes the ROI size (or the full size) divided
    by the binning, rounded down. Like ``image_geometry`` this uses ``cx / binning`` rather
    than the pixel-centre exact ``(cx + 0.5) / binning - 0.5``.

    Parameters
    ----------
    k : array-like, shape (9,) or (3, 3)
        Full-resolution intrinsics; all zero (uncalibrated) is rejected.
    d : array-like
        Distortion coefficients; empty means all zeros for a named model.
    r : array-like, shape (9,) or (3, 3)
        Rectification rotation; all zero means the identity.
    p : array-like, shape (12,) or (3, 4)
        Rectified projection; all zero means ``[K | 0]`` (after ROI and binning).
    distortion_model : str
        CameraInfo ``distortion_model`` (``''`` means none).
    width, height : int
        Full calibrated resolution in pixels.
    binning_x, binning_y : int, optional
        Binning factors; 0 (the CameraInfo default) means 1.
    roi : sequence or None, optional
        ``(x_offset, y_offset, roi_height, roi_width[, do_rectify])`` in sensor_msgs/
        RegionOfInterest order, full-resolution pixels; None or all zero means the full image.
        ``do_rectify`` is accepted and not used.

    Returns
    -------
    camera : CameraModel
        The model of the image as published (ROI cropped and binned).

    Raises
    ------
    InputError
        A ValueError naming the field (see CameraModel), also ``binning_x``, ``binning_y`` for
        negative binning and ``roi`` for an ROI outside the image.

    """
    k_matrix = _read_k(k)
    p_matrix = _read_p(p, k_matrix)
    width = _image_size(width, 'width')
    height = _image_size(height, 'height')
    factors = []
    for label, value in (('binning_x', binning_x), ('binning_y', binning_y)):
        factors.append(1 if value == 0 else _positive_int(value, label))
    bin_x, bin_y = factors

    if roi is None:
        roi = (0, 0, 0, 0)
    roi = tuple(roi)
    if len(roi) not in (4, 5):
        raise InputError('roi', ': expected (x_offset, y_offset, height, width[, do_rectify]), '
                         f'got {len(roi)} values')
    try:
        x_off, y_off, roi_h, roi_w = (int(v) for v in roi[:4])
        ok = min(x_off, y_off, roi_h, roi_w) >= 0 and roi[:4] == (x_off, y_off, roi_h, roi_w)
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise InputError('roi', f': offsets and size must be non-negative integers, got '
                         f'{roi[:4]}')
    if roi_h == 0 and roi_w == 0 and x_off == 0 and y_off == 0:
        roi_w, roi_h = width, height
    if roi_w == 0 or roi_h == 0 or x_off + roi_w > width or y_off + roi_h > height:
        raise InputError('roi', f': x_offset={x_off}, y_offset={y_off}, height={roi_h}, '
                         f'width={roi_w} does not fit in the {width} x {height} image')

    for matrix in (k_matrix, p_matrix):
        matrix[0, 2] -= x_off
        matrix[1, 2] -= y_off
        matrix[0] /= bin_x
        matrix[1] /= bin_y
    out_width, out_height = roi_w // bin_x, roi_h // bin_y
    if out_width == 0 or out_height == 0:
        raise InputError('binning_x', f' and binning_y ({bin_x}, {bin_y}) leave no pixels of '
                         f'the {roi_w} x {roi_h} image')
    return CameraModel(K=k_matrix, width=out_width, height=out_height,
                       distortion_model=distortion_model, D=d, R=r, P=p_matrix)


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


def _check_camera(camera):
    if not isinstance(camera, CameraModel):
        raise TypeError(f'camera: expected a CameraModel, got {type(camera).__name__}')
