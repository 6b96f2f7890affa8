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
Evaluation of a compiled chain (``plan.Plan``): poses, link frames, the Jacobian, limits.

One walker, :func:`walk`, chains the steps. It is written with ``+ - *`` only, so it runs on
Python floats for one configuration and on numpy rows, one entry per configuration, for a
batch (vectorized over the configurations, looping over the joints). The running transform
is kept as its 12 top-row entries, ``(x0, y0, z0, p0, x1, ..., p2)``: row r of the columns
x, y, z of the rotation and of the translation p. Every function takes a ``Chain``
or a ``DHChain`` (which carries the plan of its equivalent chain).
"""

import math

import numpy as np

from .plan import FIXED, REVOLUTE, ROT_GENERAL, ROT_PERMUTATION, ROT_X, ROT_Y, ROT_Z, Step
from .. import _arrays as ar

__all__ = ['forward_kinematics', 'jacobian', 'link_transforms', 'out_of_limits']

_BLOCK = 8192   # configurations walked together (bounds the rows' memory)
_FEW_ANGLES = 256   # fewer angles than this: numpy's cos and sin (measured)
_BOTTOM = (0.0, 0.0, 0.0, 1.0)


class _OneStep:
    """A plan of one fixed step from a given frame (see :func:`times`)."""

    def __init__(self, start, fixed):
        self.start = start
        self.steps = (Step(fixed, FIXED, -1, None, None, None),)


def times(f, fixed):
    """Return the 12-tuple f (top rows, see the module docstring) times a fixed step."""
    return walk(_OneStep(f, fixed), (), None, None)


def _record(frames, f, correction):
    frames.append(f if correction == () else times(f, correction))


def walk(plan, q, cos, sin, frames=None, axes=None):
    """
    Chain the steps of a plan onto its start frame; return the 12-tuple of the tip frame.

    ``q[j]`` is variable j (a float, or a row over the batch) and ``cos``, ``sin`` are
    math's or numpy's. When lists are given, ``axes`` receives ``(kind, variable, mimic, z0,
    z1, z2, p0, p1, p2)`` (the joint, its motion axis and a point on it) for every moving
    joint and ``frames`` the link frames of ``chain.frames`` (the walk then takes the
    plan's ``frame_steps``, which keep the fixed joints). The hot loop: frames in locals.
    """
    x0, y0, z0, p0, x1, y1, z1, p1, x2, y2, z2, p2 = plan.start
    for fixed, kind, var, mimic, before, after in \
            plan.frame_steps if frames is not None else plan.steps:
        if fixed is not None:
            rk, r, t = fixed
            if t is not None:
                a, b, c = t
                if a:
                    p0, p1, p2 = p0 + a * x0, p1 + a * x1, p2 + a * x2
                if b:
                    p0, p1, p2 = p0 + b * y0, p1 + b * y1, p2 + b * y2
                if c:
                    p0, p1, p2 = p0 + c * z0, p1 + c * z1, p2 + c * z2
            if rk == ROT_X:   # a quarter turn, r = 1 or -1, about x
                y0, y1, y2, z0, z1, z2 = (z0, z1, z2, -y0, -y1, -y2) if r > 0 else \
                    (-z0, -z1, -z2, y0, y1, y2)
            elif rk == ROT_Y:
                x0, x1, x2, z0, z1, z2 = (-z0, -z1, -z2, x0, x1, x2) if r > 0 else \
                    (z0, z1, z2, -x0, -x1, -x2)
            elif rk == ROT_Z:
                x0, x1, x2, y0, y1, y2 = (y0, y1, y2, -x0, -x1, -x2) if r > 0 else \
                    (-y0, -y1, -y2, x0, x1, x2)
            elif rk == ROT_GENERAL:   # r: the 9 entries of R, row major
                x0, y0, z0 = (r[0] * x0 + r[3] * y0 + r[6] * z0, r[1] * x0 + r[4] * y0
                              + r[7] * z0, r[2] * x0 + r[5] * y0 + r[8] * z0)
                x1, y1, z1 = (r[0] * x1 + r[3] * y1 + r[6] * z1, r[1] * x1 + r[4] * y1
                              + r[7] * z1, r[2] * x1 + r[5] * y1 + r[8] * z1)
                x2, y2, z2 = (r[0] * x2 + r[3] * y2 + r[6] * z2, r[1] * x2 + r[4] * y2
                              + r[7] * z2, r[2] * x2 + r[5] * y2 + r[8] * z2)
            elif rk == ROT_PERMUTATION:   # r: (source column, sign) of every new column
                columns = ((x0, x1, x2), (y0, y1, y2), (z0, z1, z2))
                (i, si), (j, sj), (n, sn) = r
                x0, x1, x2 = columns[i] if si > 0 else [-v for v in columns[i]]
                y0, y1, y2 = columns[j] if sj > 0 else [-v for v in columns[j]]
                z0, z1, z2 = columns[n] if sn > 0 else [-v for v in columns[n]]
        if frames is not None and before is not None:
            _record(frames, (x0, y0, z0, p0, x1, y1, z1, p1, x2, y2, z2, p2), before)
        if kind != FIXED:
            value = q[var] if mimic is None else mimic[0] * q[var] + mimic[1]
            if axes is not None:
                axes.append((kind, var, mimic, z0, z1, z2, p0, p1, p2))
            if kind == REVOLUTE:
                c, s = cos(value), sin(value)
                x0, x1, x2, y0, y1, y2 = (c * x0 + s * y0, c * x1 + s * y1, c * x2 + s * y2,
                                          c * y0 - s * x0, c * y1 - s * x1, c * y2 - s * x2)
            else:
                p0, p1, p2 = p0 + value * z0, p1 + value * z1, p2 + value * z2
        if frames is not None and after is not None:
            _record(frames, (x0, y0, z0, p0, x1, y1, z1, p1, x2, y2, z2, p2), after)
    return (x0, y0, z0, p0, x1, y1, z1, p1, x2, y2, z2, p2)


def jacobian_columns(chain, end, axes):
    """
    Return the Jacobian columns ``[v; w]`` of a walk, one 6-tuple per variable.

    A revolute joint with unit axis z through o contributes ``[z x (p_e - o); z]``, a
    prismatic one ``[z; 0]``, each times its multiplier, to its variable's column.
    """
    px, py, pz = end[3], end[7], end[11]
    columns = []
    for kind, _, _, zx, zy, zz, ox, oy, oz in axes:
        if kind == REVOLUTE:
            rx, ry, rz = px - ox, py - oy, pz - oz
            columns.append((zy * rz - zz * ry, zz * rx - zx * rz, zx * ry - zy * rx, zx, zy, zz))
        else:
            columns.append((zx, zy, zz, 0.0 * zx, 0.0 * zx, 0.0 * zx))
    if chain._plan.one_joint_per_variable:
        return columns
    summed = [None] * len(chain._plan.names)
    for (_, j, mimic, *_), col in zip(axes, columns):
        if mimic is not None:
            col = tuple(mimic[0] * c for c in col)
        summed[j] = col if summed[j] is None else tuple(a + b for a, b in zip(summed[j], col))
    return summed


def pose_and_axes(chain, q):
    """Return the end-effector 12-tuple and the joint axes of one walk of q (list or rows)."""
    axes = []
    end = walk(chain._plan, q, *_trig(None if type(q) is list else q.shape[-1]), None, axes)
    return end, axes


def pose_and_jacobian_columns(chain, q):
    """Return the end-effector 12-tuple and the Jacobian columns of one walk of q."""
    end, axes = pose_and_axes(chain, q)
    return end, jacobian_columns(chain, end, axes)


class _RowTrig:
    """
    cos and sin of rows of angles [rad] from one tangent of the half angle.

    ``u = 2 / (1 + t^2)`` with ``t = tan(theta / 2)``, then ``c = u - 1``, ``s = t u`` (within
    ~4e-16 of cos and sin): numpy's float64 tan is SIMD, its cos and sin each take as long
    as the seven operations on many rows (4x at 10,000; below ``_FEW_ANGLES`` they are
    faster). :func:`walk` asks for the sin of the angle whose cos it took last; one instance
    per walk (no state shared between threads).
    """

    def __init__(self):
        self._last = (None, None)   # (the angle of the last cos, its sin)

    def cos(self, theta):
        if theta.size < _FEW_ANGLES:
            self._last = (theta, np.sin(theta))
            return np.cos(theta)
        t = np.multiply(theta, 0.5)
        np.tan(t, out=t)
        u = np.multiply(t, t)
        np.add(u, 1.0, out=u)
        np.divide(2.0, u, out=u)
        self._last = (theta, np.multiply(t, u, out=t))
        return np.subtract(u, 1.0, out=u)

    def sin(self, theta):
        last, s = self._last
        if last is not theta:
            self.cos(theta)
            s = self._last[1]
        return s


def _matrices(frames, count):
    """Return 12-tuples of floats as (F, 4, 4), or of rows of ``count`` as (count, F, 4, 4)."""
    if count is None:
        return np.array([f + _BOTTOM for f in frames]).reshape(len(frames), 4, 4)
    rows = np.empty((len(frames), 16, count))   # rows first: each entry a contiguous write
    rows[:, 12:] = np.array(_BOTTOM)[:, None]
    for i, f in enumerate(frames):
        for entry, value in enumerate(f):
            rows[i, entry] = value
    return np.ascontiguousarray(rows.transpose(2, 0, 1)).reshape(count, len(frames), 4, 4)


def _batched(chain, q, one):
    """Run ``one(chain, q_rows, count)`` over blocks of a batch and stack its results."""
    parts = [one(chain, np.ascontiguousarray(q[b:b + _BLOCK].T), len(q[b:b + _BLOCK]))
             for b in range(0, q.shape[0], _BLOCK)]
    return np.concatenate(parts) if parts else one(chain, q.T, 0)


def _trig(count):
    """Return the cos and sin of a walk: math's for floats (count None), else of rows."""
    if count is None:
        return math.cos, math.sin
    trig = _RowTrig()
    return trig.cos, trig.sin


def _fk_rows(chain, q, count):
    return _matrices([walk(chain._plan, q, *_trig(count))], count)[:, 0]


def _links(chain, q, count):
    frames = []
    end = walk(chain._plan, q, *_trig(count), frames)
    return _matrices(frames + [end], count)


def _jac(chain, q, count):
    columns = pose_and_jacobian_columns(chain, q)[1]
    if count is None:
        return np.array([col[r] for r in range(6) for col in columns]).reshape(6, -1)
    out = np.empty((count, 6, len(columns)))
    for j, col in enumerate(columns):
        for r in range(6):
            out[:, r, j] = col[r]
    return out


def _evaluate(chain, q, one):
    q, vals = chain._plan.joint_values(q)
    if vals is not None:
        return one(chain, vals, None)
    return _batched(chain, q, one)


def forward_kinematics(chain, q):
    """
    Compute the end-effector pose ``T_base_ee(q)`` (base transform and tool included).

    Parameters
    ----------
    chain : Chain or DHChain
        The chain.
    q : array-like, shape (n_joints,) or (N, n_joints)
        Joint values [rad for revolute, m for prismatic joints], in chain order.

    Returns
    -------
    T_base_ee : ndarray, shape (4, 4) or (N, 4, 4)
        The end-effector pose in the base frame.

    Raises
    ------
    InputError
        Field ``q``: the wrong number of joints or a non-finite value.

    """
    plan = chain._plan
    q, vals = plan.joint_values(q)
    if vals is None:
        return _batched(chain, q, _fk_rows)
    return ar.result(walk(plan, vals, math.cos, math.sin) + _BOTTOM, (4, 4))


def link_transforms(chain, q):
    """
    Compute the pose of every link frame of the chain, then of the end effector.

    ``chain`` and ``q`` are as in :func:`forward_kinematics`; so are the errors.

    Returns
    -------
    T_base_frames : ndarray, shape (F + 1, 4, 4) or (N, F + 1, 4, 4)
        The frames of ``chain.frames`` (a DHChain: ``T_0^b A_1 ... A_i`` for every link),
        then the end effector (after the tool transform), all in the base frame.

    """
    return _evaluate(chain, q, _links)


def jacobian(chain, q):
    """
    Compute the geometric Jacobian at the end-effector point, in the base frame.

    Arguments and errors as in :func:`forward_kinematics`.

    Returns
    -------
    J : ndarray, shape (6, n_joints) or (N, 6, n_joints)
        Rows ``[vx, vy, vz, wx, wy, wz]``: ``[v; w] = J dq``. A revolute joint with unit
        axis z through o contributes ``[z x (p_e - o); z]``, a prismatic one ``[z; 0]``; a
        mimic joint adds its multiplier times its column to its variable's.

    """
    return _evaluate(chain, q, _jac)


def out_of_limits(chain, q):
    """
    Flag the joints outside [lower_limits, upper_limits] (the values are not clamped).

    The chain and q are those of :func:`forward_kinematics`, which also lists the errors.

    Returns
    -------
    flags : ndarray of bool, shape (n_joints,) or (N, n_joints)
        True where ``q < lower`` or ``q > upper``; a value equal to a limit is inside.

    """
    plan = chain._plan
    q, vals = plan.joint_values(q)
    if vals is not None:  # one configuration, on floats
        return np.array([not lower <= value <= upper
                         for value, (lower, upper) in zip(vals, plan.limits)], dtype=bool)
    return (q < plan.lower) | (q > plan.upper)
