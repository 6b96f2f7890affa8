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
Tests of ``ros_conversions.points_from_cloud`` (PointCloud2 -> (N, 3)) and ``float64_array``.

Clouds are packed value by value with struct (cloud_samples), not with the reader's numpy.
"""

import array
import math

from cloud_samples import cloud_msg, layout
import numpy as np
from pose_tools.core import InputError
from pose_tools.ros_conversions import float64_array, points_from_cloud
import pytest
from sensor_msgs.msg import PointField

F32, F64 = PointField.FLOAT32, PointField.FLOAT64
POINTS = np.random.default_rng(3).uniform(-5.0, 5.0, (12, 3))


@pytest.mark.parametrize('datatype', [F32, F64])
@pytest.mark.parametrize('bigendian', [False, True])
@pytest.mark.parametrize('extra, pad, row_pad, height', [
    (False, 0, 0, 1), (True, 0, 0, 1), (True, 3, 0, 1), (False, 5, 7, 3), (True, 4, 13, 4),
    (True, 0, 0, 12)])
def test_reads_every_layout_exactly(datatype, bigendian, extra, pad, row_pad, height):
    fields, step = layout(datatype, extra, pad)
    msg = cloud_msg(POINTS, fields, step, height, row_pad, bigendian)
    got = points_from_cloud(msg)
    expected = POINTS.astype(np.float32).astype(np.float64) if datatype == F32 else POINTS
    assert got.dtype == np.float64 and got.shape == (12, 3)
    assert np.array_equal(got, expected)  # exact: FLOAT64 bit for bit, FLOAT32 widened


def test_mixed_precision_and_nan_points_are_kept():
    fields = [('x', F64, 0), ('y', F32, 8), ('z', F64, 12)]
    points = [[1.0, 2.0, 3.0], [math.nan, math.nan, math.nan], [0.5, math.nan, 1.0]]
    got = points_from_cloud(cloud_msg(points, fields, 20, bigendian=True))
    assert np.array_equal(got, np.array(points), equal_nan=True)


def test_empty_cloud_is_an_empty_array():
    fields, step = layout(F32)
    assert points_from_cloud(cloud_msg([], fields, step)).shape == (0, 3)


def test_reader_does_not_modify_the_message():
    fields, step = layout(F64, True, 2)
    msg = cloud_msg(POINTS, fields, step, 2, 3)
    before = bytes(msg.data)
    points_from_cloud(msg)[:] = 0.0
    assert bytes(msg.data) == before
    assert np.array_equal(points_from_cloud(msg), POINTS)


def _bad(change):
    fields, step = layout(F32)
    msg = cloud_msg(POINTS[:4], fields, step, 2)
    change(msg)
    return msg


def _set(name, value):
    return lambda msg: setattr(msg, name, value)


def _field(index, **values):
    def change(msg):
        for name, value in values.items():
            setattr(msg.fields[index], name, value)
    return change


@pytest.mark.parametrize('change, field, needle', [
    (lambda msg: msg.fields.pop(4), 'fields', r"no field y \(the cloud has 'intensity', 'x', "
                                              r"'z', 'rgb'\)"),
    (_set('fields', []), 'fields', 'no field x, y, z .*none'),
    (_field(1, datatype=PointField.UINT8), 'fields', r"'x' has datatype 2 \(UINT8\); expected "
                                                     r'FLOAT32 \(7\) or FLOAT64 \(8\)'),
    (_field(2, datatype=42), 'fields', r"'z' has datatype 42 \(unknown\)"),
    (_field(4, count=3), 'fields', "'y' has count 3; expected 1"),
    (_field(4, count=0), 'fields', "'y' has count 0"),
    (_field(0, name='x'), 'fields', "'x' appears more than once"),
    (_set('point_step', 19), 'point_step', "19 bytes, but field 'y' .*offset 16.* ends at "
                                           'byte 20'),
    (_field(1, offset=18), 'point_step', "field 'x' .*offset 18.* ends at byte 22"),
    (_set('row_step', 39), 'row_step', r'39 bytes is less than width \* point_step = '
                                       r'2 \* 20 = 40'),
    (_set('data', b'\0' * 79), 'data', r'79 bytes; expected height \* row_step = 2 \* 40 '
                                       '= 80'),
    (_set('data', b'\0' * 81), 'data', '81 bytes; expected'),
    (_set('height', 3), 'data', r'80 bytes; expected height \* row_step = 3 \* 40'),
])
def test_inconsistent_clouds_are_refused_naming_the_field(change, field, needle):
    with pytest.raises(InputError, match=needle) as caught:
        points_from_cloud(_bad(change))
    assert caught.value.field == field


def test_float64_array():
    values = np.arange(12.0).reshape(3, 4)
    got = float64_array(values[:, 1])  # a strided column
    assert isinstance(got, array.array) and got.typecode == 'd'
    assert got.tolist() == [1.0, 5.0, 9.0]
    assert float64_array(np.array([True, False])).tolist() == [1.0, 0.0]
    assert float64_array(np.empty(0)).tolist() == []


def test_random_headers_are_read_or_refused_never_crash():
    # Random sizes, offsets and datatypes around the consistent ones: every cloud is either
    # read into (width * height, 3) or refused with an InputError naming a cloud field.
    rng = np.random.default_rng(8)
    outcomes = {'read': 0, 'refused': 0}
    for _ in range(500):
        width, height = (int(v) for v in rng.integers(0, 4, 2))
        step = int(rng.integers(0, 40))
        fields = [PointField(name=name, offset=int(rng.integers(0, 16)), count=1,
                             datatype=int(rng.choice([F32, F32, F64, PointField.INT16])))
                  for name in rng.permutation(['x', 'y', 'z', 'rgb'])[:int(rng.integers(3, 5))]]
        row_step = width * step + int(rng.choice([0, 0, 3, -1]))
        size = max(0, height * row_step + int(rng.choice([0, 0, 0, 0, -1, 1])))
        msg = cloud_msg([], [], 0)
        msg.width, msg.height, msg.point_step = width, height, step
        msg.row_step, msg.fields = max(0, row_step), fields
        msg.data = bytes(rng.integers(0, 256, size, dtype=np.uint8))
        msg.is_bigendian = bool(rng.integers(0, 2))
        try:
            points = points_from_cloud(msg)
        except InputError as err:
            assert err.field in ('fields', 'point_step', 'row_step', 'data')
            outcomes['refused'] += 1
        else:
            assert points.shape == (width * height, 3)
            outcomes['read'] += 1
    assert outcomes['read'] > 20 and outcomes['refused'] > 100, outcomes
