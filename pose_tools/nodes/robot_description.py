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
The ``robot_description`` of ``dh_pose_publisher``: a URDF robot's source, a DH robot's URDF.

A URDF robot (``robot_model: urdf``) is the ``robot_description`` parameter when it is set,
otherwise the latest message on the topic ``robot_description`` (``std_msgs/String``,
reliable, transient local, depth 1, as robot_state_publisher publishes it), so the node
works beside a running robot_state_publisher whichever starts first. A DH robot publishes
the URDF of its chain on that topic with the same QoS.
"""

import typing

from pose_tools import core
from pose_tools.nodes.qos import PUBLISHER_EVENTS
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

#: robot_state_publisher's QoS of robot_description (and what its subscribers ask for).
DESCRIPTION_QOS = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                             reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
DESCRIPTION_TOPIC = 'robot_description'


class Description(typing.NamedTuple):
    """A parsed robot_description: the URDFModel, its text, where it came from, its size."""

    model: typing.Any
    text: str
    source: str   # 'parameter' or 'topic'
    size: int     # bytes of UTF-8

    def summary(self):
        """Return one line about it: source, robot, links and joints."""
        return (f'{self.source}: robot {self.model.name!r}, {len(self.model.links)} links, '
                f'{len(self.model.joints)} joints, {self.size} bytes')


def parse_description(text, source, values):
    """Return the Description of URDF ``text`` under the limits of ``values`` (InputError)."""
    if not isinstance(text, str):
        raise core.InputError('robot_description', f': expected the URDF text, got '
                              f'{type(text).__name__}')
    try:
        model = core.parse_urdf(text, max_bytes=values['max_description_bytes'],
                                max_joints=values['max_links'])
    except core.InputError as err:   # the core's limits are these parameters
        for limit, parameter in (('max_bytes', 'max_description_bytes'),
                                 ('max_joints', 'max_links')):
            if limit in err.problem:
                raise core.InputError(err.field, err.problem.replace(limit, parameter)
                                      + f' (parameter {parameter} raises it)') from None
        raise
    size = len(text.encode('utf-8')) if not text.isascii() else len(text)
    return Description(model, text, source, size)


def check_limits(values, description):
    """Raise InputError when the description exceeds max_description_bytes or max_links."""
    if description.size > values['max_description_bytes']:
        raise core.InputError('max_description_bytes', f': the robot_description in use (from '
                              f'the {description.source}) has {description.size} bytes, more '
                              f'than {values["max_description_bytes"]}')
    joints = len(description.model.joints)
    if joints > values['max_links']:
        raise core.InputError('max_links', f': the robot_description in use (from the '
                              f'{description.source}) has {joints} joints, more than '
                              f'{values["max_links"]}')
    return description


def choose(values, topic, previous):
    """
    Return the Description a URDF configuration uses (or None: none yet).

    The parameter's text when it is set (parsed, or the previous configuration's when the
    text is the same); otherwise ``topic``, the latest valid message of the topic, or, when
    none has come, the description in use (a cleared parameter keeps its robot until the
    topic brings one).
    """
    text = values['robot_description']
    old = None if previous is None else previous.description
    if text:
        if old is not None and old.source == 'parameter' and old.text == text:
            return check_limits(values, old)
        return parse_description(text, 'parameter', values)
    chosen = topic if topic is not None else old
    return None if chosen is None else check_limits(values, chosen)


def waiting_reason(node):
    """Return why a URDF robot has no robot yet (services and dropped joint states say it)."""
    return ('no robot yet: robot_model is urdf and no valid robot_description has arrived '
            '(the parameter robot_description is empty and no valid message came on the '
            f'topic {node.resolve_topic_name(DESCRIPTION_TOPIC)})')


def subscribe(node, callback):
    """
    Subscribe ``callback(text)`` to the robot_description topic (DESCRIPTION_QOS).

    Without QoS-event handlers: rclpy's executor polls each handler on every wake-up, that
    is for every joint state (see ``common.PUBLISHER_EVENTS``); a publisher of an
    incompatible QoS (volatile, say) still logs rclpy's warning in its own log.
    """
    return node.create_subscription(
        String, DESCRIPTION_TOPIC, lambda msg: callback(msg.data), DESCRIPTION_QOS,
        event_callbacks=SubscriptionEventCallbacks(use_default_callbacks=False))


class DescriptionPublisher:
    """
    Publish a DH robot's URDF on robot_description (transient local), when it changes.

    Turned off, the publisher is destroyed, so a node that starts later gets no stale URDF.
    """

    def __init__(self, node):
        self._node = node
        self.publisher = None
        self._sent = None

    def update(self, text, enabled):
        """Publish ``text`` unless it is what was sent last; return whether it published."""
        if not enabled or text is None:
            if self.publisher is not None:
                self._node.destroy_publisher(self.publisher)
            self.publisher, self._sent = None, None
            return False
        if self.publisher is None:
            self.publisher = self._node.create_publisher(String, DESCRIPTION_TOPIC,
                                                         DESCRIPTION_QOS,
                                                         event_callbacks=PUBLISHER_EVENTS)
        if text == self._sent:
            return False
        self.publisher.publish(String(data=text))
        self._sent = text
        return True

    def subscribed(self):
        """Tell whether a subscriber (RViz's RobotModel, say) reads the URDF."""
        return self.publisher is not None and self.publisher.get_subscription_count() > 0
