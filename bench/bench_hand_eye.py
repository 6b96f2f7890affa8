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
Hand-eye calibration: pose_tools (core and calibrate_hand_eye) against OpenCV, same samples.

Random eye-in-hand sets of 15 samples (a random camera within 0.1 m of the gripper, a random
target up to 1 m from the base, gripper rotations within 55 degrees of one, every pose then
given 1 mm and 0.1 degree of noise), calibrated by ``pose_tools.core.calibrate_hand_eye``
with each method and by ``cv2.calibrateHandEye`` with each of its five; the error is the
camera pose's against the truth (distance, angle), the time per calibration. The service:
``calibrate_hand_eye`` of a camera_projector process from an EventsExecutor client in this
process, against the core's time of the same sets. Writes bench/results/hand_eye.md.
"""

import math
import time

from bench_core import arguments, source_core, table, write_results
import numpy as np

SIZES = {'full': {'sets': 200, 'service': 100}, 'quick': {'sets': 4, 'service': 3}}
SAMPLES = 15
NOISE_M, NOISE_RAD = 1e-3, math.radians(0.1)
CLOSED_FORMS = ('tsai', 'park', 'horaud', 'andreff', 'daniilidis')


def rigid(rotation_vector, translation):
    from scipy.spatial.transform import Rotation
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(rotation_vector).as_matrix()
    T[:3, 3] = translation
    return T


def sample_set(rng, parent_frame_noise=False):
    """
    Return (T_base_gripper (N, 4, 4), T_camera_target (N, 4, 4), true T_gripper_camera).

    Each pose's noise: ``R exp(r)``, ``t + d`` (0.1 degree, 1 mm; the issue's model and the
    tests'), or with ``parent_frame_noise`` a rigid motion of the parent frame before it,
    ``N T``, whose rotation also moves the translation (by 1.7 mm at 1 m).
    """
    from scipy.spatial.transform import Rotation
    camera = rigid(Rotation.random(random_state=rng).as_rotvec(), rng.uniform(-0.1, 0.1, 3))
    target = rigid(Rotation.random(random_state=rng).as_rotvec(), rng.uniform(-1.0, 1.0, 3))
    centre = Rotation.random(random_state=rng)
    grippers = []
    for _ in range(SAMPLES):
        axis = rng.normal(size=3)
        turn = Rotation.from_rotvec(axis / np.linalg.norm(axis) * math.radians(
            rng.uniform(10.0, 55.0)))
        grippers.append(rigid((centre * turn).as_rotvec(), rng.uniform(-0.5, 0.5, 3)))
    grippers = np.array(grippers)
    targets = np.linalg.inv(grippers @ camera) @ target

    def noisy(T):
        N = rigid(rng.normal(0.0, NOISE_RAD, 3), rng.normal(0.0, NOISE_M, 3))
        if parent_frame_noise:
            return N @ T
        out = T.copy()
        out[:3, :3], out[:3, 3] = T[:3, :3] @ N[:3, :3], T[:3, 3] + N[:3, 3]
        return out
    return np.array([noisy(G) for G in grippers]), np.array([noisy(T) for T in targets]), camera


def errors(found, truth):
    """Return (distance m, angle rad) of a found camera pose from the true one (scipy's)."""
    from scipy.spatial.transform import Rotation
    angle = Rotation.from_matrix(truth[:3, :3].T @ found[:3, :3]).magnitude()
    return float(np.linalg.norm(found[:3, 3] - truth[:3, 3])), float(angle)


def ours(core, method):
    return lambda G, T: core.calibrate_hand_eye(G, T, method=method).camera_pose


def opencv(cv2, method):
    flag = getattr(cv2, f'CALIB_HAND_EYE_{method.upper()}')

    def solve(G, T):
        R, t = cv2.calibrateHandEye(G[:, :3, :3], G[:, :3, 3:], T[:, :3, :3], T[:, :3, 3:],
                                    method=flag)
        X = np.eye(4)
        X[:3, :3], X[:3, 3] = R, t.ravel()
        return X
    return solve


def measured(solve, sets):
    """Return (seconds per calibration, mean distance m, mean angle rad) over the sets."""
    times, found = [], []
    for G, T, truth in sets:
        begin = time.perf_counter()
        X = solve(G, T)
        times.append(time.perf_counter() - begin)
        found.append(errors(X, truth))
    found = np.array(found)
    return float(np.mean(times)), float(found[:, 0].mean()), float(found[:, 1].mean())


def service_times(sets):
    """Return seconds per calibrate_hand_eye call of a camera_projector process, one per set."""
    import os
    from bench_nodes import Bench, executable, start, stop
    from geometry_msgs.msg import Point, Pose, Quaternion
    from pose_tools_interfaces.srv import CalibrateHandEye
    from scipy.spatial.transform import Rotation

    def pose(T):
        x, y, z, w = Rotation.from_matrix(T[:3, :3]).as_quat().tolist()
        return Pose(position=Point(x=float(T[0, 3]), y=float(T[1, 3]), z=float(T[2, 3])),
                    orientation=Quaternion(x=x, y=y, z=z, w=w))
    namespace = f'/hand_eye_bench_{os.getpid()}'
    node = start([executable('camera_projector')], namespace)
    bench = Bench()
    try:
        requests = [CalibrateHandEye.Request(
            setup='eye_in_hand', gripper_poses=[pose(g) for g in G],
            target_poses=[pose(t) for t in T]) for G, T, _ in sets]
        times, answers = bench.calls(CalibrateHandEye, f'{namespace}/calibrate_hand_eye',
                                     requests, warmup=2)
        if not all(answer.success for answer in answers):
            raise SystemExit('bench: calibrate_hand_eye refused a sample set')
    finally:
        bench.close()
        stop(node)
    return np.array(times)


def method_table(core, cv2, sets):
    """Return the markdown table of every method and its OpenCV peer on the sets."""
    results, rows = {}, []
    for method in ('refined',) + CLOSED_FORMS:
        results[method] = measured(ours(core, method), sets)
        if method in CLOSED_FORMS:
            results[f'cv2 {method}'] = measured(opencv(cv2, method), sets)
    best = min(CLOSED_FORMS, key=lambda m: results[f'cv2 {m}'][1])
    for method in ('refined',) + CLOSED_FORMS:
        seconds, distance, angle = results[method]
        peer_name = f'cv2 {method if method != "refined" else best}'
        peer = results[peer_name]
        rows.append((f'pose_tools {method}' + (' (default)' if method == 'refined' else ''),
                     f'{seconds * 1e3:.2f}', f'{distance * 1e3:.3f}',
                     f'{math.degrees(angle):.4f}', peer_name, f'{peer[0] * 1e3:.2f}',
                     f'{peer[1] * 1e3:.3f}', f'{math.degrees(peer[2]):.4f}',
                     f'{seconds / peer[0]:.2f}x'))
    return table(('pose_tools method', 'ms', 'error (mm)', 'error (deg)', 'peer', 'peer ms',
                  'peer error (mm)', 'peer error (deg)', 'time vs peer'), rows)


def main(argv=None):
    args = arguments(__doc__.splitlines()[1], 'hand_eye.md', argv)
    sizes = SIZES['quick' if args.quick else 'full']
    core = source_core()
    import cv2
    began = time.perf_counter()
    rng = np.random.default_rng(2025)
    sets = [sample_set(rng) for _ in range(sizes['sets'])]
    parent_sets = [sample_set(rng, parent_frame_noise=True) for _ in range(sizes['sets'])]
    tables_text = [method_table(core, cv2, sets), method_table(core, cv2, parent_sets)]
    service = service_times(sets[:sizes['service']])
    core_times = [measured(ours(core, 'refined'), [s])[0] for s in sets[:sizes['service']]]
    text = '\n\n'.join([
        '## Hand-eye calibration',
        f'Generated by `bench/bench_hand_eye.py` in {time.perf_counter() - began:.0f} s. '
        + ' '.join(__doc__.split('\n\n')[1].split()),
        f'{len(sets)} sets of {SAMPLES} samples; means over the sets (the default is set '
        'against the OpenCV method of the smallest mean distance in this run).',
        "### Noise in each pose's own frame (`R exp(r)`, `t + d`: the tests' model)",
        tables_text[0],
        "### Noise as a motion of each pose's parent frame (`N T`: rotation noise moves the "
        'translation too)', tables_text[1], '### Through the service',
        f'`calibrate_hand_eye` service (default method, {len(service)} calls, one set each): '
        f'mean {service.mean() * 1e3:.2f} ms, median {np.median(service) * 1e3:.2f} ms; the '
        f'core on the same sets {np.mean(core_times) * 1e3:.2f} ms (the service adds '
        f'{(service.mean() - np.mean(core_times)) * 1e3:.2f} ms: the round trip and the '
        'messages).']) + '\n'
    write_results(args, 'hand_eye.md', text)


if __name__ == '__main__':
    main()
