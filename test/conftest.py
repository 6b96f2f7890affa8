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

"""Shared pytest fixtures: a distinct ROS domain per test module."""

import itertools
import os

import pytest

_domains = itertools.count(int(os.environ.get('POSE_TOOLS_TEST_DOMAIN_BASE', '70')))


@pytest.fixture(scope='module')
def domain_id():
    """Return a ROS domain id used by this test module only."""
    return next(_domains)


# `make test` sets POSE_TOOLS_FORBID_SKIPS=1: there every dependency is installed, so a skipped
# test means a missing piece, and the run fails (a laptop without ROS may still skip). The one
# allowed skip is a test of the real `ros2` command line on a machine without it (it is an
# optional install, scripts/setup_cli.sh), unless POSE_TOOLS_REQUIRE_CLI=1 (CI: .ci/run).
CLI_SKIP_REASON = 'the ros2 command line is not installed'
_skipped = []


def _record_skip(report):
    """Record a skip unless it is an allowed one."""
    allowed = (CLI_SKIP_REASON in str(report.longrepr)
               and os.environ.get('POSE_TOOLS_REQUIRE_CLI') != '1')
    if report.skipped and not allowed:
        _skipped.append(report.nodeid)


def pytest_runtest_logreport(report):
    """Record skipped tests."""
    _record_skip(report)


def pytest_collectreport(report):
    """Record modules skipped at collection (importorskip)."""
    _record_skip(report)


def pytest_sessionfinish(session, exitstatus):
    """Fail the session on any skip when skips are forbidden."""
    if _skipped and os.environ.get('POSE_TOOLS_FORBID_SKIPS') == '1' and exitstatus == 0:
        session.exitstatus = 1


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    """Name the skipped tests when skips are forbidden."""
    if _skipped and os.environ.get('POSE_TOOLS_FORBID_SKIPS') == '1':
        terminalreporter.write_line(
            f'FAILED: {len(_skipped)} test(s) skipped, which make test forbids: '
            + ', '.join(_skipped[:10]), red=True)
