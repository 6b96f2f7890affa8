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
``make demo``: start the pose_tools nodes, show what they answer and draw two pictures.

Starts each executable from the installed package (as ``ros2 run`` does), calls its services from
this separate rclpy process and prints requests and answers the way ``ros2 service call`` and
``ros2 topic echo`` show them (requests with only the fields given, number lists on one line).
Then it draws what the camera sees of the arm's sweep and the arm in 3-D (scripts/
demo_pictures.py) into ``demo/`` and prints the paths. Last, a URDF arm: dh_pose_publisher on
the Franka Panda's public URDF (test/data/urdf/panda.urdf), its compute_fk, compute_ik and
robot_state_publisher-style TF. Then a hand-eye calibration of simulated samples
(scripts/demo_hand_eye.py). Run through scripts/ros_env.sh (DDS on
loopback only)::

    scripts/demo.py [--out DIR] [--ros-args ARGS...]   # ARGS go to pose_tools_suite
"""

import math
import os
import pathlib
import re
import signal
import subprocess
import sys
import textwrap
import time

from ament_index_python.packages import get_package_prefix
from demo_hand_eye import hand_eye_demo
import demo_pictures
from geometry_msgs.msg import Point, PoseStamped, Quaternion, Transform, Vector3
import numpy as np
from pose_tools import core
from pose_tools.msg_format import message_to_yaml
from pose_tools_interfaces.srv import (ComposeTransforms, ComputeForwardKinematics,
                                       ComputeInverseKinematics, ConvertRotation,
                                       GetCameraModel, ProjectPoints)
import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import JointState
from tf2_msgs.msg import TFMessage
import yaml

NAMESPACE = f'/pose_tools_demo_{os.getpid()}'
OUT_DIR = pathlib.Path(__file__).resolve().parent.parent / 'demo'
#: The sweep of the three-link arm: five configurations (rad), linear in joint space.
SWEEP = [(0.25 * k, 0.3 + 0.1 * k, 0.0 - 0.4 * k) for k in range(5)]
#: The configuration whose end-effector position compute_ik solves back to joints (rad).
IK_Q = (0.6, 0.4, -0.8)
#: The URDF arm of the demo (a public file, see test/data/urdf/README.md), its chain's tip
#: and a configuration of its seven arm joints (rad).
URDF_ARM = pathlib.Path(__file__).resolve().parent.parent / 'test' / 'data' / 'urdf' / \
    'panda.urdf'
URDF_TIP = 'panda_hand'
URDF_Q = (0.3, -0.5, 0.2, -2.2, 0.1, 1.9, 0.6)
#: Samples of the end-effector path between two configurations of the sweep.
PATH_STEPS = 8
WIDTH = 99
_SCALAR_ITEM = re.compile(r"^(\s*)- ('.*'|\"[^\"]*\"|[^:]*)$")
_KEY = re.compile(r'^(\s*(?:- )?)(\w+):$')
_clients = {}


def start(executable, *ros_args, namespace=NAMESPACE):
    """Start an installed pose_tools executable in the demo namespace."""
    path = os.path.join(get_package_prefix('pose_tools'), 'lib', 'pose_tools', executable)
    return subprocess.Popen([path, '--ros-args', '-r', f'__ns:={namespace}', *ros_args],
                            start_new_session=True)


def compact_yaml(text):
    """Fold the block lists of scalars in ``text`` into flow lists wrapped at WIDTH columns."""
    lines = text.split('\n')
    out = []
    i = 0
    while i < len(lines):
        key = _KEY.match(lines[i])
        items = []
        j = i + 1
        while key and j < len(lines):
            item = _SCALAR_ITEM.match(lines[j])
            if not item or len(item.group(1)) != len(key.group(1)):
                break
            items.append(item.group(2))
            j += 1
        if not items:
            out.append(lines[i])
            i += 1
            continue
        line = f'{lines[i]} ['
        indent = ' ' * (len(key.group(1)) + 2)
        for n, value in enumerate(items):
            piece = value + (', ' if n + 1 < len(items) else ']')
            if len(line) + len(piece.rstrip()) > WIDTH and not line.endswith('['):
                out.append(line.rstrip())
                line = indent
            line += piece
        out.append(line)
        i = j
    return '\n'.join(out)


def _blocks(msg):
    """Return the YAML lines of each top-level field of ``msg``, by field name."""
    found = {}
    for line in message_to_yaml(msg).splitlines():
        if not line.startswith((' ', '-')):
            key = line.split(':', 1)[0]
            found[key] = []
        found[key].append(line)
    return found


def _given_lines(msg, default):
    """Return the YAML lines of the fields of ``msg`` that differ from ``default``'s."""
    theirs = _blocks(default)
    lines = []
    for key, block in _blocks(msg).items():
        if block == theirs[key]:
            continue
        value = getattr(msg, key)
        if hasattr(value, 'get_fields_and_field_types'):
            lines.append(f'{key}:')
            lines.extend('  ' + line for line in _given_lines(value, getattr(default, key)))
        else:
            lines.extend(block)
    return lines


def given_fields_yaml(request):
    """Return the YAML of the fields of ``request`` that differ from the default request."""
    lines = _given_lines(request, type(request)())
    return compact_yaml('\n'.join(lines) + '\n') if lines else '{}\n'


def call(node, srv_type, name, request, timeout=20.0, quiet=False):
    """
    Call a service with a spin_once loop and print it like ``ros2 service call``.

    One client per service is kept. Its first request is sent again after 2 s without an
    answer: a new client can see a service before the server matched its answer reader.
    """
    client = _clients.get(name)
    first = client is None
    if first:
        client = _clients[name] = node.create_client(srv_type, f'{NAMESPACE}/{name}')
    deadline = time.monotonic() + timeout
    while not client.service_is_ready():
        if time.monotonic() > deadline:
            raise SystemExit(f'demo: service {name} did not appear')
        rclpy.spin_once(node, timeout_sec=0.1)
    if not quiet:
        print(f'$ ros2 service call {NAMESPACE}/{name} {srv_type.__module__.split(".")[0]}/srv/'
              f'{srv_type.__name__} ...')
        print('requester: making request:')
        print(given_fields_yaml(request))
    futures = [client.call_async(request)]
    resend = time.monotonic() + 2.0 if first else math.inf
    while not any(future.done() for future in futures):
        if time.monotonic() > deadline:
            raise SystemExit(f'demo: no answer from {name}')
        if time.monotonic() > resend:
            futures.append(client.call_async(request))
            resend = math.inf
        rclpy.spin_once(node, timeout_sec=0.1)
    result = next(future.result() for future in futures if future.done())
    for future in futures:
        if not future.done():
            client.remove_pending_request(future)
    if not quiet:
        print('response:')
        print(compact_yaml(message_to_yaml(result)))
    return result


def rotation_demo(node):
    """Convert ROS roll-pitch-yaw to everything else, then compose two transforms."""
    call(node, ConvertRotation, 'convert_rotation', ConvertRotation.Request(
        input_type=ConvertRotation.Request.EULER, euler_sequence='xyz', degrees=True,
        euler_angles=[10.0, 20.0, 30.0, 0.0, 90.0, 45.0]))
    call(node, ConvertRotation, 'convert_rotation', ConvertRotation.Request(
        input_type=ConvertRotation.Request.QUATERNION,
        quaternions=[Quaternion(x=1.0, y=0.0, z=0.0, w=0.0)], euler_sequence='ZYZ'))
    half = math.sqrt(0.5)
    call(node, ComposeTransforms, 'compose_transforms', ComposeTransforms.Request(transforms=[
        Transform(translation=Vector3(x=1.0), rotation=Quaternion(z=half, w=half)),
        Transform(translation=Vector3(x=0.5))], invert=[False, False], fixed_frame=False))


def arm_demo(node):
    """Sweep the three-link arm, echo its end-effector pose and project it into the camera."""
    poses = []
    node.create_subscription(PoseStamped, f'{NAMESPACE}/end_effector_pose', poses.append, 100)
    publisher = node.create_publisher(JointState, f'{NAMESPACE}/joint_states', 100)
    deadline = time.monotonic() + 20.0
    while publisher.get_subscription_count() == 0 or \
            node.count_publishers(f'{NAMESPACE}/end_effector_pose') == 0:
        if time.monotonic() > deadline:
            raise SystemExit('demo: dh_pose_publisher did not appear')
        rclpy.spin_once(node, timeout_sec=0.1)
    rclpy.spin_once(node, timeout_sec=0.5)
    for step, q in enumerate(SWEEP):
        msg = JointState(name=['joint1', 'joint2', 'joint3'], position=list(q))
        msg.header.stamp = node.get_clock().now().to_msg()
        publisher.publish(msg)
        end = time.monotonic() + 2.0
        while len(poses) <= step and time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.05)
    print(f'$ ros2 topic echo {NAMESPACE}/end_effector_pose')
    print(message_to_yaml(poses[0]) + '---')
    print(f'({len(poses) - 1} more messages like it, one per joint state of the sweep: '
          'their positions are in the table below)\n')
    print(f'Projecting each end-effector position into the camera ({NAMESPACE}/project_points):')
    print(f'{"joint1":>8} {"joint2":>8} {"joint3":>8} | {"x":>7} {"y":>7} {"z":>7} | '
          f'{"u [px]":>8} {"v [px]":>8}  in_image')
    for q, pose in zip(SWEEP, poses):
        p = pose.pose.position
        answer = call(node, ProjectPoints, 'project_points', ProjectPoints.Request(
            points=[Point(x=p.x, y=p.y, z=p.z)], points_frame='world'), quiet=True)
        print(f'{q[0]:8.3f} {q[1]:8.3f} {q[2]:8.3f} | {p.x:7.3f} {p.y:7.3f} {p.z:7.3f} | '
              f'{answer.u[0]:8.2f} {answer.v[0]:8.2f}  {answer.in_image[0]}')
    print()
    request = ComputeForwardKinematics.Request(include_link_poses=False, include_jacobian=True)
    request.joint_state.name = ['joint3', 'joint1', 'joint2']
    request.joint_state.position = [-0.5, 0.2, 0.4]
    call(node, ComputeForwardKinematics, 'compute_fk', request)
    ik_demo(node)
    return call(node, GetCameraModel, 'get_camera_model',
                GetCameraModel.Request(pixel_pitch_x=0.0014, pixel_pitch_y=0.0014))


def ik_demo(node):
    """Solve the end-effector position of IK_Q back to joints; check it by compute_fk."""
    names = ['joint1', 'joint2', 'joint3']
    fk = call(node, ComputeForwardKinematics, 'compute_fk', ComputeForwardKinematics.Request(
        joint_state=JointState(name=names, position=list(IK_Q))), quiet=True)
    p = fk.end_effector_pose.pose.position
    print(f'compute_fk puts the end effector of q = {list(IK_Q)} at ({p.x:.6f}, {p.y:.6f}, '
          f'{p.z:.6f}).\ncompute_ik solves that position back to joints (position_only: the '
          'three-link arm cannot take\nevery orientation; the empty seed is the last joint '
          'state of the sweep):')
    request = ComputeInverseKinematics.Request(position_only=True)
    request.target.pose.position = Point(x=p.x, y=p.y, z=p.z)
    answer = call(node, ComputeInverseKinematics, 'compute_ik', request)
    if not answer.success:
        raise SystemExit(f'demo: compute_ik failed: {answer.message}')
    q = list(answer.solution.position)
    check = call(node, ComputeForwardKinematics, 'compute_fk', ComputeForwardKinematics.Request(
        joint_state=JointState(name=list(answer.solution.name), position=q)), quiet=True)
    r = check.end_effector_pose.pose.position
    error = math.dist((p.x, p.y, p.z), (r.x, r.y, r.z))
    print(f'compute_ik: joints [{", ".join(f"{v:.6f}" for v in q)}]; compute_fk of them: '
          f'({r.x:.6f}, {r.y:.6f}, {r.z:.6f}),\n{error:.1e} m from the target.\n')


def link_frames(node, q):
    """Return the frames (4x4, base frame) of compute_fk: base origin, links, end effector."""
    answer = call(node, ComputeForwardKinematics, 'compute_fk', ComputeForwardKinematics.Request(
        joint_state=JointState(position=list(q)), include_link_poses=True), quiet=True)
    if not answer.success:
        raise SystemExit(f'demo: compute_fk failed: {answer.message}')
    return [np.eye(4)] + [core.transform_from_quaternion(
        [p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z,
         p.pose.orientation.w], [p.pose.position.x, p.pose.position.y, p.pose.position.z])
        for p in answer.link_poses]


def project(node, labelled):
    """Project (label, frame) pairs' origins with project_points; return demo_pictures.Points."""
    xyz = [tuple(T[:3, 3].tolist()) for _, T in labelled]
    answer = call(node, ProjectPoints, 'project_points', ProjectPoints.Request(
        points=[Point(x=x, y=y, z=z) for x, y, z in xyz], points_frame='world'), quiet=True)
    if not answer.success:
        raise SystemExit(f'demo: project_points failed: {answer.message}')
    return [demo_pictures.Point(label, p, u, v, depth, bool(front), bool(inside))
            for (label, _), p, u, v, depth, front, inside in zip(
                labelled, xyz, answer.u, answer.v, answer.depth, answer.in_front,
                answer.in_image)]


def pictures(node, model, out_dir):
    """Draw camera_view.png (and .json) and arm.png of the sweep into ``out_dir``."""
    configurations = []
    for index, q in enumerate(SWEEP):
        frames = link_frames(node, q)
        names = ['base origin'] + [f'link {i}' for i in range(1, len(frames) - 1)] + \
            ['end effector']
        points = project(node, [(f'q{index} {name}', T) for name, T in zip(names, frames)])
        configurations.append(demo_pictures.Configuration(q, frames, points))
    steps = np.linspace(0.0, len(SWEEP) - 1.0, PATH_STEPS * (len(SWEEP) - 1) + 1)
    path_q = [tuple(np.interp(t, range(len(SWEEP)), column) for column in zip(*SWEEP))
              for t in steps]
    path = project(node, [(f'path {i}', link_frames(node, q)[-1]) for i, q in
                          enumerate(path_q)])
    for point, q in zip(path, path_q):
        point.q = tuple(float(value) for value in q)
    camera = demo_pictures.Camera(np.reshape(model.k, (3, 3)), int(model.width),
                                  int(model.height), np.reshape(model.world_to_camera, (4, 4)))
    out_dir.mkdir(parents=True, exist_ok=True)
    view = str(out_dir / 'camera_view.png')
    data = demo_pictures.draw_camera_view(view, camera, configurations, path)
    arm = demo_pictures.draw_arm(str(out_dir / 'arm.png'), camera, configurations, path)
    print('Pictures:')
    print(f'  {view}  (the {camera.width}x{camera.height} camera image: links of the sweep, '
          'end-effector path)')
    print(f'  {data}  (the pixels drawn there, with their project_points answers)')
    print(f'  {arm}  (link frames, chain and camera frustum in 3-D)')


def urdf_demo(node, out_dir):
    """Run dh_pose_publisher on a URDF arm: compute_fk, compute_ik and its /tf_static."""
    params = out_dir / 'panda_urdf_parameters.yaml'
    params.write_text(yaml.safe_dump({'/**': {'ros__parameters': {
        'robot_model': 'urdf', 'robot_description': URDF_ARM.read_text(),
        'end_effector_frame': URDF_TIP}}}))
    print(f'A URDF arm: dh_pose_publisher --ros-args -p robot_model:=urdf -p '
          f'robot_description:="$(cat {URDF_ARM.relative_to(URDF_ARM.parents[3])})" '
          f'-p end_effector_frame:={URDF_TIP}')
    process = start('dh_pose_publisher', '--params-file', str(params),
                    namespace=f'{NAMESPACE}/urdf')
    try:
        names = [f'panda_joint{i}' for i in range(1, 8)] + ['panda_finger_joint1']
        fk = call(node, ComputeForwardKinematics, 'urdf/compute_fk',
                  ComputeForwardKinematics.Request(joint_state=JointState(
                      name=names, position=list(URDF_Q) + [0.02])))
        if not fk.success:
            raise SystemExit(f'demo: compute_fk of the URDF arm failed: {fk.message}')
        request = ComputeInverseKinematics.Request(target=fk.end_effector_pose)
        request.seed.name = names[:7]
        request.seed.position = [0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0]
        answer = call(node, ComputeInverseKinematics, 'urdf/compute_ik', request)
        if not answer.success:
            raise SystemExit(f'demo: compute_ik of the URDF arm failed: {answer.message}')
        check = call(node, ComputeForwardKinematics, 'urdf/compute_fk',
                     ComputeForwardKinematics.Request(joint_state=answer.solution), quiet=True)
        p, r = fk.end_effector_pose.pose.position, check.end_effector_pose.pose.position
        error = math.dist((p.x, p.y, p.z), (r.x, r.y, r.z))
        print(f'compute_fk of the compute_ik solution is {error:.1e} m from the target.\n')
        urdf_tf(node, names, list(URDF_Q) + [0.02])
    finally:
        process.send_signal(signal.SIGINT)
        code = process.wait(timeout=10)
    return code


def urdf_tf(node, names, positions):
    """Publish one joint state of the URDF arm; print its /tf and /tf_static as rsp does."""
    moving, fixed = [], []

    def keep(messages):   # the arm's messages (the suite's DH arm publishes TF too)
        return lambda msg: messages.append(msg) if any(
            t.child_frame_id.startswith('panda_') for t in msg.transforms) else None

    latched = QoSProfile(depth=10, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    node.create_subscription(TFMessage, '/tf', keep(moving), 100)
    node.create_subscription(TFMessage, '/tf_static', keep(fixed), latched)
    publisher = node.create_publisher(JointState, f'{NAMESPACE}/urdf/joint_states', 100)
    deadline = time.monotonic() + 20.0
    while not (moving and fixed) and time.monotonic() < deadline:
        publisher.publish(JointState(name=names, position=positions))
        rclpy.spin_once(node, timeout_sec=0.1)
    if not (moving and fixed):
        raise SystemExit('demo: no /tf or /tf_static from the URDF arm')
    print(f'/tf (one message per joint state): the {len(moving[0].transforms)} movable joints '
          'with a value, parent link -> child link:')
    print(textwrap.fill(', '.join(f'{t.header.frame_id} -> {t.child_frame_id}'
                                  for t in moving[0].transforms), WIDTH, initial_indent='  ',
                        subsequent_indent='  '))
    print(f'/tf_static (one message): the {len(fixed[-1].transforms)} fixed joints:')
    print(textwrap.fill(', '.join(f'{t.header.frame_id} -> {t.child_frame_id}'
                                  for t in fixed[-1].transforms), WIDTH, initial_indent='  ',
                        subsequent_indent='  ') + '\n')


def main(argv):
    split = argv.index('--ros-args') if '--ros-args' in argv else len(argv)
    options, suite_args = argv[:split], argv[split + 1:]
    out_dir = OUT_DIR
    if options[:1] == ['--out'] and len(options) == 2:
        out_dir = pathlib.Path(options[1]).resolve()
    elif options:
        raise SystemExit('usage: demo.py [--out DIR] [--ros-args ARGS for pose_tools_suite]')
    processes = [start('pose_tools_suite', *suite_args)]
    rclpy.init()
    node = rclpy.create_node('pose_tools_demo')
    urdf_code, calibrated = None, False
    try:
        rotation_demo(node)
        model = arm_demo(node)
        pictures(node, model, out_dir)
        urdf_code = urdf_demo(node, out_dir)
        calibrated = hand_eye_demo(call, node, out_dir)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        codes = []
        for process in processes:
            process.send_signal(signal.SIGINT)
            codes.append(process.wait(timeout=10))
    return 0 if all(code == 0 for code in codes + [urdf_code]) and calibrated else 1


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
