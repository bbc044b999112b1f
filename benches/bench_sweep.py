"""The sweep engine: a 20-element tire-like torus, n = 0..30 (cos, plus the torsional sin
family at n = 0: 32 rows) at 100 inflation pressures, on 1 and 2 threads, against the loop of
``ShellModel.modes`` calls it replaces.

Run: ``OPENBLAS_NUM_THREADS=1 python benches/bench_sweep.py``. 100 equilibria and 3200
eigen-solves (lowest 10 modes each). Both thread counts give the same result bit for bit
(checked here too).
"""

from __future__ import annotations

import os
import time

import numpy as np

from bench_shell import torus
from tirefe.sweep import sweep_models

# The torus meridian runs clockwise: p < 0 inflates (0 to 2.5 bar).
PRESSURES = -np.linspace(0.0, 2.5e5, 100)
HARMONICS = range(31)


def timed(f):
    t0 = time.perf_counter()
    out = f()
    return time.perf_counter() - t0, out


def run(k: int = 10) -> dict:
    model = torus(20)
    res = {}
    for threads in (1, 2):
        t, out = timed(
            lambda th=threads: sweep_models([model], PRESSURES, 0.0, HARMONICS, k=k, threads=th)
        )
        # Best of two: the first call also warms up the thread pool and the caches.
        t2, _ = timed(
            lambda th=threads: sweep_models([model], PRESSURES, 0.0, HARMONICS, k=k, threads=th)
        )
        res[threads] = (min(t, t2), out)
    identical = res[1][1].eigenvalues.tobytes() == res[2][1].eigenvalues.tobytes()
    # The same sweep with the banded Lanczos (faster than dense above ~90 reduced dof; the
    # 20-element torus has 112-118).
    t_si, si = timed(
        lambda: sweep_models(
            [model], PRESSURES, 0.0, HARMONICS, k=k, threads=2, solver="shift_invert"
        )
    )
    agree = float(np.max(np.abs(si.eigenvalues / res[2][1].eigenvalues - 1)))
    # The loop it replaces, timed on a tenth of the pressures.
    sub = PRESSURES[::10]
    t_loop, _ = timed(lambda: [model.modes(n=HARMONICS, k=k, pressure=p) for p in sub])
    t_loop *= len(PRESSURES) / len(sub)
    solves = len(PRESSURES) * (len(HARMONICS) + 1)
    return {
        "rows": len(HARMONICS) + 1,
        "pressures": len(PRESSURES),
        "solves": solves,
        "t1": res[1][0],
        "t2": res[2][0],
        "loop": t_loop,
        "identical": identical,
        "t_si": t_si,
        "agree": agree,
        "cpus": os.cpu_count(),
    }


def table(r: dict | None = None) -> str:
    r = run() if r is None else r
    return "\n".join(
        [
            f"Sweep of a 20-element torus: {r['pressures']} pressures x {r['rows']} rows "
            f"(n = 0..30) = {r['solves']} eigen-solves of 10 modes, {r['pressures']} linear "
            f"equilibria ({r['cpus']} CPUs):",
            "",
            "| | time (s) | per solve (ms) | speed-up vs 1 thread |",
            "|---|---|---|---|",
            f"| loop of ShellModel.modes (extrapolated from 10 pressures) | {r['loop']:.2f} "
            f"| {1e3 * r['loop'] / r['solves']:.3f} | {r['t1'] / r['loop']:.2f} |",
            f"| sweep_models, threads=1 | {r['t1']:.2f} | {1e3 * r['t1'] / r['solves']:.3f} "
            f"| 1.00 |",
            f"| sweep_models, threads=2 | {r['t2']:.2f} | {1e3 * r['t2'] / r['solves']:.3f} "
            f"| {r['t1'] / r['t2']:.2f} |",
            f"| sweep_models, threads=2, solver='shift_invert' | {r['t_si']:.2f} "
            f"| {1e3 * r['t_si'] / r['solves']:.3f} | {r['t1'] / r['t_si']:.2f} |",
            "",
            f"threads=1 and threads=2 bitwise identical: {r['identical']}; shift-invert vs "
            f"dense eigenvalues: max rel. diff {r['agree']:.1e}.",
        ]
    )


if __name__ == "__main__":
    print(table())
