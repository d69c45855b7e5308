"""render_spectra: a PNG for any number of axes, short records and an axis without any power."""

import io

import numpy as np
import pytest
from kinetosis.envs.comfort.spectra import occupant_spectra
from kinetosis.training.spectra_plots import render_spectra
from matplotlib.image import imread

FS = 100.0
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
AXES = {"seat_x": "Wd", "seat_y": "Wd", "seat_z": "Wk", "seat_roll": "We", "backrest_x": "Wc", "floor_z": "Wk",
        "seat_pitch": "We"}


def spectra_of(n_axes, n_samples, zero_axis=None):
    rng = np.random.default_rng(7)
    names = dict(list(AXES.items())[:n_axes])
    signals = {axis: rng.standard_normal(n_samples) for axis in names}
    if zero_axis is not None:
        signals[zero_axis] = np.zeros(n_samples)
    return occupant_spectra(signals, FS, names)


@pytest.mark.parametrize(("n_axes", "rows", "columns"), [(1, 1, 1), (7, 3, 3)])
def test_one_panel_per_axis_in_rows_of_three(n_axes, rows, columns):
    png = render_spectra(spectra_of(n_axes, 3000), "test drive")
    assert png[:8] == PNG_SIGNATURE
    height, width, _ = imread(io.BytesIO(png)).shape
    # figure size (4.2 · columns + 0.6) × (3 · rows + 1) inches at 100 dpi
    assert (width, height) == (round(100 * (4.2 * columns + 0.6)), 100 * (3 * rows + 1))


def test_short_record_and_an_axis_without_power_still_render():
    png = render_spectra(spectra_of(2, 600, zero_axis="seat_y"), "6-s record")
    assert png[:8] == PNG_SIGNATURE
