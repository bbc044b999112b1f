"""tirefe's shell matrices and frequencies against the independent NumPy element in
``benches/numpy_shell.py`` (same discretisation, written from the theory docs), plus two checks
of that element against theory: strain-free rigid-body motions at n = 1 and the exact
shear-diaphragm cylinder (Rayleigh-Ritz with the exact eigenfunctions)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from tirefe.shell import Arc, Line, Ply, ShellModel, Wall

sys.path.insert(0, str(Path(__file__).parents[1] / "benches"))
import numpy_shell as ns

ISO = Wall.isotropic(E=5e8, nu=0.45, h=0.005, rho=1200.0)


def _ply(angle: float) -> Ply:
    return Ply(
        E1=1.4e11, E2=1.0e10, G12=5.0e9, nu12=0.3, thickness=1e-3, density=1500.0, angle=angle
    )


# [0, 90] cross-ply: unsymmetric, so B != 0 (B11 = -B22).
CROSS = Wall.from_plies([_ply(0.0), _ply(0.5 * np.pi)])

CASES = {
    "torus-iso": (Arc((0.22, 0.06), (0.22, -0.06), centre=(0.24, 0.0), ccw=False), ISO),
    "cylinder-cross-ply": (Line((0.3, 0.0), (0.3, 0.6)), CROSS),
    "cone-cross-ply": (Line((0.4, 0.0), (0.25, 0.5)), CROSS),
}
ELEMENTS = 10


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def test_cross_ply_has_coupling() -> None:
    # B is of order A h / 4 for an unsymmetric pair (h = 2 mm): far above round-off.
    assert np.max(np.abs(CROSS.B)) > 0.05 * np.max(np.abs(CROSS.A)) * 2e-3


@pytest.mark.parametrize("n", [1, 2, 5])
@pytest.mark.parametrize("case", sorted(CASES))
def test_matrices_and_eigenvalues_match_tirefe(case: str, n: int) -> None:
    seg, wall = CASES[case]
    model = ShellModel([seg], wall, elements=ELEMENTS, bcs={"start": "fixed", "end": "fixed"})
    geom = ns.Geometry.from_segment(seg)
    # The same uniform mesh and exact geometry at the nodes.
    nodes = model.nodes
    s = np.linspace(0.0, geom.length, ELEMENTS + 1)
    np.testing.assert_allclose(nodes["s"], s, rtol=0, atol=1e-14)
    st = geom.at(s)
    np.testing.assert_allclose(nodes["r"], st.r, rtol=0, atol=1e-14)
    np.testing.assert_allclose(nodes["z"], st.z, rtol=0, atol=1e-14)
    np.testing.assert_allclose(np.cos(nodes["psi"]), st.cos, rtol=0, atol=1e-14)
    np.testing.assert_allclose(np.sin(nodes["psi"]), st.sin, rtol=0, atol=1e-14)

    kt, mt, dofs = model.matrices(n)
    k, m, free = ns.reduced(geom, wall, ELEMENTS, n)
    np.testing.assert_array_equal(dofs, free)
    # Measured: ~2e-15 (K) and ~8e-16 (M), i.e. round-off.
    assert _rel(k, kt) < 1e-10
    assert _rel(m, mt) < 1e-10

    ev = scipy.linalg.eigh(k, m, eigvals_only=True, subset_by_index=[0, 9])
    ref = model.modes(n, k=10).eigenvalues[0]
    # Measured: up to ~2e-11 (the cross-ply cylinder at n = 5).
    assert np.max(np.abs(ev / ref - 1.0)) < 1e-9


def _rigid_n1(geom: ns.Geometry, s: np.ndarray) -> list[np.ndarray]:
    """Nodal dof (w, u, v, beta, du, dv) of the two n = 1 rigid motions of the cos family
    (lateral translation; tilt about a diameter), from theory (shared/docs/shell-theory.md)."""
    st = geom.at(s)
    c, sn, k1, r, z = st.cos, st.sin, st.k1, st.r, st.z
    zero = np.zeros_like(s)
    # Lateral: U = cos psi, W = sin psi, V = -1; W' = k1 cos psi so beta = 0, U' = -k1 sin psi.
    lateral = np.stack([sn, c, -np.ones_like(s), zero, -k1 * sn, zero], axis=1)
    # Tilt: U = z c - r s, W = z s + r c, V = -z; W' = 1 + k1 U (beta = 1), U' = -k1 W.
    uu, ww = z * c - r * sn, z * sn + r * c
    tilt = np.stack([ww, uu, -z, np.ones_like(s), -k1 * ww, -sn], axis=1)
    return [lateral.ravel(), tilt.ravel()]


@pytest.mark.parametrize(
    ("case", "elements", "limit"),
    [("cone-cross-ply", 10, 1e-13), ("cylinder-cross-ply", 10, 1e-13), ("torus-iso", 40, 1e-12)],
)
def test_rigid_body_motions_are_strain_free(case: str, elements: int, limit: float) -> None:
    # Straight elements represent the rigid motions exactly (cubic fields): zero energy to
    # round-off (measured ~3e-16). Arc elements do not (the fields are trigonometric): the
    # energy ratio falls fast with h (measured 4e-9, 2e-11, 1.4e-13 for 10, 20, 40 elements).
    seg, wall = CASES[case]
    geom = ns.Geometry.from_segment(seg)
    k, _ = ns.assemble(geom, wall, elements, 1)
    s = np.linspace(0.0, geom.length, elements + 1)
    scale = np.abs(np.diag(k))
    for q in _rigid_n1(geom, s):
        ratio = (q @ k @ q) / (np.abs(q) @ (scale * np.abs(q)))
        assert abs(ratio) < limit, ratio


def _sd_cylinder_exact(radius: float, length: float, wall: Wall, n: int, m: int) -> float:
    """Lowest omega^2 (rad^2/s^2) of the shear-diaphragm cylinder (w = v = 0 at both ends) for
    meridional wave m: U = a cos(lam s), V = b sin(lam s), W = c sin(lam s) are exact
    eigenfunctions, so Rayleigh-Ritz on them gives Sanders' closed form (a 3x3 problem)."""
    geom = ns.Geometry.line((radius, 0.0), (radius, length))
    lam = m * np.pi / length
    xi, wq = ns.gauss_01(40)
    s = xi * length
    sn, cs = np.sin(lam * s), np.cos(lam * s)

    def field(col: int, f: list[np.ndarray]) -> np.ndarray:  # rows value, d/ds, d2/ds2
        out = np.zeros((len(s), 3, 3))
        out[:, :, col] = np.stack(f, axis=1)
        return out

    fu = field(0, [cs, -lam * sn, -(lam**2) * cs])
    fv = field(1, [sn, lam * cs, -(lam**2) * sn])
    fw = field(2, [sn, lam * cs, -(lam**2) * sn])
    bmat = ns.strain_matrix(geom.at(s), float(n), fw, fu, fv)
    dv = np.pi * wq * length * radius
    c = ns.abd(wall)
    k3 = np.einsum("g,gia,ij,gjb->ab", dv, bmat, c, bmat)
    nmat = np.stack([fw[:, 0], fu[:, 0], fv[:, 0]], axis=1)
    m3 = wall.I0 * np.einsum("g,gia,gib->ab", dv, nmat, nmat)
    return float(scipy.linalg.eigh(k3, m3, eigvals_only=True)[0])


@pytest.mark.parametrize("n", [2, 4])
@pytest.mark.parametrize("wall", [ISO, CROSS], ids=["iso", "cross-ply"])
def test_shear_diaphragm_cylinder_closed_form(wall: Wall, n: int) -> None:
    radius, length, elements = 0.3, 0.6, 20
    exact = min(_sd_cylinder_exact(radius, length, wall, n, m) for m in (1, 2, 3))
    geom = ns.Geometry.line((radius, 0.0), (radius, length))
    sd = {0: (0, 2), -1: (0, 2)}  # w, v
    k, m, _ = ns.reduced(geom, wall, elements, n, fixed=sd)
    fe = scipy.linalg.eigh(k, m, eigvals_only=True, subset_by_index=[0, 0])[0]
    model = ShellModel(
        [Line((radius, 0.0), (radius, length))],
        wall,
        elements=elements,
        bcs={"start": "shear_diaphragm", "end": "shear_diaphragm"},
    )
    ref = model.modes(n, k=1).eigenvalues[0][0]
    # Measured with 20 elements: 8e-10 to 7e-9 against the closed form (1.7e-7 with 10),
    # tirefe to the NumPy element within 7e-11.
    assert abs(fe / exact - 1.0) < 1e-7
    assert abs(ref / fe - 1.0) < 1e-9
