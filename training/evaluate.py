"""``kinetosis evaluate``: judge policies against ISO 2631-1, per occupant, on a scenario.

A policy is a training run folder (``RUN`` or ``RUN:best``/``RUN:final``; its VecNormalize statistics are
loaded and frozen; a ``kinetosis rllib-train`` run gives its final RLlib policy), ``baseline:NAME``
(``constant_speed``, ``speed_limit``, ``comfort``, ``regen_first``, ``comfort_anchored``;
``baseline:constant_speed:speed_kmh=70`` sets a parameter) or ``optimized:PATH`` (a route profile of
``kinetosis optimize``, replayed). Each runs K episodes with deterministic actions
(episode k seeded ``seed + k``, the same roads, wind and deck motion for every policy). The occupant
signals of every physics sample (``info["occupant_signals"]``) are analysed with the comfort library as a
recorded drive (``kinetosis analyze``): per occupant the weighted r.m.s. of each axis, the total value
and its Annex C comfort reactions, MTVV, VDV and crest factor, MSDV_z with the vomiting incidence, and the
Wf MSDV of the horizontal seat axes, the sickness models' MSI (6-DOF SVC) and MISC (Salter) at the episode's
end with the time to MISC 6 and the share of Salter's intervals and of MISC decided by its denominator floor
(a warning names every occupant above 10 %) (the scenario's ``sickness`` meters; where it has none, the defaults of
:func:`~kinetosis.envs.sickness.occupant_meters.default_sickness` run for the evaluation, which leaves the
observation and the reward unchanged); with travel time and energy (regenerated, net). Pass/fail against
limits (a comfort reaction, an MSDV_z, an incidence) is judged on the worst occupant of the worst episode.
The analysis also estimates the power spectral densities of each occupant's unweighted and weighted
accelerations per axis (Welch, the ``kinetosis analyze`` settings: Hann window, 50 % overlap, segments of
``--psd-segment`` s (default 20 s), or the whole record as one segment when it is shorter): results.json
holds them for every occupant of the first episode, and report.md shows them for each policy's worst
occupant (largest a_v) of that episode, with the Wf band 0.1–0.5 Hz and the comfort band marked and the
Welch settings stated.
``--window START:END`` (metres along the route) or ``--window bridge`` (the route's bridge span) reports the
comfort and sickness numbers and spectra over that span only: the weighting runs over the whole episode, so it
has settled when the window opens, and only the samples inside count (``kinetosis.training.window``); the
sickness models' MSI and MISC, travel time and energy stay those of the whole episode.
Outputs in ``--out``: a terminal table, ``results.json``, ``results.csv`` and ``report.md`` with PNG plots;
everything is computed and rendered before any file is written, each file through a rename. ``--video`` adds
one MP4 clip per policy of its first episode (``video_<policy>.mp4``, rendered frames at 10 per simulated
second, at most ``--video-seconds``; needs the ``video`` extra) and embeds a still of each in report.md.
"""

from __future__ import annotations

import argparse
import math
import pickle
import re
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from kinetosis.agents.controllers import Controller, SB3Policy, driving_scenario
from kinetosis.agents.residual import ResidualController, residual_base
from kinetosis.agents.sb3 import load_model
from kinetosis.agents.specs import SCRIPTED_PREFIXES, scripted_controller
from kinetosis.envs.comfort import metrics
from kinetosis.envs.comfort.spectra import MIN_SAMPLES as MIN_SEGMENT_SAMPLES
from kinetosis.envs.comfort.spectra import weight_rows
from kinetosis.envs.config import ConfigError, check_output_folder
from kinetosis.envs.drive import DriveSimulation, ScenarioConfig, accel_mode, load_scenario
from kinetosis.envs.drive_env import ENERGY_NAMES, DriveVectorEnv
from kinetosis.envs.sickness.occupant_meters import default_sickness
from kinetosis.envs.world.route import load_route
from kinetosis.training.analyze import DriveAnalysis, DriveRecord, analyze_drive
from kinetosis.training.evaluation_results import BAND_LABELS, EpisodeRecord, Limits, PolicyEvaluation, floor_report
from kinetosis.training.reports import format_table, write_report
from kinetosis.training.train import MODEL_FILE, NORMALIZATION_FILE, checkpoint_dirs, read_run_configs
from kinetosis.training.video import DEFAULT_CLIP_SECONDS
from kinetosis.training.window import WINDOW_HELP, EvaluationWindow, parse_window, window_slice

SURFACES = ("seat", "backrest", "floor")
COMPONENTS = ("x", "y", "z", "roll", "pitch", "yaw")


def parse_policy(spec: str, scenario: ScenarioConfig) -> tuple[str, Controller]:
    """A policy label and controller from ``baseline:NAME[:key=value,...]``, ``optimized:PATH`` (a ``kinetosis
    optimize`` output folder or its profile.json) or ``RUN[:best|:final]``."""
    if spec.startswith(SCRIPTED_PREFIXES):
        return spec, scripted_controller(spec, scenario)
    path, _, which = spec.rpartition(":") if not Path(spec).exists() and ":" in spec else (spec, "", "")
    from kinetosis.training.rllib import is_rllib_run, load_rllib_policy

    if is_rllib_run(Path(path)):  # a run of `kinetosis rllib-train`
        return spec, load_rllib_policy(Path(path), scenario, which or "final")
    policy = load_run_policy(Path(path), scenario, which or "final", label=spec)
    return policy.name, policy


def load_run_policy(run_dir: Path, scenario: ScenarioConfig, which: str = "final", label: str | None = None
                    ) -> SB3Policy | ResidualController:
    """The trained model of a run folder with its frozen VecNormalize statistics (a run with a ``residual``
    section: the model's actions added to its controller's, :class:`ResidualController`).

    ``which`` is ``final`` or ``best``. An unfinished run has no ``final/``: ``final`` then takes its latest
    checkpoint, says so on stderr and names the policy ``RUN:step_<N>`` instead of ``label`` (default: the
    run folder), so no report calls a checkpoint final.
    """
    config, trained_on = read_run_configs(run_dir)
    name = label or str(run_dir)
    if which == "best":
        folder, model_path = run_dir / "best", run_dir / "best" / "best_model.zip"
    elif which == "final":
        folder = run_dir / "final"
        if not (folder / MODEL_FILE).is_file():
            found = checkpoint_dirs(run_dir)
            if not found:
                raise ConfigError(f"run folder {run_dir}: no final model and no checkpoint")
            folder = found[-1]
            name = f"{run_dir}:{folder.name}"
            print(f"kinetosis: run {run_dir} is unfinished (no final/); evaluating its latest checkpoint as {name}",
                  file=sys.stderr)
        model_path = folder / MODEL_FILE
    else:
        raise ConfigError(f"policy {run_dir}:{which}: choose :final or :best")
    if not model_path.is_file():
        raise ConfigError(f"run folder {run_dir}: no {model_path.relative_to(run_dir)}")
    if accel_mode(trained_on.action_mode) != accel_mode(scenario.action_mode):
        raise ConfigError(f"run {run_dir} was trained with action_mode {trained_on.action_mode!r}, whose channels "
                          f"differ from the scenario's {scenario.action_mode!r}")
    normalization = None
    if (folder / NORMALIZATION_FILE).is_file():
        normalization = _read_run_file(folder / NORMALIZATION_FILE, lambda path: pickle.loads(path.read_bytes()))
        normalization.training = False  # a VecNormalize without its env: only normalize_obs is used
    model = _read_run_file(model_path, lambda path: load_model(config.algo, path))
    trained_width = model.observation_space.shape[0]
    width = sum(field.width for field in DriveSimulation(scenario, 1).observation_layout())
    if trained_width != width:
        raise ConfigError(f"run {run_dir} was trained on observations {trained_width} wide; this scenario's env gives "
                          f"{width} (release 0.3 added driver_command and driver_speed_integral, D = 17 + 3 "
                          f"preview_points; or the scenario's preview_points differ): retrain it for this env")
    policy = SB3Policy(model, normalization, deterministic=True, name=name, action_mode=trained_on.action_mode)
    if config.residual is None:
        return policy
    # a residual run's actions are corrections to its controller's, here the controller for this scenario
    return ResidualController(policy, residual_base(config.residual.controller, scenario), config.residual.scale,
                              name=name)


def _read_run_file(path: Path, load):
    """``load(path)``; a file that cannot be read is a :class:`ConfigError` naming it."""
    try:
        return load(path)
    except Exception as error:  # a truncated or garbled file fails in many ways (pickle, zip, torch)
        raise ConfigError(f"{path}: cannot be read ({type(error).__name__}: {error})") from None


def record_episodes(controller: Controller, scenario: ScenarioConfig, n_episodes: int, seed: int) -> list[
        EpisodeRecord]:
    """Run K episodes in one batch (episode k seeded ``seed + k``) and log each until it first ends."""
    scenario = driving_scenario(controller, scenario)
    env = DriveVectorEnv(scenario, n_episodes, record_signals=True)
    observation, _ = env.reset(seed=[seed + k for k in range(n_episodes)])
    controller.reset(n_episodes)
    running = np.ones(n_episodes, dtype=bool)
    chunks: list[list[np.ndarray]] = [[] for _ in range(n_episodes)]
    positions: list[list[float]] = [[] for _ in range(n_episodes)]
    speeds: list[list[float]] = [[] for _ in range(n_episodes)]
    returns = np.zeros(n_episodes)
    records: list[EpisodeRecord | None] = [None] * n_episodes
    while running.any():
        action = controller.act(observation)
        observation, reward, terminated, truncated, info = env.step(action)
        for k in np.flatnonzero(running):
            chunks[k].append(info["occupant_signals"][k].astype(np.float32))
            positions[k].append(float(info["position"][k]))
            speeds[k].append(float(info["speed"][k]))
            returns[k] += reward[k]
            if terminated[k] or truncated[k]:
                running[k] = False
                reason = str(info["termination_reason"][k]) or "time_limit"
                records[k] = EpisodeRecord(
                    seed=int(seed + k), signals=np.concatenate(chunks[k], axis=-1), position=np.array(positions[k]),
                    speed=np.array(speeds[k]), travel_time=len(positions[k]) * scenario.policy_dt, reason=reason,
                    energy={name: float(info["energy"][name][k]) for name in ENERGY_NAMES},
                    episode_return=float(returns[k]), msdv_meter=np.array(info["msdv"][k]),
                    sickness={key: np.array(info[key][k]) for key in SICKNESS_INFO if key in info})
                chunks[k] = []
    env.close()
    return records


SICKNESS_INFO = ("svc_msi", "salter_misc", "salter_time_to_misc6", "salter_floor_interval_share",
                 "salter_floor_misc_share")
"""Per-occupant sickness-meter entries of the env's info that an episode record keeps."""


def with_sickness_meters(scenario: ScenarioConfig) -> ScenarioConfig:
    """The scenario with its own sickness meters, or the defaults where it has none (they change no action)."""
    if scenario.sickness.enabled:
        return scenario
    seats = tuple(occupant.seat for occupant in scenario.occupants)
    return scenario.model_copy(update={"sickness": default_sickness(scenario.vehicle, seats)})


def sickness_metrics(record: EpisodeRecord, occupant: int) -> dict[str, float | None]:
    """MSI [%], MISC, the time to MISC 6 [s] and the Salter floor shares [%] of one occupant at the episode's end.

    None where not measured or not reached. ``salter_floor_intervals_percent`` and ``salter_floor_misc_percent``
    are the share of the 2-s intervals whose eq. 12 denominator was floored and the share of MISC they carry.
    """
    values = {name: scale * record.sickness[key][occupant] if key in record.sickness else math.nan
              for name, key, scale in (
                  ("svc_msi_percent", "svc_msi", 1.0), ("salter_misc", "salter_misc", 1.0),
                  ("time_to_misc6_s", "salter_time_to_misc6", 1.0),
                  ("salter_floor_intervals_percent", "salter_floor_interval_share", 100.0),
                  ("salter_floor_misc_percent", "salter_floor_misc_share", 100.0))}
    return {name: None if math.isnan(value) else float(value) for name, value in values.items()}


def occupant_analysis(signals: np.ndarray, fs: float, preset: str, source: str,
                      psd_segment_s: float | None = None, window: slice | None = None) -> DriveAnalysis:
    """``kinetosis analyze`` of one occupant's signals (3 surfaces, 6 components, T) on the preset's axes.

    ``psd_segment_s`` is the Welch segment length in s (None: the analyze default); a record (or window)
    shorter than it is taken as one segment, as the default does, so an episode that ends early is still
    analysed. ``window`` (samples): weighted over the whole record, reported over these samples.
    """
    factors = metrics.resolve_preset(preset)
    columns = {f"{surface}_{component}": signals[i, j].astype(np.float64)
               for i, surface in enumerate(SURFACES) for j, component in enumerate(COMPONENTS)}
    chosen = {axis: columns[axis] for axis in factors}
    record = DriveRecord(source, fs, chosen, {axis: axis for axis in chosen})
    reported_s = record.duration_s if window is None else (window.stop - window.start) / fs
    segment = None if psd_segment_s is None else min(psd_segment_s, reported_s)
    return analyze_drive(record, preset=preset, psd_segment_s=segment, window=window)


def seat_wf(signals: np.ndarray, fs: float, window: slice | None = None) -> np.ndarray:
    """Wf-weighted seat x, y, z (3, T) [m/s²], weighted as ``analyze`` does (filter started from rest) over the
    whole record, then cut to ``window`` (samples) when one is given."""
    weighted = weight_rows(signals[0, :3].astype(np.float64), fs, ("Wf",) * 3, start="at_rest")
    return weighted if window is None else weighted[:, window]


def occupant_metrics(analysis: DriveAnalysis, wf_xyz: np.ndarray, fs: float) -> dict[str, Any]:
    """The per-occupant numbers of the report from its analysis and its Wf-weighted seat axes."""
    report = analysis.report
    axes = {f"{location}_{axis}": values for location, entry in report["locations"].items()
            for axis, values in entry["axes"].items()}
    msdv_x, msdv_y, msdv_z = (float(metrics.msdv(wf_xyz[i], fs)) for i in range(3))  # ISO 2631-1 Annex D, D.1
    overall = report["overall"]
    return {
        "rms": {axis: values["rms"] for axis, values in axes.items()},
        "mtvv": {axis: values["mtvv"] for axis, values in axes.items()},
        "vdv": {axis: values["vdv"] for axis, values in axes.items()},
        "crest_factor": {axis: values["crest_factor"] for axis, values in axes.items()},
        "total_value": overall["total_value"],
        "comfort_reactions": overall["comfort_reactions"],
        "comfort_index": int(overall["comfort_index"]),
        "msdv_z": msdv_z,
        "vomiting_incidence_percent": float(metrics.vomiting_incidence(msdv_z)),  # ISO 2631-1 Annex D, eq. D.2
        "msdv_x": msdv_x,
        "msdv_y": msdv_y,
        "msdv_horizontal": math.hypot(msdv_x, msdv_y),
        "msdv_combined": math.sqrt(msdv_x**2 + msdv_y**2 + msdv_z**2),
    }


MIN_WINDOW_SAMPLES = 400
"""Fewest samples inside the window for a report (2 s at 200 Hz: two integration times of the running r.m.s.)."""


def window_samples(window: EvaluationWindow | None, record: EpisodeRecord, n_substeps: int, where: str
                   ) -> slice | None:
    """The samples of an episode inside the window (None: no window); an error if the episode never got there."""
    if window is None:
        return None
    inside = window_slice(window, record.position, n_substeps)
    if inside.stop - inside.start < MIN_WINDOW_SAMPLES:
        raise ConfigError(f"--window {window.label}: {where} (seed {record.seed}) ended at "
                          f"{record.position[-1]:.1f} m ({record.reason}) with {inside.stop - inside.start} samples "
                          f"inside {window.start_m:g}-{window.end_m:g} m; lengthen max_episode_seconds or move the "
                          f"window")
    return inside


def evaluate_policy(label: str, controller: Controller, scenario: ScenarioConfig, n_episodes: int, seed: int,
                    limits: Limits, preset: str = "iso_comfort", psd_segment_s: float | None = None,
                    window: EvaluationWindow | None = None) -> PolicyEvaluation:
    """Run and analyse one policy (see the module docstring); ``window``: the route span to report on."""
    fs = 1.0 / scenario.physics_dt
    names = tuple(occupant.name for occupant in scenario.occupants)
    records = record_episodes(controller, with_sickness_meters(scenario), n_episodes, seed)
    episodes, analyses, seat_wf_z = [], {}, {}
    for k, record in enumerate(records):
        inside = window_samples(window, record, scenario.n_substeps, f"{label} episode {k}")
        occupants = {}
        for m, name in enumerate(names):
            analysis = occupant_analysis(record.signals[m], fs, preset, f"{label} episode {k} {name}", psd_segment_s,
                                         window=inside)
            wf_xyz = seat_wf(record.signals[m], fs, window=inside)
            occupants[name] = {**occupant_metrics(analysis, wf_xyz, fs), **sickness_metrics(record, m)}
            if k == 0:
                analyses[name], seat_wf_z[name] = analysis, wf_xyz[2]
        episode = {
            "seed": record.seed, "reason": record.reason, "travel_time_s": record.travel_time,
            "distance_m": float(record.position[-1]), "return": record.episode_return,
            "energy_regenerated_MJ": record.energy["regenerated"] / 1e6, "energy_net_MJ": record.energy["net"] / 1e6,
            "occupants": occupants,
        }
        if window is not None:
            episode["window"] = {**window.as_dict(), "time_s": (inside.stop - inside.start) / fs,
                                 "complete": bool(record.position[-1] >= window.end_m)}
        episodes.append(episode)
        record.signals = record.signals if k == 0 else np.empty(0, dtype=np.float32)
    return PolicyEvaluation(label, episodes, judge(episodes, limits), records[0], analyses, seat_wf_z)


def judge(episodes: Sequence[dict[str, Any]], limits: Limits) -> dict[str, bool]:
    """Each configured limit against the worst occupant of the worst episode."""
    every = [values for episode in episodes for values in episode["occupants"].values()]
    checks = {}
    if not limits.allow_failures:
        checks["no_failures"] = all(episode["reason"] in ("route_end", "time_limit") for episode in episodes)
    if limits.comfort_band is not None:
        allowed = BAND_LABELS.index(limits.comfort_band)
        checks[f"comfort <= {limits.comfort_band}"] = max(v["comfort_index"] for v in every) <= allowed
    if limits.msdv_z is not None:
        checks[f"MSDV_z <= {limits.msdv_z:g}"] = max(v["msdv_z"] for v in every) <= limits.msdv_z
    if limits.incidence_percent is not None:
        worst = max(v["vomiting_incidence_percent"] for v in every)
        checks[f"incidence <= {limits.incidence_percent:g} %"] = worst <= limits.incidence_percent
    return {name: bool(ok) for name, ok in checks.items()}


def check_psd_segment(psd_segment_s: float | None, scenario: ScenarioConfig) -> None:
    """Raise :class:`ConfigError` unless the Welch segment length fits the scenario (None: the default)."""
    if psd_segment_s is None:
        return
    shortest = MIN_SEGMENT_SAMPLES * scenario.physics_dt
    if not (math.isfinite(psd_segment_s) and shortest <= psd_segment_s <= scenario.max_episode_seconds):
        raise ConfigError(f"--psd-segment must be a Welch segment length between {shortest:g} s "
                          f"({MIN_SEGMENT_SAMPLES} samples) and the episode cap {scenario.max_episode_seconds:g} s, "
                          f"got {psd_segment_s!r}")


def evaluate(policies: Sequence[str], scenario: ScenarioConfig, scenario_name: str, n_episodes: int, seed: int,
             limits: Limits, out: Path, preset: str = "iso_comfort", plots: bool = True,
             psd_segment_s: float | None = None, video_seconds: float | None = None,
             window: str | None = None) -> list[PolicyEvaluation]:
    """Evaluate every policy side by side and write the report into ``out`` (see the module docstring).

    ``video_seconds``: also write a clip of each policy's first episode, at most this long (None: no clips).
    ``window``: ``START:END`` in metres or ``bridge`` (:func:`~kinetosis.training.window.parse_window`).
    """
    check_output_folder(out, "--out")  # before the work: a bad folder fails now, not after the evaluation
    if n_episodes < 1:
        raise ConfigError(f"--episodes must be >= 1, got {n_episodes}")
    metrics.resolve_preset(preset)
    check_psd_segment(psd_segment_s, scenario)
    span = parse_window(window, load_route(scenario.route))
    controllers = [parse_policy(spec, scenario) for spec in policies]  # every policy loads before any runs
    results = [evaluate_policy(label, controller, scenario, n_episodes, seed, limits, preset, psd_segment_s, span)
               for label, controller in controllers]
    clips = {}
    try:
        if video_seconds is not None:
            clips = record_clips(controllers, scenario, seed, out, video_seconds)
        write_report(results, scenario, scenario_name, n_episodes, seed, limits, preset, out, plots=plots,
                     stills=[(label, video_name(label), clip) for label, clip in clips.items()])
        for label, clip in clips.items():  # the clips land last, whole
            clip.path.replace(out / video_name(label))
    finally:
        for clip in clips.values():
            clip.path.unlink(missing_ok=True)
    print(format_table(results))
    for result in results:
        warning = floor_report(result)
        if warning is not None:
            print(f"warning: {warning}", file=sys.stderr)
    written = ", ".join(["results.json", "results.csv", "report.md", *map(video_name, clips)])
    print(f"\nwrote {written} to {out}")
    return results


def video_name(label: str) -> str:
    """The clip's file name for a policy label."""
    return f"video_{re.sub(r'[^A-Za-z0-9_.-]+', '_', label).strip('_')}.mp4"


def record_clips(controllers: Sequence[tuple[str, Controller]], scenario: ScenarioConfig, seed: int, out: Path,
                 seconds: float) -> dict:
    """Policy label -> clip of its first episode, under a temporary name in ``out`` (renamed by the caller)."""
    from kinetosis.training.video import record_clip

    out.mkdir(parents=True, exist_ok=True)
    temporary = {label: out / f".{video_name(label)}.partial.mp4" for label, _ in controllers}
    try:
        return {label: record_clip(controller, scenario, seed, temporary[label], seconds, label=label)
                for label, controller in controllers}
    except BaseException:  # no partial clip is left behind
        for path in temporary.values():
            path.unlink(missing_ok=True)
        raise


def resolve_scenario(name: str | None, policies: Sequence[str]) -> tuple[ScenarioConfig, str]:
    """The scenario given, else the first run folder's own scenario."""
    if name is not None:
        return load_scenario(name), name
    for spec in policies:
        if not spec.startswith("baseline:"):
            run_dir = Path(spec if Path(spec).exists() else spec.rsplit(":", 1)[0])
            return read_run_configs(run_dir)[1], f"{run_dir}/scenario.yaml"
    raise ConfigError("give --scenario when every policy is a baseline")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``evaluate`` subcommand."""
    parser = subparsers.add_parser(
        "evaluate", prog="kinetosis evaluate", help="ISO 2631-1 evaluation of policies, per occupant",
        description=__doc__.split("\n\n", 1)[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("policies", nargs="+", metavar="POLICY",
                        help="RUN[:best|:final], baseline:NAME[:k=v,...] or optimized:PATH")
    parser.add_argument("--scenario", help="scenario name (configs/scenarios) or YAML path (default: the run's own)")
    parser.add_argument("--episodes", type=int, default=5, help="episodes per policy (default 5)")
    parser.add_argument("--seed", type=int, default=1000, help="seed of episode 0 (default 1000)")
    parser.add_argument("--out", type=Path, default=Path("evaluation"), help="output folder (default: evaluation/)")
    parser.add_argument("--preset", choices=tuple(metrics.TOTAL_VALUE_PRESETS), default="iso_comfort",
                        help="axes and multiplying factors of the total value (default: iso_comfort)")
    parser.add_argument("--max-band", choices=BAND_LABELS, help="most severe comfort reaction allowed")
    parser.add_argument("--max-msdv", type=float, help="largest seat MSDV_z allowed [m/s^1.5]")
    parser.add_argument("--max-incidence", type=float, help="largest vomiting incidence allowed [%%]")
    parser.add_argument("--allow-failures", action="store_true", help="do not fail on lane departure etc.")
    parser.add_argument("--psd-segment", type=float, default=None, metavar="S",
                        help="Welch segment length in s for the spectra (default 20 s, or the whole episode when "
                        "shorter)")
    parser.add_argument("--window", default=None, metavar="START:END|bridge", help=WINDOW_HELP)
    parser.add_argument("--no-plots", action="store_true", help="report.md without PNG plots")
    parser.add_argument("--video", action="store_true", help="write an MP4 clip of each policy's first episode "
                        "(rendered drive, 10 frames per simulated second) and a still of it in report.md; needs "
                        "the 'video' extra")
    parser.add_argument("--video-seconds", type=float, default=DEFAULT_CLIP_SECONDS, metavar="S",
                        help=f"longest clip in s of simulated time (default {DEFAULT_CLIP_SECONDS:g})")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Evaluate; returns 0 if every policy passes its limits, 1 otherwise."""
    limits = Limits(comfort_band=args.max_band, msdv_z=args.max_msdv, incidence_percent=args.max_incidence,
                    allow_failures=args.allow_failures)
    scenario, name = resolve_scenario(args.scenario, args.policies)
    results = evaluate(args.policies, scenario, name, args.episodes, args.seed, limits, args.out, args.preset,
                       plots=not args.no_plots, psd_segment_s=args.psd_segment,
                       video_seconds=args.video_seconds if args.video else None, window=args.window)
    return 0 if all(result.passed for result in results) else 1
