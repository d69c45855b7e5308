"""Seated head–neck model: head motion relative to the torso, so meters can read the head instead of the seat.

A rigid head on the neck, in the occupant's sagittal plane (x forward, z up), with three degrees of freedom
relative to the torso, which moves rigidly with the seat point: fore-aft x_p and vertical z_p translation of the
neck pivot (spring–dampers k_x, c_x and k_z, c_z) and head pitch θ about it (rotational spring–damper k_θ, c_θ;
positive θ lowers the face, as body pitch in ``points.py``). The head's centre of gravity sits at
(d_x, d_z) from the pivot, the pivot at (n_x, n_z) from the seat point. Linearised (small angles), with
B = [[1, 0, d_z], [0, 1, −d_x]] the map from q = (x_p, z_p, θ) to the CoG's displacement and ρ = (n_z + d_z,
−(n_x + d_x)) the CoG's lever for a pitch of the torso, Lagrange's equations give::

    M q̈ + C q̇ + K q = −m Bᵀ f − e_ω ω̇,     M = m BᵀB + J e_θ e_θᵀ,  e_ω = m Bᵀ ρ + J e_θ

for the seat's dynamic specific force f = (f_x, f_z − |g|) [m/s²] and pitch rate ω [rad/s]. With the
modified velocity p = q̇ + M⁻¹ e_ω ω the state (q, p) needs no derivative of the input. The head CoG's dynamic
specific force is the spring force on it: m A_x = −(k_x x_p + c_x ẋ_p), m A_z = −(k_z z_p + c_z ż_p).

Parameters: the head's inertia and geometry and the fore-aft spring are estimates; k_z, c_z, k_θ, c_θ and d_x are
fitted (:func:`fit_parameters`, scipy.optimize.least_squares on log |T|) so that the vertical seat-to-head
transmissibility |A_z / f_z| matches the target curve of ``configs/head_neck.yaml`` over 0.5–20 Hz: the mean
seat-to-head transmissibility of seated subjects without backrest as synthesised by Boileau, Wu & Rakheja (1998)
and adopted as the idealised values of ISO 5982:2001 — recalled from the published curve (≈ 1 up to 2 Hz, a
peak ≈ 1.47 near 5 Hz, ≈ 0.35 at 20 Hz), not read from the standard's table.

Outputs per sample: the head's specific force and angular velocity in the head frame (the planar model passes
the seat's f_y and its roll and yaw rates through, rotated by θ), the angular acceleration, and the camera pose
offset: the eye point's x and z displacement from its seat-fixed position [m] and the camera pitch [rad]. With
``gaze="task_target"`` (default) the eye-in-head counter-rotates so the gaze stays on the task target: the
camera moves with the head's translation and its pitch stays the task gaze pitch (offset 0); with
``gaze="head_fixed"`` the camera pitches with the head (offset θ).

Time stepping: the exact zero-order-hold discretisation at fs (matrix exponential), state carried between
calls, batched over (N vehicles, P occupants) with a masked reset; a Python loop runs over the samples of a
chunk only.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.linalg
import scipy.optimize
from kinetosis.envs.config import EVIDENCE_TAGS, FrozenModel, load_yaml, shipped_config, tagged
from kinetosis.envs.occupants.points import OccupantMotion
from pydantic import NonNegativeFloat, PositiveFloat, model_validator

HeadMotionSource = Literal["seat_fixed", "head_neck"]
HEAD_MOTION_SOURCES: tuple[str, ...] = ("seat_fixed", "head_neck")
GazeMode = Literal["task_target", "head_fixed"]
FIT_BAND_HZ = (0.5, 20.0)
FITTED_FIELDS = ("vertical_stiffness", "vertical_damping", "pitch_stiffness", "pitch_damping", "cog_forward")
N_STATES = 6


class TargetCurve(FrozenModel):
    """Target seat-to-head vertical transmissibility modulus |T(f)| at given frequencies."""

    source: str
    tag: Literal[EVIDENCE_TAGS]
    frequencies_hz: tuple[PositiveFloat, ...]
    transmissibility: tuple[PositiveFloat, ...]

    @model_validator(mode="after")
    def _same_length_increasing(self) -> TargetCurve:
        if len(self.frequencies_hz) != len(self.transmissibility) or len(self.frequencies_hz) < 2:
            raise ValueError("frequencies_hz and transmissibility must have the same length (at least 2)")
        if np.any(np.diff(self.frequencies_hz) <= 0.0):
            raise ValueError("frequencies_hz must increase")
        return self


class HeadNeckParameters(FrozenModel):
    """Head mass and inertia, geometry (from the seat point and the neck pivot, x forward, z up) and the joints.

    Attributes
    ----------
    head_mass : float
        m [kg].
    head_inertia : float
        J, pitch moment of inertia about the head CoG [kg m²].
    cog_forward, cog_height : float
        d_x, d_z: head CoG from the neck pivot [m].
    pivot_forward, pivot_height : float
        n_x, n_z: neck pivot from the seat point [m].
    eye_forward, eye_height : float
        Eye point from the neck pivot [m].
    fore_aft_stiffness, vertical_stiffness : float
        k_x, k_z [N/m].
    fore_aft_damping, vertical_damping : float
        c_x, c_z [N s/m].
    pitch_stiffness, pitch_damping : float
        k_θ [N m/rad], c_θ [N m s/rad].
    """

    head_mass: tagged(PositiveFloat)
    head_inertia: tagged(PositiveFloat)
    cog_forward: tagged(float)
    cog_height: tagged(float)
    pivot_forward: tagged(float)
    pivot_height: tagged(float)
    eye_forward: tagged(float)
    eye_height: tagged(float)
    fore_aft_stiffness: tagged(PositiveFloat)
    fore_aft_damping: tagged(NonNegativeFloat)
    vertical_stiffness: tagged(PositiveFloat)
    vertical_damping: tagged(NonNegativeFloat)
    pitch_stiffness: tagged(PositiveFloat)
    pitch_damping: tagged(NonNegativeFloat)


class HeadNeckConfig(FrozenModel):
    """``configs/head_neck.yaml``: the target curve and the (partly fitted) parameters."""

    name: str
    description: str
    target: TargetCurve
    parameters: HeadNeckParameters


def load_head_neck(path: str | os.PathLike | None = None) -> HeadNeckConfig:
    """The shipped ``configs/head_neck.yaml`` or another file of that form."""
    return load_yaml(shipped_config("head_neck.yaml") if path is None else path, HeadNeckConfig)


@dataclass(frozen=True)
class StateSpace:
    """Continuous model ẋ = A x + B u, y = C x + D u.

    u = (f_x, f_z − |g|, ω_pitch) at the seat [m/s², m/s², rad/s]; x = (x_p, z_p, θ, p) with p = q̇ + M⁻¹e_ω ω;
    y = (A_x, A_z, θ, θ̇, x_eye, z_eye): head CoG dynamic specific force [m/s²], head pitch relative to the
    torso [rad] and its rate [rad/s], eye-point displacement [m].
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray


def state_space(parameters: HeadNeckParameters) -> StateSpace:
    """The continuous matrices of the model (module docstring)."""
    p = parameters
    m = p.head_mass
    lever = np.array([[1.0, 0.0, p.cog_height], [0.0, 1.0, -p.cog_forward]])  # B
    pitch_axis = np.array([0.0, 0.0, 1.0])
    mass = m * lever.T @ lever + p.head_inertia * np.outer(pitch_axis, pitch_axis)
    stiffness = np.diag([p.fore_aft_stiffness, p.vertical_stiffness, p.pitch_stiffness])
    damping = np.diag([p.fore_aft_damping, p.vertical_damping, p.pitch_damping])
    torso_lever = np.array([p.pivot_height + p.cog_height, -(p.pivot_forward + p.cog_forward)])  # ρ
    rate_coupling = np.linalg.solve(mass, m * lever.T @ torso_lever + p.head_inertia * pitch_axis)  # M⁻¹ e_ω
    inverse_mass = np.linalg.inv(mass)
    zeros, identity = np.zeros((3, 3)), np.eye(3)
    a = np.block([[zeros, identity], [-inverse_mass @ stiffness, -inverse_mass @ damping]])
    b = np.zeros((6, 3))
    b[:3, 2] = -rate_coupling  # q̇ = p − M⁻¹e_ω ω
    b[3:, :2] = -m * inverse_mass @ lever.T  # ṗ = M⁻¹(−C q̇ − K q − m Bᵀ f)
    b[3:, 2] = inverse_mass @ damping @ rate_coupling
    # q̇ as (state, input) rows, then outputs
    velocity_x = np.hstack([zeros, identity])
    velocity_u = b[:3]
    c = np.zeros((6, 6))
    d = np.zeros((6, 3))
    for row, (k, cd, axis) in enumerate(((p.fore_aft_stiffness, p.fore_aft_damping, 0),
                                         (p.vertical_stiffness, p.vertical_damping, 1))):
        c[row, axis] = -k / m  # m A = −(k q + c q̇)
        c[row] += -cd / m * velocity_x[axis]
        d[row] = -cd / m * velocity_u[axis]
    c[2, 2] = 1.0
    c[3], d[3] = velocity_x[2], velocity_u[2]
    eye = np.array([[1.0, 0.0, p.eye_height], [0.0, 1.0, -p.eye_forward]])
    c[4:, :3] = eye
    return StateSpace(a=a, b=b, c=c, d=d)


def vertical_transmissibility(parameters: HeadNeckParameters, frequencies_hz) -> np.ndarray:
    """Complex seat-to-head vertical transmissibility A_z / f_z at the given frequencies [Hz]."""
    model = state_space(parameters)
    s = 2j * np.pi * np.asarray(frequencies_hz, dtype=float)
    resolvent = np.linalg.inv(s[:, None, None] * np.eye(N_STATES) - model.a)  # (F, 6, 6)
    return np.einsum("j,fjk,k->f", model.c[1], resolvent, model.b[:, 1]) + model.d[1, 1]


def _fit_residuals(log_values: np.ndarray, base: HeadNeckParameters, target: TargetCurve) -> np.ndarray:
    trial = base.model_copy(update=dict(zip(FITTED_FIELDS, np.exp(log_values), strict=True)))
    model = np.abs(vertical_transmissibility(trial, target.frequencies_hz))
    return np.log(model / np.asarray(target.transmissibility))


def fit_parameters(config: HeadNeckConfig) -> HeadNeckParameters:
    """Least-squares fit of :data:`FITTED_FIELDS` to the target curve points inside :data:`FIT_BAND_HZ`.

    Residuals are log |T_model / T_target| (equal weight to relative errors); the fit starts from the
    config's values and keeps every fitted field positive (it works on their logarithms).
    """
    frequencies = np.asarray(config.target.frequencies_hz)
    inside = (frequencies >= FIT_BAND_HZ[0]) & (frequencies <= FIT_BAND_HZ[1])
    target = config.target.model_copy(update={
        "frequencies_hz": tuple(frequencies[inside]),
        "transmissibility": tuple(np.asarray(config.target.transmissibility)[inside]),
    })
    start = np.log([getattr(config.parameters, name) for name in FITTED_FIELDS])
    solution = scipy.optimize.least_squares(_fit_residuals, start, args=(config.parameters, target),
                                            x_scale=1.0, xtol=1e-12, ftol=1e-12)
    return config.parameters.model_copy(update=dict(zip(FITTED_FIELDS, np.exp(solution.x), strict=True)))


@dataclass(frozen=True)
class HeadNeckOutput:
    """One chunk of head motion, shapes (N, k, P, 3) (or (N, P, 3) for a single sample).

    Attributes
    ----------
    motion : OccupantMotion
        Head specific force (with gravity), angular velocity and angular acceleration, head frame.
    camera_offset : ndarray
        Eye-point x and z displacement from its seat-fixed position [m] and camera pitch offset [rad].
    """

    motion: OccupantMotion
    camera_offset: np.ndarray


class HeadNeckFilter:
    """The head–neck model discretised at ``fs`` with carried state for (N, P) occupants.

    Parameters
    ----------
    parameters : HeadNeckParameters
        Model parameters (``load_head_neck().parameters``).
    fs : float
        Physics sampling rate [Hz].
    batch_shape : (int, int)
        (N vehicles, P occupants).
    gaze : "task_target" or "head_fixed"
        Camera pitch: held on the task target (offset 0) or fixed in the head (offset θ).
    """

    def __init__(self, parameters: HeadNeckParameters, fs: float, batch_shape: tuple[int, int],
                 gaze: GazeMode = "task_target") -> None:
        if not (np.isfinite(fs) and fs > 0.0):
            raise ValueError(f"fs must be a finite sampling rate > 0 Hz, got {fs!r}")
        if gaze not in ("task_target", "head_fixed"):
            raise ValueError(f"gaze must be 'task_target' or 'head_fixed', got {gaze!r}")
        self.model = state_space(parameters)
        self.fs = float(fs)
        self.gaze = gaze
        # exact ZOH: expm([[A, B], [0, 0]] dt) = [[A_d, B_d], [0, I]]
        augmented = np.zeros((N_STATES + 3, N_STATES + 3))
        augmented[:N_STATES, :N_STATES] = self.model.a
        augmented[:N_STATES, N_STATES:] = self.model.b
        discrete = scipy.linalg.expm(augmented / self.fs)
        self.a_d = discrete[:N_STATES, :N_STATES]
        self.b_d = discrete[:N_STATES, N_STATES:]
        self.state = np.zeros((*batch_shape, N_STATES))

    def reset(self, mask=None) -> None:
        """Zero the state where ``mask`` (shape (N,) or (N, P), bool) is true; everywhere if None."""
        if mask is None:
            self.state[...] = 0.0
            return
        mask = np.asarray(mask, dtype=bool)
        if mask.shape not in (self.state.shape[:1], self.state.shape[:2]):
            raise ValueError(f"mask: shape {mask.shape}, expected {self.state.shape[:1]} or {self.state.shape[:2]}")
        self.state[mask] = 0.0

    def step(self, seat: OccupantMotion) -> HeadNeckOutput:
        """Advance over a chunk of seat motion (N, k, P, 3) or (N, P, 3); returns the head motion."""
        single = seat.specific_force.ndim == 3
        force, omega, alpha = (np.asarray(values, dtype=np.float64) for values in
                               (seat.specific_force, seat.angular_velocity, seat.angular_acceleration))
        if single:
            force, omega, alpha = force[:, None], omega[:, None], alpha[:, None]
        expected = (self.state.shape[0], force.shape[1], self.state.shape[1], 3)
        if force.shape != expected or omega.shape != expected or alpha.shape != expected:
            raise ValueError(f"seat motion: shapes {force.shape}, {omega.shape}, {alpha.shape}; expected "
                             f"(N, k, P, 3) with (N, P) = {self.state.shape[:2]}")
        inputs = np.stack([force[..., 0], force[..., 2] - seat.gravity, omega[..., 1]], axis=-1)  # (N, k, P, 3)
        outputs = np.empty((*inputs.shape[:3], 6))
        derivatives = np.empty((*inputs.shape[:3], N_STATES))
        model = self.model
        for sample in range(inputs.shape[1]):  # time only; batched over N and P
            u = inputs[:, sample]
            outputs[:, sample] = self.state @ model.c.T + u @ model.d.T
            derivatives[:, sample] = self.state @ model.a.T + u @ model.b.T
            self.state = self.state @ self.a_d.T + u @ self.b_d.T
        head_x, head_z, pitch, pitch_rate = (outputs[..., index] for index in range(4))
        # θ̈ = ṗ_θ − (M⁻¹e_ω)_θ ω̇   (b[2, 2] = −(M⁻¹e_ω)_θ)
        pitch_acceleration = derivatives[..., 5] + model.b[2, 2] * alpha[..., 1]
        cos_pitch, sin_pitch = np.cos(pitch)[..., None], np.sin(pitch)[..., None]

        def to_head_frame(vector: np.ndarray) -> np.ndarray:  # R_y(θ)ᵀ v
            x, y, z = vector[..., 0:1], vector[..., 1:2], vector[..., 2:3]
            return np.concatenate([cos_pitch * x - sin_pitch * z, y, sin_pitch * x + cos_pitch * z], axis=-1)

        torso_force = np.stack([head_x, force[..., 1], head_z + seat.gravity], axis=-1)
        head_omega = omega.copy()
        head_omega[..., 1] += pitch_rate
        head_alpha = alpha.copy()
        head_alpha[..., 1] += pitch_acceleration
        camera_pitch = pitch if self.gaze == "head_fixed" else np.zeros_like(pitch)
        camera = np.stack([outputs[..., 4], outputs[..., 5], camera_pitch], axis=-1)
        motion = OccupantMotion(specific_force=to_head_frame(torso_force), angular_velocity=to_head_frame(head_omega),
                                angular_acceleration=to_head_frame(head_alpha), gravity=seat.gravity)
        if single:
            motion = OccupantMotion(specific_force=motion.specific_force[:, 0],
                                    angular_velocity=motion.angular_velocity[:, 0],
                                    angular_acceleration=motion.angular_acceleration[:, 0], gravity=seat.gravity)
            camera = camera[:, 0]
        return HeadNeckOutput(motion=motion, camera_offset=camera)


def head_motion(occupant_motion_chunk: OccupantMotion, source: HeadMotionSource,
                model_state: HeadNeckFilter | None = None) -> OccupantMotion:
    """The motion a meter reads: the seat's, unchanged, or the head's from the head–neck model.

    Parameters
    ----------
    occupant_motion_chunk : OccupantMotion
        Seat-point motion of one chunk, (N, k, P, 3) or (N, P, 3).
    source : "seat_fixed" or "head_neck"
        Which motion to return.
    model_state : HeadNeckFilter, optional
        Needed for ``"head_neck"``; its state advances over the chunk.
    """
    if source == "seat_fixed":
        return occupant_motion_chunk
    if source != "head_neck":
        raise ValueError(f"source must be one of {HEAD_MOTION_SOURCES}, got {source!r}")
    if model_state is None:
        raise ValueError("model_state: a HeadNeckFilter is needed for source 'head_neck'")
    return model_state.step(occupant_motion_chunk).motion
