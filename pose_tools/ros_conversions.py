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

The one place where the nodes turn the core's arrays into message fields and back. Adapters
read and write message fields by name (quaternions as ``x, y, z, w``) through the messages'
public constructors and setters, build new messages and never modify the messages they are
given; ``fill_*`` write a service response's fields.
"""

import array

from geometry_msgs.msg import Point, Pose, Quaternion, Transform, Vector3
import numpy as np

from pose_tools.core import (camera_from_camera_info_fields, InputError,
                             matrix_from_quaternion, MAX_LENGTH, quaternion_from_matrix,
                             transform_from, transform_from_quaternion)
from sensor_msgs.msg import PointField


def quaternions_from_msgs(msgs):
    """Return the (N, 4) xyzw array of ``geometry_msgs/Quaternion`` messages."""
    return np.array([(m.x, m.y, m.z, m.w) for m in msgs], dtype=np.float64).reshape(-1, 4)


def _groups(values, size):
    """Return the rows of (N, size) values as lists of Python floats."""
    return np.asarray(values, dtype=np.float64).reshape(-1, size).tolist()


def msgs_from_quaternions(q_xyzw):
    """Return ``geometry_msgs/Quaternion``s of (N, 4) xyzw values."""
    return _msgs(Quaternion, 'xyzw', q_xyzw)


def vectors_from_msgs(msgs):
    """Return an (N, 3) array from a sequence of ``Vector3`` or ``Point`` messages."""
    return np.array([(m.x, m.y, m.z) for m in msgs], dtype=np.float64).reshape(-1, 3)


def vector3_msgs_from_array(values):
    """Return a list of ``geometry_msgs/Vector3`` from an (N, 3) array."""
    return _msgs(Vector3, 'xyz', values)


def point_msgs_from_array(values):
    """Return a list of ``geometry_msgs/Point`` from an (N, 3) array."""
    return _msgs(Point, 'xyz', values)


def _msgs(msg_type, fields, values):
    """Return msg_type messages whose one-letter fields are the rows of (N, len(fields)) values."""
    msgs = []
    for row in _groups(values, len(fields)):
        msg = msg_type()   # then the setters: faster than the keyword constructor
        for field, value in zip(fields, row):
            setattr(msg, field, value)
        msgs.append(msg)
    return msgs


def rotations_translations_from_transform_msgs(msgs):
    """Return the (N, 4) xyzw rotations and (N, 3) translations of ``Transform`` messages."""
    rotations = np.array([(m.rotation.x, m.rotation.y, m.rotation.z, m.rotation.w)
                          for m in msgs], dtype=np.float64).reshape(-1, 4)
    translations = np.array([(m.translation.x, m.translation.y, m.translation.z)
                             for m in msgs], dtype=np.float64).reshape(-1, 3)
    return rotations, translations


def matrix_from_pose_msg(msg):
    """
    Return the 4x4 homogeneous matrix of a ``geometry_msgs/Pose`` (the frame's pose).

    The orientation quaternion is normalized; a zero or non-finite one raises ``ValueError``.
    """
    p = msg.position
    o = msg.orientation
    return transform_from(matrix_from_quaternion([o.x, o.y, o.z, o.w]), [p.x, p.y, p.z])


def matrices_from_pose_msgs(msgs, field):
    """
    Return the (N, 4, 4) transforms of ``geometry_msgs/Pose`` messages, in one batched call.

    Positions must be finite and within ``MAX_LENGTH``; quaternions are normalized as
    everywhere (a zero or non-finite one refused). ``InputError`` names the first bad
    message's part: ``field[k].position`` or ``field[k].orientation``.
    """
    positions = vectors_from_msgs([m.position for m in msgs])
    quaternions = quaternions_from_msgs([m.orientation for m in msgs])
    bad = np.flatnonzero(~(np.abs(positions) <= MAX_LENGTH).all(axis=1))
    if bad.size:
        raise InputError(f'{field}[{bad[0]}].position', f': {tuple(positions[bad[0]].tolist())} '
                         f'is not finite or beyond +-{MAX_LENGTH:g} m')
    try:
        return transform_from_quaternion(quaternions, positions)
    except InputError as err:  # the first bad item (one item: no index)
        part = 'orientation' if err.field == 'q_xyzw' else 'position'
        raise InputError(f'{field}[{err.index or 0}].{part}', f': {err.field}{err.problem}') \
            from None


def quaternions_translations(matrices):
    """Return (xyzw lists, translation lists) of (N, 4, 4) transforms, one batched call."""
    batch = np.asarray(matrices, dtype=np.float64).reshape(-1, 4, 4)
    # quaternion_from_matrix validates the rotation blocks (and raises on a bad one).
    quaternions = np.asarray(quaternion_from_matrix(batch[:, :3, :3])).reshape(-1, 4)
    return quaternions.tolist(), batch[:, :3, 3].tolist()


def transform_msgs_from_matrices(matrices):
    """Return a list of ``geometry_msgs/Transform`` from (N, 4, 4) homogeneous matrices."""
    quaternions, translations = quaternions_translations(matrices)
    return [Transform(translation=t, rotation=q) for q, t in zip(
        msgs_from_quaternions(quaternions), vector3_msgs_from_array(translations))]


def pose_msgs_from_matrices(matrices):
    """Return a list of ``geometry_msgs/Pose`` from (N, 4, 4) homogeneous matrices."""
    quaternions, translations = quaternions_translations(matrices)
    return [Pose(position=p, orientation=q) for q, p in zip(
        msgs_from_quaternions(quaternions), point_msgs_from_array(translations))]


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
    Return the values of a numpy array, row-major, as an ``array.array('d')``.

    A ``float64[]`` message field takes such an array as it is, where a list is converted
    value by value.
    """
    out = array.array('d')
    out.frombytes(np.asarray(values, dtype=np.float64).tobytes())
    return out


def set_bool_sequence(msg, name, values):
    """
    Set the ``bool[]`` field ``name`` of ``msg`` to the values of a bool array or list of bools.

    The one shortcut past the messages' public API here: the values are given as bytes (0 or
    1 each), which rclpy serializes in one copy where it walks a list item by item (the
    message decodes to, and serializes as, the one the list builds; tested). It matters to
    large answers: a project_points cloud of 100,000 points took 31 ms a round trip with
    bytes against 34 ms with lists (CPU 12.6 against 14.2 ms a call in the node). A message
    that checks its fields (``ROS_PYTHON_CHECK_FIELDS=1``) refuses bytes and gets the list.
    """
    values = np.ascontiguousarray(values, dtype=bool).ravel()
    try:
        setattr(msg, name, values.tobytes())
    except AssertionError:
        setattr(msg, name, values.tolist())


def fill_representations(response, result):
    """Write the core's ``Representations`` of a batch into a ``ConvertRotation`` response."""
    response.matrices = float64_array(result.matrices)
    response.quaternions = msgs_from_quaternions(result.q_xyzw)
    response.euler_angles = float64_array(result.euler_angles)
    response.euler_angles_alternative = float64_array(result.euler_alternative)
    set_bool_sequence(response, 'gimbal_lock', result.gimbal_lock)
    response.axes = vector3_msgs_from_array(result.axes)
    response.angles = float64_array(result.angles)
    response.rotation_vectors = vector3_msgs_from_array(result.rotation_vectors)


def fill_projection(response, uv, depth, in_front, in_image):
    """Write ``PointProjection.project``'s (N, 2) uv, depth and flags into a response."""
    uv = np.asarray(uv, dtype=np.float64).reshape(-1, 2)
    response.u = float64_array(uv[:, 0])
    response.v = float64_array(uv[:, 1])
    response.depth = float64_array(depth)
    set_bool_sequence(response, 'in_front', in_front)
    set_bool_sequence(response, 'in_image', in_image)


def fill_backprojection(response, points, converged):
    """Write ``PixelBackprojection.backproject``'s (N, 3) points and flags into a response."""
    response.points = point_msgs_from_array(points)
    set_bool_sequence(response, 'converged', converged)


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
