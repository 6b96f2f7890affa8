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
Per target: its runs recorded in order, the best point, success, steps, restarts, solutions.

The runs of a target are numbered: 0 is the seed's run, 1 to ``max_restarts`` the restarts
and ``max_restarts + 1`` the closest-pose run (``runs.POLISH``), which follows only when
every run before it failed. They are recorded in that order, as if each started when the one
before it failed: ``current`` is the number of the next run to record. A restart may run
before its turn (the solver's look-ahead, when rows are spare): when it ends early it is
parked until its turn, and the runs after a success are dropped, uncounted. So what a target
gets does not depend on when its runs ran.
"""

import numpy as np

__all__ = ['Record']


class Record:
    """The per-target state of a search (see the module docstring)."""

    def __init__(self, problem):
        count = len(problem.targets)
        self.problem = problem
        self.success = np.zeros(count, dtype=bool)
        self.q = problem.seeds.T.copy()
        self.e = np.zeros((count, 6))
        self.cost = np.full(count, np.inf)
        self.iterations = np.zeros(count, dtype=np.intp)
        self.restarts = np.zeros(count, dtype=np.intp)
        self.current = np.zeros(count, dtype=np.intp)   # the number of the run to record next
        self.started = np.zeros(count, dtype=np.intp)   # the number of the last run started
        self.finished = np.zeros(count, dtype=bool)
        self.parked = {}   # target -> {number: (q, e, cost, ok, steps)} of runs ended early
        self.found = []    # (q, e) of every converged run (all_solutions)

    def record(self, targets, q, e, cost, ok, steps):
        """
        Record ended runs, each its target's current one; return the targets that go on.

        q (n, R) and e (6, R) are the runs' best points, the other arguments (R,). A run's
        point is the target's best when it converged, or when no run of the target has and
        its cost is the lowest.
        """
        problem = self.problem
        self.iterations[targets] += steps
        self.restarts[targets] = np.minimum(self.current[targets], problem.max_restarts)
        better = np.flatnonzero(ok | (~self.success[targets] & (cost < self.cost[targets])))
        if better.size:
            best = targets[better]
            self.q[best], self.e[best] = q[:, better].T, e[:, better].T
            self.cost[best] = cost[better]
            self.success[best] |= ok[better]
        if problem.all_solutions:
            self.found.extend(zip(q[:, ok].T, e[:, ok].T))
        going = targets if problem.all_solutions else targets[~ok]
        self.current[going] += 1
        if not problem.all_solutions:
            self.finish(targets[ok])
        return going

    def park(self, target, number, state):
        """Keep the end state of a run that ended before its turn."""
        self.parked.setdefault(target, {})[number] = state

    def unpark(self, going):
        """
        Record the parked runs whose turn has come; return the targets that go on.

        ``going`` are the targets whose current run changed; each parked run recorded
        may make the next one current (a loop over the few targets with parked runs).
        """
        waiting = [t for t in going.tolist() if t in self.parked]
        if not waiting:
            return going
        going = set(going.tolist())
        while waiting:
            t = waiting.pop()
            state = self.parked[t].pop(int(self.current[t]), None)
            if state is None:
                continue
            going.discard(t)
            q, e, cost, ok, steps = state
            for t_next in self.record(np.array([t]), q[:, None], e[:, None],
                                      np.array([cost]), np.array([ok]),
                                      np.array([steps])).tolist():
                going.add(t_next)
                waiting.append(t_next)
        return np.array(sorted(going), dtype=np.intp)

    def finish(self, targets):
        """Mark targets finished: their runs under way and parked are dropped, uncounted."""
        self.finished[targets] = True
        for t in targets.tolist() if self.parked else ():
            self.parked.pop(t, None)

    def to_start(self, going):
        """
        Return (targets to restart, their run numbers, targets to polish) among ``going``.

        A target whose current run has started (a look-ahead restart) needs none; one past
        its restarts is polished unless it succeeded (``all_solutions``), and otherwise is
        finished.
        """
        problem = self.problem
        going = going[~self.finished[going] & (self.current[going] > self.started[going])]
        numbers = self.current[going]
        again = numbers <= problem.max_restarts
        polish = going[~again & (numbers == problem.max_restarts + 1) & ~self.success[going]]
        self.started[going] = numbers
        self.finish(going[~again][~np.isin(going[~again], polish)])
        return going[again], numbers[again], polish
