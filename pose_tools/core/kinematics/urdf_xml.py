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
The safe reader of URDF text: the elements ``urdf`` needs, from untrusted XML.

The text is read by the standard library's expat in one pass with no tree of the whole
document: only the ``<robot>`` element, its ``<link>`` and ``<joint>`` children and the
children of every joint are kept (visuals, collisions, inertials, gazebo, transmission and
ros2_control blocks are skipped as they stream by). Refused, with an ``InputError`` of the
field ``robot_description``:

- text longer than ``max_bytes`` (checked before parsing) or with more than ``max_joints``
  joints (the parse stops at the first one too many);
- any document type declaration (DOCTYPE, ENTITY): the parse stops at the declaration,
  before an entity could be defined or expanded, so entity bombs and external entities
  never run;
- malformed XML (with its line and column) and a root element other than ``<robot>``;
- unexpanded xacro: an element or attribute in the xacro namespace (or with an undeclared
  ``xacro:`` prefix), or an attribute holding a ``${...}`` or ``$(...)`` substitution. A
  declaration ``xmlns:xacro=...`` alone, or comments about xacro, are not unexpanded xacro.
"""

import typing
from xml.parsers import expat

from .._arrays import InputError

__all__ = ['DEFAULT_MAX_URDF_BYTES', 'Element', 'FIELD', 'read_robot']

FIELD = 'robot_description'
#: Default largest URDF text accepted by ``parse_urdf`` (bytes of its UTF-8 encoding).
DEFAULT_MAX_URDF_BYTES = 16 * 1024 * 1024
#: Namespaces xacro files declare (the tool accepts all three spellings).
XACRO_NAMESPACES = frozenset(('http://www.ros.org/wiki/xacro', 'http://ros.org/wiki/xacro',
                              'http://wiki.ros.org/xacro'))
_RUN_XACRO = '(run xacro first: robot_description must be the expanded URDF)'
_KEPT = ('link', 'joint')


class Element(typing.NamedTuple):
    """One kept element: its tag, attributes, line (1-based) and kept children."""

    tag: str
    attrs: dict
    line: int
    children: list


def _as_bytes(xml, max_bytes):
    """Return the URDF text as bytes after the size check, or raise InputError."""
    if isinstance(xml, str):
        if len(xml) > max_bytes:
            raise InputError(FIELD, f': {len(xml)} characters is larger than max_bytes = '
                             f'{max_bytes}')
        try:
            xml = xml.encode('utf-8')
        except UnicodeEncodeError as err:
            raise InputError(FIELD, f': not valid text ({err})') from None
    elif isinstance(xml, (bytes, bytearray, memoryview)):
        xml = bytes(xml)
    else:
        raise InputError(FIELD, f': expected the URDF text (str or bytes), got '
                         f'{type(xml).__name__}')
    if len(xml) > max_bytes:
        raise InputError(FIELD, f': {len(xml)} bytes is larger than max_bytes = {max_bytes}')
    return xml


class _Reader:
    """The expat handlers: the namespace scopes, the xacro checks and the kept elements."""

    def __init__(self, parser, max_joints):
        self.parser, self.max_joints = parser, max_joints
        self.scopes = [{'xml': 'http://www.w3.org/XML/1998/namespace'}]
        self.kept = []        # per open element: its Element, or None when it is not kept
        self.root = None
        self.joints = 0

    def fail(self, problem):
        raise InputError(FIELD, f': line {self.parser.CurrentLineNumber}: {problem}')

    def doctype(self, *args):
        self.fail('a document type declaration (DOCTYPE): DTDs and entities are not accepted')

    def entity(self, *args):
        self.fail('an ENTITY declaration: DTDs and entities are not accepted')

    def external(self, *args):
        self.fail('an external entity reference: DTDs and entities are not accepted')

    def _is_xacro(self, name, scope, default):
        prefix, colon, _ = name.rpartition(':')
        uri = scope.get(prefix) if colon else default
        return uri in XACRO_NAMESPACES or (colon and prefix == 'xacro' and uri is None)

    @staticmethod
    def _declare(scope, attrs):
        """Return the namespace scope of an element: its parent's and its declarations."""
        scope = dict(scope)
        for name, value in attrs.items():
            if name.startswith('xmlns:'):
                scope[name[6:]] = value
            elif name == 'xmlns':
                scope[''] = value
        return scope

    def start(self, tag, attrs):
        scope = self.scopes[-1]
        if any(name.startswith('xmlns') for name in attrs):
            scope = self._declare(scope, attrs)
        self.scopes.append(scope)
        if (':' in tag or '' in scope) and self._is_xacro(tag, scope, scope.get('')):
            self.fail(f'element <{tag}> is unexpanded xacro {_RUN_XACRO}')
        for name, value in attrs.items():
            if ':' in name and not name.startswith('xmlns:') and \
                    self._is_xacro(name, scope, None):
                self.fail(f'attribute {name} of <{tag}> is unexpanded xacro {_RUN_XACRO}')
            if '$' in value and ('${' in value or '$(' in value):
                self.fail(f'attribute {name}="{value}" of <{tag}> holds a xacro substitution '
                          f'{_RUN_XACRO}')
        self._keep(tag, attrs)

    def _keep(self, tag, attrs):
        depth = len(self.kept)
        element = None
        if depth == 0:
            if tag != 'robot':
                self.fail(f'the root element is <{tag}>, expected <robot>')
            element = self.root = Element(tag, attrs, self.parser.CurrentLineNumber, [])
        elif depth == 1 and tag in _KEPT or depth == 2 and self.kept[1] is not None \
                and self.kept[1].tag == 'joint':
            element = Element(tag, attrs, self.parser.CurrentLineNumber, [])
            self.kept[-1].children.append(element)
            if depth == 1 and tag == 'joint':
                self.joints += 1
                if self.joints > self.max_joints:
                    self.fail(f'more than max_joints = {self.max_joints} joints')
        self.kept.append(element)

    def end(self, tag):
        self.scopes.pop()
        self.kept.pop()


def _positive_int(value, name):
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise InputError(name, f': expected a positive integer, got {value!r}')
    return value


def read_robot(xml, max_bytes=DEFAULT_MAX_URDF_BYTES, max_joints=1000):
    """
    Read URDF text into its ``<robot>`` Element (see the module docstring).

    Parameters
    ----------
    xml : str or bytes
        The URDF document (bytes may declare their encoding).
    max_bytes, max_joints : int
        The largest text (bytes of UTF-8) and the most joints accepted.

    Returns
    -------
    robot : Element
        The root; its children are the ``<link>`` and ``<joint>`` elements, in document
        order, and a joint's children are all its child elements (not their children).

    Raises
    ------
    InputError
        Field ``robot_description`` (``max_bytes`` / ``max_joints`` for a bad limit).

    """
    max_bytes = _positive_int(max_bytes, 'max_bytes')
    max_joints = _positive_int(max_joints, 'max_joints')
    data = _as_bytes(xml, max_bytes)
    parser = expat.ParserCreate()
    reader = _Reader(parser, max_joints)
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    parser.StartDoctypeDeclHandler = reader.doctype
    parser.EntityDeclHandler = reader.entity
    parser.ExternalEntityRefHandler = reader.external
    parser.StartElementHandler = reader.start
    parser.EndElementHandler = reader.end
    try:
        parser.Parse(data, True)
    except expat.ExpatError as err:
        raise InputError(FIELD, f': malformed XML at line {err.lineno}, column '
                         f'{err.offset + 1}: {expat.ErrorString(err.code)}') from None
    if reader.root is None:
        raise InputError(FIELD, ': no <robot> element')
    return reader.root
