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

"""Format ROS messages as YAML the way ``ros2 topic echo`` prints them (no rosidl_runtime_py)."""

import math


def _scalar(value):
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, float):
        if math.isnan(value):
            return '.nan'
        if math.isinf(value):
            return '.inf' if value > 0 else '-.inf'
        return repr(value)
    if isinstance(value, str):
        if value == '':
            return "''"
        return repr(value) if any(c in value for c in ':#{}[]') else value
    return str(value)


def _is_message(value):
    return hasattr(value, 'get_fields_and_field_types')


def _lines(msg, indent):
    pad = '  ' * indent
    out = []
    for field in msg.get_fields_and_field_types():
        value = getattr(msg, field)
        if _is_message(value):
            out.append(f'{pad}{field}:')
            out.extend(_lines(value, indent + 1))
        elif isinstance(value, (list, tuple)) or hasattr(value, 'tolist'):
            items = value.tolist() if hasattr(value, 'tolist') else list(value)
            if not items:
                out.append(f'{pad}{field}: []')
            elif _is_message(items[0]):
                out.append(f'{pad}{field}:')
                for item in items:
                    sub = _lines(item, indent + 1)
                    sub[0] = f'{pad}- ' + sub[0].lstrip()
                    out.extend(sub)
            else:
                out.append(f'{pad}{field}:')
                out.extend(f'{pad}- {_scalar(item)}' for item in items)
        else:
            out.append(f'{pad}{field}: {_scalar(value)}')
    return out


def message_to_yaml(msg):
    """Return ``msg`` as block YAML, one field per line, like ``ros2 topic echo``."""
    return '\n'.join(_lines(msg, 0)) + '\n'
