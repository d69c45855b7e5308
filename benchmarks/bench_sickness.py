"""Per-policy-step cost of the sickness meters at environment scale.

Prints the median wall time (µs) per 0.1-s policy step, over repeats, for the 6-DOF SVC meter at
N = 256 vehicles × 4 occupants with 20 physics samples per step (dt = 5 ms): numba kernel and the numpy
reference path, and their ratio; and for the occupant-point kinematics that feed it (seat, backrest and
floor point of each occupant, the same 20 substeps). Run: ``.venv/bin/python benchmarks/bench_sickness.py``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from kinetosis.envs.occupants.points import OccupantPoint, OccupantPoints, occupant_motion
from kinetosis.envs.sickness.svc import SVCMeter, load_svc_parameters
from kinetosis.envs.vehicles.protocol import ChassisOutputs


def median_step_us(meter: SVCMeter, omega: np.ndarray, f: np.ndarray, repeats: int) -> float:
    """Median µs of one ``meter.update`` over ``repeats`` calls (after one warm-up call)."""
    meter.update(omega, f)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        meter.update(omega, f)
        times.append(time.perf_counter() - start)
    return 1e6 * float(np.median(times))


def median_kinematics_us(n_vehicles: int, n_occupants: int, n_samples: int, repeats: int) -> float:
    """Median µs of one :func:`occupant_motion` call on (N, k) substep outputs, 3 points per occupant."""
    rng = np.random.default_rng(1)
    lead = (n_vehicles, n_samples)
    vectors = {name: rng.standard_normal((*lead, 3)) for name in ("accel_cog", "angular_velocity",
                                                                     "angular_acceleration")}
    outputs = ChassisOutputs(
        speed=np.full(lead, 20.0), lateral_velocity=np.zeros(lead), yaw_rate=vectors["angular_velocity"][..., 2],
        roll=0.02 * rng.standard_normal(lead), pitch=0.02 * rng.standard_normal(lead),
        seat_heave=np.zeros((*lead, n_occupants)), seat_heave_accel=rng.standard_normal((*lead, n_occupants)),
        wheel_loads=np.zeros((*lead, 4)), slip_angles=np.zeros((*lead, 2)), **vectors,
    )
    points = OccupantPoints.from_configs([
        OccupantPoint(name=f"{seat} {surface}", position=(float(seat), 0.5, height), surface=surface,
                      seat=seat if surface == "seat" else None)
        for seat in range(n_occupants)
        for surface, height in (("seat", 0.4), ("backrest", 0.8), ("floor", -0.1))
    ])
    occupant_motion(outputs, points)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        occupant_motion(outputs, points)
        times.append(time.perf_counter() - start)
    return 1e6 * float(np.median(times))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vehicles", type=int, default=256)
    parser.add_argument("--occupants", type=int, default=4)
    parser.add_argument("--samples", type=int, default=20, help="physics samples per policy step")
    parser.add_argument("--dt", type=float, default=0.005, help="physics sample step [s]")
    parser.add_argument("--repeats", type=int, default=50)
    args = parser.parse_args()

    rng = np.random.default_rng(0)
    shape = (args.vehicles, args.occupants)
    omega = 0.2 * rng.standard_normal((*shape, args.samples, 3))
    f = np.array([0.0, 0.0, 9.81]) + rng.standard_normal((*shape, args.samples, 3))
    params = load_svc_parameters("svc_in1")
    compiled = median_step_us(SVCMeter(params, shape, args.dt), omega, f, args.repeats)
    reference = median_step_us(SVCMeter(params, shape, args.dt, use_compiled=False), omega, f,
                               max(3, args.repeats // 10))
    members = args.vehicles * args.occupants
    print(f"SVC meter, {args.vehicles} vehicles x {args.occupants} occupants, {args.samples} samples/step "
          f"(dt {args.dt * 1e3:g} ms)")
    print(f"  numba kernel : {compiled:10.1f} us/step  ({1e3 * compiled / (members * args.samples):.1f} ns "
          f"per occupant-sample)")
    print(f"  numpy path   : {reference:10.1f} us/step")
    print(f"  numpy / numba: {reference / compiled:10.1f} x")
    kinematics = median_kinematics_us(args.vehicles, args.occupants, args.samples, args.repeats)
    print(f"occupant_motion, {args.vehicles} vehicles x {3 * args.occupants} points x {args.samples} substeps: "
          f"{kinematics:10.1f} us/step")


if __name__ == "__main__":
    main()
