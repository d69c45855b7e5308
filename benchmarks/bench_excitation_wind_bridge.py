"""Throughput of the wind + aero + deck-motion excitation for one 0.1-s policy step (20 samples of 5 ms).

Prints the median time per policy step over repeats, per vehicle, and the ratio to N = 1.
Run: .venv/bin/python benchmarks/bench_excitation_wind_bridge.py
"""

from __future__ import annotations

import time

import numpy as np
from kinetosis.envs.world.aero import aero_loads, interpolate_coefficients, load_aero
from kinetosis.envs.world.bridge import DeckMotionGenerator, load_bridge
from kinetosis.envs.world.storms import load_storm
from kinetosis.envs.world.wind import WindModel

DT, SAMPLES, REPEATS = 0.005, 20, 60
BUS = dict(frontal_area=8.23, wheelbase=8.375, cog_to_front_axle=4.4103, cog_height=1.1725, cog_above_roll_axis=0.6645)


def one_step(wind: WindModel, deck: DeckMotionGenerator, coach, position: np.ndarray, speed: np.ndarray) -> None:
    """The excitation work of one policy step: deck motion at two axles, wind, coefficients and loads."""
    axles = position[:, None, None] + speed[:, None, None] * DT * np.arange(SAMPLES)[None, :, None]
    axles = axles - np.array([0.0, 8.375])
    motion = deck.step(axles, along_deck_speed=speed)
    sample = wind.sample(
        np.full_like(speed, np.pi / 2), speed, SAMPLES, deck_lateral_velocity=motion.velocity[:, :, 0, 0]
    )
    aero_loads(interpolate_coefficients(coach, sample.yaw_angle), sample.relative_speed, 1.25, **BUS)


def main() -> None:
    storm, bridge, coach = load_storm("1_year"), load_bridge("bjornafjorden"), load_aero("coach")
    baseline = None
    print(f"{'N':>5} {'ms/step':>9} {'us/vehicle-step':>16} {'x N=1':>7}")
    for n in (1, 16, 64, 256):
        rng = np.random.default_rng(0)
        wind, deck = WindModel(storm, n, DT, rng), DeckMotionGenerator(bridge, storm, n, DT, rng)
        position, speed = np.full(n, 100.0), np.full(n, 22.0)
        times = []
        for _ in range(REPEATS):
            start = time.perf_counter()
            one_step(wind, deck, coach, position, speed)
            times.append(time.perf_counter() - start)
            position = position + speed * DT * SAMPLES
        median = float(np.median(times))
        baseline = baseline or median
        print(f"{n:>5} {median * 1e3:>9.3f} {median / n * 1e6:>16.1f} {median / baseline:>7.1f}")


if __name__ == "__main__":
    main()
