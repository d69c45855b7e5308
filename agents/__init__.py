"""kinetosis.agents: baseline controllers and thin stable-baselines3 factories behind one Controller protocol."""

from kinetosis.agents.controllers import (
    BASELINES,
    ActionMap,
    AnchoredDriver,
    ConstantSpeed,
    Controller,
    ObservationReader,
    PreviewDriver,
    SB3Policy,
    driving_scenario,
    lateral_jerk_speed,
    load_baselines,
    make_baseline,
)
from kinetosis.agents.search import Episodes, SpeedSearch, best_constant_speed, reward_reference, run_episodes

__all__ = [
    "BASELINES",
    "ActionMap",
    "AnchoredDriver",
    "ConstantSpeed",
    "Controller",
    "Episodes",
    "ObservationReader",
    "PreviewDriver",
    "SB3Policy",
    "SpeedSearch",
    "best_constant_speed",
    "driving_scenario",
    "lateral_jerk_speed",
    "load_baselines",
    "make_baseline",
    "reward_reference",
    "run_episodes",
]
