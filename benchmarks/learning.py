"""Learning benchmark v2 (not part of the test run): PPO and SAC against the baselines and the optimiser.

Targets (issue 13), each over 3 training seeds and evaluated on 20 held-out seeds (1000-1019; training uses the
configs' seeds, their EvalCallback 10 000 + seed), mean and 95 % interval over the training seeds:

* T1 car, ``carroute_salter`` (speed factor + steering + regen; ``ppo_carroute``, ``sac_carroute``): the worst
  occupant's seat MSDV (Wf; x, y, z) >= 15 % below the ``comfort`` baseline's at no more travel time than it
  (+1 % at most), >= 95 % of regen-first's recovered energy, no failure endings.
* T2 generalisation: the T1 policy, not retrained, on ``carroute_curvy`` (the route ``choice_short_curvy``) and on
  ``choice_long_smooth``: MSDV below the comfort baseline's at no more than its travel time.
* T3 bus, 2-year storm, speed factor + steering (``busbridge_2yr_steer``; ``ppo_busbridge``, ``sac_busbridge``): no
  lane departure or lift-off in 20 episodes; return at least the optimiser's best open-loop profile's; the worst
  occupant's lateral seat r.m.s. (Wd) >= 15 % below the speed-limit driver's at <= 5 % more travel time.
* T1-gentle: T1's criteria on ``carroute_salter_gentle`` (the reward preset ``gentle``), PPO and SAC with a
  behaviour-cloning warm start and DAgger rounds (``ppo_carroute_gentle``, ``sac_carroute_gentle``), and T2's on
  the routes ``choice_short_curvy`` and ``choice_long_smooth`` at the same prices; ``--driver-family`` measures what
  the speed channel can express there.
* T1-dagger: T1 and T2 as above (``carroute_salter``, ``balanced``), PPO and SAC from the DAgger clone of
  T1-gentle's demonstrator (``ppo_carroute_dagger``, ``sac_carroute_dagger``).
* T1-routes: T1-dagger's PPO trained on four more routes besides T1's, none of T2's (``ppo_carroute_routes``).
* T1-residual: T1 and T2 for PPO and SAC whose actions are residuals on T1-dagger's demonstrator, which they start as
  (``ppo_carroute_residual``, ``sac_carroute_residual``; ``kinetosis.agents.residual``).
* T1-residual-routes: T1-residual's PPO trained on T1-routes' four more routes (``ppo_carroute_residual_routes``).
* T1-wide: T1 and T2 on ``carroute_salter_wide`` (the speed channel's floor at 0.5 instead of 0.7), PPO as a residual
  on a comfort driver that ``--search-driver`` chose for T1's and T2's criteria on seeds none of the held-out ones
  (``ppo_carroute_residual_wide``).
* T1-wide-blind: T1-wide with the driver searched on two other routes instead of T2's, so that T2 judges routes
  neither the driver nor the policy has driven; PPO and SAC as its residual (``ppo_carroute_residual_wide_blind``,
  ``sac_carroute_residual_wide_blind``, SAC with its entropy coefficient starting at 0.01).
* For every scenario, the gap between the learned policy and the ``kinetosis optimize`` profile (same seeds).

Usage (each step skips what is already done in ``--out``, so an interrupted benchmark resumes, and a larger
``--timesteps`` extends finished runs from their last checkpoint)::

    python benchmarks/learning.py --prices                     # each preset's exchange rates on the scenarios
    python benchmarks/learning.py --optimize --out runs/learning   # the optimiser's profiles (yardstick)
    python benchmarks/learning.py --train --targets T1 --algos ppo --seeds 0 1 2 --out runs/learning
    python benchmarks/learning.py --report --out runs/learning    # evaluate every run, print the table
    python benchmarks/learning.py --driver-family 84 --targets T1-gentle --out runs/learning  # what the speed
                                                                   # channel can express, at gentle's prices
    python benchmarks/learning.py --driver-family 48 --family-seed 7 --targets T1-gentle --out runs/learning \\
      --around lateral_accel_max=1.14,lateral_jerk_max=0.36,accel_max=1.0,decel_max=1.9,planning_decel=0.7,jerk_max=0.3
                                      # a local search around the family's T1-meeting driver (the demonstrator
                                      # of *_carroute_gentle)
    python benchmarks/learning.py --optimize --train --report --targets T1-gentle --out runs/learning   # T1-gentle
    python benchmarks/learning.py --optimize --train --report --targets T1-dagger --out runs/learning   # T1-dagger
    python benchmarks/learning.py --driver-family 84 --targets T1-gentle --family-generalisation --out runs/learning
                                      # T2 for the drivers T1 could be cloned from
    python benchmarks/learning.py --t3-sources --out runs/learning   # where T3's lateral seat r.m.s. comes from
    python benchmarks/learning.py --train --report --targets T1-routes --out runs/learning   # T1-routes (T2 attempt)
    python benchmarks/learning.py --train --report --targets T1-residual --out runs/learning   # T1-residual
    python benchmarks/learning.py --train --report --targets T1-residual-routes --out runs/learning
    python benchmarks/learning.py --search-driver 24 --targets T1-wide --out runs/learning \\
  --around lateral_accel_max=1.27,lateral_jerk_max=0.38,accel_max=1.02,decel_max=1.83,planning_decel=0.68,jerk_max=0.28
                                      # CMA-ES over the comfort driver's limits for T1 and T2 (T1-wide's driver)
    python benchmarks/learning.py --optimize --train --report --targets T1-wide --out runs/learning   # T1-wide
    python benchmarks/learning.py --search-driver 9 --targets T1-wide-blind --out runs/learning \\
      --search-routes salter_circuit choice_rough_shortcut --around ...   # T1-wide-blind's driver (9
                                      # generations; the README also reports 24)
    python benchmarks/learning.py --optimize --train --report --targets T1-wide-blind --out runs/learning
    python benchmarks/learning.py --train --report --timesteps 4096 --episodes 2 --out /tmp/tiny   # a smoke run

Each training run writes ``benchmark.json`` beside its run folder with its wall-clock time and end-to-end rate
(env + learner, env-steps/s). The table rows are printed as markdown (the README's learning table).
"""

from __future__ import annotations

import argparse
import functools
import hashlib
import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from kinetosis.agents.controllers import driving_scenario, make_baseline
from kinetosis.agents.profile import profile_controller
from kinetosis.agents.sb3 import load_agent_config
from kinetosis.envs.comfort.weighting import WeightingFilter
from kinetosis.envs.config import atomic_write_text
from kinetosis.envs.drive import ScenarioConfig, load_scenario
from kinetosis.envs.drive_env import DriveVectorEnv, build_scenario
from kinetosis.envs.reward import REWARD_PRESETS, exchange_rates, load_reward_preset
from kinetosis.training.evaluate import load_run_policy
from kinetosis.training.optimize import OptimizeSettings, optimize
from kinetosis.training.train import train
from scipy import stats
from tqdm import tqdm

EVAL_SEEDS = list(range(1000, 1020))
"""The held-out evaluation seeds (``--episodes`` shortens the list, for smoke runs)."""
FAILURES = ("lane_departure", "wheel_lift_off", "rollover", "physics_blowup")
# the targets' thresholds (issue 13), as fractions: T1's MSDV cut against the comfort driver, its travel-time
# increase over it and its share of regen-first's energy; T3's lateral r.m.s. cut against the speed-limit driver and
# its travel-time increase (T2 asks for any cut at no increase)
T1_MSDV_CUT, T1_TIME_MAX, T1_REGEN_MIN = 0.15, 0.01, 0.95
T3_LATERAL_CUT, T3_TIME_MAX = 0.15, 0.05


@dataclass(frozen=True)
class Target:
    """One benchmark target: the configs that train it and the scenario it is judged on."""

    configs: dict[str, str]  # algo -> agent config name
    scenario: str
    generalisation: tuple[str, ...] = ()  # scenarios the policy is also judged on, not retrained


TARGETS = {
    "T1": Target({"ppo": "ppo_carroute", "sac": "sac_carroute"}, "carroute_salter",
                 generalisation=("carroute_curvy", "carroute_salter:choice_long_smooth")),
    # T1's criteria at the reward preset gentle, PPO with a behaviour-cloning warm start
    "T1-gentle": Target({"ppo": "ppo_carroute_gentle", "sac": "sac_carroute_gentle"}, "carroute_salter_gentle",
                        generalisation=("carroute_salter_gentle:choice_short_curvy",
                                        "carroute_salter_gentle:choice_long_smooth")),
    # T1 itself (balanced), PPO and SAC from the DAgger clone of T1-gentle's demonstrator
    "T1-dagger": Target({"ppo": "ppo_carroute_dagger", "sac": "sac_carroute_dagger"}, "carroute_salter",
                        generalisation=("carroute_curvy", "carroute_salter:choice_long_smooth")),
    # T1-dagger's PPO trained on four more routes (none of T2's): does the clone then generalise?
    "T1-routes": Target({"ppo": "ppo_carroute_routes"}, "carroute_salter",
                        generalisation=("carroute_curvy", "carroute_salter:choice_long_smooth")),
    # T1 and T2 for policies that correct T1-dagger's demonstrator instead of cloning it (kinetosis.agents.residual)
    "T1-residual": Target({"ppo": "ppo_carroute_residual", "sac": "sac_carroute_residual"}, "carroute_salter",
                          generalisation=("carroute_curvy", "carroute_salter:choice_long_smooth")),
    # T1-residual's PPO trained on four more routes (none of T2's), as T1-routes is T1-dagger's
    "T1-residual-routes": Target({"ppo": "ppo_carroute_residual_routes"}, "carroute_salter",
                                 generalisation=("carroute_curvy", "carroute_salter:choice_long_smooth")),
    # T1 and T2 with the speed channel's floor at 0.5, PPO as a residual on a driver searched for both targets
    "T1-wide": Target({"ppo": "ppo_carroute_residual_wide"}, "carroute_salter_wide",
                      generalisation=("carroute_salter_wide:choice_short_curvy",
                                      "carroute_salter_wide:choice_long_smooth")),
    # T1-wide with a driver searched on two other routes (none of T2's): T2 as a test on unseen routes
    "T1-wide-blind": Target({"ppo": "ppo_carroute_residual_wide_blind", "sac": "sac_carroute_residual_wide_blind"},
                            "carroute_salter_wide", generalisation=("carroute_salter_wide:choice_short_curvy",
                                                                    "carroute_salter_wide:choice_long_smooth")),
    "T3": Target({"ppo": "ppo_busbridge", "sac": "sac_busbridge"}, "busbridge_2yr_steer"),
}
OPTIMIZE = {  # the optimiser's settings per scenario (the yardstick of every target and of T2)
    "carroute_salter": OptimizeSettings(knots=48, generations=200, train_seeds=(0, 1, 2, 3)),
    "busbridge_2yr_steer": OptimizeSettings(knots=40, generations=120, train_seeds=(0, 1, 2, 3)),
    "carroute_curvy": OptimizeSettings(knots=48, generations=200, train_seeds=(0, 1, 2, 3)),
    "carroute_salter_gentle": OptimizeSettings(knots=48, generations=200, train_seeds=(0, 1, 2, 3)),
    "carroute_salter_wide": OptimizeSettings(knots=48, generations=200, train_seeds=(0, 1, 2, 3)),
}


@functools.cache
def scenario_named(name: str) -> ScenarioConfig:
    """``NAME`` or ``NAME:ROUTE`` (the scenario on another route; its reward reference is then measured there)."""
    from kinetosis.agents.search import on_route

    base_name, _, route = name.partition(":")
    scenario = load_scenario(base_name)
    return on_route(scenario, route) if route else scenario


# ----------------------------------------------------------------------------- measuring
def measure(controller, scenario: ScenarioConfig, seeds=None) -> dict[str, np.ndarray]:
    """Per-episode return, travel time [s], reason, worst occupant's seat MSDV (env meter, Wf on the scenario's
    msdv_axes) [m/s^1.5] and Wd lateral seat r.m.s. [m/s²] (filter from rest, over the episode), regenerated
    energy [J]; all episodes in one batch, each until it first ends."""
    scenario = driving_scenario(controller, scenario)
    seeds = EVAL_SEEDS if seeds is None else seeds
    n = len(seeds)
    env = DriveVectorEnv(scenario, n, record_signals=True)
    observation, _ = env.reset(seed=list(seeds))
    controller.reset(n)
    fs = 1.0 / scenario.physics_dt
    n_occupants = len(scenario.occupants)
    lateral = WeightingFilter("Wd", fs, (n, n_occupants))
    squares = np.zeros((n, n_occupants))
    running = np.ones(n, dtype=bool)
    out = {"return": np.zeros(n), "travel_time": np.zeros(n), "reason": np.empty(n, dtype=object),
           "msdv": np.zeros(n), "lateral_rms": np.zeros(n), "regenerated": np.zeros(n), "distance": np.zeros(n)}
    while running.any():
        observation, reward, terminated, truncated, info = env.step(controller.act(observation))
        weighted = lateral.process(info["occupant_signals"][:, :, 0, 1, :])  # seat y (N, M, k)
        squares += np.where(running[:, None], (weighted**2).sum(axis=-1) / fs, 0.0)
        out["return"] += np.where(running, reward, 0.0)
        out["travel_time"] += np.where(running, scenario.policy_dt, 0.0)
        ended = running & (terminated | truncated)
        for i in np.flatnonzero(ended):
            out["reason"][i] = info["termination_reason"][i] if terminated[i] else "time_limit"
            out["msdv"][i] = float(np.max(info["msdv"][i]))
            out["lateral_rms"][i] = math.sqrt(float(np.max(squares[i])) / out["travel_time"][i])
            out["regenerated"][i] = float(info["energy"]["regenerated"][i])
            out["distance"][i] = float(info["position"][i])
        running &= ~ended
    env.close()
    return out


def _cached(path: Path, compute):
    """JSON cache of a measurement (lists), so a rerun of --report skips finished evaluations."""
    if path.is_file():
        return {key: np.array(value, dtype=object if key == "reason" else float)
                for key, value in json.loads(path.read_text()).items()}
    result = compute()
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, json.dumps({key: value.tolist() for key, value in result.items()}))
    return result


def _interval(values) -> tuple[float, float]:
    """Mean and the half-width of its 95 % Student-t interval over the training seeds (0 for one seed)."""
    values = np.asarray(values, dtype=float)
    if len(values) < 2:
        return float(values.mean()), 0.0
    half = stats.t.ppf(0.975, len(values) - 1) * values.std(ddof=1) / math.sqrt(len(values))
    return float(values.mean()), float(half)


# ----------------------------------------------------------------------------- steps
def _optimised_generations(folder: Path) -> int:
    """Generations an optimiser run in ``folder`` has finished (its history.csv rows; 0 where it has none)."""
    history = folder / "history.csv"
    return len(history.read_text().splitlines()) - 1 if history.is_file() else 0


def run_optimizer(out: Path, targets, generations: int | None, progress: bool) -> None:
    """The optimiser's profile of every scenario in :data:`OPTIMIZE` that ``targets`` are judged on (resumed where a
    run stopped)."""
    judged = {name for target in targets for name in (TARGETS[target].scenario, *TARGETS[target].generalisation)}
    for name, settings in ((name, settings) for name, settings in OPTIMIZE.items() if name in judged):
        if generations is not None:
            settings = settings.model_copy(update={"generations": generations})
        folder = out / "optimize" / name
        if _optimised_generations(folder) >= settings.generations:
            continue
        resume = (folder / "state.pkl").is_file()
        started = time.perf_counter()
        result = optimize(scenario_named(name), settings, folder, name, resume=resume, progress=progress)
        print(f"optimize {name}: best mean return {result.best_return:.4f} after {result.generations} generations "
              f"({time.perf_counter() - started:.0f} s this session)")


def run_training(out: Path, targets, algos, seeds, timesteps: int | None, max_seconds: float | None,
                 progress: bool) -> None:
    """Train every (target, algo, seed) run that has no final model of ``timesteps`` (default: the config's) yet,
    resuming an interrupted or shorter run from its last checkpoint; record its wall clock and rate."""
    for target_name in targets:
        for algo in (algo for algo in algos if algo in TARGETS[target_name].configs):
            config_name = TARGETS[target_name].configs[algo]
            for seed in seeds:
                run_dir = out / f"{config_name}-seed{seed}"
                record = run_dir.parent / f"{run_dir.name}.benchmark.json"
                config = load_agent_config(config_name)
                wanted = timesteps or config.n_timesteps
                if (run_dir / "final" / "model.zip").is_file() and (
                        not record.is_file() or json.loads(record.read_text())["timesteps"] >= wanted):
                    continue  # finished (a larger --timesteps extends a finished run from its last checkpoint)
                updates = {"seed": seed, **({"n_timesteps": timesteps} if timesteps else {})}
                if max_seconds:
                    updates["scenario_overrides"] = {**config.scenario_overrides, "max_episode_seconds": max_seconds}
                config = config.model_copy(update=updates)
                for stale in (out / "eval").glob(f"{run_dir.name}-*.json"):  # the evaluations of the shorter run
                    stale.unlink()
                resume = (run_dir / "checkpoints").is_dir()
                started = time.perf_counter()
                result = train(config, run_dir, resume=resume, progress_bar=progress)
                seconds = time.perf_counter() - started
                previous = json.loads(record.read_text()) if resume and record.is_file() else {"seconds": 0.0}
                total = previous["seconds"] + seconds
                atomic_write_text(record, json.dumps({"timesteps": result.num_timesteps, "seconds": total,
                                                      "env_steps_per_s": result.num_timesteps / total}))


@functools.cache
def env_alone_rate(config_name: str, steps: int = 300) -> float:
    """Env-steps/s of the config's training batch stepped alone (native vector env, its n_envs, action 0, wall
    clock after a warm-up step): the rate training would have without the learner, under the same load."""
    config = load_agent_config(config_name)
    env = DriveVectorEnv(config.scenario_config(), config.n_envs)
    env.reset(seed=0)
    action = np.zeros((config.n_envs, *env.single_action_space.shape))
    env.step(action)
    started = time.perf_counter()
    for _ in range(steps):
        env.step(action)
    seconds = time.perf_counter() - started
    env.close()
    return steps * config.n_envs / seconds


def _baseline(name: str, scenario_name: str, out: Path) -> dict[str, np.ndarray]:
    scenario = scenario_named(scenario_name)
    return _cached(out / "eval" / f"baseline-{name}-{scenario_name}.json",
                   lambda: measure(make_baseline(name, scenario), scenario))


def _optimized(scenario_name: str, out: Path) -> dict[str, np.ndarray] | None:
    folder = out / "optimize" / scenario_name
    if scenario_name not in OPTIMIZE or _optimised_generations(folder) < OPTIMIZE[scenario_name].generations:
        return None  # not optimised, or still optimising (its profile.json is the best so far)
    scenario = scenario_named(scenario_name)
    return _cached(out / "eval" / f"optimized-{scenario_name}.json",
                   lambda: measure(profile_controller(folder, scenario), scenario))


def _learned(run_dir: Path, scenario_name: str, out: Path) -> dict[str, np.ndarray] | None:
    """The run's best model (chosen by its EvalCallback on seeds 10 000 + seed, never the held-out ones), or its
    final model where no evaluation has run yet (smoke runs); None for a run not trained."""
    which = "best" if (run_dir / "best" / "best_model.zip").is_file() else "final"
    if not (run_dir / "final" / "model.zip").is_file() and which == "final":
        return None
    scenario = scenario_named(scenario_name)
    return _cached(out / "eval" / f"{run_dir.name}-{scenario_name}.json",
                   lambda: measure(load_run_policy(run_dir, scenario, which), scenario))


def _mean(values) -> str:
    mean, half = _interval(values)
    return f"{mean:.3f} ± {half:.3f}" if half else f"{mean:.3f}"


def _step_zero_note(out: Path, run_names) -> str:
    """" (best/ is the step-0 policy in K of N seeds)" where runs evaluated before their first RL step (a clone, or a
    residual policy's controller) kept that policy as ``best/``: what such a row measures was not learnt by RL."""
    kept = 0
    for name in run_names:
        log = out / name / "eval" / "evaluations.npz"
        if log.is_file():
            with np.load(log) as evaluations:
                means = evaluations["results"].mean(axis=1)
                kept += int(evaluations["timesteps"][int(np.argmax(means))] == 0)  # EvalCallback keeps the first best
    return f" (best/ is the step-0 policy in {kept} of {len(run_names)} seeds)" if kept else ""


def report(out: Path, targets, algos, seeds) -> list[str]:
    """Evaluate what is there (cached) and return the markdown rows of the learning table."""
    rows = ["| target | algo | seeds | training (steps, wall clock, env-steps/s end to end) | measured (mean ± 95 % "
            "over training seeds) | optimiser gap | result |", "|---|---|---|---|---|---|---|"]
    for target_name in targets:
        target = TARGETS[target_name]
        for algo in (algo for algo in algos if algo in target.configs):
            config_name = target.configs[algo]
            runs = [out / f"{config_name}-seed{seed}" for seed in seeds]
            learned = {run.name: _learned(run, target.scenario, out) for run in runs}
            learned = {name: value for name, value in learned.items() if value is not None}
            if not learned:
                rows.append(f"| {target_name} | {algo} | {list(seeds)} | not trained | | | |")
                continue
            budgets = [json.loads(p.read_text()) for p in (out / f"{name}.benchmark.json" for name in learned)
                       if p.is_file()]
            training = (f"{np.mean([b['timesteps'] for b in budgets]) / 1e6:.2f} M, "
                        f"{np.mean([b['seconds'] for b in budgets]) / 60:.0f} min, "
                        f"{np.mean([b['env_steps_per_s'] for b in budgets]):,.0f}/s "
                        f"(env alone {env_alone_rate(config_name):,.0f}/s)") if budgets else "?"
            optimized = _optimized(target.scenario, out)
            gaps = ([(m["return"].mean() - optimized["return"].mean()) / abs(optimized["return"].mean())
                     for m in learned.values()] if optimized is not None else [])
            gap = f"{100 * _interval(gaps)[0]:+.1f} %" if gaps else "no profile"
            seeds_text = f"train {', '.join(n.rsplit('seed', 1)[1] for n in learned)}; eval 1000-1019"
            if target_name.startswith("T1"):
                comfort = _baseline("comfort", target.scenario, out)
                regen = _baseline("regen_first", target.scenario, out)
                msdv_cut = [1 - m["msdv"].mean() / comfort["msdv"].mean() for m in learned.values()]
                time_ratio = [m["travel_time"].mean() / comfort["travel_time"].mean() - 1 for m in learned.values()]
                recovered = [m["regenerated"].mean() / regen["regenerated"].mean() for m in learned.values()]
                failures = sum(int(np.isin(m["reason"], FAILURES).sum()) for m in learned.values())
                met = (_interval(msdv_cut)[0] >= T1_MSDV_CUT and _interval(time_ratio)[0] <= T1_TIME_MAX
                       and _interval(recovered)[0] >= T1_REGEN_MIN and failures == 0)
                rows.append(f"| {target_name} {target.scenario} | {algo} | {seeds_text} | {training} | MSDV "
                            f"{_pct(msdv_cut)} vs comfort ({comfort['msdv'].mean():.2f} m/s^1.5; target <= -15 %), "
                            f"time {_pct(time_ratio, sign=True)} (<= +1 %), regen {_pct(recovered, plain=True)} of "
                            f"regen-first (>= 95 %), failures {failures} | {gap} | {'met' if met else 'not met'}"
                            f"{_step_zero_note(out, list(learned))} |")
                for name in target.generalisation:
                    comfort = _baseline("comfort", name, out)
                    scores = {run: _learned(out / run, name, out) for run in learned}
                    msdv_cut = [1 - m["msdv"].mean() / comfort["msdv"].mean() for m in scores.values()]
                    time_ratio = [m["travel_time"].mean() / comfort["travel_time"].mean() - 1
                                  for m in scores.values()]
                    optimized = _optimized(name, out)
                    gaps = ([(m["return"].mean() - optimized["return"].mean()) / abs(optimized["return"].mean())
                             for m in scores.values()] if optimized is not None else [])
                    met = _interval(msdv_cut)[0] > 0 and _interval(time_ratio)[0] <= 0
                    rows.append(f"| T2 {name} | {algo} ({target_name} policy) | {seeds_text} | (T1's) | MSDV "
                                f"{_pct(msdv_cut)} vs comfort, time {_pct(time_ratio, sign=True)} (target: MSDV below, "
                                f"time not above) | {f'{100 * _interval(gaps)[0]:+.1f} %' if gaps else 'no profile'} "
                                f"| {'met' if met else 'not met'} |")
            else:
                limit = _baseline("speed_limit", target.scenario, out)
                failures = sum(int(np.isin(m["reason"], FAILURES).sum()) for m in learned.values())
                lateral_cut = [1 - m["lateral_rms"].mean() / limit["lateral_rms"].mean() for m in learned.values()]
                time_ratio = [m["travel_time"].mean() / limit["travel_time"].mean() - 1 for m in learned.values()]
                beats = optimized is not None and min(m["return"].mean() for m in learned.values()) >= \
                    optimized["return"].mean()
                met = (failures == 0 and beats and _interval(lateral_cut)[0] >= T3_LATERAL_CUT
                       and _interval(time_ratio)[0] <= T3_TIME_MAX)
                learned_return = _mean([m["return"].mean() for m in learned.values()])
                optimiser_return = optimized["return"].mean() if optimized is not None else float("nan")
                rows.append(f"| T3 {target.scenario} | {algo} | {seeds_text} | {training} | failures {failures} of "
                            f"{len(EVAL_SEEDS) * len(learned)} (target 0); return {learned_return} vs optimiser "
                            f"{optimiser_return:.3f}; "
                            f"lateral seat r.m.s. {_pct(lateral_cut)} vs speed-limit driver "
                            f"({limit['lateral_rms'].mean():.3f} m/s²; target <= -15 %) at time "
                            f"{_pct(time_ratio, sign=True)} (<= +5 %) | {gap} | {'met' if met else 'not met'} |")
    return rows


def _pct(values, sign: bool = False, plain: bool = False) -> str:
    """A share as a percentage with its 95 % interval: a cut as −x %, a ratio as +x %, or a plain share."""
    mean, half = _interval(values)
    value = 100 * mean if plain or sign else -100 * mean
    text = f"{value:+.1f}" if sign or not plain else f"{value:.0f}"
    return f"{text} ± {100 * half:.1f} %" if half else f"{text} %"


FAMILY_RANGES = {  # the comfort driver's limits, sampled for the driver-family yardstick [m/s², m/s³]
    "lateral_accel_max": (1.0, 2.0), "lateral_jerk_max": (0.25, 0.6), "accel_max": (0.5, 1.2),
    "decel_max": (1.0, 2.0), "planning_decel": (0.6, 0.9), "jerk_max": (0.2, 0.6)}


def _family_path(out: Path, scenario_name: str, around) -> Path:
    """Where a driver family's samples are kept (``-around``: a local search's)."""
    return out / f"driver_family-{scenario_name.replace(':', '_')}{'-around' if around else ''}.jsonl"


def _jsonl(path: Path) -> list[dict]:
    """The rows of a JSON-lines file (none where it does not exist)."""
    return [json.loads(line) for line in path.read_text().splitlines()] if path.is_file() else []


def driver_family(out: Path, scenario_name: str, samples: int, seed: int = 0,
                  around: dict[str, float] | None = None) -> list[str]:
    """What the speed_factor action space can express on a T1-like scenario: the comfort driver with its limits
    drawn uniformly from :data:`FAMILY_RANGES` (or, given ``around``, each of those limits times a factor drawn
    uniformly from 0.85-1.15: a local search), regen first, driven through the speed channel (``comfort_anchored``),
    each measured on the held-out seeds; every sample is kept in ``out/driver_family-SCENARIO[-around].jsonl`` (a
    rerun continues it). Returns the markdown rows: the family's best return, its best MSDV cut within T1's bounds
    (time <= +1 % of the comfort driver's, regen >= 95 % of regen-first's, no failures), and its best cut at no more
    time than the comfort driver (T1's bounds with a margin for a clone's error)."""
    scenario = scenario_named(scenario_name)
    path = _family_path(out, scenario_name, around)
    rows = _jsonl(path)
    rng = np.random.default_rng(seed)
    if around:
        draws = np.array([around[name] for name in FAMILY_RANGES]) * rng.uniform(0.85, 1.15,
                                                                                  size=(samples, len(FAMILY_RANGES)))
    else:
        draws = rng.uniform(*np.array(list(FAMILY_RANGES.values())).T, size=(samples, len(FAMILY_RANGES)))
    comfort, regen = _baseline("comfort", scenario_name, out), _baseline("regen_first", scenario_name, out)
    for draw in draws[len(rows):]:
        limits = {name: round(float(value), 2) for name, value in zip(FAMILY_RANGES, draw, strict=True)}
        scores = _driver_scores(scenario_name, limits, EVAL_SEEDS, comfort, regen)
        rows.append({**limits, "return": scores["return"], "msdv_cut": scores["cut"], "time": scores["time"],
                     "regen": scores["regen"], "failures": scores["failures"]})
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(path, "".join(json.dumps(row) + "\n" for row in rows))
    rows = rows[:samples]
    kept = [r for r in rows if r["regen"] >= T1_REGEN_MIN and r["failures"] == 0]
    family = f"{len(rows)} drivers{' around the given one' if around else ''}"
    lines = [f"| {scenario_name} ({scenario.reward_preset}), {family} | return | MSDV vs comfort | time vs comfort "
             "| regen vs regen-first | limits |",
             "|---|---|---|---|---|---|"]
    for label, key, candidates in (
            ("best return", "return", rows),
            ("best MSDV cut within T1's time and regen", "msdv_cut", [r for r in kept if r["time"] <= T1_TIME_MAX]),
            ("best MSDV cut at no more time than the comfort driver", "msdv_cut", [r for r in kept if r["time"] <= 0])):
        row = max(candidates, key=lambda r: r[key], default=None)
        if row is None:
            lines.append(f"| {label} | none | | | | |")
            continue
        limits = ", ".join(f"{name} {row[name]}" for name in FAMILY_RANGES)
        lines.append(f"| {label} | {row['return']:.4f} | {-100 * row['msdv_cut']:+.1f} % | {100 * row['time']:+.1f} % "
                     f"| {100 * row['regen']:.0f} % | {limits} |")
    return lines


def _limits_key(row: dict) -> tuple[float, ...]:
    """A family driver's limits, in FAMILY_RANGES's order (what identifies it across files)."""
    return tuple(row[name] for name in FAMILY_RANGES)


def _against_comfort(result: dict[str, np.ndarray], comfort: dict[str, np.ndarray]) -> tuple[float, float]:
    """The MSDV cut and the travel-time change of ``result`` against the comfort driver's (fractions of it)."""
    return (float(1 - result["msdv"].mean() / comfort["msdv"].mean()),
            float(result["travel_time"].mean() / comfort["travel_time"].mean() - 1))


def _driver_scores(scenario_name: str, limits: dict[str, float], seeds, comfort: dict[str, np.ndarray],
                   regen: dict[str, np.ndarray] | None = None) -> dict[str, float]:
    """A comfort driver with ``limits`` (regen first) through the speed channel of ``scenario_name`` on ``seeds``:
    its mean return, and its MSDV cut, travel-time change and failures against ``comfort`` (the comfort driver's
    measurement on the same seeds); given ``regen`` (regen-first's), also its share of regen-first's energy."""
    scenario = scenario_named(scenario_name)
    result = measure(make_baseline("comfort_anchored", scenario, regen_share=1.0, **limits), scenario, seeds)
    cut, slower = _against_comfort(result, comfort)
    scores = {"return": float(result["return"].mean()), "cut": cut, "time": slower,
              "failures": int(np.isin(result["reason"], FAILURES).sum())}
    if regen is not None:
        scores["regen"] = (float(result["regenerated"].mean() / regen["regenerated"].mean())
                           if regen["regenerated"].mean() > 0 else 1.0)
    return scores


def family_generalisation(out: Path, target_name: str, samples: int, around) -> list[str]:
    """T2 for the drivers T1's policies could be cloned from: every driver of the ``--driver-family`` draw within
    T1's time (<= +1 %) and regen (>= 95 %) bounds, with no failures, measured on the target's generalisation routes
    (MSDV and time against the comfort driver there; T2 asks for less MSDV at no more time); and the comfort driver
    itself through the speed channel at the scenario's speed_factor_min and at 0.5, which shows what the channel's
    range costs on each route. Measurements are kept in ``out/driver_family-SCENARIO[-around]-generalisation.jsonl``.
    Returns the markdown rows."""
    target = TARGETS[target_name]
    family = _jsonl(_family_path(out, target.scenario, around))[:samples]
    kept = [r for r in family if r["time"] <= T1_TIME_MAX and r["regen"] >= T1_REGEN_MIN and r["failures"] == 0]
    path = out / f"{_family_path(out, target.scenario, around).stem}-generalisation.jsonl"
    measured = {(row["route"], _limits_key(row)): row for row in _jsonl(path)}
    lines = [f"| {target.scenario}'s family of {len(family)}{' around the given driver' if around else ''}, on "
             f"route | driver | MSDV vs comfort | time vs comfort | T2 (MSDV below, time not above) |",
             "|---|---|---|---|---|"]
    meets_everywhere = {_limits_key(r) for r in kept}
    for route in target.generalisation:
        scenario = scenario_named(route)
        comfort = _baseline("comfort", route, out)

        for lowest in (scenario.speed_factor_min, 0.5):
            ranged = build_scenario(scenario, scenario, speed_factor_min=lowest)
            cut, slower = _against_comfort(
                _cached(out / "eval" / f"baseline-comfort_anchored-{route}-speed_factor_min={lowest:g}.json",
                        lambda ranged=ranged: measure(make_baseline("comfort_anchored", ranged), ranged)), comfort)
            lines.append(f"| {route} | `comfort_anchored`, speed_factor_min {lowest:g} | {-100 * cut:+.1f} % | "
                         f"{100 * slower:+.1f} % | {'met' if cut > 0 and slower <= 0 else 'not met'} |")
        for row in kept:
            key = (route, _limits_key(row))
            if key not in measured:
                limits = {name: row[name] for name in FAMILY_RANGES}
                scores = _driver_scores(route, limits, EVAL_SEEDS, comfort)
                measured[key] = {"route": route, **limits, "msdv_cut": scores["cut"], "time": scores["time"],
                                 "failures": scores["failures"]}
                atomic_write_text(path, "".join(json.dumps(value) + "\n" for value in measured.values()))
        here = [measured[(route, _limits_key(r))] for r in kept]
        met = [r for r in here if r["msdv_cut"] > 0 and r["time"] <= 0 and r["failures"] == 0]
        meets_everywhere &= {_limits_key(r) for r in met}
        cuts = [100 * r["msdv_cut"] for r in here]
        lines.append(f"| {route} | the {len(kept)} family drivers within T1's time and regen | "
                     f"{-max(cuts, default=0):+.1f} … {-min(cuts, default=0):+.1f} % | "
                     f"{100 * min((r['time'] for r in here), default=0):+.1f} … "
                     f"{100 * max((r['time'] for r in here), default=0):+.1f} % | {len(met)} met |")
    with_t1 = [r for r in kept if _limits_key(r) in meets_everywhere and r["msdv_cut"] >= T1_MSDV_CUT]
    lines.append(f"| every route | drivers meeting T2 on all of them | {len(meets_everywhere)} | | of those, also T1's "
                 f"-15 % MSDV: {len(with_t1)} |")
    return lines


SEARCH_SEEDS = list(range(2000, 2008))
"""The seeds ``--search-driver`` measures its drivers on: none of the held-out ones, which judge what it chose."""
SEARCH_BOUNDS = {  # the search's box for the comfort driver's limits [m/s², m/s³], wider than FAMILY_RANGES
    "lateral_accel_max": (0.3, 3.0), "lateral_jerk_max": (0.15, 1.5), "accel_max": (0.3, 1.5),
    "decel_max": (0.6, 3.0), "planning_decel": (0.3, 1.2), "jerk_max": (0.1, 1.0)}
SEARCH_POPULATION = 8


@functools.cache
def _search_baselines(scenario_name: str):
    """The comfort driver's and regen-first's measurements on :data:`SEARCH_SEEDS` (what the search scores against)."""
    scenario = scenario_named(scenario_name)
    return tuple(measure(make_baseline(name, scenario), scenario, SEARCH_SEEDS) for name in ("comfort", "regen_first"))


def _search_fitness(scores: dict[str, dict[str, float]], scenario_name: str) -> tuple[float, float]:
    """(shortfall, slack) of a searched driver's scores per scenario: the shortfall sums (fractions) how far each
    criterion misses its target with a margin for a residual policy's drift (T1 on ``scenario_name``: MSDV cut >=
    17.5 %, time <= -0.2 %, regen >= 98 %; T2 on the others: cut >= 2 %, time <= -0.5 %), plus the failures; the
    slack is the smallest distance of a criterion from its plain target (T1's -15 % and +1 %, T2's 0 and 0)."""
    t1 = scores[scenario_name]
    shortfall = (max(0.0, 0.175 - t1["cut"]) + max(0.0, t1["time"] + 0.002) + max(0.0, 0.98 - t1["regen"])
                 + sum(value["failures"] for value in scores.values()))
    slack = min(t1["cut"] - T1_MSDV_CUT, T1_TIME_MAX - t1["time"])
    for name, value in scores.items():
        if name != scenario_name:
            shortfall += max(0.0, 0.02 - value["cut"]) + max(0.0, value["time"] + 0.005)
            slack = min(slack, value["cut"], -value["time"])
    return shortfall, slack


def _meets_targets(scores: dict[str, dict[str, float]], scenario_name: str) -> bool:
    """Whether the scores meet T1's criteria on ``scenario_name`` and T2's on the others, without margins."""
    t1 = scores[scenario_name]
    return (t1["cut"] >= T1_MSDV_CUT and t1["time"] <= T1_TIME_MAX and t1["regen"] >= T1_REGEN_MIN
            and all(value["failures"] == 0 for value in scores.values())
            and all(value["cut"] > 0 and value["time"] <= 0 for name, value in scores.items() if name != scenario_name))


def driver_search(out: Path, target_name: str, generations: int, start: dict[str, float],
                  on_routes: tuple[str, ...] = (), progress: bool = True) -> list[str]:
    """CMA-ES (``cmaes``, seed 0, population 8, step 0.15 in log space, within :data:`SEARCH_BOUNDS`) over the
    comfort driver's limits, from ``start``: each driver (regen first, through the target's speed channel) is
    measured on :data:`SEARCH_SEEDS` on the target's scenario and its T2 routes (or, given ``on_routes``, the
    target's scenario on those routes instead, so that T2's routes stay unseen until the end) and scored 10 ×
    shortfall − min(slack, 0.05) (:func:`_search_fitness`), so the search first meets every criterion with its
    margin and then widens the narrowest. Every driver is kept in ``out/driver_search-SCENARIO-DIGEST.jsonl`` (the
    digest of the start and the routes); a rerun replays the stored scores through the same CMA (its asks depend
    only on its seed and the scores told) and continues. Returns the markdown rows of the chosen driver (the best
    score among those meeting every criterion on the search seeds, without the margins; the best score where none
    does), on the search seeds and routes, and on the held-out seeds on the target's scenario and T2's routes; where
    several meet every criterion, the range of their held-out scores per route and how many of them keep T1's and
    that route's T2 criteria there."""
    from cmaes import CMA

    target = TARGETS[target_name]
    routes = (target.scenario, *(f"{target.scenario}:{route}" for route in on_routes)) if on_routes else \
        (target.scenario, *target.generalisation)
    digest = hashlib.sha256(json.dumps([start, routes], sort_keys=True).encode()).hexdigest()[:8]
    path = out / f"driver_search-{target.scenario}-{digest}.jsonl"
    rows = _jsonl(path)
    names = list(SEARCH_BOUNDS)
    bounds = np.log(np.array([SEARCH_BOUNDS[name] for name in names]))
    optimizer = CMA(mean=np.log([start[name] for name in names]), sigma=0.15, bounds=bounds, seed=0,
                    population_size=SEARCH_POPULATION)
    index = 0
    for generation in tqdm(range(generations), desc="driver search", unit="generation", disable=not progress):
        told = []
        for _ in range(SEARCH_POPULATION):
            x = optimizer.ask()
            limits = {name: round(float(value), 3) for name, value in zip(names, np.exp(x), strict=True)}
            if index < len(rows):
                row = rows[index]
                if {name: row[name] for name in names} != limits:
                    raise RuntimeError(f"{path} row {index + 1} is not this search's driver; move the file away")
            else:
                scores = {name: _driver_scores(name, limits, SEARCH_SEEDS, *_search_baselines(name))
                          for name in routes}
                shortfall, slack = _search_fitness(scores, target.scenario)
                row = {"generation": generation, **limits, "shortfall": shortfall, "slack": slack,
                       "fitness": 10 * shortfall - min(slack, 0.05), "scores": scores}
                rows.append(row)
                path.parent.mkdir(parents=True, exist_ok=True)
                atomic_write_text(path, "".join(json.dumps(value) + "\n" for value in rows))
            told.append((x, row["fitness"]))
            index += 1
        optimizer.tell(told)
    searched = rows[:index]
    meeting = [row for row in searched if _meets_targets(row["scores"], target.scenario)]
    best = min(meeting or searched, key=lambda row: row["fitness"])
    limits = {name: best[name] for name in names}
    chosen = (f"best of the {len(meeting)} meeting every criterion" if meeting
              else "best score; none meets every criterion")
    lines = [f"| {target.scenario}, driver search ({index} drivers, {generations} generations) | seeds | route | "
             "MSDV vs comfort | time vs comfort | regen vs regen-first | failures |", "|---|---|---|---|---|---|---|",
             f"| {chosen}: {', '.join(f'{name}={value:g}' for name, value in limits.items())} | | | | | | |"]
    held_out = _held_out_scores(out, target, limits)
    for label, scores in (("search 2000-2007", best["scores"]), ("held out 1000-1019", held_out)):
        for name in scores:
            value = scores[name]
            regen = f"{100 * value['regen']:.0f} %" if name == target.scenario else ""  # a T1 criterion only
            lines.append(f"| | {label} | {name} | {-100 * value['cut']:+.1f} % | {100 * value['time']:+.1f} % | "
                         f"{regen} | {value['failures']} |")
    if len(meeting) > 1:  # does meeting the criteria on the search's routes carry over to the held-out ones?
        everyone = [_held_out_scores(out, target, {name: row[name] for name in names}) for row in meeting]
        for name in held_out:
            cuts = [-100 * scores[name]["cut"] for scores in everyone]
            times = [100 * scores[name]["time"] for scores in everyone]
            met = sum(_meets_targets({target.scenario: scores[target.scenario], name: scores[name]}, target.scenario)
                      for scores in everyone)  # T1 on the target's scenario, and T2 on this route
            lines.append(f"| all {len(meeting)} meeting | held out 1000-1019 | {name} | {min(cuts):+.1f} … "
                         f"{max(cuts):+.1f} % | {min(times):+.1f} … {max(times):+.1f} % | | {met} of them meet "
                         f"{'T1' if name == target.scenario else 'T1 and T2 here'} |")
    return lines


def _held_out_scores(out: Path, target: Target, limits: dict[str, float]) -> dict[str, dict[str, float]]:
    """A searched driver's scores on the held-out seeds, on the target's scenario and its T2 routes (cached in
    ``out/eval``)."""
    cache = out / "eval" / f"search-{target.scenario}-{'-'.join(f'{v:g}' for v in limits.values())}.json"
    if cache.is_file():
        return json.loads(cache.read_text())
    held_out = {name: _driver_scores(name, limits, EVAL_SEEDS, _baseline("comfort", name, out),
                                     _baseline("regen_first", name, out))
                for name in (target.scenario, *target.generalisation)}
    cache.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(cache, json.dumps(held_out))
    return held_out


def lateral_sources(out: Path) -> list[str]:
    """Where T3's lateral seat r.m.s. comes from: the speed-limit driver on T3's scenario with each excitation
    switched off in turn (wind, bridge-deck motion, road roughness at class A), on the held-out seeds (cached in
    ``out/eval``). Returns the markdown rows."""
    name = TARGETS["T3"].scenario
    scenario = scenario_named(name)
    rows = [f"| {name}, baseline `speed_limit` | lateral seat r.m.s. (Wd) m/s² | vs all inputs | time s |",
            "|---|---|---|---|"]
    reference = None
    for label, changes in (("all inputs", {}), ("no wind", {"wind": False}), ("no deck motion", {"deck_motion": False}),
                           ("road class A", {"road_class": "A"}), ("no wind, no deck motion",
                                                                   {"wind": False, "deck_motion": False})):
        changed = build_scenario(scenario, scenario, **changes)
        key = "-".join(f"{field}={value}" for field, value in changes.items()) or "all"
        result = _cached(out / "eval" / f"sources-{name}-{key}.json",
                         lambda changed=changed: measure(make_baseline("speed_limit", changed), changed))
        lateral = result["lateral_rms"].mean()
        reference = lateral if reference is None else reference
        rows.append(f"| {label} | {lateral:.4f} | {100 * (lateral / reference - 1):+.1f} % | "
                    f"{result['travel_time'].mean():.1f} |")
    return rows


def prices() -> list[str]:
    """Each preset's exchange rate on each shipped preset scenario (a 30 % MSDV cut in seconds and in travel time)."""
    rows = ["| scenario | T_ref s | MSDV_ref m/s^1.5 | preset | 30 % MSDV cut worth |", "|---|---|---|---|---|"]
    for name in ("carroute_salter", "carroute_curvy", "busbridge_1yr_speed", "busbridge_2yr_steer"):
        scenario = load_scenario(name)
        for preset_name in REWARD_PRESETS:
            rates = exchange_rates(load_reward_preset(preset_name), scenario.reward_reference)
            rows.append(f"| {name} | {rates['travel_time_ref']:.0f} | {rates['msdv_ref']:.2f} | {preset_name} | "
                        f"{rates['msdv_cut_30_percent_s']:.0f} s = "
                        f"{100 * rates['msdv_cut_30_percent_share_of_time']:.0f} % of T_ref |")
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n", 1)[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("--out", type=Path, default=Path("runs/learning"))
    parser.add_argument("--targets", nargs="+", choices=tuple(TARGETS), default=tuple(TARGETS))
    parser.add_argument("--algos", nargs="+", choices=("ppo", "sac"), default=("ppo", "sac"))
    parser.add_argument("--seeds", nargs="+", type=int, default=(0, 1, 2), help="training seeds (default 0 1 2)")
    parser.add_argument("--prices", action="store_true", help="print the presets' exchange rates")
    parser.add_argument("--optimize", action="store_true", help="run the optimiser on every scenario")
    parser.add_argument("--train", action="store_true", help="train every run not yet finished")
    parser.add_argument("--report", action="store_true", help="evaluate the runs and print the table")
    parser.add_argument("--timesteps", type=int, help="override the configs' n_timesteps (smoke runs)")
    parser.add_argument("--generations", type=int, help="override the optimiser's generations (smoke runs)")
    parser.add_argument("--episodes", type=int, default=len(EVAL_SEEDS), help="held-out episodes (default 20)")
    parser.add_argument("--max-seconds", type=float, help="cap training episodes (smoke runs only)")
    parser.add_argument("--driver-family", type=int, metavar="N", help="measure N comfort-family drivers through "
                        "the speed channel on the first target's scenario (what the action space can express)")
    parser.add_argument("--around", metavar="NAME=VALUE,...", help="with --driver-family: draw the drivers around "
                        "this one (each of its limits, " + ", ".join(FAMILY_RANGES) + ", times 0.85-1.15); with "
                        "--search-driver: the search's start")
    parser.add_argument("--family-seed", type=int, default=0, help="with --driver-family: the draw's seed (default 0)")
    parser.add_argument("--family-generalisation", action="store_true", help="with --driver-family: also measure "
                        "the drivers within T1's time and regen bounds on the target's T2 routes")
    parser.add_argument("--search-driver", type=int, metavar="GENERATIONS", help="CMA-ES over the comfort "
                        "driver's limits for the first target's T1 and T2 criteria, from --around's driver")
    parser.add_argument("--search-routes", nargs="+", default=(), metavar="ROUTE", help="with --search-driver: "
                        "score T2's criteria on these routes instead of T2's own (which are then judged unseen)")
    parser.add_argument("--t3-sources", action="store_true", help="T3's lateral seat r.m.s. with each excitation "
                        "off in turn (speed-limit driver)")
    parser.add_argument("--no-progress", action="store_true")
    args = parser.parse_args()
    EVAL_SEEDS[:] = range(1000, 1000 + args.episodes)
    if not (args.prices or args.optimize or args.train or args.report or args.driver_family or args.search_driver
            or args.t3_sources):
        parser.error("give at least one of --prices, --optimize, --train, --report, --driver-family, "
                     "--search-driver, --t3-sources")
    if args.family_generalisation and not args.driver_family:
        parser.error("--family-generalisation goes with --driver-family N")
    if args.around and not (args.driver_family or args.search_driver):
        parser.error("--around goes with --driver-family N or --search-driver GENERATIONS")
    if args.search_routes and not args.search_driver:
        parser.error("--search-routes goes with --search-driver GENERATIONS")
    if args.search_driver and not args.around:
        parser.error("--search-driver starts from --around's driver: give it")
    around = None
    if args.around:
        try:
            around = {name: float(value) for name, value in (item.split("=") for item in args.around.split(","))}
        except ValueError:
            parser.error(f"--around {args.around!r}: give NAME=VALUE pairs separated by commas")
        if set(around) != set(FAMILY_RANGES):
            parser.error(f"--around must give each of {', '.join(FAMILY_RANGES)} once (got {', '.join(around)})")
    if args.prices:
        print("\n".join(prices()))
    if args.optimize:
        run_optimizer(args.out, args.targets, args.generations, not args.no_progress)
    if args.train:
        run_training(args.out, args.targets, args.algos, args.seeds, args.timesteps, args.max_seconds,
                     not args.no_progress)
    if args.driver_family:
        print("\n".join(driver_family(args.out, TARGETS[args.targets[0]].scenario, args.driver_family,
                                       args.family_seed, around)))
        if args.family_generalisation:
            print("\n".join(family_generalisation(args.out, args.targets[0], args.driver_family, around)))
    if args.search_driver:
        print("\n".join(driver_search(args.out, args.targets[0], args.search_driver, around,
                                       tuple(args.search_routes), not args.no_progress)))
    if args.t3_sources:
        print("\n".join(lateral_sources(args.out)))
    if args.report:
        print("\n".join(report(args.out, args.targets, args.algos, args.seeds)))


if __name__ == "__main__":
    main()
