"""Episode rollouts and the best-constant-speed search: batch independence, seeds, the table's arg-best."""

import numpy as np
import pytest
import yaml
from kinetosis.agents import best_constant_speed, make_baseline, run_episodes
from kinetosis.agents.search import METRICS, TRUNCATED
from kinetosis.envs.car_route import DEFAULT_SCENARIO as CAR
from kinetosis.envs.drive import KMH

ROUTE_LENGTH = 150.0  # m


@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    """A 150 m straight on class-C road (enough roughness for the seeds to matter), started at 40 km/h."""
    path = tmp_path_factory.mktemp("routes") / "short.yaml"
    path.write_text(yaml.safe_dump({"name": "short", "source": "test route", "segments": [
        {"type": "straight", "length": ROUTE_LENGTH, "speed_limit_kmh": 70, "surface": "C"}]}))
    return CAR.model_copy(update={"route": str(path), "initial_speed_kmh": 40.0, "max_episode_seconds": 20.0})


@pytest.fixture(scope="module")
def search(scenario):
    return best_constant_speed(scenario, speeds_kmh=(30.0, 45.0, 60.0), seeds=(0, 1), progress=False)


def test_best_speed_is_the_arg_max_of_the_table_it_computed(search):
    returns = search.episodes.returns.reshape(3, 2).mean(axis=1)  # speed-major rows, means over the seeds
    np.testing.assert_allclose(search.table["return"], returns)
    np.testing.assert_array_equal(search.table["completed"], 1.0)  # so every speed is a candidate
    assert search.best_speed_kmh == search.speeds_kmh[np.argmax(returns)]
    assert [row["speed_kmh"] for row in search.rows()] == [30.0, 45.0, 60.0]


def test_search_rows_equal_separate_runs_of_the_same_speed_and_seeds(scenario, search):
    # each vehicle's episode depends only on its seed, not on the batch it ran in
    controller = make_baseline("constant_speed", scenario, speed_kmh=45.0)
    alone = run_episodes(controller, scenario, 2, seed=[0, 1])
    np.testing.assert_array_equal(alone.returns, search.episodes.returns[2:4])
    np.testing.assert_array_equal(alone.msdv, search.episodes.msdv[2:4])
    one_at_a_time = run_episodes(controller, scenario, 2, seed=0, num_envs=1)
    np.testing.assert_array_equal(one_at_a_time.returns, alone.returns)


def test_episode_records_match_the_route_and_the_closed_form_travel_time(scenario, search):
    episodes = search.episodes
    assert set(episodes.reasons) == {"route_end"}
    assert episodes.msdv.shape == (6, 4) and episodes.comfort_rms.shape == (6, 4)  # per occupant
    speeds = np.repeat(search.speeds_kmh, 2) * KMH
    assert np.all((episodes.distance >= ROUTE_LENGTH) & (episodes.distance <= ROUTE_LENGTH + speeds * 0.1))
    assert np.all(episodes.msdv[0::2] != episodes.msdv[1::2])  # seeds 0 and 1: different road realisations
    # P loop from 40 km/h with the env compensating resistances: v(t) = v* + (v0 − v*) e^(−k t), so
    # distance(t) = v* t + (v0 − v*)(1 − e^(−k t)) / k; time to the route end within a policy step
    v0, k = 40.0 * KMH, 0.5
    time = np.linspace(0.0, 20.0, 200_001)
    for v_target, travel in zip(speeds, episodes.travel_time, strict=True):
        distance = v_target * time + (v0 - v_target) * (1 - np.exp(-k * time)) / k
        expected = time[np.searchsorted(distance, ROUTE_LENGTH)]
        assert abs(travel - expected) <= 2 * scenario.policy_dt
    np.testing.assert_allclose(episodes.reward_terms["progress"], episodes.distance / 1000.0)  # km, summed per step


def test_metric_to_minimise_picks_the_arg_min(search):
    travel = search.table["travel_time"]
    assert np.argmin(travel) == 2  # the fastest speed reaches the end first
    assert METRICS["travel_time"][1] == "min"


def test_truncation_is_reported_as_time_limit_and_seeds_repeat(scenario):
    # class A: on the class-C test road seed 7 lifts a wheel in the first step (reported to the env owner)
    short = scenario.model_copy(update={"max_episode_seconds": 2.0, "road_class": "A"})
    controller = make_baseline("speed_limit", short)
    first = run_episodes(controller, short, 3, seed=7, num_envs=2)
    assert list(first.reasons) == [TRUNCATED] * 3 and list(first.lengths) == [20] * 3
    np.testing.assert_array_equal(first.seeds, [7, 8, 9])
    again = run_episodes(controller, short, 3, seed=7, num_envs=3)
    np.testing.assert_array_equal(first.returns, again.returns)


def test_env_id_with_overrides_honours_the_time_cap():
    controller = make_baseline("constant_speed", CAR.model_copy(update={"max_episode_seconds": 1.0}))
    episodes = run_episodes(controller, "kinetosis/CarRoute-v0", 1, seed=0, max_episode_seconds=1.0)
    assert episodes.lengths[0] == 10 and episodes.reasons[0] == TRUNCATED


def test_speeds_that_crash_are_no_candidates(scenario, tmp_path):
    # a 60 m arc of R = 15 m: v²/R at 60 km/h is 18.5 m/s², beyond the tyres (μ = 1), so that speed leaves the lane
    path = tmp_path / "hairpin.yaml"
    path.write_text(yaml.safe_dump({"name": "hairpin", "source": "test route", "segments": [
        {"type": "straight", "length": 20.0, "speed_limit_kmh": 70, "surface": "A"},
        {"type": "arc", "length": 60.0, "radius": 15.0}, {"type": "straight", "length": 20.0}]}))
    hairpin = scenario.model_copy(update={"route": str(path), "initial_speed_kmh": 20.0})
    search = best_constant_speed(hairpin, speeds_kmh=(20.0, 60.0), metric="travel_time", progress=False)
    assert list(search.table["completed"]) == [1.0, 0.0]
    assert search.table["travel_time"][1] < search.table["travel_time"][0]  # the crash ends sooner ...
    assert search.best_speed_kmh == 20.0  # ... but does not count


def test_bad_arguments_are_errors_naming_them(scenario):
    controller = make_baseline("constant_speed", scenario)
    with pytest.raises(ValueError, match="num_envs"):
        run_episodes(controller, scenario, 2, seed=0, num_envs=3)
    with pytest.raises(ValueError, match="one seed per episode"):
        run_episodes(controller, scenario, 2, seed=[1, 2, 3])
    with pytest.raises(ValueError, match="metric"):
        best_constant_speed(scenario, metric="fun")
