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
One item gives its batch row, bit for bit, in every public rotation and transform function.

A single item (a float64 array, a list or a tuple of floats), a short batch and a longer
batch run the same formula: all must give the same bits. A bad item raises, alone, the
message the batch raises for it without the ``item K: `` prefix. Each case names the
function (looked up in its module at call time), the kinds of its arguments and which of
them are batched; the other arguments keep one fixed value.
"""

import collections
import math

import numpy as np
from pose_tools.core import rotations
from pose_tools.core import transforms
from pose_tools.core.rotations import axis_angle, euler, matrices, quaternions, representations
import pytest
from rotation_samples import rng
from scipy.spatial.transform import Rotation

N = 40
SHORT = 16  # the length of the short batches cut from the whole one
BAD_INDEX = 5
# Not one item or a batch of items: a whole chain composes into one transform, the
# sequence helpers take strings and Representations is the result type.
NOT_ITEMWISE = {'compose_transforms', 'parse_euler_sequence', 'describe_euler_sequence',
                'Representations'}


def _rotation_batches(generator):
    """Return batches of every argument kind, full of the cases the formulas branch on."""
    q = generator.normal(size=(N, 4))
    q[:4, 3] = 0.0  # half turns: the canonical sign rule for w == 0
    q[4:8] *= 1e-3  # not unit
    q[8], q[9] = [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, -2.0]  # angle 0: the z axis
    q[10] = [1e-170, 0.0, 0.0, 1.0]  # a tiny angle
    q[11] *= 1e200  # rescaled before use
    q[12] *= 1e-200
    q[13] = [0.0, 0.0, 0.0, 1e-300]  # tiny but valid
    unit = q / np.abs(q).max(axis=1, keepdims=True)
    R = Rotation.from_quat(unit).as_matrix()
    angles = generator.uniform(-4.0, 4.0, size=(N, 3))
    angles[1, 1], angles[2, 1] = math.pi / 2, 0.0  # gimbal lock (Tait-Bryan, proper Euler)
    rotvec = generator.uniform(-7.0, 7.0, size=(N, 3))
    rotvec[0], rotvec[1], rotvec[2] = [3e-5, 0.0, 0.0], [1e-170, 0.0, 0.0], [0.0, 0.0, 1e-5]
    rotvec[3] = [math.pi, 0.0, 0.0]
    axis = generator.normal(size=(N, 3))
    axis[0] = [0.0, 0.0, 5.0]
    scalar = generator.uniform(-7.0, 7.0, size=N)
    scalar[0] = 0.0
    return {
        'q': q, 'q2': generator.normal(size=(N, 4)) * 2.0, 'R': R,
        'R2': Rotation.from_quat(generator.normal(size=(N, 4))).as_matrix(),
        'R near tolerance': R * (1.0 + generator.uniform(-1e-6, 1e-6, size=(N, 1, 1))),
        'noisy R': R + 1e-3 * generator.normal(size=(N, 3, 3)),
        'angles': angles, 'rotvec': rotvec, 'axis': axis, 'vector': generator.normal(size=(N, 3)),
        'angle': scalar, 'pitch': generator.uniform(-4.0, 4.0, size=N),
        'yaw': generator.uniform(-4.0, 4.0, size=N),
    }


def _batches():
    generator = rng()
    batches = _rotation_batches(generator)
    t = generator.normal(size=(N, 3)) * [1.0, 1e3, 1e-3]
    T = np.zeros((N, 4, 4))
    T[:, :3, :3], T[:, :3, 3], T[:, 3, 3] = batches['R'], t, 1.0
    T[7, 3, 2] = 5e-7  # within the tolerance: accepted as it is
    noisy_T = T.copy()
    noisy_T[:, :3, :3] += 1e-4 * generator.normal(size=(N, 3, 3))
    batches.update({'t': t, 'T': T, 'noisy T': noisy_T,
                    'points': generator.normal(scale=10.0, size=(N, 3))})
    return batches


BATCHES = _batches()
# The value of an argument that is not batched in a case.
FIXED = {'q': [0.1, 0.7, -0.2, 0.4], 'q2': [0.3, -0.1, 0.2, -0.9],
         'R': Rotation.from_rotvec([0.3, -1.2, 2.0]).as_matrix().tolist(),
         'R2': Rotation.from_rotvec([-2.1, 0.4, 0.9]).as_matrix().tolist(),
         'vector': [0.5, -2.0, 1.5], 'axis': [0.0, 0.0, 5.0], 'angle': 0.7, 'pitch': -0.3,
         'yaw': 2.5, 't': [1.0, -2.0, 3.0], 'points': [0.5, -2.0, 1.5],
         'T': [[0.0, -1.0, 0.0, 1.0], [1.0, 0.0, 0.0, 2.0], [0.0, 0.0, 1.0, 3.0],
               [0.0, 0.0, 0.0, 1.0]]}
NAN, INF = math.nan, math.inf
REFLECTION = np.diag([1.0, 1.0, -1.0])
_BAD_QUATERNIONS = ([0.0, NAN, 0.0, 1.0], [0.0, 0.0, INF, 1.0], [0.0, 0.0, 0.0, 0.0])
_BAD_MATRICES = (REFLECTION, np.zeros((3, 3)), 1.001 * np.eye(3),
                 [[1.0, 0.0, 0.0], [0.0, NAN, 0.0], [0.0, 0.0, 1.0]])
_BAD_VECTORS = ([NAN, 0.0, 0.0], [0.0, -INF, 0.0])


def _bad_transforms():
    bottom, reflection, infinite, stretched = (np.eye(4) for _ in range(4))
    bottom[3, 0] = 0.1
    reflection[:3, :3] = REFLECTION
    infinite[1, 3] = INF
    stretched[:3, :3] *= 1.01
    return (bottom, reflection, infinite, stretched)


# Bad single items of each kind (some are valid for some functions: then the single item must
# give its batch row like any other).
BAD = {'q': _BAD_QUATERNIONS, 'q2': _BAD_QUATERNIONS, 'R': _BAD_MATRICES,
       'R2': _BAD_MATRICES, 'R near tolerance': _BAD_MATRICES, 'noisy R': _BAD_MATRICES,
       'angles': _BAD_VECTORS, 'rotvec': _BAD_VECTORS, 'vector': _BAD_VECTORS,
       'axis': _BAD_VECTORS + ([0.0, 0.0, 0.0],), 'angle': (NAN, INF), 'pitch': (NAN,),
       'yaw': (-INF,), 't': _BAD_VECTORS, 'points': _BAD_VECTORS,
       'T': _bad_transforms(), 'noisy T': _bad_transforms()}

Case = collections.namedtuple('Case', 'module name kinds batched kwargs last_bit')


def case(module, name, kinds, batched=None, last_bit=False, **kwargs):
    """
    Return the pytest parameter of module.name(*kinds, **kwargs), batched in some kinds.

    last_bit: the batch rows may differ from single items in the last bit (documented).
    """
    batched = tuple(range(len(kinds))) if batched is None else batched
    label = ','.join(kind if index in batched else f'fixed {kind}'
                     for index, kind in enumerate(kinds))
    options = ''.join(f',{key}={value}' for key, value in kwargs.items())
    return pytest.param(Case(module, name, kinds, batched, kwargs, last_bit),
                        id=f'{name}({label}{options})')


def cases(module, names, kinds, **kwargs):
    """Return the cases of each of the space-separated function names, batched in every kind."""
    return [case(module, name, kinds, **kwargs) for name in names.split()]


def pairs(module, names, kinds, **kwargs):
    """Return the cases of two-argument functions: both batched, the first, the second."""
    return [case(module, name, kinds, batched, **kwargs)
            for name in names.split() for batched in ((0, 1), (0,), (1,))]


CASES = [
    *cases(matrices, 'matrix_about_x matrix_about_y matrix_about_z', ['angle']),
    *cases(matrices, 'is_rotation_matrix check_rotation_matrix', ['R']),
    case(matrices, 'is_rotation_matrix', ['R near tolerance']),
    case(matrices, 'check_rotation_matrix', ['R near tolerance'], tolerance=1e-5),
    case(matrices, 'nearest_rotation_matrix', ['noisy R']),
    *pairs(matrices, 'matrix_angular_distance', ['R', 'R2']),
    *pairs(quaternions, 'quaternion_multiply quaternion_angular_distance', ['q', 'q2']),
    *cases(quaternions, 'quaternion_conjugate quaternion_norm quaternion_inverse '
           'quaternion_normalize quaternion_canonical matrix_from_quaternion '
           'quaternion_wxyz_from_xyzw quaternion_xyzw_from_wxyz', ['q']),
    case(quaternions, 'rotate_vectors', ['q', 'vector']),
    case(quaternions, 'rotate_vectors', ['q', 'vector'], batched=(0,)),
    # One quaternion and N vectors is a matrix product: its rows may differ from one-by-one
    # calls in the last bit (rotate_vectors says so).
    case(quaternions, 'rotate_vectors', ['q', 'vector'], batched=(1,), last_bit=True),
    case(quaternions, 'quaternion_from_matrix', ['R']),
    case(quaternions, 'quaternion_from_matrix', ['R near tolerance'], tolerance=1e-5),
    *cases(euler, 'matrix_from_euler quaternion_from_euler', ['angles'], seq='ZYX'),
    *cases(euler, 'matrix_from_euler quaternion_from_euler', ['angles'], seq='xzx',
           degrees=True),
    *cases(euler, 'euler_from_matrix', ['R'], seq='xyz'),
    *cases(euler, 'euler_from_matrix', ['R'], seq='rzxz', degrees=True),
    *cases(euler, 'euler_from_quaternion', ['q'], seq='XZY'),
    *cases(euler, 'euler_from_quaternion', ['q'], seq='rzyz', degrees=True),
    case(euler, 'quaternion_from_rpy', ['angle', 'pitch', 'yaw']),
    case(euler, 'quaternion_from_rpy', ['angle', 'pitch', 'yaw'], batched=(1,)),
    case(euler, 'rpy_from_quaternion', ['q']),
    *pairs(axis_angle, 'quaternion_from_axis_angle matrix_from_axis_angle', ['axis', 'angle']),
    *pairs(axis_angle, 'matrix_from_axis_angle', ['axis', 'angle'], degrees=True),
    *cases(axis_angle, 'axis_angle_from_quaternion rotation_vector_from_quaternion', ['q']),
    case(axis_angle, 'axis_angle_from_quaternion', ['q'], degrees=True),
    *cases(axis_angle, 'axis_angle_from_matrix rotation_vector_from_matrix', ['R']),
    case(axis_angle, 'axis_angle_from_matrix', ['R'], degrees=True),
    *cases(axis_angle, 'quaternion_from_rotation_vector matrix_from_rotation_vector',
           ['rotvec']),
    *pairs(transforms, 'transform_from', ['R', 't']),
    *pairs(transforms, 'transform_from_quaternion', ['q', 't']),
    case(representations, 'representations_from_matrix', ['R'], seq='xyz'),
    case(representations, 'representations_from_matrix', ['R'], seq='rzxz', degrees=True),
    case(representations, 'representations_from_quaternion', ['q'], seq='XZY'),
    case(representations, 'representations_from_quaternion', ['q'], seq='zyz', degrees=True),
    *cases(transforms, 'rotation_translation_from_transform '
           'quaternion_translation_from_transform check_transform invert_transform', ['T']),
    case(transforms, 'orthonormalize_transform', ['noisy T']),
    *pairs(transforms, 'apply_transform', ['T', 'points']),
]

_PUBLIC = {name for name in rotations.__all__ + transforms.__all__
           if callable(getattr(rotations, name, None) or getattr(transforms, name))}
_MISSING = _PUBLIC - NOT_ITEMWISE - {param.values[0].name for param in CASES}
assert not _MISSING, f'public functions without a case: {sorted(_MISSING)}'


def forms(item):
    """Return one item as a float64 array, a (nested) list and a (nested) tuple of floats."""
    item = np.array(item, dtype=np.float64)
    if item.ndim == 0:
        return [item, float(item), np.float64(item)]
    nested = item.tolist()
    as_tuple = tuple(map(tuple, nested)) if item.ndim == 2 else tuple(nested)
    return [item, nested, as_tuple]


def call(test_case, values):
    """Call the case's function with the given batched values and the fixed others."""
    args = [values[index] if index in test_case.batched else FIXED[kind]
            for index, kind in enumerate(test_case.kinds)]
    return getattr(test_case.module, test_case.name)(*args, **test_case.kwargs)


def outcome(test_case, values):
    """Return (result, None) or (None, the ValueError raised)."""
    try:
        return call(test_case, values), None
    except ValueError as err:
        return None, err


def assert_row(single, whole, index, inputs, last_bit=False):
    """Assert that the single result is row index of the batch result, bit for bit."""
    mine = single if isinstance(single, tuple) else (single,)
    rows = whole if isinstance(whole, tuple) else (whole,)
    assert len(mine) == len(rows)
    for part, batch_part in zip(mine, rows):
        got, expected = np.asarray(part), np.asarray(batch_part[index])
        assert (got.dtype, got.shape) == (expected.dtype, expected.shape)
        if last_bit:
            np.testing.assert_allclose(got, expected, rtol=0.0,
                                       atol=4.0 * np.spacing(np.abs(expected).max()))
        else:
            assert got.tobytes() == expected.tobytes(), f'item {index}: {got!r} != {expected!r}'
        if isinstance(part, np.ndarray):
            assert part.flags.writeable
            for value in inputs:
                assert not np.shares_memory(part, value)


@pytest.mark.parametrize('test_case', CASES)
def test_single_item_equals_its_batch_row(test_case):
    batches = {index: BATCHES[test_case.kinds[index]] for index in test_case.batched}
    whole = call(test_case, batches)
    arrays = list(batches.values())
    for index in range(N):
        for form in range(3):
            values = {key: forms(batch[index])[form] for key, batch in batches.items()}
            assert_row(call(test_case, values), whole, index, arrays, test_case.last_bit)
    # Short batches give the rows of the whole one.
    for start, stop in ((0, 2), (N - SHORT, N)):
        part = call(test_case, {key: batch[start:stop] for key, batch in batches.items()})
        for offset in range(stop - start):
            rows = tuple(p[offset] for p in part) if isinstance(part, tuple) else part[offset]
            assert_row(rows, whole, start + offset, arrays)
    # A bad item raises alone what the batch raises for it, without the item prefix.
    for key in batches:
        for bad in BAD[test_case.kinds[key]]:
            spoiled = dict(batches)
            spoiled[key] = batches[key].copy()
            spoiled[key][BAD_INDEX] = bad
            result, batch_error = outcome(test_case, spoiled)
            for form in forms(bad):
                values = {other: form if other == key else batches[other][BAD_INDEX]
                          for other in batches}
                single, single_error = outcome(test_case, values)
                if batch_error is None:
                    assert single_error is None, single_error
                    assert_row(single, result, BAD_INDEX, arrays, test_case.last_bit)
                    continue
                prefix = f'item {BAD_INDEX}: '
                assert str(batch_error).startswith(prefix), batch_error
                assert single_error is not None, f'{bad!r} accepted alone: {single!r}'
                assert type(single_error) is type(batch_error)
                assert str(single_error) == str(batch_error)[len(prefix):]
