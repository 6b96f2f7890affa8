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
package.xml declares every package that the code, the launch files and the tests use.

Every top-level import of ``pose_tools/``, ``launch/``, ``test/``, ``bench/`` and ``scripts/``
is either the standard library, a module of this repository, or mapped in IMPORT_KEYS to the
rosdep key that package.xml must declare (an exec dependency for the package and its launch
files, any kind for tests, bench and scripts). Every declared key is a rosdep key that exists
(KNOWN_ROSDEP_KEYS, below) or a package of this repository, and the pip-only test packages are
named in the README.
"""

import ast
import pathlib
import re
import sys
import xml.etree.ElementTree as ElementTree

ROOT = pathlib.Path(__file__).resolve().parents[2]
RUNTIME_DIRS = ('pose_tools', 'launch')
TEST_DIRS = ('test', 'bench', 'scripts')
#: Import name -> rosdep key (ROS packages are their own key).
IMPORT_KEYS = {
    'numpy': 'python3-numpy', 'yaml': 'python3-yaml', 'scipy': 'python3-scipy',
    'hypothesis': 'python3-hypothesis', 'cv2': 'python3-opencv', 'pytest': 'python3-pytest',
    'matplotlib': 'python3-matplotlib', 'PIL': 'python3-pil',
    **{name: name for name in (
        'ament_index_python', 'rclpy', 'builtin_interfaces', 'diagnostic_msgs',
        'geometry_msgs', 'rcl_interfaces', 'sensor_msgs', 'std_msgs', 'std_srvs', 'tf2_msgs',
        'visualization_msgs', 'pose_tools_interfaces', 'launch', 'launch_ros',
        'rosidl_parser', 'ament_flake8', 'ament_pep257', 'pinocchio')},
}
#: Imports without a rosdep key, installed from pip (requirements/test.txt, bench.txt).
PIP_ONLY = {'roboticstoolbox': 'roboticstoolbox-python', 'spatialmath': 'spatialmath-python',
            'eaik': 'eaik', 'pytracik': 'pytracik'}
#: The rosdep keys package.xml may use: ROS 2 Jazzy packages (keys of the jazzy distribution)
#: and keys of rosdep's python.yaml. A new dependency needs its key checked and added here.
KNOWN_ROSDEP_KEYS = {
    'ament_copyright', 'ament_flake8', 'ament_index_python', 'ament_pep257',
    'builtin_interfaces', 'diagnostic_msgs', 'geometry_msgs', 'launch', 'launch_ros',
    'launch_xml', 'rcl_interfaces', 'rclpy', 'ros2launch', 'rosidl_parser', 'rviz2',
    'pinocchio', 'rviz_default_plugins', 'sensor_msgs', 'std_msgs', 'std_srvs', 'tf2_msgs',
    'tf2_ros', 'visualization_msgs',
    'python3-hypothesis', 'python3-matplotlib', 'python3-numpy', 'python3-opencv',
    'python3-pil', 'python3-pytest', 'python3-scipy', 'python3-yaml',
}
EXEC_TAGS = ('depend', 'exec_depend')
ALL_TAGS = EXEC_TAGS + ('build_depend', 'build_export_depend', 'test_depend')


def _declared(tags):
    """Return the keys package.xml declares with any of ``tags``."""
    root = ElementTree.parse(ROOT / 'package.xml').getroot()
    return {element.text.strip() for tag in tags for element in root.iter(tag)}


def _python_files(dirs):
    """Return the .py files under ``dirs`` (not the build trees)."""
    return [path for name in dirs for path in sorted((ROOT / name).rglob('*.py'))]


def _local_modules():
    """Return the importable names this repository defines (packages and script modules)."""
    files = _python_files(RUNTIME_DIRS + TEST_DIRS)
    packages = {path.parent.name for path in files if path.name == '__init__.py'}
    return {path.stem for path in files} | packages


def _imports(dirs):
    """Return {top-level imported name: first file importing it} of the files under ``dirs``."""
    found = {}
    for path in _python_files(dirs):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module]
            else:
                continue
            for name in names:
                found.setdefault(name.split('.')[0], path.relative_to(ROOT))
    local = _local_modules()
    return {name: path for name, path in found.items()
            if name not in sys.stdlib_module_names and name not in local}


def test_every_runtime_import_is_an_exec_dependency():
    imports = _imports(RUNTIME_DIRS)
    assert {'rclpy', 'launch_ros', 'ament_index_python', 'tf2_msgs'} <= set(imports)
    unmapped = {name: str(path) for name, path in imports.items() if name not in IMPORT_KEYS}
    assert not unmapped, f'imports without a rosdep key in IMPORT_KEYS: {unmapped}'
    missing = {IMPORT_KEYS[name] for name in imports} - _declared(EXEC_TAGS)
    assert not missing, f'package.xml lacks exec_depend {sorted(missing)}'


def test_every_test_import_is_declared_or_a_documented_pip_package():
    imports = _imports(TEST_DIRS)
    assert {'pytest', 'scipy', 'roboticstoolbox'} <= set(imports)
    unmapped = {name: str(path) for name, path in imports.items()
                if name not in IMPORT_KEYS and name not in PIP_ONLY}
    assert not unmapped, f'imports without a rosdep key in IMPORT_KEYS: {unmapped}'
    missing = {IMPORT_KEYS[name] for name in imports if name in IMPORT_KEYS} - _declared(ALL_TAGS)
    assert not missing, f'package.xml lacks {sorted(missing)}'
    readme = (ROOT / 'README.md').read_text()
    undocumented = [pip for name, pip in PIP_ONLY.items() if name in imports and pip not in readme]
    assert not undocumented, f'README does not name the pip-only packages {undocumented}'


def test_every_package_a_launch_file_starts_is_an_exec_dependency():
    packages = set()
    for path in sorted((ROOT / 'launch').iterdir()):
        packages |= set(re.findall(r"""\b(?:pkg|package)=['"](\w+)['"]""", path.read_text()))
        packages |= set(re.findall(r'\$\(find-pkg-share (\w+)\)', path.read_text()))
    assert {'pose_tools', 'rviz2'} <= packages
    assert not packages - {'pose_tools'} - _declared(EXEC_TAGS)


def test_declared_keys_exist():
    local = {ElementTree.parse(path).getroot().findtext('name')
             for path in ROOT.glob('*/package.xml')}
    assert local == {'pose_tools_interfaces'}
    unknown = _declared(ALL_TAGS) - KNOWN_ROSDEP_KEYS - local
    assert not unknown, f'not known rosdep keys: {sorted(unknown)}'
    assert len(ElementTree.parse(ROOT / 'package.xml').getroot().findall('*')) == len(
        {(e.tag, e.text) for e in ElementTree.parse(ROOT / 'package.xml').getroot()}), \
        'a tag is declared twice'
