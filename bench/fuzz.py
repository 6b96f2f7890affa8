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
``FUZZ_COUNT`` inputs (default 10,000) from the hypothesis strategies of the test suite
(test/strategies/messages.py), drawn from a seed made of ``FUZZ_SEED`` (printed) and the
target's name.

A failure is anything but:
- services: an answer within the timeout, the process alive, and an answer that satisfies the
  properties of the test suite (test/strategies/properties.py): a successful answer by round
  trips, against scipy and the core's forward kinematics for the node's configuration (read
  from the node), with finite outputs for finite inputs; a rejection with a message of 1 to
  1,000 characters that names the refused field;
- parameters (SetParameters, one entry per parameter per call, then GetParameters): a
  rejected entry has a reason of 1 to 1,000 characters that names the parameter (or is
  rclpy's own type check) and leaves the value as it was; an accepted entry reads back as the
  value sent; the process is alive and a valid request to one of its services is still
  answered correctly;
- topics (bursts of fuzzed messages): afterwards the process is alive, a valid service
  request is answered, a valid joint state still produces ``end_effector_pose`` and the node
  still publishes ``/diagnostics``. A failing burst is replayed one message at a time on a
  fresh process to find the message that breaks it.

Writes bench/results/fuzz.md and fuzz.json (the same numbers, for programs; or into --out)
and exits 0 with failures too (it is a report); the last line names the failure total.
Reproduce a service input with ``--target <target> --index <i>`` (prints the input and the
answer).
"""

import argparse
import array
import itertools
import json
import math
import os
import pathlib
import signal
import subprocess
import sys
import time
import zlib

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Point, PoseStamped, Quaternion
from hypothesis import given, HealthCheck, Phase, settings, Verbosity
from hypothesis import seed as hypothesis_seed
from hypothesis import strategies as st
import numpy as np
from pose_tools import core
from pose_tools.ros_conversions import camera_from_camera_info
from pose_tools_interfaces.srv import (BackprojectPixels, CalibrateHandEye, ComposeTransforms,
                                       ComputeForwardKinematics, ComputeInverseKinematics,
                                       ConvertRotation, GetCameraModel, ProjectPoints)
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import (DescribeParameters, GetParameters, ListParameters,
                                SetParameters, SetParametersAtomically)
from rclpy.qos import QoSProfile
from sensor_msgs.msg import CameraInfo, JointState
from std_msgs.msg import Header

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / 'test'))  # the harness and strategies of the test suite
import ros_harness as rh  # noqa: E402, I100
from strategies import messages as msgs  # noqa: E402
from strategies import properties  # noqa: E402

rh.LOG_DIR = ROOT / 'build' / 'fuzz_logs'

EXECUTABLES = {
    # executable: the nodes it runs (their names; the namespace is the process's own)
    'rotation_converter': ('rotation_converter',),
    'dh_pose_publisher': ('dh_pose_publisher',),
    'camera_projector': ('camera_projector',),
    'pose_tools_suite': ('rotation_converter', 'dh_pose_publisher', 'camera_projector'),
}
TIMEOUT = 10.0           # seconds for every service answer
MAX_EXAMPLES = 20        # failure examples per target in the report
MAX_ISOLATIONS = 20      # failing bursts replayed one message at a time, per target
BURST = 100              # topic messages between two checks
PARAM_SERVICES = ('describe_parameters', 'get_parameter_types', 'get_parameters',
                  'list_parameters', 'set_parameters', 'set_parameters_atomically',
                  'get_type_description')

#: The chain parameters of dh_pose_publisher (core.chain_from_parameters reads them).
CHAIN_PARAMETERS = ('dh_convention', 'joint_names', 'joint_types', 'a', 'alpha', 'd', 'theta',
                    'base_transform', 'tool_transform', 'lower_limits', 'upper_limits')


class StopFuzzing(Exception):
    """Raised by a fuzzing body to end the examples early (``--index``)."""


def each_example(strategy, seed, label, count, body):
    """
    Call ``body(index, value)`` for ``count`` examples of a hypothesis strategy.

    The examples are drawn from a seed made of ``seed`` and ``label``: a run with the same
    seed draws the same inputs for a target (the body's answers do not steer hypothesis, as
    it never fails). A body that raises StopFuzzing ends the examples.
    """
    index = itertools.count()

    @settings(max_examples=count, database=None, deadline=None, phases=(Phase.generate,),
              suppress_health_check=list(HealthCheck), verbosity=Verbosity.quiet,
              print_blob=False)
    @hypothesis_seed(zlib.crc32(f'{seed}:{label}'.encode()))
    @given(strategy)
    def fuzz(value):
        body(next(index), value)

    try:
        fuzz()
    except StopFuzzing:
        pass


SERVICES = {
    # type name: (type, the strategy of its requests for a node's Setup)
    'pose_tools_interfaces/srv/ConvertRotation': (
        ConvertRotation, lambda setup: msgs.rotation_requests()),
    'pose_tools_interfaces/srv/ComposeTransforms': (
        ComposeTransforms, lambda setup: msgs.compose_requests()),
    'pose_tools_interfaces/srv/ComputeForwardKinematics': (
        ComputeForwardKinematics, lambda setup: msgs.fk_requests(setup.joints)),
    'pose_tools_interfaces/srv/ComputeInverseKinematics': (
        ComputeInverseKinematics,
        lambda setup: msgs.ik_requests(setup.joints, setup.chain, setup.base_frame)),
    'pose_tools_interfaces/srv/ProjectPoints': (
        ProjectPoints, lambda setup: msgs.project_requests()),
    'pose_tools_interfaces/srv/BackprojectPixels': (
        BackprojectPixels, lambda setup: msgs.backproject_requests()),
    'pose_tools_interfaces/srv/GetCameraModel': (
        GetCameraModel, lambda setup: msgs.camera_model_requests()),
    'pose_tools_interfaces/srv/CalibrateHandEye': (
        CalibrateHandEye, lambda setup: msgs.hand_eye_requests()),
}


def judge(srv_type, setup, request, response):
    """Return (outcome, problem) of a service answer by the properties of the test suite."""
    try:
        properties.check_answer(srv_type, setup, request, response)
    except AssertionError as error:
        return 'failure', (f'success={response.success}: ' + str(error).strip())[:600]
    except Exception as error:  # a check that cannot even read the answer
        return 'failure', f'success={response.success}: {type(error).__name__}: {error}'[:600]
    return ('accepted' if response.success else 'rejected'), ''


def valid_joint_state(msg, joints):
    """Tell whether a joint state gives every joint once, with a finite position."""
    names = list(msg.name) or list(joints)
    return (len(msg.position) == len(names) and all(names.count(j) == 1 for j in joints)
            and np.isfinite(msg.position).all())


def valid_camera_info(msg, joints):
    try:
        camera_from_camera_info(msg)
    except ValueError:
        return False
    return True


TOPICS = {
    # type name: (type, the strategy of its messages for joint names, the messages' validity)
    'sensor_msgs/msg/JointState': (JointState, msgs.joint_states, valid_joint_state),
    'sensor_msgs/msg/CameraInfo': (CameraInfo, lambda joints: msgs.camera_infos(),
                                   valid_camera_info),
}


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

    # -- setup: the node's configuration, which the properties compare with --------------

    def setup(self, unit):
        """Return the properties' Setup of the unit's current configuration (read from it)."""
        setup = properties.Setup()
        if 'dh_pose_publisher' in unit.nodes:
            names = list(CHAIN_PARAMETERS) + ['base_frame']
            values = self.get_parameters(unit, 'dh_pose_publisher', names) or []
            table = {n: getattr(v, msgs.VALUE_FIELDS[v.type]) for n, v in zip(names, values)
                     if v.type != ParameterType.PARAMETER_NOT_SET}
            table = {n: v if isinstance(v, str) else list(v) for n, v in table.items()}
            setup.base_frame = table.get('base_frame', '')
            try:
                setup.chain = core.chain_from_parameters(
                    {n: table[n] for n in CHAIN_PARAMETERS if n in table})
                setup.joints = list(setup.chain.joint_names)
            except (ValueError, KeyError) as error:
                self.log(f'no chain of the parameters ({error}): FK and IK fail their checks')
        if 'camera_projector' in unit.nodes:
            answer, _ = unit.call(GetCameraModel, 'get_camera_model', GetCameraModel.Request())
            if answer is not None and answer.success:
                setup.camera, setup.camera_pose = properties.camera_setup(answer)
        return setup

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

    # -- health: a valid request to each node of the unit --------------------------------

    def health(self, unit, nodes=None):
        """Return '' when the unit is alive and answers a valid request of each node rightly."""
        if not unit.alive():
            return unit.exit_text()
        nodes = nodes or unit.nodes
        probes = []
        if 'rotation_converter' in nodes:
            probes.append((ConvertRotation, 'convert_rotation', ConvertRotation.Request(
                input_type='quaternion', quaternions=[Quaternion(w=1.0)])))
        if 'dh_pose_publisher' in nodes:
            probes.append((ComputeForwardKinematics, 'compute_fk',
                           ComputeForwardKinematics.Request()))
        if 'camera_projector' in nodes:
            probes.append((ProjectPoints, 'project_points', ProjectPoints.Request(
                points=[Point(x=0.0, y=0.0, z=0.5)])))
            probes.append((GetCameraModel, 'get_camera_model', GetCameraModel.Request()))
        setup = self.setup(unit) if set(nodes) - {'rotation_converter'} else properties.Setup()
        for srv_type, name, request in probes:
            if srv_type is ComputeForwardKinematics:
                request.joint_state = JointState(  # a stamp of its own: with use_sim_time and
                    header=Header(stamp=Time(sec=1)),  # no /clock, now() is zero
                    name=setup.joints, position=[0.1] * len(setup.joints))
            answer, seconds = unit.call(srv_type, name, request)
            if answer is None:
                return (unit.exit_text() if not unit.alive() else
                        f'{name} did not answer a valid request within {TIMEOUT:.0f} s')
            outcome, problem = judge(srv_type, setup, request, answer)
            if outcome == 'failure':  # a refusal can be right: the parameters are fuzzed too
                return f'{name} answered a valid request badly: {problem}'
        return ''

    # -- services --------------------------------------------------------------------

    def fuzz_service(self, unit, service, type_string, label):
        srv_type, strategy = SERVICES[type_string]
        relative = service.rsplit('/', 1)[-1]
        result = Result(label, 'service')
        state = {'setup': self.setup(unit)}
        result.rss_before = unit.rss()

        def one(index, request):
            if self.args.index is not None and index != self.args.index:
                return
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
                state['setup'] = self.setup(unit)
                result.rss_before = None  # a new process: the growth is not comparable
                return
            outcome, problem = judge(srv_type, state['setup'], request, answer)
            if self.args.index is not None:
                print(f'{outcome}: {problem}' if problem else outcome)
                raise StopFuzzing
            result.add(outcome, seconds, problem,
                       f'#{index}: {short(request)}' if outcome == 'failure' else '')

        # The strategy is made for the node's configuration before the first input.
        each_example(strategy(state['setup']), self.args.seed, label, self.args.count, one)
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
            names = self.setup(unit).joints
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
        topic_type, strategy, valid = TOPICS[type_string]
        relative = topic.rsplit('/', 1)[-1]
        result = Result(label, 'topic')
        self.watch_diagnostics(unit)
        joints = self.setup(unit).joints
        result.rss_before = unit.rss()
        state = {'burst': [], 'probe': 0, 'isolations': 0}

        def one(index, msg):
            state['burst'].append((index, msg, 'accepted' if valid(msg, joints) else 'rejected'))
            self.topic_publisher(unit, unit.name(relative), topic_type).publish(msg)
            if index % 10 == 0:
                self.client.executor.spin_once(timeout_sec=0.0)
            if len(state['burst']) == BURST:
                self.check_burst(unit, relative, topic_type, result, state)

        each_example(strategy(joints), self.args.seed, label, self.args.count, one)
        if state['burst']:
            self.check_burst(unit, relative, topic_type, result, state)
        if 'diagnostics' in unit.probes and topic_type is JointState:
            d = unit.probes['diagnostics']
            result.notes.append('node diagnostics at the end: ' + ', '.join(
                f'{k} {d.get(k, "?")}' for k in ('received', 'published', 'dropped')))
        result.rss_after = unit.rss()
        return result

    def check_burst(self, unit, relative, topic_type, result, state):
        """Probe the unit after a burst; find the culprit of a failing one; count the burst."""
        burst, state['burst'] = state['burst'], []
        state['probe'] += 1
        begin = time.perf_counter()
        problem = self.probe_topic(unit, topic_type, state['probe'])
        seconds = time.perf_counter() - begin
        if not problem:
            for _, _, outcome in burst:
                result.add(outcome, seconds)
            return
        self.log(f'{result.target}: after messages #{burst[0][0]}-#{burst[-1][0]}: {problem}')
        culprit = None
        if state['isolations'] < MAX_ISOLATIONS:
            state['isolations'] += 1
            culprit = self.isolate(unit, relative, topic_type, burst, state['probe'])
        else:
            unit.start()
            self.watch_diagnostics(unit)
        result.rss_before = None
        bad = culprit[0] if culprit else len(burst) - 1
        for position, (index, msg, outcome) in enumerate(burst):
            if position != bad:
                result.add(outcome, seconds)
                continue
            where = ('' if culprit else
                     f' (not reproduced alone: the burst #{burst[0][0]}-#{index})')
            result.add('failure', seconds, (culprit[1] if culprit else problem) + where,
                       f'#{index}: {short(msg)}')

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
        state = {'current': self.get_parameters(unit, node, names),
                 'rss': unit.rss(), 'pid': unit.process.process.pid}

        def one(round_, data):
            current = state['current']
            entries = [ParameterMsg(name=d.name, value=data.draw(msgs.parameter_values(
                value if value.type != ParameterType.PARAMETER_NOT_SET else
                ParameterValue(type=d.type)))) for d, value in zip(descriptors, current)]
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
                self.blame_round(unit, node, names, writable, current, entries, answer,
                                 problem, results, f'{prefix}{node} parameters, round {round_}',
                                 seconds)
                if unit.process.process.pid != state['pid']:
                    state['rss'], state['pid'] = None, unit.process.process.pid
                state['current'] = self.get_parameters(unit, node, names) or current
                return
            for entry, res, before, after in zip(entries, answer.results, current, readback):
                problem = ''
                try:
                    if res.successful:
                        assert msgs.same_value(after, msgs.as_sent(entry.value)), \
                            f'accepted, but reads back {short_value(after)}'
                    else:
                        properties.check_reason(entry.name.rsplit('/', 1)[-1], res.reason)
                        assert msgs.same_value(after, before), (
                            f'rejected ({res.reason[:100]!r}), but the value changed from '
                            f'{short_value(before)} to {short_value(after)}')
                except AssertionError as error:
                    problem = str(error)
                outcome = 'failure' if problem else 'accepted' if res.successful else 'rejected'
                results[entry.name].add(outcome, seconds, problem,
                                        f'round {round_}: {entry.name} = '
                                        f'{short_value(entry.value)}' if problem else '')
            state['current'] = readback

        each_example(st.data(), self.args.seed, f'{prefix}{node} parameters', self.args.count,
                     one)
        rss_after = unit.rss()
        for r in results.values():
            r.rss_before, r.rss_after = state['rss'], rss_after
            r.shared_rss = True
        return list(results.values())

    def blame_round(self, unit, node, names, writable, current, entries, answer, problem,
                    results, where, seconds):
        """Charge a round that broke the node to the entry that does it alone (or the last)."""
        shown = '; '.join(f'{n} = {short_value(v)}' for n, v in zip(names, current)
                          if n in writable)
        culprit = self.isolate_parameters(unit, node, names, writable, current, entries)
        self.log(f'{where}: {problem}'
                 + (f' (isolated: {culprit[0]})' if culprit else ' (not isolated)'))
        blamed = culprit[0] if culprit else entries[-1].name
        answered = (list(answer.results) if answer is not None and
                    len(answer.results) == len(entries) else [None] * len(entries))
        for entry, res in zip(entries, answered):
            if entry.name != blamed:  # the node's own verdict on the other entries
                results[entry.name].add('accepted' if res is not None and res.successful
                                        else 'rejected', seconds)
                continue
            text = (f'{culprit[1]}' if culprit else f'{problem} (not reproduced entry by '
                    'entry: charged to the last entry of the round)')
            results[entry.name].add('failure', seconds, text,
                                    f'{where}: {entry.name} = {short_value(entry.value)}, set '
                                    f'on the state {shown}'[:3000])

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


def short_value(value):
    if value.type == ParameterType.PARAMETER_NOT_SET:
        return 'NOT_SET'
    kind = msgs.VALUE_FIELDS[value.type].replace('_value', '')
    return f'{kind} {short(getattr(value, msgs.VALUE_FIELDS[value.type]))}'


# -- the report -------------------------------------------------------------------------

def report(results, seed, count, seconds, not_fuzzed):
    failures = sum(r.failures for r in results)
    lines = [
        '## Fuzzing (make fuzz)', '',
        f'`bench/fuzz.py`: {len(results)} targets, {count:,} inputs each (`FUZZ_COUNT`), seed '
        f'{seed} (`FUZZ_SEED`), {sum(r.inputs for r in results):,} inputs in {seconds / 60:.1f} '
        f'min; **{failures} failures** (goal 0). Real node processes on loopback, the inputs '
        'drawn from the hypothesis strategies of the test suite (test/strategies). Services '
        'answer within 10 s, and every answer satisfies the properties test/reliability checks '
        '(test/strategies/properties.py): a successful one by round trips, against scipy and '
        "the core's forward kinematics for the node's configuration, with finite outputs for "
        'finite inputs (NaN only where docs/CONVENTIONS.md says so); `success=False` with a '
        'message of 1 to 1,000 characters that names the refused field. A rejected parameter '
        'entry keeps its value and has a reason (1 to 1,000 characters) that names the parameter '
        "(or is rclpy's type check), an accepted one reads back; after each burst of 100 topic "
        'messages the process is alive, answers a valid request and (dh_pose_publisher) still '
        'publishes `end_effector_pose` and `/diagnostics`. Topic messages are counted accepted / '
        'rejected by whether they are valid (the node does not answer a message).', '',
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
        (args.out / 'fuzz.json').write_text(json.dumps(
            {'seed': args.seed, 'count': args.count, 'failures': failures,
             'results': [r.__dict__ for r in results], 'not_fuzzed': not_fuzzed}, indent=1))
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
