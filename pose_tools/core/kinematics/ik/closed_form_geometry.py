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
The geometry of closed-form inverse kinematics, detected from a chain's joint axes.

At q = 0 a chain of revolute joints is a product of exponentials ``T(q) = e_1 ... e_n M``:
``M = T(0)`` and ``e_k`` the rotation by ``multiplier_k q_k`` about joint k's axis, the line
``(h_k, p_k)`` (unit direction, a point) in the base frame at q = 0. Six such lines have a
closed form (a :class:`Form`) when they are of UR-type (axes 2, 3, 4 parallel, axis 1 not,
axes 5 and 6 meeting) or have a spherical wrist (axes 4, 5, 6 meeting in one point) with a
solvable shoulder (axes 2 and 3 parallel, or axes 1-2 or 2-3 meeting).

A chain has a :class:`ClosedForm` when its six joints form one, read from the base or from
the tip (``T^-1 = e'_6 ... e'_1 M^-1``, the reversed lines ``(R_M^T h, M^-1 p)`` turning by
``-theta``: a spherical shoulder is a spherical wrist seen from the tip), or, for seven
joints, when the six without the last, the first or a middle one do (a middle one at 0): that
joint is then searched over (``locked``), each of its values a six-joint problem.
"""

import math
import typing
import weakref

import numpy as np

from . import subproblems as sp
from ..chain import Chain
from ..dh import DHChain
from ...rotations import matrix_from_axis_angle

__all__ = ['ClosedForm', 'closed_form_of', 'Form', 'form_of', 'motion', 'moved_lines',
           'reversed_lines']

#: Axes closer to parallel (sine of their angle) or nearer each other (m) count as such:
#: URDF angles written with 5 digits (1.5708) make axes that meet miss each other by ~1e-6 m;
#: the branches of such a near form are polished to the chain's exact pose (``closed_form``).
GEOMETRY_TOLERANCE = 1e-5
SPHERICAL_WRIST = 'spherical wrist'
UR_TYPE = 'UR-type'


class Form(typing.NamedTuple):
    """
    Six lines whose geometry has a closed form, and ``M^-1`` of their product.

    ``kind`` is ``UR_TYPE`` or ``SPHERICAL_WRIST``; ``shoulder`` (spherical wrist) is
    ``'parallel 2 3'``, ``'meet 1 2'`` or ``'meet 2 3'``; ``h`` and ``p`` the axes and a point
    on each; ``centre`` W (spherical wrist: axes 4-6) or X (UR-type: axes 5 and 6);
    ``shoulder_point`` where axes 1 and 2 or 2 and 3 meet (else p_2). ``signs``: the form's
    axes 3 and 4 of UR-type point along axis 2 (``h`` holds them so), a joint whose axis
    points the other way turning by minus its angle (sign -1).
    """

    kind: str
    shoulder: str
    h: tuple
    p: tuple
    centre: tuple
    shoulder_point: tuple
    inverse_home: np.ndarray
    signs: tuple = (1.0,) * 6


class ClosedForm(typing.NamedTuple):
    """
    A chain's closed form: its six-joint :class:`Form` and how the chain maps onto it.

    The chain's product of exponentials is read from the base, or from the tip
    (``from_tip``: ``T^-1``, the joints tip first, each turning by minus its angle). A seven-
    joint chain's joint ``locked`` (-1: none) is searched over within ``lock_range`` (the
    range of its angle: its limits, one turn where it has none); it is the product's factor
    ``lock_at`` (0: before the form's six joints, 6: after them, else between them, as a
    KUKA iiwa's joint 3), turning about ``lock_line``. ``form`` is the form with that joint
    at 0; ``lines`` and ``home`` the product's seven lines and M (a middle joint moves the
    lines after it: each of its values has a form of its own); ``multipliers`` per joint.
    """

    kind: str
    from_tip: bool
    locked: int
    form: Form
    multipliers: tuple
    lock_at: int = -1
    lock_line: tuple = None
    lock_range: tuple = (-math.pi, math.pi)
    lines: tuple = ()
    home: np.ndarray = None

    @property
    def lock_first(self):
        """Tell whether the searched joint is the product's first factor."""
        return self.lock_at == 0

    @property
    def label(self):
        """Return the solver's name: ``'closed form (UR-type)'``, ..."""
        extra = ', from the tip' if self.from_tip else ''
        if self.locked >= 0:
            extra += f', joint {self.locked + 1} searched'
        return f'closed form ({self.kind}{extra})'


def _lines_at_zero(chain):
    """Return (chain, lines, multipliers, M) of a 6- or 7-joint revolute chain, or None."""
    if isinstance(chain, DHChain):
        chain = chain.chain
    if not isinstance(chain, Chain) or chain.n_joints not in (6, 7):
        return None
    moving = [joint for joint in chain.joints if joint.kind != 'fixed']
    if [joint.variable for joint in moving] != list(range(chain.n_joints)) or any(
            joint.kind != 'revolute' or abs(joint.multiplier) != 1.0 for joint in moving):
        return None  # (a multiplier of +-1 keeps a whole turn of q a whole turn)
    frame, lines = np.array(chain.base_transform), []
    for joint in chain.joints:
        frame = frame @ joint.origin
        if joint.kind == 'fixed':
            continue
        axis = np.asarray(joint.axis, dtype=np.float64)
        lines.append((tuple((frame[:3, :3] @ axis).tolist()), tuple(frame[:3, 3].tolist())))
        turn = np.eye(4)
        turn[:3, :3] = matrix_from_axis_angle(axis, joint.offset)
        frame = frame @ turn
    multipliers = tuple(float(joint.multiplier) for joint in moving)
    return chain, tuple(lines), multipliers, chain.forward_kinematics(np.zeros(chain.n_joints))


def _parallel(a, b):
    return sp.norm(sp.cross(a, b)) <= GEOMETRY_TOLERANCE


def _meeting_point(line1, line2):
    """Return where two non-parallel lines (h, p) meet, or None when they miss each other."""
    (h1, p1), (h2, p2) = line1, line2
    n = sp.cross(h1, h2)
    nn = sp.dot(n, n)
    if nn <= GEOMETRY_TOLERANCE ** 2:
        return None
    d = sp.sub(p2, p1)
    if abs(sp.dot(d, n)) / math.sqrt(nn) > GEOMETRY_TOLERANCE:
        return None
    t = sp.dot(sp.cross(d, h2), n) / nn
    return tuple(p1[i] + t * h1[i] for i in range(3))


def _wrist_centre(lines):
    """Return the point where lines 4, 5, 6 meet (no two parallel), or None."""
    a, b = _meeting_point(lines[3], lines[4]), _meeting_point(lines[4], lines[5])
    if a is None or b is None or sp.norm(sp.sub(a, b)) > GEOMETRY_TOLERANCE:
        return None
    return a


def _shoulder(lines):
    """Return (name, point) of the first three axes' solvable geometry, or None."""
    (h1, _), (h2, p2), (h3, _) = lines[:3]
    if _parallel(h2, h3) and not _parallel(h1, h2):
        return 'parallel 2 3', p2
    for name, first, second in (('meet 1 2', 0, 1), ('meet 2 3', 1, 2)):
        point = _meeting_point(lines[first], lines[second])
        if point is not None:
            return name, point
    return None


def form_of(lines, home):
    """Return the :class:`Form` of six lines (h, p) with product home M, or None."""
    h, p = tuple(h for h, _ in lines), tuple(p for _, p in lines)
    inverse_home = np.linalg.inv(home)
    centre, shoulder = _wrist_centre(lines), _shoulder(lines)
    if centre is not None and shoulder is not None:
        return Form(SPHERICAL_WRIST, shoulder[0], h, p, centre, shoulder[1], inverse_home)
    x = _meeting_point(lines[4], lines[5])
    if (_parallel(h[1], h[2]) and _parallel(h[1], h[3]) and not _parallel(h[0], h[1])
            and x is not None and not _parallel(h[4], h[1])):
        signs = tuple(1.0 if k not in (2, 3) or sp.dot(h[k], h[1]) > 0.0 else -1.0
                      for k in range(6))
        aligned = tuple(h[1] if k in (2, 3) else h[k] for k in range(6))
        return Form(UR_TYPE, '', aligned, p, x, p[1], inverse_home, signs)
    return None


def moved_lines(lines, motion_matrix):
    """Return the lines (h, p) moved by a rigid motion (4, 4): ``(R h, R p + t)``."""
    R, t = motion_matrix[:3, :3], motion_matrix[:3, 3]
    return tuple((tuple((R @ h).tolist()), tuple((R @ p + t).tolist())) for h, p in lines)


def reversed_lines(lines, home):
    """Return the lines of ``T^-1`` read from the tip: ``(R_M^T h, M^-1 p)``, tip first."""
    return moved_lines(tuple(reversed(lines)), np.linalg.inv(home))


def motion(line, angle):
    """Return the (4, 4) rotation by angle [rad] about the line (h, p) (h a unit vector)."""
    h, p = line
    units = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    columns = [sp.rotate(h, angle, axis) for axis in units]
    moved = sp.rotate(h, angle, p)
    return np.array([[columns[0][i], columns[1][i], columns[2][i], p[i] - moved[i]]
                     for i in range(3)] + [[0.0, 0.0, 0.0, 1.0]])


def _compute_closed_form(chain):
    found = _lines_at_zero(chain)
    if found is None:
        return None
    chain, lines, multipliers, home = found
    n = len(lines)
    for reverse in (False, True):
        poe = reversed_lines(lines, home) if reverse else lines  # in the product's order
        poe_home = np.linalg.inv(home) if reverse else home
        if n == 6:
            form = form_of(poe, poe_home)
            if form is not None:
                return ClosedForm(form.kind, reverse, -1, form, multipliers)
            continue
        for at in (6, 0, 1, 2, 3, 4, 5):  # the searched joint: last, first, then between
            form = form_of(poe[:at] + poe[at + 1:], poe_home)
            if form is None:
                continue
            locked = 6 - at if reverse else at
            return ClosedForm(form.kind, reverse, locked, form, multipliers, at, poe[at],
                              _range(chain, locked, multipliers[locked]), poe, poe_home)
    return None


def _range(chain, joint, multiplier):
    """Return the range of the joint's angle searched: its limits, one turn without them."""
    low, high = sorted((multiplier * float(chain.lower_limits[joint]),
                        multiplier * float(chain.upper_limits[joint])))
    if math.isfinite(low) and math.isfinite(high):
        return (low, high)
    if math.isfinite(low):
        return (low, low + 2.0 * math.pi)
    if math.isfinite(high):
        return (high - 2.0 * math.pi, high)
    return (-math.pi, math.pi)


_CACHE = weakref.WeakKeyDictionary()


def closed_form_of(chain):
    """
    Return the chain's :class:`ClosedForm`, or None when its geometry has none here.

    Six revolute joints (no mimic joints) of UR-type geometry or with a spherical wrist,
    from the base or from the tip; or seven whose six without the last, the first or a
    middle joint are (the module docstring). Computed once per chain.
    """
    try:
        return _CACHE[chain]
    except (KeyError, TypeError):
        pass
    closed = _compute_closed_form(chain)
    try:
        _CACHE[chain] = closed
    except TypeError:
        pass
    return closed
