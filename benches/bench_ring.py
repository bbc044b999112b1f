"""The ring model: a full Table 1 spectrum and the Table 1 identification, timed.

Run: ``python benches/bench_ring.py``. The baseline is a plain-Python loop that solves the same
2x2 problems one by one with ``numpy.linalg.eigh``; the ratio shows what the batched solve buys.
"""

from __future__ import annotations

import time

import numpy as np

from tirefe import fit_ring, table1_measurements, wheel_mass
from tirefe.reference import TABLE1_BELT_WIDTH, TABLE1_RING_RADIUS


def run(repeats: int = 5) -> dict[str, float]:
    fit = fit_ring(
        table1_measurements(), R=TABLE1_RING_RADIUS, b=TABLE1_BELT_WIDTH, M=wheel_mass(), n_starts=8
    )
    ring = fit.parameters

    def batched():
        ring.spectrum(range(200))

    def looped():
        for n in range(200):
            k, m = ring.matrices(n)
            np.linalg.eigh(k / m[0, 0])

    def best(f):
        out = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            f()
            out.append(time.perf_counter() - t0)
        return min(out)

    t0 = time.perf_counter()
    fit_ring(table1_measurements(), R=TABLE1_RING_RADIUS, b=TABLE1_BELT_WIDTH, M=wheel_mass())
    t_fit = time.perf_counter() - t0
    tb, tl = best(batched), best(looped)
    return {
        "spectrum_200_ms": 1e3 * tb,
        "loop_200_ms": 1e3 * tl,
        "ratio": tl / tb,
        "fit_table1_s": t_fit,
    }


def table(r: dict[str, float]) -> str:
    return "\n".join(
        [
            "| task | time | baseline | ratio |",
            "|---|---|---|---|",
            f"| ring spectrum, n = 0..199 (modes with labels) | {r['spectrum_200_ms']:.2f} ms "
            f"| per-n loop of matrices + eigh: {r['loop_200_ms']:.2f} ms | {r['ratio']:.2f} |",
            f"| fit to Table 1 (31 values, 24 starts) | {r['fit_table1_s']:.2f} s | - | - |",
        ]
    )


if __name__ == "__main__":
    print(table(run()))
