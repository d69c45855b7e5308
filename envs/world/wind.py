"""Wind at a moving vehicle: mean wind, N400/Kaimal turbulence along the vehicle's path, discrete gusts,
and the relative wind speed and yaw angle that drive the aerodynamic loads (spec excitation.md, Wind).

Frames and signs
----------------
* World: x east, y north, z up. Vehicle heading ψ is measured counter-clockwise from east (rad).
* Vehicle: x forward, y left, z up.
* Wind direction θ is meteorological: where the wind blows FROM, clockwise from north (rad).
* β is the from-direction of the wind relative to the heading, positive clockwise (from the right):
  β = 0 head wind, β = π/2 wind from the right (blowing towards +y), β = π tail wind. With these
  definitions β = θ + ψ − π/2 (:func:`mean_wind_angle`), and the wind velocity in the vehicle frame is
  U (−cos β, sin β).
* Relative wind (spec formula): u_x = v + U cos β, u_y = U sin β − v_y − ẏ_deck, V_rel = √(u_x² + u_y²),
  yaw angle β_w = atan2(u_y, u_x): (−u_x, u_y) is the air velocity relative to the vehicle, so β_w > 0
  when the relative flow comes from the right and pushes the vehicle to the left (+y).

Turbulence along the path
-------------------------
Frozen turbulence (Taylor): the field is carried by the mean wind and the vehicle crosses it with the
mean relative velocity, so the time spectrum it sees is the N400/Kaimal spectrum with Ū replaced by the
effective speed U_eff = |Ū − v| of that relative motion (the mean-wind V_rel), per component i ∈ (u, v, w):

    S_i(f) = σ_i² (A_i L_i/U_eff) / (1 + 1.5 A_i f L_i/U_eff)^(5/3),   σ_i = I_i Ū

(n S/σ² = A n̂/(1 + 1.5 A n̂)^(5/3), n̂ = n L/U; costabm buffeting.py S_a_func). The variance is unchanged by
the motion; only the time scale is Doppler-compressed. Approximations: the along-wind scale xL_i is used
along the relative path whatever its direction (the cross-wind scales yL_i are shorter, so a vehicle
crossing the wind sees slightly too slowly varying turbulence), and U_eff is held at its mean over each
call and floored at :data:`MIN_EFFECTIVE_SPEED`.

Generation: each component is a sum of :data:`OU_WEIGHTS`.size independent Ornstein–Uhlenbeck processes
with time constants τ_k = θ_k · 1.5 A_i L_i/U_eff and variances w_k σ_i² (Σ w_k = 1, so the RMS is exact).
The weights and θ_k were fitted once (least squares on the dB error) to (1 + x)^(−5/3), x = 1.5 A f L/U_eff;
over x ∈ :data:`KAIMAL_FIT_BAND` the generator's PSD is within :data:`KAIMAL_FIT_MAX_ERROR_DB` of the N400
spectrum, beyond it it falls as f⁻² instead of f^(−5/3). Each process is discretised exactly,
x ← a x + √(1 − a²) s e, a = exp(−Δt/τ), so a changing U_eff keeps the variance: O(6) per sample, component
and vehicle, batched over N.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numba
import numpy as np
from kinetosis.envs.world.noise import SeedLike, VehicleNormals, as_generator, masked_indices, vehicle_generators
from kinetosis.envs.world.storms import Storm, WindConditions

COMPONENTS = ("u", "v", "w")
"""Turbulence components: along the mean wind, horizontal across it (positive: increases β), vertical."""

_FITTED_WEIGHTS = np.array(
    [9.80523214e-02, 5.31518423e-01, 2.90174336e-01, 6.30453445e-02, 1.38875343e-02, 3.32204098e-03]
)
OU_WEIGHTS = _FITTED_WEIGHTS / _FITTED_WEIGHTS.sum()
"""Variance shares w_k of the OU terms (sum exactly 1)."""

OU_TIME_FACTORS = np.array(
    [7.49065752e-01, 1.45799588e-01, 2.93336714e-02, 3.68168920e-03, 4.03597940e-04, 4.16184252e-05]
)
"""θ_k: τ_k = θ_k · 1.5 A L / U_eff, s."""

KAIMAL_FIT_BAND = (1e-2, 1e4)
"""Band of x = 1.5 A f L/U_eff over which the OU sum matches the N400 spectrum."""

KAIMAL_FIT_MAX_ERROR_DB = 0.22
"""Largest |10 log10(S_generator/S_N400)| over :data:`KAIMAL_FIT_BAND`, dB."""

MIN_EFFECTIVE_SPEED = 1.0
"""Floor on U_eff, m/s: frozen turbulence needs relative motion through the field."""


def _wind(wind: WindConditions | Storm) -> WindConditions:
    return wind.wind if isinstance(wind, Storm) else wind


def _component_index(component: str) -> int:
    if component not in COMPONENTS:
        raise ValueError(f"component must be one of {COMPONENTS}, got {component!r}")
    return COMPONENTS.index(component)


def _time_scale(wind: WindConditions, effective_speed: np.ndarray) -> np.ndarray:
    """c_i = 1.5 A_i L_i / U_eff, s, shape (*U_eff.shape, 3)."""
    speed = np.maximum(np.asarray(effective_speed, dtype=float), MIN_EFFECTIVE_SPEED)[..., None]
    return 1.5 * wind.spectrum_constant.as_array() * wind.length_scale.as_array() / speed


def wind_spectrum(
    wind: WindConditions | Storm,
    frequency: np.ndarray,
    component: str = "u",
    mean_speed: float | None = None,
) -> np.ndarray:
    """One-sided N400/Kaimal PSD of a turbulence component, (m/s)²/Hz.

    S(f) = σ² (A L/U) / (1 + 1.5 A f L/U)^(5/3), σ = I Ū (costabm buffeting.py S_a_func, N400 form).

    Parameters
    ----------
    wind : WindConditions or Storm
        Storm wind (σ from I and the storm's Ū).
    frequency : array_like
        f, Hz (≥ 0).
    component : {"u", "v", "w"}
    mean_speed : float, optional
        U in n̂ = f L/U, m/s: the storm's Ū for a fixed point (default), or the effective speed U_eff of a
        moving vehicle through the frozen field (floored at :data:`MIN_EFFECTIVE_SPEED`).
    """
    wind = _wind(wind)
    index = _component_index(component)
    frequency = np.asarray(frequency, dtype=float)
    if np.any(frequency < 0):
        raise ValueError("frequency must be >= 0 Hz")
    speed = max(wind.mean_speed if mean_speed is None else float(mean_speed), MIN_EFFECTIVE_SPEED)
    sigma = wind.turbulence_std[index]
    scale = wind.spectrum_constant.as_array()[index] * wind.length_scale.as_array()[index] / speed
    return sigma**2 * scale / (1.0 + 1.5 * scale * frequency) ** (5.0 / 3.0)


def generator_spectrum(
    wind: WindConditions | Storm, frequency: np.ndarray, component: str = "u", mean_speed: float | None = None
) -> np.ndarray:
    """One-sided PSD of :class:`TurbulenceGenerator`'s output (sum of OU processes), (m/s)²/Hz.

    S(f) = σ² Σ_k w_k 4 τ_k / (1 + (2π f τ_k)²) (continuous time; sampling adds aliasing near Nyquist).
    """
    wind = _wind(wind)
    index = _component_index(component)
    speed = wind.mean_speed if mean_speed is None else float(mean_speed)
    tau = OU_TIME_FACTORS * _time_scale(wind, speed)[index]
    frequency = np.asarray(frequency, dtype=float)[..., None]
    lorentzians = 4.0 * tau / (1.0 + (2.0 * np.pi * frequency * tau) ** 2)
    return wind.turbulence_std[index] ** 2 * (OU_WEIGHTS * lorentzians).sum(axis=-1)


def mean_wind_angle(direction: float | np.ndarray, heading: np.ndarray) -> np.ndarray:
    """β = θ + ψ − π/2, wrapped to (−π, π]: the wind's from-direction relative to the heading, rad.

    Parameters
    ----------
    direction : float or ndarray
        Meteorological from-direction θ, rad clockwise from north.
    heading : ndarray
        Vehicle heading ψ, rad counter-clockwise from east.
    """
    angle = np.asarray(direction) + np.asarray(heading) - 0.5 * np.pi
    return np.pi - np.mod(np.pi - angle, 2.0 * np.pi)


def relative_wind(
    wind_speed: np.ndarray,
    wind_angle: np.ndarray,
    speed: np.ndarray,
    lateral_velocity: np.ndarray | float = 0.0,
    deck_lateral_velocity: np.ndarray | float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Relative wind speed V_rel and yaw angle β_w (spec excitation.md, Wind; Baker's quasi-steady form).

    u_x = v + U cos β, u_y = U sin β − v_y − ẏ_deck, V_rel = √(u_x² + u_y²), β_w = atan2(u_y, u_x).

    Parameters
    ----------
    wind_speed : ndarray
        Horizontal wind speed U at the vehicle, m/s.
    wind_angle : ndarray
        β, the wind's from-direction relative to the heading, rad (positive from the right).
    speed : ndarray
        Forward speed v, m/s.
    lateral_velocity : ndarray or float
        Vehicle lateral velocity v_y relative to the road (deck), positive left, m/s.
    deck_lateral_velocity : ndarray or float
        Deck lateral velocity ẏ_deck in the vehicle frame, positive left, m/s.

    Returns
    -------
    relative_speed, yaw_angle : ndarray
        V_rel (m/s) and β_w (rad, in (−π, π]), broadcast over the inputs.
    """
    along = np.asarray(speed) + np.asarray(wind_speed) * np.cos(wind_angle)
    across = np.asarray(wind_speed) * np.sin(wind_angle) - lateral_velocity - deck_lateral_velocity
    return np.hypot(along, across), np.arctan2(across, along)


def one_minus_cosine_gust(
    time: np.ndarray, start_time: np.ndarray | float, duration: np.ndarray | float, amplitude: np.ndarray | float
) -> np.ndarray:
    """Extra along-wind speed of a 1 − cos gust, m/s (spec excitation.md, Discrete gusts).

    ΔU(t) = (ΔU/2)(1 − cos(2π (t − t₀)/T_g)) for t₀ ≤ t ≤ t₀ + T_g, else 0; the peak ΔU is at t₀ + T_g/2.
    For a gust of length L_g met at speed v, T_g = L_g / v.

    Parameters
    ----------
    time, start_time, duration, amplitude : array_like
        t, t₀, T_g (s, > 0) and ΔU (m/s), broadcast together.
    """
    duration = np.asarray(duration, dtype=float)
    if np.any(duration <= 0):
        raise ValueError("duration must be > 0 s")
    elapsed = np.asarray(time, dtype=float) - start_time
    active = (elapsed >= 0.0) & (elapsed <= duration)
    return np.where(active, 0.5 * np.asarray(amplitude) * (1.0 - np.cos(2.0 * np.pi * elapsed / duration)), 0.0)


def chinese_hat_gust(
    time: np.ndarray, start_time: np.ndarray | float, amplitude: np.ndarray | float, e_folding_time: np.ndarray | float
) -> np.ndarray:
    """Extra along-wind speed of a "Chinese hat" gust (EN 14067-6 style), m/s (spec excitation.md).

    Exponential rise and decay with e-folding time τ about the peak t_p = t₀ + 3τ, shifted and rescaled so
    that it starts and ends at zero and peaks at exactly ΔU:
    ΔU(t) = ΔU (exp(−|t − t_p|/τ) − e⁻³)/(1 − e⁻³) for |t − t_p| ≤ 3τ, else 0 (duration 6τ).
    The storm's default amplitude is ΔU = g σ_u (:attr:`WindConditions.hat_gust_amplitude`).

    Parameters
    ----------
    time, start_time, amplitude, e_folding_time : array_like
        t, t₀ (s), ΔU (m/s) and τ (s, > 0), broadcast together.
    """
    e_folding_time = np.asarray(e_folding_time, dtype=float)
    if np.any(e_folding_time <= 0):
        raise ValueError("e_folding_time must be > 0 s")
    distance = np.abs(np.asarray(time, dtype=float) - start_time - 3.0 * e_folding_time) / e_folding_time
    floor = np.exp(-3.0)
    shape = (np.exp(-np.minimum(distance, 3.0)) - floor) / (1.0 - floor)
    return np.asarray(amplitude) * shape


class TurbulenceGenerator:
    """Online turbulence (u′, v′, w′) seen by N moving vehicles; see the module notes for the method.

    Every vehicle draws from its own normal stream (:class:`~kinetosis.envs.world.noise.VehicleNormals`) and
    its OU update is computed element by element, so vehicle i's turbulence is bit-identical for any N and
    whatever the other vehicles' resets.

    Parameters
    ----------
    wind : WindConditions or Storm
        σ_i = I_i Ū, length scales and spectrum constants.
    n_vehicles : int
        N.
    dt : float
        Sample interval Δt, s.
    seed : int, SeedSequence, Generator, None, or a sequence of N of those
        Vehicle i's stream: entry i of a sequence, else child i spawned from the one seed or Generator
        (:func:`~kinetosis.envs.world.noise.vehicle_generators`). Same seeds → same turbulence to the bit.
    """

    def __init__(
        self, wind: WindConditions | Storm, n_vehicles: int, dt: float, seed: SeedLike | Sequence[SeedLike] = None
    ) -> None:
        if n_vehicles < 1:
            raise ValueError(f"n_vehicles must be >= 1, got {n_vehicles}")
        if not dt > 0.0:
            raise ValueError(f"dt must be > 0 s, got {dt}")
        self.wind = _wind(wind)
        self.n_vehicles = n_vehicles
        self.dt = float(dt)
        # Standard deviation of each OU term, (3, K): σ_i √w_k.
        self._term_std = self.wind.turbulence_std[:, None] * np.sqrt(OU_WEIGHTS)
        generators = vehicle_generators(seed, n_vehicles)
        self._state = self._stationary_states(generators)
        self._normals = VehicleNormals(generators, n_vehicles)

    def reset(self, mask: np.ndarray | None = None, seeds: Sequence[SeedLike] | None = None) -> None:
        """Draw stationary initial states for the vehicles in ``mask`` (all if None) from new streams.

        Parameters
        ----------
        mask : ndarray of bool, shape (N,), optional
        seeds : sequence, optional
            One int/SeedSequence/Generator per True entry of ``mask``, in order (vector-env autoreset). If
            omitted, each reset vehicle continues with a child spawned from its own current Generator, so
            its realisation still depends only on its own seed and history.
        """
        chosen = masked_indices(mask, self.n_vehicles)
        if seeds is None:
            generators = [self._normals.generators[vehicle].spawn(1)[0] for vehicle in chosen]
        elif len(seeds) != chosen.size:
            raise ValueError(f"seeds: got {len(seeds)}, accepted: one per True entry of mask ({chosen.size})")
        else:
            generators = [as_generator(seed) for seed in seeds]
        if chosen.size:
            self._state[chosen] = self._stationary_states(generators)
        self._normals.reseed(np.isin(np.arange(self.n_vehicles), chosen), generators)

    def _stationary_states(self, generators: list[np.random.Generator]) -> np.ndarray:
        """OU terms drawn from their stationary law N(0, σ_i² w_k), one Generator per vehicle: (n, 3, K)."""
        draws = np.stack([generator.standard_normal(self._term_std.shape) for generator in generators])
        return draws * self._term_std

    def sample(self, effective_speed: np.ndarray, n_samples: int) -> np.ndarray:
        """The next n_samples of (u′, v′, w′), m/s, shape (N, n_samples, 3); sample i is at t + i Δt.

        Parameters
        ----------
        effective_speed : ndarray, shape (N,)
            U_eff, the vehicle's mean speed relative to the air, m/s (sets the Doppler-shifted time scales).
        n_samples : int
            Number of samples, ≥ 1.
        """
        effective_speed = np.asarray(effective_speed, dtype=float)
        if effective_speed.shape != (self.n_vehicles,):
            raise ValueError(f"effective_speed must have shape ({self.n_vehicles},), got {effective_speed.shape}")
        if n_samples < 1:
            raise ValueError(f"n_samples must be >= 1, got {n_samples}")
        tau = _time_scale(self.wind, effective_speed)[..., None] * OU_TIME_FACTORS  # (N, 3, K), s
        decay = np.exp(-self.dt / tau)
        gain = np.sqrt(1.0 - decay**2) * self._term_std  # exact OU step keeps the variance
        noise = self._normals.draw((n_samples, *self._state.shape[1:]))
        output = np.empty((self.n_vehicles, n_samples, len(COMPONENTS)))
        _advance_turbulence(self._state, decay, gain, noise, output)
        return output


def advance_turbulence_numpy(
    state: np.ndarray, decay: np.ndarray, gain: np.ndarray, noise: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Reference (numpy) for the compiled OU-sum kernel: the same operations in the same order.

    Parameters
    ----------
    state, decay, gain : ndarray, shape (N, 3, K)
        OU terms x_k, a_k = exp(−Δt/τ_k) and √(1 − a_k²) σ_i √w_k.
    noise : ndarray, shape (N, n_samples, 3, K)
        Standard normals e.

    Returns
    -------
    output, state : ndarray
        Σ_k x_k at each sample, shape (N, n_samples, 3), and the state after the last sample.
    """
    output = np.empty(noise.shape[:3])
    for sample in range(noise.shape[1]):
        total = state[..., 0]
        for term in range(1, state.shape[-1]):
            total = total + state[..., term]
        output[:, sample] = total
        state = decay * state + gain * noise[:, sample]  # x ← a x + √(1 − a²) s e (exact OU step)
    return output, state


@numba.njit(cache=True)
def _advance_turbulence(
    state: np.ndarray, decay: np.ndarray, gain: np.ndarray, noise: np.ndarray, output: np.ndarray
) -> None:
    """Compiled :func:`advance_turbulence_numpy`: ``state`` is advanced in place, ``output`` filled."""
    n_vehicles, n_samples, n_components, n_terms = noise.shape
    for vehicle in range(n_vehicles):
        for component in range(n_components):
            for sample in range(n_samples):
                total = state[vehicle, component, 0]
                for term in range(1, n_terms):
                    total = total + state[vehicle, component, term]
                output[vehicle, sample, component] = total
                for term in range(n_terms):
                    state[vehicle, component, term] = (
                        decay[vehicle, component, term] * state[vehicle, component, term]
                        + gain[vehicle, component, term] * noise[vehicle, sample, component, term]
                    )


@dataclass(frozen=True)
class WindSample:
    """Wind at N vehicles over n_samples samples; every array has shape (N, n_samples).

    Attributes
    ----------
    wind_speed : ndarray
        Horizontal wind speed U at the vehicle (mean + gust + turbulence), m/s.
    wind_angle : ndarray
        β of that wind relative to the heading, rad.
    vertical : ndarray
        Vertical turbulence w′, m/s (not used by the quasi-steady loads).
    relative_speed : ndarray
        V_rel, m/s.
    yaw_angle : ndarray
        β_w, rad.
    """

    wind_speed: np.ndarray
    wind_angle: np.ndarray
    vertical: np.ndarray
    relative_speed: np.ndarray
    yaw_angle: np.ndarray


class WindModel:
    """Storm wind at N moving vehicles: mean wind, turbulence along the path, optional gusts, relative wind.

    Parameters
    ----------
    wind : WindConditions or Storm
    n_vehicles : int
    dt : float
        Physics sample interval Δt, s.
    seed : int, SeedSequence, Generator, None, or a sequence of N of those
        Per-vehicle turbulence streams (see :class:`TurbulenceGenerator`).
    """

    def __init__(
        self, wind: WindConditions | Storm, n_vehicles: int, dt: float, seed: SeedLike | Sequence[SeedLike] = None
    ) -> None:
        self.wind = _wind(wind)
        self.turbulence = TurbulenceGenerator(self.wind, n_vehicles, dt, seed)

    def reset(self, mask: np.ndarray | None = None, seeds: Sequence[SeedLike] | None = None) -> None:
        """New turbulence realisations for the vehicles in ``mask`` (all if None); see
        :meth:`TurbulenceGenerator.reset` for ``seeds`` (one per True entry of ``mask``)."""
        self.turbulence.reset(mask, seeds)

    def sample(
        self,
        heading: np.ndarray,
        speed: np.ndarray,
        n_samples: int,
        lateral_velocity: np.ndarray | float = 0.0,
        deck_lateral_velocity: np.ndarray | float = 0.0,
        gust_speed: np.ndarray | float = 0.0,
    ) -> WindSample:
        """Wind over the next n_samples samples.

        Parameters
        ----------
        heading : ndarray, shape (N,) or (N, n_samples)
            ψ, rad counter-clockwise from east (for a route, the local route heading plus the vehicle's yaw).
        speed : ndarray, shape (N,) or (N, n_samples)
            Forward speed v, m/s.
        n_samples : int
        lateral_velocity, deck_lateral_velocity : ndarray or float, broadcastable to (N, n_samples)
            v_y relative to the deck and ẏ_deck, vehicle frame, positive left, m/s.
        gust_speed : ndarray or float, broadcastable to (N, n_samples)
            Extra along-wind speed from :func:`one_minus_cosine_gust` / :func:`chinese_hat_gust`, m/s.
        """
        shape = (self.turbulence.n_vehicles, n_samples)
        heading = np.broadcast_to(np.asarray(heading, dtype=float).reshape(shape[0], -1), shape)
        speed = np.broadcast_to(np.asarray(speed, dtype=float).reshape(shape[0], -1), shape)
        mean_angle = mean_wind_angle(self.wind.direction, heading)
        mean_relative_speed, _ = relative_wind(
            self.wind.mean_speed, mean_angle, speed, lateral_velocity, deck_lateral_velocity
        )
        turbulence = self.turbulence.sample(mean_relative_speed.mean(axis=1), n_samples)
        along = self.wind.mean_speed + gust_speed + turbulence[..., 0]
        wind_speed = np.hypot(along, turbulence[..., 1])
        wind_angle = mean_angle + np.arctan2(turbulence[..., 1], along)
        relative_speed, yaw_angle = relative_wind(
            wind_speed, wind_angle, speed, lateral_velocity, deck_lateral_velocity
        )
        return WindSample(wind_speed, wind_angle, turbulence[..., 2], relative_speed, yaw_angle)
