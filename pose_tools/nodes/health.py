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

"""A node's health: failures of its guarded callbacks, counted, and /diagnostics once a second."""

import collections
import functools
import threading
import traceback

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from pose_tools.nodes.qos import PUBLISHER_EVENTS
from pose_tools.nodes.text import brief, DIAGNOSTIC_VALUE_LIMIT
from std_msgs.msg import Header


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
