"""Storm conditions: mean wind, turbulence, discrete-gust options and floating-bridge deck-motion RMS.

A storm is data (``configs/storms/<name>.yaml``; shipped: ``none``, ``1_year``, ``2_year``; any YAML file of
the same schema is a user-defined storm). Values follow ``shared/spec/excitation.md`` (Wind, Floating bridge):
the Bjørnafjorden design basis as implemented in the ``costabm/floating_bridge_inhomogeneous_skew_winds``
research model (buffeting.py) for the wind, and engineering estimates for the deck response.

Conventions
-----------
* ``direction_deg`` is meteorological: the direction the wind blows FROM, in degrees clockwise from north
  (0 = from the north, 90 = from the east). It is converted once, to radians, by :attr:`WindConditions.direction`.
* Turbulence components: u along the mean wind, v horizontal and perpendicular to it, w vertical.
* Deck-motion RMS values are per mode, in the order of the bridge's mode list for the same family
  (``configs/bridges/*.yaml``): lateral and vertical in m, roll in degrees in YAML (``roll_deg``), radians
  through :attr:`DeckMotionRms.roll`.
"""

from __future__ import annotations

import os
from typing import Annotated

import numpy as np
from kinetosis.envs.config import FrozenModel, load_yaml, resolve_config, tagged
from pydantic import Field, NonNegativeFloat, PositiveFloat

Direction = Annotated[float, Field(ge=0.0, lt=360.0)]


class ComponentNonNegative(FrozenModel):
    """One non-negative value per turbulence component (u, v, w)."""

    u: tagged(NonNegativeFloat)
    v: tagged(NonNegativeFloat)
    w: tagged(NonNegativeFloat)

    def as_array(self) -> np.ndarray:
        """The values as an array of shape (3,), order u, v, w."""
        return np.array([self.u, self.v, self.w])


class ComponentPositive(ComponentNonNegative):
    """One positive value per turbulence component (u, v, w)."""

    u: tagged(PositiveFloat)
    v: tagged(PositiveFloat)
    w: tagged(PositiveFloat)


class GustOptions(FrozenModel):
    """Defaults for the discrete gusts of :mod:`kinetosis.envs.world.wind`.

    Attributes
    ----------
    peak_factor : float
        g in the "Chinese hat" amplitude ΔU = g σ_u (dimensionless, spec: g ≈ 3).
    e_folding_time : float
        τ of the hat's exponential rise and decay, s (spec: xL_u/(3Ū) … xL_u/Ū).
    cosine_length : float
        Gust length L_g of the 1 − cos gust, m; its duration is T_g = L_g / v at vehicle speed v.
    """

    peak_factor: tagged(PositiveFloat)
    e_folding_time: tagged(PositiveFloat)
    cosine_length: tagged(PositiveFloat)


class WindConditions(FrozenModel):
    """Mean wind and N400/Kaimal turbulence at deck height (spec excitation.md, Wind table).

    Attributes
    ----------
    mean_speed : float
        10-min mean wind speed Ū at ``reference_height``, m/s (0 = still air).
    direction_deg : float
        Meteorological direction the wind blows from, degrees clockwise from north, [0, 360).
    reference_height : float
        Height above the water or road at which the values hold, m.
    turbulence_intensity : ComponentNonNegative
        I_u, I_v, I_w: σ_i = I_i Ū (dimensionless).
    length_scale : ComponentPositive
        Along-wind integral length scales xL_u, xL_v, xL_w, m.
    spectrum_constant : ComponentPositive
        A_u, A_v, A_w of n S/σ² = A n̂ / (1 + 1.5 A n̂)^(5/3).
    air_density : float
        ρ, kg/m³.
    gust : GustOptions
        Discrete-gust defaults.
    """

    mean_speed: tagged(NonNegativeFloat)
    direction_deg: tagged(Direction)
    reference_height: tagged(PositiveFloat)
    turbulence_intensity: ComponentNonNegative
    length_scale: ComponentPositive
    spectrum_constant: ComponentPositive
    air_density: tagged(PositiveFloat)
    gust: GustOptions

    @property
    def direction(self) -> float:
        """Meteorological from-direction, rad clockwise from north."""
        return float(np.deg2rad(self.direction_deg))

    @property
    def turbulence_std(self) -> np.ndarray:
        """σ_u, σ_v, σ_w = I_i Ū, m/s, shape (3,)."""
        return self.turbulence_intensity.as_array() * self.mean_speed

    @property
    def hat_gust_amplitude(self) -> float:
        """Peak of the "Chinese hat" gust ΔU = g σ_u, m/s (spec excitation.md, Discrete gusts)."""
        return self.gust.peak_factor * float(self.turbulence_std[0])


class DeckMotionRms(FrozenModel):
    """RMS of each deck mode's modal coordinate in this storm (order = the bridge's mode list).

    Attributes
    ----------
    lateral : list of float
        σ of the lateral (sway) modal coordinates, m.
    vertical : list of float
        σ of the vertical (heave) modal coordinates, m.
    roll_deg : list of float
        σ of the roll (torsion) modal coordinates, degrees.
    """

    lateral: tagged(list[NonNegativeFloat])
    vertical: tagged(list[NonNegativeFloat])
    roll_deg: tagged(list[NonNegativeFloat])

    @property
    def roll(self) -> list[float]:
        """σ of the roll modal coordinates, rad."""
        return [float(np.deg2rad(value)) for value in self.roll_deg]


class Storm(FrozenModel):
    """A storm condition: wind at deck height and, on a floating bridge, the deck-motion RMS per mode.

    ``deck_motion`` is ``None`` for a still deck (the ``none`` storm).
    """

    name: str
    description: str
    wind: WindConditions
    deck_motion: DeckMotionRms | None = None


def load_storm(name_or_path: str | os.PathLike) -> Storm:
    """Load a shipped storm (``none``, ``1_year``, ``2_year``) or any storm YAML file.

    Raises
    ------
    ConfigError
        The file is missing, not YAML, or a field is misspelled or out of range (the message names it).
    """
    return load_yaml(resolve_config(name_or_path, "storms"), Storm)
