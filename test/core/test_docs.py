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

"""The docstrings say what the code does: their examples run, their pointers exist."""

import doctest
import importlib
import pathlib
import pkgutil
import re

import pose_tools.core
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
MODULES = sorted(name for _, name, _ in pkgutil.walk_packages(pose_tools.core.__path__,
                                                              'pose_tools.core.'))


@pytest.mark.parametrize('name', MODULES)
def test_docstring_examples_run(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0


def test_gimbal_lock_examples_exist():
    """The gimbal-lock rule is shown by examples (so the doctest above checks it)."""
    from pose_tools.core.rotations import euler
    assert '>>>' in euler.rpy_from_quaternion.__doc__
    assert 'yaw is 0' in euler.rpy_from_quaternion.__doc__
    assert '>>>' in euler.euler_from_matrix.__doc__
    result = doctest.testmod(euler)
    assert result.attempted >= 4 and result.failed == 0


@pytest.mark.parametrize('name', MODULES)
def test_cited_documents_exist(name):
    source = pathlib.Path(importlib.import_module(name).__file__).read_text(encoding='utf-8')
    for cited in re.findall(r'\b(docs/[\w./-]+\.md)', source):
        assert (ROOT / cited).is_file(), f'{name} cites {cited}, which does not exist'


def test_conventions_page_states_the_gimbal_lock_rule():
    text = (ROOT / 'docs' / 'CONVENTIONS.md').read_text(encoding='utf-8')
    assert 'yaw = 0' in text and 'third' in text
