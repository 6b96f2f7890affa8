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
- Arrays: points, pixels and depths are one item or an (N, ...) batch, and a single item
  returns unbatched results; transforms and camera poses are one (4, 4) each. Inputs are
  never modified and outputs are fresh arrays (possibly transposed views of one buffer).
- Errors: invalid input raises ``InputError`` (a ``ValueError``); its ``field`` is the
  argument or CameraModel field (``K``, ``D``, ``points``, ``T_camera_world``, ...) and its
  ``index`` the batch item, so callers relabel errors without parsing the message.

The conventions shared by the whole core are in docs/CONVENTIONS.md.

Modules
-------
``model`` (``CameraModel``, ``camera_from_intrinsics``), ``camera_info`` (the model of a
CameraInfo, ROI and binning applied), ``optics`` (focal lengths, fields of view), ``pose``
(extrinsics and camera poses, built on ``pose_tools.core.transforms``), ``projection``
(``project_points``, ``PointProjection``), ``backprojection`` (``backproject_pixels``,
``PixelBackprojection``) and the private ``_distortion`` (lens maps and their Newton
inverses); this package re-exports the public names of all of them, so its ``__all__`` is
the whole camera API.
"""

from .backprojection import backproject_pixels, PixelBackprojection, unconverged_message
from .camera_info import camera_from_camera_info_fields
from .model import (camera_from_intrinsics, CameraModel, DISTORTION_COEFFICIENTS,
                    R_BODY_OPTICAL, UNDISTORT_TOLERANCE)
from .optics import (field_of_view, field_of_view_from_mm, focal_length_mm_from_pixels,
                     focal_length_pixels_from_mm, ifov, ifov_approximate)
from .pose import (camera_pose_from_extrinsics, camera_pose_from_translation_quat,
                   extrinsics_from_camera_pose, extrinsics_from_rotation_translation,
                   rotation_translation_from_extrinsics)
from .projection import PointProjection, project_points

__all__ = [
    'camera_from_camera_info_fields', 'camera_from_intrinsics', 'CameraModel',
    'DISTORTION_COEFFICIENTS', 'field_of_view', 'field_of_view_from_mm',
    'focal_length_mm_from_pixels', 'focal_length_pixels_from_mm', 'ifov', 'ifov_approximate',
    'R_BODY_OPTICAL', 'UNDISTORT_TOLERANCE',
    'camera_pose_from_extrinsics', 'camera_pose_from_translation_quat',
    'extrinsics_from_camera_pose', 'extrinsics_from_rotation_translation',
    'rotation_translation_from_extrinsics', 'backproject_pixels',
    'PixelBackprojection', 'PointProjection', 'project_points',
    'unconverged_message',
]
