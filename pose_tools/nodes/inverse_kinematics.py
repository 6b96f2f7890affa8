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
The ``compute_ik`` service of ``dh_pose_publisher``: request checks, the solver, the answer.

The solver is the core's ``inverse_kinematics`` (numpy, no ROS); this module turns a
``ComputeInverseKinematics`` request into its arguments (the target in ``base_frame``, the
seed, tolerance, restarts and a timeout with the node's defaults and cap) and its result into
the response. A request that cannot be used raises ``InputError`` naming the request field;
a valid request whose target is not met returns ``False`` (``serve`` answers it with
``success: false`` and the closest configuration found).
"""

import copy
import math
import time

import numpy as np
from pose_tools import core
from pose_tools.nodes.services import NOT_ANSWERED
from pose_tools.nodes.text import brief, brief_list
from pose_tools.ros_conversions import matrix_from_pose_msg
from sensor_msgs.msg import JointState
from std_msgs.msg import Header

#: Defaults of the node's compute_ik parameters (s, s, count, m and rad).
DEFAULTS = {'ik_timeout': 1.0, 'ik_max_timeout': 10.0, 'ik_max_restarts': 20,
            'ik_tolerance': 1e-10}
#: Ranges of the parameters: (low, high), inclusive.
RANGES = {'ik_timeout': (0.001, 60.0), 'ik_max_timeout': (0.001, 60.0),
          'ik_max_restarts': (0, 100_000), 'ik_tolerance': (1e-15, 1.0)}
DESCRIPTIONS = {
    'ik_timeout': 'compute_ik: seconds a search may take when the request timeout is 0 (at '
                  'most ik_max_timeout); the service answers by then.',
    'ik_max_timeout': 'compute_ik: the longest search (s); a larger request timeout is capped '
                      'to it. The node serves nothing else during a search.',
    'ik_max_restarts': 'compute_ik: restarts from other configurations when the request '
                       'max_restarts is 0.',
    'ik_tolerance': 'compute_ik: success threshold on the position (m) and orientation (rad) '
                    'errors when the request tolerance is 0.',
}
#: Most request tolerance (m and rad).
MAX_TOLERANCE = 1.0
#: Part of the timeout kept for answering: the solver gets timeout - min(10 %, 50 ms).
_ANSWER_MARGIN = (0.1, 0.05)
_UINT32_MAX = 2 ** 32 - 1
#: Core argument names of a pose (the pose adapter) and the request field they are.
_POSE_FIELDS = {'q_xyzw': 'target.pose.orientation', 't': 'target.pose.position',
                'R': 'target.pose.orientation'}


def check_settings(values):
    """Raise InputError naming the first compute_ik parameter of ``values`` that is invalid."""
    for name, (low, high) in RANGES.items():
        value = values[name]
        if not (low <= value <= high):  # NaN fails too
            raise core.InputError(name, f': must be in [{low:g}, {high:g}], got {value}')
    if values['ik_timeout'] > values['ik_max_timeout']:
        raise core.InputError('ik_timeout', f': {values["ik_timeout"]:g} s is more than '
                              f'ik_max_timeout = {values["ik_max_timeout"]:g} s (raise that '
                              'first, or set both at once)')


def target_matrix(target, base_frame):
    """Return the 4x4 target of a PoseStamped in ``base_frame``; InputError names the field."""
    frame = target.header.frame_id
    if frame and frame != base_frame:
        raise core.InputError('target.header.frame_id', f': frame {brief(repr(frame), 300)} is '
                              f"not the node's base_frame {base_frame!r}; give the target in "
                              f'{base_frame!r} (or leave frame_id empty)')
    position = target.pose.position
    for axis in 'xyz':
        value = getattr(position, axis)
        if not math.isfinite(value):
            raise core.InputError(f'target.pose.position.{axis}', f' is not finite ({value})')
        if abs(value) > core.MAX_LENGTH:
            raise core.InputError(f'target.pose.position.{axis}', f' = {value:g} is outside '
                                  f'[-{core.MAX_LENGTH:g}, {core.MAX_LENGTH:g}] m')
    try:
        return matrix_from_pose_msg(target.pose)
    except core.InputError as err:
        raise err.renamed(_POSE_FIELDS.get(err.field, f'target.pose.{err.field}')) from None


def request_tolerance(value, default):
    """Return the tolerance of a request (0: ``default``); InputError for a bad one."""
    if not (0.0 <= value <= MAX_TOLERANCE):
        raise core.InputError('tolerance', f': must be in [0, {MAX_TOLERANCE:g}] (m and rad; 0: '
                              f'the default ik_tolerance = {default:g}), got {value}')
    return value or default


def request_timeout(value, values):
    """
    Return (timeout in s, note) of a request; InputError for a negative or NaN one.

    0 is the ``ik_timeout`` parameter; more than ``ik_max_timeout`` (inf too) is capped to it,
    and the note says so.
    """
    if not value >= 0.0:
        raise core.InputError('timeout', f': must be >= 0 s (0: the default ik_timeout = '
                              f'{values["ik_timeout"]:g} s), got {value}')
    if value == 0.0:
        return values['ik_timeout'], ''
    limit = values['ik_max_timeout']
    if value > limit:
        return limit, f'timeout {value:g} s capped to ik_max_timeout = {limit:g} s'
    return value, ''


def request_seed(chain, seed, joints):
    """
    Return (q_seed, where it came from) of a request's seed.

    An empty seed (no names, no positions) is the merged joint state of ``joints`` (a
    ``core.JointStateMerger``; 0 for joints it has not seen). Otherwise the seed is read as
    compute_fk reads its joint_state: unknown names (a gripper's, say) are ignored and noted.
    """
    names = chain.joint_names
    if not len(seed.name) and not len(seed.position):
        missing = joints.missing()
        if len(missing) == len(names):
            return np.zeros(len(names)), 'seed: zeros (no joint state received yet)'
        note = f'; missing joints 0: {brief_list(missing, 200)}' if missing else ''
        return joints.positions, f'seed: the latest joint state{note}'
    try:
        q, unknown = core.configuration_from_joint_state(names, seed.name, seed.position)
    except core.InputError as err:
        raise err.renamed(f'seed.{err.field}') from None
    note = f'; ignored unknown joint(s): {brief_list(unknown, 300)}' if unknown else ''
    return q, f'seed: from the request{note}'  # its values are checked by the solver (q_seed)


def reach(chain):
    """
    Return an upper bound of the end effector's distance from the base origin (m), or None.

    The sum of the joint origins' translations (a DH row's ``hypot(a, d)``) and the tool
    translation: rotations do not change lengths. None when a joint is prismatic (its reach
    is its travel). ``chain`` is a DHChain or a Chain.
    """
    model = getattr(chain, 'chain', chain)   # a DHChain's equivalent Chain
    if model.prismatic.any():
        return None
    return float(sum(math.hypot(*joint.origin[:3, 3]) for joint in model.joints)
                 + np.linalg.norm(model.tool_transform[:3, 3]))


def joint_state(header, names, q):
    """Return a JointState of one configuration (floats in the configured order)."""
    return JointState(header=header, name=list(names),
                      position=[float(v) for v in np.asarray(q, dtype=np.float64)])


def unmet_notes(chain, target, position_only):
    """Return the explanations of an unmet target: out of reach, too few joints."""
    notes = []
    bound = reach(chain)
    distance = float(np.linalg.norm(target[:3, 3] - chain.base_transform[:3, 3]))
    if bound is not None and distance > bound:
        notes.append(f'the target is out of reach: {distance:.6g} m from the base, the arm '
                     f'reaches at most {bound:.6g} m')
    if not position_only and chain.n_joints < 6:
        notes.append(f'a full pose with {chain.n_joints} joints (fewer than 6) is met only '
                     'where the arm can take that orientation; position_only reaches positions '
                     'alone')
    return notes


#: A request whose timeout is at most this (s) is answered on the executor's thread, whatever
#: the chain: the executor then waits no longer than these VMs stall a few times a second,
#: which the topics' queues are sized for; a thread handoff would cost about a millisecond.
EXECUTOR_TIMEOUT = 0.01


class Bound:
    """
    The handlers of one request: :func:`solve`, ``first`` on the executor's thread.

    ``first`` answers, with the node's ``joints`` (the JointStateMerger) as they are, what
    takes a bounded time: a six-joint closed form (tenths of a millisecond), or any request
    whose timeout is at most ``EXECUTOR_TIMEOUT``. Otherwise it takes a copy of the joints,
    still on the executor's thread, for the call on the worker thread, which so never reads
    them while a joint state updates them.
    """

    def __init__(self, config, joints, stamp):
        self.config, self.joints, self.stamp = config, joints, stamp

    def first(self, request, response):
        """Answer a bounded request, or return NOT_ANSWERED (a longer search: the worker's)."""
        closed = core.closed_form_of(self.config.chain)
        if closed is not None and closed.locked < 0 and not request.position_only:
            met = solve(self.config, request, response, self.joints, self.stamp, 'closed form')
            if met is not NOT_ANSWERED:
                return met
        if request_timeout(request.timeout, self.config.values)[0] <= EXECUTOR_TIMEOUT:
            return solve(self.config, request, response, self.joints, self.stamp)
        self.joints = copy.deepcopy(self.joints)  # the worker's, taken on this thread
        return NOT_ANSWERED

    def __call__(self, request, response):
        return solve(self.config, request, response, self.joints, self.stamp)


def _outcome(result, position_only, elapsed):
    """Return the message's texts of the errors and of the search (solver, counts, time)."""
    errors = (f'position error {result.position_error:.3g} m, orientation error '
              f'{result.orientation_error:.3g} rad' + (' (not used: position_only)'
                                                       if position_only else ''))
    if result.solver != 'numerical':
        return errors, f'{result.solver}, {elapsed:.3g} s'
    return errors, (f'{result.iterations} iterations, {result.restarts} restart(s), '
                    f'{elapsed:.3g} s')


def _notes(result, request, problem, elapsed, timed_out):
    """Return the message's first notes: solved, or not met and why; problem (chain, T, tol)."""
    errors, search = _outcome(result, request.position_only, elapsed)
    ended = ' (the timeout ended the search)' if timed_out else ''
    if result.success:
        notes = [f'solved: {errors}; {search}']
        if request.all_solutions:
            notes.append(f'{len(result.solutions)} distinct solution(s){ended}')
        return notes
    chain, target, tolerance = problem
    return [f'target not met within tolerance {tolerance:g}: {errors}; returned the closest '
            f'configuration found after {search}{ended}'] + unmet_notes(
                chain, target, request.position_only)


def solve(config, request, response, joints, stamp, solver='auto'):
    """
    Answer one compute_ik request: fill ``response``; return whether the target was met.

    ``solver`` is the core's; with ``'closed form'`` an unsolved target is left unanswered
    (``NOT_ANSWERED``, the response untouched).

    ``config`` is the node's Config (chain, joint names, the poses' ``frame_id``, parameter
    values), ``joints`` its JointStateMerger of the chain (or what has its ``positions`` and
    ``missing()``) and ``stamp`` the builtin_interfaces/Time of now. Raises InputError
    naming the request field of a request that cannot be used.
    """
    begin = time.perf_counter()
    values, chain = config.values, config.chain
    target = target_matrix(request.target, config.frame_id)
    tolerance = request_tolerance(request.tolerance, values['ik_tolerance'])
    timeout, capped = request_timeout(request.timeout, values)
    q_seed, seed_note = request_seed(chain, request.seed, joints)
    restarts = request.max_restarts or values['ik_max_restarts']
    margin = min(_ANSWER_MARGIN[0] * timeout, _ANSWER_MARGIN[1])
    solving = time.perf_counter()
    budget = max(timeout - margin - (solving - begin), 0.0)
    try:
        result = core.inverse_kinematics(  # (it raises no floating-point warnings)
            chain, target, q_seed, position_only=request.position_only, tolerance=tolerance,
            max_restarts=restarts, timeout=budget, all_solutions=request.all_solutions,
            nearest=request.nearest, solver=solver)
    except core.InputError as err:  # the seed's joint values (the rest is checked above)
        raise err.renamed('seed.position') if err.field == 'q_seed' else err from None
    if solver == 'closed form' and not result.success:
        return NOT_ANSWERED
    timed_out = time.perf_counter() - solving >= budget
    q = np.asarray(result.q, dtype=np.float64)
    if not np.isfinite(q).all():
        raise ValueError('the solver returned a non-finite configuration (a bug, please '
                         'report it)')
    header = Header(stamp=stamp, frame_id=config.frame_id)
    response.solution = joint_state(header, config.joint_names, q)
    solutions = result.solutions if request.all_solutions else []
    response.solutions = [joint_state(header, config.joint_names, s) for s in solutions]
    response.position_error = float(result.position_error)
    response.orientation_error = float(result.orientation_error)
    response.iterations = min(int(result.iterations), _UINT32_MAX)
    response.solver = str(result.solver)
    elapsed = time.perf_counter() - begin
    notes = _notes(result, request, (chain, target, tolerance), elapsed, timed_out)
    limits = chain.out_of_limits(q)
    if limits.any():
        notes.append('out of limits: ' + brief_list(
            name for name, bad in zip(config.joint_names, limits) if bad))
    notes += [note for note in (result.note, seed_note, capped) if note]
    response.message = '; '.join(notes)
    return bool(result.success)
