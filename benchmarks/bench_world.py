"""World excitation cost per vehicle-step: route query, road elevation at the wheels, and the full query.

One vehicle-step = one 0.1-s policy step = 20 physics samples at 5 ms. Each case is a (name, setup) pair in
:data:`CASES`; ``setup(n_vehicles)`` returns a callable that runs one policy step for the whole batch. Other
world parts add their own cases to the list; "full excitation" is everything an env step asks of the world
(route, road under four wheels, bridge-deck motion at both axles, wind along the path and the aerodynamic
loads). Prints the median over repeats in µs per vehicle-step.

Run: ``.venv/bin/python benchmarks/bench_world.py [--vehicles 256] [--steps 200] [--repeats 5]``
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np
from kinetosis.envs.world.aero import aero_loads, interpolate_coefficients, load_aero
from kinetosis.envs.world.bridge import DeckMotionGenerator, load_bridge
from kinetosis.envs.world.road import RoadProfile
from kinetosis.envs.world.route import load_route
from kinetosis.envs.world.storms import load_storm
from kinetosis.envs.world.wind import WindModel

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


def full_excitation_case(n_vehicles: int) -> Callable[[], None]:
    """Route + road, plus deck motion at both axles, wind along the path and the coach's aero loads (1-year storm)."""
    route_and_road = route_and_road_case(n_vehicles)
    storm, bridge, coach = load_storm("1_year"), load_bridge("bjornafjorden"), load_aero("coach")
    wind_seed, deck_seed = np.random.SeedSequence(1).spawn(2)
    wind = WindModel(storm, n_vehicles, PHYSICS_DT, wind_seed)
    deck = DeckMotionGenerator(bridge, storm, n_vehicles, PHYSICS_DT, deck_seed)
    start, speed = _positions(n_vehicles)
    heading = np.full(n_vehicles, np.pi / 2)
    clock = {"step": 0}
    offsets = PHYSICS_DT * np.arange(SAMPLES_PER_STEP)

    def step() -> None:
        route_and_road()
        t = clock["step"] * SAMPLES_PER_STEP * PHYSICS_DT + offsets
        front = start[:, None] + speed[:, None] * t[None, :]
        motion = deck.step(front[:, :, None] - np.array([0.0, WHEELBASE]), along_deck_speed=speed)
        sample = wind.sample(heading, speed, SAMPLES_PER_STEP, deck_lateral_velocity=motion.velocity[:, :, 0, 0])
        aero_loads(interpolate_coefficients(coach, sample.yaw_angle), sample.relative_speed, 1.25,
                   frontal_area=8.23, wheelbase=WHEELBASE, cog_to_front_axle=4.4103, cog_height=1.1725,
                   cog_above_roll_axis=0.6645)
        clock["step"] += 1

    return step


CASES: list[tuple[str, Callable[[int], Callable[[], None]]]] = [
    ("route query (front axle, 20 samples)", route_query_case),
    ("road elevation (4 wheels, 20 samples)", road_elevation_case),
    ("route + road", route_and_road_case),
    ("full excitation (+ deck, wind, aero)", full_excitation_case),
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
