"""``kinetosis quickstart``: train PPO briefly on BusBridge, evaluate it beside the speed-limit driver, report.

It trains ``configs/agents/ppo_busbridge_quick.yaml`` (PPO on 16 native envs from a DAgger clone of the comfort
driver, about a minute on 2 cores; the bus in the 1-year storm, 120-s episodes: the approach and the start of the
floating bridge), then evaluates the trained policy and ``baseline:speed_limit`` on the same scenario and episodes,
and writes the run folder and the ISO 2631-1 evaluation report. It prints where both are.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from kinetosis.agents.sb3 import load_agent_config
from kinetosis.envs.config import atomic_write_text, check_output_folder
from kinetosis.training.evaluate import Limits, PolicyEvaluation, evaluate
from kinetosis.training.progress import counted
from kinetosis.training.train import train

QUICK_CONFIG = "ppo_busbridge_quick"


def quickstart(out: Path, episodes: int = 2, timesteps: int | None = None, progress_bar: bool = True) -> Path:
    """Train, evaluate and report into ``out`` (``out/run`` and ``out/report``); returns the report folder."""
    started = time.perf_counter()
    config = load_agent_config(QUICK_CONFIG)
    if timesteps is not None:
        config = config.model_copy(update={"n_timesteps": timesteps})
    run_dir = out / "run"
    print(f"kinetosis quickstart: training PPO for {config.n_timesteps} steps on {config.env} "
          f"({config.scenario}, {config.scenario_overrides}) into {run_dir}")
    train(config, run_dir, progress_bar=progress_bar)
    report = out / "report"
    print(f"kinetosis quickstart: evaluating the trained policy beside baseline:speed_limit "
          f"({counted(episodes, 'episode')})")
    trained, driver = evaluate([str(run_dir), "baseline:speed_limit"], config.scenario_config(),
                               f"{config.scenario} (quickstart)", episodes, seed=1000,
                               limits=Limits(allow_failures=True), out=report)
    summary = distance_summary(trained, driver, config.scenario_config().max_episode_seconds)
    report_md = report / "report.md"
    atomic_write_text(report_md, report_md.read_text().replace("\n", f"\n\n{summary}\n", 1))
    print(f"kinetosis quickstart: {summary}")
    print(f"kinetosis quickstart: done in {time.perf_counter() - started:.0f} s; report: {report / 'report.md'}; "
          f"run: {run_dir} (TensorBoard: tensorboard --logdir {run_dir / 'logs'})")
    return report


def distance_summary(trained: PolicyEvaluation, driver: PolicyEvaluation, seconds: float) -> str:
    """How far the trained policy got in the capped episodes, against the speed-limit driver (mean over episodes)."""
    covered = float(np.mean([episode["distance_m"] for episode in trained.episodes]))
    reference = float(np.mean([episode["distance_m"] for episode in driver.episodes]))
    return (f"In its {seconds:g}-s episodes the trained policy covered {covered:,.0f} m, "
            f"{100 * covered / reference:.1f} % of the speed-limit driver's {reference:,.0f} m.")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``quickstart`` subcommand."""
    parser = subparsers.add_parser(
        "quickstart", prog="kinetosis quickstart", help="train PPO briefly on BusBridge and report against the "
        "speed-limit driver", description=__doc__.split("\n\n", 1)[1],
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("quickstart"), help="output folder (default quickstart/)")
    parser.add_argument("--episodes", type=int, default=2, help="evaluation episodes per policy (default 2)")
    parser.add_argument("--timesteps", type=int, help="training steps (default: the quick config's)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the quickstart; returns 0."""
    check_output_folder(args.out, "--out")
    if (args.out / "run" / "agent.yaml").exists():
        raise FileExistsError(f"{args.out / 'run'} already holds a run; pass another --out")
    quickstart(args.out, args.episodes, args.timesteps, progress_bar=not args.no_progress)
    return 0
