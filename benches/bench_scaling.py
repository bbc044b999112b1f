"""Scaling of one harmonic with the number of elements: band assembly + shift-invert Lanczos
against the dense path (dense global matrices, dense reduction, dense eigen-solve).

Run: ``OPENBLAS_NUM_THREADS=1 python benches/bench_scaling.py``. The model is the tire-like torus
of ``bench_shell.py`` (one arc, ``fixed`` at both edges), n = 4, the lowest 10 modes, shapes not
kept. ``solver="shift_invert"`` runs the band path end to end (element matrices straight into
the band of the reduced system, band Cholesky of K - sigma M, block Lanczos), O(dof b^2);
``solver="dense"`` still assembles into band storage but solves densely, O(dof^3), and is timed
only up to 300 elements (1000 would take minutes). The exponent is the least-squares slope of
log(time) against log(elements) over the counts from 100 up (below, fixed overheads dominate).
"""

from __future__ import annotations

import math
import time

import numpy as np

from bench_shell import torus

COUNTS = (10, 30, 100, 300, 1000, 3000, 10000)
DENSE_MAX = 300


def best(f, budget: float = 1.0, max_reps: int = 20) -> float:
    t0 = time.perf_counter()
    f()
    out = [time.perf_counter() - t0]
    reps = int(min(max_reps, max(1, budget / max(out[0], 1e-6))))
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        out.append(time.perf_counter() - t0)
    return min(out)


def run(counts=COUNTS, n: int = 4, k: int = 10) -> list[dict]:
    rows = []
    for ne in counts:
        model = torus(ne)
        row: dict = {"elements": ne}
        f = {}
        for solver in ("shift_invert", "dense"):
            if solver == "dense" and ne > DENSE_MAX:
                row["dense_ms"] = math.nan
                continue
            budget = 1.0 if ne <= 1000 else 0.1
            row[f"{solver}_ms"] = 1e3 * best(
                lambda s=solver, m=model: m.modes(n=n, k=k, solver=s, keep_shapes=False),
                budget,
                max_reps=20 if ne <= 1000 else 2,
            )
            f[solver] = model.modes(n=n, k=k, solver=solver, keep_shapes=False).eigenvalues[0]
        row["dof"] = 6 * (ne + 1)
        if len(f) == 2:
            row["agreement"] = float(np.max(np.abs(f["dense"] / f["shift_invert"] - 1)))
        rows.append(row)
    return rows


def exponent(rows: list[dict], key: str, smallest: int = 100) -> float:
    pts = [(r["elements"], r[key]) for r in rows if r["elements"] >= smallest and r[key] == r[key]]
    x = np.log([p[0] for p in pts])
    y = np.log([p[1] for p in pts])
    return float(np.polyfit(x, y, 1)[0])


def table(rows: list[dict] | None = None) -> str:
    rows = run() if rows is None else rows
    lines = [
        "One harmonic (n = 4, lowest 10 modes, shapes not kept) of the tire-like torus:",
        "",
        "| elements | dof | band + shift-invert (ms) | dense eigen-solve (ms) "
        "| dense / band | max rel. diff |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        d = r["dense_ms"]
        ratio = f"{d / r['shift_invert_ms']:.1f}" if d == d else "-"
        dense = f"{d:.2f}" if d == d else "-"
        agree = f"{r['agreement']:.1e}" if "agreement" in r else "-"
        lines.append(
            f"| {r['elements']} | {r['dof']} | {r['shift_invert_ms']:.2f} | {dense} | {ratio} "
            f"| {agree} |"
        )
    lines += [
        "",
        f"Fitted exponent time ~ elements^p from 100 elements up: band path p = "
        f"{exponent(rows, 'shift_invert_ms'):.2f} (O(dof b^2) with b fixed: p = 1), dense path "
        f"p = {exponent(rows, 'dense_ms'):.2f} (O(dof^3): p = 3).",
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    print(table())
