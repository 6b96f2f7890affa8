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
Reliability: faults injected into real node processes.

- SIGKILL while a client keeps calling, then a restart in the same namespace: clear failures
  (call timeouts or service not ready) while the node is down, correct answers after.
- SIGINT, idle and in the middle of work: every executable exits with code 0 and without a
  Traceback. A hang fails (the wait has a generous deadline); the time to exit is printed,
  not judged (timing belongs to the benchmarks).
- Invalid parameter files: start-up fails with a non-zero exit naming the parameter, without a
  Traceback. Invalid run-time updates: rejected with a reason naming the parameter, the old
  value kept and the node still answering correctly.
"""

import collections
import math
import os
import pathlib
import re
import signal
import time

from geometry_msgs.msg import Point, PoseStamped, Quaternion
import numpy as np
from pose_tools import core
from pose_tools_interfaces.srv import (ComputeForwardKinematics, ConvertRotation,
                                       GetCameraModel, ProjectPoints)
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from ros_harness import (Client, NodeProcess, params_file, report, ROOT, ScriptProcess,
                         unique_namespace, UR5E)
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState

PARAMS = ROOT / 'test' / 'params'
EXIT_DEADLINE = 30.0  # seconds from SIGINT to exit before the node counts as hung
DOWN_ATTEMPTS = 5  # calls to a killed node, each of which must fail
Q_TEST = [0.3, -1.1, 1.7, -0.4, 0.9, 2.5]


# -- one valid request (and its check) per node ------------------------------------------------

def rotation_request():
    return ConvertRotation.Request(input_type='euler', euler_angles=[0.3, -0.2, 0.1],
                                   euler_sequence='ZYX')


def rotation_ok(res):
    return res.success and np.allclose(
        np.reshape(res.matrices, (3, 3)), Rotation.from_euler('ZYX', [0.3, -0.2, 0.1])
        .as_matrix(), atol=1e-12)


def fk_request():
    return ComputeForwardKinematics.Request(joint_state=JointState(name=UR5E, position=Q_TEST))


def fk_ok(res):
    expected = core.forward_kinematics(core.chain_from_preset('ur5e'), np.array(Q_TEST))
    return res.success and np.allclose(np.reshape(res.matrix, (4, 4)), expected, atol=1e-12)


def projection_request():
    return ProjectPoints.Request(points=[Point(x=1.0, y=0.0, z=0.5)])


def projection_ok(res):
    return res.success and np.allclose([res.u[0], res.v[0]], [319.5, 239.5], atol=1e-12)


NODES = {  # executable: (ros args, service type, service, request, check)
    'rotation_converter': ([], ConvertRotation, 'convert_rotation', rotation_request,
                           rotation_ok),
    'dh_pose_publisher': (params_file('ur5e.yaml'), ComputeForwardKinematics, 'compute_fk',
                          fk_request, fk_ok),
    'camera_projector': (params_file('camera.yaml'), ProjectPoints, 'project_points',
                         projection_request, projection_ok),
}


@pytest.fixture
def client(domain_id):
    client = Client(domain_id, name='reliability_faults_client')
    yield client
    client.close()


def attempt(client, srv_type, name, request, check, timeout=1.0):
    """Call once: return 'ok', 'not ready' or 'timeout'; a wrong answer fails the test."""
    service = client.client(srv_type, name)
    if not service.service_is_ready():
        client.spin_until(service.service_is_ready, 0.1)   # paces the caller's loop
        return 'not ready'
    try:
        res = client.call(srv_type, name, request, timeout=timeout)
    except TimeoutError:
        return 'timeout'
    assert check(res), f'wrong answer from {name}: {res}'
    return 'ok'


@pytest.mark.parametrize('executable', list(NODES))
def test_sigkill_and_restart_while_calling(domain_id, client, capsys, executable):
    ros_args, srv_type, service, request, check = NODES[executable]
    namespace = unique_namespace('kill')
    name = f'{namespace}/{service}'
    nodes = [NodeProcess(executable, domain_id, namespace=namespace, ros_args=ros_args)]
    counts = collections.Counter()
    restart_time = math.nan
    failures = 0
    try:
        client.wait_for_service(srv_type, name)
        for _ in range(10):
            assert attempt(client, srv_type, name, request(), check, timeout=10.0) == 'ok'
            counts['answers before'] += 1
        nodes[0].process.kill()
        assert nodes[0].wait(10.0) == -signal.SIGKILL
        for _ in range(DOWN_ATTEMPTS):
            outcome = attempt(client, srv_type, name, request(), check, timeout=0.5)
            assert outcome != 'ok', 'an answer from a killed node'
            counts[f'{outcome} while down'] += 1
        restarted = time.monotonic()
        nodes.append(NodeProcess(executable, domain_id, namespace=namespace,
                                 ros_args=ros_args))
        deadline = restarted + 60.0
        while attempt(client, srv_type, name, request(), check) != 'ok':
            counts['failures while restarting'] += 1
            assert time.monotonic() < deadline, nodes[1].log()[-3000:]
        restart_time = time.monotonic() - restarted
        for _ in range(20):
            assert attempt(client, srv_type, name, request(), check, timeout=10.0) == 'ok'
            counts['answers after'] += 1
    except BaseException:
        failures += 1
        raise
    finally:
        codes = [node.stop() for node in nodes]
        report(capsys, f'SIGKILL of {executable} under calls (1 fault injected): '
                       f'{dict(counts)}; answering again {restart_time:.1f} s after the '
                       f'restart; {failures} failures')
    assert codes[-1] == 0
    nodes[-1].assert_clean_log()


# -- SIGINT --------------------------------------------------------------------------------------

def main_thread_cpu(process):
    """Return the CPU seconds the main thread (the executor's) of a process has used."""
    stat = pathlib.Path(f'/proc/{process.pid}/task/{process.pid}/stat').read_text()
    fields = stat.rsplit(')', 1)[1].split()   # after the command name: state is field 3
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def in_flight(client, node, srv_type, service, request):
    """
    Send a request and spin until the node works on it; return its future.

    The node is at work once its main thread has used 30 ms of CPU since the request was
    sent (the requests below take it about 0.2 s of CPU); an idle node uses none.
    """
    client.wait_for_service(srv_type, node.name(service))
    before = main_thread_cpu(node.process)
    future = client.client(srv_type, node.name(service)).call_async(request)
    assert client.spin_until(
        lambda: future.done() or main_thread_cpu(node.process) - before >= 0.03, 60.0), \
        node.log()[-3000:]
    return future


def busy_rotation(client, node):
    """Leave a 10^5-rotation request in flight."""
    rng = np.random.default_rng(3)
    request = ConvertRotation.Request(input_type='quaternion', quaternions=[
        Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]) for q in rng.normal(size=(100_000, 4))
        .tolist()])
    return None, in_flight(client, node, ConvertRotation, 'convert_rotation', request)


def busy_camera(client, node):
    """Leave a 10^5-point projection in flight."""
    request = ProjectPoints.Request(points=[Point(x=0.001 * i, y=0.0, z=1.0)
                                            for i in range(100_000)])
    return None, in_flight(client, node, ProjectPoints, 'project_points', request)


def busy_dh(client, node, names=UR5E):
    """Flood joint_states from another process until poses come out; return (script, None)."""
    poses = []
    client.node.create_subscription(PoseStamped, node.name('end_effector_pose'), poses.append,
                                    10)
    script = ScriptProcess('flood_joint_states.py', client.context.get_domain_id(), [
        node.name('joint_states'), 20_000, 1, ','.join(names),
        ','.join(map(str, Q_TEST[:len(names)]))])
    assert client.spin_until(lambda: poses, 20.0), node.log()
    return script, None


def busy_suite(client, node):
    """Flood the suite's dh_pose_publisher (the bundled three-link arm)."""
    return busy_dh(client, node, ['joint1', 'joint2', 'joint3'])


SIGINT_CASES = [
    ('rotation_converter', None), ('dh_pose_publisher', None), ('camera_projector', None),
    ('pose_tools_suite', None), ('rotation_converter', busy_rotation),
    ('camera_projector', busy_camera), ('dh_pose_publisher', busy_dh),
    ('pose_tools_suite', busy_suite)]


@pytest.mark.parametrize('executable, busy', SIGINT_CASES,
                         ids=[f'{e}-{"busy" if b else "idle"}' for e, b in SIGINT_CASES])
def test_sigint_exits_cleanly(domain_id, client, capsys, executable, busy):
    ros_args = NODES[executable][0] if executable in NODES else []
    node = NodeProcess(executable, domain_id, ros_args=ros_args)
    elapsed, code, script, future, answered = math.nan, None, None, None, False
    try:
        # The suite creates camera_projector last: its service means everything is up.
        srv_type, service = ((ProjectPoints, 'project_points')
                             if executable == 'pose_tools_suite' else NODES[executable][1:3])
        client.wait_for_service(srv_type, node.name(service))
        if busy:
            script, future = busy(client, node)
        answered = future is not None and future.done()
        start = time.monotonic()
        node.process.send_signal(signal.SIGINT)
        code = node.wait(EXIT_DEADLINE)
        elapsed = time.monotonic() - start
    finally:
        node.stop(signal.SIGKILL)
        if script is not None:
            script.finish(timeout=60.0)
        state = 'idle' if not busy else 'busy, but answered before SIGINT' if answered \
            else 'busy'
        report(capsys, f'SIGINT to {executable} ({state}): exit code {code} after '
                       f'{elapsed:.3f} s (1 fault injected)')
    assert code is not None, f'no exit within {EXIT_DEADLINE} s of SIGINT:\n{node.log()[-3000:]}'
    assert code == 0, node.log()[-3000:]
    node.assert_clean_log()


# -- bad configuration ---------------------------------------------------------------------------

BAD_FILES = [
    ('camera_projector', 'bad_camera_fx_negative.yaml', r'\bfx\b'),
    ('camera_projector', 'bad_camera_fx_type.yaml', r'\bfx\b'),
    ('camera_projector', 'bad_camera_width_zero.yaml', r'\bwidth\b'),
    ('camera_projector', 'bad_camera_distortion_length.yaml', r'distortion_coefficients'),
    ('camera_projector', 'bad_camera_pose_length.yaml', r'camera_pose'),
    ('camera_projector', 'bad_camera_pose_nan.yaml', r'camera_pose'),
    ('camera_projector', 'bad_camera_frame_empty.yaml', r'camera_frame'),
    ('rotation_converter', 'bad_euler_sequence.yaml', r'default_euler_sequence.*xyq'),
    ('rotation_converter', 'bad_euler_sequence_type.yaml', r'default_euler_sequence'),
    ('dh_pose_publisher', 'bad_dh_joint_type.yaml', r'joint_types.*spherical'),
    ('dh_pose_publisher', 'bad_dh_limits_order.yaml', r'lower_limits|upper_limits'),
    ('dh_pose_publisher', 'bad_dh_length_nan.yaml', r'\ba\b'),
    ('dh_pose_publisher', 'bad_dh_markers_rate.yaml', r'markers_max_rate'),
    ('dh_pose_publisher', 'bad_dh_base_frame_empty.yaml', r'base_frame'),
    ('dh_pose_publisher', 'bad_dh_serialize_outputs_type.yaml', r'serialize_outputs.*BOOL'),
    ('pose_tools_suite', 'bad_camera_fx_negative.yaml', r'\bfx\b'),
    ('pose_tools_suite', 'bad_euler_sequence.yaml', r'default_euler_sequence'),
]


@pytest.mark.parametrize('executable, params_file, needle', BAD_FILES)
def test_bad_parameter_file_fails_start_up(domain_id, capsys, executable, params_file, needle):
    node = NodeProcess(executable, domain_id,
                       ros_args=['--params-file', str(PARAMS / params_file)])
    code = node.wait(timeout=30)
    node.stop(signal.SIGKILL)
    log = node.log()
    report(capsys, f'{executable} with {params_file}: exit code {code} (1 fault injected)')
    assert code not in (None, 0), log
    assert re.search(needle, log), log
    node.assert_clean_log()


# -- run-time updates ----------------------------------------------------------------------------

def value(kind, v):
    field = {ParameterType.PARAMETER_BOOL: 'bool_value',
             ParameterType.PARAMETER_INTEGER: 'integer_value',
             ParameterType.PARAMETER_DOUBLE: 'double_value',
             ParameterType.PARAMETER_STRING: 'string_value',
             ParameterType.PARAMETER_DOUBLE_ARRAY: 'double_array_value',
             ParameterType.PARAMETER_STRING_ARRAY: 'string_array_value'}[kind]
    return ParameterValue(type=kind, **{field: v})


T = ParameterType
BAD_UPDATES = {
    'rotation_converter': [
        ('default_euler_sequence', value(T.PARAMETER_STRING, '')),
        ('default_euler_sequence', value(T.PARAMETER_STRING, 'XyZ')),
        ('default_euler_sequence', value(T.PARAMETER_INTEGER, 42)),
    ],
    'dh_pose_publisher': [
        ('markers_max_rate', value(T.PARAMETER_DOUBLE, 0.0)),
        ('stale_timeout', value(T.PARAMETER_DOUBLE, math.nan)),
        ('base_frame', value(T.PARAMETER_STRING, '')),
        ('dh_convention', value(T.PARAMETER_STRING, 'sideways')),
        ('joint_types', value(T.PARAMETER_STRING_ARRAY, ['revolute'] * 2)),
        ('tool_transform', value(T.PARAMETER_DOUBLE_ARRAY, [0.0] * 7)),
        ('lower_limits', value(T.PARAMETER_DOUBLE_ARRAY, [7.0] * 6)),
        ('d', value(T.PARAMETER_DOUBLE_ARRAY, [math.inf] + [0.0] * 5)),
        ('publish_tf', value(T.PARAMETER_STRING, 'yes')),
    ],
    'camera_projector': [
        ('width', value(T.PARAMETER_INTEGER, 0)),
        ('height', value(T.PARAMETER_INTEGER, -480)),
        ('distortion_model', value(T.PARAMETER_STRING, 'fisheye_v9')),
        ('camera_frame', value(T.PARAMETER_STRING, '')),
        ('fy', value(T.PARAMETER_DOUBLE, math.nan)),
        ('skew', value(T.PARAMETER_DOUBLE, math.inf)),
        ('distortion_coefficients', value(T.PARAMETER_DOUBLE_ARRAY, [math.nan] + [0.0] * 4)),
        ('camera_pose', value(T.PARAMETER_DOUBLE_ARRAY, [0.0] * 6 + [math.nan])),
    ],
}


def parameter_value(client, node, executable, name):
    res = client.call(GetParameters, node.name(f'{executable}/get_parameters'),
                      GetParameters.Request(names=[name]))
    return res.values[0]


def set_parameter(client, node, executable, name, new_value):
    res = client.call(SetParameters, node.name(f'{executable}/set_parameters'),
                      SetParameters.Request(parameters=[Parameter(name=name, value=new_value)]))
    return res.results[0]


@pytest.mark.parametrize('executable', list(BAD_UPDATES))
def test_bad_runtime_updates_rejected_old_value_kept(domain_id, client, capsys, executable):
    ros_args, srv_type, service, request, check = NODES[executable]
    node = NodeProcess(executable, domain_id, ros_args=ros_args)
    rejected = 0
    try:
        client.wait_for_service(SetParameters, node.name(f'{executable}/set_parameters'))
        client.wait_for_service(srv_type, node.name(service))
        for name, new_value in BAD_UPDATES[executable]:
            before = parameter_value(client, node, executable, name)
            result = set_parameter(client, node, executable, name, new_value)
            assert not result.successful, (name, new_value)
            assert name in result.reason or 'type' in result.reason, (name, result.reason)
            after = parameter_value(client, node, executable, name)
            assert repr(after) == repr(before), (name, before, after)
            rejected += 1
            res = client.call(srv_type, node.name(service), request())
            assert check(res), (name, res)
    finally:
        code = node.stop()
        report(capsys, f'{rejected} of {len(BAD_UPDATES[executable])} invalid run-time '
                       f'updates of {executable} rejected, old values kept')
    assert code == 0
    node.assert_clean_log()


@pytest.mark.parametrize('scale', [1e300, 1e-200])
def test_camera_pose_update_with_unnormalized_quaternion(domain_id, client, scale):
    """Check that an accepted camera_pose takes effect exactly, whatever the quaternion scale."""
    node = NodeProcess('camera_projector', domain_id)
    try:
        client.wait_for_service(SetParameters, node.name('camera_projector/set_parameters'))
        pose = [1.0, 2.0, 3.0, scale, 0.0, 0.0, scale]  # 90 degrees about x
        result = set_parameter(client, node, 'camera_projector', 'camera_pose',
                               value(T.PARAMETER_DOUBLE_ARRAY, pose))
        assert result.successful, result.reason
        model = client.call(GetCameraModel, node.name('get_camera_model'),
                            GetCameraModel.Request())
        T_world_camera = np.eye(4)
        T_world_camera[:3, :3] = Rotation.from_euler('x', 90, degrees=True).as_matrix()
        T_world_camera[:3, 3] = pose[:3]
        np.testing.assert_allclose(np.reshape(model.world_to_camera, (4, 4)),
                                   np.linalg.inv(T_world_camera), atol=1e-12)
    finally:
        code = node.stop()
    assert code == 0
    node.assert_clean_log()
