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

import array
import os

from geometry_msgs.msg import Point, Pose, Quaternion, Transform, Vector3
import numpy as np

from pose_tools.core import (camera_from_camera_info_fields, InputError,
                             matrix_from_quaternion, quaternion_from_matrix, transform_from)
from sensor_msgs.msg import PointField


#: rosidl's Python messages keep field ``f`` in the slot ``_f``, and unless
#: ROS_PYTHON_CHECK_FIELDS=1 their setters only store the value there. The messages of floats
#: built here (Point, Vector3, Quaternion) are written slot by slot, equal to those of the
#: constructor and setters and 8x faster (1.7 against 14 us for 10 Quaternions here). With
#: ROS_PYTHON_CHECK_FIELDS=1 (the user asked for the checks), or other slots, the setters run.
WRITE_SLOTS = (os.environ.get('ROS_PYTHON_CHECK_FIELDS', '0') != '1'
               and all({'_x', '_y', '_z', '_check_fields'} <= set(t.__slots__)
                       for t in (Point, Vector3, Quaternion))
               and '_w' in Quaternion.__slots__)

if WRITE_SLOTS:
    _new = object.__new__

    def xyz_msg(msg_type, x, y, z):
        """Return a ``Point``, ``Vector3`` or ``Quaternion`` (``msg_type``) with x, y, z set."""
        msg = _new(msg_type)
        msg._check_fields = False
        msg._x = x
        msg._y = y
        msg._z = z
        return msg

    def quaternion_msg(x, y, z, w):
        """Return a ``geometry_msgs/Quaternion`` of four floats."""
        msg = xyz_msg(Quaternion, x, y, z)
        msg._w = w
        return msg
else:
    def xyz_msg(msg_type, x, y, z):
        """Return a ``Point``, ``Vector3`` or ``Quaternion`` (``msg_type``) with x, y, z set."""
        msg = msg_type()
        msg.x, msg.y, msg.z = x, y, z
        return msg

    def quaternion_msg(x, y, z, w):
        """Return a ``geometry_msgs/Quaternion`` of four floats."""
        msg = xyz_msg(Quaternion, x, y, z)
        msg.w = w
        return msg


def quaternions_from_msgs(msgs):
    """
    Return the (x, y, z, w) of each ``geometry_msgs/Quaternion`` as a list of float tuples.

    An (N, 4) array-like for the core, whose small-batch paths read such a list without
    converting it to an array first; no messages give an empty (0, 4) array (an empty list
    has no item shape).
    """
    return [(m.x, m.y, m.z, m.w) for m in msgs] or np.empty((0, 4))


def _groups(values, size):
    """
    Return the size-sequences of floats of (N, size) values, to unpack one by one.

    values: an array-like, or a flat list of N * size floats (grouped without a numpy call).
    """
    if type(values) is list and (not values or type(values[0]) is float):
        items = iter(values)
        return zip(*[items] * size)
    return np.asarray(values, dtype=np.float64).reshape(-1, size).tolist()


def msgs_from_quaternions(q_xyzw):
    """Return ``geometry_msgs/Quaternion``s of (N, 4) xyzw values (or a flat list of 4N)."""
    return [quaternion_msg(x, y, z, w) for x, y, z, w in _groups(q_xyzw, 4)]


def vectors_from_msgs(msgs):
    """Return an (N, 3) array from a sequence of ``Vector3`` or ``Point`` messages."""
    return np.array([(m.x, m.y, m.z) for m in msgs], dtype=np.float64).reshape(-1, 3)


def vector3_msgs_from_array(values):
    """Return a list of ``geometry_msgs/Vector3`` from an (N, 3) array (or a flat list of 3N)."""
    return _xyz_msgs(Vector3, values)


def point_msgs_from_array(values):
    """Return a list of ``geometry_msgs/Point`` from an (N, 3) array."""
    return _xyz_msgs(Point, values)


def point_msgs_from_floats(points):
    """Return a list of ``geometry_msgs/Point`` from (x, y, z) float triples (no numpy)."""
    return [xyz_msg(Point, x, y, z) for x, y, z in points]


def _xyz_msgs(msg_type, values):
    return [xyz_msg(msg_type, x, y, z) for x, y, z in _groups(values, 3)]


def rotations_translations_from_transform_msgs(msgs):
    """
    Return the rotations and translations of ``geometry_msgs/Transform`` messages.

    Two lists of float tuples, (x, y, z, w) and (x, y, z): (N, 4) and (N, 3) array-likes for
    the core (``transform_from_quaternion``), whose small-batch paths read them without
    converting them to arrays first; no messages give empty (0, 4) and (0, 3) arrays.
    """
    if not msgs:
        return np.empty((0, 4)), np.empty((0, 3))
    rotations, translations = [], []
    for msg in msgs:
        r, t = msg.rotation, msg.translation
        rotations.append((r.x, r.y, r.z, r.w))
        translations.append((t.x, t.y, t.z))
    return rotations, translations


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
    return [Transform(translation=xyz_msg(Vector3, *t), rotation=quaternion_msg(*q))
            for q, t in zip(quaternions, translations)]


def pose_msgs_from_matrices(matrices):
    """Return a list of ``geometry_msgs/Pose`` from (N, 4, 4) homogeneous matrices."""
    quaternions, translations = quaternions_translations(matrices)
    return [Pose(position=xyz_msg(Point, *t), orientation=quaternion_msg(*q))
            for q, t in zip(quaternions, translations)]


def _fill_rotation_translation(rotation, translation, T):
    """
    Write a 4x4 homogeneous matrix into a Quaternion and a Point or Vector3 message.

    The rotation block is validated as ``quaternion_from_matrix`` does (it raises on a bad
    one); filling the messages a response already holds builds no new ones.
    """
    T = np.asarray(T, dtype=np.float64)
    rotation.x, rotation.y, rotation.z, rotation.w = quaternion_from_matrix(T[:3, :3]).tolist()
    translation.x, translation.y, translation.z = T[:3, 3].tolist()


def fill_transform_msg(transform, T):
    """Write a 4x4 matrix into a ``geometry_msgs/Transform``'s own messages (validated)."""
    _fill_rotation_translation(transform.rotation, transform.translation, T)
    return transform


def fill_pose_msg(pose, T):
    """Write a 4x4 matrix into a ``geometry_msgs/Pose``'s own messages (validated)."""
    _fill_rotation_translation(pose.orientation, pose.position, T)
    return pose


def pose_msg_from_matrix(T):
    """Return a ``geometry_msgs/Pose`` from a 4x4 homogeneous matrix."""
    return fill_pose_msg(Pose(), T)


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


def float64_array(values):
    """
    Return the values of a numpy array as an ``array.array('d')`` (one copy when contiguous).

    A ``float64[]`` message field takes such an array as it is, where a list is converted
    value by value.
    """
    out = array.array('d')
    out.frombytes(np.ascontiguousarray(values, dtype=np.float64).ravel().view(np.uint8))
    return out


def set_bool_sequence(msg, name, values):
    """
    Set the ``bool[]`` field ``name`` of ``msg`` to the values of a bool array or list of bools.

    The values are given as bytes (0 or 1 each), which rclpy serializes in one copy where it
    walks a list item by item; a message that checks its fields (``ROS_PYTHON_CHECK_FIELDS``)
    refuses bytes and gets the list.
    """
    if type(values) is list:
        flags, listed = bytes(values), lambda: values
    else:
        values = np.ascontiguousarray(values, dtype=bool).ravel()
        flags, listed = values.tobytes(), values.tolist
    try:
        setattr(msg, name, flags)
    except AssertionError:
        setattr(msg, name, listed())


#: numpy formats of the PointField datatypes a coordinate may have (without byte order).
_CLOUD_FORMATS = {PointField.FLOAT32: 'f4', PointField.FLOAT64: 'f8'}
_DATATYPE_NAMES = {getattr(PointField, name): name for name in (
    'INT8', 'UINT8', 'INT16', 'UINT16', 'INT32', 'UINT32', 'FLOAT32', 'FLOAT64')}


def _coordinate_fields(fields):
    """Return [(name, format, offset)] of the x, y, z PointFields; InputError 'fields'."""
    found = {}
    for field in fields:
        if field.name not in 'xyz' or len(field.name) != 1:
            continue
        if field.name in found:
            raise InputError('fields', f': field {field.name!r} appears more than once')
        if field.datatype not in _CLOUD_FORMATS:
            kind = _DATATYPE_NAMES.get(field.datatype, 'unknown')
            raise InputError('fields', f': field {field.name!r} has datatype '
                                       f'{field.datatype} ({kind}); expected FLOAT32 (7) or '
                                       'FLOAT64 (8)')
        if field.count != 1:
            raise InputError('fields', f': field {field.name!r} has count {field.count}; '
                                       'expected 1')
        found[field.name] = (field.name, _CLOUD_FORMATS[field.datatype], field.offset)
    missing = [name for name in 'xyz' if name not in found]
    if missing:
        names = ', '.join(repr(field.name) for field in fields) or 'none'
        raise InputError('fields', f': no field {", ".join(missing)} (the cloud has '
                                   f'{names}); expected x, y and z')
    return [found[name] for name in 'xyz']


def points_from_cloud(msg):
    """
    Return the (width * height, 3) float64 x, y, z of a ``sensor_msgs/PointCloud2``.

    Points are in row-major order (row by row of an organized cloud). Fields ``x``, ``y``,
    ``z`` are FLOAT32 or FLOAT64 with count 1 at any offsets inside ``point_step``; other
    fields are skipped, ``is_bigendian`` gives the byte order, each row of ``row_step`` bytes
    may end with padding, and ``len(data)`` must be exactly ``height * row_step`` (anything
    else means the sizes disagree). NaN points are returned as they are. Raises
    ``InputError`` whose ``field`` is the message field at fault: ``fields``, ``point_step``,
    ``row_step`` or ``data``.
    """
    coordinates = _coordinate_fields(msg.fields)
    width, height, point_step, row_step = msg.width, msg.height, msg.point_step, msg.row_step
    for name, fmt, offset in coordinates:
        end = offset + int(fmt[1])
        if end > point_step:
            raise InputError('point_step', f': {point_step} bytes, but field {name!r} '
                                           f'(offset {offset}) ends at byte {end}')
    if row_step < width * point_step:
        raise InputError('row_step', f': {row_step} bytes is less than width * point_step = '
                                     f'{width} * {point_step} = {width * point_step}')
    data = msg.data
    if len(data) != height * row_step:
        raise InputError('data', f': {len(data)} bytes; expected height * row_step = '
                                 f'{height} * {row_step} = {height * row_step}')
    count = width * height
    out = np.empty((count, 3))
    if count == 0:
        return out
    order = '>' if msg.is_bigendian else '<'
    dtype = np.dtype({'names': [c[0] for c in coordinates],
                      'formats': [order + c[1] for c in coordinates],
                      'offsets': [c[2] for c in coordinates], 'itemsize': point_step})
    cloud = np.ndarray((height, width), dtype=dtype, buffer=data, strides=(row_step, point_step))
    grid = out.reshape(height, width, 3)  # a view: one copy per coordinate, no other
    for column, name in enumerate('xyz'):
        grid[:, :, column] = cloud[name]
    return out
