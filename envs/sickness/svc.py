"""Six-degree-of-freedom subjective-vertical-conflict (SVC) motion-sickness model, batched and streaming.

The model is the "IN1" form of Inoue, Liu & Wada (SAE 2023-01-0176) exactly as its author codes it in
``wachan459/6DoF-SVC_model-IN1_Vestibular`` (``sixdofSVC_IN1_public.m``, MIT licence); see
``shared/spec/iso2631_and_sickness_models.md`` §4.1.b. The Wada, Fujisawa & Doi (2018) parameter set runs
in the same equations. Inputs are the head-frame angular velocity ω [rad/s] and gravito-inertial force
(specific force) f = g + a [m/s²], with f = (0, 0, +9.81) for an upright occupant at rest.

State (23 per occupant, the order of the reference code)::

    0:3   x_scc     semicircular-canal state            3:6   ẋ_scc
    6:9   v_s       sensed vertical [m/s²]               9:12  v̂_s   internal-model vertical [m/s²]
    12:15 x̂_scc     internal canal state                 15:18 x_vc  integral of the conflict [m/s]
    18:21 g         gravity in the head frame [m/s²]     21    dMSI/dt [%/s]     22  MSI [%]

Integration is forward Euler at the physics sample step, as the reference (the spec's test vectors hold
only at the same step). A numba kernel runs the time loop; :func:`advance_numpy` is the pure-numpy
reference path (a Python loop over time samples, vectorised over the batch) that the tests show agrees.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass

import numba
import numpy as np
from kinetosis.envs.config import FrozenModel, load_yaml, resolve_config, tagged
from pydantic import PositiveFloat, confloat

N_STATES = 23
"""Length of one occupant's SVC state vector."""

SENSED_VERTICAL = slice(6, 9)
INTERNAL_VERTICAL = slice(9, 12)
CONFLICT_INTEGRAL = slice(15, 18)
HEAD_GRAVITY = slice(18, 21)
MSI_RATE = 21
MSI = 22


class SVCParameters(FrozenModel):
    """Parameters of the 6-DOF SVC model (symbols of spec §4.1.b).

    Attributes
    ----------
    name : str
        Label of the parameter set.
    k_a : float
        K_a, gain of the inertial-acceleration path into the internal GIF estimate [-].
    k_omega : float
        K_ω, gain of the angular-velocity path into the internal canal model [-].
    k_omega_c : float
        K_ωc, angular-velocity conflict feedback gain [-].
    k_vc : float
        K_vc, vertical-conflict integral feedback gain [1/s].
    k_ac : float
        K_ac, acceleration-conflict feedback gain [-].
    tau_d : float
        τ_d, canal time constant [s].
    tau_a : float
        τ_a, canal adaptation time constant [s].
    tau : float
        τ, time constant of the vertical low-pass (otolith-canal integration) [s].
    b : float
        Conflict scale of the Hill function [m/s²].
    tau_i : float
        τ_I, time constant of the second-order accumulation/recovery lag [s].
    p : float
        P, asymptotic MSI (percentage who would vomit) at saturated conflict [%].
    gravity : float
        |g| the model renormalises its gravity state to [m/s²] (9.81 in the reference code).
    """

    name: str
    k_a: tagged(confloat(ge=0.0, lt=1.0))
    k_omega: tagged(confloat(ge=0.0))
    k_omega_c: tagged(confloat(ge=0.0))
    k_vc: tagged(PositiveFloat)
    k_ac: tagged(confloat(ge=0.0))
    tau_d: tagged(PositiveFloat)
    tau_a: tagged(PositiveFloat)
    tau: tagged(PositiveFloat)
    b: tagged(PositiveFloat)
    tau_i: tagged(PositiveFloat)
    p: tagged(PositiveFloat)
    gravity: tagged(PositiveFloat)

    def as_tuple(self) -> tuple[float, ...]:
        """The numeric parameters in the order the integration step reads them (12 floats).

        A tuple, not an array: the compiled kernel then holds them as immutable values and hoists the
        reciprocals out of its time loop.
        """
        return (self.k_a, self.k_omega, self.k_omega_c, self.k_vc, self.k_ac, self.tau_d, self.tau_a,
                self.tau, self.b, self.tau_i, self.p, self.gravity)


def load_svc_parameters(name_or_path: str | os.PathLike = "svc_in1") -> SVCParameters:
    """Load an SVC parameter set: a YAML path, or a shipped preset ``svc_in1`` / ``svc_wada2018``."""
    return load_yaml(resolve_config(name_or_path, "sickness"), SVCParameters)


def rest_state(params: SVCParameters) -> np.ndarray:
    """Steady state for an upright occupant at rest (ω = 0, f = (0, 0, |g|)), shape (23,).

    All derivatives of §4.1.b vanish here: v_s = v̂_s = g = f₀, x_vc = f₀ / K_vc (so f̂ = f₀), canal
    states zero, MSI and its rate zero. The reference reaches the same point by 30 min of resting input
    from exactly this tentative state and then resets g, dMSI and MSI (``test6dofSVC_IN1_public.m``).
    """
    state = np.zeros(N_STATES)
    upright = np.array([0.0, 0.0, params.gravity])
    state[SENSED_VERTICAL] = upright
    state[INTERNAL_VERTICAL] = upright
    state[CONFLICT_INTEGRAL] = upright / params.k_vc
    state[HEAD_GRAVITY] = upright
    return state


def _euler_step(x, w, f, dt, p, out, conflict):
    """One forward-Euler step of §4.1.b; works on scalars per component (numba) or on (B,) rows (numpy).

    ``x`` and ``out`` are indexed [state] (each entry a float or a (B,) array), ``w`` and ``f`` [axis];
    ``conflict`` receives v_s − v̂_s after the step. Arithmetic only, written once for both paths.
    """
    k_a, k_w, k_wc, k_vc, k_ac = p[0], p[1], p[2], p[3], p[4]
    tau_d, tau_a, tau, b, tau_i, gain_p, gravity = p[5], p[6], p[7], p[8], p[9], p[10], p[11]
    # Reciprocals once per call (loop-invariant, hoisted by the compiler): multiplications replace divisions.
    canal_damping = 1.0 / tau_d + 1.0 / tau_a
    canal_stiffness = 1.0 / (tau_d * tau_a)
    inv_tau, inv_tau_d, inv_b2 = 1.0 / tau, 1.0 / tau_d, 1.0 / (b * b)
    inv_gif_sum, inv_omega_sum = 1.0 / (1.0 + k_ac), 1.0 / (1.0 + k_wc)
    inv_tau_i2 = 1.0 / (tau_i * tau_i)
    # Canals: ω_s = (1/τ_d + 1/τ_a) ẋ_scc + x_scc/(τ_d τ_a) + ω   (S8, omega_s)
    ws0 = canal_damping * x[3] + canal_stiffness * x[0] + w[0]
    ws1 = canal_damping * x[4] + canal_stiffness * x[1] + w[1]
    ws2 = canal_damping * x[5] + canal_stiffness * x[2] + w[2]
    # Internal GIF f̂ = [K_a (f − g) + K_vc x_vc + K_ac ((f − v_s) + v̂_s)] / (1 + K_ac)   (S8, hf)
    hf0 = (k_a * (f[0] - x[18]) + k_vc * x[15] + k_ac * ((f[0] - x[6]) + x[9])) * inv_gif_sum
    hf1 = (k_a * (f[1] - x[19]) + k_vc * x[16] + k_ac * ((f[1] - x[7]) + x[10])) * inv_gif_sum
    hf2 = (k_a * (f[2] - x[20]) + k_vc * x[17] + k_ac * ((f[2] - x[8]) + x[11])) * inv_gif_sum
    # Internal angular velocity ω̂_s = [x̂_scc + K_ω ω + K_ωc ω_s] / (1 + K_ωc)   (S8, homega_s)
    hw0 = (x[12] + k_w * w[0] + k_wc * ws0) * inv_omega_sum
    hw1 = (x[13] + k_w * w[1] + k_wc * ws1) * inv_omega_sum
    hw2 = (x[14] + k_w * w[2] + k_wc * ws2) * inv_omega_sum
    # Hill function of the conflict c = v_s − v̂_s: H = (|c|/b)² / (1 + (|c|/b)²)   (S8, x_H)
    c0, c1, c2 = x[6] - x[9], x[7] - x[10], x[8] - x[11]
    ratio = (c0 * c0 + c1 * c1 + c2 * c2) * inv_b2
    hill = ratio / (1.0 + ratio)
    # Canal dynamics: ẍ_scc = −(1/τ_d + 1/τ_a) ẋ_scc − x_scc/(τ_d τ_a) − ω
    out[0] = x[0] + dt * x[3]
    out[1] = x[1] + dt * x[4]
    out[2] = x[2] + dt * x[5]
    out[3] = x[3] + dt * (-canal_damping * x[3] - canal_stiffness * x[0] - w[0])
    out[4] = x[4] + dt * (-canal_damping * x[4] - canal_stiffness * x[1] - w[1])
    out[5] = x[5] + dt * (-canal_damping * x[5] - canal_stiffness * x[2] - w[2])
    # Sensed vertical: v̇_s = (f − v_s)/τ − ω_s × v_s
    out[6] = x[6] + dt * ((f[0] - x[6]) * inv_tau - (ws1 * x[8] - ws2 * x[7]))
    out[7] = x[7] + dt * ((f[1] - x[7]) * inv_tau - (ws2 * x[6] - ws0 * x[8]))
    out[8] = x[8] + dt * ((f[2] - x[8]) * inv_tau - (ws0 * x[7] - ws1 * x[6]))
    # Internal vertical: dv̂_s/dt = (f̂ − v̂_s)/τ − ω̂_s × v̂_s
    out[9] = x[9] + dt * ((hf0 - x[9]) * inv_tau - (hw1 * x[11] - hw2 * x[10]))
    out[10] = x[10] + dt * ((hf1 - x[10]) * inv_tau - (hw2 * x[9] - hw0 * x[11]))
    out[11] = x[11] + dt * ((hf2 - x[11]) * inv_tau - (hw0 * x[10] - hw1 * x[9]))
    # Internal canal: dx̂_scc/dt = −x̂_scc/τ_d − [K_ω ω + K_ωc (ω_s − ω̂_s)]/τ_d
    out[12] = x[12] + dt * (-x[12] * inv_tau_d - (k_w * w[0] + k_wc * (ws0 - hw0)) * inv_tau_d)
    out[13] = x[13] + dt * (-x[13] * inv_tau_d - (k_w * w[1] + k_wc * (ws1 - hw1)) * inv_tau_d)
    out[14] = x[14] + dt * (-x[14] * inv_tau_d - (k_w * w[2] + k_wc * (ws2 - hw2)) * inv_tau_d)
    # Conflict integral: ẋ_vc = v_s − v̂_s
    out[15] = x[15] + dt * c0
    out[16] = x[16] + dt * c1
    out[17] = x[17] + dt * c2
    # Head-frame gravity: ġ = −ω × g, then |g| renormalised to the reference 9.81 m/s²
    g0 = x[18] + dt * -(w[1] * x[20] - w[2] * x[19])
    g1 = x[19] + dt * -(w[2] * x[18] - w[0] * x[20])
    g2 = x[20] + dt * -(w[0] * x[19] - w[1] * x[18])
    g_norm = np.sqrt(g0 * g0 + g1 * g1 + g2 * g2)
    rescale = gravity / g_norm
    out[18] = g0 * rescale
    out[19] = g1 * rescale
    out[20] = g2 * rescale
    # Accumulation: τ_I² MSI'' + 2 τ_I MSI' + MSI = P H   (S8, last two rows)
    out[21] = x[21] + dt * ((-2.0 * tau_i * x[21] - x[22] + gain_p * hill) * inv_tau_i2)
    out[22] = x[22] + dt * x[21]
    conflict[0] = out[6] - out[9]
    conflict[1] = out[7] - out[10]
    conflict[2] = out[8] - out[11]


_euler_step_compiled = numba.njit(cache=True, inline="always")(_euler_step)


@numba.njit(cache=True)
def _advance_compiled(state, omega, gif, dt, p, conflict):  # pragma: no cover - compiled
    """Numba time loop: ``state`` (B, 23) in place, ``omega``/``gif`` (B, n, 3), ``conflict`` (B, n, 3) out."""
    n_batch, n_samples = omega.shape[0], omega.shape[1]
    following = np.empty(N_STATES)
    for member in range(n_batch):
        current = state[member]
        for k in range(n_samples):
            _euler_step_compiled(current, omega[member, k], gif[member, k], dt, p, following, conflict[member, k])
            current[:] = following


def advance_numpy(
    state: np.ndarray, omega: np.ndarray, gif: np.ndarray, dt: float, p: tuple[float, ...]
) -> np.ndarray:
    """Pure-numpy reference of the kernel: same equations, vectorised over the batch, loop over time.

    Parameters
    ----------
    state : ndarray, shape (B, 23)
        Updated in place.
    omega, gif : ndarray, shape (B, n_samples, 3)
        Head angular velocity [rad/s] and specific force [m/s²] per sample.
    dt : float
        Sample step [s].
    p : tuple of 12 floats
        :meth:`SVCParameters.as_tuple`.

    Returns
    -------
    ndarray, shape (B, n_samples, 3)
        Conflict v_s − v̂_s after each sample [m/s²].
    """
    conflict = np.empty_like(omega)
    following = np.empty((N_STATES, state.shape[0]))
    for k in range(omega.shape[1]):
        _euler_step(state.T, omega[:, k].T, gif[:, k].T, dt, p, following, conflict[:, k].T)
        state[:] = following.T
    return conflict


@dataclass(frozen=True)
class SVCUpdate:
    """What one :meth:`SVCMeter.update` returns.

    Attributes
    ----------
    msi : ndarray, shape (*shape,)
        Motion-sickness incidence after the chunk [%].
    conflict : ndarray, shape (*shape, n_samples, 3)
        Vertical conflict v_s − v̂_s after each sample of the chunk, head frame [m/s²].
    """

    msi: np.ndarray
    conflict: np.ndarray


class SVCMeter:
    """Streaming 6-DOF SVC sickness meter for a batch of occupants (e.g. shape (N vehicles, M occupants)).

    Parameters
    ----------
    params : SVCParameters
        Model parameters (:func:`load_svc_parameters`).
    shape : int or tuple of int
        Batch shape; the state array is ``(*shape, 23)``.
    dt : float
        Physics sample step of the input stream [s], in (0, 0.1]. The reference uses 0.01 s.
    use_compiled : bool
        Run the numba kernel (default) or the pure-numpy path (:func:`advance_numpy`).

    Notes
    -----
    Every member starts at :func:`rest_state`. Inputs are head-frame quantities; passing the occupant-frame
    seat values of :func:`kinetosis.envs.occupants.points.occupant_motion` (``specific_force``, the full form
    with gravity, and ``angular_velocity``) treats the head as moving with the seat; for a ``substeps`` chunk
    those arrays are (N, k, P, 3), so pass ``np.moveaxis(values, 1, 2)`` to get (N, P, k, 3).
    """

    def __init__(self, params: SVCParameters, shape: int | Sequence[int], dt: float, use_compiled: bool = True):
        if not 0.0 < dt <= 0.1:
            raise ValueError(f"dt must be in (0, 0.1] s for the forward-Euler SVC model, got {dt!r}")
        self.params = params
        self.shape = (shape,) if isinstance(shape, (int, np.integer)) else tuple(int(n) for n in shape)
        if any(n < 1 for n in self.shape):
            raise ValueError(f"shape entries must be >= 1, got {self.shape}")
        self.dt = float(dt)
        self.use_compiled = use_compiled
        self._parameters = params.as_tuple()
        self._rest = rest_state(params)
        self.state = np.broadcast_to(self._rest, (*self.shape, N_STATES)).copy()

    @property
    def msi(self) -> np.ndarray:
        """Current motion-sickness incidence per member [%], shape ``shape``."""
        return self.state[..., MSI].copy()

    def reset(self, mask: np.ndarray | None = None) -> None:
        """Return the members where ``mask`` (bool, shape ``shape``) is True, or all, to the rest state."""
        if mask is None:
            self.state[...] = self._rest
            return
        mask = np.asarray(mask)
        if mask.shape != self.shape or mask.dtype != np.bool_:
            raise ValueError(f"mask must be a bool array of shape {self.shape}, got {mask.dtype} {mask.shape}")
        self.state[mask] = self._rest

    def update(self, omega: np.ndarray, f: np.ndarray) -> SVCUpdate:
        """Advance by one chunk of samples.

        Parameters
        ----------
        omega : array_like, shape (*shape, n_samples, 3)
            Head angular velocity [rad/s] at each sample.
        f : array_like, shape (*shape, n_samples, 3)
            Specific force (GIF) at the head [m/s²], (0, 0, +9.81) at rest.

        Returns
        -------
        SVCUpdate
            MSI after the chunk and the conflict after each sample.
        """
        omega = np.asarray(omega, dtype=np.float64)
        f = np.asarray(f, dtype=np.float64)
        n_dims = len(self.shape)
        for label, values in (("omega", omega), ("f", f)):
            if values.ndim != n_dims + 2 or values.shape[:n_dims] != self.shape or values.shape[-1] != 3:
                raise ValueError(f"{label} must have shape {(*self.shape, 'n_samples', 3)}, got {values.shape}")
        if omega.shape != f.shape:
            raise ValueError(f"omega {omega.shape} and f {f.shape} must have the same number of samples")
        n_batch, n_samples = int(np.prod(self.shape)), omega.shape[-2]
        flat_state = self.state.reshape(n_batch, N_STATES)
        flat_omega = np.ascontiguousarray(omega.reshape(n_batch, n_samples, 3))
        flat_f = np.ascontiguousarray(f.reshape(n_batch, n_samples, 3))
        if self.use_compiled:
            conflict = np.empty_like(flat_omega)
            _advance_compiled(flat_state, flat_omega, flat_f, self.dt, self._parameters, conflict)
        else:
            conflict = advance_numpy(flat_state, flat_omega, flat_f, self.dt, self._parameters)
        return SVCUpdate(msi=self.msi, conflict=conflict.reshape(*self.shape, n_samples, 3))
