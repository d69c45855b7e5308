"""Streaming meters against the offline metrics on the whole signal, the spec's TV1/TV2, and masked resets."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinetosis.envs.comfort.meters import ComfortMeter, MSDVMeter, RunningRMSMeter
from kinetosis.envs.comfort.metrics import TOTAL_VALUE_PRESETS, msdv, rms, running_mean_square
from kinetosis.envs.comfort.weighting import weight


def chunks_of(signal, sizes):
    """Split ``signal`` along its last axis at the cumulative ``sizes`` (the rest is the last chunk)."""
    edges = np.cumsum(sizes)
    edges = edges[edges < signal.shape[-1]]
    return np.split(signal, edges, axis=-1)


def sine(rms_value, frequency_hz, duration_s, fs):
    t = np.arange(round(duration_s * fs)) / fs
    return math.sqrt(2.0) * rms_value * np.sin(2 * np.pi * frequency_hz * t)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.integers(1, 97), min_size=1, max_size=30), st.integers(0, 2**32 - 1))
def test_msdv_increments_sum_to_offline_msdv_for_any_chunking(sizes, seed):
    fs, shape = 20.0, (3, 2)
    raw = np.random.default_rng(seed).normal(size=(*shape, 600))
    meter = MSDVMeter(fs, shape)
    total = sum(meter.update(chunk) for chunk in chunks_of(raw, sizes))
    expected = msdv(weight(raw, fs, "Wf", method="iir"), fs) ** 2
    np.testing.assert_allclose(total, expected, rtol=1e-10, atol=0)
    np.testing.assert_allclose(meter.msdv_squared, expected, rtol=1e-10)
    np.testing.assert_allclose(meter.msdv, np.sqrt(expected), rtol=1e-10)


def test_tv2_msdv_meter_two_hours_of_0p2_hz():
    fs = 20.0
    meter = MSDVMeter(fs, (1,))
    signal = sine(1.0, 0.2, 7200.0, fs)[None, :]
    for chunk in np.split(signal, 1440, axis=-1):  # 5-s steps
        meter.update(chunk)
    assert meter.msdv[0] == pytest.approx(84.18, rel=5e-3)  # spec §3.5 TV2
    assert meter.msdv[0] / 3 == pytest.approx(28.1, abs=0.15)


def test_tv1_offline_with_fft_weighting():
    # Spec §3.5 TV1: Wk, 1 m/s² r.m.s. at 5 Hz, 60 s at 1 kHz, statistics after 10 s.
    fs = 1000.0
    weighted = weight(sine(1.0, 5.0, 60.0, fs), fs, "Wk", method="fft")[int(10 * fs):]
    assert rms(weighted) == pytest.approx(1.03883, rel=1e-4)


def test_masked_reset_restarts_only_the_selected_vehicles():
    fs, shape = 50.0, (4, 3)
    rng = np.random.default_rng(1)
    first, second = rng.normal(size=(*shape, 230)), rng.normal(size=(*shape, 170))
    mask = np.array([True, False, True, False])
    meter = MSDVMeter(fs, shape, weighting="Wf")
    meter.update(first)
    meter.reset(mask)
    meter.update(second)
    both = np.concatenate([first, second], axis=-1)
    continued = msdv(weight(both, fs, "Wf", method="iir"), fs) ** 2
    restarted = msdv(weight(second, fs, "Wf", method="iir"), fs) ** 2
    np.testing.assert_allclose(meter.msdv_squared[mask], restarted[mask], rtol=1e-10)
    np.testing.assert_allclose(meter.msdv_squared[~mask], continued[~mask], rtol=1e-10)
    meter.reset()
    assert np.all(meter.msdv_squared == 0)


@settings(max_examples=15, deadline=None)
@given(st.lists(st.integers(1, 300), min_size=1, max_size=12), st.integers(0, 2**32 - 1))
def test_running_rms_meter_matches_offline_exponential_running_rms(sizes, seed):
    fs, tau, shape = 200.0, 0.5, (2,)
    raw = np.random.default_rng(seed).normal(size=(*shape, 1500))
    meter = RunningRMSMeter(fs, shape, "Wk", tau=tau)
    weighted = weight(raw, fs, "Wk", method="iir")
    offline = running_mean_square(weighted, fs, tau=tau, method="exponential")
    end, dose = 0, 0.0
    for chunk in chunks_of(raw, sizes):
        step = meter.update(chunk)
        end += chunk.shape[-1]
        np.testing.assert_allclose(step.running_rms, np.sqrt(offline[:, end - 1]), rtol=1e-10)
        dose = dose + step.dose_increment
    np.testing.assert_allclose(dose, msdv(weighted, fs) ** 2, rtol=1e-10)
    np.testing.assert_allclose(meter.mtvv, np.sqrt(offline.max(axis=-1)), rtol=1e-10)


def test_running_rms_meter_settles_on_the_weighted_rms_of_a_sine():
    # |Wd(1 Hz)| = 1.011 (spec §2.2): the exponential mean square of a_w = 1.011·0.5 sin averages a_w².
    fs = 200.0
    meter = RunningRMSMeter(fs, (1,), "Wd", tau=1.0)
    values = [meter.update(chunk).running_rms[0] ** 2 for chunk in np.split(sine(0.5, 1.0, 40.0, fs)[None], 1000, -1)]
    assert np.mean(values[500:]) == pytest.approx((1.011 * 0.5) ** 2, rel=6e-3)
    meter.reset(np.array([True]))
    assert meter.running_rms[0] == 0 and meter.mtvv[0] == 0


def test_comfort_meter_equals_offline_total_value_and_masked_reset():
    fs, shape = 100.0, (3,)
    axes = ("seat_z", "seat_x", "backrest_x", "seat_roll", "floor_z")
    preset = TOTAL_VALUE_PRESETS["iso_comfort"]
    rng = np.random.default_rng(4)
    raw = rng.normal(size=(*shape, len(axes), 700))
    meter = ComfortMeter(fs, shape, "iso_comfort", axes=axes, tau=1.0)
    dose = 0.0
    for chunk in chunks_of(raw, [13, 200, 1, 86, 150]):
        step = meter.update(chunk)
        dose = dose + step.dose_increment
    offline_mean_square = np.zeros(shape)
    offline_dose = np.zeros(shape)
    for i, axis in enumerate(axes):  # reference: each axis on its own, offline
        a_w = weight(raw[:, i], fs, preset[axis].weighting, method="iir")
        k2 = preset[axis].k ** 2
        offline_mean_square += k2 * running_mean_square(a_w, fs, tau=1.0, method="exponential")[:, -1]
        offline_dose += k2 * msdv(a_w, fs) ** 2
    np.testing.assert_allclose(step.total_mean_square, offline_mean_square, rtol=1e-10)
    np.testing.assert_allclose(meter.total_mean_square, offline_mean_square, rtol=1e-10)
    np.testing.assert_allclose(dose, offline_dose, rtol=1e-10)

    mask = np.array([False, True, False])
    meter.reset(mask)
    assert np.all(meter.axis_mean_square[1] == 0) and np.all(meter.axis_mean_square[[0, 2]] > 0)
    fresh = ComfortMeter(fs, shape, "iso_comfort", axes=axes)
    after = rng.normal(size=(*shape, len(axes), 50))
    np.testing.assert_allclose(meter.update(after).total_mean_square[1], fresh.update(after).total_mean_square[1],
                               rtol=1e-12)


def test_comfort_meter_on_bus_study_sines_gives_the_closed_form_total():
    # seat_z Wk 5 Hz (1.039), seat_y Wd 1 Hz (1.011), seat_roll We 1 Hz (0.8798): spec §2.2 factors.
    fs, duration = 200.0, 40.0
    chunk = np.stack([sine(1.0, 5.0, duration, fs), sine(0.4, 1.0, duration, fs), sine(0.3, 1.0, duration, fs)])
    meter = ComfortMeter(fs, (1,), "bus_study", axes=("seat_z", "seat_y", "seat_roll"))
    steps = [meter.update(part) for part in np.split(chunk[None], 400, axis=-1)]  # 0.1-s steps
    expected = (1.039 * 1.0) ** 2 + (1.011 * 0.4) ** 2 + (0.63 * 0.8798 * 0.3) ** 2
    # the dose of the last 20 s (whole periods, start-up transient over) is a_v² · 20 s
    assert sum(step.dose_increment[0] for step in steps[200:]) / 20.0 == pytest.approx(expected, rel=6e-3)
    # the running value sampled every 0.1 s sits at one phase of the 10 Hz ripple: within ±1/√(1+(20π)²)
    assert np.mean([step.total_mean_square[0] for step in steps[200:]]) == pytest.approx(expected, rel=0.02)


def test_bad_arguments_are_rejected():
    with pytest.raises(ValueError, match="fs must be"):
        MSDVMeter(-1.0, (2,))
    with pytest.raises(ValueError, match="shape must be"):
        MSDVMeter(20.0, ())
    with pytest.raises(ValueError, match="unknown weighting 'Wz'"):
        RunningRMSMeter(200.0, (2,), "Wz")
    with pytest.raises(ValueError, match="tau must be"):
        RunningRMSMeter(200.0, (2,), "Wk", tau=0.0)
    with pytest.raises(ValueError, match="seat_w"):
        ComfortMeter(200.0, (2,), "iso_comfort", axes=("seat_w",))
    with pytest.raises(ValueError, match="unknown multiplying-factor preset"):
        ComfortMeter(200.0, (2,), "comfy")
    meter = MSDVMeter(20.0, (2, 3))
    with pytest.raises(ValueError, match=r"raw_chunk must have shape \(2, 3, 'n_samples'\)"):
        meter.update(np.zeros((3, 2, 10)))
    with pytest.raises(ValueError, match=r"mask must be a boolean array of shape \(2,\)"):
        meter.reset(np.array([1, 0]))
    comfort = ComfortMeter(200.0, (2,), "health")
    with pytest.raises(ValueError, match=r"raw_chunk must have shape \(2, 3, 'n_samples'\)"):
        comfort.update(np.zeros((2, 2, 10)))
