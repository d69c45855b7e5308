"""`kinetosis export-motion`: files reload to the cue, the cue follows from the poses, fidelity = comfort lib."""

import json

import numpy as np
import pytest
from kinetosis.envs.comfort import metrics
from kinetosis.envs.comfort.weighting import weight
from kinetosis.envs.occupants.washout import DOFS, classical_washout, load_simulator
from kinetosis.training.analyze import read_drive_csv
from kinetosis.training.cli import main
from kinetosis.training.export_motion import MOTION_COLUMNS, occupant_signals
from scipy.spatial.transform import Rotation

G = 9.81
FS = 50.0
DURATION = 40.0


def write_drive(path, surge_step=0.8):
    """analyze-format drive: dynamic specific force (m/s²) and angular accelerations (rad/s²)."""
    t = np.arange(round(DURATION * FS)) / FS
    columns = {
        "time": t,
        "seat_x": surge_step * (t >= 2.0) + 0.3 * np.sin(2 * np.pi * 0.8 * t),
        "seat_y": 0.6 * np.sin(2 * np.pi * 0.15 * t),
        "seat_z": 0.5 * np.sin(2 * np.pi * 1.5 * t) + 0.2 * np.sin(2 * np.pi * 4.0 * t),
        "seat_roll": 0.4 * np.sin(2 * np.pi * 0.9 * t),
        "seat_pitch": 0.3 * np.cos(2 * np.pi * 1.2 * t),
    }
    np.savetxt(path, np.column_stack(list(columns.values())), delimiter=",", header=",".join(columns),
               comments="", fmt="%.17g")
    return columns


def read_motion(folder):
    table = np.loadtxt(folder / "motion.csv", delimiter=",", skiprows=1)
    with open(folder / "motion.csv") as stream:
        assert tuple(stream.readline().strip().split(",")) == MOTION_COLUMNS
    return {name: table[:, index] for index, name in enumerate(MOTION_COLUMNS)}


def test_export_reloads_to_the_cue_and_the_cue_follows_from_the_poses(tmp_path, capsys):
    columns = write_drive(tmp_path / "drive.csv")
    out = tmp_path / "motion"
    assert main(["export-motion", str(tmp_path / "drive.csv"), "--simulator", "generic_hexapod", "--out",
                 str(out)]) == 0
    motion = read_motion(out)
    head = json.loads((out / "motion.json").read_text())
    assert head["fs_hz"] == pytest.approx(FS) and head["scale"] == 1.0 and head["units"]["surge"] == "m"
    assert head["limits"]["surge"]["excursion"] == 0.25 and head["units"]["cue_fz"] == "m/s^2"

    # the inputs: dynamic columns + g on z; ω the trapezoidal integral of the angular accelerations from rest
    record = read_drive_csv(tmp_path / "drive.csv")
    force, omega = occupant_signals(record, "seat")
    alpha = np.stack([columns["seat_roll"], columns["seat_pitch"], np.zeros_like(columns["time"])], axis=1)
    trapezoid = np.concatenate([np.zeros((1, 3)), np.cumsum(0.5 * (alpha[1:] + alpha[:-1]) / FS, axis=0)])
    np.testing.assert_allclose(omega, trapezoid, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(force[:, 2], columns["seat_z"] + G)
    # the same inputs through the library: the file holds the cue and the poses to the last bit
    result = classical_washout(force, omega, record.fs_hz, load_simulator("generic_hexapod"))
    cue = np.stack([motion[name] for name in ("cue_fx", "cue_fy", "cue_fz")], axis=1)
    np.testing.assert_array_equal(cue, result.cue_specific_force)
    np.testing.assert_array_equal(np.stack([motion[dof] for dof in DOFS], axis=1), result.pose)

    # independent: the reloaded cue and poses are one motion. The platform acceleration a = R cue − g e_z
    # (R = R_z R_y R_x of the file's angles) double-integrates (trapezoidal, as Tustin's 1/s²) to the file's
    # positions: x[n+1] − 2 x[n] + x[n−1] = dt² (a[n+1] + 2 a[n] + a[n−1]) / 4
    position = np.stack([motion["surge"], motion["sway"], motion["heave"]], axis=1)
    euler = np.stack([motion["yaw"], motion["pitch"], motion["roll"]], axis=1)
    acceleration = Rotation.from_euler("ZYX", euler).apply(cue) - [0.0, 0.0, G]
    second_difference = (position[2:] - 2 * position[1:-1] + position[:-2]) * FS**2
    trapezoid = (acceleration[2:] + 2 * acceleration[1:-1] + acceleration[:-2]) / 4
    np.testing.assert_allclose(second_difference, trapezoid, rtol=0, atol=1e-6 * np.abs(acceleration).max())

    printed = capsys.readouterr().out
    assert "surge  excursion" in printed and "wrote motion.csv, motion.json" in printed


def test_cue_fidelity_agrees_with_the_comfort_library(tmp_path):
    columns = write_drive(tmp_path / "drive.csv")
    out = tmp_path / "motion"
    main(["export-motion", str(tmp_path / "drive.csv"), "--simulator", "generic_hexapod", "--out", str(out)])
    motion = read_motion(out)
    fidelity = json.loads((out / "motion.json").read_text())["cue_fidelity"]
    for axis, comfort_weighting, static in (("x", "Wd", 0.0), ("y", "Wd", 0.0), ("z", "Wk", G)):
        for label, signal in (("vehicle", columns[f"seat_{axis}"]), ("cue", motion[f"cue_f{axis}"] - static)):
            comfort = weight(signal, FS, comfort_weighting, method="iir")
            sickness = weight(signal, FS, "Wf", method="iir")
            entry = fidelity[axis][label]
            assert entry["comfort_rms"] == pytest.approx(float(metrics.rms(comfort)), rel=1e-9)
            assert entry["wf_rms"] == pytest.approx(float(metrics.rms(sickness)), rel=1e-9)
            assert entry["msdv"] == pytest.approx(float(metrics.msdv(sickness, FS)), rel=1e-9)
        assert fidelity[axis]["ratio"]["msdv"] == pytest.approx(fidelity[axis]["cue"]["msdv"]
                                                                / fidelity[axis]["vehicle"]["msdv"])


def test_over_limit_drive_is_a_clear_error_and_auto_scale_fits(tmp_path, capsys):
    write_drive(tmp_path / "hard.csv", surge_step=6.0)  # 0.6 g sustained
    out = tmp_path / "motion"
    code = main(["export-motion", str(tmp_path / "hard.csv"), "--simulator", "generic_hexapod", "--out", str(out)])
    assert code == 2
    error = capsys.readouterr().err
    assert "surge excursion reaches" in error and "beyond the limit ±0.25 m" in error and "--scale auto" in error
    assert not out.exists()

    assert main(["export-motion", str(tmp_path / "hard.csv"), "--simulator", "generic_hexapod", "--out", str(out),
                 "--scale", "auto"]) == 0
    head = json.loads((out / "motion.json").read_text())
    assert 0.0 < head["scale"] < 1.0 and head["scale_request"] == "auto"
    motion = read_motion(out)
    for dof in ("surge", "sway", "heave", "roll", "pitch", "yaw"):
        assert np.abs(motion[dof]).max() <= head["limits"][dof]["excursion"]
        assert all(entry["utilisation"] <= 1.0 for entry in head["peaks"][dof].values())


def test_bad_scale_argument_is_rejected(tmp_path, capsys):
    write_drive(tmp_path / "drive.csv")
    with pytest.raises(SystemExit):
        main(["export-motion", str(tmp_path / "drive.csv"), "--simulator", "generic_hexapod", "--scale", "big"])
    assert "--scale must be 'auto' or a number > 0" in capsys.readouterr().err
