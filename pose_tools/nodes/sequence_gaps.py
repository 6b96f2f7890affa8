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

"""Messages lost on the way to a subscription, counted from the publishers' sequence numbers."""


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
