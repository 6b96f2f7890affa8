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
Tests of the refusals of parse_urdf: every bad document names its joint, link or line.

Each message is compared whole, and the field is always ``robot_description`` (the
parameter that holds the text). Untrusted-input cases: DTDs and entity bombs, oversize
texts, too many joints, unexpanded xacro.
"""

import collections
import pathlib
import sys

from pose_tools.core import InputError
from pose_tools.core.kinematics import urdf_xml
from pose_tools.core.kinematics.urdf import DEFAULT_MAX_URDF_BYTES, parse_urdf
import pytest
from urdf_samples import joint, link, read, robot, two_links

RUN_XACRO = '(run xacro first: robot_description must be the expanded URDF)'
TYPES = 'revolute, continuous, prismatic, fixed, floating, planar'
XACRO_URIS = ('http://www.ros.org/wiki/xacro', 'http://ros.org/wiki/xacro',
              'http://wiki.ros.org/xacro')


PACKAGE = str(pathlib.Path(urdf_xml.__file__).resolve().parents[2])


class _CountingParser:
    """An expat parser that counts the calls of each handler set on it (and forwards all)."""

    def __init__(self, parser, calls):
        object.__setattr__(self, '_parser', parser)
        object.__setattr__(self, '_calls', calls)

    def __getattr__(self, name):
        return getattr(self._parser, name)

    def __setattr__(self, name, handler):
        if name.endswith('Handler'):
            def counted(*args):
                self._calls[name] += 1
                return handler(*args)
            setattr(self._parser, name, counted)
        else:
            setattr(self._parser, name, handler)


@pytest.fixture
def expat_calls(monkeypatch):
    """Count the parsers created (``'parsers'``) and the calls of each expat handler."""
    calls = collections.Counter()
    create = urdf_xml.expat.ParserCreate

    def counting(*args, **kwargs):
        calls['parsers'] += 1
        return _CountingParser(create(*args, **kwargs), calls)

    monkeypatch.setattr(urdf_xml.expat, 'ParserCreate', counting)
    return calls


def refused(xml, message, **kwargs):
    with pytest.raises(InputError) as err:
        parse_urdf(xml, **kwargs)
    assert err.value.field == 'robot_description'
    assert str(err.value) == 'robot_description: ' + message
    return err.value


@pytest.mark.parametrize('xml, message', [
    ('<robot name="r"><link name="a"></robot>',
     'malformed XML at line 1, column 34: mismatched tag'),
    ('<robot name="r">\n  <link name="a"/>\n  <link name="b" name="c"/>\n</robot>',
     'malformed XML at line 3, column 18: duplicate attribute'),
    ('', 'malformed XML at line 1, column 1: no element found'),
    ('<robot name="r"><link name="a"/></robot><robot/>',
     'malformed XML at line 1, column 41: junk after document element'),
])
def test_malformed_xml_names_line_and_column(xml, message):
    refused(xml, message)


def test_the_root_element_and_names():
    refused('<?xml version="1.0"?>\n<sdf version="1.6"/>',
            'line 2: the root element is <sdf>, expected <robot>')
    refused('<robot><link name="a"/></robot>', 'the <robot> element has no name')
    refused('<robot name="r">\n<link/></robot>', 'line 2: a <link> without a name')
    refused(robot(link('a'), '\n<joint type="fixed"/>'), 'line 2: a <joint> without a name')
    refused('<robot name="r"/>', 'no <link> elements (a robot needs at least one link)')
    refused(robot('<joint name="j" type="fixed"/>'),
            'no <link> elements (a robot needs at least one link)')


def test_duplicate_names():
    refused(robot(link('a'), '\n', link('b'), '\n', link('a')),
            "link 'a' is defined twice (lines 1 and 3)")
    refused(robot(link('a'), link('b'), link('c'), joint('j', 'fixed', 'a', 'b'), '\n',
                  joint('j', 'fixed', 'a', 'c')), "joint 'j' is defined twice (lines 1 and 2)")


def test_joint_types():
    refused(two_links(kind='ball'), f"joint 'j': unknown type 'ball' (expected one of {TYPES})")
    refused(robot(link('a'), '<joint name="j"/>'), f"joint 'j': no type (expected one of "
            f'{TYPES})')
    refused(two_links(kind='Revolute'), f"joint 'j': unknown type 'Revolute' (expected one of "
            f'{TYPES})')


def test_parent_and_child_links():
    refused(robot(link('a'), link('b'), '<joint name="j3" type="fixed"><child link="b"/>'
                  '</joint>'), """joint 'j3': no <parent link="..."/>""")
    refused(robot(link('a'), link('b'), '<joint name="j3" type="fixed"><parent link="a"/>'
                  '<child/></joint>'), """joint 'j3': no <child link="..."/>""")
    refused(robot(link('a'), link('b'), joint('j3', 'fixed', 'foo', 'b')),
            "joint 'j3': unknown parent link 'foo'")
    refused(robot(link('arm'), link('hand'), joint('j3', 'fixed', 'arm', 'hnd')),
            "joint 'j3': unknown child link 'hnd' (did you mean 'hand'?)")


def test_tree_shape():
    refused(robot(*map(link, 'abc'), joint('j1', 'fixed', 'a', 'c'),
                  joint('j2', 'fixed', 'b', 'c')),
            "link 'c' has two parents: joint 'j1' (from 'a') and joint 'j2' (from 'b')")
    refused(robot(*map(link, 'abcd'), joint('j1', 'fixed', 'a', 'b')),
            "3 root links (links without a parent joint): 'a', 'c', 'd'; a URDF is one tree")
    refused(robot(*map(link, 'rab'), joint('j0', 'fixed', 'r', 'a'),
                  joint('j1', 'fixed', 'a', 'b'), joint('j2', 'fixed', 'b', 'a')),
            "link 'a' has two parents: joint 'j0' (from 'r') and joint 'j2' (from 'b')")
    refused(robot(*map(link, 'rab'), joint('j1', 'fixed', 'a', 'b'),
                  joint('j2', 'fixed', 'b', 'a')),
            "the joints 'j1' -> 'j2' form a cycle (links 'b', 'a')")
    refused(robot(*map(link, 'ab'), joint('j1', 'fixed', 'a', 'b'),
                  joint('j2', 'fixed', 'b', 'a')),
            "the joints 'j1' -> 'j2' form a cycle (links 'b', 'a')")
    refused(robot(*map(link, 'ra'), joint('loop', 'fixed', 'a', 'a')),
            "the joints 'loop' form a cycle (links 'a')")


def test_mimics():
    refused(two_links('<mimic joint="ghost"/>'), "joint 'j': mimics unknown joint 'ghost'")
    refused(two_links('<mimic multiplier="2"/>'), "joint 'j': <mimic> names no joint")
    refused(two_links('<mimic joint="j"/>'), "mimic cycle: joint 'j' -> 'j'")
    refused(robot(*map(link, 'abcd'), joint('j', 'revolute', 'a', 'b', '<mimic joint="k"/>'),
                  joint('k', 'prismatic', 'b', 'c', '<mimic joint="m"/>'),
                  joint('m', 'continuous', 'c', 'd', '<mimic joint="j"/>')),
            "mimic cycle: joint 'j' -> 'k' -> 'm' -> 'j'")
    refused(robot(*map(link, 'abc'), joint('f', 'fixed', 'a', 'b'),
                  joint('j', 'revolute', 'b', 'c', '<mimic joint="f"/>')),
            "joint 'j': mimics joint 'f', which is fixed (only revolute, continuous and "
            'prismatic joints can be mimicked)')


@pytest.mark.parametrize('kind', ['revolute', 'prismatic'])
def test_revolute_and_prismatic_joints_need_a_limit(kind):
    text = robot(link('a'), link('b'), f'<joint name="j" type="{kind}"><parent link="a"/>'
                 '<child link="b"/></joint>')
    refused(text, f"joint 'j': a {kind} joint needs a <limit> element (lower and upper; "
            'urdfdom refuses it too)')


@pytest.mark.parametrize('extra, message', [
    ('<origin xyz="0 nan 0"/>', "<origin xyz>: 'nan' is not a finite number"),
    ('<origin xyz="0 0 1e999"/>', "<origin xyz>: '1e999' is not a finite number"),
    ('<origin rpy="-inf 0 0"/>', "<origin rpy>: '-inf' is not a finite number"),
    ('<origin rpy="0 abc 0"/>', "<origin rpy>: cannot read 'abc' as a number"),
    ('<origin rpy="0 1_0 0"/>', "<origin rpy>: cannot read '1_0' as a number"),
    ('<origin rpy="0,0,0"/>', "<origin rpy>: expected 3 numbers, got '0,0,0'"),
    ('<origin xyz="1 2"/>', "<origin xyz>: expected 3 numbers, got '1 2'"),
    ('<origin xyz="0 20000 0"/>', '<origin xyz> 20000 is outside [-10000, 10000] m'),
    ('<axis xyz="0 0 0"/>', "<axis xyz> '0 0 0' is zero"),
    ('<axis xyz="0 0 x"/>', "<axis xyz>: cannot read 'x' as a number"),
    ('<limit lower="x" upper="1"/>', "<limit lower>: cannot read 'x' as a number"),
    ('<limit lower="0" upper="Infinity"/>', "<limit upper>: 'Infinity' is not a finite number"),
    ('<limit lower="1" upper="0.5"/>', '<limit> lower 1 is greater than upper 0.5'),
    ('<limit/><mimic joint="j" multiplier="nan"/>',
     "<mimic multiplier>: 'nan' is not a finite number"),
    ('<limit/><mimic joint="j" offset="1 2"/>', "<mimic offset>: expected 1 number, got '1 2'"),
])
def test_numbers_are_checked_naming_the_joint_and_attribute(extra, message):
    refused(two_links(extra), f"joint 'j': {message}")


def test_the_counting_parser_sees_every_element(expat_calls):
    """The spy of the tests below: one parser, one start and one end per element."""
    assert len(parse_urdf(two_links()).joints) == 1   # robot, 2 links, joint and its 3 children
    assert expat_calls == {'parsers': 1, 'StartElementHandler': 7, 'EndElementHandler': 7}


def test_dtds_and_entities_are_refused_before_any_expansion(expat_calls):
    laughs = ('<?xml version="1.0"?>\n<!DOCTYPE robot [\n <!ENTITY a "aaaaaaaaaa">\n' +
              ''.join(f' <!ENTITY {chr(98 + i)} "{("&" + chr(97 + i) + ";") * 10}">\n'
                      for i in range(9)) + ']>\n<robot name="&j;"><link name="a"/></robot>')
    refused(laughs, 'line 2: a document type declaration (DOCTYPE): DTDs and entities are not '
            'accepted')
    # The parse stopped at the declaration: no entity was declared, no element (whose name
    # would expand &j; to 10^9 characters) was started.
    assert expat_calls == {'parsers': 1, 'StartDoctypeDeclHandler': 1}
    refused('<!DOCTYPE robot SYSTEM "file:///etc/passwd">\n<robot name="r"/>',
            'line 1: a document type declaration (DOCTYPE): DTDs and entities are not '
            'accepted')
    refused('<!DOCTYPE robot>\n<robot name="r"><link name="a"/></robot>',
            'line 1: a document type declaration (DOCTYPE): DTDs and entities are not '
            'accepted')


def test_size_and_joint_count_limits(expat_calls):
    assert DEFAULT_MAX_URDF_BYTES >= 10 * 1024 * 1024
    text = two_links()
    parse_urdf(text, max_bytes=len(text))
    refused(text, f'{len(text)} characters is larger than max_bytes = {len(text) - 1}',
            max_bytes=len(text) - 1)
    wide = text.replace('name="a"', 'name="\u00e4"', 1).replace('link="a"', 'link="\u00e4"')
    refused(wide, f'{len(text) + 2} bytes is larger than max_bytes = {len(text)}',
            max_bytes=len(text))
    refused(text.encode(), f'{len(text)} bytes is larger than max_bytes = 10', max_bytes=10)
    chain = robot(*map(link, 'abcd'), joint('j1', 'fixed', 'a', 'b'),
                  joint('j2', 'fixed', 'b', 'c'), '\n', joint('j3', 'fixed', 'c', 'd'))
    assert len(parse_urdf(chain, max_joints=3).joints) == 3
    expat_calls.clear()
    refused(chain, 'line 2: more than max_joints = 2 joints', max_joints=2)
    # It stopped at the third joint: robot, 4 links, j1 and j2 with their parent and child,
    # j3; its children and the rest were never read.
    assert expat_calls['StartElementHandler'] == 1 + 4 + 3 + 3 + 1
    expat_calls.clear()
    big = 'x' * (DEFAULT_MAX_URDF_BYTES + 1)
    refused(big, f'{len(big)} characters is larger than max_bytes = {DEFAULT_MAX_URDF_BYTES}')
    refused(big.encode(), f'{len(big)} bytes is larger than max_bytes = '
            f'{DEFAULT_MAX_URDF_BYTES}')
    assert expat_calls == {}   # refused before any parser was made


@pytest.mark.parametrize('field, value', [('max_bytes', 0), ('max_bytes', 1.5),
                                          ('max_joints', -1), ('max_joints', True)])
def test_bad_limits_are_refused(field, value):
    with pytest.raises(InputError, match=rf'^{field}: expected a positive integer, got '):
        parse_urdf(two_links(), **{field: value})


def test_text_types():
    refused(5, 'expected the URDF text (str or bytes), got int')
    refused(None, 'expected the URDF text (str or bytes), got NoneType')


@pytest.mark.parametrize('uri', XACRO_URIS)
def test_unexpanded_xacro_is_refused(uri):
    head = f'<robot name="r" xmlns:xacro="{uri}">\n'
    refused(head + '<xacro:property name="l" value="1"/><link name="a"/></robot>',
            f'line 2: element <xacro:property> is unexpanded xacro {RUN_XACRO}')
    refused(head + '<link name="a" xacro:if="1"/></robot>',
            f'line 2: attribute xacro:if of <link> is unexpanded xacro {RUN_XACRO}')
    refused(f'<robot name="r" xmlns:x="{uri}"><link name="a"><x:macro name="m"/></link>'
            '</robot>', f'line 1: element <x:macro> is unexpanded xacro {RUN_XACRO}')
    refused(f'<robot name="r"><link name="a"><macro xmlns="{uri}" name="m"/></link></robot>',
            f'line 1: element <macro> is unexpanded xacro {RUN_XACRO}')


@pytest.mark.parametrize('attribute', ['${pi/2}', '$(find my_robot)/mesh.dae',
                                       '0 0 ${height}'])
def test_xacro_substitutions_in_attributes_are_refused(attribute):
    refused(two_links(f'<origin xyz="{attribute}"/>'),
            f'line 1: attribute xyz="{attribute}" of <origin> holds a xacro substitution '
            f'{RUN_XACRO}')
    refused(robot(f'<link name="a"><visual><geometry><mesh filename="{attribute}"/>'
                  '</geometry></visual></link>'),
            f'line 1: attribute filename="{attribute}" of <mesh> holds a xacro substitution '
            f'{RUN_XACRO}')


def test_an_undeclared_xacro_prefix_is_unexpanded_xacro():
    refused(robot(link('a'), '<xacro:include filename="x.xacro"/>'),
            f'line 1: element <xacro:include> is unexpanded xacro {RUN_XACRO}')


@pytest.mark.parametrize('uri', XACRO_URIS)
def test_xacro_output_is_not_unexpanded_xacro(uri):
    text = (f'<?xml version="1.0"?>\n<!-- autogenerated by xacro from r.urdf.xacro: ${{x}} '
            f'$(find y) -->\n<robot name="r" xmlns:xacro="{uri}">\n<link name="a$"/>'
            '<link name="b"/><joint name="j" type="fixed"><parent link="a$"/>'
            '<child link="b"/></joint></robot>')
    assert parse_urdf(text).links == ('a$', 'b')


@pytest.mark.parametrize('name', ['ur5_robot.urdf', 'panda.urdf', 'xarm7.urdf', 'kinova.urdf',
                                  'z1.urdf', 'pr2.urdf', 'double_pendulum_continuous.urdf'])
def test_the_vendored_xacro_outputs_parse(name):
    model = parse_urdf(read(name))
    assert model.joints and model.notes == ()


def test_parsing_is_linear_in_the_joints():
    """The work (lines of pose_tools run) of parsing a chain and building it grows as n."""
    def work(n):
        text = robot(*(link(f'l{i}') for i in range(n + 1)),
                     *(joint(f'j{i}', 'revolute', f'l{i}', f'l{i + 1}') for i in range(n)))
        model, lines = _lines_run(parse_urdf, text, max_joints=n)
        chain, chain_lines = _lines_run(model.chain)
        assert len(model.joints) == len(chain.joint_names) == n
        return lines, chain_lines

    small, large = work(500), work(2000)
    for few, many in zip(small, large):   # linear: 4x; n log n: 4.8x; quadratic: 16x
        assert 3.9 * few < many < 4.2 * few, (small, large)


def _lines_run(function, *args, **kwargs):
    """Return (the result of a call, the number of lines of pose_tools code it ran)."""
    count = 0

    def in_package(frame, event, arg):
        nonlocal count
        count += event == 'line'
        return in_package

    def calls(frame, event, arg):
        return in_package if frame.f_code.co_filename.startswith(PACKAGE) else None

    previous = sys.gettrace()
    sys.settrace(calls)
    try:
        result = function(*args, **kwargs)
    finally:
        sys.settrace(previous)
    return result, count
