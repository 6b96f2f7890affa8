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
Sample grids, settings and assertions shared by the core rotation tests.

The hypothesis strategies are in test/strategies/values.py (shared with the node tests and the
fuzzer). The samples are built with scipy (the independent oracle), never with pose_tools, so a
bug in pose_tools cannot hide in its own test data.
"""

import itertools
import math
import warnings

from hypothesis import settings
import numpy as np
from scipy.spatial.transform import Rotation
from strategies.tolerances import EXACT
from strategies.values import DIRECTIONS, TINY_ANGLES

# Bounded, deterministic property tests: no example database in the source tree, same
# examples on every run (CI must not flake), no per-example deadline.
SETTINGS = settings(max_examples=40, deadline=None, database=None, derandomize=True)
FEW = settings(SETTINGS, max_examples=15)

TAIT_BRYAN = ('xyz', 'xzy', 'yxz', 'yzx', 'zxy', 'zyx')
PROPER_EULER = ('xyx', 'xzx', 'yxy', 'yzy', 'zxz', 'zyz')
AXIS_SEQUENCES = TAIT_BRYAN + PROPER_EULER

# (spelling, the equivalent scipy spelling): 12 lowercase, 12 uppercase, 12 's', 12 'r'.
SPELLINGS = ([(seq, seq) for seq in AXIS_SEQUENCES]
             + [(seq.upper(), seq.upper()) for seq in AXIS_SEQUENCES]
             + [('s' + seq, seq) for seq in AXIS_SEQUENCES]
             + [('r' + seq, seq.upper()) for seq in AXIS_SEQUENCES])
SPELLING_IDS = [spelling for spelling, _ in SPELLINGS]


def is_tait_bryan(scipy_seq):
    """Return True for a Tait-Bryan sequence (three different axes)."""
    return scipy_seq[0].lower() != scipy_seq[2].lower()


def singular_middle_angles(scipy_seq):
    """Return the middle angles at which the sequence is in gimbal lock."""
    return (math.pi / 2, -math.pi / 2) if is_tait_bryan(scipy_seq) else (0.0, math.pi)


RNG_SEED = 20260514


def rng():
    """Return a fresh seeded generator (never the global numpy state)."""
    return np.random.default_rng(RNG_SEED)


# Rotations chosen to break formulas: half turns about axes and diagonals (where
# sign-of-difference matrix-to-quaternion formulas lose a component), tiny angles.
HALF_TURN_ROTVECS = math.pi * DIRECTIONS
TINY_ROTVECS = np.concatenate([angle * DIRECTIONS for angle in TINY_ANGLES])
NEAR_HALF_TURN_ROTVECS = np.concatenate(
    [(math.pi - eps) * DIRECTIONS for eps in (1e-12, 1e-8, 1e-6)])

# Euler triples over -pi..pi in pi/2 steps (transforms3d's grid): full of gimbal locks.
_QUARTERS = np.arange(-2, 3) * (math.pi / 2)
EULER_GRID = np.array(list(itertools.product(_QUARTERS, repeat=3)))

RANDOM_QUATERNIONS = rng().normal(size=(300, 4))


def sample_rotations():
    """Return a scipy Rotation holding random and adversarial rotations."""
    return Rotation.concatenate([
        Rotation.identity(),
        Rotation.from_quat(RANDOM_QUATERNIONS),
        Rotation.from_rotvec(HALF_TURN_ROTVECS),
        Rotation.from_rotvec(NEAR_HALF_TURN_ROTVECS),
        Rotation.from_rotvec(TINY_ROTVECS),
        Rotation.from_euler('xyz', EULER_GRID),
        Rotation.from_euler('zyz', EULER_GRID),
    ])


def sample_matrices():
    """Return (N, 3, 3) matrices of sample_rotations()."""
    return sample_rotations().as_matrix()


def scipy_euler(R, scipy_seq):
    """Return scipy's Euler angles, without its gimbal-lock warning."""
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', UserWarning)
        return Rotation.from_matrix(R).as_euler(scipy_seq)


# ------------------------------------------------------------------ assertions

def assert_quat_equal(q1, q2, atol=EXACT):
    """Assert that quaternions (x, y, z, w) are equal up to sign, row by row."""
    q1 = np.atleast_2d(np.asarray(q1, dtype=float))
    q2 = np.atleast_2d(np.asarray(q2, dtype=float))
    assert q1.shape == q2.shape, (q1.shape, q2.shape)
    error = np.minimum(np.abs(q1 - q2).max(axis=1), np.abs(q1 + q2).max(axis=1))
    worst = int(np.argmax(error))
    assert error[worst] <= atol, (
        f'quaternion {worst} differs by {error[worst]:.3g} (up to sign): '
        f'{q1[worst]} vs {q2[worst]}')


def assert_so3(R, atol=EXACT):
    """Assert that R (or each item of a batch) is a rotation matrix."""
    R = np.asarray(R, dtype=float).reshape(-1, 3, 3)
    gram = np.matmul(np.swapaxes(R, 1, 2), R)
    np.testing.assert_allclose(gram, np.broadcast_to(np.eye(3), gram.shape), rtol=0,
                               atol=atol)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, rtol=0, atol=atol)


def assert_matrix_equal(R1, R2, atol=EXACT):
    """Assert element-wise equality of matrices within an absolute tolerance."""
    np.testing.assert_allclose(np.asarray(R1, dtype=float), np.asarray(R2, dtype=float),
                               rtol=0, atol=atol)


def assert_input_unchanged_and_not_aliased(func, args):
    """Assert that func(*args) leaves its array arguments as they were and shares no memory."""
    copies = [arg.copy() if isinstance(arg, np.ndarray) else arg for arg in args]
    result = func(*args)
    for arg, copy in zip(args, copies):
        if isinstance(arg, np.ndarray):
            np.testing.assert_array_equal(arg, copy)
    outputs = result if isinstance(result, tuple) else (result,)
    for out in outputs:
        for arg in args:
            if isinstance(out, np.ndarray) and isinstance(arg, np.ndarray):
                assert not np.shares_memory(out, arg)


def wrapped_difference(a, b):
    """Return a - b wrapped to (-pi, pi]."""
    d = np.mod(np.asarray(a) - np.asarray(b) + math.pi, 2 * math.pi) - math.pi
    return np.where(d == -math.pi, math.pi, d)
