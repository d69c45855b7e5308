"""Aerodynamic coefficients (tables, interpolation, symmetry) and the bus report's load formulas."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kinetosis.envs.config import ConfigError, load_yaml, shipped_config
from kinetosis.envs.world.aero import AeroCoefficients, aero_loads, interpolate_coefficients, load_aero

COACH = load_aero("coach")
CAR = load_aero("car")

# Bus parameters from spec bus13dof.md (notation list of the report)
BUS = dict(frontal_area=8.23, wheelbase=8.375, cog_to_front_axle=4.4103, cog_height=1.1725, cog_above_roll_axis=0.6645)


def test_shipped_tables_follow_the_spec_shape():
    grid = np.asarray(COACH.yaw_angle_deg)
    assert 0.4 <= COACH.drag[0] <= 0.6  # C_d(0) ≈ 0.5
    assert 4.0 <= COACH.side[-1] <= 5.0  # C_s(90°) ≈ 4–5
    assert 1.0 <= max(COACH.lift) <= 1.5
    assert 30 <= grid[int(np.argmax(COACH.yaw))] <= 50  # C_Y peaks at 30–50°
    slope = np.asarray(COACH.side)[grid <= 35] / np.maximum(grid[grid <= 35], 1)
    assert np.allclose(slope[1:], slope[1], rtol=0.05)  # ≈ linear up to 35°
    assert 0.26 <= CAR.drag[0] <= 0.32


def test_interpolation_reproduces_table_points_and_is_linear_between():
    grid = np.deg2rad(COACH.yaw_angle_deg)
    assert np.allclose(interpolate_coefficients(COACH, grid), COACH.table)
    midpoints = 0.5 * (grid[1:] + grid[:-1])
    assert np.allclose(interpolate_coefficients(COACH, midpoints), 0.5 * (COACH.table[1:] + COACH.table[:-1]))


@settings(max_examples=50, deadline=None)
@given(st.floats(-np.pi, np.pi))
def test_continuation_symmetries(yaw):
    c = interpolate_coefficients(COACH, np.array(yaw))
    mirrored = interpolate_coefficients(COACH, np.array(-yaw))
    # left/right mirror: C_d, C_l, C_P even; C_s, C_R, C_Y odd
    assert np.allclose(mirrored, c * np.array([1, -1, 1, -1, 1, -1]), atol=1e-12)
    behind = interpolate_coefficients(COACH, np.array(np.pi - yaw))
    # fore-aft mirror: C_d, C_P, C_Y change sign, C_s, C_l, C_R keep it
    assert np.allclose(behind, c * np.array([-1, 1, 1, 1, -1, -1]), atol=1e-12)


def test_interpolation_is_batched_over_any_shape():
    yaw = np.random.default_rng(0).uniform(-4, 4, size=(5, 7))
    assert interpolate_coefficients(CAR, yaw).shape == (5, 7, 6)
    assert np.allclose(interpolate_coefficients(CAR, yaw), interpolate_coefficients(CAR, yaw + 2 * np.pi))


def test_loads_match_the_report_formulas_by_hand():
    # β_w = 35°, V_rel = 30 m/s, ρ = 1.25: C = (0.62, 3.5, 0.72, 0.836, 0.06, 0.24) from the coach table
    q = 0.5 * 1.25 * 30.0**2  # 562.5 Pa
    qa, qal = q * 8.23, q * 8.23 * 8.375
    c_d, c_s, c_l, c_r, c_p, c_y = 0.62, 3.5, 0.72, 0.836, 0.06, 0.24
    arm = (4.4103 - 8.375 / 2) / 8.375
    expected = [
        qa * c_d,
        qa * c_s,
        qa * c_l,
        -qal * (c_r + (1.1725 - 0.6645) / 8.375 * c_s),
        -qal * (c_p + arm * c_l - 1.1725 / 8.375 * c_d),
        qal * (c_y - arm * c_s),
    ]
    coefficients = interpolate_coefficients(COACH, np.deg2rad(35.0))
    loads = aero_loads(coefficients, np.array(30.0), 1.25, **BUS)
    assert loads == pytest.approx(expected, rel=1e-12)
    assert loads[1] == pytest.approx(16204.2, rel=1e-4)  # ½ · 1.25 · 900 · 8.23 · 3.5 N


def test_loads_scale_with_dynamic_pressure_and_batch():
    yaw = np.deg2rad(np.array([[10.0, 50.0], [-70.0, 120.0]]))
    speed = np.array([[10.0, 20.0], [30.0, 40.0]])
    loads = aero_loads(interpolate_coefficients(COACH, yaw), speed, 1.25, **BUS)
    assert loads.shape == (2, 2, 6)
    unit = aero_loads(interpolate_coefficients(COACH, yaw), np.ones_like(speed), 1.25, **BUS)
    assert np.allclose(loads, unit * speed[..., None] ** 2)


def test_bad_geometry_is_rejected_by_name():
    with pytest.raises(ValueError, match="frontal_area"):
        aero_loads(np.zeros(6), np.array(1.0), 1.25, **{**BUS, "frontal_area": 0.0})


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: d.update(yaw_angle_deg=[0, 20, 10, 30, 35, 40, 50, 60, 70, 80, 90]), "increase strictly"),
        (lambda d: d.update(drag=d["drag"][:-1]), "drag has 10 values"),
        (lambda d: d.update(side=[0.1] + d["side"][1:]), "side must be 0 at 0 degrees"),
        (lambda d: d.update(drag=d["drag"][:-1] + [0.1]), "drag must be 0 at 90 degrees"),
        (lambda d: d.update(sidee=d.pop("side")), "sidee"),
    ],
)
def test_invalid_tables_are_clear_errors(tmp_path, edit, message):
    import yaml

    data = yaml.safe_load(shipped_config("aero", "coach.yaml").read_text(encoding="utf-8"))
    data = {key: value["value"] if isinstance(value, dict) else value for key, value in data.items()}
    edit(data)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
    with pytest.raises(ConfigError, match=message):
        load_yaml(path, AeroCoefficients)
