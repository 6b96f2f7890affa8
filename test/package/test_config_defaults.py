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

"""The bundled parameter files and the nodes' built-in defaults describe the same setup."""

import pathlib

from pose_tools import core
from pose_tools.nodes import camera_projector, dh_pose_publisher, inverse_kinematics
import yaml

CONFIG = pathlib.Path(__file__).resolve().parents[2] / 'config'


def parameters(name):
    return yaml.safe_load((CONFIG / name).read_text())['/**']['ros__parameters']


def test_camera_yaml_equals_node_defaults():
    values = parameters('camera.yaml')
    defaults = {name: default for name, (default, _) in camera_projector.PARAMETERS.items()}
    assert values == defaults


def test_three_link_yaml_equals_node_defaults():
    values = parameters('three_link.yaml')
    assert values['robot_model'] == core.DEFAULT_DH_PRESET
    for name in ('base_frame', 'end_effector_frame'):
        assert values[name] == dh_pose_publisher._DEFAULTS[name]


def test_every_preset_has_a_parameter_file():
    for preset in core.preset_names():
        assert parameters(f'{preset}.yaml')['robot_model'] == preset


def test_every_dh_yaml_has_the_compute_ik_defaults():
    for preset in core.preset_names():
        values = parameters(f'{preset}.yaml')
        assert {name: values[name] for name in inverse_kinematics.DEFAULTS} == \
            inverse_kinematics.DEFAULTS, preset
