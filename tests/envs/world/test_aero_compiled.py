"""The compiled relative-wind loads against interpolate_coefficients + aero_loads (numpy), to the bit."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinetosis.envs.world.aero import aero_loads, interpolate_coefficients, load_aero, relative_wind_loads

GEOMETRY = (8.1, 6.0, 3.6, 1.4, 0.55)  # A [m²], L, l_f, h_CoG, Δh [m]: coach-like, the arms non-trivial


def numpy_path(coefficients, yaw, speed):
    return aero_loads(interpolate_coefficients(coefficients, yaw), speed, 1.225, *GEOMETRY)


@pytest.mark.parametrize("name", ["coach", "car"])
def test_relative_wind_loads_equal_the_numpy_path_on_grid_points_and_folds(name):
    coefficients = load_aero(name)
    grid = np.deg2rad(np.asarray(coefficients.yaw_angle_deg))
    # the table's grid, mirrored, folded from behind and a lap away; the folding edges 0, ±90, ±180 degrees
    yaw = np.concatenate([grid, -grid, np.pi - grid, grid - np.pi, grid + 2 * np.pi, grid - 4 * np.pi,
                          np.deg2rad([0.0, 90.0, -90.0, 180.0, -180.0, 270.0]), np.linspace(-7.0, 7.0, 2001)])
    speed = np.linspace(0.0, 45.0, yaw.size)
    np.testing.assert_array_equal(relative_wind_loads(coefficients, yaw, speed, 1.225, *GEOMETRY),
                                  numpy_path(coefficients, yaw, speed), strict=True)


@settings(max_examples=50, deadline=None)
@given(yaw=st.lists(st.floats(-20.0, 20.0), min_size=1, max_size=24), speed=st.floats(0.0, 60.0),
       rows=st.integers(1, 3))
def test_relative_wind_loads_equal_the_numpy_path_for_any_shape(yaw, speed, rows):
    coefficients = load_aero("coach")
    yaw_angle = np.tile(np.array(yaw), (rows, 1))
    relative_speed = np.full(yaw_angle.shape, speed)
    np.testing.assert_array_equal(relative_wind_loads(coefficients, yaw_angle, relative_speed, 1.225, *GEOMETRY),
                                  numpy_path(coefficients, yaw_angle, relative_speed), strict=True)


def test_relative_wind_loads_name_a_bad_geometry():
    with pytest.raises(ValueError, match="frontal_area must be > 0"):
        relative_wind_loads(load_aero("coach"), np.zeros(2), np.ones(2), 1.225, 0.0, *GEOMETRY[1:])
