"""Wind: N400 spectrum and its generator, relative wind and yaw angle, discrete gusts, determinism."""

import numpy as np
import pytest
import scipy.integrate
import scipy.signal
from hypothesis import given, settings
from hypothesis import strategies as st
from kinetosis.envs.config import ConfigError
from kinetosis.envs.world.storms import load_storm
from kinetosis.envs.world.wind import (
    KAIMAL_FIT_BAND,
    KAIMAL_FIT_MAX_ERROR_DB,
    TurbulenceGenerator,
    WindModel,
    _advance_turbulence,
    advance_turbulence_numpy,
    chinese_hat_gust,
    generator_spectrum,
    mean_wind_angle,
    one_minus_cosine_gust,
    relative_wind,
    wind_spectrum,
)

STORM = load_storm("1_year")


def test_shipped_storms_hold_the_spec_values():
    one, two = load_storm("1_year").wind, load_storm("2_year").wind
    assert (one.mean_speed, two.mean_speed) == (24.1, 25.7)
    assert one.turbulence_intensity.as_array() == pytest.approx([0.137, 0.115, 0.082])
    assert one.spectrum_constant.as_array() == pytest.approx([6.8, 9.4, 9.4])
    # xL_u = 100 (z/10)^0.3 at z = 14.5 m (spec table)
    assert one.length_scale.u == pytest.approx(100 * 1.45**0.3, abs=0.5)
    none = load_storm("none")
    assert none.wind.mean_speed == 0 and none.deck_motion is None


def test_misspelled_storm_field_is_an_error_naming_it(tmp_path):
    text = shipped_text("1_year").replace("mean_speed:", "mean_sped:")
    path = tmp_path / "typo.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ConfigError, match="typo.yaml.*wind.mean_sped"):
        load_storm(path)


def shipped_text(name):
    from kinetosis.envs.config import shipped_config

    return shipped_config("storms", f"{name}.yaml").read_text(encoding="utf-8")


@pytest.mark.parametrize("component", ["u", "v", "w"])
def test_n400_spectrum_integrates_to_the_variance(component):
    index = "uvw".index(component)
    sigma = STORM.wind.turbulence_intensity.as_array()[index] * 24.1
    total, _ = scipy.integrate.quad(lambda f: wind_spectrum(STORM, f, component), 0, np.inf, limit=200)
    assert total == pytest.approx(sigma**2, rel=1e-6)


def test_n400_spectrum_matches_the_normalised_form():
    # n S/σ² = A n̂ / (1 + 1.5 A n̂)^(5/3), n̂ = n L/U: evaluate the spec form directly at one point
    n, length, speed, a = 0.1, 112.0, 24.1, 6.8
    n_hat = n * length / speed
    expected = (0.137 * speed) ** 2 * a * n_hat / (1 + 1.5 * a * n_hat) ** (5 / 3) / n
    assert wind_spectrum(STORM, n) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("speed", [5.0, 30.0, 60.0])
@pytest.mark.parametrize("component", ["u", "w"])
def test_generator_spectrum_is_within_the_stated_fit_error(speed, component):
    wind = STORM.wind
    index = "uvw".index(component)
    scale = 1.5 * wind.spectrum_constant.as_array()[index] * wind.length_scale.as_array()[index] / speed
    frequency = np.logspace(np.log10(KAIMAL_FIT_BAND[0]), np.log10(KAIMAL_FIT_BAND[1]), 2000) / scale
    error = 10 * np.log10(
        generator_spectrum(wind, frequency, component, speed) / wind_spectrum(wind, frequency, component, speed)
    )
    assert np.abs(error).max() <= KAIMAL_FIT_MAX_ERROR_DB


def test_simulated_turbulence_rms_and_psd_match_n400_with_doppler_speed():
    n_vehicles, dt, n_samples, effective_speed = 96, 0.05, 8000, 35.0
    generator = TurbulenceGenerator(STORM, n_vehicles, dt, seed=1)
    series = generator.sample(np.full(n_vehicles, effective_speed), n_samples)
    sigma = STORM.wind.turbulence_std
    # RMS within 5 % of I Ū (the spatial variance is unchanged by the vehicle's motion)
    assert series.std(axis=(0, 1)) == pytest.approx(sigma, rel=0.05)
    frequency, psd = scipy.signal.welch(series, fs=1 / dt, nperseg=1024, axis=1)
    psd = psd.mean(axis=0)  # average over vehicles: (n_f, 3)
    band = (frequency >= 0.05) & (frequency <= 2.0)
    for index, component in enumerate("uvw"):
        target = wind_spectrum(STORM, frequency[band], component, mean_speed=effective_speed)
        error_db = 10 * np.log10(psd[band, index] / target)
        assert np.abs(error_db).max() < 1.5, component


def test_relative_wind_closed_form_cases():
    # head wind: V_rel = v + U, β_w = 0
    speed, yaw = relative_wind(10.0, 0.0, 20.0)
    assert (speed, yaw) == pytest.approx((30.0, 0.0))
    # pure cross wind at standstill, from the right: V_rel = U, β_w = 90°
    speed, yaw = relative_wind(15.0, np.pi / 2, 0.0)
    assert (speed, yaw) == pytest.approx((15.0, np.pi / 2))
    # 45° wind, U = 10√2, v = 10: u_x = 20, u_y = 10
    speed, yaw = relative_wind(10 * np.sqrt(2), np.pi / 4, 10.0)
    assert (speed, yaw) == pytest.approx((np.sqrt(500), np.arctan(0.5)))
    # the deck's and the vehicle's lateral velocity both reduce u_y
    speed, yaw = relative_wind(15.0, np.pi / 2, 0.0, lateral_velocity=5.0, deck_lateral_velocity=10.0)
    assert speed == pytest.approx(0.0, abs=1e-12)


def test_mean_wind_angle_for_compass_cases():
    north, east = np.pi / 2, 0.0  # headings, counter-clockwise from east
    assert mean_wind_angle(0.0, north) == pytest.approx(0.0)  # northbound, wind from the north: head wind
    assert mean_wind_angle(np.pi / 2, north) == pytest.approx(np.pi / 2)  # wind from the east: from the right
    assert abs(mean_wind_angle(3 * np.pi / 2, east)) == pytest.approx(np.pi)  # eastbound, west wind: tail wind


@settings(max_examples=60, deadline=None)
@given(
    direction=st.floats(0, 2 * np.pi),
    heading=st.floats(-np.pi, np.pi),
    wind_speed=st.floats(0, 40),
    speed=st.floats(0, 40),
    lateral=st.floats(-3, 3),
)
def test_relative_wind_equals_world_frame_vector_difference(direction, heading, wind_speed, speed, lateral):
    # independent route: air velocity minus vehicle velocity in the world frame (x east, y north)
    wind_world = -wind_speed * np.array([np.sin(direction), np.cos(direction)])
    forward = np.array([np.cos(heading), np.sin(heading)])
    left = np.array([-np.sin(heading), np.cos(heading)])
    relative_air = wind_world - (speed * forward + lateral * left)
    expected_speed = np.hypot(*relative_air)
    got_speed, got_yaw = relative_wind(wind_speed, mean_wind_angle(direction, heading), speed, lateral)
    assert got_speed == pytest.approx(expected_speed, abs=1e-9)
    if expected_speed > 1e-6:
        # β_w is the angle of (−u_x, u_y) = relative air velocity in (forward, left) components
        expected_yaw = np.arctan2(relative_air @ left, -(relative_air @ forward))
        assert np.cos(got_yaw - expected_yaw) == pytest.approx(1.0, abs=1e-9)


def test_one_minus_cosine_gust_peak_duration_and_zero_outside():
    time = np.linspace(0, 10, 10001)
    gust = one_minus_cosine_gust(time, start_time=2.0, duration=3.0, amplitude=6.0)
    assert gust.max() == pytest.approx(6.0)
    assert time[np.argmax(gust)] == pytest.approx(3.5, abs=1e-3)
    nonzero = time[gust > 1e-12]
    assert (nonzero.min(), nonzero.max()) == pytest.approx((2.0, 5.0), abs=2e-3)
    assert np.all(gust[(time < 2.0) | (time > 5.0)] == 0.0)


def test_chinese_hat_gust_peak_decay_and_duration():
    tau, start, amplitude = 2.0, 1.0, 3 * 3.3
    peak = start + 3 * tau
    time = np.array([start, peak - tau, peak, peak + tau, start + 6 * tau, 20.0])
    values = chinese_hat_gust(time, start, amplitude, tau)
    one_fold = amplitude * (np.exp(-1) - np.exp(-3)) / (1 - np.exp(-3))
    assert values == pytest.approx([0.0, one_fold, amplitude, one_fold, 0.0, 0.0], abs=1e-12)
    assert STORM.wind.hat_gust_amplitude == pytest.approx(3.0 * 0.137 * 24.1)


def test_gusts_reject_non_positive_time_scales():
    with pytest.raises(ValueError, match="duration"):
        one_minus_cosine_gust(0.0, 0.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="e_folding_time"):
        chinese_hat_gust(0.0, 0.0, 1.0, -1.0)


def test_wind_model_is_deterministic_and_masked_reset_touches_only_masked_vehicles():
    def run(seed):
        model = WindModel(STORM, 8, 0.005, seed)
        first = model.sample(np.zeros(8), np.full(8, 20.0), 20)
        return model, first

    (model_a, a), (_, b) = run(3), run(3)
    assert np.array_equal(a.relative_speed, b.relative_speed) and np.array_equal(a.yaw_angle, b.yaw_angle)
    state_before = model_a.turbulence._state.copy()
    mask = np.zeros(8, dtype=bool)
    mask[2] = True
    model_a.reset(mask)
    changed = np.any(model_a.turbulence._state != state_before, axis=(1, 2))
    assert np.array_equal(changed, mask)


def test_still_air_gives_the_vehicles_own_head_wind():
    model = WindModel(load_storm("none"), 4, 0.005, 0)
    sample = model.sample(np.linspace(0, 3, 4), np.full(4, 25.0), 20)
    assert np.allclose(sample.relative_speed, 25.0) and np.allclose(sample.yaw_angle, 0.0)


def run_vehicles(vehicles, steps=4):
    """WindModel over ``steps`` calls for the given vehicle ids (their seeds and inputs depend on the id only);
    vehicles 1 and 5 restart after call 1 with new seeds, vehicle 2 without one (continuing its own stream)."""
    vehicles = np.asarray(vehicles)
    model = WindModel(STORM, vehicles.size, 0.005, [int(10 + v) for v in vehicles])
    heading, speed = 0.3 * vehicles, 15.0 + 2.0 * vehicles
    samples = []
    for step in range(steps):
        if step == 2:
            reseeded = np.isin(vehicles, [1, 5])
            model.reset(reseeded, [int(100 + v) for v in vehicles[reseeded]])
            model.reset(vehicles == 2)
        sample = model.sample(heading, speed, 20, lateral_velocity=0.1 * vehicles[:, None])
        samples.append(np.stack([sample.wind_speed, sample.wind_angle, sample.vertical, sample.yaw_angle]))
    return np.stack(samples, axis=1)  # (4 quantities, steps, N, n_samples)


def test_each_vehicle_sees_the_same_wind_to_the_bit_whatever_the_batch():
    batch = run_vehicles(range(13))
    for vehicle in (0, 1, 2, 5, 12):
        assert np.array_equal(batch[:, :, vehicle], run_vehicles([vehicle])[:, :, 0]), vehicle
    eight = run_vehicles(range(8))
    assert np.array_equal(eight, batch[:, :, :8])
    assert np.array_equal(run_vehicles(range(13)), batch)  # same seeds, same wind


def test_compiled_turbulence_kernel_equals_the_numpy_reference():
    rng = np.random.default_rng(3)
    state = rng.standard_normal((7, 3, 6))
    decay, gain = rng.uniform(0.0, 1.0, (7, 3, 6)), rng.uniform(0.0, 2.0, (7, 3, 6))
    noise = rng.standard_normal((7, 25, 3, 6))
    expected_output, expected_state = advance_turbulence_numpy(state.copy(), decay, gain, noise)
    output = np.empty((7, 25, 3))
    _advance_turbulence(state, decay, gain, noise, output)
    assert np.array_equal(output, expected_output) and np.array_equal(state, expected_state)


def test_unseeded_reset_changes_only_the_masked_vehicles_realisation():
    model = WindModel(STORM, 3, 0.005, [1, 2, 3])
    model.sample(np.zeros(3), np.full(3, 20.0), 5)
    fresh = WindModel(STORM, 3, 0.005, [1, 2, 3])
    fresh.sample(np.zeros(3), np.full(3, 20.0), 5)
    model.reset(np.array([False, True, False]))
    a, b = model.sample(np.zeros(3), np.full(3, 20.0), 5), fresh.sample(np.zeros(3), np.full(3, 20.0), 5)
    assert np.array_equal(a.wind_speed[[0, 2]], b.wind_speed[[0, 2]])
    assert not np.any(a.wind_speed[1] == b.wind_speed[1])
    with pytest.raises(ValueError, match="seeds: got 2, accepted: one per True entry of mask \\(1\\)"):
        model.reset(np.array([False, True, False]), [4, 5])
