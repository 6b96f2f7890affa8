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
Pinhole camera model: intrinsics, distortion, projection and back-projection.

Conventions
-----------
- Camera frame: the REP 103 optical frame (``*_optical``): z forward along the optical axis,
  x right, y down in the image. ``R_BODY_OPTICAL`` maps optical-frame vectors into the body
  frame of REP 103 (x forward, y left, z up).
- Pixels: ``(u, v)`` with u to the right and v down; ``(0, 0)`` is the *centre* of the
  top-left pixel (ROS and OpenCV). A point is in the image when ``0 <= u < width`` and
  ``0 <= v < height``.
- Intrinsics: ``K = [[fx, skew, cx], [0, fy, cy], [0, 0, 1]]`` in pixels, with
  ``u = fx x' + skew y' + cx`` and ``v = fy y' + cy``, where ``(x', y')`` are the distorted
  normalized coordinates. Skew is applied after distortion (OpenCV's ``projectPoints``
  ignores it; ``cv2.fisheye`` applies it as ``alpha = skew / fx``).
- Distortion follows OpenCV exactly: ``plumb_bob`` (k1, k2, p1, p2, k3),
  ``rational_polynomial`` (k1, k2, p1, p2, k3, k4, k5, k6) and ``equidistant`` (k1, k2, k3,
  k4; ``cv2.fisheye``). ``none`` (or ``''``) means no distortion.
- Extrinsics: ``T_camera_world`` (4 x 4, ``[R | t]``) maps world points into the camera
  frame, ``p_camera = R p_world + t``. Its inverse ``T_world_camera`` is the camera pose in
  the world, which is what a TF lookup of the optical frame returns.
- Depth: ``'z'`` is the camera-frame Z; ``'range'`` is the Euclidean distance from the
  projection centre along the ray. Rays without depth are *unit* vectors, as
  ``image_geometry``'s Python ``projectPixelTo3dRay`` (its C++ twin returns z = 1).
- Rectified mode: camera-frame points are rotated by ``R`` into the rectified frame and
  projected with ``P`` (no distortion); depth is then the rectified Z. Back-projection is the
  exact inverse, including P's ``Tx``, ``Ty`` column.
- Units: pixels for image quantities, radians for angles, millimetres where a name says
  ``_mm``, and the caller's length unit (usually metres) for 3-D points.
- Arrays: one item or an (N, ...) batch; a single item returns unbatched results. Inputs are
  never modified and outputs are fresh arrays (possibly transposed views of one buffer).
"""

from dataclasses import dataclass
import math

import numpy as np

from ._validation import as_batch, check_finite, first_bad, format_values, item_prefix, unbatch

__all__ = [
    'DISTORTION_COEFFICIENTS',
    'MAX_UNDISTORT_ITERATIONS',
    'R_BODY_OPTICAL',
    'UNDISTORT_TOLERANCE',
    'CameraModel',
    'backproject_pixels',
    'camera_from_camera_info_fields',
    'camera_from_intrinsics',
    'camera_pose_from_extrinsics',
    'camera_pose_from_translation_quat',
    'extrinsics_from_camera_pose',
    'extrinsics_from_rotation_translation',
    'field_of_view',
    'field_of_view_from_mm',
    'focal_length_mm_from_pixels',
    'focal_length_pixels_from_mm',
    'ifov',
    'ifov_approximate',
    'project_points',
    'rotation_translation_from_extrinsics',
    'unconverged_message',
]

#: Coefficient names of each distortion model, in CameraInfo ``d`` order.
DISTORTION_COEFFICIENTS = {
    'none': (),
    'plumb_bob': ('k1', 'k2', 'p1', 'p2', 'k3'),
    'rational_polynomial': ('k1', 'k2', 'p1', 'p2', 'k3', 'k4', 'k5', 'k6'),
    'equidistant': ('k1', 'k2', 'k3', 'k4'),
}

#: Undistortion stops when the update in normalized coordinates is below this.
UNDISTORT_TOLERANCE = 1e-12
#: Undistortion gives up (NaN, reported) after this many iterations.
MAX_UNDISTORT_ITERATIONS = 100

#: Rotation taking optical-frame vectors (z forward, x right, y down) into the REP 103 body
#: frame (x forward, y left, z up): ``v_body = R_BODY_OPTICAL @ v_optical``.
R_BODY_OPTICAL = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
R_BODY_OPTICAL.setflags(write=False)

_ROTATION_TOLERANCE = 1e-6  # CONVENTIONS: max|R^T R - I| for rigid transforms
_RECTIFICATION_TOLERANCE = 1e-5  # calibration files often print R with 6 decimals
_EXACT_TOLERANCE = 1e-9  # structural zeros and ones of K, P and homogeneous rows
_CHUNK = 16384  # points per block in the distortion loops (temporaries stay in cache)


def _matrix(value, name, shape):
    """Return value as a fresh finite float64 matrix of shape, also accepting it flattened."""
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ValueError(f'{name}: cannot be read as numbers ({err})') from None
    if arr.shape == (shape[0] * shape[1],):
        arr = arr.reshape(shape)
    if arr.shape != shape:
        raise ValueError(f'{name}: expected shape {shape} or ({shape[0] * shape[1]},), '
                         f'got shape {arr.shape}')
    if not np.isfinite(arr).all():
        raise ValueError(f'{name} is not finite ({format_values(arr)})')
    return arr


def _check_rotation(rotation, name, tolerance):
    """Raise ValueError unless rotation is a proper rotation within tolerance."""
    error = float(np.max(np.abs(rotation.T @ rotation - np.eye(3))))
    if error > tolerance:
        raise ValueError(f'{name} is not a rotation (max|R^T R - I| = {error:.3g} > '
                         f'{tolerance:g})')
    det = float(np.linalg.det(rotation))
    if det <= 0.0:
        raise ValueError(f'{name} is not a rotation (det = {det:.6g}, a reflection)')


def _positive_int(value, name):
    """Return value as a positive int or raise ValueError naming it."""
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f'{name} must be a positive integer, got {value!r}')
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a positive integer, got {value!r}') from None
    if not math.isfinite(number) or number != int(number) or number <= 0:
        raise ValueError(f'{name} must be a positive integer, got {value!r}')
    return int(number)


def _positive_float(value, name):
    """Return value as a positive finite float or raise ValueError naming it."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be a positive number, got {value!r}') from None
    if not math.isfinite(number) or number <= 0.0:
        raise ValueError(f'{name} must be a positive finite number, got {value!r}')
    return number


def _distortion_coefficients(model, coefficients):
    """Return (model, D) normalized and checked; see CameraModel."""
    if model is None or model == '':
        model = 'none'
    if not isinstance(model, str) or model not in DISTORTION_COEFFICIENTS:
        known = ', '.join(repr(m) for m in DISTORTION_COEFFICIENTS)
        raise ValueError(f'distortion_model: unknown model {model!r}; expected one of {known}')
    try:
        coeffs = np.array(coefficients, dtype=np.float64).ravel()
    except (TypeError, ValueError) as err:
        raise ValueError(f'D: cannot be read as numbers ({err})') from None
    if not np.isfinite(coeffs).all():
        raise ValueError(f'D is not finite ({format_values(coeffs)})')
    names = DISTORTION_COEFFICIENTS[model]
    if model == 'none':
        if np.any(coeffs != 0.0):
            raise ValueError(f"D: distortion_model 'none' takes no coefficients, got "
                             f'{format_values(coeffs)}')
        return model, np.zeros(0)
    if coeffs.size == 0:
        return model, np.zeros(len(names))
    if coeffs.size != len(names):
        raise ValueError(f'D: distortion_model {model!r} needs {len(names)} coefficients '
                         f'({", ".join(names)}), got {coeffs.size}')
    return model, coeffs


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
        uncalibrated camera) is rejected. A flat (9,) CameraInfo ``k`` is accepted.
    width, height : int
        Image size in pixels (> 0).
    distortion_model : str
        ``'plumb_bob'``, ``'rational_polynomial'``, ``'equidistant'`` or ``'none'`` (``''``
        and None become ``'none'``).
    D : ndarray, shape (0,), (4,), (5,) or (8,)
        Coefficients in CameraInfo order (see ``DISTORTION_COEFFICIENTS``). Empty with a named
        model means all zeros; any other wrong length is rejected.
    R : ndarray, shape (3, 3)
        Rectification rotation (camera frame to rectified frame). None or all zero means the
        identity. Must be a rotation within 1e-5.
    P : ndarray, shape (3, 4)
        Rectified projection ``[[fx', s', cx', Tx], [0, fy', cy', Ty], [0, 0, 1, 0]]``. None or
        all zero means ``[K | 0]``.

    Raises
    ------
    ValueError
        Naming the field: non-finite or non-positive fx/fy, a K that is not upper triangular
        with ``K[2][2] = 1`` (this covers a singular K), a bad width or height, an unknown
        model, a wrong coefficient count, a non-rotation R or a malformed P.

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
        k_matrix = _matrix(self.K, 'K', (3, 3))
        if not np.any(k_matrix):
            raise ValueError('K is all zero (an uncalibrated camera)')
        for label, value in (('fx', k_matrix[0, 0]), ('fy', k_matrix[1, 1])):
            if not value > 0.0:
                raise ValueError(f'K: {label} must be positive, got {value:.6g}')
        structure = np.array([k_matrix[1, 0], k_matrix[2, 0], k_matrix[2, 1],
                              k_matrix[2, 2] - 1.0])
        if np.any(np.abs(structure) > _EXACT_TOLERANCE):
            raise ValueError('K: expected [[fx, skew, cx], [0, fy, cy], [0, 0, 1]], got '
                             f'{format_values(k_matrix)}')
        width = _positive_int(self.width, 'width')
        height = _positive_int(self.height, 'height')
        model, d_coeffs = _distortion_coefficients(self.distortion_model, self.D)

        if self.R is None:
            r_matrix = np.eye(3)
        else:
            r_matrix = _matrix(self.R, 'R', (3, 3))
            if not np.any(r_matrix):
                r_matrix = np.eye(3)
            _check_rotation(r_matrix, 'R', _RECTIFICATION_TOLERANCE)

        if self.P is None:
            p_matrix = np.zeros((3, 4))
        else:
            p_matrix = _matrix(self.P, 'P', (3, 4))
        if not np.any(p_matrix):
            p_matrix = np.hstack([k_matrix, np.zeros((3, 1))])
        for label, value in (("fx'", p_matrix[0, 0]), ("fy'", p_matrix[1, 1])):
            if not value > 0.0:
                raise ValueError(f'P: {label} must be positive, got {value:.6g}')
        structure = np.array([p_matrix[1, 0], p_matrix[2, 0], p_matrix[2, 1],
                              p_matrix[2, 2] - 1.0, p_matrix[2, 3]])
        if np.any(np.abs(structure) > _EXACT_TOLERANCE):
            raise ValueError("P: expected [[fx', s', cx', Tx], [0, fy', cy', Ty], [0, 0, 1, 0]]"
                             f', got {format_values(p_matrix)}')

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

    @property
    def fx(self):
        """Focal length along x in pixels, K[0][0]."""
        return float(self.K[0, 0])

    @property
    def fy(self):
        """Focal length along y in pixels, K[1][1]."""
        return float(self.K[1, 1])

    @property
    def cx(self):
        """Principal point u in pixels, K[0][2]."""
        return float(self.K[0, 2])

    @property
    def cy(self):
        """Principal point v in pixels, K[1][2]."""
        return float(self.K[1, 2])

    @property
    def skew(self):
        """Skew K[0][1] in pixels (u = fx x + skew y + cx)."""
        return float(self.K[0, 1])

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
        Focal lengths in pixels (> 0, finite).
    cx, cy : float
        Principal point in pixels (finite; may lie outside the image).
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
    ValueError
        Naming the bad field (see CameraModel).

    """
    fx = _positive_float(fx, 'fx')
    fy = _positive_float(fy, 'fy')
    for label, value in (('cx', cx), ('cy', cy), ('skew', skew)):
        try:
            ok = math.isfinite(float(value))
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise ValueError(f'{label} must be a finite number, got {value!r}')
    k_matrix = np.array([[fx, float(skew), float(cx)], [0.0, fy, float(cy)], [0.0, 0.0, 1.0]])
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
    ValueError
        Naming the field: see CameraModel, plus negative binning or an ROI outside the image.

    """
    k_matrix = _matrix(k, 'K', (3, 3))
    if not np.any(k_matrix):
        raise ValueError('K is all zero (an uncalibrated camera)')
    p_matrix = _matrix(p, 'P', (3, 4))
    if not np.any(p_matrix):
        p_matrix = np.hstack([k_matrix, np.zeros((3, 1))])
    width = _positive_int(width, 'width')
    height = _positive_int(height, 'height')
    factors = []
    for label, value in (('binning_x', binning_x), ('binning_y', binning_y)):
        factors.append(1 if value == 0 else _positive_int(value, label))
    bin_x, bin_y = factors

    if roi is None:
        roi = (0, 0, 0, 0)
    roi = tuple(roi)
    if len(roi) not in (4, 5):
        raise ValueError('roi: expected (x_offset, y_offset, height, width[, do_rectify]), got '
                         f'{len(roi)} values')
    try:
        x_off, y_off, roi_h, roi_w = (int(v) for v in roi[:4])
        ok = min(x_off, y_off, roi_h, roi_w) >= 0 and roi[:4] == (x_off, y_off, roi_h, roi_w)
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ValueError(f'roi: offsets and size must be non-negative integers, got {roi[:4]}')
    if roi_h == 0 and roi_w == 0 and x_off == 0 and y_off == 0:
        roi_w, roi_h = width, height
    if roi_w == 0 or roi_h == 0 or x_off + roi_w > width or y_off + roi_h > height:
        raise ValueError(f'roi: x_offset={x_off}, y_offset={y_off}, height={roi_h}, '
                         f'width={roi_w} does not fit in the {width} x {height} image')

    for matrix in (k_matrix, p_matrix):
        matrix[0, 2] -= x_off
        matrix[1, 2] -= y_off
        matrix[0] /= bin_x
        matrix[1] /= bin_y
    out_width, out_height = roi_w // bin_x, roi_h // bin_y
    if out_width == 0 or out_height == 0:
        raise ValueError(f'binning_x={bin_x}, binning_y={bin_y} leave no pixels of the '
                         f'{roi_w} x {roi_h} image')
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
        Physical pixel size on the sensor in mm (> 0), broadcast against f_px.

    Returns
    -------
    f_mm : float or ndarray
        Focal length(s) in mm.

    """
    f_px = _positive_array(f_px, 'f_px')
    pitch = _positive_array(pixel_pitch_mm, 'pixel_pitch_mm')
    return _scalar_or_array(f_px * pitch)


def focal_length_pixels_from_mm(f_mm, pixel_pitch_mm):
    """
    Convert a focal length from millimetres to pixels: ``f_px = f_mm / pixel_pitch_mm``.

    Parameters
    ----------
    f_mm : float or array-like
        Focal length(s) in mm (> 0).
    pixel_pitch_mm : float or array-like
        Physical pixel size on the sensor in mm (> 0), broadcast against f_mm.

    Returns
    -------
    f_px : float or ndarray
        Focal length(s) in pixels.

    """
    f_mm = _positive_array(f_mm, 'f_mm')
    pitch = _positive_array(pixel_pitch_mm, 'pixel_pitch_mm')
    return _scalar_or_array(f_mm / pitch)


def _positive_array(value, name):
    """Return value as a float64 array of positive finite numbers or raise ValueError."""
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ValueError(f'{name}: cannot be read as numbers ({err})') from None
    if not (np.isfinite(arr).all() and (arr > 0).all()):
        raise ValueError(f'{name} must be positive and finite, got {format_values(arr)}')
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

    ``fov = 2 atan(sensor_mm / (2 f_mm))`` (ERRATA 3.1: the sensor size in mm, not pixels).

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

    Parameters
    ----------
    camera : CameraModel
        The camera.
    rectified : bool, optional
        Use P instead of K.

    Returns
    -------
    ifov_x, ifov_y : float
        ``fov_x / width`` and ``fov_y / height`` in radians.

    """
    fov_x, fov_y = field_of_view(camera, rectified)
    return fov_x / camera.width, fov_y / camera.height


def _rotation_translation(transform, name):
    """Return (R, t) from a 4 x 4 / 3 x 4 rigid transform or an (R, t) pair, validated."""
    if isinstance(transform, (tuple, list)) and len(transform) == 2:
        rotation = _matrix(transform[0], f'{name} rotation', (3, 3))
        try:
            translation = np.array(transform[1], dtype=np.float64).reshape(-1)
        except (TypeError, ValueError) as err:
            raise ValueError(f'{name} translation: cannot be read as numbers ({err})') from None
        if translation.shape != (3,):
            raise ValueError(f'{name} translation: expected 3 values, got {translation.size}')
        if not np.isfinite(translation).all():
            raise ValueError(f'{name} translation is not finite '
                             f'({format_values(translation)})')
    else:
        try:
            matrix = np.array(transform, dtype=np.float64)
        except (TypeError, ValueError) as err:
            raise ValueError(f'{name}: cannot be read as numbers ({err})') from None
        if matrix.shape not in ((4, 4), (3, 4)):
            raise ValueError(f'{name}: expected a (4, 4) or (3, 4) matrix or an (R, t) pair, '
                             f'got shape {matrix.shape}')
        if not np.isfinite(matrix).all():
            raise ValueError(f'{name} is not finite ({format_values(matrix)})')
        if matrix.shape == (4, 4) and np.any(
                np.abs(matrix[3] - [0.0, 0.0, 0.0, 1.0]) > _EXACT_TOLERANCE):
            raise ValueError(f'{name}: bottom row must be [0, 0, 0, 1], got '
                             f'{format_values(matrix[3])}')
        rotation, translation = matrix[:3, :3].copy(), matrix[:3, 3].copy()
    _check_rotation(rotation, name, _ROTATION_TOLERANCE)
    return rotation, translation


def _homogeneous(rotation, translation):
    """Stack R (3, 3) and t (3,) into a fresh 4 x 4 transform."""
    matrix = np.eye(4)
    matrix[:3, :3] = rotation
    matrix[:3, 3] = translation
    return matrix


def extrinsics_from_rotation_translation(R_camera_world, t_camera_world):
    """
    Build the 4 x 4 extrinsic matrix ``T_camera_world = [R | t]``.

    Parameters
    ----------
    R_camera_world : array-like, shape (3, 3)
        Rotation of world vectors into the camera frame (within 1e-6 of a rotation).
    t_camera_world : array-like, shape (3,)
        World origin expressed in the camera frame.

    Returns
    -------
    T_camera_world : ndarray, shape (4, 4)
        Maps world points into the camera frame.

    """
    rotation, translation = _rotation_translation((R_camera_world, t_camera_world),
                                                  'T_camera_world')
    return _homogeneous(rotation, translation)


def rotation_translation_from_extrinsics(T_camera_world):
    """
    Split an extrinsic matrix into R and t.

    Parameters
    ----------
    T_camera_world : array-like, shape (4, 4) or (3, 4)
        Rigid transform ``[R | t]``.

    Returns
    -------
    R_camera_world : ndarray, shape (3, 3)
        Rotation part.
    t_camera_world : ndarray, shape (3,)
        Translation part.

    """
    return _rotation_translation(T_camera_world, 'T_camera_world')


def _invert(transform, name):
    rotation, translation = _rotation_translation(transform, name)
    return _homogeneous(rotation.T, -(rotation.T @ translation))


def camera_pose_from_extrinsics(T_camera_world):
    """
    Invert the extrinsics into the camera pose in the world.

    Parameters
    ----------
    T_camera_world : array-like, shape (4, 4) or (3, 4), or an (R, t) pair
        World to camera (optical frame) transform.

    Returns
    -------
    T_world_camera : ndarray, shape (4, 4)
        ``[R^T | -R^T t]``: the optical frame's pose in the world, as a TF lookup of
        (world, camera_optical) returns it.

    """
    return _invert(T_camera_world, 'T_camera_world')


def extrinsics_from_camera_pose(T_world_camera):
    """
    Invert the camera pose in the world into the extrinsics.

    Parameters
    ----------
    T_world_camera : array-like, shape (4, 4) or (3, 4), or an (R, t) pair
        Pose of the optical frame in the world (a TF lookup of the optical frame).

    Returns
    -------
    T_camera_world : ndarray, shape (4, 4)
        Maps world points into the camera frame.

    """
    return _invert(T_world_camera, 'T_world_camera')


def _matrix_from_quat_xyzw(q_xyzw):
    """Return the rotation matrix of a quaternion (x, y, z, w), normalized first."""
    norm = float(np.linalg.norm(q_xyzw))
    if norm == 0.0:
        raise ValueError('q_xyzw: zero quaternion is not a rotation')
    x, y, z, w = (float(c) / norm for c in q_xyzw)
    return np.array([
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)],
        [2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)],
        [2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)]])


def camera_pose_from_translation_quat(translation, q_xyzw):
    """
    Build ``T_world_camera`` from a TF translation and quaternion.

    Parameters
    ----------
    translation : array-like, shape (3,)
        Optical-frame origin in the world.
    q_xyzw : array-like, shape (4,)
        Optical-frame orientation in the world, scalar last ``(x, y, z, w)``; normalized,
        zero rejected.

    Returns
    -------
    T_world_camera : ndarray, shape (4, 4)
        Camera pose; pass ``extrinsics_from_camera_pose`` of it to ``project_points``.

    """
    quat, _ = as_batch(q_xyzw, 'q_xyzw', (4,))
    position, _ = as_batch(translation, 'translation', (3,))
    if quat.shape[0] != 1 or position.shape[0] != 1:
        raise ValueError('camera_pose_from_translation_quat takes one pose')
    return _homogeneous(_matrix_from_quat_xyzw(quat[0]), position[0])


def _check_camera(camera):
    if not isinstance(camera, CameraModel):
        raise TypeError(f'camera: expected a CameraModel, got {type(camera).__name__}')


def _as_items(value, name, size):
    """Return value as a finite float64 (N, size) array without copying; single flag."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise ValueError(f'{name}: cannot be read as numbers ({err})') from None
    single = arr.shape == (size,)
    if single:
        arr = arr.reshape(1, size)
    elif arr.ndim != 2 or arr.shape[1] != size:
        raise ValueError(f'{name}: expected shape ({size},) or (N, {size}), got shape '
                         f'{arr.shape}')
    if not np.isfinite(arr).all():
        check_finite(arr, name)
    return arr, single


def _horner(t, coeffs):
    """Return coeffs[0] + coeffs[1] t + coeffs[2] t^2 + ... as a fresh array (in-place steps)."""
    out = t * coeffs[-1]
    for coeff in coeffs[-2:0:-1]:
        out += coeff
        out *= t
    out += coeffs[0]
    return out


def _coefficients(camera):
    """Return the distortion coefficients as Python floats, rational terms zero-padded."""
    coeffs = [float(c) for c in camera.D]
    return coeffs + [0.0] * (8 - len(coeffs)) if len(coeffs) == 5 else coeffs


def _distort_equidistant(camera, x, y, z):
    """
    Return the fisheye-distorted normalized coordinates of camera-frame x, y, z (z > 0).

    ``theta = atan2(rho, z)`` on camera coordinates equals OpenCV's ``atan(r)`` and stays exact
    for points near 90 degrees off axis, where ``x / z`` would overflow.
    """
    k1, k2, k3, k4 = _coefficients(camera)
    rho = x * x
    rho += y * y
    np.sqrt(rho, out=rho)
    theta = np.arctan2(rho, z)
    scale = _horner(theta * theta, (1.0, k1, k2, k3, k4))
    scale *= theta  # theta_d
    np.divide(scale, rho, out=scale, where=rho > 0.0)  # at rho = 0, x = y = 0 anyway
    return x * scale, np.multiply(y, scale, out=scale)


def _distort_radial_tangential(camera, x, y):
    """Return the plumb_bob / rational_polynomial distortion of normalized x, y (OpenCV)."""
    k1, k2, p1, p2, k3, k4, k5, k6 = _coefficients(camera)
    r2 = x * x
    r2 += y * y
    radial = _horner(r2, (1.0, k1, k2, k3))
    if k4 != 0.0 or k5 != 0.0 or k6 != 0.0:
        radial /= _horner(r2, (1.0, k4, k5, k6))
    x_d = x * radial
    y_d = np.multiply(y, radial, out=radial)
    if p1 != 0.0 or p2 != 0.0:
        term = x * y
        term *= 2.0
        x_d += p1 * term
        y_d += p2 * term
        np.multiply(x, x, out=term)
        term *= 2.0 * p2
        term += p2 * r2
        x_d += term  # p2 (r2 + 2 x^2)
        np.multiply(y, y, out=term)
        term *= 2.0 * p1
        term += p1 * r2
        y_d += term  # p1 (r2 + 2 y^2)
    return x_d, y_d


def _pixels_from_camera(camera, x, y, z, front):
    """Overwrite camera-frame x, y with distorted pixel coordinates (NaN where not front)."""
    if camera.distortion_model == 'equidistant':
        x_d, y_d = _distort_equidistant(camera, x, y, z)
        x_d[~front] = np.nan
    else:
        inverse = np.full(z.shape, np.nan)
        np.divide(1.0, z, out=inverse, where=front)
        x *= inverse
        y *= inverse
        x_d, y_d = _distort_radial_tangential(camera, x, y)
    np.multiply(x_d, camera.fx, out=x)
    if camera.skew != 0.0:
        x += np.multiply(y_d, camera.skew, out=x_d)
    x += camera.cx
    np.multiply(y_d, camera.fy, out=y)
    y += camera.cy
    y[~front] = np.nan


def project_points(camera, points, T_camera_world=None, rectified=False):
    """
    Project 3-D points to pixels.

    Parameters
    ----------
    camera : CameraModel
        The camera.
    points : array-like, shape (3,) or (N, 3)
        Points in the world frame when T_camera_world is given, else in the camera (optical)
        frame. Must be finite.
    T_camera_world : array-like, shape (4, 4) or (3, 4), or an (R, t) pair, optional
        Extrinsics (world to camera); see ``extrinsics_from_camera_pose``.
    rectified : bool, optional
        Rotate camera-frame points by ``camera.R`` and project with ``camera.P`` without
        distortion (pixels of the rectified image).

    Returns
    -------
    uv : ndarray, shape (N, 2) or (2,)
        Pixel coordinates; NaN for points with depth <= 0 (these are never divided).
    depth : ndarray, shape (N,) or float
        Camera-frame Z (rectified-frame Z when rectified), also for points behind.
    in_front : ndarray of bool, shape (N,) or bool
        ``depth > 0``.
    in_image : ndarray of bool, shape (N,) or bool
        In front and ``0 <= u < width`` and ``0 <= v < height``.

    Raises
    ------
    ValueError
        For a malformed or non-finite point (naming the item) or transform.

    Notes
    -----
    Distortion uses OpenCV's definitions (``cv2.projectPoints``, ``cv2.fisheye.projectPoints``)
    and then ``u = fx x' + skew y' + cx``. Points far outside the lens's valid range are
    distorted by the polynomial as OpenCV does (no clipping). No floating-point warnings are
    emitted; extreme values may give inf, which is reported outside the image.

    """
    _check_camera(camera)
    pts, single = _as_items(points, 'points', 3)
    if T_camera_world is None:
        rotation, translation = np.eye(3), None
    else:
        rotation, translation = _rotation_translation(T_camera_world, 'T_camera_world')
    distort = not rectified and camera.has_distortion
    if rectified:
        pinhole = camera.P[:, :3] @ camera.R
        offset = camera.P[:, 3] + (0.0 if translation is None else pinhole @ translation)
        linear = pinhole @ rotation
    elif distort:
        linear, offset = rotation, translation
    else:
        linear = camera.K @ rotation
        offset = None if translation is None else camera.K @ translation

    buf = linear @ pts.T  # (3, N), fresh and C-contiguous
    if offset is not None:
        buf += np.reshape(offset, (3, 1))
    depth = buf[2]
    in_front = depth > 0.0
    with np.errstate(over='ignore', invalid='ignore', divide='ignore'):
        if distort:
            # Chunks keep the temporaries in cache; the loop is over blocks, not points.
            for start in range(0, depth.size, _CHUNK):
                block = slice(start, start + _CHUNK)
                _pixels_from_camera(camera, buf[0, block], buf[1, block], depth[block],
                                    in_front[block])
        else:
            inverse = np.full(depth.shape, np.nan)
            np.divide(1.0, depth, out=inverse, where=in_front)
            buf[0] *= inverse
            buf[1] *= inverse
    u, v = buf[0], buf[1]
    in_image = u >= 0.0
    in_image &= u < camera.width
    in_image &= v >= 0.0
    in_image &= v < camera.height
    uv = buf[:2].T
    if single:
        return uv[0], float(depth[0]), bool(in_front[0]), bool(in_image[0])
    return uv, depth, in_front, in_image


def _newton(step, unknowns, targets):
    """
    Solve per-item equations by vectorized Newton iterations over the unconverged items.

    step(unknowns, targets) returns (updated unknowns, squared update norm, valid) for the
    active items; an item is done once its update is below UNDISTORT_TOLERANCE, and converged
    when valid too. Returns the solutions (NaN where not converged) and the converged mask.
    """
    count = targets[0].size
    solutions = [np.full(count, np.nan) for _ in unknowns]
    converged = np.zeros(count, dtype=bool)
    active = np.arange(count)
    current, targets = list(unknowns), list(targets)
    for _ in range(MAX_UNDISTORT_ITERATIONS):
        if active.size == 0:
            break
        current, update, valid = step(current, targets)
        done = update < UNDISTORT_TOLERANCE * UNDISTORT_TOLERANCE
        if done.any():
            good = done & valid
            for solution, value in zip(solutions, current):
                solution[active[good]] = value[good]
            converged[active[good]] = True
        keep = ~done
        keep &= np.isfinite(update)
        if not keep.all():
            active = active[keep]
            current = [value[keep] for value in current]
            targets = [value[keep] for value in targets]
    return solutions, converged


def _equidistant_step(camera):
    """Return the Newton step for theta (1 + k1 theta^2 + ... + k4 theta^8) = theta_d."""
    k1, k2, k3, k4 = _coefficients(camera)

    def step(current, targets):
        (theta,), (theta_d,) = current, targets
        t2 = theta * theta
        slope = _horner(t2, (1.0, 3.0 * k1, 5.0 * k2, 7.0 * k3, 9.0 * k4))
        update = _horner(t2, (1.0, k1, k2, k3, k4))
        update *= theta
        update -= theta_d
        update /= slope
        theta = theta - update
        update *= update
        return [theta], update, slope > 0.0

    return step


def _plumb_bob_step(camera):
    """Return the 2-D Newton step for the radial-tangential (rational) model."""
    k1, k2, p1, p2, k3, k4, k5, k6 = _coefficients(camera)
    rational = k4 != 0.0 or k5 != 0.0 or k6 != 0.0

    def step(current, targets):
        (x, y), (x_t, y_t) = current, targets
        xx = x * x
        yy = y * y
        xy = x * y
        r2 = xx + yy
        radial = _horner(r2, (1.0, k1, k2, k3))
        slope = _horner(r2, (k1, 2.0 * k2, 3.0 * k3))  # d(radial) / d(r2)
        if rational:
            denominator = _horner(r2, (1.0, k4, k5, k6))
            radial /= denominator
            slope -= radial * _horner(r2, (k4, 2.0 * k5, 3.0 * k6))
            slope /= denominator
        slope *= 2.0
        # Residual f and the symmetric Jacobian [[j_xx, j_xy], [j_xy, j_yy]] of the lens map.
        f_x = x * radial
        f_x += (2.0 * p1) * xy
        f_x += p2 * (r2 + 2.0 * xx)
        f_x -= x_t
        f_y = y * radial
        f_y += p1 * (r2 + 2.0 * yy)
        f_y += (2.0 * p2) * xy
        f_y -= y_t
        j_xy = xy * slope
        j_xy += (2.0 * p1) * x
        j_xy += (2.0 * p2) * y
        shared = (2.0 * p1) * y
        shared += (2.0 * p2) * x
        shared += radial
        j_xx = xx * slope
        j_xx += shared
        j_xx += (4.0 * p2) * x
        j_yy = yy * slope
        j_yy += shared
        j_yy += (4.0 * p1) * y
        det = j_xx * j_yy
        det -= j_xy * j_xy
        d_x = j_yy * f_x
        d_x -= j_xy * f_y
        d_x /= det
        d_y = j_xx * f_y
        d_y -= j_xy * f_x
        d_y /= det
        x = x - d_x
        y = y - d_y
        d_x *= d_x
        d_y *= d_y
        d_x += d_y
        # Positive definite Jacobian: the root lies on the unfolded side of the lens map.
        valid = det > 0.0
        valid &= j_xx > 0.0
        return [x, y], d_x, valid

    return step


def _undistort(camera, x_d, y_d):
    """Return undistorted normalized (x, y) and the converged mask."""
    count = x_d.size
    if not camera.has_distortion:
        return x_d, y_d, np.ones(count, dtype=bool)
    x = np.empty(count)
    y = np.empty(count)
    converged = np.empty(count, dtype=bool)
    equidistant = camera.distortion_model == 'equidistant'
    step = (_equidistant_step if equidistant else _plumb_bob_step)(camera)
    with np.errstate(all='ignore'):
        for start in range(0, count, _CHUNK):
            block = slice(start, start + _CHUNK)
            if equidistant:
                theta_d = x_d[block] * x_d[block]
                theta_d += y_d[block] * y_d[block]
                np.sqrt(theta_d, out=theta_d)
                (theta,), ok = _newton(step, [theta_d], [theta_d])
                ok &= theta >= 0.0
                ok &= theta < 0.5 * np.pi
                theta[~ok] = np.nan
                scale = np.tan(theta)
                centre = theta_d <= 0.0
                np.divide(scale, theta_d, out=scale, where=~centre)
                scale[centre & ok] = 1.0
                np.multiply(x_d[block], scale, out=x[block])
                np.multiply(y_d[block], scale, out=y[block])
            else:
                (x[block], y[block]), ok = _newton(step, [x_d[block], y_d[block]],
                                                   [x_d[block], y_d[block]])
            converged[block] = ok
    return x, y, converged


def _depth_values(depth, count, single):
    """Return depth as a positive finite float64 array of length count."""
    values, depth_single = as_batch(depth, 'depth', ())
    if depth_single:
        values = np.full(count, values[0])
    elif single or values.shape[0] != count:
        raise ValueError(f'depth: expected one value or {count}, got {values.shape[0]}')
    bad = first_bad(values <= 0.0)
    if bad is not None:
        raise ValueError(f'{item_prefix(bad, count)}depth must be positive, got '
                         f'{values[bad]:.6g}')
    return values


def backproject_pixels(camera, uv, depth=None, depth_type='z', T_world_camera=None,
                       rectified=False):
    """
    Back-project pixels to 3-D points (with depth) or unit rays (without).

    Parameters
    ----------
    camera : CameraModel
        The camera.
    uv : array-like, shape (2,) or (N, 2)
        Pixel coordinates (finite).
    depth : float or array-like, shape (N,), optional
        Positive finite depth per pixel (a scalar applies to all). NaN, inf or ``<= 0`` raise
        ValueError naming the item: mask invalid depth-image values before calling.
    depth_type : {'z', 'range'}, optional
        ``'z'``: camera-frame Z (rectified Z when rectified); ``'range'``: distance from the
        projection centre along the ray. ``''`` means ``'z'``.
    T_world_camera : array-like, shape (4, 4) or (3, 4), or an (R, t) pair, optional
        Camera pose in the world: points are rotated and translated into the world, rays only
        rotated.
    rectified : bool, optional
        Invert the rectified projection: P (including Tx, Ty), then R^-1; no distortion.

    Returns
    -------
    result : ndarray, shape (N, 3) or (3,)
        Points, or unit direction vectors when depth is None (camera frame, or world frame).
        NaN where undistortion did not converge.
    converged : ndarray of bool, shape (N,) or bool
        False where undistortion failed: no update below 1e-12 within 100 Newton iterations,
        or the root lies where the lens map folds over (Jacobian not positive definite), or
        (equidistant) the ray is 90 degrees or more off axis. ``unconverged_message`` words it.

    Raises
    ------
    ValueError
        For malformed or non-finite uv or depth (naming the item), a bad depth_type or
        transform.

    """
    _check_camera(camera)
    pixels, single = _as_items(uv, 'uv', 2)
    count = pixels.shape[0]
    if depth_type == '':
        depth_type = 'z'
    if depth_type not in ('z', 'range'):
        raise ValueError(f"depth_type must be 'z' or 'range', got {depth_type!r}")
    values = None if depth is None else _depth_values(depth, count, single)
    if T_world_camera is None:
        rotation, translation = np.eye(3), np.zeros(3)
    else:
        rotation, translation = _rotation_translation(T_world_camera, 'T_world_camera')

    if rectified:
        matrix = camera.P
        rotation = rotation @ np.linalg.inv(camera.R)
    else:
        matrix = np.hstack([camera.K, np.zeros((3, 1))])
    f_x, s, c_x, t_x = matrix[0]
    f_y, c_y, t_y = matrix[1, 1:]
    centre_y = -t_y / f_y
    centre = np.array([-(t_x + s * centre_y) / f_x, centre_y, 0.0])  # projection centre

    buf = np.empty((3, count))
    with np.errstate(all='ignore'):
        # Direction of the pixel's ray from the projection centre, z = 1 (P[:, :3]^-1 uv1).
        np.subtract(pixels[:, 1], c_y, out=buf[1])
        buf[1] /= f_y
        np.subtract(pixels[:, 0], c_x, out=buf[0])
        if s != 0.0:
            buf[0] -= s * buf[1]
        buf[0] /= f_x
        if rectified:
            converged = np.ones(count, dtype=bool)
        else:
            buf[0], buf[1], converged = _undistort(camera, buf[0], buf[1])
        buf[2] = 1.0
        if not converged.all():
            buf[2, ~converged] = np.nan
        if values is None or depth_type == 'range':
            norm = np.sqrt(buf[0] * buf[0] + buf[1] * buf[1] + 1.0)
            if values is not None:
                norm /= values
            buf /= norm
        elif values is not None:
            buf *= values
        if values is not None and np.any(centre):
            buf += centre.reshape(3, 1)
        if not np.array_equal(rotation, np.eye(3)):
            buf = rotation @ buf
            if values is None:
                buf /= np.sqrt(np.einsum('ij,ij->j', buf, buf))
        if values is not None and np.any(translation):
            buf += translation.reshape(3, 1)
    result = buf.T
    return unbatch(result, single), (bool(converged[0]) if single else converged)


def unconverged_message(converged):
    """
    Describe the pixels whose undistortion failed, or return '' when all converged.

    Parameters
    ----------
    converged : array-like of bool
        The mask returned by ``backproject_pixels``.

    Returns
    -------
    message : str
        For example ``'2 of 10 pixels did not converge in undistortion (100 iterations,
        tolerance 1e-12): items 3, 7'``.

    """
    mask = np.atleast_1d(np.asarray(converged, dtype=bool))
    failed = np.flatnonzero(~mask)
    if failed.size == 0:
        return ''
    listed = ', '.join(str(i) for i in failed[:10]) + (', ...' if failed.size > 10 else '')
    return (f'{failed.size} of {mask.size} pixels did not converge in undistortion '
            f'({MAX_UNDISTORT_ITERATIONS} iterations, tolerance {UNDISTORT_TOLERANCE:g}): '
            f'items {listed}')
