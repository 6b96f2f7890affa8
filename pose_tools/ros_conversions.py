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
Adapters between ROS messages and the numpy arrays of ``pose_tools.core``.

This is the only pose_tools module that imports message types. Adapters read and write message
fields by name (quaternions as ``x, y, z, w``), build new messages and never modify the
messages they are given.
"""

from geometry_msgs.msg import Point, Pose, Quaternion, Transform, Vector3
import numpy as np

from pose_tools.core import (camera_from_camera_info_fields, InputError,
                             matrix_from_quaternion, quaternion_from_matrix, transform_from)


def quaternions_from_msgs(msgs):
    """Return an (N, 4) xyzw array from a sequence of ``geometry_msgs/Quaternion``."""
    return np.array([(m.x, m.y, m.z, m.w) for m in msgs], dtype=np.float64).reshape(-1, 4)


def msgs_from_quaternions(q_xyzw):
    """Return a list of ``geometry_msgs/Quaternion`` from an (N, 4) xyzw array."""
    out = []
    for x, y, z, w in np.asarray(q_xyzw, dtype=np.float64).reshape(-1, 4).tolist():
        msg = Quaternion()  # then set: a third faster than keyword arguments
        msg.x, msg.y, msg.z, msg.w = x, y, z, w
        out.append(msg)
    return out


def vectors_from_msgs(msgs):
    """Return an (N, 3) array from a sequence of ``Vector3`` or ``Point`` messages."""
    return np.array([(m.x, m.y, m.z) for m in msgs], dtype=np.float64).reshape(-1, 3)


def vector3_msgs_from_array(values):
    """Return a list of ``geometry_msgs/Vector3`` from an (N, 3) array."""
    return _xyz_msgs(Vector3, values)


def point_msgs_from_array(values):
    """Return a list of ``geometry_msgs/Point`` from an (N, 3) array."""
    return _xyz_msgs(Point, values)


def _xyz_msgs(msg_type, values):
    out = []
    for x, y, z in np.asarray(values, dtype=np.float64).reshape(-1, 3).tolist():
        msg = msg_type()  # then set: a third faster than keyword arguments
        msg.x, msg.y, msg.z = x, y, z
        out.append(msg)
    return out


def matrix_from_transform_msg(msg):
    """
    Return the 4x4 homogeneous matrix of a ``geometry_msgs/Transform``.

    The rotation quaternion is normalized; a zero or non-finite one raises ``ValueError``.
    """
    t = msg.translation
    r = msg.rotation
    return transform_from(matrix_from_quaternion([r.x, r.y, r.z, r.w]), [t.x, t.y, t.z])


def matrix_from_pose_msg(msg):
    """
    Return the 4x4 homogeneous matrix of a ``geometry_msgs/Pose`` (the frame's pose).

    The orientation quaternion is normalized; a zero or non-finite one raises ``ValueError``.
    """
    p = msg.position
    o = msg.orientation
    return transform_from(matrix_from_quaternion([o.x, o.y, o.z, o.w]), [p.x, p.y, p.z])


def quaternions_translations(matrices):
    """Return (xyzw lists, translation lists) of (N, 4, 4) transforms, one batched call."""
    batch = np.asarray(matrices, dtype=np.float64).reshape(-1, 4, 4)
    # quaternion_from_matrix validates the rotation blocks (and raises on a bad one).
    quaternions = np.asarray(quaternion_from_matrix(batch[:, :3, :3])).reshape(-1, 4)
    return quaternions.tolist(), batch[:, :3, 3].tolist()


def transform_msgs_from_matrices(matrices):
    """Return a list of ``geometry_msgs/Transform`` from (N, 4, 4) homogeneous matrices."""
    quaternions, translations = quaternions_translations(matrices)
    return [Transform(translation=Vector3(x=t[0], y=t[1], z=t[2]),
                      rotation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]))
            for q, t in zip(quaternions, translations)]


def pose_msgs_from_matrices(matrices):
    """Return a list of ``geometry_msgs/Pose`` from (N, 4, 4) homogeneous matrices."""
    quaternions, translations = quaternions_translations(matrices)
    return [Pose(position=Point(x=t[0], y=t[1], z=t[2]),
                 orientation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]))
            for q, t in zip(quaternions, translations)]


def transform_msg_from_matrix(T):
    """Return a ``geometry_msgs/Transform`` from a 4x4 homogeneous matrix."""
    return transform_msgs_from_matrices(T)[0]


def pose_msg_from_matrix(T):
    """Return a ``geometry_msgs/Pose`` from a 4x4 homogeneous matrix."""
    return pose_msgs_from_matrices(T)[0]


def row_major(values):
    """Return the values of an array flattened row-major as a list of Python floats."""
    return np.asarray(values, dtype=np.float64).ravel().tolist()


#: CameraModel field names of the core that CameraInfo spells differently.
_CAMERA_INFO_FIELDS = {'K': 'k', 'D': 'd', 'R': 'r', 'P': 'p'}


def camera_from_camera_info(msg):
    """
    Return the ``CameraModel`` of a ``sensor_msgs/CameraInfo`` (ROI and binning applied).

    Raises ``InputError`` (a ``ValueError``) whose ``field`` is the message field of an
    invalid message (``k`` for an all-zero ``k``, ``d``, ``roi``, ``binning_x``, ...).
    """
    roi = msg.roi
    try:
        return camera_from_camera_info_fields(
            k=list(msg.k), d=list(msg.d), r=list(msg.r), p=list(msg.p),
            distortion_model=msg.distortion_model, width=msg.width, height=msg.height,
            binning_x=msg.binning_x, binning_y=msg.binning_y,
            roi=(roi.x_offset, roi.y_offset, roi.height, roi.width, roi.do_rectify))
    except InputError as err:
        raise err.renamed(_CAMERA_INFO_FIELDS.get(err.field, err.field)) from None
