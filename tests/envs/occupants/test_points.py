"""Occupant-point kinematics against closed forms, scipy rotations and finite differences of a moving body."""

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinetosis.envs.occupants.points import (
    GRAVITY,
    OccupantPoint,
    OccupantPoints,
    gravity_up_in_body,
    occupant_motion,
)
from kinetosis.envs.vehicles.protocol import ChassisOutputs
from pydantic import ValidationError
from scipy.spatial.transform import Rotation

finite = st.floats(-5.0, 5.0, allow_nan=False)
angles = st.floats(-1.4, 1.4, allow_nan=False)


def at_rest(n: int = 1, n_seats: int = 0, steps: int | None = None, **fields) -> ChassisOutputs:
    """Level chassis outputs at rest for ``n`` vehicles (optionally with a time axis), fields overridden."""
    lead = (n,) if steps is None else (n, steps)
    base = {name: np.zeros(lead) for name in ChassisOutputs.field_names()}
    base.update(accel_cog=np.zeros((*lead, 3)), angular_velocity=np.zeros((*lead, 3)),
                angular_acceleration=np.zeros((*lead, 3)), seat_heave=np.zeros((*lead, n_seats)),
                seat_heave_accel=np.zeros((*lead, n_seats)), wheel_loads=np.zeros((*lead, 4)),
                slip_angles=np.zeros((*lead, 2)))
    return replace(ChassisOutputs(**base), **{k: np.asarray(v, dtype=float) for k, v in fields.items()})


def point(position, **kw) -> OccupantPoint:
    return OccupantPoint(name="p", position=tuple(position), **kw)


def test_level_vehicle_at_rest_reads_one_g_up():
    motion = occupant_motion(at_rest(), [point((1.0, -0.5, 0.3))])
    np.testing.assert_array_equal(motion.specific_force, [[[0.0, 0.0, GRAVITY]]])
    np.testing.assert_array_equal(motion.dynamic_specific_force, np.zeros((1, 1, 3)))


@settings(max_examples=30, deadline=None)
@given(yaw_rate=finite, x=finite, y=finite, z=finite)
def test_pure_yaw_rotation_gives_centripetal_minus_omega_squared_r(yaw_rate, x, y, z):
    # ω = (0, 0, r): a = −ω² (x, y, 0) towards the yaw axis.
    outputs = at_rest(angular_velocity=[[0.0, 0.0, yaw_rate]])
    f = occupant_motion(outputs, [point((x, y, z))]).specific_force[0, 0]
    np.testing.assert_allclose(f, [-yaw_rate**2 * x, -yaw_rate**2 * y, GRAVITY], rtol=1e-12, atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(rate=finite, x=finite, y=finite, z=finite)
def test_angular_acceleration_gives_tangential_terms(rate, x, y, z):
    # Yaw acceleration: a point ahead moves left, a_y = x α_z, a point to the left moves back, a_x = −y α_z.
    # Roll acceleration (left side up): a point above the axis moves right, a_y = −z α_x; a_z = y α_x.
    # Pitch acceleration (front down, bus13dof.md: z moves by −x θ): a_z = −x α_y, a_x = z α_y.
    where = [point((x, y, z))]
    yaw = occupant_motion(at_rest(angular_acceleration=[[0, 0, rate]]), where).dynamic_specific_force[0, 0]
    roll = occupant_motion(at_rest(angular_acceleration=[[rate, 0, 0]]), where).dynamic_specific_force[0, 0]
    pitch = occupant_motion(at_rest(angular_acceleration=[[0, rate, 0]]), where).dynamic_specific_force[0, 0]
    np.testing.assert_allclose(yaw, [-y * rate, x * rate, 0.0], atol=1e-12)
    np.testing.assert_allclose(roll, [0.0, -z * rate, y * rate], atol=1e-12)
    np.testing.assert_allclose(pitch, [z * rate, 0.0, -x * rate], atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(roll=angles)
def test_static_roll_tilts_gravity_into_lateral_specific_force(roll):
    # Positive roll raises the left side: the seat pushes the occupant left, f_y = +g sin φ, f_z = g cos φ.
    f = occupant_motion(at_rest(roll=[roll]), [point((0.0, 0.0, 0.0))]).specific_force[0, 0]
    np.testing.assert_allclose(f, [0.0, GRAVITY * np.sin(roll), GRAVITY * np.cos(roll)], atol=1e-12)


@settings(max_examples=30, deadline=None)
@given(roll=angles, pitch=angles, yaw=st.floats(-3.0, 3.0))
def test_gravity_tilt_matches_scipy_zyx_rotation(roll, pitch, yaw):
    # Intrinsic z-y-x (yaw, pitch, roll); world up seen in the body frame is R⁻¹ e_z, whatever the yaw.
    expected = Rotation.from_euler("ZYX", [yaw, pitch, roll]).inv().apply([0.0, 0.0, 1.0])
    np.testing.assert_allclose(gravity_up_in_body(np.array(roll), np.array(pitch)), expected, atol=1e-12)


def test_positive_pitch_lowers_the_front_and_reads_like_braking():
    # θ > 0 lowers the front (bus13dof.md): gravity pulls the occupant forward, f_x = −g sin θ < 0.
    f = occupant_motion(at_rest(pitch=[0.1]), [point((0.0, 0.0, 0.0))]).specific_force[0, 0]
    np.testing.assert_allclose(f, [-GRAVITY * np.sin(0.1), 0.0, GRAVITY * np.cos(0.1)], atol=1e-12)


def test_point_at_cog_reproduces_cog_acceleration():
    accel = np.array([[1.5, -0.7, 0.3], [-2.0, 0.1, -0.4]])
    outputs = at_rest(2, accel_cog=accel, angular_velocity=[[0.3, -0.2, 0.5]] * 2,
                      angular_acceleration=[[1.0, 2.0, -3.0]] * 2)
    motion = occupant_motion(outputs, [point((0.0, 0.0, 0.0))])
    np.testing.assert_allclose(motion.dynamic_specific_force[:, 0], accel, atol=1e-14)


def test_rigid_body_formula_matches_finite_differences_of_a_moving_body():
    # Independent route: a body whose attitude follows polynomial Euler angles and whose CoG is fixed.
    # World position p(t) = R(t) r; a_body = Rᵀ p̈, ω_body = vee(Rᵀ Ṙ), α_body = dω/dt, all by central differences.
    r = np.array([2.5, -0.8, 1.1])

    def attitude(t):
        return Rotation.from_euler("ZYX", [0.3 * t + 0.2 * t**2, 0.1 - 0.4 * t**2, -0.2 + 0.5 * t]).as_matrix()

    def body_rate(t, h=1e-5):
        skew = attitude(t).T @ (attitude(t + h) - attitude(t - h)) / (2 * h)
        return np.array([skew[2, 1], skew[0, 2], skew[1, 0]])

    t, h = 0.7, 1e-4
    accel_world = (attitude(t + h) @ r - 2 * attitude(t) @ r + attitude(t - h) @ r) / h**2
    omega = body_rate(t)
    alpha = (body_rate(t + h) - body_rate(t - h)) / (2 * h)
    yaw, pitch, roll = Rotation.from_matrix(attitude(t)).as_euler("ZYX")
    outputs = at_rest(angular_velocity=[omega], angular_acceleration=[alpha], roll=[roll], pitch=[pitch])
    f = occupant_motion(outputs, [point(r)]).specific_force[0, 0]
    expected = attitude(t).T @ (accel_world + np.array([0.0, 0.0, GRAVITY]))
    np.testing.assert_allclose(f, expected, rtol=0, atol=2e-5)


def test_rearward_facing_flips_x_and_y_of_every_quantity():
    outputs = at_rest(accel_cog=[[1.0, 2.0, 3.0]], angular_velocity=[[0.1, 0.2, 0.3]],
                      angular_acceleration=[[0.4, 0.5, 0.6]], roll=[0.05], pitch=[-0.03])
    where = (1.0, 0.5, 0.8)
    ahead = occupant_motion(outputs, [point(where)])
    behind = occupant_motion(outputs, [point(where, facing="rearward")])
    flip = np.array([-1.0, -1.0, 1.0])
    for name in ("specific_force", "angular_velocity", "angular_acceleration"):
        np.testing.assert_array_equal(getattr(behind, name), getattr(ahead, name) * flip)


def test_sideways_yaw_puts_body_lateral_on_occupant_forward():
    # Facing left (yaw +π/2): the occupant's x is body y, its y is body −x.
    outputs = at_rest(accel_cog=[[1.0, 2.0, 0.0]])
    f = occupant_motion(outputs, [point((0.0, 0.0, 0.0), facing=np.pi / 2)]).dynamic_specific_force[0, 0]
    np.testing.assert_allclose(f, [2.0, -1.0, 0.0], atol=1e-12)


def test_seat_heave_adds_only_to_the_seat_surface_z():
    outputs = at_rest(n_seats=2, seat_heave_accel=[[0.0, 0.8]])
    points = [point((1.0, 0.4, 0.5), surface="seat", seat=1), point((1.0, 0.4, 0.8), surface="backrest", seat=1),
              point((1.0, 0.4, -0.2), surface="floor", seat=1), point((1.0, 0.4, 0.5), surface="seat", seat=0)]
    f = occupant_motion(outputs, points).dynamic_specific_force[0]
    np.testing.assert_allclose(f, [[0.0, 0.0, 0.8], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]], atol=1e-12)


def test_batched_over_vehicles_points_and_time_equals_one_at_a_time():
    rng = np.random.default_rng(2)
    n, steps = 3, 4
    outputs = at_rest(n, n_seats=2, steps=steps, accel_cog=rng.normal(size=(n, steps, 3)),
                      angular_velocity=rng.normal(size=(n, steps, 3)),
                      angular_acceleration=rng.normal(size=(n, steps, 3)), roll=0.1 * rng.normal(size=(n, steps)),
                      pitch=0.1 * rng.normal(size=(n, steps)), seat_heave_accel=rng.normal(size=(n, steps, 2)))
    points = OccupantPoints.from_configs(
        [point((5.9, 0.65, 0.4), seat=0), point((-5.5, 0.4, 0.4), facing="rearward", seat=1),
         point((0.5, -0.8, 0.0), surface="floor", facing=0.3)]
    )
    together = occupant_motion(outputs, points)
    assert together.specific_force.shape == (n, steps, 3, 3)
    for vehicle in range(n):
        for k in range(steps):
            single = at_rest(1, n_seats=2, **{
                name: getattr(outputs, name)[vehicle, k][None]
                for name in ("accel_cog", "angular_velocity", "angular_acceleration", "roll", "pitch",
                             "seat_heave_accel")
            })
            alone = occupant_motion(single, points)
            np.testing.assert_allclose(together.specific_force[vehicle, k], alone.specific_force[0], rtol=1e-14)
            np.testing.assert_allclose(together.angular_velocity[vehicle, k], alone.angular_velocity[0], rtol=1e-14)


def test_bad_points_are_errors_naming_the_problem():
    with pytest.raises(ValueError, match=r"seat index 2 out of range; this vehicle has 2 sprung seats"):
        occupant_motion(at_rest(n_seats=2), [point((0, 0, 0), seat=2)])
    with pytest.raises(ValueError, match="this vehicle has 0 sprung seats"):
        occupant_motion(at_rest(), [point((0, 0, 0), seat=0)])
    with pytest.raises(ValidationError, match="facing"):
        point((0, 0, 0), facing=4.0)
    with pytest.raises(ValidationError, match="surface"):
        point((0, 0, 0), surface="headrest")
    with pytest.raises(ValidationError, match="extra"):
        OccupantPoint(name="p", position=(0, 0, 0), sitting="yes")
    with pytest.raises(ValueError, match="at least one OccupantPoint"):
        OccupantPoints.from_configs([])
