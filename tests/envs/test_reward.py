"""The reward as a pure function: Σ w_i term_i over named terms, validated weights, occupant aggregation."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from kinetosis.envs.config import ConfigError, validate_mapping
from kinetosis.envs.reward import REWARD_TERMS, RewardWeights, aggregate_occupants, compute_reward

finite = st.floats(-1e3, 1e3, allow_nan=False)


@settings(max_examples=50, deadline=None)
@given(values=arrays(np.float64, (len(REWARD_TERMS), 3), elements=finite),
       weights=st.lists(finite, min_size=len(REWARD_TERMS), max_size=len(REWARD_TERMS)))
def test_reward_is_the_weighted_sum_of_the_terms(values, weights):
    model = RewardWeights(**dict(zip(REWARD_TERMS, weights, strict=True)))
    terms = dict(zip(REWARD_TERMS, values, strict=True))
    reward, returned = compute_reward(terms, model)
    expected = np.einsum("i,ij->j", np.array(weights), values)  # the same sum in another order
    np.testing.assert_allclose(reward, expected, rtol=1e-12, atol=1e-9)
    assert tuple(returned) == REWARD_TERMS
    for name in REWARD_TERMS:
        np.testing.assert_array_equal(returned[name], terms[name])


def test_compute_reward_is_pure():
    terms = {name: np.arange(3.0) + i for i, name in enumerate(REWARD_TERMS)}
    before = {name: value.copy() for name, value in terms.items()}
    first, _ = compute_reward(terms, RewardWeights())
    second, _ = compute_reward(terms, RewardWeights())
    np.testing.assert_array_equal(first, second)
    for name in REWARD_TERMS:
        np.testing.assert_array_equal(terms[name], before[name])


def test_missing_or_unknown_terms_are_named():
    terms = {name: np.zeros(2) for name in REWARD_TERMS if name != "lane"}
    terms["lanes"] = np.zeros(2)
    with pytest.raises(ValueError, match=r"missing \['lane'\], unknown \['lanes'\]"):
        compute_reward(terms, RewardWeights())


def test_weights_are_typed_and_a_misspelling_is_an_error_naming_it():
    with pytest.raises(ConfigError, match="comfrt"):
        validate_mapping(RewardWeights, {"comfrt": -1.0}, "reward")
    with pytest.raises(ConfigError, match="msdv"):
        validate_mapping(RewardWeights, {"msdv": "a lot"}, "reward")
    with pytest.raises(ConfigError, match="occupant_rule"):
        validate_mapping(RewardWeights, {"occupant_rule": "best"}, "reward")


@pytest.mark.parametrize(("rule", "reference"), [("worst", np.max), ("mean", np.mean), ("sum", np.sum)])
def test_occupant_aggregation(rule, reference):
    per_occupant = np.array([[0.1, 0.4, 0.2], [3.0, 1.0, 2.0]])
    np.testing.assert_allclose(aggregate_occupants(per_occupant, rule), reference(per_occupant, axis=1))


def test_default_cost_weights_are_negative_and_progress_positive():
    weights = RewardWeights()
    assert weights.progress > 0
    sickness_terms = ("svc_msi", "salter_misc")  # off by default: their meters are off
    assert all(getattr(weights, name) < 0 for name in REWARD_TERMS if name not in ("progress", *sickness_terms))
    assert all(getattr(weights, name) == 0.0 for name in sickness_terms)


def test_worst_occupant_propagates_nan_like_max():
    per_occupant = np.array([[0.1, np.nan, 0.2], [np.nan, 1.0, 2.0], [3.0, 1.0, 2.0]])
    np.testing.assert_array_equal(aggregate_occupants(per_occupant, "worst"), np.max(per_occupant, axis=1))
    np.testing.assert_array_equal(aggregate_occupants(per_occupant, "sum"), np.sum(per_occupant, axis=1))
