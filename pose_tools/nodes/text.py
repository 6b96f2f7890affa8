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

"""Text of log lines, answers and diagnostics cut to a length that says what was left out."""

#: Longest echo of input in a log line, and longest answer message (characters).
LOG_TEXT_LIMIT = 300
MESSAGE_LIMIT = 1000
#: Longest value of a diagnostics key (characters): lists of names are cut to it.
DIAGNOSTIC_VALUE_LIMIT = 500


def brief(text, limit=LOG_TEXT_LIMIT):
    """Return text cut to at most ``limit`` characters, saying how much was left out."""
    text = str(text)
    if len(text) <= limit:
        return text
    keep = max(limit - 40, limit // 2)
    return f'{text[:keep]}... ({len(text) - keep} more characters)'


def brief_list(names, limit=DIAGNOSTIC_VALUE_LIMIT):
    """Return names joined by ', ', cut to about ``limit`` characters with the count left out."""
    out, length = [], 0
    names = list(names)
    for index, name in enumerate(names):
        name = brief(name, 64)
        if length + len(name) > limit:
            return ', '.join(out) + f', ... ({len(names) - index} more)'
        out.append(name)
        length += len(name) + 2
    return ', '.join(out)
