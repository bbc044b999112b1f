"""tirefe against the same discretisation done in NumPy and SciPy, in one run.

Run: ``OPENBLAS_NUM_THREADS=1 python benches/bench_numpy.py``. The NumPy path is the
independent element of ``numpy_shell.py``: ``numpy_shell.Model`` reads the model's public
description once (segments, walls, element counts, boundary conditions, constraints: the
mesh with its split joints, outside the timing, as it does not depend on n; its time is
printed under the table), then per call it builds the reduction of harmonic n (boundary
conditions, joint ties, constraints), integrates all elements and Gauss points in one batch
and scatters them straight into the reduced K and M (one ``bincount`` each). That is followed
by either ``scipy.linalg.eigh`` on the dense matrices (lowest k by ``subset_by_index``) or
``scipy.sparse.linalg.eigsh`` in shift-invert mode (sigma slightly below 0). tirefe's time is
``model.modes(n, k, keep_shapes=False)``: model build, element integration, assembly,
constraints and its eigen-solve. Times are best of 20; ratios are NumPy path / tirefe.

Cases: the 10-element torus of ``bench_shell.py``, and the reference P185/80R13 tire-wheel
unit at zero pressure, half section (crown to hub: 5 tire zones on 5 arcs with 10 elements and
the wheel plate, 4 smooth split joints and the kink at the bead; the project's performance
target) and full section. Rows the NumPy element does not model (splines) are reported as
skipped.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

from tirefe.shell import Arc, ShellModel, Wall

sys.path.insert(0, str(Path(__file__).parent))
import numpy_shell as ns

WALL = Wall.isotropic(E=5.0e8, nu=0.45, h=0.005, rho=1200.0)
REPEATS = 20


def torus(elements: int = 10) -> ShellModel:
    """The tire-like torus section of ``bench_shell.py``: one arc, fixed at both edges."""
    return ShellModel(
        [Arc((0.22, 0.06), (0.22, -0.06), centre=(0.24, 0.0), ccw=False)],
        WALL,
        elements=elements,
        bcs={"start": "fixed", "end": "fixed"},
    )


def best(f: Callable[[], object], repeats: int = REPEATS) -> float:
    """Best wall time (s) of ``repeats`` calls."""
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        out.append(time.perf_counter() - t0)
    return min(out)


def supported(model: ShellModel) -> str | None:
    """None if the NumPy element reproduces ``model``, else why not."""
    try:
        ns.Model.from_shell_model(model)
    except ValueError as exc:
        return str(exc)
    return None


def compare(name: str, model: ShellModel, n: int = 4, k: int = 10) -> dict:
    """Time the three paths on ``model`` for harmonic ``n``; agreement of K, M and eigenvalues."""
    why = supported(model)
    if why is not None:
        return {"case": name, "skipped": why}
    t_setup = best(lambda: ns.Model.from_shell_model(model))
    nm = ns.Model.from_shell_model(model)

    def numpy_matrices() -> tuple[np.ndarray, np.ndarray]:
        kk, mm, _ = nm.matrices(n)
        return kk, mm

    def numpy_eigh() -> np.ndarray:
        kk, mm = numpy_matrices()
        return scipy.linalg.eigh(kk, mm, eigvals_only=True, subset_by_index=[0, k - 1])

    kk, mm, free = nm.matrices(n)
    kt, mt, dofs = model.matrices(n)
    if not np.array_equal(free, dofs):
        raise AssertionError(f"{name}: the reduced dof differ from tirefe's")
    ref = model.modes(n=n, k=k, keep_shapes=False).eigenvalues[0]
    ev_eigh = numpy_eigh()
    # A fixed shift just below the spectrum (the clamped shell has no zero modes).
    sigma = -1e-3 * float(ev_eigh[0])

    def numpy_eigsh() -> np.ndarray:
        kk, mm = numpy_matrices()
        ks, ms = scipy.sparse.csc_matrix(kk), scipy.sparse.csc_matrix(mm)
        return np.sort(scipy.sparse.linalg.eigsh(ks, k, ms, sigma=sigma, which="LM")[0])

    ev_eigsh = numpy_eigsh()
    t_tirefe = best(lambda: model.modes(n=n, k=k, keep_shapes=False))
    t_asm = best(numpy_matrices)
    t_eigh = best(numpy_eigh)
    t_eigsh = best(numpy_eigsh)

    def rel(a: np.ndarray, b: np.ndarray) -> float:
        return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))

    return {
        "case": name,
        "dof": kk.shape[0],
        "tirefe_ms": 1e3 * t_tirefe,
        "setup_ms": 1e3 * t_setup,
        "assembly_ms": 1e3 * t_asm,
        "eigh_ms": 1e3 * t_eigh,
        "eigsh_ms": 1e3 * t_eigsh,
        "k_rel": rel(kk, kt),
        "m_rel": rel(mm, mt),
        "eigh_rel": float(np.max(np.abs(ev_eigh / ref - 1))),
        "eigsh_rel": float(np.max(np.abs(ev_eigsh / ref - 1))),
    }


def run() -> list[dict]:
    """The torus (10 elements) and, if it loads, the shipped reference tire at zero pressure:
    half section (crown to hub, the performance target's case) and full section."""
    rows = [compare("torus, 10 elements", torus(10))]
    try:
        from tirefe.data import load_tire

        tire = load_tire("P185/80R13")
        half, full = tire.shell_model(section="half"), tire.shell_model(section="full")
    except Exception as exc:  # any failure only means "not benchmarked"
        rows.append({"case": "reference tire", "skipped": f"load_tire failed: {exc}"})
    else:
        rows.append(compare("reference tire P185/80R13, half section", half))
        rows.append(compare("reference tire P185/80R13, full section", full))
    return rows


def table(rows: list[dict] | None = None) -> str:
    """Markdown table of :func:`run` (n = 4, lowest 10 modes)."""
    rows = run() if rows is None else rows
    out = [
        "n = 4, lowest 10 modes, best of 20. Ratios: NumPy path time / tirefe time. "
        "Agreement: max relative difference of K and M (max abs difference / max abs entry) "
        "and of the 10 eigenvalues against tirefe. NumPy assembly: the reduction of harmonic n, "
        "element integration and the scatter into the reduced K and M, from the mesh read "
        "once from the model (not timed per call; its time is given below the table).",
        "",
        "| case | dof | tirefe modes (ms) | NumPy assembly (ms) | assembly + eigh (ms) | ratio "
        "| assembly + eigsh (ms) | ratio | K, M rel. diff | eigh / eigsh eig. rel. diff |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if "skipped" in r:
            out.append(f"| {r['case']} | skipped: {r['skipped']} |" + " |" * 8)
            continue
        out.append(
            f"| {r['case']} | {r['dof']} | {r['tirefe_ms']:.3f} | {r['assembly_ms']:.3f} "
            f"| {r['eigh_ms']:.3f} | {r['eigh_ms'] / r['tirefe_ms']:.2f} "
            f"| {r['eigsh_ms']:.3f} | {r['eigsh_ms'] / r['tirefe_ms']:.2f} "
            f"| {r['k_rel']:.1e}, {r['m_rel']:.1e} | {r['eigh_rel']:.1e} / {r['eigsh_rel']:.1e} |"
        )
    setup = [f"{r['case']} {r['setup_ms']:.3f} ms" for r in rows if "setup_ms" in r]
    if setup:
        out += ["", "NumPy mesh setup from the model (once per model): " + "; ".join(setup) + "."]
    return "\n".join(out)


if __name__ == "__main__":
    print(table())
