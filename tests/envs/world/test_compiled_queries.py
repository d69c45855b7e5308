"""The compiled route and road queries against their numpy references, to the bit.

The references are the array-at-a-time implementations the step used before (``Route.query_numpy``,
``RoadProfile.elevation_numpy``); the closed-form tests in test_route.py and test_road.py check the compiled
paths themselves, these tests that nothing changed in between.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinetosis.envs.world.road import RoadElevation, RoadProfile
from kinetosis.envs.world.route import RouteSample, load_route

ROUTES = ("bjornafjorden", "salter_provocation", "urban_loop", "choice_rough_shortcut")


def assert_samples_identical(compiled: RouteSample, reference: RouteSample) -> None:
    for name in RouteSample.__dataclass_fields__:
        value, expected = getattr(compiled, name), getattr(reference, name)
        assert value.shape == expected.shape and value.dtype == expected.dtype, name
        np.testing.assert_array_equal(value, expected, err_msg=name, strict=True)


@pytest.mark.parametrize("name", ROUTES)
def test_route_query_equals_the_numpy_reference_on_a_dense_grid(name):
    route = load_route(name)
    # beyond both ends (clamped), every join and cell end exactly, and a dense grid between
    s = np.concatenate([[-5.0, 0.0, route.length, route.length + 3.0], route.segment_start, route._grid_s,
                        np.linspace(-1.0, route.length + 1.0, 20_001)])
    assert_samples_identical(route.query(s), route.query_numpy(s))


@settings(max_examples=60, deadline=None)
@given(name=st.sampled_from(ROUTES), fractions=st.lists(st.floats(-0.1, 1.1), min_size=1, max_size=30),
       rows=st.integers(1, 3))
def test_route_query_equals_the_numpy_reference_for_any_shape(name, fractions, rows):
    route = load_route(name)
    s = np.tile(np.array(fractions) * route.length, (rows, 1))
    assert_samples_identical(route.query(s), route.query_numpy(s))
    # 0-d in, 0-d out, with the one-element query's values: numpy's scalar sin/cos can differ from its array loops
    # by an ulp (urban_loop at 0.18647947366425463 of its length: x ...832 for arrays, ...834 for a scalar)
    single = route.query_numpy(s[0, :1])
    expected = RouteSample(**{field: getattr(single, field).reshape(()) for field in RouteSample.__dataclass_fields__})
    assert_samples_identical(route.query(s[0, 0]), expected)


def test_route_query_passes_nan_through_as_the_reference_does():
    route = load_route("bjornafjorden")
    s = np.array([np.nan, 10.0])
    assert_samples_identical(route.query(s), route.query_numpy(s))


def _road_pair(common_profile: bool):
    """Two identical profiles (same route and seeds): one queried compiled, one by the reference."""
    route = load_route("choice_rough_shortcut")  # several surfaces, so the gain ramps are crossed too
    seeds = [np.random.SeedSequence(7 + i) for i in range(3)]
    return tuple(RoadProfile(route, 3, 1.8, seed=list(seeds), common_profile=common_profile) for _ in range(2))


@settings(max_examples=25, deadline=None)
@given(starts=st.lists(st.floats(0.0, 4000.0), min_size=3, max_size=3), speed=st.floats(0.0, 40.0),
       common_profile=st.booleans())
def test_road_elevation_equals_the_numpy_reference_along_a_drive(starts, speed, common_profile):
    compiled, reference = _road_pair(common_profile)
    start = np.array(starts)
    axle_x = np.array([3.0, 0.0, -2.5])
    for step in range(6):  # successive policy steps: the chunk windows slide, are reused and refilled
        s = (start[:, None] + speed * (0.1 * step + 0.005 * np.arange(1, 21)))[..., None] + axle_x  # (N, 20, 3)
        got, expected = compiled.elevation(s), reference.elevation_numpy(s)
        for name in RoadElevation.__dataclass_fields__:
            np.testing.assert_array_equal(getattr(got, name), getattr(expected, name), err_msg=name, strict=True)
    np.testing.assert_array_equal(compiled._slot_chunk, reference._slot_chunk)


def test_road_elevation_rejects_what_the_reference_rejects():
    profile, _ = _road_pair(False)
    with pytest.raises(ValueError, match="non-finite"):
        profile.elevation(np.array([[0.0], [np.nan], [1.0]]))
    with pytest.raises(ValueError, match="within chunk_length"):
        profile.elevation(np.array([[0.0, 300.0], [0.0, 1.0], [0.0, 1.0]]))
    with pytest.raises(ValueError, match="leading axis 3"):
        profile.elevation(np.zeros((2, 4)))
