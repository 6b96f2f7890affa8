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

"""The QoS every pose_tools node gives its services and its high-rate publishers."""

from rclpy.event_handler import PublisherEventCallbacks
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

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
