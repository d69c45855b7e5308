"""Scripted controllers named by a spec string: what ``kinetosis evaluate`` and an agent config's ``imitate`` accept.

``baseline:NAME[:key=value,...]`` is :func:`~kinetosis.agents.controllers.make_baseline` with those parameters
(e.g. ``baseline:comfort_anchored:jerk_max=0.3,regen_share=1``); ``optimized:PATH`` replays a ``kinetosis
optimize`` profile (its output folder or ``profile.json``). Trained runs are named by their folder, which
``kinetosis.training.evaluate.parse_policy`` reads.
"""

from __future__ import annotations

from kinetosis.agents.controllers import BASELINES, Controller, make_baseline
from kinetosis.agents.profile import profile_controller
from kinetosis.envs.config import ConfigError
from kinetosis.envs.drive import ScenarioConfig

SCRIPTED_PREFIXES = ("baseline:", "optimized:")
"""The spec prefixes of scripted controllers."""


def scripted_controller(spec: str, scenario: ScenarioConfig) -> Controller:
    """The controller of a ``baseline:`` or ``optimized:`` spec for ``scenario`` (errors name the spec)."""
    if spec.startswith("baseline:"):
        _, name, *rest = spec.split(":", 2)
        if name not in BASELINES:
            raise ConfigError(f"policy {spec!r}: unknown baseline {name!r}; choose one of {', '.join(BASELINES)}")
        params = {}
        for item in (rest[0].split(",") if rest else []):
            key, sep, value = item.partition("=")
            if not sep:
                raise ConfigError(f"policy {spec!r}: parameter {item!r} must be key=value")
            try:
                params[key] = float(value)
            except ValueError:
                raise ConfigError(f"policy {spec!r}: parameter {key!r} must be a number, got {value!r}") from None
        return make_baseline(name, scenario, **params)
    if spec.startswith("optimized:"):
        return profile_controller(spec[len("optimized:"):], scenario)
    raise ConfigError(f"policy {spec!r}: a scripted controller is baseline:NAME[:key=value,...] or optimized:PATH")
