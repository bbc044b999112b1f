"""The ``tirefe`` command line.

``tirefe ring`` reproduces the paper's Table 1 with the ring model: by default it fits the ring
parameters to Table 1 and prints the model beside the paper with the deviation. Give your own
parameters with ``--ring``, tire data with ``--tire``, or your own measured frequencies with
``--fit FILE.csv``. ``--json`` writes the same machine-readably, ``--plot DIR`` the figures.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from . import __version__
from .reference import TABLE1_BELT_WIDTH, TABLE1_RING_RADIUS, paper_tables, table1_measurements
from .reference import wheel_mass as paper_wheel_mass
from .ring import RingParameters
from .ring_fit import FrequencyMeasurement, RingFit, fit_ring

#: The reference P185/80R13 ring inputs of shared/docs/reference-tire.md, section 7.4 (SI).
REFERENCE_TIRE = {
    "p": 206.7e3,
    "alpha0": 0.659,
    "L": 0.1286,
    "h0": 0.1185,
    "b": 0.120,
    "R": 0.311,
    "K": 2.82e7,
    "D": 5.40,
    "rho_h": 22.8,
    "Omega": 0.0,
    "M": 86.0 / 9.80665,
}


def _key_values(text: str, option: str) -> dict[str, float]:
    out: dict[str, float] = {}
    for item in filter(None, (s.strip() for s in text.split(","))):
        key, sep, value = item.partition("=")
        if not sep:
            raise ValueError(f"{option}: {item!r} is not KEY=VALUE")
        try:
            out[key.strip()] = float(value)
        except ValueError:
            raise ValueError(f"{option}: {key.strip()} = {value!r} is not a number") from None
    return out


def _ring_from_options(args: argparse.Namespace) -> tuple[RingParameters, RingFit | None]:
    if args.ring:
        values = _key_values(args.ring, "--ring")
        allowed = {"R", "b", "rho_h", "D", "K", "k_w", "k_v", "N", "M"}
        unknown = sorted(set(values) - allowed)
        if unknown:
            raise ValueError(f"--ring: unknown parameter(s) {unknown}; allowed {sorted(allowed)}")
        missing = sorted({"R", "b", "rho_h", "D", "K", "k_w", "k_v"} - set(values))
        if missing:
            raise ValueError(f"--ring: missing {missing}")
        return RingParameters(**values), None
    if args.tire:
        values = dict(REFERENCE_TIRE) if args.tire.strip() == "reference" else {}
        if not values:
            values = _key_values(args.tire, "--tire")
        allowed = set(REFERENCE_TIRE)
        unknown = sorted(set(values) - allowed)
        if unknown:
            raise ValueError(f"--tire: unknown parameter(s) {unknown}; allowed {sorted(allowed)}")
        missing = sorted(allowed - {"Omega", "M"} - set(values))
        if missing:
            raise ValueError(f"--tire: missing {missing}")
        return RingParameters.from_tire(**values), None
    if args.fit:
        meas = read_measurements(args.fit)
        fit = fit_ring(
            meas,
            R=args.R,
            b=args.b,
            rho_h=args.rho_h,
            M=args.M,
            pretension=args.pretension,
            n_starts=args.starts,
        )
        return fit.parameters, fit
    fit = fit_ring(
        table1_measurements(),
        R=TABLE1_RING_RADIUS,
        b=TABLE1_BELT_WIDTH,
        M=paper_wheel_mass(),
        pretension=args.pretension,
        n_starts=args.starts,
    )
    return fit.parameters, fit


def read_measurements(path: str) -> list[FrequencyMeasurement]:
    """Measured frequencies from a CSV file with a header: ``n, branch, frequency_hz`` and
    optionally ``wheel, orientation, rank, weight``."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        raise ValueError(f"{path}: no rows")
    out = []
    for i, row in enumerate(rows, start=2):
        try:
            kw: dict[str, Any] = {
                "n": int(row["n"]),
                "branch": row["branch"].strip(),
                "frequency_hz": float(row["frequency_hz"]),
            }
        except (KeyError, ValueError) as exc:
            raise ValueError(f"{path}, line {i}: needs n, branch, frequency_hz ({exc})") from None
        for key, conv in (("wheel", str), ("orientation", str), ("rank", int), ("weight", float)):
            if row.get(key):
                kw[key] = conv(row[key].strip())
        try:
            out.append(FrequencyMeasurement(**kw))
        except ValueError as exc:
            raise ValueError(f"{path}, line {i}: {exc}") from None
    return out


def ring_comparison(params: RingParameters, pretension: str, n_max: int = 14) -> dict[str, Any]:
    """The model's Table 1 beside the paper's, as plain data."""
    t1 = paper_tables()["table1"]
    paper = {("radial", n): f for n, f in zip(t1["n"], t1["radial_fixed"])}
    paper.update({("tangential", n): f for n, f in zip(t1["n"], t1["tangential_fixed"])})
    rows = []
    for mode in params.spectrum(range(n_max + 1), pretension=pretension).modes:
        ref = paper.get((mode.branch, mode.n))
        rows.append(
            {
                "n": mode.n,
                "branch": mode.branch,
                "model_hz": mode.frequency_hz,
                "paper_hz": ref,
                "A": mode.A,
                "B": mode.B,
                "deviation": None if ref is None else mode.frequency_hz / ref - 1.0,
            }
        )
    out: dict[str, Any] = {
        "parameters": params.to_dict(),
        "pretension": pretension,
        "fixed_wheel": rows,
    }
    if params.M is not None:
        paper_n1 = sorted([*t1["movable_n1_radial"], *t1["movable_n1_tangential"]])
        movable = []
        for mode in params.modes(1, wheel="movable", pretension=pretension):
            movable.append(
                {
                    "orientation": mode.orientation,
                    "branch": mode.branch,
                    "model_hz": mode.frequency_hz,
                    "A": mode.A,
                    "B": mode.B,
                    "Y": mode.Y,
                    "rigid": mode.rigid,
                }
            )
        out["movable_wheel_n1"] = movable
        out["paper_movable_n1_hz"] = paper_n1
    return out


def _print_comparison(data: dict[str, Any], fit: RingFit | None) -> None:
    p = data["parameters"]
    print(f"tirefe {__version__}: ring on an elastic foundation, {data['pretension']} pretension")
    print("parameters (SI): " + ", ".join(f"{k} = {v:.5g}" for k, v in p.items() if v is not None))
    if fit is not None:
        print(
            f"fitted to {len(fit.measurements)} frequencies: rms deviation "
            f"{100 * fit.rms_relative_residual:.2f} %, max "
            f"{100 * fit.max_abs_relative_residual:.2f} %; standard uncertainties: "
            + ", ".join(
                f"{k} {100 * u / (getattr(fit.parameters, k)):.2g} %"
                for k, u in fit.uncertainty.items()
                if math.isfinite(u)
            )
        )
    print("\nTable 1, fixed wheel (Hz)")
    print("  n |  radial: model  paper    dev  | tangential: model  paper    dev")
    by = {(r["branch"], r["n"]): r for r in data["fixed_wheel"]}
    for n in sorted({r["n"] for r in data["fixed_wheel"]}):
        cells = []
        for branch in ("radial", "tangential"):
            r = by[(branch, n)]
            ref = "" if r["paper_hz"] is None else f"{r['paper_hz']:6.0f}"
            dev = "" if r["deviation"] is None else f"{100 * r['deviation']:+6.2f}%"
            cells.append(f"{r['model_hz']:13.1f} {ref:>6s} {dev:>7s}")
        print(f" {n:2d} |{cells[0]}  |{cells[1]}")
    if "movable_wheel_n1" in data:
        print("\nmovable wheel: n != 1 identical to the fixed wheel; n = 1 (Hz)")
        for m in data["movable_wheel_n1"]:
            tag = " rigid translation" if m["rigid"] else ""
            print(
                f"  {m['orientation']:3s} {m['branch']:10s} {m['model_hz']:8.1f}   "
                f"A = {m['A']:+.3f}  B = {m['B']:+.3f}  Y = {m['Y']:+.3f}{tag}"
            )
        print("  paper: " + ", ".join(f"{f:g}" for f in data["paper_movable_n1_hz"]))


def _cmd_ring(args: argparse.Namespace) -> int:
    params, fit = _ring_from_options(args)
    data = ring_comparison(params, args.pretension, args.n_max)
    if fit is not None:
        data["fit"] = {
            "rms_relative_residual": fit.rms_relative_residual,
            "max_abs_relative_residual": fit.max_abs_relative_residual,
            "uncertainty": fit.uncertainty,
            "fitted": list(fit.fitted),
            "starts": fit.starts,
            "starts_at_best": fit.starts_at_best,
        }
    if args.json:
        text = json.dumps(data, indent=2, allow_nan=True)
        if args.json == "-":
            print(text)
        else:
            Path(args.json).write_text(text + "\n", encoding="utf-8")
    if args.json != "-":
        _print_comparison(data, fit)
    if args.plot:
        from .plot import ring_figures

        for path in ring_figures(params, args.plot, pretension=args.pretension):
            print(f"wrote {path}", file=sys.stderr if args.json == "-" else sys.stdout)
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``tirefe`` command."""
    parser = argparse.ArgumentParser(
        prog="tirefe", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--version", action="version", version=f"tirefe {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    ring = sub.add_parser(
        "ring",
        help="the ring model beside the paper's Table 1",
        description="The ring on an elastic foundation beside Table 1 of Kung, "
        "Soedel & Yang (1986). Default: parameters fitted to Table 1.",
    )
    src = ring.add_mutually_exclusive_group()
    src.add_argument(
        "--ring", metavar="K=V,...", help="ring parameters in SI: R, b, rho_h, D, K, k_w, k_v, N, M"
    )
    src.add_argument(
        "--tire",
        metavar="K=V,...|reference",
        help="tire data for the paper's (4.1)-(4.3): p, alpha0, L, h0, b, R, K, D, "
        "rho_h, Omega, M; 'reference' for the reference P185/80R13 data",
    )
    src.add_argument(
        "--fit",
        metavar="FILE.csv",
        help="fit to your measured frequencies (columns n, branch, frequency_hz "
        "[, wheel, orientation, rank, weight]); needs --R, --b and --rho-h or --M",
    )
    ring.add_argument(
        "--R", type=float, default=TABLE1_RING_RADIUS, help="ring radius for --fit, m"
    )
    ring.add_argument("--b", type=float, default=TABLE1_BELT_WIDTH, help="ring width for --fit, m")
    ring.add_argument(
        "--rho-h",
        dest="rho_h",
        type=float,
        default=None,
        help="ring mass per area for --fit, kg/m^2",
    )
    ring.add_argument("--M", type=float, default=None, help="wheel mass for --fit, kg")
    ring.add_argument(
        "--pretension",
        choices=("consistent", "paper"),
        default="consistent",
        help="form of the pretension (default: consistent)",
    )
    ring.add_argument("--n-max", dest="n_max", type=int, default=14, help="largest n (default 14)")
    ring.add_argument("--starts", type=int, default=24, help="starting points of a fit")
    ring.add_argument("--json", metavar="FILE", help="write the results as JSON ('-': stdout)")
    ring.add_argument("--plot", metavar="DIR", help="write Figures 6-9 as PNG files to DIR")
    ring.set_defaults(func=_cmd_ring)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``tirefe`` command; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "n_max", 0) < 0:
        parser.error(f"--n-max = {args.n_max} must be >= 0")
    try:
        return int(args.func(args))
    except (ValueError, OSError) as exc:
        print(f"tirefe: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
