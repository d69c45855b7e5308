"""Extra cost of the sickness meters per policy step: ``.venv/bin/python benchmarks/bench_sickness.py``.

Times ``DriveSimulation.step`` (baseline driver, 0.1-s policy step, 20 physics samples, 4 occupants) with the
meters off and with each configuration of ``ScenarioConfig.sickness`` on, and prints the median time per
vehicle-step and its ratio to the meters-off step. Each configuration runs ``--repeats`` blocks of ``--steps``
steps after a warm-up (compilation, camera cache); the median is over blocks.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from kinetosis.envs.bus_bridge import bus_scenario
from kinetosis.envs.car_route import car_scenario
from kinetosis.envs.drive import DriveSimulation

CONFIGURATIONS = {
    "off": {},
    "svc seat_fixed": {"svc": {"motion_source": "seat_fixed"}},
    "svc head_neck": {"svc": {"motion_source": "head_neck"}},
    "salter seat_fixed": {"salter": {}},
    "salter every 5": {"salter": {"vision_every": 5}},
    "both (svc head_neck, salter)": {"svc": {}, "salter": {}},
}


def seconds_per_vehicle_step(scenario, n: int, steps: int, repeats: int) -> float:
    """Median over blocks of the wall time of one policy step divided by N [s]."""
    simulation = DriveSimulation(scenario, n)
    simulation.reset(np.ones(n, dtype=bool), np.random.SeedSequence(0).spawn(n))
    for _ in range(10):
        simulation.step(simulation.baseline_action())
    blocks = []
    for _ in range(repeats):
        started = time.perf_counter()
        for _ in range(steps):
            simulation.step(simulation.baseline_action())
        blocks.append((time.perf_counter() - started) / (steps * n))
    return float(np.median(blocks))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=30, help="policy steps per block")
    parser.add_argument("--repeats", type=int, default=5, help="blocks per configuration")
    parser.add_argument("--batch", type=int, nargs="+", default=[1, 16], help="batch sizes N")
    args = parser.parse_args()
    envs = {"car (saloon, salter_provocation)": lambda sickness: car_scenario(sickness=sickness),
            "bus (bjornafjorden, 1-year storm)": lambda sickness: bus_scenario(sickness=sickness)}
    for env_name, make in envs.items():
        for n in args.batch:
            print(f"\n{env_name}, N = {n}: median us per vehicle-step ({args.repeats} x {args.steps} steps)")
            base = None
            for label, sickness in CONFIGURATIONS.items():
                cost = seconds_per_vehicle_step(make(sickness), n, args.steps, args.repeats)
                base = cost if base is None else base
                print(f"  {label:<30} {1e6 * cost:9.1f} us   x{cost / base:5.2f}   extra {1e6 * (cost - base):8.1f} us")


if __name__ == "__main__":
    main()
