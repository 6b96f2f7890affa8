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
Node ``camera_projector``: project_points, backproject_pixels and get_camera_model services.

The intrinsics come from the parameters, or from the latest valid ``camera_info`` message
(whichever changed last); the camera pose from the ``camera_pose`` parameter. Every request can
override both. The camera pose is broadcast as ``world_frame -> camera_frame`` on ``/tf_static``
(``publish_tf``).
"""

import math
import os

from geometry_msgs.msg import Quaternion, Transform, Vector3
import numpy as np
from pose_tools import core
from pose_tools.core import InputError
from pose_tools.nodes.dds_profile import use_bundled_profile
from pose_tools.nodes.hand_eye import HandEyeService
from pose_tools.nodes.health import DiagnosticsTimer, Health
from pose_tools.nodes.limits import (check_distinct_frames, check_frame_name,
                                     check_parameter_sizes, declare_limits, limit_values,
                                     SizeCheck)
from pose_tools.nodes.parameter_guard import guard_parameters
from pose_tools.nodes.running import run_node
from pose_tools.nodes.services import create_service
from pose_tools.nodes.static_tf import StaticBroadcaster
from pose_tools.nodes.text import brief
from pose_tools.ros_conversions import (camera_from_camera_info, fill_backprojection,
                                        fill_projection, matrix_from_pose_msg,
                                        points_from_cloud, row_major, vectors_from_msgs)
from pose_tools_interfaces.srv import BackprojectPixels, GetCameraModel, ProjectPoints
from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.event_handler import SubscriptionEventCallbacks
import rclpy.node
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import CameraInfo

#: Default of max_items: 100,000 points or pixels are read, projected and answered in about
#: 0.4 s here.
DEFAULT_MAX_ITEMS = 100_000
# Defaults: the camera of config/camera.yaml (test_config_files checks that they agree), two
# metres in front of the default three-link arm, looking back at it.
PARAMETERS = {
    # name: (default, description)
    'fx': (525.0, f'Focal length along x (pixels, {core.FOCAL_LENGTH_RANGE[0]:g} to '
                  f'{core.FOCAL_LENGTH_RANGE[1]:g}).'),
    'fy': (525.0, 'Focal length along y (pixels, as fx).'),
    'cx': (319.5, 'Principal point x (pixels; (0, 0) is the centre of the top-left pixel).'),
    'cy': (239.5, 'Principal point y (pixels).'),
    'skew': (0.0, 'K[0][1] (pixels): u = fx x + skew y + cx.'),
    'width': (640, 'Image width (pixels).'),
    'height': (480, 'Image height (pixels).'),
    'distortion_model': ('plumb_bob', 'plumb_bob (5), rational_polynomial (8), equidistant (4) '
                                      'or none.'),
    'distortion_coefficients': ([0.0, 0.0, 0.0, 0.0, 0.0],
                                'Coefficients in CameraInfo d order, each within '
                                f'+-{core.MAX_DISTORTION:g}; empty means all zero.'),
    'camera_pose': ([2.0, 0.0, 0.5, -0.5, -0.5, 0.5, 0.5],
                    'Pose of the optical frame (z forward, x right, y down) in world_frame: '
                    f'x y z qx qy qz qw (|x|, |y|, |z| <= {core.MAX_LENGTH:g} m).'),
    'camera_frame': ('camera_optical_frame', 'Name of the optical frame (a frame name: '
                                             'non-empty, no whitespace, no leading "/", at '
                                             'most 256 characters, not world_frame).'),
    'world_frame': ('base_link', 'Name of the frame of camera_pose and of "world" points '
                                 '(a frame name).'),
}
#: Parameters of the /tf_static transform world_frame -> camera_frame.
_STATIC_TF = ('camera_pose', 'camera_frame', 'world_frame', 'publish_tf')
_PUBLISH_TF_DESCRIPTION = ('Broadcast world_frame -> camera_frame (camera_pose) on /tf_static '
                           '(transient local, as tf2_ros static broadcasters do; needs '
                           'tf2_msgs), at start-up and after every change of it.')
_INTRINSICS = ('fx', 'fy', 'cx', 'cy', 'skew', 'width', 'height', 'distortion_model',
               'distortion_coefficients')
# The core's ranges (core.ranges), stated in the descriptors; Settings applies the same.
_RANGES = {name: IntegerRange(from_value=core.IMAGE_SIZE_RANGE[0],
                              to_value=core.IMAGE_SIZE_RANGE[1], step=1)
           for name in ('width', 'height')}
_FLOAT_RANGES = {
    **{name: FloatingPointRange(from_value=core.FOCAL_LENGTH_RANGE[0],
                                to_value=core.FOCAL_LENGTH_RANGE[1]) for name in ('fx', 'fy')},
    **{name: FloatingPointRange(from_value=-core.MAX_PIXEL_COORDINATE,
                                to_value=core.MAX_PIXEL_COORDINATE)
       for name in ('cx', 'cy', 'skew')}}


#: Core argument names that differ from the parameter carrying the value (the other
#: intrinsics, fx to distortion_model, are called the same in both).
_PARAMETER_OF_FIELD = {'D': 'distortion_coefficients'}
#: Core argument names of a camera pose (camera_pose_from_translation_quat and the
#: ros_conversions pose adapter) and the part of ``camera_pose`` they are.
_POSE_PART_OF_FIELD = {'q_xyzw': 'orientation', 'translation': 'position', 't': 'position'}
#: Bytes per point a project_points cloud may carry (point_step plus row padding): the size
#: check lets ``cloud.data`` hold max_items points of up to this many bytes; _project counts
#: the points (width * height) against max_items.
CLOUD_BYTES_PER_POINT = 256
_SIZE_WIDTHS = {'project_points': {'cloud.data': CLOUD_BYTES_PER_POINT}}


def camera_from_parameters(values):
    """Build the CameraModel of a parameter dict; the InputError names the bad parameter."""
    try:
        return core.camera_from_intrinsics(
            values['fx'], values['fy'], values['cx'], values['cy'], values['width'],
            values['height'], skew=values['skew'], distortion_model=values['distortion_model'],
            d=list(values['distortion_coefficients']))
    except InputError as err:
        raise err.renamed(_PARAMETER_OF_FIELD.get(err.field, err.field)) from None


def _pose_error(err):
    """Return a core InputError about a camera pose as one about ``camera_pose``."""
    part = err.renamed(_POSE_PART_OF_FIELD.get(err.field, err.field))
    return InputError('camera_pose', f': {part}')


def camera_pose_from_parameter(value):
    """Return T_world_camera of a 7-value camera_pose parameter [x, y, z, qx, qy, qz, qw]."""
    if len(value) != 7:
        raise InputError('camera_pose', ': expected 7 values [x, y, z, qx, qy, qz, qw], got '
                         f'{len(value)}')
    try:
        return core.camera_pose_from_translation_quat(value[:3], value[3:])
    except InputError as err:
        raise _pose_error(err) from None


class Settings:
    """The validated configuration (replaced whole on every change)."""

    def __init__(self, values):
        self.values = dict(values)
        self.camera = camera_from_parameters(values)
        self.T_world_camera = camera_pose_from_parameter(values['camera_pose'])
        self.T_camera_world = core.extrinsics_from_camera_pose(self.T_world_camera)
        for name in ('camera_frame', 'world_frame'):
            check_frame_name(values[name], name)
        check_distinct_frames([(name, values[name]) for name in ('world_frame', 'camera_frame')])


def _choice(value, default, choices, field):
    value = value or default
    if value not in choices:
        raise InputError(field, f': unknown value {value!r}; expected one of '
                         f'{", ".join(repr(c) for c in choices)}')
    return value


class CameraProjector(rclpy.node.Node):
    """Projection, back-projection and camera-model services of a pinhole camera."""

    def __init__(self):
        super().__init__('camera_projector')
        self.health = Health(self)
        guard_parameters(self, self.health, self._check_parameters, self._apply_parameters)
        self._starting = True
        for name, (default, description) in PARAMETERS.items():
            self.declare_parameter(name, default, ParameterDescriptor(
                description=description, integer_range=[_RANGES[name]] if name in _RANGES
                else [], floating_point_range=[_FLOAT_RANGES[name]] if name in _FLOAT_RANGES
                else []))
        self.declare_parameter('publish_tf', True,
                               ParameterDescriptor(description=_PUBLISH_TF_DESCRIPTION))
        declare_limits(self, DEFAULT_MAX_ITEMS)
        self._starting = False
        self.settings = Settings(self._values())
        self.static_tf = StaticBroadcaster(self)
        self._publish_static_tf()
        self._use_camera(self.settings.camera, 'parameters')
        self._info_check = SizeCheck(CameraInfo)
        # No QoS-event handlers: rclpy's executor polls each in Python on every wake-up, about
        # 15 us per request each; the diagnostics check the publishers once a second instead.
        self.camera_info_sub = self.create_subscription(
            CameraInfo, 'camera_info', self.health.guard('camera_info', self._on_camera_info),
            qos_profile_sensor_data,
            event_callbacks=SubscriptionEventCallbacks(use_default_callbacks=False))
        self._unmatched = 0  # publishers on camera_info not matched, at the last check
        for srv_type, name, handler in (
                (ProjectPoints, 'project_points', self._project),
                (BackprojectPixels, 'backproject_pixels', self._backproject),
                (GetCameraModel, 'get_camera_model', self._camera_model)):
            create_service(self, srv_type, name, handler, self.health,
                           SizeCheck(srv_type.Request, _SIZE_WIDTHS.get(name)))
        self.hand_eye = HandEyeService(self)
        self.diagnostics = DiagnosticsTimer(self, self.health, self._diagnostic_status)
        self.get_logger().info(
            f'camera_projector ready: {self.camera.width}x{self.camera.height}, '
            f'{self.camera.distortion_model}; project_points, backproject_pixels, '
            'get_camera_model, calibrate_hand_eye')

    # -- parameters and camera_info -----------------------------------------------------

    def _values(self, changes=()):
        values = {name: self.get_parameter(name).value for name in PARAMETERS}
        values.update({p.name: p.value for p in changes if p.name in PARAMETERS})
        return values

    def _check_parameters(self, parameters):
        if self._starting:
            return SetParametersResult(successful=True)
        try:
            check_parameter_sizes(self, parameters)
            Settings(self._values(parameters))
        except ValueError as err:
            self.get_logger().warning(f'rejected parameter update: {brief(err)}')
            return SetParametersResult(successful=False, reason=brief(err, 1000))
        return SetParametersResult(successful=True)

    def _apply_parameters(self, parameters):
        if self._starting:
            return
        self.settings = Settings(self._values())
        self._projections = {}
        if any(p.name in _INTRINSICS for p in parameters):
            self._use_camera(self.settings.camera, 'parameters')
        if any(p.name in _STATIC_TF for p in parameters):
            self._publish_static_tf()

    def _publish_static_tf(self):
        """Send world_frame -> camera_frame on /tf_static (again only when it changed)."""
        values = self.settings.values
        x, y, z = (float(v) for v in values['camera_pose'][:3])
        qx, qy, qz, qw = core.quaternion_normalize(values['camera_pose'][3:]).tolist()
        transform = Transform(translation=Vector3(x=x, y=y, z=z),
                              rotation=Quaternion(x=qx, y=qy, z=qz, w=qw))
        self.static_tf.update([(values['world_frame'], values['camera_frame'], transform)],
                              enabled=self.get_parameter('publish_tf').value)

    def _on_camera_info(self, msg):
        """Use a valid camera_info (the checks of the parameters); drop others, counted."""
        self.health.count('camera_info_received')
        try:
            self._info_check.check(msg, *limit_values(self))
            camera = camera_from_camera_info(msg)
        except ValueError as err:
            self.health.count('camera_info_dropped', err)
            self.get_logger().warning(f'dropped camera_info: {brief(err)}',
                                      throttle_duration_sec=2.0)
            return
        self._use_camera(camera, 'camera_info')

    def _use_camera(self, camera, source):
        """Make camera (from ``source``) the current one; its projections are built anew."""
        self.camera = camera
        self.camera_source = source
        self._projections = {}

    def _diagnostic_status(self):
        """Return the node's status, with the camera_info publishers and those matched."""
        on_topic = self.count_publishers(self.camera_info_sub.topic_name)
        matched = self.camera_info_sub.get_publisher_count()
        unmatched = max(on_topic - matched, 0)
        if unmatched and self._unmatched:  # two checks in a row: not a discovery in progress
            self.get_logger().warning(
                f'{unmatched} publisher(s) on {self.camera_info_sub.topic_name} are not '
                'matched: they offer an incompatible QoS or type, and no messages are received '
                'from them', throttle_duration_sec=10.0)
        self._unmatched = unmatched
        return self.health.status('camera', 'ok', ('camera_source', self.camera_source),
                                  ('camera_info_publishers', on_topic),
                                  ('camera_info_matched', matched))

    # -- services -----------------------------------------------------------------------

    def _camera_for(self, request):
        """Return the request's camera_info override, else the current camera."""
        if not request.use_camera_info:
            return self.camera
        try:
            return camera_from_camera_info(request.camera_info)
        except InputError as err:  # its field is the CameraInfo field ('k', 'd', 'roi', ...)
            raise InputError('camera_info', f': {err}') from None

    def _pose_for(self, request):
        """Return the request's camera_pose override, else the camera_pose parameter's."""
        if not request.use_camera_pose:
            return self.settings.T_world_camera
        try:
            return matrix_from_pose_msg(request.camera_pose)
        except InputError as err:
            raise _pose_error(err) from None

    def _projection(self, request, camera, frame):
        """
        Return the core.PointProjection of a project_points request.

        The node's camera and pose give one projection per frame and mode, kept until
        either changes; a request's camera_info or camera_pose override gets its own.
        """
        key = (frame, request.rectified)
        world = frame == ProjectPoints.Request.WORLD
        override = request.use_camera_info or (world and request.use_camera_pose)
        projection = None if override else self._projections.get(key)
        if projection is None:
            extrinsics = None
            if world:
                extrinsics = core.extrinsics_from_camera_pose(self._pose_for(request)) \
                    if request.use_camera_pose else self.settings.T_camera_world
            projection = core.PointProjection(camera, extrinsics, request.rectified)
            if not override:
                self._projections[key] = projection
        return projection

    def _project(self, request, response):
        camera = self._camera_for(request)
        points, frame, source = self._request_points(request)
        projection = self._projection(request, camera, frame)
        # InputErrors name the request field 'points' (and the item) as the core does, or
        # 'cloud' and the cloud's point index.
        *result, missing = _project_measured(projection, points, source == 'points')
        fill_projection(response, *result)
        count = points.shape[0]
        visible, ahead = int(np.count_nonzero(result[3])), int(np.count_nonzero(result[2]))
        behind = count - missing - ahead
        if source != 'cloud':
            what = f'{count} point(s)'
            ignored = '; the cloud was ignored (points given)' if _cloud_size(
                request.cloud) else ''
        else:
            cloud = request.cloud
            what = (f'{count} cloud point(s) ({cloud.width} x {cloud.height}, frame_id '
                    f'{brief(repr(cloud.header.frame_id), 300)})')
            ignored = f', {missing} without a finite position (NaN answers)'
        response.message = (f'projected {what} from the {frame} frame; {visible} in the image, '
                            f'{behind} behind the camera{ignored}')

    def _request_points(self, request):
        """
        Return (points, frame, source) of a project_points request.

        ``points`` (an (N, 3) array) when it has any (``source`` 'points'), else the cloud
        when it has points (``source`` 'cloud', an (N, 3) array): its header's frame_id names
        the frame (the node's camera_frame or world_frame, empty means world) and at most
        max_items points are read.
        """
        cloud = request.cloud
        count = _cloud_size(cloud)
        if len(request.points) or not count:
            frame = _choice(request.points_frame, ProjectPoints.Request.WORLD,
                            (ProjectPoints.Request.WORLD, ProjectPoints.Request.CAMERA),
                            'points_frame')
            return vectors_from_msgs(request.points), frame, 'points'
        max_items = limit_values(self)[0]
        if count > max_items:
            raise InputError('cloud', f': {count} points ({cloud.width} x {cloud.height}) '
                                      f'exceed the limit of {max_items} items (parameter '
                                      'max_items raises it)')
        values = self.settings.values
        frames = {values['camera_frame']: ProjectPoints.Request.CAMERA,
                  values['world_frame']: ProjectPoints.Request.WORLD,
                  '': ProjectPoints.Request.WORLD}
        frame_id = cloud.header.frame_id
        if frame_id not in frames:
            raise InputError('cloud.header.frame_id', f': frame {brief(repr(frame_id), 300)} '
                             f'is neither camera_frame {values["camera_frame"]!r} (camera '
                             f'coordinates) nor world_frame {values["world_frame"]!r} (or '
                             'empty: world coordinates)')
        try:
            points = points_from_cloud(cloud)
        except InputError as err:  # its field is the PointCloud2 field
            raise err.renamed(f'cloud.{err.field}') from None
        return points, frames[frame_id], 'cloud'

    def _backprojection(self, request, camera, frame):
        """Return the core.PixelBackprojection of a request (kept as _projection keeps)."""
        key = ('backproject', frame, request.rectified)
        world = frame == BackprojectPixels.Request.WORLD
        override = request.use_camera_info or (world and request.use_camera_pose)
        backprojection = None if override else self._projections.get(key)
        if backprojection is None:
            backprojection = core.PixelBackprojection(
                camera, self._pose_for(request) if world else None, request.rectified)
            if not override:
                self._projections[key] = backprojection
        return backprojection

    def _backproject(self, request, response):
        camera = self._camera_for(request)
        count = len(request.u)
        if len(request.v) != count:
            raise InputError('u', f' has {count} values but v has {len(request.v)}')
        if len(request.depth) not in (0, count):
            raise InputError('depth', f' has {len(request.depth)} values for {count} pixels; '
                             'give none (unit rays) or one per pixel')
        depth_type = _choice(request.depth_type, BackprojectPixels.Request.DEPTH_Z,
                             (BackprojectPixels.Request.DEPTH_Z,
                              BackprojectPixels.Request.DEPTH_RANGE), 'depth_type')
        frame = _choice(request.output_frame, BackprojectPixels.Request.CAMERA,
                        (BackprojectPixels.Request.CAMERA, BackprojectPixels.Request.WORLD),
                        'output_frame')
        backprojection = self._backprojection(request, camera, frame)
        depth = np.asarray(request.depth, float) if len(request.depth) else None
        uv = np.column_stack([np.asarray(request.u, float), np.asarray(request.v, float)])
        try:
            points, converged = backprojection.backproject(uv, depth=depth,
                                                           depth_type=depth_type)
        except InputError as err:  # the core's uv is the request's u and v
            raise err.renamed('(u, v)') if err.field == 'uv' else err from None
        fill_backprojection(response, points, converged)
        kind = 'unit rays' if depth is None else 'points'
        note = '' if np.all(converged) else core.unconverged_message(converged)
        response.message = f'{count} {kind} in the {frame} frame' + (f'; {note}' if note else '')

    def _camera_model(self, request, response):
        camera = self._camera_for(request)
        pitches = (request.pixel_pitch_x, request.pixel_pitch_y)
        for name, pitch in zip(('pixel_pitch_x', 'pixel_pitch_y'), pitches):
            if not (math.isfinite(pitch) and 0.0 <= pitch <= core.MAX_PIXEL_PITCH):
                raise InputError(name, ': must be a finite pixel size in mm from 0 (unknown) '
                                 f'to {core.MAX_PIXEL_PITCH:g}, got {pitch}')
        response.k = row_major(camera.K)
        response.width, response.height = camera.width, camera.height
        response.fov_x, response.fov_y = (float(v) for v in core.field_of_view(camera))
        response.ifov_x, response.ifov_y = (float(v) for v in core.ifov(camera))
        response.ifov_x_approximate, response.ifov_y_approximate = (
            float(v) for v in core.ifov_approximate(camera))
        focal = (camera.fx, camera.fy)
        response.focal_length_mm_x, response.focal_length_mm_y = (
            float(core.focal_length_mm_from_pixels(f, pitch)) if pitch > 0 else 0.0
            for f, pitch in zip(focal, pitches))
        response.world_to_camera = row_major(self.settings.T_camera_world)
        response.distortion_model = camera.distortion_model
        response.d = row_major(camera.D)
        source = 'the request camera_info' if request.use_camera_info else self.camera_source
        values = self.settings.values
        response.message = (f'camera from {source}; world_frame {values["world_frame"]}, '
                            f'camera_frame {values["camera_frame"]}')


def _cloud_size(cloud):
    """Return the number of points of a PointCloud2 (width * height)."""
    return cloud.width * cloud.height


def _project_measured(projection, points, strict):
    """
    Return projection.project's (uv, depth, in_front, in_image) and the unmeasured count.

    With ``strict`` every point must be finite (the core names the bad ``points`` item).
    Otherwise (a cloud) points with a NaN or infinite coordinate, no measurement as depth
    sensors send, are answered NaN, not in front and not in the image, only the others are
    projected, and the core's errors about them name ``cloud`` and the cloud's point index.
    """
    rows = None
    if not strict:
        measured = np.isfinite(points).all(axis=1)
        if not measured.all():
            rows = np.flatnonzero(measured)
    try:
        result = projection.project(points if rows is None else points[rows])
    except InputError as err:
        if strict or err.field != 'points':
            raise
        index = err.index if rows is None else int(rows[err.index or 0])
        raise InputError('cloud', err.problem, index) from None
    if rows is None:
        return (*result, 0)
    count = points.shape[0]
    uv, depth = np.full((count, 2), np.nan), np.full(count, np.nan)
    in_front, in_image = np.zeros(count, dtype=bool), np.zeros(count, dtype=bool)
    uv[rows], depth[rows], in_front[rows], in_image[rows] = result
    return uv, depth, in_front, in_image, count - rows.size


def main(args=None):
    """Run the ``camera_projector`` node, on pose_tools' Fast DDS profile (see dds_profile)."""
    run_node(CameraProjector, args, use_bundled_profile(os.environ))


if __name__ == '__main__':
    main()
