"""The single env's directly built info equals vehicle 0's row of the batched info (types and bits)."""

import numpy as np
import pytest
from kinetosis.envs.drive import DriveSimulation, load_scenario
from kinetosis.envs.drive_env import _row, batch_info, single_info


def assert_same_info(direct, row):
    assert direct.keys() == row.keys()
    for key, expected in row.items():
        value = direct[key]
        if isinstance(expected, dict):
            assert_same_info(value, expected)
        else:
            assert type(value) is type(expected), key
            np.testing.assert_array_equal(value, expected, err_msg=key, strict=True)


@pytest.mark.parametrize("scenario", ["busbridge_1yr_speed", "carroute_salter_sickness"])
def test_single_info_equals_the_row_of_the_batch_info(scenario):
    simulation = DriveSimulation(load_scenario(scenario), 1)
    simulation.reset(np.ones(1, dtype=bool), [np.random.SeedSequence(3)])
    assert_same_info(single_info(simulation, None, None, True), _row(batch_info(simulation, None, None, True), 0))
    for _ in range(3):
        result = simulation.step(simulation.baseline_action())
        for record_signals in (False, True):
            assert_same_info(single_info(simulation, result.reason, result.reward_terms, record_signals),
                             _row(batch_info(simulation, result.reason, result.reward_terms, record_signals), 0))
    ended = np.array([2])  # a lane departure's reason string comes through too
    assert single_info(simulation, ended, result.reward_terms, False)["termination_reason"] == "lane_departure"
