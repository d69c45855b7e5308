"""``kinetosis case-study A|B|C --quick``: outputs, their shape, and relations the model fixes independently."""

from __future__ import annotations

import csv

import numpy as np
import pytest
from kinetosis.envs.config import ConfigError
from kinetosis.envs.sickness.salter import combined_component, load_salter_weights, vision_component
from kinetosis.training.case_studies import TABLE_COLUMNS, HeadGrid, load_case_study, study_setup
from kinetosis.training.cli import main

QUICK_ROWS = {"A": 2, "B": 4, "C": 2}


@pytest.fixture(scope="module")
def quick_outputs(tmp_path_factory):
    """Every study's --quick run through the console entry point, from a fresh folder."""
    outputs = {}
    for study in ("A", "B", "C"):
        out = tmp_path_factory.mktemp(f"case_{study}") / "out"
        assert main(["case-study", study, "--out", str(out), "--quick"]) == 0
        with open(out / "table.csv", newline="") as stream:
            outputs[study] = (out, list(csv.DictReader(stream)))
    return outputs


@pytest.mark.parametrize("study", ["A", "B", "C"])
def test_quick_run_writes_table_and_figure(quick_outputs, study):
    out, rows = quick_outputs[study]
    assert sorted(path.name for path in out.iterdir()) == ["figure.png", "table.csv", "table.md"]  # no temp files
    assert (out / "figure.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(rows) == QUICK_ROWS[study]
    assert tuple(rows[0]) == TABLE_COLUMNS
    for row in rows:
        numbers = [float(row[column]) for column in ("misc_final", "svc_msi_final_pct", "sky_pct", "horizon_pct",
                                                      "ground_pct", "obscuration_pct", "path_in_view_pct")]
        assert np.all(np.isfinite(numbers))
        assert float(row["misc_final"]) > 0.0  # the car moved: Wf-weighted seat motion is never exactly zero
        shares = sum(float(row[f"{name}_pct"]) for name in ("sky", "horizon", "ground", "obscuration"))
        assert shares == pytest.approx(100.0, abs=1e-9)
    markdown = (out / "table.md").read_text()
    assert markdown.count("\n| ") == QUICK_ROWS[study] + 1  # header row and one row per condition


def test_same_seat_conditions_share_the_motion_and_differ_only_by_vision(quick_outputs):
    """C: both displays are read from one seat, so the SVC (motion only) is identical; B: An = 1 can only add the
    horizon term to V_c (eq. 11, horizon weight ≥ 0), so its MISC is never above the same seat's with An."""
    _, display_rows = quick_outputs["C"]
    assert display_rows[0]["svc_msi_final_pct"] == display_rows[1]["svc_msi_final_pct"]
    _, pod_rows = quick_outputs["B"]
    by_name = {row["condition"]: float(row["misc_final"]) for row in pod_rows}
    for facing in ("forward", "rearward"):
        assert by_name[f"{facing} facing, An = 1"] <= by_name[f"{facing} facing, with An"] + 1e-12


def test_full_obscuration_hits_the_denominator_floor_as_specified(quick_outputs):
    """A reader who sees only the cabin (o = 100 %) has V_c = −100 with the original weights, so eq. 12's
    denominator V_c + 100 is 0 and the floor (1) acts: VA_c = A_c. Checked from the model's own functions."""
    weights = load_salter_weights("salter_original")
    shares = np.array([0.0, 0.0, 0.0, 100.0])
    assert combined_component(0.3, vision_component(shares, 1.0, weights), weights) == pytest.approx(0.3)
    _, display_rows = quick_outputs["C"]
    low = next(row for row in display_rows if row["condition"] == "low display")
    high = next(row for row in display_rows if row["condition"] == "high display")
    assert float(low["obscuration_pct"]) > float(high["obscuration_pct"])
    assert float(low["misc_final"]) > float(high["misc_final"])  # same motion, worse view → more MISC


def test_rows_of_a_cabin_grid_move_differently():
    """A: the head grid expands into one condition per (x, y), each with its own motion point."""
    config = load_case_study("A")
    setup = study_setup(config, quick=False)
    grid = config.grid
    assert len(setup.conditions) == len(grid.x) * len(grid.y)
    assert len({condition.seat for condition in setup.conditions}) == len(setup.conditions)


def test_head_grid_interpolates_the_h_point_height_between_its_anchors():
    grid = HeadGrid(x=[0.1, -0.35, -0.8, -1.0], y=[0.0], z_at_x=((0.1, -0.02), (-0.8, 0.03)))
    np.testing.assert_allclose(grid.h_points()[:, 2], [-0.02, 0.005, 0.03, 0.03])  # linear, held beyond


def test_bad_study_and_bad_keys_are_clear_errors(tmp_path, capsys):
    assert main(["case-study", "D", "--out", str(tmp_path / "none"), "--quick"]) == 2
    assert "D" in capsys.readouterr().err
    assert not (tmp_path / "none").exists()
    broken = tmp_path / "broken.yaml"
    broken.write_text(load_case_study("C").model_dump_json().replace('"speed_kmh"', '"speed_kph"'))
    with pytest.raises(ConfigError, match="speed_kph"):
        load_case_study(broken)
