"""The environments' reward: a weighted sum of named terms, as a pure function.

Every term is a per-vehicle array of shape ``(N,)`` measured over one policy step; the reward is
``Σ_i weight_i · term_i`` and the terms are returned by name so that ``info["reward_terms"]``
shows exactly what was summed. Terms are *costs or gains in physical units*; the weights carry
the sign and the scale (all default weights on costs are negative).

Terms (units per policy step):

=================  ==========  ===========================================================================
name               unit        meaning
=================  ==========  ===========================================================================
progress           km          arc length advanced along the route
time               s           policy-step duration (a cost: travel time)
msdv               m²/s³       increment of MSDV² (ISO 2631-1 Annex D, Wf-weighted seat acceleration,
                               Σ a_wf² Δt), aggregated over occupants by :attr:`RewardWeights.occupant_rule`
comfort            m²/s³       increment of ∫ a_v² dt, a_v² = Σ k_i² a_wi² the ISO 2631-1 §8.2 total value
                               (seat, backrest, feet, rotations with their multiplying factors), aggregated
lane               m² s        ∫ e_y² dt, squared lateral offset from the lane centre
energy             MJ          net battery (or fuel) energy drawn this step; regeneration makes it negative
speed_excess       m²/s        ∫ max(v − v_limit, 0)² dt
terminal           1           1 on the step that ends the episode by lane departure, wheel lift-off,
                               rollover or a physics blow-up (0 otherwise)
=================  ==========  ===========================================================================

Default weights are chosen so that, for the speed-limit driver on the scenario the env ships
with, each cost term sums to the same order of magnitude over an episode as the progress gain
(see each env's docstring for the episode sums that were measured).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Literal

import numpy as np
from kinetosis.envs.config import FrozenModel
from pydantic import Field

REWARD_TERMS = ("progress", "time", "msdv", "comfort", "lane", "energy", "speed_excess", "terminal")
"""The names of every reward term, in the order they appear in ``info["reward_terms"]``."""

OccupantRule = Literal["worst", "mean", "sum"]


class RewardWeights(FrozenModel):
    """Weights of the reward terms (a misspelled name is a validation error, never a silent 0)."""

    progress: float = Field(1.0, description="gain per km advanced")
    time: float = Field(-0.01, description="per second elapsed")
    msdv: float = Field(-1.0, description="per m²/s³ of MSDV² increment")
    comfort: float = Field(-0.05, description="per m²/s³ of ∫a_v² dt increment")
    lane: float = Field(-0.1, description="per m² s of squared lateral offset")
    energy: float = Field(-0.1, description="per MJ of net energy drawn")
    speed_excess: float = Field(-0.05, description="per m²/s of squared speed-limit excess")
    terminal: float = Field(-10.0, description="once, on a failure termination")
    occupant_rule: OccupantRule = Field("worst", description="how per-occupant dose terms are aggregated")


def aggregate_occupants(per_occupant: np.ndarray, rule: OccupantRule) -> np.ndarray:
    """Reduce an ``(N, M)`` per-occupant term over its occupants by ``rule`` (worst, mean or sum)."""
    if rule == "worst":
        return per_occupant.max(axis=-1)
    if rule == "mean":
        return per_occupant.mean(axis=-1)
    if rule == "sum":
        return per_occupant.sum(axis=-1)
    raise ValueError(f"occupant_rule must be one of worst, mean, sum; got {rule!r}")


def compute_reward(terms: Mapping[str, np.ndarray], weights: RewardWeights) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The reward ``Σ weight_i · term_i`` and the terms by name.

    Parameters
    ----------
    terms
        One ``(N,)`` array per name in :data:`REWARD_TERMS` (every name must be present; no others).
    weights
        The validated weights.

    Returns
    -------
    reward
        ``(N,)`` float64.
    terms
        The same terms as a plain dict in :data:`REWARD_TERMS` order.
    """
    missing = [name for name in REWARD_TERMS if name not in terms]
    unknown = [name for name in terms if name not in REWARD_TERMS]
    if missing or unknown:
        raise ValueError(f"reward terms: missing {missing}, unknown {unknown}; expected {list(REWARD_TERMS)}")
    ordered = {name: np.asarray(terms[name], dtype=np.float64) for name in REWARD_TERMS}
    reward = np.zeros_like(ordered["progress"])
    for name, value in ordered.items():
        reward = reward + getattr(weights, name) * value
    return reward, ordered
