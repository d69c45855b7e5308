"""RouteMixSB3VecEnv: several routes side by side as one SB3 VecEnv, each part to the bits it gives alone."""

from __future__ import annotations

import numpy as np
import pytest
from kinetosis.envs.bus_bridge import bus_scenario
from kinetosis.envs.car_route import car_scenario
from kinetosis.envs.sb3_vec_env import DriveSB3VecEnv, RouteMixSB3VecEnv


def _parts(seed: int) -> list[DriveSB3VecEnv]:
    salter = car_scenario(route="salter_circuit", max_episode_seconds=6.0)
    urban = car_scenario(route="urban_loop", max_episode_seconds=6.0)
    return [DriveSB3VecEnv(salter, 3, seed=seed), DriveSB3VecEnv(urban, 2, seed=seed + 3)]


def test_each_part_steps_to_the_bits_it_gives_alone_through_resets():
    mix = RouteMixSB3VecEnv(_parts(seed=0))
    alone = _parts(seed=11)  # what mix.seed(11) gives env i: 11 + i
    mix.seed(11)
    np.testing.assert_array_equal(mix.reset(), np.concatenate([part.reset() for part in alone]))
    rng = np.random.default_rng(0)
    ended = 0
    for _ in range(80):  # 60 steps per episode: every env ends once and restarts in the same call
        actions = rng.uniform(-1, 1, size=(5, 3)).astype(np.float32)
        observation, reward, done, infos = mix.step(actions)
        steps = [alone[0].step(actions[:3]), alone[1].step(actions[3:])]
        np.testing.assert_array_equal(observation, np.concatenate([step[0] for step in steps]))
        np.testing.assert_array_equal(reward, np.concatenate([step[1] for step in steps]))
        np.testing.assert_array_equal(done, np.concatenate([step[2] for step in steps]))
        for mixed, single in zip(infos, [*steps[0][3], *steps[1][3]], strict=True):
            assert mixed.keys() == single.keys()
            if "terminal_observation" in single:
                np.testing.assert_array_equal(mixed["terminal_observation"], single["terminal_observation"])
        ended += int(done.sum())
    assert ended >= 5


def test_attributes_come_from_the_part_that_holds_the_sub_env():
    mix = RouteMixSB3VecEnv(_parts(seed=0))
    assert mix.num_envs == 5
    assert [scenario.route for scenario in mix.get_attr("scenario")] == ["salter_circuit"] * 3 + ["urban_loop"] * 2
    assert [scenario.route for scenario in mix.get_attr("scenario", indices=[4, 0])] == ["urban_loop",
                                                                                         "salter_circuit"]
    assert mix.env_is_wrapped(object) == [False] * 5


def test_parts_with_other_spaces_are_refused_naming_the_routes():
    car = DriveSB3VecEnv(car_scenario(route="salter_circuit"), 2, seed=0)
    bus = DriveSB3VecEnv(bus_scenario(), 2, seed=0)
    with pytest.raises(ValueError, match="route 'bjornafjorden' gives observation space .* 'salter_circuit'"):
        RouteMixSB3VecEnv([car, bus])
