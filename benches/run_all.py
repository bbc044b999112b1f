"""Rerun every benchmark and write benches/RESULTS.md with the date and the machine.

Run: ``OPENBLAS_NUM_THREADS=1 python benches/run_all.py``
"""

from __future__ import annotations

import datetime
import os
import platform
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

import numpy as np
import scipy

import bench_eigen
import bench_ring
import tirefe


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
    ]
    out = Path(__file__).with_name("RESULTS.md")
    out.write_text("\n".join(head), encoding="utf-8")
    print(out.read_text())


if __name__ == "__main__":
    main()
