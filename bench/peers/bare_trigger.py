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

"""Benchmark peer: the barest rclpy service, ``std_srvs/Trigger`` answering at once."""

from peer_main import run
from std_srvs.srv import Trigger


def answer(request, response):
    response.success = True
    return response


def main():
    run('bare_trigger', lambda node: node.create_service(Trigger, 'trigger', answer))


if __name__ == '__main__':
    main()
