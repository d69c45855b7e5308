"""Route-frame (Frenet) kinematics of N vehicles: arc length, lateral offset and heading error.

Convention: the route is a planar curve with arc length s [m], heading ψ_r(s) [rad] (counter-clockwise from
the world x axis) and signed curvature κ(s) = dψ_r/ds [1/m] (> 0 turning left). The vehicle's reference point
is at lateral offset e_y [m] from the route, positive to the left, and its body heading is ψ = ψ_r + e_ψ.
From the body-frame velocities v_x (forward), v_y (left) [m/s] and the yaw rate ω_z [rad/s] (standard Frenet
kinematics, e.g. Rajamani, *Vehicle Dynamics and Control*, §2.5; Werling et al. 2010):

    ṡ   = (v_x cos e_ψ − v_y sin e_ψ) / (1 − κ e_y)
    ė_y = v_x sin e_ψ + v_y cos e_ψ
    ė_ψ = ω_z − κ ṡ

:func:`advance_route_frame` integrates them over one substep with the explicit midpoint rule (RK2), holding
v_x, v_y, ω_z and κ at their values for the substep (κ is the route's curvature at the vehicle's s at the
start of the substep; over a 5 ms substep at 30 m/s the vehicle moves 15 cm, far less than any change in
curvature of a road). State (N, 3): columns s, e_y, e_ψ.

:func:`integrate_route_frame` is the simulation's per-policy-step form: the k physics samples of one policy
step in one compiled pass (explicit Euler per sample), with :func:`integrate_route_frame_numpy` as its
reference.
"""

from __future__ import annotations

import numba
import numpy as np

ROUTE_FRAME_STATES = ("s", "e_y", "e_psi")


def route_frame_rates(e_y, e_psi, v_x, v_y, yaw_rate, curvature) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Time derivatives (ṡ, ė_y, ė_ψ) [m/s, m/s, rad/s] of the route-frame pose, all arrays (N,).

    Raises
    ------
    ValueError
        Where ``1 − κ e_y ≤ 0``: the vehicle is at or beyond the route's centre of curvature, where the
        route frame is not defined.
    """
    cos_e, sin_e = np.cos(e_psi), np.sin(e_psi)
    distance_factor = 1.0 - curvature * e_y
    if np.any(distance_factor <= 0.0):
        raise ValueError(
            "route frame undefined: 1 - curvature * e_y must be > 0 (lateral offset e_y beyond the route's "
            f"centre of curvature); smallest value {np.min(distance_factor)}"
        )
    s_rate = (v_x * cos_e - v_y * sin_e) / distance_factor  # Frenet: ṡ = (v_x cos e_ψ − v_y sin e_ψ)/(1 − κ e_y)
    e_y_rate = v_x * sin_e + v_y * cos_e  # ė_y = v_x sin e_ψ + v_y cos e_ψ
    e_psi_rate = yaw_rate - curvature * s_rate  # ė_ψ = ω_z − κ ṡ
    return s_rate, e_y_rate, e_psi_rate


def advance_route_frame(state, v_x, v_y, yaw_rate, curvature, dt: float) -> np.ndarray:
    """The route-frame state (N, 3) [s, e_y, e_ψ] after one substep ``dt`` [s] (explicit midpoint rule).

    Parameters
    ----------
    state
        (N, 3) arc length [m], lateral offset [m], heading error [rad].
    v_x, v_y, yaw_rate
        (N,) body-frame forward and leftward velocity [m/s] and yaw rate [rad/s], held over the substep.
    curvature
        (N,) route curvature κ at the vehicle [1/m], held over the substep.
    dt
        Substep length [s], > 0.
    """
    state = np.asarray(state, dtype=np.float64)
    if state.ndim != 2 or state.shape[1] != len(ROUTE_FRAME_STATES):
        raise ValueError(f"state must have shape (N, 3) with columns {ROUTE_FRAME_STATES}, got {state.shape}")
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be a positive number of seconds, got {dt}")
    e_y, e_psi = state[:, 1], state[:, 2]
    # RK2 (midpoint): k1 at the start, k2 at the half step, x_{n+1} = x_n + dt k2
    _, e_y_rate, e_psi_rate = route_frame_rates(e_y, e_psi, v_x, v_y, yaw_rate, curvature)
    s_rate, e_y_rate, e_psi_rate = route_frame_rates(
        e_y + 0.5 * dt * e_y_rate, e_psi + 0.5 * dt * e_psi_rate, v_x, v_y, yaw_rate, curvature
    )
    return state + dt * np.stack([s_rate, e_y_rate, e_psi_rate], axis=1)


def world_pose(route_x, route_y, route_heading, e_y, e_psi) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World position x, y [m] and heading ψ [rad] of vehicles at route pose (x_r, y_r, ψ_r) and offset e_y, e_ψ.

    The offset is along the route's left normal (−sin ψ_r, cos ψ_r): x = x_r − e_y sin ψ_r, y = y_r + e_y cos ψ_r,
    ψ = ψ_r + e_ψ. The route pose at the vehicle's s comes from the route (``envs/world``).
    """
    route_heading = np.asarray(route_heading, dtype=np.float64)
    e_y = np.asarray(e_y, dtype=np.float64)
    return route_x - e_y * np.sin(route_heading), route_y + e_y * np.cos(route_heading), route_heading + e_psi


def integrate_route_frame_numpy(frame, v_x, v_y, yaw_rate, curvature, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """The route-frame pose after k physics samples and ∫ e_y² dt over them (numpy reference of the kernel).

    The policy step's integration (``DriveSimulation``): explicit Euler per sample, with ṡ's factors
    cos e_ψ, sin e_ψ and 1 − κ e_y taken at the start of the policy step (e_ψ and e_y change by well under a
    percent of a radian and a centimetre over 0.1 s), while e_ψ and e_y accumulate sample by sample.

    Parameters
    ----------
    frame
        (N, 3) s [m], e_y [m], e_ψ [rad] at the start of the step.
    v_x, v_y, yaw_rate, curvature
        (N, k) the chassis's velocities [m/s] and yaw rate [rad/s] at each sample, the route's κ [1/m] there.
    dt
        Physics sample interval [s].

    Returns
    -------
    new_frame, lane_integral
        (N, 3) the pose after the k samples; (N,) Σ_j e_y,j² dt [m² s].
    """
    s0, e_y0, e_psi0 = frame[:, 0], frame[:, 1], frame[:, 2]
    factor = 1.0 - curvature * e_y0[:, None]
    s_rate = (v_x * np.cos(e_psi0)[:, None] - v_y * np.sin(e_psi0)[:, None]) / factor  # ṡ (Frenet)
    e_psi = e_psi0[:, None] + dt * np.cumsum(yaw_rate - curvature * s_rate, axis=1)  # ė_ψ = ω_z − κ ṡ
    e_y = e_y0[:, None] + dt * np.cumsum(v_x * np.sin(e_psi) + v_y * np.cos(e_psi), axis=1)  # ė_y
    s = s0.copy()
    for j in range(s_rate.shape[1]):  # the kernel's summation order
        s = s + dt * s_rate[:, j]
    lane = np.zeros_like(s0)
    for j in range(e_y.shape[1]):
        lane = lane + e_y[:, j] * e_y[:, j]
    return np.stack([s, e_y[:, -1], e_psi[:, -1]], axis=1), dt * lane


@numba.njit(cache=True, fastmath=False)
def integrate_route_frame(frame, v_x, v_y, yaw_rate, curvature, dt, new_frame, lane_integral):
    """Compiled :func:`integrate_route_frame_numpy`: fills ``new_frame`` (N, 3) and ``lane_integral`` (N,).

    The same operations in the same order per vehicle (the running sums of ``np.cumsum``), so the two agree
    to the last bit.
    """
    for i in range(frame.shape[0]):
        s, e_y0, e_psi0 = frame[i, 0], frame[i, 1], frame[i, 2]
        cos_0, sin_0 = np.cos(e_psi0), np.sin(e_psi0)
        heading_sum = 0.0
        offset_sum = 0.0
        lane = 0.0
        e_y, e_psi = e_y0, e_psi0
        for j in range(v_x.shape[1]):
            factor = 1.0 - curvature[i, j] * e_y0
            s_rate = (v_x[i, j] * cos_0 - v_y[i, j] * sin_0) / factor
            heading_sum = heading_sum + (yaw_rate[i, j] - curvature[i, j] * s_rate)
            e_psi = e_psi0 + dt * heading_sum
            offset_sum = offset_sum + (v_x[i, j] * np.sin(e_psi) + v_y[i, j] * np.cos(e_psi))
            e_y = e_y0 + dt * offset_sum
            s = s + dt * s_rate
            lane = lane + e_y * e_y
        new_frame[i, 0], new_frame[i, 1], new_frame[i, 2] = s, e_y, e_psi
        lane_integral[i] = dt * lane
