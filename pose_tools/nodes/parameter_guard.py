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

"""Parameter callbacks registered guarded: one that raises refuses the update, never the node."""

from pose_tools.nodes.text import brief
from rcl_interfaces.msg import SetParametersResult


def refused(err):
    """Return the SetParametersResult of a parameter callback that failed with ``err``."""
    return SetParametersResult(successful=False, reason=f'internal error while checking the '
                               f'parameters (a bug): {type(err).__name__}: {brief(err)}')


def guard_parameters(node, health, check, apply=None):
    """
    Register ``check`` (a set-parameters callback) and ``apply`` (post-set), both guarded.

    A check that raises refuses the update as an internal error (``refused``); an ``apply``
    that raises is counted and logged by ``health``.
    """
    node.add_on_set_parameters_callback(health.guard('parameter check', check, refused))
    if apply is not None:
        node.add_post_set_parameters_callback(health.guard('parameter update', apply))
