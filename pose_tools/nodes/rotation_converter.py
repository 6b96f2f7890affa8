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

"""Node ``rotation_converter``: the ``convert_rotation`` and ``compose_transforms`` services."""

import functools
import os

import numpy as np

from pose_tools import core
from pose_tools.core import InputError
from pose_tools.nodes.dds_profile import use_bundled_profile
from pose_tools.nodes.health import DiagnosticsTimer, Health
from pose_tools.nodes.limits import (check_parameter_sizes, declare_limits, remembered,
                                     SizeCheck)
from pose_tools.nodes.parameter_guard import guard_parameters
from pose_tools.nodes.running import run_node
from pose_tools.nodes.services import create_service
from pose_tools.nodes.text import brief
from pose_tools.ros_conversions import (fill_representations, fill_transform_msg,
                                        quaternions_from_msgs,
                                        rotations_translations_from_transform_msgs,
                                        vectors_from_msgs)
from pose_tools_interfaces.srv import ComposeTransforms, ConvertRotation

from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
import rclpy.node

#: Default of max_items: 20,000 quaternions (or transforms) are read, converted and answered
#: in about 0.5 s here (rclpy alone needs about 6 us per Quaternion message to read them).
DEFAULT_MAX_ITEMS = 20_000
INPUT_TYPES = (ConvertRotation.Request.QUATERNION, ConvertRotation.Request.MATRIX,
               ConvertRotation.Request.EULER, ConvertRotation.Request.AXIS_ANGLE,
               ConvertRotation.Request.ROTATION_VECTOR)


#: Request fields of the core's argument names, by input type (errors are renamed to them).
_REQUEST_FIELDS = {
    ConvertRotation.Request.QUATERNION: {'q_xyzw': 'quaternions'},
    ConvertRotation.Request.MATRIX: {'R': 'matrices', 'M': 'matrices'},
    ConvertRotation.Request.EULER: {'angles': 'euler_angles'},
    ConvertRotation.Request.AXIS_ANGLE: {'axis': 'axes', 'angle': 'angles'},
    ConvertRotation.Request.ROTATION_VECTOR: {'rotvec': 'rotation_vectors'},
}
#: Fields of geometry_msgs/Transform of the core's argument names.
_TRANSFORM_FIELDS = {'q_xyzw': 'rotation', 't': 'translation'}


def _per_item(values, width, field):
    """Reshape a flat list into (N, width), rejecting a length that is not a multiple."""
    values = np.asarray(values, dtype=np.float64)
    if values.size % width:
        raise ValueError(f'{field} has {values.size} values; expected {width} per rotation')
    return values.reshape(-1, width)


def representations_of_request(request, sequence):
    """
    Return the core's ``Representations`` (arrays) of a ``ConvertRotation`` request.

    Quaternions go to the core in one call; every other input becomes (N, 3, 3) matrices
    first. Raises ``ValueError`` naming the field (and item) of invalid input.
    """
    if request.input_type == ConvertRotation.Request.QUATERNION:
        return core.representations_from_quaternion(quaternions_from_msgs(request.quaternions),
                                                    sequence, request.degrees)
    return core.representations_from_matrix(matrices_from_request(request, sequence), sequence,
                                            request.degrees)


def matrices_from_request(request, sequence):
    """
    Return the (N, 3, 3) matrices of a ``ConvertRotation`` request of any input but quaternions.

    Matrices given as input are returned as they are: ``representations_from_matrix``
    validates them. Raises ``ValueError`` naming the field (and item) of invalid input.
    """
    kind = request.input_type
    if kind == ConvertRotation.Request.MATRIX:
        matrices = _per_item(request.matrices, 9, 'matrices').reshape(-1, 3, 3)
        if request.orthonormalize:
            return core.nearest_rotation_matrix(matrices)
        return matrices
    if kind == ConvertRotation.Request.EULER:
        angles = _per_item(request.euler_angles, 3, 'euler_angles')
        return core.matrix_from_euler(angles, sequence, degrees=request.degrees)
    if kind == ConvertRotation.Request.AXIS_ANGLE:
        if len(request.axes) != len(request.angles):
            raise ValueError(f'axes has {len(request.axes)} entries but angles has '
                             f'{len(request.angles)}; give one angle per axis')
        return core.matrix_from_axis_angle(vectors_from_msgs(request.axes),
                                           np.asarray(request.angles, dtype=np.float64),
                                           degrees=request.degrees)
    if kind == ConvertRotation.Request.ROTATION_VECTOR:
        return core.matrix_from_rotation_vector(vectors_from_msgs(request.rotation_vectors))
    raise ValueError(f'unknown input_type {kind!r}; expected one of {", ".join(INPUT_TYPES)}')


@functools.lru_cache(maxsize=256)
def conventions_text(sequence, degrees):
    """Describe the conventions of a conversion answer (cached: 48 valid spellings, 2 units)."""
    unit = 'degrees' if degrees else 'radians'
    return (f'euler_sequence {core.describe_euler_sequence(sequence)}; Euler and axis angles in '
            f'{unit}, rotation vectors in radians; quaternions (x, y, z, w), unit, w >= 0; '
            'matrices 3x3 row-major, active rotations of column vectors')


def compose_request(request):
    """Return the 4x4 composition of a ``ComposeTransforms`` request."""
    count = len(request.transforms)
    invert = list(request.invert)
    if invert and len(invert) != count:
        raise ValueError(f'invert has {len(invert)} flags for {count} transforms; give none '
                         'or one per transform')
    rotations, translations = rotations_translations_from_transform_msgs(request.transforms)
    try:
        matrices = core.transform_from_quaternion(rotations, translations)
    except InputError as err:
        raise _first_bad_transform(rotations, translations) or err from None
    for index, flag in enumerate(invert):
        if flag:
            matrices[index] = core.invert_transform(matrices[index])
    # Up front: a translation beyond MAX_COORDINATE could overflow the composition.
    bound = core.MAX_COORDINATE
    try:
        core.check_range(matrices[:, :3, 3], -bound, bound, 'translation', 'm', batch=True)
    except InputError as err:
        field = f'transforms[{err.index or 0}].{err.field}'
        raise InputError(field, err.problem) from None
    # Made from quaternions (and inverted): rotations by construction, not checked again.
    return core.compose_transforms(matrices, fixed_frame=request.fixed_frame, check=False)


def _first_bad_transform(rotations, translations):
    """Return the InputError of the first invalid transform (rotation, then translation)."""
    for index, (rotation, translation) in enumerate(zip(rotations, translations)):
        try:
            core.transform_from_quaternion(rotation, translation)
        except InputError as err:
            field = _TRANSFORM_FIELDS.get(err.field, err.field)
            return InputError(f'transforms[{index}].{field}', err.problem, index)
    return None


class RotationConverter(rclpy.node.Node):
    """Rotation conversion and transform composition services."""

    def __init__(self):
        super().__init__('rotation_converter')
        self.health = Health(self)
        guard_parameters(self, self.health, self._check_parameters)
        self.declare_parameter(
            'default_euler_sequence', 'xyz', ParameterDescriptor(
                description='Euler sequence used when a request leaves euler_sequence empty '
                            '(scipy spelling "xyz"/"ZYZ" or tf spelling "sxyz"/"rzyz").'))
        self._remembered = remembered(self, ('default_euler_sequence',))  # read per request
        declare_limits(self, DEFAULT_MAX_ITEMS)
        create_service(self, ConvertRotation, 'convert_rotation', self._convert, self.health,
                       SizeCheck(ConvertRotation.Request, {'matrices': 9, 'euler_angles': 3}))
        create_service(self, ComposeTransforms, 'compose_transforms', self._compose,
                       self.health, SizeCheck(ComposeTransforms.Request))
        self.diagnostics = DiagnosticsTimer(self, self.health, lambda: self.health.status(
            'services', 'ok'))
        self.get_logger().info('rotation_converter ready: convert_rotation, compose_transforms')

    def _check_parameters(self, parameters):
        try:
            check_parameter_sizes(self, parameters)
        except InputError as err:
            return SetParametersResult(successful=False, reason=str(err))
        for parameter in parameters:
            if parameter.name == 'default_euler_sequence':
                try:
                    core.parse_euler_sequence(parameter.value)
                except InputError as err:
                    return SetParametersResult(successful=False, reason=brief(
                        err.renamed('default_euler_sequence'), 1000))
        return SetParametersResult(successful=True)

    def _convert(self, request, response):
        sequence = request.euler_sequence or self._remembered['default_euler_sequence']
        try:
            core.parse_euler_sequence(sequence)
            result = representations_of_request(request, sequence)
        except InputError as err:
            fields = dict(_REQUEST_FIELDS.get(request.input_type, {}), seq='euler_sequence')
            raise err.renamed(fields.get(err.field, err.field)) from None
        fill_representations(response, result)
        response.conventions = conventions_text(sequence, request.degrees)
        response.message = f'converted {len(response.angles)} rotation(s)'

    def _compose(self, request, response):
        # Finite by the range check: N rotations and translations within MAX_COORDINATE (1e12
        # m) compose to translations within N * 1e12 m, far below overflow for any N.
        matrix = compose_request(request)
        fill_transform_msg(response.transform, matrix)  # the response's own messages
        response.matrix = matrix.reshape(16)  # float64[16] takes the array (copied whole)
        response.message = f'composed {len(request.transforms)} transform(s)'


def main(args=None):
    """Run the ``rotation_converter`` node, on pose_tools' Fast DDS profile (see dds_profile)."""
    run_node(RotationConverter, args, use_bundled_profile(os.environ))


if __name__ == '__main__':
    main()
