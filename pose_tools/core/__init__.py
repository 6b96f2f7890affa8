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
Pure-numpy pose mathematics: rotations, transforms, DH kinematics and the pinhole camera.

No module below this package imports rclpy or any message package (a test enforces it).
Conventions, shared by every module: quaternions are (x, y, z, w) (scalar last), angles
are radians unless a degrees flag says otherwise, rotations are active and act on column
vectors, frames are right-handed (REP 103). T_target_source maps points from frame
source into frame target.
"""

from ._arrays import InputError  # noqa: F401
from .camera import *  # noqa: F401,F403
from .kinematics import *  # noqa: F401,F403
from .rotations import *  # noqa: F401,F403
from .transforms import *  # noqa: F401,F403
