"""6-DOF SVC model: the authors' test vector, the translation-only closed form, rotation, batching, presets."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinetosis.envs.config import ConfigError, load_yaml
from kinetosis.envs.sickness.svc import (
    HEAD_GRAVITY,
    SVCMeter,
    SVCParameters,
    advance_numpy,
    load_svc_parameters,
    rest_state,
)
from scipy import signal

G0 = 9.81
IN1 = load_svc_parameters("svc_in1")


def sine_along(axis: int, amplitude: float, frequency: float, n_samples: int, dt: float) -> np.ndarray:
    """Specific force (n_samples, 3): rest GIF plus a sine of ``amplitude`` m/s² on ``axis``, t_k = k dt."""
    t = np.arange(n_samples) * dt
    f = np.zeros((n_samples, 3))
    f[:, 2] = G0
    f[:, axis] += amplitude * np.sin(2 * np.pi * frequency * t)
    return f


def closed_form_conflict_gain(params: SVCParameters, s: np.ndarray) -> np.ndarray:
    """Spec §4.1.c: c(s)/a(s) = (1 − K_a) s / [(1 + K_ac) τ s² + s + K_vc] for translation only."""
    return (1 - params.k_a) * s / ((1 + params.k_ac) * params.tau * s**2 + s + params.k_vc)


def test_presets_hold_the_spec_table_values():
    wada = load_svc_parameters("svc_wada2018")
    spec_in1 = dict(k_a=0.1, k_omega=0.1, k_omega_c=10, k_vc=5, k_ac=0.5, tau_d=7, tau_a=190, tau=2, b=0.5,
                    tau_i=720, p=85)
    spec_wada = dict(spec_in1, k_omega=0.8, k_omega_c=5, k_ac=1, tau=5)
    assert {k: getattr(IN1, k) for k in spec_in1} == spec_in1
    assert {k: getattr(wada, k) for k in spec_wada} == spec_wada


def test_misspelled_parameter_is_an_error_naming_the_field(tmp_path):
    bad = tmp_path / "bad.yaml"
    text = "".join(f"{k}: {v}\n" for k, v in IN1.model_dump().items() if k != "tau").replace("k_ac:", "kac:")
    bad.write_text(text + "tau: 2.0\n")
    with pytest.raises(ConfigError, match=r"bad\.yaml: kac"):
        load_yaml(bad, SVCParameters)


def test_authors_vertical_test_vector_600_s():
    # Spec §4.1.d: f_z = 9.81 + 9.81 √2 0.234 sin(2π 0.2 t), Euler 0.01 s -> MSI 14.333690 %. The reference
    # (test6dofSVC_IN1_public.m) samples t = 0:Dt:T inclusive, so T = 600 s is 60 001 samples.
    dt, n_samples = 0.01, 60001
    f = sine_along(2, G0 * np.sqrt(2) * 0.234, 0.2, n_samples, dt)[None]
    meter = SVCMeter(IN1, 1, dt)
    result = meter.update(np.zeros_like(f), f)
    assert result.msi[0] == pytest.approx(14.333690, rel=1e-4)
    assert result.conflict.shape == (1, n_samples, 3)


def test_rest_state_is_the_reference_warm_up_fixed_point():
    # The reference runs 30 min of resting input from the tentative state before resetting g and MSI.
    meter = SVCMeter(IN1, 1, 0.01)
    rest = np.tile([0.0, 0.0, G0], (1, 180000, 1))
    meter.update(np.zeros_like(rest), rest)
    np.testing.assert_allclose(meter.state[0], rest_state(IN1), rtol=0, atol=1e-9)


def test_long_runs_match_spec_table_at_euler_001():
    # Spec §4.1.d, Euler 0.01 s: vertical (10/20/30/60 min) 14.33, 35.16, 50.56, 68.14 %; lateral 4 m/s² at
    # 0.2 Hz (30/60 min) 52.41, 70.62 %; fore-aft 2 m/s² (30/60 min) 44.69, 60.25 %. Streamed in 60-s chunks.
    dt, chunk = 0.01, 6000
    amplitudes = {2: G0 * np.sqrt(2) * 0.234, 1: 4.0, 0: 2.0}
    meter = SVCMeter(IN1, 3, dt)
    msi_at_minute = {}
    for minute in range(60):
        k0 = minute * chunk
        t = (k0 + np.arange(chunk)) * dt
        f = np.zeros((3, chunk, 3))
        f[:, :, 2] = G0
        for member, axis in enumerate((2, 1, 0)):
            f[member, :, axis] += amplitudes[axis] * np.sin(2 * np.pi * 0.2 * t)
        msi_at_minute[minute + 1] = meter.update(np.zeros_like(f), f).msi
    expected = {10: (14.33, None, None), 20: (35.16, None, None), 30: (50.56, 52.41, 44.69),
                60: (68.14, 70.62, 60.25)}
    for minute, values in expected.items():
        for member, value in enumerate(values):
            if value is not None:
                assert msi_at_minute[minute][member] == pytest.approx(value, abs=0.006), (minute, member)


@pytest.mark.parametrize(
    "preset, frequencies, duration, continuous_rtol, printed",
    [
        ("svc_in1", (0.1, 0.3, 0.5), 150.0, 0.01, (0.146, 0.284, 0.114)),
        # Wada 2018: resonance ω₀ = √(K_vc/((1 + K_ac) τ)) = 0.1125 Hz where |c/a| = 1 − K_a = 0.9 (spec §4.1.c);
        # ζ = 0.071 is small, so Euler at 5 ms lifts the peak ~2.5 % and the transient needs ~300 s to die out.
        ("svc_wada2018", (0.05, 0.11254, 0.3), 330.0, 0.03, (None, 0.9, None)),
    ],
)
def test_translation_conflict_amplitude_matches_closed_form(preset, frequencies, duration, continuous_rtol, printed):
    # Spec §4.1.c: per-axis |c/a| of the translation-only closed form; one frequency on each of x, y, z.
    # Forward Euler maps s to (z − 1)/Δt exactly, so the discrete amplitude is |H((e^{jωΔt} − 1)/Δt)|
    # (tolerance 1e-5, fit residue only); the continuous |H(jω)| holds within the stated Euler error.
    params = load_svc_parameters(preset)
    dt, window = 0.005, 60.0
    frequencies = np.array(frequencies)
    n_samples = int(duration / dt)
    f = np.stack([sine_along(axis, 1.0, fr, n_samples, dt) for axis, fr in enumerate(frequencies)])
    conflict = SVCMeter(params, 3, dt).update(np.zeros_like(f), f).conflict
    t_after = (np.arange(n_samples) + 1) * dt
    tail = t_after > duration - window
    amplitudes = []
    for member, frequency in enumerate(frequencies):
        phase = 2 * np.pi * frequency * (t_after[tail] - dt)
        basis = np.column_stack([np.sin(phase), np.cos(phase)])
        coefficients, *_ = np.linalg.lstsq(basis, conflict[member, tail, member], rcond=None)
        amplitudes.append(np.hypot(*coefficients))
        others = np.delete(conflict[member], member, axis=1)
        assert np.abs(others).max() < 1e-12
    omega = 2 * np.pi * frequencies
    discrete = np.abs(closed_form_conflict_gain(params, (np.exp(1j * omega * dt) - 1) / dt))
    continuous = np.abs(closed_form_conflict_gain(params, 1j * omega))
    np.testing.assert_allclose(amplitudes, discrete, rtol=1e-5)
    np.testing.assert_allclose(amplitudes, continuous, rtol=continuous_rtol)
    for value, expected in zip(continuous, printed, strict=True):  # the spec's printed values
        if expected is not None:
            assert value == pytest.approx(expected, abs=6e-4)


def test_msi_matches_lsim_of_closed_form_within_euler_error():
    # Independent route: lsim of c(s)/a(s), Hill function, lsim of P/(τ_I s + 1)². At 0.3 Hz, Δt = 5 ms the
    # Euler conflict error is ~0.1 %, so MSI (∝ c² for small c) agrees within 0.5 %.
    dt, n_samples, amplitude = 0.005, 60000, 3.0
    f = sine_along(1, amplitude, 0.3, n_samples, dt)
    msi = SVCMeter(IN1, 1, dt).update(np.zeros((1, n_samples, 3)), f[None]).msi[0]
    t = np.arange(n_samples) * dt
    conflict_tf = signal.TransferFunction([(1 - IN1.k_a), 0.0], [(1 + IN1.k_ac) * IN1.tau, 1.0, IN1.k_vc])
    _, c, _ = signal.lsim(conflict_tf, f[:, 1], t)
    ratio = (c / IN1.b) ** 2
    accumulation = signal.TransferFunction([IN1.p], [IN1.tau_i**2, 2 * IN1.tau_i, 1.0])
    _, msi_closed, _ = signal.lsim(accumulation, ratio / (1 + ratio), t)
    assert msi == pytest.approx(msi_closed[-1], rel=5e-3)


@settings(max_examples=15, deadline=None)
@given(
    scale=st.floats(0.1, 10.0),
    frequency=st.floats(0.05, 1.0),
    axis=st.integers(0, 2),
)
def test_translation_conflict_is_linear_in_the_input(scale, frequency, axis):
    # Spec §4.1.c: with ω ≡ 0 the model is exactly linear per axis.
    dt, n_samples = 0.01, 500
    f = np.stack([sine_along(axis, 1.0, frequency, n_samples, dt), sine_along(axis, scale, frequency, n_samples, dt)])
    conflict = SVCMeter(IN1, 2, dt).update(np.zeros_like(f), f).conflict
    np.testing.assert_allclose(conflict[1], scale * conflict[0], rtol=1e-8, atol=1e-12)


def test_head_gravity_follows_exact_discrete_rotation_under_constant_roll_rate():
    # ġ = −ω × g with Euler and renormalisation turns g by atan(p Δt) per step: after n steps the angle is
    # n atan(p Δt), g = |g| (0, sin, cos) for ω = (p, 0, 0).
    dt, n_samples, roll_rate = 0.01, 300, 0.4
    omega = np.tile([roll_rate, 0.0, 0.0], (1, n_samples, 1))
    f = np.tile([0.0, 0.0, G0], (1, n_samples, 1))
    meter = SVCMeter(IN1, 1, dt)
    meter.update(omega, f)
    angle = n_samples * np.arctan(roll_rate * dt)
    np.testing.assert_allclose(meter.state[0, HEAD_GRAVITY], [0.0, G0 * np.sin(angle), G0 * np.cos(angle)],
                               rtol=0, atol=1e-10)


def random_motion(rng: np.random.Generator, batch: tuple, n_samples: int):
    omega = 0.3 * rng.standard_normal((*batch, n_samples, 3))
    f = np.array([0.0, 0.0, G0]) + 2.0 * rng.standard_normal((*batch, n_samples, 3))
    return omega, f


def test_numba_kernel_equals_numpy_path_with_rotation():
    rng = np.random.default_rng(7)
    omega, f = random_motion(rng, (4,), 400)
    compiled, reference = SVCMeter(IN1, 4, 0.005), SVCMeter(IN1, 4, 0.005, use_compiled=False)
    for chunk in (slice(0, 150), slice(150, 400)):
        a = compiled.update(omega[:, chunk], f[:, chunk])
        b = reference.update(omega[:, chunk], f[:, chunk])
        np.testing.assert_allclose(a.conflict, b.conflict, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(compiled.state, reference.state, rtol=1e-12, atol=1e-14)
    state = np.tile(rest_state(IN1), (4, 1))
    advance_numpy(state, omega, f, 0.005, IN1.as_tuple())
    np.testing.assert_allclose(state, compiled.state, rtol=1e-12, atol=1e-14)


def test_batch_members_are_independent_and_shape_is_kept():
    rng = np.random.default_rng(3)
    omega, f = random_motion(rng, (2, 3), 200)
    together = SVCMeter(IN1, (2, 3), 0.01).update(omega, f)
    assert together.msi.shape == (2, 3) and together.conflict.shape == (2, 3, 200, 3)
    alone = SVCMeter(IN1, 1, 0.01).update(omega[1, 2][None], f[1, 2][None])
    np.testing.assert_array_equal(together.conflict[1, 2], alone.conflict[0])
    assert together.msi[1, 2] == alone.msi[0]


def test_chunking_does_not_change_the_result():
    rng = np.random.default_rng(5)
    omega, f = random_motion(rng, (2,), 100)
    whole = SVCMeter(IN1, 2, 0.01)
    whole.update(omega, f)
    pieces = SVCMeter(IN1, 2, 0.01)
    for start in range(0, 100, 20):
        pieces.update(omega[:, start:start + 20], f[:, start:start + 20])
    np.testing.assert_array_equal(whole.state, pieces.state)


def test_reset_mask_restores_only_the_chosen_members():
    rng = np.random.default_rng(11)
    omega, f = random_motion(rng, (3,), 100)
    meter = SVCMeter(IN1, 3, 0.01)
    meter.update(omega, f)
    before = meter.state.copy()
    meter.reset(np.array([True, False, True]))
    np.testing.assert_array_equal(meter.state[[0, 2]], np.tile(rest_state(IN1), (2, 1)))
    np.testing.assert_array_equal(meter.state[1], before[1])
    meter.reset()
    assert np.all(meter.msi == 0.0)


def test_bad_arguments_name_what_is_wrong():
    with pytest.raises(ValueError, match="dt must be in"):
        SVCMeter(IN1, 2, 0.0)
    meter = SVCMeter(IN1, (2, 3), 0.01)
    with pytest.raises(ValueError, match=r"omega must have shape \(2, 3, 'n_samples', 3\)"):
        meter.update(np.zeros((3, 2, 5, 3)), np.zeros((2, 3, 5, 3)))
    with pytest.raises(ValueError, match="mask must be a bool array of shape"):
        meter.reset(np.ones((2, 3)))
