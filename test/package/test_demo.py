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
``make demo`` (scripts/demo.py) runs end to end, prints correct answers and draws its pictures.

The pictures are checked against the nodes: a suite started here answers compute_fk and
project_points for the configurations in camera_view.json, and the pixels drawn must be those
answers exactly.
"""

import json
import math
import pathlib
import re
import struct
import subprocess
import sys

from geometry_msgs.msg import Point
from PIL import Image
from pose_tools_interfaces.srv import ComputeForwardKinematics, ProjectPoints
import pytest
from ros_harness import ros_env, serving
from sensor_msgs.msg import JointState
import yaml

ROOT = pathlib.Path(__file__).resolve().parents[2]
SWEEP = [[0.25 * k, 0.3 + 0.1 * k, 0.0 - 0.4 * k] for k in range(5)]
#: A camera 0.6 m in front of the arm's base, 0.1 m above the shoulder, looking along -x:
#: some points leave the image, some are behind it.
NEAR_CAMERA = ['-p', 'camera_pose:=[0.6, 0.0, 0.6, -0.5, -0.5, 0.5, 0.5]']
BACKGROUND = (242, 242, 238)  # demo_pictures: the face colour #f2f2ee
INSET = 8.0  # demo_pictures.BORDER_INSET


def run_demo(domain_id, *args):
    """Run scripts/demo.py with ``args``; return its standard output."""
    result = subprocess.run([sys.executable, str(ROOT / 'scripts' / 'demo.py'), *args],
                            env=ros_env(domain_id), capture_output=True, text=True, timeout=240,
                            cwd=ROOT)
    out = result.stdout
    assert result.returncode == 0, out + result.stderr
    assert 'Traceback' not in out + result.stderr
    return out


@pytest.fixture(scope='module')
def default_run(domain_id):
    """Run the demo as ``make demo`` does: default suite, pictures into demo/."""
    return run_demo(domain_id), ROOT / 'demo'


@pytest.fixture(scope='module')
def near_run(domain_id, tmp_path_factory):
    """Run the demo with the camera moved close to the arm, pictures into a temporary dir."""
    out_dir = tmp_path_factory.mktemp('demo_near')
    return run_demo(domain_id, '--out', str(out_dir), '--ros-args', *NEAR_CAMERA), out_dir


def test_demo_prints_correct_conversions_poses_and_pixels(default_run):
    out, _ = default_run
    assert out.count('success: true') == 8, out   # 6, then the URDF arm's compute_fk and _ik
    # 10, 20, 30 degrees roll, pitch, yaw come back as the principal solution.
    first = out.split('response:\n', 1)[1].split('\n\n', 1)[0]
    answer = yaml.safe_load(first)
    assert [round(a, 9) for a in answer['euler_angles'][:3]] == [10.0, 20.0, 30.0]
    assert answer['gimbal_lock'] == [False, True]
    # Requests show only the fields given; number lists are folded onto one line.
    assert 'requester: making request:\ninput_type: euler\n' \
        'euler_angles: [10.0, 20.0, 30.0, 0.0, 90.0, 45.0]\neuler_sequence: xyz\n' \
        'degrees: true\n\n' in out
    assert 'joint_state:\n  name: [joint3, joint1, joint2]\n  position: [-0.5, 0.2, 0.4]\n' \
        'include_jacobian: true\n\n' in out
    # One end-effector pose is echoed in full, the other four are rows of the table.
    assert out.count('end_effector_pose\nheader:') == 1
    assert '(4 more messages like it, one per joint state of the sweep' in out
    # Three-link arm at (0, 0.3, 0): x = (l2 + l3) cos 0.3, z = l1 + (l2 + l3) sin 0.3; the
    # camera at (2, 0, 0.5) looking along -x sees it at v = cy - f (z - 0.5) / (2 - x).
    x, z = 0.7 * math.cos(0.3), 0.5 + 0.7 * math.sin(0.3)
    v = 239.5 - 525.0 * (z - 0.5) / (2.0 - x)
    row = re.search(r'^\s+0\.000\s+0\.300\s+0\.000 \|.*$', out, re.M)
    assert row, out
    numbers = [float(n) for n in re.findall(r'-?\d+\.\d+', row.group(0))]
    assert numbers[3:8] == [round(x, 3), 0.0, round(z, 3), 319.5, round(v, 2)], numbers
    assert row.group(0).endswith('True')
    assert len(out.splitlines()) < 380, len(out.splitlines())
    # compute_ik solves the position of a compute_fk answer back to joints, which compute_fk
    # confirms; the empty seed (the sweep's last joint state) picks the branch of IK_Q.
    ik = out.split('ComputeInverseKinematics ...\n', 1)[1].split('\n\n', 2)
    assert ik[0].startswith('requester: making request:\ntarget:\n  pose:\n    position:'), ik
    assert ik[0].endswith('position_only: true'), ik[0]
    answer = yaml.safe_load(ik[1].split('response:\n', 1)[1])
    assert answer['success'] and 'seed: the latest joint state' in answer['message'], answer
    assert answer['solution']['name'] == ['joint1', 'joint2', 'joint3']
    assert [round(v, 9) for v in answer['solution']['position']] == [0.6, 0.4, -0.8]
    assert answer['position_error'] < 1e-9
    distance = re.search(r'^(\S+) m from the target\.$', out, re.M)
    assert distance and float(distance.group(1)) < 1e-9, out


def png_size(path):
    """Return (width, height) from the IHDR chunk of a PNG file."""
    head = path.read_bytes()[:24]
    assert head[:8] == b'\x89PNG\r\n\x1a\n' and head[12:16] == b'IHDR', path
    return struct.unpack('>II', head[16:24])


def points_of(view):
    """Return every point record of camera_view.json: configurations, then the path."""
    return [p for c in view['configurations'] for p in c['points']] + view['path']


def check_files(out, out_dir):
    """Check the printed paths, the PNG sizes and contents; return camera_view.json."""
    for name in ('camera_view.png', 'camera_view.json', 'arm.png'):
        assert f'  {out_dir / name}  (' in out, (name, out[-800:])
    assert png_size(out_dir / 'camera_view.png') == (640, 480)
    assert png_size(out_dir / 'arm.png') == (800, 600)
    for name in ('camera_view.png', 'arm.png'):
        colours = Image.open(out_dir / name).convert('RGB').getcolors(maxcolors=1 << 20)
        assert len(colours) > 50, (name, len(colours))
    view = json.loads((out_dir / 'camera_view.json').read_text())
    # One PNG pixel per camera pixel: every point drawn in the image is not background there.
    image = Image.open(out_dir / 'camera_view.png').convert('RGB')
    for point in points_of(view):
        if point['mark'] == 'point':
            u, v = point['drawn']
            pixel = image.getpixel((round(u), round(v)))
            assert max(abs(a - b) for a, b in zip(pixel, BACKGROUND)) > 40, (point, pixel)
    assert image.getpixel((600, 20)) == BACKGROUND
    return view


def check_against_nodes(domain_id, view, ros_args=()):
    """Ask a suite of our own for the FK and projections of the JSON's points; compare exactly."""
    services = [(ComputeForwardKinematics, 'compute_fk'), (ProjectPoints, 'project_points')]
    with serving(domain_id, 'pose_tools_suite', services, ros_args=ros_args) as (node, client):
        def positions(q):
            answer = client.call(ComputeForwardKinematics, node.name('compute_fk'),
                                 ComputeForwardKinematics.Request(
                                     joint_state=JointState(position=q),
                                     include_link_poses=True))
            assert answer.success, answer.message
            return [[0.0, 0.0, 0.0]] + [[p.pose.position.x, p.pose.position.y,
                                         p.pose.position.z] for p in answer.link_poses]
        for configuration in view['configurations']:
            assert [p['xyz'] for p in configuration['points']] == positions(configuration['q'])
        for point in view['path']:
            assert point['xyz'] == positions(point['q'])[-1]
        points = points_of(view)
        answer = client.call(ProjectPoints, node.name('project_points'), ProjectPoints.Request(
            points=[Point(x=x, y=y, z=z) for x, y, z in (p['xyz'] for p in points)]))
        assert answer.success, answer.message
    for point, u, v, depth, front, inside in zip(points, answer.u, answer.v, answer.depth,
                                                 answer.in_front, answer.in_image):
        expected = [None, None] if math.isnan(u) else [u, v]
        assert [point['u'], point['v']] == expected, point
        assert (point['depth'], point['in_front'], point['in_image']) == \
            (depth, front, inside), point
        if inside:
            assert point['mark'] == 'point' and point['drawn'] == [u, v], point
        elif front:
            check_border_mark(view, point)
        else:
            assert point['mark'] == 'behind' and point['drawn'] is None, point
            assert point['label'] in view['behind_note'] or ', ...' in view['behind_note']


def check_border_mark(view, point):
    """Check that a point outside the image is marked at the border, towards it from (cx, cy)."""
    assert point['mark'] == 'border', point
    (du, dv), (cx, cy) = point['drawn'], view['principal_point']
    low, high_u, high_v = -0.5 + INSET, view['width'] - 0.5 - INSET, view['height'] - 0.5 - INSET
    assert low <= du <= high_u and low <= dv <= high_v, point
    assert min(abs(du - low), abs(du - high_u), abs(dv - low), abs(dv - high_v)) < 1e-9, point
    ray, mark = (point['u'] - cx, point['v'] - cy), (du - cx, dv - cy)
    assert abs(ray[0] * mark[1] - ray[1] * mark[0]) <= 1e-9 * math.hypot(*ray) ** 2, point
    assert ray[0] * mark[0] + ray[1] * mark[1] > 0, point


def test_demo_runs_a_urdf_arm_like_robot_state_publisher(default_run):
    out, _ = default_run
    urdf = out.split('A URDF arm: dh_pose_publisher', 1)[1]
    fk = yaml.safe_load(urdf.split('response:\n', 1)[1].split('\n\n', 1)[0])
    assert fk['success'] and fk['joint_names'] == [f'panda_joint{i}' for i in range(1, 8)]
    assert fk['end_effector_pose']['header']['frame_id'] == 'panda_link0'
    ik = yaml.safe_load(urdf.split('response:\n', 2)[2].split('\n\n', 1)[0])
    assert ik['success'] and ik['position_error'] < 1e-9 and ik['orientation_error'] < 1e-9
    distance = re.search(r'^compute_fk of the compute_ik solution is (\S+) m from the target',
                         urdf, re.M)
    assert distance and float(distance.group(1)) < 1e-9, urdf
    # TF as robot_state_publisher: the 7 arm joints and both (mimic) fingers move, the
    # flange, hand and TCP joints are fixed.
    moving = re.search(r'the (\d+) movable joints with a value, parent link -> child link:\n'
                       r'((?:  .*\n)+)', urdf)
    assert moving and int(moving.group(1)) == 9, urdf
    pairs = ' '.join(moving.group(2).split())
    assert 'panda_link6 -> panda_link7' in pairs and 'panda_hand -> panda_rightfinger' in pairs
    fixed = re.search(r'/tf_static \(one message\): the (\d+) fixed joints:\n((?:  .*\n)+)',
                      urdf)
    assert fixed and int(fixed.group(1)) == 3, urdf
    assert ' '.join(fixed.group(2).split()) == ('panda_link7 -> panda_link8, panda_link8 -> '
                                                'panda_hand, panda_hand -> panda_hand_tcp')


def test_demo_calibrates_the_simulated_hand_camera(default_run):
    out, out_dir = default_run
    part = out.split('Hand-eye calibration: a camera on a UR5e flange', 1)[1]
    residuals = re.search(r'^translation_residuals \(mm\): (.*)$', part, re.M).group(1).split()
    assert len(residuals) == 15 and all(0.0 <= float(r) < 10.0 for r in residuals), part
    off = re.search(r'^Against the truth: (\S+) mm and (\S+) deg off', part, re.M)
    assert off and float(off.group(1)) < 2.0 and float(off.group(2)) < 0.2, part
    assert re.search(r'^method: refined; spread of the closed forms', part, re.M), part
    written = yaml.safe_load((out_dir / 'hand_eye_calibration.yaml').read_text())
    values = written['/**']['ros__parameters']
    assert values['world_frame'] == 'tool0' and len(values['camera_pose']) == 7
    assert values['camera_frame'] in part
    refused = part.split('turned about the base z axis only:', 1)[1]
    assert refused.startswith('\nsuccess: False\nmessage: '), refused
    assert 'nearly one axis' in refused.split('\n')[2], refused


def test_demo_pictures_show_what_project_points_answers(domain_id, default_run):
    out, out_dir = default_run
    assert out_dir == ROOT / 'demo'
    view = check_files(out, out_dir)
    assert (view['width'], view['height'], view['principal_point']) == (640, 480, [319.5, 239.5])
    assert [c['q'] for c in view['configurations']] == SWEEP
    assert [p['label'] for p in view['configurations'][0]['points']] == [
        'q0 base origin', 'q0 link 1', 'q0 link 2', 'q0 link 3', 'q0 end effector']
    # The path samples the sweep: 8 steps between configurations, through each of them.
    assert len(view['path']) == 33
    assert [view['path'][8 * k]['q'] for k in range(5)] == SWEEP
    # The default camera sees the whole sweep.
    assert {p['mark'] for p in points_of(view)} == {'point'} and view['behind_note'] == ''
    check_against_nodes(domain_id, view)


def test_demo_marks_points_outside_the_image_and_behind_the_camera(domain_id, near_run):
    out, out_dir = near_run
    view = check_files(out, out_dir)
    marks = {p['label']: p['mark'] for p in points_of(view)}
    # At q0 the arm reaches x = 0.7 cos 0.3 = 0.669 m, beyond the camera at x = 0.6; the base
    # origin, 0.6 m below the camera at 0.6 m depth, is at v = 239.5 + 525 = 764.5.
    assert [marks[f'q0 {name}'] for name in ('base origin', 'link 1', 'link 2', 'link 3',
                                             'end effector')] == \
        ['border', 'point', 'point', 'behind', 'behind']
    base = view['configurations'][0]['points'][0]
    assert (base['u'], base['v']) == (319.5, 764.5)
    assert base['drawn'] == pytest.approx([319.5, 480 - 0.5 - INSET], abs=1e-9)
    n_behind = sum(mark == 'behind' for mark in marks.values())
    assert f'behind the camera, not drawn ({n_behind}): q0 link 3, q0 end effector' in \
        view['behind_note']
    # The end effector is beyond the camera (x > 0.6 m) or, closer in, far to its side.
    assert [p['mark'] for p in view['path']] == ['behind'] * 13 + ['border'] * 20
    check_against_nodes(domain_id, view, NEAR_CAMERA)
