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
Projection of 3-D points to pixels and back-projection of pixels (conventions: ``camera``).

Batches run in blocks of ``_BLOCK`` points: each block is read from the caller's (N, 3)
array, taken through the extrinsics, the lens map and the intrinsics with its temporaries in
cache, and written straight into the (3, N) output buffer whose rows are u, v and depth.
"""

import numpy as np

from ._distortion import _distort_equidistant, _distort_radial_tangential, _undistort
from .model import _check_camera, _positive_float, _positive_int, UNDISTORT_TOLERANCE
from .pose import _rotation_translation
from .._arrays import as_batch, batch_error, check_finite, first_bad, InputError, read_items
from .._arrays import unbatch
from ..ranges import check_magnitude, MAX_COORDINATE, MAX_PIXEL_COORDINATE

__all__ = ['backproject_pixels', 'project_points', 'unconverged_message']

_BLOCK = 16384  # points per block (a few (BLOCK,) float64 rows fit in L2)
_MAX_ITERATIONS = 100  # the default max_iterations of backproject_pixels


class _Projector:
    """The per-call constants of project_points and the scratch rows of its blocks."""

    def __init__(self, camera, rotation, translation, rectified, size):
        self.camera = camera
        self.rotation = None if rotation is None else rotation.tolist()
        self.translation = None if translation is None else translation.tolist()
        matrix = camera.P if rectified else camera.K
        self.fx, self.skew, self.cx = (float(v) for v in matrix[0, :3])
        self.fy, self.cy = float(matrix[1, 1]), float(matrix[1, 2])
        self.tx = float(camera.P[0, 3]) if rectified else 0.0
        self.ty = float(camera.P[1, 3]) if rectified else 0.0
        self.model = 'none' if rectified or not camera.has_distortion else \
            camera.distortion_model
        self.width, self.height = float(camera.width), float(camera.height)
        self.plain = self.model == 'none' and self.skew == 0.0 and self.tx == 0.0 \
            and self.ty == 0.0
        self.xy = np.empty((2, size))
        self.inverse = np.empty(size)
        self.flags = np.empty(size, dtype=bool)

    def camera_frame(self, rows, depth, count):
        """Return the camera-frame x, y of a (3, b) block; write its z into depth."""
        x, y, z = rows
        if self.rotation is None:
            np.copyto(depth, z)
            return x, y
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = self.rotation
        t = self.translation or (0.0, 0.0, 0.0)
        out = self.xy[:, :count]
        for row, (a, b, c), target in ((0, (r00, r01, r02), out[0]),
                                       (1, (r10, r11, r12), out[1]),
                                       (2, (r20, r21, r22), depth)):
            np.multiply(x, a, out=target)
            target += y * b
            target += z * c
            if t[row]:
                target += t[row]
        return out[0], out[1]

    def project(self, rows, out, in_front, in_image):
        """Project a (3, b) block of points into out (rows u, v, depth) and the flags."""
        count = rows.shape[1]
        u, v, depth = out
        x, y = self.camera_frame(rows, depth, count)
        np.greater(depth, 0.0, out=in_front)
        inverse = self.inverse[:count]
        everywhere = in_front.all()
        if self.plain:  # pinhole without skew or Tx, Ty: u = x (fx / z) + cx, v = y (fy / z) + cy
            self._pinhole(x, y, depth, u, v, inverse, everywhere, in_front)
            self._in_image(u, v, in_image, count)
            return
        if everywhere:
            np.divide(1.0, depth, out=inverse)
        else:  # points with depth <= 0 are never divided: NaN pixels
            inverse.fill(np.nan)
            np.divide(1.0, depth, out=inverse, where=in_front)
        if self.model == 'equidistant':
            x_d, y_d = _distort_equidistant(self.camera, x, y, depth)
            if not everywhere:
                behind = ~in_front
                x_d[behind] = np.nan
                y_d[behind] = np.nan
        else:
            x_d = np.multiply(x, inverse, out=u)
            y_d = np.multiply(y, inverse, out=v)
            if self.model != 'none':
                x_d, y_d = _distort_radial_tangential(self.camera, x_d, y_d)
        # u = fx x' + skew y' + cx (+ Tx / z), v = fy y' + cy (+ Ty / z); y_d may be v.
        skewed = y_d * self.skew if self.skew != 0.0 else None
        np.multiply(x_d, self.fx, out=u)
        if skewed is not None:
            u += skewed
        u += self.cx
        if self.tx != 0.0:
            u += self.tx * inverse
        np.multiply(y_d, self.fy, out=v)
        v += self.cy
        if self.ty != 0.0:
            v += self.ty * inverse
        self._in_image(u, v, in_image, count)

    def _pinhole(self, x, y, depth, u, v, scale, everywhere, in_front):
        """Write u and v of the plain pinhole, one division per focal length."""
        for focal, centre, coordinate, pixel in ((self.fx, self.cx, x, u),
                                                 (self.fy, self.cy, y, v)):
            if focal != self.fx or pixel is u:  # fy == fx reuses fx / z
                if everywhere:
                    np.divide(focal, depth, out=scale)
                else:  # points with depth <= 0 are never divided: NaN pixels
                    scale.fill(np.nan)
                    np.divide(focal, depth, out=scale, where=in_front)
            np.multiply(coordinate, scale, out=pixel)
            pixel += centre

    def _in_image(self, u, v, in_image, count):
        """Write 0 <= u < width and 0 <= v < height (False for NaN)."""
        flags = self.flags[:count]
        np.greater_equal(u, 0.0, out=in_image)
        in_image &= np.less(u, self.width, out=flags)
        in_image &= np.greater_equal(v, 0.0, out=flags)
        in_image &= np.less(v, self.height, out=flags)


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
    InputError
        A ValueError whose ``field`` is ``points`` (and ``index`` the item) for a malformed
        or non-finite point or a coordinate beyond ``MAX_COORDINATE`` (1e12 m), or
        ``T_camera_world`` for an invalid transform (``T_camera_world camera position``
        for a camera beyond ``MAX_LENGTH``; ``pose_tools.core.ranges``).

    Notes
    -----
    Distortion uses OpenCV's definitions (``cv2.projectPoints``, ``cv2.fisheye.projectPoints``)
    and then ``u = fx x' + skew y' + cx``. Points far outside the lens's valid range are
    distorted by the polynomial as OpenCV does (no clipping). No floating-point warnings are
    emitted. Inside the ranges of ``pose_tools.core.ranges`` pixels are finite for points
    at Z >= 1e-6 m; a point far closer to the image plane than to the optical axis (|x| / Z
    near 1e290) may give inf, reported outside the image.

    """
    _check_camera(camera)
    pts, single = read_items(points, 'points', (3,))
    if T_camera_world is None:
        rotation, translation = None, None
    else:
        rotation, translation = _rotation_translation(T_camera_world, 'T_camera_world')
    if rectified:  # rotate into the rectified frame first
        rotation = camera.R if rotation is None else camera.R @ rotation
        translation = None if translation is None else camera.R @ translation
    count = pts.shape[0]
    projector = _Projector(camera, rotation, translation, rectified, min(count, _BLOCK))
    out = np.empty((3, count))
    in_front = np.empty(count, dtype=bool)
    in_image = np.empty(count, dtype=bool)
    with np.errstate(over='ignore', invalid='ignore', divide='ignore'):
        for start in range(0, count, _BLOCK):
            block = slice(start, start + _BLOCK)
            rows = pts[block]
            # NaN propagates through max: one pass each for the finite and range checks.
            if not (np.maximum.reduce(rows, axis=None) <= MAX_COORDINATE
                    and np.minimum.reduce(rows, axis=None) >= -MAX_COORDINATE):
                check_finite(pts, 'points')  # raises for the first bad item
                check_magnitude(pts, MAX_COORDINATE, 'points', 'm', batch=True)
            projector.project(rows.T, out[:, block], in_front[block], in_image[block])
    uv = out[:2].T
    if single:
        return uv[0], float(out[2, 0]), bool(in_front[0]), bool(in_image[0])
    return uv, out[2], in_front, in_image


def _depth_values(depth, count, single):
    """Return depth as a positive finite float64 array of length count."""
    values, depth_single = as_batch(depth, 'depth', ())
    if depth_single:
        values = np.full(count, values[0])
    elif single or values.shape[0] != count:
        raise InputError('depth', f': expected one value or {count}, got {values.shape[0]}')
    bad = first_bad(values <= 0.0)
    if bad is not None:
        raise batch_error('depth', f' must be positive, got {values[bad]:.6g}', bad, count)
    check_magnitude(values, MAX_COORDINATE, 'depth', 'm', batch=True)
    return values


def backproject_pixels(camera, uv, depth=None, depth_type='z', T_world_camera=None,
                       rectified=False, tolerance=UNDISTORT_TOLERANCE,
                       max_iterations=_MAX_ITERATIONS):
    """
    Back-project pixels to 3-D points (with depth) or unit rays (without).

    Parameters
    ----------
    camera : CameraModel
        The camera.
    uv : array-like, shape (2,) or (N, 2)
        Pixel coordinates (finite, within MAX_PIXEL_COORDINATE = 1e7).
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
    tolerance : float, optional
        Undistortion stops when the Newton update of the normalized coordinates (equidistant:
        of the angle theta) is smaller than this (> 0, default 1e-12).
    max_iterations : int, optional
        Newton iterations at most before a pixel counts as unconverged (> 0, default 100).

    Returns
    -------
    result : ndarray, shape (N, 3) or (3,)
        Points, or unit direction vectors when depth is None (camera frame, or world frame).
        NaN where undistortion did not converge.
    converged : ndarray of bool, shape (N,) or bool
        False where undistortion failed: no update below tolerance within max_iterations,
        or the root lies where the lens map folds over (Jacobian not positive definite), or
        (equidistant) the ray is 90 degrees or more off axis. ``unconverged_message`` words it.

    Raises
    ------
    InputError
        A ValueError whose ``field`` is ``uv`` or ``depth`` (with the item ``index``),
        ``depth_type``, ``T_world_camera``, ``tolerance`` or ``max_iterations``.

    """
    _check_camera(camera)
    pixels, single = read_items(uv, 'uv', (2,))
    if not np.isfinite(pixels).all():
        check_finite(pixels, 'uv')
    check_magnitude(pixels, MAX_PIXEL_COORDINATE, 'uv', 'pixels', batch=True)
    count = pixels.shape[0]
    tolerance = _positive_float(tolerance, 'tolerance')
    max_iterations = _positive_int(max_iterations, 'max_iterations')
    if depth_type == '':
        depth_type = 'z'
    if depth_type not in ('z', 'range'):
        raise InputError('depth_type', f" must be 'z' or 'range', got {depth_type!r}")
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
            buf[0], buf[1], converged = _undistort(camera, buf[0], buf[1], tolerance,
                                                   max_iterations)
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


def unconverged_message(converged, tolerance=UNDISTORT_TOLERANCE,
                        max_iterations=_MAX_ITERATIONS):
    """
    Describe the pixels whose undistortion failed, or return '' when all converged.

    Parameters
    ----------
    converged : array-like of bool
        The mask returned by ``backproject_pixels``.
    tolerance, max_iterations : optional
        The values given to ``backproject_pixels`` (quoted in the message).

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
            f'({max_iterations} iterations, tolerance {tolerance:g}): '
            f'items {listed}')
