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
What a node's answer to a fuzzed request must satisfy: ``check(setup, request, response)``.

A successful answer is checked by round trips (a rotation's every representation reads back
to its matrix, an IK solution's forward kinematics meets the target), against scipy and the
core's forward kinematics where the inputs are moderate, and for finite outputs. A rejection
must carry a message of 1 to 1,000 characters that names the request field it refuses (or, for
compute_ik, the search that failed). Each check raises AssertionError; test/reliability and
``make fuzz`` (bench/fuzz.py) call the same checks.
"""

import math
import re

import numpy as np
from pose_tools import core
from pose_tools.ros_conversions import camera_from_camera_info
from pose_tools_interfaces.srv import (BackprojectPixels, CalibrateHandEye, ComposeTransforms,
                                       ComputeForwardKinematics, ComputeInverseKinematics,
                                       ConvertRotation, GetCameraModel, ProjectPoints)
from ros_harness import pose_matrix, transform_matrix
from scipy.spatial.transform import Rotation
from strategies import tolerances as tol

MAX_MESSAGE = 1000  # characters of a rejection message
#: rclpy's own reasons (a type other than the declared one, an undeclared parameter), which
#: do not name the parameter; every reason of the nodes' own checks does.
RCLPY_REASONS = re.compile(r"^Wrong parameter type, expected '|^Invalid access to undeclared "
                           r'parameter|^Static parameter cannot be undeclared')


class Setup:
    """The configuration of the node under test that the checks compare with."""

    def __init__(self, joints=(), chain=None, base_frame='', camera=None, camera_pose=None):
        self.joints, self.chain, self.base_frame = list(joints), chain, base_frame
        self.camera, self.camera_pose = camera, camera_pose


def camera_setup(model):
    """Return (camera, T_world_camera) of a node from its GetCameraModel answer."""
    k = model.k
    camera = core.camera_from_intrinsics(k[0], k[4], k[2], k[5], model.width, model.height,
                                         skew=k[1], distortion_model=model.distortion_model,
                                         d=list(model.d))
    return camera, np.linalg.inv(np.reshape(model.world_to_camera, (4, 4)))


def pose_from_values(values):
    """Return the 4x4 pose of [x, y, z, qx, qy, qz, qw] (scipy, any quaternion scale)."""
    q = np.asarray(values[3:], dtype=float)
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(q / np.max(np.abs(q))).as_matrix()
    T[:3, 3] = values[:3]
    return T


def moderate(values, low=1e-6, high=1e6):
    """Tell whether every value is finite and (by magnitude) in [low, high] or zero."""
    arr = np.abs(np.asarray(values, dtype=float))
    return bool(np.isfinite(arr).all() and (arr <= high).all()
                and ((arr == 0) | (arr >= low)).all())


def xyz(msgs, names='xyz'):
    """Return the (N, len(names)) array of the named fields of messages."""
    return np.array([[getattr(m, n) for n in names] for m in msgs]).reshape(-1, len(names))


# -- rejections --------------------------------------------------------------------------------

def field_names(msg, prefix=''):
    """Return the names of a message's fields, nested ones too (``camera_info``, ``k``, ...)."""
    names = set()
    for name, kind in msg.get_fields_and_field_types().items():
        names.add(name)
        value = getattr(msg, name)
        if '/' in kind and hasattr(value, 'get_fields_and_field_types'):
            names |= field_names(value)
    return names


def check_rejection(request, message):
    """Check the message of success=false: 1 to 1,000 characters, naming what it refuses."""
    assert message.strip(), 'success=false with an empty message'
    assert len(message) <= MAX_MESSAGE, f'a message of {len(message)} characters'
    if isinstance(request, ComputeInverseKinematics.Request) and 'search' in message:
        return  # an unmet target: the search is named, with its reason
    words = set(re.findall(r'[A-Za-z_]+', message))
    assert words & field_names(request), f'the message names no request field: {message!r}'


def check_reason(name, reason):
    """Check the reason of a refused parameter: 1 to 1,000 characters, naming the parameter."""
    assert reason.strip(), f'{name}: refused without a reason'
    assert len(reason) <= MAX_MESSAGE, f'{name}: a reason of {len(reason)} characters'
    assert name in reason or RCLPY_REASONS.match(reason), \
        f'the reason names no parameter {name!r}: {reason!r}'


# -- finite outputs ----------------------------------------------------------------------------

def float_values(msg):
    """Yield (field path, float array) of every float field of a message, nested ones too."""
    for name, kind in msg.get_fields_and_field_types().items():
        value = getattr(msg, name)
        if '/' not in kind:
            if kind.split('[')[0].split('<')[-1].rstrip('>') in ('double', 'float'):
                yield name, np.asarray(value, dtype=float).reshape(-1)
        elif hasattr(value, 'get_fields_and_field_types'):
            yield from ((f'{name}.{path}', v) for path, v in float_values(value))
        else:
            for index, item in enumerate(value):
                yield from ((f'{name}[{index}].{path}', v) for path, v in float_values(item))


def check_finite(request, response, allowed=()):
    """Check that every float output is finite when every float input is (but ``allowed``)."""
    if not all(np.isfinite(v).all() for _, v in float_values(request)):
        return
    bad = [path for path, v in float_values(response)
           if not np.isfinite(v).all() and not path.startswith(tuple(allowed))]
    assert not bad, f'non-finite outputs for finite inputs: {bad[:5]}'


# -- rotation_converter ----------------------------------------------------------------------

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
        q = xyz(req.quaternions, 'xyzw')
        if not moderate(q) or (np.linalg.norm(q, axis=1) < 1e-3).any():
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
        axes, angles = xyz(req.axes), np.asarray(req.angles, dtype=float)
        if not moderate(axes) or not moderate(angles, high=1e4) or not len(axes):
            return None
        angles = np.radians(angles) if req.degrees else angles
        return Rotation.from_rotvec(axes / np.linalg.norm(axes, axis=1)[:, None]
                                    * angles[:, None]).as_matrix()
    if req.input_type == kinds.ROTATION_VECTOR:
        vectors = xyz(req.rotation_vectors)
        if not moderate(vectors, high=1e4) or not len(vectors):
            return None
        return Rotation.from_rotvec(vectors).as_matrix()
    raise AssertionError(f'unknown input_type {req.input_type!r} was accepted')


def assert_rotations(matrices, atol=tol.CHAINED):
    """Check that (N, 3, 3) matrices are orthonormal with det +1."""
    eye = np.broadcast_to(np.eye(3), matrices.shape)
    assert np.isfinite(matrices).all()
    np.testing.assert_allclose(np.swapaxes(matrices, 1, 2) @ matrices, eye, atol=atol)
    np.testing.assert_allclose(np.linalg.det(matrices), 1.0, atol=atol)


def assert_rigid(T, atol=tol.CHAINED):
    T = np.asarray(T)
    assert np.isfinite(T).all(), T
    np.testing.assert_array_equal(T[3], [0.0, 0.0, 0.0, 1.0])
    assert_rotations(T[None, :3, :3], atol)


def check_conversion(setup, req, res):
    n = len(res.quaternions)
    assert len(res.matrices) == 9 * n
    for field, width in (('euler_angles', 3), ('euler_angles_alternative', 3),
                         ('gimbal_lock', 1), ('axes', 1), ('angles', 1),
                         ('rotation_vectors', 1)):
        assert len(getattr(res, field)) == width * n, field
    matrices = np.reshape(res.matrices, (-1, 3, 3))
    echo = req.input_type == ConvertRotation.Request.MATRIX and not req.orthonormalize
    atol = tol.MATRIX_ECHO if echo else tol.CHAINED
    assert_rotations(matrices, atol)
    expected = expected_rotations(req)
    if not n:
        assert expected is None or len(expected) == 0
        return
    q = xyz(res.quaternions, 'xyzw')
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=tol.EXACT)
    assert (q[:, 3] >= 0.0).all(), 'w >= 0'
    np.testing.assert_allclose(Rotation.from_quat(q).as_matrix(), matrices, atol=atol)
    sequence = scipy_sequence(req.euler_sequence)
    unit = 180.0 if req.degrees else math.pi
    # The node's own gimbal-lock flag picks the tolerance: where it is set the third angle is 0.
    tolerance = np.where(res.gimbal_lock, tol.GIMBAL, tol.ANGLES) + (atol if echo else 0.0)
    for field in ('euler_angles', 'euler_angles_alternative'):
        angles = np.reshape(getattr(res, field), (-1, 3))
        assert np.isfinite(angles).all()
        error = np.abs(Rotation.from_euler(sequence, angles, degrees=req.degrees).as_matrix()
                       - matrices).max(axis=(1, 2))
        bad = np.flatnonzero(error > tolerance)
        assert not bad.size, (field, bad[:5], error[bad[:5]])
    middle = np.reshape(res.euler_angles, (-1, 3))[:, 1]
    if sequence[0].lower() == sequence[2].lower():
        assert ((middle >= -tol.CHAINED) & (middle <= unit + tol.CHAINED)).all(), \
            'proper Euler in [0, pi]'
    else:
        assert (np.abs(middle) <= unit / 2 + tol.CHAINED).all(), \
            'Tait-Bryan middle in [-pi/2, pi/2]'
    axes, angles = xyz(res.axes), np.asarray(res.angles)
    np.testing.assert_allclose(np.linalg.norm(axes, axis=1), 1.0, atol=tol.CHAINED)
    assert ((angles >= 0.0) & (angles <= unit + tol.CHAINED)).all()
    radians = np.radians(angles) if req.degrees else angles
    for rotvecs in (axes * radians[:, None], xyz(res.rotation_vectors)):
        np.testing.assert_allclose(Rotation.from_rotvec(rotvecs).as_matrix(), matrices,
                                   atol=max(atol, tol.ANGLES))
    if expected is not None:
        assert expected.shape == matrices.shape
        np.testing.assert_allclose(matrices, expected, atol=tol.REFERENCE)


def check_composition(setup, req, res):
    T = np.reshape(res.matrix, (4, 4))
    assert_rigid(T)
    q = res.transform.rotation
    np.testing.assert_allclose(np.linalg.norm([q.x, q.y, q.z, q.w]), 1.0, atol=tol.EXACT)
    assert q.w >= 0.0
    np.testing.assert_allclose(transform_matrix(res.transform), T, atol=tol.CHAINED,
                               rtol=tol.RTOL_EXACT)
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
    np.testing.assert_allclose(T, expected, atol=tol.ANGLES)


# -- dh_pose_publisher ---------------------------------------------------------------------------

def check_fk(setup, req, res):
    joints, chain = setup.joints, setup.chain
    n = len(joints)
    T = np.reshape(res.matrix, (4, 4))
    scale = 1.0 + float(np.max(np.abs(T[:3, 3])))
    assert_rigid(T)
    np.testing.assert_allclose(pose_matrix(res.end_effector_pose.pose), T,
                               atol=tol.CHAINED * scale)
    assert list(res.joint_names) == joints
    assert len(res.out_of_limits) == n
    assert len(res.jacobian) == (6 * n if req.include_jacobian else 0)
    assert np.isfinite(res.jacobian).all()
    assert len(res.link_poses) == (chain.n_links + 1 if req.include_link_poses else 0)
    stamp = req.joint_state.header.stamp
    got = res.end_effector_pose.header.stamp
    if stamp.sec == 0 and stamp.nanosec == 0:
        assert (got.sec, got.nanosec) != (0, 0), 'a zero stamp is replaced by now()'
    else:
        assert (got.sec, got.nanosec) == (stamp.sec, stamp.nanosec)
    names, positions = list(req.joint_state.name), list(req.joint_state.position)
    if not names:
        q = np.array(positions)
    else:
        assert all(names.count(j) >= 1 for j in joints), 'a missing joint was accepted'
        if any(names.count(j) > 1 for j in joints):
            return
        q = np.array([positions[names.index(j)] for j in joints])
    assert q.shape == (n,) and np.isfinite(q).all()
    np.testing.assert_allclose(T, core.forward_kinematics(chain, q), rtol=tol.RTOL_EXACT,
                               atol=tol.EXACT * scale)
    if chain.lower_limits is not None:
        limits = (q < chain.lower_limits) | (q > chain.upper_limits)
        assert list(res.out_of_limits) == limits.tolist()
    if req.include_link_poses:
        np.testing.assert_allclose(pose_matrix(res.link_poses[-1].pose), T,
                                   atol=tol.CHAINED * scale)


def check_ik(setup, req, res):
    """Check a successful compute_ik answer by the core's forward kinematics."""
    joints, chain = setup.joints, setup.chain
    assert req.target.header.frame_id in ('', setup.base_frame), 'a wrong frame was accepted'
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
        assert state.header.frame_id == setup.base_frame
        q = np.array(state.position)
        assert q.shape == (len(joints),) and np.isfinite(q).all()
        assert not chain.out_of_limits(q).any(), 'solutions are inside the limits'
        T = core.forward_kinematics(chain, q)
        position = float(np.linalg.norm(T[:3, 3] - target[:3, 3]))
        angle = Rotation.from_matrix(target[:3, :3] @ T[:3, :3].T).magnitude()
        assert position <= tolerance * (1 + 1e-6) + tol.IK_POSITION, (position, tolerance)
        if not req.position_only:
            assert angle <= tolerance * (1 + 1e-6) + tol.IK_ANGLE, (angle, tolerance)
    error = np.linalg.norm(core.forward_kinematics(chain, np.array(res.solution.position))[
        :3, 3] - target[:3, 3])
    assert abs(res.position_error - error) <= tol.CHAINED, (res.position_error, error)


# -- camera_projector ----------------------------------------------------------------------------

def effective_camera(setup, req):
    return camera_from_camera_info(req.camera_info) if req.use_camera_info else setup.camera


def effective_pose(setup, req):
    if not req.use_camera_pose:
        return setup.camera_pose
    o, p = req.camera_pose.orientation, req.camera_pose.position
    return pose_from_values([p.x, p.y, p.z, o.x, o.y, o.z, o.w])


def check_projection(setup, req, res):
    n = len(req.points)
    for field in ('u', 'v', 'depth', 'in_front', 'in_image'):
        assert len(getattr(res, field)) == n, field
    camera = effective_camera(setup, req)
    u, v, depth = (np.asarray(getattr(res, f), dtype=float) for f in ('u', 'v', 'depth'))
    front, inside = np.asarray(res.in_front, bool), np.asarray(res.in_image, bool)
    np.testing.assert_array_equal(front, depth > 0.0)
    assert np.isnan(u[~front]).all() and np.isnan(v[~front]).all(), 'behind: u = v = NaN'
    with np.errstate(invalid='ignore'):
        within = (u >= 0) & (u < camera.width) & (v >= 0) & (v < camera.height)
    np.testing.assert_array_equal(inside, front & within)
    check_finite(req, res, ('u', 'v'))
    points = xyz(req.points)
    if (req.points_frame or 'world') == 'world':
        pose = effective_pose(setup, req)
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
    np.testing.assert_allclose(depth, points[:, 2], rtol=tol.RTOL, atol=tol.CHAINED)
    ok = front & (depth > 1e-3)
    assert not np.isnan(u[ok]).any() and not np.isnan(v[ok]).any(), 'in front: u, v not NaN'
    if h is not None:
        np.testing.assert_allclose(u[ok], h[ok, 0] / h[ok, 2], rtol=tol.RTOL, atol=tol.PIXEL)
        np.testing.assert_allclose(v[ok], h[ok, 1] / h[ok, 2], rtol=tol.RTOL, atol=tol.PIXEL)


def check_backprojection(setup, req, res):
    n = len(req.u)
    assert len(res.points) == n and len(res.converged) == n
    points = xyz(res.points)
    converged = np.asarray(res.converged, bool)
    assert np.isnan(points[~converged]).all(), 'not converged: the point is NaN'
    if not np.isfinite(list(req.u) + list(req.v) + list(req.depth)).all():
        return
    good = points[converged]
    assert np.isfinite(good).all(), 'converged points of finite pixels are finite'
    if not moderate(list(req.u) + list(req.v) + list(req.depth), high=1e4):
        return
    camera = effective_camera(setup, req)
    if req.output_frame == 'world':
        pose = effective_pose(setup, req)
        local = (good - (pose[:3, 3] if len(req.depth) else 0.0)) @ pose[:3, :3]
    else:
        local = good
    if not req.depth:
        np.testing.assert_allclose(np.linalg.norm(good, axis=1), 1.0, atol=tol.CHAINED)
    elif not req.rectified:
        depth = np.asarray(req.depth)[converged]
        scale = 1.0 + float(np.max(np.abs(good), initial=0.0))
        got = np.linalg.norm(local, axis=1) if req.depth_type == 'range' else local[:, 2]
        np.testing.assert_allclose(got, depth, rtol=tol.RTOL, atol=tol.CHAINED * scale)
    if not req.rectified and not camera.has_distortion and len(local):
        h = local @ camera.K.T
        pixels = np.column_stack([req.u, req.v])[converged]
        np.testing.assert_allclose(h[:, :2] / h[:, 2:], pixels, rtol=tol.RTOL, atol=tol.PIXEL)


def check_camera_model(setup, req, res):
    camera = effective_camera(setup, req)
    np.testing.assert_allclose(res.k, camera.K.ravel(), rtol=tol.RTOL_EXACT)
    assert (res.width, res.height) == (camera.width, camera.height)
    assert res.distortion_model == camera.distortion_model
    np.testing.assert_array_equal(res.d, camera.D)
    for name in ('fov_x', 'fov_y', 'ifov_x', 'ifov_y', 'ifov_x_approximate',
                 'ifov_y_approximate'):
        value = getattr(res, name)
        assert math.isfinite(value) and 0.0 <= value <= math.pi, (name, value)
    np.testing.assert_allclose(res.ifov_x_approximate, res.fov_x / camera.width,
                               rtol=tol.RTOL_EXACT)
    for value, f, pitch in ((res.focal_length_mm_x, camera.fx, req.pixel_pitch_x),
                            (res.focal_length_mm_y, camera.fy, req.pixel_pitch_y)):
        np.testing.assert_allclose(value, f * pitch if pitch > 0 else 0.0, rtol=tol.RTOL_EXACT)
    W = np.reshape(res.world_to_camera, (4, 4))
    assert_rigid(W)
    np.testing.assert_allclose(W, np.linalg.inv(setup.camera_pose), atol=tol.EXACT)


#: The check of a successful answer, by service type.
def check_hand_eye(setup, req, res):
    """Check a calibration: each residual is that of its sample's loop against the answer."""
    X, Y = pose_matrix(res.camera_pose), pose_matrix(res.target_pose)
    assert_rigid(X)
    assert_rigid(Y)
    count = len(req.gripper_poses)
    assert count >= 3 and len(req.target_poses) == count
    assert len(res.rotation_residuals) == len(res.translation_residuals) == count
    for i, (g, t) in enumerate(zip(req.gripper_poses, req.target_poses)):
        G, T = pose_matrix(g), pose_matrix(t)
        loop = (G if req.setup == 'eye_in_hand' else np.linalg.inv(G)) @ X @ T
        distance = np.linalg.norm(loop[:3, 3] - Y[:3, 3])
        angle = Rotation.from_matrix(Y[:3, :3].T @ loop[:3, :3]).magnitude()
        scale = 1.0 + np.abs(loop[:3, 3]).max()
        assert abs(res.translation_residuals[i] - distance) <= 1e-9 * scale, (i, distance)
        assert abs(res.rotation_residuals[i] - angle) <= 1e-9, (i, angle)
    assert res.method == (req.method or 'refined') and res.verdict
    assert res.spread_rotation >= 0.0 and res.spread_translation >= 0.0


CHECKS = {ConvertRotation: check_conversion, ComposeTransforms: check_composition,
          ComputeForwardKinematics: check_fk, ComputeInverseKinematics: check_ik,
          ProjectPoints: check_projection, BackprojectPixels: check_backprojection,
          GetCameraModel: check_camera_model, CalibrateHandEye: check_hand_eye}


def check_answer(srv_type, setup, request, response):
    """Check an answer: a rejection's message, or a successful answer by its service's check."""
    if not response.success:
        check_rejection(request, response.message)
        return
    CHECKS[srv_type](setup, request, response)
    if srv_type not in (ProjectPoints, BackprojectPixels):  # NaN where the conventions say
        check_finite(request, response)
