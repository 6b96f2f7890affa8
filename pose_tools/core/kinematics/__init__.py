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

"""Denavit-Hartenberg kinematics: chains, evaluation (FK, Jacobian), presets."""

from .chain import (chain_from_parameters, chain_from_preset, DEFAULT_DH_PRESET, DH_CONVENTIONS,
                    DH_JOINT_TYPES, DHChain, forward_kinematics, jacobian, link_transforms,
                    load_preset, out_of_limits, preset_names)

__all__ = [
    'chain_from_parameters', 'chain_from_preset', 'DEFAULT_DH_PRESET', 'DH_CONVENTIONS',
    'DH_JOINT_TYPES', 'DHChain', 'forward_kinematics', 'jacobian', 'link_transforms',
    'load_preset', 'out_of_limits', 'preset_names',
]
