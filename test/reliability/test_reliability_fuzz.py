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
Reliability: hypothesis-generated requests from this process against the real node processes.

Every service gets random fields, NaN and inf, empty, bulk (1000s of items) and wrong-length
arrays, unknown strings and random CameraInfo and pose overrides; one test per service sends
10^5-element requests. Every answer must be a correct result (a cheap invariant holds) or
``success=false`` with a message; the node must never crash, hang (call timeout) or log a
Traceback, and it must answer a valid request correctly afterwards. The joint_states topic and
the parameter services are fuzzed the same way.

Examples are derandomized (the same requests in every run) and not shrunk: a crashed node
cannot answer the shrinking attempts, and the generated request is reported as it was. Each
test prints a ``reliability: ...`` count line, also under ``pytest -q``.
"""

import collections
import math
import os
import re
import time

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Pose, PoseStamped, Quaternion, Transform, Vector3
from hypothesis import example, given, HealthCheck, Phase, settings
from hypothesis import strategies as st
import numpy as np
from pose_tools import core
from pose_tools.ros_conversions import camera_from_camera_info
from pose_tools_interfaces.srv import (BackprojectPixels, ComposeTransforms,
                                       ComputeForwardKinematics, ComputeInverseKinematics,
                                       ConvertRotation, GetCameraModel, ProjectPoints)
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from ros_harness import (NodeProcess, params_file, pose_matrix, report, running, Subscription,
                         transform_matrix, UR5E)
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import CameraInfo, JointState, RegionOfInterest

CALL_TIMEOUT = 30.0
HUGE = 100_000
#: Requests of rotations and transforms at rotation_converter's default max_items (20,000):
#: rclpy needs microseconds per nested message to read them.
ROTATION_HUGE = 20_000
# A custom chain with two prismatic joints (which can overflow to inf), a base and a tool
# transform; given by parameters instead of a preset.
SLIDER = ['slide1', 'turn2', 'slide3']
SLIDER_TABLE = {
    'dh_convention': 'standard', 'joint_names': SLIDER,
    'joint_types': ['prismatic', 'revolute', 'prismatic'],
    'a': [0.1, 0.3, 0.0], 'alpha': [0.0, 0.0, 0.0], 'd': [0.2, 0.0, 0.05],
    'theta': [0.0, 0.5, 0.0], 'base_transform': [0.1, -0.2, 0.3, 0.0, 0.0, 0.3826834323650898,
                                                 0.9238795325112867],
    'tool_transform': [0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0],
    'lower_limits': [-1.0, -3.0, 0.0], 'upper_limits': [1.0, 3.0, 0.5]}
# config/camera.yaml
NODE_CAMERA = core.camera_from_intrinsics(525.0, 525.0, 319.5, 239.5, 640, 480)
SPECIAL = (0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, -1e-300, 5e-324, 1e300, -1e300,
           1.7976931348623157e308, -1.7976931348623157e308, math.nan, math.inf, -math.inf)
FUZZ_SETTINGS = {'deadline': None, 'derandomize': True, 'database': None,
                 'phases': (Phase.explicit, Phase.generate), 'print_blob': False,
                 'suppress_health_check': list(HealthCheck)}


def slider_yaml():
    lines = ['/**:', '  ros__parameters:', "    robot_model: ''"]
    for key, value in SLIDER_TABLE.items():
        lines.append(f'    {key}: {value!r}'.replace("'", '"') if isinstance(value, list)
                     else f'    {key}: {value}')
    return '\n'.join(lines) + '\n'


SERVICES = {
    'convert_rotation': ('rotation_converter', ConvertRotation),
    'compose_transforms': ('rotation_converter', ComposeTransforms),
    'compute_fk': ('ur5e', ComputeForwardKinematics),
    'compute_ik': ('ur5e', ComputeInverseKinematics),
    'project_points': ('camera', ProjectPoints),
    'backproject_pixels': ('camera', BackprojectPixels),
    'get_camera_model': ('camera', GetCameraModel),
}


@pytest.fixture(scope='module')
def ros(domain_id, tmp_path_factory):
    params = tmp_path_factory.mktemp('fuzz') / 'slider.yaml'
    params.write_text(slider_yaml())
    nodes = {
        'rotation_converter': NodeProcess('rotation_converter', domain_id),
        'ur5e': NodeProcess('dh_pose_publisher', domain_id, ros_args=params_file('ur5e.yaml')),
        'slider': NodeProcess('dh_pose_publisher', domain_id, ros_args=[
            '--params-file', str(params)]),
        'camera': NodeProcess('camera_projector', domain_id,
                              ros_args=params_file('camera.yaml')),
    }
    services = [(srv_type, nodes[key].name(service))
                for service, (key, srv_type) in SERVICES.items()]
    services.append((ComputeForwardKinematics, nodes['slider'].name('compute_fk')))
    services.append((ComputeInverseKinematics, nodes['slider'].name('compute_ik')))
    with running(domain_id, nodes, services, 'reliability_fuzz_client') as ros:
        yield ros


class Fuzz:
    """Send requests to one service of one node; count answers and check node health."""

    def __init__(self, ros, service, key=None, srv_type=None):
        default_key, default_type = SERVICES.get(service, (None, None))
        self.key = key or default_key
        self.srv_type = srv_type or default_type
        self.node = ros.nodes[self.key]
        self.client = ros.client
        self.service = service
        self.requests = 0
        self.rejected = 0
        self.failures = 0
        self.reasons = collections.Counter()

    def alive(self):
        self.node.assert_alive(f' ({self.key}) during {self.service} fuzzing')

    def call(self, request, timeout=CALL_TIMEOUT):
        """Return the answer to request; fail on a dead node, a hang or an empty rejection."""
        self.alive()
        try:
            response = self.client.call(self.srv_type, self.node.name(self.service), request,
                                        timeout=timeout)
        except TimeoutError:
            self.alive()
            raise AssertionError(f'{self.service} hung: no answer within {timeout} s') from None
        self.requests += 1
        if hasattr(response, 'success') and not response.success:
            self.rejected += 1
            assert response.message.strip(), 'success=false without a message'
            self.reasons[re.sub(r'[-+\d.e]+|\(.*', '#', response.message)[:60]] += 1
        return response

    def healthy(self):
        """Fail if the node died or logged a Traceback."""
        self.alive()
        self.node.assert_clean_log()

    def report(self, capsys, what=None):
        lines = [f'fuzzed {self.requests} {what or "requests"} to {self.service} ({self.key}), '
                 f'{self.rejected} answered success=false, {self.failures} failures']
        if os.environ.get('RELIABILITY_DEBUG'):
            lines += [f'    {count:5d}  {reason}'
                      for reason, count in self.reasons.most_common(12)]
        report(capsys, '\n'.join(lines))


def run(fuzz, capsys, test, valid, what=None):
    """Run the hypothesis test, then check health and a valid request; always report."""
    try:
        try:
            test()
        except BaseException:
            fuzz.failures += 1
            raise
        fuzz.healthy()
        valid()
        fuzz.healthy()
    finally:
        fuzz.report(capsys, what)


def fuzz_service(fuzz, capsys, requests, check, valid, max_examples, examples=()):
    """Send the examples and max_examples generated requests; check every successful answer."""
    def one(req):
        res = fuzz.call(req)
        if res.success:
            check(req, res)

    test = given(requests)(one)
    for request in reversed(examples):  # the first example runs first
        test = example(request)(test)
    run(fuzz, capsys, settings(max_examples=max_examples, **FUZZ_SETTINGS)(test),
        lambda: valid(fuzz))


# -- strategies --------------------------------------------------------------------------------

def numbers(clean):
    """Return moderate floats, or (not clean) also specials, NaN, inf and any float."""
    moderate = st.floats(-10.0, 10.0)
    if clean:
        return moderate
    return st.one_of(moderate, moderate, st.sampled_from(SPECIAL), st.floats())


def bulk(seed, size, clean):
    """Return size floats from a seeded generator (a few specials when not clean)."""
    rng = np.random.default_rng(seed)
    values = rng.normal(0.0, 3.0, size)
    if not clean and size:
        picks = rng.integers(0, size, 3)
        values[picks] = rng.choice(np.array(SPECIAL), 3)
    return values.tolist()


@st.composite
def flat_values(draw, width, clean, max_items=6):
    """Return a float list of whole items of width values (wrong lengths when not clean)."""
    extra = 0 if clean else draw(st.sampled_from((0, 0, 0, 1, -1, width + 1)))
    if draw(st.integers(0, 11)) == 0:
        size = max(0, draw(st.sampled_from((1000, 3000))) * width + extra)
        return bulk(draw(st.integers(0, 2 ** 32 - 1)), size, clean)
    size = max(0, draw(st.integers(0, max_items)) * width + extra)
    return draw(st.lists(numbers(clean), min_size=size, max_size=size))


cleanliness = st.sampled_from((True, True, False))
strings = st.text(st.characters(codec='utf-8', exclude_categories=('Cs',)), max_size=12)


def mostly(valid, odd=()):
    """Return one of the valid strings 9 times in 10, else an odd one or any text."""
    other = st.sampled_from(odd) | strings if odd else strings
    return st.integers(0, 9).flatmap(lambda i: st.sampled_from(valid) if i else other)


@st.composite
def items(draw, width, clean=None):
    """Return an (N, width) array (N may be 0)."""
    clean = draw(cleanliness) if clean is None else clean
    values = draw(flat_values(width, True))
    arr = np.reshape(values, (-1, width))
    if not clean and arr.size:
        flat = arr.ravel()
        for _ in range(draw(st.integers(1, 3))):
            flat[draw(st.integers(0, flat.size - 1))] = draw(numbers(False))
    return arr


def quaternion_msgs(arr):
    return [Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]) for q in np.asarray(arr).tolist()]


def vector_msgs(arr, msg_type=Vector3):
    return [msg_type(x=v[0], y=v[1], z=v[2]) for v in np.asarray(arr).tolist()]


@st.composite
def rotation_matrices(draw):
    """Return 9 N values: rotations, noisy rotations, reflections or junk."""
    count = draw(st.sampled_from((0, 1, 2, 5, 200)))
    seed = draw(st.integers(0, 2 ** 32 - 1))
    matrices = Rotation.random(count, random_state=seed).as_matrix() if count else \
        np.zeros((0, 3, 3))
    noise = draw(st.sampled_from((0.0, 0.0, 1e-12, 1e-7, 1e-3, 1.0)))
    matrices = matrices + noise * np.random.default_rng(seed).normal(size=matrices.shape)
    if count and draw(st.integers(0, 5)) == 0:
        matrices[-1] *= -1.0  # a reflection
    values = matrices.ravel().tolist()
    if draw(st.integers(0, 5)) == 0:
        values = draw(flat_values(9, False))
    return values


SEQUENCES = ('', 'xyz', 'zyx', 'ZYX', 'XYZ', 'zyz', 'ZXZ', 'sxyz', 'rzyz', 'rxyz', 'szxz',
             'xyx', 'YZY')


@st.composite
def rotation_requests(draw):
    req = ConvertRotation.Request()
    kinds = ConvertRotation.Request
    valid = (kinds.QUATERNION, kinds.MATRIX, kinds.EULER, kinds.AXIS_ANGLE,
             kinds.ROTATION_VECTOR)
    if draw(st.integers(0, 9)):
        req.input_type = draw(st.sampled_from(valid))
    else:
        req.input_type = draw(st.sampled_from(('', 'Euler', 'matrix ', 'quat')) | strings)
    if draw(st.integers(0, 9)):
        req.euler_sequence = draw(st.sampled_from(SEQUENCES))
    else:
        req.euler_sequence = draw(st.sampled_from(('xxz', 'XyZ', 'sXYZ', 'xy')) | strings)
    req.degrees = draw(st.booleans())
    req.orthonormalize = draw(st.booleans())
    req.quaternions = quaternion_msgs(draw(items(4)))
    req.matrices = draw(rotation_matrices())
    req.euler_angles = draw(flat_values(3, draw(cleanliness)))
    axes = draw(items(3))
    req.axes = vector_msgs(axes)
    angle_count = len(axes) + draw(st.sampled_from((0, 0, 0, 0, 1, -1)))
    req.angles = draw(st.lists(numbers(draw(cleanliness)), min_size=max(0, angle_count),
                               max_size=max(0, angle_count)))
    req.rotation_vectors = vector_msgs(draw(items(3)))
    return req


def moderate(values, low=1e-6, high=1e6):
    """Tell whether every value is finite and (by magnitude) in [low, high] or zero."""
    arr = np.abs(np.asarray(values, dtype=float))
    return bool(np.isfinite(arr).all() and (arr <= high).all()
                and ((arr == 0) | (arr >= low)).all())


def scipy_sequence(sequence):
    axes, intrinsic = core.parse_euler_sequence(sequence or 'xyz')
    return axes.upper() if intrinsic else axes


def expected_rotations(req):
    """Return the rotations a request describes per scipy, or None when not cheaply known."""
    with np.errstate(all='ignore'):
        return _expected_rotations(req)


def _expected_rotations(req):
    kinds = ConvertRotation.Request
    if req.input_type == kinds.QUATERNION:
        q = np.array([[m.x, m.y, m.z, m.w] for m in req.quaternions]).reshape(-1, 4)
        norms = np.linalg.norm(q, axis=1) if q.size else np.ones(0)
        if not moderate(q) or (norms < 1e-3).any():
            return None
        return Rotation.from_quat(q).as_matrix() if len(q) else np.zeros((0, 3, 3))
    if req.input_type == kinds.MATRIX:
        m = np.reshape(req.matrices, (-1, 3, 3))
        if not moderate(m) or not len(m):
            return None
        if not req.orthonormalize:
            return m
        u, s, vt = np.linalg.svd(m)
        if (s[:, 2] < 1e-3).any() or (s[:, 1] - s[:, 2] < 1e-3).any():
            return None
        fix = np.ones((len(m), 3))
        fix[:, 2] = np.sign(np.linalg.det(u @ vt))
        return (u * fix[:, None, :]) @ vt
    if req.input_type == kinds.EULER:
        angles = np.reshape(req.euler_angles, (-1, 3))
        if not moderate(angles, high=1e4) or not len(angles):
            return None
        return Rotation.from_euler(scipy_sequence(req.euler_sequence), angles,
                                   degrees=req.degrees).as_matrix()
    if req.input_type == kinds.AXIS_ANGLE:
        axes = np.array([[v.x, v.y, v.z] for v in req.axes]).reshape(-1, 3)
        angles = np.asarray(req.angles, dtype=float)
        if not moderate(axes) or not moderate(angles, high=1e4) or not len(axes):
            return None
        if req.degrees:
            angles = np.radians(angles)
        axes = axes / np.linalg.norm(axes, axis=1)[:, None]
        return Rotation.from_rotvec(axes * angles[:, None]).as_matrix()
    if req.input_type == kinds.ROTATION_VECTOR:
        vectors = np.array([[v.x, v.y, v.z] for v in req.rotation_vectors]).reshape(-1, 3)
        if not moderate(vectors, high=1e4) or not len(vectors):
            return None
        return Rotation.from_rotvec(vectors).as_matrix()
    raise AssertionError(f'unknown input_type {req.input_type!r} was accepted')


def assert_rotations(matrices, atol=1e-9):
    """Check that (N, 3, 3) matrices are orthonormal with det +1."""
    eye = np.broadcast_to(np.eye(3), matrices.shape)
    assert np.isfinite(matrices).all()
    np.testing.assert_allclose(np.swapaxes(matrices, 1, 2) @ matrices, eye, atol=atol)
    np.testing.assert_allclose(np.linalg.det(matrices), 1.0, atol=atol)


def check_conversion(req, res):
    n = len(res.quaternions)
    assert len(res.matrices) == 9 * n
    for field, width in (('euler_angles', 3), ('euler_angles_alternative', 3),
                         ('gimbal_lock', 1), ('axes', 1), ('angles', 1),
                         ('rotation_vectors', 1)):
        assert len(getattr(res, field)) == width * n, field
    matrices = np.reshape(res.matrices, (-1, 3, 3))
    # An accepted matrix input is answered as given: within the acceptance tolerance (1e-6).
    echo = req.input_type == ConvertRotation.Request.MATRIX and not req.orthonormalize
    atol = 3e-6 if echo else 1e-9
    assert_rotations(matrices, atol)
    if not n:
        expected = expected_rotations(req)
        assert expected is None or len(expected) == 0
        return
    q = np.array([[m.x, m.y, m.z, m.w] for m in res.quaternions])
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    assert (q[:, 3] >= 0.0).all(), 'w >= 0'
    np.testing.assert_allclose(Rotation.from_quat(q).as_matrix(), matrices, atol=atol)
    sequence = scipy_sequence(req.euler_sequence)
    unit = 180.0 if req.degrees else math.pi
    # Within GIMBAL_LOCK_TOLERANCE (1e-7) of the lock the third angle is set to 0 by design.
    tolerance = np.where(res.gimbal_lock, 1e-6, 1e-8) + (atol if echo else 0.0)
    for field in ('euler_angles', 'euler_angles_alternative'):
        angles = np.reshape(getattr(res, field), (-1, 3))
        assert np.isfinite(angles).all()
        error = np.abs(Rotation.from_euler(sequence, angles, degrees=req.degrees).as_matrix()
                       - matrices).max(axis=(1, 2))
        bad = np.flatnonzero(error > tolerance)
        assert not bad.size, (field, bad[:5], error[bad[:5]])
    middle = np.reshape(res.euler_angles, (-1, 3))[:, 1]
    if sequence[0].lower() == sequence[2].lower():
        assert ((middle >= -1e-9) & (middle <= unit + 1e-9)).all(), 'proper Euler in [0, pi]'
    else:
        assert (np.abs(middle) <= unit / 2 + 1e-9).all(), 'Tait-Bryan middle in [-pi/2, pi/2]'
    axes = np.array([[v.x, v.y, v.z] for v in res.axes])
    angles = np.asarray(res.angles)
    np.testing.assert_allclose(np.linalg.norm(axes, axis=1), 1.0, atol=1e-9)
    assert ((angles >= 0.0) & (angles <= unit + 1e-9)).all()
    radians = np.radians(angles) if req.degrees else angles
    np.testing.assert_allclose(Rotation.from_rotvec(axes * radians[:, None]).as_matrix(),
                               matrices, atol=max(atol, 1e-8))
    vectors = np.array([[v.x, v.y, v.z] for v in res.rotation_vectors])
    np.testing.assert_allclose(Rotation.from_rotvec(vectors).as_matrix(), matrices,
                               atol=max(atol, 1e-8))
    expected = expected_rotations(req)
    if expected is not None:
        assert expected.shape == matrices.shape
        np.testing.assert_allclose(matrices, expected, atol=1e-6)


def valid_conversion(fuzz):
    res = fuzz.call(ConvertRotation.Request(
        input_type='euler', euler_angles=[0.3, -0.2, 0.1], euler_sequence='ZYX'))
    assert res.success, res.message
    np.testing.assert_allclose(np.reshape(res.matrices, (3, 3)),
                               Rotation.from_euler('ZYX', [0.3, -0.2, 0.1]).as_matrix(),
                               atol=1e-12)


def test_fuzz_convert_rotation(ros, capsys):
    fuzz = Fuzz(ros, 'convert_rotation')
    examples = [
        ConvertRotation.Request(input_type='matrix', matrices=[0.0] * 9, orthonormalize=True),
        ConvertRotation.Request(input_type='matrix', matrices=[1e300] * 9, orthonormalize=True),
        ConvertRotation.Request(input_type='euler', euler_angles=[1e308, -1e308, 5e-324],
                                degrees=True),
        ConvertRotation.Request(input_type='axis_angle', axes=[Vector3(x=1e-300)],
                                angles=[1.0]),
        ConvertRotation.Request(input_type='quaternion', quaternions=[
            Quaternion(x=1e300, y=1e300, z=1e300, w=1e300)]),
    ]
    fuzz_service(fuzz, capsys, rotation_requests(), check_conversion, valid_conversion, 500,
                 examples)


@st.composite
def transform_lists(draw):
    count = draw(st.sampled_from((0, 1, 2, 3, 6, 500)))
    clean = draw(cleanliness)
    rng = np.random.default_rng(draw(st.integers(0, 2 ** 32 - 1)))
    translations = rng.normal(0.0, 2.0, (count, 3))
    rotations = rng.normal(0.0, 1.0, (count, 4))
    if not clean and count:
        for arr in (translations, rotations):
            flat = arr.ravel()
            for _ in range(draw(st.integers(1, 2))):
                flat[draw(st.integers(0, flat.size - 1))] = draw(numbers(False))
    if count and draw(st.integers(0, 7)) == 0:
        rotations[draw(st.integers(0, count - 1))] = 0.0
    return [Transform(translation=Vector3(x=t[0], y=t[1], z=t[2]),
                      rotation=Quaternion(x=r[0], y=r[1], z=r[2], w=r[3]))
            for t, r in zip(translations.tolist(), rotations.tolist())]


@st.composite
def compose_requests(draw):
    transforms = draw(transform_lists())
    flags = draw(st.sampled_from(('none', 'each', 'each', 'wrong')))
    size = {'none': 0, 'each': len(transforms),
            'wrong': len(transforms) + draw(st.sampled_from((1, -1, 3)))}[flags]
    invert = draw(st.lists(st.booleans(), min_size=max(0, size), max_size=max(0, size)))
    return ComposeTransforms.Request(transforms=transforms, invert=invert,
                                     fixed_frame=draw(st.booleans()))


def assert_rigid(T, atol=1e-9):
    T = np.asarray(T)
    assert np.isfinite(T).all(), T
    np.testing.assert_array_equal(T[3], [0.0, 0.0, 0.0, 1.0])
    assert_rotations(T[None, :3, :3], atol)


def check_composition(req, res):
    T = np.reshape(res.matrix, (4, 4))
    assert_rigid(T)
    q = res.transform.rotation
    np.testing.assert_allclose(np.linalg.norm([q.x, q.y, q.z, q.w]), 1.0, atol=1e-12)
    assert q.w >= 0.0
    np.testing.assert_allclose(transform_matrix(res.transform), T, atol=1e-9,
                               rtol=1e-12)
    values = [[m.translation.x, m.translation.y, m.translation.z, m.rotation.x, m.rotation.y,
               m.rotation.z, m.rotation.w] for m in req.transforms]
    if len(req.transforms) > 20 or not moderate(values, low=0.0, high=1e3):
        return
    expected = np.eye(4)
    for index, msg in enumerate(req.transforms):
        A = transform_matrix(msg)
        if req.invert and req.invert[index]:
            A = np.linalg.inv(A)
        expected = A @ expected if req.fixed_frame else expected @ A
    np.testing.assert_allclose(T, expected, atol=1e-8)


def valid_composition(fuzz):
    a = Transform(translation=Vector3(x=1.0), rotation=Quaternion(z=1.0, w=1.0))
    res = fuzz.call(ComposeTransforms.Request(transforms=[a, a], invert=[False, True]))
    assert res.success, res.message
    np.testing.assert_allclose(np.reshape(res.matrix, (4, 4)), np.eye(4), atol=1e-12)


def test_fuzz_compose_transforms(ros, capsys):
    fuzz = Fuzz(ros, 'compose_transforms')
    examples = [
        ComposeTransforms.Request(transforms=[
            Transform(translation=Vector3(x=1.7976931348623157e308),
                      rotation=Quaternion(w=1.0))] * 2),
        ComposeTransforms.Request(transforms=[
            Transform(translation=Vector3(x=1e300),
                      rotation=Quaternion(z=1.0, w=1e-300))] * 3),
    ]
    fuzz_service(fuzz, capsys, compose_requests(), check_composition, valid_composition, 300,
                 examples)


# -- compute_fk ------------------------------------------------------------------------------

CHAINS = {'ur5e': (UR5E, core.chain_from_preset('ur5e')),
          'slider': (SLIDER, core.chain_from_parameters(SLIDER_TABLE))}


@st.composite
def fk_requests(draw, joints):
    req = ComputeForwardKinematics.Request()
    clean = draw(cleanliness)
    style = draw(st.sampled_from(('names', 'names', 'unnamed', 'random')))
    known = draw(st.permutations(joints))
    if style == 'names':
        names = list(known[:len(known) - draw(st.sampled_from((0, 0, 0, 1)))])
        names += draw(st.lists(st.sampled_from(('gripper', '', ' ', joints[0] + '_x')) | strings,
                               max_size=3))
        if draw(st.integers(0, 5)) == 0:
            names += [f'extra_{i}' for i in range(draw(st.sampled_from((100, 2000))))]
    elif style == 'unnamed':
        names = []
    else:
        names = draw(st.lists(st.sampled_from(joints) | strings, max_size=8))
    count = len(names) if names else len(joints)
    count += 0 if clean else draw(st.sampled_from((0, 0, 1, -1, 5)))
    count = max(0, count)
    if count > 50:
        positions = bulk(draw(st.integers(0, 2 ** 32 - 1)), count, clean)
    else:
        positions = draw(st.lists(numbers(clean), min_size=count, max_size=count))
    req.joint_state = JointState(name=names, position=positions)
    req.joint_state.header.stamp = draw(st.sampled_from((Time(), Time(sec=5, nanosec=7)))
                                        | st.builds(Time, sec=st.integers(-2 ** 31, 2 ** 31 - 1),
                                                    nanosec=st.integers(0, 2 ** 32 - 1)))
    req.include_link_poses = draw(st.booleans())
    req.include_jacobian = draw(st.booleans())
    return req


def check_fk(key, req, res):
    joints, chain = CHAINS[key]
    n = len(joints)
    T = np.reshape(res.matrix, (4, 4))
    scale = 1.0 + float(np.max(np.abs(T[:3, 3])))
    assert_rigid(T)
    np.testing.assert_allclose(pose_matrix(res.end_effector_pose.pose), T, atol=1e-9 * scale)
    assert list(res.joint_names) == joints
    assert len(res.out_of_limits) == n
    assert len(res.jacobian) == (6 * n if req.include_jacobian else 0)
    assert np.isfinite(res.jacobian).all()
    assert len(res.link_poses) == (n + 1 if req.include_link_poses else 0)
    stamp = req.joint_state.header.stamp
    got = res.end_effector_pose.header.stamp
    if stamp.sec == 0 and stamp.nanosec == 0:
        assert (got.sec, got.nanosec) != (0, 0), 'a zero stamp is replaced by now()'
    else:
        assert (got.sec, got.nanosec) == (stamp.sec, stamp.nanosec)
    names = list(req.joint_state.name)
    positions = list(req.joint_state.position)
    if not names:
        q = np.array(positions)
    else:
        assert all(names.count(j) >= 1 for j in joints), 'a missing joint was accepted'
        if any(names.count(j) > 1 for j in joints):
            return
        q = np.array([positions[names.index(j)] for j in joints])
    assert q.shape == (n,) and np.isfinite(q).all()
    np.testing.assert_allclose(T, core.forward_kinematics(chain, q), rtol=1e-12,
                               atol=1e-12 * scale)
    if chain.lower_limits is not None:
        limits = (q < chain.lower_limits) | (q > chain.upper_limits)
        assert list(res.out_of_limits) == limits.tolist()
    if req.include_link_poses:
        np.testing.assert_allclose(pose_matrix(res.link_poses[-1].pose), T, atol=1e-9 * scale)


def valid_fk(fuzz, key):
    joints, chain = CHAINS[key]
    q = np.linspace(-0.4, 0.3, len(joints))
    res = fuzz.call(ComputeForwardKinematics.Request(
        joint_state=JointState(name=joints, position=q.tolist())))
    assert res.success, res.message
    np.testing.assert_allclose(np.reshape(res.matrix, (4, 4)), core.forward_kinematics(chain, q),
                               atol=1e-12)


@pytest.mark.parametrize('key, examples', [('ur5e', 300), ('slider', 200)])
def test_fuzz_compute_fk(ros, capsys, key, examples):
    fuzz = Fuzz(ros, 'compute_fk', key=key, srv_type=ComputeForwardKinematics)
    joints, _ = CHAINS[key]
    overflow = ComputeForwardKinematics.Request(joint_state=JointState(
        name=joints, position=[1.7976931348623157e308] * len(joints)), include_jacobian=True)
    fuzz_service(fuzz, capsys, fk_requests(joints), lambda req, res: check_fk(key, req, res),
                 lambda fuzz: valid_fk(fuzz, key), examples, [overflow])


# -- compute_ik ------------------------------------------------------------------------------

BASE_FRAMES = {'ur5e': 'base', 'slider': 'base_link'}


@st.composite
def ik_requests(draw, key):
    """Return compute_ik requests: FK targets, random and hostile poses, seeds and options."""
    joints, chain = CHAINS[key]
    req = ComputeInverseKinematics.Request()
    if draw(st.booleans()):  # a reachable target: the pose of a configuration
        q = np.array(draw(st.lists(st.floats(-1.0, 1.0), min_size=len(joints),
                                   max_size=len(joints))))
        T = core.forward_kinematics(chain, np.clip(q, chain.lower_limits, chain.upper_limits))
        x, y, z, w = Rotation.from_matrix(T[:3, :3]).as_quat().tolist()
        req.target.pose = Pose(position=Point(x=T[0, 3], y=T[1, 3], z=T[2, 3]),
                               orientation=Quaternion(x=x, y=y, z=z, w=w))
    else:
        req.target.pose = draw(poses())
    req.target.header.frame_id = draw(mostly(('', BASE_FRAMES[key]), ('map', ' base', 'Base')))
    style = draw(st.sampled_from(('empty', 'empty', 'unnamed', 'names')))
    if style == 'unnamed':
        count = len(joints) + draw(st.sampled_from((0, 0, 0, 1, -1)))
        req.seed = JointState(position=draw(st.lists(numbers(draw(cleanliness)),
                                                     min_size=count, max_size=count)))
    elif style == 'names':
        names = list(draw(st.permutations(joints)))
        names += draw(st.lists(st.sampled_from(('gripper', '')) | strings, max_size=1))
        count = len(names) + draw(st.sampled_from((0, 0, 0, -1)))
        req.seed = JointState(name=names, position=draw(st.lists(
            numbers(draw(cleanliness)), min_size=max(count, 0), max_size=max(count, 0))))
    req.position_only = draw(st.booleans())
    req.all_solutions = draw(st.sampled_from((False, False, True)))
    clean = draw(cleanliness)
    tolerances = (0.0, 0.0, 1e-10, 1e-6, 1e-3, 1.0)
    req.tolerance = draw(st.sampled_from(tolerances if clean else tolerances + (
        -1e-9, 2.0, math.nan, math.inf, 1e-300)))
    if draw(st.integers(0, 4)) == 0:  # a long timeout: the restarts end the search
        req.timeout = draw(st.sampled_from((0.0, 1e9, math.inf)))
        req.max_restarts = draw(st.integers(0, 3))
    else:
        timeouts = (0.01, 0.05, 0.2)
        req.timeout = draw(st.sampled_from(timeouts if clean else timeouts + (
            1e-9, -1.0, math.nan, -math.inf)))
        req.max_restarts = draw(st.sampled_from((0, 1, 5, 2 ** 32 - 1)))
    return req


def check_ik(key, req, res):
    """Check a successful compute_ik answer by the core's forward kinematics."""
    joints, chain = CHAINS[key]
    assert req.target.header.frame_id in ('', BASE_FRAMES[key]), 'a wrong frame was accepted'
    tolerance = req.tolerance or 1e-10
    assert 0.0 < tolerance <= 1.0 and req.timeout >= 0.0, 'a bad option was accepted'
    states = [res.solution] + list(res.solutions)
    assert len(res.solutions) == 0 or req.all_solutions
    if req.all_solutions:
        assert len(res.solutions) >= 1
        np.testing.assert_array_equal(res.solutions[0].position, res.solution.position)
    target = pose_matrix(req.target.pose)
    for state in states:
        assert list(state.name) == joints
        assert state.header.frame_id == BASE_FRAMES[key]
        q = np.array(state.position)
        assert q.shape == (len(joints),) and np.isfinite(q).all()
        assert not chain.out_of_limits(q).any(), 'solutions are inside the limits'
        T = core.forward_kinematics(chain, q)
        position = float(np.linalg.norm(T[:3, 3] - target[:3, 3]))
        angle = Rotation.from_matrix(target[:3, :3] @ T[:3, :3].T).magnitude()
        assert position <= tolerance * (1 + 1e-6) + 1e-12, (position, tolerance)
        if not req.position_only:
            assert angle <= tolerance * (1 + 1e-6) + 1e-9, (angle, tolerance)
    assert res.position_error == pytest.approx(np.linalg.norm(core.forward_kinematics(
        chain, np.array(res.solution.position))[:3, 3] - target[:3, 3]), abs=1e-9)


def valid_ik(fuzz, key):
    joints, chain = CHAINS[key]
    q = np.linspace(-0.4, 0.3, len(joints))
    T = core.forward_kinematics(chain, q)
    x, y, z, w = Rotation.from_matrix(T[:3, :3]).as_quat().tolist()
    req = ComputeInverseKinematics.Request(timeout=5.0)
    req.target.pose = Pose(position=Point(x=T[0, 3], y=T[1, 3], z=T[2, 3]),
                           orientation=Quaternion(x=x, y=y, z=z, w=w))
    req.seed = JointState(position=(q + 0.05).tolist())
    res = fuzz.call(req)
    assert res.success, res.message
    check_ik(key, req, res)


@pytest.mark.parametrize('key, examples', [('ur5e', 200), ('slider', 120)])
def test_fuzz_compute_ik(ros, capsys, key, examples):
    fuzz = Fuzz(ros, 'compute_ik', key=key, srv_type=ComputeInverseKinematics)
    joints, _ = CHAINS[key]
    overflow = ComputeInverseKinematics.Request(seed=JointState(
        name=joints, position=[1.7976931348623157e308] * len(joints)), timeout=0.05)
    far = ComputeInverseKinematics.Request(timeout=math.inf, max_restarts=2)
    far.target.pose.position.x = 1e4
    fuzz_service(fuzz, capsys, ik_requests(key), lambda req, res: check_ik(key, req, res),
                 lambda fuzz: valid_ik(fuzz, key), examples, [overflow, far])


# -- camera_projector ------------------------------------------------------------------------

DISTORTION = {'plumb_bob': 5, 'rational_polynomial': 8, 'equidistant': 4, 'none': 0, '': 0}
uint32 = st.one_of(st.sampled_from((0, 1, 2, 3, 480, 640, 2 ** 31, 2 ** 32 - 1)),
                   st.integers(0, 2 ** 32 - 1))


@st.composite
def camera_infos(draw):
    info = CameraInfo()
    if draw(st.sampled_from((True, True, False))):
        fx, fy = draw(st.floats(50.0, 3000.0)), draw(st.floats(50.0, 3000.0))
        cx, cy = draw(st.floats(-100.0, 1500.0)), draw(st.floats(-100.0, 1500.0))
        skew = draw(st.sampled_from((0.0, 0.0, 2.5)))
        k = [fx, skew, cx, 0.0, fy, cy, 0.0, 0.0, 1.0]
        info.k = k
        info.width, info.height = draw(st.integers(1, 4000)), draw(st.integers(1, 4000))
        info.distortion_model = draw(st.sampled_from(tuple(DISTORTION)))
        size = DISTORTION[info.distortion_model]
        scale = 0.05 if info.distortion_model == 'equidistant' else 0.3
        info.d = draw(st.sampled_from(([], [0.0] * size))) if draw(st.booleans()) else \
            draw(st.lists(st.floats(-scale, scale), min_size=size, max_size=size))
        if draw(st.booleans()):
            R = Rotation.from_rotvec(draw(st.lists(st.floats(-0.2, 0.2), min_size=3,
                                                   max_size=3))).as_matrix()
            info.r = R.ravel().tolist()
        p = np.hstack([np.reshape(k, (3, 3)), np.zeros((3, 1))])
        p[0, 3] = draw(st.sampled_from((0.0, 0.0, -40.0)))
        info.p = p.ravel().tolist() if draw(st.booleans()) else [0.0] * 12
        if draw(st.integers(0, 3)) == 0:
            info.binning_x, info.binning_y = draw(st.integers(0, 3)), draw(st.integers(0, 3))
        if draw(st.integers(0, 3)) == 0:
            w, h = draw(st.integers(1, info.width)), draw(st.integers(1, info.height))
            info.roi = RegionOfInterest(x_offset=draw(st.integers(0, info.width - w)),
                                        y_offset=draw(st.integers(0, info.height - h)),
                                        width=w, height=h, do_rectify=draw(st.booleans()))
        if draw(st.integers(0, 4)) == 0:  # one bad entry somewhere
            field = draw(st.sampled_from(('k', 'r', 'p')))
            values = list(getattr(info, field))
            values[draw(st.integers(0, len(values) - 1))] = draw(numbers(False))
            setattr(info, field, values)
        return info
    info.k = draw(st.lists(numbers(False), min_size=9, max_size=9))
    info.r = draw(st.lists(numbers(False), min_size=9, max_size=9))
    info.p = draw(st.lists(numbers(False), min_size=12, max_size=12))
    info.d = draw(flat_values(1, False, max_items=14))
    info.distortion_model = draw(st.sampled_from(tuple(DISTORTION) + ('fisheye', 'PLUMB_BOB'))
                                 | strings)
    info.width, info.height, info.binning_x, info.binning_y = (draw(uint32) for _ in range(4))
    info.roi = RegionOfInterest(x_offset=draw(uint32), y_offset=draw(uint32),
                                height=draw(uint32), width=draw(uint32),
                                do_rectify=draw(st.booleans()))
    return info


@st.composite
def poses(draw):
    clean = draw(cleanliness)
    p = draw(st.lists(numbers(clean), min_size=3, max_size=3))
    q = draw(st.lists(numbers(clean), min_size=4, max_size=4))
    if draw(st.integers(0, 9)) == 0:
        q = [0.0, 0.0, 0.0, 0.0]
    return Pose(position=Point(x=p[0], y=p[1], z=p[2]),
                orientation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]))


def effective_camera(req):
    return camera_from_camera_info(req.camera_info) if req.use_camera_info else NODE_CAMERA


def effective_pose(req):
    if not req.use_camera_pose:
        return NODE_POSE
    o, p = req.camera_pose.orientation, req.camera_pose.position
    return pose_from_values([p.x, p.y, p.z, o.x, o.y, o.z, o.w])


def pose_from_values(values):
    """Return the 4x4 pose of [x, y, z, qx, qy, qz, qw] (scipy, any quaternion scale)."""
    q = np.asarray(values[3:], dtype=float)
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(q / np.max(np.abs(q))).as_matrix()
    T[:3, 3] = values[:3]
    return T


NODE_POSE = pose_from_values([2.0, 0.0, 0.5, -0.5, -0.5, 0.5, 0.5])  # config/camera.yaml


def draw_camera_overrides(draw, req):
    """Draw the rectified flag and the CameraInfo and camera pose overrides of a request."""
    req.rectified = draw(st.booleans())
    req.use_camera_info = draw(st.booleans())
    req.camera_info = draw(camera_infos())
    req.use_camera_pose = draw(st.booleans())
    req.camera_pose = draw(poses())
    return req


@st.composite
def project_requests(draw):
    req = ProjectPoints.Request()
    clean = draw(cleanliness)
    arr = draw(items(3, clean))
    if clean and len(arr) and draw(st.booleans()):
        arr[:, 2] = np.abs(arr[:, 2]) + 0.5  # mostly in front in the camera frame
    req.points = vector_msgs(arr, Point)
    req.points_frame = draw(mostly(('', 'world', 'camera'), ('World', 'map', 'camera ')))
    return draw_camera_overrides(draw, req)


def check_projection(req, res):
    n = len(req.points)
    for field in ('u', 'v', 'depth', 'in_front', 'in_image'):
        assert len(getattr(res, field)) == n, field
    camera = effective_camera(req)
    u, v, depth = (np.asarray(getattr(res, f), dtype=float) for f in ('u', 'v', 'depth'))
    front, inside = np.asarray(res.in_front, bool), np.asarray(res.in_image, bool)
    np.testing.assert_array_equal(front, depth > 0.0)
    assert np.isnan(u[~front]).all() and np.isnan(v[~front]).all(), 'behind: u = v = NaN'
    with np.errstate(invalid='ignore'):
        within = (u >= 0) & (u < camera.width) & (v >= 0) & (v < camera.height)
    np.testing.assert_array_equal(inside, front & within)
    points = np.array([[p.x, p.y, p.z] for p in req.points]).reshape(-1, 3)
    if (req.points_frame or 'world') == 'world':
        pose = effective_pose(req)
        with np.errstate(invalid='ignore', over='ignore'):  # huge fuzzed values: not moderate
            points = (points - pose[:3, 3]) @ pose[:3, :3]  # camera frame
    if not moderate(points, low=0.0, high=1e4):
        return
    if req.rectified:
        points = points @ camera.R.T
        h = points @ camera.P[:, :3].T + camera.P[:, 3]
    elif not camera.has_distortion:
        h = points @ camera.K.T
    else:
        h = None
    np.testing.assert_allclose(depth, points[:, 2], rtol=1e-9, atol=1e-9)
    ok = front & (depth > 1e-3)
    assert not np.isnan(u[ok]).any() and not np.isnan(v[ok]).any(), 'in front: u, v not NaN'
    if h is not None:
        np.testing.assert_allclose(u[ok], h[ok, 0] / h[ok, 2], rtol=1e-9, atol=1e-6)
        np.testing.assert_allclose(v[ok], h[ok, 1] / h[ok, 2], rtol=1e-9, atol=1e-6)


def valid_projection(fuzz):
    res = fuzz.call(ProjectPoints.Request(points=[Point(x=1.0, y=0.0, z=0.5)]))
    assert res.success, res.message
    np.testing.assert_allclose([res.u[0], res.v[0], res.depth[0]], [319.5, 239.5, 1.0],
                               atol=1e-12)


def test_fuzz_project_points(ros, capsys):
    fuzz = Fuzz(ros, 'project_points')
    examples = [
        ProjectPoints.Request(points=[Point(x=1e300, y=-1e300, z=1e-300)],
                              points_frame='camera'),
        ProjectPoints.Request(points=[Point(x=1.7976931348623157e308, z=1.0)],
                              use_camera_pose=True, camera_pose=Pose(
                                  position=Point(x=-1.7976931348623157e308),
                                  orientation=Quaternion(w=1.0))),
    ]
    fuzz_service(fuzz, capsys, project_requests(), check_projection, valid_projection, 400,
                 examples)


@st.composite
def backproject_requests(draw):
    req = BackprojectPixels.Request()
    clean = draw(cleanliness)
    pixels = draw(items(2, clean))
    if clean and len(pixels):
        pixels = np.abs(pixels) * 60.0
    req.u = pixels[:, 0].tolist()
    req.v = pixels[:, 1].tolist()
    if not clean and draw(st.booleans()):
        req.v = list(req.v)[:-1] if draw(st.booleans()) else list(req.v) + [1.0]
    depth = draw(st.sampled_from(('none', 'each', 'each', 'wrong')))
    count = {'none': 0, 'each': len(req.u), 'wrong': len(req.u) + 1}[depth]
    values = np.abs(draw(st.lists(numbers(clean), min_size=count, max_size=count)))
    if not clean and count:
        values[-1] = draw(numbers(False))
    elif count:
        values = values + 0.1
    req.depth = [float(x) for x in values]
    req.depth_type = draw(mostly(('', 'z', 'range'), ('Z', 'disparity')))
    req.output_frame = draw(mostly(('', 'camera', 'world'), ('map', 'World')))
    return draw_camera_overrides(draw, req)


def check_backprojection(req, res):
    n = len(req.u)
    assert len(res.points) == n and len(res.converged) == n
    points = np.array([[p.x, p.y, p.z] for p in res.points]).reshape(-1, 3)
    converged = np.asarray(res.converged, bool)
    assert np.isnan(points[~converged]).all(), 'not converged: the point is NaN'
    inputs = list(req.u) + list(req.v) + list(req.depth)
    if not moderate(inputs, high=1e4):
        return
    good = points[converged]
    assert np.isfinite(good).all()
    world = req.output_frame == 'world'
    camera = effective_camera(req)
    if world:
        pose = effective_pose(req)
        local = (good - (pose[:3, 3] if len(req.depth) else 0.0)) @ pose[:3, :3]
    else:
        local = good
    if not req.depth:
        np.testing.assert_allclose(np.linalg.norm(good, axis=1), 1.0, atol=1e-9)
    elif not req.rectified:
        depth = np.asarray(req.depth)[converged]
        scale = 1.0 + float(np.max(np.abs(good), initial=0.0))
        if req.depth_type == 'range':
            np.testing.assert_allclose(np.linalg.norm(local, axis=1), depth, rtol=1e-9,
                                       atol=1e-9 * scale)
        else:
            np.testing.assert_allclose(local[:, 2], depth, rtol=1e-9, atol=1e-9 * scale)
    if not req.rectified and not camera.has_distortion and len(local):
        h = local @ camera.K.T
        pixels = np.column_stack([req.u, req.v])[converged]
        np.testing.assert_allclose(h[:, :2] / h[:, 2:], pixels, rtol=1e-9, atol=1e-6)


def valid_backprojection(fuzz):
    res = fuzz.call(BackprojectPixels.Request(u=[319.5], v=[239.5], depth=[2.0]))
    assert res.success, res.message
    p = res.points[0]
    np.testing.assert_allclose([p.x, p.y, p.z], [0.0, 0.0, 2.0], atol=1e-12)


def test_fuzz_backproject_pixels(ros, capsys):
    fuzz = Fuzz(ros, 'backproject_pixels')
    examples = [
        BackprojectPixels.Request(u=[1e300], v=[-1e300], depth=[1e300], depth_type='range',
                                  output_frame='world'),
        BackprojectPixels.Request(u=[5e-324], v=[0.0], depth=[5e-324]),
    ]
    fuzz_service(fuzz, capsys, backproject_requests(), check_backprojection,
                 valid_backprojection, 400, examples)


@st.composite
def camera_model_requests(draw):
    req = GetCameraModel.Request()
    clean = draw(cleanliness)
    pitch = st.floats(0.0, 0.02) if clean else numbers(False)
    req.pixel_pitch_x, req.pixel_pitch_y = draw(pitch), draw(pitch)
    req.use_camera_info = draw(st.booleans())
    req.camera_info = draw(camera_infos())
    return req


def check_camera_model(req, res):
    camera = effective_camera(req)
    np.testing.assert_allclose(res.k, camera.K.ravel(), rtol=1e-15)
    assert (res.width, res.height) == (camera.width, camera.height)
    assert res.distortion_model == camera.distortion_model
    np.testing.assert_array_equal(res.d, camera.D)
    for name in ('fov_x', 'fov_y', 'ifov_x', 'ifov_y', 'ifov_x_approximate',
                 'ifov_y_approximate'):
        value = getattr(res, name)
        assert math.isfinite(value) and 0.0 <= value <= math.pi, (name, value)
    np.testing.assert_allclose(res.ifov_x_approximate, res.fov_x / camera.width, rtol=1e-12)
    for value, f, pitch in ((res.focal_length_mm_x, camera.fx, req.pixel_pitch_x),
                            (res.focal_length_mm_y, camera.fy, req.pixel_pitch_y)):
        np.testing.assert_allclose(value, f * pitch if pitch > 0 else 0.0, rtol=1e-12)
    W = np.reshape(res.world_to_camera, (4, 4))
    assert_rigid(W)
    np.testing.assert_allclose(W, np.linalg.inv(NODE_POSE), atol=1e-12)


def valid_camera_model(fuzz):
    res = fuzz.call(GetCameraModel.Request())
    assert res.success, res.message
    np.testing.assert_allclose(res.k, NODE_CAMERA.K.ravel())
    assert (res.width, res.height) == (640, 480)


def test_fuzz_get_camera_model(ros, capsys):
    fuzz = Fuzz(ros, 'get_camera_model')
    examples = [
        GetCameraModel.Request(use_camera_info=True, camera_info=CameraInfo(
            k=[1e300, 0.0, 0.0, 0.0, 5e-324, 0.0, 0.0, 0.0, 1.0], width=2 ** 32 - 1,
            height=1)),
        GetCameraModel.Request(pixel_pitch_x=1e300, pixel_pitch_y=5e-324),
    ]
    fuzz_service(fuzz, capsys, camera_model_requests(), check_camera_model, valid_camera_model,
                 300, examples)


# -- 10^5-element requests -----------------------------------------------------------------------

def huge_cases():
    """Yield (service, node key, request, expect success, check) with 10^5-element arrays."""
    rng = np.random.default_rng(2026)
    quats = rng.normal(size=(ROTATION_HUGE, 4))
    zero_last = quats.copy()
    zero_last[-1] = 0.0
    yield ('convert_rotation', 'rotation_converter',
           ConvertRotation.Request(input_type='quaternion', quaternions=quaternion_msgs(quats)),
           True, check_conversion)
    yield ('convert_rotation', 'rotation_converter',
           ConvertRotation.Request(input_type='quaternion',
                                   quaternions=quaternion_msgs(zero_last)), False, None)
    yield ('convert_rotation', 'rotation_converter',
           ConvertRotation.Request(input_type='euler',
                                   euler_angles=rng.uniform(-4, 4, 3 * ROTATION_HUGE).tolist()),
           True, check_conversion)
    yield ('convert_rotation', 'rotation_converter',
           ConvertRotation.Request(input_type='matrix', matrices=[0.0] * (9 * ROTATION_HUGE + 1)),
           False, None)
    yield ('convert_rotation', 'rotation_converter',
           ConvertRotation.Request(input_type='axis_angle',
                                   axes=vector_msgs(rng.normal(size=(ROTATION_HUGE, 3))),
                                   angles=[1.0] * (ROTATION_HUGE - 1)), False, None)
    transforms = [Transform(translation=Vector3(x=t[0], y=t[1], z=t[2]),
                            rotation=Quaternion(x=r[0], y=r[1], z=r[2], w=r[3]))
                  for t, r in zip(rng.normal(0, 1e-3, (ROTATION_HUGE, 3)).tolist(),
                                  rng.normal(size=(ROTATION_HUGE, 4)).tolist())]
    yield ('compose_transforms', 'rotation_converter',
           ComposeTransforms.Request(transforms=transforms), True, check_composition)
    yield ('compose_transforms', 'rotation_converter',
           ComposeTransforms.Request(transforms=transforms, invert=[True] * (ROTATION_HUGE - 1)),
           False, None)
    names = UR5E + [f'unknown_{i}' for i in range(HUGE - len(UR5E))]   # max_items names
    yield ('compute_fk', 'ur5e', ComputeForwardKinematics.Request(joint_state=JointState(
        name=names, position=rng.uniform(-3, 3, len(names)).tolist()), include_jacobian=True),
        True, lambda req, res: check_fk('ur5e', req, res))
    yield ('compute_fk', 'ur5e', ComputeForwardKinematics.Request(joint_state=JointState(
        position=[0.1] * HUGE)), False, None)
    yield ('compute_ik', 'ur5e', ComputeInverseKinematics.Request(seed=JointState(
        name=names, position=[0.1] * len(names))), False, None)   # unknown names refused
    points = rng.uniform(-1, 1, (HUGE, 3)) + [0.0, 0.0, 1.0]
    yield ('project_points', 'camera',
           ProjectPoints.Request(points=vector_msgs(points, Point), points_frame='camera'),
           True, check_projection)
    info = CameraInfo(k=[500.0, 0.0, 320.0, 0.0, 500.0, 240.0, 0.0, 0.0, 1.0], width=640,
                      height=480, distortion_model='plumb_bob', d=[-0.2, 0.05, 0.001, 0.0, 0.0])
    yield ('project_points', 'camera',
           ProjectPoints.Request(points=vector_msgs(points, Point), use_camera_info=True,
                                 camera_info=info), True, check_projection)
    u, v = rng.uniform(0, 640, HUGE).tolist(), rng.uniform(0, 480, HUGE).tolist()
    yield ('backproject_pixels', 'camera',
           BackprojectPixels.Request(u=u, v=v, depth=[1.5] * HUGE, use_camera_info=True,
                                     camera_info=info), True, check_backprojection)
    yield ('backproject_pixels', 'camera', BackprojectPixels.Request(u=u, v=v[:-1]), False,
           None)
    yield ('get_camera_model', 'camera', GetCameraModel.Request(
        use_camera_info=True, camera_info=CameraInfo(k=info.k, width=640, height=480,
                                                     distortion_model='plumb_bob',
                                                     d=[0.0] * HUGE)), False, None)


def test_huge_requests(ros, capsys):
    counts = {}
    fuzz = None
    failures = 0
    try:
        for service, key, req, succeed, check in huge_cases():
            _, srv_type = SERVICES[service]
            fuzz = Fuzz(ros, service, key=key, srv_type=srv_type)
            try:
                res = fuzz.call(req, timeout=120.0)
                assert res.success == succeed, (service, res.message[:500])
                if succeed:
                    check(req, res)
            except BaseException:
                failures += 1
                raise
            counts[service] = counts.get(service, 0) + 1
            fuzz.healthy()
        valid_conversion(Fuzz(ros, 'convert_rotation'))
        valid_fk(Fuzz(ros, 'compute_fk'), 'ur5e')
        valid_ik(Fuzz(ros, 'compute_ik'), 'ur5e')
        valid_projection(Fuzz(ros, 'project_points'))
    finally:
        report(capsys, f'sent {sum(counts.values())} requests with {HUGE} elements '
                       f'({", ".join(f"{n} to {s}" for s, n in counts.items())}), '
                       f'{failures} failures')


# -- the joint_states topic ----------------------------------------------------------------------

@st.composite
def joint_state_msgs(draw):
    names = draw(st.lists(st.sampled_from(SLIDER * 3 + ['gripper', '']) | strings, max_size=6))
    if draw(st.booleans()):
        names = list(SLIDER) + names[:1]
    count = len(names) + draw(st.sampled_from((0, 0, 0, 1, -1)))
    positions = draw(st.lists(numbers(draw(cleanliness)), min_size=max(0, count),
                              max_size=max(0, count)))
    return JointState(name=names, position=positions)


def test_fuzz_joint_states_topic(ros, capsys):
    node = ros.nodes['slider']
    client = ros.client
    fuzz = Fuzz(ros, 'joint_states', key='slider', srv_type=ComputeForwardKinematics)
    poses_seen = Subscription(client, PoseStamped, node.name('end_effector_pose'))
    publisher = client.node.create_publisher(JointState, node.name('joint_states'), 100)
    assert client.spin_until(lambda: publisher.get_subscription_count() > 0, 20.0)
    biggest = 1.7976931348623157e308
    sent = []

    @settings(max_examples=400, **FUZZ_SETTINGS)
    @given(joint_state_msgs())
    @example(JointState(name=SLIDER, position=[biggest, 0.0, biggest]))
    @example(JointState(name=SLIDER, position=[-biggest, 1e300, -biggest]))
    def one(msg):
        fuzz.alive()
        publisher.publish(msg)
        sent.append(msg)
        fuzz.requests += 1
        client.executor.spin_once(timeout_sec=0.0)

    def valid():
        q = [0.25, -0.7, 0.125]
        final = JointState(name=SLIDER, position=q)
        final.header.stamp = Time(sec=4242, nanosec=1)

        def arrived():
            return any(m.header.stamp.sec == 4242 for m in poses_seen.messages)

        publisher.publish(final)
        assert client.spin_until(arrived, 20.0), (
            'no pose for the final joint state; node alive: '
            f'{node.process.poll() is None}\n{node.log()[-3000:]}')
        last = [m for m in poses_seen.messages if m.header.stamp.sec == 4242][-1]
        np.testing.assert_allclose(pose_matrix(last.pose),
                                   core.forward_kinematics(CHAINS['slider'][1], q), atol=1e-12)
        valid_fk(fuzz_fk, 'slider')

    fuzz_fk = Fuzz(ros, 'compute_fk', key='slider', srv_type=ComputeForwardKinematics)
    try:
        run(fuzz, capsys, one, valid, what='joint_states messages')
    finally:
        client.node.destroy_publisher(publisher)


# -- run-time parameter updates ------------------------------------------------------------------

PARAMETER_NODES = {
    'rotation_converter': ('rotation_converter', ['default_euler_sequence']),
    'slider': ('dh_pose_publisher', ['robot_model', 'dh_convention', 'joint_names',
                                     'joint_types', 'a', 'alpha', 'd', 'theta',
                                     'base_transform', 'tool_transform', 'lower_limits',
                                     'upper_limits', 'base_frame', 'end_effector_frame',
                                     'link_frame_prefix', 'publish_link_poses',
                                     'publish_markers', 'publish_tf', 'markers_max_rate',
                                     'stale_timeout', 'ik_timeout', 'ik_max_timeout',
                                     'ik_max_restarts', 'ik_tolerance']),
    'camera': ('camera_projector', ['fx', 'fy', 'cx', 'cy', 'skew', 'width', 'height',
                                    'distortion_model', 'distortion_coefficients',
                                    'camera_pose', 'camera_frame', 'world_frame', 'publish_tf']),
}
_FIELD = {ParameterType.PARAMETER_BOOL: 'bool_value',
          ParameterType.PARAMETER_INTEGER: 'integer_value',
          ParameterType.PARAMETER_DOUBLE: 'double_value',
          ParameterType.PARAMETER_STRING: 'string_value',
          ParameterType.PARAMETER_BOOL_ARRAY: 'bool_array_value',
          ParameterType.PARAMETER_INTEGER_ARRAY: 'integer_array_value',
          ParameterType.PARAMETER_DOUBLE_ARRAY: 'double_array_value',
          ParameterType.PARAMETER_STRING_ARRAY: 'string_array_value'}
int64 = st.one_of(st.sampled_from((0, 1, -1, 3, 640, 2 ** 63 - 1, -2 ** 63)),
                  st.integers(-2 ** 63, 2 ** 63 - 1))
words = st.sampled_from(('', 'xyz', 'ZYX', 'rzyz', 'standard', 'modified', 'revolute',
                         'prismatic', 'fixed', 'plumb_bob', 'equidistant', 'none', 'ur5e'))


@st.composite
def parameter_values(draw, current):
    """Return a ParameterValue: the current type (often plausible) or any other type."""
    if current is not None and current.type != ParameterType.PARAMETER_NOT_SET and \
            draw(st.sampled_from((True, True, True, False))):
        kind = current.type
    else:
        kind = draw(st.sampled_from(tuple(_FIELD) + (ParameterType.PARAMETER_NOT_SET,)))
    value = ParameterValue(type=kind)
    if kind == ParameterType.PARAMETER_NOT_SET:
        return value
    clean = draw(cleanliness)
    base = list(getattr(current, _FIELD[kind])) if current is not None and \
        kind == current.type and kind in (ParameterType.PARAMETER_DOUBLE_ARRAY,
                                          ParameterType.PARAMETER_STRING_ARRAY) else None
    size = (len(base) if base is not None and draw(st.booleans()) else
            draw(st.integers(0, 8)))
    single = {'bool_value': st.booleans(), 'integer_value': int64,
              'double_value': numbers(clean) | st.floats(0.0, 1000.0),
              'string_value': words | strings}
    arrays = {'bool_array_value': st.booleans(), 'integer_array_value': int64,
              'double_array_value': numbers(clean), 'string_array_value': words | strings}
    field = _FIELD[kind]
    if field in single:
        setattr(value, field, draw(single[field]))
    else:
        setattr(value, field, draw(st.lists(arrays[field], min_size=size, max_size=size)))
    return value


def parameter_state(client, node, executable, names):
    res = client.call(GetParameters, node.name(f'{executable}/get_parameters'),
                      GetParameters.Request(names=names))
    return dict(zip(names, res.values))


def same_value(a, b):
    return a.type == b.type and repr(getattr(a, _FIELD.get(a.type, 'type'))) == \
        repr(getattr(b, _FIELD.get(b.type, 'type')))


def as_sent(value):
    """
    Return a ParameterValue as the node receives it: strings cut at their first NUL.

    rcl strings end at NUL, so the client's SetParameters request already carries 'ab' for
    'ab', NUL, 'c' (the node never sees the rest, and reads back 'ab').
    """
    out = ParameterValue()
    for name in value.get_fields_and_field_types():
        setattr(out, name, getattr(value, name))
    out.string_value = value.string_value.split('\x00', 1)[0]
    out.string_array_value = [v.split('\x00', 1)[0] for v in value.string_array_value]
    return out


@pytest.mark.parametrize('key', list(PARAMETER_NODES))
def test_fuzz_parameter_updates(ros, capsys, key):
    """Run last: accepted updates change the node, the check below accounts for that."""
    executable, names = PARAMETER_NODES[key]
    node, client = ros.nodes[key], ros.client
    fuzz = Fuzz(ros, f'{executable}/set_parameters', key=key, srv_type=SetParameters)
    changed = []

    @settings(max_examples=120, **FUZZ_SETTINGS)
    @given(st.data())
    def one(data):
        name = data.draw(st.sampled_from(names + ['not_declared', 'use_sim_time']))
        before = parameter_state(client, node, executable, names)
        value = data.draw(parameter_values(before.get(name)))
        res = fuzz.call(SetParameters.Request(parameters=[Parameter(name=name, value=value)]))
        assert len(res.results) == 1
        after = parameter_state(client, node, executable, names)
        if res.results[0].successful:
            changed.append(name)
            if name in after and value.type != ParameterType.PARAMETER_NOT_SET:
                assert same_value(after[name], as_sent(value)), (name, value, after[name])
        else:
            fuzz.rejected += 1
            assert res.results[0].reason.strip(), 'a rejection without a reason'
            for other in names:
                assert same_value(before[other], after[other]), (other, 'changed on reject')

    def valid():
        state = parameter_state(client, node, executable, names)
        if key == 'rotation_converter':
            valid_conversion(Fuzz(ros, 'convert_rotation'))
        elif key == 'camera':
            info = CameraInfo(k=[500.0, 0.0, 320.0, 0.0, 500.0, 240.0, 0.0, 0.0, 1.0],
                              width=640, height=480)
            res = Fuzz(ros, 'project_points').call(ProjectPoints.Request(
                points=[Point(x=0.0, y=0.0, z=2.0)], points_frame='camera',
                use_camera_info=True, camera_info=info))
            assert res.success, res.message
            np.testing.assert_allclose([res.u[0], res.v[0]], [320.0, 240.0], atol=1e-12)
            # The accepted parameters are the ones in use.
            model = Fuzz(ros, 'get_camera_model').call(GetCameraModel.Request())
            assert model.success, model.message
            value = {name: getattr(state[name], _FIELD[state[name].type]) for name in names}
            np.testing.assert_allclose(model.k, [value['fx'], value['skew'], value['cx'], 0.0,
                                                 value['fy'], value['cy'], 0.0, 0.0, 1.0])
            assert (model.width, model.height) == (value['width'], value['height'])
            np.testing.assert_allclose(np.reshape(model.world_to_camera, (4, 4)), np.linalg.inv(
                pose_from_values(list(value['camera_pose']))), rtol=1e-9, atol=1e-9)
        else:
            table = {name: getattr(state[name], _FIELD[state[name].type])
                     for name in SLIDER_TABLE}
            table = {k: (v if isinstance(v, str) else list(v)) for k, v in table.items()}
            chain = core.chain_from_parameters(table)
            q = np.full(chain.n_joints, 0.1)
            res = Fuzz(ros, 'compute_fk', key='slider', srv_type=ComputeForwardKinematics).call(
                ComputeForwardKinematics.Request(joint_state=JointState(position=q.tolist())))
            assert res.success, res.message
            np.testing.assert_allclose(np.reshape(res.matrix, (4, 4)),
                                       core.forward_kinematics(chain, q), atol=1e-12)
            # compute_ik with the fuzzed table and compute_ik parameters: the pose of q, from
            # q, within an explicit tolerance and timeout, is met at once (inside the limits).
            request = ComputeInverseKinematics.Request(
                seed=JointState(position=q.tolist()), tolerance=1e-9, timeout=2.0,
                max_restarts=1)
            request.target.pose = res.end_effector_pose.pose
            begin = time.monotonic()
            ik = Fuzz(ros, 'compute_ik', key='slider', srv_type=ComputeInverseKinematics).call(
                request)
            assert time.monotonic() - begin < 2.0 + 10.0
            if not chain.out_of_limits(q).any():
                assert ik.success and ik.position_error <= 1e-9, ik.message

    try:
        run(fuzz, capsys, one, valid, what='parameter updates')
    finally:
        report(capsys, f'{len(changed)} updates to {key} accepted '
                       f'({", ".join(sorted(set(changed))) or "none"})')
