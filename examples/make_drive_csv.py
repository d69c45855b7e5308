"""Write ``examples/drive.csv``: a synthetic 90-s bus ride for ``kinetosis analyze examples/drive.csv``.

The ride is a sum of known parts, so the report can be read against them: body bounce at 1.3 Hz and
road roughness (band-limited noise, 2-8 Hz) on the vertical axes, a slow 0.2 Hz heave (a floating
bridge), lateral acceleration of curves at 0.125 Hz, fore-aft speed changes at 0.05 Hz, and roll and
pitch angular accelerations at 1.1 and 1.6 Hz. Units: s, m/s², rad/s². Same seed, same file.

Usage: ``python examples/make_drive_csv.py [--out examples/drive.csv] [--seed 2631]``
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from scipy.signal import butter, sosfiltfilt

FS_HZ = 40.0
DURATION_S = 90.0


def tone(t: np.ndarray, rms_value: float, frequency_hz: float, phase_rad: float = 0.0) -> np.ndarray:
    """Sine of the given r.m.s. amplitude."""
    return np.sqrt(2.0) * rms_value * np.sin(2.0 * np.pi * frequency_hz * t + phase_rad)


def roughness(rng: np.random.Generator, n: int, rms_value: float) -> np.ndarray:
    """Gaussian noise band-limited to 2-8 Hz (4th-order Butterworth, zero phase), scaled to ``rms_value``."""
    band = sosfiltfilt(butter(4, (2.0, 8.0), btype="bandpass", fs=FS_HZ, output="sos"), rng.normal(size=n))
    return rms_value * band / np.sqrt(np.mean(band**2))


def drive(seed: int) -> dict[str, np.ndarray]:
    """Columns of the example ride, keyed by CSV header."""
    rng = np.random.default_rng(seed)
    t = np.arange(round(DURATION_S * FS_HZ)) / FS_HZ
    n = t.size
    heave = tone(t, 0.35, 0.2)
    return {
        "time": t,
        "seat_x": tone(t, 0.5, 0.05) + roughness(rng, n, 0.08),
        "seat_y": tone(t, 0.9, 0.125) + roughness(rng, n, 0.10),
        "seat_z": heave + tone(t, 0.45, 1.3) + roughness(rng, n, 0.30),
        "seat_roll": tone(t, 0.30, 1.1),
        "seat_pitch": tone(t, 0.20, 1.6, 0.7),
        "floor_z": heave + tone(t, 0.40, 1.3) + roughness(rng, n, 0.45),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n", 1)[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).with_name("drive.csv"))
    parser.add_argument("--seed", type=int, default=2631)
    args = parser.parse_args()
    columns = drive(args.seed)
    data = np.column_stack(list(columns.values()))
    np.savetxt(args.out, data, delimiter=",", header=",".join(columns), comments="", fmt="%.5f")
    print(f"wrote {args.out} ({data.shape[0]} rows, {args.out.stat().st_size / 1024:.0f} kB)")


if __name__ == "__main__":
    main()
