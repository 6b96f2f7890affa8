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
Hypothesis strategies of the nodes' requests, topic messages and parameter values.

Valid requests dominate, so the success paths are fuzzed too; the rest mixes wrong lengths,
unknown strings, the special floats, empty and bulk (thousands of items) arrays and random
CameraInfo and pose overrides. test/reliability sends them to the nodes under pytest, and
``make fuzz`` (bench/fuzz.py) sends 10,000 of each.
"""

import math

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Pose, Quaternion, Transform, Vector3
from hypothesis import strategies as st
import numpy as np
from pose_tools import core
from pose_tools_interfaces.srv import (BackprojectPixels, CalibrateHandEye, ComposeTransforms,
                                       ComputeForwardKinematics, ComputeInverseKinematics,
                                       ConvertRotation, GetCameraModel, ProjectPoints)
from rcl_interfaces.msg import ParameterType, ParameterValue
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import CameraInfo, JointState, RegionOfInterest
from std_msgs.msg import Header
from strategies.values import (bulk, cleanliness, flat_values, int64, items, mostly, numbers,
                               sized_lists, strings, uint32)

SEQUENCES = ('', 'xyz', 'zyx', 'ZYX', 'XYZ', 'zyz', 'ZXZ', 'sxyz', 'rzyz', 'rxyz', 'szxz',
             'xyx', 'YZY', 'xzy', 'yxz', 'yzx', 'zxy', 'xzx', 'yxy', 'yzy', 'zxz', 'szyx')
DISTORTION = {'plumb_bob': 5, 'rational_polynomial': 8, 'equidistant': 4, 'none': 0, '': 0}
WORDS = ('', 'xyz', 'ZYX', 'rzyz', 'standard', 'modified', 'revolute', 'prismatic', 'fixed',
         'plumb_bob', 'equidistant', 'none', 'ur5e', 'panda', 'base_link', 'world', 'camera')
#: The value field of each parameter type.
VALUE_FIELDS = {ParameterType.PARAMETER_BOOL: 'bool_value',
                ParameterType.PARAMETER_INTEGER: 'integer_value',
                ParameterType.PARAMETER_DOUBLE: 'double_value',
                ParameterType.PARAMETER_STRING: 'string_value',
                ParameterType.PARAMETER_BYTE_ARRAY: 'byte_array_value',
                ParameterType.PARAMETER_BOOL_ARRAY: 'bool_array_value',
                ParameterType.PARAMETER_INTEGER_ARRAY: 'integer_array_value',
                ParameterType.PARAMETER_DOUBLE_ARRAY: 'double_array_value',
                ParameterType.PARAMETER_STRING_ARRAY: 'string_array_value'}


def quaternion_msgs(arr):
    return [Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]) for q in np.asarray(arr).tolist()]


def vector_msgs(arr, msg_type=Vector3):
    return [msg_type(x=v[0], y=v[1], z=v[2]) for v in np.asarray(arr).tolist()]


def pose_msg(T):
    """Return the Pose of a 4x4 rigid transform (scipy's quaternion)."""
    x, y, z, w = Rotation.from_matrix(T[:3, :3]).as_quat().tolist()
    return Pose(position=Point(x=T[0, 3], y=T[1, 3], z=T[2, 3]),
                orientation=Quaternion(x=x, y=y, z=z, w=w))


stamps = st.sampled_from((Time(), Time(sec=5, nanosec=7))) | st.builds(
    Time, sec=st.integers(-2 ** 31, 2 ** 31 - 1), nanosec=st.integers(0, 2 ** 32 - 1))


@st.composite
def poses(draw):
    clean = draw(cleanliness)
    p = draw(sized_lists(numbers(clean), 3))
    q = draw(sized_lists(numbers(clean), 4))
    if draw(st.integers(0, 9)) == 0:
        q = [0.0, 0.0, 0.0, 0.0]
    return Pose(position=Point(x=p[0], y=p[1], z=p[2]),
                orientation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]))


# -- rotation_converter ------------------------------------------------------------------------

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


@st.composite
def rotation_requests(draw):
    req = ConvertRotation.Request()
    kinds = ConvertRotation.Request
    req.input_type = draw(mostly((kinds.QUATERNION, kinds.MATRIX, kinds.EULER,
                                  kinds.AXIS_ANGLE, kinds.ROTATION_VECTOR),
                                 ('', 'Euler', 'matrix ', 'quat')))
    req.euler_sequence = draw(mostly(SEQUENCES, ('xxz', 'XyZ', 'sXYZ', 'xy')))
    req.degrees = draw(st.booleans())
    req.orthonormalize = draw(st.booleans())
    req.quaternions = quaternion_msgs(draw(items(4)))
    req.matrices = draw(rotation_matrices())
    req.euler_angles = draw(flat_values(3, draw(cleanliness)))
    axes = draw(items(3))
    req.axes = vector_msgs(axes)
    angle_count = len(axes) + draw(st.sampled_from((0, 0, 0, 0, 1, -1)))
    req.angles = draw(sized_lists(numbers(draw(cleanliness)), angle_count))
    req.rotation_vectors = vector_msgs(draw(items(3)))
    return req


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
    return ComposeTransforms.Request(transforms=transforms,
                                     invert=draw(sized_lists(st.booleans(), size)),
                                     fixed_frame=draw(st.booleans()))


# -- dh_pose_publisher ---------------------------------------------------------------------------

@st.composite
def joint_names(draw, joints):
    """Return names of a joint state: the joints (shuffled, one missing), extras or any."""
    style = draw(st.sampled_from(('names', 'names', 'unnamed', 'random')))
    if style == 'unnamed':
        return []
    if style == 'random':
        return draw(st.lists(st.sampled_from(joints) | strings, max_size=8))
    known = draw(st.permutations(joints))
    names = list(known[:len(known) - draw(st.sampled_from((0, 0, 0, 1)))])
    names += draw(st.lists(st.sampled_from(('gripper', '', ' ', joints[0] + '_x')) | strings,
                           max_size=3))
    if draw(st.integers(0, 5)) == 0:
        names += [f'extra_{i}' for i in range(draw(st.sampled_from((100, 2000))))]
    return names


@st.composite
def joint_states(draw, joints, names=None):
    """Return a JointState of the joints: one position per name (or joint), or a wrong count."""
    clean = draw(cleanliness)
    names = draw(joint_names(joints)) if names is None else names
    count = len(names) or len(joints)
    count = max(0, count + (0 if clean else draw(st.sampled_from((0, 0, 1, -1, 5)))))
    if count > 50:
        positions = bulk(draw(st.integers(0, 2 ** 32 - 1)), count, clean)
    else:
        positions = draw(sized_lists(numbers(clean), count))
    return JointState(header=Header(stamp=draw(stamps), frame_id=draw(mostly(('', 'base')))),
                      name=names, position=positions)


@st.composite
def fk_requests(draw, joints):
    return ComputeForwardKinematics.Request(joint_state=draw(joint_states(joints)),
                                            include_link_poses=draw(st.booleans()),
                                            include_jacobian=draw(st.booleans()))


@st.composite
def ik_requests(draw, joints, chain, base_frame):
    """Return compute_ik requests: FK targets, random and hostile poses, seeds and options."""
    req = ComputeInverseKinematics.Request()
    if draw(st.booleans()):  # a reachable target: the pose of a configuration
        q = np.array(draw(sized_lists(st.floats(-1.0, 1.0), len(joints))))
        req.target.pose = pose_msg(core.forward_kinematics(
            chain, np.clip(q, chain.lower_limits, chain.upper_limits)))
    else:
        req.target.pose = draw(poses())
    req.target.header.frame_id = draw(mostly(('', base_frame), ('map', ' base', 'Base')))
    style = draw(st.sampled_from(('empty', 'empty', 'unnamed', 'names')))
    if style != 'empty':
        names = [] if style == 'unnamed' else list(draw(st.permutations(joints))) + draw(
            st.lists(st.sampled_from(('gripper', '')) | strings, max_size=1))
        req.seed = draw(joint_states(joints, names))
    req.position_only = draw(st.booleans())
    req.all_solutions = draw(st.sampled_from((False, False, True)))
    clean = draw(cleanliness)
    tolerances = (0.0, 0.0, 1e-10, 1e-6, 1e-3, 1.0)
    req.tolerance = draw(st.sampled_from(tolerances if clean else tolerances + (
        -1e-9, 2.0, math.nan, math.inf, 1e-300)))
    # A search ends at its timeout or after its restarts: a long timeout goes with few
    # restarts, many restarts with a short timeout, so every answer comes within seconds.
    if draw(st.integers(0, 4)) == 0:
        req.timeout = draw(st.sampled_from((0.0, 1e9, math.inf)))
        req.max_restarts = draw(st.integers(0, 3))
    else:
        timeouts = (0.01, 0.05, 0.2)
        req.timeout = draw(st.sampled_from(timeouts if clean else timeouts + (
            1e-9, -1.0, math.nan, -math.inf)))
        req.max_restarts = draw(st.sampled_from((0, 1, 5, 2 ** 32 - 1)))
    return req


# -- camera_projector ----------------------------------------------------------------------------

@st.composite
def camera_infos(draw):
    """Return a CameraInfo: a plausible camera (sometimes one bad entry) or any values."""
    info = CameraInfo(header=Header(stamp=draw(stamps), frame_id=draw(mostly(('', 'camera')))))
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
            draw(sized_lists(st.floats(-scale, scale), size))
        if draw(st.booleans()):
            info.r = Rotation.from_rotvec(draw(sized_lists(st.floats(-0.2, 0.2), 3))) \
                .as_matrix().ravel().tolist()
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
    info.k = draw(sized_lists(numbers(False), 9))
    info.r = draw(sized_lists(numbers(False), 9))
    info.p = draw(sized_lists(numbers(False), 12))
    info.d = draw(flat_values(1, False, max_items=14))
    info.distortion_model = draw(mostly(tuple(DISTORTION), ('fisheye', 'PLUMB_BOB')))
    info.width, info.height, info.binning_x, info.binning_y = (draw(uint32) for _ in range(4))
    info.roi = RegionOfInterest(x_offset=draw(uint32), y_offset=draw(uint32),
                                height=draw(uint32), width=draw(uint32),
                                do_rectify=draw(st.booleans()))
    return info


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
    values = np.abs(draw(sized_lists(numbers(clean), count)))
    if not clean and count:
        values[-1] = draw(numbers(False))
    elif count:
        values = values + 0.1
    req.depth = [float(x) for x in values]
    req.depth_type = draw(mostly(('', 'z', 'range'), ('Z', 'disparity')))
    req.output_frame = draw(mostly(('', 'camera', 'world'), ('map', 'World')))
    return draw_camera_overrides(draw, req)


@st.composite
def camera_model_requests(draw):
    req = GetCameraModel.Request()
    pitch = st.floats(0.0, 0.02) if draw(cleanliness) else numbers(False)
    req.pixel_pitch_x, req.pixel_pitch_y = draw(pitch), draw(pitch)
    req.use_camera_info = draw(st.booleans())
    req.camera_info = draw(camera_infos())
    return req


# -- camera_projector: calibrate_hand_eye ------------------------------------------------------

HAND_EYE_SETUPS = ('eye_in_hand', 'eye_to_hand')
HAND_EYE_METHODS = ('', 'tsai', 'park', 'horaud', 'andreff', 'daniilidis', 'shah', 'li',
                    'refined')


def hand_eye_samples(seed, count, noise):
    """Return (gripper Pose list, target Pose list) of eye_in_hand samples of a random truth."""
    rng = np.random.default_rng(seed)

    def rigid(angle_scale, offset, spread):
        T = np.eye(4)
        T[:3, :3] = Rotation.from_rotvec(rng.normal(0.0, angle_scale, 3)).as_matrix()
        T[:3, 3] = offset + rng.uniform(-spread, spread, 3)
        return T
    camera, target = rigid(1.5, 0.0, 0.1), rigid(1.5, [0.6, 0.0, 0.0], 0.2)
    grippers = [rigid(0.8, [0.4, 0.0, 0.5], 0.15) for _ in range(count)]
    targets = [np.linalg.inv(G @ camera) @ target for G in grippers]
    for T in grippers + targets:
        T[:3, :3] = Rotation.from_rotvec(rng.normal(0.0, noise, 3)).as_matrix() @ T[:3, :3]
        T[:3, 3] += rng.normal(0.0, noise, 3)
    return [pose_msg(T) for T in grippers], [pose_msg(T) for T in targets]


@st.composite
def hand_eye_requests(draw):
    """Calibrations of consistent samples (noisy or not), short, uneven or junk lists."""
    req = CalibrateHandEye.Request()
    req.setup = draw(mostly(HAND_EYE_SETUPS, WORDS))
    req.method = draw(mostly(HAND_EYE_METHODS, WORDS))
    if draw(cleanliness):
        count = draw(st.sampled_from((0, 2, 3, 5, 12, 12)))
        noise = draw(st.sampled_from((0.0, 1e-3, 1e-1)))
        req.gripper_poses, req.target_poses = hand_eye_samples(
            draw(st.integers(0, 2 ** 32 - 1)), count, noise)
        if count and draw(st.integers(0, 9)) == 0:
            req.target_poses = req.target_poses[:-1]
    else:
        req.gripper_poses = draw(st.lists(poses(), max_size=6))
        req.target_poses = draw(st.lists(poses(), max_size=6))
    return req


# -- parameters ----------------------------------------------------------------------------------

_NOT_SET = ParameterType.PARAMETER_NOT_SET
_WORD = st.sampled_from(WORDS) | strings


def _candidates(clean):
    """Return a strategy of one value of every parameter type."""
    single = {'bool_value': st.booleans(), 'integer_value': int64,
              'double_value': numbers(clean) | st.floats(0.0, 1000.0), 'string_value': _WORD}
    arrays = {'bool_array_value': st.booleans(), 'integer_array_value': int64,
              'double_array_value': numbers(clean),
              'byte_array_value': st.binary(min_size=1, max_size=1),
              'string_array_value': _WORD}
    return st.fixed_dictionaries({**single, **{field: st.lists(values, max_size=8)
                                               for field, values in arrays.items()}})


@st.composite
def parameter_values(draw, current=None):
    """
    Return a ParameterValue: of the current type (often a plausible change) or another type.

    The choices hypothesis makes do not depend on ``current`` (only what is made of them), so
    the same choices give a value of every state: a run that changes parameters as it goes is
    still one consistent hypothesis strategy.
    """
    same_type, other = draw(st.sampled_from((True, True, True, False))), draw(
        st.sampled_from(tuple(VALUE_FIELDS) + (_NOT_SET,)))
    candidates = draw(cleanliness.flatmap(_candidates))
    change = draw(st.sampled_from(('new', 'new', 'new', 'perturbed', 'perturbed', 'shuffled')))
    huge = draw(st.integers(0, 40)) == 0  # an array of 1,000 to 10,000 items
    factor = draw(st.floats(0.5, 2.0))
    known = current is not None and current.type != _NOT_SET
    kind = current.type if same_type and known else other
    value = ParameterValue(type=kind)
    if kind == _NOT_SET:
        return value
    field = VALUE_FIELDS[kind]
    new = candidates[field]
    old = getattr(current, field) if known and kind == current.type else None
    if old is not None and change == 'perturbed' and kind == ParameterType.PARAMETER_DOUBLE:
        new = old * factor
    elif old is not None and change == 'perturbed' and field == 'double_array_value' and new:
        new = [v + 0.01 * new[i % len(new)] for i, v in enumerate(old)]
    elif old is not None and change == 'shuffled' and field == 'string_array_value':
        new = list(reversed(old)) + new[:1]
    elif huge and isinstance(new, list) and new:
        new = new[:1] * int(1000 * factor ** 3.3)
    setattr(value, field, new)
    return value


def same_value(a, b):
    """Tell whether two ParameterValues are the same (type and value; NaN equals NaN)."""
    return a.type == b.type and repr(getattr(a, VALUE_FIELDS.get(a.type, 'type'))) == \
        repr(getattr(b, VALUE_FIELDS.get(b.type, 'type')))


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
