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
The parameters of ``dh_pose_publisher`` and ``Config``, their one validation.

``robot_model`` (read-only) picks the robot: a DH preset (or empty: the table parameters)
or ``urdf``, whose robot is the ``robot_description`` parameter or topic. Each kind declares
its own parameters (:func:`declare`); ``Config`` checks a complete set of values, at
start-up and for every run-time change, and builds the node's ``Robot`` (``robot_frames``).
"""

import math

from pose_tools import core
from pose_tools.nodes import inverse_kinematics as ik
from pose_tools.nodes.limits import (check_distinct_frames, check_frame_name, declare_limits,
                                     LIMIT_RANGE, MAX_FRAME_NAME)
from pose_tools.nodes.robot_description import choose
from pose_tools.nodes.robot_frames import dh_robot, urdf_robot
from pose_tools.nodes.text import brief
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.parameter import Parameter

#: The robot_model of a URDF robot (the others are DH presets, or empty).
URDF_MODEL = 'urdf'
# Defaults of the limits: a compute_fk request of 100,000 joint names is answered in about
# 0.2 s here; a table of 1000 links is applied in about 0.2 s and evaluated in about 8 ms per
# joint state.
DEFAULT_MAX_ITEMS = 100_000
DEFAULT_MAX_LINKS = 1000
#: Most max_description_bytes (1 GiB).
MAX_DESCRIPTION_BYTES = 2 ** 30
TABLE_PARAMETERS = core.PARAMETER_KEYS
# The core's names of fields that are parameters under another name here.
_PARAMETER_OF_FIELD = {'convention': 'dh_convention', 'name': 'robot_model'}
_TYPES = {
    'dh_convention': Parameter.Type.STRING,
    'joint_names': Parameter.Type.STRING_ARRAY,
    'joint_types': Parameter.Type.STRING_ARRAY,
}
DESCRIPTIONS = {
    'robot_model': 'DH preset whose table fills the table parameters (read-only), one of '
                   f'{", ".join(core.preset_names())}; empty: give the table parameters; '
                   f'{URDF_MODEL}: the robot is the URDF of robot_description.',
    'dh_convention': 'standard: A = Rz(theta) Tz(d) Tx(a) Rx(alpha); modified (Craig): '
                     'A = Rx(alpha) Tx(a) Rz(theta) Tz(d).',
    'joint_names': 'One name per movable joint, matched against joint_states by name.',
    'joint_types': 'One per link: revolute, prismatic or fixed.',
    'a': f'Link lengths a_i (m, |a| <= {core.MAX_LENGTH:g}), one per link.',
    'alpha': f'Link twists alpha_i (rad, |alpha| <= {core.MAX_DH_ANGLE:.4f}), one per link.',
    'd': f'Link offsets d_i (m, |d| <= {core.MAX_LENGTH:g}), one per link; a prismatic joint '
         'adds its position.',
    'theta': f'Joint angle offsets theta_i (rad, |theta| <= {core.MAX_DH_ANGLE:.4f}), one per '
             'link; a revolute joint adds its position (joint values: revolute |q| <= '
             f'{core.MAX_JOINT_ANGLE:g} rad, prismatic |q| <= {core.MAX_LENGTH:g} m).',
    'base_transform': 'Pose of the DH base frame in base_frame: x y z qx qy qz qw '
                      f'(|x|, |y|, |z| <= {core.MAX_LENGTH:g} m).',
    'tool_transform': 'Pose of the end effector in the last DH frame: x y z qx qy qz qw '
                      f'(|x|, |y|, |z| <= {core.MAX_LENGTH:g} m).',
    'lower_limits': 'Lower joint limits, one per movable joint (rad or m); empty: none.',
    'upper_limits': 'Upper joint limits, one per movable joint (rad or m); empty: none.',
    'base_frame': 'frame_id of every published pose (a frame name: non-empty, no whitespace, '
                  'no leading "/", at most 256 characters, distinct from the other frames).',
    'end_effector_frame': 'TF child frame of the end effector (a frame name, distinct).',
    'link_frame_prefix': 'TF frames of the links are <prefix>1 ... <prefix>n (frame names, '
                         'distinct from base_frame and end_effector_frame).',
    'publish_link_poses': 'Publish link_poses (geometry_msgs/PoseArray).',
    'publish_markers': 'Publish robot_markers (visualization_msgs/MarkerArray) for RViz.',
    'publish_tf': 'Broadcast base_frame -> links -> end effector: the moving links on /tf, '
                  'the fixed links and the tool on /tf_static (needs tf2_msgs).',
    'markers_max_rate': 'Highest rate of robot_markers (Hz); joint states come faster.',
    'stale_timeout': 'A joint not updated for this long (s) is reported stale.',
    'max_links': 'Most links of the DH table (joints of a URDF), and most names in one '
                 'joint_states message.',
    'publish_robot_description': 'Publish the URDF of the DH chain on robot_description '
                                 '(std_msgs/String, transient local), as '
                                 'robot_state_publisher does.',
    **ik.DESCRIPTIONS,
}
#: The URDF robot's own descriptions (of its parameters, and of those that differ).
URDF_DESCRIPTIONS = {
    'robot_description': 'The URDF (expanded xacro) of the robot; empty: the latest message '
                         'on the topic robot_description (std_msgs/String, transient local).',
    'max_description_bytes': 'Largest robot_description accepted (bytes of UTF-8).',
    'frame_prefix': 'Prefix of every TF frame (and of the frame_id of the poses), as '
                    "robot_state_publisher's frame_prefix; empty: the link names.",
    'base_frame': 'The URDF link the chain starts at; poses are in it. Empty: the root link.',
    'end_effector_frame': 'The URDF link of the end effector. Empty: the only leaf below '
                          'base_frame.',
    'publish_tf': 'Broadcast the URDF tree as robot_state_publisher does: every movable joint '
                  'with a value on /tf, every fixed joint on /tf_static (needs tf2_msgs).',
    'max_links': 'Most joints of the URDF, and most names in one joint_states message.',
}
_COMMON = ('base_frame', 'end_effector_frame', 'publish_link_poses', 'publish_markers',
           'publish_tf', 'markers_max_rate', 'stale_timeout', 'max_links') + tuple(ik.DEFAULTS)
#: The run-time changeable parameters of a DH robot and of a URDF robot.
DH_DYNAMIC = _COMMON[:2] + ('link_frame_prefix',) + _COMMON[2:] + ('publish_robot_description',)
URDF_DYNAMIC = _COMMON + ('robot_description', 'max_description_bytes', 'frame_prefix')
_DEFAULTS = {'base_frame': 'base_link', 'end_effector_frame': 'tool0',
             'link_frame_prefix': 'dh_link', 'publish_link_poses': True,
             'publish_markers': True, 'publish_tf': True, 'markers_max_rate': 20.0,
             'stale_timeout': 1.0, 'max_links': DEFAULT_MAX_LINKS,
             'publish_robot_description': True, **ik.DEFAULTS}
URDF_DEFAULTS = {**_DEFAULTS, 'base_frame': '', 'end_effector_frame': '', 'robot_description': '',
                 'max_description_bytes': core.DEFAULT_MAX_URDF_BYTES, 'frame_prefix': ''}
#: Highest markers_max_rate and stale_timeout (Hz, s).
MAX_RATE, MAX_TIMEOUT = 1000.0, 3600.0
#: The ranges rclpy enforces (the descriptors); Config checks them too, and the rest.
_RANGES = {'max_links': {'integer_range': [LIMIT_RANGE]},
           'max_description_bytes': {'integer_range': [IntegerRange(
               from_value=1, to_value=MAX_DESCRIPTION_BYTES, step=1)]}, **{
    name: ({'integer_range': [IntegerRange(from_value=low, to_value=high, step=1)]}
           if isinstance(ik.DEFAULTS[name], int) else
           {'floating_point_range': [FloatingPointRange(from_value=low, to_value=high)]})
    for name, (low, high) in ik.RANGES.items()}}
#: Longest joint name (characters).
MAX_JOINT_NAME = 256
#: The parameters ``Config`` validates (max_items and max_string_length have their ranges).
VALIDATED = frozenset(('robot_model',) + TABLE_PARAMETERS + DH_DYNAMIC + URDF_DYNAMIC)


def parameter_error(err):
    """Return a core InputError about the parameter that holds its field."""
    return err.renamed(_PARAMETER_OF_FIELD.get(err.field, err.field))


def is_urdf(values):
    """Tell whether parameter values (or a robot_model) describe a URDF robot."""
    model = values if isinstance(values, str) else values['robot_model']
    return model == URDF_MODEL


def check_settings(values):
    """Raise InputError naming the first non-table parameter of ``values`` that is invalid."""
    for name, high in (('markers_max_rate', MAX_RATE), ('stale_timeout', MAX_TIMEOUT)):
        if not (math.isfinite(values[name]) and 0 < values[name] <= high):
            raise core.InputError(name, f': must be in (0, {high:g}], got {values[name]}')
    urdf = is_urdf(values)
    for name in ('base_frame', 'end_effector_frame'):
        if not (urdf and values[name] == ''):   # a URDF robot's empty: root, only leaf
            check_frame_name(values[name], name)
    if urdf:
        check_frame_prefix(values['frame_prefix'])
        if not 1 <= values['max_description_bytes'] <= MAX_DESCRIPTION_BYTES:
            raise core.InputError('max_description_bytes', f': must be in [1, '
                                  f'{MAX_DESCRIPTION_BYTES}], got '
                                  f'{values["max_description_bytes"]}')
    ik.check_settings(values)


def check_frame_prefix(prefix):
    """Raise InputError unless ``prefix`` can start every TF frame (may be empty)."""
    if prefix:
        check_frame_name(prefix, 'frame_prefix')
        if len(prefix) >= MAX_FRAME_NAME:
            raise core.InputError('frame_prefix', f': {len(prefix)} characters leave no room '
                                  f'for a link name (a frame name has at most '
                                  f'{MAX_FRAME_NAME})')


def check_table_size(values):
    """Raise InputError when the table has more links than max_links (before building it)."""
    links = max(len(values[name]) for name in ('a', 'alpha', 'd', 'theta', 'joint_types'))
    if links > values['max_links']:
        raise core.InputError('a', f': {links} links exceed the limit of {values["max_links"]} '
                                   '(parameter max_links raises it)')


def check_joint_names(names, field):
    """Raise InputError naming ``field`` when a joint name is too long or has whitespace."""
    for index, name in enumerate(names):
        if len(name) > MAX_JOINT_NAME or any(c.isspace() for c in name):
            raise core.InputError(field, f'[{index}]: {brief(name, 40)!r} is not a '
                                  f'joint name (at most {MAX_JOINT_NAME} characters, no '
                                  'whitespace)')


def check_frames(values, n_links, joint_names):
    """
    Raise InputError unless every TF frame and joint name of the configuration is usable.

    The frames are base_frame, <link_frame_prefix>1 ... <prefix>n and end_effector_frame; they
    must be distinct so that /tf never loops. Linear in the number of links.
    """
    prefix = values['link_frame_prefix']
    check_frame_name(f'{prefix}{n_links}', 'link_frame_prefix')
    for name in ('base_frame', 'end_effector_frame'):
        rest = values[name][len(prefix):] if values[name].startswith(prefix) else ''
        if rest.isdigit() and rest[0] != '0' and int(rest) <= n_links:
            raise core.InputError(name, f': {values[name]!r} is also the frame of link {rest} '
                                  '(link_frame_prefix); the frames of a node must be distinct '
                                  '(a TF tree cannot loop)')
    check_distinct_frames([(name, values[name]) for name in ('base_frame', 'end_effector_frame')])
    check_joint_names(joint_names, 'joint_names')


class Config:
    """
    The validated configuration the node works with (replaced whole on every change).

    The one validation of the parameters: at start-up, at run time and for every change.
    A URDF robot's description is the ``robot_description`` parameter's, else
    ``description`` (the topic's latest valid ``Description``, or None), else that of
    ``previous``, the configuration this one replaces (``robot_description.choose``; a
    parameter's text equal to the previous one is not parsed again). ``robot`` is the
    ``Robot`` of ``robot_frames``, None while a URDF robot waits for its description.
    """

    def __init__(self, values, description=None, previous=None):
        self.description = None
        try:
            check_settings(values)
            if is_urdf(values):
                self.description = choose(values, description, previous)
                self.robot = None if self.description is None else \
                    urdf_robot(values, self.description)
            else:
                check_table_size(values)
                table = {key: values[key] for key in TABLE_PARAMETERS}
                chain = core.chain_from_parameters(table)
                check_frames(values, chain.n_links, chain.joint_names)
                self.robot = dh_robot(values, chain)
        except core.InputError as err:
            raise parameter_error(err) from None
        self.values = dict(values)

    @property
    def chain(self):
        """Return the DHChain or Chain of the robot; None without a robot."""
        return None if self.robot is None else self.robot.chain

    @property
    def joint_names(self):
        """Return the chain's joint names (the order of compute_fk and compute_ik)."""
        return [] if self.robot is None else list(self.robot.joint_names)

    @property
    def frame_id(self):
        """Return the frame of every published pose (base_frame, a URDF's with its prefix)."""
        return self.values['base_frame'] if self.robot is None else self.robot.frame_id


def declare(node):
    """Declare the parameters of the robot_model the node is started with; return it."""
    robot_model = node.declare_parameter(
        'robot_model', core.DEFAULT_DH_PRESET,
        ParameterDescriptor(description=DESCRIPTIONS['robot_model'], read_only=True)).value
    if is_urdf(robot_model):
        dynamic, defaults = URDF_DYNAMIC, URDF_DEFAULTS
    else:
        _declare_table(node, robot_model)
        dynamic, defaults = DH_DYNAMIC, _DEFAULTS
    for name in dynamic:
        description = (URDF_DESCRIPTIONS if is_urdf(robot_model) else {}).get(
            name, DESCRIPTIONS.get(name))
        node.declare_parameter(name, defaults[name], ParameterDescriptor(
            description=description, **_RANGES.get(name, {})))
    declare_limits(node, DEFAULT_MAX_ITEMS)
    return robot_model


def _declare_table(node, robot_model):
    try:
        preset = core.load_preset(robot_model) if robot_model else {}
    except core.InputError as err:
        raise parameter_error(err) from None
    for name in TABLE_PARAMETERS:
        default = preset.get(name)
        if default is None and name == 'dh_convention':
            default = 'standard'
        if default is None or (isinstance(default, list) and not default):
            default = _TYPES.get(name, Parameter.Type.DOUBLE_ARRAY)
        node.declare_parameter(name, default, ParameterDescriptor(description=DESCRIPTIONS[name]))


def parameter_values(node, changes=()):
    """Return the values ``Config`` checks: the node's parameters with ``changes`` applied."""
    robot_model = node.get_parameter('robot_model').value
    names = (('robot_model',) + URDF_DYNAMIC if is_urdf(robot_model) else
             ('robot_model',) + TABLE_PARAMETERS + DH_DYNAMIC)
    values = {}
    for name in names:
        parameter = node.get_parameter_or(name, Parameter(name, Parameter.Type.NOT_SET))
        values[name] = parameter.value
    for parameter in changes:
        if parameter.name in values:
            values[parameter.name] = parameter.value
    for name in TABLE_PARAMETERS:
        if name not in values:
            continue
        if values[name] is None:
            values[name] = [] if name != 'dh_convention' else 'standard'
        elif not isinstance(values[name], str):
            values[name] = list(values[name])
    return values
