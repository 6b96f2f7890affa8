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
The Fast DDS profile of pose_tools' node processes (``pose_tools/nodes/dds_profile.py``).

Which profile a process takes, and, through real processes, that the bundled one is in effect:
the node maps a 16 MiB shared-memory segment of its own (Fast DDS' default is 512 KiB), and a
client on Fast DDS' defaults still gets answers larger than its own segment.
"""

import pathlib
import re
import xml.etree.ElementTree as ElementTree

from camera_node import CAMERA_YAML, SERVICES
from cloud_samples import cloud_msg, layout
from geometry_msgs.msg import Point
import numpy as np
from pose_tools.nodes import dds_profile
from pose_tools_interfaces.srv import ProjectPoints
import pytest
from ros_harness import NodeProcess, running
from sensor_msgs.msg import PointField

SEGMENT = 16 * 1024 * 1024
NAMESPACE = {'f': 'http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles'}


def test_bundled_profile_is_installed_with_a_16_mib_segment_and_both_default_transports():
    path = dds_profile.bundled_profile()
    assert path is not None and path.endswith('share/pose_tools/config/fastdds.xml')
    root = ElementTree.parse(path).getroot()
    kinds = {d.findtext('f:transport_id', namespaces=NAMESPACE): d.findtext(
        'f:type', namespaces=NAMESPACE) for d in root.iterfind('.//f:transport_descriptor',
                                                               NAMESPACE)}
    assert sorted(kinds.values()) == ['SHM', 'UDPv4']
    shm = root.find(".//f:transport_descriptor[f:type='SHM']", NAMESPACE)
    assert int(shm.findtext('f:segment_size', namespaces=NAMESPACE)) == SEGMENT
    participant = root.find('.//f:participant', NAMESPACE)
    assert participant.get('is_default_profile') == 'true'
    used = [t.text for t in participant.iterfind('.//f:userTransports/f:transport_id',
                                                 NAMESPACE)]
    assert sorted(used) == sorted(kinds)
    assert participant.findtext('.//f:useBuiltinTransports', namespaces=NAMESPACE) == 'false'


@pytest.mark.parametrize('rmw', [None, '', 'rmw_fastrtps_cpp', 'rmw_fastrtps_dynamic_cpp'])
def test_a_fast_dds_process_without_a_profile_of_its_own_gets_the_bundled_one(rmw, tmp_path,
                                                                              monkeypatch):
    monkeypatch.chdir(tmp_path)
    environ = {} if rmw is None else {'RMW_IMPLEMENTATION': rmw}
    note = dds_profile.use_bundled_profile(environ)
    assert environ[dds_profile.PROFILE_VARIABLE] == dds_profile.bundled_profile()
    assert note.startswith("Fast DDS profile: pose_tools' ") and '16 MiB' in note


@pytest.mark.parametrize('environ, says', [
    ({'POSE_TOOLS_FASTDDS_PROFILE': 'none'}, 'POSE_TOOLS_FASTDDS_PROFILE=none'),
    ({'POSE_TOOLS_FASTDDS_PROFILE': 'None'}, 'POSE_TOOLS_FASTDDS_PROFILE=none'),
    ({'RMW_IMPLEMENTATION': 'rmw_cyclonedds_cpp'}, 'rmw_cyclonedds_cpp is not Fast DDS'),
    ({'FASTRTPS_DEFAULT_PROFILES_FILE': '/x/mine.xml'}, 'FASTRTPS_DEFAULT_PROFILES_FILE=/x/'),
    ({'FASTDDS_DEFAULT_PROFILES_FILE': '/x/mine.xml'}, 'FASTDDS_DEFAULT_PROFILES_FILE=/x/'),
])
def test_the_user_s_choice_wins_and_is_left_as_it_is(environ, says, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    before = dict(environ)
    note = dds_profile.use_bundled_profile(environ)
    assert environ == before
    assert says in note


def test_a_profile_in_the_working_directory_wins(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / 'DEFAULT_FASTRTPS_PROFILES.xml').write_text('<profiles/>')
    environ = {}
    assert 'DEFAULT_FASTRTPS_PROFILES.xml here' in dds_profile.use_bundled_profile(environ)
    assert environ == {}


def segment_sizes(pid):
    """Return the sizes of the Fast DDS segments process ``pid`` maps (its own and peers')."""
    sizes = {}
    for line in pathlib.Path(f'/proc/{pid}/maps').read_text().splitlines():
        match = re.match(r'([0-9a-f]+)-([0-9a-f]+) .* /dev/shm/(fastrtps_[0-9a-f]+)$', line)
        if match:
            start, end, name = int(match[1], 16), int(match[2], 16), match[3]
            sizes[name] = sizes.get(name, 0) + end - start
    return sorted(sizes.values())


def large_cloud(count):
    """Return a FLOAT64 camera-frame cloud of ``count`` points in front of the camera."""
    rng = np.random.default_rng(5)
    points = rng.uniform(-0.5, 0.5, (count, 3)) + [0.0, 0.0, 2.0]
    fields, step = layout(PointField.FLOAT64, extra=False)
    return points, cloud_msg(points, fields, step, frame_id='camera_optical_frame')


@pytest.mark.parametrize('opt_out', [False, True], ids=['bundled', 'opted_out'])
def test_node_uses_its_profile_and_answers_a_default_client_beyond_its_segment(domain_id,
                                                                               opt_out):
    env = {dds_profile.OPT_OUT: 'none'} if opt_out else {}
    for name in ('FASTRTPS_DEFAULT_PROFILES_FILE', 'FASTDDS_DEFAULT_PROFILES_FILE'):
        env[name] = None  # unset, whatever pytest's own environment says
    node = NodeProcess('camera_projector', domain_id, env=env,
                       ros_args=['--params-file', str(CAMERA_YAML)])
    names = [(srv_type, node.name(name)) for srv_type, name in SERVICES]
    with running(domain_id, {'camera_projector': node}, names) as ros:
        sizes = segment_sizes(node.process.pid)
        # Fast DDS maps a segment a little larger than segment_size; the client's is 512 KiB.
        if opt_out:
            assert sizes and max(sizes) < 1024 * 1024, sizes
        else:
            assert any(SEGMENT <= size < 2 * SEGMENT for size in sizes), sizes
        # 60,000 points: a 1.4 MB request from the client's 512 KiB segment, a 1.6 MB answer.
        points, cloud = large_cloud(60_000)
        response = ros.client.call(ProjectPoints, node.name('project_points'),
                                   ProjectPoints.Request(cloud=cloud), timeout=30.0)
        assert response.success, response.message
        assert len(response.u) == len(response.depth) == len(points)
        np.testing.assert_array_equal(response.depth, points[:, 2])
        some = points[::6000]
        check = ros.client.call(ProjectPoints, node.name('project_points'), ProjectPoints.Request(
            points_frame='camera', points=[Point(x=x, y=y, z=z) for x, y, z in some.tolist()]))
        np.testing.assert_array_equal(np.array(response.u)[::6000], check.u)
        np.testing.assert_array_equal(np.array(response.v)[::6000], check.v)
    expected = ('Fast DDS profile: the middleware default (POSE_TOOLS_FASTDDS_PROFILE=none)'
                if opt_out else "Fast DDS profile: pose_tools' ")
    log = node.log()  # complete once the node has stopped (running checks it)
    assert expected in log
    assert 'XMLPARSER' not in log, log  # Fast DDS read the profile without complaint
