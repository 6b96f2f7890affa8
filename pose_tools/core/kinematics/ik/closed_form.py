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
Closed-form inverse kinematics of 6R chains whose geometry has one, detected from the chain.

Model
-----
At q = 0 the chain is a product of exponentials: ``T(q) = e_1 ... e_6 M``, ``M = T(0)`` and
``e_k`` the rotation by ``multiplier_k q_k`` about joint k's axis (direction ``h_k`` through
the point ``p_k``, in the base frame at q = 0). With ``G = T_target M^-1`` the target is
``e_1 ... e_6 = G``. Two geometries are solved (A. J. Elias, J. T. Wen, "IK-Geo", 2025; the
subproblems of ``subproblems``), each with every branch, up to 8:

``spherical wrist``
    Axes 4, 5, 6 meet in one point W, which ``e_4 e_5 e_6`` leaves in place: the first three
    joints put W at ``G W``, when axes 2 and 3 are parallel (subproblem 4 for joint 1, 3 for
    joint 3, 1 for joint 2), or axes 1 and 2 meet (3 for joint 3, 2 for joints 1 and 2), or
    axes 2 and 3 meet (3 for joint 1, 2 for joints 2 and 3). The wrist's rotation then gives
    joints 4 and 5 (subproblem 2) and 6 (subproblem 1).
``UR-type``
    Axes 2, 3, 4 are parallel (direction h), axis 1 is not, and axes 5 and 6 meet in a point
    X (UR3/5/10 and their e-series, and any chain of that geometry): the component along h of
    ``e_1^-1 G X`` is that of X (subproblem 4 for joint 1), the h component of the rotated
    axis 6 gives joint 5 (subproblem 4), then joint 6 and the sum of joints 2-4 (subproblem
    1), the planar arm joint 3 (subproblem 3) and joint 2 (subproblem 1).

Each branch is moved by whole turns towards the seed inside the limits (a branch that no turn
puts inside them is dropped), verified by forward kinematics and kept once. Where the target
is singular (a subproblem degenerate: every angle of a joint solves it) the joint takes its
seed value and ``singular`` says which; the answer is the solutions that exist, never NaN.
"""

import math
import time
import typing

import numpy as np

from . import subproblems as sp
from .closed_form_geometry import (closed_form_of, form_of, motion, moved_lines,
                                   SPHERICAL_WRIST)
from .problem import limits_of, SOLUTION_TOLERANCE
from .steps import twist_error
from ..evaluation import jacobian_columns, pose_and_axes

__all__ = ['ClosedFormSolutions', 'closed_form_solutions']

#: A branch whose forward kinematics misses the target by more (m, rad) is no solution.
VERIFY_TOLERANCE = 1e-9
_TURN = 2.0 * math.pi
#: Angles tried around the circle for a joint that a singular target leaves free.
FREE_STEPS = 64
_ON_LIMIT = 1e-12   # an angle this near a limit after whole turns is put onto it

#: Errors (m, rad) above this are polished by at most POLISH_STEPS Gauss-Newton steps (the
#: branches of a chain whose axes meet or are parallel within GEOMETRY_TOLERANCE only).
EXACT = 1e-13
POLISH_STEPS = 3

#: Values of a searched joint tried (evenly over its range, nearest the seed's first).
LOCK_STEPS = 128


class ClosedFormSolutions(typing.NamedTuple):
    """
    The distinct solutions of a target, nearest the seed first (empty: none in the limits).

    ``q`` is (K, 6) [rad]; ``position_error`` [m] and ``orientation_error`` [rad] are (K,),
    from forward kinematics; ``kind`` names the closed form; ``singular`` is '' or says which
    joints of a singular target took their seed value.
    """

    q: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray
    kind: str
    singular: str


# --------------------------------------------------------------------------- branches

def _apply(matrix, v):
    (a, b, c), (d, e, f), (g, h, i) = matrix
    return (a * v[0] + b * v[1] + c * v[2], d * v[0] + e * v[1] + f * v[2],
            g * v[0] + h * v[1] + i * v[2])


def _apply_transposed(matrix, v):
    (a, b, c), (d, e, f), (g, h, i) = matrix
    return (a * v[0] + d * v[1] + g * v[2], b * v[0] + e * v[1] + h * v[2],
            c * v[0] + f * v[1] + i * v[2])


def _about(h, p, theta, x):
    """Return e(theta) x: the point x turned by theta about the axis (h through p)."""
    return sp.add(p, sp.rotate(h, theta, sp.sub(x, p)))


def _perpendicular(h):
    """Return a unit vector perpendicular to the unit vector h."""
    other = (1.0, 0.0, 0.0) if abs(h[0]) < 0.9 else (0.0, 1.0, 0.0)
    v = sp.cross(h, other)
    n = sp.norm(v)
    return (v[0] / n, v[1] / n, v[2] / n)


def _spherical_arm(closed, rotation, move, free, singular):
    """Yield (theta1, theta2, theta3) that put the wrist centre W at move(W)."""
    h, p, w, c = closed.h, closed.p, closed.centre, closed.shoulder_point
    target = move(w)
    if closed.shoulder == 'parallel 2 3':
        phis, bad = sp.angles_to_plane(h[1], h[0], sp.sub(target, p[0]),
                                       sp.dot(h[1], sp.sub(w, p[0])), -free[0])
        singular.update({1} if bad else ())
        for phi in phis:
            w1 = _about(h[0], p[0], phi, target)
            thetas3, bad = sp.angles_to_distance(h[2], sp.sub(w, p[2]), sp.sub(p[1], p[2]),
                                                 sp.norm(sp.sub(w1, p[1])), free[2])
            singular.update({3} if bad else ())
            for theta3 in thetas3:
                v = _about(h[2], p[2], theta3, w)
                (theta2,), bad = sp.angle_to(h[1], sp.sub(v, p[1]), sp.sub(w1, p[1]), free[1])
                yield -phi, theta2, theta3
    elif closed.shoulder == 'meet 1 2':
        thetas3, bad = sp.angles_to_distance(h[2], sp.sub(w, p[2]), sp.sub(c, p[2]),
                                             sp.norm(sp.sub(target, c)), free[2])
        singular.update({3} if bad else ())
        for theta3 in thetas3:
            v = _about(h[2], p[2], theta3, w)
            pairs, bad = sp.angle_pairs(h[0], sp.sub(target, c), h[1], sp.sub(v, c), -free[0])
            singular.update({1} if bad else ())
            for phi, theta2 in pairs:
                yield -phi, theta2, theta3
    else:  # 'meet 2 3'
        phis, bad = sp.angles_to_distance(h[0], sp.sub(target, p[0]), sp.sub(c, p[0]),
                                          sp.norm(sp.sub(w, c)), -free[0])
        singular.update({1} if bad else ())
        for phi in phis:
            w1 = _about(h[0], p[0], phi, target)
            pairs, bad = sp.angle_pairs(h[1], sp.sub(w1, c), h[2], sp.sub(w, c), -free[1])
            singular.update({2} if bad else ())
            for phi2, theta3 in pairs:
                yield -phi, -phi2, theta3


def _wrist(closed, rotation, arm, v):
    """Return ``R_w v = (R_1 R_2 R_3)^T R_G v`` for the arm angles (theta1, theta2, theta3)."""
    v = _apply(rotation, v)
    for k, theta in enumerate(arm):
        v = sp.rotate(closed.h[k], -theta, v)
    return v


def _spherical(closed, rotation, move, free, singular, fits):
    """Yield the joint angles (6,) of every branch of a spherical-wrist chain."""
    h = closed.h
    u = _perpendicular(h[5])
    for arm in _spherical_arm(closed, rotation, move, free, singular):
        if not (fits(0, arm[0]) and fits(1, arm[1]) and fits(2, arm[2])):
            continue  # no wrist makes it a solution
        pairs, bad = sp.angle_pairs(h[3], _wrist(closed, rotation, arm, h[5]), h[4], h[5],
                                    -free[3])
        singular.update({4, 6} if bad else ())
        turned = _wrist(closed, rotation, arm, u)
        for phi4, theta5 in pairs:
            rest = sp.rotate(h[4], -theta5, sp.rotate(h[3], phi4, turned))
            (theta6,), _ = sp.angle_to(h[5], u, rest)
            yield arm + (-phi4, theta5, theta6)


def _first_that_solves(angles, bad, solve):
    """
    Return the branches ``solve(angle)`` of the first angle that gives any.

    A joint that a singular target leaves free (``bad``) may still be bound by a later
    subproblem: its seed value first, then angles around the circle (``FREE_STEPS``), until
    one gives branches. A determined joint's angles each give theirs.
    """
    if not bad:
        return [branch for angle in angles for branch in solve(angle)]
    start = angles[0]
    for k in range(FREE_STEPS):
        turn = _TURN * ((k + 1) // 2) / FREE_STEPS * (1 if k % 2 else -1)
        branches = solve(start + turn if k else start)
        if branches:
            return branches
    return []


def _ur_type(closed, rotation, move, free, singular, fits):
    """Return the joint angles (6-tuples) of every branch of a UR-type chain."""
    h, p, x = closed.h, closed.p, closed.centre
    target = move(x)
    phis, bad = sp.angles_to_plane(h[1], h[0], sp.sub(target, p[0]),
                                   sp.dot(h[1], sp.sub(x, p[0])), -free[0])
    singular.update({1} if bad else ())
    return _first_that_solves(phis, bad, lambda phi: _ur_wrist(
        closed, rotation, target, phi, free, singular, fits))


def _ur_wrist(closed, rotation, target, phi, free, singular, fits):
    """Return the branches of a UR-type chain of joint 1's angle -phi: joints 5 and 6 first."""
    if not fits(0, -phi):
        return []
    h, axis = closed.h, closed.h[1]
    g6 = sp.rotate(h[0], phi, _apply(rotation, h[5]))
    thetas5, bad = sp.angles_to_plane(axis, h[4], h[5], sp.dot(axis, g6), free[4])
    singular.update({5} if bad else ())
    branches = []
    for theta5 in filter(lambda theta5: fits(4, theta5), thetas5):
        phis6, bad = sp.angle_to(h[5], sp.rotate(h[4], -theta5, axis), _apply_transposed(
            rotation, sp.rotate(h[0], -phi, axis)), -free[5])
        singular.update({6} if bad else ())
        branches += _first_that_solves(phis6, bad, lambda phi6: _ur_arm(
            closed, rotation, target, (phi, theta5, phi6), free, singular))
    return branches


def _ur_arm(closed, rotation, target, wrist, free, singular):
    """Return the branches of a UR-type chain of joints 1, 5, 6 (as -phi, theta5, -phi6)."""
    h, p, x, axis = closed.h, closed.p, closed.centre, closed.h[1]
    phi, theta5, phi6 = wrist
    u = _perpendicular(axis)
    turned = sp.rotate(h[0], phi, _apply(rotation, sp.rotate(
        h[5], phi6, sp.rotate(h[4], -theta5, u))))
    (sum234,), _ = sp.angle_to(axis, u, turned)
    x1 = _about(h[0], p[0], phi, target)
    y = sp.sub(x1, sp.rotate(axis, sum234, sp.sub(x, p[3])))
    thetas3, bad = sp.angles_to_distance(axis, sp.sub(p[3], p[2]), sp.sub(p[1], p[2]),
                                         sp.norm(sp.sub(y, p[1])), free[2])
    singular.update({3} if bad else ())
    branches = []
    for theta3 in thetas3:
        e = _about(axis, p[2], theta3, p[3])
        (theta2,), _ = sp.angle_to(axis, sp.sub(e, p[1]), sp.sub(y, p[1]), free[1])
        branches.append((-phi, theta2, theta3, sum234 - theta2 - theta3, theta5, -phi6))
    return branches


# --------------------------------------------------------------------------- solutions

def _moved(limits, angles, reference):
    """
    Return the q (list of 6 floats) of joint angles moved by whole turns nearest reference.

    Each angle is moved by the whole turns that put it inside its limits nearest its
    reference value (within rounding of a limit: onto it); None when no turn puts every
    joint inside.
    """
    q = []
    for angle, ref, low, high in zip(angles, reference, *limits):
        value = angle + _TURN * round((ref - angle) / _TURN)
        if not low <= value <= high:
            value = _inside(angle, value, low, high)
            if value is None:
                return None
        q.append(value)
    return q


def _inside(angle, nearest, low, high):
    """Return angle + k turns inside [low, high] nearest the value nearest, or None."""
    turns = round((nearest - angle) / _TURN)
    if math.isfinite(low):
        turns = max(turns, math.ceil((low - angle) / _TURN - _ON_LIMIT))
    if math.isfinite(high):
        turns = min(turns, math.floor((high - angle) / _TURN + _ON_LIMIT))
    value = angle + turns * _TURN
    clipped = min(max(value, low), high)
    return clipped if abs(clipped - value) <= _ON_LIMIT else None


def _verified(chain, target, q):
    """
    Return (q, position error [m], orientation error [rad]) of one branch q (6,).

    The errors are those of forward kinematics (twist error of the solver). Above ``EXACT``
    (a chain whose axes meet or are parallel only within ``GEOMETRY_TOLERANCE``, as URDF
    angles written with few digits give) up to ``POLISH_STEPS`` Gauss-Newton steps polish q
    while they lower the error and keep it inside the limits.
    """
    best = None
    for _ in range(POLISH_STEPS + 1):
        end, axes = pose_and_axes(chain, q.tolist())
        e = twist_error(target, end)
        errors = (math.hypot(*e[:3]), math.hypot(*e[3:]))
        if best is not None and (max(errors) >= max(best[1:]) or chain.out_of_limits(q).any()):
            break
        best = (q,) + errors
        if max(errors) <= EXACT:
            break
        columns = jacobian_columns(chain, end, axes)
        q = q + np.linalg.lstsq(np.array(columns).T, np.array(e), rcond=None)[0]
    return best


def _fits(closed, signs, limits):
    """
    Return ``fits(k, angle)``: whether some whole turn puts the form's joint k inside its limits.

    The form's joint k (its solver's angle, before the form's sign ``signs[k]``) is joint
    ``c`` of the chain, its angle ``sign_k angle`` (negated from the tip) over c's multiplier.
    """
    n, joints = len(closed.multipliers), []
    for k, sign in enumerate(signs):
        poe = k + 1 if 0 <= closed.lock_at <= k else k  # the searched joint comes before it
        c = n - 1 - poe if closed.from_tip else poe
        factor = sign * (-1.0 if closed.from_tip else 1.0) / closed.multipliers[c]
        joints.append((factor, limits[0][c], limits[1][c]))

    def fits(k, angle):
        factor, low, high = joints[k]
        value = angle * factor
        return low <= value <= high or _inside(value, value, low, high) is not None
    return fits


def _branches(form, target, free, singular, fits):
    """
    Return the joint angles (6-tuples, the form's order) of every branch of a form's target.

    ``fits`` (of ``_fits``) drops the branches whose first joints no turn puts in the limits.
    """
    G = target @ form.inverse_home
    rotation = G[:3, :3].tolist()
    shift = tuple(G[:3, 3].tolist())

    def move(x):
        return sp.add(_apply(rotation, x), shift)

    solve = _spherical if form.kind == SPHERICAL_WRIST else _ur_type
    free = [f * sign for f, sign in zip(free, form.signs)]
    signs = form.signs
    return [tuple([a * sign for a, sign in zip(angles, signs)])
            for angles in solve(form, rotation, move, free, singular, fits)]


def _problems(closed, target, angles):
    """
    Yield (form, its target, its free angles, to_chain) of the six-joint problems of a target.

    angles are the seed's joint angles (multiplier times q); ``to_chain`` maps a form's six
    angles to the chain's. One problem, or one per value of the searched joint: the seed's
    first, then evenly over its range by nearness to it.
    """
    sign = -1.0 if closed.from_tip else 1.0
    goal = np.linalg.inv(target) if closed.from_tip else target
    poe = [-a for a in reversed(angles)] if closed.from_tip else list(angles)
    if closed.locked < 0:
        yield closed.form, goal, poe, (lambda six: _chain_angles(closed, list(six)))
        return
    at = closed.lock_at
    free = poe[:at] + poe[at + 1:]
    for value in _lock_values(closed, angles[closed.locked]):
        form, goal_v = _locked_form(closed, sign * value), goal
        if form is None:
            continue
        if at == 0:  # e_l(v) e_1 ... e_6 M = G: the six's target is e_l(v)^-1 G
            goal_v = motion(closed.lock_line, -sign * value) @ goal

        def to_chain(six, locked=sign * value):
            six = list(six)
            return _chain_angles(closed, six[:at] + [locked] + six[at:])
        yield form, goal_v, free, to_chain


def _locked_form(closed, angle):
    """
    Return the form of a seven-joint chain's six with the searched joint at angle (product's).

    Last: ``e_1 ... e_6 e_l M``, the six's M is ``e_l M``. First: the form as it is (the
    target moves instead). Between: ``e_l`` moves the lines after it, ``e_k -> e_l e_k
    e_l^-1``, and M to ``e_l M``; their form (None when the geometry breaks at this angle).
    """
    at = closed.lock_at
    if at == 0:
        return closed.form
    if at == 6:  # (e_l M)^-1 = M^-1 e_l^-1
        return closed.form._replace(
            inverse_home=closed.form.inverse_home @ motion(closed.lock_line, -angle))
    turn = motion(closed.lock_line, angle)
    lines = closed.lines[:at] + moved_lines(closed.lines[at + 1:], turn)
    return form_of(lines, turn @ closed.home)


def _chain_angles(closed, poe):
    """Return the chain's joint angles of the product's (reversed: tip first, negated)."""
    return [-a for a in reversed(poe)] if closed.from_tip else poe


def _lock_values(closed, start):
    """
    Yield the values of the searched joint to try: start, its limits, then coarse to fine.

    Each pass doubles the count (8 values evenly spread, then the 8 between them, then the 16
    between those, ...: LOCK_STEPS in all), each pass by distance from start: a wide
    interval of values that give solutions is met early, a narrow one still found.
    """
    low, high = closed.lock_range
    span, tried = high - low, 0
    for value in ((start,) if low <= start <= high else ()) + (low, high):
        yield value   # a narrow interval of solutions often ends at a limit
        tried += 1
    count, offset = 8, 0.5
    while tried < LOCK_STEPS:
        step = 1 if count == 8 else 2  # after the first pass: the midpoints only
        first = 0 if count == 8 else 1
        grid = [low + span * (k + offset) / count for k in range(first, count, step)]
        for value in sorted(grid, key=lambda v: abs(v - start))[:LOCK_STEPS - tried]:
            yield value
        tried += len(grid)
        count *= 2


def closed_form_solutions(chain, T_target, q_seed, nearest_only=False, deadline=None):
    """
    Return every distinct closed-form solution of T_target inside the limits, nearest q_seed first.

    chain has a closed form (``closed_form_of``); T_target is a (4, 4) rigid transform in the
    base frame [m], q_seed (n_joints,) [rad] picks the whole turns and, at a singular target,
    the free joints. ``nearest_only``: stop at the first solution (the one nearest the seed,
    by the Euclidean distance of the joint values). A seven-joint chain's searched joint
    takes the values of ``_problems`` until one gives solutions (the solutions are those at
    that value), or until ``deadline`` (``time.perf_counter``). Returns
    :class:`ClosedFormSolutions`.
    """
    closed = closed_form_of(chain)
    target = np.asarray(T_target, dtype=np.float64)
    seed = np.asarray(q_seed, dtype=np.float64).tolist()
    limits = chain.lower_limits.tolist(), chain.upper_limits.tolist()
    singular, found, same = set(), [], limits_of(chain).same
    target12 = target[:3].ravel().tolist()
    angles = [s * m for s, m in zip(seed, closed.multipliers)]
    for form, goal, free, to_chain in _problems(closed, target, angles):
        fits = _fits(closed, form.signs, limits)
        branches = [_moved(limits, [a / m for a, m in zip(to_chain(six), closed.multipliers)],
                           seed) for six in _branches(form, goal, free, singular, fits)]
        branches.sort(key=lambda q: 0.0 if q is None else math.dist(q, seed))
        for q in branches:
            if q is None or any(same(np.array(q), other, SOLUTION_TOLERANCE)
                                for other, _, _ in found):
                continue
            item = _verified(chain, target12, np.array(q))
            if max(item[1:]) <= VERIFY_TOLERANCE:
                found.append(item)
                if nearest_only:
                    break
        if found or (deadline is not None and time.perf_counter() > deadline):
            break
    note = ''
    if singular and closed.locked < 0:  # (the form's joint j is the chain's 7 - j from the tip)
        joints = ', '.join(str(7 - j if closed.from_tip else j) for j in sorted(
            singular, reverse=closed.from_tip))
        note = f'singular target: joint(s) {joints} free, kept at the seed'
    n = chain.n_joints
    return ClosedFormSolutions(np.array([q for q, _, _ in found]).reshape(-1, n),
                               np.array([e for _, e, _ in found]),
                               np.array([e for _, _, e in found]), closed.label, note)
