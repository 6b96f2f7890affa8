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
Denavit-Hartenberg kinematics: chains, evaluation (FK, Jacobian), IK, presets, joint states.

Modules
-------
``chain``
    The DH table check, ``DHChain`` and the compiled plan its evaluation walks.
``evaluation``
    The one chain walker (floats for one configuration, numpy rows for a batch), the pose,
    link frames, geometric Jacobian and limit flags.
``inverse``
    Numerical inverse kinematics (damped least squares with random restarts).
``damped_steps``
    The formulas of one damped least-squares step, for floats and batches (used by
    ``inverse``).
``ik_plan``
    The per-chain constants of ``inverse``: limits, wrap windows, random ranges.
``ik_input``
    The input checks of ``inverse``: options, targets and seeds.
``presets``
    YAML presets and ROS-style parameter dicts.
``joint_states``
    Merging partial joint states by name.
"""

from .chain import (DH_CONVENTIONS, DH_JOINT_TYPES, DHChain)
from .evaluation import (forward_kinematics, jacobian, link_transforms, out_of_limits)
from .ik_input import IK_DEFAULT_WEIGHTS
from .inverse import (IKResult, inverse_kinematics, SOLUTION_TOLERANCE)
from .joint_states import (configuration_from_joint_state, JointStateMerger)
from .presets import (chain_from_parameters, chain_from_preset, DEFAULT_DH_PRESET, load_preset,
                      PARAMETER_KEYS, preset_names)

__all__ = [
    'DH_CONVENTIONS', 'DH_JOINT_TYPES', 'DHChain', 'forward_kinematics', 'jacobian',
    'link_transforms', 'out_of_limits', 'IK_DEFAULT_WEIGHTS', 'IKResult', 'inverse_kinematics',
    'SOLUTION_TOLERANCE',
    'configuration_from_joint_state', 'JointStateMerger',
    'chain_from_parameters', 'chain_from_preset', 'DEFAULT_DH_PRESET', 'load_preset',
    'PARAMETER_KEYS', 'preset_names',
]
