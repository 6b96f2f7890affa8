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


"""The physical ranges of core inputs (issue #11): edges accepted, beyond refused by name."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st
from kinematics_samples import textbook_frames
import numpy as np
import pose_tools.core as core
from pose_tools.core import (FOCAL_LENGTH_RANGE, IMAGE_SIZE_RANGE, InputError, MAX_COORDINATE,
                             MAX_DH_ANGLE, MAX_DISTORTION, MAX_JOINT_ANGLE, MAX_LENGTH,
                             MAX_PIXEL_COORDINATE)
from pose_tools.core.kinematics import DHChain
import pytest

HUGE = 1e308
LOW_F, HIGH_F = FOCAL_LENGTH_RANGE
LOW_SIZE, HIGH_SIZE = IMAGE_SIZE_RANGE


def beyond(bound):
    """Return the next float past bound, away from zero."""
    return float(np.nextafter(bound, math.copysign(np.inf, bound)))


def refused(call, field, problem, index=None):
    """Assert call() raises InputError with exactly field, problem and index."""
    with pytest.raises(InputError) as info:
        call()
    err = info.value
    assert (err.field, err.problem, err.index) == (field, problem, index), str(err)
    return err


# -- the checker ---------------------------------------------------------------------------

def test_check_range_message_layouts():
    refused(lambda: core.check_range(2.0, 0.0, 1.0, 'x', 'm'), 'x',
            ' = 2 is outside [0, 1] m')
    refused(lambda: core.check_range([0.5, 1.0, -3.0], 0.0, 1.0, 'v', 'm'), 'v',
            '[2] = -3 is outside [0, 1] m')
    refused(lambda: core.check_range([[0.0, 0.0], [0.0, 7.0]], -1.0, 1.0, 'p', 'pixels',
                                     batch=True), 'p', '[1] = 7 is outside [-1, 1] pixels', 1)
    refused(lambda: core.check_range([[0.0, 7.0]], -1.0, 1.0, 'p', '', batch=True), 'p',
            '[1] = 7 is outside [-1, 1]')  # one item: no item index, no unit
    refused(lambda: core.check_range([0.0, math.nan], 0.0, 1.0, 'v'), 'v',
            '[1] = nan is outside [0, 1]')
    assert core.check_range([0.0, 1.0], 0.0, 1.0, 'v') is None  # inclusive


def test_edges_are_decided_alike_in_every_form_and_batch_size():
    """Edge values give the same decision and message as arrays, views, lists and batches."""
    bound = MAX_COORDINATE
    edges = [0.0, -0.0, bound, -bound, beyond(bound), beyond(-bound), math.nan, math.inf,
             -math.inf, 5e-324]
    for value in edges:
        small = np.array([[0.5, -1.0, 2.0], [0.0, value, 1.0]])
        large = np.zeros((30, 3))
        large[:2] = small
        outcomes = []
        for values in (small, small[:, ::-1][:, ::-1], small.tolist(), large[:2], large):
            try:
                outcomes.append(core.check_range(values, -bound, bound, 't', 'm', batch=True))
            except InputError as err:
                outcomes.append(str(err).replace('item 1: ', ''))
        assert len(set(outcomes)) == 1, (value, outcomes)
        assert (outcomes[0] is None) == (abs(value) <= bound), value


# -- DH chains -----------------------------------------------------------------------------

def chain(**change):
    table = {'a': [0.0, 0.4, 0.3], 'alpha': [0.0, 0.0, 0.0], 'd': [0.5, 0.0, 0.0],
             'theta': [0.0, 0.0, 0.0], 'joint_types': ['revolute', 'revolute', 'prismatic']}
    table.update(change)
    return DHChain(**table)


@pytest.mark.parametrize('name, bound, unit', [('a', MAX_LENGTH, 'm'), ('d', MAX_LENGTH, 'm'),
                                               ('alpha', MAX_DH_ANGLE, 'rad'),
                                               ('theta', MAX_DH_ANGLE, 'rad')])
def test_dh_table_edges(name, bound, unit):
    for sign in (1.0, -1.0):
        chain(**{name: [0.0, sign * bound, 0.0]}).forward_kinematics([0.1, 0.2, 0.3])
        bad = beyond(sign * bound)
        refused(lambda: chain(**{name: [0.0, bad, 0.0]}), name,
                f'[1] = {bad:.6g} is outside [{-bound:.4g}, {bound:.4g}] {unit}')


def test_dh_angle_in_degrees_is_named_as_such():
    refused(lambda: chain(alpha=[0.0, 90.0, 0.0]), 'alpha',
            '[1] = 90 is outside [-6.283, 6.283] rad (degrees given?)')
    refused(lambda: chain(theta=[HUGE, 0.0, 0.0]), 'theta',
            '[0] = 1e+308 is outside [-6.283, 6.283] rad')  # no degrees hint for 1e308


@pytest.mark.parametrize('name', ['base_transform', 'tool_transform'])
def test_base_and_tool_translation_edges(name):
    T = np.eye(4)
    T[:3, 3] = [0.0, -MAX_LENGTH, MAX_LENGTH]
    chain(**{name: T}).forward_kinematics([0.0, 0.0, 0.0])
    T[2, 3] = beyond(MAX_LENGTH)
    refused(lambda: chain(**{name: T}), f'{name} translation',
            f'[2] = {T[2, 3]:.6g} is outside [-1e+04, 1e+04] m')
    T[2, 3] = HUGE
    refused(lambda: chain(**{name: T}), f'{name} translation',
            '[2] = 1e+308 is outside [-1e+04, 1e+04] m')


def test_joint_value_edges_single_and_batch():
    arm = chain()
    at_edge = [MAX_JOINT_ANGLE, -MAX_JOINT_ANGLE, MAX_LENGTH]
    for function in (core.forward_kinematics, core.link_transforms, core.jacobian):
        assert np.isfinite(function(arm, at_edge)).all()
        assert np.isfinite(function(arm, [at_edge] * 3)).all()
    revolute = [0.0, beyond(-MAX_JOINT_ANGLE), 0.0]
    message = f'[1] (joint joint2) = {revolute[1]:.6g} is outside [-1e+06, 1e+06] rad'
    refused(lambda: arm.forward_kinematics(revolute), 'q', message)
    refused(lambda: arm.jacobian([at_edge, at_edge, revolute]), 'q', message, 2)
    # A revolute value beyond MAX_LENGTH passes the fast check's fallback; a prismatic not.
    arm.forward_kinematics([2 * MAX_LENGTH, 0.0, 0.0])
    prismatic = [0.0, 0.0, beyond(MAX_LENGTH)]
    message = f'[2] (joint joint3) = {prismatic[2]:.6g} is outside [-1e+04, 1e+04] m'
    refused(lambda: arm.forward_kinematics(prismatic), 'q', message)
    refused(lambda: arm.link_transforms([prismatic, at_edge]), 'q', message, 0)
    refused(lambda: arm.forward_kinematics([math.inf, 0.0, 0.0]), 'q',
            '[0] (joint joint1) is not finite (inf)')  # non-finite keeps its wording


@pytest.mark.parametrize('q', [[HUGE, 0.0, 0.0], [0.0, -HUGE, 0.0], [0.0, 0.0, HUGE]])
def test_huge_joint_values_never_reach_the_walker(q):
    arm = chain()
    for function in (core.forward_kinematics, core.link_transforms, core.jacobian):
        with pytest.raises(InputError) as info:
            function(arm, q)
        assert info.value.field == 'q' and 'is outside' in info.value.problem


def within(bound):
    return st.floats(-bound, bound) | st.sampled_from((-bound, bound, 0.0))


@st.composite
def chains_and_configurations(draw):
    n = draw(st.integers(1, 7))
    types = draw(st.lists(st.sampled_from(('revolute', 'prismatic', 'fixed')), min_size=n,
                          max_size=n))
    params = {name: draw(st.lists(within(bound), min_size=n, max_size=n))
              for name, bound in (('a', MAX_LENGTH), ('d', MAX_LENGTH),
                                  ('alpha', MAX_DH_ANGLE), ('theta', MAX_DH_ANGLE))}
    params['joint_types'] = types
    params['convention'] = draw(st.sampled_from(('standard', 'modified')))
    for name in ('base_transform', 'tool_transform'):
        T = np.eye(4)
        T[:3, 3] = draw(st.lists(within(MAX_LENGTH), min_size=3, max_size=3))
        params[name] = T
    q = [draw(within(MAX_LENGTH if kind == 'prismatic' else MAX_JOINT_ANGLE))
         for kind in types if kind != 'fixed']
    return params, q


@settings(max_examples=200, deadline=None)
@given(chains_and_configurations())
def test_every_chain_inside_the_ranges_is_finite(sample):
    params, q = sample
    arm = DHChain(**params)
    frames = arm.link_transforms(q)
    assert np.isfinite(frames).all()
    assert np.isfinite(arm.forward_kinematics(q)).all()
    assert np.isfinite(arm.jacobian(q)).all()
    assert np.isfinite(arm.forward_kinematics([q, q])).all()
    reference = textbook_frames(params, q)
    np.testing.assert_allclose(frames[:, :3, 3], reference[:, :3, 3], rtol=0,
                               atol=1e-9 * (8 * MAX_LENGTH + max(map(abs, q), default=0.0)))


# -- cameras -------------------------------------------------------------------------------

def camera(**change):
    values = {'fx': 500.0, 'fy': 500.0, 'cx': 320.0, 'cy': 240.0, 'width': 640, 'height': 480,
              'skew': 0.0, 'distortion_model': 'plumb_bob', 'd': ()}
    values.update(change)
    return core.camera_from_intrinsics(**values)


@pytest.mark.parametrize('name, low, high', [('fx', LOW_F, HIGH_F), ('fy', LOW_F, HIGH_F)])
def test_focal_length_edges(name, low, high):
    for value in (low, high):
        assert getattr(camera(**{name: value}), name) == value
    for value in (float(np.nextafter(low, 0.0)), beyond(high), 1e-300, HUGE):
        refused(lambda: camera(**{name: value}), name,
                f' = {value:.6g} is outside [0.001, 1e+07] pixels')
    refused(lambda: camera(**{name: 0.0}), name, ' must be a positive finite number, got 0.0')


@pytest.mark.parametrize('name', ['cx', 'cy', 'skew'])
def test_pixel_parameter_edges(name):
    for value in (MAX_PIXEL_COORDINATE, -MAX_PIXEL_COORDINATE):
        camera(**{name: value})
    for value in (beyond(MAX_PIXEL_COORDINATE), -HUGE):
        refused(lambda: camera(**{name: value}), name,
                f' = {value:.6g} is outside [-1e+07, 1e+07] pixels')


@pytest.mark.parametrize('name', ['width', 'height'])
def test_image_size_edges(name):
    assert getattr(camera(**{name: LOW_SIZE}), name) == 1
    assert getattr(camera(**{name: HIGH_SIZE}), name) == 65536
    for value in (HIGH_SIZE + 1, 2 ** 32 - 1):
        refused(lambda: camera(**{name: value}), name,
                f' = {value} is outside [1, 65536] pixels')
    refused(lambda: camera(**{name: 0}), name, ' must be a positive integer, got 0')


def test_distortion_coefficient_edges():
    camera(d=[MAX_DISTORTION, -MAX_DISTORTION, 0.0, 0.0, MAX_DISTORTION])
    bad = beyond(-MAX_DISTORTION)
    refused(lambda: camera(d=[0.0, bad, 0.0, 0.0, 0.0]), 'D',
            f'[1] (k2) = {bad:.6g} is outside [-1e+04, 1e+04]')
    refused(lambda: camera(d=[HUGE] * 5), 'D', '[0] (k1) = 1e+308 is outside [-1e+04, 1e+04]')
    refused(lambda: camera(d=[0.5, -1e308, -1e308, 0.0, 0.0]), 'D',
            '[1] (k2) = -1e+308 is outside [-1e+04, 1e+04]')
    refused(lambda: camera(distortion_model='equidistant', d=[0.0, 0.0, 0.0, 1e300]), 'D',
            '[3] (k4) = 1e+300 is outside [-1e+04, 1e+04]')


def camera_info(**change):
    k = [500.0, 0.0, 320.0, 0.0, 500.0, 240.0, 0.0, 0.0, 1.0]
    values = {'k': k, 'd': [], 'r': [0.0] * 9, 'p': [0.0] * 12,
              'distortion_model': 'plumb_bob', 'width': 640, 'height': 480}
    values.update(change)
    return core.camera_from_camera_info_fields(**values)


def test_camera_info_k_and_p_entries_are_named():
    k = [500.0, 0.0, 320.0, 0.0, 1e-300, 240.0, 0.0, 0.0, 1.0]
    refused(lambda: camera_info(k=k), 'K', '[4] (fy) = 1e-300 is outside [0.001, 1e+07] pixels')
    k = [500.0, 0.0, HUGE, 0.0, 500.0, 240.0, 0.0, 0.0, 1.0]
    refused(lambda: camera_info(k=k), 'K', '[2] (cx) = 1e+308 is outside [-1e+07, 1e+07] pixels')
    p = [500.0, 0.0, 320.0, -HUGE, 0.0, 500.0, 240.0, 0.0, 0.0, 0.0, 1.0, 0.0]
    refused(lambda: camera_info(p=p), 'P',
            '[3] (Tx) = -1e+308 is outside [-1e+11, 1e+11] pixels m')
    p[3] = -1e11
    assert camera_info(p=p).P[0, 3] == -1e11
    refused(lambda: camera_info(width=2 ** 32 - 1), 'width',
            ' = 4294967295 is outside [1, 65536] pixels')


def test_camera_position_edges():
    q = [0.0, 0.0, 0.0, 1.0]
    core.camera_pose_from_translation_quat([MAX_LENGTH, -MAX_LENGTH, 0.0], q)
    refused(lambda: core.camera_pose_from_translation_quat([0.0, HUGE, 0.0], q), 'translation',
            '[1] = 1e+308 is outside [-1e+04, 1e+04] m')
    pose = core.camera_pose_from_translation_quat([0.0, 0.0, MAX_LENGTH], [1.0, 0.0, 0.0, 0.0])
    extrinsics = core.extrinsics_from_camera_pose(pose)  # t = -R^T p = [0, 0, 1e4]
    core.project_points(camera(), [0.0, 0.0, 0.0], extrinsics)
    pose[2, 3] = beyond(MAX_LENGTH)
    refused(lambda: core.extrinsics_from_camera_pose(pose), 'T_world_camera camera position',
            f'[2] = {pose[2, 3]:.6g} is outside [-1e+04, 1e+04] m')
    extrinsics[2, 3] = -HUGE  # camera position z = -R^T t = -1e308 (R flips z)
    refused(lambda: core.project_points(camera(), [0.0, 0.0, 1.0], extrinsics),
            'T_camera_world camera position', '[2] = -1e+308 is outside [-1e+04, 1e+04] m')


def test_points_depths_and_pixels_edges():
    cam = camera(d=[0.1, 0.01, 0.001, 0.001, 0.0])
    edge = [MAX_COORDINATE, -MAX_COORDINATE, MAX_COORDINATE]
    uv, _, front, _ = core.project_points(cam, edge)
    assert front and np.isfinite(uv).all()
    bad = beyond(MAX_COORDINATE)
    refused(lambda: core.project_points(cam, [edge, [0.0, bad, 1.0]]), 'points',
            f'[1] = {bad:.6g} is outside [-1e+12, 1e+12] m', 1)
    refused(lambda: core.project_points(cam, [1e300, -1e300, 1e-300]), 'points',
            '[0] = 1e+300 is outside [-1e+12, 1e+12] m')
    points, ok = core.backproject_pixels(cam, [[0.0, 0.0], [1.0, 2.0]], [MAX_COORDINATE, 1e-300])
    assert ok.all() and np.isfinite(points).all()
    refused(lambda: core.backproject_pixels(cam, [[0.0, 0.0], [1.0, 2.0]], [1.0, HUGE]),
            'depth', ' = 1e+308 is outside [-1e+12, 1e+12] m', 1)
    refused(lambda: core.backproject_pixels(cam, [0.0, 0.0], HUGE), 'depth',
            ' = 1e+308 is outside [-1e+12, 1e+12] m')
    rays, ok = core.backproject_pixels(camera(), [MAX_PIXEL_COORDINATE, -MAX_PIXEL_COORDINATE])
    assert ok and np.isfinite(rays).all()
    refused(lambda: core.backproject_pixels(cam, [[0.0, 0.0], [HUGE, 0.0]]), 'uv',
            '[0] = 1e+308 is outside [-1e+07, 1e+07] pixels', 1)


MODELS = {'none': 0, 'plumb_bob': 5, 'rational_polynomial': 8, 'equidistant': 4}


@st.composite
def cameras_and_points(draw):
    model = draw(st.sampled_from(tuple(MODELS)))
    size = MODELS[model]
    d = draw(st.lists(within(MAX_DISTORTION), min_size=size, max_size=size))
    cam = core.camera_from_intrinsics(
        draw(st.floats(LOW_F, HIGH_F)), draw(st.floats(LOW_F, HIGH_F)),
        draw(within(MAX_PIXEL_COORDINATE)), draw(within(MAX_PIXEL_COORDINATE)),
        draw(st.integers(LOW_SIZE, HIGH_SIZE)), draw(st.integers(LOW_SIZE, HIGH_SIZE)),
        skew=draw(within(MAX_PIXEL_COORDINATE)), distortion_model=model, d=d)
    count = draw(st.integers(1, 5))
    points = [[draw(within(MAX_COORDINATE)), draw(within(MAX_COORDINATE)),
               draw(st.floats(1e-6, MAX_COORDINATE))] for _ in range(count)]
    return cam, np.array(points)


def rational_pole(cam, points):
    """Tell whether a point lies on a pole of a rational_polynomial lens (1 + k4 r2 ... = 0)."""
    if cam.distortion_model != 'rational_polynomial':
        return False
    k4, k5, k6 = cam.D[5:]
    r2 = (points[:, 0] / points[:, 2]) ** 2 + (points[:, 1] / points[:, 2]) ** 2
    with np.errstate(all='ignore'):
        denominator = 1.0 + r2 * (k4 + r2 * (k5 + r2 * k6))
        scale = 1.0 + np.abs(k4 * r2) + np.abs(k5 * r2 ** 2) + np.abs(k6 * r2 ** 3)
    return not (np.abs(denominator) > 1e-6 * scale).all()


@settings(max_examples=300, deadline=None)
@given(cameras_and_points())
def test_every_camera_inside_the_ranges_projects_finite_pixels(sample):
    cam, points = sample
    if rational_pole(cam, points):  # a pole of the calibration: inf there, as OpenCV
        return
    uv, depth, front, _ = core.project_points(cam, points)
    assert front.all() and np.isfinite(depth).all()
    assert np.isfinite(uv).all(), (cam, points, uv)
    single = core.project_points(cam, points[0])[0]
    np.testing.assert_array_equal(single, uv[0])


def test_pixel_pitch_range():
    assert core.focal_length_mm_from_pixels(500.0, core.MAX_PIXEL_PITCH) == 5000.0
    for pitch in (1e308, core.MAX_PIXEL_PITCH * (1 + 1e-12)):
        with pytest.raises(InputError, match=r'^pixel_pitch_mm = .* is outside \[0, 10\] mm'):
            core.focal_length_mm_from_pixels(500.0, pitch)
        with pytest.raises(InputError, match=r'^pixel_pitch_mm'):
            core.focal_length_pixels_from_mm(4.0, pitch)
