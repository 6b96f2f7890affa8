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
A message serialized once and rewritten in place: publishing without per-field conversion.

rclpy converts a Python message field by field on every ``publish``: about 40 us for a
7-pose ``PoseArray`` or a 7-transform ``TFMessage`` here. A message whose strings and sizes do
not change between publications has the same CDR bytes except for its stamps and its pose
doubles, so ``SerializedMessage`` serializes it once (with marker values that locate those
fields), then overwrites them with ``struct.pack_into`` and publishes the bytes, which
rclpy hands to the middleware as they are. Subscribers decode exactly the message that
would have been published field by field: the bytes equal ``serialize_message``'s but for
alignment padding, which Fast CDR leaves uninitialized (tested on fuzzed messages). Measured
here: 3-6 us a publish against 8-14 (PoseStamped), 19-37 (7-pose PoseArray) and 32-63 us
(7-transform TFMessage) field by field. dh_pose_publisher's read-only parameter
``serialize_outputs`` (default true) turns it off: the messages are then filled and
published as they are.
"""

import re
import struct

from rclpy.serialization import serialize_message

_STAMP = struct.Struct('<iI')    # builtin_interfaces/Time: int32 sec, uint32 nanosec
_SEVEN = struct.Struct('<7d')    # Pose / Transform: x, y, z then qx, qy, qz, qw
_CDR_LITTLE_ENDIAN = b'\x00\x01'  # encapsulation kind of the 4-byte CDR header
_DOUBLE_BASE = 0x0123456789000000
_SEC_BASE, _NANOSEC_BASE = 0x2345_0000, 0x3456_0000
_SEVEN_BITS = struct.Struct('<7Q')
# Every marker at once, by the bytes all markers share (little-endian): a double's top five
# bytes (the fourth only carries upwards) and each stamp field's top two. The lookahead tries
# every offset, so overlapping occurrences count too, as repeated ``bytes.find`` would see them.
_POSE_MARKERS = re.compile(rb'(?=((?:...[\x89-\xff]\x67\x45\x23\x01){7}))', re.DOTALL)
_STAMP_MARKERS = re.compile(rb'(?=(..[\x45-\xff]\x23..[\x56-\xff]\x34))', re.DOTALL)


def _marker_double(index):
    """Return a float unlikely to occur by chance in a message (a tiny, odd-mantissa value)."""
    return struct.unpack('<d', struct.pack('<Q', _DOUBLE_BASE + 2 * index + 1))[0]


def _marker_stamp(index):
    return _SEC_BASE + index, _NANOSEC_BASE + index


def _write_pose(pose, q, t):
    """Write xyzw q and translation t into a Pose or a Transform message."""
    if hasattr(pose, 'position'):
        position, orientation = pose.position, pose.orientation
    else:
        position, orientation = pose.translation, pose.rotation
    position.x, position.y, position.z = t
    orientation.x, orientation.y, orientation.z, orientation.w = q


class SerializedMessage:
    """
    The CDR bytes of a message, with its stamps and poses rewritten in place.

    ``stamps`` are the ``builtin_interfaces/Time`` objects inside ``msg`` to rewrite and
    ``poses`` its ``geometry_msgs/Pose`` or ``Transform`` objects (position or translation,
    then orientation or rotation: 7 doubles). When the layout cannot be located (or with
    ``serialize=False``) the setters write into ``msg`` itself and ``data()`` returns it.
    """

    def __init__(self, msg, stamps=(), poses=(), serialize=True):
        self._msg, self._stamps, self._poses = msg, list(stamps), list(poses)
        self.buffer = None
        if serialize:
            try:
                self._serialize()
            except ValueError:
                self.buffer = None

    def _serialize(self):
        for index, stamp in enumerate(self._stamps):
            stamp.sec, stamp.nanosec = _marker_stamp(index)
        markers = [[_marker_double(7 * index + k) for k in range(7)]
                   for index in range(len(self._poses))]
        for pose, values in zip(self._poses, markers):
            _write_pose(pose, values[3:], values[:3])
        data = serialize_message(self._msg)
        if data[:2] != _CDR_LITTLE_ENDIAN:
            raise ValueError('not little-endian CDR')
        self._stamp_offsets = _locate_all(data, _STAMP_MARKERS, _stamp_index,
                                          len(self._stamps))
        # The 7 doubles of a pose are contiguous (all 8-byte aligned, no padding).
        self._pose_offsets = _locate_all(data, _POSE_MARKERS, _pose_index, len(self._poses))
        self.buffer = bytearray(data)

    @property
    def serialized(self):
        """Whether ``data()`` returns CDR bytes (else the message object)."""
        return self.buffer is not None

    def set_stamps(self, stamp):
        """Write ``builtin_interfaces/Time`` ``stamp`` into every stamp slot."""
        sec, nanosec = stamp.sec, stamp.nanosec
        if self.buffer is None:
            for slot in self._stamps:
                slot.sec, slot.nanosec = sec, nanosec
            return
        for offset in self._stamp_offsets:
            _STAMP.pack_into(self.buffer, offset, sec, nanosec)

    def write(self, stamp, quaternions, translations):
        """Write ``stamp`` and the poses (xyzw, translation float lists); return ``data()``."""
        self.set_stamps(stamp)
        for index, (q, t) in enumerate(zip(quaternions, translations)):
            self.set_pose(index, q, t)
        return self.data()

    def set_pose(self, index, q, t):
        """Write xyzw ``q`` and translation ``t`` (floats) into pose slot ``index``."""
        if self.buffer is None:
            _write_pose(self._poses[index], q, t)
            return
        _SEVEN.pack_into(self.buffer, self._pose_offsets[index], *t, *q)

    def data(self):
        """Return what to pass to ``Publisher.publish``: the bytes, or the message."""
        return self._msg if self.buffer is None else bytes(self.buffer)


def _stamp_index(marker):
    """Return the index of the stamp marker of these 8 bytes, or -1 when they are none."""
    sec, nanosec = _STAMP.unpack(marker)
    index = sec - _SEC_BASE
    return index if index >= 0 and nanosec - _NANOSEC_BASE == index else -1


def _pose_index(marker):
    """Return the index of the pose marker of these 56 bytes, or -1 when they are none."""
    first = int.from_bytes(marker[:8], 'little') - _DOUBLE_BASE - 1
    if first < 0 or first % 14:  # also every hit 8 bytes into a run of consecutive poses
        return -1
    bits = _SEVEN_BITS.unpack(marker)
    if any(bits[k] != bits[0] + 2 * k for k in range(1, 7)):
        return -1
    return first // 14


def _locate_all(data, markers, index_of, count):
    """
    Return the offsets of the markers of indices 0 .. count - 1 in data, in one pass.

    Raise ValueError unless each of them occurs exactly once (other indices are ignored).
    """
    if not count:
        return []
    offsets = [-1] * count
    for hit in markers.finditer(data):
        index = index_of(hit.group(1))
        if 0 <= index < count:
            if offsets[index] >= 0:
                raise ValueError('marker found more than once')
            offsets[index] = hit.start()
    if -1 in offsets:
        raise ValueError('marker not found')
    return offsets
