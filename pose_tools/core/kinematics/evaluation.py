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
Evaluation of a compiled DH chain: poses, link frames, the geometric Jacobian, limits.

One walker, :func:`walk`, chains the links. It is written with ``+ - *`` only, so it runs on
Python floats for one configuration (the fast path) and on numpy rows, one entry per
configuration, for a batch (vectorized over the configurations, looping over the links).
The running transform is kept as its 12 top-row entries, named after its columns
``x, y, z, p`` and their rows ``0, 1, 2``.
"""

import math

import numpy as np

from .. import _arrays as ar

__all__ = ['forward_kinematics', 'jacobian', 'link_transforms', 'out_of_limits']

# Link kinds (indices into DH_JOINT_TYPES) and the shapes of the Rx(alpha) step of a link.
REVOLUTE, PRISMATIC, FIXED = 0, 1, 2
RX_NONE, RX_PLUS_90, RX_MINUS_90, RX_180, RX_GENERAL = range(5)

_BOTTOM = (0.0, 0.0, 0.0, 1.0)
_FEW_ANGLES = 256   # fewer angles than this: numpy's cos and sin (measured)


def walk(links, start, q, cos, sin, frames=None, axes=None, frame_after_z=False):
    """
    Chain links, each ``Rz(theta) Tz(d)`` then ``Tx(a) Rx(alpha)``, onto a start frame.

    Rz(theta) mixes the columns x and y, Rx(alpha) mixes y and z, Tz(d) and Tx(a) move p
    along z and x. ``links`` are the compiled links of ``chain.Link``; ``start`` is the
    12-tuple of the frame they act on; ``q[j]`` is the value of joint j (a float, or a row
    over the batch) and ``cos``, ``sin`` are math's or numpy's. Returns the 12-tuple of the
    last frame, rows first: ``(x0, y0, z0, p0, x1, ..., p2)``.

    When lists are given, ``axes`` receives ``(z0, z1, z2, p0, p1, p2)`` (the joint axis and
    a point on it) before every movable link and ``frames`` the 12-tuple after every link:
    after its Tx Rx step, or after its Rz Tz step when ``frame_after_z`` (the modified
    convention, whose Tx Rx step belongs to the next link).
    """
    x0, y0, z0, p0, x1, y1, z1, p1, x2, y2, z2, p2 = start
    late = frames is not None and not frame_after_z
    early = frames is not None and frame_after_z
    for kind, joint, theta, d, a, rx, ca, sa, c, s, rotate_z, shift_z in links:
        if kind == REVOLUTE:
            theta = theta + q[joint]
            c = cos(theta)
            s = sin(theta)
        elif kind == PRISMATIC:
            d = d + q[joint]
        if axes is not None and kind != FIXED:
            axes.append((z0, z1, z2, p0, p1, p2))
        if rotate_z:
            x0, x1, x2, y0, y1, y2 = (c * x0 + s * y0, c * x1 + s * y1, c * x2 + s * y2,
                                      c * y0 - s * x0, c * y1 - s * x1, c * y2 - s * x2)
        if shift_z:
            p0, p1, p2 = p0 + d * z0, p1 + d * z1, p2 + d * z2
        if early:
            frames.append((x0, y0, z0, p0, x1, y1, z1, p1, x2, y2, z2, p2))
        if a:
            p0, p1, p2 = p0 + a * x0, p1 + a * x1, p2 + a * x2
        if rx:  # not RX_NONE
            if rx == RX_PLUS_90:
                y0, y1, y2, z0, z1, z2 = z0, z1, z2, -y0, -y1, -y2
            elif rx == RX_MINUS_90:
                y0, y1, y2, z0, z1, z2 = -z0, -z1, -z2, y0, y1, y2
            elif rx == RX_GENERAL:
                y0, y1, y2, z0, z1, z2 = (ca * y0 + sa * z0, ca * y1 + sa * z1,
                                          ca * y2 + sa * z2, ca * z0 - sa * y0,
                                          ca * z1 - sa * y1, ca * z2 - sa * y2)
            else:  # RX_180
                y0, y1, y2, z0, z1, z2 = -y0, -y1, -y2, -z0, -z1, -z2
        if late:
            frames.append((x0, y0, z0, p0, x1, y1, z1, p1, x2, y2, z2, p2))
    return (x0, y0, z0, p0, x1, y1, z1, p1, x2, y2, z2, p2)


def apply_tool(f, t):
    """Return the 12-tuple of the frame f (12-tuple) times the tool transform (12-tuple t)."""
    out = ()
    for r in (0, 4, 8):
        x, y, z, p = f[r:r + 4]
        out += (x * t[0] + y * t[4] + z * t[8], x * t[1] + y * t[5] + z * t[9],
                x * t[2] + y * t[6] + z * t[10], p + x * t[3] + y * t[7] + z * t[11])
    return out


def _jacobian_columns(axes, end, prismatic):
    """Return, per joint, the 6 entries ``[z x (p_e - o); z]`` (revolute) or ``[z; 0]``."""
    px, py, pz = end[3], end[7], end[11]
    columns = []
    for (zx, zy, zz, ox, oy, oz), slides in zip(axes, prismatic):
        if slides:
            columns.append((zx, zy, zz, 0.0, 0.0, 0.0))
            continue
        rx, ry, rz = px - ox, py - oy, pz - oz
        columns.append((zy * rz - zz * ry, zz * rx - zx * rz, zx * ry - zy * rx, zx, zy, zz))
    return columns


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


def _run(chain, q, frames=None, axes=None):
    """Walk one configuration (q a list of floats) or one batch block (q its rows)."""
    cst = chain._const
    if type(q) is list:
        return walk(cst.steps, cst.start, q, math.cos, math.sin, frames, axes, cst.modified)
    trig = _RowTrig()
    return walk(cst.steps, cst.start, q, trig.cos, trig.sin, frames, axes, cst.modified)


def pose_and_axes(chain, q):
    """
    Return the end-effector 12-tuple and the joint axes of one walk (see :func:`walk`).

    ``q`` is a list of floats (one configuration) or its rows (a batch block, one entry per
    configuration). :func:`jacobian_columns` makes the Jacobian of the two.
    """
    cst = chain._const
    axes = []
    end = _run(chain, q, None, axes)
    if cst.tool_rows is not None:
        end = apply_tool(end, cst.tool_rows)
    return end, axes


def jacobian_columns(chain, end, axes):
    """Return the Jacobian columns of :func:`jacobian`, one 6-tuple per joint, of a walk."""
    return _jacobian_columns(axes, end, chain._const.prismatic_flags)


def pose_and_jacobian_columns(chain, q):
    """
    Return the end-effector 12-tuple and the Jacobian columns of one walk.

    ``q`` is a list of floats (one configuration) or its rows (a batch block, one entry per
    configuration). The columns are those of :func:`jacobian`, one 6-tuple per joint.
    """
    end, axes = pose_and_axes(chain, q)
    return end, jacobian_columns(chain, end, axes)


def _batch_result(chain, q, rows_of, items_per_config):
    """Fill an (N, K) array block by block: rows_of(q rows) gives the K rows of a block."""
    out = np.empty((q.shape[0], items_per_config))
    scratch = np.empty((items_per_config, min(q.shape[0], ar.BLOCK)))
    for block in ar.blocks(q.shape[0]):
        ar.put(out[block], rows_of(q[block].T), scratch)
    return out


def forward_kinematics(chain, q):
    """
    Compute the end-effector pose T_e^b(q) = T_0^b T_n^0(q) T_e^n.

    Parameters
    ----------
    chain : DHChain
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
    q, vals = chain._joint_values(q)
    cst = chain._const
    tool = cst.tool_rows
    if vals is not None:
        T = np.empty((4, 4))
        rows = walk(cst.steps, cst.start, vals, math.cos, math.sin)
        ar.PACK16(T, 0, *(rows if tool is None else apply_tool(rows, tool)), *_BOTTOM)
        return T

    def rows_of(qt):
        rows = _run(chain, qt)
        return (rows if tool is None else apply_tool(rows, tool)) + _BOTTOM

    return _batch_result(chain, q, rows_of, 16).reshape(q.shape[0], 4, 4)


def link_transforms(chain, q):
    """
    Compute the pose of the frame after every link, then of the end effector.

    ``chain`` and ``q`` are as in :func:`forward_kinematics`; so are the errors.

    Returns
    -------
    T_base_frames : ndarray, shape (n_links + 1, 4, 4) or (N, n_links + 1, 4, 4)
        ``T_0^b A_1 ... A_i`` for i = 1 ... n_links, then the end effector (after
        ``tool_transform``), all in the base frame.

    """
    q, vals = chain._joint_values(q)
    tool = chain._const.tool_rows
    n_frames = chain.n_links + 1

    def rows_of(qt):
        frames = []
        _run(chain, qt, frames)
        frames.append(frames[-1] if tool is None else apply_tool(frames[-1], tool))
        return [entry for frame in frames for entry in frame + _BOTTOM]

    if vals is not None:
        return np.array(rows_of(vals)).reshape(n_frames, 4, 4)
    return _batch_result(chain, q, rows_of, n_frames * 16).reshape(q.shape[0], n_frames, 4, 4)


def jacobian(chain, q):
    """
    Compute the geometric Jacobian at the end-effector point, in the base frame.

    Arguments and errors as in :func:`forward_kinematics`.

    Returns
    -------
    J : ndarray, shape (6, n_joints) or (N, 6, n_joints)
        Rows ``[vx, vy, vz, wx, wy, wz]``: ``[v; w] = J dq``. A revolute joint with unit
        axis z through o contributes ``[z x (p_e - o); z]``, a prismatic one ``[z; 0]``.

    """
    q, vals = chain._joint_values(q)
    cst = chain._const
    n_joints = cst.prismatic.shape[0]

    def rows_of(qt):
        columns = pose_and_jacobian_columns(chain, qt)[1]
        return [column[r] for r in range(6) for column in columns]

    if vals is not None:
        return np.array(rows_of(vals), dtype=np.float64).reshape(6, n_joints)
    return _batch_result(chain, q, rows_of, 6 * n_joints).reshape(q.shape[0], 6, n_joints)


def out_of_limits(chain, q):
    """
    Flag the joints outside [lower_limits, upper_limits] (the values are not clamped).

    The chain and q are those of :func:`forward_kinematics`, which also lists the errors.

    Returns
    -------
    flags : ndarray of bool, shape (n_joints,) or (N, n_joints)
        True where ``q < lower`` or ``q > upper``; a value equal to a limit is inside.

    """
    q, vals = chain._joint_values(q)
    if vals is not None:  # one configuration, on floats
        return np.array([not lower <= value <= upper
                         for value, (lower, upper) in zip(vals, chain._const.limits)], dtype=bool)
    return (q < chain.lower_limits) | (q > chain.upper_limits)
