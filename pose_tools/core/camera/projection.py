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
Projection of 3-D points to pixels (conventions: ``camera``).

One path for one point and a batch (one point is a batch of one): the points are read from
the caller's (N, 3) array in blocks of ``_BLOCK``; each block is taken through the
extrinsics, the lens map and the intrinsics with its temporaries in cache, and written
straight into the (3, N) output buffer whose rows are u, v and depth.
"""

import numpy as np

from ._distortion import _coefficients, _distort_equidistant, _distort_radial_tangential
from .model import _check_camera
from .pose import _rotation_translation, _row_dot
from .._arrays import check_finite, read_items
from ..ranges import check_magnitude, MAX_COORDINATE

__all__ = ['PointProjection', 'project_points']

_BLOCK = 16384  # points per block (a few (BLOCK,) float64 rows fit in L2)


class PointProjection:
    """
    Projection of points by one camera, extrinsics and mode, each checked once.

    ``PointProjection(camera, T_camera_world, rectified).project(points)`` is
    ``project_points(camera, points, T_camera_world, rectified)`` (see there for the
    arguments and errors); keep one to project request after request with the same camera
    and pose.
    """

    def __init__(self, camera, T_camera_world=None, rectified=False):
        _check_camera(camera)
        if T_camera_world is None:
            rotation, translation = None, None
        else:
            rotation, translation = _rotation_translation(T_camera_world, 'T_camera_world')
        if rectified:  # rotate into the rectified frame first
            rotation = camera.R if rotation is None else camera.R @ rotation
            translation = None if translation is None else camera.R @ translation
        self.camera = camera
        self.rotation = None if rotation is None else rotation.tolist()
        self.translation = (0.0, 0.0, 0.0) if translation is None else translation.tolist()
        matrix = camera.P if rectified else camera.K
        (self.fx, self.skew, self.cx), (_, self.fy, self.cy) = matrix[:2, :3].tolist()
        self.tx, self.ty = camera.P[:2, 3].tolist() if rectified else (0.0, 0.0)
        self.model = 'none' if rectified or not camera.has_distortion else \
            camera.distortion_model
        self.coefficients = _coefficients(camera) if self.model != 'none' else None
        self.width, self.height = float(camera.width), float(camera.height)
        self.plain = self.model == 'none' and self.skew == 0.0 and self.tx == 0.0 \
            and self.ty == 0.0

    def project(self, points):
        """Return project_points' (uv, depth, in_front, in_image) of points (see there)."""
        return self._project(*read_items(points, 'points', (3,)))

    def _project(self, pts, single):
        """Return the results of a read (N, 3) array of points (single: unbatched)."""
        count = pts.shape[0]
        out = np.empty((3, count))
        in_front = np.empty(count, dtype=bool)
        in_image = np.empty(count, dtype=bool)
        scratch = np.empty(min(count, _BLOCK))   # the row of a block's quotients
        with np.errstate(over='ignore', invalid='ignore', divide='ignore'):
            for start in range(0, count, _BLOCK):
                block = slice(start, start + _BLOCK)
                rows = pts[block]
                # NaN propagates through max: one pass each for the finite and range checks.
                if not (np.maximum.reduce(rows, axis=None) <= MAX_COORDINATE
                        and np.minimum.reduce(rows, axis=None) >= -MAX_COORDINATE):
                    check_finite(pts, 'points')  # raises for the first bad item
                    check_magnitude(pts, MAX_COORDINATE, 'points', 'm', batch=True)
                self._block(rows.T, out[:, block], in_front[block], in_image[block], scratch)
        uv = out[:2].T
        if single:
            return uv[0], float(out[2, 0]), bool(in_front[0]), bool(in_image[0])
        return uv, out[2], in_front, in_image

    def _block(self, rows, out, in_front, in_image, scratch):
        """Project a (3, b) block of points into out (rows u, v, depth) and the flags."""
        x, y, out[2] = self._camera_frame(*rows)
        depth = out[2]
        np.greater(depth, 0.0, out=in_front)
        everywhere = bool(in_front.all())

        def divide(numerator, denominator):  # never divided where depth <= 0: NaN
            quotient = scratch[:denominator.shape[0]]   # (each quotient is used up before
            if everywhere:                                # the next division)
                return np.divide(numerator, denominator, out=quotient)
            quotient.fill(np.nan)
            return np.divide(numerator, denominator, out=quotient, where=in_front)

        self._pixels(x, y, depth, divide, out[0], out[1])
        # 0 <= u < width and 0 <= v < height (False for NaN).
        np.greater_equal(out[0], 0.0, out=in_image)
        in_image &= out[0] < self.width
        in_image &= out[1] >= 0.0
        in_image &= out[1] < self.height

    def _camera_frame(self, x, y, z):
        """Return camera-frame rows (x, y, z) of rows x, y, z (never written)."""
        if self.rotation is None:
            return x, y, z
        frame = []
        for row, t in zip(self.rotation, self.translation):
            target = _row_dot(row, x, y, z)
            if t:
                target += t
            frame.append(target)
        return frame

    def _pixels(self, x, y, depth, divide, u, v):
        """
        Write the pixels of camera-frame rows x, y, depth into the rows u and v.

        ``divide(a, depth)`` is ``a / depth``, NaN where depth <= 0.
        """
        if self.plain:  # pinhole without skew or Tx, Ty: u = x (fx / z) + cx, v = y (fy / z) + cy
            scale = divide(self.fx, depth)
            np.multiply(x, scale, out=u)
            u += self.cx
            if self.fy != self.fx:  # fy == fx reuses fx / z
                scale = divide(self.fy, depth)
            np.multiply(y, scale, out=v)
            v += self.cy
            return
        inverse = divide(1.0, depth)
        if self.model == 'equidistant':
            x_d, y_d = _distort_equidistant(self.camera, x, y, depth)
            behind = ~(depth > 0.0)
            if behind.any():
                x_d[behind] = np.nan
                y_d[behind] = np.nan
        else:
            x_d = x * inverse
            y_d = y * inverse
            if self.model != 'none':
                x_d, y_d = _distort_radial_tangential(self.coefficients, x_d, y_d)
        # u = fx x' + skew y' + cx (+ Tx / z), v = fy y' + cy (+ Ty / z).
        np.multiply(x_d, self.fx, out=u)
        if self.skew != 0.0:
            u += y_d * self.skew
        u += self.cx
        if self.tx != 0.0:
            u += self.tx * inverse
        np.multiply(y_d, self.fy, out=v)
        v += self.cy
        if self.ty != 0.0:
            v += self.ty * inverse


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
    pts, single = read_items(points, 'points', (3,))  # a malformed batch is named first
    return PointProjection(camera, T_camera_world, rectified)._project(pts, single)
