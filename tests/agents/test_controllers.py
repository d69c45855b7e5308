"""Baseline controllers on short routes, against closed forms: the P loop's discrete response, curve speeds
√(a_y,max/|κ|), v²κ and the measured lateral acceleration; actions in the action space for every mode."""

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from kinetosis.agents import (
    BASELINES,
    AnchoredDriver,
    ConstantSpeed,
    Controller,
    PreviewDriver,
    SB3Policy,
    driving_scenario,
    lateral_jerk_speed,
    make_baseline,
)
from kinetosis.envs.bus_bridge import DEFAULT_SCENARIO as BUS
from kinetosis.envs.car_route import DEFAULT_SCENARIO as CAR
from kinetosis.envs.config import ConfigError
from kinetosis.envs.drive import ACTION_NAMES, KMH
from kinetosis.envs.drive_env import DriveVectorEnv, action_space

CURVE_RADIUS = 50.0  # m, the arc of the test route


def write_route(path, segments):
    path.write_text(yaml.safe_dump({"name": path.stem, "source": "test route", "continuity": "curvature",
                                    "segments": segments}))
    return str(path)


@pytest.fixture(scope="module")
def curve_route(tmp_path_factory):
    """80 m straight (50 km/h, class A), 30 m clothoid, 60 m arc of R = 50 m (left), 30 m clothoid, 60 m straight."""
    kappa = 1.0 / CURVE_RADIUS
    return write_route(tmp_path_factory.mktemp("routes") / "curve.yaml", [
        {"type": "straight", "length": 80.0, "speed_limit_kmh": 50, "surface": "A"},
        {"type": "clothoid", "length": 30.0, "curvature_start": 0.0, "curvature_end": kappa},
        {"type": "arc", "length": 60.0, "radius": CURVE_RADIUS},
        {"type": "clothoid", "length": 30.0, "curvature_start": kappa, "curvature_end": 0.0},
        {"type": "straight", "length": 60.0},
    ])


@pytest.fixture(scope="module")
def straight_route(tmp_path_factory):
    return write_route(tmp_path_factory.mktemp("routes") / "straight.yaml",
                       [{"type": "straight", "length": 1000.0, "speed_limit_kmh": 100, "surface": "A"}])


def drive(controller, scenario, n=1, seed=0):
    """One batch until every row ends; per-step observations (T, N, D), and the final info."""
    env = DriveVectorEnv(driving_scenario(controller, scenario), n)
    observation, _ = env.reset(seed=seed)
    controller.reset(n)
    observations, done = [observation], np.zeros(n, dtype=bool)
    while not done.all():
        observation, _, terminated, truncated, info = env.step(controller.act(observation))
        done |= terminated | truncated
        observations.append(observation)
    return np.array(observations[:-1]), info


@pytest.mark.parametrize(("base", "mode"), [(BUS, "accel"), (BUS, "accel+steer"), (CAR, "accel"),
                                            (CAR, "accel+steer"), (CAR, "accel+steer+regen"),
                                            (BUS, "speed_factor"), (CAR, "speed_factor+steer+regen")])
def test_actions_have_the_modes_shape_and_stay_in_the_action_space(base, mode):
    scenario = base.model_copy(update={"action_mode": mode})
    env = DriveVectorEnv(scenario, 3)
    observation, _ = env.reset(seed=1)
    names = [n for n in BASELINES if (n != "regen_first" or "regen_share" in ACTION_NAMES[mode])
             and (n != "comfort_anchored" or mode.startswith("speed_factor"))]
    for name in names:
        controller = make_baseline(name, scenario)
        assert isinstance(controller, Controller) and controller.name == name
        controller.reset(3)
        for _ in range(3):  # a few steps, so stateful controllers move off their initial state
            action = controller.act(observation)
            assert action.shape == (3, len(ACTION_NAMES[mode])) and action.dtype == np.float32
            assert env.action_space.contains(action)
            observation = env.step(action)[0]


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-1e3, 1e3), min_size=53, max_size=53), st.sampled_from(BASELINES))
def test_actions_stay_in_the_action_space_for_any_observation(values, name):
    scenario = CAR  # speed_factor+steer+regen: every baseline applies (they drive accel+steer+regen or it)
    controller = _cached_car_baseline(name)
    observation = np.array([values, np.zeros(53)], dtype=np.float32)
    limits = controller.reader.slices["preview_speed_limit"]
    observation[:, limits] = np.abs(observation[:, limits])  # speed limits are ≥ 0 in any env observation
    controller.reset(2)
    action = controller.act(observation)
    assert action_space(scenario).contains(action[0]) and action_space(scenario).contains(action[1])


_CAR_BASELINES = {}


def _cached_car_baseline(name):
    if name not in _CAR_BASELINES:
        _CAR_BASELINES[name] = make_baseline(name, CAR)
    return _CAR_BASELINES[name]


def test_constant_speed_follows_the_discrete_p_loop_and_settles_on_a_straight(straight_route):
    # a = k_p (v* − v) held over each policy step, with resistances compensated by the env's powertrain:
    # e_{k+1} = (1 − k_p Δt) e_k (unsaturated: |k_p e_0| = 0.69 m/s² < accel_max)
    scenario = CAR.model_copy(update={"route": straight_route, "initial_speed_kmh": 40.0, "max_episode_seconds": 20.0})
    controller = make_baseline("constant_speed", scenario, speed_kmh=45.0, speed_gain=0.5)
    observations, _ = drive(controller, scenario)
    speed = observations[:, 0, controller.reader.slices["speed"]][:, 0] * 30.0
    target, e0 = 45.0 * KMH, (45.0 - 40.0) * KMH
    closed_form = target - e0 * (1.0 - 0.5 * scenario.policy_dt) ** np.arange(len(speed))
    np.testing.assert_allclose(speed, closed_form, atol=0.01 * e0)
    assert abs(speed[-1] - target) < 0.005 * target


def test_constant_speed_takes_one_target_per_vehicle(straight_route):
    scenario = CAR.model_copy(update={"route": straight_route, "initial_speed_kmh": 40.0, "max_episode_seconds": 25.0})
    targets_kmh = np.array([30.0, 50.0])
    controller = make_baseline("constant_speed", scenario, speed_kmh=tuple(targets_kmh))
    observations, info = drive(controller, scenario, n=2)
    np.testing.assert_allclose(info["speed"], targets_kmh * KMH, rtol=0.01)
    with pytest.raises(ValueError, match="per-vehicle targets"):
        controller.reset(3)


@pytest.fixture(scope="module")
def curve_drives(curve_route):
    scenario = CAR.model_copy(update={"route": curve_route, "initial_speed_kmh": 30.0, "max_episode_seconds": 60.0})
    drives = {}
    for name in ("speed_limit", "comfort"):
        controller = make_baseline(name, scenario)
        observations, info = drive(controller, scenario)
        reader = controller.reader
        drives[name] = {
            "controller": controller, "info": info,
            "speed": reader.field(observations[:, 0], "speed")[:, 0],
            "curvature": reader.field(observations[:, 0], "preview_curvature")[:, 0],
            "accel_y": reader.field(observations[:, 0], "accel_y")[:, 0],
            "targets": controller.target_speed(observations[:, 0])[0],
        }
    return drives


def test_speed_limit_driver_slows_for_the_curve_and_completes_the_route(curve_drives):
    run = curve_drives["speed_limit"]
    a_y_max = run["controller"].driver.params.lateral_accel_max
    in_curve = run["curvature"] > 1e-4
    curve_speed = np.sqrt(a_y_max / run["curvature"][in_curve])  # √(a_y,max / |κ|)
    assert np.all(run["targets"][in_curve] <= curve_speed * (1 + 1e-6))
    # the vehicle itself: at most 3 % over the curve speed (the PI loop's overshoot), well under the 50 km/h limit
    assert np.all(run["speed"][in_curve] <= 1.03 * curve_speed)
    in_arc = run["curvature"] > 0.999 / CURVE_RADIUS
    assert run["speed"][in_arc].max() < 0.8 * 50 * KMH
    assert run["info"]["termination_reason"][0] == "route_end"


def test_comfort_driver_keeps_its_lateral_limit_where_the_speed_limit_driver_exceeds_it(curve_drives):
    comfort = curve_drives["comfort"]
    limit = comfort["controller"].driver.params.lateral_accel_max
    assert limit == pytest.approx(1.2)  # configs/agents/baselines.yaml
    assert comfort["info"]["termination_reason"][0] == "route_end"
    # steady path following: a_y = v² κ (closed form), and the measured CoG lateral acceleration
    assert np.max(comfort["speed"] ** 2 * comfort["curvature"]) <= 1.03 * limit
    assert np.max(np.abs(comfort["accel_y"])) <= limit + 0.1
    assert np.max(np.abs(curve_drives["speed_limit"]["accel_y"])) > limit + 0.5


def test_lateral_jerk_speed_is_the_cube_root_law_on_a_clothoid():
    spacing, rate = 25.0, 0.02 / 30.0  # dκ/ds of the test route's clothoid [1/m²]
    curvature = np.array([[0.0, 0.0, rate * 25.0, rate * 50.0, rate * 50.0]])
    speed = lateral_jerk_speed(curvature, spacing, lateral_jerk_max=0.6)
    expected = np.cbrt(0.6 / rate)  # j_y = v³ dκ/ds
    np.testing.assert_allclose(speed[0, 1:4], expected)
    assert speed[0, 0] > 1e3  # no change of curvature next to it


def test_masked_reset_clears_only_the_masked_rows(curve_route):
    scenario = CAR.model_copy(update={"route": curve_route, "initial_speed_kmh": 30.0})
    controller = make_baseline("comfort", scenario)
    fresh = make_baseline("comfort", scenario)
    env = DriveVectorEnv(scenario, 3)
    observation, _ = env.reset(seed=0)
    controller.reset(3)
    for _ in range(20):
        observation = env.step(controller.act(observation))[0]
    before = controller.state.copy()
    assert np.all(np.abs(before[:, 1]) > 0)  # every row is accelerating or braking by now
    controller.reset(3, mask=np.array([False, True, False]))
    np.testing.assert_array_equal(controller.state[[0, 2]], before[[0, 2]])
    np.testing.assert_array_equal(controller.state[1], 0.0)
    # the reset row now acts as a freshly reset controller on the same observation
    fresh.reset(1)
    np.testing.assert_array_equal(controller.act(observation)[1], fresh.act(observation[1:2])[0])
    with pytest.raises(ValueError, match="mask must have shape"):
        controller.reset(3, mask=np.array([True, False]))


def test_misspelled_or_out_of_range_parameters_are_errors_naming_them():
    with pytest.raises(ConfigError, match="lateral_acel_max"):
        make_baseline("comfort", CAR, lateral_acel_max=1.0)
    with pytest.raises(ConfigError, match="regen_share"):
        make_baseline("speed_limit", CAR, regen_share=1.5)
    with pytest.raises(ValueError, match="unknown baseline"):
        make_baseline("fastest", CAR)
    with pytest.raises(ValueError, match="regen share"):
        make_baseline("regen_first", BUS)


def test_regen_first_sends_full_regen_and_the_others_their_share():
    regen_index = ACTION_NAMES[CAR.action_mode].index("regen_share")
    observation = np.zeros((1, 53), dtype=np.float32)
    for name, share in (("regen_first", 1.0), ("speed_limit", 0.5), ("comfort", 0.5)):
        controller = make_baseline(name, CAR)
        controller.reset(1)
        assert 0.5 * (controller.act(observation)[0, regen_index] + 1.0) == pytest.approx(share)  # env: (a + 1) / 2
    for share in (0.5, 1.0):  # the driver-anchored regen channel: share min(2 (a + 1), 1)
        controller = make_baseline("comfort_anchored", CAR, regen_share=share)
        controller.reset(1)
        assert min(2.0 * (controller.act(observation)[0, regen_index] + 1.0), 1.0) == pytest.approx(share)


def test_types_of_the_baselines():
    assert isinstance(make_baseline("constant_speed", CAR), ConstantSpeed)
    assert isinstance(make_baseline("speed_limit", CAR), PreviewDriver)
    assert isinstance(make_baseline("comfort_anchored", CAR), AnchoredDriver)
    with pytest.raises(ValueError, match="speed_factor action mode"):
        make_baseline("comfort_anchored", CAR.model_copy(update={"action_mode": "accel+steer+regen"}))


def test_the_comfort_driver_through_the_speed_channel_drives_as_the_comfort_driver(curve_route):
    """Each step the anchored controller solves the env driver's speed loop for the factor that makes it command
    the comfort driver's acceleration; the speed and MSDV then follow the comfort driver's own drive (the raw
    acceleration channel) to within the observation's float32 rounding, where the factor's floor leaves room (here
    0.3: at the shipped 0.7 the floor binds as the comfort driver starts gently from 30 towards 50 km/h)."""
    scenario = CAR.model_copy(update={"route": curve_route, "initial_speed_kmh": 30.0, "max_episode_seconds": 60.0,
                                      "speed_factor_min": 0.3})
    comfort, anchored = make_baseline("comfort", scenario), make_baseline("comfort_anchored", scenario)
    direct, through = drive(comfort, scenario), drive(anchored, scenario)
    reader = comfort.reader
    assert direct[1]["termination_reason"][0] == through[1]["termination_reason"][0] == "route_end"
    assert len(through[0]) == pytest.approx(len(direct[0]), abs=2)  # the same travel time, ±0.2 s
    steps = min(len(through[0]), len(direct[0]))
    speeds = [reader.field(run[0][:steps, 0], "speed")[:, 0] for run in (direct, through)]
    np.testing.assert_allclose(speeds[1], speeds[0], atol=0.05)  # m/s
    assert through[1]["msdv"][0].max() == pytest.approx(direct[1]["msdv"][0].max(), rel=0.01)
    # and it is not the speed-limit driver: the speed channel at +1 drives otherwise
    limit = reader.field(drive(make_baseline("speed_limit", scenario), scenario)[0][:, 0], "speed")[:, 0]
    shared = min(len(limit), steps)
    assert len(limit) < steps - 20 and np.max(np.abs(limit[:shared] - speeds[0][:shared])) > 1.0


def test_the_anchored_driver_asks_for_its_acceleration_after_another_policy_drove(curve_route):
    """It reads the env loop's integral from the observation, not from a mirror of its own factors, so after 3 s of
    other factors (the integral far from zero) its factor makes the env command the wanted driver's acceleration, to
    float32 rounding, once the env's jerk limit has caught up with the wanted ramp (what DAgger's labels need)."""
    scenario = CAR.model_copy(update={"route": curve_route, "initial_speed_kmh": 30.0, "max_episode_seconds": 60.0,
                                      "speed_factor_min": 0.3})
    env = DriveVectorEnv(scenario, 2)
    observation, _ = env.reset(seed=0)
    other = np.zeros((2, len(ACTION_NAMES[scenario.action_mode])), dtype=np.float32)
    other[:, 0] = (0.2, 0.6)
    for _ in range(30):
        observation = env.step(other)[0]
    anchored = make_baseline("comfort_anchored", scenario)
    reader = anchored.reader
    assert np.all(np.abs(reader.field(observation, "driver_speed_integral")[:, 0]) > 1.0)  # m
    anchored.reset(2)
    wanted, commanded = [], []
    for _ in range(20):
        action = anchored.act(observation)
        wanted.append(anchored.wanted.state[:, 1].copy())  # the wanted driver's command this step [m/s²]
        observation = env.step(action)[0]
        commanded.append(reader.field(observation, "driver_command")[:, 0])
    np.testing.assert_allclose(np.array(commanded)[-8:], np.array(wanted)[-8:], atol=1e-5)


class _RecordingModel:
    """Stands in for an SB3 model: returns a fixed linear map of what it is given and records the calls."""

    def __init__(self, weights):
        self.weights = weights
        self.calls = []

    def predict(self, observation, state=None, episode_start=None, deterministic=False):
        self.calls.append((observation.copy(), None if episode_start is None else episode_start.copy(),
                           deterministic))
        return observation @ self.weights, state


def test_sb3_policy_normalises_with_frozen_statistics_and_marks_episode_starts():
    from stable_baselines3.common.running_mean_std import RunningMeanStd

    rng = np.random.default_rng(3)
    weights = rng.normal(size=(50, 3)) * 0.01

    class FrozenStatistics:  # VecNormalize's normalize_obs, written out: clip((o − μ)/√(σ² + ε), ±clip_obs)
        obs_rms = RunningMeanStd(shape=(50,))

        def normalize_obs(self, observation):
            rms = self.obs_rms
            return np.clip((observation - rms.mean) / np.sqrt(rms.var + 1e-8), -10.0, 10.0).astype(np.float32)

    statistics = FrozenStatistics()
    statistics.obs_rms.mean = rng.normal(size=50)
    statistics.obs_rms.var = rng.uniform(0.5, 2.0, size=50)
    model = _RecordingModel(weights)
    policy = SB3Policy(model, statistics)
    assert isinstance(policy, Controller)
    observation = rng.normal(size=(4, 50)).astype(np.float32) * 3
    policy.reset(4)
    first = policy.act(observation)
    expected = (observation - statistics.obs_rms.mean) / np.sqrt(statistics.obs_rms.var + 1e-8)
    np.testing.assert_allclose(model.calls[0][0], expected, rtol=1e-5)
    np.testing.assert_allclose(first, np.clip(expected @ weights, -1, 1), rtol=1e-4)
    assert first.dtype == np.float32 and model.calls[0][1].all() and model.calls[0][2]
    policy.act(observation)
    assert not model.calls[1][1].any()
    policy.reset(4, mask=np.array([False, False, True, False]))
    policy.act(observation)
    np.testing.assert_array_equal(model.calls[2][1], [False, False, True, False])


def test_sb3_policy_drives_a_real_ppo_model_like_its_predict():
    import gymnasium as gym
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    class Spaces(gym.Env):
        observation_space = gym.spaces.Box(-np.inf, np.inf, (50,), np.float32)
        action_space = action_space(CAR)

        def reset(self, seed=None, options=None):
            return np.zeros(50, np.float32), {}

        def step(self, action):
            return np.zeros(50, np.float32), 0.0, False, False, {}

    normalize = VecNormalize(DummyVecEnv([Spaces]), training=False)
    normalize.obs_rms.mean = np.full(50, 0.5)
    normalize.obs_rms.var = np.full(50, 4.0)
    model = PPO("MlpPolicy", normalize, n_steps=8, batch_size=8, device="cpu", seed=0)
    observation = np.random.default_rng(0).normal(size=(5, 50)).astype(np.float32)
    policy = SB3Policy(model, normalize)
    policy.reset(5)
    clip = normalize.clip_obs
    normalised = np.clip((observation - 0.5) / np.sqrt(4.0 + normalize.epsilon), -clip, clip)
    expected, _ = model.predict(normalised.astype(np.float32), deterministic=True)
    np.testing.assert_allclose(policy.act(observation), np.clip(expected, -1, 1), atol=1e-6)
