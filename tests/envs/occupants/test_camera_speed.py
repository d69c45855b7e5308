"""The fast cached path of the eye camera against the exact ray cast (shares_exact) and against its own grid."""

from __future__ import annotations

import numpy as np
import pytest
from kinetosis.envs.occupants.cabin import load_cabin
from kinetosis.envs.occupants.camera import (
    EyeCamera,
    VehiclePose,
    VisionQuantisation,
    WorldConfig,
    classify_world,
)


def random_poses(rng: np.random.Generator, n: int, radius: float = 900.0) -> VehiclePose:
    """Poses up to ``radius`` from the wall centre, with attitudes up to ±2° and CoG heights of cars.

    Within ~100 m of the 1 km wall the horizon share changes fast with distance, so the 10 m distance step
    there moves it by tens of percent: the quantisation is meant for the inside of the circle.
    """
    distance, bearing = radius * np.sqrt(rng.uniform(0.0, 1.0, n)), rng.uniform(-np.pi, np.pi, n)
    return VehiclePose(x=distance * np.cos(bearing), y=distance * np.sin(bearing),
                       heading=rng.uniform(-np.pi, np.pi, n), roll=rng.uniform(-0.035, 0.035, n),
                       pitch=rng.uniform(-0.035, 0.035, n), cog_height=rng.uniform(0.45, 0.8, n))


@pytest.mark.parametrize("name", ["saloon", "pod"])
def test_on_the_quantisation_grid_the_fast_path_equals_the_full_ray_cast(name):
    """At poses and gazes that are exact multiples of the steps, quantisation does nothing: shares == exact."""
    cabin = load_cabin(name)
    camera = EyeCamera(cabin)
    q = camera.quantisation
    rng = np.random.default_rng(11)
    n, m = 12, len(cabin.seats)
    # the key's frame puts the vehicle on the +x axis: choose poses there so no rotation of the world is needed
    pose = VehiclePose(x=q.distance * rng.integers(0, 150, n).astype(float), y=np.zeros(n),
                       heading=q.bearing * rng.integers(-180, 180, n), roll=q.attitude * rng.integers(-4, 5, n),
                       pitch=q.attitude * rng.integers(-4, 5, n), cog_height=q.height * rng.integers(22, 40, n))
    yaw = q.gaze * rng.integers(-10, 11, (n, m))
    pitch = q.gaze * rng.integers(-3, 20, (n, m))
    fast = camera.shares(np.arange(m), yaw, pitch, pose)
    exact = camera.shares_exact(np.arange(m), yaw, pitch, pose)
    # a ray exactly on a label boundary may round either way between the two rotation orders: allow one pixel
    one_pixel = 100.0 / camera.rays.shape[0]
    assert np.abs(fast - exact).max() <= one_pixel + 1e-9
    assert np.mean(np.abs(fast - exact) > 1e-9) < 0.02


@pytest.mark.parametrize("name", ["saloon", "pod"])
def test_off_the_grid_the_shares_stay_within_the_quantisation_error(name):
    """Random poses and gazes: the default steps (2° gaze, 0.5° attitude, 1° bearing, 10 m, 2 cm) move the shares
    by well under a percentage point on average and by at most a few pixel rows/columns' worth."""
    cabin = load_cabin(name)
    rng = np.random.default_rng(3)
    n, m = 16, len(cabin.seats)
    pose = random_poses(rng, n)
    yaw, pitch = rng.uniform(-0.3, 0.3, (n, m)), rng.uniform(-0.1, 0.7, (n, m))
    camera = EyeCamera(cabin)
    exact = camera.shares_exact(np.arange(m), yaw, pitch, pose)
    error = np.abs(camera.shares(np.arange(m), yaw, pitch, pose) - exact)
    # a 1° shift of the image (half the gaze step) is 1.5 columns of 64 and 1.1 rows of 48: ~5 % of the image
    # where a window edge crosses the whole frame; measured: mean 0.1-0.8 pp, max about 4.2 pp
    assert error.mean() < 1.0
    assert error.max() < 6.0
    finer = EyeCamera(cabin, quantisation=VisionQuantisation(gaze=float(np.radians(0.5))))
    finer_error = np.abs(finer.shares(np.arange(m), yaw, pitch, pose) - exact)
    assert finer_error.mean() < error.mean()  # the error is the quantisation's: a finer step shrinks it


def test_band_classification_equals_the_wall_intersection_for_every_ray():
    """The elevation band of the fast path is a bound: rays outside it get the label classify_world gives."""
    rng = np.random.default_rng(8)
    world = WorldConfig()
    azimuth, elevation = rng.uniform(-np.pi, np.pi, 20000), rng.uniform(-0.1, 0.1, 20000)
    directions = np.stack([np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth),
                           np.sin(elevation)], -1)
    for eye in ([0.0, 0.0, 1.2], [990.0, 0.0, 1.2], [1500.0, 300.0, 3.0], [0.0, 400.0, 12.0]):
        eye = np.array(eye)
        exact = classify_world(eye, directions, world)
        nearest = abs(world.wall_radius - np.hypot(eye[0], eye[1]))
        tan_elevation = directions[:, 2] / np.hypot(directions[:, 0], directions[:, 1])
        above = tan_elevation > abs(world.wall_height - eye[2]) / nearest
        below = tan_elevation < -eye[2] / nearest
        assert np.all(exact[above] == 0)  # SKY
        assert np.all(exact[below] == 2)  # GROUND
        if nearest > 500.0:  # the band is thin where the wall is far: most rays never need it
            assert (above | below).mean() > 0.8


def test_shares_are_deterministic_across_cache_states_and_batch_order():
    cabin = load_cabin("saloon")
    rng = np.random.default_rng(4)
    n, m = 30, len(cabin.seats)
    pose = random_poses(rng, n)
    yaw, pitch = rng.uniform(-0.3, 0.3, (n, m)), rng.uniform(0.0, 0.7, (n, m))
    warm = EyeCamera(cabin)
    warm.shares(np.arange(m), np.zeros((n, m)), np.zeros((n, m)), pose)  # fill the cache with other keys
    order = rng.permutation(n)
    shuffled = VehiclePose(**{field: getattr(pose, field)[order] for field in
                              ("x", "y", "heading", "roll", "pitch", "cog_height")})
    first = EyeCamera(cabin).shares(np.arange(m), yaw, pitch, pose)
    np.testing.assert_array_equal(warm.shares(np.arange(m), yaw[order], pitch[order], shuffled), first[order])
