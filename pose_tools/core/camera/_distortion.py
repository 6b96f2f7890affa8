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
Lens distortion of the camera model: OpenCV's lens maps and their Newton inverses.

``plumb_bob`` / ``rational_polynomial`` (radial-tangential, ``cv2.projectPoints``) and
``equidistant`` (``cv2.fisheye``) act on normalized coordinates. The functions work on rows
of a block, one entry per point (temporaries stay in cache).
"""

import numpy as np

_CHUNK = 16384  # points per block in the distortion loops (temporaries stay in cache)


def _horner(t, coeffs):
    """Return coeffs[0] + coeffs[1] t + coeffs[2] t^2 + ... as a fresh array (in-place steps)."""
    out = t * coeffs[-1]
    for coeff in coeffs[-2:0:-1]:
        out += coeff
        out *= t
    out += coeffs[0]
    return out


def _coefficients(camera):
    """Return the distortion coefficients as Python floats, rational terms zero-padded."""
    coeffs = [float(c) for c in camera.D]
    return coeffs + [0.0] * (8 - len(coeffs)) if len(coeffs) == 5 else coeffs


def _distort_equidistant(camera, x, y, z):
    """
    Return the fisheye-distorted normalized coordinates of camera-frame x, y, z (z > 0).

    ``theta = atan2(rho, z)`` on camera coordinates equals OpenCV's ``atan(r)`` and stays exact
    for points near 90 degrees off axis, where ``x / z`` would overflow.
    """
    k1, k2, k3, k4 = _coefficients(camera)
    rho = x * x
    rho += y * y
    np.sqrt(rho, out=rho)
    theta = np.arctan2(rho, z)
    scale = _horner(theta * theta, (1.0, k1, k2, k3, k4))
    scale *= theta  # theta_d
    np.divide(scale, rho, out=scale, where=rho > 0.0)  # at rho = 0, x = y = 0 anyway
    return x * scale, np.multiply(y, scale, out=scale)


def _distort_radial_tangential(coefficients, x, y):
    """
    Return the plumb_bob / rational_polynomial distortion of normalized x, y (OpenCV).

    ``coefficients`` are the 8 of ``_coefficients``. x and y are numpy rows (never written);
    a zero rational denominator gives inf or NaN.
    """
    k1, k2, p1, p2, k3, k4, k5, k6 = coefficients
    r2 = x * x
    r2 += y * y
    radial = _horner(r2, (1.0, k1, k2, k3))
    if k4 != 0.0 or k5 != 0.0 or k6 != 0.0:
        radial /= _horner(r2, (1.0, k4, k5, k6))
    x_d = x * radial
    y_d = y * radial
    if p1 != 0.0 or p2 != 0.0:
        term = x * y
        term *= 2.0
        x_d += p1 * term
        y_d += p2 * term
        term = x * x
        term *= 2.0 * p2
        term += p2 * r2
        x_d += term  # p2 (r2 + 2 x^2)
        term = y * y
        term *= 2.0 * p1
        term += p1 * r2
        y_d += term  # p1 (r2 + 2 y^2)
    return x_d, y_d


def _newton(step, unknowns, targets, tolerance, max_iterations):
    """
    Solve per-item equations by vectorized Newton iterations over the unconverged items.

    step(unknowns, targets) returns (updated unknowns, squared update norm, valid) for the
    active items; an item is done once the norm of its update is below tolerance (within
    max_iterations steps), and converged when valid too. Returns the solutions (NaN where not
    converged) and the converged mask.
    """
    count = targets[0].size
    solutions = [np.full(count, np.nan) for _ in unknowns]
    converged = np.zeros(count, dtype=bool)
    active = np.arange(count)
    current, targets = list(unknowns), list(targets)
    squared_tolerance = tolerance * tolerance
    for _ in range(max_iterations):
        if active.size == 0:
            break
        current, update, valid = step(current, targets)
        done = update < squared_tolerance
        if done.any():
            good = done & valid
            for solution, value in zip(solutions, current):
                solution[active[good]] = value[good]
            converged[active[good]] = True
        keep = ~done
        keep &= np.isfinite(update)
        if not keep.all():
            active = active[keep]
            current = [value[keep] for value in current]
            targets = [value[keep] for value in targets]
    return solutions, converged


def _equidistant_step(camera):
    """Return the Newton step for theta (1 + k1 theta^2 + ... + k4 theta^8) = theta_d."""
    k1, k2, k3, k4 = _coefficients(camera)

    def step(current, targets):
        (theta,), (theta_d,) = current, targets
        t2 = theta * theta
        slope = _horner(t2, (1.0, 3.0 * k1, 5.0 * k2, 7.0 * k3, 9.0 * k4))
        update = _horner(t2, (1.0, k1, k2, k3, k4))
        update *= theta
        update -= theta_d
        update /= slope
        theta = theta - update
        update *= update
        return [theta], update, slope > 0.0

    return step


def _plumb_bob_step(camera):
    """Return the 2-D Newton step for the radial-tangential (rational) model."""
    k1, k2, p1, p2, k3, k4, k5, k6 = _coefficients(camera)
    rational = k4 != 0.0 or k5 != 0.0 or k6 != 0.0

    def step(current, targets):
        (x, y), (x_t, y_t) = current, targets
        xx = x * x
        yy = y * y
        xy = x * y
        r2 = xx + yy
        radial = _horner(r2, (1.0, k1, k2, k3))
        slope = _horner(r2, (k1, 2.0 * k2, 3.0 * k3))  # d(radial) / d(r2)
        if rational:
            denominator = _horner(r2, (1.0, k4, k5, k6))
            radial /= denominator
            slope -= radial * _horner(r2, (k4, 2.0 * k5, 3.0 * k6))
            slope /= denominator
        slope *= 2.0
        # Residual f and the symmetric Jacobian [[j_xx, j_xy], [j_xy, j_yy]] of the lens map.
        f_x = x * radial
        f_x += (2.0 * p1) * xy
        f_x += p2 * (r2 + 2.0 * xx)
        f_x -= x_t
        f_y = y * radial
        f_y += p1 * (r2 + 2.0 * yy)
        f_y += (2.0 * p2) * xy
        f_y -= y_t
        j_xy = xy * slope
        j_xy += (2.0 * p1) * x
        j_xy += (2.0 * p2) * y
        shared = (2.0 * p1) * y
        shared += (2.0 * p2) * x
        shared += radial
        j_xx = xx * slope
        j_xx += shared
        j_xx += (4.0 * p2) * x
        j_yy = yy * slope
        j_yy += shared
        j_yy += (4.0 * p1) * y
        det = j_xx * j_yy
        det -= j_xy * j_xy
        d_x = j_yy * f_x
        d_x -= j_xy * f_y
        d_x /= det
        d_y = j_xx * f_y
        d_y -= j_xy * f_x
        d_y /= det
        x = x - d_x
        y = y - d_y
        d_x *= d_x
        d_y *= d_y
        d_x += d_y
        # Positive definite Jacobian: the root lies on the unfolded side of the lens map.
        valid = det > 0.0
        valid &= j_xx > 0.0
        return [x, y], d_x, valid

    return step


def _undistort(camera, x_d, y_d, tolerance, max_iterations):
    """Return undistorted normalized (x, y) and the converged mask (see _newton)."""
    count = x_d.size
    if not camera.has_distortion:
        return x_d, y_d, np.ones(count, dtype=bool)
    x = np.empty(count)
    y = np.empty(count)
    converged = np.empty(count, dtype=bool)
    equidistant = camera.distortion_model == 'equidistant'
    step = (_equidistant_step if equidistant else _plumb_bob_step)(camera)
    with np.errstate(all='ignore'):
        for start in range(0, count, _CHUNK):
            block = slice(start, start + _CHUNK)
            if equidistant:
                theta_d = x_d[block] * x_d[block]
                theta_d += y_d[block] * y_d[block]
                np.sqrt(theta_d, out=theta_d)
                (theta,), ok = _newton(step, [theta_d], [theta_d], tolerance, max_iterations)
                ok &= theta >= 0.0
                ok &= theta < 0.5 * np.pi
                theta[~ok] = np.nan
                scale = np.tan(theta)
                centre = theta_d <= 0.0
                np.divide(scale, theta_d, out=scale, where=~centre)
                scale[centre & ok] = 1.0
                np.multiply(x_d[block], scale, out=x[block])
                np.multiply(y_d[block], scale, out=y[block])
            else:
                (x[block], y[block]), ok = _newton(step, [x_d[block], y_d[block]],
                                                   [x_d[block], y_d[block]], tolerance,
                                                   max_iterations)
            converged[block] = ok
    return x, y, converged
