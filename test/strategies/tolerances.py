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
Every tolerance of the shared properties, each defined once (absolute unless named RTOL).

The core tests (test/core) and the node tests (test/reliability, ``make fuzz``) take their
tolerances from here, so a tolerance is changed in one place for all of them.
"""

#: One float64 formula against another exact one (round-off of a few operations).
EXACT = 1e-12
#: The same value through a chain of operations on moderate inputs: the orthonormality of an
#: output rotation, a pose read back from its message, a composed or inverted transform.
CHAINED = 1e-9
#: Angles (Euler, axis-angle, rotation vector) read back into a matrix: atan2 / acos round-off.
ANGLES = 1e-8
#: Euler angles within the core's gimbal-lock tolerance (1e-7) of the lock, where the third
#: angle is set to 0 by design: the read-back matrix is off by about that much.
GIMBAL = 1e-6
#: A matrix accepted as a rotation within the core's acceptance tolerance (1e-6) is answered as
#: given: its orthonormality and every read-back are off by up to about 3 times that.
MATRIX_ECHO = 3e-6
#: A result of the nodes against an independent reference (scipy) on any input the strategies
#: make that is moderate and well conditioned (an SVD, a normalized quaternion of 1e-3).
REFERENCE = 1e-6
#: Pixels computed two ways (projection against K by hand), in pixels.
PIXEL = 1e-6
#: Relative tolerance of values proportional to large inputs (depths, pixels, poses).
RTOL = 1e-9
#: Relative tolerance of a value that is copied or computed by one operation.
RTOL_EXACT = 1e-12
#: An IK answer meets its tolerance: the solver's and the reference FK's round-off.
IK_POSITION = 1e-12
IK_ANGLE = 1e-9
