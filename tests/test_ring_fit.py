"""Identification of ring parameters: Table 1 of the paper and synthetic data."""

import math

import numpy as np
import pytest

from tirefe import FrequencyMeasurement, RingParameters, fit_ring, paper_tables
from tirefe.reference import TABLE1_BELT_WIDTH, TABLE1_RING_RADIUS, table1_measurements, wheel_mass

# Issue 2: with parameters fitted to Table 1, every value within 2 %.
TABLE1_TOL = 0.02


@pytest.fixture(scope="module", params=["consistent", "paper"])
def table1_fit(request):
    return fit_ring(
        table1_measurements(),
        R=TABLE1_RING_RADIUS,
        b=TABLE1_BELT_WIDTH,
        M=wheel_mass(),
        pretension=request.param,
    )


def test_table1_fixed_wheel_within_2_percent(table1_fit):
    t1 = paper_tables()["table1"]
    spec = table1_fit.parameters.spectrum(range(15), pretension=table1_fit.pretension)
    for branch, key in (("radial", "radial_fixed"), ("tangential", "tangential_fixed")):
        n, f = spec.branch_frequencies(branch)
        assert list(n) == t1["n"]
        assert np.max(np.abs(f / np.array(t1[key]) - 1)) < TABLE1_TOL


def test_table1_movable_wheel(table1_fit):
    ring, form = table1_fit.parameters, table1_fit.pretension
    for n in (0, 2, 5, 14):  # identical to the fixed wheel away from n = 1
        assert ring.modes(n, wheel="movable", pretension=form) == [
            type(m)(**{**m.__dict__, "wheel": "movable"}) for m in ring.modes(n, pretension=form)
        ]
    mov = ring.modes(1, wheel="movable", pretension=form)
    radial = sorted(m.frequency_hz for m in mov if m.branch == "radial")
    tangential = sorted(m.frequency_hz for m in mov if m.branch == "tangential")
    # paper: 0, 79, 141 radial-dominated and 356 tangential-dominated
    assert radial[1:] == pytest.approx([79.0, 141.0], rel=TABLE1_TOL)
    assert tangential[0] == pytest.approx(356.0, rel=TABLE1_TOL)
    if form == "consistent":
        assert radial[0] < 1e-4  # the rigid translation, 0 Hz to round-off
    else:
        # The paper's pretension form leaves the translation stressed: about 9 Hz here.
        assert 3.0 < radial[0] < 20.0


def test_table1_fit_reports_uncertainty(table1_fit):
    assert set(table1_fit.fitted) == {"D", "K", "N", "k_w", "k_v", "rho_h"}
    for name, u in table1_fit.uncertainty.items():
        value = getattr(table1_fit.parameters, name)
        assert 0 < u < 0.05 * value
    assert table1_fit.starts_at_best >= 2
    text = table1_fit.report()
    assert "141.0" in text and "rms deviation" in text


def synthetic(ring, pretension="consistent"):
    meas = []
    for n in (0, 1, 2, 3, 5, 8):
        for m in ring.modes(n, pretension=pretension):
            meas.append(FrequencyMeasurement(n=n, branch=m.branch, frequency_hz=m.frequency_hz))
    sin = [
        m
        for m in ring.modes(1, wheel="movable", pretension=pretension)
        if m.orientation == "sin" and not m.rigid
    ]
    for m in sin:
        rank = [x for x in sin if x.branch == m.branch].index(m)
        if m.branch == "radial":
            rank += 1  # after the rigid translation
        meas.append(
            FrequencyMeasurement(
                n=1,
                branch=m.branch,
                frequency_hz=m.frequency_hz,
                wheel="movable",
                orientation="sin",
                rank=rank,
            )
        )
    return meas


def test_recovers_known_parameters_from_exact_data():
    truth = RingParameters(
        R=0.3, b=0.14, rho_h=25.0, D=8.0, K=3.0e7, k_w=4.5e6, k_v=5.0e6, N=6.0e4, M=9.0
    )
    fit = fit_ring(synthetic(truth), R=0.3, b=0.14, M=9.0, n_starts=16, seed=3)
    assert fit.max_abs_relative_residual < 1e-8
    for name in ("rho_h", "D", "K", "N", "k_w", "k_v"):
        assert getattr(fit.parameters, name) == pytest.approx(getattr(truth, name), rel=1e-5)


def test_uncertainty_matches_monte_carlo_scatter():
    # Noisy data: the Jacobian's standard uncertainty should match the scatter of repeated fits
    # (within the sampling error of 12 repetitions, a factor of about 1.5).
    truth = RingParameters(
        R=0.3, b=0.14, rho_h=25.0, D=8.0, K=3.0e7, k_w=4.5e6, k_v=5.0e6, N=6.0e4, M=9.0
    )
    exact = [m for m in synthetic(truth) if not m.coupled][:12]
    rng = np.random.default_rng(7)
    values, reported = [], []
    for _ in range(12):
        noisy = [
            FrequencyMeasurement(
                n=m.n, branch=m.branch, frequency_hz=m.frequency_hz * (1 + 0.005 * rng.normal())
            )
            for m in exact
        ]
        fit = fit_ring(noisy, R=0.3, b=0.14, rho_h=25.0, n_starts=4, seed=1)
        values.append(fit.parameters.k_v)
        reported.append(fit.uncertainty["k_v"])
    scatter = np.std(values, ddof=1)
    assert 1 / 2 < np.mean(reported) / scatter < 2


def test_held_parameters_and_undetermined_ones():
    truth = RingParameters(
        R=0.3, b=0.14, rho_h=25.0, D=8.0, K=3.0e7, k_w=4.5e6, k_v=5.0e6, N=6.0e4, M=9.0
    )
    n0 = [m for m in synthetic(truth) if m.n == 0]
    tang = [m for m in n0 if m.branch == "tangential"]
    fit = fit_ring(
        tang,
        R=0.3,
        b=0.14,
        rho_h=25.0,
        n_starts=2,
        fixed={"D": 8.0, "K": 3.0e7, "N": 6.0e4, "k_w": 4.5e6},
    )
    assert fit.fitted == ("k_v",)
    assert fit.parameters.k_v == pytest.approx(5.0e6, rel=1e-8)
    assert math.isnan(fit.uncertainty["k_v"])  # as many data as parameters
    # n = 0 alone cannot separate D from the others: some parameters are undetermined.
    fit = fit_ring(n0 + n0, R=0.3, b=0.14, rho_h=25.0, n_starts=2)
    assert math.isinf(fit.uncertainty["D"])


def test_bad_measurements_and_fit_options():
    with pytest.raises(ValueError, match=r"frequency_hz = 0\.0 must be > 0"):
        FrequencyMeasurement(n=1, branch="radial", frequency_hz=0.0)
    with pytest.raises(ValueError, match="branch = 'axial' must be one of"):
        FrequencyMeasurement(n=1, branch="axial", frequency_hz=10.0)
    with pytest.raises(ValueError, match=r"rank = 1 .* rank must be 0"):
        FrequencyMeasurement(n=2, branch="radial", frequency_hz=10.0, rank=1)
    meas = table1_measurements(include_movable=False)
    with pytest.raises(ValueError, match="M alone cannot fix"):
        fit_ring(meas, R=0.3, b=0.1, M=8.0)
    with pytest.raises(ValueError, match="measurements is empty"):
        fit_ring([], R=0.3, b=0.1, rho_h=20.0)
    with pytest.raises(ValueError, match=r"fixed\['E'\]: unknown parameter"):
        fit_ring(meas, R=0.3, b=0.1, rho_h=20.0, fixed={"E": 1.0})
    with pytest.raises(ValueError, match=r"R = -0\.3 must be > 0"):
        fit_ring(meas, R=-0.3, b=0.1, rho_h=20.0)
