//! Geometrically nonlinear axisymmetric static equilibrium (n = 0, cosine family: u, w, beta,
//! du/ds; v = 0) under follower pressure and centrifugal load, on Sanders' moderate-rotation
//! theory (`docs/shell-theory.md`, "Moderate-rotation nonlinear terms", "Follower pressure").
//!
//! Strain measure. For the axisymmetric state phi_th = phi = 0, so
//! eps_s = e_s + (1/2) phi_s^2, eps_th = e_th, g_sth = 0 (v = 0), and the curvatures are the
//! linear k_s, k_th. The strain energy is U = (1/2) 2 pi Int (eps^T A eps + 2 eps^T B k +
//! k^T D k) r ds on the reference meridian.
//!
//! Internal force f_int = dU/dd = 2 pi Int (B_t^T [N; M]) r ds with the tangent strain rows
//! B_t = B_0 + B_L(d): B_0 the linear rows of [`super::element::strains`], B_L(d) = phi_s(d)
//! phi_s' on the eps_s row (phi_s' the rotation row). Tangent stiffness
//! K_T = 2 pi Int (B_t^T C B_t + N_s phi_s'^T phi_s') r ds, which splits into the paper's parts:
//! linear B_0^T C B_0; first-order (linear in d) B_0^T C B_L + B_L^T C B_0 and the
//! initial-stress term with the linear part of N_s; second-order (quadratic in d) B_L^T C B_L and
//! the initial-stress term with the nonlinear part (1/2) A11 phi_s^2 of N_s.
//!
//! Follower pressure, exactly on the deformed axisymmetric surface x = X + u t + w n: with
//! t_,s = -n/R1, n_,s = t/R1, x_,s = (1 + e_s) t - phi_s n and x_,th = r_def e_th,
//! r_def = r + u cos psi + w sin psi = r (1 + e_th) (exact for n = 0). With n x e_th = t and
//! t x e_th = -n, x_,s x x_,th = -r_def ((1 + e_s) n + phi_s t), so the work of p (positive
//! along +n, the convention of [`super::prestress`]) is
//!
//! ```text
//! delta^T f_p = 2 pi p Int r (1 + e_th) [(1 + e_s) delta W + phi_s delta U] ds,
//! ```
//!
//! exact in d (e_s, e_th, phi_s the LINEAR strain and rotation of d: no approximation), and its
//! derivative K_pd = d f_p / dd; -K_pd at d = 0 is the linearised load stiffness
//! [`super::prestress::element_load_stiffness`] of n = 0.
//!
//! Centrifugal load: body force I0 Omega^2 (r + d_r) e_r on the reference mass,
//! delta^T f_Omega = 2 pi Int I0 Omega^2 (r + d_r) delta D_r r ds with D_r = cos psi U +
//! sin psi W, and d f_Omega / dd = 2 pi Int I0 Omega^2 D_r^T D_r r ds (minus the n = 0 radial
//! part of [`super::prestress::element_centrifugal_softening`]).
//!
//! Load factor lambda scales p and Omega^2: R(d, lambda) = f_int(d) - lambda (f_p(d) + f_Omega(d)).
//!
//! Vibration: [`ShellModel::modes_prestressed`] about [`Equilibrium::prestress`] uses the
//! nonlinear resultants on the undeformed geometry; [`ShellModel::modes_deformed`] uses the
//! stiffness of harmonic n linearised about the deformed state ([`element_deformed_stiffness`]:
//! the paper's first-order nonlinear stiffness and the follower pressure on the deformed
//! surface). Note that Sanders' moderate-rotation strain is rotation-invariant only to O(strain):
//! a rigid rotation of an inflated free sphere keeps omega^2 = p (1 + x) x / I0 (x = w/R), which
//! the tests check in closed form.

use super::assembly::{check_walls, element_dofs};
use super::band_assembly::reduced_half_bandwidth;
use super::band_lu::Band;
use super::constraints::Reduction;
use super::element::{
    add_rank, element_frame, element_mask, field_rows, mirror, strains, Family, Harmonic, Matrix12,
    Row, ELEMENT_DOF,
};
use super::geometry::Meridian;
use super::laminate::Wall;
use super::mesh::{Mesh, MeshElement};
use super::model::ShellModel;
use super::prestress::{check_loads, Prestress, StressResultants};
use super::quadrature::GaussLegendre;
use crate::error::CoreError;
use faer::Mat;

const N0_COSINE: Harmonic = Harmonic {
    n: 0,
    family: Family::Cosine,
};
const FAC: f64 = 2.0 * std::f64::consts::PI;

/// Internal force, external load and their derivatives of one element at its dof `q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementNonlinear {
    /// f_int = dU/dq.
    pub f_int: [f64; ELEMENT_DOF],
    /// K_T = d f_int / dq (symmetric).
    pub k_t: Matrix12,
    /// f_p + f_Omega (at load factor 1).
    pub f_ext: [f64; ELEMENT_DOF],
    /// d (f_p + f_Omega) / dq (row i: the test dof; not symmetric).
    pub k_ext: Matrix12,
}

/// What a Gauss point of an element contributes independently of the displacement: the
/// linear strain rows, the rotation row, the load rows and the volume weight. A solve
/// computes them once ([`NewtonSystem`]), not at every iteration: the same bits, and about
/// 40 % of a Newton iteration on the reference tire saved (the meridian evaluation, Hermite
/// rows and Sanders' relations at every point).
#[derive(Debug, Clone, Copy)]
struct PointRows {
    /// Rows of (e_s, e_th, g_sth, k_s, k_th, k_sth).
    lin: [Row; 6],
    /// Row of phi_s.
    phi: Row,
    /// Rows of W and U.
    w: Row,
    u: Row,
    /// Row of the radial displacement cos psi U + sin psi W.
    dr: Row,
    r: f64,
    /// Weight x length x r x 2 pi.
    dv: f64,
}

/// The Gauss points of element `el`.
fn element_points<'a>(
    meridian: &'a Meridian,
    el: &'a MeshElement,
    quad: &'a GaussLegendre,
) -> impl Iterator<Item = PointRows> + 'a {
    let (len, k1) = element_frame(meridian, el);
    let mask = element_mask(N0_COSINE);
    quad.points()
        .iter()
        .zip(quad.weights())
        .map(move |(&xi, &wq)| {
            let p = meridian.eval_in_segment(el.zone, el.s[0] + xi * len);
            let f = field_rows(xi, len, k1, &mask);
            let st = strains(&p, 0.0, &f);
            PointRows {
                lin: st.generalized(),
                phi: st.phi_s,
                w: f.w[0],
                u: f.u[0],
                dr: f.u[0] * p.cos_psi + f.w[0] * p.sin_psi,
                r: p.r,
                dv: wq * len * p.r * FAC,
            }
        })
}

/// The nonlinear strains (eps_s, eps_th, g_sth, k_s, k_th, k_sth) at one point and the
/// tangent rows d eps / dq.
struct PointState {
    eps: [f64; 6],
    bt: [Row; 6],
    phi_s: f64,
}

fn point_state(g: &PointRows, q: &[f64; ELEMENT_DOF]) -> PointState {
    let phi_s = g.phi.dot(q);
    let mut bt = g.lin;
    let mut eps = [0.0; 6];
    for (e, b) in eps.iter_mut().zip(&bt) {
        *e = b.dot(q);
    }
    eps[0] += 0.5 * phi_s * phi_s;
    bt[0] = bt[0] + g.phi * phi_s;
    PointState { eps, bt, phi_s }
}

/// N = A eps + B k, M = B eps + D k at one point.
fn resultants(c: &[[f64; 6]; 6], eps: &[f64; 6]) -> [f64; 6] {
    let mut s = [0.0; 6];
    for (si, ci) in s.iter_mut().zip(c) {
        *si = ci.iter().zip(eps).map(|(a, b)| a * b).sum();
    }
    s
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

/// f_int, K_T, f_p + f_Omega and its derivative for one element at dof `q` (module docs), for
/// pressure `pressure` and rotation speed `omega` (load factor 1).
pub fn element_nonlinear(
    meridian: &Meridian,
    el: &MeshElement,
    wall: &Wall,
    quad: &GaussLegendre,
    q: &[f64; ELEMENT_DOF],
    pressure: f64,
    omega: f64,
) -> ElementNonlinear {
    let points = element_points(meridian, el, quad);
    element_nonlinear_at(points, wall, q, pressure, omega, true)
}

/// [`element_nonlinear`] from the element's Gauss points, the two tangents only with
/// `tangent` (else left zero): the forces alone cost a fraction of the whole, and are the
/// same bits either way.
fn element_nonlinear_at(
    points: impl IntoIterator<Item = impl std::borrow::Borrow<PointRows>>,
    wall: &Wall,
    q: &[f64; ELEMENT_DOF],
    pressure: f64,
    omega: f64,
    tangent: bool,
) -> ElementNonlinear {
    let c = wall.abd();
    let mut out = ElementNonlinear {
        f_int: [0.0; ELEMENT_DOF],
        k_t: [[0.0; ELEMENT_DOF]; ELEMENT_DOF],
        f_ext: [0.0; ELEMENT_DOF],
        k_ext: [[0.0; ELEMENT_DOF]; ELEMENT_DOF],
    };
    let w2 = omega * omega * wall.mass.i0;
    for g in points {
        let g = g.borrow();
        let ps = point_state(g, q);
        let dv = g.dv;
        let s = resultants(&c, &ps.eps);
        // Internal force.
        for (b, si) in ps.bt.iter().zip(s) {
            for (fi, bj) in out.f_int.iter_mut().zip(b.0) {
                *fi += dv * si * bj;
            }
        }
        if tangent {
            // Material tangent B_t^T C B_t and initial stress N_s phi_s'^T phi_s' as one
            // rank-7 update of full rows (the contiguous inner loop vectorises; symmetric
            // outer products on the upper triangle did not), mirrored below.
            let mut rows = [Row::ZERO; 7];
            let mut crows = [Row::ZERO; 7];
            rows[..6].copy_from_slice(&ps.bt);
            rows[6] = g.phi;
            for (ci, cbi) in c.iter().zip(crows.iter_mut()) {
                for (&cij, bj) in ci.iter().zip(&ps.bt) {
                    if cij != 0.0 {
                        *cbi = *cbi + *bj * (cij * dv);
                    }
                }
            }
            crows[6] = g.phi * (dv * s[0]);
            add_rank(&mut out.k_t, &rows, &crows);
        }
        // Follower pressure on the deformed surface.
        if pressure != 0.0 {
            let (e_s_row, e_th_row) = (&g.lin[0], &g.lin[1]);
            let e_s = e_s_row.dot(q);
            let e_th = e_th_row.dot(q);
            let cp = pressure * dv;
            let (a_w, a_u) = ((1.0 + e_th) * (1.0 + e_s), (1.0 + e_th) * ps.phi_s);
            for ((fi, wi), ui) in out.f_ext.iter_mut().zip(g.w.0).zip(g.u.0) {
                *fi += cp * (a_w * wi + a_u * ui);
            }
            if tangent {
                let dw = *e_th_row * (1.0 + e_s) + *e_s_row * (1.0 + e_th);
                let du = *e_th_row * ps.phi_s + g.phi * (1.0 + e_th);
                add_outer(&mut out.k_ext, &g.w, &dw, cp);
                add_outer(&mut out.k_ext, &g.u, &du, cp);
            }
        }
        // Centrifugal load on the deformed radius.
        if w2 != 0.0 {
            let rdef = g.r + g.dr.dot(q);
            let co = w2 * dv;
            for (fi, di) in out.f_ext.iter_mut().zip(g.dr.0) {
                *fi += co * rdef * di;
            }
            if tangent {
                add_outer(&mut out.k_ext, &g.dr, &g.dr, co);
            }
        }
    }
    if tangent {
        mirror(&mut out.k_t);
    }
    out
}

/// The nonlinear resultants (from eps, not e) at the Gauss points of one element, into `out`.
pub fn element_nonlinear_resultants(
    meridian: &Meridian,
    el: &MeshElement,
    wall: &Wall,
    quad: &GaussLegendre,
    q: &[f64; ELEMENT_DOF],
    out: &mut [StressResultants],
) {
    let c = wall.abd();
    for (g, o) in element_points(meridian, el, quad).zip(out.iter_mut()) {
        let s = resultants(&c, &point_state(&g, q).eps);
        *o = StressResultants {
            n_s: s[0],
            n_th: s[1],
            m_s: s[3],
            m_th: s[4],
        };
    }
}

/// The assembled nonlinear system at a full n = 0 dof vector `d` (all dof).
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearSystem {
    pub f_int: Vec<f64>,
    /// Dense K_T, row-major n x n.
    pub k_t: Vec<f64>,
    /// f_p + f_Omega at load factor 1.
    pub f_ext: Vec<f64>,
    /// d f_ext / dd, row-major n x n.
    pub k_ext: Vec<f64>,
}

/// Assemble [`NonlinearSystem`] over the mesh.
#[allow(clippy::too_many_arguments)]
pub fn assemble_nonlinear(
    meridian: &Meridian,
    mesh: &Mesh,
    walls: &[Wall],
    loaded_zones: &[bool],
    d: &[f64],
    pressure: f64,
    omega: f64,
    gauss_points: usize,
) -> Result<NonlinearSystem, CoreError> {
    check_walls(meridian, walls)?;
    let nd = super::element::NODE_DOF * mesh.n_nodes();
    if d.len() != nd {
        return Err(CoreError::Shape {
            what: "nonlinear static displacement",
            expected: format!("{nd} dof"),
            got: format!("{} dof", d.len()),
        });
    }
    let quad = GaussLegendre::new(gauss_points)?;
    let mut sys = NonlinearSystem {
        f_int: vec![0.0; nd],
        k_t: vec![0.0; nd * nd],
        f_ext: vec![0.0; nd],
        k_ext: vec![0.0; nd * nd],
    };
    for el in &mesh.elements {
        let dofs = element_dofs(el.nodes);
        let q: [f64; ELEMENT_DOF] = dofs.map(|g| d[g]);
        let p = if loaded_zones[el.zone] { pressure } else { 0.0 };
        let e = element_nonlinear(meridian, el, &walls[el.zone], &quad, &q, p, omega);
        for (a, &ga) in dofs.iter().enumerate() {
            sys.f_int[ga] += e.f_int[a];
            sys.f_ext[ga] += e.f_ext[a];
            for (b, &gb) in dofs.iter().enumerate() {
                sys.k_t[ga * nd + gb] += e.k_t[a][b];
                sys.k_ext[ga * nd + gb] += e.k_ext[a][b];
            }
        }
    }
    Ok(sys)
}

/// The nonlinear resultants at every Gauss point from a full n = 0 dof vector `d`.
pub fn recover_nonlinear_resultants(
    meridian: &Meridian,
    mesh: &Mesh,
    walls: &[Wall],
    d: &[f64],
    gauss_points: usize,
) -> Result<Vec<StressResultants>, CoreError> {
    check_walls(meridian, walls)?;
    let quad = GaussLegendre::new(gauss_points)?;
    let mut out = vec![StressResultants::default(); mesh.elements.len() * gauss_points];
    for (el, chunk) in mesh.elements.iter().zip(out.chunks_mut(gauss_points)) {
        let q: [f64; ELEMENT_DOF] = element_dofs(el.nodes).map(|g| d[g]);
        element_nonlinear_resultants(meridian, el, &walls[el.zone], &quad, &q, chunk);
    }
    Ok(out)
}

/// Solve A x = b in place (A dense row-major n x n, destroyed) by Gaussian elimination without
/// pivoting; every pivot must be positive (for the symmetric positive-definite tangent of a
/// stable equilibrium this is Cholesky's condition; K_p's antisymmetric edge part is small).
/// Returns the index of the first non-positive (or non-finite) pivot on failure.
pub fn solve_positive_pivots(a: &mut [f64], b: &mut [f64]) -> Result<(), usize> {
    let n = b.len();
    let scale = (0..n).fold(0.0_f64, |m, i| m.max(a[i * n + i].abs()));
    for k in 0..n {
        let piv = a[k * n + k];
        if piv.is_nan() || piv <= 1e-14 * scale || !piv.is_finite() {
            return Err(k);
        }
        let (top, rest) = a.split_at_mut((k + 1) * n);
        let rowk = &top[k * n..];
        for i in (k + 1)..n {
            let ri = &mut rest[(i - k - 1) * n..(i - k) * n];
            let l = ri[k] / piv;
            if l == 0.0 {
                continue;
            }
            for (x, y) in ri[k..].iter_mut().zip(&rowk[k..]) {
                *x -= l * y;
            }
            b[i] -= l * b[k];
        }
    }
    for k in (0..n).rev() {
        let s: f64 = ((k + 1)..n).map(|j| a[k * n + j] * b[j]).sum();
        b[k] = (b[k] - s) / a[k * n + k];
    }
    Ok(())
}

/// Which incremental scheme [`ShellModel::nonlinear_static`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// Load increments with full Newton-Raphson iterations in each.
    Newton,
    /// The self-correcting incremental (Euler) scheme: one tangent solve per increment, no
    /// iterations; the residual left by the previous increment is carried into the next
    /// (delta d = -K_T(d_i, lambda_{i+1})^-1 R(d_i, lambda_{i+1})). First order in the increment.
    SelfCorrecting,
}

/// Options of the nonlinear static solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Equal increments of the load factor from 0 to 1 (>= 1).
    pub increments: usize,
    /// Newton iterations (tangent solves) allowed per increment.
    pub max_iterations: usize,
    /// Convergence: ||R|| <= tol ||lambda f_ext|| and ||delta d|| <= tol ||d|| (reduced dof).
    pub tol: f64,
    pub scheme: Scheme,
    /// Newton only: how many times a failing increment may be retried from the last converged
    /// state with half the load step (0: fail at once). With cutbacks, `increments` is the
    /// initial step count and the load steps adapt to the problem.
    pub cutbacks: usize,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            increments: 1,
            max_iterations: 30,
            tol: 1e-10,
            scheme: Scheme::Newton,
            cutbacks: 0,
        }
    }
}

/// One load increment of the iteration history.
#[derive(Debug, Clone, PartialEq)]
pub struct IncrementRecord {
    /// The load factor lambda of the increment.
    pub load_factor: f64,
    /// Tangent solves made in it.
    pub iterations: usize,
    /// ||R|| (reduced) at each iterate, the first at the start of the increment (for the
    /// self-correcting scheme: before and after its single step).
    pub residuals: Vec<f64>,
    /// ||lambda f_ext|| (reduced) at the last iterate, the reference of the tolerance.
    pub load_norm: f64,
}

/// A nonlinear axisymmetric equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// The n = 0 cosine displacement, all dof.
    pub displacement: Vec<f64>,
    /// Resultants from the nonlinear strains, for [`ShellModel::modes_prestressed`].
    pub prestress: Prestress,
    pub history: Vec<IncrementRecord>,
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The reduced problem: elimination, and the axial-translation penalty of a free shell.
struct Reduced {
    red: Reduction,
    /// c m with m = T^T M t, and m (empty for a shell held axially).
    cm: Vec<f64>,
    m: Vec<f64>,
}

impl ShellModel {
    fn nonlinear_reduced(&self, pressure: f64) -> Result<Reduced, CoreError> {
        let red = self.equilibrium_reduction()?;
        let t = self.axial_translation();
        let y: Vec<f64> = red.free_dofs().iter().map(|&i| t[i]).collect();
        let tt = red.expand(&y);
        let tmax = t.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let free_axially = tt.iter().zip(&t).all(|(a, b)| (a - b).abs() <= 1e-9 * tmax);
        if !free_axially {
            return Ok(Reduced {
                red,
                cm: Vec::new(),
                m: Vec::new(),
            });
        }
        // As in `static_solve`: the axial balance, and the rank-one term c m m^T with
        // c = max K_ii / max m_i^2.
        self.check_axial_balance(pressure)?;
        let g = self.assemble(N0_COSINE)?;
        let kr = red.reduce_matrix(&g.k);
        // M t by hand: faer's `*` would take its global (rayon) parallelism.
        let mfull: Vec<f64> = (0..t.len())
            .map(|i| (0..t.len()).map(|j| g.m[(i, j)] * t[j]).sum())
            .collect();
        let m = red.reduce_vector(&mfull);
        let kmax = (0..kr.nrows()).fold(0.0_f64, |a, i| a.max(kr[(i, i)].abs()));
        let mmax = m.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        if mmax == 0.0 {
            return Ok(Reduced {
                red,
                cm: Vec::new(),
                m: Vec::new(),
            });
        }
        let c = kmax / (mmax * mmax);
        Ok(Reduced {
            red,
            cm: m.iter().map(|v| c * v).collect(),
            m,
        })
    }

    /// The full nonlinear system (f_int, K_T, f_p + f_Omega and its derivative at load factor
    /// 1) at the n = 0 cosine displacement `d` (all dof): [`super::nonlinear`].
    pub fn nonlinear_system(
        &self,
        d: &[f64],
        pressure: f64,
        omega: f64,
    ) -> Result<NonlinearSystem, CoreError> {
        check_loads(pressure, omega)?;
        assemble_nonlinear(
            &self.meridian,
            &self.mesh,
            &self.zones,
            &self.loaded_zones,
            d,
            pressure,
            omega,
            self.options.gauss_points,
        )
    }

    /// Reduced residual, load norm and (optionally) tangent at reduced dof `y`, load factor
    /// `lambda`, through the dense full matrices: the former path, the reference of
    /// [`TangentStorage::Dense`].
    #[cfg(test)]
    #[allow(clippy::too_many_arguments)]
    fn nonlinear_reduced_state(
        &self,
        r: &Reduced,
        y: &[f64],
        lambda: f64,
        pressure: f64,
        omega: f64,
        tangent: bool,
    ) -> Result<(Vec<f64>, f64, Vec<f64>), CoreError> {
        let d = r.red.expand(y);
        let sys = self.nonlinear_system(&d, pressure, omega)?;
        let fe = r.red.reduce_vector(&sys.f_ext);
        let mut res = r.red.reduce_vector(&sys.f_int);
        let my: f64 = r.m.iter().zip(y).map(|(a, b)| a * b).sum();
        for (i, ri) in res.iter_mut().enumerate() {
            *ri -= lambda * fe[i];
            if !r.cm.is_empty() {
                *ri += r.cm[i] * my;
            }
        }
        let load = lambda * norm(&fe);
        let mut kt = Vec::new();
        if tangent {
            let nd = d.len();
            let full = Mat::from_fn(nd, nd, |i, j| {
                sys.k_t[i * nd + j] - lambda * sys.k_ext[i * nd + j]
            });
            let kr = r.red.reduce_matrix(&full);
            let nr = kr.nrows();
            kt = vec![0.0; nr * nr];
            for i in 0..nr {
                for j in 0..nr {
                    kt[i * nr + j] = kr[(i, j)];
                    if !r.cm.is_empty() {
                        kt[i * nr + j] += r.cm[i] * r.m[j];
                    }
                }
            }
        }
        Ok((res, load, kt))
    }

    /// f_int and f_ext at the full dof `d` into `f_int`, `f_ext` (overwritten) and, with
    /// `band`, the REDUCED tangent T^T (K_T - lambda K_ext) T straight into it element by
    /// element through the elimination map (as [`super::band_assembly`] does for symmetric
    /// matrices; no dense matrix, no allocation).
    #[allow(clippy::too_many_arguments)]
    fn assemble_nonlinear_band(
        &self,
        red: &Reduction,
        points: &[PointRows],
        d: &[f64],
        lambda: f64,
        pressure: f64,
        omega: f64,
        f_int: &mut [f64],
        f_ext: &mut [f64],
        mut band: Option<&mut Band>,
    ) {
        f_int.fill(0.0);
        f_ext.fill(0.0);
        if let Some(b) = band.as_deref_mut() {
            b.set_zero();
        }
        let gp = self.options.gauss_points;
        for (el, pts) in self.mesh.elements.iter().zip(points.chunks_exact(gp)) {
            let dofs = element_dofs(el.nodes);
            let q: [f64; ELEMENT_DOF] = dofs.map(|g| d[g]);
            let p = if self.loaded_zones[el.zone] {
                pressure
            } else {
                0.0
            };
            let e = element_nonlinear_at(pts, &self.zones[el.zone], &q, p, omega, band.is_some());
            for (a, &ga) in dofs.iter().enumerate() {
                f_int[ga] += e.f_int[a];
                f_ext[ga] += e.f_ext[a];
            }
            let Some(b) = band.as_deref_mut() else {
                continue;
            };
            let rows: [&[(usize, f64)]; ELEMENT_DOF] =
                std::array::from_fn(|a| red.map_row(dofs[a]));
            for (a, ra) in rows.iter().enumerate() {
                if ra.is_empty() {
                    continue;
                }
                for (bb, rb) in rows.iter().enumerate() {
                    let v = e.k_t[a][bb] - lambda * e.k_ext[a][bb];
                    if v == 0.0 {
                        continue;
                    }
                    for &(i, ci) in *ra {
                        for &(j, cj) in *rb {
                            b.add(i, j, ci * v * cj);
                        }
                    }
                }
            }
        }
    }

    /// The geometrically nonlinear axisymmetric equilibrium (n = 0 cosine) under the follower
    /// pressure `pressure` (along the tirefe normal, positive outward; [`super::prestress`])
    /// and the rotation `omega` about the axis, by load increments ([`NewtonOptions`]; module
    /// docs of [`super::nonlinear`] for the energy, the loads and the tangent).
    ///
    /// Free shells are treated as by [`ShellModel::static_solve`] (the axial translation removed
    /// by the rank-one term c m m^T added to the tangent and c m (m^T d) to the residual; an
    /// unbalanced load is rejected), so the small-load limit is the linear solution.
    ///
    /// The reduced tangent K_T - lambda K_ext goes element by element straight into band
    /// storage and is solved by a band LU without pivoting ([`super::band_lu`]; for a free
    /// shell the rank-one term fills it, and a dense LU of it is used), O(n b^2) per
    /// iteration instead of O(n^3).
    ///
    /// Errors: non-finite loads ([`CoreError::InvalidParameter`]), bad options
    /// ([`CoreError::InvalidParameter`]), [`CoreError::UnbalancedLoad`], and
    /// [`CoreError::NotConverged`] (iteration limit, residual growing a hundredfold over the
    /// increment's initial residual, a non-positive or non-finite pivot of the reduced
    /// tangent) with the last converged load factor and the last residual norm. The
    /// self-correcting scheme returns its state after the last increment; its residual there
    /// is in the history.
    pub fn nonlinear_static(
        &self,
        pressure: f64,
        omega: f64,
        opts: &NewtonOptions,
    ) -> Result<Equilibrium, CoreError> {
        self.nonlinear_static_with(pressure, omega, opts, TangentStorage::Band)
    }

    /// [`ShellModel::nonlinear_static`] with a choice of tangent storage (tests compare them).
    pub(super) fn nonlinear_static_with(
        &self,
        pressure: f64,
        omega: f64,
        opts: &NewtonOptions,
        storage: TangentStorage,
    ) -> Result<Equilibrium, CoreError> {
        check_loads(pressure, omega)?;
        if opts.increments == 0 {
            return Err(CoreError::InvalidParameter {
                what: "load increments",
                value: 0.0,
                rule: "must be at least 1",
            });
        }
        if !(opts.tol > 0.0 && opts.tol.is_finite()) {
            return Err(CoreError::InvalidParameter {
                what: "Newton tolerance",
                value: opts.tol,
                rule: "must be positive and finite",
            });
        }
        let mut w = NewtonSystem::new(self, pressure, omega, storage)?;
        let mut y = vec![0.0; w.r.red.n_reduced()];
        let mut history = Vec::with_capacity(opts.increments);
        let mut converged_lambda = 0.0;
        let fail = |reason: String, lambda: f64, residual: f64| CoreError::NotConverged {
            reason,
            load_factor: lambda,
            residual,
        };
        let mut step = 1.0 / opts.increments as f64;
        let mut cuts = 0;
        while converged_lambda < 1.0 {
            let lambda = if converged_lambda + step >= 1.0 - 1e-12 {
                1.0
            } else {
                converged_lambda + step
            };
            match opts.scheme {
                Scheme::SelfCorrecting => {
                    let mut rec = IncrementRecord {
                        load_factor: lambda,
                        iterations: 0,
                        residuals: Vec::new(),
                        load_norm: 0.0,
                    };
                    let (mut res, load) = w.state(&y, lambda, true)?;
                    let rn = norm(&res);
                    rec.residuals.push(rn);
                    rec.load_norm = load;
                    if let Err(k) = w.solve(&mut res) {
                        return Err(fail(
                            format!("non-positive pivot {k} of the reduced tangent"),
                            converged_lambda,
                            rn,
                        ));
                    }
                    for (a, b) in y.iter_mut().zip(&res) {
                        *a -= b;
                    }
                    rec.iterations = 1;
                    let (res, _) = w.state(&y, lambda, false)?;
                    let rn = norm(&res);
                    rec.residuals.push(rn);
                    if !rn.is_finite() {
                        return Err(fail("non-finite residual".into(), converged_lambda, rn));
                    }
                    history.push(rec);
                }
                Scheme::Newton => {
                    let start = y.clone();
                    match newton_increment(&mut w, &mut y, lambda, opts)? {
                        Ok(rec) => history.push(rec),
                        Err(_) if cuts < opts.cutbacks => {
                            // Retry from the last converged state with half the step.
                            y = start;
                            step *= 0.5;
                            cuts += 1;
                            continue;
                        }
                        Err((reason, rn)) => {
                            let reason = if cuts > 0 {
                                format!("{reason} (after {cuts} step cutbacks)")
                            } else {
                                reason
                            };
                            return Err(fail(reason, converged_lambda, rn));
                        }
                    }
                }
            }
            converged_lambda = lambda;
        }
        let displacement = w.r.red.expand(&y);
        let prestress = self.prestress_nonlinear(displacement.clone(), pressure, omega)?;
        Ok(Equilibrium {
            displacement,
            prestress,
            history,
        })
    }

    /// The prestress of a nonlinear state: N = A eps + B k, M = B eps + D k at every Gauss point
    /// with the nonlinear strains eps (module docs of [`super::nonlinear`]).
    pub fn prestress_nonlinear(
        &self,
        displacement: Vec<f64>,
        pressure: f64,
        omega: f64,
    ) -> Result<Prestress, CoreError> {
        check_loads(pressure, omega)?;
        let nd = self.n_dof();
        if displacement.len() != nd {
            return Err(CoreError::Shape {
                what: "nonlinear static displacement",
                expected: format!("{nd} dof"),
                got: format!("{} dof", displacement.len()),
            });
        }
        let resultants = recover_nonlinear_resultants(
            &self.meridian,
            &self.mesh,
            &self.zones,
            &displacement,
            self.options.gauss_points,
        )?;
        Ok(Prestress {
            pressure,
            omega,
            gauss_points: self.options.gauss_points,
            resultants,
            displacement,
        })
    }
}

/// How [`ShellModel::nonlinear_static_with`] stores and solves the reduced tangent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum TangentStorage {
    /// Assembled straight into band storage through the elimination map, solved by a band LU
    /// ([`super::band_lu`]). An axially free shell's rank-one term c m m^T fills the matrix:
    /// then the band is copied to a dense matrix, the term added and the dense LU used (a
    /// Sherman-Morrison solve on the band LU of the matrix without the term would factor a
    /// (nearly) singular matrix, the rigid translation being a near null vector, and would
    /// change which pivot fails; the dense LU keeps the semantics and is as costly as before).
    Band,
    /// The former path, kept as the reference of the tests: the dense full K_T and K_ext
    /// ([`ShellModel::nonlinear_system`]), dense T^T K T, dense LU.
    #[cfg(test)]
    Dense,
}

/// One nonlinear solve's reduced problem, loads and work storage (reused by every
/// evaluation: no per-iteration matrix allocation on the band path).
struct NewtonSystem<'a> {
    model: &'a ShellModel,
    r: Reduced,
    pressure: f64,
    omega: f64,
    storage: TangentStorage,
    /// The Gauss points of every element, element-major.
    points: Vec<PointRows>,
    /// Full f_int and f_ext.
    f_int: Vec<f64>,
    f_ext: Vec<f64>,
    band: Band,
    /// The dense reduced tangent (row-major) when it is the one solved (rank-one term, or the
    /// dense storage).
    dense: Vec<f64>,
}

impl<'a> NewtonSystem<'a> {
    fn new(
        model: &'a ShellModel,
        pressure: f64,
        omega: f64,
        storage: TangentStorage,
    ) -> Result<Self, CoreError> {
        check_walls(&model.meridian, &model.zones)?;
        let r = model.nonlinear_reduced(pressure)?;
        let nr = r.red.n_reduced();
        let hb = reduced_half_bandwidth(&r.red, &model.mesh);
        let nd = model.n_dof();
        let quad = GaussLegendre::new(model.options.gauss_points)?;
        let points = model
            .mesh
            .elements
            .iter()
            .flat_map(|el| element_points(&model.meridian, el, &quad))
            .collect();
        Ok(Self {
            model,
            points,
            band: Band::zeros(
                if storage == TangentStorage::Band {
                    nr
                } else {
                    0
                },
                hb,
            ),
            r,
            pressure,
            omega,
            storage,
            f_int: vec![0.0; nd],
            f_ext: vec![0.0; nd],
            dense: Vec::new(),
        })
    }

    /// Reduced residual and load norm at reduced dof `y`, load factor `lambda`; with `tangent`
    /// also the reduced tangent, kept for [`NewtonSystem::solve`].
    fn state(
        &mut self,
        y: &[f64],
        lambda: f64,
        tangent: bool,
    ) -> Result<(Vec<f64>, f64), CoreError> {
        let r = &self.r;
        match self.storage {
            #[cfg(test)]
            TangentStorage::Dense => {
                let (res, load, kt) = self.model.nonlinear_reduced_state(
                    r,
                    y,
                    lambda,
                    self.pressure,
                    self.omega,
                    tangent,
                )?;
                if tangent {
                    self.dense = kt;
                }
                Ok((res, load))
            }
            TangentStorage::Band => {
                let d = r.red.expand(y);
                self.model.assemble_nonlinear_band(
                    &r.red,
                    &self.points,
                    &d,
                    lambda,
                    self.pressure,
                    self.omega,
                    &mut self.f_int,
                    &mut self.f_ext,
                    tangent.then_some(&mut self.band),
                );
                let fe = r.red.reduce_vector(&self.f_ext);
                let mut res = r.red.reduce_vector(&self.f_int);
                let my: f64 = r.m.iter().zip(y).map(|(a, b)| a * b).sum();
                for (i, ri) in res.iter_mut().enumerate() {
                    *ri -= lambda * fe[i];
                    if !r.cm.is_empty() {
                        *ri += r.cm[i] * my;
                    }
                }
                if tangent && !r.cm.is_empty() {
                    let nr = res.len();
                    self.dense = self.band.to_dense_row_major();
                    for (i, row) in self.dense.chunks_exact_mut(nr).enumerate() {
                        for (kij, mj) in row.iter_mut().zip(&r.m) {
                            *kij += r.cm[i] * mj;
                        }
                    }
                }
                Ok((res, lambda * norm(&fe)))
            }
        }
    }

    /// `res` <- K^-1 res with the tangent of the last `state(.., true)` (consumed: the
    /// factorisation overwrites it); the index of the first non-positive pivot on failure
    /// ([`solve_positive_pivots`]).
    fn solve(&mut self, res: &mut [f64]) -> Result<(), usize> {
        if self.storage == TangentStorage::Band && self.r.cm.is_empty() {
            self.band.solve_positive_pivots(res)
        } else {
            solve_positive_pivots(&mut self.dense, res)
        }
    }
}

/// Newton iterations of one load increment from `y` (updated in place) to load factor
/// `lambda`: the record, or why it failed and the last residual norm.
///
/// The tangent is skipped where the iterate can only pass the convergence test or stop (the
/// previous step already meets its tolerance, so only the residual decides); if the test
/// then fails after all, the state is evaluated again with the tangent (the same residual
/// bits). This saves one tangent per increment and changes nothing else.
#[allow(clippy::type_complexity)]
fn newton_increment(
    w: &mut NewtonSystem,
    y: &mut [f64],
    lambda: f64,
    opts: &NewtonOptions,
) -> Result<Result<IncrementRecord, (String, f64)>, CoreError> {
    let mut rec = IncrementRecord {
        load_factor: lambda,
        iterations: 0,
        residuals: Vec::new(),
        load_norm: 0.0,
    };
    let mut last_step = f64::INFINITY;
    loop {
        let yn = norm(y);
        let step_converged = last_step <= opts.tol * yn;
        let (mut res, load) = w.state(y, lambda, !step_converged)?;
        let rn = norm(&res);
        rec.residuals.push(rn);
        rec.load_norm = load;
        if !rn.is_finite() {
            return Ok(Err(("non-finite residual".into(), rn)));
        }
        if rn <= opts.tol * load && (rn == 0.0 || step_converged) {
            return Ok(Ok(rec));
        }
        if rn > 1e2 * rec.residuals[0] {
            return Ok(Err((
                format!(
                    "residual growing ({rn:.3e} from {:.3e} at the start of the increment)",
                    rec.residuals[0]
                ),
                rn,
            )));
        }
        if rec.iterations >= opts.max_iterations {
            return Ok(Err((
                format!(
                    "{} iterations reached at load factor {lambda:.6}",
                    opts.max_iterations
                ),
                rn,
            )));
        }
        if step_converged {
            res = w.state(y, lambda, true)?.0;
        }
        if let Err(k) = w.solve(&mut res) {
            return Ok(Err((
                format!("non-positive pivot {k} of the reduced tangent at load factor {lambda:.6}"),
                rn,
            )));
        }
        for (a, b) in y.iter_mut().zip(&res) {
            *a -= b;
        }
        last_step = norm(&res);
        rec.iterations += 1;
    }
}

/// Stiffness of harmonic `h` about the deformed n = 0 state `q0` (element n = 0 cosine dof),
/// without the initial-stress and centrifugal terms: the second variation of the Sanders
/// energy's strain part and of the follower-pressure work about the deformed geometry.
///
/// Material part: f_n Int B_t^T C B_t r ds with the rows of the harmonic-n strains linearised
/// about the state, eps_s' = e_s + phi_s0 phi_s, gam_sth' = g_sth + phi_s0 phi_th (phi_th0 =
/// phi0 = 0 for the axisymmetric state; the linear stiffness evaluated on the deformed meridian:
/// the paper's first-order nonlinear stiffness). Pressure part, from
/// delta^T K_p d = p Int Int delta . (d_,s x x0_,th + x0_,s x d_,th) with
/// x0_,s = (1 + e_s0) t - phi_s0 n, x0_,th = r (1 + e_th0) e_th:
///
/// ```text
/// delta^T K_p d = -p f_n Int [delta U (r (1 + e_th0) phi_s + phi_s0 r e_th)
///                   + delta V r ((1 + e_s0) phi_th + phi_s0 tau)
///                   + delta W r ((1 + e_th0) e_s + (1 + e_s0) e_th)] ds,
/// ```
///
/// tau = (n U + cos psi V)/r = V' - g_sth; at q0 = 0 it is
/// [`super::prestress::element_load_stiffness`], and for n = 0 it is -d f_p / dd of
/// [`element_nonlinear`].
#[allow(clippy::too_many_arguments)]
pub fn element_deformed_stiffness(
    meridian: &Meridian,
    el: &MeshElement,
    wall: &Wall,
    h: Harmonic,
    quad: &GaussLegendre,
    q0: &[f64; ELEMENT_DOF],
    pressure: f64,
    initial_stress: Option<&[StressResultants]>,
) -> Matrix12 {
    let (len, k1) = element_frame(meridian, el);
    let mask = element_mask(h);
    let mask0 = element_mask(N0_COSINE);
    let n = h.family.signed_n(h.n);
    let fac = super::element::circumferential_factor(h.n);
    let c = wall.abd();
    let mut km = [[0.0; ELEMENT_DOF]; ELEMENT_DOF];
    let mut kp = [[0.0; ELEMENT_DOF]; ELEMENT_DOF];
    for (g, (&xi, &wq)) in quad.points().iter().zip(quad.weights()).enumerate() {
        let p = meridian.eval_in_segment(el.zone, el.s[0] + xi * len);
        let f = field_rows(xi, len, k1, &mask);
        let st = strains(&p, n, &f);
        let st0 = strains(&p, 0.0, &field_rows(xi, len, k1, &mask0));
        let (e_s0, e_th0, phi0) = (
            st0.membrane[0].dot(q0),
            st0.membrane[1].dot(q0),
            st0.phi_s.dot(q0),
        );
        let bt = [
            st.membrane[0] + st.phi_s * phi0,
            st.membrane[1],
            st.membrane[2] + st.phi_th * phi0,
            st.bending[0],
            st.bending[1],
            st.bending[2],
        ];
        let dv = wq * len * p.r * fac;
        // The kernel of `element_matrices` (so at q0 = 0 the two agree bit for bit).
        super::element::add_strain_stiffness(&mut km, &c, &bt, dv);
        if let Some(res) = initial_stress {
            // K_sigma of [`super::prestress::element_initial_stress`] at the same point (one
            // pass over the Gauss points instead of two): N_s0 phi_s^2 + N_th0 phi_th^2 +
            // (N_s0 + N_th0) phi^2.
            let r = &res[g];
            let rows = [st.phi_s, st.phi_th, st.phi];
            let scaled = [
                st.phi_s * (dv * r.n_s),
                st.phi_th * (dv * r.n_th),
                st.phi * (dv * (r.n_s + r.n_th)),
            ];
            super::element::add_rank(&mut km, &rows, &scaled);
        }
        if pressure != 0.0 {
            let cp = -pressure * dv;
            let (a, b) = (1.0 + e_s0, phi0);
            let tau = f.v[1] - st.membrane[2];
            let row_u = st.phi_s * (1.0 + e_th0) + st.membrane[1] * b;
            let row_v = st.phi_th * a + tau * b;
            let row_w = st.membrane[0] * (1.0 + e_th0) + st.membrane[1] * a;
            add_outer(&mut kp, &f.u[0], &row_u, cp);
            add_outer(&mut kp, &f.v[0], &row_v, cp);
            add_outer(&mut kp, &f.w[0], &row_w, cp);
        }
    }
    mirror(&mut km);
    for (a, b) in km.iter_mut().zip(&kp) {
        for (x, y) in a.iter_mut().zip(b) {
            *x += y;
        }
    }
    km
}

impl ShellModel {
    /// [`element_deformed_stiffness`] of element `el` about the state of `prestress` (its
    /// displacement, and its pressure where the element's zone is loaded).
    fn element_deformed(
        &self,
        el: &MeshElement,
        h: Harmonic,
        quad: &GaussLegendre,
        prestress: &Prestress,
        initial_stress: Option<&[StressResultants]>,
    ) -> Matrix12 {
        let q0: [f64; ELEMENT_DOF] = element_dofs(el.nodes).map(|i| prestress.displacement[i]);
        let pressure = if self.loaded_zones[el.zone] {
            prestress.pressure
        } else {
            0.0
        };
        element_deformed_stiffness(
            &self.meridian,
            el,
            &self.zones[el.zone],
            h,
            quad,
            &q0,
            pressure,
            initial_stress,
        )
    }

    /// The lowest `k` modes of harmonic `n` in `family` about the DEFORMED axisymmetric state of
    /// `prestress` (its `displacement`, e.g. [`Equilibrium::prestress`] of
    /// [`ShellModel::nonlinear_static`]): stiffness [`element_deformed_stiffness`] (strain part
    /// linearised about the state and follower pressure on the deformed surface) + K_sigma
    /// of the prestress resultants + K_Omega; mass of the reference configuration. The reduced
    /// stiffness is symmetrised as in [`ShellModel::modes_prestressed`].
    ///
    /// Errors: a prestress without displacement ([`CoreError::Shape`]), and those of
    /// [`ShellModel::modes_prestressed`].
    pub fn modes_deformed(
        &self,
        n: u32,
        family: Family,
        k: usize,
        prestress: &Prestress,
        solver: &crate::eigen::EigenOptions,
    ) -> Result<super::model::Modes, CoreError> {
        let h = Harmonic { n, family };
        let nd = self.n_dof();
        if prestress.displacement.len() != nd {
            return Err(CoreError::Shape {
                what: "prestress displacement (for the deformed geometry)",
                expected: format!("{nd} dof"),
                got: format!("{} dof", prestress.displacement.len()),
            });
        }
        let red = self.reduction_for_modes(h, k)?;
        let gp = self.options.gauss_points;
        prestress.check(&self.mesh, gp)?;
        let quad = GaussLegendre::new(gp)?;
        // Per element: the deformed stiffness with K_sigma in the same pass (the linear K is not
        // computed: this replaces it), plus K_Omega.
        let (kb, mb) = self.assemble_reduced_band(h, &red, false, |ie, el, em| {
            let res = &prestress.resultants[ie * gp..(ie + 1) * gp];
            em.k = self.element_deformed(el, h, &quad, prestress, Some(res));
            let ko = super::prestress::element_centrifugal_softening(
                &self.meridian,
                el,
                &self.zones[el.zone],
                h,
                prestress.omega,
                &quad,
            );
            for (a, b) in em.k.iter_mut().zip(&ko) {
                for (x, y) in a.iter_mut().zip(b) {
                    *x += y;
                }
            }
            Ok(())
        })?;
        self.modes_of_band(h, &red, &kb, &mb, k, solver)
    }

    /// [`ShellModel::modes_deformed`] through the dense global matrices (the reference of the
    /// band assembly in tests).
    /// The reduced tangent stiffness about the deformed state of a nonlinear `prestress`
    /// (the stiffness [`ShellModel::modes_deformed`] uses: K about the deformed geometry with
    /// its follower-pressure part, K_sigma, K_Omega; symmetrised) and the reduced mass, dense,
    /// with the reduction of harmonic `h`.
    pub fn deformed_matrices(
        &self,
        h: Harmonic,
        prestress: &Prestress,
    ) -> Result<(Mat<f64>, Mat<f64>, Reduction), CoreError> {
        if prestress.displacement.len() != self.n_dof() {
            return Err(CoreError::Shape {
                what: "prestress displacement (for the deformed geometry)",
                expected: format!("{} dof", self.n_dof()),
                got: format!("{} dof", prestress.displacement.len()),
            });
        }
        let red = self.reduction(h)?;
        let g = self.assemble(h)?;
        let terms = super::prestress::PrestressTerms {
            initial_stress: true,
            load_stiffness: false,
            centrifugal: true,
        };
        let ps = self.prestress_matrices(h, prestress, terms)?;
        let quad = GaussLegendre::new(self.options.gauss_points)?;
        let mut kt = &ps.k_sigma + &ps.k_omega;
        for el in &self.mesh.elements {
            let dofs = element_dofs(el.nodes);
            // K_sigma comes from `prestress_matrices` here (an independent reference).
            let ke = self.element_deformed(el, h, &quad, prestress, None);
            for (a, &ga) in dofs.iter().enumerate() {
                for (b, &gb) in dofs.iter().enumerate() {
                    kt[(ga, gb)] += ke[a][b];
                }
            }
        }
        let kr = red.reduce_matrix(&kt);
        let kr = Mat::from_fn(kr.nrows(), kr.ncols(), |i, j| {
            0.5 * (kr[(i, j)] + kr[(j, i)])
        });
        let mr = red.reduce_matrix(&g.m);
        Ok((kr, mr, red))
    }

    pub fn modes_deformed_dense_assembly(
        &self,
        n: u32,
        family: Family,
        k: usize,
        prestress: &Prestress,
        solver: &crate::eigen::EigenOptions,
    ) -> Result<super::model::Modes, CoreError> {
        let h = Harmonic { n, family };
        self.reduction_for_modes(h, k)?;
        let (kr, mr, red) = self.deformed_matrices(h, prestress)?;
        self.modes_of_pencil(h, &red, &kr, &mr, k, solver)
    }
}
