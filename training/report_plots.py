"""Figures of the ``kinetosis analyze`` report, rendered off-screen (matplotlib Agg) to PNG bytes."""

from __future__ import annotations

import io
import math

import numpy as np
from kinetosis.envs.comfort import metrics
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

MAX_POINTS_PER_LINE = 4000  # longer signals are plotted every k-th sample (the statistics use all samples)


def _plotted(signal: np.ndarray, fs: float) -> tuple[np.ndarray, np.ndarray]:
    """(time in s, samples), thinned to at most :data:`MAX_POINTS_PER_LINE` points."""
    stride = max(1, math.ceil(signal.size / MAX_POINTS_PER_LINE))
    return np.arange(0, signal.size, stride) / fs, signal[::stride]


def render_drive_report(analysis) -> bytes:
    """PNG of a drive analysis: k-scaled weighted signals, and running total values against Annex C bands.

    Parameters
    ----------
    analysis : kinetosis.training.analyze.DriveAnalysis
        Weighted signals, factors and the report (whose ``running_rms`` entry sets τ and the method).

    Returns
    -------
    bytes
        The PNG file's content.
    """
    fs = analysis.fs_hz
    running = analysis.report["running_rms"]
    figure = Figure(figsize=(10, 7), dpi=100, layout="constrained")
    FigureCanvasAgg(figure)
    signal_axes, rms_axes = figure.subplots(2, 1, sharex=True)

    for axis_name, a_w in analysis.weighted.items():
        factor = analysis.factors[axis_name]
        time_s, values = _plotted(factor.k * a_w, fs)
        signal_axes.plot(time_s, values, linewidth=0.6, label=f"{axis_name} ({factor.weighting}, k = {factor.k:g})")
    signal_axes.set_ylabel("k · weighted acceleration (m/s²)")
    signal_axes.set_title("Frequency-weighted signals (ISO 2631-1), scaled by their multiplying factor k")
    signal_axes.legend(loc="upper right", fontsize="small", ncol=3)

    mean_squares = {
        axis_name: analysis.factors[axis_name].k ** 2
        * metrics.running_mean_square(a_w, fs, tau=running["tau_s"], method=running["method"])
        for axis_name, a_w in analysis.weighted.items()
    }
    groups = {location: [name for name in mean_squares if name.startswith(f"{location}_")]
              for location in metrics.LOCATIONS}
    groups = {location: names for location, names in groups.items() if names}
    if len(groups) > 1:
        groups["overall"] = list(mean_squares)
    top = 0.0
    for label, names in groups.items():
        total = np.sqrt(sum(mean_squares[name] for name in names))  # ISO 2631-1 eq. 9 on running values
        time_s, values = _plotted(total, fs)
        rms_axes.plot(time_s, values, linewidth=1.4 if label == "overall" else 0.9, label=f"{label} a_v")
        top = max(top, float(total.max()))
    upper_limit = max(1.15 * top, 0.4)
    for band_label, lower, _ in metrics.COMFORT_BANDS[1:]:
        if lower < upper_limit:
            rms_axes.axhline(lower, color="0.5", linestyle="--", linewidth=0.7)
            rms_axes.text(0.0, lower, f" {band_label} ≥ {lower:g}", fontsize="x-small", color="0.35",
                          va="bottom", transform=rms_axes.get_yaxis_transform())
    rms_axes.set_ylim(0.0, upper_limit)
    rms_axes.set_xlabel("time (s)")
    rms_axes.set_ylabel("running total value (m/s²)")
    rms_axes.set_title(
        f"Running r.m.s. ({running['method']}, τ = {running['tau_s']:g} s) against ISO 2631-1 Annex C band edges"
    )
    rms_axes.legend(loc="upper right", fontsize="small")

    buffer = io.BytesIO()
    figure.savefig(buffer, format="png")
    return buffer.getvalue()
