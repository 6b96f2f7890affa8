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

"""Service callbacks that always answer: size checks, ``success=False`` and the reason, workers."""

import queue
import threading

from pose_tools.nodes.limits import limit_values
from pose_tools.nodes.qos import SERVICE_QOS
from pose_tools.nodes.text import brief, MESSAGE_LIMIT
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.task import Future


#: What a handler returns that leaves the request to the next handler (``first`` of a worker
#: service's handler: the worker answers it).
NOT_ANSWERED = object()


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
    A handler that returns ``NOT_ANSWERED`` leaves the request unanswered: None.
    """
    service = srv_type.__name__

    def callback(request, response):
        try:
            if size_check is not None:
                size_check.check(request, *limit_values(node))
            outcome = handler(request, response)
            if outcome is NOT_ANSWERED:
                return None
            met = outcome is not False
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
    runs on the worker. A handler with a ``first`` method (a quick answer, bounded in time)
    runs that on the executor's thread first; it answers, or returns ``NOT_ANSWERED`` and
    the worker answers. The service has a callback group of its own, so joint states, timers
    and other services go on meanwhile; its own requests wait in their queue, one at a time.
    """
    async def callback(request, response):
        try:
            handler = bind(request)
        except Exception as err:  # noqa: B902 - a bug: answered as one by serve
            def handler(request, response, err=err):
                raise err
        first = getattr(handler, 'first', None)
        if first is not None:
            answered = serve(node, srv_type, first, health, size_check)(request, response)
            if answered is not None:
                return answered
        answer = serve(node, srv_type, handler, health, size_check)
        return await worker.submit(node.executor, answer, request, response)
    return node.create_service(srv_type, name, callback, qos_profile=SERVICE_QOS,
                               callback_group=MutuallyExclusiveCallbackGroup())
