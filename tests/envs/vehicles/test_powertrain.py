"""Powertrain and brakes: energy books, regen limits and ramps, blending, SoC bounds, errors.

Expected values are computed here from the spec's formulas (car_and_powertrain.md, regen limit) and the
configured parameters, independently of the kernel's code path.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinetosis.envs.config import ConfigError, load_yaml, shipped_config
from kinetosis.envs.vehicles.powertrain import (
    STATE_INDEX,
    Powertrain,
    PowertrainParams,
    load_powertrain_params,
)

G = 9.80665
SHIPPED = ("ev_saloon", "ev_suv", "ev_pod", "ev_coach", "diesel_coach")
MASS = {"ev_saloon": 2200.0, "ev_suv": 2500.0, "ev_pod": 1100.0, "ev_coach": 16099.0, "diesel_coach": 16099.0}


def powertrain(name, fused=True, **regen_changes):
    params = load_powertrain_params(name)
    if regen_changes:
        params = PowertrainParams.model_validate(
            {**params.model_dump(), "regen": {**params.regen.model_dump(), **regen_changes}}
        )
    return Powertrain(params, MASS[name], fused=fused)


def run(train, forces, speeds, loads, dt, shares=None, state=None):
    """Step through (T, N) sequences; return the final state and per-step outputs."""
    state = train.initial_state(forces.shape[1]) if state is None else state
    outputs = []
    for k in range(forces.shape[0]):
        share = None if shares is None else shares[k]
        state, out = train.substep(state, forces[k], speeds[k], loads[k], dt, regen_share=share)
        outputs.append(out)
    return state, outputs


def regen_limit_expected(train, speed, load, soc):
    """The spec's regen limit min(T i / r, P / v, μ F_z, m a_cap) with fade and SoC derate, written out here."""
    drive, regen = train.params.drive, train.params.regen
    limit = np.minimum.reduce([
        np.full_like(speed, regen.torque_max * drive.gear_ratio / drive.wheel_radius),
        regen.power_max / np.maximum(speed, 1e-2),
        drive.adhesion_coefficient * load,
        np.full_like(speed, regen.decel_max * train.mass),
    ])
    x = np.clip((speed - regen.fade_speed_low) / (regen.fade_speed_high - regen.fade_speed_low), 0, 1)
    derate = np.clip((1 - soc) / (1 - regen.soc_derate_start), 0, 1)
    return limit * (3 * x**2 - 2 * x**3) * derate


command_sequences = st.integers(0, 2**32 - 1).map(lambda seed: np.random.default_rng(seed))


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_configs_load(name):
    params = load_powertrain_params(name)
    assert params.name == name
    assert (params.regen is None) == (name == "diesel_coach")


def test_ipace_values_are_the_spec_ones():
    params = load_powertrain_params("ev_saloon")
    assert (params.drive.power_max, params.drive.torque_max, params.battery.capacity_kwh) == (294000, 696, 90)
    assert params.regen.decel_max == pytest.approx(0.4 * G, rel=1e-3)
    assert params.battery.capacity == 90 * 3.6e6


@settings(max_examples=25, deadline=None)
@given(rng=command_sequences, name=st.sampled_from(SHIPPED))
def test_energy_books_close(rng, name):
    train = powertrain(name)
    steps, n, dt = 60, 8, 0.005
    forces = rng.uniform(-3.0, 3.0, (steps, n)) * train.mass * 2
    speeds = rng.uniform(0.0, 40.0, (steps, n))
    loads = rng.uniform(0.3, 1.0, (steps, n)) * train.mass * G
    commanded = train.params.regen is not None and train.params.regen.blending == "commanded"
    shares = rng.uniform(0, 1, (steps, n)) if commanded else None
    start_soc = rng.uniform(0.0, 1.0, n)
    state, outputs = run(train, forces, speeds, loads, dt, shares, state=train.initial_state(n, start_soc))
    total = {name: state[:, index] for name, index in STATE_INDEX.items()}
    into_wheels = total["fuel_energy"] - total["battery_energy_change"]
    used = total["traction_energy"] - total["regen_wheel_energy"] + total["drive_loss"] + total["battery_loss"]
    scale = total["traction_energy"] + total["regen_wheel_energy"] + 1.0
    np.testing.assert_allclose(into_wheels / scale, used / scale, atol=1e-9)
    # accumulators are the sums of the per-step energies, and the wheel energies are F v dt
    np.testing.assert_allclose(sum(o.friction_energy for o in outputs), total["friction_energy"], rtol=1e-12)
    wheel = sum(o.regen_force * v * dt for o, v in zip(outputs, speeds, strict=True))
    np.testing.assert_allclose(wheel, total["regen_wheel_energy"], rtol=1e-12, atol=1e-9)
    if train.params.battery is not None:
        capacity = train.params.battery.capacity
        assert np.all((total["soc"] >= 0) & (total["soc"] <= 1))
        np.testing.assert_allclose((total["soc"] - start_soc) * capacity, total["battery_energy_change"], atol=1e-3)
        round_trip = train.params.drive.efficiency**2 * train.params.battery.charge_efficiency
        np.testing.assert_allclose(total["regen_battery_energy"], round_trip / train.params.drive.efficiency
                                   * total["regen_wheel_energy"], rtol=1e-12)


@settings(max_examples=25, deadline=None)
@given(rng=command_sequences, name=st.sampled_from(("ev_saloon", "ev_pod", "ev_coach")))
def test_regen_stays_within_every_limit_and_its_ramp(rng, name):
    train = powertrain(name)
    steps, n, dt = 80, 16, 0.01
    forces = -rng.uniform(0.0, 1.0, (steps, n)) * train.mass * 6 * (rng.uniform(size=(steps, 1)) > 0.2)
    speeds = rng.uniform(0.0, 45.0, (steps, n))
    loads = rng.uniform(0.05, 1.0, (steps, n)) * train.mass * G
    shares = rng.uniform(0, 1, (steps, n)) if train.params.regen.blending == "commanded" else None
    soc = rng.uniform(0.85, 1.0, n)
    state = train.initial_state(n, soc)
    rate = train.params.regen.decel_max * train.mass / train.params.regen.onset_time
    for k in range(steps):
        previous_regen, soc_before = state[:, STATE_INDEX["regen_force"]], state[:, STATE_INDEX["soc"]]
        state, out = train.substep(state, forces[k], speeds[k], loads[k], dt,
                                   regen_share=None if shares is None else shares[k])
        limit = regen_limit_expected(train, speeds[k], loads[k], soc_before)
        assert np.all(out.regen_force <= limit * (1 + 1e-12) + 1e-9)
        assert np.all(out.regen_force <= -forces[k] + 1e-9)
        assert np.all(out.regen_force - previous_regen <= rate * dt * (1 + 1e-12))
        assert np.all(out.regen_force >= 0) and np.all(out.friction_force >= 0)
        np.testing.assert_allclose(out.axle_force_x.sum(axis=1), -(out.regen_force + out.friction_force), atol=1e-6)
        assert np.all(speeds[k][out.regen_force > 0] > train.params.regen.fade_speed_low)


def test_regen_first_constant_deceleration_within_limit_is_all_regen():
    train = powertrain("ev_saloon", onset_time=0.0)
    decel, speed, n = 1.5, np.array([8.0, 15.0, 25.0]), 3
    state, outputs = run(train, np.full((100, n), -decel * train.mass), np.tile(speed, (100, 1)),
                         np.full((100, n), 0.5 * train.mass * G), 0.005)
    assert np.all(state[:, STATE_INDEX["friction_energy"]] == 0.0)
    np.testing.assert_allclose(state[:, STATE_INDEX["regen_wheel_energy"]], decel * train.mass * speed * 0.5)


def test_regen_onset_ramp_friction_fills_the_onset_then_regen_carries_all():
    train = powertrain("ev_saloon")  # onset 0.75 s to the full 0.4 g
    demand, speed, dt, steps = 2.0 * train.mass, 12.0, 0.001, 2000
    rate = train.params.regen.decel_max * train.mass / train.params.regen.onset_time
    state, outputs = run(train, np.full((steps, 1), -demand), np.full((steps, 1), speed),
                         np.full((steps, 1), 1e5), dt)
    regen = np.array([o.regen_force[0] for o in outputs])
    np.testing.assert_allclose(regen, np.minimum(rate * dt * np.arange(1, steps + 1), demand))
    # friction energy of a linear hand-over: Σ_k (D − r k dt)⁺ v dt, which tends to v D² / (2 r) as dt → 0
    handover = np.sum(np.maximum(demand - rate * dt * np.arange(1, steps + 1), 0.0)) * speed * dt
    assert state[0, STATE_INDEX["friction_energy"]] == pytest.approx(handover, rel=1e-12)
    assert handover == pytest.approx(speed * demand**2 / (2 * rate), rel=1e-2)
    # a demand that grows more slowly than the ramp rate is met by regen alone
    slow = -np.minimum(np.arange(1, steps + 1) * 0.5 * rate * dt, demand)[:, None]
    state, _ = run(train, slow, np.full((steps, 1), speed), np.full((steps, 1), 1e5), dt)
    assert state[0, STATE_INDEX["friction_energy"]] == 0.0


def test_fixed_ratio_splits_as_configured_and_axles_follow_the_distributions():
    train = powertrain("ev_saloon", blending="fixed_ratio", fixed_ratio=0.6)
    demand, steps = 2.0 * train.mass, 400
    _, outputs = run(train, np.full((steps, 1), -demand), np.full((steps, 1), 15.0), np.full((steps, 1), 1e5), 0.005)
    last = outputs[-1]
    assert last.regen_force[0] == pytest.approx(0.6 * demand, rel=1e-12)
    assert last.friction_force[0] == pytest.approx(0.4 * demand, rel=1e-12)
    drive_share = np.array(train.params.drive.axle_share)
    brake_share = np.array(train.params.brakes.axle_share)
    np.testing.assert_allclose(last.axle_force_x[0], -0.6 * demand * drive_share - 0.4 * demand * brake_share)


def test_commanded_share_is_honoured_after_the_ramp_and_released_by_ramp():
    train = powertrain("ev_pod")
    demand, steps, dt = 1.5 * train.mass, 300, 0.01
    shares = np.array([[0.0, 0.3, 1.0]] * steps)
    _, outputs = run(train, np.full((steps, 3), -demand), np.full((steps, 3), 10.0), np.full((steps, 3), 6000.0),
                     dt, shares)
    limit = regen_limit_expected(train, np.full(3, 10.0), np.full(3, 6000.0), np.full(3, 0.8))
    np.testing.assert_allclose(outputs[-1].regen_force, np.minimum(shares[0] * demand, limit), rtol=1e-9)
    np.testing.assert_allclose(outputs[-1].regen_force + outputs[-1].friction_force, demand)
    # dropping the share to 0 ramps regen out at the onset rate while friction takes over
    rate = train.params.regen.decel_max * train.mass / train.params.regen.onset_time
    state = np.zeros((3, 10))
    state[:, STATE_INDEX["soc"]] = 0.8
    state[:, STATE_INDEX["regen_force"]] = outputs[-1].regen_force
    state, out = train.substep(state, np.full(3, -demand), np.full(3, 10.0), np.full(3, 6000.0), dt, np.zeros(3))
    np.testing.assert_allclose(out.regen_force, np.maximum(outputs[-1].regen_force - rate * dt, 0.0))


def test_diesel_has_no_regen_and_burns_fuel_at_its_efficiency():
    train = powertrain("diesel_coach")
    forces = np.array([[-20000.0, 15000.0, 80000.0]] * 50)
    state, outputs = run(train, forces, np.full((50, 3), 20.0), np.full((50, 3), 1e5), 0.01)
    assert all(np.all(o.regen_force == 0) for o in outputs)
    drive = outputs[-1].drive_force
    np.testing.assert_allclose(drive, [0.0, 15000.0, 300000.0 / 20.0])  # power limit P / v on the last one
    np.testing.assert_allclose(state[:, STATE_INDEX["fuel_energy"]], state[:, STATE_INDEX["traction_energy"]] / 0.38)
    assert outputs[-1].friction_force[0] == 20000.0


def test_traction_limits_torque_power_adhesion():
    train = powertrain("ev_saloon")
    torque_force = 696 * 9.04 / 0.36
    _, out = train.substep(train.initial_state(4), np.full(4, 1e6), [1.0, 30.0, 30.0, 5.0],
                           [1e6, 1e6, 1e6, 5000.0], 0.005)
    np.testing.assert_allclose(out.drive_force, [torque_force, 294000 / 30.0, 294000 / 30.0, 5000.0])
    np.testing.assert_allclose(out.axle_force_x, np.outer(out.drive_force, [0.5, 0.5]))


def test_soc_stays_bounded_and_derates_regen_near_full():
    train = powertrain("ev_coach")
    capacity = train.params.battery.capacity
    # nearly full: regen is derated linearly (half at SoC 0.95) and long regen cannot push SoC over 1
    state = train.initial_state(2, [1.0 - 1e3 / capacity, 0.95])
    speed, load = np.full(2, 20.0), np.full(2, 1e5)
    socs = []
    for k in range(200):
        soc = state[:, STATE_INDEX["soc"]]
        state, out = train.substep(state, np.full(2, -20000.0), speed, load, 0.05, regen_share=np.ones(2))
        if k == 0:
            np.testing.assert_allclose(out.regen_available, regen_limit_expected(train, speed, load, soc))
            assert out.regen_available[1] == pytest.approx(0.5 * 250e3 / 20.0)  # power limit P / v binds
        socs.append(state[:, STATE_INDEX["soc"]])
    socs = np.array(socs)
    assert np.all(socs <= 1.0) and np.all(np.diff(socs, axis=0) >= 0) and socs[-1, 0] > socs[0, 0]
    # nearly empty: traction stops before SoC goes negative
    state = train.initial_state(1, 1e3 / capacity)
    for _ in range(100):
        state, out = train.substep(state, [50000.0], [20.0], [1e5], 0.05, regen_share=[0.0])
    assert 0.0 <= state[0, STATE_INDEX["soc"]] < 1e-12 and out.drive_force[0] < 1e-6


def test_low_speed_fade_hands_braking_to_friction():
    train = powertrain("ev_saloon", onset_time=0.0)
    speeds = np.array([0.0, 1.0, 1.4, 2.1, 2.8, 5.0])
    _, out = train.substep(train.initial_state(6), np.full(6, -12000.0), speeds, np.full(6, 1e5), 0.005)
    cap = train.params.regen.decel_max * train.mass  # the 0.4 g regen cap binds at these speeds
    np.testing.assert_allclose(out.regen_force, cap * np.array([0, 0, 0, 0.5, 1, 1]))  # smoothstep(1/2) = 1/2
    np.testing.assert_allclose(out.regen_force + out.friction_force, 12000.0)


@settings(max_examples=15, deadline=None)
@given(rng=command_sequences, name=st.sampled_from(SHIPPED))
def test_fused_and_numpy_paths_agree(rng, name):
    fused, reference = powertrain(name, fused=True), powertrain(name, fused=False)
    n = 32
    commanded = fused.params.regen is not None and fused.params.regen.blending == "commanded"
    state = fused.initial_state(n, rng.uniform(0, 1, n))
    state[:, 0] = rng.uniform(0, 5000, n)
    args = (rng.uniform(-3, 3, n) * fused.mass, rng.uniform(-0.1, 40, n), rng.uniform(0, 3e4, n), 0.005,
            rng.uniform(0, 1, n) if commanded else None)
    new_fused, out_fused = fused.substep(state, *args)
    new_reference, out_reference = reference.substep(state, *args)
    np.testing.assert_allclose(new_fused, new_reference, rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(out_fused.axle_force_x, out_reference.axle_force_x, rtol=1e-13, atol=1e-12)


@settings(max_examples=10, deadline=None)
@given(rng=command_sequences, name=st.sampled_from(SHIPPED))
def test_unchecked_advance_equals_substep(rng, name):
    """The simulation core's fast path runs the same kernel: the same state and axle forces to the bit."""
    train = powertrain(name)
    n = 16
    commanded = train.params.regen is not None and train.params.regen.blending == "commanded"
    state = train.initial_state(n, rng.uniform(0, 1, n))
    args = (rng.uniform(-3, 3, n) * train.mass, rng.uniform(0.0, 40, n), rng.uniform(0, 3e4, n), 0.1,
            rng.uniform(0, 1, n) if commanded else None)
    new_state, outputs = train.substep(state, *args)
    fast_state, axle_force = train.advance(state, *args)
    np.testing.assert_array_equal(fast_state, new_state)
    np.testing.assert_array_equal(axle_force, outputs.axle_force_x)


def test_masked_reset_only_touches_masked_rows():
    train = powertrain("ev_saloon")
    state, _ = train.substep(train.initial_state(3), np.full(3, -3000.0), np.full(3, 10.0), np.full(3, 1e5), 0.1)
    reset = train.reset(state, [True, False, True], soc=0.5)
    np.testing.assert_array_equal(reset[1], state[1])
    np.testing.assert_array_equal(reset[[0, 2]], train.initial_state(2, 0.5))


def test_bad_commands_raise_naming_the_argument():
    saloon, pod = powertrain("ev_saloon"), powertrain("ev_pod")
    state = saloon.initial_state(2)
    with pytest.raises(ValueError, match="force_command"):
        saloon.substep(state, np.zeros(3), np.zeros(2), np.zeros(2), 0.005)
    with pytest.raises(ValueError, match="speed must be finite"):
        saloon.substep(state, np.zeros(2), [np.nan, 1.0], np.zeros(2), 0.005)
    with pytest.raises(ValueError, match="dt"):
        saloon.substep(state, np.zeros(2), np.zeros(2), np.zeros(2), -1.0)
    with pytest.raises(ValueError, match="only taken under 'commanded'"):
        saloon.substep(state, np.zeros(2), np.zeros(2), np.zeros(2), 0.005, regen_share=np.ones(2))
    with pytest.raises(ValueError, match="pass regen_share"):
        pod.substep(state, np.zeros(2), np.zeros(2), np.zeros(2), 0.005)
    with pytest.raises(ValueError, match=r"regen_share must lie in \[0, 1\]"):
        pod.substep(state, np.zeros(2), np.zeros(2), np.zeros(2), 0.005, regen_share=[0.5, 1.5])
    with pytest.raises(ValueError, match="soc"):
        saloon.initial_state(2, soc=1.2)
    with pytest.raises(ValueError, match="mass"):
        Powertrain(saloon.params, -1.0)


def test_bad_params_raise_naming_file_and_field(tmp_path):
    text = shipped_config("powertrains", "ev_saloon.yaml").read_text()
    cases = {
        "gear_ratio: {value: 9.04": "gear_ratoi: {value: 9.04",  # misspelled key
        "axle_share: [0.5, 0.5]": "axle_share: [0.5, 0.6]",  # shares not summing to 1
        "blending: regen_first": "blending: sometimes",
        "fade_speed_high: {value: 2.8": "fade_speed_high: {value: 1.0",
    }
    for (old, new), field in zip(cases.items(), ("drive.gear_ratoi", "drive", "regen.blending", "regen"),
                                 strict=True):
        path = tmp_path / "bad.yaml"
        path.write_text(text.replace(old, new, 1))
        with pytest.raises(ConfigError, match=f"bad.yaml: {field}"):
            load_yaml(path, PowertrainParams)
    path.write_text(shipped_config("powertrains", "diesel_coach.yaml").read_text()
                    + "battery: {capacity_kwh: 1, charge_efficiency: 1, discharge_efficiency: 1, initial_soc: 1}\n")
    with pytest.raises(ConfigError, match="diesel drive takes neither"):
        load_yaml(path, PowertrainParams)
