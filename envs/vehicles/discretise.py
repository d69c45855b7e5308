"""Exact discretisation of ẋ = A x + B u over a step dt (matrix exponential of an augmented matrix).

With the input over a step written as a ramp, u(t) = u_k + t·v_k for 0 ≤ t ≤ dt, the exact
solution is

    x_{k+1} = Φ x_k + Γ₀ u_k + Γ₁ v_k,   Φ = e^{A dt},  Γ₀ = ∫₀^dt e^{As} ds B,
                                          Γ₁ = ∫₀^dt e^{A(dt−τ)} B τ dτ,

read off one exponential: expm(dt·[[A, B, 0], [0, 0, I], [0, 0, 0]]) has first block row
[Φ, Γ₀, Γ₁] (Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, §6.3.2).
Zero-order hold is v = 0; first-order hold (the triangle hold, u linear from u_k to u_{k+1}) is
v = (u_{k+1} − u_k)/dt.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm


@dataclass(frozen=True)
class RampDiscretisation:
    """Φ, Γ₀, Γ₁ of :func:`discretise_ramp` for one step dt [s]."""

    dt: float
    transition: np.ndarray
    hold_gain: np.ndarray
    ramp_gain: np.ndarray

    def step(self, state: np.ndarray, input_start: np.ndarray, input_slope: np.ndarray) -> np.ndarray:
        """x_{k+1} for batched rows: state (N, n), input_start and input_slope (N, m)."""
        return state @ self.transition.T + input_start @ self.hold_gain.T + input_slope @ self.ramp_gain.T


def discretise_ramp(a: np.ndarray, b: np.ndarray, dt: float) -> RampDiscretisation:
    """Exact Φ, Γ₀, Γ₁ for a ramp input over one step (see the module docstring).

    Parameters
    ----------
    a : (n, n)
    b : (n, m)
    dt : float
        Step [s], > 0.
    """
    if not dt > 0:
        raise ValueError(f"dt must be > 0 s, got {dt}")
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    n, m = b.shape
    if a.shape != (n, n):
        raise ValueError(f"a must be ({n}, {n}) to match b {b.shape}, got {a.shape}")
    augmented = np.zeros((n + 2 * m, n + 2 * m))
    augmented[:n, :n] = a
    augmented[:n, n : n + m] = b
    augmented[n : n + m, n + m :] = np.eye(m)
    exponential = expm(augmented * dt)
    return RampDiscretisation(
        dt=float(dt),
        transition=exponential[:n, :n],
        hold_gain=exponential[:n, n : n + m],
        ramp_gain=exponential[:n, n + m :],
    )


def discretise_zoh(a: np.ndarray, b: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Zero-order hold: x_{k+1} = Φ x_k + Γ u_k. Returns (Φ, Γ)."""
    ramp = discretise_ramp(a, b, dt)
    return ramp.transition, ramp.hold_gain


def discretise_foh(a: np.ndarray, b: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """First-order (triangle) hold: x_{k+1} = Φ x_k + Γ_a u_k + Γ_b u_{k+1}. Returns (Φ, Γ_a, Γ_b)."""
    ramp = discretise_ramp(a, b, dt)
    return ramp.transition, ramp.hold_gain - ramp.ramp_gain / dt, ramp.ramp_gain / dt
