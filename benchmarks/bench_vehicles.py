"""Vehicle throughput: vehicle-substeps per second at the physics step dt = 5 ms (one core).

Run: ``.venv/bin/python benchmarks/bench_vehicles.py [--repeats 5] [--clock cpu]``. Each case runs
``calls`` calls of ``substeps`` with ``steps`` substeps each (the env runs 20 per 0.1-s policy step;
``steps/call`` 1 calls ``substep``) on random road and steering inputs, and prints the median over
repeats beside its target. ``--clock cpu`` times with this thread's CPU time instead of the wall
clock, so that on a shared machine the figure is the cost on one core, not the share of it this
process got. Add a row to ``CASES`` for another vehicle (any object with the ``VehicleModel`` protocol).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from kinetosis.envs.vehicles.bus import Bus
from kinetosis.envs.vehicles.car import CarModel
from kinetosis.envs.vehicles.protocol import ChassisInputs

DT = 0.005


@dataclass(frozen=True)
class Case:
    """One benchmark row: a vehicle factory, a batch size and a throughput target."""

    name: str
    make_vehicle: Callable
    n_vehicles: int
    steps: int  # substeps per call
    target: float  # vehicle-substeps per second
    path: str = "compiled"  # "compiled" (substeps) or "numpy" (reference_substeps, where the model has one)


CASES = [
    Case("bus", Bus.from_config, 1, 20, 50_000),
    Case("bus", Bus.from_config, 64, 20, 1_000_000),
    Case("bus", Bus.from_config, 256, 20, 1_000_000),
    Case("bus", Bus.from_config, 1, 1, 50_000),
    Case("bus", Bus.from_config, 256, 20, 1_000_000, path="numpy"),
    Case("car", CarModel.from_config, 1, 20, 50_000),
    Case("car", CarModel.from_config, 256, 20, 1_000_000),
    Case("car", CarModel.from_config, 1, 1, 50_000),
    Case("car", CarModel.from_config, 256, 1, 1_000_000),
    Case("car", CarModel.from_config, 256, 20, 1_000_000, path="numpy"),
]


def random_inputs(vehicle, n, steps, rng) -> ChassisInputs:
    inputs = ChassisInputs.zeros(n, vehicle.n_axles, vehicle.n_wheels, steps=steps)
    inputs.steer[:] = rng.normal(scale=0.02, size=(n, steps))
    inputs.axle_force_x[:] = rng.normal(scale=5e3, size=inputs.axle_force_x.shape)
    inputs.road_z[:] = rng.normal(scale=5e-3, size=inputs.road_z.shape)
    inputs.road_zdot[:] = rng.normal(scale=5e-2, size=inputs.road_zdot.shape)
    return inputs


def measure(case: Case, repeats: int, seconds: float, clock: Callable[[], float] = time.perf_counter) -> float:
    vehicle = case.make_vehicle()
    rng = np.random.default_rng(0)
    inputs = random_inputs(vehicle, case.n_vehicles, case.steps, rng)
    state = vehicle.initial_state(case.n_vehicles, 20.0)
    if case.steps == 1 and case.path == "compiled":
        single = ChassisInputs(**{name: value[:, 0] for name, value in vars(inputs).items()})

        def call(state):
            return vehicle.substep(state, single, DT)[0]
    else:
        run = vehicle.substeps if case.path == "compiled" else vehicle.reference_substeps

        def call(state):
            return run(state, inputs, DT, case.steps)[0]

    state = call(state)  # compile / warm caches
    calls = 1
    while True:  # calibrate the number of calls to about `seconds` per repeat
        start = clock()
        for _ in range(calls):
            call(state)
        elapsed = clock() - start
        if elapsed > seconds / 4:
            break
        calls *= 4
    calls = max(1, int(calls * seconds / elapsed))
    rates = []
    for _ in range(repeats):
        start = clock()
        for _ in range(calls):
            call(state)
        rates.append(calls * case.steps * case.n_vehicles / (clock() - start))
    return float(np.median(rates))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--seconds", type=float, default=0.5, help="time per repeat [s]")
    parser.add_argument("--clock", choices=("wall", "cpu"), default="wall",
                        help="wall clock, or this thread's CPU time (the cost on one core of a shared machine)")
    args = parser.parse_args()
    clock = time.perf_counter if args.clock == "wall" else time.thread_time
    print(f"clock: {args.clock}")
    print(f"{'vehicle':<10}{'path':<10}{'N':>6}{'steps/call':>12}{'substeps/s':>16}{'target':>14}{'ratio':>8}")
    for case in CASES:
        rate = measure(case, args.repeats, args.seconds, clock)
        print(f"{case.name:<10}{case.path:<10}{case.n_vehicles:>6}{case.steps:>12}{rate:>16,.0f}{case.target:>14,.0f}"
              f"{rate / case.target:>8.2f}")


if __name__ == "__main__":
    main()
