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
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Annotated

import numba
import numpy as np
import scipy.linalg
from kinetosis.envs.config import FrozenModel, load_yaml, resolve_config, tagged
from kinetosis.envs.world.noise import SeedLike, VehicleNormals, as_generator, masked_indices, vehicle_generators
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
    acceleration : ndarray or None
        Second time derivatives along the path (m/s², m/s², rad/s²); None where the step was asked for
        displacement and velocity only.
    """

    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray | None


class DeckMotionGenerator:
    """Online, batched deck-motion synthesis for N vehicles, each with its own storm realisation.

    Each realisation draws from its own normal stream (:class:`~kinetosis.envs.world.noise.VehicleNormals`)
    and every step is one compiled call that works vehicle by vehicle (the loops over samples innermost;
    :func:`advance_modes_numpy` and :func:`synthesise_numpy` are the numpy references), so vehicle i's motion
    is bit-identical for any N, at any place in the batch and whatever the other vehicles' resets. A vehicle
    off the deck for a whole call costs only its exact modal updates.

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
    seed : int, SeedSequence, Generator, None, or a sequence of those
        Per-vehicle streams: entry i of a sequence of N, else child i spawned from the one seed or Generator
        (:func:`~kinetosis.envs.world.noise.vehicle_generators`). With ``shared=True``: one seed (a
        Generator is used as it stands) or a sequence of one. Same seeds → same motion to the bit.
    shared : bool
        If True, all vehicles see one realisation (one bridge, one storm) drawn from one stream, so vehicle
        i's motion then depends on the shared stream's seed and the whole batch's resets, not on its own
        seed; otherwise each vehicle's episode has its own, independent realisation (a vector env runs
        independent episodes).
    """

    def __init__(
        self,
        bridge: BridgeConfig,
        storm: Storm,
        n_vehicles: int,
        dt: float,
        seed: SeedLike | Sequence[SeedLike] = None,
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
        covariance = _stationary_covariance(self.modes)
        self._covariance = covariance
        self._discretisations: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        # Exact updates at most every T_min/40 (≥ 40 per period of the fastest mode); Hermite in between.
        shortest_period = float(np.min(2.0 * np.pi / self.modes.angular_frequency))
        self.samples_per_update = max(1, int(shortest_period / (INTERPOLATION_POINTS_PER_PERIOD * self.dt)))
        self._schedules: dict[int, ModalSchedule] = {}
        self._initial_gain = _psd_sqrt(covariance)
        omega = self.modes.angular_frequency
        # rows ω² (rad²/s²), 2ζω (1/s), load scale c, wavenumber k_j = j π / L_b (rad/m), each (M,)
        self._mode_constants = np.stack([
            omega**2, 2.0 * self.modes.damping_ratio * omega, _load_scale(self.modes, covariance),
            self.modes.number * np.pi / bridge.length,
        ])
        self._mode_indices = np.stack([self.modes.number, self.modes.family]).astype(np.int64)  # j, family
        self._no_speed = np.zeros((n_vehicles, 1))
        n_realisations = 1 if shared else n_vehicles
        if shared and not isinstance(seed, Sequence):
            seed = [seed]
        generators = vehicle_generators(seed, n_realisations)
        self._state = self._stationary_states(generators)
        self._normals = VehicleNormals(generators, n_realisations)
        self.time = np.zeros(n_vehicles)

    def reset(self, mask: np.ndarray | None = None, seeds: Sequence[SeedLike] | None = None) -> None:
        """Draw new stationary realisations for the vehicles in ``mask`` (all if None) and zero their time.

        Parameters
        ----------
        mask : ndarray of bool, shape (N,), optional
        seeds : sequence, optional
            One int/SeedSequence/Generator per True entry of ``mask``, in order (vector-env autoreset). If
            omitted, each reset realisation continues with a child spawned from its own current Generator.
            With ``shared=True`` the one realisation is redrawn only when every vehicle resets, from
            ``seeds[0]``; a partial reset lets the restarted vehicles enter the ongoing storm.
        """
        chosen = masked_indices(mask, self.n_vehicles)
        if seeds is not None and len(seeds) != chosen.size:
            raise ValueError(f"seeds: got {len(seeds)}, accepted: one per True entry of mask ({chosen.size})")
        self.time[chosen] = 0.0
        if self.shared:
            if chosen.size < self.n_vehicles:
                return
            chosen, seeds = np.zeros(1, dtype=np.int64), None if seeds is None else seeds[:1]
        if seeds is None:
            generators = [self._normals.generators[index].spawn(1)[0] for index in chosen]
        else:
            generators = [as_generator(seed) for seed in seeds]
        if chosen.size:
            self._state[chosen] = self._stationary_states(generators)
        self._normals.reseed(np.isin(np.arange(self._state.shape[0]), chosen), generators)

    def _stationary_states(self, generators: list[np.random.Generator]) -> np.ndarray:
        """States x = G e with G Gᵀ = P (stationary), one Generator per realisation: shape (n, M, 3)."""
        draws = np.stack([generator.standard_normal(self._state_shape) for generator in generators])
        return _apply_mode_matrices(self._initial_gain, draws)

    @property
    def _state_shape(self) -> tuple[int, int]:
        return (self.modes.number.size, 3)

    def step(self, arc_position: np.ndarray, along_deck_speed: np.ndarray | None = None,
             acceleration: bool = True) -> DeckMotion:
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
        acceleration : bool
            Synthesise the acceleration too (True), or displacement and velocity only (False: the road input
            of a chassis takes z and ż, and the acceleration's terms are the costliest part of the synthesis).

        Returns
        -------
        DeckMotion
            New arrays each call. A realisation whose vehicles are all off the deck during the call only has
            its modal state advanced (the motion there is zero), which leaves its stream and state, and so
            its later motion, exactly as if its modes had been interpolated.
        """
        arc_position = np.ascontiguousarray(arc_position, dtype=float)
        if arc_position.ndim != 3 or arc_position.shape[0] != self.n_vehicles:
            raise ValueError(
                f"arc_position must have shape (N={self.n_vehicles}, n_samples, n_axles), got {arc_position.shape}"
            )
        n_samples = arc_position.shape[1]
        schedule = self._schedule(n_samples)
        if along_deck_speed is None:
            speed = self._no_speed
        else:
            speed = np.asarray(along_deck_speed, dtype=float)
            if speed.shape not in ((self.n_vehicles,), (self.n_vehicles, 1), (self.n_vehicles, n_samples)):
                raise ValueError(
                    f"along_deck_speed must have shape (N={self.n_vehicles},) or (N, n_samples={n_samples}), "
                    f"got {speed.shape}"
                )
            speed = speed.reshape(self.n_vehicles, -1)
        noise = self._normals.draw(schedule.noise_shape)
        motion = np.empty((3 if acceleration else 2, *arc_position.shape, len(FAMILIES)))
        _deck_step(
            self._state, noise, schedule.update_counts, schedule.transitions, schedule.noise_gains,
            schedule.hermite_basis, self._mode_constants, self._mode_indices, arc_position, speed,
            along_deck_speed is not None, self.bridge.length, motion,
        )
        self.time += n_samples * self.dt
        return DeckMotion(motion[0], motion[1], motion[2] if acceleration else None)

    def _discretisation(self, n_steps: int) -> tuple[np.ndarray, np.ndarray]:
        """Per-mode Φ = exp(A h) and noise gain G, G Gᵀ = P − Φ P Φᵀ, each (M, 3, 3), for h = n_steps Δt.

        G Gᵀ = P − Φ P Φᵀ is the exact discrete noise of a stationary process; the symmetric square root is
        used because the (q, q) entry is O(h⁵) and nearly singular for small h.
        """
        if n_steps not in self._discretisations:
            a, _ = _state_matrices(self.modes)
            transition = np.stack([scipy.linalg.expm(a_m * n_steps * self.dt) for a_m in a])
            noise_cov = self._covariance - transition @ self._covariance @ np.swapaxes(transition, 1, 2)
            self._discretisations[n_steps] = (transition, _psd_sqrt(noise_cov))
        return self._discretisations[n_steps]

    def _schedule(self, n_samples: int) -> ModalSchedule:
        """Exact updates of at most ``samples_per_update`` Δt covering n_samples, with the Hermite basis.

        Built once per n_samples (it depends on nothing else) and kept for the later calls.
        """
        if n_samples not in self._schedules:
            counts = [self.samples_per_update] * (n_samples // self.samples_per_update)
            if n_samples % self.samples_per_update:
                counts.append(n_samples % self.samples_per_update)
            transitions, gains = zip(*(self._discretisation(count) for count in counts), strict=True)
            self._schedules[n_samples] = ModalSchedule(
                update_counts=np.array(counts, dtype=np.int64),
                transitions=np.stack(transitions),
                noise_gains=np.stack(gains),
                hermite_basis=np.concatenate([_hermite_basis(count, count * self.dt) for count in counts], axis=1),
                noise_shape=(len(counts), *self._state_shape),
            )
        return self._schedules[n_samples]


@dataclass(frozen=True)
class ModalSchedule:
    """The exact modal updates of one call and the interpolation between them.

    Attributes
    ----------
    update_counts : ndarray of int, shape (U,)
        Samples covered by each update (h = count Δt).
    transitions, noise_gains : ndarray, shape (U, M, 3, 3)
        Φ and G of each update.
    hermite_basis : ndarray, shape (6, n_samples)
        Per sample at τ = i/count of its update: h00, h h10, h01, h h11 (cubic Hermite on [0, 1], slopes
        scaled by the interval h, s) and 1 − τ, τ (linear load); one row per function, so that a kernel's
        loop over the samples reads contiguous memory.
    noise_shape : tuple of int
        (U, M, 3): the standard normals one realisation draws per call.
    """

    update_counts: np.ndarray
    transitions: np.ndarray
    noise_gains: np.ndarray
    hermite_basis: np.ndarray
    noise_shape: tuple[int, int, int]


def _hermite_basis(n_steps: int, interval: float) -> np.ndarray:
    """Rows h00, h h10, h01, h h11, 1 − τ, τ at τ = i/n_steps, i < n_steps, shape (6, n_steps)."""
    tau = np.arange(n_steps) / n_steps
    tau_2, tau_3 = tau * tau, tau * tau * tau
    return np.stack(
        [
            2 * tau_3 - 3 * tau_2 + 1,
            interval * (tau_3 - 2 * tau_2 + tau),
            -2 * tau_3 + 3 * tau_2,
            interval * (tau_3 - tau_2),
            1 - tau,
            tau,
        ]
    )


def _apply_mode_matrices(matrices: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """y_rmi = Σ_j C_mij x_rmj for C (M, 3, 3) and x (R, M, 3), as an explicit three-term sum.

    Written out rather than as a matmul so that each realisation's result is the same whatever R.
    """
    return (
        matrices[None, :, :, 0] * vectors[:, :, None, 0]
        + matrices[None, :, :, 1] * vectors[:, :, None, 1]
        + matrices[None, :, :, 2] * vectors[:, :, None, 2]
    )


def advance_modes_numpy(
    state: np.ndarray,
    noise: np.ndarray,
    schedule: ModalSchedule,
    omega_squared: np.ndarray,
    damping: np.ndarray,
    scale: np.ndarray,
) -> tuple[np.ndarray, ...]:
    """Reference (numpy) for the compiled modal update: q, q̇, q̈ (R, n, M) and the new state (R, M, 3).

    Each update is exact, x ← Φ x + G e; between updates q is the cubic Hermite interpolant of (q, q̇) at
    both ends, q̇ that of (q̇, q̈), the load f is linear, and q̈ = −ω² q − 2ζω q̇ + f (modal equation); all are
    multiplied by the load scale c_j. ``noise`` is (R, U, M, 3).
    """
    outputs = []
    first = 0
    for update, count in enumerate(schedule.update_counts):
        end = (
            _apply_mode_matrices(schedule.transitions[update], state)
            + _apply_mode_matrices(schedule.noise_gains[update], noise[:, update])
        )
        basis = schedule.hermite_basis[:, None, first : first + count, None]  # (6, 1, count, 1)
        start_acceleration = -omega_squared * state[..., 0] - damping * state[..., 1] + state[..., 2]
        end_acceleration = -omega_squared * end[..., 0] - damping * end[..., 1] + end[..., 2]
        x0, x1, y0, y1 = (value[:, None] for value in (state[..., 0], state[..., 1], end[..., 0], end[..., 1]))
        q = basis[0] * x0 + basis[1] * x1 + basis[2] * y0 + basis[3] * y1
        q_dot = (basis[0] * x1 + basis[1] * start_acceleration[:, None] + basis[2] * y1
                 + basis[3] * end_acceleration[:, None])
        load = basis[4] * state[:, None, :, 2] + basis[5] * end[:, None, :, 2]
        q_ddot = -omega_squared * q - damping * q_dot + load
        outputs.append((q * scale, q_dot * scale, q_ddot * scale))
        state = end
        first += count
    q, q_dot, q_ddot = (np.concatenate(parts, axis=1) for parts in zip(*outputs, strict=True))
    return q, q_dot, q_ddot, state


@numba.njit(cache=True, inline="always")
def _exact_update(transitions, noise_gains, update, mode, row, x0, x1, f0, e0, e1, e2):  # pragma: no cover
    """Row ``row`` of x ← Φ x + G e for one mode (compiled; the three-term sums of :func:`_apply_mode_matrices`)."""
    return (transitions[update, mode, row, 0] * x0 + transitions[update, mode, row, 1] * x1
            + transitions[update, mode, row, 2] * f0) + (
        noise_gains[update, mode, row, 0] * e0 + noise_gains[update, mode, row, 1] * e1
        + noise_gains[update, mode, row, 2] * e2
    )


@numba.njit(cache=True)
def _advance_realisation(
    state, noise, realisation, update_counts, transitions, noise_gains, hermite_basis, mode_constants, interpolate,
    modal,
):  # pragma: no cover - compiled; checked against advance_modes_numpy
    """Compiled :func:`advance_modes_numpy` for realisation r: ``state[r]`` (M, 3) is advanced in place.

    ``noise[r]`` is (U, M, 3). If ``interpolate``, ``modal`` (3, M, n) receives c q, c q̇, c q̈ at the samples;
    otherwise only the exact updates run (the state, and so every later sample, is the same either way). The
    sample loop reads only contiguous rows and loop-invariant scalars (no views, no per-sample constant loads).
    """
    for mode in range(state.shape[1]):
        x0, x1, f0 = state[realisation, mode, 0], state[realisation, mode, 1], state[realisation, mode, 2]
        w2, c, gain_out = mode_constants[0, mode], mode_constants[1, mode], mode_constants[2, mode]
        first = 0
        for update in range(update_counts.size):
            e0, e1, e2 = (noise[realisation, update, mode, 0], noise[realisation, update, mode, 1],
                          noise[realisation, update, mode, 2])
            y0 = _exact_update(transitions, noise_gains, update, mode, 0, x0, x1, f0, e0, e1, e2)
            y1 = _exact_update(transitions, noise_gains, update, mode, 1, x0, x1, f0, e0, e1, e2)
            f1 = _exact_update(transitions, noise_gains, update, mode, 2, x0, x1, f0, e0, e1, e2)
            count = update_counts[update]
            if interpolate:
                start_acceleration = -w2 * x0 - c * x1 + f0  # modal equation at both ends
                end_acceleration = -w2 * y0 - c * y1 + f1
                # unsigned sample indices: no negative-index wraparound, so the loop compiles to straight SIMD
                for sample in range(np.uint64(first), np.uint64(first + count)):
                    # cubic Hermite of (q, q̇) and of (q̇, q̈); the load f linear; q̈ = −ω² q − 2ζω q̇ + f
                    h00, h10, h01, h11 = (hermite_basis[0, sample], hermite_basis[1, sample],
                                          hermite_basis[2, sample], hermite_basis[3, sample])
                    q = h00 * x0 + h10 * x1 + h01 * y0 + h11 * y1
                    q_dot = h00 * x1 + h10 * start_acceleration + h01 * y1 + h11 * end_acceleration
                    load = hermite_basis[4, sample] * f0 + hermite_basis[5, sample] * f1
                    modal[2, mode, sample] = (-w2 * q - c * q_dot + load) * gain_out
                    modal[0, mode, sample] = q * gain_out
                    modal[1, mode, sample] = q_dot * gain_out
            x0, x1, f0 = y0, y1, f1
            first += count
        state[realisation, mode, 0], state[realisation, mode, 1], state[realisation, mode, 2] = x0, x1, f0


def synthesise_numpy(
    q: np.ndarray,
    q_dot: np.ndarray,
    q_ddot: np.ndarray,
    modes: ModeSet,
    arc_position: np.ndarray,
    bridge_length: float,
    along_deck_speed: np.ndarray | None,
) -> np.ndarray:
    """Reference (numpy) for the compiled synthesis: (displacement, velocity, acceleration) at the axles.

    u_d = Σ_j φ_j q_j over the modes of family d (in mode order), with the convective terms of
    :meth:`DeckMotionGenerator.step` when ``along_deck_speed`` (N, n) is given. q, q̇, q̈ are (R, n, M) with
    R = 1 (shared) or N; returns shape (3, N, n, n_axles, 3).
    """
    shape, slope, curvature = mode_shapes(modes, arc_position, bridge_length)
    q, q_dot, q_ddot = (np.broadcast_to(x, (arc_position.shape[0], *x.shape[1:]))[:, :, None, :]
                        for x in (q, q_dot, q_ddot))
    terms = [shape * q, shape * q_dot, shape * q_ddot]
    if along_deck_speed is not None:
        speed = along_deck_speed[:, :, None, None]
        terms[1] = terms[1] + speed * slope * q
        terms[2] = terms[2] + 2.0 * speed * slope * q_dot + speed * speed * curvature * q
    motion = np.zeros((3, *arc_position.shape, len(FAMILIES)))
    for mode, family in enumerate(modes.family):
        for quantity in range(3):
            motion[quantity, ..., family] = motion[quantity, ..., family] + terms[quantity][..., mode]
    return motion


@numba.njit(cache=True)
def _synthesise_vehicle(
    modal, arc_position, speed, has_speed, vehicle, mode_constants, mode_indices, bridge_length, scratch, motion,
):  # pragma: no cover - compiled; checked against synthesise_numpy
    """Compiled :func:`synthesise_numpy` for vehicle v into ``motion[:, v]`` (Q, n, n_axles, 3); Q = 2 leaves out
    the acceleration.

    ``modal`` (3, M, n) holds c q, c q̇, c q̈ of the vehicle's realisation; ``arc_position`` is (N, n, n_axles),
    ``speed`` (N, 1) or (N, n) is ṡ. sin(jθ), cos(jθ) come by recurrence from one libm sine and cosine per
    point. Per axle every loop but the libm one runs over the samples, writes one row and reads a few, so
    LLVM vectorises it. ``scratch`` is (2 (j_max + 1) + 10, n). Points off the deck get exact zeros.
    """
    n_samples, n_axles = arc_position.shape[1], arc_position.shape[2]
    n_harmonics = (scratch.shape[0] - 10) // 2  # rows: sin jθ (j < n_harmonics), cos jθ, ṡ, then 3 × 3 sums
    cosine_row, speed_row, sums_row = n_harmonics, 2 * n_harmonics, 2 * n_harmonics + 1
    speed_stride = 1 if speed.shape[1] > 1 else 0
    for sample in range(n_samples):
        scratch[speed_row, sample] = speed[vehicle, sample * speed_stride]
        scratch[0, sample], scratch[cosine_row, sample] = 0.0, 1.0  # sin 0θ, cos 0θ
    for axle in range(n_axles):
        for sample in range(n_samples):
            theta = np.pi * arc_position[vehicle, sample, axle] / bridge_length
            scratch[1, sample], scratch[cosine_row + 1, sample] = np.sin(theta), np.cos(theta)
        for j in range(2, n_harmonics):  # sin(jθ) = sin((j−1)θ) cos θ + cos((j−1)θ) sin θ
            for sample in range(n_samples):
                scratch[j, sample] = (scratch[j - 1, sample] * scratch[cosine_row + 1, sample]
                                      + scratch[cosine_row + j - 1, sample] * scratch[1, sample])
            for sample in range(n_samples):
                scratch[cosine_row + j, sample] = (scratch[cosine_row + j - 1, sample] * scratch[cosine_row + 1, sample]
                                                   - scratch[j - 1, sample] * scratch[1, sample])
        for row in range(sums_row, sums_row + 9):
            for sample in range(n_samples):
                scratch[row, sample] = 0.0
        for mode in range(mode_indices.shape[1]):
            number, cosine, k = mode_indices[0, mode], cosine_row + mode_indices[0, mode], mode_constants[3, mode]
            u = sums_row + 3 * mode_indices[1, mode]  # rows u, u̇, ü of the mode's family
            if has_speed and motion.shape[0] == 2:  # convective term: φ q̇ + ṡ φ' q
                for sample in range(n_samples):
                    phi, s_dot = scratch[number, sample], scratch[speed_row, sample]
                    x, v = modal[0, mode, sample], modal[1, mode, sample]
                    slope = k * scratch[cosine, sample]
                    scratch[u, sample] += phi * x
                    scratch[u + 1, sample] += phi * v + s_dot * slope * x
            elif has_speed:  # convective terms: φ q̇ + ṡ φ' q and φ q̈ + 2ṡ φ' q̇ + ṡ² φ'' q
                for sample in range(n_samples):
                    phi, s_dot = scratch[number, sample], scratch[speed_row, sample]
                    x, v, a = modal[0, mode, sample], modal[1, mode, sample], modal[2, mode, sample]
                    slope, curvature = k * scratch[cosine, sample], -(k * k) * phi
                    scratch[u, sample] += phi * x
                    scratch[u + 1, sample] += phi * v + s_dot * slope * x
                    scratch[u + 2, sample] += phi * a + 2.0 * s_dot * slope * v + s_dot * s_dot * curvature * x
            else:
                for sample in range(n_samples):
                    phi = scratch[number, sample]
                    scratch[u, sample] += phi * modal[0, mode, sample]
                    scratch[u + 1, sample] += phi * modal[1, mode, sample]
                    scratch[u + 2, sample] += phi * modal[2, mode, sample]
        for sample in range(n_samples):
            s = arc_position[vehicle, sample, axle]
            on_deck = s >= 0.0 and s <= bridge_length
            for quantity in range(motion.shape[0]):
                for family in range(3):
                    value = scratch[sums_row + 3 * family + quantity, sample]
                    motion[quantity, vehicle, sample, axle, family] = value if on_deck else 0.0


@numba.njit(cache=True)
def _deck_step(
    state, noise, update_counts, transitions, noise_gains, hermite_basis, mode_constants, mode_indices,
    arc_position, speed, has_speed, bridge_length, motion,
):  # pragma: no cover - compiled; its parts are checked against the numpy references
    """One :meth:`DeckMotionGenerator.step` for all realisations and vehicles into ``motion`` (Q, N, n, n_axles, 3),
    Q = 3 (displacement, velocity, acceleration) or 2 (without the acceleration).

    R = ``state.shape[0]`` is 1 (shared: one realisation for all vehicles) or N. A realisation is interpolated
    and synthesised only if one of its vehicles has an axle on the deck [0, L_b] during the call; otherwise its
    state makes the exact updates alone and its vehicles' motion is zero. Each vehicle's work reads only its
    own realisation, positions and speeds, so its result does not depend on N or its place in the batch.
    """
    n_vehicles, n_samples, n_axles = arc_position.shape
    shared = state.shape[0] == 1 and n_vehicles > 1
    modal = np.empty((3, state.shape[1], n_samples))
    scratch = np.empty((2 * (mode_indices[0].max() + 1) + 10, n_samples))
    on_deck = np.zeros(n_vehicles, dtype=np.bool_)
    for vehicle in range(n_vehicles):
        for sample in range(n_samples):
            for axle in range(n_axles):
                s = arc_position[vehicle, sample, axle]
                on_deck[vehicle] |= s >= 0.0 and s <= bridge_length
    if shared:
        _advance_realisation(state, noise, 0, update_counts, transitions, noise_gains, hermite_basis,
                             mode_constants, on_deck.any(), modal)
    for vehicle in range(n_vehicles):
        if not shared:
            _advance_realisation(state, noise, vehicle, update_counts, transitions, noise_gains, hermite_basis,
                                 mode_constants, on_deck[vehicle], modal)
        if on_deck[vehicle]:
            _synthesise_vehicle(modal, arc_position, speed, has_speed, vehicle, mode_constants, mode_indices,
                                bridge_length, scratch, motion)
        else:
            for quantity in range(motion.shape[0]):
                for sample in range(n_samples):
                    for axle in range(n_axles):
                        for family in range(3):
                            motion[quantity, vehicle, sample, axle, family] = 0.0


def _psd_sqrt(matrices: np.ndarray) -> np.ndarray:
    """Symmetric square root G (G Gᵀ = C) of a stack of symmetric positive semi-definite matrices."""
    eigenvalues, eigenvectors = np.linalg.eigh(0.5 * (matrices + np.swapaxes(matrices, -1, -2)))
    return eigenvectors * np.sqrt(np.clip(eigenvalues, 0.0, None))[..., None, :]
