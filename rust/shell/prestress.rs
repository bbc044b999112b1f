//! Vibration about an axisymmetric prestressed state (first increment: the prestress of a
//! LINEAR n = 0 static solve; `docs/shell-theory.md`, "Moderate-rotation nonlinear terms" and
//! "Follower pressure").
//!
//! - [`Prestress`]: the prestress resultants N_s0, N_th0 (and M_s0, M_th0) at every Gauss point
//!   of every element, with the pressure and rotation speed they equilibrate. This plain struct
//!   is the interface: [`super::model::ShellModel::prestress`] fills it from the linear static
//!   solve, [`Prestress::from_fn`] from given resultants (a membrane state, or later the
//!   geometrically nonlinear equilibrium).
//! - [`element_initial_stress`]: K_sigma of harmonic n from
//!   (1/2) Int [N_s0 (phi_s^2 + phi^2) + N_th0 (phi_th^2 + phi^2)] r ds (times pi or 2 pi).
//! - [`element_load_stiffness`]: K_p of the follower pressure.
//! - [`element_centrifugal_softening`]: K_Omega = -Omega^2 M restricted to the displacement
//!   perpendicular to the axis.
//!
//! Conventions. Pressure p > 0 acts along the tirefe normal (sin psi, -cos psi): outward on a
//! meridian traversed counter-clockwise (a sphere from the lower to the upper pole, a tire
//! section from the lower bead over the crown to the upper bead). The rotation Omega is about
//! the z axis. Every element matrix includes the circumferential factor f_n (2 pi for n = 0,
//! pi otherwise), as K and M do.
//!
//! Follower-pressure derivation. With X the undeformed surface, d = u t + v e_th + w n and
//! t = (cos psi, sin psi), X_,s x X_,th = -r n, so the work of p (along +n) on the deformed
//! area is -p Int (x_,s x x_,th) . delta ds dth. Its linear part in d is
//! d_,s x X_,th + X_,s x d_,th = -r (phi_s t + phi_th e_th + (e_s + e_th) n), with Sanders'
//! linear strains e_s, e_th and rotations phi_s = U/R1 - W', phi_th = n W/r + V/R2 of the same
//! harmonic (t_,s = -n/R1, n_,s = t/R1, t_,th = cos psi e_th, n_,th = sin psi e_th,
//! e_th,th = -cos psi t - sin psi n). Hence
//!
//! ```text
//! delta^T K_p d = -p f_n Int [delta U phi_s(d) + delta V phi_th(d)
//!                             + delta W (e_s(d) + e_th(d))] r ds.
//! ```
//!
//! Integrating by parts, the integrand is symmetric in (d, delta) except for the edge term
//! p f_n [r U delta W] at the meridian's ends (the circumferential parts are symmetric after
//! the integral around). So the assembled K_p is symmetric when every end of the meridian is on
//! the axis (r = 0: closed shells) or has w or u fixed (clamped or `fixed`, hinged, shear
//! diaphragm); it is NOT symmetric at an open edge free in both u and w (the pressure moving
//! with a free edge is not conservative). Element matrices are not symmetric; inter-element
//! terms cancel because u, w are continuous (also across kinks, where the edge term
//! r (U dW - W dU) is a cross product and turns with the tie).
//!
//! Rigid-body motions: a translation has zero rotations and strains, so K_sigma and K_p vanish
//! on it separately; a rotation (tilt, rotation about the axis) has nonzero rotations, and only
//! K_sigma + K_p vanishes on it, and only when the resultants are in membrane equilibrium with
//! the pressure (pitfall 5 of `validation-cases.md` section I: K_sigma alone stiffens them).

use super::assembly::{check_walls, element_dofs};
use super::element::{
    add_outer_sym, circumferential_factor, element_frame, element_mask, field_rows, mirror,
    strains, Family, Harmonic, Matrix12, Row, ELEMENT_DOF,
};
use super::geometry::{Meridian, MeridianPoint};
use super::laminate::Wall;
use super::mesh::{Mesh, MeshElement};
use super::quadrature::GaussLegendre;
use crate::error::CoreError;
use faer::Mat;

/// Axisymmetric stress resultants at one Gauss point (N per length, M moment per length).
/// N_sth0 = 0 (no torsional prestress in this increment).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StressResultants {
    /// Meridional membrane resultant N_s0.
    pub n_s: f64,
    /// Hoop membrane resultant N_th0.
    pub n_th: f64,
    /// Meridional bending moment M_s0 (informative; K_sigma uses the N only).
    pub m_s: f64,
    /// Hoop bending moment M_th0 (informative).
    pub m_th: f64,
}

/// The axisymmetric prestressed state: resultants at every Gauss point of every element and the
/// loads they equilibrate (which the load stiffness and centrifugal softening use).
#[derive(Debug, Clone, PartialEq)]
pub struct Prestress {
    /// Uniform pressure along the tirefe normal (positive outward, module docs).
    pub pressure: f64,
    /// Rotation speed about the axis (rad/s).
    pub omega: f64,
    /// Gauss points per element (must be the model's `options.gauss_points`).
    pub gauss_points: usize,
    /// Element-major: entry `element * gauss_points + point`, points in the order of
    /// [`GaussLegendre::points`].
    pub resultants: Vec<StressResultants>,
    /// The static displacement (all dof of the n = 0 cosine harmonic) the resultants were
    /// recovered from; empty when the resultants were given directly.
    pub displacement: Vec<f64>,
}

impl Prestress {
    /// The resultants at Gauss point `point` of element `element`.
    pub fn at(&self, element: usize, point: usize) -> &StressResultants {
        &self.resultants[element * self.gauss_points + point]
    }

    /// Resultants given by a function of (element index, Gauss point on the meridian), e.g. an
    /// exact membrane state, with the loads they equilibrate.
    pub fn from_fn(
        meridian: &Meridian,
        mesh: &Mesh,
        gauss_points: usize,
        pressure: f64,
        omega: f64,
        mut f: impl FnMut(usize, &MeridianPoint) -> StressResultants,
    ) -> Result<Self, CoreError> {
        check_loads(pressure, omega)?;
        let quad = GaussLegendre::new(gauss_points)?;
        let mut resultants = Vec::with_capacity(mesh.elements.len() * gauss_points);
        for (ie, el) in mesh.elements.iter().enumerate() {
            let len = el.s[1] - el.s[0];
            for &xi in quad.points() {
                let p = meridian.eval_in_segment(el.zone, el.s[0] + xi * len);
                resultants.push(f(ie, &p));
            }
        }
        Ok(Self {
            pressure,
            omega,
            gauss_points,
            resultants,
            displacement: Vec::new(),
        })
    }

    /// Check the struct fits a mesh with `gauss_points` per element.
    pub fn check(&self, mesh: &Mesh, gauss_points: usize) -> Result<(), CoreError> {
        check_loads(self.pressure, self.omega)?;
        let want = mesh.elements.len() * gauss_points;
        if self.gauss_points != gauss_points || self.resultants.len() != want {
            return Err(CoreError::Shape {
                what: "prestress resultants (elements x Gauss points)",
                expected: format!("{} x {gauss_points}", mesh.elements.len()),
                got: format!(
                    "{} entries at {} points per element",
                    self.resultants.len(),
                    self.gauss_points
                ),
            });
        }
        for (i, r) in self.resultants.iter().enumerate() {
            for (j, v) in [r.n_s, r.n_th, r.m_s, r.m_th].iter().enumerate() {
                if !v.is_finite() {
                    return Err(CoreError::NotFinite {
                        what: "prestress resultants (n_s, n_th, m_s, m_th per point)",
                        index: 4 * i + j,
                    });
                }
            }
        }
        Ok(())
    }
}

/// Reject a non-finite pressure or rotation speed.
pub fn check_loads(pressure: f64, omega: f64) -> Result<(), CoreError> {
    for (what, v) in [("pressure", pressure), ("rotation speed omega", omega)] {
        if !v.is_finite() {
            return Err(CoreError::InvalidParameter {
                what,
                value: v,
                rule: "must be finite",
            });
        }
    }
    Ok(())
}

/// Which prestress terms enter the stiffness (all by default).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PrestressTerms {
    /// K_sigma, the initial-stress stiffness.
    pub initial_stress: bool,
    /// K_p, the follower-pressure load stiffness.
    pub load_stiffness: bool,
    /// K_Omega, the centrifugal softening.
    pub centrifugal: bool,
}

impl Default for PrestressTerms {
    fn default() -> Self {
        Self {
            initial_stress: true,
            load_stiffness: true,
            centrifugal: true,
        }
    }
}

const N0_COSINE: Harmonic = Harmonic {
    n: 0,
    family: Family::Cosine,
};

/// Recover the resultants N = A e + B k, M = B e + D k at the Gauss points of one element from
/// its n = 0 cosine dof `q`, into `out` (one entry per point).
pub fn element_resultants(
    meridian: &Meridian,
    el: &MeshElement,
    wall: &Wall,
    quad: &GaussLegendre,
    q: &[f64; ELEMENT_DOF],
    out: &mut [StressResultants],
) {
    let (len, k1) = element_frame(meridian, el);
    let mask = element_mask(N0_COSINE);
    let c = wall.abd();
    for (&xi, o) in quad.points().iter().zip(out.iter_mut()) {
        let p = meridian.eval_in_segment(el.zone, el.s[0] + xi * len);
        let st = strains(&p, 0.0, &field_rows(xi, len, k1, &mask));
        let e = [
            st.membrane[0].dot(q),
            st.membrane[1].dot(q),
            st.membrane[2].dot(q),
            st.bending[0].dot(q),
            st.bending[1].dot(q),
            st.bending[2].dot(q),
        ];
        let res = |i: usize| -> f64 { c[i].iter().zip(&e).map(|(a, b)| a * b).sum() };
        *o = StressResultants {
            n_s: res(0),
            n_th: res(1),
            m_s: res(3),
            m_th: res(4),
        };
    }
}

/// Initial-stress stiffness of one element for harmonic `h`:
/// f_n Int [N_s0 (phi_s^2 + phi^2) + N_th0 (phi_th^2 + phi^2)] r ds as a symmetric matrix
/// (`res` holds the resultants at the element's Gauss points).
pub fn element_initial_stress(
    meridian: &Meridian,
    el: &MeshElement,
    h: Harmonic,
    quad: &GaussLegendre,
    res: &[StressResultants],
) -> Matrix12 {
    let (len, k1) = element_frame(meridian, el);
    let mask = element_mask(h);
    let n = h.family.signed_n(h.n);
    let fac = circumferential_factor(h.n);
    let mut k = [[0.0; ELEMENT_DOF]; ELEMENT_DOF];
    for ((&xi, &wq), r) in quad.points().iter().zip(quad.weights()).zip(res) {
        let p = meridian.eval_in_segment(el.zone, el.s[0] + xi * len);
        let st = strains(&p, n, &field_rows(xi, len, k1, &mask));
        let dv = wq * len * p.r * fac;
        // add_outer_sym(a, a, c) adds 2 c a^T a: c = dv N / 2.
        add_outer_sym(&mut k, &st.phi_s, &st.phi_s, 0.5 * dv * r.n_s);
        add_outer_sym(&mut k, &st.phi_th, &st.phi_th, 0.5 * dv * r.n_th);
        add_outer_sym(&mut k, &st.phi, &st.phi, 0.5 * dv * (r.n_s + r.n_th));
    }
    mirror(&mut k);
    k
}

/// Follower-pressure load stiffness of one element for harmonic `h` (module docs):
/// K[i][j] = -p f_n Int (U_i phi_s_j + V_i phi_th_j + W_i (e_s + e_th)_j) r ds, row i the test
/// dof. Not symmetric per element; see the module docs for when the assembly is.
pub fn element_load_stiffness(
    meridian: &Meridian,
    el: &MeshElement,
    h: Harmonic,
    pressure: f64,
    quad: &GaussLegendre,
) -> Matrix12 {
    let mut k = [[0.0; ELEMENT_DOF]; ELEMENT_DOF];
    if pressure == 0.0 {
        return k;
    }
    let (len, k1) = element_frame(meridian, el);
    let mask = element_mask(h);
    let n = h.family.signed_n(h.n);
    let fac = circumferential_factor(h.n);
    for (&xi, &wq) in quad.points().iter().zip(quad.weights()) {
        let p = meridian.eval_in_segment(el.zone, el.s[0] + xi * len);
        let f = field_rows(xi, len, k1, &mask);
        let st = strains(&p, n, &f);
        let c = -pressure * wq * len * p.r * fac;
        let area = st.membrane[0] + st.membrane[1];
        for (test, trial) in [
            (&f.u[0], &st.phi_s),
            (&f.v[0], &st.phi_th),
            (&f.w[0], &area),
        ] {
            add_outer(&mut k, test, trial, c);
        }
    }
    k
}

/// m += c a^T b (a the row index).
fn add_outer(m: &mut Matrix12, a: &Row, b: &Row, c: f64) {
    for (row, ai) in m.iter_mut().zip(a.0) {
        if ai == 0.0 {
            continue;
        }
        for (mij, bj) in row.iter_mut().zip(b.0) {
            *mij += c * ai * bj;
        }
    }
}

/// Centrifugal softening of one element for harmonic `h`:
/// -Omega^2 f_n Int I0 (D_r^2 + V^2) r ds with D_r = cos(psi) U + sin(psi) W the radial and V
/// the circumferential displacement, i.e. -Omega^2 times the mass of the displacement
/// perpendicular to the axis (the second variation of the centrifugal potential
/// -(1/2) Omega^2 Int rho |e_z x x|^2 dV). The circumferential part is needed: with the hoop
/// prestress of the rotation it keeps the rotation about the axis free.
///
/// Frequencies of K + K_sigma + K_Omega against M are rotating-frame frequencies WITHOUT the
/// Coriolis (gyroscopic) coupling 2 Omega e_z x d', which is not included (it couples the cos
/// and sin families and splits the pairs n >= 1; a later increment). Mass offset I1 is ignored.
pub fn element_centrifugal_softening(
    meridian: &Meridian,
    el: &MeshElement,
    wall: &Wall,
    h: Harmonic,
    omega: f64,
    quad: &GaussLegendre,
) -> Matrix12 {
    let mut k = [[0.0; ELEMENT_DOF]; ELEMENT_DOF];
    if omega == 0.0 {
        return k;
    }
    let (len, k1) = element_frame(meridian, el);
    let mask = element_mask(h);
    let fac = circumferential_factor(h.n);
    for (&xi, &wq) in quad.points().iter().zip(quad.weights()) {
        let p = meridian.eval_in_segment(el.zone, el.s[0] + xi * len);
        let f = field_rows(xi, len, k1, &mask);
        let dr = f.u[0] * p.cos_psi + f.w[0] * p.sin_psi;
        let c = -omega * omega * wall.mass.i0 * wq * len * p.r * fac;
        add_outer_sym(&mut k, &dr, &dr, 0.5 * c);
        add_outer_sym(&mut k, &f.v[0], &f.v[0], 0.5 * c);
    }
    mirror(&mut k);
    k
}

/// Consistent load of the centrifugal body force I0 Omega^2 r e_r (n = 0 cosine only; zero
/// otherwise): f = 2 pi Int I0 Omega^2 r (cos(psi) U + sin(psi) W) r ds.
pub fn element_centrifugal_load(
    meridian: &Meridian,
    el: &MeshElement,
    wall: &Wall,
    h: Harmonic,
    omega: f64,
    quad: &GaussLegendre,
) -> [f64; ELEMENT_DOF] {
    let mut f = [0.0; ELEMENT_DOF];
    if h != N0_COSINE || omega == 0.0 {
        return f;
    }
    let (len, k1) = element_frame(meridian, el);
    let mask = element_mask(h);
    let fac = circumferential_factor(0);
    for (&xi, &wq) in quad.points().iter().zip(quad.weights()) {
        let p = meridian.eval_in_segment(el.zone, el.s[0] + xi * len);
        let rows = field_rows(xi, len, k1, &mask);
        let dr = rows.u[0] * p.cos_psi + rows.w[0] * p.sin_psi;
        let c = wall.mass.i0 * omega * omega * p.r * wq * len * p.r * fac;
        for (fi, v) in f.iter_mut().zip(dr.0) {
            *fi += c * v;
        }
    }
    f
}

/// The assembled prestress matrices of one harmonic (all dof; zero where a term is switched
/// off). `k_sigma` and `k_omega` are exactly symmetric; `k_p` is as assembled (module docs).
#[derive(Debug, Clone)]
pub struct PrestressMatrices {
    pub k_sigma: Mat<f64>,
    pub k_p: Mat<f64>,
    pub k_omega: Mat<f64>,
}

impl PrestressMatrices {
    /// k_sigma + k_p + k_omega.
    pub fn sum(&self) -> Mat<f64> {
        &self.k_sigma + &self.k_p + &self.k_omega
    }
}

/// Assemble K_sigma, K_p, K_Omega of harmonic `h` about `prestress` (K_p on the zones flagged
/// in `loaded_zones` only).
#[allow(clippy::too_many_arguments)]
pub fn assemble_prestress(
    meridian: &Meridian,
    mesh: &Mesh,
    walls: &[Wall],
    loaded_zones: &[bool],
    h: Harmonic,
    prestress: &Prestress,
    terms: PrestressTerms,
    gauss_points: usize,
) -> Result<PrestressMatrices, CoreError> {
    check_walls(meridian, walls)?;
    prestress.check(mesh, gauss_points)?;
    let quad = GaussLegendre::new(gauss_points)?;
    let nd = super::element::NODE_DOF * mesh.n_nodes();
    let mut out = PrestressMatrices {
        k_sigma: Mat::zeros(nd, nd),
        k_p: Mat::zeros(nd, nd),
        k_omega: Mat::zeros(nd, nd),
    };
    let ng = prestress.gauss_points;
    for (ie, el) in mesh.elements.iter().enumerate() {
        let dofs = element_dofs(el.nodes);
        let add = |target: &mut Mat<f64>, ke: &Matrix12| {
            for (a, &ga) in dofs.iter().enumerate() {
                for (b, &gb) in dofs.iter().enumerate() {
                    target[(ga, gb)] += ke[a][b];
                }
            }
        };
        if terms.initial_stress {
            let res = &prestress.resultants[ie * ng..(ie + 1) * ng];
            add(
                &mut out.k_sigma,
                &element_initial_stress(meridian, el, h, &quad, res),
            );
        }
        if terms.load_stiffness && loaded_zones[el.zone] {
            add(
                &mut out.k_p,
                &element_load_stiffness(meridian, el, h, prestress.pressure, &quad),
            );
        }
        if terms.centrifugal {
            add(
                &mut out.k_omega,
                &element_centrifugal_softening(
                    meridian,
                    el,
                    &walls[el.zone],
                    h,
                    prestress.omega,
                    &quad,
                ),
            );
        }
    }
    Ok(out)
}

/// Consistent centrifugal load vector (n = 0 cosine), all dof.
pub fn assemble_centrifugal_load(
    meridian: &Meridian,
    mesh: &Mesh,
    walls: &[Wall],
    omega: f64,
    gauss_points: usize,
) -> Result<Vec<f64>, CoreError> {
    check_walls(meridian, walls)?;
    let quad = GaussLegendre::new(gauss_points)?;
    let mut f = vec![0.0; super::element::NODE_DOF * mesh.n_nodes()];
    for el in &mesh.elements {
        let fe = element_centrifugal_load(meridian, el, &walls[el.zone], N0_COSINE, omega, &quad);
        for (a, g) in element_dofs(el.nodes).into_iter().enumerate() {
            f[g] += fe[a];
        }
    }
    Ok(f)
}

/// Recover the resultants at every Gauss point from a full n = 0 cosine dof vector `d`.
pub fn recover_resultants(
    meridian: &Meridian,
    mesh: &Mesh,
    walls: &[Wall],
    d: &[f64],
    gauss_points: usize,
) -> Result<Vec<StressResultants>, CoreError> {
    check_walls(meridian, walls)?;
    let nd = super::element::NODE_DOF * mesh.n_nodes();
    if d.len() != nd {
        return Err(CoreError::Shape {
            what: "static displacement",
            expected: format!("{nd} dof"),
            got: format!("{} dof", d.len()),
        });
    }
    let quad = GaussLegendre::new(gauss_points)?;
    let mut out = vec![StressResultants::default(); mesh.elements.len() * gauss_points];
    for (el, chunk) in mesh.elements.iter().zip(out.chunks_mut(gauss_points)) {
        let q: [f64; ELEMENT_DOF] = element_dofs(el.nodes).map(|g| d[g]);
        element_resultants(meridian, el, &walls[el.zone], &quad, &q, chunk);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::super::element::Fields;
    use super::super::geometry::Segment;
    use super::*;
    use std::f64::consts::PI;

    type V3 = [f64; 3];

    fn cross(a: V3, b: V3) -> V3 {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }

    fn dot(a: V3, b: V3) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    /// Amplitude functions (value, d/ds, d2/ds2) of a test field; v = 0 for n = 0 (the
    /// cosine family has no v there).
    fn field(s: f64, which: usize, n: u32) -> Fields<f64> {
        let mut f = field_any(s, which);
        if n == 0 {
            f.v = [0.0; 3];
        }
        f
    }

    fn field_any(s: f64, which: usize) -> Fields<f64> {
        match which {
            0 => Fields {
                u: [
                    (2.0 * s).sin() + 0.3,
                    2.0 * (2.0 * s).cos(),
                    -4.0 * (2.0 * s).sin(),
                ],
                v: [s.cos() - 0.2 * s, -s.sin() - 0.2, -s.cos()],
                w: [0.5 * s * s + 0.1, s, 1.0],
            },
            _ => Fields {
                u: [s.exp() * 0.2, s.exp() * 0.2, s.exp() * 0.2],
                v: [0.7 - s, -1.0, 0.0],
                w: [
                    (3.0 * s).cos(),
                    -3.0 * (3.0 * s).sin(),
                    -9.0 * (3.0 * s).cos(),
                ],
            },
        }
    }

    /// The Cartesian displacement of the cosine family of harmonic n at (s, th).
    fn disp(m: &Meridian, s: f64, th: f64, n: f64, which: usize) -> V3 {
        let p = m.eval(s);
        let f = field(s, which, n as u32);
        let (c, sn) = (th.cos(), th.sin());
        let t = [p.cos_psi * c, p.cos_psi * sn, p.sin_psi];
        let nn = [p.sin_psi * c, p.sin_psi * sn, -p.cos_psi];
        let e = [-sn, c, 0.0];
        let (cu, sv) = ((n * th).cos(), (n * th).sin());
        std::array::from_fn(|k| f.u[0] * cu * t[k] + f.v[0] * sv * e[k] + f.w[0] * cu * nn[k])
    }

    fn position(m: &Meridian, s: f64, th: f64) -> V3 {
        let p = m.eval(s);
        [p.r * th.cos(), p.r * th.sin(), p.z]
    }

    #[test]
    fn follower_pressure_identity_against_cartesian_cross_products() {
        // Independent check of the local form used by K_p: at a station of a torus arc,
        // Int_0^2pi (d_,s x X_,th + X_,s x d_,th) . delta dth (Cartesian, by central
        // differences, step 1e-5: error ~1e-10) equals
        // -f_n r (phi_s(d) dU + phi_th(d) dV + (e_s + e_th)(d) dW) from `strains`.
        // Asserted 1e-8 relative (the finite-difference error).
        let a = 60f64.to_radians();
        let m = Meridian::new(vec![Segment::arc(
            [1.0 + 0.3 * a.cos(), -0.3 * a.sin()],
            [1.0 + 0.3 * a.cos(), 0.3 * a.sin()],
            [1.0, 0.0],
            true,
        )])
        .unwrap();
        let hs = 1e-5;
        let mut worst = 0.0_f64;
        for n in [0u32, 2, 3] {
            let nf = n as f64;
            for s0 in [0.1, 0.27, 0.5] {
                let p = m.eval(s0);
                let st = strains(&p, nf, &field(s0, 0, n));
                let dl = field(s0, 1, n);
                let local = -circumferential_factor(n)
                    * p.r
                    * (st.phi_s * dl.u[0]
                        + st.phi_th * dl.v[0]
                        + (st.membrane[0] + st.membrane[1]) * dl.w[0]);
                let nth = 64;
                let mut cart = 0.0;
                for k in 0..nth {
                    let th = 2.0 * PI * k as f64 / nth as f64;
                    let diff = |f: &dyn Fn(f64, f64) -> V3, ds: f64, dth: f64| -> V3 {
                        let (a, b) = (f(s0 + ds, th + dth), f(s0 - ds, th - dth));
                        std::array::from_fn(|i| (a[i] - b[i]) / (2.0 * hs))
                    };
                    let d = |s: f64, t: f64| disp(&m, s, t, nf, 0);
                    let x = |s: f64, t: f64| position(&m, s, t);
                    let (d_s, d_t) = (diff(&d, hs, 0.0), diff(&d, 0.0, hs));
                    let (x_s, x_t) = (diff(&x, hs, 0.0), diff(&x, 0.0, hs));
                    let lin = cross(d_s, x_t);
                    let lin2 = cross(x_s, d_t);
                    let delta = disp(&m, s0, th, nf, 1);
                    cart += dot(
                        [lin[0] + lin2[0], lin[1] + lin2[1], lin[2] + lin2[2]],
                        delta,
                    ) * (2.0 * PI / nth as f64);
                }
                let e = (cart - local).abs() / local.abs().max(1e-300);
                worst = worst.max(e);
                assert!(e < 1e-8, "n {n} s {s0}: cartesian {cart} local {local}");
            }
        }
        eprintln!("follower-pressure identity: worst rel. difference {worst:.2e}");
    }

    #[test]
    fn translation_is_free_of_initial_stress_and_load_stiffness() {
        // On a straight (conical) element the nodal values of an exact rigid translation are
        // interpolated exactly; K_sigma q = K_p q = 0 to round-off (1e-13 of |K| |q|).
        let cone = Meridian::new(vec![Segment::line([1.0, 0.0], [0.4, 0.8])]).unwrap();
        let el = MeshElement {
            nodes: [0, 1],
            zone: 0,
            s: [0.1, 0.6],
        };
        let q = GaussLegendre::new(8).unwrap();
        let res = [StressResultants {
            n_s: 0.7,
            n_th: -1.3,
            ..Default::default()
        }; 8];
        // n = 0 axial translation (U = sin psi, W = -cos psi) and n = 1 lateral translation
        // (U = cos psi, W = sin psi, V = -1); on a line psi is constant and 1/R1 = 0.
        let p = cone.eval(0.3);
        let (c, s) = (p.cos_psi, p.sin_psi);
        for (n, node) in [
            (0u32, [-c, s, 0.0, 0.0, 0.0, 0.0]),
            (1, [s, c, -1.0, 0.0, 0.0, 0.0]),
        ] {
            let h = Harmonic {
                n,
                family: Family::Cosine,
            };
            let qv: [f64; 12] = std::array::from_fn(|i| node[i % 6]);
            let ks = element_initial_stress(&cone, &el, h, &q, &res);
            let kp = element_load_stiffness(&cone, &el, h, 2.0, &q);
            for k in [&ks, &kp] {
                let scale = k.iter().flatten().fold(0.0_f64, |a, v| a.max(v.abs()));
                for row in k.iter() {
                    let v: f64 = row.iter().zip(&qv).map(|(a, b)| a * b).sum();
                    assert!(v.abs() < 1e-13 * scale, "n {n}: {v:e}");
                }
            }
        }
    }
}
