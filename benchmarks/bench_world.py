"""World excitation cost per vehicle-step: route query and road elevation at the wheels.

One vehicle-step = one 0.1-s policy step = 20 physics samples at 5 ms. Each case is a (name, setup) pair in
:data:`CASES`; ``setup(n_vehicles)`` returns a callable that runs one policy step for the whole batch. Other
world parts (wind, bridge deck) add their own cases to the list. Prints the median over repeats in µs per
vehicle-step.

Run: ``.venv/bin/python benchmarks/bench_world.py [--vehicles 256] [--steps 200] [--repeats 5]``
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np
from kinetosis.envs.world.road import RoadProfile
from kinetosis.envs.world.route import load_route

PHYSICS_DT = 0.005  # s
SAMPLES_PER_STEP = 20  # 0.1-s policy step
WHEELBASE = 8.375  # m, bus (vehicle_bridge_params.md §4.2)
SPEED = 25.0  # m/s, mean; vehicles spread ±20 %


def _positions(n_vehicles: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(0)
    start = rng.uniform(20.0, 1000.0, n_vehicles)
    speed = SPEED * rng.uniform(0.8, 1.2, n_vehicles)
    return start, speed


def route_query_case(n_vehicles: int) -> Callable[[], None]:
    """Route state at the front axle for all 20 samples of the step."""
    route = load_route("bjornafjorden")
    start, speed = _positions(n_vehicles)
    clock = {"step": 0}
    offsets = PHYSICS_DT * np.arange(SAMPLES_PER_STEP)

    def step() -> None:
        t = clock["step"] * SAMPLES_PER_STEP * PHYSICS_DT + offsets
        route.query(start[:, None] + speed[:, None] * t[None, :])
        clock["step"] += 1

    return step


def road_elevation_case(n_vehicles: int) -> Callable[[], None]:
    """Left/right elevation and slope at both axles (4 wheels) for all 20 samples, chunk refreshes included."""
    route = load_route("bjornafjorden")
    profile = RoadProfile(route, n_vehicles, track_width=2.0, seed=0)
    start, speed = _positions(n_vehicles)
    clock = {"step": 0}
    offsets = PHYSICS_DT * np.arange(SAMPLES_PER_STEP)

    def step() -> None:
        t = clock["step"] * SAMPLES_PER_STEP * PHYSICS_DT + offsets
        front = start[:, None] + speed[:, None] * t[None, :]
        profile.elevation(np.concatenate([front, front - WHEELBASE], axis=1))
        clock["step"] += 1

    return step


def route_and_road_case(n_vehicles: int) -> Callable[[], None]:
    """Both of the above: the road + route part of one policy step."""
    query, road = route_query_case(n_vehicles), road_elevation_case(n_vehicles)

    def step() -> None:
        query()
        road()

    return step


CASES: list[tuple[str, Callable[[int], Callable[[], None]]]] = [
    ("route query (front axle, 20 samples)", route_query_case),
    ("road elevation (4 wheels, 20 samples)", road_elevation_case),
    ("route + road", route_and_road_case),
]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--vehicles", type=int, default=256)
    parser.add_argument("--steps", type=int, default=200, help="policy steps per repeat (200 = 20 s, 500 m)")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print(f"N = {args.vehicles} vehicles, {args.steps} policy steps per repeat, median of {args.repeats}")
    for name, setup in CASES:
        timings = []
        for _ in range(args.repeats):
            step = setup(args.vehicles)
            step()  # first step fills the chunk windows; steady state is what an episode pays
            begin = time.perf_counter()
            for _ in range(args.steps):
                step()
            timings.append((time.perf_counter() - begin) / (args.steps * args.vehicles))
        print(f"  {name:40s} {1e6 * np.median(timings):8.2f} µs per vehicle-step")


if __name__ == "__main__":
    main()
