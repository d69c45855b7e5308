"""The compiled termination rules against the same rules written with numpy masks (the step's former form)."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from kinetosis.envs.drive import TERMINATION_REASONS, termination_reasons

LIMITS = {"route_end": 100.0, "lane_margin": 1.5, "rollover_roll": 0.15, "max_abs_state": 1e6, "max_speed": 100.0}


def numpy_reasons(state, speed_column, finite_terms, frame, wheel_loads, roll):
    reason = np.zeros(len(state), dtype=np.int64)
    blowup = (~np.all(np.isfinite(state), axis=1) | ~finite_terms
              | np.any(np.abs(state) > LIMITS["max_abs_state"], axis=1)
              | (np.abs(state[:, speed_column]) > LIMITS["max_speed"]))
    reason[frame[:, 0] >= LIMITS["route_end"]] = TERMINATION_REASONS.index("route_end")
    reason[np.abs(frame[:, 1]) > LIMITS["lane_margin"]] = TERMINATION_REASONS.index("lane_departure")
    reason[np.any(np.all(wheel_loads <= 0.0, axis=1), axis=1)] = TERMINATION_REASONS.index("wheel_lift_off")
    reason[np.any(np.abs(roll) > LIMITS["rollover_roll"], axis=1)] = TERMINATION_REASONS.index("rollover")
    reason[blowup] = TERMINATION_REASONS.index("physics_blowup")
    return reason


special = st.sampled_from([np.nan, np.inf, -np.inf, 0.0, -0.0, 2e6, 150.0])


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 6), specials=st.lists(special, max_size=4))
def test_termination_reasons_follow_the_rules_in_their_order(seed, n, specials):
    rng = np.random.default_rng(seed)
    state = rng.normal(0.0, 30.0, (n, 7))
    frame = np.column_stack([rng.uniform(90.0, 110.0, n), rng.normal(0.0, 1.2, n), np.zeros(n)])
    wheel_loads = rng.normal(3000.0, 4000.0, (n, 3, 4)) * (rng.random((n, 1, 4)) > 0.3)  # some wheels all unloaded
    roll = rng.normal(0.0, 0.08, (n, 3))
    finite_terms = rng.random(n) > 0.1
    for value in specials:  # non-finite and out-of-bound values anywhere
        target = (state, frame, wheel_loads, roll)[rng.integers(4)]
        target.reshape(-1)[rng.integers(target.size)] = value
    reason = np.empty(n, dtype=np.int64)
    any_blowup = termination_reasons(state, 3, finite_terms, frame, wheel_loads, roll, LIMITS["route_end"],
                                     LIMITS["lane_margin"], LIMITS["rollover_roll"], LIMITS["max_abs_state"],
                                     LIMITS["max_speed"], reason)
    expected = numpy_reasons(state, 3, finite_terms, frame, wheel_loads, roll)
    np.testing.assert_array_equal(reason, expected)
    assert any_blowup == bool(np.any(expected == TERMINATION_REASONS.index("physics_blowup")))
