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
Executable ``pose_tools_suite``: every pose_tools node in one process, on one executor.

The bundled parameter files (``share/pose_tools/config/three_link.yaml`` and ``camera.yaml``)
are loaded first; ``--ros-args`` given on the command line come after them and win.
"""

import os

from ament_index_python.packages import get_package_share_directory
from pose_tools.nodes.camera_projector import CameraProjector
from pose_tools.nodes.dds_profile import use_bundled_profile
from pose_tools.nodes.dh_pose_publisher import DHPosePublisher
from pose_tools.nodes.rotation_converter import RotationConverter
from pose_tools.nodes.running import run_nodes

NODES = (RotationConverter, DHPosePublisher, CameraProjector)
DEFAULT_PARAMETER_FILES = ('three_link.yaml', 'camera.yaml')


def default_arguments():
    """Return ``--ros-args --params-file ...`` for the bundled defaults."""
    config = os.path.join(get_package_share_directory('pose_tools'), 'config')
    args = ['--ros-args']
    for name in DEFAULT_PARAMETER_FILES:
        args += ['--params-file', os.path.join(config, name)]
    return args


def main(args=None):
    """Run rotation_converter, dh_pose_publisher and camera_projector together (see main)."""
    run_nodes(NODES, args, default_arguments(), use_bundled_profile(os.environ))


if __name__ == '__main__':
    main()
