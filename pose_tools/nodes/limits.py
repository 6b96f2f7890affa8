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
Size limits of what a node accepts: items per request or message, string lengths, frame names.

Every node declares ``max_items`` and ``max_string_length`` (``declare_limits``); a request or
a topic message is measured against them by :class:`SizeCheck` before any of it is used, so a
request over a limit is answered ``success: false`` naming the field, the limit and the
parameter that raises it, in microseconds. Frame names follow :func:`check_frame_name`.
"""

import importlib
import weakref

from pose_tools.core import InputError
from rcl_interfaces.msg import IntegerRange, ParameterDescriptor
from rosidl_parser import definition

#: Longest frame name (characters): tf2 and RViz handle any, but a name is a label.
MAX_FRAME_NAME = 256
#: Defaults of the limit parameters; a node passes its own max_items default (requests of
#: that many items take about 0.5 s here, see the README).
DEFAULT_MAX_STRING_LENGTH = 256
LIMIT_RANGE = IntegerRange(from_value=1, to_value=100_000_000, step=1)
_STRINGS = (definition.UnboundedString, definition.BoundedString, definition.UnboundedWString,
            definition.BoundedWString)
_SEQUENCES = (definition.UnboundedSequence, definition.BoundedSequence)
_LIMIT_NAMES = ('max_items', 'max_string_length')
#: The current limits of every node that declared them (see limit_values).
_LIMITS = weakref.WeakKeyDictionary()


def declare_limits(node, max_items):
    """Declare ``max_items`` and ``max_string_length`` on node (run-time changeable)."""
    node.declare_parameter('max_items', max_items, ParameterDescriptor(
        description='Most items (points, pixels, rotations, transforms, joint names, values '
                    'of one array) in one request or message; more are refused naming this '
                    'parameter.', integer_range=[LIMIT_RANGE]))
    node.declare_parameter('max_string_length', DEFAULT_MAX_STRING_LENGTH, ParameterDescriptor(
        description='Most characters of any string in a request or message (frame ids, '
                    'joint names, euler_sequence, ...); longer ones are refused.',
        integer_range=[LIMIT_RANGE]))
    _LIMITS[node] = remembered(node, _LIMIT_NAMES)


def remembered(node, names):
    """
    Return a dict of the declared parameters ``names`` of node, kept current.

    A post-set callback updates it after a successful update only (the last good values), so
    code that reads a parameter on every request or message reads the dict, not
    ``get_parameter`` (which costs more than a small request's work).
    """
    values = {name: node.get_parameter(name).value for name in names}

    def remember(parameters):
        for parameter in parameters:
            if parameter.name in values:
                values[parameter.name] = parameter.value
    node.add_post_set_parameters_callback(remember)
    return values


def limit_values(node):
    """
    Return (max_items, max_string_length) as the node's parameters hold them now.

    Kept up to date by the post-set callback of :func:`declare_limits` (read on every request
    and message, where two ``get_parameter`` calls would cost more than the check).
    """
    limits = _LIMITS.get(node)
    if limits is None:
        return tuple(node.get_parameter(name).value for name in _LIMIT_NAMES)
    return limits['max_items'], limits['max_string_length']


def check_parameter_sizes(node, parameters):
    """
    Raise ``InputError`` naming the first parameter of a run-time update over the limits.

    Strings (and each string of an array) have at most ``max_string_length`` characters,
    arrays at most ``max_items`` entries, as the node's limits are before the update (no
    check while the limits are not declared yet, at start-up).
    """
    if not node.has_parameter('max_string_length'):
        return
    max_items, max_chars = limit_values(node)
    for parameter in parameters:
        value = parameter.value
        if isinstance(value, str):
            if len(value) > max_chars:
                raise _too_long(parameter.name, len(value), max_chars)
        elif isinstance(value, (list, tuple)) or hasattr(value, 'tolist'):
            if len(value) > max_items:
                raise _too_many(parameter.name, len(value), max_items)
            for index, item in enumerate(value):
                if isinstance(item, str) and len(item) > max_chars:
                    raise _too_long(f'{parameter.name}[{index}]', len(item), max_chars)


def _message_class(namespaced):
    module = importlib.import_module('.'.join(namespaced.namespaces))
    return getattr(module, namespaced.name)


def _plan(msg_class, prefix, depth=0):
    """Return (path, attribute chain, kind, element plan) of every sized field of msg_class."""
    plan = []
    names = list(msg_class.get_fields_and_field_types())
    for name, slot in zip(names, msg_class.SLOT_TYPES):
        path = f'{prefix}{name}'
        if isinstance(slot, _STRINGS):
            plan.append((path, name, 'string', None))
        elif isinstance(slot, _SEQUENCES):
            value = slot.value_type
            if isinstance(value, _STRINGS):
                plan.append((path, name, 'strings', None))
            elif isinstance(value, definition.NamespacedType) and depth < 4:
                inner = _plan(_message_class(value), '', depth + 1)
                plan.append((path, name, 'messages', inner or None))
            else:
                plan.append((path, name, 'sequence', None))
        elif isinstance(slot, definition.NamespacedType) and depth < 4:
            inner = _plan(_message_class(slot), f'{path}.', depth + 1)
            if inner:
                plan.append((path, name, 'message', inner))
    return plan


def _too_many(path, count, limit, width=1):
    values = f'{count} values ({count // width} items of {width})' if width > 1 else \
        f'{count} items'
    return InputError(path, f': {values} exceed the limit of {limit} items (parameter '
                            'max_items raises it)')


def _too_long(path, count, limit):
    return InputError(path, f': {count} characters exceed the limit of {limit} (parameter '
                            'max_string_length raises it)')


def _check(plan, msg, max_items, max_chars, prefix='', widths=None):
    for path, name, kind, inner in plan:
        value = getattr(msg, name)
        if kind == 'string':
            if len(value) > max_chars:
                raise _too_long(prefix + path, len(value), max_chars)
        elif kind == 'message':
            _check(inner, value, max_items, max_chars, prefix, widths)
        else:
            width = widths.get(path, 1) if widths else 1
            if len(value) > max_items * width:
                raise _too_many(prefix + path, len(value), max_items, width)
            if kind == 'strings' and len(value):
                longest = max(value, key=len)
                if len(longest) > max_chars:
                    index = list(value).index(longest)
                    raise _too_long(f'{prefix}{path}[{index}]', len(longest), max_chars)
            elif kind == 'messages' and inner:
                for index, item in enumerate(value):
                    _check(inner, item, max_items, max_chars, f'{prefix}{path}[{index}].')


class SizeCheck:
    """
    The string and sequence fields of one message type, nested messages included.

    ``check(msg, max_items, max_chars)`` raises ``InputError`` naming the first field with
    more than ``max_items`` items or a string of more than ``max_chars`` characters (the path
    is the request's, e.g. ``camera_info.header.frame_id`` or ``joint_state.name[3]``).
    ``widths`` gives the values per item of flat arrays (``{'matrices': 9}``): such a field
    may hold ``max_items * width`` values.
    """

    def __init__(self, msg_class, widths=None):
        self._plan = _plan(msg_class, '')
        self._widths = dict(widths or {})

    def check(self, msg, max_items, max_chars):
        """Raise InputError if msg has a field over a limit."""
        _check(self._plan, msg, max_items, max_chars, '', self._widths)


def check_frame_name(name, field):
    """
    Raise ``InputError`` naming ``field`` unless ``name`` is a usable TF frame name.

    A frame name is not empty, has no whitespace, does not start with '/' (tf2 refuses those)
    and has at most ``MAX_FRAME_NAME`` characters.
    """
    if not isinstance(name, str) or not name:
        raise InputError(field, ': must not be empty (a frame name)')
    if len(name) > MAX_FRAME_NAME:
        raise InputError(field, f': {len(name)} characters; a frame name has at most '
                                f'{MAX_FRAME_NAME}')
    if any(c.isspace() for c in name):
        raise InputError(field, f': frame name {name!r} contains whitespace')
    if name.startswith('/'):
        raise InputError(field, f': frame name {name!r} starts with "/" (tf2 refuses it)')


def check_distinct_frames(frames):
    """
    Raise ``InputError`` when two of ``frames`` (a list of (field, name)) are the same frame.

    Two equal frames of one node would make a TF tree loop (or a transform of a frame to
    itself); the error names both fields.
    """
    seen = {}
    for field, name in frames:
        if name in seen:
            raise InputError(field, f': {name!r} is also {seen[name]}; the frames of a node '
                                    'must be distinct (a TF tree cannot loop)')
        seen[name] = field
