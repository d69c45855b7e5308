"""ISO 2631-1 metrics against closed forms, the spec's worked vectors (§3.5) and brute-force references."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from kinetosis.envs.comfort import metrics
from kinetosis.envs.comfort.metrics import (
    COMFORT_BANDS,
    TOTAL_VALUE_PRESETS,
    AxisFactor,
    basic_method_insufficient,
    comfort_band,
    comfort_index,
    crest_factor,
    evdv,
    msdv,
    mtvv,
    rms,
    running_mean_square,
    running_rms,
    total_value,
    vdv,
    vomiting_incidence,
)

# Magnitudes kept within 1e-6..1e3 (or exactly 0) so that a⁴ neither underflows nor overflows.
moderate_floats = st.one_of(st.just(0.0), st.floats(1e-6, 1e3), st.floats(-1e3, -1e-6))
finite_signals = arrays(np.float64, st.integers(8, 200), elements=moderate_floats)


def sine(rms_value, frequency_hz, duration_s, fs):
    t = np.arange(round(duration_s * fs)) / fs
    return math.sqrt(2.0) * rms_value * np.sin(2 * np.pi * frequency_hz * t)


# --- TV1 on an already Wk-weighted 5 Hz sine: a_w = |Wk(5 Hz)| · 1 m/s² = 1.03883 (spec §3.5) -----------------

TV1_A_W = 1.03883
TV1_FS = 1000.0


@pytest.fixture(scope="module")
def tv1_weighted_after_10_s():
    return sine(TV1_A_W, 5.0, 50.0, TV1_FS)


def test_tv1_rms_crest_factor_and_vdv(tv1_weighted_after_10_s):
    a = tv1_weighted_after_10_s
    assert rms(a) == pytest.approx(TV1_A_W, rel=1e-9)
    assert crest_factor(a) == pytest.approx(math.sqrt(2.0), rel=1e-6)
    assert vdv(a, TV1_FS) == pytest.approx(3.0571, abs=1e-4)  # a_w (1.5·50 s)^¼
    check = basic_method_insufficient(a, TV1_FS)
    assert check.vdv_ratio == pytest.approx(1.5**0.25, rel=1e-6)
    assert not check.insufficient


def test_tv1_mtvv_linear_and_exponential(tv1_weighted_after_10_s):
    a = tv1_weighted_after_10_s
    assert mtvv(a, TV1_FS, method="linear") == pytest.approx(1.0388, abs=1e-4)
    assert mtvv(a, TV1_FS, method="exponential") == pytest.approx(1.0471, abs=1e-4)


def test_exponential_ripple_matches_first_order_lag_closed_form():
    # a² = A²(1 − cos 2ωt); 1/(τs+1) passes cos 2ωt with gain r = 1/√(1+(2ωτ)²), so the steady running
    # mean square swings over A²(1 ± r) (spec §3.1).
    a_rms, frequency, tau, fs = 0.7, 2.0, 1.0, 4000.0
    y = running_mean_square(sine(a_rms, frequency, 30.0, fs), fs, tau=tau, method="exponential")
    steady = y[int(20 * fs):]
    r = 1.0 / math.sqrt(1.0 + (4 * math.pi * frequency * tau) ** 2)
    assert steady.max() == pytest.approx(a_rms**2 * (1 + r), rel=2e-3)
    assert steady.min() == pytest.approx(a_rms**2 * (1 - r), rel=2e-3)


def test_linear_running_rms_equals_brute_force_window():
    rng = np.random.default_rng(7)
    fs, tau = 50.0, 0.3
    a = rng.normal(size=(3, 400))
    window = round(tau * fs)
    padded = np.concatenate([np.zeros((3, window - 1)), a], axis=-1)
    brute = np.sqrt(np.mean(np.lib.stride_tricks.sliding_window_view(padded**2, window, axis=-1), axis=-1))
    np.testing.assert_allclose(running_rms(a, fs, tau=tau, method="linear"), brute, rtol=1e-10, atol=1e-12)


def test_exponential_running_mean_square_equals_explicit_recursion():
    rng = np.random.default_rng(3)
    fs, tau = 20.0, 0.8
    a = rng.normal(size=300)
    alpha = math.exp(-1.0 / (fs * tau))
    expected, y = np.empty_like(a), 0.0
    for n, value in enumerate(a):
        y = alpha * y + (1 - alpha) * value**2
        expected[n] = y
    np.testing.assert_allclose(running_mean_square(a, fs, tau=tau, method="exponential"), expected, rtol=1e-12)


def test_time_axis_argument_matches_last_axis():
    rng = np.random.default_rng(11)
    a = rng.normal(size=(4, 256, 3))
    last = np.moveaxis(a, 1, -1)
    np.testing.assert_allclose(rms(a, axis=1), rms(last))
    np.testing.assert_allclose(vdv(a, 100.0, axis=1), vdv(last, 100.0))
    np.testing.assert_allclose(msdv(a, 100.0, axis=1), msdv(last, 100.0))
    np.testing.assert_allclose(mtvv(a, 100.0, axis=1), mtvv(last, 100.0))
    assert running_rms(a, 100.0, axis=1).shape == a.shape


def test_evdv_is_vdv_of_a_sine_within_the_bs6841_factor():
    # For a sine, VDV = 1.5^¼ a_w T^¼ = 1.107 a_w T^¼; eVDV uses 1.4 a_w T^¼.
    assert evdv(2.0, 16.0) == pytest.approx(1.4 * 2.0 * 2.0)
    np.testing.assert_allclose(evdv(np.array([0.0, 1.0]), 81.0), [0.0, 4.2])


def test_crest_factor_flags_a_shock_record():
    a = np.zeros(10_000)
    a[5000] = 1.0  # one shock: crest factor √10000 = 100
    check = basic_method_insufficient(a, 100.0)
    assert check.crest_factor == pytest.approx(100.0)
    assert check.crest_factor_exceeded and check.insufficient
    assert crest_factor(np.where(np.arange(100) % 2, 1.0, -1.0)) == pytest.approx(1.0)  # square wave


def test_all_zero_signal_gives_nan_ratios_and_no_flags():
    check = basic_method_insufficient(np.zeros((2, 50)), 10.0)
    assert np.all(np.isnan(check.crest_factor)) and not np.any(check.insufficient)


# --- MSDV (Annex D): TV2 and TV3 with the spec's |Wf| factors applied to a sine ------------------------------


def test_tv2_msdv_two_hours_at_0p2_hz():
    weighted = sine(0.99201, 0.2, 7200.0, 20.0)  # |Wf(0.2 Hz)| = 0.99201 (spec §3.5)
    value = msdv(weighted, 20.0)
    assert value == pytest.approx(84.18, rel=5e-3)
    assert vomiting_incidence(value) == pytest.approx(28.1, abs=0.05)


@pytest.mark.parametrize(
    ("frequency", "wf_factor", "expected_msdv", "expected_percent"),
    [(0.1, 0.6951, 29.49, 9.83), (0.16, 1.006, 42.68, 14.23), (0.315, 0.6191, 26.26, 8.75),
     (0.5, 0.2239, 9.50, 3.17), (1.0, 0.02352, 1.00, 0.33)],
)
def test_tv3_thirty_minutes(frequency, wf_factor, expected_msdv, expected_percent):
    value = msdv(sine(wf_factor, frequency, 1800.0, 20.0), 20.0)
    assert value == pytest.approx(expected_msdv, rel=2e-3, abs=6e-3)
    assert vomiting_incidence(value) == pytest.approx(expected_percent, abs=6e-3)


def test_msdv_of_constant_is_a_root_t():
    assert msdv(np.full(500, 0.3), 50.0) == pytest.approx(0.3 * math.sqrt(10.0))


@given(finite_signals, st.integers(1, 6))
def test_msdv_grows_as_root_duration_for_stationary_input(period, repeats):
    np.testing.assert_allclose(msdv(np.tile(period, repeats), 20.0), math.sqrt(repeats) * msdv(period, 20.0),
                               rtol=1e-12, atol=1e-300)


@given(finite_signals, moderate_floats)
def test_rms_and_vdv_are_absolutely_homogeneous(signal, scale):
    np.testing.assert_allclose(rms(scale * signal), abs(scale) * rms(signal), rtol=1e-12, atol=1e-300)
    np.testing.assert_allclose(vdv(scale * signal, 5.0), abs(scale) * vdv(signal, 5.0), rtol=1e-12, atol=1e-300)


@given(finite_signals, st.integers(-500, 500))
def test_rms_is_invariant_to_circular_shift(signal, shift):
    np.testing.assert_allclose(rms(np.roll(signal, shift)), rms(signal), rtol=1e-12, atol=1e-300)


@settings(max_examples=50)
@given(finite_signals, st.sampled_from(["linear", "exponential"]))
def test_mtvv_bounds(signal, method):
    # Linear window of the whole record (τ = T): the last value is the r.m.s.; any running value <= max|a|.
    fs = 10.0
    duration = signal.size / fs
    value = mtvv(signal, fs, tau=duration, method=method)
    assert value <= np.max(np.abs(signal)) * (1 + 1e-12)
    if method == "linear":
        assert value >= rms(signal) * (1 - 1e-12)


# --- total value (§3.2) and Annex C bands (§3.3) ---------------------------------------------------------------


def test_tv4_comfort_and_health_total_values():
    seat = {"seat_x": 0.3, "seat_y": 0.4, "seat_z": 0.5}
    assert total_value({**seat, "seat_roll": 0.2}, "iso_comfort", allow_missing=True) == pytest.approx(
        0.7182, abs=1e-4
    )
    assert total_value(seat, "health") == pytest.approx(0.8602, abs=1e-4)


def test_total_value_is_root_sum_of_square_of_point_values_and_batches():
    rng = np.random.default_rng(5)
    preset = TOTAL_VALUE_PRESETS["bus_study"]
    values = {name: rng.uniform(0, 2, size=4) for name in preset}
    per_point = [
        total_value({n: v for n, v in values.items() if n.startswith(location)}, "bus_study", allow_missing=True)
        for location in ("seat", "backrest", "floor")
    ]
    np.testing.assert_allclose(total_value(values, "bus_study"), np.sqrt(sum(p**2 for p in per_point)))


def test_bus_study_preset_matches_report_table():
    preset = TOTAL_VALUE_PRESETS["bus_study"]
    assert dict(preset) == {
        "floor_z": AxisFactor("Wk", 0.40), "floor_y": AxisFactor("Wk", 0.25),
        "backrest_z": AxisFactor("Wd", 0.40), "backrest_y": AxisFactor("Wd", 0.50),
        "seat_z": AxisFactor("Wk", 1.0), "seat_y": AxisFactor("Wd", 1.0),
        "seat_roll": AxisFactor("We", 0.63), "seat_pitch": AxisFactor("We", 0.40),
    }


def test_total_value_errors_name_the_axis_or_preset():
    with pytest.raises(ValueError, match="unknown multiplying-factor preset 'comfy'"):
        total_value({"seat_z": 1.0}, "comfy")
    with pytest.raises(ValueError, match="seat_w"):
        total_value({"seat_w": 1.0}, "health")
    with pytest.raises(ValueError, match=r"\['seat_x', 'seat_y'\].*missing"):
        total_value({"seat_z": 1.0}, "health")
    with pytest.raises(ValueError, match="seat_z"):
        total_value({"seat_z": -1.0}, "health", allow_missing=True)


@pytest.mark.parametrize(
    ("a_v", "labels", "index"),
    [(0.1, ("not uncomfortable",), 0), (0.315, ("a little uncomfortable",), 1),
     (0.55, ("a little uncomfortable", "fairly uncomfortable"), 2), (0.9, ("fairly uncomfortable", "uncomfortable"), 3),
     (1.3, ("uncomfortable", "very uncomfortable"), 4), (2.2, ("very uncomfortable", "extremely uncomfortable"), 5),
     (9.0, ("extremely uncomfortable",), 5)],
)
def test_comfort_band_annex_c(a_v, labels, index):
    reactions = comfort_band(a_v)
    assert reactions.labels == labels and reactions.index == index


@given(st.floats(0, 10), st.floats(0, 10))
def test_comfort_index_is_monotone_and_names_the_most_severe_band(a, b):
    low, high = sorted((a, b))
    assert comfort_index(low) <= comfort_index(high)
    reactions = comfort_band(high)
    assert 1 <= len(reactions.labels) <= 2
    assert reactions.labels[-1] == COMFORT_BANDS[reactions.index][0]


# --- bad input ---------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("bad_fs", [0.0, -5.0, math.nan, math.inf])
def test_bad_sampling_rate_is_rejected(bad_fs):
    with pytest.raises(ValueError, match="fs must be"):
        vdv(np.ones(10), bad_fs)


def test_bad_signals_and_options_are_rejected():
    with pytest.raises(ValueError, match="empty"):
        rms(np.zeros((3, 0)))
    with pytest.raises(ValueError, match="scalar"):
        msdv(1.0, 10.0)
    with pytest.raises(ValueError, match="NaN"):
        rms([1.0, math.nan])
    with pytest.raises(ValueError, match="method must be one of"):
        mtvv(np.ones(10), 10.0, method="peak")
    with pytest.raises(ValueError, match="tau must be"):
        running_rms(np.ones(10), 10.0, tau=-1.0)
    with pytest.raises(ValueError, match="rounds to 0 samples"):
        running_rms(np.ones(10), 10.0, tau=0.01)
    with pytest.raises(ValueError, match="msdv_value"):
        vomiting_incidence(-1.0)
    with pytest.raises(ValueError, match="use comfort_index"):
        comfort_band(np.array([0.1, 0.2]))
    with pytest.raises(ValueError, match="axis 2 is out of range"):
        rms(np.ones((2, 3)), axis=2)
    assert metrics.RUNNING_RMS_METHODS == ("linear", "exponential")
