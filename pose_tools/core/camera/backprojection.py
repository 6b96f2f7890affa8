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
Back-projection of pixels to rays and 3-D points (conventions: ``camera``).

``PixelBackprojection`` holds what one camera, pose and mode fix, checked once;
``backproject_pixels`` builds one per call. One path for one pixel and a batch (one pixel is
a batch of one): the formulas run on numpy rows, one entry per pixel.
"""

import numpy as np

from ._distortion import _undistort
from .model import _check_camera, _positive_float, _positive_int, UNDISTORT_TOLERANCE
from .pose import _rotation_translation, _row_dot
from .._arrays import (as_batch, batch_error, check_finite, first_bad, InputError, read_items,
                       unbatch)
from ..ranges import check_magnitude, MAX_COORDINATE, MAX_PIXEL_COORDINATE

__all__ = ['PixelBackprojection', 'backproject_pixels', 'unconverged_message']

_MAX_ITERATIONS = 100  # the default max_iterations of backproject_pixels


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


def _depth_type(depth_type):
    """Return 'z' or 'range' ('' means 'z'); InputError names ``depth_type`` otherwise."""
    if depth_type == '':
        return 'z'
    if depth_type not in ('z', 'range'):
        raise InputError('depth_type', f" must be 'z' or 'range', got {depth_type!r}")
    return depth_type


def _read_pixels(uv):
    """Return (pixels (N, 2), single) of uv, finite and within MAX_PIXEL_COORDINATE."""
    pixels, single = read_items(uv, 'uv', (2,))
    if not np.isfinite(pixels).all():
        check_finite(pixels, 'uv')
    check_magnitude(pixels, MAX_PIXEL_COORDINATE, 'uv', 'pixels', batch=True)
    return pixels, single


class PixelBackprojection:
    """
    Back-projection by one camera, pose and mode, each checked once.

    ``PixelBackprojection(camera, T_world_camera, rectified).backproject(uv, depth, ...)`` is
    ``backproject_pixels(camera, uv, depth, ..., T_world_camera=T_world_camera,
    rectified=rectified)`` (see there for the arguments, results and errors); keep one to
    answer request after request with the same camera and pose.
    """

    def __init__(self, camera, T_world_camera=None, rectified=False):
        _check_camera(camera)
        if T_world_camera is None:
            rotation, translation = np.eye(3), np.zeros(3)
        else:
            rotation, translation = _rotation_translation(T_world_camera, 'T_world_camera')
        if rectified:
            matrix = camera.P
            rotation = rotation @ np.linalg.inv(camera.R)
        else:
            matrix = np.hstack([camera.K, np.zeros((3, 1))])
        self.camera = camera
        self.distorted = not rectified and camera.has_distortion
        (self.f_x, self.s, self.c_x, t_x), (_, self.f_y, self.c_y, t_y) = matrix[:2].tolist()
        centre_y = -t_y / self.f_y
        self.centre = (-(t_x + self.s * centre_y) / self.f_x, centre_y, 0.0)  # of projection
        self.rotation = None if np.array_equal(rotation, np.eye(3)) else rotation.tolist()
        self.translation = translation.tolist()

    def backproject(self, uv, depth=None, depth_type='z', tolerance=UNDISTORT_TOLERANCE,
                    max_iterations=_MAX_ITERATIONS):
        """Return backproject_pixels' (result, converged) of uv (see there)."""
        pixels, single = _read_pixels(uv)
        count = pixels.shape[0]
        tolerance = _positive_float(tolerance, 'tolerance')
        max_iterations = _positive_int(max_iterations, 'max_iterations')
        depth_type = _depth_type(depth_type)
        values = None if depth is None else _depth_values(depth, count, single)
        return self._backproject(pixels, single, values, depth_type, tolerance, max_iterations)

    def _backproject(self, pixels, single, values, depth_type, tolerance, max_iterations):
        """Return (result, converged) of checked pixels (N, 2) and depths (N,) or None."""
        count = pixels.shape[0]
        with np.errstate(all='ignore'):
            x, y = self._ray(pixels[:, 0], pixels[:, 1])
            z = np.ones(count)
            if self.distorted:
                x, y, converged = _undistort(self.camera, x, y, tolerance, max_iterations)
                if not converged.all():
                    z[~converged] = np.nan
            else:
                converged = np.ones(count, dtype=bool)
            result = np.array(self._place(x, y, z, values, depth_type)).T
        return unbatch(result, single), (bool(converged[0]) if single else converged)

    def _ray(self, u, v):
        """Return the direction rows (x, y) at z = 1 of the pixels' rays from the centre."""
        # P[:, :3]^-1 (u, v, 1), still distorted unless rectified or distortion free.
        y = v - self.c_y
        y /= self.f_y
        x = u - self.c_x
        if self.s != 0.0:
            x -= self.s * y
        x /= self.f_x
        return x, y

    def _place(self, x, y, z, depth, depth_type):
        """
        Return the point (depth given) or unit ray (depth None) of ray rows (x, y, z).

        z is 1 or NaN (not converged). In the output frame: the camera frame, or the world
        (rays rotated only). The rows are fresh: written in place.
        """
        if depth is None or depth_type == 'range':
            norm = np.sqrt(x * x + y * y + 1.0)
            if depth is not None:
                norm /= depth
            x /= norm
            y /= norm
            z /= norm
        else:
            x *= depth
            y *= depth
            z *= depth
        if depth is not None and any(self.centre):
            c_0, c_1, c_2 = self.centre
            x += c_0
            y += c_1
            z += c_2
        if self.rotation is not None:
            x, y, z = [_row_dot(row, x, y, z) for row in self.rotation]
            if depth is None:
                norm = np.sqrt(x * x + y * y + z * z)
                x /= norm
                y /= norm
                z /= norm
        if depth is not None and any(self.translation):
            t_0, t_1, t_2 = self.translation
            x += t_0
            y += t_1
            z += t_2
        return x, y, z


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
    return PixelBackprojection(camera, T_world_camera, rectified).backproject(
        uv, depth, depth_type, tolerance, max_iterations)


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
