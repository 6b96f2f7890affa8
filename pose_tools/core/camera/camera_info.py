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
The CameraModel of a sensor_msgs/CameraInfo: its fields, with ROI and binning applied.

ROI and binning are applied as ``image_geometry`` does; see
``camera_from_camera_info_fields``. Errors are ``InputError`` instances naming the CameraInfo
field (``K``, ``D``, ``roi``, ``binning_x``, ...), as ``CameraModel``'s do.
"""

from .model import _image_size, _positive_int, _read_k, _read_p, CameraModel
from .._arrays import InputError

__all__ = ['camera_from_camera_info_fields']


def _binning(binning_x, binning_y):
    """Return the binning factors as positive ints (0, the CameraInfo default, means 1)."""
    return tuple(1 if value == 0 else _positive_int(value, label)
                 for label, value in (('binning_x', binning_x), ('binning_y', binning_y)))


def _region(roi, width, height):
    """Return (x_offset, y_offset, height, width) of a checked ROI (all zero: the image)."""
    roi = (0, 0, 0, 0) if roi is None else tuple(roi)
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
    return x_off, y_off, roi_h, roi_w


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
    width, height = _image_size(width, 'width'), _image_size(height, 'height')
    bin_x, bin_y = _binning(binning_x, binning_y)
    x_off, y_off, roi_h, roi_w = _region(roi, width, height)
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
