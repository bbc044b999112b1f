"""Dense generalized eigen-solve: tirefe's faer kernel against SciPy, in one process.

Run: ``python benches/bench_eigen.py`` (pin BLAS threads for a fair baseline:
``OPENBLAS_NUM_THREADS=1``). Prints one row per size: best-of-N times and the ratio
SciPy / tirefe (> 1 means tirefe is faster).
"""

from __future__ import annotations

import time

import numpy as np
import scipy.linalg

import tirefe


def banded_pencil(n_elements: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """An FE-like pencil: 2-node elements, 6 dof per node, random SPD 12x12 blocks."""
    n = 6 * (n_elements + 1)
    k, m = np.zeros((n, n)), np.zeros((n, n))
    for e in range(n_elements):
        a, b = rng.standard_normal((12, 12)), rng.standard_normal((12, 12))
        s = slice(6 * e, 6 * e + 12)
        k[s, s] += a @ a.T + 12 * np.eye(12)
        m[s, s] += 0.01 * (b @ b.T + 12 * np.eye(12))
    return k, m


def best_of(f, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def run(sizes=(2, 10, 25, 50), repeats: int = 7) -> list[dict[str, float]]:
    rng = np.random.default_rng(0)
    rows = []
    for ne in sizes:
        k, m = banded_pencil(ne, rng)
        lam, _ = tirefe.generalized_eigh(k, m)
        ref = scipy.linalg.eigh(k, m, eigvals_only=True)
        err = float(np.max(np.abs(lam - ref) / np.abs(ref)))
        t_rust = best_of(lambda k=k, m=m: tirefe.generalized_eigh(k, m), repeats)
        t_scipy = best_of(lambda k=k, m=m: scipy.linalg.eigh(k, m), repeats)
        rows.append(
            {
                "elements": ne,
                "dof": k.shape[0],
                "tirefe_ms": 1e3 * t_rust,
                "scipy_ms": 1e3 * t_scipy,
                "ratio": t_scipy / t_rust,
                "max_rel_diff": err,
            }
        )
    return rows


def table(rows: list[dict[str, float]]) -> str:
    lines = [
        "| elements | dof | tirefe (ms) | scipy.linalg.eigh (ms) | scipy / tirefe "
        "| max rel. diff |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['elements']} | {r['dof']} | {r['tirefe_ms']:.3f} | {r['scipy_ms']:.3f} "
            f"| {r['ratio']:.2f} | {r['max_rel_diff']:.1e} |"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    print(table(run()))
