"""Rerun every benchmark and write benches/RESULTS.md with the date and the machine.

Run: ``OPENBLAS_NUM_THREADS=1 python benches/run_all.py`` (add ``--no-calculix`` to skip the
CalculiX comparison, which takes a minute or two and needs ``ccx``).
"""

from __future__ import annotations

import contextlib
import datetime
import io
import os
import platform
import sys
from pathlib import Path

import numpy as np
import scipy

import tirefe

sys.path.insert(0, str(Path(__file__).parent))
import bench_eigen
import bench_numpy
import bench_ring
import bench_scaling
import bench_shell
import bench_sweep
import bench_tire


def main() -> None:
    head = [
        "# Benchmark results",
        "",
        f"Date: {datetime.date.today().isoformat()}; machine: {platform.machine()}, "
        f"{os.cpu_count()} cores, {platform.system()} {platform.release()}; Python "
        f"{platform.python_version()}, NumPy {np.__version__}, SciPy {scipy.__version__}, "
        f"tirefe {tirefe.__version__}; OPENBLAS_NUM_THREADS="
        f"{os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}.",
        "",
        "Rerun: `OPENBLAS_NUM_THREADS=1 python benches/run_all.py`. Times are best of several "
        "runs in one process; ratios are baseline / tirefe.",
        "",
        "## Dense generalized eigen-solve (all eigenpairs): faer kernel vs scipy.linalg.eigh",
        "",
        bench_eigen.table(bench_eigen.run()),
        "",
        "## Ring model",
        "",
        bench_ring.table(bench_ring.run()),
        "",
        "## Shell model: tirefe against SciPy on the same matrices, and scaling",
        "",
        bench_shell.table(),
        "",
        "## Shell model: tirefe against the same discretisation in NumPy and SciPy",
        "",
        bench_numpy.table(),
        "",
        "## Shell model: band assembly and shift-invert vs dense, 10 to 10,000 elements",
        "",
        bench_scaling.table(),
        "",
        "## Sweep engine: many pressures and harmonics in one parallel call",
        "",
        bench_sweep.table(),
        "",
        "## The reference P185/80R13 tire-wheel unit",
        "",
        bench_tire.table(),
        "",
    ]
    if "--no-calculix" not in sys.argv:
        import bench_calculix

        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            bench_calculix.main()
        head += [
            "## tirefe against CalculiX at matched accuracy (1 %), crown band, n = 0..8",
            "",
            buf.getvalue(),
        ]
    out = Path(__file__).with_name("RESULTS.md")
    out.write_text("\n".join(head), encoding="utf-8")
    print(out.read_text())


if __name__ == "__main__":
    main()
