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
svc_msi            %           increment of the 6-DOF SVC model's MSI (Inoue et al. 2023), aggregated over
                               occupants; 0 unless the scenario's ``sickness.svc`` meter is on
salter_misc        MISC        increment of Salter et al.'s (2019) predicted MISC (eq. 13), aggregated; 0
                               unless ``sickness.salter`` is on
=================  ==========  ===========================================================================

Default weights (``RewardWeights()``, the bus's; the car's are ``CAR_REWARD_WEIGHTS`` in
``envs/car_route.py``) make the terms comparable over an episode of the baseline speed-limit driver
(``DriveSimulation.baseline_action``, seed 0, the env's shipped scenario): each cost weight is a tenth
of the episode's progress gain divided by that term's measured episode sum, rounded to one significant
figure, so every weighted cost sums to about a tenth of the progress gain (±50 %) and the baseline's return
is positive. A tenth, not the whole gain: with every cost as large as the progress gain the baseline's
return was negative (bus ≈ −41) and PPO learned to crawl, since standing still on the bridge cost less
than arriving (1 M steps: 690 m in 1200 s). Now stopping forfeits the progress and still pays time and
exposure, so arriving pays. Measured sums (``.venv/bin/python benchmarks/bench_envs.py --reward-sums``
re-measures them):

=============  ==================  ==============  ===============  ================
term           bus sum (383 s)     bus weight      car sum (231 s)  car weight
=============  ==================  ==============  ===============  ================
progress       8.50 km             +1              2.45 km          +1
time           383 s               −0.002          231 s            −0.001
msdv           2.97 m²/s³          −0.3            20.3 m²/s³       −0.01
comfort        639 m²/s³           −0.001          129 m²/s³        −0.002
lane           19.5 m² s           −0.04           0.78 m² s        −0.3
energy         48.2 MJ (diesel)    −0.02           0.78 MJ (EV)     −0.3
speed_excess   0.90 m²/s           −1              2.2 m²/s         −0.1
terminal       0                   −10             0                −10
=============  ==================  ==============  ===============  ================

**Presets** (``configs/rewards/``: ``balanced``, ``gentle``, ``sickness_first``): a scenario may instead name a
preset, ``reward_preset: NAME``, whose file prices every cost in seconds of travel time (:class:`RewardPreset`): seconds
per m/s^1.5 of the worst occupant's MSDV, per m/s² of their comfort value a_v, per MJ, per m² s of lane offset, per
m²/s of speed excess, per failure. :func:`priced_weights` turns the prices into weights at the scenario's
``reward_reference`` (the speed-limit driver's episode sums, :class:`RewardReference`), so that a user reads the
trade directly: under ``sickness_first`` a 30 % cut of the worst occupant's MSDV is worth more than 10 % of the
travel time on every shipped scenario (:func:`exchange_rates`). The shipped learning scenarios use ``balanced``;
the env defaults keep the weights below.

The energy term is the net energy drawn from the vehicle's store: for the diesel coach the fuel's
chemical energy (tank to wheel, about three times the mechanical work at the engine's efficiency),
for an EV the battery's energy change (regeneration lowers it), so its weight is set per powertrain.
The two sickness-model terms have weight 0 by default (their meters are off by default; a non-zero weight
needs its meter on, which the scenario checks).
The terminal weight exceeds the whole baseline episode's return (progress gain minus costs, about +3 for
the bus and +1 for the car), so ending an episode by a failure never pays.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Literal

import numba
import numpy as np
from kinetosis.envs.config import FrozenModel, load_yaml, resolve_config, tagged
from pydantic import Field, NonNegativeFloat, PositiveFloat

REWARD_TERMS = ("progress", "time", "msdv", "comfort", "lane", "energy", "speed_excess", "terminal", "svc_msi",
                "salter_misc")
"""The names of every reward term, in the order they appear in ``info["reward_terms"]``."""

REWARD_TERM_UNITS = {"progress": "km", "time": "s", "msdv": "m²/s³", "comfort": "m²/s³", "lane": "m² s",
                     "energy": "MJ", "speed_excess": "m²/s", "terminal": "1", "svc_msi": "%", "salter_misc": "MISC"}
"""Each raw term's unit per policy step (the table above); a weighted term ``w · term`` is in reward units."""

OccupantRule = Literal["worst", "mean", "sum"]


class RewardWeights(FrozenModel):
    """Weights of the reward terms (a misspelled name is a validation error, never a silent 0)."""

    progress: float = Field(1.0, description="gain per km advanced")
    time: float = Field(-0.002, description="per second elapsed")
    msdv: float = Field(-0.3, description="per m²/s³ of MSDV² increment")
    comfort: float = Field(-0.001, description="per m²/s³ of ∫a_v² dt increment")
    lane: float = Field(-0.04, description="per m² s of squared lateral offset")
    energy: float = Field(-0.02, description="per MJ of net energy drawn")
    speed_excess: float = Field(-1.0, description="per m²/s of squared speed-limit excess")
    terminal: float = Field(-10.0, description="once, on a failure termination")
    svc_msi: float = Field(0.0, description="per % of SVC MSI increment (needs sickness.svc)")
    salter_misc: float = Field(0.0, description="per MISC point of Salter increment (needs sickness.salter)")
    occupant_rule: OccupantRule = Field("worst", description="how per-occupant dose terms are aggregated")


class RewardReference(FrozenModel):
    """A scenario's reference drive, at which a preset's prices become weights: the speed-limit driver's episode.

    Sums of the reward terms over the episode, in the terms' own units (``benchmarks/bench_envs.py --reward-sums``
    or :func:`kinetosis.agents.search.reward_reference` measures them; the means over the evaluation seeds).
    """

    travel_time: tagged(PositiveFloat) = Field(description="T_ref, the episode's travel time [s]")
    distance: tagged(PositiveFloat) = Field(description="L_ref, the distance it drove: the route's length [m]")
    msdv_squared: tagged(PositiveFloat) = Field(description="S_m, the msdv term's episode sum (worst occupant's "
                                                "MSDV², scenario msdv_axes) [m²/s³]; MSDV_ref = √S_m")
    comfort_dose: tagged(PositiveFloat) = Field(description="S_c, the comfort term's episode sum ∫a_v² dt [m²/s³]; "
                                                "a_v,ref = √(S_c / T_ref)")


class RewardPreset(FrozenModel):
    """A reward preset (``configs/rewards/NAME.yaml``): every cost priced in seconds of travel time.

    The dose terms take the worst occupant (``occupant_rule`` worst), as the prices say.

    The prices become weights at a scenario's :class:`RewardReference` (:meth:`weights`); near the reference drive
    the return then trades 1 m/s^1.5 of worst-occupant MSDV for ``msdv_price`` seconds of travel time, 1 m/s² of
    worst-occupant comfort value a_v for ``comfort_price`` seconds, and so on.
    """

    description: str
    second: tagged(PositiveFloat) = Field(description="reward of one second of travel time (the time weight is "
                                          "minus this) [1/s]")
    msdv_price: tagged(NonNegativeFloat) = Field(description="per m/s^1.5 of worst-occupant MSDV [s/(m/s^1.5)]")
    comfort_price: tagged(NonNegativeFloat) = Field(description="per m/s² of worst-occupant comfort value a_v "
                                                    "[s/(m/s²)]")
    energy_price: tagged(NonNegativeFloat) = Field(description="per MJ of net energy drawn [s/MJ]")
    lane_price: tagged(NonNegativeFloat) = Field(description="per m² s of ∫e_y² dt [s/(m² s)]")
    speed_excess_price: tagged(NonNegativeFloat) = Field(description="per m²/s of ∫max(v − v_limit, 0)² dt "
                                                         "[s/(m²/s)]")
    failure_price: tagged(NonNegativeFloat) = Field(description="per lane departure, lift-off, rollover [s]")

    def weights(self, reference: RewardReference, travellers: float = 1.0) -> RewardWeights:
        """The weights these prices give at ``reference`` (the derivation is in :func:`priced_weights`)."""
        return priced_weights(self, reference, travellers)


def priced_weights(preset: RewardPreset, reference: RewardReference, travellers: float = 1.0) -> RewardWeights:
    """Weights of a preset at a reference drive: a price p [s per unit] becomes the weight whose marginal cost at the
    reference equals p seconds of one traveller's time, each second being worth ``second`` (c):

    * time: w_t = −c; the terms linear in what they price (energy, lane, speed excess, terminal): w = −c p;
    * progress: each km is worth the seconds the reference drive takes for it, w_p = c T_ref / (L_ref / 1000), so
      the progress and time flows cancel at the reference pace (r = c Δt (v / v_ref − 1) + costs). An arriving
      episode collects the same progress whatever its speed, so the undiscounted return is unchanged by it (−c T
      prices the time); under a discount it prices time locally at the same rate, where a fixed gain per km would
      price it by the discount instead (a 1/km gain, with γ = 0.995 at 0.1-s steps, priced a second at about
      11 c on the car) and its flow would drown the costs' signal;
    * msdv (term: MSDV² increments, episode sum MSDV²): d(MSDV²)/dMSDV = 2 MSDV_ref, so w_m = −c p_m / (2 √S_m);
    * comfort (term: ∫a_v² dt = a_v² T): d(a_v² T)/da_v = 2 a_v,ref T_ref, so w_c = −c p_c / (2 √(S_c T_ref));
    * energy, the one cost the vehicle pays rather than each person aboard: w_e = −c p_e / n, with n ``travellers``
      (the scenario's ``reward_travellers``), since a second of the trip costs each of them a second while the MJ is
      paid once. Without it a coach's 60-odd MJ per crossing, priced as one commuter's, outweighs every other term
      and the return rises all the way down to the slowest speed allowed.

    A cut of the worst occupant's MSDV by a share x from the reference is then worth exactly
    p_m MSDV_ref (1 − (1 − x)²) / 2 seconds (0.255 p_m MSDV_ref for x = 30 %).
    """
    c = preset.second
    return RewardWeights(
        progress=c * reference.travel_time / (reference.distance / 1000.0), time=-c,
        msdv=-c * preset.msdv_price / (2.0 * math.sqrt(reference.msdv_squared)),
        comfort=-c * preset.comfort_price / (2.0 * math.sqrt(reference.comfort_dose * reference.travel_time)),
        lane=-c * preset.lane_price, energy=-c * preset.energy_price / travellers,
        speed_excess=-c * preset.speed_excess_price,
        terminal=-c * preset.failure_price, occupant_rule="worst",
    )


def exchange_rates(preset: RewardPreset, reference: RewardReference) -> dict[str, float]:
    """What a preset trades at a reference drive, in seconds and as shares of the reference travel time."""
    msdv_ref = math.sqrt(reference.msdv_squared)
    cut = preset.msdv_price * msdv_ref * (1.0 - 0.7**2) / 2.0  # a 30 % cut of worst-occupant MSDV [s]
    return {"msdv_ref": msdv_ref, "comfort_ref": math.sqrt(reference.comfort_dose / reference.travel_time),
            "travel_time_ref": reference.travel_time, "msdv_cut_30_percent_s": cut,
            "msdv_cut_30_percent_share_of_time": cut / reference.travel_time}


REWARD_PRESETS = ("balanced", "gentle", "sickness_first")
"""The shipped presets (``configs/rewards``)."""


@functools.lru_cache(maxsize=32)
def _load_preset(path: Path) -> RewardPreset:
    return load_yaml(path, RewardPreset)


def load_reward_preset(name_or_path: str | Path) -> RewardPreset:
    """A preset from ``configs/rewards/NAME.yaml`` or a YAML path (errors name the file and field)."""
    return _load_preset(resolve_config(name_or_path, "rewards"))


def aggregate_occupants(per_occupant: np.ndarray, rule: OccupantRule) -> np.ndarray:
    """Reduce an ``(N, M)`` per-occupant term over its occupants by ``rule`` (worst, mean or sum).

    One compiled pass over the rows, occupants in order (numpy's reduction over the short occupant axis costs a
    call per vehicle); worst propagates NaN as ``max`` does.
    """
    if rule not in _RULES:
        raise ValueError(f"occupant_rule must be one of worst, mean, sum; got {rule!r}")
    values = np.ascontiguousarray(per_occupant, dtype=np.float64)
    out = np.empty(values.shape[:-1])
    _aggregate_rows(values.reshape(-1, values.shape[-1]), _RULES.index(rule), out.reshape(-1))
    return out


_RULES = ("worst", "mean", "sum")


@numba.njit(cache=True, fastmath=False)
def _aggregate_rows(rows, rule, out):
    """Each row's max (rule 0, NaN if any is NaN), mean (1) or sum (2), summed in column order."""
    for r in range(rows.shape[0]):
        if rule == 0:
            worst = rows[r, 0]
            for c in range(1, rows.shape[1]):
                value = rows[r, c]
                if value > worst or value != value:
                    worst = value
                if worst != worst:
                    break
            out[r] = worst
        else:
            total = 0.0
            for c in range(rows.shape[1]):
                total = total + rows[r, c]
            out[r] = total / rows.shape[1] if rule == 1 else total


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
        ``(N,)`` float64: :func:`weighted_term_sum` of the terms in :data:`REWARD_TERMS` order.
    terms
        The same terms as a plain dict in :data:`REWARD_TERMS` order.
    """
    missing = [name for name in REWARD_TERMS if name not in terms]
    unknown = [name for name in terms if name not in REWARD_TERMS]
    if missing or unknown:
        raise ValueError(f"reward terms: missing {missing}, unknown {unknown}; expected {list(REWARD_TERMS)}")
    ordered = {name: np.asarray(terms[name], dtype=np.float64) for name in REWARD_TERMS}
    table = np.stack(list(ordered.values()))
    reward = np.empty(table.shape[1:])
    weighted_term_sum(table.reshape(len(REWARD_TERMS), -1), weight_vector(weights), reward.reshape(-1))
    return reward, ordered


def weight_vector(weights: RewardWeights) -> np.ndarray:
    """The weights as a ``(T,)`` array in :data:`REWARD_TERMS` order."""
    return np.array([getattr(weights, name) for name in REWARD_TERMS], dtype=np.float64)


@numba.njit(cache=True, fastmath=False)
def weighted_term_sum(table, weights, out):
    """``out[i] = Σ_t weights[t] · table[t, i]``, summed from 0 in term order t = 0, 1, ... (``table`` (T, N)).

    The fixed order makes each vehicle's reward independent of the batch size (the simulation's step calls
    this directly on its (T, N) table of terms; :func:`compute_reward` is the checked entry point).
    """
    for i in range(table.shape[1]):
        total = 0.0
        for term in range(table.shape[0]):
            total = total + weights[term] * table[term, i]
        out[i] = total
