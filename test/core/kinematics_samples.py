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
DH tables and references shared by the kinematics tests (test_kinematics_*.py).

The published tables are written here independently of the preset files; the chain product
of elementary matrices is the textbook one, never the walk of pose_tools.
"""

import math

import numpy as np
from scipy.spatial.transform import Rotation


PI = math.pi
HALF_PI = math.pi / 2

# The published tables, written here independently of the preset files.
UR5E = {  # Universal Robots, "DH parameters for calculations of kinematics and dynamics"
    'a': [0.0, -0.425, -0.3922, 0.0, 0.0, 0.0],
    'd': [0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996],
    'alpha': [HALF_PI, 0.0, 0.0, HALF_PI, -HALF_PI, 0.0]}
PANDA = {  # Franka documentation, "Denavit-Hartenberg parameters" (Craig's convention)
    'a': [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088, 0.0],
    'd': [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0, 0.107],
    'alpha': [0.0, -HALF_PI, HALF_PI, HALF_PI, -HALF_PI, HALF_PI, HALF_PI, 0.0]}
L1, L2, L3 = 0.5, 0.4, 0.3      # three_link preset lengths


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def trans(x=0.0, y=0.0, z=0.0):
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def textbook_frames(params, q):
    """Return [frame after link 1, ..., after link n, end effector] by elementary products."""
    T = np.array(params.get('base_transform', np.eye(4)), dtype=float)
    frames, j = [], 0
    for i, kind in enumerate(params['joint_types']):
        theta, d = params['theta'][i], params['d'][i]
        if kind == 'revolute':
            theta += q[j]
        if kind == 'prismatic':
            d += q[j]
        j += kind != 'fixed'
        a, alpha = params['a'][i], params['alpha'][i]
        if params.get('convention', 'standard') == 'standard':
            A = rot_z(theta) @ trans(z=d) @ trans(x=a) @ rot_x(alpha)
        else:
            A = rot_x(alpha) @ trans(x=a) @ rot_z(theta) @ trans(z=d)
        T = T @ A
        frames.append(T)
    frames.append(T @ np.array(params.get('tool_transform', np.eye(4)), dtype=float))
    return np.array(frames)


def random_rigid(rng, scale=1.0):
    T = np.eye(4)
    T[:3, :3] = Rotation.random(random_state=rng).as_matrix()
    T[:3, 3] = rng.uniform(-scale, scale, 3)
    return T
