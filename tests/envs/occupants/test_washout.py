"""Classical washout against closed forms: analog filter gains, the tilt angle atan(a/g), rate and workspace limits."""

import numpy as np
import pytest
import scipy.signal
from hypothesis import given, settings
from hypothesis import strategies as st
from kinetosis.envs.occupants.washout import (
    DOFS,
    WorkspaceLimitError,
    classical_washout,
    load_simulator,
)

G = 9.81
FS = 100.0
PRESET = load_simulator("generic_hexapod")


def level_drive(duration_s: float = 60.0):
    n = round(duration_s * FS)
    force = np.zeros((n, 3))
    force[:, 2] = G
    return np.arange(n) / FS, force, np.zeros((n, 3))


def assert_within_limits(result):
    for check in result.checks:
        assert check.peak <= check.limit, check.describe()


def rotation_world_from_platform(roll, pitch, yaw):
    """R_z(ψ) R_y(θ) R_x(φ), written out (independent of scipy's Rotation)."""
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


@pytest.mark.parametrize(("axis", "tilt_column", "sign"), [(0, 1, -1.0), (1, 0, 1.0)])
def test_sustained_horizontal_step_ends_in_tilt_of_atan_a_over_g(axis, tilt_column, sign):
    t, force, omega = level_drive()
    force[t >= 1.0, axis] += 1.5
    result = classical_washout(force, omega, FS, PRESET)
    assert_within_limits(result)
    gain = getattr(PRESET.washout, ("surge", "sway")[axis]).scale
    expected = sign * np.arctan(gain * 1.5 / G)
    # tilt-rate limit: the ramp to |expected| takes |expected| / rate; allow 10 s more for the low-pass to settle
    settled = t >= 1.0 + abs(expected) / PRESET.limits.tilt_rate + 10.0
    np.testing.assert_allclose(result.attitude[settled, tilt_column], expected, rtol=1e-4)
    # the tilt's gravity component gives the cue: |g| sin(atan(k a / g)) on the stepped axis
    np.testing.assert_allclose(result.cue_specific_force[-1, axis], G * np.sin(abs(expected)), rtol=1e-4)
    # third-order washout: the translation returns to neutral
    assert np.all(np.abs(result.position[-100:]) < 1e-3)
    steps = np.abs(np.diff(result.tilt, axis=0))
    assert steps.max() <= PRESET.limits.tilt_rate / FS * (1 + 1e-12)


def test_vertical_step_washes_out_without_tilt():
    t, force, omega = level_drive()
    force[t >= 1.0, 2] += 1.0
    result = classical_washout(force, omega, FS, PRESET)
    assert_within_limits(result)
    assert np.all(result.tilt == 0.0)
    assert abs(result.position[-1, 2]) < 1e-3
    # the cue follows the analog step response of k_t HP₃(s) (scipy.signal.step, continuous time); Tustin
    # sees a step as a ramp over one sample: its samples are the analog response half a sample later
    channel = PRESET.washout.heave
    poles = np.append(second_order_poles(channel), -channel.break_frequency)
    analog = scipy.signal.ZerosPolesGain([0.0, 0.0, 0.0], poles, channel.scale)
    after = t >= 1.0
    _, expected = scipy.signal.step(analog, T=np.arange(2 * after.sum()) * 0.5 / FS)
    expected = expected[1::2]
    np.testing.assert_allclose(result.cue_specific_force[after, 2] - G, expected, atol=0.01 * channel.scale)


def analog_amplitude(poles, n_zeros_at_origin, omega):
    """|s^m / Π(s − p)| at s = jω: the analog filter's gain (closed form)."""
    s = 1j * omega
    return abs(s**n_zeros_at_origin / np.prod(s - np.asarray(poles)))


def second_order_poles(channel):
    return np.roots([1.0, 2 * channel.damping * channel.natural_frequency, channel.natural_frequency**2])


@pytest.mark.parametrize("dof", DOFS)
def test_sine_in_each_channel_matches_the_analog_washout_gain(dof):
    t, force, omega = level_drive(80.0)
    frequency, amplitude = 0.5, (1.0 if dof in ("surge", "sway", "heave") else 0.2)
    index = DOFS.index(dof) % 3
    signal = amplitude * np.sin(2 * np.pi * frequency * t)
    channel = getattr(PRESET.washout, dof)
    w = 2 * np.pi * frequency
    if dof in ("surge", "sway", "heave"):
        force[:, index] += signal
        poles = np.append(second_order_poles(channel), -channel.break_frequency)
        expected_excursion = channel.scale * amplitude * analog_amplitude(poles, 1, w)  # HP₃ / s²
        expected_acceleration = channel.scale * amplitude * analog_amplitude(poles, 3, w)
    else:
        omega[:, index] += signal
        poles = second_order_poles(channel)
        expected_excursion = channel.scale * amplitude * analog_amplitude(poles, 1, w)  # HP₂ / s
        expected_acceleration = None
    result = classical_washout(force, omega, FS, PRESET)
    assert_within_limits(result)
    late = t >= 40.0  # transients of the slowest pole (0.5 rad/s) gone by e^-19
    if dof in ("surge", "sway", "heave"):
        peak = np.abs(result.position[late, index]).max()
        np.testing.assert_allclose(np.abs(result.acceleration[late, index]).max(), expected_acceleration, rtol=2e-3)
    else:
        peak = np.abs(result.attitude[late, index] - result.attitude[late, index].mean()).max()
    np.testing.assert_allclose(peak, expected_excursion, rtol=2e-3)


@settings(max_examples=15, deadline=None)
@given(roll=st.floats(-0.3, 0.3), pitch=st.floats(-0.3, 0.3), yaw_rate=st.floats(-0.3, 0.3),
       accel=st.floats(-2.0, 2.0))
def test_cue_is_the_platform_acceleration_and_gravity_seen_in_the_platform_frame(roll, pitch, yaw_rate, accel):
    t, force, omega = level_drive(10.0)
    force[:, 0] += accel * np.sin(2 * np.pi * 0.7 * t)
    omega[:, 0] = roll * np.sin(2 * np.pi * 0.4 * t)
    omega[:, 1] = pitch * np.cos(2 * np.pi * 0.3 * t)
    omega[:, 2] = yaw_rate
    result = classical_washout(force, omega, FS, PRESET, scale=0.5)
    for row in (0, 333, 999):
        rotation = rotation_world_from_platform(*result.attitude[row])
        expected = rotation.T @ (result.acceleration[row] + [0.0, 0.0, G])
        np.testing.assert_allclose(result.cue_specific_force[row], expected, atol=1e-12)


def test_level_platform_at_rest_gives_one_g_up():
    _, force, omega = level_drive(5.0)
    result = classical_washout(force, omega, FS, PRESET)
    np.testing.assert_array_equal(result.pose, 0.0)
    np.testing.assert_allclose(result.cue_specific_force, np.tile([0.0, 0.0, G], (force.shape[0], 1)), atol=1e-15)


def test_over_limit_drive_raises_naming_channel_time_value_and_limit():
    t, force, omega = level_drive(30.0)
    force[t >= 2.0, 0] += 8.0  # 0.8 g sustained: far beyond ±0.25 m surge
    with pytest.raises(WorkspaceLimitError, match=r"surge excursion reaches [0-9.]+ m at t = [0-9.]+ s, "
                                                   r"beyond the limit ±0.25 m"):
        classical_washout(force, omega, FS, PRESET)


def test_auto_scale_is_the_largest_that_keeps_the_limits():
    t, force, omega = level_drive(30.0)
    force[t >= 2.0, 0] += 8.0
    omega[:, 0] = 0.6 * np.sin(2 * np.pi * 0.3 * t)
    result = classical_washout(force, omega, FS, PRESET, scale="auto")
    assert 0.0 < result.scale < 1.0
    assert_within_limits(result)
    with pytest.raises(WorkspaceLimitError):
        classical_washout(force, omega, FS, PRESET, scale=result.scale * (1 + 3e-4))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [({"specific_force": np.zeros((10, 2))}, "specific_force: shape"),
     ({"angular_velocity": np.zeros((9, 3))}, "angular_velocity: shape"),
     ({"fs": 0.0}, "fs must be"),
     ({"scale": -1.0}, "scale must be"),
     ({"scale": "half"}, "scale must be")],
)
def test_bad_inputs_name_the_argument(kwargs, message):
    arguments = {"specific_force": np.zeros((10, 3)), "angular_velocity": np.zeros((10, 3)), "fs": FS,
                 "preset": PRESET} | kwargs
    with pytest.raises(ValueError, match=message):
        classical_washout(**arguments)
