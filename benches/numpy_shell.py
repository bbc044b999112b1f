"""An independent NumPy implementation of tirefe's linear shell-of-revolution element.

Written from Sanders' relations (``shared/docs/shell-theory.md``) and the element description
(``docs/shell-model.md``), for two uses: the benchmark of tirefe against the same
discretisation assembled in NumPy (``bench_numpy.py``), and a cross-check of tirefe's element
matrices (``tests/test_numpy_reference.py``).

Scope: one ``Arc`` or one ``Line`` meridian, a uniform mesh, the cos family (w, u ~ cos n theta,
v ~ sin n theta) for n >= 1, consistent mass from I0 only (tirefe's default, no rotary
inertia), and "fixed" edges (w, u, v, beta) removed by deleting rows and columns.

Element: two nodes, dof per node (w, u, v, beta, du/ds, dv/ds) with beta = dW/ds - U/R1; W, U, V
cubic Hermite in arc length, the slope of W at a node being beta + U/R1 there. SI units
throughout: lengths m, stiffness N/m (per harmonic, including the circumferential integral pi),
mass kg.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

#: Dof per node and per element.
NODE_DOF = 6
ELEMENT_DOF = 12
#: The node dof that "fixed" removes: w, u, v, beta.
FIXED_DOFS = (0, 1, 2, 3)


@dataclass(frozen=True)
class Stations:
    """Meridian quantities at arc lengths s (arrays of one shape): radius r (m), axial z (m),
    cos and sin of the tangent angle psi, 1/R1 = dpsi/ds (1/m), 1/R2 = sin(psi)/r (1/m) and
    d(1/R2)/ds (1/m^2)."""

    r: np.ndarray
    z: np.ndarray
    cos: np.ndarray
    sin: np.ndarray
    k1: np.ndarray
    k2: np.ndarray
    dk2: np.ndarray


@dataclass(frozen=True)
class Geometry:
    """A single meridian piece by arc length: a line (``radius`` = inf) or a circular arc.

    Arc: ``centre`` (m), ``radius`` (m), ``alpha0`` the polar angle of the start about the
    centre (rad), ``sense`` +1 counter-clockwise in (r, z), -1 clockwise. Line: ``start`` and
    the unit tangent (``tr``, ``tz``)."""

    length: float
    start: tuple[float, float]
    centre: tuple[float, float] = (0.0, 0.0)
    radius: float = np.inf
    alpha0: float = 0.0
    sense: float = 1.0
    tr: float = 0.0
    tz: float = 0.0

    @classmethod
    def line(cls, start: tuple[float, float], end: tuple[float, float]) -> Geometry:
        """A straight piece from ``start`` to ``end`` ((r, z), m)."""
        dr, dz = end[0] - start[0], end[1] - start[1]
        length = float(np.hypot(dr, dz))
        return cls(length=length, start=tuple(start), tr=dr / length, tz=dz / length)

    @classmethod
    def arc(
        cls,
        start: tuple[float, float],
        end: tuple[float, float],
        centre: tuple[float, float],
        ccw: bool,
    ) -> Geometry:
        """A circular arc from ``start`` to ``end`` about ``centre`` ((r, z), m), counter
        clockwise in the (r, z) plane when ``ccw``."""
        a0 = np.arctan2(start[1] - centre[1], start[0] - centre[0])
        a1 = np.arctan2(end[1] - centre[1], end[0] - centre[0])
        radius = 0.5 * (np.hypot(*np.subtract(start, centre)) + np.hypot(*np.subtract(end, centre)))
        sense = 1.0 if ccw else -1.0
        sweep = (a1 - a0) % (2 * np.pi) if ccw else (a0 - a1) % (2 * np.pi)
        return cls(
            length=float(radius * sweep),
            start=tuple(start),
            centre=tuple(centre),
            radius=float(radius),
            alpha0=float(a0),
            sense=sense,
        )

    @classmethod
    def from_segment(cls, seg: object) -> Geometry:
        """From a ``tirefe.shell.Line`` or ``Arc`` (read through its public fields only)."""
        if getattr(seg, "centre", None) is not None:
            return cls.arc(seg.start, seg.end, seg.centre, seg.ccw)  # type: ignore[attr-defined]
        return cls.line(seg.start, seg.end)  # type: ignore[attr-defined]

    def at(self, s: np.ndarray) -> Stations:
        """The exact meridian quantities at arc lengths ``s`` (m) from the start."""
        s = np.asarray(s, dtype=float)
        if np.isfinite(self.radius):
            # alpha is the polar angle about the centre; the tangent d(r, z)/ds is
            # sense (-sin alpha, cos alpha), so psi = alpha + sense pi/2 and 1/R1 = sense/R.
            alpha = self.alpha0 + self.sense * s / self.radius
            r = self.centre[0] + self.radius * np.cos(alpha)
            z = self.centre[1] + self.radius * np.sin(alpha)
            c = -self.sense * np.sin(alpha)
            sn = self.sense * np.cos(alpha)
            k1 = np.full_like(s, self.sense / self.radius)
        else:
            r = self.start[0] + s * self.tr
            z = self.start[1] + s * self.tz
            c = np.full_like(s, self.tr)
            sn = np.full_like(s, self.tz)
            k1 = np.zeros_like(s)
        k2 = sn / r
        # d(sin psi / r)/ds = (cos psi k1 r - sin psi cos psi)/r^2 (Codazzi).
        dk2 = c * (k1 - k2) / r
        return Stations(r=r, z=z, cos=c, sin=sn, k1=k1, k2=k2, dk2=dk2)


@cache
def gauss_01(points: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre points and weights on [0, 1] (weights sum to 1); cached (read-only)."""
    x, w = np.polynomial.legendre.leggauss(points)
    x, w = 0.5 * (x + 1.0), 0.5 * w
    x.setflags(write=False)
    w.setflags(write=False)
    return x, w


def hermite(xi: np.ndarray, length: np.ndarray) -> np.ndarray:
    """Cubic Hermite shape functions at ``xi`` (G,) on elements of ``length`` (E,) m:
    array (E, G, 3, 4) of [value, d/ds, d2/ds2] of the multipliers of (f_a, f'_a, f_b, f'_b)."""
    x = xi[None, :]
    h = length[:, None]
    x2, x3 = x * x, x * x * x
    one = np.ones_like(x * h)
    val = [1 - 3 * x2 + 2 * x3, h * (x - 2 * x2 + x3), 3 * x2 - 2 * x3, h * (x3 - x2)]
    d1 = [6 * (x2 - x) / h, 1 - 4 * x + 3 * x2, 6 * (x - x2) / h, 3 * x2 - 2 * x]
    d2 = [(12 * x - 6) / h**2, (6 * x - 4) / h, (6 - 12 * x) / h**2, (6 * x - 2) / h]
    rows = [np.stack([a * one for a in d], axis=-1) for d in (val, d1, d2)]
    return np.stack(rows, axis=-2)


def field_matrices(
    xi: np.ndarray, length: np.ndarray, k1_nodes: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Interpolation of W, U, V (and d/ds, d2/ds2) over the 12 element dof: three arrays
    (E, G, 3, 12). ``k1_nodes`` (E, 2): 1/R1 at the two nodes, which carries U into the slope
    of W (W' = beta + U/R1 at a node)."""
    h = hermite(xi, length)  # (E, G, 3, 4)
    e, g = h.shape[:2]
    fw = np.zeros((e, g, 3, ELEMENT_DOF))
    fu = np.zeros_like(fw)
    fv = np.zeros_like(fw)
    for node in range(2):
        o = NODE_DOF * node
        hv, hs = h[..., 2 * node], h[..., 2 * node + 1]
        fw[..., o + 0] = hv
        fw[..., o + 3] = hs
        fw[..., o + 1] = hs * k1_nodes[:, node, None, None]
        fu[..., o + 1] = hv
        fu[..., o + 4] = hs
        fv[..., o + 2] = hv
        fv[..., o + 5] = hs
    return fw, fu, fv


def strain_matrix(st: Stations, n: float, fw: np.ndarray, fu: np.ndarray, fv: np.ndarray):
    """Sanders' linear strain rows (E, G, 6, 12): (e_s, e_th, g_sth, k_s, k_th, k_sth) per
    element dof, with engineering shear and Sanders' twist. ``st`` holds (E, G) arrays."""

    def b(a: np.ndarray) -> np.ndarray:  # broadcast an (E, G) station array over the dof
        return a[..., None]

    c, ir, k1, k2 = b(st.cos), b(1.0 / st.r), b(st.k1), b(st.k2)
    dk2 = b(st.dk2)
    w, w1, w2 = fw[..., 0, :], fw[..., 1, :], fw[..., 2, :]
    u, u1 = fu[..., 0, :], fu[..., 1, :]
    v, v1 = fv[..., 0, :], fv[..., 1, :]
    e_s = u1 + k1 * w
    e_th = (n * v + c * u) * ir + k2 * w
    g_sth = v1 - n * ir * u - c * ir * v
    phi_s = k1 * u - w1
    # 1/R1 is constant on lines and arcs, so phi_s' has no d(1/R1)/ds term.
    dphi_s = k1 * u1 - w2
    phi_th = n * ir * w + k2 * v
    dphi_th = n * ir * w1 - n * c * ir**2 * w + k2 * v1 + dk2 * v
    phi = 0.5 * (v1 + c * ir * v + n * ir * u)
    k_s = dphi_s
    k_th = (n * phi_th + c * phi_s) * ir
    k_sth = dphi_th - n * ir * phi_s - c * ir * phi_th + (k2 - k1) * phi
    return np.stack([e_s, e_th, g_sth, k_s, k_th, k_sth], axis=-2)


def abd(wall: object) -> np.ndarray:
    """The 6x6 constitutive matrix [A B; B D] of a ``tirefe.shell.Wall`` (N/m, N, N m)."""
    a, bm, d = (np.asarray(getattr(wall, x), dtype=float) for x in ("A", "B", "D"))
    return np.block([[a, bm], [bm, d]])


def element_matrices(
    geom: Geometry,
    s0: np.ndarray,
    s1: np.ndarray,
    c: np.ndarray,
    i0: float,
    n: int,
    gauss_points: int = 8,
) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and consistent mass of elements [s0, s1] (m, arrays (E,)) on ``geom``:
    (E, 12, 12) arrays K (N/m) and M (kg), including the circumferential integral pi (n >= 1).

    K = pi Int B^T C B r ds with C = [A B; B D] (6x6); M = pi I0 Int (N_w^T N_w + N_u^T N_u +
    N_v^T N_v) r ds (I0 in kg/m^2; no rotary inertia). All elements and Gauss points at once."""
    if n < 1:
        raise ValueError("the NumPy reference covers n >= 1 only")
    s0 = np.atleast_1d(np.asarray(s0, dtype=float))
    s1 = np.atleast_1d(np.asarray(s1, dtype=float))
    length = s1 - s0
    xi, wq = gauss_01(gauss_points)
    st = geom.at(s0[:, None] + xi[None, :] * length[:, None])  # (E, G)
    k1_nodes = np.stack([geom.at(s0).k1, geom.at(s1).k1], axis=1)
    fw, fu, fv = field_matrices(xi, length, k1_nodes)
    bmat = strain_matrix(st, float(n), fw, fu, fv)
    dv = np.pi * wq[None, :] * length[:, None] * st.r  # (E, G): the measure pi r ds
    # Sum over Gauss points and strain rows as one batched matmul per element (faster than a
    # general einsum path): K_e = (dv B)^T (C B) with (G*6, 12) blocks.
    e, g = dv.shape
    cb = np.matmul(c, bmat).reshape(e, g * 6, ELEMENT_DOF)
    bw = (bmat * dv[:, :, None, None]).reshape(e, g * 6, ELEMENT_DOF)
    k = np.matmul(bw.transpose(0, 2, 1), cb)
    nmat = np.stack([fw[..., 0, :], fu[..., 0, :], fv[..., 0, :]], axis=-2)  # (E, G, 3, 12)
    nw = (nmat * (i0 * dv)[:, :, None, None]).reshape(e, g * 3, ELEMENT_DOF)
    m = np.matmul(nw.transpose(0, 2, 1), nmat.reshape(e, g * 3, ELEMENT_DOF))
    # Exactly symmetric, as the round-off of the two triple products differs slightly.
    k = 0.5 * (k + k.transpose(0, 2, 1))
    m = 0.5 * (m + m.transpose(0, 2, 1))
    return k, m


def scatter(ke: np.ndarray) -> np.ndarray:
    """Dense global matrix of a chain of elements (E, 12, 12): element e has nodes e, e + 1.
    Elements of one parity do not share nodes, so two fancy-indexed additions do it."""
    e = ke.shape[0]
    size = NODE_DOF * (e + 1)
    out = np.zeros((size, size))
    idx = NODE_DOF * np.arange(e)[:, None] + np.arange(ELEMENT_DOF)[None, :]  # (E, 12)
    for parity in (0, 1):
        sel = slice(parity, None, 2)
        ii = idx[sel]
        out[ii[:, :, None], ii[:, None, :]] += ke[sel]
    return out


def assemble(
    geom: Geometry, wall: object, elements: int, n: int, gauss_points: int = 8
) -> tuple[np.ndarray, np.ndarray]:
    """Dense global K (N/m) and M (kg) of harmonic ``n`` for ``elements`` uniform elements on
    ``geom``; dof 6 * node + d, d in (w, u, v, beta, du, dv)."""
    s = np.linspace(0.0, geom.length, elements + 1)
    ke, me = element_matrices(geom, s[:-1], s[1:], abd(wall), float(wall.I0), n, gauss_points)  # type: ignore[attr-defined]
    return scatter(ke), scatter(me)


def free_dofs(n_nodes: int, fixed: dict[int, tuple[int, ...]] | None = None) -> np.ndarray:
    """Global dof left after removing ``fixed`` ({node: node dof}, node -1 the last; default
    "fixed" = (w, u, v, beta) at both ends), ascending."""
    if fixed is None:
        fixed = {0: FIXED_DOFS, -1: FIXED_DOFS}
    gone = {NODE_DOF * (node % n_nodes) + d for node, dofs in fixed.items() for d in dofs}
    return np.array([i for i in range(NODE_DOF * n_nodes) if i not in gone])


def reduced(
    geom: Geometry,
    wall: object,
    elements: int,
    n: int,
    gauss_points: int = 8,
    fixed: dict[int, tuple[int, ...]] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """K, M with the ``fixed`` dof (default "fixed" at both ends) removed by deleting their rows
    and columns, and the global dof of each remaining row."""
    k, m = assemble(geom, wall, elements, n, gauss_points)
    free = free_dofs(elements + 1, fixed)
    return k[np.ix_(free, free)], m[np.ix_(free, free)], free
