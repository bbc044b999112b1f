//! The two-node, 12-dof thin-shell element of revolution (Kung, Soedel & Yang 1986, section 3)
//! on Sanders' linear theory, one circumferential harmonic n at a time.
//!
//! Dof per node, in the paper's order: (w, u, v, beta, du/ds, dv/ds), with w normal, u
//! meridional, v circumferential and beta = dw/ds - u/R1 (= -phi_s, the negative of the rotation
//! of the normal). W, U and V are cubic Hermite polynomials in arc length over the element; the
//! slope of W at a node is beta + U/R1 there, with the 1/R1 of the element's own segment.
//!
//! The strain-displacement relations are written once, generically over [`Linear`], so the
//! same code gives the B-matrix rows (over the element dof) and exact strains of analytic fields
//! (the rigid-body tests). The rotations phi_s, phi_th and phi are kept as rows of their own for
//! the moderate-rotation (Sanders) nonlinear terms.

use std::f64::consts::PI;
use std::ops::{Add, Mul, Sub};

use super::geometry::{Meridian, MeridianPoint};
use super::laminate::Wall;
use super::mesh::MeshElement;
use super::quadrature::{GaussLegendre, DEFAULT_POINTS};

/// Dof per node.
pub const NODE_DOF: usize = 6;
/// Dof per element.
pub const ELEMENT_DOF: usize = 12;

/// Which circumferential dependence a harmonic solution has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Family {
    /// w, u ~ cos n theta, v ~ sin n theta. At n = 0: the axisymmetric family, v = 0.
    Cosine,
    /// w, u ~ sin n theta, v ~ cos n theta (the formulas with n replaced by -n; for an
    /// orthotropic wall the same frequencies as [`Family::Cosine`] when n >= 1). At n = 0: the
    /// torsional family, v only (u = w = 0).
    Sine,
}

impl Family {
    /// Which of the six node dof (w, u, v, beta, du, dv) exist for harmonic `n`.
    pub fn active_dofs(self, n: u32) -> [bool; NODE_DOF] {
        match (self, n) {
            (Family::Cosine, 0) => [true, true, false, true, true, false],
            (Family::Sine, 0) => [false, false, true, false, false, true],
            _ => [true; NODE_DOF],
        }
    }

    /// The n that enters the strain relations (n or -n).
    pub fn signed_n(self, n: u32) -> f64 {
        match self {
            Family::Cosine => n as f64,
            Family::Sine => -(n as f64),
        }
    }
}

/// Integral of cos^2 (or sin^2) n theta over the circumference: 2 pi for n = 0, pi otherwise.
pub fn circumferential_factor(n: u32) -> f64 {
    if n == 0 {
        2.0 * PI
    } else {
        PI
    }
}

/// A harmonic: wave number and family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Harmonic {
    pub n: u32,
    pub family: Family,
}

/// Element integration options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementOptions {
    /// Gauss-Legendre points per element.
    pub gauss_points: usize,
    /// Include rotary inertia (I1 and I2 terms) in the mass matrix.
    pub rotary_inertia: bool,
}

impl Default for ElementOptions {
    fn default() -> Self {
        Self {
            gauss_points: DEFAULT_POINTS,
            rotary_inertia: false,
        }
    }
}

/// Something linear: a number, or a row of coefficients over the element dof.
pub trait Linear: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<f64, Output = Self> {}
impl<T> Linear for T where T: Copy + Add<Output = T> + Sub<Output = T> + Mul<f64, Output = T> {}

/// A row of coefficients over the 12 element dof (one line of a B or N matrix).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row(pub [f64; ELEMENT_DOF]);

impl Row {
    pub const ZERO: Row = Row([0.0; ELEMENT_DOF]);

    /// The value for element dof vector `q`.
    pub fn dot(&self, q: &[f64; ELEMENT_DOF]) -> f64 {
        self.0.iter().zip(q).map(|(a, b)| a * b).sum()
    }
}

impl Add for Row {
    type Output = Row;
    fn add(mut self, o: Row) -> Row {
        for (a, b) in self.0.iter_mut().zip(o.0) {
            *a += b;
        }
        self
    }
}

impl Sub for Row {
    type Output = Row;
    fn sub(mut self, o: Row) -> Row {
        for (a, b) in self.0.iter_mut().zip(o.0) {
            *a -= b;
        }
        self
    }
}

impl Mul<f64> for Row {
    type Output = Row;
    fn mul(mut self, c: f64) -> Row {
        for a in self.0.iter_mut() {
            *a *= c;
        }
        self
    }
}

/// W, U, V and their first and second arc-length derivatives: `w = [W, W', W'']` etc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fields<T> {
    pub w: [T; 3],
    pub u: [T; 3],
    pub v: [T; 3],
}

/// Sanders' linear strains, curvature changes and rotations (amplitudes of harmonic n).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Strains<T> {
    /// (e_s, e_th, g_sth), engineering shear.
    pub membrane: [T; 3],
    /// (k_s, k_th, k_sth) with Sanders' twist.
    pub bending: [T; 3],
    /// Rotation of the normal about the circumferential direction, -W' + U/R1.
    pub phi_s: T,
    /// Rotation of the normal about the meridian, n W/r + V/R2.
    pub phi_th: T,
    /// Rotation about the normal, (V' + cos(psi) V/r + n U/r)/2.
    pub phi: T,
}

impl<T: Copy> Strains<T> {
    /// (e_s, e_th, g_sth, k_s, k_th, k_sth): the generalized strains that [A B; B D] multiplies.
    pub fn generalized(&self) -> [T; 6] {
        let (m, b) = (self.membrane, self.bending);
        [m[0], m[1], m[2], b[0], b[1], b[2]]
    }
}

/// Sanders' relations (`docs/shell-theory.md`) at a station off the axis (r > 0); `n` is the
/// signed wave number of the family ([`Family::signed_n`]).
pub fn strains<T: Linear>(p: &MeridianPoint, n: f64, f: &Fields<T>) -> Strains<T> {
    let c = p.cos_psi;
    let ir = 1.0 / p.r;
    let (k1, k2) = (p.inv_r1, p.inv_r2);
    let [w, w1, w2] = f.w;
    let [u, u1, _] = f.u;
    let [v, v1, _] = f.v;
    let e_s = u1 + w * k1;
    let e_th = (v * n + u * c) * ir + w * k2;
    let g_sth = v1 - u * (n * ir) - v * (c * ir);
    let phi_s = u * k1 - w1;
    let dphi_s = u1 * k1 + u * p.d_inv_r1 - w2;
    let phi_th = w * (n * ir) + v * k2;
    let dphi_th = w1 * (n * ir) - w * (n * c * ir * ir) + v1 * k2 + v * p.d_inv_r2;
    let phi = (v1 + v * (c * ir) + u * (n * ir)) * 0.5;
    let k_s = dphi_s;
    let k_th = (phi_th * n + phi_s * c) * ir;
    let k_sth = dphi_th - phi_s * (n * ir) - phi_th * (c * ir) + phi * (k2 - k1);
    Strains {
        membrane: [e_s, e_th, g_sth],
        bending: [k_s, k_th, k_sth],
        phi_s,
        phi_th,
        phi,
    }
}

/// Cubic Hermite basis on an element of length `len` at xi in [0, 1]: `[value, d/ds, d2/ds2]`
/// of (H0, H1, H2, H3) multiplying (f_a, f'_a, f_b, f'_b).
pub fn hermite(xi: f64, len: f64) -> [[f64; 4]; 3] {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    [
        [
            1.0 - 3.0 * x2 + 2.0 * x3,
            len * (xi - 2.0 * x2 + x3),
            3.0 * x2 - 2.0 * x3,
            len * (x3 - x2),
        ],
        [
            6.0 * (x2 - xi) / len,
            1.0 - 4.0 * xi + 3.0 * x2,
            6.0 * (xi - x2) / len,
            3.0 * x2 - 2.0 * xi,
        ],
        [
            (12.0 * xi - 6.0) / (len * len),
            (6.0 * xi - 4.0) / len,
            (6.0 - 12.0 * xi) / (len * len),
            (6.0 * xi - 2.0) / len,
        ],
    ]
}

/// The field rows at xi of an element of length `len`; `inv_r1` holds 1/R1 at its two nodes
/// (for W' = beta + U/R1); columns of inactive dof (`mask` false) are zero.
pub fn field_rows(xi: f64, len: f64, inv_r1: [f64; 2], mask: &[bool; ELEMENT_DOF]) -> Fields<Row> {
    let h = hermite(xi, len);
    let mut f = Fields {
        w: [Row::ZERO; 3],
        u: [Row::ZERO; 3],
        v: [Row::ZERO; 3],
    };
    for (d, hd) in h.iter().enumerate() {
        for node in 0..2 {
            let o = NODE_DOF * node;
            let (hv, hs) = (hd[2 * node], hd[2 * node + 1]);
            // W: value w, slope beta + u/R1.
            f.w[d].0[o] += hv;
            f.w[d].0[o + 3] += hs;
            f.w[d].0[o + 1] += hs * inv_r1[node];
            f.u[d].0[o + 1] += hv;
            f.u[d].0[o + 4] += hs;
            f.v[d].0[o + 2] += hv;
            f.v[d].0[o + 5] += hs;
        }
        for (j, &on) in mask.iter().enumerate() {
            if !on {
                f.w[d].0[j] = 0.0;
                f.u[d].0[j] = 0.0;
                f.v[d].0[j] = 0.0;
            }
        }
    }
    f
}

/// The element dof that exist for a harmonic (both nodes).
pub fn element_mask(h: Harmonic) -> [bool; ELEMENT_DOF] {
    let a = h.family.active_dofs(h.n);
    let mut m = [false; ELEMENT_DOF];
    m[..NODE_DOF].copy_from_slice(&a);
    m[NODE_DOF..].copy_from_slice(&a);
    m
}

/// 12 x 12 element matrices.
pub type Matrix12 = [[f64; ELEMENT_DOF]; ELEMENT_DOF];

/// Element stiffness and consistent mass, both including the circumferential factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementMatrices {
    pub k: Matrix12,
    pub m: Matrix12,
}

/// Stations of an element: length, 1/R1 at its nodes.
pub(super) fn element_frame(meridian: &Meridian, el: &MeshElement) -> (f64, [f64; 2]) {
    let len = el.s[1] - el.s[0];
    let ka = meridian.eval_in_segment(el.zone, el.s[0]).inv_r1;
    let kb = meridian.eval_in_segment(el.zone, el.s[1]).inv_r1;
    (len, [ka, kb])
}

/// Add c a^T b + c b^T a (or c a^T a when `a` is `b`) into the upper triangle of `m`.
pub(super) fn add_outer_sym(m: &mut Matrix12, a: &Row, b: &Row, c: f64) {
    for (i, row) in m.iter_mut().enumerate() {
        let (ai, bi) = (a.0[i], b.0[i]);
        for ((mij, aj), bj) in row.iter_mut().zip(a.0).zip(b.0).skip(i) {
            *mij += c * (ai * bj + bi * aj);
        }
    }
}

pub(super) fn mirror(m: &mut Matrix12) {
    for i in 1..ELEMENT_DOF {
        let (upper, lower) = m.split_at_mut(i);
        for (j, v) in lower[0].iter_mut().take(i).enumerate() {
            *v = upper[j][i];
        }
    }
}

/// Stiffness and consistent mass of one element for harmonic `h`.
///
/// K = f_n Int B^T [A B; B D] B r ds, M = f_n Int rho-moments (N^T N ...) r ds, with f_n the
/// circumferential factor (2 pi for n = 0, pi otherwise). Mass: I0 (W^2 + U^2 + V^2), and with
/// `rotary_inertia` also 2 I1 (U phi_s + V phi_th) + I2 (phi_s^2 + phi_th^2) (the in-surface
/// displacement at distance z from the mid-surface is U + z phi_s, V + z phi_th). Both
/// matrices are exactly symmetric (the upper triangle is computed and mirrored).
pub fn element_matrices(
    meridian: &Meridian,
    el: &MeshElement,
    wall: &Wall,
    h: Harmonic,
    quad: &GaussLegendre,
    rotary_inertia: bool,
) -> ElementMatrices {
    element_matrices_with(meridian, el, wall, h, quad, rotary_inertia, true)
}

/// [`element_matrices`], with the stiffness left zero when `stiffness` is false (for callers
/// that replace it, e.g. by the stiffness about a deformed state: the mass is the same bits).
pub(super) fn element_matrices_with(
    meridian: &Meridian,
    el: &MeshElement,
    wall: &Wall,
    h: Harmonic,
    quad: &GaussLegendre,
    rotary_inertia: bool,
    stiffness: bool,
) -> ElementMatrices {
    let (len, k1) = element_frame(meridian, el);
    let mask = element_mask(h);
    let n = h.family.signed_n(h.n);
    let fac = circumferential_factor(h.n);
    let c = wall.abd();
    let mass = wall.mass;
    // Mass density of the rows (w, u, v, phi_s, phi_th): I0 on the displacements, I1 coupling
    // u with phi_s and v with phi_th, I2 on the rotations (module docs of `element_matrices`).
    let (i0, i1, i2) = (mass.i0, mass.i1, mass.i2);
    let nm = if rotary_inertia { 5 } else { 3 };
    let cm: [[f64; 5]; 5] = [
        [i0, 0.0, 0.0, 0.0, 0.0],
        [0.0, i0, 0.0, i1, 0.0],
        [0.0, 0.0, i0, 0.0, i1],
        [0.0, i1, 0.0, i2, 0.0],
        [0.0, 0.0, i1, 0.0, i2],
    ];
    let mut k = [[0.0; ELEMENT_DOF]; ELEMENT_DOF];
    let mut m = [[0.0; ELEMENT_DOF]; ELEMENT_DOF];
    for (&xi, &wq) in quad.points().iter().zip(quad.weights()) {
        let p = meridian.eval_in_segment(el.zone, el.s[0] + xi * len);
        let f = field_rows(xi, len, k1, &mask);
        let dv = wq * len * p.r * fac;
        // The strains are needed by the stiffness and by the rotary inertia only.
        let (phi_s, phi_th) = if stiffness || rotary_inertia {
            let st = strains(&p, n, &f);
            if stiffness {
                add_strain_stiffness(&mut k, &c, &st.generalized(), dv);
            }
            (st.phi_s, st.phi_th)
        } else {
            (Row::ZERO, Row::ZERO)
        };
        let rows = [f.w[0], f.u[0], f.v[0], phi_s, phi_th];
        let mut dm = [Row::ZERO; 5];
        for (cmi, dmi) in cm.iter().zip(dm.iter_mut()).take(nm) {
            for (&cij, rj) in cmi.iter().zip(&rows).take(nm) {
                if cij != 0.0 {
                    *dmi = *dmi + *rj * (cij * dv);
                }
            }
        }
        add_rank(&mut m, &rows[..nm], &dm[..nm]);
    }
    // Exactly symmetric: keep the upper triangle.
    mirror(&mut k);
    mirror(&mut m);
    ElementMatrices { k, m }
}

/// K += B^T (dv C B) for the strain rows B of one Gauss point: a rank-6 update whose inner
/// loop runs over 12 contiguous entries (it vectorises; per-term symmetric outer products did
/// not). Shared by every stiffness of this form, so they agree bit for bit where equal.
pub(super) fn add_strain_stiffness(k: &mut Matrix12, c: &[[f64; 6]; 6], b: &[Row; 6], dv: f64) {
    let mut cb = [Row::ZERO; 6];
    for (ci, cbi) in c.iter().zip(cb.iter_mut()) {
        for (&cij, bj) in ci.iter().zip(b) {
            if cij != 0.0 {
                *cbi = *cbi + *bj * (cij * dv);
            }
        }
    }
    add_rank(k, b, &cb);
}

/// a += sum_r x_r^T y_r (the upper triangle is what [`mirror`] keeps; the full rows are
/// computed because the contiguous inner loop is cheaper than skipping).
pub(super) fn add_rank(a: &mut Matrix12, x: &[Row], y: &[Row]) {
    for (xr, yr) in x.iter().zip(y) {
        for (arow, &xi) in a.iter_mut().zip(&xr.0) {
            if xi == 0.0 {
                continue;
            }
            for (aij, &yj) in arow.iter_mut().zip(&yr.0) {
                *aij += xi * yj;
            }
        }
    }
}

/// Consistent load vector of a uniform pressure `p` acting along the normal (positive along
/// +n, i.e. outward inflation for the conventions of [`super::geometry`]) on the undeformed
/// surface: f = 2 pi p Int N_w r ds for the axisymmetric harmonic (n = 0, cosine family); zero
/// for every other harmonic.
pub fn element_pressure_load(
    meridian: &Meridian,
    el: &MeshElement,
    h: Harmonic,
    pressure: f64,
    quad: &GaussLegendre,
) -> [f64; ELEMENT_DOF] {
    let mut f = [0.0; ELEMENT_DOF];
    if !(h.n == 0 && h.family == Family::Cosine) {
        return f;
    }
    let (len, k1) = element_frame(meridian, el);
    let mask = element_mask(h);
    for (&xi, &wq) in quad.points().iter().zip(quad.weights()) {
        let p = meridian.eval_in_segment(el.zone, el.s[0] + xi * len);
        let rows = field_rows(xi, len, k1, &mask);
        let c = wq * len * p.r * 2.0 * PI * pressure;
        for (fi, wi) in f.iter_mut().zip(rows.w[0].0) {
            *fi += c * wi;
        }
    }
    f
}

#[cfg(test)]
mod tests {
    use super::super::geometry::Segment;
    use super::super::laminate::Wall;
    use super::*;

    fn arc_meridian() -> Meridian {
        // A torus-like arc: centre (1, 0), radius 0.3, from -60 to +60 degrees (ccw).
        let a = 60f64.to_radians();
        Meridian::new(vec![Segment::arc(
            [1.0 + 0.3 * a.cos(), -0.3 * a.sin()],
            [1.0 + 0.3 * a.cos(), 0.3 * a.sin()],
            [1.0, 0.0],
            true,
        )])
        .unwrap()
    }

    fn wall() -> Wall {
        Wall::isotropic(1.0, 0.3, 0.01, 1.0).unwrap()
    }

    fn el(s0: f64, s1: f64) -> MeshElement {
        MeshElement {
            nodes: [0, 1],
            zone: 0,
            s: [s0, s1],
        }
    }

    fn max_abs(m: &Matrix12) -> f64 {
        m.iter().flatten().fold(0.0_f64, |a, v| a.max(v.abs()))
    }

    fn rel_change(a: &Matrix12, b: &Matrix12) -> f64 {
        let mut d = 0.0_f64;
        for i in 0..12 {
            for j in 0..12 {
                d = d.max((a[i][j] - b[i][j]).abs());
            }
        }
        d / max_abs(b)
    }

    #[test]
    fn gauss_convergence_on_arc() {
        // A long element (a quarter of the arc) near the inner side, n = 3: the matrices at
        // 6, 8 and 10 points against 16. Measured: 6 points differ by ~2e-12 (K) and ~7e-12
        // (M) relative to the largest entry, 8 and 10 points by ~1e-15 (round-off). Asserted:
        // 1e-10 for 6 points, 1e-14 for 8 and 10 (tens of ulps of the largest entry).
        let m = arc_meridian();
        let l = m.length();
        let e = el(0.3 * l, 0.55 * l);
        let h = Harmonic {
            n: 3,
            family: Family::Cosine,
        };
        let mats: Vec<ElementMatrices> = [6, 8, 10, 16]
            .iter()
            .map(|&g| element_matrices(&m, &e, &wall(), h, &GaussLegendre::new(g).unwrap(), true))
            .collect();
        let (k6, k8, k10) = (
            rel_change(&mats[0].k, &mats[3].k),
            rel_change(&mats[1].k, &mats[3].k),
            rel_change(&mats[2].k, &mats[3].k),
        );
        let (m6, m8, m10) = (
            rel_change(&mats[0].m, &mats[3].m),
            rel_change(&mats[1].m, &mats[3].m),
            rel_change(&mats[2].m, &mats[3].m),
        );
        eprintln!("K rel. diff to 16 pts: 6: {k6:.2e} 8: {k8:.2e} 10: {k10:.2e}");
        eprintln!("M rel. diff to 16 pts: 6: {m6:.2e} 8: {m8:.2e} 10: {m10:.2e}");
        assert!(k6 < 1e-10 && m6 < 1e-10);
        assert!(k8 < 1e-14 && m8 < 1e-14);
        assert!(k10 < 1e-14 && m10 < 1e-14);
    }

    #[test]
    fn element_matrices_symmetric_and_mass_positive() {
        let m = arc_meridian();
        let l = m.length();
        let q = GaussLegendre::new(DEFAULT_POINTS).unwrap();
        for n in 0..4 {
            for family in [Family::Cosine, Family::Sine] {
                let h = Harmonic { n, family };
                let em = element_matrices(&m, &el(0.1 * l, 0.3 * l), &wall(), h, &q, true);
                for i in 0..12 {
                    for j in 0..12 {
                        assert_eq!(em.k[i][j], em.k[j][i]);
                        assert_eq!(em.m[i][j], em.m[j][i]);
                    }
                }
                // Positive (semi)definite mass: x^T M x > 0 on active dof, by Cholesky of the
                // active block.
                let mask = element_mask(h);
                let idx: Vec<usize> = (0..12).filter(|&i| mask[i]).collect();
                let mut a: Vec<Vec<f64>> = idx
                    .iter()
                    .map(|&i| idx.iter().map(|&j| em.m[i][j]).collect())
                    .collect();
                let nn = idx.len();
                for j in 0..nn {
                    for k in 0..j {
                        let t = a[j][k];
                        for i in j..nn {
                            a[i][j] -= a[i][k] * t / a[k][k];
                        }
                    }
                    assert!(a[j][j] > 0.0, "n = {n} {family:?}: pivot {j} = {}", a[j][j]);
                }
                for (i, &on) in mask.iter().enumerate() {
                    if !on {
                        assert!(em.k[i].iter().all(|&v| v == 0.0));
                    }
                }
            }
        }
    }

    /// Exact rigid-body fields (value, d/ds, d2/ds2) at a meridian point, for harmonic n.
    fn rigid_fields(p: &MeridianPoint, which: usize) -> (u32, Fields<f64>) {
        let (c, s, k) = (p.cos_psi, p.sin_psi, p.inv_r1);
        let (r, z) = (p.r, p.z);
        match which {
            // n = 0 axial translation: U = sin psi, W = -cos psi.
            0 => (
                0,
                Fields {
                    u: [s, c * k, -s * k * k],
                    w: [-c, s * k, c * k * k],
                    v: [0.0; 3],
                },
            ),
            // n = 0 rotation about the axis: V = r.
            1 => (
                0,
                Fields {
                    u: [0.0; 3],
                    w: [0.0; 3],
                    v: [r, c, -s * k],
                },
            ),
            // n = 1 lateral translation: U = cos psi, W = sin psi, V = -1.
            2 => (
                1,
                Fields {
                    u: [c, -s * k, -c * k * k],
                    w: [s, c * k, -s * k * k],
                    v: [-1.0, 0.0, 0.0],
                },
            ),
            // n = 1 tilt (rotation about a diameter): U = z c - r s, W = z s + r c, V = -z.
            _ => {
                // U' = s c - z s k - c s - r c k = -k (z s + r c) = -k W;
                // W' = s s + z c k + c c - r s k = 1 + k U.
                let uu = z * c - r * s;
                let ww = z * s + r * c;
                let u1 = -k * ww;
                let w1 = 1.0 + k * uu;
                (
                    1,
                    Fields {
                        u: [uu, u1, -k * w1],
                        w: [ww, w1, k * u1],
                        v: [-z, -s, -c * k],
                    },
                )
            }
        }
    }

    #[test]
    fn rigid_body_fields_are_strain_free() {
        // The relations themselves, with exact fields on the arc: zero to round-off (1e-13
        // relative to the field derivatives, which are O(1/R1) = O(3)).
        let m = arc_meridian();
        let l = m.length();
        for which in 0..4 {
            for t in [0.05, 0.3, 0.5, 0.77, 0.95] {
                let p = m.eval(t * l);
                let (n, f) = rigid_fields(&p, which);
                let st = strains(&p, n as f64, &f);
                for v in st.membrane.iter().chain(st.bending.iter()) {
                    assert!(v.abs() < 1e-13, "motion {which} at {t}: strain {v:e}");
                }
            }
        }
    }

    /// Nodal dof (w, u, v, beta, du, dv) of an exact field at a station.
    fn nodal(p: &MeridianPoint, f: &Fields<f64>) -> [f64; 6] {
        [
            f.w[0],
            f.u[0],
            f.v[0],
            f.w[1] - f.u[0] * p.inv_r1,
            f.u[1],
            f.v[1],
        ]
    }

    fn energy(k: &Matrix12, q: &[f64; 12]) -> f64 {
        let mut e = 0.0;
        for i in 0..12 {
            for j in 0..12 {
                e += q[i] * k[i][j] * q[j];
            }
        }
        0.5 * e
    }

    #[test]
    fn rigid_body_energy_on_elements() {
        // Straight (conical) element: every rigid motion is cubic in s, so the interpolation
        // is exact and the strain energy vanishes to round-off (asserted: < 1e-13 of the energy
        // of the same-amplitude deformation q_i = 1, i.e. K's round-off level).
        let cone = Meridian::new(vec![Segment::line([1.0, 0.0], [0.4, 0.8])]).unwrap();
        // Arc element: rigid fields are trigonometric in s and cubic Hermite interpolation does
        // not contain them exactly; the energy falls fast with the element length (measured:
        // ratios ~1e-9, ~1e-11, ~1e-13 for 1/10, 1/20, 1/40 of a 120-degree arc). Asserted:
        // ratio < 1e-11 at 1/40 and a drop of more than 2^4 per halving.
        let arc = arc_meridian();
        let q = GaussLegendre::new(DEFAULT_POINTS).unwrap();
        for which in 0..4 {
            for (name, mer, lens) in [
                ("cone", &cone, vec![0.5]),
                ("arc", &arc, vec![1.0 / 10.0, 1.0 / 20.0, 1.0 / 40.0]),
            ] {
                let mut ratios = Vec::new();
                for frac in lens {
                    let l = mer.length();
                    let (s0, s1) = (0.3 * l, (0.3 + frac) * l);
                    let (pa, pb) = (mer.eval(s0), mer.eval(s1));
                    let (n, fa) = rigid_fields(&pa, which);
                    let (_, fb) = rigid_fields(&pb, which);
                    let family = if which == 1 {
                        Family::Sine
                    } else {
                        Family::Cosine
                    };
                    let h = Harmonic { n, family };
                    let em = element_matrices(mer, &el(s0, s1), &wall(), h, &q, false);
                    let mut qv = [0.0; 12];
                    qv[..6].copy_from_slice(&nodal(&pa, &fa));
                    qv[6..].copy_from_slice(&nodal(&pb, &fb));
                    let mask = element_mask(h);
                    let ones: [f64; 12] = std::array::from_fn(|i| if mask[i] { 1.0 } else { 0.0 });
                    let scale = qv.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
                    let ratio = energy(&em.k, &qv) / (energy(&em.k, &ones) * scale * scale);
                    ratios.push(ratio);
                }
                eprintln!("rigid motion {which} on {name}: energy ratios {ratios:?}");
                if name == "cone" {
                    assert!(ratios[0].abs() < 1e-13, "{ratios:?}");
                } else {
                    assert!(ratios[2].abs() < 1e-11, "{ratios:?}");
                    for w in ratios.windows(2) {
                        assert!(w[0] / w[1] > 16.0, "{ratios:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn pressure_load_total_force() {
        // Cylinder r = 2, length 3, p = 5: the load vector applied to a uniform outward
        // displacement w = 1 gives the work p * area = 5 * 2 pi * 2 * 3 (round-off tolerance).
        let m = Meridian::new(vec![Segment::line([2.0, 0.0], [2.0, 3.0])]).unwrap();
        let q = GaussLegendre::new(DEFAULT_POINTS).unwrap();
        let h = Harmonic {
            n: 0,
            family: Family::Cosine,
        };
        let f = element_pressure_load(&m, &el(0.0, 3.0), h, 5.0, &q);
        let work = f[0] + f[6];
        let exact = 5.0 * 2.0 * PI * 2.0 * 3.0;
        assert!((work - exact).abs() < 1e-12 * exact);
        let f1 = element_pressure_load(&m, &el(0.0, 3.0), Harmonic { n: 1, ..h }, 5.0, &q);
        assert!(f1.iter().all(|&v| v == 0.0));
    }
}
