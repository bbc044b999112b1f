"""The reference P185/80R13 tire-wheel unit: one harmonic against SciPy, the paper's Table 2,
and the issue's full sweep (n = 0..30 for 100 pressures).

Run: ``OPENBLAS_NUM_THREADS=1 python benches/bench_tire.py``. The model is the shipped tire
(10 tire elements and one wheel element on the half section; the full section doubles it).
SciPy's path is ``scipy.linalg.eigh`` (lowest 10) on the matrices tirefe assembled
(``ShellModel.matrices``), so its time excludes any assembly; tirefe's includes element
integration, assembly, constraints, the eigen-solve and the labels.
"""

from __future__ import annotations

import os
import time

import numpy as np
import scipy.linalg

from tirefe import paper_example
from tirefe.data import load_tire
from tirefe.sweep import sweep_models

PRESSURES = np.linspace(100e3, 300e3, 100)


def best(f, repeats: int) -> float:
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        out.append(time.perf_counter() - t0)
    return min(out)


def run(repeats: int = 20) -> dict:
    tire = load_tire("P185/80R13")
    out: dict = {"cpus": os.cpu_count()}
    for section in ("half", "full"):
        model = tire.shell_model(section=section)
        kk, mm, _ = model.matrices(4)
        ref = scipy.linalg.eigh(kk, mm, eigvals_only=True, subset_by_index=[0, 9])
        got = model.modes(n=4, k=10).eigenvalues[0]
        t_tirefe = best(lambda m=model: m.modes(n=4, k=10, keep_shapes=False), repeats)
        t_eigh = best(lambda a=kk, b=mm: scipy.linalg.eigh(a, b, subset_by_index=[0, 9]), repeats)
        sweep = {}
        for threads in (1, 2):
            sweep[threads] = best(
                lambda m=model, th=threads: sweep_models(
                    [m],
                    PRESSURES,
                    0.0,
                    range(31),
                    k=10,
                    threads=th,
                    equilibrium="nonlinear",
                    increments=2,
                ),
                2,
            )
        eq = best(
            lambda m=model: sweep_models(
                [m],
                PRESSURES,
                0.0,
                [1],
                k=1,
                families="cos",
                threads=1,
                equilibrium="nonlinear",
                increments=2,
            ),
            2,
        )
        out[section] = {
            "dof": kk.shape[0],
            "tirefe_ms": 1e3 * t_tirefe,
            "eigh_ms": 1e3 * t_eigh,
            "agree": float(np.max(np.abs(got / ref - 1))),
            "sweep_1": sweep[1],
            "sweep_2": sweep[2],
            "equilibria_1": eq,
        }
    out["table2_s"] = best(lambda: paper_example.table2(tire), 3)
    return out


def table(r: dict | None = None) -> str:
    r = run() if r is None else r
    lines = [
        "One harmonic (n = 4, lowest 10 modes) of the reference tire, and the full sweep "
        f"(n = 0..30: 32 rows, 100 pressures 100-300 kPa, nonlinear equilibria; {r['cpus']} "
        "CPUs):",
        "",
        "| section | reduced dof | tirefe modes (ms) | SciPy eigh on the same matrices (ms) | "
        "ratio | sweep, 1 thread (s) | sweep, 2 threads (s) | of which 100 equilibria, "
        "1 thread (s) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for section in ("half", "full"):
        s = r[section]
        lines.append(
            f"| {section} | {s['dof']} | {s['tirefe_ms']:.2f} | {s['eigh_ms']:.2f} | "
            f"{s['eigh_ms'] / s['tirefe_ms']:.2f} | {s['sweep_1']:.2f} | {s['sweep_2']:.2f} | "
            f"{s['equilibria_1']:.2f} |"
        )
    lines += [
        "",
        f"Eigenvalues tirefe vs SciPy: max rel. diff {r['half']['agree']:.1e} (half), "
        f"{r['full']['agree']:.1e} (full). The paper's Table 2 (fixed and movable wheel, "
        f"n = 0..8, nonlinear equilibrium, tire-only labels): {r['table2_s']:.2f} s.",
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    print(table())
