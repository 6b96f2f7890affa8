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
Inverse kinematics of a chain: closed forms where the geometry has one, else damped least squares.

A 6R chain of UR-type geometry or with a spherical wrist (``closed_form``, detected from the
chain's axes) is solved in closed form: every branch, inside the limits, nearest the seed
first; its targets without a closed-form solution, ``position_only`` and
``solver='numerical'`` go to the numerical solver below.

Method
------
Levenberg-Marquardt on the twist error ``e = [p_t - p; log(R_t R^T)]`` (metres, and the
rotation vector in radians, both in the base frame), with the geometric Jacobian of the
chain's evaluation: the step ``h`` solves ``(J^T W J + lambda I) h = J^T W e``. ``W`` holds
the row weights (default ``IK_DEFAULT_WEIGHTS``: a radian of orientation error costs as much
as 0.32 m of position error, which ends fewer runs in local minima). The damping ``lambda``
follows Nielsen's rule (lowered after a step that reduces ``e^T W e``, doubled and doubled
again after one that does not), so it falls to nothing near a solution and the last steps are
Gauss-Newton steps, which converge quadratically down to 1e-10 and below. After every step
revolute angles are wrapped by whole turns into the window of width 2 pi centred on their
range, then every joint is clipped into ``[lower_limits, upper_limits]``; joints on a limit
that a step pushes out are held still. One stopping rule ends every run (``runs``): converged,
stalled, out of steps, or the timeout. A failed run restarts from a configuration drawn
uniformly inside the limits; when every run of a target failed, a last run from its best
point goes on while the cost falls at all, so an unreachable target gets its closest pose.

One solver for one target and a batch: a single target is a problem of one row
(``problem``), and the runs of every target are the rows of one state (``runs``), stepped
together by the same formulas (``steps``, ``linear``). The restarts of a target depend on
it and the seed alone (``restarts``) and its runs are recorded in order (``record``), so a
target of a batch ends as it does alone: the same success, steps and restarts, and below
256 runs under way the same bits.

Modules
-------
``subproblems``
    The Paden-Kahan subproblems on 3-vectors of floats.
``closed_form_geometry``
    The closed forms' geometry, detected from the chain's axes (from the base or the tip; a
    seven-joint chain through its last, first or a middle joint searched over).
``closed_form``
    The closed forms' branches, limits and whole turns, verified.
``problem``
    The problem description and its input checks; the chain's limits and wrap windows.
``steps``
    The formulas of a step: evaluation (pose, Jacobian, twist error, normal equations) and
    the damping rule.
``linear``
    The damped normal equations solved for every run, joints on a limit held still.
``runs``
    The state of the runs under way, the step and the stopping rule.
``restarts``
    The random restart configurations.
``record``
    Per target: its runs recorded in order, best point, steps, restarts, solutions.
``solver``
    ``inverse_kinematics``: the closed form where there is one; the runs of every target,
    restarts, closest poses, solutions.

References
----------
K. Levenberg (1944), D. W. Marquardt (1963); H. B. Nielsen, "Damping parameter in
Marquardt's method", IMM-REP-1999-05 (the damping update). K. Madsen, H. B. Nielsen,
O. Tingleff, "Methods for non-linear least squares problems" (2004), section 3.2.

"""

from .closed_form import closed_form_solutions, ClosedFormSolutions
from .closed_form_geometry import closed_form_of, ClosedForm
from .problem import IK_DEFAULT_WEIGHTS
from .solver import IKResult, inverse_kinematics, SOLUTION_TOLERANCE

__all__ = ['closed_form_of', 'closed_form_solutions', 'ClosedForm', 'ClosedFormSolutions',
           'IK_DEFAULT_WEIGHTS', 'IKResult', 'inverse_kinematics', 'SOLUTION_TOLERANCE']
