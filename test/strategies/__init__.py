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
The hypothesis strategies of the test suite and of ``make fuzz`` (bench/fuzz.py), in one place.

- ``values``: floats, arrays and strings (numpy and hypothesis only: the core tests use it).
- ``tolerances``: every tolerance the properties use, each defined once.
- ``messages``: requests, messages and parameter values of the pose_tools nodes (ROS).
- ``properties``: what a node's answer to such a request must satisfy (checked against scipy
  and the core's own references), shared by test/reliability and the fuzzer.
"""
