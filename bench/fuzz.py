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
Fuzz every service, subscribed topic and parameter of the pose_tools executables (issue #11).

Each executable (rotation_converter, dh_pose_publisher, camera_projector, pose_tools_suite)
runs as a real process from install/ (test/ros_harness.py starts it, in a namespace of its
own); this process is the client. What is fuzzed is discovered at run time: the services and
subscriptions of every node (through the ROS graph) and every parameter (list_parameters /
describe_parameters), so new ones are fuzzed as soon as they exist. Each target gets
``FUZZ_COUNT`` inputs (default 10,000) from a generator seeded with ``FUZZ_SEED`` (printed),
mixing valid, edge and hostile values.

A failure is anything but:
- services: an answer within the timeout, the process alive, and either ``success=True`` with
  every float output finite when the request's used inputs were finite (NaN only where
  docs/CONVENTIONS.md allows it: u, v of points behind the camera, unconverged pixels) and
  one output per input item, or ``success=False`` with a message of 1 to 1,000 characters;
- parameters (SetParameters, one entry per parameter per call, then GetParameters): a
  rejected entry has a reason of 1 to 1,000 characters and leaves the value as it was; an
  accepted entry reads back as the value sent; the process is alive and a valid request to
  one of its services is still answered;
- topics (bursts of fuzzed messages): afterwards the process is alive, a valid service
  request is answered, a valid joint state still produces ``end_effector_pose`` and the node
  still publishes ``/diagnostics``. A failing burst is replayed one message at a time on a
  fresh process to find the message that breaks it.

Writes bench/results/fuzz.md (or into --out) and exits 0 with failures too (it is a report);
the last line names the failure total. Reproduce a service input with
``--target <target> --index <i>`` (prints the input and the answer).
"""

import argparse
import array
import json
import math
import os
import pathlib
import random
import re
import signal
import subprocess
import sys
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Point, Pose, PoseStamped, Quaternion, Transform, Vector3
import numpy as np
from pose_tools_interfaces.srv import (BackprojectPixels, ComposeTransforms,
                                       ComputeForwardKinematics, ComputeInverseKinematics,
                                       ConvertRotation, GetCameraModel, ProjectPoints)
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import (DescribeParameters, GetParameters, ListParameters,
                                SetParameters, SetParametersAtomically)
from rclpy.qos import QoSProfile
from sensor_msgs.msg import CameraInfo, JointState, RegionOfInterest
from std_msgs.msg import Header

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / 'test'))
import ros_harness as rh  # noqa: E402, I100  (test/ros_harness.py, by path)

rh.LOG_DIR = ROOT / 'build' / 'fuzz_logs'

EXECUTABLES = {
    # executable: the nodes it runs (their names; the namespace is the process's own)
    'rotation_converter': ('rotation_converter',),
    'dh_pose_publisher': ('dh_pose_publisher',),
    'camera_projector': ('camera_projector',),
    'pose_tools_suite': ('rotation_converter', 'dh_pose_publisher', 'camera_projector'),
}
TIMEOUT = 10.0           # seconds for every service answer
MAX_MESSAGE = 1000       # characters of a rejection message or reason
MAX_EXAMPLES = 20        # failure examples per target in the report
MAX_ISOLATIONS = 20      # failing bursts replayed one message at a time, per target
BURST = 100              # topic messages between two checks
MAX_ITEMS = 10_000       # the largest array of an input
MAX_CHARS = 10_000       # the longest string of an input
PARAM_SERVICES = ('describe_parameters', 'get_parameter_types', 'get_parameters',
                  'list_parameters', 'set_parameters', 'set_parameters_atomically',
                  'get_type_description')

# -- value generators -------------------------------------------------------------------

NAN, INF = float('nan'), float('inf')
HOSTILE_FLOATS = (NAN, INF, -INF, -NAN)
EDGE_FLOATS = (0.0, -0.0, 1e308, -1e308, 1.7976931348623157e308, -1.7976931348623157e308,
               5e-324, -5e-324, 1e-310, 2.2250738585072014e-308, 1e-170, 1e200, 1e-300,
               1e300, 1e154, 1e-154, 2.0 ** 1023, 1e16, math.pi, -math.pi, math.pi / 2, 1.0,
               -1.0, 0.5, 1e-9, 1e-7, 2 * math.pi, 1e9, 4.5e15)
UNICODE = ('é', 'ß', '漢字', '🙂', 'Ω', '\u200b', '\u202e', 'a\u0301', '\t', '\n', ' ', 'ｘ',
           '\U0001f916', 'ℤ', '\ufeff', '/', '..', '*', '%s', '{}', '\\', '"', "'")


class Gen:
    """The random choices of one input (a random.Random plus helpers)."""

    def __init__(self, seed, target, index):
        self.r = random.Random(f'{seed}:{target}:{index}')
        mode = self.r.random()
        # Valid requests dominate so that the success paths are fuzzed too.
        self.mode = 'valid' if mode < 0.4 else 'edge' if mode < 0.7 else 'hostile'
        self.hostile = False  # set when a hostile value went into the input

    def chance(self, p):
        return self.r.random() < p

    def choice(self, seq):
        return seq[self.r.randrange(len(seq))]

    def size(self, typical=1):
        """Return an item count: mostly ``typical``, sometimes 0, a few or up to MAX_ITEMS."""
        x = self.r.random()
        if x < 0.05:
            return 0
        if x < 0.45:
            return typical
        if x < 0.85:
            return self.r.randint(1, 10)
        if x < 0.997:
            return self.big(11, 1000)
        return self.big(1001, MAX_ITEMS)

    def big(self, low, high):
        """Return a log-uniform count in [low, high]."""
        return min(high, int(10.0 ** self.r.uniform(math.log10(low), math.log10(high + 1))))

    def plain(self, scale=1.0):
        return self.r.gauss(0.0, scale)

    def value(self, scale=1.0):
        """Return a float of the mode: plain, sometimes an edge value, sometimes NaN or inf."""
        if self.mode != 'valid':
            x = self.r.random()
            if x < 0.08:
                return self.choice(EDGE_FLOATS) * self.choice((1.0, -1.0))
            if x < 0.12:
                return self.r.choice((-1.0, 1.0)) * 10.0 ** self.r.uniform(-320, 308)
            if self.mode == 'hostile' and x < 0.16:
                self.hostile = True
                return self.choice(HOSTILE_FLOATS)
        return self.plain(scale)

    def floats(self, count, scale=1.0):
        if self.mode == 'valid' or count > 50:
            values = [self.r.gauss(0.0, scale) for _ in range(count)]
            if self.mode != 'valid':  # a few edge or hostile values among many
                for _ in range(self.r.randint(1, 3)):
                    if values:
                        values[self.r.randrange(count)] = self.value(scale)
            return values
        return [self.value(scale) for _ in range(count)]

    def count_off(self, count, per=1):
        """Return ``count`` items' worth of values, sometimes a wrong length (hostile)."""
        n = count * per
        if self.mode == 'hostile' and self.chance(0.15):
            self.hostile = True
            return max(0, n + self.choice((-1, 1, 2, -per, per + 1, 7)))
        return n

    def string(self, vocabulary, empty_ok=True):
        """Return a valid word mostly; else a mutated, unicode, whitespace or long string."""
        words = list(vocabulary) + ([''] if empty_ok else [])
        if self.mode == 'valid' or self.chance(0.5):
            return self.choice(words)
        self.hostile = True
        word = self.choice(words) or 'x'
        kind = self.r.randrange(9)
        if kind == 0:
            return word.upper() if word != word.upper() else word.lower()
        if kind == 1:
            return self.choice((' ', '\t', '\n', '\u00a0')) + word + self.choice(('', ' '))
        if kind == 2:
            return word + self.choice(UNICODE)
        if kind == 3:
            return ''.join(self.choice(UNICODE) for _ in range(self.r.randint(1, 8)))
        if kind == 4:
            return word * self.r.randint(2, 5)
        if kind == 5:
            return self.choice(('x', 'é', '漢', '🙂', 'ab ')) * self.big(100, MAX_CHARS)
        if kind == 6:
            return word[:-1] if len(word) > 1 else word + word
        if kind == 7:
            return ''.join(self.r.choice('xyzXYZsr') for _ in range(self.r.randint(0, 5)))
        return self.choice(('null', 'None', 'nan', '-1', '0', '[]', '{}', 'true'))

    def uint32(self):
        if self.mode == 'valid':
            return self.r.randint(1, 4000)
        return self.choice((0, 1, 2, 3, 640, 2 ** 16, 2 ** 20, 2 ** 20 + 1, 2 ** 31,
                            2 ** 32 - 1, self.r.randint(0, 2 ** 32 - 1)))

    def stamp(self):
        if self.mode == 'valid' or self.chance(0.5):
            return Time(sec=self.r.choice((0, self.r.randint(0, 2 ** 31 - 1))),
                        nanosec=self.r.randint(0, 999_999_999))
        return Time(sec=self.choice((-2 ** 31, -1, 0, 2 ** 31 - 1)),
                    nanosec=self.choice((0, 999_999_999, 10 ** 9, 2 ** 32 - 1)))


def unit_quaternion(g):
    v = np.array([g.r.gauss(0, 1) for _ in range(4)])
    v /= np.linalg.norm(v) or 1.0
    return [float(x) for x in v]


def quaternion(g):
    """Return an (x, y, z, w) list: unit, scaled, tiny, huge, zero or hostile."""
    q = unit_quaternion(g)
    if g.mode == 'valid':
        return [x * g.r.choice((1.0, 1.0, 2.0, 0.5)) for x in q]
    kind = g.r.randrange(6)
    if kind == 0:
        return [x * g.choice((1e-170, 1e200, 1e-300, 1e300, 1e-320, 1.7e308)) for x in q]
    if kind == 1:
        return [0.0, 0.0, 0.0, g.choice((0.0, -0.0, 1e-170, 1e200, 5e-324, 1.0, -1.0))]
    if kind == 2:
        return [g.value() for _ in range(4)]
    return q


def rotation_matrix(g):
    x, y, z, w = unit_quaternion(g)
    return [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
            2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
            2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]


def quaternion_msg(g):
    x, y, z, w = quaternion(g)
    return Quaternion(x=x, y=y, z=z, w=w)


def vector3(g, scale=1.0):
    return Vector3(x=g.value(scale), y=g.value(scale), z=g.value(scale))


def point(g, scale=1.0, offset=(0.0, 0.0, 0.0)):
    return Point(x=g.value(scale) + offset[0], y=g.value(scale) + offset[1],
                 z=g.value(scale) + offset[2])


def pose(g):
    q = quaternion_msg(g)
    return Pose(position=point(g, 2.0), orientation=q)


SEQUENCES = ('xyz', 'xzy', 'yxz', 'yzx', 'zxy', 'zyx', 'xyx', 'xzx', 'yxy', 'yzy', 'zxz', 'zyz',
             'XYZ', 'ZYX', 'ZYZ', 'XYX', 'sxyz', 'rzyz', 'szyx', 'rxyz', 'sxyx', 'rzxz')
DISTORTION = {'plumb_bob': 5, 'rational_polynomial': 8, 'equidistant': 4, 'none': 0, '': 0}


def camera_info(g, base=None):
    """Return a CameraInfo: a plausible camera, perturbed, sometimes with hostile fields."""
    fx, fy = g.r.uniform(50, 3000), g.r.uniform(50, 3000)
    width, height = g.uint32() if g.mode != 'valid' else 640, g.uint32() if \
        g.mode != 'valid' else 480
    cx, cy = g.r.uniform(0, 800), g.r.uniform(0, 600)
    if g.mode != 'valid':
        fx, fy, cx, cy = (g.value(1.0) if g.chance(0.1) else v for v in (fx, fy, cx, cy))
    skew = g.value(1.0) if g.chance(0.1) else 0.0
    model = g.string(tuple(m for m in DISTORTION if m))
    n = DISTORTION.get(model, g.r.randint(0, 14))
    if g.mode == 'hostile' and g.chance(0.2):
        n = g.r.choice((0, 1, 3, 4, 5, 6, 8, 12, 14, 100))
    d = [g.value(0.05) if g.mode != 'valid' else g.r.gauss(0, 0.05) for _ in range(n)]
    msg = CameraInfo(header=Header(stamp=g.stamp(), frame_id=g.string(('camera', 'cam'))),
                     width=width, height=height, distortion_model=model, d=d)
    msg.k = [fx, skew, cx, 0.0, fy, cy, 0.0, 0.0, 1.0]
    msg.r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    msg.p = [fx, skew, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    if g.mode == 'hostile' and g.chance(0.3):
        field = g.choice(('k', 'r', 'p'))
        values = list(getattr(msg, field))
        values[g.r.randrange(len(values))] = g.value()
        setattr(msg, field, values)
    if g.mode != 'valid' and g.chance(0.2):
        msg.binning_x, msg.binning_y = g.uint32() % 17, g.uint32() % 17
        msg.roi = RegionOfInterest(x_offset=g.uint32(), y_offset=g.uint32(), width=g.uint32(),
                                   height=g.uint32(), do_rectify=g.chance(0.5))
    return msg


# -- service inputs ---------------------------------------------------------------------

def convert_rotation_request(g, ctx):
    req = ConvertRotation.Request()
    types = ('quaternion', 'matrix', 'euler', 'axis_angle', 'rotation_vector')
    req.input_type = g.string(types, empty_ok=g.mode == 'hostile')
    n = g.size()
    kind = req.input_type if req.input_type in types else g.choice(types)
    if kind == 'quaternion' or g.chance(0.05):
        req.quaternions = [quaternion_msg(g) for _ in range(n)]
    if kind == 'matrix' or g.chance(0.05):
        values = []
        for _ in range(n):
            m = rotation_matrix(g)
            if g.mode != 'valid' and g.chance(0.3):
                m[g.r.randrange(9)] += g.choice((1e-9, 1e-6, 1e-3, 0.5)) if g.chance(0.5) \
                    else g.value()
            values += m
        req.matrices = values[:g.count_off(n, 9)] + [g.value() for _ in range(
            max(0, g.count_off(n, 9) - 9 * n))]
        req.orthonormalize = g.chance(0.3)
    if kind == 'euler' or g.chance(0.05):
        req.euler_angles = g.floats(g.count_off(n, 3), scale=3.0)
    if kind == 'axis_angle' or g.chance(0.05):
        req.axes = [vector3(g) for _ in range(n)]
        req.angles = g.floats(g.count_off(n), scale=3.0)
    if kind == 'rotation_vector' or g.chance(0.05):
        req.rotation_vectors = [vector3(g, 2.0) for _ in range(n)]
    req.euler_sequence = g.string(SEQUENCES) if g.chance(0.6) else ''
    req.degrees = g.chance(0.3)
    if req.degrees and req.euler_angles:
        req.euler_angles = [x * 57.29577951308232 for x in req.euler_angles]
    return req


def compose_transforms_request(g, ctx):
    req = ComposeTransforms.Request()
    n = g.size(typical=3)
    req.transforms = [Transform(translation=vector3(g, 2.0), rotation=quaternion_msg(g))
                      for _ in range(n)]
    if g.chance(0.5):
        req.invert = [g.chance(0.5) for _ in range(g.count_off(n))]
    req.fixed_frame = g.chance(0.5)
    return req


def compute_fk_request(g, ctx):
    req = ComputeForwardKinematics.Request()
    names = list(ctx.get('joint_names') or ['joint1', 'joint2', 'joint3'])
    js = req.joint_state
    js.header.stamp = g.stamp()
    js.header.frame_id = g.string(('', 'base_link'))
    use_names = g.chance(0.6)
    if use_names:
        chosen = list(names)
        g.r.shuffle(chosen)
        if g.mode != 'valid':
            if g.chance(0.3):
                chosen += [g.string(('extra_joint', names[0] if names else 'j'))
                           for _ in range(g.r.randint(1, 4))]
            if g.chance(0.15):
                g.hostile = True
                chosen = chosen[:-1] if chosen else chosen
            if g.chance(0.1):
                g.hostile = True
                chosen = [g.string(chosen or ['j'])] + chosen
            if g.chance(0.02):
                chosen += [f'unknown_{i}' for i in range(g.big(100, MAX_ITEMS))]
        js.name = chosen
    count = len(js.name) if use_names else len(names)
    js.position = g.floats(g.count_off(count), scale=2.0)
    if g.chance(0.2):
        js.velocity = g.floats(g.r.randint(0, 10))
        js.effort = g.floats(g.r.randint(0, 10))
    req.include_link_poses = g.chance(0.5)
    req.include_jacobian = g.chance(0.5)
    return req


def seed_state(g, names):
    """Return a compute_ik seed: empty (the node's joint state), unnamed or named, perturbed."""
    state = JointState()
    kind = g.r.random()
    if kind < 0.3:
        return state
    if kind < 0.6:
        state.position = g.floats(g.count_off(len(names)), scale=2.0)
        return state
    chosen = list(names)
    g.r.shuffle(chosen)
    if g.mode != 'valid' and g.chance(0.3):
        g.hostile = True
        chosen = chosen[:-1] if g.chance(0.5) else chosen + [g.string(('gripper', 'j'))]
    state.name = chosen
    state.position = g.floats(g.count_off(len(chosen)), scale=2.0)
    return state


def compute_ik_request(g, ctx):
    """
    Return a compute_ik request: mostly reachable-sized targets, bounded search times.

    A search ends at its timeout or after its restarts, whichever comes first: a long (0, huge
    or infinite: the node's default or cap) timeout goes with at most 5 restarts and many
    restarts with a short timeout, so every answer comes well within TIMEOUT.
    """
    req = ComputeInverseKinematics.Request()
    names = list(ctx.get('joint_names') or ['joint1', 'joint2', 'joint3'])
    req.target.header.stamp = g.stamp()
    req.target.header.frame_id = g.string(('', ctx.get('base_frame', 'base_link')))
    req.target.pose = Pose(position=point(g, 0.5), orientation=quaternion_msg(g))
    if g.chance(0.5):
        req.seed = seed_state(g, names)
    req.position_only = g.chance(0.5)
    req.all_solutions = g.chance(0.2)
    if g.mode == 'valid':
        req.tolerance = g.choice((0.0, 0.0, 1e-10, 1e-6, 1e-3))
        req.timeout = g.choice((0.005, 0.01, 0.02, 0.05))
        req.max_restarts = g.r.randint(0, 5)
        return req
    req.tolerance = g.choice((0.0, 1e-12, 1e-300, 1.0, 1.5, -1e-9, 1e308)) if g.chance(0.5) \
        else abs(g.value(1e-6)) if g.mode == 'edge' else g.value(1e-6)
    long_search = g.chance(0.3)
    if long_search:
        req.timeout = g.choice((0.0, 1e9, INF, 1.7976931348623157e308))
        req.max_restarts = g.r.randint(1, 5)
    else:
        req.timeout = g.choice((1e-9, 5e-324, 0.001, 0.02, -0.0, -1.0, NAN, -INF))
        req.max_restarts = g.uint32()
    return req


def with_camera_overrides(g, req):
    """Fill rectified and the camera_info / camera_pose overrides of a camera request."""
    req.rectified = g.chance(0.3)
    req.use_camera_info = g.chance(0.3)
    if req.use_camera_info or g.chance(0.05):
        req.camera_info = camera_info(g)
    req.use_camera_pose = g.chance(0.3)
    if req.use_camera_pose or g.chance(0.05):
        req.camera_pose = pose(g)
    return req


def project_points_request(g, ctx):
    req = ProjectPoints.Request()
    req.points_frame = g.string(('world', 'camera'))
    offset = (0.0, 0.0, 2.0) if req.points_frame == 'camera' else (0.0, 0.0, 0.5)
    req.points = [point(g, 1.0, offset) for _ in range(g.size())]
    return with_camera_overrides(g, req)


def backproject_pixels_request(g, ctx):
    req = BackprojectPixels.Request()
    n = g.size()
    req.u = [g.value(200.0) + 320.0 for _ in range(n)]
    req.v = [g.value(200.0) + 240.0 for _ in range(g.count_off(n))]
    if g.chance(0.5):
        req.depth = [abs(x) + 0.1 if g.mode == 'valid' else x
                     for x in g.floats(g.count_off(n), scale=3.0)]
    req.depth_type = g.string(('z', 'range'))
    req.output_frame = g.string(('camera', 'world'))
    return with_camera_overrides(g, req)


def get_camera_model_request(g, ctx):
    req = GetCameraModel.Request()
    if g.chance(0.5):
        req.pixel_pitch_x = abs(g.value(0.01))
        req.pixel_pitch_y = abs(g.value(0.01)) if g.chance(0.8) else g.value(0.01)
    req.use_camera_info = g.chance(0.5)
    if req.use_camera_info or g.chance(0.05):
        req.camera_info = camera_info(g)
    return req


# -- which request inputs are used (their finiteness decides the output check) ----------

def used_convert_rotation(req):
    fields = {'quaternion': ('quaternions',), 'matrix': ('matrices',),
              'euler': ('euler_angles',), 'axis_angle': ('axes', 'angles'),
              'rotation_vector': ('rotation_vectors',)}
    return fields.get(req.input_type or 'quaternion',
                      ('quaternions', 'matrices', 'euler_angles', 'axes', 'angles',
                       'rotation_vectors'))


def used_camera(req, frame_field, pose_frame):
    used = []
    if req.use_camera_info:
        used.append('camera_info')
    if req.use_camera_pose and (getattr(req, frame_field) or pose_frame) == pose_frame:
        used.append('camera_pose')
    return used


SERVICES = {
    # type name: (type, request generator, used request fields, item counts)
    'pose_tools_interfaces/srv/ConvertRotation': (
        ConvertRotation, convert_rotation_request, used_convert_rotation, None),
    'pose_tools_interfaces/srv/ComposeTransforms': (
        ComposeTransforms, compose_transforms_request, lambda r: ('transforms',), None),
    'pose_tools_interfaces/srv/ComputeForwardKinematics': (
        ComputeForwardKinematics, compute_fk_request, lambda r: ('joint_state.position',),
        None),
    'pose_tools_interfaces/srv/ComputeInverseKinematics': (
        ComputeInverseKinematics, compute_ik_request,
        lambda r: ('target.pose', 'seed.position', 'tolerance'), None),
    'pose_tools_interfaces/srv/ProjectPoints': (
        ProjectPoints, project_points_request,
        lambda r: ['points'] + used_camera(r, 'points_frame', 'world'), None),
    'pose_tools_interfaces/srv/BackprojectPixels': (
        BackprojectPixels, backproject_pixels_request,
        lambda r: ['u', 'v', 'depth'] + used_camera(r, 'output_frame', 'world'), None),
    'pose_tools_interfaces/srv/GetCameraModel': (
        GetCameraModel, get_camera_model_request,
        lambda r: ['pixel_pitch_x', 'pixel_pitch_y'] + (
            ['camera_info'] if r.use_camera_info else []), None),
}


USED = {srv_type: used for srv_type, _, used, _ in SERVICES.values()}


# -- message walking ----------------------------------------------------------------------

_FLOAT_TYPES = ('double', 'float')


def float_leaves(msg, path=''):
    """Yield (path, numpy array) of every float field of a message, nested ones too."""
    for name, kind in msg.get_fields_and_field_types().items():
        value = getattr(msg, name)
        base = kind.split('<')[-1].split('[')[0].rstrip('>').split(',')[0]
        if base in _FLOAT_TYPES:
            yield path + name, np.asarray(value, dtype=np.float64).reshape(-1)
        elif '/' in base:
            if kind.startswith('sequence') or '[' in kind:
                if len(value) and _all_floats(value[0]):  # Point, Vector3, Quaternion: at once
                    names = list(value[0].get_fields_and_field_types())
                    table = np.array([[getattr(item, n) for n in names] for item in value])
                    if np.isfinite(table).all():
                        continue
                for index, item in enumerate(value):
                    yield from float_leaves(item, f'{path}{name}[{index}].')
            else:
                yield from float_leaves(value, f'{path}{name}.')


def _all_floats(msg):
    return all(kind in _FLOAT_TYPES for kind in msg.get_fields_and_field_types().values())


def field(msg, dotted):
    for part in dotted.split('.'):
        msg = getattr(msg, part)
    return msg


def finite_inputs(request, used):
    """Tell whether every float of the used request fields is finite."""
    for name in used:
        value = field(request, name)
        if isinstance(value, float):
            leaves = [np.array([value])]
        elif hasattr(value, 'get_fields_and_field_types'):
            leaves = [v for _, v in float_leaves(value)]
        elif len(value) and hasattr(value[0], 'get_fields_and_field_types'):
            leaves = [v for item in value for _, v in float_leaves(item)]
        else:
            leaves = [np.asarray(value, dtype=np.float64).reshape(-1)]
        if not all(np.isfinite(v).all() for v in leaves):
            return False
    return True


def allowed_nan(request, response):
    """Return the output paths (prefixes) that may be NaN by docs/CONVENTIONS.md."""
    allowed = set()
    if isinstance(response, ProjectPoints.Response):
        for i, front in enumerate(response.in_front):
            if not front:
                allowed.update((f'u#{i}', f'v#{i}'))
    if isinstance(response, BackprojectPixels.Response):
        for i, ok in enumerate(response.converged):
            if not ok:
                allowed.add(f'points[{i}].')
    return allowed


def nonfinite_outputs(request, response):
    """Return the paths of non-finite outputs that the conventions do not allow."""
    allowed = allowed_nan(request, response)
    bad = []
    for path, values in float_leaves(response):
        if np.isfinite(values).all():
            continue
        for i in np.flatnonzero(~np.isfinite(values)):
            if f'{path}#{i}' in allowed or any(path.startswith(a) for a in allowed
                                               if a.endswith('.')):
                continue
            bad.append(f'{path}[{i}]={values[i]}' if values.size > 1 else
                       f'{path}={values[i]}')
            if len(bad) >= 3:
                return bad
    return bad


def item_inputs(request, path):
    """Return the request's items at the index an output path names (for a reproducer)."""
    match = re.match(r'\w+\[(\d+)\]', path)
    if not match:
        return ''
    index = int(match.group(1))
    shown = [f'{name}[{index}]={short(getattr(request, name)[index])}'
             for name, kind in request.get_fields_and_field_types().items()
             if kind.startswith('sequence') and len(getattr(request, name)) > index]
    return f' (input item {index}: {", ".join(shown)})' if shown else ''


def item_count_problems(request, response):
    """Return problems of output lengths that do not match the number of input items."""
    expect = {}
    if isinstance(response, ConvertRotation.Response):
        n = len(response.quaternions)
        expect = {'matrices': 9 * n, 'euler_angles': 3 * n, 'euler_angles_alternative': 3 * n,
                  'gimbal_lock': n, 'axes': n, 'angles': n, 'rotation_vectors': n}
        inputs = {'quaternion': len(request.quaternions), 'matrix': len(request.matrices) // 9,
                  'euler': len(request.euler_angles) // 3, 'axis_angle': len(request.axes),
                  'rotation_vector': len(request.rotation_vectors)}
        if request.input_type in inputs and n != inputs[request.input_type] and \
                inputs[request.input_type] > 0:
            return [f'{n} quaternions for {inputs[request.input_type]} input rotations']
        if n == 0:
            expect = {'matrices': len(response.matrices)}
    elif isinstance(response, ProjectPoints.Response):
        expect = dict.fromkeys(('u', 'v', 'depth', 'in_front', 'in_image'), len(request.points))
    elif isinstance(response, BackprojectPixels.Response):
        expect = dict.fromkeys(('points', 'converged'), len(request.u))
    elif isinstance(response, ComputeForwardKinematics.Response):
        n = len(response.joint_names)
        expect = {'out_of_limits': n}
        if request.include_jacobian:
            expect['jacobian'] = 6 * n
    elif isinstance(response, ComputeInverseKinematics.Response):
        states = [response.solution] + list(response.solutions)
        n = len(response.solution.name)
        problems = [f'{label} has {len(s.position)} positions for {len(s.name)} names'
                    for label, s in zip(['solution'] + [f'solutions[{i}]' for i in range(
                        len(response.solutions))], states) if len(s.position) != len(s.name)]
        if n == 0:
            problems.append('success=True without a solution')
        if request.all_solutions and not response.solutions:
            problems.append('all_solutions: success=True with no solutions')
        return problems
    return [f'{name} has {len(getattr(response, name))} entries, expected {count}'
            for name, count in expect.items() if len(getattr(response, name)) != count]


# -- shortening inputs for the report ------------------------------------------------------

def short(value, budget=6):
    """Describe a value compactly: long lists and strings are cut, default fields left out."""
    if hasattr(value, 'get_fields_and_field_types'):
        default = type(value)()
        parts = []
        for name in value.get_fields_and_field_types():
            v = getattr(value, name)
            if _equal(v, getattr(default, name)):
                continue
            parts.append(f'{name}={short(v, budget)}')
        return f'{type(value).__name__}({", ".join(parts)})'
    if isinstance(value, str):
        if len(value) > 40:
            return repr(value[:20]) + f'...({len(value)} chars)'
        return repr(value)
    if isinstance(value, (list, tuple, array.array, np.ndarray)):
        items = list(value)
        shown = ', '.join(short(v, budget) for v in items[:budget])
        more = f', ... ({len(items)} items)' if len(items) > budget else ''
        return f'[{shown}{more}]'
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    return repr(value)


def _equal(a, b):
    if isinstance(a, (list, tuple, array.array, np.ndarray)):
        return len(a) == len(b) and all(_equal(x, y) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, float):
        return a == b and math.copysign(1, a) == math.copysign(1, b) or (a != a and b != b)
    return a == b


# -- the processes under test ------------------------------------------------------------

def rss_kib(pid):
    try:
        for line in pathlib.Path(f'/proc/{pid}/status').read_text().splitlines():
            if line.startswith('VmRSS:'):
                return int(line.split()[1])
    except (OSError, ValueError):
        pass
    return None


class Unit:
    """One executable under test, restarted (in a fresh namespace) when it dies."""

    def __init__(self, executable, client, domain_id):
        self.executable = executable
        self.client = client
        self.domain_id = domain_id
        self.nodes = EXECUTABLES[executable]
        self.process = None
        self.deaths = 0
        self.start()

    def start(self):
        if self.process is not None:
            self.process.stop()
        self.process = rh.NodeProcess(self.executable, self.domain_id,
                                      namespace=rh.unique_namespace('fuzz'))
        for node in self.nodes:
            self.client.wait_for_service(ListParameters, self.param_service(node, 'list'),
                                         timeout=60.0)
        self.probes = {}
        self.client.spin_for(0.2)

    @property
    def namespace(self):
        return self.process.namespace

    def name(self, relative):
        return self.process.name(relative)

    def param_service(self, node, what):
        return f'{self.namespace}/{node}/{what}_parameters'

    def alive(self):
        return self.process.process.poll() is None

    def exit_text(self):
        log = self.process.log()
        code = self.process.process.poll()
        tail = log.strip().splitlines()[-3:]
        return f'process died (exit {code}): ' + ' | '.join(t.strip()[:200] for t in tail)

    def rss(self):
        return rss_kib(self.process.process.pid)

    def call(self, srv_type, relative_or_abs, request, timeout=TIMEOUT):
        """Return (response or None, seconds); None when no answer came within timeout."""
        name = relative_or_abs if relative_or_abs.startswith('/') else self.name(relative_or_abs)
        begin = time.perf_counter()
        try:
            answer = self.client.call(srv_type, name, request, timeout=timeout)
        except TimeoutError:
            answer = None
        return answer, time.perf_counter() - begin

    def discover(self):
        """Return ({service name: type}, {topic: type}) the nodes serve and subscribe."""
        node = self.client.node
        services, topics = {}, {}
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline:
            services, topics = {}, {}
            for name in self.nodes:
                try:
                    for srv, types in node.get_service_names_and_types_by_node(
                            name, self.namespace):
                        base = srv.rsplit('/', 1)[-1]
                        if base not in PARAM_SERVICES:
                            services[srv] = types[0]
                    for topic, types in node.get_subscriber_names_and_types_by_node(
                            name, self.namespace):
                        if topic not in ('/parameter_events', '/clock'):
                            topics[topic] = types[0]
                except Exception:  # the node is not discovered yet
                    services = {}
                    break
            if services:
                self.client.spin_for(0.5)  # a little longer: every entity of the nodes
                return services, topics
            self.client.spin_for(0.2)
        return services, topics


# -- results -------------------------------------------------------------------------------

class Result:
    """Counts and failure examples of one target."""

    def __init__(self, target, kind):
        self.target, self.kind = target, kind
        self.inputs = self.accepted = self.rejected = self.failures = 0
        self.max_time = 0.0
        self.rss_before = self.rss_after = None
        self.examples = []
        self.notes = []
        self.shared_rss = False  # the growth of all the parameters of a node together

    def add(self, outcome, seconds=0.0, problem='', shown=''):
        self.inputs += 1
        self.max_time = max(self.max_time, seconds)
        if outcome == 'failure':
            self.failures += 1
            if len(self.examples) < MAX_EXAMPLES:
                self.examples.append((problem, shown))
        elif outcome == 'accepted':
            self.accepted += 1
        else:
            self.rejected += 1

    def rss_growth(self):
        if self.rss_before is None or self.rss_after is None:
            return 'n/a'
        return f'{(self.rss_after - self.rss_before) / 1024:+.1f} MiB'


def judge(request, response, used):
    """Return (outcome, problem) of a service answer."""
    if not response.success:
        n = len(response.message)
        if n == 0:
            return 'failure', 'success=False with an empty message'
        if n > MAX_MESSAGE:
            return 'failure', (f'success=False with a message of {n} characters: '
                               f'{response.message[:120]!r}...')
        return 'rejected', ''
    problems = []
    if finite_inputs(request, used):
        bad = nonfinite_outputs(request, response)
        if bad:
            problems.append('success=True with non-finite output(s) for finite input: '
                            + ', '.join(bad) + item_inputs(request, bad[0]))
    problems += item_count_problems(request, response)
    if problems:
        return 'failure', '; '.join(problems)
    return 'accepted', ''


# -- the fuzzer --------------------------------------------------------------------------

class Fuzzer:

    def __init__(self, args, domain_id):
        self.args = args
        self.domain_id = domain_id
        self.client = rh.Client(domain_id, name='pose_tools_fuzz')
        self.results = []
        self.not_fuzzed = []
        self.unset = {}  # (namespace, node): parameters declared without a value

    def close(self):
        self.client.close()

    def log(self, text):
        print(f'fuzz: {text}', flush=True)

    def wanted(self, target):
        return not self.args.target or self.args.target == target or \
            (self.args.target.endswith('*') and target.startswith(self.args.target[:-1]))

    # -- context: what a valid input is for the node's current configuration ----------

    def context(self, unit):
        ctx = {}
        if 'dh_pose_publisher' in unit.nodes:
            values = self.get_parameters(unit, 'dh_pose_publisher', ['joint_names',
                                                                     'base_frame'])
            if values and values[0].type == ParameterType.PARAMETER_STRING_ARRAY:
                ctx['joint_names'] = list(values[0].string_array_value)
            if values and values[1].type == ParameterType.PARAMETER_STRING:
                ctx['base_frame'] = values[1].string_value
        return ctx

    def get_parameters(self, unit, node, names):
        """
        Return the ParameterValues of ``names`` (NOT_SET for a declared one without a value).

        rclpy's get_parameters answers nothing at all when one name has no value, so those
        names are asked for one by one (and remembered).
        """
        unset = self.unset.setdefault((unit.namespace, node), set())
        service = unit.param_service(node, 'get')
        batch = [n for n in names if n not in unset]
        values = {}
        if batch:
            answer, _ = unit.call(GetParameters, service, GetParameters.Request(names=batch))
            if answer is None:
                return None
            if len(answer.values) == len(batch):
                values.update(zip(batch, answer.values))
        for name in names:
            if name in values:
                continue
            answer, _ = unit.call(GetParameters, service, GetParameters.Request(names=[name]))
            if answer is None:
                return None
            if answer.values:
                values[name] = answer.values[0]
                unset.discard(name)
            else:
                values[name] = ParameterValue(type=ParameterType.PARAMETER_NOT_SET)
                unset.add(name)
        return [values[n] for n in names]

    # -- health: a valid request to each node of the unit --------------------------------

    def health(self, unit, nodes=None):
        """Return '' when the unit is alive and answers a valid request of each node."""
        if not unit.alive():
            return unit.exit_text()
        probes = []
        nodes = nodes or unit.nodes
        ctx = self.context(unit) if 'dh_pose_publisher' in nodes else {}
        if 'rotation_converter' in nodes:
            probes.append((ConvertRotation, 'convert_rotation', ConvertRotation.Request(
                input_type='quaternion', quaternions=[Quaternion(w=1.0)])))
        if 'dh_pose_publisher' in nodes:
            names = ctx.get('joint_names', [])
            request = ComputeForwardKinematics.Request(
                joint_state=JointState(name=names, position=[0.1] * len(names)))
            probes.append((ComputeForwardKinematics, 'compute_fk', request))
        if 'camera_projector' in nodes:
            probes.append((ProjectPoints, 'project_points', ProjectPoints.Request(
                points=[Point(x=0.0, y=0.0, z=0.5)])))
            probes.append((GetCameraModel, 'get_camera_model', GetCameraModel.Request()))
        for srv_type, name, request in probes:
            answer, seconds = unit.call(srv_type, name, request)
            if answer is None:
                return (unit.exit_text() if not unit.alive() else
                        f'{name} did not answer a valid request within {TIMEOUT:.0f} s')
            outcome, problem = judge(request, answer, USED[srv_type](request))
            if outcome == 'failure':
                return f'{name} answered a valid request badly: {problem}'
        return ''

    # -- services --------------------------------------------------------------------

    def fuzz_service(self, unit, service, type_string, label):
        srv_type, generate, used, _ = SERVICES[type_string]
        relative = service.rsplit('/', 1)[-1]
        result = Result(label, 'service')
        ctx = self.context(unit)
        result.rss_before = unit.rss()
        indices = range(self.args.count) if self.args.index is None else [self.args.index]
        for index in indices:
            g = Gen(self.args.seed, label, index)
            request = generate(g, ctx)
            answer, seconds = unit.call(srv_type, relative, request)
            if self.args.index is not None:
                print(f'request #{index}: {short(request, 12)}\nanswer: '
                      f'{short(answer, 12) if answer is not None else None}')
            if answer is None or not unit.alive():
                problem = (unit.exit_text() if not unit.alive() else
                           f'no answer within {TIMEOUT:.0f} s')
                result.add('failure', seconds, problem, f'#{index}: {short(request)}')
                self.log(f'{label}: {problem}; restarting')
                result.notes.append(f'input #{index}: {problem[:200]}')
                unit.deaths += 0 if unit.alive() else 1
                unit.start()
                ctx = self.context(unit)
                result.rss_before = None  # a new process: the growth is not comparable
                continue
            outcome, problem = judge(request, answer, used(request))
            if self.args.index is not None:
                print(f'{outcome}: {problem}' if problem else outcome)
            result.add(outcome, seconds, problem,
                       f'#{index}: {short(request)}' if outcome == 'failure' else '')
        result.rss_after = unit.rss()
        return result

    # -- topics ----------------------------------------------------------------------

    def probe_topic(self, unit, topic_type, probe_index):
        """Return '' when the unit still answers and (dh) still publishes; else the problem."""
        problem = self.health(unit)
        if problem:
            return problem
        if topic_type is JointState:
            probes = unit.probes
            if 'pose' not in probes:
                probes['pose'] = rh.Subscription(self.client, PoseStamped,
                                                 unit.name('end_effector_pose'))
                probes['pub'] = self.topic_publisher(unit, unit.name('joint_states'), JointState)
                self.client.spin_until(
                    lambda: probes['pose']._sub.get_publisher_count() > 0, 10.0)
            names = self.context(unit).get('joint_names', [])
            stamp = Time(sec=1_000_000 + probe_index, nanosec=probe_index % 1000)
            probes['pub'].publish(JointState(header=Header(stamp=stamp), name=names,
                                             position=[0.2] * len(names)))
            seen = lambda: any(m.header.stamp == stamp for m in probes['pose'].messages)  # noqa
            ok = self.client.spin_until(seen, 5.0)
            probes['pose'].messages.clear()
            if not ok:
                return 'no end_effector_pose within 5 s of a valid joint state'
            age = time.monotonic() - probes.get('diagnostics_at', probes['start'])
            if age > 5.0:
                return f'no /diagnostics from the node for {age:.1f} s'
        return ''

    def watch_diagnostics(self, unit):
        probes = unit.probes
        probes['start'] = time.monotonic()
        if 'diag_sub' in probes:
            return
        prefix = f'{unit.namespace}/dh_pose_publisher'

        def on_diagnostics(msg):
            for status in msg.status:
                if status.name.startswith(prefix):
                    probes['diagnostics_at'] = time.monotonic()
                    probes['diagnostics'] = {kv.key: kv.value for kv in status.values}
        probes['diag_sub'] = self.client.node.create_subscription(
            DiagnosticArray, '/diagnostics', on_diagnostics, 10)

    def topic_publisher(self, unit, topic, topic_type):
        key = ('topic', topic)
        if key not in unit.probes:
            qos = QoSProfile(depth=1000)
            publisher = self.client.node.create_publisher(topic_type, topic, qos)
            unit.probes[key] = publisher
            self.client.spin_until(lambda: publisher.get_subscription_count() > 0, 10.0)
            self.client.spin_for(0.2)
        return unit.probes[key]

    def fuzz_topic(self, unit, topic, type_string, label):
        topic_type, generate = TOPICS[type_string]
        relative = topic.rsplit('/', 1)[-1]
        result = Result(label, 'topic')
        self.watch_diagnostics(unit)
        ctx = self.context(unit)
        result.rss_before = unit.rss()
        count = self.args.count
        isolations = 0
        probe_index = 0
        for first in range(0, count, BURST):
            burst = []
            publisher = self.topic_publisher(unit, unit.name(relative), topic_type)
            for index in range(first, min(first + BURST, count)):
                g = Gen(self.args.seed, label, index)
                msg = generate(g, ctx)
                burst.append((index, msg, 'rejected' if g.hostile else 'accepted'))
                publisher.publish(msg)
                if index % 10 == 0:
                    self.client.executor.spin_once(timeout_sec=0.0)
            probe_index += 1
            begin = time.perf_counter()
            problem = self.probe_topic(unit, topic_type, probe_index)
            seconds = time.perf_counter() - begin
            if not problem:
                for index, msg, label_ in burst:
                    result.add(label_, seconds)
                continue
            self.log(f'{label}: after messages #{burst[0][0]}-#{burst[-1][0]}: {problem}')
            culprit = None
            if isolations < MAX_ISOLATIONS:
                isolations += 1
                culprit = self.isolate(unit, relative, topic_type, burst, probe_index)
            else:
                unit.start()
                self.watch_diagnostics(unit)
            ctx = self.context(unit)
            result.rss_before = None
            bad = culprit[0] if culprit else len(burst) - 1
            for position, (index, msg, label_) in enumerate(burst):
                if position == bad:
                    where = ('' if culprit else
                             f' (not reproduced alone: the burst #{burst[0][0]}-#{index})')
                    result.add('failure', seconds, (culprit[1] if culprit else problem)
                               + where, f'#{index}: {short(msg)}')
                else:
                    result.add(label_, seconds)
        if 'diagnostics' in unit.probes and topic_type is JointState:
            d = unit.probes['diagnostics']
            result.notes.append('node diagnostics at the end: ' + ', '.join(
                f'{k} {d.get(k, "?")}' for k in ('received', 'published', 'dropped')))
        result.rss_after = unit.rss()
        return result

    def isolate(self, unit, relative, topic_type, burst, probe_index):
        """Replay a burst one message at a time on a fresh process; return (position, problem)."""
        unit.start()
        self.watch_diagnostics(unit)
        for position, (index, msg, _) in enumerate(burst):
            publisher = self.topic_publisher(unit, unit.name(relative), topic_type)
            publisher.publish(msg)
            self.client.spin_for(0.01)
            problem = self.probe_topic(unit, topic_type, 100_000 + probe_index * 1000 + position)
            if problem:
                self.log(f'  isolated: message #{index}: {problem}')
                unit.start()
                self.watch_diagnostics(unit)
                return position, problem
        return None

    # -- parameters ------------------------------------------------------------------

    def describe(self, unit, node):
        answer, _ = unit.call(ListParameters, unit.param_service(node, 'list'),
                              ListParameters.Request())
        if answer is None:
            return []
        names = sorted(answer.result.names)
        answer, _ = unit.call(DescribeParameters, unit.param_service(node, 'describe'),
                              DescribeParameters.Request(names=names))
        return list(answer.descriptors) if answer is not None else []

    def fuzz_parameters(self, unit, node, prefix):
        """Fuzz every parameter of ``node``: one entry per parameter per SetParameters call."""
        descriptors = self.describe(unit, node)
        if not descriptors:
            self.not_fuzzed.append(f'{prefix}{node} parameters: list/describe_parameters did '
                                   'not answer')
        labels = {d.name: f'{prefix}{node}.' + d.name.replace(unit.namespace + '/', '<ns>/')
                  for d in descriptors}
        descriptors = [d for d in descriptors if self.wanted(labels[d.name])]
        if not descriptors:
            return []
        names = [d.name for d in descriptors]
        writable = [d.name for d in descriptors if not d.read_only]
        results = {name: Result(labels[name], 'parameter') for name in names}
        current = self.get_parameters(unit, node, names)
        vocab = vocabulary(descriptors, current)
        rss_before, pid = unit.rss(), unit.process.process.pid
        for round_ in range(self.args.count):
            entries = []
            for d, value in zip(descriptors, current):
                g = Gen(self.args.seed, labels[d.name], round_)
                entries.append(ParameterMsg(name=d.name,
                                            value=parameter_value(g, d, value, vocab)))
            answer, seconds = unit.call(SetParameters, unit.param_service(node, 'set'),
                                        SetParameters.Request(parameters=entries))
            readback = self.get_parameters(unit, node, names) if answer is not None else None
            if answer is None:
                problem = (unit.exit_text() if not unit.alive() else
                           f'no answer to set_parameters within {TIMEOUT:.0f} s')
            elif readback is None:
                problem = (unit.exit_text() if not unit.alive() else
                           f'no answer to get_parameters within {TIMEOUT:.0f} s')
            elif len(answer.results) != len(entries):
                problem = f'{len(answer.results)} results for {len(entries)} entries'
            else:
                problem = self.health(unit, [node])
            if problem:
                # The process died, hung or stopped answering valid requests: find the entry.
                state = '; '.join(f'{n} = {short_value(v)}' for n, v in zip(names, current)
                                  if n in writable)
                culprit = self.isolate_parameters(unit, node, names, writable, current,
                                                  entries)
                self.log(f'{prefix}{node} parameters, round {round_}: {problem}'
                         + (f' (isolated: {culprit[0]})' if culprit else ' (not isolated)'))
                blamed = culprit[0] if culprit else entries[-1].name
                answered = (list(answer.results) if answer is not None and
                            len(answer.results) == len(entries) else [None] * len(entries))
                for entry, res in zip(entries, answered):
                    if entry.name != blamed:  # the node's own verdict on the other entries
                        results[entry.name].add('accepted' if res is not None and
                                                res.successful else 'rejected', seconds)
                        continue
                    text = (f'{culprit[1]}' if culprit else
                            f'{problem} (not reproduced entry by entry: charged to the last '
                            'entry of the round)')
                    results[entry.name].add(
                        'failure', seconds, text,
                        f'round {round_}: {entry.name} = {short_value(entry.value)}, set on '
                        f'the state {state}'[:3000])
                if unit.process.process.pid != pid:
                    rss_before, pid = None, unit.process.process.pid
                current = self.get_parameters(unit, node, names) or current
                continue
            for entry, res, before, after in zip(entries, answer.results, current, readback):
                problem = ''
                if res.successful:
                    if not same_value(after, entry.value):
                        problem = (f'accepted, but reads back {short_value(after)}')
                    outcome = 'accepted'
                else:
                    if not res.reason:
                        problem = 'rejected with an empty reason'
                    elif len(res.reason) > MAX_MESSAGE:
                        problem = (f'rejected with a reason of {len(res.reason)} characters: '
                                   f'{res.reason[:120]!r}...')
                    if not same_value(after, before):
                        problem = (problem + '; ' if problem else '') + (
                            f'rejected ({res.reason[:100]!r}), but the value changed from '
                            f'{short_value(before)} to {short_value(after)}')
                    outcome = 'rejected'
                results[entry.name].add('failure' if problem else outcome, seconds, problem,
                                        f'round {round_}: {entry.name} = '
                                        f'{short_value(entry.value)}' if problem else '')
            current = readback
        rss_after = unit.rss()
        for r in results.values():
            r.rss_before, r.rss_after = rss_before, rss_after
            r.shared_rss = True
        return list(results.values())

    def isolate_parameters(self, unit, node, names, writable, before, entries):
        """
        Replay one round entry by entry; return (name, problem) or None.

        The process (restarted only when it died or hangs) first gets the values of before
        the round back (atomically), so the entries meet the state they met in the run; it is
        left in that state afterwards.
        """
        if not unit.alive() or not self.restore(unit, node, names, writable, before):
            unit.start()
            if not self.restore(unit, node, names, writable, before):
                return None
        culprit = None
        if not self.health(unit, [node]):
            for entry in entries:
                answer, _ = unit.call(SetParameters, unit.param_service(node, 'set'),
                                      SetParameters.Request(parameters=[entry]))
                trouble = self.health(unit, [node]) if answer is not None else (
                    unit.exit_text() if not unit.alive() else
                    f'no answer to set_parameters within {TIMEOUT:.0f} s')
                if trouble:
                    culprit = entry.name, trouble
                    break
        if not unit.alive() or not self.restore(unit, node, names, writable, before) or \
                self.health(unit, [node]):
            unit.start()
        return culprit

    def restore(self, unit, node, names, writable, values):
        """Set the writable parameters to ``values`` in one atomic call; tell whether it did."""
        restore = [ParameterMsg(name=n, value=v) for n, v in zip(names, values)
                   if n in writable and v.type != ParameterType.PARAMETER_NOT_SET]
        answer, _ = unit.call(SetParametersAtomically,
                              unit.param_service(node, 'set') + '_atomically',
                              SetParametersAtomically.Request(parameters=restore))
        return answer is not None and answer.result.successful

    # -- the run -----------------------------------------------------------------------

    def run(self):
        for executable in self.args.executables:
            prefix = f'{executable}: ' if executable == 'pose_tools_suite' else ''
            unit = Unit(executable, self.client, self.domain_id)
            try:
                self.fuzz_unit(unit, executable, prefix)
            finally:  # also on Ctrl-C or a bug here: no node process is left behind
                unit.process.stop()
            if 'Traceback' in unit.process.log():
                self.not_fuzzed.append(f'{executable}: its log has a Traceback '
                                       f'({unit.process.log_path})')

    def fuzz_unit(self, unit, executable, prefix):
        """Fuzz every service, topic and parameter of one running executable."""
        services, topics = unit.discover()
        self.log(f'{executable} in {unit.namespace}: services '
                 f'{", ".join(s.rsplit("/", 1)[-1] for s in services) or "none"}; topics '
                 f'{", ".join(t.rsplit("/", 1)[-1] for t in topics) or "none"}')
        for service, type_string in sorted(services.items()):
            label = prefix + service.rsplit('/', 1)[-1]
            if not self.wanted(label):
                continue
            if type_string not in SERVICES:
                self.not_fuzzed.append(f'{label} ({type_string}): no generator')
                continue
            self.timed(label, lambda: [self.fuzz_service(unit, service, type_string,
                                                         label)])
        for topic, type_string in sorted(topics.items()):
            label = prefix + 'topic ' + topic.rsplit('/', 1)[-1]
            if not self.wanted(label):
                continue
            if type_string not in TOPICS:
                self.not_fuzzed.append(f'{label} ({type_string}): no generator')
                continue
            self.timed(label, lambda: [self.fuzz_topic(unit, topic, type_string, label)])
        for node in unit.nodes:
            self.timed(f'{prefix}{node} parameters',
                       lambda: self.fuzz_parameters(unit, node, prefix))

    def timed(self, label, fuzz):
        begin = time.monotonic()
        results = fuzz()
        self.results += results
        total = sum(r.inputs for r in results)
        failures = sum(r.failures for r in results)
        self.log(f'{label}: {total} inputs, {failures} failures, '
                 f'{time.monotonic() - begin:.1f} s')


# -- topic inputs ---------------------------------------------------------------------

def joint_state_message(g, ctx):
    names = list(ctx.get('joint_names') or ['joint1', 'joint2', 'joint3'])
    msg = JointState(header=Header(stamp=g.stamp(), frame_id=g.string(('', 'base'))))
    chosen = list(names)
    if g.chance(0.3):  # a partial state: the node merges states by name
        chosen = g.r.sample(names, g.r.randint(0, len(names)))
    if g.mode != 'valid':
        if g.chance(0.2):
            chosen += [g.string(('extra', names[0] if names else 'j'))
                       for _ in range(g.r.randint(1, 4))]
        if g.chance(0.1):
            g.hostile = True
            chosen = chosen + chosen[:1]  # a duplicate name
        if g.chance(0.03):
            chosen += [f'u{i}' for i in range(g.big(100, MAX_ITEMS))]
    if g.chance(0.05):
        chosen = []
    msg.name = chosen
    msg.position = g.floats(g.count_off(len(chosen)), scale=2.0)
    if g.chance(0.2):
        msg.velocity = g.floats(g.count_off(len(chosen)))
        msg.effort = g.floats(g.r.randint(0, 10))
    return msg


def camera_info_message(g, ctx):
    return camera_info(g)


TOPICS = {
    'sensor_msgs/msg/JointState': (JointState, joint_state_message),
    'sensor_msgs/msg/CameraInfo': (CameraInfo, camera_info_message),
}


def type_name(srv_type):
    module = srv_type.__module__.split('.')
    return f'{module[0]}/srv/{srv_type.__name__}'


# -- parameter values -----------------------------------------------------------------

_VALUE_FIELDS = {
    ParameterType.PARAMETER_BOOL: 'bool_value',
    ParameterType.PARAMETER_INTEGER: 'integer_value',
    ParameterType.PARAMETER_DOUBLE: 'double_value',
    ParameterType.PARAMETER_STRING: 'string_value',
    ParameterType.PARAMETER_BYTE_ARRAY: 'byte_array_value',
    ParameterType.PARAMETER_BOOL_ARRAY: 'bool_array_value',
    ParameterType.PARAMETER_INTEGER_ARRAY: 'integer_array_value',
    ParameterType.PARAMETER_DOUBLE_ARRAY: 'double_array_value',
    ParameterType.PARAMETER_STRING_ARRAY: 'string_array_value',
}
INT_EDGES = (0, 1, -1, 2, 3, 7, 100, 640, 480, 2 ** 20, 2 ** 20 + 1, 2 ** 31 - 1, 2 ** 31,
             2 ** 32, -2 ** 31, 2 ** 63 - 1, -2 ** 63, 10 ** 4, 10 ** 6)


def vocabulary(descriptors, values):
    """Words the valid string values are likely made of: current values, description words."""
    words = set()
    for d, v in zip(descriptors, values):
        if v.type == ParameterType.PARAMETER_STRING:
            words.add(v.string_value)
        if v.type == ParameterType.PARAMETER_STRING_ARRAY:
            words.update(v.string_array_value)
        words.update(re.findall(r'[A-Za-z_][A-Za-z0-9_]{1,30}', d.description))
    words.update(SEQUENCES)
    words.update(DISTORTION)
    return sorted(w for w in words if w)


def parameter_value(g, descriptor, current, vocab):
    """Return a ParameterValue: mostly the parameter's type, sometimes another one."""
    kind = descriptor.type or current.type
    if g.chance(0.2) or kind == ParameterType.PARAMETER_NOT_SET:
        kind = g.choice(sorted(_VALUE_FIELDS) + [ParameterType.PARAMETER_NOT_SET])
    value = ParameterValue(type=kind)
    if kind == ParameterType.PARAMETER_NOT_SET:
        return value
    same = kind == current.type
    old = getattr(current, _VALUE_FIELDS[kind]) if same else None
    if kind == ParameterType.PARAMETER_BOOL:
        value.bool_value = g.chance(0.5)
    elif kind == ParameterType.PARAMETER_INTEGER:
        value.integer_value = (old + g.choice((-1, 1, 0, 2, -2)) if same and g.chance(0.4)
                               else g.choice(INT_EDGES) if g.chance(0.6)
                               else g.r.randint(-2 ** 63, 2 ** 63 - 1))
        value.integer_value = max(-2 ** 63, min(2 ** 63 - 1, value.integer_value))
    elif kind == ParameterType.PARAMETER_DOUBLE:
        if same and g.chance(0.5):
            value.double_value = old * g.r.uniform(0.5, 2.0) + g.r.gauss(0, 0.1)
        else:
            value.double_value = g.value(10.0)
    elif kind == ParameterType.PARAMETER_STRING:
        value.string_value = g.string(vocab)
    elif kind == ParameterType.PARAMETER_DOUBLE_ARRAY:
        value.double_array_value = double_array(g, list(old) if same else None)
    elif kind == ParameterType.PARAMETER_STRING_ARRAY:
        value.string_array_value = string_array(g, list(old) if same else None, vocab)
    elif kind == ParameterType.PARAMETER_INTEGER_ARRAY:
        value.integer_array_value = [g.choice(INT_EDGES) for _ in range(g.size(3) % 100)]
    elif kind == ParameterType.PARAMETER_BOOL_ARRAY:
        value.bool_array_value = [g.chance(0.5) for _ in range(g.size(3) % 100)]
    elif kind == ParameterType.PARAMETER_BYTE_ARRAY:
        value.byte_array_value = [bytes([g.r.randrange(256)]) for _ in range(g.size(3) % 100)]
    return value


def double_array(g, old):
    if old is None or g.chance(0.2):
        return g.floats(g.size(3) if g.chance(0.7) else g.r.randint(0, 12), scale=2.0)
    values = list(old)
    kind = g.r.randrange(6)
    if kind <= 1 and values:  # the same length, perturbed
        values = [v + g.r.gauss(0, 0.2) for v in values]
    elif kind == 2 and values:  # one value replaced by an edge or hostile one
        values[g.r.randrange(len(values))] = g.value() if g.mode != 'valid' else \
            g.choice(EDGE_FLOATS)
    elif kind == 3:  # one value more or less
        values = values[:-1] if values and g.chance(0.5) else values + [g.value()]
    elif kind == 4:
        values = [] if g.chance(0.8) else [g.value() for _ in range(g.big(1, MAX_ITEMS))]
    return values


def string_array(g, old, vocab):
    if old is None or g.chance(0.2):
        return [g.string(vocab) for _ in range(g.size(3) % 50)]
    values = list(old)
    kind = g.r.randrange(7)
    if kind == 0:
        g.r.shuffle(values)
    elif kind == 1 and values:
        values[g.r.randrange(len(values))] = g.string(vocab)
    elif kind == 2:
        values = values + values[:1]
    elif kind == 3:
        values = values[:-1]
    elif kind == 4:
        values = [] if g.chance(0.7) else [f'j{i}' for i in range(g.big(1, MAX_ITEMS))]
    elif kind == 5 and values:
        values[g.r.randrange(len(values))] = g.choice(('', ' ', '\u200b', 'é' * 300,
                                                       'x' * MAX_CHARS))
    return values


def short_value(value):
    if value.type == ParameterType.PARAMETER_NOT_SET:
        return 'NOT_SET'
    kind = _VALUE_FIELDS[value.type].replace('_value', '')
    return f'{kind} {short(getattr(value, _VALUE_FIELDS[value.type]))}'


def same_value(a, b):
    if a.type != b.type:
        return False
    if a.type == ParameterType.PARAMETER_NOT_SET:
        return True
    return _equal(getattr(a, _VALUE_FIELDS[a.type]), getattr(b, _VALUE_FIELDS[b.type]))


# -- the report -------------------------------------------------------------------------

def report(results, seed, count, seconds, not_fuzzed):
    failures = sum(r.failures for r in results)
    lines = [
        '## Fuzzing (make fuzz)', '',
        f'`bench/fuzz.py`: {len(results)} targets, {count:,} inputs each (`FUZZ_COUNT`), seed '
        f'{seed} (`FUZZ_SEED`), {sum(r.inputs for r in results):,} inputs in {seconds / 60:.1f} '
        f'min; **{failures} failures** (goal 0). Real node processes on loopback; services '
        'answer within 10 s with `success=True` and finite outputs for finite inputs (NaN only '
        'where docs/CONVENTIONS.md says so), or `success=False` with a message of 1 to 1,000 '
        'characters; a rejected parameter entry keeps its value and has a reason (1 to 1,000 '
        'characters), an accepted one reads back; after each burst of 100 topic messages the '
        'process is alive, answers a valid request and (dh_pose_publisher) still publishes '
        '`end_effector_pose` and `/diagnostics`. Topic messages are counted accepted / rejected '
        'by what the generator meant them to be (the node does not answer a message).', '',
        '| target | kind | inputs | accepted | rejected | failures | max answer (ms) | '
        'RSS growth |',
        '| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |']
    for r in results:
        fail = f'**{r.failures}**' if r.failures else '0'
        mark = ' (node)' if r.shared_rss else ''
        lines.append(f'| {r.target} | {r.kind} | {r.inputs:,} | {r.accepted:,} | '
                     f'{r.rejected:,} | {fail} | {r.max_time * 1000:.1f} | '
                     f'{r.rss_growth()}{mark} |')
    lines += ['', 'RSS growth: VmRSS of the node process after the target minus before it; '
              '"(node)": all the parameters of one node are fuzzed together, so the figure is '
              'theirs together; n/a: the process was restarted during the target.', '']
    if not_fuzzed:
        lines += ['Not fuzzed: ' + '; '.join(not_fuzzed), '']
    failing = [r for r in results if r.failures]
    if failing:
        lines += ['### Failure examples', '',
                  f'Up to {MAX_EXAMPLES} per target, inputs shortened. Reproduce a service input '
                  f'with `scripts/ros_env.sh .venv/bin/python bench/fuzz.py --seed {seed} '
                  '--target "<target>" --index <n>`.', '']
        for r in failing:
            lines.append(f'#### {r.target} ({r.failures} failures)')
            lines.append('')
            for problem, shown in r.examples:
                text = shown if len(shown) < 700 else shown[:700] + '...'
                lines.append(f'- {problem.strip()[:600]}  \n  `{text.replace("`", "")}`')
            lines.append('')
    notes = [(r.target, n) for r in results for n in r.notes]
    if notes:
        lines += ['Notes: ' + '; '.join(f'{t}: {n}' for t, n in notes[:40]), '']
    return '\n'.join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--count', type=int, default=int(os.environ.get('FUZZ_COUNT', 10000)),
                        help='inputs per target (FUZZ_COUNT, default 10000)')
    parser.add_argument('--seed', type=int, default=int(os.environ['FUZZ_SEED']) if
                        os.environ.get('FUZZ_SEED') else None, help='FUZZ_SEED; default random')
    parser.add_argument('--out', type=pathlib.Path, default=HERE / 'results',
                        help='directory of fuzz.md (default bench/results)')
    parser.add_argument('--executables', nargs='+', default=list(EXECUTABLES),
                        choices=list(EXECUTABLES))
    parser.add_argument('--target', help='fuzz only this target (a trailing * matches a prefix)')
    parser.add_argument('--index', type=int, help='with --target: send only input number N')
    parser.add_argument('--jobs', type=int, default=int(os.environ.get('FUZZ_JOBS', 2)),
                        help='executables fuzzed in parallel (FUZZ_JOBS, default 2)')
    parser.add_argument('--json', type=pathlib.Path, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.seed is None:
        args.seed = int.from_bytes(os.urandom(4), 'little')
    domain_id = int(os.environ.get('ROS_DOMAIN_ID', '64'))
    if os.environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE') != 'LOCALHOST':
        raise SystemExit('fuzz: run through scripts/ros_env.sh (ROS_AUTOMATIC_DISCOVERY_RANGE)')
    print(f'fuzz: seed {args.seed} (FUZZ_SEED), {args.count} inputs per target, ROS domain '
          f'{domain_id}', flush=True)
    signal.signal(signal.SIGTERM, _interrupt)  # rclpy takes SIGINT; SIGTERM stops a run too
    begin = time.monotonic()
    if args.jobs > 1 and len(args.executables) > 1 and args.index is None and not args.json:
        results, not_fuzzed = run_jobs(args)
    else:
        fuzzer = Fuzzer(args, domain_id)
        try:
            fuzzer.run()
        finally:
            fuzzer.close()
        results, not_fuzzed = fuzzer.results, fuzzer.not_fuzzed
    seconds = time.monotonic() - begin
    if args.json:
        args.json.write_text(json.dumps({'results': [r.__dict__ for r in results],
                                         'not_fuzzed': not_fuzzed}))
        return 0
    failures = sum(r.failures for r in results)
    if args.index is None:
        args.out.mkdir(parents=True, exist_ok=True)
        path = args.out / 'fuzz.md'
        path.write_text(report(results, args.seed, args.count, seconds, not_fuzzed) + '\n')
        print(f'fuzz: wrote {path}')
    print(f'fuzz: {failures} failures in {sum(r.inputs for r in results)} inputs of '
          f'{len(results)} targets, {seconds:.0f} s (seed {args.seed})', flush=True)
    return 0


def _interrupt(signum, frame):
    raise KeyboardInterrupt(f'signal {signum}')


def _run_jobs(args, pending, running, done, tmp):
    while pending or running:
        while pending and len(running) < args.jobs:
            executable = pending.pop(0)
            out = tmp / f'{executable}_{os.getpid()}.json'
            command = [sys.executable, str(pathlib.Path(__file__).resolve()), '--count',
                       str(args.count), '--seed', str(args.seed), '--executables', executable,
                       '--json', str(out)] + (['--target', args.target] if args.target else [])
            running.append((executable, out, subprocess.Popen(command)))
        time.sleep(0.2)
        for item in list(running):
            if item[2].poll() is not None:
                running.remove(item)
                done[item[0]] = item


def run_jobs(args):
    """Fuzz the executables in ``args.jobs`` parallel processes (longest first); merge."""
    order = sorted(args.executables, key=lambda e: -len(EXECUTABLES[e]))
    pending, running, done = list(order), [], {}
    tmp = ROOT / 'build' / 'fuzz_jobs'
    tmp.mkdir(parents=True, exist_ok=True)
    try:
        _run_jobs(args, pending, running, done, tmp)
    except BaseException:  # Ctrl-C: each job stops its node processes on SIGTERM
        for _, _, process in running:
            process.terminate()
        for _, _, process in running:
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
        raise
    results, not_fuzzed = [], []
    for executable in args.executables:
        _, out, process = done[executable]
        if process.returncode != 0 or not out.exists():
            not_fuzzed.append(f'{executable}: the fuzz process failed (exit '
                              f'{process.returncode})')
            continue
        data = json.loads(out.read_text())
        out.unlink()
        for fields in data['results']:
            result = Result(fields['target'], fields['kind'])
            result.__dict__.update(fields)
            results.append(result)
        not_fuzzed += data['not_fuzzed']
    return results, not_fuzzed


if __name__ == '__main__':
    sys.exit(main())
