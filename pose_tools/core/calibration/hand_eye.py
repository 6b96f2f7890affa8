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
Hand-eye calibration: the camera on the gripper (eye-in-hand) or fixed (eye-to-hand).

Each sample pairs the robot's ``T_base_gripper`` with the calibration target seen by the
camera, ``T_camera_target``. Eye-in-hand solves ``T_base_target = T_base_gripper_i
T_gripper_camera T_camera_target_i`` for the camera pose ``T_gripper_camera`` and the target
pose ``T_base_target``; eye-to-hand solves ``T_gripper_target = inv(T_base_gripper_i)
T_base_camera T_camera_target_i`` for ``T_base_camera`` and ``T_gripper_target`` (OpenCV's
closed forms given ``T_gripper_base``). Both are ``Y = A_i X B_i``. The default method
refines the best closed form on the loop residuals (``hand_eye_refine``); the five AX = XB
closed forms are OpenCV's (``hand_eye_closed_forms``), ``'shah'`` and ``'li'`` its robot-world
ones (``robot_world``). Metres and radians; frames ``T_<to>_<from>``.
"""

import math
import typing

import numpy as np

from .hand_eye_closed_forms import CLOSED_FORMS, relative_motions, ROBOT_WORLD_FORMS
from .hand_eye_inputs import check_method, check_motions, GOOD_AXIS_SPREAD, read_pose_lists
from .hand_eye_refine import (loop_poses, mean_pose, refine, residuals, ROTATION_WEIGHT,
                              weighted_cost)
from .robot_world import ROBOT_WORLD_METHODS
from .._arrays import InputError
from ..rotations import matrix_angular_distance
from ..transforms import invert_transform

__all__ = ['calibrate_hand_eye', 'HAND_EYE_METHODS', 'HAND_EYE_SETUPS', 'HandEyeCalibration',
           'IMPLAUSIBLE_ROTATION_RESIDUAL', 'IMPLAUSIBLE_TRANSLATION_RESIDUAL',
           'LARGE_ROTATION_RESIDUAL', 'LARGE_TRANSLATION_RESIDUAL', 'DISAGREEMENT_ROTATION',
           'DISAGREEMENT_TRANSLATION', 'GOOD_SAMPLE_COUNT']

#: The setups: the camera on the gripper, or fixed with the target on the gripper.
HAND_EYE_SETUPS = ('eye_in_hand', 'eye_to_hand')

#: The methods: '' (the default, 'refined'), 'refined', OpenCV's five AX = XB closed forms
#: and its two robot-world ones.
HAND_EYE_METHODS = ('', 'refined') + tuple(CLOSED_FORMS) + ROBOT_WORLD_METHODS

#: Median loop residual (m, 50 mm) above which no real measurement set lands: past it (or
#: past ``IMPLAUSIBLE_ROTATION_RESIDUAL``) a list given in the wrong direction is looked for.
IMPLAUSIBLE_TRANSLATION_RESIDUAL = 0.05

#: Median loop residual (rad, 5 deg) that no real measurement set reaches.
IMPLAUSIBLE_ROTATION_RESIDUAL = math.radians(5.0)

#: Median loop residual (m, 5 mm) above which the verdict warns: five times a usual one.
LARGE_TRANSLATION_RESIDUAL = 0.005

#: Median loop residual (rad, 0.5 deg) above which the verdict warns.
LARGE_ROTATION_RESIDUAL = math.radians(0.5)

#: Difference (m, 10 mm) among the closed forms' camera positions that the verdict reports:
#: on well-posed data they agree to a few millimetres.
DISAGREEMENT_TRANSLATION = 0.01

#: Difference (rad, 1 deg) among the closed forms' camera rotations that the verdict reports.
DISAGREEMENT_ROTATION = math.radians(1.0)

#: Fewest samples the verdict calls enough (the usual advice is 10 to 20 poses).
GOOD_SAMPLE_COUNT = 10


class HandEyeCalibration(typing.NamedTuple):
    """
    The outcome of :func:`calibrate_hand_eye`.

    Attributes
    ----------
    camera_pose : ndarray, shape (4, 4)
        Eye-in-hand ``T_gripper_camera``, eye-to-hand ``T_base_camera``.
    target_pose : ndarray, shape (4, 4)
        Eye-in-hand ``T_base_target``, eye-to-hand ``T_gripper_target``.
    rotation_residuals : ndarray, shape (N,)
        Per sample, the angle (rad) between ``target_pose`` and the sample's loop pose.
    translation_residuals : ndarray, shape (N,)
        Per sample, the distance (m) between their translations.
    method : str
        The method used (``'refined'`` for the default).
    closed_forms : dict
        ``camera_pose`` of each AX = XB closed form, by name (NaN if it found none).
    spread_rotation : float
        The largest angle (rad) between two closed forms' camera rotations.
    spread_translation : float
        The largest distance (m) between two closed forms' camera positions.
    verdict : str
        One sentence: ``'good: ...'`` or ``'warning (...): ...'`` with the facts.
    setup : str
        ``'eye_in_hand'`` or ``'eye_to_hand'``.
    axis_spread : float
        The largest angle (rad) between a relative rotation axis and the dominant one.
    iterations : int
        Refinement iterations (0 for a closed form).

    """

    camera_pose: np.ndarray
    target_pose: np.ndarray
    rotation_residuals: np.ndarray
    translation_residuals: np.ndarray
    method: str
    closed_forms: dict
    spread_rotation: float
    spread_translation: float
    verdict: str
    setup: str
    axis_spread: float
    iterations: int


class _Solution(typing.NamedTuple):
    """A solution of one pose pairing: X, Y, residuals and what the verdict needs."""

    camera_pose: np.ndarray
    target_pose: np.ndarray
    rotation: np.ndarray
    translation: np.ndarray
    closed_forms: dict
    axis_spread: float
    iterations: int


def _candidates(A, B, closed_forms):
    """Return the finite (name, X, Y) of every closed form, Y their loops' mean for AX = XB."""
    found = [(name, X, mean_pose(loop_poses(A, X, B))) for name, X in closed_forms.items()
             if np.isfinite(X).all()]
    inverse_A = invert_transform(A)
    for name in ROBOT_WORLD_METHODS:
        world, camera = ROBOT_WORLD_FORMS[name](B, inverse_A)
        if np.isfinite(world).all() and np.isfinite(camera).all():
            found.append((name, invert_transform(camera), invert_transform(world)))
    return [(name, X, Y) for name, X, Y in found
            if np.isfinite(X).all() and np.isfinite(Y).all()]


def _solve(A, B, method, weight, frame):
    """Return the _Solution of ``Y = A_i X B_i`` by method (refusing degenerate motions)."""
    motions = relative_motions(A, B)
    spread = check_motions(motions[0], 'gripper_poses', frame)
    closed_forms = {name: form(*motions) for name, form in CLOSED_FORMS.items()}
    found = _candidates(A, B, closed_forms)
    if method in ('', 'refined'):
        if not found:
            raise InputError('method', ': no closed form found a start for the refinement')
        costs = [weighted_cost(A, X, B, Y, weight) for _, X, Y in found]
        _, X, Y = found[int(np.argmin(costs))]
        X, Y, iterations = refine(A, X, B, Y, weight)
    else:
        chosen = [(X, Y) for name, X, Y in found if name == method]
        if not chosen:
            raise InputError('method', f': the closed form {method!r} has no solution for '
                             "these samples; use the default method ''")
        (X, Y), iterations = chosen[0], 0
    rotation, translation = residuals(A, X, B, Y)
    return _Solution(X, Y, rotation, translation, closed_forms, spread, iterations)


def _medians(solution):
    """Return the median rotation (rad) and translation (m) residuals of a solution."""
    return float(np.median(solution.rotation)), float(np.median(solution.translation))


def _implausible(solution):
    """Tell whether a solution's median residuals are beyond any real measurement set."""
    rotation, translation = _medians(solution)
    return (rotation > IMPLAUSIBLE_ROTATION_RESIDUAL
            or translation > IMPLAUSIBLE_TRANSLATION_RESIDUAL)


def _residual_text(solution):
    """Return ``'0.91 mm / 0.05 deg'``: the median residuals of a solution."""
    rotation, translation = _medians(solution)
    return f'{_number(translation * 1000.0)} mm / {_number(math.degrees(rotation))} deg'


def _number(value):
    """Format a value for a message: 3 significant digits, whole numbers from 1000 on."""
    return f'{value:.0f}' if abs(value) >= 1000.0 else f'{value:.3g}'


_INVERTED = {
    ('gripper_poses', 'eye_in_hand'): 'T_gripper_base given instead of T_base_gripper, or '
                                      "the setup is 'eye_to_hand'",
    ('gripper_poses', 'eye_to_hand'): 'T_gripper_base given instead of T_base_gripper, or '
                                      "the setup is 'eye_in_hand'",
    ('target_poses', 'eye_in_hand'): 'T_target_camera given instead of T_camera_target',
    ('target_poses', 'eye_to_hand'): 'T_target_camera given instead of T_camera_target',
}


def _near_distance(solution, setup):
    """Return the length (m) of the short link: the camera on the gripper, or the target."""
    near = solution.camera_pose if setup == 'eye_in_hand' else solution.target_pose
    return float(np.linalg.norm(near[:3, 3]))


def _inverted_fits(A, B, weight, frame):
    """Return the solutions of A or B inverted whose residuals are plausible, by list name."""
    fits = {}
    for name, first, second in (('gripper_poses', invert_transform(A), B),
                                ('target_poses', A, invert_transform(B))):
        try:
            trial = _solve(first, second, '', weight, frame)
        except InputError:
            continue
        if not _implausible(trial):
            fits[name] = trial
    return fits


def _check_direction(A, B, solution, setup, weight, frame):
    """
    Refuse a solution whose residuals are implausible while inverting one list fits.

    Inverting the gripper poses is ``A_i -> inv(A_i)``, the target poses ``B_i ->
    inv(B_i)``; a list fits when the default method's medians are within the implausible
    limits. Inverting both lists swaps X and Y, so when one list is inverted inverting the
    other fits too: the message names first the fit with the shorter near link (the camera
    for eye-in-hand, the target for eye-to-hand) and mentions the other.
    """
    if not _implausible(solution):
        return
    fits = _inverted_fits(A, B, weight, frame)
    if not fits:
        return
    names = sorted(fits, key=lambda name: _near_distance(fits[name], setup))
    name, trial = names[0], fits[names[0]]
    other = ''
    if len(names) > 1:
        near = 'camera' if setup == 'eye_in_hand' else 'target'
        other = (f' (inverting {names[1]} instead fits as well, but puts the {near} '
                 f'{_number(_near_distance(fits[names[1]], setup))} m from the gripper)')
    raise InputError(name, f': looks inverted ({_INVERTED[name, setup]}?): the loop residuals '
                     f'have median {_residual_text(solution)}, far above plausible '
                     f'({_number(IMPLAUSIBLE_TRANSLATION_RESIDUAL * 1000.0)} mm / '
                     f'{_number(math.degrees(IMPLAUSIBLE_ROTATION_RESIDUAL))} deg), while '
                     f'inverting {name} fits with median {_residual_text(trial)}; pass the '
                     f'inverse of each pose{other}')


def _spreads(closed_forms):
    """Return the largest rotation (rad) and translation (m) differences of the closed forms."""
    poses = [X for X in closed_forms.values() if np.isfinite(X).all()]
    rotation = translation = 0.0
    for i, first in enumerate(poses):
        for second in poses[i + 1:]:
            rotation = max(rotation, float(matrix_angular_distance(first[:3, :3],
                                                                   second[:3, :3])))
            translation = max(translation, float(np.linalg.norm(first[:3, 3] - second[:3, 3])))
    return rotation, translation


def _verdict(solution, count, spread_rotation, spread_translation):
    """Return the one-sentence verdict: 'good' or 'warning (problems)', then the facts."""
    rotation, translation = _medians(solution)
    failed = [name for name, X in solution.closed_forms.items() if not np.isfinite(X).all()]
    problems = [f'closed form {name} found no solution' for name in failed]
    if spread_translation > DISAGREEMENT_TRANSLATION or spread_rotation > DISAGREEMENT_ROTATION:
        problems.append(f'closed forms disagree by {_number(spread_translation * 1000.0)} mm / '
                        f'{_number(math.degrees(spread_rotation))} deg')
    if translation > LARGE_TRANSLATION_RESIDUAL or rotation > LARGE_ROTATION_RESIDUAL:
        problems.append('residuals large')
    if solution.axis_spread < GOOD_AXIS_SPREAD:
        problems.append(f'few distinct rotation axes (aim for a spread of '
                        f'{math.degrees(GOOD_AXIS_SPREAD):g} deg)')
    if count < GOOD_SAMPLE_COUNT:
        problems.append(f'few samples (aim for {GOOD_SAMPLE_COUNT} or more)')
    status = f'warning ({", ".join(problems)})' if problems else 'good'
    return (f'{status}: {count} samples, rotation axes spread '
            f'{math.degrees(solution.axis_spread):.0f} deg, residuals median '
            f'{_residual_text(solution)}')


def _check_weight(rotation_weight):
    """Return rotation_weight as a float unless it is not finite and > 0 (InputError)."""
    try:
        weight = float(rotation_weight)
    except (TypeError, ValueError):
        weight = math.nan
    if not (math.isfinite(weight) and weight > 0.0):
        raise InputError('rotation_weight', ': must be a finite number > 0 (metres per '
                         f'radian), got {rotation_weight!r}')
    return weight


def calibrate_hand_eye(gripper_poses, target_poses, setup='eye_in_hand', method='',
                       rotation_weight=ROTATION_WEIGHT):
    """
    Calibrate a camera on a robot from pairs of gripper and target poses.

    Parameters
    ----------
    gripper_poses : array-like, shape (N, 4, 4)
        ``T_base_gripper`` per sample (the robot's forward kinematics), metres.
    target_poses : array-like, shape (N, 4, 4)
        ``T_camera_target`` per sample, in the same order (the target seen by the camera).
    setup : str
        ``'eye_in_hand'`` (camera on the gripper) or ``'eye_to_hand'`` (camera fixed,
        target on the gripper).
    method : str
        ``''`` (default, ``'refined'``): the closed form of least weighted cost, refined on
        the loop residuals; ``'tsai'``, ``'park'``, ``'horaud'``, ``'andreff'``,
        ``'daniilidis'``: OpenCV's ``calibrateHandEye`` over every pair of samples;
        ``'shah'``, ``'li'``: OpenCV's ``calibrateRobotWorldHandEye``.
    rotation_weight : float
        Metres per radian of the rotation residual in the refined cost.

    Returns
    -------
    HandEyeCalibration
        ``camera_pose`` (eye-in-hand ``T_gripper_camera``, eye-to-hand ``T_base_camera``),
        ``target_pose`` (``T_base_target``, ``T_gripper_target``), residuals, the closed
        forms and their spread, and a verdict.

    Raises
    ------
    InputError
        For an unknown setup or method, a bad rotation_weight, a list that is no (N, 4, 4)
        array of rigid transforms, lengths that differ, fewer than 3 samples, relative
        rotations too small or all about one axis, or a list that fits only inverted.

    """
    check_method(setup, HAND_EYE_SETUPS, 'setup')
    check_method(method, HAND_EYE_METHODS)
    weight = _check_weight(rotation_weight)
    gripper, target = read_pose_lists(gripper_poses, target_poses, 'gripper_poses',
                                      'target_poses')
    A = gripper if setup == 'eye_in_hand' else invert_transform(gripper)
    frame = 'gripper' if setup == 'eye_in_hand' else 'base'
    solution = _solve(A, target, method, weight, frame)
    _check_direction(A, target, solution, setup, weight, frame)
    spread_rotation, spread_translation = _spreads(solution.closed_forms)
    verdict = _verdict(solution, len(gripper), spread_rotation, spread_translation)
    return HandEyeCalibration(
        solution.camera_pose, solution.target_pose, solution.rotation, solution.translation,
        method or 'refined', solution.closed_forms, spread_rotation, spread_translation,
        verdict, setup, solution.axis_spread, solution.iterations)
