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
Rewrite the build-machine paths that the ROS 2 PyPI wheels bake into their CMake exports.

The wheels were built in a manylinux image whose interpreter lived in /opt/python/cp311-cp311,
and their exported CMake targets name its include and site-packages directories. Building an
interface package against them fails until those paths point at this interpreter. Run it with
the virtualenv's Python; it is idempotent (a second run changes nothing).
"""

import pathlib
import sys
import sysconfig

BUILD_PREFIX = '/opt/python/cp311-cp311'


def replacements():
    """Return (old, new) path pairs, most specific first."""
    version = f'python{sys.version_info.major}.{sys.version_info.minor}'
    include = sysconfig.get_paths()['include']
    purelib = sysconfig.get_paths()['purelib']
    return [
        (f'{BUILD_PREFIX}/include/{version}', include),
        (f'{BUILD_PREFIX}/lib/{version}/site-packages', purelib),
        (BUILD_PREFIX, sys.prefix),
    ]


def main():
    prefix = pathlib.Path(sys.prefix)
    pairs = replacements()
    changed = 0
    for root in (prefix / 'share', prefix / 'lib' / 'cmake'):
        if not root.is_dir():
            continue
        for path in root.rglob('*.cmake'):
            text = path.read_text()
            if BUILD_PREFIX not in text:
                continue
            for old, new in pairs:
                text = text.replace(old, new)
            path.write_text(text)
            changed += 1
    print(f'fix_ros_wheel_cmake: rewrote {changed} CMake file(s) under {prefix}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
