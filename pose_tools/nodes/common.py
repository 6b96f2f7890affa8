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

"""Pieces every pose_tools node shares: guarded callbacks, service answers, the ``main`` idiom."""

import collections
import functools
import queue
import sys
import threading
import time
import traceback

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from pose_tools.nodes.dds_profile import use_bundled_profile
from pose_tools.nodes.limits import limit_values
from rcl_interfaces.msg import SetParametersResult
import rclpy
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.event_handler import PublisherEventCallbacks
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.task import Future
from std_msgs.msg import Header

#: Event callbacks for high-rate publishers: none. rclpy's defaults add two QoS-event
#: handlers (incompatible QoS, incompatible type) per publisher, and its executor polls every
#: handler in Python on every wake-up: about 10 us each per message. The subscriber side of
#: an incompatible pairing still logs the same warning (the event fires on both ends), and
#: our own subscriptions keep their default handlers.
PUBLISHER_EVENTS = PublisherEventCallbacks(use_default_callbacks=False)

#: Queue of every service (requests in, answers out). The ROS default keeps the last 10, so
#: requests that arrive while a long one is served were dropped unanswered; 1000 queued
#: requests hold a client that calls every millisecond through a one-second request.
SERVICE_QUEUE_DEPTH = 1000
SERVICE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=SERVICE_QUEUE_DEPTH,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)

#: Longest echo of input in a log line, and longest answer message (characters).
LOG_TEXT_LIMIT = 300
MESSAGE_LIMIT = 1000
#: Longest value of a diagnostics key (characters): lists of names are cut to it.
DIAGNOSTIC_VALUE_LIMIT = 500


def brief(text, limit=LOG_TEXT_LIMIT):
    """Return text cut to at most ``limit`` characters, saying how much was left out."""
    text = str(text)
    if len(text) <= limit:
        return text
    keep = max(limit - 40, limit // 2)
    return f'{text[:keep]}... ({len(text) - keep} more characters)'


def brief_list(names, limit=DIAGNOSTIC_VALUE_LIMIT):
    """Return names joined by ', ', cut to about ``limit`` characters with the count left out."""
    out, length = [], 0
    names = list(names)
    for index, name in enumerate(names):
        name = brief(name, 64)
        if length + len(name) > limit:
            return ', '.join(out) + f', ... ({len(names) - index} more)'
        out.append(name)
        length += len(name) + 2
    return ', '.join(out)


class Health:
    """
    What went wrong in one node's callbacks: counts, last reasons, failures by callback.

    :meth:`guard` wraps a callback so that an exception never leaves it (an exception that
    leaves a callback ends the executor's spin, and with it every node of the process): the
    failure is counted, logged once per callback and exception type with its reason, and the
    callback's ``fallback`` result is returned.
    """

    def __init__(self, node):
        self._node = node
        self.counts = collections.Counter()
        self.last = {}
        self._logged = set()
        self._lock = threading.Lock()   # a Worker's thread counts too

    def count(self, key, reason=None):
        """Count one event ``key``; keep ``reason`` (shortened) as its last one."""
        with self._lock:
            self.counts[key] += 1
            if reason is not None:
                self.last[key] = brief(reason)

    def failed(self, where, err):
        """Record an exception raised in callback ``where`` (logged once per type)."""
        if not self._node.context.ok():
            return  # Ctrl-C shut the context down under the callback: not a failure
        frame = traceback.extract_tb(err.__traceback__)[-1:] or None
        at = f' at {frame[0].filename.rsplit("/", 1)[-1]}:{frame[0].lineno}' if frame else ''
        reason = f'{where}: {type(err).__name__}: {brief(err)}{at}'
        self.count('callback_failures', reason)
        key = (where, type(err).__name__)
        if key not in self._logged:
            self._logged.add(key)
            self._node.get_logger().error(
                f'callback failed (counted in /diagnostics, logged once): {reason}')

    def guard(self, where, callback, fallback=None):
        """Return ``callback`` wrapped so that no exception leaves it (see the class)."""
        @functools.wraps(callback)  # keeps the signature: rclpy reads it (message info)
        def guarded(*args):
            try:
                return callback(*args)
            except Exception as err:  # noqa: B902 - the point: nothing may end the spin
                self.failed(where, err)
                return fallback(err) if fallback is not None else None
        return guarded

    def key_values(self, *pairs):
        """Return KeyValues of ``pairs`` then of the counts and last reasons, all shortened."""
        values = [KeyValue(key=k, value=brief(v, DIAGNOSTIC_VALUE_LIMIT)) for k, v in pairs]
        with self._lock:  # copies: a Worker's thread may count meanwhile
            counts, last = dict(self.counts), dict(self.last)
        for key in sorted(set(counts) | {'callback_failures'}):
            values.append(KeyValue(key=key, value=str(counts.get(key, 0))))
        for key in sorted(last):
            values.append(KeyValue(key=f'last_{key}_reason', value=last[key]))
        return values

    def status(self, name, message, *pairs, level=None):
        """Return a DiagnosticStatus of the node (ERROR level once a callback has failed)."""
        if level is None:
            level = DiagnosticStatus.OK
        if self.counts['callback_failures']:
            level = DiagnosticStatus.ERROR
            message = f'{message}; callbacks failed' if message != 'ok' else 'callbacks failed'
        return DiagnosticStatus(level=level, name=f'{self._node.get_fully_qualified_name()}: '
                                f'{name}', message=message, values=self.key_values(*pairs))


class SequenceGaps:
    """
    Count messages lost before the callback from the publishers' sequence numbers.

    DDS numbers every publisher's messages 1, 2, 3, ...; rclpy hands the number to a callback
    that takes a message info. A jump means messages were dropped on the way (the queue was
    full, or the network). The message info does not say which publisher sent a message, so
    every message continues the stream whose last number is the closest below its own, one
    stream per matched publisher (``publisher_count()``, asked when a new stream appears;
    the streams updated longest ago go first): exact for one publisher, an estimate for
    several. Fast DDS does not raise rclpy's message-lost event for a full queue, so this is
    what tells that a queue overflowed.
    """

    def __init__(self, publisher_count):
        self.lost = 0
        self._publisher_count = publisher_count
        self._last = []   # the last number of every stream, the most recently updated last

    def update(self, info):
        """Account for one message of message info ``info`` (a dict, as rclpy gives it)."""
        number = info.get('publication_sequence_number') if isinstance(info, dict) else None
        if not number:
            return
        below = [last for last in self._last if last < number]
        if below:
            last = max(below)
            self.lost += number - last - 1
            self._last.remove(last)
        else:
            keep = max(self._publisher_count() - 1, 0)
            del self._last[:max(len(self._last) - keep, 0)]
        self._last.append(number)


class DiagnosticsTimer:
    """Publish ``status()`` (a DiagnosticStatus) on /diagnostics once a second, guarded."""

    def __init__(self, node, health, status):
        self._node, self._status = node, status
        self.publisher = node.create_publisher(DiagnosticArray, '/diagnostics', 10,
                                               event_callbacks=PUBLISHER_EVENTS)
        node.create_timer(1.0, health.guard('diagnostics', self.publish))

    def publish(self):
        """Publish one DiagnosticArray now."""
        self.publisher.publish(DiagnosticArray(
            header=Header(stamp=self._node.get_clock().now().to_msg()), status=[self._status()]))


def refused(err):
    """Return the SetParametersResult of a parameter callback that failed with ``err``."""
    return SetParametersResult(successful=False, reason=f'internal error while checking the '
                               f'parameters (a bug): {type(err).__name__}: {brief(err)}')


def guard_parameters(node, health, check, apply=None):
    """
    Register ``check`` (a set-parameters callback) and ``apply`` (post-set), both guarded.

    A check that raises refuses the update as an internal error (``refused``); an ``apply``
    that raises is counted and logged by ``health``.
    """
    node.add_on_set_parameters_callback(health.guard('parameter check', check, refused))
    if apply is not None:
        node.add_post_set_parameters_callback(health.guard('parameter update', apply))


def serve(node, srv_type, handler, health, size_check=None):
    """
    Wrap ``handler(request, response)`` as a service callback that always answers.

    ``size_check`` (a ``limits.SizeCheck`` of the request type) measures the request against
    the node's ``max_items`` and ``max_string_length`` first. The handler fills the response
    and may raise ``ValueError`` for bad input; the answer is then a fresh response with
    ``success=False`` and the reason (shortened), and a throttled warning. A handler that
    returns ``False`` answered a valid request it could not meet (e.g. an unreachable pose):
    its filled response goes out with ``success=False`` and its message, counted as
    ``unmet_requests``. Any other exception is a bug: answered ``success=False`` as an
    internal error, counted and logged once by ``health``. Either way the node keeps serving.
    """
    service = srv_type.__name__

    def callback(request, response):
        try:
            if size_check is not None:
                size_check.check(request, *limit_values(node))
            met = handler(request, response) is not False
        except ValueError as err:
            health.count('rejected_requests', f'{service}: {err}')
            node.get_logger().warning(f'rejected {service} request: {brief(err)}',
                                      throttle_duration_sec=1.0)
            return _failure(srv_type, brief(err, MESSAGE_LIMIT))
        except Exception as err:  # noqa: B902 - a bug must not end the node
            health.failed(service, err)
            return _failure(srv_type, f'internal error in {service} (a bug, please report '
                            f'it): {type(err).__name__}: {brief(err)}')
        health.count('answered_requests')
        if not met:
            health.count('unmet_requests', f'{service}: {response.message}')
        response.success = met
        response.message = brief(response.message, MESSAGE_LIMIT)
        return response
    return callback


def _failure(srv_type, message):
    response = srv_type.Response()
    response.success = False
    response.message = message
    return response


def create_service(node, srv_type, name, handler, health, size_check=None):
    """Create service ``name`` of ``node`` on SERVICE_QOS, answered through :func:`serve`."""
    return node.create_service(srv_type, name, serve(node, srv_type, handler, health, size_check),
                               qos_profile=SERVICE_QOS)


class Worker:
    """
    One daemon thread that runs long service work while the executor serves everything else.

    :meth:`submit` queues a call and returns an rclpy ``Future`` of its result; completing it
    wakes the executor. Calls run one at a time, in order. The thread is a daemon: Ctrl-C
    does not wait for a call in progress.
    """

    def __init__(self, name):
        self._jobs = queue.SimpleQueue()
        threading.Thread(target=self._run, name=name, daemon=True).start()

    def _run(self):
        while True:
            self._jobs.get()()

    def submit(self, executor, function, *args):
        """Queue ``function(*args)``; return the Future of its result (or exception)."""
        future = Future(executor=executor)
        future.add_done_callback(lambda _: None)  # scheduled on completion: wakes the executor

        def job():
            try:
                future.set_result(function(*args))
            except BaseException as err:  # noqa: B902 - handed to the awaiting callback
                future.set_exception(err)
        self._jobs.put(job)
        return future


def create_worker_service(node, srv_type, name, bind, health, worker, size_check=None):
    """
    Create service ``name`` whose requests are answered on ``worker``'s thread.

    ``bind(request)`` runs on the executor's thread (where it can take consistent copies of
    the node's state) and returns the handler ``(request, response)`` of :func:`serve`, which
    runs on the worker. The service has a callback group of its own, so joint states, timers
    and other services go on meanwhile; its own requests wait in their queue, one at a time.
    """
    async def callback(request, response):
        try:
            handler = bind(request)
        except Exception as err:  # noqa: B902 - a bug: answered as one by serve
            def handler(request, response, err=err):
                raise err
        answer = serve(node, srv_type, handler, health, size_check)
        return await worker.submit(node.executor, answer, request, response)
    return node.create_service(srv_type, name, callback, qos_profile=SERVICE_QOS,
                               callback_group=MutuallyExclusiveCallbackGroup())


def _context_shut_down(within):
    """Tell whether the default context is shut down now or within ``within`` seconds."""
    deadline = time.monotonic() + within
    while rclpy.ok():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.005)
    return True


def spin(executor, nodes):
    """
    Spin until shutdown; an exception out of one callback is logged and the spin goes on.

    Every pose_tools callback is guarded (``Health.guard``, ``serve``), so this is the last
    line: rclpy's own ``spin`` would end on the first exception and take every node of the
    process (the suite) with it.
    """
    failures = 0
    while rclpy.ok(context=executor.context):
        try:
            # No timeout: a shutdown wakes the executor, and rclpy builds an rcl timer for
            # every wake-up of a spin_once with a timeout (about 10 us a request).
            executor.spin_once()
        except (KeyboardInterrupt, ExternalShutdownException):
            raise
        except Exception as err:  # noqa: B902 - see the docstring
            if not rclpy.ok(context=executor.context):
                break
            failures += 1
            if failures == 1 and nodes:
                nodes[0].get_logger().error(
                    f'a callback failed outside the guards: {type(err).__name__}: '
                    f'{brief(err)}; spinning on')


def run_node(node_class, args=None):
    """Create ``node_class()``, spin it until shutdown and exit cleanly (Jazzy idiom)."""
    run_nodes((node_class,), args)


def run_nodes(node_classes, args=None, default_args=()):
    """
    Spin one instance of each class on one executor until shutdown.

    ``default_args`` (e.g. ``--ros-args --params-file ...``) go before the command line's own
    arguments, so the command line wins. An invalid start-up configuration is printed with
    the parameter it names and the process exits with status 2; Ctrl-C exits with 0.
    """
    argv = list(sys.argv if args is None else args)
    profile = use_bundled_profile()  # read when rclpy.init creates the DDS participant
    rclpy.init(args=argv[:1] + list(default_args) + argv[1:])
    executor = SingleThreadedExecutor()
    nodes = []
    node_class = node_classes[0]
    try:
        try:
            for node_class in node_classes:
                nodes.append(node_class())
                executor.add_node(nodes[-1])
            nodes[0].get_logger().info(profile)
        except (ValueError, ParameterException) as err:
            # Only while constructing: an error raised by a callback while spinning is a bug,
            # not an invalid configuration, and must not be reported as one.
            print(f'[FATAL] {node_class.__name__}: invalid configuration: {err}',
                  file=sys.stderr)
            sys.exit(2)
        spin(executor, nodes)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        # SIGINT can land in the middle of a callback or of the start-up: rclpy's handler shuts
        # the context down, so the next publish or create fails, and a KeyboardInterrupt inside
        # a message conversion in C++ comes out as a SystemError or RuntimeError. That is
        # Ctrl-C, not a bug. rclpy shuts the context down from its own signal thread, which
        # can be a few milliseconds behind the interrupt: give it that time.
        if not _context_shut_down(within=0.5):
            raise
    finally:
        for node in nodes:
            node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown()
