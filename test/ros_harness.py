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
Start pose_tools executables as real processes and talk to them from a real rclpy client.

Nodes are started the way ``ros2 run`` starts them: the package prefix comes from the ament
index and the executable is ``<prefix>/lib/pose_tools/<name>``. Every process runs with DDS
discovery confined to localhost, in a ROS domain of its test module and in a namespace of its
own, so a leftover node can never answer for the node under test. ``running`` starts the
client of a test module beside its nodes and checks, at the end, that every node exited
cleanly; ``serving`` does so for a single node.
"""

import collections
import contextlib
import itertools
import os
import pathlib
import signal
import subprocess
import sys
import time

from ament_index_python.packages import get_package_prefix
import numpy as np
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from scipy.spatial.transform import Rotation

_counter = itertools.count()
#: The QoS of the nodes' services (pose_tools.nodes.qos.SERVICE_QOS): a client whose
#: answer queue keeps only the default 10 loses answers when more arrive before it spins.
SERVICE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                         reliability=ReliabilityPolicy.RELIABLE)
DOMAIN_BASE = int(os.environ.get('POSE_TOOLS_TEST_DOMAIN_BASE', '70'))
ROOT = pathlib.Path(__file__).resolve().parent.parent
LOG_DIR = ROOT / 'build' / 'test_logs'
UR5E = ['shoulder_pan_joint', 'shoulder_lift_joint', 'elbow_joint', 'wrist_1_joint',
        'wrist_2_joint', 'wrist_3_joint']


def params_file(name):
    """Return the ros arguments that load config/<name> (a parameter file of the package)."""
    return ['--params-file', str(ROOT / 'config' / name)]


def homogeneous(q, p):
    """Return the 4x4 matrix of geometry_msgs (quaternion, point or vector), through scipy."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat([q.x, q.y, q.z, q.w]).as_matrix()
    T[:3, 3] = [p.x, p.y, p.z]
    return T


def pose_matrix(pose):
    """Return the 4x4 matrix of a geometry_msgs Pose."""
    return homogeneous(pose.orientation, pose.position)


def transform_matrix(transform):
    """Return the 4x4 matrix of a geometry_msgs Transform."""
    return homogeneous(transform.rotation, transform.translation)


def report(capsys, text):
    """Print a ``reliability: ...`` line, also under ``pytest -q``."""
    with capsys.disabled():
        print(f'\nreliability: {text}')


def executable_path(name):
    """Return the installed path of a pose_tools executable, resolved like ``ros2 run``."""
    path = pathlib.Path(get_package_prefix('pose_tools')) / 'lib' / 'pose_tools' / name
    if not path.is_file():
        raise FileNotFoundError(f'{path} does not exist: run make setup')
    return path


def ros_env(domain_id, extra=None):
    """
    Return the environment for a ROS process on ``domain_id``, discovery on loopback only.

    ``extra`` sets variables, or removes those whose value is None.
    """
    env = dict(os.environ)
    for name, value in (extra or {}).items():
        if value is None:
            env.pop(name, None)
        else:
            env[name] = value
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env['ROS_DOMAIN_ID'] = str(domain_id)
    env['PYTHONUNBUFFERED'] = '1'
    env.setdefault('RCUTILS_COLORIZED_OUTPUT', '0')
    return env


def unique_namespace(prefix='t'):
    """Return a namespace no other test (or leftover process) uses."""
    return f'/{prefix}_{os.getpid()}_{next(_counter)}'


class _LoggedProcess:
    """A process in its own session whose output goes to a file in LOG_DIR."""

    def __init__(self, command, domain_id, log_name, env=None):
        LOG_DIR.mkdir(parents=True, exist_ok=True)
        self.log_path = LOG_DIR / log_name
        self._log = open(self.log_path, 'w')
        self.process = subprocess.Popen(command, env=ros_env(domain_id, env), stdout=self._log,
                                        stderr=subprocess.STDOUT, start_new_session=True)

    def log(self):
        """Return everything the process printed so far (also once it has ended)."""
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text()


class NodeProcess(_LoggedProcess):
    """A pose_tools executable running as its own process."""

    def __init__(self, executable, domain_id, namespace=None, ros_args=(), args=(), env=None):
        """Start ``executable``; ``env`` changes the environment as ``ros_env``'s extra does."""
        self.executable = executable
        self.namespace = namespace or unique_namespace()
        command = [str(executable_path(executable)), *args, '--ros-args',
                   '-r', f'__ns:={self.namespace}', *ros_args]
        super().__init__(command, domain_id,
                         f'{executable}{self.namespace.replace("/", "_")}.log', env)

    def name(self, relative):
        """Return the absolute name of a topic or service of this node."""
        return f'{self.namespace}/{relative}'

    def assert_alive(self, doing=''):
        """Fail, with the end of the log, if the process has exited."""
        code = self.process.poll()
        assert code is None, (f'{self.executable} in {self.namespace} died (exit {code})'
                              f'{doing}:\n{self.log()[-4000:]}')

    def assert_clean_log(self):
        """Fail if the process printed a Traceback."""
        log = self.log()
        assert 'Traceback' not in log, log[-4000:]

    def wait(self, timeout):
        """Wait for the process to exit; return its exit code (None when still running)."""
        try:
            return self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None

    def stop(self, sig=signal.SIGINT, timeout=10.0):
        """Send ``sig`` and wait; return the exit code (the process is killed after timeout)."""
        if self.process.poll() is None:
            self.process.send_signal(sig)
            if self.wait(timeout) is None:
                self.process.kill()
                self.process.wait()
        self._log.close()
        return self.process.returncode


class Client:
    """A real rclpy participant in the pytest process, in its own context and domain."""

    def __init__(self, domain_id, name='pose_tools_test_client'):
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._clients = {}
        self._answered = set()  # (type, name) of clients that have had an answer

    def close(self):
        """Destroy the node and shut the context down."""
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def spin_for(self, seconds):
        """Process callbacks for ``seconds``."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=min(0.05, max(0.0, end - time.monotonic())))

    def spin_until(self, predicate, timeout):
        """Spin until ``predicate()`` is true; return whether it became true in time."""
        end = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > end:
                return False
            self.executor.spin_once(timeout_sec=0.05)
        return True

    def client(self, srv_type, name):
        """Return a (cached) service client."""
        key = (srv_type, name)
        if key not in self._clients:
            self._clients[key] = self.node.create_client(srv_type, name,
                                                         qos_profile=SERVICE_QOS)
        return self._clients[key]

    def wait_for_service(self, srv_type, name, timeout=20.0):
        """Wait until the service is available; raise ``TimeoutError`` otherwise."""
        client = self.client(srv_type, name)
        if not self.spin_until(lambda: client.service_is_ready(), timeout):
            raise TimeoutError(f'service {name} did not appear within {timeout} s')
        return client

    def call(self, srv_type, name, request, timeout=10.0, resend_after=2.0):
        """
        Call a service with a spin_once loop; return the response or raise TimeoutError.

        A new client can see a service before the server has matched the client's response
        reader; the first answer is then lost (a DDS discovery race, seen here). So until a
        client has had its first answer, the request (every service under test is
        idempotent) is sent once more after ``resend_after`` seconds without an answer, and
        the first answer of either is taken.
        """
        client = self.client(srv_type, name)
        futures = [client.call_async(request)]
        answered = lambda: any(f.done() for f in futures)  # noqa: E731
        if (srv_type, name) in self._answered or timeout <= resend_after:
            resend_after = timeout
        if not self.spin_until(answered, resend_after) and resend_after < timeout:
            futures.append(client.call_async(request))
            self.spin_until(answered, max(timeout - resend_after, 0.0))
        done = [f for f in futures if f.done()]
        for future in futures:
            if not future.done():
                client.remove_pending_request(future)
        if not done:
            raise TimeoutError(f'no answer from {name} within {timeout} s')
        self._answered.add((srv_type, name))
        return done[0].result()


TOOLS_DIR = pathlib.Path(__file__).resolve().parent / 'tools'


class ScriptProcess(_LoggedProcess):
    """A test tool from test/tools run as its own rclpy process."""

    def __init__(self, script, domain_id, args=()):
        super().__init__([sys.executable, str(TOOLS_DIR / script), *map(str, args)], domain_id,
                         f'{script}_{os.getpid()}_{next(_counter)}.log')

    def finish(self, timeout=60.0):
        """Wait for the script to end; return its exit code (killed after ``timeout``)."""
        try:
            code = self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()
            code = self.process.wait()
        self._log.close()
        return code


Running = collections.namedtuple('Running', 'nodes client')


@contextlib.contextmanager
def running(domain_id, nodes, services=(), client_name='pose_tools_test_client'):
    """
    Yield Running(nodes, client) once the services are up; then stop and check the nodes.

    ``nodes`` maps keys to started NodeProcess objects and ``services`` lists the
    (service type, absolute name) pairs to wait for. On exit the client closes and every
    node gets SIGINT: each must exit with code 0 and without a Traceback in its log.
    """
    client = None
    try:
        client = Client(domain_id, name=client_name)
        for srv_type, name in services:
            client.wait_for_service(srv_type, name)
        yield Running(nodes, client)
    finally:
        if client is not None:
            client.close()
        problems = []
        for key, node in nodes.items():
            code = node.stop()
            log = node.log()
            if code != 0 or 'Traceback' in log:
                problems.append(f'{key} exited with {code}:\n{log[-3000:]}')
        assert not problems, '\n'.join(problems)


@contextlib.contextmanager
def serving(domain_id, executable, services=(), ros_args=(), namespace=None):
    """
    Start one executable and yield (node, client) through ``running``.

    ``services`` lists (service type, name relative to the node) pairs to wait for; at the
    end the node is stopped and checked as ``running`` checks it.
    """
    node = NodeProcess(executable, domain_id, namespace=namespace, ros_args=ros_args)
    names = [(srv_type, node.name(name)) for srv_type, name in services]
    with running(domain_id, {executable: node}, names) as ros:
        yield node, ros.client


class Subscription:
    """Collect every message of one topic into a list (in the Client's process)."""

    def __init__(self, client, msg_type, topic, qos=100):
        self.messages = []
        self._sub = client.node.create_subscription(msg_type, topic, self.messages.append, qos)

    def wait_for_count(self, client, count, timeout=10.0):
        """Spin until ``count`` messages arrived; return whether they did."""
        return client.spin_until(lambda: len(self.messages) >= count, timeout)
