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


"""Merging joint states by name: several partial publishers, stale, unknown, missing joints."""

import array
import math

import numpy as np

from .._arrays import InputError

__all__ = ['JointStateMerger', 'configuration_from_joint_state']


def _positions(names, positions):
    """Return positions as a list of floats, one finite value per name; InputError names it."""
    kind = type(positions)
    if kind is array.array and positions.typecode == 'd' or kind is list or kind is tuple:
        values = positions.tolist() if kind is array.array else list(positions)
        # Floats whose sum is finite are finite: no numpy call (a message's float64[] is an
        # array('d')); anything else takes the checks below, which name the entry.
        if len(values) == len(names) and all(type(value) is float for value in values) \
                and math.isfinite(sum(values)):
            return values
    values = np.asarray(positions, dtype=np.float64)
    if values.shape != (len(names),):
        raise InputError('position', f': {len(names)} names but {values.size} positions')
    finite = np.isfinite(values)
    if not finite.all():
        i = int(np.argmax(~finite))
        raise InputError('position', f'[{i}] (joint {names[i]}) is not finite ({values[i]})')
    return values.tolist()


def configuration_from_joint_state(joint_names, names, positions):
    """
    Return the configuration of one complete joint state, matched by name, and the unknowns.

    Parameters
    ----------
    joint_names : sequence of str
        The joints of the configuration, in its order.
    names, positions : sequences
        The joint state; any order, extra names allowed. With no names, positions are
        taken in the order of joint_names and must be one per joint.

    Returns
    -------
    q : ndarray, shape (n_joints,)
        Positions in the order of joint_names.
    unknown : list of str
        The names that are not joints of the configuration (ignored), in message order.

    Raises
    ------
    InputError
        Field ``position`` for a length that does not match or a non-finite value (the joint
        is named), ``name`` when a joint is missing (they are listed).

    """
    joint_names = list(joint_names)
    names = list(names)
    if not names:
        values = np.asarray(positions, dtype=np.float64)
        if values.shape != (len(joint_names),):
            raise InputError('position', f' has {values.size} values; expected '
                             f'{len(joint_names)} (configured order: {", ".join(joint_names)})'
                             ' or give names')
        names = joint_names
    given = dict(zip(names, _positions(names, positions)))
    missing = [name for name in joint_names if name not in given]
    if missing:
        raise InputError('name', f': missing joint(s) {", ".join(missing)}')
    known = set(joint_names)
    return (np.array([given[name] for name in joint_names]),
            [name for name in names if name not in known])


class JointStateMerger:
    """
    Keep the latest position of every joint of a chain from partial joint states.

    Parameters
    ----------
    joint_names : sequence of str
        The joints of the configuration, in its order (``DHChain.joint_names``).
    max_unknown : int
        How many unknown names are kept (the first ones seen), so that a stream of new
        names stays bounded.

    Notes
    -----
    A message may name any subset of the joints in any order; names not in joint_names are
    ignored and listed in :attr:`unknown`. A joint is missing until a message names it and
    stale when its last update is older than a timeout. Timestamps are seconds on any
    monotonic clock. No ROS types: names and positions are plain sequences.

    """

    def __init__(self, joint_names, max_unknown=32):
        self.joint_names = tuple(joint_names)
        self.max_unknown = max_unknown
        self._index = {name: i for i, name in enumerate(self.joint_names)}
        count = len(self.joint_names)
        self._positions = np.zeros(count)
        self._previous = self._positions.copy()
        self._seen = np.zeros(count, dtype=bool)
        self._stamps = np.full(count, -math.inf)
        self._unknown = set()
        self.matched = 0

    def update(self, names, positions, stamp):
        """
        Merge one joint state (all of it, or nothing when it is invalid).

        Parameters
        ----------
        names : sequence of str
            Joint names, at least one.
        positions : sequence of float
            One finite position per name.
        stamp : float
            When it arrived [s]; the update time of the joints it names.

        Returns
        -------
        complete : bool
            Whether every joint has now been seen (:attr:`complete`).

        Raises
        ------
        InputError
            Field ``name`` when there are no names or none of them is a joint of the
            configuration (then :attr:`matched` is 0; its unknown names are still noted),
            ``position`` when the lengths differ or a position is NaN or infinite (the joint
            is named).

        Notes
        -----
        :attr:`matched` is the number of the configuration's joints the last message named.

        """
        self.matched = 0
        if not len(names):
            raise InputError('name', ' is empty (no joint names)')
        values = _positions(names, positions)
        index = self._index
        known = [(index[name], value) for name, value in zip(names, values)
                 if name in index]
        for name in names:
            if len(self._unknown) >= self.max_unknown:
                break
            if name not in index:
                self._unknown.add(name)
        if not known:
            raise InputError('name', f': none of the {len(self.joint_names)} joints of the '
                             'configuration is named (the message has only unknown names)')
        self.matched = len(known)
        self._previous = self._positions.copy()
        for i, value in known:
            self._positions[i] = value
            self._seen[i] = True
            self._stamps[i] = stamp
        return self.complete

    def revert(self):
        """Restore the positions from before the last update (its times stay)."""
        self._positions = self._previous.copy()

    @property
    def complete(self):
        """Return whether every joint has been seen at least once."""
        return bool(self._seen.all())

    @property
    def positions(self):
        """Return the merged configuration, a new (n_joints,) array (0 for missing joints)."""
        return self._positions.copy()

    @property
    def unknown(self):
        """Return the sorted unknown names seen so far (at most max_unknown of them)."""
        return sorted(self._unknown)

    def missing(self):
        """Return the names of the joints no message has named yet, in joint order."""
        return [name for name, seen in zip(self.joint_names, self._seen) if not seen]

    def stale(self, now, timeout):
        """Return the seen joints not updated for more than timeout [s] at time now [s]."""
        return [name for name, seen, stamp in zip(self.joint_names, self._seen, self._stamps)
                if seen and now - stamp > timeout]
