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
DH presets and ROS-style parameter dicts: the YAML files of ``pose_tools/presets``.

A preset's keys are the ROS parameters of the ``dh_pose_publisher`` node,
:data:`PARAMETER_KEYS`; :func:`chain_from_parameters` builds the chain such a dict describes.
"""

import pathlib

import numpy as np
import yaml

from .dh import DHChain, float_vector
from .._arrays import InputError
from ..transforms import transform_from_quaternion

__all__ = ['chain_from_parameters', 'chain_from_preset', 'DEFAULT_DH_PRESET', 'load_preset',
           'PARAMETER_KEYS', 'preset_names']

DEFAULT_DH_PRESET = 'three_link'

PRESET_DIR = pathlib.Path(__file__).resolve().parents[2] / 'presets'

#: Keys of a parameter dict, the table parameters of the node ('description' is ignored).
PARAMETER_KEYS = ('dh_convention', 'joint_names', 'joint_types', 'a', 'alpha', 'd', 'theta',
                  'base_transform', 'tool_transform', 'lower_limits', 'upper_limits')
_REQUIRED_KEYS = ('joint_types', 'a', 'alpha', 'd', 'theta')
# What the core's transform_from_quaternion calls the parts of [x, y, z, qx, qy, qz, qw].
_POSE7_PARTS = {'q_xyzw': 'the quaternion [qx, qy, qz, qw]', 't': 'the translation [x, y, z]'}


def _pose7_transform(value, name):
    """
    Build a (4, 4) transform from [x, y, z, qx, qy, qz, qw] (quaternion scalar last).

    The core's transform_from_quaternion decides: the quaternion is normalized (tiny and
    huge ones are rescaled first), zero and non-finite values are rejected as InputError of
    the field name. None or an empty list is the identity.
    """
    if value is None:
        return np.eye(4)
    arr = float_vector(value, name)
    if arr.shape[0] == 0:
        return np.eye(4)
    if arr.shape[0] != 7:
        raise InputError(name, f': expected 7 values [x, y, z, qx, qy, qz, qw], got '
                         f'{arr.shape[0]}')
    try:
        return transform_from_quaternion(arr[3:], arr[:3])
    except InputError as err:
        raise InputError(name, f': {_POSE7_PARTS[err.field]}{err.problem}') from None


def chain_from_parameters(params):
    """
    Build a DHChain from a dict keyed like the ROS parameters.

    Parameters
    ----------
    params : mapping
        Required: ``joint_types``, ``a``, ``alpha``, ``d``, ``theta`` (one per link).
        Optional: ``dh_convention`` (``'standard'``), ``joint_names`` (one per movable
        joint; empty or absent gives ``joint1`` ...), ``base_transform`` and
        ``tool_transform`` as ``[x, y, z, qx, qy, qz, qw]`` (metres, quaternion scalar last,
        normalized; empty or absent is the identity), ``lower_limits`` and ``upper_limits``
        (one per movable joint; empty or absent is unlimited). ``description`` is ignored.

    Returns
    -------
    chain : DHChain
        The validated chain.

    Raises
    ------
    InputError
        For a missing or unknown key (field ``parameters``), or any value DHChain rejects
        (its field; ``dh_convention`` is DHChain's ``convention``).

    """
    if not hasattr(params, 'keys'):
        raise InputError('parameters', f': expected a mapping, got {type(params).__name__}')
    unknown = sorted(set(params) - set(PARAMETER_KEYS) - {'description'})
    if unknown:
        raise InputError('parameters', f': unknown DH parameter(s) {", ".join(map(str, unknown))}'
                         f' (expected {", ".join(PARAMETER_KEYS)})')
    missing = [key for key in _REQUIRED_KEYS if key not in params]
    if missing:
        raise InputError('parameters', f': missing DH parameter(s) {", ".join(missing)}')
    names = params.get('joint_names')
    if names is not None and not isinstance(names, str) and len(names) == 0:
        names = None
    return DHChain(
        a=params['a'], alpha=params['alpha'], d=params['d'], theta=params['theta'],
        joint_types=params['joint_types'],
        convention=params.get('dh_convention', 'standard'),
        base_transform=_pose7_transform(params.get('base_transform'), 'base_transform'),
        tool_transform=_pose7_transform(params.get('tool_transform'), 'tool_transform'),
        lower_limits=params.get('lower_limits'), upper_limits=params.get('upper_limits'),
        joint_names=names)


def preset_names():
    """
    List the available presets.

    Returns
    -------
    names : list of str
        Sorted names of the YAML files in ``pose_tools/presets``.

    """
    return sorted(path.stem for path in PRESET_DIR.glob('*.yaml'))


def load_preset(name):
    """
    Read one preset file into a fresh parameter dict.

    Parameters
    ----------
    name : str
        A name from :func:`preset_names`, e.g. ``'ur5e'``.

    Returns
    -------
    params : dict
        Keys ``description`` and :data:`PARAMETER_KEYS`; numbers are floats.

    Raises
    ------
    InputError
        Field ``name``: there is no such preset (the message lists the available ones).

    """
    names = preset_names()
    if not isinstance(name, str) or name not in names:
        raise InputError('name', f': unknown preset {name!r} (available: {", ".join(names)})')
    with open(PRESET_DIR / f'{name}.yaml', 'r', encoding='utf-8') as stream:
        data = yaml.safe_load(stream)
    if not isinstance(data, dict):
        raise InputError('name', f': preset {name!r} does not hold a mapping')
    for key in ('a', 'alpha', 'd', 'theta', 'base_transform', 'tool_transform',
                'lower_limits', 'upper_limits'):
        if key in data and data[key] is not None:
            data[key] = [float(v) for v in data[key]]
    return data


def chain_from_preset(name=DEFAULT_DH_PRESET, **overrides):
    """
    Build the DHChain of a preset, with some parameters replaced.

    ``overrides`` are parameter values (keys as in :func:`chain_from_parameters`) that
    replace the preset's, e.g. ``tool_transform=[0, 0, 0.1, 0, 0, 0, 1]``. Raises
    InputError for an unknown preset or parameter, or an invalid value.
    """
    params = load_preset(name)
    params.update(overrides)
    return chain_from_parameters(params)
