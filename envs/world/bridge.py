"""Floating-bridge deck motion by modal synthesis (spec excitation.md, Floating bridge).

The deck motion of family d ∈ (lateral, vertical, roll) at arc position s is

    u_d(s, t) = Σ_j φ_j(s) q_j(t),   φ_j(s) = sin(j π s / L_b)   (zero at both anchored ends)

(spec excitation.md, "Synthesis"; vehicle_bridge_params.md §1.5). Each modal coordinate q_j is a narrow-band
process: a damped oscillator driven by a first-order low-pass (Ornstein–Uhlenbeck) load,

    q̈ = −ω_j² q − 2 ζ_j ω_j q̇ + f,    ḟ = −ω_c f + √(2 ω_c) w(t),   ω_c = r ω_j   (r = ``load_corner_ratio``),

scaled so that σ_q equals the storm's modal RMS. The coloured load keeps q̈ finite (an oscillator driven by
white noise, i.e. the AR(2) of the recipe, has unbounded acceleration variance). The 3-state system is
discretised exactly once, x_{k+1} = Φ x_k + G e_k with Φ = exp(A Δt) and G Gᵀ = P − Φ P Φᵀ (P the stationary
covariance), so a step costs O(1) per mode and vehicle and the process is stationary from the first sample.

Frames and signs: s is the arc length from the bridge's start (m); lateral is positive to the left of the
+s direction (m), vertical positive up (m), roll positive right-handed about +s (rad). A vehicle driving
towards decreasing s sees lateral and roll with the opposite sign in its own frame. Positions outside
[0, L_b] see no motion.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Annotated

import numpy as np
import scipy.linalg
from kinetosis.envs.config import FrozenModel, load_yaml, resolve_config, tagged
from kinetosis.envs.world.storms import Storm
from pydantic import Field, PositiveFloat, PositiveInt, model_validator

FAMILIES = ("lateral", "vertical", "roll")
"""Deck-motion families, in the order of the last axis of :class:`DeckMotion` arrays."""

INTERPOLATION_POINTS_PER_PERIOD = 40
"""Exact modal updates at least this often per period of the fastest mode (see DeckMotionGenerator)."""

DampingRatio = Annotated[float, Field(gt=0.0, lt=1.0)]


class ModeFamily(FrozenModel):
    """The modes of one deck-motion family.

    Attributes
    ----------
    mode_numbers : list of int
        j of the mode shape sin(j π s / L_b).
    periods : list of float
        Natural periods T_j = 2π/ω_j, s.
    damping_ratios : list of float
        ζ_j, in (0, 1).
    """

    mode_numbers: tagged(list[PositiveInt])
    periods: tagged(list[PositiveFloat])
    damping_ratios: tagged(list[DampingRatio])

    @model_validator(mode="after")
    def _same_lengths(self) -> ModeFamily:
        lengths = {len(self.mode_numbers), len(self.periods), len(self.damping_ratios)}
        if len(lengths) != 1 or not self.mode_numbers:
            raise ValueError(
                "mode_numbers, periods and damping_ratios must be non-empty lists of one length, got "
                f"{len(self.mode_numbers)}, {len(self.periods)}, {len(self.damping_ratios)}"
            )
        return self


class BridgeConfig(FrozenModel):
    """A floating bridge: deck length and the modes of its lateral, vertical and roll families."""

    name: str
    description: str
    length: tagged(PositiveFloat)
    plan_radius: tagged(PositiveFloat)
    deck_height: tagged(PositiveFloat)
    load_corner_ratio: tagged(PositiveFloat)
    lateral: ModeFamily
    vertical: ModeFamily
    roll: ModeFamily


def load_bridge(name_or_path: str | os.PathLike) -> BridgeConfig:
    """Load a shipped bridge (``bjornafjorden``) or any bridge YAML file (errors name file and field)."""
    return load_yaml(resolve_config(name_or_path, "bridges"), BridgeConfig)


@dataclass(frozen=True)
class ModeSet:
    """All modes of a bridge in one storm, flattened over the families (arrays of shape (M,)).

    Attributes
    ----------
    family : ndarray of int
        Index into :data:`FAMILIES`.
    number : ndarray of int
        Mode number j.
    angular_frequency : ndarray
        ω_j, rad/s.
    damping_ratio : ndarray
        ζ_j.
    rms : ndarray
        Target σ of q_j (m for lateral and vertical, rad for roll).
    load_corner : ndarray
        ω_c = r ω_j of the modal load, rad/s.
    """

    family: np.ndarray
    number: np.ndarray
    angular_frequency: np.ndarray
    damping_ratio: np.ndarray
    rms: np.ndarray
    load_corner: np.ndarray


def mode_set(bridge: BridgeConfig, storm: Storm) -> ModeSet:
    """Combine the bridge's modes with the storm's modal RMS; a still deck (``deck_motion: null``) has σ = 0.

    Raises
    ------
    ValueError
        The storm lists a different number of RMS values than the bridge has modes in a family.
    """
    families = [getattr(bridge, name) for name in FAMILIES]
    counts = [len(family.mode_numbers) for family in families]
    if storm.deck_motion is None:
        rms = np.zeros(sum(counts))
    else:
        given = [storm.deck_motion.lateral, storm.deck_motion.vertical, storm.deck_motion.roll]
        for name, count, values in zip(FAMILIES, counts, given, strict=True):
            if len(values) != count:
                raise ValueError(
                    f"storm {storm.name!r}: deck_motion.{'roll_deg' if name == 'roll' else name} has "
                    f"{len(values)} values, bridge {bridge.name!r} has {count} {name} modes"
                )
        rms = np.concatenate([np.asarray(values, dtype=float) for values in given])
    omega = 2.0 * np.pi / np.concatenate([family.periods for family in families])
    return ModeSet(
        family=np.repeat(np.arange(len(FAMILIES)), counts),
        number=np.concatenate([family.mode_numbers for family in families]),
        angular_frequency=omega,
        damping_ratio=np.concatenate([family.damping_ratios for family in families]),
        rms=rms,
        load_corner=bridge.load_corner_ratio * omega,
    )


def _state_matrices(modes: ModeSet) -> tuple[np.ndarray, np.ndarray]:
    """Continuous state matrices of x = (q, q̇, f) per mode for a unit-variance load: A (M,3,3), B (M,3)."""
    n_modes = modes.angular_frequency.size
    omega, zeta, corner = modes.angular_frequency, modes.damping_ratio, modes.load_corner
    a = np.zeros((n_modes, 3, 3))
    a[:, 0, 1] = 1.0
    a[:, 1, 0] = -(omega**2)
    a[:, 1, 1] = -2.0 * zeta * omega
    a[:, 1, 2] = 1.0
    a[:, 2, 2] = -corner
    b = np.zeros((n_modes, 3))
    b[:, 2] = np.sqrt(2.0 * corner)  # OU load with unit variance: ḟ = −ω_c f + √(2 ω_c) w
    return a, b


def _stationary_covariance(modes: ModeSet) -> np.ndarray:
    """Stationary covariance P (M,3,3) of the unit-load state: A P + P Aᵀ + B Bᵀ = 0."""
    a, b = _state_matrices(modes)
    return np.stack(
        [scipy.linalg.solve_continuous_lyapunov(a_m, -np.outer(b_m, b_m)) for a_m, b_m in zip(a, b, strict=True)]
    )


def _load_scale(modes: ModeSet, covariance: np.ndarray) -> np.ndarray:
    """Factor on the unit-load response that gives σ_q = the storm's RMS, shape (M,)."""
    return modes.rms / np.sqrt(covariance[:, 0, 0])


def modal_spectra(modes: ModeSet, frequency: np.ndarray) -> np.ndarray:
    """One-sided PSD of each modal coordinate q_j, shape (M, n_f), in unit²/Hz (m²/Hz or rad²/Hz).

    S_q(f) = c_j² |H_j(ω)|² S_f(ω), H_j = 1/(ω_j² − ω² + 2iζ_j ω_j ω), ω = 2πf, with the unit-variance OU load
    spectrum S_f = 4 ω_c/(ω_c² + ω²) per Hz, and c_j² = σ_j²/P_qq so that ∫ S_q df = σ_j².
    (Mode response: vehicle_bridge_params.md §1.5, step 2.)
    """
    omega = 2.0 * np.pi * np.asarray(frequency, dtype=float)[None, :]
    omega_j = modes.angular_frequency[:, None]
    response = 1.0 / (omega_j**2 - omega**2 + 2j * modes.damping_ratio[:, None] * omega_j * omega)
    corner = modes.load_corner[:, None]
    load = 4.0 * corner / (corner**2 + omega**2)
    scale = _load_scale(modes, _stationary_covariance(modes))
    return (scale**2)[:, None] * np.abs(response) ** 2 * load


def mode_shapes(modes: ModeSet, arc_position: np.ndarray, bridge_length: float) -> tuple[np.ndarray, ...]:
    """φ_j(s) = sin(j π s/L_b) and its first and second derivatives in s, each of shape (*s.shape, M).

    Positions outside [0, L_b] give zeros (the vehicle is off the bridge). sin(jθ) and cos(jθ) come from
    sin θ and cos θ by the angle-addition recurrence, so only one sine and one cosine are evaluated per point.
    """
    s = np.asarray(arc_position, dtype=float)
    on_deck = ((s >= 0.0) & (s <= bridge_length))[..., None]
    theta = np.pi * s / bridge_length
    sin_1, cos_1 = np.sin(theta), np.cos(theta)
    j_max = int(modes.number.max())
    sines = np.empty((*s.shape, j_max + 1))
    cosines = np.empty((*s.shape, j_max + 1))
    sines[..., 0], cosines[..., 0] = 0.0, 1.0
    for j in range(1, j_max + 1):  # harmonics: sin((j)θ) = sin((j−1)θ) cos θ + cos((j−1)θ) sin θ
        sines[..., j] = sines[..., j - 1] * cos_1 + cosines[..., j - 1] * sin_1
        cosines[..., j] = cosines[..., j - 1] * cos_1 - sines[..., j - 1] * sin_1
    wavenumber = modes.number * np.pi / bridge_length
    shape = np.where(on_deck, sines[..., modes.number], 0.0)
    slope = np.where(on_deck, wavenumber * cosines[..., modes.number], 0.0)
    curvature = -(wavenumber**2) * shape
    return shape, slope, curvature


_QUANTITY_POWER = {"displacement": 0, "velocity": 1, "acceleration": 2}


def deck_motion_spectra(
    bridge: BridgeConfig,
    storm: Storm,
    frequency: np.ndarray,
    position: float | None = None,
    quantity: str = "displacement",
) -> dict[str, np.ndarray]:
    """One-sided PSDs of the deck motion, per family, for plotting and checks.

    Parameters
    ----------
    bridge, storm
        The bridge modes and the storm's modal RMS.
    frequency : array_like, shape (n_f,)
        Frequencies f, Hz.
    position : float, optional
        Arc position s, m. If given, the PSD at that point, Σ_j φ_j(s)² S_qj(f) (modes independent), shape
        (n_f,); if omitted, the modal PSDs, shape (M_family, n_f).
    quantity : {"displacement", "velocity", "acceleration"}
        Derivative at fixed s: the PSD is multiplied by (2πf)^(2k), k = 0, 1, 2.

    Returns
    -------
    dict
        ``{"lateral": ..., "vertical": ..., "roll": ...}`` in m²/Hz (lateral, vertical; velocity (m/s)²/Hz,
        acceleration (m/s²)²/Hz) and rad²/Hz (roll; rad²/s²/Hz, rad²/s⁴/Hz).
    """
    if quantity not in _QUANTITY_POWER:
        raise ValueError(f"quantity must be one of {tuple(_QUANTITY_POWER)}, got {quantity!r}")
    frequency = np.asarray(frequency, dtype=float)
    modes = mode_set(bridge, storm)
    spectra = modal_spectra(modes, frequency) * (2.0 * np.pi * frequency) ** (2 * _QUANTITY_POWER[quantity])
    if position is not None:
        shape, _, _ = mode_shapes(modes, np.asarray(position), bridge.length)
        spectra = shape[:, None] ** 2 * spectra
    result = {}
    for index, name in enumerate(FAMILIES):
        selected = spectra[modes.family == index]
        result[name] = selected.sum(axis=0) if position is not None else selected
    return result


@dataclass(frozen=True)
class DeckMotion:
    """Deck motion seen at each axle: arrays of shape (N, n_samples, n_axles, 3), last axis :data:`FAMILIES`.

    Attributes
    ----------
    displacement : ndarray
        Lateral (m), vertical (m), roll (rad).
    velocity : ndarray
        Their time derivatives along the axle's path (m/s, m/s, rad/s).
    acceleration : ndarray
        Second time derivatives along the path (m/s², m/s², rad/s²).
    """

    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


class DeckMotionGenerator:
    """Online, batched deck-motion synthesis for N vehicles, each with its own storm realisation.

    Parameters
    ----------
    bridge : BridgeConfig
        Bridge length and modes.
    storm : Storm
        Modal RMS per family (``deck_motion: null`` gives a still deck).
    n_vehicles : int
        N, the batch size.
    dt : float
        Physics sample interval Δt, s.
    rng : numpy.random.Generator
        Source of every random draw (same seed → same motion to the bit).
    shared : bool
        If True, all vehicles see one realisation (one bridge, one storm); otherwise each vehicle's
        episode has its own, independent realisation (a vector env runs independent episodes).
    """

    def __init__(
        self,
        bridge: BridgeConfig,
        storm: Storm,
        n_vehicles: int,
        dt: float,
        rng: np.random.Generator,
        shared: bool = False,
    ) -> None:
        if n_vehicles < 1:
            raise ValueError(f"n_vehicles must be >= 1, got {n_vehicles}")
        if not dt > 0.0:
            raise ValueError(f"dt must be > 0 s, got {dt}")
        self.bridge = bridge
        self.modes = mode_set(bridge, storm)
        self.n_vehicles = n_vehicles
        self.dt = float(dt)
        self.shared = shared
        self._rng = rng
        covariance = _stationary_covariance(self.modes)
        self._covariance = covariance
        self._discretisations: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        # Exact updates at most every T_min/40 (≥ 40 per period of the fastest mode); Hermite in between.
        shortest_period = float(np.min(2.0 * np.pi / self.modes.angular_frequency))
        self.samples_per_update = max(1, int(shortest_period / (INTERPOLATION_POINTS_PER_PERIOD * self.dt)))
        self._initial_gain = _psd_sqrt(covariance)
        self._scale = _load_scale(self.modes, covariance)
        n_realisations = 1 if shared else n_vehicles
        self._state = np.zeros((n_realisations, self.modes.number.size, 3))
        self.time = np.zeros(n_vehicles)
        self.reset()

    def reset(self, mask: np.ndarray | None = None) -> None:
        """Draw new stationary realisations for the vehicles in ``mask`` (all if None) and zero their time.

        With ``shared=True`` the one realisation is redrawn only when every vehicle resets; a partial reset
        lets the restarted vehicles enter the ongoing storm.
        """
        mask = np.ones(self.n_vehicles, dtype=bool) if mask is None else np.asarray(mask, dtype=bool)
        if mask.shape != (self.n_vehicles,):
            raise ValueError(f"mask must have shape ({self.n_vehicles},), got {mask.shape}")
        self.time[mask] = 0.0
        realisation_mask = mask.all(keepdims=True) if self.shared else mask
        count = int(realisation_mask.sum())
        if count:
            draws = self._rng.standard_normal((count, self.modes.number.size, 3))
            self._state[realisation_mask] = np.einsum("mij,rmj->rmi", self._initial_gain, draws)

    def step(self, arc_position: np.ndarray, along_deck_speed: np.ndarray | None = None) -> DeckMotion:
        """Advance n_samples physics samples and return the motion at each axle.

        Parameters
        ----------
        arc_position : ndarray, shape (N, n_samples, n_axles)
            Arc position s of each axle at each sample, m (outside [0, L_b]: no motion). Sample i is at
            time t + i Δt, t being the time at the start of the call.
        along_deck_speed : ndarray, shape (N,) or (N, n_samples), optional
            ṡ, m/s. If given, velocity and acceleration include the convective terms of moving along the
            mode shapes, d/dt u(s(t), t) = Σ (φ q̇ + ṡ φ' q) and Σ (φ q̈ + 2ṡ φ' q̇ + ṡ² φ'' q) (s̈ neglected);
            otherwise they are the local derivatives at fixed s.

        Returns
        -------
        DeckMotion
        """
        arc_position = np.asarray(arc_position, dtype=float)
        if arc_position.ndim != 3 or arc_position.shape[0] != self.n_vehicles:
            raise ValueError(
                f"arc_position must have shape (N={self.n_vehicles}, n_samples, n_axles), got {arc_position.shape}"
            )
        n_samples = arc_position.shape[1]
        q, q_dot, q_ddot = (
            np.broadcast_to(x, (self.n_vehicles, *x.shape[1:]))[:, :, None, :] for x in self._advance(n_samples)
        )
        shape, slope, curvature = mode_shapes(self.modes, arc_position, self.bridge.length)
        family_sum = np.eye(len(FAMILIES))[self.modes.family]  # (M, 3): sums the modes of each family
        displacement = shape * q
        velocity = shape * q_dot
        acceleration = shape * q_ddot
        if along_deck_speed is not None:
            speed = np.asarray(along_deck_speed, dtype=float).reshape(self.n_vehicles, -1)
            speed = np.broadcast_to(speed, (self.n_vehicles, n_samples))[:, :, None, None]
            velocity = velocity + speed * slope * q
            acceleration = acceleration + 2.0 * speed * slope * q_dot + speed**2 * curvature * q
        return DeckMotion(displacement @ family_sum, velocity @ family_sum, acceleration @ family_sum)

    def _discretisation(self, n_steps: int) -> tuple[np.ndarray, np.ndarray]:
        """Block-diagonal (3M × 3M) Φ = exp(A h) and noise gain G, G Gᵀ = P − Φ P Φᵀ, for h = n_steps Δt.

        G Gᵀ = P − Φ P Φᵀ is the exact discrete noise of a stationary process; the symmetric square root is
        used because the (q, q) entry is O(h⁵) and nearly singular for small h.
        """
        if n_steps not in self._discretisations:
            a, _ = _state_matrices(self.modes)
            transition = np.stack([scipy.linalg.expm(a_m * n_steps * self.dt) for a_m in a])
            noise_cov = self._covariance - transition @ self._covariance @ np.swapaxes(transition, 1, 2)
            self._discretisations[n_steps] = (
                scipy.linalg.block_diag(*transition),
                scipy.linalg.block_diag(*_psd_sqrt(noise_cov)),
            )
        return self._discretisations[n_steps]

    def _advance(self, n_samples: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Modal q, q̇, q̈ at the n_samples sample times, each (R, n_samples, M); the state moves on n_samples Δt.

        The state is updated exactly every ``samples_per_update`` samples (h = that many Δt); between updates
        q is the cubic Hermite interpolant of (q, q̇) at both ends, q̇ that of (q̇, q̈), the load f is linear,
        and q̈ follows from the modal equation. Sample i of the call is at t + i Δt.
        """
        n_realisations, n_modes, _ = self._state.shape
        omega, zeta = self.modes.angular_frequency, self.modes.damping_ratio
        history = np.empty((n_realisations, n_samples, n_modes, 3))
        start = self._state
        first = 0
        while first < n_samples:
            n_steps = min(self.samples_per_update, n_samples - first)
            transition, noise_gain = self._discretisation(n_steps)
            noise = self._rng.standard_normal((n_realisations, 3 * n_modes))
            end = (start.reshape(n_realisations, -1) @ transition.T + noise @ noise_gain.T).reshape(start.shape)
            history[:, first : first + n_steps] = _hermite(start, end, n_steps, n_steps * self.dt, omega, zeta)
            start = end
            first += n_steps
        self._state = start
        self.time += n_samples * self.dt
        q, q_dot, load = history[..., 0], history[..., 1], history[..., 2]
        q_ddot = -(omega**2) * q - 2.0 * zeta * omega * q_dot + load  # modal equation of motion
        return q * self._scale, q_dot * self._scale, q_ddot * self._scale


def _hermite(
    start: np.ndarray, end: np.ndarray, n_steps: int, interval: float, omega: np.ndarray, zeta: np.ndarray
) -> np.ndarray:
    """States (q, q̇, f) at τ = i/n_steps, i < n_steps, between two exact states of shape (R, M, 3).

    Returns shape (R, n_steps, M, 3). Cubic Hermite basis h00, h10, h01, h11 on [0, 1].
    """
    tau = (np.arange(n_steps) / n_steps)[None, :, None]
    h00, h10 = 2 * tau**3 - 3 * tau**2 + 1, tau**3 - 2 * tau**2 + tau
    h01, h11 = -2 * tau**3 + 3 * tau**2, tau**3 - tau**2

    def acceleration(state: np.ndarray) -> np.ndarray:
        return -(omega**2) * state[..., 0] - 2.0 * zeta * omega * state[..., 1] + state[..., 2]

    a0, a1 = acceleration(start)[:, None], acceleration(end)[:, None]
    s0, s1 = start[:, None], end[:, None]
    q = h00 * s0[..., 0] + h10 * interval * s0[..., 1] + h01 * s1[..., 0] + h11 * interval * s1[..., 1]
    q_dot = h00 * s0[..., 1] + h10 * interval * a0 + h01 * s1[..., 1] + h11 * interval * a1
    load = (1 - tau) * s0[..., 2] + tau * s1[..., 2]
    return np.stack([q, q_dot, load], axis=-1)


def _psd_sqrt(matrices: np.ndarray) -> np.ndarray:
    """Symmetric square root G (G Gᵀ = C) of a stack of symmetric positive semi-definite matrices."""
    eigenvalues, eigenvectors = np.linalg.eigh(0.5 * (matrices + np.swapaxes(matrices, -1, -2)))
    return eigenvectors * np.sqrt(np.clip(eigenvalues, 0.0, None))[..., None, :]
