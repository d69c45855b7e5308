"""Route-frame kinematics against closed forms on straight and circular routes."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinetosis.envs.vehicles.route_frame import (
    advance_route_frame,
    integrate_route_frame,
    integrate_route_frame_numpy,
    route_frame_rates,
    world_pose,
)


def arc_pose(s, radius):
    """Analytic arc of radius R starting at the origin heading +x, turning left (κ = 1/R)."""
    heading = s / radius
    return radius * np.sin(heading), radius * (1.0 - np.cos(heading)), heading


def test_circle_at_yaw_rate_v_over_r_keeps_offset_and_heading_error_at_zero():
    radius, speed, dt = np.array([50.0, 200.0, 1000.0]), np.array([10.0, 20.0, 30.0]), 0.005
    state = np.zeros((3, 3))
    for _ in range(2000):
        state = advance_route_frame(state, speed, np.zeros(3), speed / radius, 1.0 / radius, dt)
    np.testing.assert_allclose(state[:, 1:], 0.0, atol=1e-12)
    np.testing.assert_allclose(state[:, 0], speed * 2000 * dt, rtol=1e-12)


def test_offset_circle_concentric_with_the_route():
    # a vehicle on a concentric circle of radius R - e_y at speed v, yaw rate v / (R - e_y): ṡ = v R / (R - e_y)
    radius, offset, speed, dt = 100.0, 3.0, 15.0, 0.01
    state = np.array([[0.0, offset, 0.0]])
    for _ in range(500):
        state = advance_route_frame(state, [speed], [0.0], [speed / (radius - offset)], [1.0 / radius], dt)
    np.testing.assert_allclose(state[0], [speed * radius / (radius - offset) * 5.0, offset, 0.0], atol=1e-9)


@settings(max_examples=40, deadline=None)
@given(
    heading_error=st.floats(-0.5, 0.5), lateral_speed=st.floats(-2.0, 2.0), speed=st.floats(1.0, 40.0),
    start_offset=st.floats(-5.0, 5.0),
)
def test_straight_route_offset_is_closed_form(heading_error, lateral_speed, speed, start_offset):
    # on a straight route with no yaw the heading error is constant and the motion is a straight line
    state = np.array([[0.0, start_offset, heading_error]])
    steps, dt = 200, 0.01
    for _ in range(steps):
        state = advance_route_frame(state, [speed], [lateral_speed], [0.0], [0.0], dt)
    t = steps * dt
    expected_s = (speed * np.cos(heading_error) - lateral_speed * np.sin(heading_error)) * t
    expected_e_y = start_offset + (speed * np.sin(heading_error) + lateral_speed * np.cos(heading_error)) * t
    np.testing.assert_allclose(state[0], [expected_s, expected_e_y, heading_error], rtol=1e-12, atol=1e-9)


def test_world_position_from_route_frame_matches_direct_integration_on_an_arc():
    # a vehicle crossing an arc route obliquely: integrate x, y, ψ in the world and compare with world_pose
    radius, dt, steps = 80.0, 0.002, 2500
    speed, lateral_speed, yaw_rate = 12.0, 0.3, 12.0 / 80.0 + 0.01
    route_frame = np.array([[0.0, 0.5, 0.02]])
    x, y, psi = world_pose(*arc_pose(0.0, radius), 0.5, 0.02)
    for _ in range(steps):
        route_frame = advance_route_frame(route_frame, [speed], [lateral_speed], [yaw_rate], [1.0 / radius], dt)
        # exact world motion over the step: yaw is linear in time, velocities fixed in the body frame
        psi_next = psi + yaw_rate * dt
        x += (speed * (np.sin(psi_next) - np.sin(psi)) + lateral_speed * (np.cos(psi_next) - np.cos(psi))) / yaw_rate
        y += (-speed * (np.cos(psi_next) - np.cos(psi)) + lateral_speed * (np.sin(psi_next) - np.sin(psi))) / yaw_rate
        psi = psi_next
    s, e_y, e_psi = route_frame[0]
    x_frame, y_frame, psi_frame = world_pose(*arc_pose(s, radius), e_y, e_psi)
    assert abs(e_y - 0.5) > 1.0  # the test drives well off the route, so the offset geometry matters
    np.testing.assert_allclose([x_frame, y_frame, psi_frame], [x, y, psi], atol=1e-6)


def test_straight_offset_geometry():
    x, y, psi = world_pose(np.array([10.0]), np.array([5.0]), np.array([np.pi / 2]), np.array([2.0]), np.array([0.1]))
    np.testing.assert_allclose([x[0], y[0], psi[0]], [8.0, 5.0, np.pi / 2 + 0.1])


def test_beyond_centre_of_curvature_and_bad_arguments_raise():
    with pytest.raises(ValueError, match="1 - curvature"):
        route_frame_rates(np.array([11.0]), np.array([0.0]), 1.0, 0.0, 0.0, np.array([0.1]))
    with pytest.raises(ValueError, match="shape"):
        advance_route_frame(np.zeros((2, 2)), 1.0, 0.0, 0.0, 0.0, 0.01)
    with pytest.raises(ValueError, match="dt"):
        advance_route_frame(np.zeros((1, 3)), 1.0, 0.0, 0.0, 0.0, 0.0)


def _random_step(rng, n=5, k=20):
    frame = np.column_stack([rng.uniform(0, 500, n), rng.normal(0, 0.3, n), rng.normal(0, 0.05, n)])
    v_x = rng.uniform(5, 30, (n, k))
    v_y = rng.normal(0, 0.2, (n, k))
    yaw_rate = rng.normal(0, 0.1, (n, k))
    curvature = rng.normal(0, 0.005, (n, k))
    return frame, v_x, v_y, yaw_rate, curvature


def test_compiled_policy_step_integration_matches_its_numpy_reference():
    frame, v_x, v_y, yaw_rate, curvature = _random_step(np.random.default_rng(3))
    new_frame, lane = np.empty((5, 3)), np.empty(5)
    integrate_route_frame(frame, v_x, v_y, yaw_rate, curvature, 0.005, new_frame, lane)
    reference_frame, reference_lane = integrate_route_frame_numpy(frame, v_x, v_y, yaw_rate, curvature, 0.005)
    # numpy's and libm's sin/cos may differ in the last bit; everything else is the same sequence
    np.testing.assert_allclose(new_frame, reference_frame, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(lane, reference_lane, rtol=1e-12, atol=1e-15)


def test_policy_step_integration_closed_forms():
    k, dt = 20, 0.005
    # on a straight road, heading along it: s advances v k dt, e_y and e_psi stay; lane = k e_y² dt
    frame = np.array([[100.0, 0.4, 0.0]])
    v = np.full((1, k), 12.0)
    new_frame, lane = np.empty((1, 3)), np.empty(1)
    integrate_route_frame(frame, v, np.zeros((1, k)), np.zeros((1, k)), np.zeros((1, k)), dt, new_frame, lane)
    np.testing.assert_allclose(new_frame, [[100.0 + 12.0 * k * dt, 0.4, 0.0]], rtol=1e-14)
    np.testing.assert_allclose(lane, [k * 0.4**2 * dt], rtol=1e-14)
    # following a circle of radius R on its centre line (yaw rate v/R): the pose stays on the line
    radius = 80.0
    frame = np.array([[0.0, 0.0, 0.0]])
    integrate_route_frame(frame, v, np.zeros((1, k)), v / radius, np.full((1, k), 1.0 / radius), dt, new_frame, lane)
    np.testing.assert_allclose(new_frame, [[12.0 * k * dt, 0.0, 0.0]], atol=1e-15)


def test_policy_step_integration_agrees_with_the_midpoint_substeps():
    """Over one 0.1-s step the frozen-factor Euler form stays within O(dt) of k midpoint substeps."""
    frame, v_x, v_y, yaw_rate, curvature = _random_step(np.random.default_rng(4))
    new_frame, lane = np.empty((5, 3)), np.empty(5)
    integrate_route_frame(frame, v_x, v_y, yaw_rate, curvature, 0.005, new_frame, lane)
    state = frame.copy()
    for j in range(v_x.shape[1]):
        state = advance_route_frame(state, v_x[:, j], v_y[:, j], yaw_rate[:, j], curvature[:, j], 0.005)
    np.testing.assert_allclose(new_frame[:, 0], state[:, 0], atol=2e-3)  # [m] over ~2 m travelled
    np.testing.assert_allclose(new_frame[:, 1:], state[:, 1:], atol=2e-3)
