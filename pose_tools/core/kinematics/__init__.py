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
Serial-chain kinematics: one chain model read from DH tables or URDF, FK, Jacobian, IK.

Modules
-------
``chain``
    The one model of a serial chain (``Chain``, ``ChainJoint``) and its checks.
``plan``
    Its compiled form, the steps the walker of ``evaluation`` runs.
``dh``
    The DH table check and ``DHChain``, which compiles into a ``Chain``.
``evaluation``
    The one chain walker (floats for one configuration, numpy rows for a batch), the pose,
    link frames, geometric Jacobian and limit flags.
``ik``
    Inverse kinematics: closed forms of 6R chains with a spherical wrist or of UR-type
    geometry (``ik.closed_form``), numerical damped least squares with random restarts for
    every chain, one solver for a single target and a batch.
``presets``
    YAML presets and ROS-style parameter dicts.
``urdf``, ``urdf_read``, ``urdf_xml``
    The URDF reader (safe XML, the tree, chain selection) and ``URDFModel``.
``urdf_export``
    Any chain written as an equivalent URDF.
``joint_states``
    Merging partial joint states by name.
"""

from .chain import Chain, CHAIN_JOINT_KINDS, ChainJoint
from .dh import DH_CONVENTIONS, DH_JOINT_TYPES, DHChain
from .evaluation import (forward_kinematics, jacobian, link_transforms, out_of_limits)
from .ik import (closed_form_of, closed_form_solutions, ClosedForm, ClosedFormSolutions,
                 IK_DEFAULT_WEIGHTS, IKResult, inverse_kinematics, SOLUTION_TOLERANCE)
from .joint_states import (configuration_from_joint_state, JointStateMerger)
from .presets import (chain_from_parameters, chain_from_preset, DEFAULT_DH_PRESET, load_preset,
                      PARAMETER_KEYS, preset_names)
from .urdf import DEFAULT_MAX_URDF_BYTES, parse_urdf, URDFJoint, URDFModel
from .urdf_export import urdf_from_chain

__all__ = [
    'Chain', 'CHAIN_JOINT_KINDS', 'ChainJoint', 'DH_CONVENTIONS', 'DH_JOINT_TYPES', 'DHChain',
    'forward_kinematics', 'jacobian', 'link_transforms', 'out_of_limits', 'IK_DEFAULT_WEIGHTS',
    'IKResult', 'inverse_kinematics', 'closed_form_of', 'closed_form_solutions', 'ClosedForm',
    'ClosedFormSolutions', 'SOLUTION_TOLERANCE',
    'configuration_from_joint_state', 'JointStateMerger',
    'chain_from_parameters', 'chain_from_preset', 'DEFAULT_DH_PRESET', 'load_preset',
    'PARAMETER_KEYS', 'preset_names',
    'DEFAULT_MAX_URDF_BYTES', 'parse_urdf', 'URDFJoint', 'URDFModel', 'urdf_from_chain',
]
