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
The launch files and the RViz configuration, run with the real ``ros2 launch``.

Each launch runs as its own process in a session of its own, with ``namespace:=`` a namespace
of its own; a real rclpy client waits for the services there, checks what they answer and what
the topics carry, then sends SIGINT (Ctrl-C) and checks that the launch and every node it
started exited with code 0 and that no process of the session is left. ``rviz2`` is not
installable from PyPI: ``rviz:=true`` is checked in the launch description instead (launch's
Python API, conditions evaluated in a LaunchContext). Without the command line (the optional
``scripts/setup_cli.sh``) the tests that run it skip with the reason CLI_SKIP_REASON, which
test/conftest.py allows under ``make test`` unless POSE_TOOLS_REQUIRE_CLI=1 (as in CI).
"""

import importlib.util
import os
import pathlib
import re
import shutil
import signal
import subprocess
import time

from ament_index_python.packages import get_package_share_directory
from geometry_msgs.msg import PoseArray, PoseStamped
from pose_tools_interfaces.srv import (
    ComputeForwardKinematics, ConvertRotation, GetCameraModel, ProjectPoints)
import pytest
from ros_harness import _LoggedProcess, Client, Subscription, unique_namespace, UR5E
from sensor_msgs.msg import JointState
import yaml

#: The skip reason that test/conftest.py allows when skips are forbidden (see there).
CLI_SKIP_REASON = 'the ros2 command line is not installed'
THREE_LINK = ['joint1', 'joint2', 'joint3']
PANDA = [f'panda_joint{i}' for i in range(1, 8)]
NODES = ('rotation_converter', 'dh_pose_publisher', 'camera_projector')
SHARE = pathlib.Path(get_package_share_directory('pose_tools'))
PANDA_URDF = pathlib.Path(__file__).resolve().parents[1] / 'data' / 'urdf' / 'panda.urdf'


def _cli_missing():
    """Return why ``ros2 launch`` cannot run here, or None when it can."""
    if shutil.which('ros2') is None:
        return 'no ros2 on PATH'
    for module in ('ros2launch', 'launch_ros', 'composition_interfaces'):
        if importlib.util.find_spec(module) is None:
            return f'no Python module {module}'
    return None


needs_cli = pytest.mark.skipif(
    _cli_missing() is not None,
    reason=f'{CLI_SKIP_REASON} ({_cli_missing()}): scripts/setup_cli.sh installs it')


def _session_processes(sid):
    """Return the pids of every live process in session ``sid`` (from /proc)."""
    pids = []
    for stat in pathlib.Path('/proc').glob('[0-9]*/stat'):
        try:
            fields = stat.read_text().rsplit(')', 1)[1].split()
        except (OSError, IndexError):
            continue  # the process ended while we looked
        if int(fields[3]) == sid and fields[0] != 'Z':
            pids.append(int(stat.parent.name))
    return pids


class LaunchProcess(_LoggedProcess):
    """``ros2 launch pose_tools <file> namespace:=<own> ARGS...`` in a session of its own."""

    def __init__(self, launch_file, domain_id, args=()):
        self.namespace = unique_namespace('launch')
        command = ['ros2', 'launch', 'pose_tools', launch_file, *args,
                   f'namespace:={self.namespace}']
        super().__init__(command, domain_id,
                         f'{launch_file}{self.namespace.replace("/", "_")}.log')

    def name(self, relative):
        """Return the absolute name of a topic or service in the launch's namespace."""
        return f'{self.namespace}/{relative}'

    def started(self):
        """Return {pid: process name} of the processes the launch reports starting."""
        return {int(pid): name for name, pid in
                re.findall(r'\[INFO\] \[([\w-]+)\]: process started with pid \[(\d+)\]',
                           self.log())}

    def interrupt(self, timeout=30.0):
        """Send SIGINT (Ctrl-C) to the launch; return its exit code and what is left over."""
        self.process.send_signal(signal.SIGINT)
        try:
            code = self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            code = None
        end = time.monotonic() + 10.0
        while _session_processes(self.process.pid) and time.monotonic() < end:
            time.sleep(0.1)
        left = _session_processes(self.process.pid)
        for pid in left:
            os.kill(pid, signal.SIGKILL)
        if code is None:
            self.process.kill()
            self.process.wait()
        self._log.close()
        return code, left


def _assert_clean_exit(launch):
    """Ctrl-C the launch: it and every node must exit with 0, leaving no process behind."""
    started = launch.started()
    code, left = launch.interrupt()
    log = launch.log()
    assert code == 0 and not left, f'exit {code}, left over {left}:\n{log[-4000:]}'
    for pid, name in started.items():
        assert f'[INFO] [{name}]: process has finished cleanly [pid {pid}]' in log, log[-4000:]
    assert 'Traceback' not in log, log[-4000:]


def _camera_file(tmp_path, fx):
    """Write a camera parameter file: the bundled one with another ``fx``; return its path."""
    content = yaml.safe_load((SHARE / 'config' / 'camera.yaml').read_text())
    content['/**']['ros__parameters']['fx'] = fx
    path = tmp_path / 'camera.yaml'
    path.write_text(yaml.safe_dump(content))
    return path


def _check_running(launch, domain_id, joint_names, base_frame, fx, executables, n_links):
    """Check the services, the topics and the node names of a running launch."""
    client = Client(domain_id, name='launch_test_client')
    try:
        for srv_type, name in ((ConvertRotation, 'convert_rotation'),
                               (ComputeForwardKinematics, 'compute_fk'),
                               (ProjectPoints, 'project_points'),
                               (GetCameraModel, 'get_camera_model')):
            try:
                client.wait_for_service(srv_type, launch.name(name), timeout=60.0)
            except TimeoutError as err:
                pytest.fail(f'{err}:\n{launch.log()[-4000:]}')
        request = ComputeForwardKinematics.Request()
        request.joint_state.position = [0.0] * len(joint_names)
        answer = client.call(ComputeForwardKinematics, launch.name('compute_fk'), request)
        assert answer.success, answer.message
        assert list(answer.joint_names) == joint_names
        assert answer.end_effector_pose.header.frame_id == base_frame
        camera = client.call(GetCameraModel, launch.name('get_camera_model'),
                             GetCameraModel.Request())
        assert camera.success, camera.message
        assert camera.k[0] == fx and camera.k[4] == 525.0

        poses = Subscription(client, PoseStamped, launch.name('end_effector_pose'))
        links = Subscription(client, PoseArray, launch.name('link_poses'))
        publisher = client.node.create_publisher(JointState, launch.name('joint_states'), 10)
        state = JointState(name=joint_names, position=[0.0] * len(joint_names))
        # Publish until the node has matched the publisher (discovery takes seconds here).
        assert client.spin_until(lambda: publisher.publish(state) or poses.messages, 30.0), \
            launch.log()[-4000:]
        assert links.wait_for_count(client, 1)
        pose = poses.messages[0].pose
        expected = answer.end_effector_pose.pose
        assert (pose.position.x, pose.position.y, pose.position.z) == (
            expected.position.x, expected.position.y, expected.position.z)
        # One frame after each link, then the end effector.
        assert len(links.messages[0].poses) == n_links + 1
        last = links.messages[0].poses[-1].position
        assert (last.x, last.y, last.z) == (pose.position.x, pose.position.y, pose.position.z)

        names = set()
        client.spin_until(lambda: names.update(client.node.get_fully_qualified_node_names())
                          or all(f'{launch.namespace}/{n}' in names for n in NODES), 30.0)
        assert {f'{launch.namespace}/{n}' for n in NODES} <= names, names
        assert sorted(re.sub(r'-\d+$', '', name) for name in launch.started().values()) == \
            sorted(executables)
    finally:
        client.close()


# (launch file, arguments, expected joint names, base frame, executables, links: the DH rows,
# the Panda's with its fixed flange, or the joints of a URDF chain); camera_params is
# the bundled file with fx = 600 where 'camera' stands. The suite loads three_link.yaml and
# camera.yaml itself first: the launch's files must win over them.
LAUNCHES = {
    'default': ('pose_tools.launch.py', [], THREE_LINK, 'base_link', NODES, 3),
    'ur5e_single_process': ('pose_tools.launch.py',
                            ['robot_model:=ur5e', 'single_process:=true', 'camera'],
                            UR5E, 'base', ['pose_tools_suite'], 6),
    'xml_panda_three_nodes': ('pose_tools.launch.xml',
                              ['robot_model:=panda', 'single_process:=false', 'camera'],
                              PANDA, 'panda_link0', NODES, 8),
    # The Panda's URDF (a mimic finger, three leaves): its arm from the root to panda_hand,
    # seven joints, then the fixed panda_joint8 and panda_hand_joint.
    'urdf_file_single_process': ('pose_tools.launch.py',
                                 [f'robot_description_file:={PANDA_URDF}',
                                  'end_effector_frame:=panda_hand', 'single_process:=true'],
                                 PANDA, 'panda_link0', ['pose_tools_suite'], 9),
}


@needs_cli
@pytest.mark.parametrize('case', LAUNCHES)
def test_launch_serves_publishes_and_stops_on_ctrl_c(domain_id, tmp_path, case):
    launch_file, args, joint_names, base_frame, executables, n_links = LAUNCHES[case]
    camera = _camera_file(tmp_path, 600.0)
    args = [f'camera_params:={camera}' if arg == 'camera' else arg for arg in args]
    launch = LaunchProcess(launch_file, domain_id, args)
    try:
        fx = 600.0 if any(arg.startswith('camera_params:=') for arg in args) else 525.0
        _check_running(launch, domain_id, joint_names, base_frame, fx, executables, n_links)
    finally:
        _assert_clean_exit(launch)


@needs_cli
@pytest.mark.parametrize('launch_file, single', [('pose_tools.launch.py', 'false'),
                                                 ('pose_tools.launch.xml', 'true')])
def test_launch_loads_a_calibration_file_after_the_camera_params(
        domain_id, tmp_path, launch_file, single):
    """calibration_file (a calibrate_hand_eye output_file) sets camera_projector's pose."""
    pose = [0.04, -0.06, 0.05, 0.0, 0.0, 0.6, 0.8]
    path = tmp_path / 'hand_eye.yaml'
    path.write_text(yaml.safe_dump({'/**': {'ros__parameters': {
        'world_frame': 'tool0', 'camera_frame': 'hand_camera', 'camera_pose': pose}}}))
    launch = LaunchProcess(launch_file, domain_id, [
        f'calibration_file:={path}', f'single_process:={single}'])
    client = Client(domain_id, name='launch_calibration_client')
    try:
        client.wait_for_service(GetCameraModel, launch.name('get_camera_model'), timeout=60.0)
        model = client.call(GetCameraModel, launch.name('get_camera_model'),
                            GetCameraModel.Request())
        # world_to_camera = inverse of the pose: R^T, -R^T t (R of the quaternion 0 0 .6 .8).
        R = [[0.28, -0.96, 0.0], [0.96, 0.28, 0.0], [0.0, 0.0, 1.0]]
        t = [-sum(R[k][i] * pose[k] for k in range(3)) for i in range(3)]
        expected = [R[0][0], R[1][0], R[2][0], t[0], R[0][1], R[1][1], R[2][1], t[1],
                    R[0][2], R[1][2], R[2][2], t[2], 0.0, 0.0, 0.0, 1.0]
        assert max(abs(a - b) for a, b in zip(model.world_to_camera, expected)) < 1e-12, \
            list(model.world_to_camera)
        assert model.k[0] == 525.0  # the bundled camera_params still apply
    finally:
        client.close()
        _assert_clean_exit(launch)


@needs_cli
@pytest.mark.parametrize('argument', ['robot_model:=kuka', 'single_process:=yes'])
def test_launch_refuses_an_unknown_choice(domain_id, argument):
    launch = LaunchProcess('pose_tools.launch.py', domain_id, [argument])
    code = launch.process.wait(timeout=60)
    launch._log.close()
    log = launch.log()
    assert code != 0, log
    name, value = argument.split(':=')
    assert f'Argument "{name}" provided value "{value}" is not valid' in log, log
    assert not launch.started(), log


def _entities(launch_file, arguments):
    """Return the actions a launch file would run with ``arguments``, conditions applied."""
    from launch import LaunchContext
    from launch.actions import DeclareLaunchArgument, GroupAction, IncludeLaunchDescription
    from launch.actions import OpaqueFunction
    from launch.launch_description_sources import AnyLaunchDescriptionSource
    from launch.utilities import perform_substitutions

    context = LaunchContext()
    context.launch_configurations.update(arguments)
    found = []

    def walk(entities):
        for entity in entities:
            condition = getattr(entity, 'condition', None)
            if condition is not None and not condition.evaluate(context):
                continue
            if isinstance(entity, DeclareLaunchArgument):
                entity.execute(context)  # applies the default, checks the choices
            elif isinstance(entity, IncludeLaunchDescription):
                for name, value in entity.launch_arguments:
                    context.launch_configurations[perform_substitutions(context, name)] = \
                        perform_substitutions(context, value)
                walk(entity.launch_description_source.get_launch_description(context)
                     .entities)
            elif isinstance(entity, GroupAction):
                walk(entity.get_sub_entities())
            elif isinstance(entity, OpaqueFunction):
                walk(entity.execute(context) or [])
            else:
                found.append(entity)

    walk(AnyLaunchDescriptionSource(str(SHARE / 'launch' / launch_file))
         .get_launch_description(context).entities)
    return context, found


def _nodes(context, entities):
    """Return [(package, executable, arguments)] of the Node actions among ``entities``."""
    from launch.substitutions import LocalSubstitution
    from launch.utilities import perform_substitutions
    from launch_ros.actions import Node

    def text(value):
        return value if isinstance(value, str) else perform_substitutions(context, value)

    def arguments(node):
        # cmd: the executable, the arguments, then --ros-args and those the launch fills in.
        performed = [perform_substitutions(context, part) for part in node.cmd[1:]
                     if not any(isinstance(sub, LocalSubstitution) for sub in part)]
        return performed[:performed.index('--ros-args')] if '--ros-args' in performed \
            else performed

    return [(text(node.node_package), text(node.node_executable), arguments(node))
            for node in entities if isinstance(node, Node)]


@needs_cli
@pytest.mark.parametrize('launch_file', ['pose_tools.launch.py', 'pose_tools.launch.xml'])
def test_rviz_argument_starts_rviz2_with_the_bundled_config(launch_file):
    rviz = str(SHARE / 'rviz' / 'pose_tools.rviz')
    context, entities = _entities(launch_file, {'rviz': 'true', 'robot_model': 'ur5e'})
    nodes = _nodes(context, entities)
    assert [(package, executable) for package, executable, _ in nodes] == [
        ('pose_tools', 'rotation_converter'), ('pose_tools', 'dh_pose_publisher'),
        ('pose_tools', 'camera_projector'), ('rviz2', 'rviz2')]
    # The fixed frame is the preset's base_frame (UR5e: base); the camera frame comes from
    # camera_projector's own /tf_static.
    assert nodes[3][2] == ['-d', rviz, '-f', 'base']
    # A URDF robot: the fixed frame is its root link.
    context, entities = _entities(launch_file, {'rviz': 'true',
                                                'robot_description_file': str(PANDA_URDF)})
    assert _nodes(context, entities)[3][2] == ['-d', rviz, '-f', 'panda_link0']
    context, entities = _entities(launch_file, {'single_process': 'true'})
    assert [(package, executable) for package, executable, _ in _nodes(context, entities)] == [
        ('pose_tools', 'pose_tools_suite')]
    assert context.launch_configurations['rviz'] == 'false'


def test_rviz_config_shows_tf_markers_poses_and_the_camera_frame():
    config = yaml.safe_load((SHARE / 'rviz' / 'pose_tools.rviz').read_text())
    manager = config['Visualization Manager']
    assert manager['Global Options']['Fixed Frame'] == 'base_link'
    displays = {display['Class']: display for display in manager['Displays']}
    assert set(displays) == {f'rviz_default_plugins/{name}' for name in
                             ('Grid', 'TF', 'RobotModel', 'MarkerArray', 'PoseArray', 'Pose',
                              'Axes')}
    topics = {name: displays[f'rviz_default_plugins/{name}']['Topic']['Value']
              for name in ('MarkerArray', 'PoseArray', 'Pose')}
    model = displays['rviz_default_plugins/RobotModel']
    assert (model['Description Source'], model['Description Topic']['Value'],
            model['Description Topic']['Durability Policy']) == \
        ('Topic', 'robot_description', 'Transient Local')
    assert topics == {'MarkerArray': 'robot_markers', 'PoseArray': 'link_poses',
                      'Pose': 'end_effector_pose'}
    camera = yaml.safe_load((SHARE / 'config' / 'camera.yaml').read_text())
    assert displays['rviz_default_plugins/Axes']['Reference Frame'] == \
        camera['/**']['ros__parameters']['camera_frame']
    assert all(display['Enabled'] for display in displays.values())
