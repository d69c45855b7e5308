"""Per-vehicle normal streams: each vehicle's values are its own Generator's stream, whatever N and resets."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinetosis.envs.world.noise import VehicleNormals, as_generator, vehicle_generators


def test_each_vehicle_reads_its_own_generator_stream_across_refills():
    normals = VehicleNormals([11, 12, 13], 3, block_size=10)
    sizes = [(3,), (4, 2), (), (7,), (0,), (25,), (1, 1)]
    drawn = np.concatenate([normals.draw(size).reshape(3, -1) for size in sizes], axis=1)
    # independent reference: one plain standard_normal call per vehicle over the whole length
    expected = np.stack([np.random.default_rng(seed).standard_normal(drawn.shape[1]) for seed in (11, 12, 13)])
    assert np.array_equal(drawn, expected)


@settings(max_examples=25, deadline=None)
@given(
    block_size=st.integers(1, 64),
    draw_size=st.integers(0, 40),
    steps=st.integers(1, 12),
    resets=st.lists(st.tuples(st.integers(0, 11), st.integers(0, 7)), max_size=6),
)
def test_batch_of_eight_equals_eight_single_streams_with_masked_reseeds(block_size, draw_size, steps, resets):
    seeds = [100 + vehicle for vehicle in range(8)]
    batch = VehicleNormals(seeds, 8, block_size)
    singles = [VehicleNormals([seed], 1, block_size) for seed in seeds]
    for step in range(steps):
        mask = np.zeros(8, dtype=bool)
        for reset_step, vehicle in resets:
            mask[vehicle] |= reset_step == step
        new_seeds = [1000 * step + vehicle for vehicle in np.flatnonzero(mask)]
        batch.reseed(mask, new_seeds)
        for vehicle, seed in zip(np.flatnonzero(mask), new_seeds, strict=True):
            singles[vehicle].reseed(np.ones(1, dtype=bool), [seed])
        together = batch.draw((draw_size, 2))
        alone = np.concatenate([single.draw((draw_size, 2)) for single in singles])
        assert np.array_equal(together, alone)


def test_reseed_restarts_the_stream_from_the_new_seed():
    normals = VehicleNormals([1, 2], 2, block_size=8)
    normals.draw(5)
    normals.reseed(np.array([False, True]), [77])
    after = normals.draw(6)
    assert np.array_equal(after[1], np.random.default_rng(77).standard_normal(6))
    assert np.array_equal(after[0], np.random.default_rng(1).standard_normal(11)[5:])


def test_earlier_draws_keep_their_values_after_refill_and_reseed():
    normals = VehicleNormals([3], 1, block_size=4)
    first = normals.draw(3)
    kept = first.copy()
    normals.draw(6)
    normals.reseed(np.ones(1, dtype=bool), [9])
    assert np.array_equal(first, kept) and not first.flags.writeable


def test_one_seed_is_spawned_into_per_vehicle_children():
    spawned = [generator.standard_normal(4) for generator in vehicle_generators(5, 3)]
    children = np.random.SeedSequence(5).spawn(3)
    assert all(np.array_equal(got, np.random.default_rng(child).standard_normal(4))
               for got, child in zip(spawned, children, strict=True))
    assert not np.array_equal(spawned[0], spawned[1])
    # a Generator is spawned too, so vehicle 0 of N = 3 equals vehicle 0 of N = 1 from an equal Generator
    one = vehicle_generators(np.random.default_rng(4), 1)[0].standard_normal(4)
    three = vehicle_generators(np.random.default_rng(4), 3)[0].standard_normal(4)
    assert np.array_equal(one, three)


def test_bad_seeds_and_masks_are_clear_errors():
    with pytest.raises(ValueError, match="seed: got a sequence of 2, accepted: one seed per vehicle \\(3\\)"):
        VehicleNormals([1, 2], 3)
    shared = np.random.default_rng(0)
    with pytest.raises(ValueError, match="same Generator object"):
        VehicleNormals([shared, shared], 2)
    normals = VehicleNormals(0, 3)
    with pytest.raises(ValueError, match="one per True entry of mask \\(2\\)"):
        normals.reseed(np.array([True, False, True]), [1])
    with pytest.raises(ValueError, match="mask must have shape \\(3,\\)"):
        normals.reseed(np.ones(2, dtype=bool), [1, 2])
    with pytest.raises(ValueError, match="block_size"):
        VehicleNormals(0, 3, block_size=0)


def test_bit_generator_choice_seeds_each_vehicle_from_its_child_sequence():
    spawned = vehicle_generators(6, 3, np.random.SFC64)
    children = np.random.SeedSequence(6).spawn(3)
    for generator, child in zip(spawned, children, strict=True):
        assert isinstance(generator.bit_generator, np.random.SFC64)
        reference = np.random.Generator(np.random.SFC64(child))
        assert np.array_equal(generator.standard_normal(5), reference.standard_normal(5))
    listed = vehicle_generators([1, 2], 2, np.random.SFC64)
    assert np.array_equal(listed[1].standard_normal(3), np.random.Generator(np.random.SFC64(2)).standard_normal(3))
    # a given Generator keeps its own bit generator, and so do its spawned children
    assert all(isinstance(g.bit_generator, np.random.PCG64)
               for g in vehicle_generators(np.random.default_rng(1), 2, np.random.SFC64))
    assert isinstance(as_generator(3, np.random.SFC64).bit_generator, np.random.SFC64)
    assert np.array_equal(as_generator(3).standard_normal(4), np.random.default_rng(3).standard_normal(4))


def test_draws_are_read_only_views_and_tuple_shapes_fill_in_c_order():
    normals = VehicleNormals([21, 22], 2, block_size=16)
    flat = normals.draw(6)
    shaped = normals.draw((2, 3))
    expected = np.stack([np.random.default_rng(seed).standard_normal(12) for seed in (21, 22)])
    assert np.array_equal(flat, expected[:, :6]) and np.array_equal(shaped, expected[:, 6:].reshape(2, 2, 3))
    with pytest.raises(ValueError, match="read-only"):
        flat[0, 0] = 1.0
    with pytest.raises(ValueError, match="shape_per_vehicle must have sizes >= 0"):
        normals.draw((2, -1))
