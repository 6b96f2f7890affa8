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
The Paden-Kahan subproblems of closed-form inverse kinematics, on 3-vectors of floats.

``rot(k, theta)`` is the rotation by theta [rad] about the unit axis k (right hand). Every
vector is a tuple of three Python floats and every axis a unit vector. Each subproblem
returns its solutions as a tuple (empty when there is none) and whether it is degenerate:
then every angle solves it, and the solution is the caller's pick ``free`` (the seed's).

``angle_to`` (subproblem 1)
    theta with ``rot(k, theta) p = q`` (least squares: the components across k).
``angles_to_plane`` (subproblem 4)
    theta with ``h . rot(k, theta) p = d``: 0, 1 or 2 solutions.
``angles_to_distance`` (subproblem 3)
    theta with ``|rot(k, theta) p - q| = d``: subproblem 4 of ``q``.
``angle_pairs`` (subproblem 2)
    (theta1, theta2) with ``rot(k1, theta1) p1 = rot(k2, theta2) p2``: 0, 1 or 2 pairs.

References: B. Paden, "Kinematics and control of robot manipulators", PhD thesis, UC Berkeley
(1985); A. J. Elias, J. T. Wen, "IK-Geo: unified robot inverse kinematics using subproblem
decomposition", Mechanism and Machine Theory 209 (2025), whose subproblems 2-4 are posed as
here.
"""

import math

__all__ = ['angle_pairs', 'angle_to', 'angles_to_distance', 'angles_to_plane', 'rotate']

#: Below this (relative to the lengths) an amplitude counts as zero: a degenerate subproblem,
#: every angle solving it; the angle then picked moves the point by at most this much.
DEGENERATE = 1e-13
#: A cosine beyond +-1 by at most this (rounding at a boundary) counts as +-1, as does any
#: cosine of an amplitude below NEAR_DEGENERATE (where rounding moves the cosine most).
BOUNDARY = 1e-9
NEAR_DEGENERATE = 1e-9


def dot(a, b):
    """Return a . b."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    """Return a x b."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def sub(a, b):
    """Return a - b."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def add(a, b):
    """Return a + b."""
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def norm(a):
    """Return |a|."""
    return math.hypot(a[0], a[1], a[2])


def rotate(k, theta, p):
    """Return rot(k, theta) p (Rodrigues' formula)."""
    c, s = math.cos(theta), math.sin(theta)
    (a, b, e), along = cross(k, p), dot(k, p) * (1.0 - c)
    return (p[0] * c + a * s + k[0] * along, p[1] * c + b * s + k[1] * along,
            p[2] * c + e * s + k[2] * along)


def angle_to(k, p, q, free=0.0):
    """
    Return ((theta,), degenerate): rot(k, theta) p nearest q (subproblem 1).

    Degenerate when p or q lies on the axis (within DEGENERATE of its length): ((free,), True).
    """
    kp, kq = cross(k, p), cross(k, q)
    if norm(kp) <= DEGENERATE * norm(p) or norm(kq) <= DEGENERATE * norm(q):
        return (free,), True
    # k . (p x q) = (k x p) . q and p . q - (k . p)(k . q) = (k x p) . (k x q), k a unit vector.
    return (math.atan2(dot(kp, q), dot(kp, kq)),), False


def angles_to_plane(h, k, p, d, free=0.0):
    """
    Return (thetas, degenerate): the thetas with ``h . rot(k, theta) p = d`` (subproblem 4).

    ``h . rot(k, theta) p = A cos(theta) + B sin(theta) + C``; no solution when |d - C| > the
    amplitude hypot(A, B) (beyond rounding), one at the boundary, else two. Degenerate when
    the left side does not depend on theta and equals d: every theta.
    """
    along = dot(h, k) * dot(k, p)
    a = dot(h, p) - along
    b = dot(h, cross(k, p))
    rest = d - along
    amplitude = math.hypot(a, b)
    scale = max(1.0, norm(h) * norm(p))
    if amplitude <= DEGENERATE * scale:
        return ((free,), True) if abs(rest) <= DEGENERATE * scale else ((), False)
    cosine = rest / amplitude
    if abs(cosine) > 1.0 + BOUNDARY and amplitude > NEAR_DEGENERATE * scale:
        return (), False
    phase = math.atan2(b, a)
    offset = math.acos(max(-1.0, min(1.0, cosine)))
    if offset == 0.0:
        return (phase,), False
    return (phase + offset, phase - offset), False


def angles_to_distance(k, p, q, d, free=0.0):
    """Return (thetas, degenerate): the thetas of ``|rot(k, theta) p - q| = d`` (subproblem 3)."""
    return angles_to_plane(q, k, p, 0.5 * (dot(p, p) + dot(q, q) - d * d), free)


def angle_pairs(k1, p1, k2, p2, free=0.0):
    """
    Return (pairs, degenerate): (theta1, theta2) with ``rot(k1, theta1) p1 = rot(k2, theta2) p2``.

    theta1 solves ``k2 . rot(k1, theta1) p1 = k2 . p2`` (subproblem 4), theta2 then
    ``rot(k2, theta2) p2 = rot(k1, theta1) p1`` (subproblem 1). Degenerate when every theta1
    solves the first (p1 along k1): the one pair is then of theta1 = free.
    """
    thetas, degenerate = angles_to_plane(k2, k1, p1, dot(k2, p2), free)
    pairs = tuple((theta1, angle_to(k2, p2, rotate(k1, theta1, p1))[0][0]) for theta1 in thetas)
    return pairs, degenerate
