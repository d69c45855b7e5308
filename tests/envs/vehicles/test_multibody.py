"""Linear multibody assembler and exact discretisation, against closed forms and solve_ivp."""

import numpy as np
import pytest
from kinetosis.envs.vehicles.discretise import discretise_foh, discretise_ramp, discretise_zoh
from kinetosis.envs.vehicles.multibody import Body, Element, assemble
from scipy.integrate import solve_ivp
from scipy.linalg import expm

M_BODY, M_WHEEL, K_SPRING, C_SPRING, K_TYRE = 400.0, 40.0, 20e3, 1.5e3, 200e3


def quarter_car():
    body = Body("body", M_BODY)
    wheel = Body("wheel", M_WHEEL)
    elements = [
        Element("suspension", body.point(), K_SPRING, C_SPRING, lower=wheel.point()),
        Element("tyre", wheel.point(), K_TYRE, base_input="road"),
    ]
    return assemble([body, wheel], elements, inputs=["road"])


def test_quarter_car_matrices_and_static_deflection():
    system = quarter_car()
    np.testing.assert_array_equal(system.stiffness, [[K_SPRING, -K_SPRING], [-K_SPRING, K_SPRING + K_TYRE]])
    np.testing.assert_array_equal(system.damping, [[C_SPRING, -C_SPRING], [-C_SPRING, C_SPRING]])
    np.testing.assert_array_equal(system.input_stiffness, [[0.0], [K_TYRE]])
    g = 9.81
    sag = system.static_displacement(system.gravity_force(g))
    wheel_sag = -(M_BODY + M_WHEEL) * g / K_TYRE  # the tyre carries everything
    body_sag = wheel_sag - M_BODY * g / K_SPRING  # the spring carries the body: m g / k
    np.testing.assert_allclose(sag, [body_sag, wheel_sag], rtol=1e-12)


def test_single_mass_modes_match_closed_form():
    mass, stiffness, damping = 80.0, 50e3, 1e3
    seat = Body("occupant", mass)
    system = assemble([seat], [Element("cushion", seat.point(), stiffness, damping)])
    frequency, ratio = system.modes()
    omega = np.sqrt(stiffness / mass)
    np.testing.assert_allclose(frequency, [omega / (2 * np.pi)], rtol=1e-12)
    np.testing.assert_allclose(ratio, [damping / (2 * np.sqrt(stiffness * mass))], rtol=1e-12)


def test_rotational_spring_between_angles_and_point_kinematics():
    beam = Body("beam", 100.0, roll_inertia=10.0, pitch_inertia=20.0, coordinates=("heave", "roll", "pitch"))
    axle = Body("axle", 10.0, roll_inertia=1.0, coordinates=("heave", "roll"))
    assert beam.point(x=2.0, y=0.5) == {"beam.heave": 1.0, "beam.roll": 0.5, "beam.pitch": -2.0}
    bar = Element("bar", beam.angle("roll"), 7.0, lower=axle.angle("roll"))
    system = assemble([beam, axle], [bar])
    expected = np.zeros((5, 5))
    i, j = system.coordinates.index("beam.roll"), system.coordinates.index("axle.roll")
    expected[i, i] = expected[j, j] = 7.0
    expected[i, j] = expected[j, i] = -7.0
    np.testing.assert_array_equal(system.stiffness, expected)
    np.testing.assert_array_equal(np.diag(system.mass), [100.0, 10.0, 20.0, 10.0, 1.0])


def test_unknown_names_are_errors():
    body = Body("body", 1.0)
    with pytest.raises(ValueError, match="'spring'.*'body.roll'"):
        assemble([body], [Element("spring", {"body.roll": 1.0}, 1.0)])
    with pytest.raises(ValueError, match="'tyre'.*'road'"):
        assemble([body], [Element("tyre", body.point(), 1.0, base_input="road")])
    with pytest.raises(ValueError, match="roll_inertia"):
        Body("b", 1.0, coordinates=("heave", "roll"))


def test_ramp_gains_match_quadrature_of_the_convolution():
    rng = np.random.default_rng(3)
    a = rng.normal(size=(4, 4)) - 2 * np.eye(4)
    b = rng.normal(size=(4, 2))
    dt = 0.05
    ramp = discretise_ramp(a, b, dt)
    taus = np.linspace(0.0, dt, 2001)
    kernels = np.array([expm(a * (dt - tau)) @ b for tau in taus])
    np.testing.assert_allclose(ramp.transition, expm(a * dt), rtol=1e-13)
    np.testing.assert_allclose(ramp.hold_gain, np.trapezoid(kernels, taus, axis=0), rtol=1e-6)
    np.testing.assert_allclose(ramp.ramp_gain, np.trapezoid(kernels * taus[:, None, None], taus, axis=0), rtol=1e-6)
    phi, gamma = discretise_zoh(a, b, dt)
    np.testing.assert_array_equal(phi, ramp.transition)
    np.testing.assert_array_equal(gamma, ramp.hold_gain)


def test_foh_quarter_car_on_piecewise_linear_road_matches_solve_ivp():
    system = quarter_car()
    a, b = system.state_space()
    b_road = b[:, :1]  # road displacement column (no tyre damping, so the u̇ column is zero)
    dt = 0.005
    times = np.arange(0.0, 2.0 + dt / 2, dt)
    road = np.random.default_rng(7).normal(scale=0.01, size=times.size)
    phi, gamma_a, gamma_b = discretise_foh(a, b_road, dt)
    states = np.zeros((times.size, 4))
    for k in range(times.size - 1):
        states[k + 1] = phi @ states[k] + gamma_a @ road[k : k + 1] + gamma_b @ road[k + 1 : k + 2]

    # integrate interval by interval so that the kinks of the piecewise-linear road sit on the steps
    reference = np.zeros_like(states)
    for k in range(times.size - 1):
        slope = (road[k + 1] - road[k]) / dt
        solution = solve_ivp(
            lambda t, x, k=k, slope=slope: a @ x + b_road[:, 0] * (road[k] + slope * (t - times[k])),
            (times[k], times[k + 1]), reference[k], method="DOP853", rtol=1e-12, atol=1e-15,
        )
        reference[k + 1] = solution.y[:, -1]
    np.testing.assert_allclose(states, reference, rtol=0, atol=1e-10 * np.abs(reference).max())


def test_bad_step_is_rejected():
    with pytest.raises(ValueError, match="dt"):
        discretise_zoh(np.eye(2), np.ones((2, 1)), 0.0)
