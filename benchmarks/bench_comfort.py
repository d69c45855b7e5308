"""Accuracy and streaming cost of the ISO 2631-1 weighting filters at environment scale.

Prints (1) the accuracy table of :func:`design_weighting` (max relative magnitude error at the
third-octave band centres ≤ fs/5 / ≤ fs/3, in %), and (2) the throughput of :class:`WeightingFilter`
for 256 vehicles × 8 channels at fs = 200 Hz fed in 0.1-s chunks (20 samples), against one
``scipy.signal.sosfilt`` call over the same whole record (2048 × T), as medians over repeats, with their
ratio (target ≤ 2). Run: ``.venv/bin/python benchmarks/bench_comfort.py [--seconds 10 --repeats 5]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.signal
from kinetosis.envs.comfort.weighting import (
    WeightingFilter,
    accuracy_table,
    design_weighting,
    format_accuracy_table,
)

N_VEHICLES, N_CHANNELS, FS_HZ, CHUNK_SAMPLES = 256, 8, 200.0, 20


def median_seconds(run, repeats: int) -> float:
    """Median wall time (s) of ``run()`` over ``repeats`` calls, after one warm-up call."""
    run()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated record length in s")
    parser.add_argument("--repeats", type=int, default=5, help="timed repeats per figure")
    parser.add_argument("--weighting", default="Wk", help="weighting to stream")
    args = parser.parse_args()

    print("Accuracy of design_weighting, max |H_digital|/|W_analog| - 1 in %, bands <= fs/5 / <= fs/3:")
    print(format_accuracy_table(accuracy_table()))
    print()

    n_samples = int(round(args.seconds * FS_HZ))
    signal = np.random.default_rng(0).standard_normal((N_VEHICLES, N_CHANNELS, n_samples))
    sos = design_weighting(args.weighting, FS_HZ)
    whole_record = signal.reshape(N_VEHICLES * N_CHANNELS, n_samples)
    meter = WeightingFilter(args.weighting, FS_HZ, (N_VEHICLES, N_CHANNELS))
    chunks = [signal[..., start : start + CHUNK_SAMPLES] for start in range(0, n_samples, CHUNK_SAMPLES)]

    def stream() -> None:
        meter.reset()
        for chunk in chunks:
            meter.process(chunk)

    offline = median_seconds(lambda: scipy.signal.sosfilt(sos, whole_record, axis=-1), args.repeats)
    streaming = median_seconds(stream, args.repeats)
    total = N_VEHICLES * N_CHANNELS * n_samples
    print(
        f"{args.weighting} at fs = {FS_HZ:g} Hz, {N_VEHICLES} x {N_CHANNELS} channels, {n_samples} samples, "
        f"{sos.shape[0]} sections, median of {args.repeats}:"
    )
    print(f"  one sosfilt over the whole record: {offline * 1e3:8.1f} ms  {total / offline / 1e6:7.1f} Msamples/s")
    print(
        f"  WeightingFilter, {CHUNK_SAMPLES}-sample chunks:  {streaming * 1e3:8.1f} ms  "
        f"{total / streaming / 1e6:7.1f} Msamples/s  ({streaming / len(chunks) * 1e6:.0f} µs per chunk)"
    )
    print(f"  ratio streaming / offline: {streaming / offline:.2f} (target <= 2)")


if __name__ == "__main__":
    main()
