"""The shell model: tirefe's full solve against SciPy's eigen-solvers on the same matrices, and
the scaling of the dense and shift-invert paths with the number of elements.

Run: ``OPENBLAS_NUM_THREADS=1 python benches/bench_shell.py``. The model is a tire-like torus
section (one circular arc, clamped at both edge circles, isotropic 5 mm wall). tirefe's time
includes element integration, assembly, constraints and the eigen-solve; SciPy's only the
eigen-solve of the matrices tirefe assembled (``ShellModel.matrices``), so the ratio understates
what tirefe saves against a NumPy assembly.
"""

from __future__ import annotations

import time

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

from tirefe.shell import Arc, ShellModel, Wall

WALL = Wall.isotropic(E=5.0e8, nu=0.45, h=0.005, rho=1200.0)


def torus(elements: int) -> ShellModel:
    return ShellModel(
        [Arc((0.22, 0.06), (0.22, -0.06), centre=(0.24, 0.0), ccw=False)],
        WALL,
        elements=elements,
        bcs={"start": "fixed", "end": "fixed"},
    )


def best(f, repeats: int) -> float:
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        out.append(time.perf_counter() - t0)
    return min(out)


def versus_scipy(elements: int = 10, n: int = 4, k: int = 10, repeats: int = 20) -> dict:
    model = torus(elements)
    kk, mm, _ = model.matrices(n)
    ref = scipy.linalg.eigh(kk, mm, eigvals_only=True, subset_by_index=[0, k - 1])
    got = model.modes(n=n, k=k).eigenvalues[0]
    t_tirefe = best(lambda: model.modes(n=n, k=k, keep_shapes=False), repeats)
    t_gvx = best(lambda: scipy.linalg.eigh(kk, mm, subset_by_index=[0, k - 1]), repeats)
    ks, ms = scipy.sparse.csc_matrix(kk), scipy.sparse.csc_matrix(mm)
    sigma = -1e-3 * ref[0]
    t_eigsh = best(lambda: scipy.sparse.linalg.eigsh(ks, k, ms, sigma=sigma, which="LM"), repeats)
    return {
        "elements": elements,
        "dof": kk.shape[0],
        "tirefe_ms": 1e3 * t_tirefe,
        "gvx_ms": 1e3 * t_gvx,
        "eigsh_ms": 1e3 * t_eigsh,
        "max_rel_diff": float(np.max(np.abs(got / ref - 1))),
    }


def scaling(counts=(10, 30, 100, 300, 1000), n: int = 4, k: int = 10) -> list[dict]:
    rows = []
    for ne in counts:
        model = torus(ne)
        row = {"elements": ne}
        f = {}
        for solver in ("dense", "shift_invert"):
            if solver == "dense" and ne > 300:
                row["dense_ms"] = float("nan")
                continue
            reps = 5 if ne <= 300 else 2
            row[f"{solver}_ms"] = 1e3 * best(
                lambda s=solver, m=model: m.modes(n=n, k=k, solver=s, keep_shapes=False), reps
            )
            f[solver] = model.modes(n=n, k=k, solver=solver, keep_shapes=False).frequencies_hz
        if len(f) == 2:
            row["agreement"] = float(np.max(np.abs(f["dense"] / f["shift_invert"] - 1)))
        rows.append(row)
    return rows


def table() -> str:
    v = versus_scipy()
    lines = [
        "One harmonic (n = 4, lowest 10 modes) of the 10-element tire-like torus:",
        "",
        "| dof | tirefe modes() (ms) | scipy eigh subset (ms) | scipy eigsh shift-invert (ms) "
        "| eigh / tirefe | eigsh / tirefe | max rel. diff |",
        "|---|---|---|---|---|---|---|",
        f"| {v['dof']} | {v['tirefe_ms']:.3f} | {v['gvx_ms']:.3f} | {v['eigsh_ms']:.3f} "
        f"| {v['gvx_ms'] / v['tirefe_ms']:.1f} | {v['eigsh_ms'] / v['tirefe_ms']:.1f} "
        f"| {v['max_rel_diff']:.1e} |",
        "",
        "Scaling with the number of elements (n = 4, 10 modes, shapes not kept):",
        "",
        "| elements | dense (ms) | shift-invert (ms) | dense vs shift-invert |",
        "|---|---|---|---|",
    ]
    for r in scaling():
        agree = f"{r['agreement']:.1e}" if "agreement" in r else "-"
        lines.append(
            f"| {r['elements']} | {r['dense_ms']:.2f} | {r['shift_invert_ms']:.2f} | {agree} |"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    print(table())
