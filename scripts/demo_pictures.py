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
The pictures of ``make demo``: what the camera sees of the arm, and the arm in 3-D.

Drawn with matplotlib's Agg backend (no display) from plain numbers that scripts/demo.py got
from the nodes' services, so the pose_tools package never depends on matplotlib.

- ``camera_view.png`` is the camera image itself: one PNG pixel per camera pixel, image
  coordinates (u right, v down, pixel centres at integers, the border from -0.5 to
  ``width - 0.5``). ``camera_view.json`` beside it holds every point with its
  ``project_points`` answer and the pixel coordinates actually drawn (read back from the plot).
- ``arm.png``: the arm's link frames (x red, y green, z blue) at a few configurations, the
  chain, the end-effector path and the camera frustum, in the world frame, equal aspect.

Frames and conventions: docs/CONVENTIONS.md (points in ``world_frame`` of the camera, which is
the arm's ``base_frame`` in the demo; metres; quaternions ``(x, y, z, w)``).
"""

import dataclasses
import json
import math
import os

import matplotlib
matplotlib.use('Agg')
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402, I100
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402
import numpy as np  # noqa: E402
from pose_tools import core  # noqa: E402

#: Dots per inch of the saved figures: camera_view.png is (width, height) pixels exactly.
DPI = 100
#: How far inside the border (pixels) a point outside the image is marked.
BORDER_INSET = 8.0
#: Length of the drawn frame axes in arm.png (m).
AXIS_LENGTH = 0.08
OUTSIDE_COLOUR = 'red'


@dataclasses.dataclass
class Point:
    """A point in the world frame (m) with its ``project_points`` answer (pixels, m)."""

    label: str
    xyz: tuple
    u: float
    v: float
    depth: float
    in_front: bool
    in_image: bool
    q: tuple = None  # the joint configuration of a path point


@dataclasses.dataclass
class Configuration:
    """A joint configuration (rad or m), its link frames (4x4, world) and their origins."""

    q: tuple
    frames: list
    points: list


@dataclasses.dataclass
class Camera:
    """The ``get_camera_model`` answer: ``k`` (3x3), size (pixels), ``world_to_camera`` (4x4)."""

    k: np.ndarray
    width: int
    height: int
    world_to_camera: np.ndarray


def clip_to_border(camera, u, v):
    """
    Return where a pixel outside the image is marked: on the ray from the principal point.

    The mark lies ``BORDER_INSET`` pixels inside the border rectangle (-0.5 ... size - 0.5).
    """
    cx, cy = camera.k[0, 2], camera.k[1, 2]
    low = -0.5 + BORDER_INSET
    high = (camera.width - 0.5 - BORDER_INSET, camera.height - 0.5 - BORDER_INSET)
    scale = 1.0
    for delta, centre, top in ((u - cx, cx, high[0]), (v - cy, cy, high[1])):
        if delta > 0:
            scale = min(scale, (top - centre) / delta)
        elif delta < 0:
            scale = min(scale, (low - centre) / delta)
    return (float(np.clip(cx + scale * (u - cx), low, high[0])),
            float(np.clip(cy + scale * (v - cy), low, high[1])))


def _record(point, drawn, mark):
    """Return the JSON entry of a point: its answer, what was drawn and how."""
    def number(value):
        return None if math.isnan(value) else value
    record = {'label': point.label, 'xyz': list(point.xyz), 'u': number(point.u),
              'v': number(point.v), 'depth': point.depth, 'in_front': point.in_front,
              'in_image': point.in_image, 'drawn': drawn, 'mark': mark}
    if point.q is not None:
        record['q'] = list(point.q)
    return record


class _CameraView:
    """Draws point groups into the pixel axes and records what each artist holds."""

    def __init__(self, camera):
        self.camera = camera
        self.figure = Figure(figsize=(camera.width / DPI, camera.height / DPI), dpi=DPI)
        FigureCanvasAgg(self.figure)
        self.ax = self.figure.add_axes((0.0, 0.0, 1.0, 1.0))
        self.ax.set_xlim(-0.5, camera.width - 0.5)
        self.ax.set_ylim(camera.height - 0.5, -0.5)
        self.ax.set_facecolor('#f2f2ee')
        self.behind = []

    def frame(self):
        """Draw the border, a pixel grid with inner labels and the principal point."""
        ax, camera = self.ax, self.camera
        ax.add_patch(Rectangle((-0.5, -0.5), camera.width, camera.height, fill=False,
                               linewidth=3, edgecolor='black', label='image border'))
        ax.set_xticks(np.arange(0, camera.width, 80))
        ax.set_yticks(np.arange(0, camera.height, 80))
        ax.tick_params(length=0, labelbottom=False, labelleft=False)
        ax.grid(color='0.85', linewidth=0.5)
        for u in ax.get_xticks()[1:]:
            ax.text(u + 3, 14, f'{u:.0f}', fontsize=6, color='0.4')
        for v in ax.get_yticks()[1:]:
            ax.text(6, v - 3, f'{v:.0f}', fontsize=6, color='0.4')
        ax.text(camera.width - 8, camera.height - 10, 'u, v [px]: (0, 0) is the centre of the '
                'top-left pixel', fontsize=6, color='0.4', ha='right')
        (marker,) = ax.plot([camera.k[0, 2]], [camera.k[1, 2]], marker='+', markersize=14,
                            color='black', linestyle='none', label='principal point')
        return marker.get_xydata()[0].tolist()

    def group(self, points, colour, label, line_style, marker, size):
        """Draw the points as a line (broken behind the camera) plus markers; return records."""
        front = [(p.u, p.v) if p.in_front else (math.nan, math.nan) for p in points]
        if line_style:
            self.ax.plot(*zip(*front), linestyle=line_style, color=colour, linewidth=1.2,
                         zorder=1.2)
        inside = [p for p in points if p.in_image]
        outside = [p for p in points if p.in_front and not p.in_image]
        (drawn_in,) = self.ax.plot([p.u for p in inside], [p.v for p in inside],
                                   linestyle='none', marker=marker, markersize=size,
                                   color=colour, label=label)
        marks = [clip_to_border(self.camera, p.u, p.v) for p in outside]
        (drawn_out,) = self.ax.plot([m[0] for m in marks], [m[1] for m in marks],
                                    linestyle='none', marker='x', markersize=7,
                                    markeredgewidth=2, color=OUTSIDE_COLOUR)
        for p, mark in zip(outside, marks):
            self.ax.annotate('', xy=self._towards(p, mark), xytext=mark,
                             arrowprops={'arrowstyle': '->', 'color': OUTSIDE_COLOUR})
        drawn = {id(p): xy for p, xy in zip(inside, drawn_in.get_xydata().tolist())}
        drawn.update({id(p): xy for p, xy in zip(outside, drawn_out.get_xydata().tolist())})
        self.behind.extend(p.label for p in points if not p.in_front)
        return [_record(p, drawn.get(id(p)),
                        'point' if p.in_image else 'border' if p.in_front else 'behind')
                for p in points]

    def _towards(self, point, mark):
        """Return the arrow tip: from the mark towards the point, up to the border."""
        du, dv = point.u - mark[0], point.v - mark[1]
        norm = math.hypot(du, dv)
        step = min(BORDER_INSET - 1.0, norm) / norm if norm > 0 else 0.0
        return mark[0] + step * du, mark[1] + step * dv

    def legend_note(self, n_outside):
        """Add the legend: outside marks, and behind-camera points listed in a note."""
        if n_outside:
            self.ax.plot([], [], linestyle='none', marker='x', markeredgewidth=2,
                         color=OUTSIDE_COLOUR, label='outside the image (marked at the border)')
        note = ''
        if self.behind:
            shown = ', '.join(self.behind[:6]) + (', ...' if len(self.behind) > 6 else '')
            note = f'behind the camera, not drawn ({len(self.behind)}): {shown}'
            self.ax.plot([], [], linestyle='none', label=note)
        legend = self.ax.legend(loc='lower left', fontsize=6, framealpha=0.85,
                                bbox_to_anchor=(0.01, 0.03))
        legend.set_zorder(1.5)  # over the lines, under the points: every point stays visible
        return note


def draw_camera_view(png_path, camera, configurations, path):
    """
    Draw camera_view.png and write camera_view.json beside it; return the JSON's path.

    ``configurations`` are :class:`Configuration` objects (their ``points``, the base origin,
    then every link origin and the end effector, are drawn as markers joined by the chain);
    ``path`` is the list of :class:`Point` of the end-effector path of the sweep.
    """
    view = _CameraView(camera)
    principal_point = view.frame()
    colours = matplotlib.colormaps['viridis'](np.linspace(0.0, 0.85, len(configurations)))
    records = []
    for configuration, colour in zip(configurations, colours):
        q = ', '.join(f'{value:.2f}' for value in configuration.q)
        records.append({'q': list(configuration.q), 'points': view.group(
            configuration.points, colour, f'links at q = ({q})', '-', 'o', 5)})
    path_records = view.group(path, 'tab:orange', 'end-effector path', '--', '.', 3)
    n_outside = sum(r['mark'] == 'border' for c in records for r in c['points'])
    n_outside += sum(r['mark'] == 'border' for r in path_records)
    note = view.legend_note(n_outside)
    view.figure.savefig(png_path, dpi=DPI)
    json_path = os.path.splitext(png_path)[0] + '.json'
    with open(json_path, 'w') as stream:
        json.dump({'width': camera.width, 'height': camera.height,
                   'principal_point': principal_point, 'configurations': records,
                   'path': path_records, 'behind_note': note}, stream, indent=1,
                  allow_nan=False)
    return json_path


def frustum_corners(camera, depth):
    """Return the camera centre and the image corners at ``depth`` (m), in the world frame."""
    width, height = camera.width - 0.5, camera.height - 0.5
    pixels = np.array([[-0.5, -0.5, 1.0], [width, -0.5, 1.0], [width, height, 1.0],
                       [-0.5, height, 1.0]])
    rays = np.linalg.solve(camera.k, pixels.T).T  # z = 1: pinhole edges, distortion ignored
    T_world_camera = core.invert_transform(camera.world_to_camera)
    return T_world_camera[:3, 3], core.apply_transform(T_world_camera, depth * rays)


def _draw_axes(ax, T, length):
    """Draw the x, y, z axes of the frame T (4x4) in red, green, blue."""
    for column, colour in enumerate(('red', 'green', 'blue')):
        tip = T[:3, 3] + length * T[:3, column]
        ax.plot(*zip(T[:3, 3], tip), color=colour, linewidth=1.5)


def draw_arm(png_path, camera, configurations, path, shown=3):
    """
    Draw arm.png: ``shown`` evenly spaced configurations, the path and the camera frustum.

    The frustum reaches the farthest point in front of the camera (at least 0.3 m).
    """
    figure = Figure(figsize=(8.0, 6.0), dpi=DPI)
    FigureCanvasAgg(figure)
    ax = figure.add_subplot(projection='3d')
    picks = sorted({int(round(i)) for i in np.linspace(0, len(configurations) - 1, shown)})
    colours = matplotlib.colormaps['viridis'](np.linspace(0.0, 0.85, len(configurations)))
    for index in picks:
        configuration = configurations[index]
        chain = np.array([p.xyz for p in configuration.points])
        q = ', '.join(f'{value:.2f}' for value in configuration.q)
        ax.plot(*chain.T, color=colours[index], linewidth=2.5, marker='o', markersize=3,
                label=f'chain at q = ({q})')
        for T in configuration.frames:
            _draw_axes(ax, T, AXIS_LENGTH)
    ax.plot(*np.array([p.xyz for p in path]).T, linestyle='--', color='tab:orange',
            linewidth=2, label='end-effector path')
    depths = [p.depth for c in configurations for p in c.points + path if p.in_front]
    centre, corners = frustum_corners(camera, max(depths + [0.3]))
    for corner, following in zip(corners, np.roll(corners, -1, axis=0)):
        ax.plot(*zip(centre, corner), color='0.3', linewidth=0.8)
        ax.plot(*zip(corner, following), color='0.3', linewidth=0.8)
    ax.plot([], [], color='0.3', label='camera frustum (image border)')
    _draw_axes(ax, core.invert_transform(camera.world_to_camera), 2 * AXIS_LENGTH)
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.set_zlabel('z [m]')
    ax.set_aspect('equal')
    ax.set_title('Link frames (x red, y green, z blue) and the camera, world frame', fontsize=9)
    ax.legend(loc='upper left', fontsize=7)
    figure.savefig(png_path, dpi=DPI)
    return png_path
