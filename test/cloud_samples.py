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
``sensor_msgs/PointCloud2`` messages for the cloud tests, packed value by value with struct.

The packing is independent of the reader under test (which uses numpy): every field is
written at its offset with ``struct.pack_into``; padding bytes are 0xff, which read as a
float is NaN, so a reader that strays into padding gives NaN instead of the point.
"""

import struct

from sensor_msgs.msg import PointCloud2, PointField

_STRUCT = {PointField.FLOAT32: 'f', PointField.FLOAT64: 'd', PointField.UINT32: 'I',
           PointField.UINT8: 'B'}
_SIZE = {PointField.FLOAT32: 4, PointField.FLOAT64: 8, PointField.UINT32: 4,
         PointField.UINT8: 1}


def layout(datatype, extra=True, pad=0):
    """
    Return (fields, point_step) of x, y, z of ``datatype``: [(name, datatype, offset)].

    With ``extra`` an ``intensity`` (FLOAT32) comes first, then x, z, an ``rgb`` (UINT32) and
    y: coordinates at unusual offsets and out of order. ``pad`` bytes end each point.
    """
    size = _SIZE[datatype]
    if not extra:
        return [('x', datatype, 0), ('y', datatype, size), ('z', datatype, 2 * size)], \
            3 * size + pad
    fields = [('intensity', PointField.FLOAT32, 0), ('x', datatype, 4),
              ('z', datatype, 4 + size), ('rgb', PointField.UINT32, 4 + 2 * size),
              ('y', datatype, 8 + 2 * size)]
    return fields, 8 + 3 * size + pad


def cloud_msg(points, fields, point_step, height=1, row_pad=0, bigendian=False, frame_id=''):
    """Return a PointCloud2 of points (row-major, height rows) with these fields."""
    points = [tuple(float(v) for v in p) for p in points]
    width = len(points) // height if height else 0
    assert width * height == len(points)
    row_step = width * point_step + row_pad
    data = bytearray(b'\xff' * (height * row_step))
    order = '>' if bigendian else '<'
    for i, point in enumerate(points):
        row, column = divmod(i, width)
        base = row * row_step + column * point_step
        values = {'x': point[0], 'y': point[1], 'z': point[2], 'intensity': 100.0 + i,
                  'rgb': 0x00ff8040}
        for name, datatype, offset in fields:
            struct.pack_into(order + _STRUCT[datatype], data, base + offset, values[name])
    msg = PointCloud2(height=height, width=width, point_step=point_step, row_step=row_step,
                      is_bigendian=bigendian, is_dense=False)
    msg.header.frame_id = frame_id
    msg.fields = [PointField(name=name, offset=offset, datatype=datatype, count=1)
                  for name, datatype, offset in fields]
    msg.data = bytes(data)
    return msg
