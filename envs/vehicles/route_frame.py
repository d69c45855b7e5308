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
"""

from __future__ import annotations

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
