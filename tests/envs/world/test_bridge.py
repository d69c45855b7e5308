"""Floating-bridge deck motion: modal spectra, simulated RMS, period and damping, mode shapes, seeding."""

import numpy as np
import pytest
import scipy.integrate
from kinetosis.envs.world.bridge import (
    BridgeConfig,
    DeckMotionGenerator,
    ModeFamily,
    _advance_realisation,
    _synthesise_vehicle,
    advance_modes_numpy,
    deck_motion_spectra,
    load_bridge,
    modal_spectra,
    mode_set,
    synthesise_numpy,
)
from kinetosis.envs.world.storms import DeckMotionRms, load_storm

BRIDGE = load_bridge("bjornafjorden")
STORM = load_storm("1_year")
LENGTH = 5000.0


def single_mode_case():
    """One mode per family (j = 1), so the motion at mid-span is the modal coordinate itself."""
    family = {
        "lateral": ModeFamily(mode_numbers=[1], periods=[40.0], damping_ratios=[0.02]),
        "vertical": ModeFamily(mode_numbers=[1], periods=[5.0], damping_ratios=[0.02]),
        "roll": ModeFamily(mode_numbers=[1], periods=[7.0], damping_ratios=[0.03]),
    }
    bridge = BridgeConfig(
        name="test", description="one mode per family", length=LENGTH, plan_radius=5000.0, deck_height=14.5,
        load_corner_ratio=2.0, **family,
    )
    storm = STORM.model_copy(update={"deck_motion": DeckMotionRms(lateral=[0.5], vertical=[0.1], roll_deg=[0.3])})
    return bridge, storm


def test_modal_spectra_integrate_to_the_target_variance():
    modes = mode_set(BRIDGE, STORM)
    ratio = np.linspace(0.0, 50.0, 200001)  # f / f_n; 160 points across each half-power band
    for index in range(modes.number.size):
        frequency = ratio * modes.angular_frequency[index] / (2 * np.pi)
        total = scipy.integrate.trapezoid(modal_spectra(modes, frequency)[index], frequency)
        assert total == pytest.approx(modes.rms[index] ** 2, rel=2e-3)


def test_modal_spectrum_peaks_at_the_mode_with_half_power_bandwidth_two_zeta_f():
    modes = mode_set(BRIDGE, STORM)
    for index in range(modes.number.size):
        f_n = modes.angular_frequency[index] / (2 * np.pi)
        frequency = np.linspace(0.5 * f_n, 1.5 * f_n, 200001)
        psd = modal_spectra(modes, frequency)[index]
        assert frequency[np.argmax(psd)] == pytest.approx(f_n, rel=2e-3)
        above = frequency[psd >= psd.max() / 2]
        bandwidth = above.max() - above.min()
        assert bandwidth == pytest.approx(2 * modes.damping_ratio[index] * f_n, rel=0.05)


def test_simulated_modes_have_the_configured_rms_period_and_damping():
    bridge, storm = single_mode_case()
    n_vehicles, dt, n_samples = 48, 0.25, 6400  # 1600 s each
    generator = DeckMotionGenerator(bridge, storm, n_vehicles, dt, 5)
    motion = generator.step(np.full((n_vehicles, n_samples, 1), LENGTH / 2))
    series = motion.displacement[:, :, 0, :]  # φ_1(L/2) = 1: the modal coordinates
    assert series.std(axis=(0, 1)) == pytest.approx([0.5, 0.1, np.deg2rad(0.3)], rel=0.1)
    # vertical and roll: period from the autocorrelation's first peak, damping from its envelope
    for index, period, zeta in ((1, 5.0, 0.02), (2, 7.0, 0.03)):
        x = series[:, :, index]
        spectrum = np.fft.rfft(x, n=2 * n_samples, axis=1)
        autocorrelation = np.fft.irfft(np.abs(spectrum) ** 2, axis=1)[:, :n_samples].mean(axis=0)
        autocorrelation /= autocorrelation[0]
        lag = np.arange(n_samples) * dt
        near = (lag > 0.5 * period) & (lag < 1.5 * period)
        first_peak = lag[near][np.argmax(autocorrelation[near])]
        assert first_peak == pytest.approx(period, rel=0.05)
        cycles = 4
        window = (lag > (cycles - 0.5) * period) & (lag < (cycles + 0.5) * period)
        envelope = autocorrelation[window].max()
        # R(kT)/R(0) = exp(−ζ ω k T) = exp(−2π ζ k) for a lightly damped mode
        assert -np.log(envelope) / (2 * np.pi * cycles) == pytest.approx(zeta, rel=0.25)


def test_storm_vertical_acceleration_band_and_rms_fit_the_spec():
    frequency = np.linspace(0.01, 1.0, 4000)
    positions = np.linspace(250, 4750, 19)
    psd = np.mean(
        [deck_motion_spectra(BRIDGE, STORM, frequency, s, "acceleration")["vertical"] for s in positions], axis=0
    )
    assert 0.15 <= frequency[np.argmax(psd)] <= 0.3  # sickness-relevant band (spec)
    # closed-form σ over the band vs a simulation averaged over the same positions
    sigma_closed = np.sqrt(np.trapezoid(psd, frequency))
    assert 0.05 <= sigma_closed <= 0.2
    generator = DeckMotionGenerator(BRIDGE, STORM, len(positions), 0.1, 2)
    motion = generator.step(np.broadcast_to(positions[:, None, None], (len(positions), 6000, 1)))
    sigma_simulated = motion.acceleration[..., 1].std()
    # the coloured load's broadband part above 1 Hz is outside the closed-form band: allow 10 %
    assert sigma_simulated == pytest.approx(sigma_closed, rel=0.1)
    lateral = deck_motion_spectra(BRIDGE, STORM, np.linspace(1e-3, 0.2, 20000), 2500.0, "displacement")["lateral"]
    assert 0.2 <= np.sqrt(np.trapezoid(lateral, dx=np.diff(np.linspace(1e-3, 0.2, 20000))[0])) <= 1.0


def test_no_motion_at_the_anchored_ends_or_off_the_bridge():
    generator = DeckMotionGenerator(BRIDGE, STORM, 3, 0.005, 0)
    positions = np.array([0.0, LENGTH, -10.0, LENGTH + 10.0])
    motion = generator.step(np.broadcast_to(positions, (3, 20, 4)), along_deck_speed=np.full(3, 20.0))
    assert np.abs(motion.displacement[:, :, :2]).max() < 1e-12
    assert np.all(motion.displacement[:, :, 2:] == 0) and np.all(motion.acceleration[:, :, 2:] == 0)


def test_convective_velocity_matches_the_derivative_along_the_path():
    generator = DeckMotionGenerator(BRIDGE, STORM, 4, 0.005, 9)
    speed = 30.0
    time = np.arange(400) * 0.005
    path = 1000.0 + speed * time
    motion = generator.step(np.broadcast_to(path[None, :, None], (4, 400, 1)), along_deck_speed=np.full(4, speed))
    numerical = np.gradient(motion.displacement[:, :, 0, :], 0.005, axis=1)[:, 5:-5]
    reported = motion.velocity[:, 5:-5, 0, :]
    scale = np.abs(reported).max(axis=(0, 1))
    assert np.all(np.abs(numerical - reported).max(axis=(0, 1)) < 0.01 * scale)


@pytest.mark.parametrize("speed", [None, 25.0])
def test_displacement_and_velocity_alone_have_the_bits_of_the_full_step(speed):
    """acceleration=False (the chassis's road input) skips only the acceleration: the rest keeps its bits."""
    positions = np.stack([np.linspace(s0, s0 + 12.0, 20) for s0 in (-30.0, 1000.0, 4990.0)])[:, :, None]
    positions = np.concatenate([positions, positions - 6.0], axis=2)  # two axles, the rear one 6 m behind
    along = None if speed is None else np.full(3, speed)
    full_generator, lean_generator = (DeckMotionGenerator(BRIDGE, STORM, 3, 0.005, 5) for _ in range(2))
    for _ in range(3):
        full = full_generator.step(positions, along_deck_speed=along)
        lean = lean_generator.step(positions, along_deck_speed=along, acceleration=False)
        assert lean.acceleration is None
        np.testing.assert_array_equal(lean.displacement, full.displacement)
        np.testing.assert_array_equal(lean.velocity, full.velocity)
        positions = positions + 12.0


def test_same_seed_same_motion_independent_vehicles_and_shared_mode():
    positions = np.full((6, 2000, 1), 1300.0)

    def run(seed, shared=False):
        return DeckMotionGenerator(BRIDGE, STORM, 6, 0.1, seed, shared=shared).step(positions)

    a, b = run(4), run(4)
    assert np.array_equal(a.displacement, b.displacement) and np.array_equal(a.acceleration, b.acceleration)
    # independence across the batch: 300 vehicle pairs, correlation at one instant (σ ≈ 1/√300 = 0.06)
    many = DeckMotionGenerator(BRIDGE, STORM, 600, 0.1, 8).step(np.full((600, 1, 1), 1300.0))
    vertical = many.displacement[:, 0, 0, 1]
    assert abs(np.corrcoef(vertical[0::2], vertical[1::2])[0, 1]) < 0.25
    shared = run(4, shared=True).displacement
    assert np.array_equal(shared[0], shared[5])


def test_masked_reset_and_still_storm():
    generator = DeckMotionGenerator(BRIDGE, STORM, 4, 0.1, 1)
    generator.step(np.full((4, 10, 1), 100.0))
    before = generator._state.copy()
    generator.reset(np.array([False, True, False, False]))
    changed = np.any(generator._state != before, axis=(1, 2))
    assert changed.tolist() == [False, True, False, False]
    assert generator.time.tolist() == pytest.approx([1.0, 0.0, 1.0, 1.0])
    still = DeckMotionGenerator(BRIDGE, load_storm("none"), 2, 0.1, 1)
    assert np.all(still.step(np.full((2, 5, 2), 2500.0)).acceleration == 0)


def test_mode_count_mismatch_is_a_clear_error():
    storm = STORM.model_copy(update={"deck_motion": DeckMotionRms(lateral=[0.1], vertical=[0.1], roll_deg=[0.1])})
    with pytest.raises(ValueError, match="deck_motion.lateral has 1 values, bridge 'bjornafjorden' has 4 lateral"):
        mode_set(BRIDGE, storm)


def test_bridge_config_rejects_inconsistent_mode_lists():
    with pytest.raises(ValueError, match="one length"):
        ModeFamily(mode_numbers=[1, 2], periods=[5.0], damping_ratios=[0.02, 0.02])


def run_deck(vehicles, shared=False, steps=4):
    """Deck motion over ``steps`` calls for the given vehicle ids (seeds and positions depend on the id only);
    vehicles 1 and 5 restart after call 1 with new seeds, vehicle 2 without one (its own stream goes on)."""
    vehicles = np.asarray(vehicles)
    seeds = 7 if shared else [int(20 + v) for v in vehicles]
    deck = DeckMotionGenerator(BRIDGE, STORM, vehicles.size, 0.005, seeds, shared=shared)
    speed = 15.0 + vehicles
    start = 100.0 + 350.0 * vehicles
    results = []
    for step in range(steps):
        if step == 2 and not shared:
            reseeded = np.isin(vehicles, [1, 5])
            deck.reset(reseeded, [int(200 + v) for v in vehicles[reseeded]])
            deck.reset(vehicles == 2)
        time = (step * 20 + np.arange(20)) * 0.005
        front = start[:, None] + speed[:, None] * time[None, :]
        axles = np.stack([front, front - 8.375], axis=-1)
        motion = deck.step(axles, along_deck_speed=speed)
        results.append(np.stack([motion.displacement, motion.velocity, motion.acceleration]))
    return np.stack(results, axis=1)  # (3, steps, N, 20, 2, 3)


def test_each_vehicle_sees_the_same_deck_motion_to_the_bit_whatever_the_batch():
    batch = run_deck(range(13))
    for vehicle in (0, 1, 2, 5, 12):
        assert np.array_equal(batch[:, :, vehicle], run_deck([vehicle])[:, :, 0]), vehicle
    assert np.array_equal(run_deck(range(8)), batch[:, :, :8])
    assert np.abs(batch[0, :, :, :, 0, 1]).min() > 0  # every vehicle is on the deck and moving
    shared = run_deck(range(8), shared=True)
    # one realisation: vehicles at the same place would see the same motion; here check one vehicle vs N = 1
    assert np.array_equal(shared[:, :, 0], run_deck([0], shared=True)[:, :, 0])


def test_a_vehicle_sees_the_same_bits_at_n_1_7_and_37_wherever_it_sits_and_whoever_is_off_the_deck():
    """Vehicle 0 (seed 100, on the deck) in batches of 1, 7 and 37 at positions 0, 3, 6 and 36; the others,
    seeded by their batch slot, are partly on and partly off the deck (off-deck realisations skip the interpolation)."""
    n_samples, dt, speed = 20, 0.005, 18.0

    def vehicle_zero_motion(n_vehicles, slot):
        seeds = [100 if index == slot else 500 + index for index in range(n_vehicles)]
        deck = DeckMotionGenerator(BRIDGE, STORM, n_vehicles, dt, seeds)
        start = np.where(np.arange(n_vehicles) % 2 == 0, -1.0, 4000.0)
        start[slot] = 2000.0
        calls = []
        for call in range(3):
            front = start[:, None] + speed * dt * (call * n_samples + np.arange(n_samples))
            front[start < 0] = -1.0
            motion = deck.step(np.stack([front, front - 8.375], axis=-1), along_deck_speed=np.full(n_vehicles, speed))
            calls.append(np.stack([motion.displacement[slot], motion.velocity[slot], motion.acceleration[slot]]))
        return np.stack(calls), deck._state[slot]

    alone, alone_state = vehicle_zero_motion(1, 0)
    assert np.abs(alone[:, 0, :, :, 1]).min() > 0
    for n_vehicles, slot in ((7, 0), (7, 3), (37, 6), (37, 36)):
        batch, batch_state = vehicle_zero_motion(n_vehicles, slot)
        assert np.array_equal(batch, alone) and np.array_equal(batch_state, alone_state), (n_vehicles, slot)


def test_compiled_modal_update_and_synthesis_equal_the_numpy_references():
    n_realisations, n_samples = 5, 47  # 47 samples at 0.05 s: updates of 2 samples and a remainder of 1
    deck = DeckMotionGenerator(BRIDGE, STORM, n_realisations, 0.05, list(range(n_realisations)))
    schedule = deck._schedule(n_samples)
    assert schedule.update_counts.tolist() == [deck.samples_per_update] * (n_samples // 2) + [1]
    rng = np.random.default_rng(0)
    n_modes = deck.modes.number.size
    state = rng.standard_normal((n_realisations, n_modes, 3))
    noise = rng.standard_normal((n_realisations, schedule.update_counts.size, n_modes, 3))
    omega_squared, damping, scale, _ = deck._mode_constants
    assert np.array_equal(omega_squared, deck.modes.angular_frequency**2)
    expected = advance_modes_numpy(state.copy(), noise, schedule, omega_squared, damping, scale)
    modal = np.empty((n_realisations, 3, n_modes, n_samples))
    skipped_state = state.copy()
    for realisation in range(n_realisations):
        args = (noise, realisation, schedule.update_counts, schedule.transitions, schedule.noise_gains,
                schedule.hermite_basis, deck._mode_constants)
        _advance_realisation(state, *args, True, modal[realisation])
        _advance_realisation(skipped_state, *args, False, np.empty((3, n_modes, n_samples)))
    compiled = [modal[:, quantity].transpose(0, 2, 1) for quantity in range(3)]  # (R, n, M)
    for got, want in zip([*compiled, state], expected, strict=True):
        assert np.array_equal(got, want)
    assert np.array_equal(skipped_state, state)  # skipping the interpolation leaves the state's bits

    positions = rng.uniform(-100.0, LENGTH + 100.0, (n_realisations, n_samples, 2))
    positions[0, :3, 0] = [0.0, LENGTH, 2500.0]
    speed = rng.uniform(5.0, 30.0, (n_realisations, n_samples))
    scratch = np.full((2 * (deck.modes.number.max() + 1) + 10, n_samples), np.nan)
    for along_deck_speed in (speed, None):
        for shared in (False, True):
            q_set = [x[:1] for x in compiled] if shared else compiled
            want = synthesise_numpy(*q_set, deck.modes, positions, LENGTH, along_deck_speed)
            got = np.empty_like(want)
            for vehicle in range(n_realisations):
                _synthesise_vehicle(modal[0 if shared else vehicle], positions, speed, along_deck_speed is not None,
                                    vehicle, deck._mode_constants, deck._mode_indices, LENGTH, scratch, got)
            # sin/cos of numpy (SIMD) and of the compiled libm call may differ in the last bit
            np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-15 * np.abs(want).max())
            assert np.all(got[:, positions < 0] == 0) and np.all(got[:, positions > LENGTH] == 0)


def test_generator_step_equals_the_numpy_references_for_vehicles_on_and_off_the_deck():
    """The whole step (one compiled call, off-deck vehicles skipped) against the references on the same draws."""
    n_vehicles, n_samples, dt = 6, 20, 0.005
    seeds = [31 + vehicle for vehicle in range(n_vehicles)]
    deck = DeckMotionGenerator(BRIDGE, STORM, n_vehicles, dt, seeds)
    reference = DeckMotionGenerator(BRIDGE, STORM, n_vehicles, dt, seeds)
    speed = np.linspace(10.0, 25.0, n_vehicles)
    start = np.array([-1.0, 1200.0, -1.0, 4999.0, 3000.0, -1.0])  # vehicle 3's front axle leaves in call 0
    state = reference._state.copy()
    omega_squared, damping, scale, _ = reference._mode_constants
    for call in range(3):
        front = start[:, None] + speed[:, None] * dt * (call * n_samples + np.arange(n_samples))
        front[start < 0] = -1.0
        axles = np.stack([front, np.where(start[:, None] < 0, -1.0, front - 8.375)], axis=-1)
        motion = deck.step(axles, along_deck_speed=speed)
        schedule = reference._schedule(n_samples)
        noise = reference._normals.draw(schedule.noise_shape)
        *modal, state = advance_modes_numpy(state, noise, schedule, omega_squared, damping, scale)
        want = synthesise_numpy(*modal, reference.modes, axles, LENGTH, np.broadcast_to(speed[:, None], front.shape))
        got = np.stack([motion.displacement, motion.velocity, motion.acceleration])
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-15 * np.abs(want).max())
        assert np.array_equal(deck._state, state)
        assert np.all(got[:, start < 0] == 0)
        vertical = got[0, 3, :, :, 1]  # (n, axles)
        assert np.array_equal(vertical[:, 0] == 0, axles[3, :, 0] > LENGTH) and np.all(vertical[:, 1] != 0)


def test_bad_along_deck_speed_shape_names_the_argument():
    deck = DeckMotionGenerator(BRIDGE, STORM, 2, 0.005, 0)
    with pytest.raises(ValueError, match=r"along_deck_speed must have shape \(N=2,\) or \(N, n_samples=20\)"):
        deck.step(np.full((2, 20, 1), 100.0), along_deck_speed=np.ones(3))
