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
One behaviour for tiny, huge, zero and non-finite quaternions in every core entry point.

A quaternion whose squared norm could under- or overflow is rescaled by an exact power of
two, so it is its rotation wherever it enters: ``matrix_from_quaternion``,
``transform_from_quaternion``, the camera pose and a DH base or tool transform all give the
same bits. Only zero and non-finite quaternions are refused, naming the field.
"""

import math

import numpy as np
from pose_tools import core
import pytest

QUATERNIONS = [
    (0.0, 0.0, 0.0, 1e-170), (0.0, 0.0, 0.0, 1e-13), (0.0, 0.0, 0.0, 5e-324),
    (0.0, 0.0, 0.0, 1e200), (1e-300, -2e-300, 3e-300, 4e-300), (1e250, -2e250, 3e250, 4e250),
    (0.1, -0.2, 0.3, 0.9), (0.0, 0.0, -1e-300, 0.0),
]
TRANSLATION = [0.5, -1.0, 2.0]


def entry_points(q):
    """Return the rotation block that each core entry point makes of quaternion q."""
    chain = core.chain_from_preset('three_link', base_transform=TRANSLATION + list(q),
                                   tool_transform=TRANSLATION + list(q))
    return {
        'matrix_from_quaternion': core.matrix_from_quaternion(q),
        'matrix_from_quaternion batch': core.matrix_from_quaternion([q, q])[1],
        'transform_from_quaternion': core.transform_from_quaternion(q, TRANSLATION)[:3, :3],
        'transform_from_quaternion batch':
            core.transform_from_quaternion([q, q], TRANSLATION)[1, :3, :3],
        'camera_pose_from_translation_quat':
            core.camera_pose_from_translation_quat(TRANSLATION, q)[:3, :3],
        'DH base_transform': chain.base_transform[:3, :3],
        'DH tool_transform': chain.tool_transform[:3, :3],
    }


@pytest.mark.parametrize('q', QUATERNIONS)
def test_every_entry_point_gives_the_same_bits(q):
    blocks = entry_points(q)
    reference = blocks.pop('matrix_from_quaternion')
    for name, block in blocks.items():
        assert block.tobytes() == reference.tobytes(), name
    unit = np.array(q) / max(abs(c) for c in q)
    unit /= np.linalg.norm(unit)
    np.testing.assert_allclose(reference, core.matrix_from_quaternion(unit), atol=4e-16)


@pytest.mark.parametrize('q, problem', [
    ((0.0, 0.0, 0.0, 0.0), 'zero'),
    ((0.0, math.nan, 0.0, 1.0), 'not finite'),
    ((0.0, 0.0, math.inf, 1.0), 'not finite'),
])
def test_zero_and_non_finite_quaternions_are_refused_naming_the_field(q, problem):
    calls = {
        'q_xyzw': lambda: core.matrix_from_quaternion(q),
        'q_xyzw ': lambda: core.transform_from_quaternion(q, TRANSLATION),
        'base_transform': lambda: core.chain_from_preset(
            'three_link', base_transform=TRANSLATION + list(q)),
        'tool_transform': lambda: core.chain_from_preset(
            'three_link', tool_transform=TRANSLATION + list(q)),
    }
    for field, call in calls.items():
        with pytest.raises(core.InputError, match=problem) as info:
            call()
        assert info.value.field == field.strip()
    with pytest.raises(core.InputError, match=problem) as info:
        core.camera_pose_from_translation_quat(TRANSLATION, q)
    assert info.value.field == 'q_xyzw'
