"""Figures of the world: route plan view and excitation spectra (road, wind, bridge deck).

Functions take a matplotlib ``Axes`` and draw into it, so callers compose figures; nothing here picks a
backend or writes files (the ``kinetosis world`` command does, with Agg and an atomic write).
"""

from __future__ import annotations

import numpy as np
from kinetosis.envs.world.road import RoadProfile, iso8608_psd
from kinetosis.envs.world.route import Route
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from scipy import signal

COLOR_QUANTITIES = {
    "curvature": ("curvature", "curvature [1/m]", 1.0),
    "speed_limit": ("speed_limit", "speed limit [km/h]", 3.6),  # m/s -> km/h for display
}
"""``--color`` choice -> (RouteSample field, colour-bar label, display factor)."""


def plot_route_plan(ax: Axes, route: Route, color: str = "curvature", spacing: float = 1.0) -> None:
    """Plan view of ``route`` coloured by curvature [1/m] or speed limit [km/h]; bridge spans, start and end marked.

    Parameters
    ----------
    ax
        Axes to draw into.
    route
        The route.
    color
        ``"curvature"`` or ``"speed_limit"``.
    spacing
        Sampling step along the route [m].
    """
    if color not in COLOR_QUANTITIES:
        raise ValueError(f"color must be one of {tuple(COLOR_QUANTITIES)}, got {color!r}")
    field, label, factor = COLOR_QUANTITIES[color]
    s = np.linspace(0.0, route.length, max(2, int(np.ceil(route.length / spacing)) + 1))
    q = route.query(s)
    points = np.stack([q.x, q.y], axis=1)
    segments = np.stack([points[:-1], points[1:]], axis=1)
    value = factor * getattr(q, field)[:-1]
    cmap = "coolwarm" if color == "curvature" else "viridis"
    limit = np.abs(value).max() or 1.0
    lines = LineCollection(segments, cmap=cmap, linewidths=2.5)
    lines.set_array(value)
    lines.set_clim(*((-limit, limit) if color == "curvature" else (value.min(), value.max() + 1e-9)))
    ax.add_collection(lines)
    ax.figure.colorbar(lines, ax=ax, label=label)
    for index, span in enumerate(route.bridge_spans):
        on_span = (s >= span.start) & (s <= span.end)
        ax.plot(q.x[on_span], q.y[on_span], color="0.2", linewidth=7, alpha=0.25, solid_capstyle="butt",
                label=f"bridge: {span.name} ({span.length / 1000:.2f} km)" if index == 0 else None)
    if route.stop_positions.size:
        stops = route.query(route.stop_positions)
        ax.plot(stops.x, stops.y, "s", color="crimson", markersize=6, label="stop line")
    ax.plot(q.x[0], q.y[0], "o", color="green", markersize=9, label="start")
    ax.plot(q.x[-1], q.y[-1], "X", color="black", markersize=9, label="end")
    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    laps = f", {route.config.laps} laps" if route.config.laps > 1 else ""
    ax.set_title(f"{route.name}: {route.length / 1000:.2f} km{laps}")
    ax.legend(loc="best", fontsize="small")


def plot_road_psd(ax: Axes, profile: RoadProfile, length: float = 4000.0, spacing: float = 0.1) -> None:
    """Welch PSD of the profile's left track (mean over vehicles) against the ISO 8608 class lines (log-log).

    The profile is sampled from s = 0 over ``length`` [m] at ``spacing`` [m]; the lines are G_d(n) of every
    surface of the route (class geometric means or named-section equivalents).
    """
    surfaces = profile.surfaces
    s = np.arange(0.0, length, spacing)
    road = profile.sample(s)
    n, psd = signal.welch(road.z_left, fs=1.0 / spacing, nperseg=min(s.size, 8192), axis=-1)
    band = (n >= surfaces.band_low) & (n <= surfaces.band_high)
    # the harmonic-superposition spectrum is a set of lines: show it averaged in sixth-octave bands
    edges = np.geomspace(surfaces.band_low, surfaces.band_high, 6 * 8 + 1)
    which = np.digitize(n, edges) - 1
    mean_psd = psd.mean(axis=0)
    filled = [k for k in range(edges.size - 1) if np.any(which == k)]
    centres = np.sqrt(edges[:-1] * edges[1:])[filled]
    averaged = [mean_psd[which == k].mean() for k in filled]
    ax.loglog(centres, averaged, "o-", color="tab:blue", markersize=3, label="generated, left track (Welch, band mean)")
    for name in profile.route.surface_names:
        line = iso8608_psd(n[band], surfaces.reference_psd(name), surfaces.reference_spatial_frequency,
                           surfaces.waviness)
        ax.loglog(n[band], line, "--", label=f"ISO 8608 {name}")
    ax.set_xlabel("spatial frequency n [cycles/m]")
    ax.set_ylabel("G_d(n) [m³/(cycle/m)]")
    ax.set_title(f"road profile over the first {length / 1000:.1f} km")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")


def plot_wind_spectra(ax: Axes, storm: object) -> None:
    """N400/Kaimal turbulence PSDs (u, v, w) of a storm at the deck [(m/s)²/Hz] (envs.world.wind)."""
    from kinetosis.envs.world.wind import wind_spectrum

    frequency = np.geomspace(1e-3, 5.0, 300)
    for component in ("u", "v", "w"):
        ax.loglog(frequency, wind_spectrum(storm, frequency, component), label=component)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("S [(m/s)²/Hz]")
    ax.set_title(f"wind turbulence: {storm.name}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")


def plot_deck_spectra(ax: Axes, bridge: object, storm: object, position: float) -> None:
    """Deck-acceleration PSDs at arc position ``position`` [m] of the span (envs.world.bridge)."""
    from kinetosis.envs.world.bridge import deck_motion_spectra

    frequency = np.geomspace(5e-3, 2.0, 400)
    spectra = deck_motion_spectra(bridge, storm, frequency, position=position, quantity="acceleration")
    units = {"lateral": "(m/s²)²/Hz", "vertical": "(m/s²)²/Hz", "roll": "(rad/s²)²/Hz"}
    for family, psd in spectra.items():
        if np.any(psd > 0):
            ax.loglog(frequency, psd, label=f"{family} [{units[family]}]")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("acceleration PSD")
    ax.set_title(f"deck motion at s = {position:.0f} m of the span, storm {storm.name}")
    ax.grid(True, which="both", alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize="small")
