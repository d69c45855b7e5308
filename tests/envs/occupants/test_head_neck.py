"""Head–neck model: transmissibility against the target curve (frequency response and a random-input run),
rest in, rest out, batching and reset, and the seat_fixed / head_neck switch."""

import numpy as np
import pytest
import scipy.signal
from kinetosis.envs.occupants.head_neck import (
    FIT_BAND_HZ,
    HeadNeckFilter,
    _fit_residuals,
    fit_parameters,
    head_motion,
    load_head_neck,
    vertical_transmissibility,
)
from kinetosis.envs.occupants.points import OccupantMotion

G = 9.81
CONFIG = load_head_neck()
PARAMETERS = CONFIG.parameters
TARGET_F = np.asarray(CONFIG.target.frequencies_hz)
TARGET_T = np.asarray(CONFIG.target.transmissibility)
POINT_TOLERANCE = 0.05  # relative, at the target points
BAND_TOLERANCE = 0.10  # relative, against the log-log interpolated curve anywhere in 0.5-20 Hz


def target_curve(frequencies):
    return np.exp(np.interp(np.log(frequencies), np.log(TARGET_F), np.log(TARGET_T)))


def second_order_transmissibility(frequencies):
    """|A_z / f_z| by solving the second-order equations per frequency (independent of ``state_space``).

    (−ω² M + jω C + K) q = −m Bᵀ e_z,  A = e_z − ω² B q  (head CoG acceleration per unit seat acceleration).
    """
    p = PARAMETERS
    lever = np.array([[1.0, 0.0, p.cog_height], [0.0, 1.0, -p.cog_forward]])
    mass = p.head_mass * lever.T @ lever + np.diag([0.0, 0.0, p.head_inertia])
    stiffness = np.diag([p.fore_aft_stiffness, p.vertical_stiffness, p.pitch_stiffness])
    damping = np.diag([p.fore_aft_damping, p.vertical_damping, p.pitch_damping])
    result = []
    for w in 2 * np.pi * np.asarray(frequencies):
        q = np.linalg.solve(-w**2 * mass + 1j * w * damping + stiffness, -p.head_mass * lever.T @ [0.0, 1.0])
        result.append(abs(1.0 - w**2 * (lever @ q)[1]))
    return np.array(result)


def seat_motion(force, omega=None, alpha=None):
    omega = np.zeros_like(force) if omega is None else omega
    alpha = np.zeros_like(force) if alpha is None else alpha
    return OccupantMotion(specific_force=force, angular_velocity=omega, angular_acceleration=alpha, gravity=G)


def test_frequency_response_matches_the_target_curve():
    np.testing.assert_allclose(second_order_transmissibility(TARGET_F), TARGET_T, rtol=POINT_TOLERANCE)
    band = np.geomspace(*FIT_BAND_HZ, 60)
    np.testing.assert_allclose(second_order_transmissibility(band), target_curve(band), rtol=BAND_TOLERANCE)
    np.testing.assert_allclose(np.abs(vertical_transmissibility(PARAMETERS, band)), second_order_transmissibility(band),
                               rtol=1e-10)


def test_random_input_run_gives_the_target_transmissibility():
    fs, n = 200.0, 40_000
    rng = np.random.default_rng(5982)
    vertical = rng.normal(scale=1.0, size=(2, n))  # two vehicles, one occupant, white vertical force
    force = np.zeros((2, n, 1, 3))
    force[..., 2] = G + vertical[..., None]
    head = HeadNeckFilter(PARAMETERS, fs, (2, 1))
    chunks = [head_motion(seat_motion(force[:, start:start + 40]), "head_neck", head).specific_force
              for start in range(0, n, 40)]
    head_z = np.concatenate(chunks, axis=1)[:, :, 0, 2] - G
    frequencies, cross = scipy.signal.csd(vertical, head_z, fs=fs, nperseg=1024, axis=-1)
    _, auto = scipy.signal.welch(vertical, fs=fs, nperseg=1024, axis=-1)
    estimate = np.abs(cross / auto).mean(axis=0)  # H1 estimator, averaged over the two vehicles
    inside = (frequencies >= FIT_BAND_HZ[0]) & (frequencies <= FIT_BAND_HZ[1])
    np.testing.assert_allclose(estimate[inside], target_curve(frequencies[inside]), rtol=BAND_TOLERANCE)


def test_zero_input_gives_zero_output():
    head = HeadNeckFilter(PARAMETERS, 100.0, (3, 2))
    force = np.zeros((3, 50, 2, 3))
    force[..., 2] = G
    out = head.step(seat_motion(force))
    np.testing.assert_array_equal(out.motion.specific_force, force)
    np.testing.assert_array_equal(out.motion.angular_velocity, 0.0)
    np.testing.assert_array_equal(out.camera_offset, 0.0)
    np.testing.assert_array_equal(head.state, 0.0)


@pytest.mark.parametrize("frequency", [5.0, 16.0])
def test_switching_to_head_neck_changes_vertical_rms_as_the_curve_says(frequency):
    fs = 400.0
    t = np.arange(round(20 * fs)) / fs
    force = np.zeros((1, t.size, 1, 3))
    force[0, :, 0, 2] = G + np.sin(2 * np.pi * frequency * t)
    seat = seat_motion(force)
    assert head_motion(seat, "seat_fixed") is seat
    head = head_motion(seat, "head_neck", HeadNeckFilter(PARAMETERS, fs, (1, 1)))
    late = t >= 10.0
    ratio = np.std(head.specific_force[0, late, 0, 2]) / np.std(force[0, late, 0, 2])
    expected = target_curve([frequency])[0]  # 1.47 (amplified) at 5 Hz, 0.42 (attenuated) at 16 Hz
    assert ratio == pytest.approx(expected, rel=POINT_TOLERANCE)


def test_batched_chunks_equal_single_samples_and_masked_reset_restarts_from_rest():
    rng = np.random.default_rng(1)
    force = rng.normal(size=(3, 30, 2, 3)) + [0.0, 0.0, G]
    omega, alpha = rng.normal(scale=0.1, size=(2, 3, 30, 2, 3))
    whole = HeadNeckFilter(PARAMETERS, 100.0, (3, 2), gaze="head_fixed")
    chunk = whole.step(seat_motion(force, omega, alpha))
    by_sample = HeadNeckFilter(PARAMETERS, 100.0, (3, 2), gaze="head_fixed")
    singles = [by_sample.step(seat_motion(force[:, k], omega[:, k], alpha[:, k])) for k in range(30)]
    np.testing.assert_allclose(chunk.motion.specific_force,
                               np.stack([s.motion.specific_force for s in singles], axis=1), rtol=0, atol=1e-12)
    np.testing.assert_allclose(chunk.camera_offset, np.stack([s.camera_offset for s in singles], axis=1),
                               rtol=0, atol=1e-15)
    # head_fixed gaze: camera pitch offset is the head pitch; task_target holds it at zero
    assert np.abs(chunk.camera_offset[..., 2]).max() > 0.0
    lone = HeadNeckFilter(PARAMETERS, 100.0, (1, 2), gaze="head_fixed")
    lone_out = lone.step(seat_motion(force[1:2], omega[1:2], alpha[1:2]))
    np.testing.assert_allclose(chunk.motion.specific_force[1:2], lone_out.motion.specific_force, atol=1e-12)

    kept = whole.state[0].copy()
    whole.reset(np.array([False, True, True]))
    np.testing.assert_array_equal(whole.state[1:], 0.0)
    np.testing.assert_array_equal(whole.state[0], kept)
    restarted = whole.step(seat_motion(force, omega, alpha))
    fresh = HeadNeckFilter(PARAMETERS, 100.0, (3, 2), gaze="head_fixed").step(seat_motion(force, omega, alpha))
    np.testing.assert_array_equal(restarted.motion.specific_force[1:], fresh.motion.specific_force[1:])


def test_stored_parameters_are_the_fit_optimum():
    refit = fit_parameters(CONFIG)
    inside = (TARGET_F >= FIT_BAND_HZ[0]) & (TARGET_F <= FIT_BAND_HZ[1])
    target = CONFIG.target.model_copy(update={"frequencies_hz": tuple(TARGET_F[inside]),
                                              "transmissibility": tuple(TARGET_T[inside])})

    def cost(parameters):
        values = np.log([getattr(parameters, name) for name in
                         ("vertical_stiffness", "vertical_damping", "pitch_stiffness", "pitch_damping",
                          "cog_forward")])
        return float(np.sum(_fit_residuals(values, PARAMETERS, target) ** 2))

    assert cost(PARAMETERS) <= cost(refit) * (1 + 1e-4) + 1e-12


def test_bad_arguments_are_named():
    head = HeadNeckFilter(PARAMETERS, 100.0, (2, 1))
    with pytest.raises(ValueError, match="source must be one of"):
        head_motion(seat_motion(np.zeros((2, 1, 3))), "neck", head)
    with pytest.raises(ValueError, match="model_state"):
        head_motion(seat_motion(np.zeros((2, 1, 3))), "head_neck")
    with pytest.raises(ValueError, match="mask: shape"):
        head.reset(np.ones(3, dtype=bool))
    with pytest.raises(ValueError, match="seat motion: shapes"):
        head.step(seat_motion(np.zeros((3, 1, 3))))
    with pytest.raises(ValueError, match="gaze must be"):
        HeadNeckFilter(PARAMETERS, 100.0, (1, 1), gaze="wander")
