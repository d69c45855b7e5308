"""Learning benchmark (not part of the test run): train with the shipped configs and check the issue's targets.

Targets (each within 60 min of training on the 2-core machine):

* BusBridge, 1-year storm, speed control (``ppo_busbridge``): the trained policy's return beats the best
  constant speed (searched over 36-108 km/h) by >= 5 %; in the 2-year storm it never departs the lane or
  lifts a wheel over 20 evaluation episodes.
* CarRoute (``sac_carroute``) on ``carroute_salter`` and ``carroute_curvy``: >= 30 % lower seat MSDV (Wf,
  x, y and z combined) than the speed-limit driver at <= 10 % longer travel time, recovering >= 90 % of the
  braking energy the regen-first driver recovers.

Usage::

    .venv/bin/python benchmarks/learning.py                         # full budgets (up to ~60 min per target)
    .venv/bin/python benchmarks/learning.py --timesteps 2048 --episodes 2 --max-seconds 30   # tiny check
    .venv/bin/python benchmarks/learning.py --targets car --evaluate runs/benchmark/sac_carroute-seed0

``--budget-minutes`` (default 60) stops training when its wall-clock time is spent (the run keeps its final
model); ``--evaluate RUN`` skips training and evaluates a run folder (its final model, or the latest
checkpoint of an unfinished run).

It prints one table row per target with the seeds used, the measured numbers and whether the target is met.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from kinetosis.agents.controllers import make_baseline
from kinetosis.agents.sb3 import load_agent_config
from kinetosis.agents.search import best_constant_speed, run_episodes
from kinetosis.envs.drive import load_scenario
from kinetosis.envs.drive_env import build_scenario
from kinetosis.training.evaluate import load_run_policy
from kinetosis.training.train import train
from stable_baselines3.common.callbacks import BaseCallback


class WallClockBudget(BaseCallback):
    """Stop training once ``seconds`` of wall-clock time have passed (the issue's 60-minute budget)."""

    def __init__(self, seconds: float) -> None:
        super().__init__()
        self.seconds = seconds
        self.deadline = time.perf_counter() + seconds

    def _on_training_start(self) -> None:
        self.deadline = time.perf_counter() + self.seconds

    def _on_step(self) -> bool:
        return time.perf_counter() < self.deadline


def _scenario(name: str, max_seconds: float | None):
    base = load_scenario(name)
    return build_scenario(base, base, max_episode_seconds=max_seconds) if max_seconds else base


def _train(config_name: str, out: Path, timesteps: int | None, seed: int, max_seconds: float | None,
           budget_minutes: float, evaluate: Path | None) -> tuple:
    if evaluate is not None:
        return evaluate, float("nan")
    config = load_agent_config(config_name)
    updates = {"seed": seed, **({"n_timesteps": timesteps} if timesteps else {})}
    if max_seconds:
        updates["scenario_overrides"] = {**config.scenario_overrides, "max_episode_seconds": max_seconds}
    config = config.model_copy(update=updates)
    run_dir = out / f"{config_name}-seed{seed}"
    started = time.perf_counter()
    train(config, run_dir, progress_bar=False, callbacks=[WallClockBudget(60.0 * budget_minutes)])
    return run_dir, time.perf_counter() - started


def bus_target(out: Path, timesteps: int | None, episodes: int, seed: int, max_seconds: float | None,
               budget_minutes: float, evaluate: Path | None) -> list[str]:
    """Return vs the best constant speed (1-year storm) and failures in the 2-year storm."""
    run_dir, seconds = _train("ppo_busbridge", out, timesteps, seed, max_seconds, budget_minutes, evaluate)
    one_year = _scenario("busbridge_1yr_speed", max_seconds)
    eval_seeds = list(range(1000, 1000 + episodes))
    policy = load_run_policy(run_dir, one_year)
    trained = run_episodes(policy, one_year, episodes, eval_seeds)
    search = best_constant_speed(one_year, seeds=eval_seeds, progress=False)
    best = float(search.table["return"][list(search.speeds_kmh).index(search.best_speed_kmh)])
    gain = (trained.returns.mean() - best) / abs(best)
    two_year = _scenario("busbridge_2yr_speed", max_seconds)
    storm = run_episodes(load_run_policy(run_dir, two_year), two_year, 20, list(range(2000, 2020)))
    failures = int(np.isin(storm.reasons, ("lane_departure", "wheel_lift_off", "rollover")).sum())
    return [f"BusBridge 1-yr | train seed {seed}, eval seeds {eval_seeds[0]}..{eval_seeds[-1]} | {seconds:.0f} s | "
            f"return {trained.returns.mean():.3f} vs best constant {best:.3f} at {search.best_speed_kmh:g} km/h: "
            f"{100 * gain:+.1f} % (target >= +5 %) | {'met' if gain >= 0.05 else 'not met'}",
            f"BusBridge 2-yr | eval seeds 2000..2019 | | lane departures / lift-offs / rollovers: {failures} of 20 "
            f"(target 0) | {'met' if failures == 0 else 'not met'}"]


def car_target(out: Path, timesteps: int | None, episodes: int, seed: int, max_seconds: float | None,
               budget_minutes: float, evaluate: Path | None) -> list[str]:
    """Seat MSDV, travel time and regenerated energy against the speed-limit and regen-first drivers."""
    run_dir, seconds = _train("sac_carroute", out, timesteps, seed, max_seconds, budget_minutes, evaluate)
    rows = []
    eval_seeds = list(range(1000, 1000 + episodes))
    for name in ("carroute_salter", "carroute_curvy"):
        scenario = _scenario(name, max_seconds)
        trained = run_episodes(load_run_policy(run_dir, scenario), scenario, episodes, eval_seeds)
        limit = run_episodes(make_baseline("speed_limit", scenario), scenario, episodes, eval_seeds)
        regen = run_episodes(make_baseline("regen_first", scenario), scenario, episodes, eval_seeds)
        msdv_drop = 1.0 - trained.msdv.max(axis=1).mean() / limit.msdv.max(axis=1).mean()
        time_ratio = trained.travel_time.mean() / limit.travel_time.mean() - 1.0
        reference = regen.energy["regenerated"].mean()  # [J]
        recovered = trained.energy["regenerated"].mean() / reference if reference > 1e3 else float("nan")
        met = msdv_drop >= 0.30 and time_ratio <= 0.10 and recovered >= 0.90  # NaN (no braking) is not met
        rows.append(f"{name} | train seed {seed} ({seconds:.0f} s, trained on carroute_salter), eval seeds "
                    f"{eval_seeds[0]}..{eval_seeds[-1]} | MSDV -{100 * msdv_drop:.1f} % (>= 30 %), time "
                    f"{100 * time_ratio:+.1f} % (<= 10 %), regen {100 * recovered:.0f} % of regen-first (>= 90 %) | "
                    f"{'met' if met else 'not met'}")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n", 1)[0])
    parser.add_argument("--out", type=Path, default=Path("runs/benchmark"))
    parser.add_argument("--timesteps", type=int, help="override the configs' n_timesteps (tiny check)")
    parser.add_argument("--episodes", type=int, default=20, help="evaluation episodes (default 20)")
    parser.add_argument("--seed", type=int, default=0, help="training seed")
    parser.add_argument("--max-seconds", type=float, help="cap episodes (tiny check only)")
    parser.add_argument("--targets", nargs="+", choices=("bus", "car"), default=("bus", "car"))
    parser.add_argument("--budget-minutes", type=float, default=60.0, help="wall-clock training budget per target")
    parser.add_argument("--evaluate", type=Path, help="evaluate this run folder instead of training (one target)")
    args = parser.parse_args()
    if args.evaluate is not None and len(args.targets) != 1:
        parser.error("--evaluate takes one target (--targets bus or --targets car)")
    rows = []
    options = (args.out, args.timesteps, args.episodes, args.seed, args.max_seconds, args.budget_minutes, args.evaluate)
    if "bus" in args.targets:
        rows += bus_target(*options)
    if "car" in args.targets:
        rows += car_target(*options)
    print("target | seeds | training time | measured | result")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
