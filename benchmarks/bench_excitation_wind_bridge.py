"""Throughput of the wind + aero + deck-motion excitation for one 0.1-s policy step (20 samples of 5 ms).

Prints, per batch size N, the median time per call over repeats of DeckMotionGenerator.step (2 axles),
WindModel.sample and the whole excitation step (deck, wind, aero coefficients and loads), the whole step per
vehicle, and its ratio to N = 1 (medians; means, which include the noise-block refills, beside them).
Targets at N = 256: deck ≤ 1.5 ms, wind ≤ 0.5 ms per call.
Run: .venv/bin/python benchmarks/bench_excitation_wind_bridge.py
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
from kinetosis.envs.world.aero import aero_loads, interpolate_coefficients, load_aero
from kinetosis.envs.world.bridge import DeckMotionGenerator, load_bridge
from kinetosis.envs.world.storms import load_storm
from kinetosis.envs.world.wind import WindModel

DT, SAMPLES, REPEATS = 0.005, 20, 120
BUS = dict(frontal_area=8.23, wheelbase=8.375, cog_to_front_axle=4.4103, cog_height=1.1725, cog_above_roll_axis=0.6645)


def median_and_mean_seconds(call: Callable[[], object]) -> tuple[float, float]:
    """Median and mean wall time of ``call`` over REPEATS runs, after one warm-up run (numba compilation).

    The mean includes the noise-block refills (one every few calls), which the median skips.
    """
    call()
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return float(np.median(times)), float(np.mean(times))


class Excitation:
    """The excitation work of one policy step for N bus-like vehicles crossing the deck at 22 m/s."""

    def __init__(self, n: int) -> None:
        storm, bridge = load_storm("1_year"), load_bridge("bjornafjorden")
        wind_seed, deck_seed = np.random.SeedSequence(0).spawn(2)
        self.wind = WindModel(storm, n, DT, wind_seed)
        self.deck = DeckMotionGenerator(bridge, storm, n, DT, deck_seed)
        self.coach = load_aero("coach")
        self.speed = np.full(n, 22.0)
        self.heading = np.full(n, np.pi / 2)
        self.position = np.full(n, 100.0)

    def deck_step(self):
        """Deck motion at two axles over the 20 samples, with the convective terms."""
        front = self.position[:, None] + self.speed[:, None] * DT * np.arange(SAMPLES)[None, :]
        self.position = self.position + self.speed * DT * SAMPLES
        return self.deck.step(front[:, :, None] - np.array([0.0, 8.375]), along_deck_speed=self.speed)

    def wind_sample(self):
        """Wind and relative wind over the 20 samples."""
        return self.wind.sample(self.heading, self.speed, SAMPLES)

    def one_step(self) -> None:
        """Deck, wind with the deck's sway, aero coefficients and loads."""
        motion = self.deck_step()
        sample = self.wind.sample(
            self.heading, self.speed, SAMPLES, deck_lateral_velocity=motion.velocity[:, :, 0, 0]
        )
        aero_loads(interpolate_coefficients(self.coach, sample.yaw_angle), sample.relative_speed, 1.25, **BUS)


def main() -> None:
    print("ms per call, median / mean over repeats; per-vehicle cost and ratio from the step's median")
    print(f"{'N':>5} {'deck':>15} {'wind':>15} {'step':>15} {'us/vehicle-step':>16} {'x N=1':>7}")
    baseline = None
    for n in (1, 16, 64, 256):
        excitation = Excitation(n)
        deck, wind, step = (
            median_and_mean_seconds(call)
            for call in (excitation.deck_step, excitation.wind_sample, excitation.one_step)
        )
        baseline = baseline or step[0]
        columns = " ".join(f"{median * 1e3:>7.3f}/{mean * 1e3:<7.3f}" for median, mean in (deck, wind, step))
        print(f"{n:>5} {columns} {step[0] / n * 1e6:>16.1f} {step[0] / baseline:>7.1f}")


if __name__ == "__main__":
    main()
