"""Per-policy-step cost of the sickness meters at environment scale.

Prints the median wall time (µs) per 0.1-s policy step, over repeats, for the 6-DOF SVC meter at
N = 256 vehicles × 4 occupants with 20 physics samples per step (dt = 5 ms): numba kernel and the numpy
reference path, and their ratio. Run: ``.venv/bin/python benchmarks/bench_sickness.py``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from kinetosis.envs.sickness.svc import SVCMeter, load_svc_parameters


def median_step_us(meter: SVCMeter, omega: np.ndarray, f: np.ndarray, repeats: int) -> float:
    """Median µs of one ``meter.update`` over ``repeats`` calls (after one warm-up call)."""
    meter.update(omega, f)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        meter.update(omega, f)
        times.append(time.perf_counter() - start)
    return 1e6 * float(np.median(times))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vehicles", type=int, default=256)
    parser.add_argument("--occupants", type=int, default=4)
    parser.add_argument("--samples", type=int, default=20, help="physics samples per policy step")
    parser.add_argument("--dt", type=float, default=0.005, help="physics sample step [s]")
    parser.add_argument("--repeats", type=int, default=50)
    args = parser.parse_args()

    rng = np.random.default_rng(0)
    shape = (args.vehicles, args.occupants)
    omega = 0.2 * rng.standard_normal((*shape, args.samples, 3))
    f = np.array([0.0, 0.0, 9.81]) + rng.standard_normal((*shape, args.samples, 3))
    params = load_svc_parameters("svc_in1")
    compiled = median_step_us(SVCMeter(params, shape, args.dt), omega, f, args.repeats)
    reference = median_step_us(SVCMeter(params, shape, args.dt, use_compiled=False), omega, f,
                               max(3, args.repeats // 10))
    members = args.vehicles * args.occupants
    print(f"SVC meter, {args.vehicles} vehicles x {args.occupants} occupants, {args.samples} samples/step "
          f"(dt {args.dt * 1e3:g} ms)")
    print(f"  numba kernel : {compiled:10.1f} us/step  ({1e3 * compiled / (members * args.samples):.1f} ns "
          f"per occupant-sample)")
    print(f"  numpy path   : {reference:10.1f} us/step")
    print(f"  numpy / numba: {reference / compiled:10.1f} x")


if __name__ == "__main__":
    main()
