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
The Fast DDS profile of pose_tools' node processes: room in shared memory for large answers.

Fast DDS, Jazzy's default middleware, moves a message between processes of one machine
through the sender's shared-memory segment, 512 KiB by default. A message larger than the free
part of the segment (a ``project_points`` answer of 100,000 points is 2.6 MB) goes out in
pieces as the reader frees them, 15-20 ms late here. The bundled profile
``share/pose_tools/config/fastdds.xml`` keeps Fast DDS' default transports (shared memory and
UDPv4) with a 16 MiB segment; rmw_fastrtps applies ROS_AUTOMATIC_DISCOVERY_RANGE and
ROS_STATIC_PEERS on top of any profile. A node process uses the profile unless the middleware
is not Fast DDS, the user gives a profile of their own (``FASTRTPS_DEFAULT_PROFILES_FILE``,
``FASTDDS_DEFAULT_PROFILES_FILE``, or ``DEFAULT_FASTRTPS_PROFILES.xml`` in the working
directory, which Fast DDS loads by itself), or ``POSE_TOOLS_FASTDDS_PROFILE=none``.

Nothing here runs by itself: each executable's ``main`` calls ``use_bundled_profile(os.environ)``
before ``rclpy.init`` (which creates the DDS participant that reads the profile).
"""

import os

from ament_index_python.packages import get_package_share_directory, PackageNotFoundError

#: Environment variable that turns the bundled profile off (value ``none``).
OPT_OUT = 'POSE_TOOLS_FASTDDS_PROFILE'
#: What Fast DDS 2 (Jazzy) reads; Fast DDS 3 reads FASTDDS_DEFAULT_PROFILES_FILE.
PROFILE_VARIABLE = 'FASTRTPS_DEFAULT_PROFILES_FILE'
_USER_PROFILES = ('FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE')


def bundled_profile():
    """Return the path of the installed ``config/fastdds.xml``, or None when it is not there."""
    try:
        path = os.path.join(get_package_share_directory('pose_tools'), 'config', 'fastdds.xml')
    except PackageNotFoundError:
        return None
    return path if os.path.isfile(path) else None


def use_bundled_profile(environ):
    """
    Point ``environ`` at the bundled profile where it applies (see the module); before rclpy.init.

    Returns a sentence for the start-up log saying which profile the process uses and why.
    """
    if environ.get(OPT_OUT, '').lower() == 'none':
        return f'Fast DDS profile: the middleware default ({OPT_OUT}=none)'
    rmw = environ.get('RMW_IMPLEMENTATION', '') or 'rmw_fastrtps_cpp'
    if not rmw.startswith('rmw_fastrtps'):
        return f'Fast DDS profile: none ({rmw} is not Fast DDS)'
    for name in _USER_PROFILES:
        if environ.get(name):
            return f"Fast DDS profile: the user's ({name}={environ[name]})"
    if os.path.isfile('DEFAULT_FASTRTPS_PROFILES.xml'):
        return "Fast DDS profile: the user's (DEFAULT_FASTRTPS_PROFILES.xml here)"
    path = bundled_profile()
    if path is None:
        return 'Fast DDS profile: the middleware default (config/fastdds.xml is not installed)'
    environ[PROFILE_VARIABLE] = path
    return f"Fast DDS profile: pose_tools' {path} (16 MiB shared-memory segment)"
