"""tirefe vs CalculiX: time to the lowest frequency of each n = 0..8 at matched 1 % accuracy.

Run: ``PYTHONPATH=python python benches/bench_calculix.py`` (needs ccx, Debian package
calculix-ccx). The case: a toroidal crown band (section radius 0.0632 m centred at r = 0.24 m,
+-45 degrees about the crown), clamped at both edge circles, steel, h = 0.5 mm (the case of
tests/test_calculix.py). The reference is tirefe with 30 elements (converged to about 1e-5; the
CalculiX results approach it as the mesh is refined). For each code, meshes are refined until
the worst error over n = 0..8 is below 1 %, and the time of that first mesh is reported (tirefe:
best of 5 solves of n = 0..8; CalculiX: the ccx wall time of one run, 50 modes). Prints a
markdown table per load case (no pressure, and an inflation of 5 bar: the band is traversed
clockwise, so its normal points into the torus and the inflating pressure is negative in
tirefe's sign convention); timings only, nothing asserted.
"""

from __future__ import annotations

import math
import time

import numpy as np

from tirefe import calculix as cx
from tirefe.shell import Arc, ShellModel, Wall

NS = range(9)


def band(elements: int) -> ShellModel:
    a = math.radians(45.0)
    centre, radius = (0.24, 0.0), 0.0632
    top = (centre[0] + radius * math.cos(a), radius * math.sin(a))
    wall = Wall.isotropic(E=2.0e11, nu=0.3, h=0.5e-3, rho=7850.0)
    return ShellModel(
        [Arc(top, (top[0], -top[1]), centre=centre, ccw=False)],
        wall,
        elements=elements,
        bcs={"start": "fixed", "end": "fixed"},
    )


def tirefe_lowest(model: ShellModel, pressure: float = 0.0) -> np.ndarray:
    res = model.modes(n=NS, k=3, family="auto", keep_shapes=False, pressure=pressure)
    return np.array(
        [min(res.frequencies_hz[i, 0] for i in np.flatnonzero(res.harmonics == n)) for n in NS]
    )


def best_of(f, repeats: int = 5) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def run(threads: int = 2, pressure: float = 0.0) -> list[dict[str, object]]:
    ref = tirefe_lowest(band(30), pressure)
    rows: list[dict[str, object]] = []
    for ne in (2, 3, 4, 6, 8, 12):
        model = band(ne)
        err = float(np.max(np.abs(tirefe_lowest(model, pressure) / ref - 1)))
        if err < 0.01:
            t = best_of(lambda m=model: tirefe_lowest(m, pressure))
            rows.append(
                {
                    "code": "tirefe",
                    "mesh": f"{ne} elements",
                    "dof": 6 * (ne + 1) * 9,
                    "time_s": t,
                    "max_err": err,
                }
            )
            break
    for nm, nc in ((6, 32), (8, 48), (12, 64), (16, 64), (24, 64)):
        res = cx.calculix_modes(
            band(30), n_circumferential=nc, k=50, n_meridian=nm, threads=threads, pressure=pressure
        )
        low = res.lowest_per_n(NS)
        err = float(np.nanmax(np.abs(low / ref - 1)))
        dof = 9 * ((nm + 1) * 2 * nc + nm * nc)
        if err < 0.01:
            rows.append(
                {
                    "code": "CalculiX S8R",
                    "mesh": f"{nm} x {nc}",
                    "dof": dof,
                    "time_s": res.ccx_wall_time_s,
                    "max_err": err,
                }
            )
            break
    return rows


def main() -> None:
    for title, pressure in (("no pressure", 0.0), ("inflated to 5 bar", -5.0e5)):
        rows = run(pressure=pressure)
        print(f"\n{title}:\n")
        print("| code | mesh | dof (approx.) | time to n = 0..8 (s) | worst error vs reference |")
        print("|---|---|---|---|---|")
        for r in rows:
            print(
                f"| {r['code']} | {r['mesh']} | {r['dof']} | {r['time_s']:.4g} | "
                f"{100 * float(r['max_err']):.2f} % |"
            )
        if len(rows) == 2:
            print(f"\nCalculiX / tirefe time ratio: {rows[1]['time_s'] / rows[0]['time_s']:.3g}")


if __name__ == "__main__":
    main()
