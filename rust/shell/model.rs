//! A complete linear shell-of-revolution model and its free-vibration modes per harmonic.

use faer::Mat;

use super::assembly::{assemble, assemble_pressure_load, half_bandwidth, GlobalMatrices};
use super::constraints::{BoundaryCondition, ConstraintRow, Dof, LinearConstraint, Reduction};
use super::element::{
    element_mask, field_rows, ElementOptions, Family, Harmonic, ELEMENT_DOF, NODE_DOF,
};
use super::geometry::Meridian;
use super::laminate::Wall;
use super::mesh::{Mesh, SegmentMesh};
use super::quadrature::{GaussLegendre, MAX_POINTS};
use crate::eigen::{lowest_eigenpairs, EigenOptions};
use crate::error::CoreError;

/// Meridian, walls (one per segment: the zones), mesh, boundary conditions, user constraints.
///
/// Regularity on the axis is added automatically per harmonic at a meridian end with r = 0
/// (`docs/shell-theory.md`, "Regularity on the axis"), with c = cos(psi) there (+1 where the
/// meridian leaves the axis, -1 where it arrives): n = 0 cosine: u = beta = 0 (so W' = 0);
/// n = 0 sine (torsion): v = 0; n = 1: w = 0 and v = -c u; n >= 2: w = u = v = beta = 0.
#[derive(Debug, Clone)]
pub struct ShellModel {
    pub meridian: Meridian,
    pub zones: Vec<Wall>,
    pub mesh: Mesh,
    pub bcs: Vec<BoundaryCondition>,
    pub constraints: Vec<LinearConstraint>,
    pub options: ElementOptions,
}

/// The displacement component a mode is dominated by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Component {
    W,
    U,
    V,
}

/// Labels of one mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeLabel {
    /// The component with the largest mass-weighted share.
    pub dominant: Component,
    /// Mass-weighted shares of (w, u, v): Int I0 X^2 r ds over the meridian, normalised to sum
    /// to 1.
    pub shares: [f64; 3],
    /// Meridional half-waves of w: one more than the number of sign changes of the nodal w
    /// values along the meridian, counting only nodes with |w| >= 1e-3 max |w|; 0 when w is
    /// zero everywhere.
    pub half_waves_w: usize,
    /// The same for v.
    pub half_waves_v: usize,
}

/// The lowest modes of one harmonic.
#[derive(Debug, Clone)]
pub struct Modes {
    pub harmonic: Harmonic,
    /// Eigenvalues lambda = omega^2 (rad^2/s^2), ascending.
    pub eigenvalues: Vec<f64>,
    /// sqrt(max(lambda, 0)) / (2 pi).
    pub frequencies_hz: Vec<f64>,
    /// Mode vectors over all 6 x nodes dof (node-major, paper's dof order), M-orthonormal.
    pub shapes: Vec<Vec<f64>>,
    pub labels: Vec<ModeLabel>,
    pub node_s: Vec<f64>,
    pub node_r: Vec<f64>,
    pub node_z: Vec<f64>,
    /// Number of dof of the reduced (constrained) problem.
    pub n_reduced: usize,
    /// Half-bandwidth of the reduced K and M.
    pub half_bandwidth: usize,
}

/// Sign changes + 1 of the values at or above 1e-3 of the largest magnitude (0 if all zero).
pub fn half_waves(values: &[f64]) -> usize {
    let max = values.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    if max == 0.0 {
        return 0;
    }
    let mut count = 1;
    let mut last = 0.0;
    for &v in values {
        if v.abs() < 1e-3 * max {
            continue;
        }
        if last != 0.0 && (v > 0.0) != (last > 0.0) {
            count += 1;
        }
        last = v;
    }
    count
}

impl ShellModel {
    /// Build and validate a model.
    ///
    /// Errors: walls not one per segment ([`CoreError::Shape`]); mesh errors; a boundary
    /// condition or constraint on a node the mesh does not have
    /// ([`CoreError::InvalidConstraint`]).
    pub fn new(
        meridian: Meridian,
        zones: Vec<Wall>,
        mesh_spec: &[SegmentMesh],
        bcs: Vec<BoundaryCondition>,
        constraints: Vec<LinearConstraint>,
    ) -> Result<Self, CoreError> {
        if zones.len() != meridian.n_segments() {
            return Err(CoreError::Shape {
                what: "zones (one wall per meridian segment)",
                expected: format!("{} walls", meridian.n_segments()),
                got: format!("{} walls", zones.len()),
            });
        }
        let mesh = Mesh::new(&meridian, mesh_spec)?;
        let nn = mesh.n_nodes();
        for bc in &bcs {
            if bc.node >= nn {
                return Err(CoreError::InvalidConstraint {
                    reason: format!(
                        "boundary condition on node {}, but the mesh has nodes 0..{}",
                        bc.node,
                        nn - 1
                    ),
                });
            }
        }
        for c in &constraints {
            for d in std::iter::once(&c.slave).chain(c.masters.iter().map(|(d, _)| d)) {
                if d.node >= nn {
                    return Err(CoreError::InvalidConstraint {
                        reason: format!(
                            "constraint on dof {} of node {}, but the mesh has nodes 0..{}",
                            d.dof.name(),
                            d.node,
                            nn - 1
                        ),
                    });
                }
            }
        }
        Ok(Self {
            meridian,
            zones,
            mesh,
            bcs,
            constraints,
            options: ElementOptions::default(),
        })
    }

    /// Replace the element options (validated).
    pub fn with_options(mut self, options: ElementOptions) -> Result<Self, CoreError> {
        if options.gauss_points == 0 || options.gauss_points > MAX_POINTS {
            return Err(CoreError::OutOfRange {
                what: "Gauss points per element",
                value: options.gauss_points,
                rule: format!("must be between 1 and {MAX_POINTS}"),
            });
        }
        self.options = options;
        Ok(self)
    }

    /// Dof of the full (unconstrained) system.
    pub fn n_dof(&self) -> usize {
        NODE_DOF * self.mesh.n_nodes()
    }

    /// Full global K and M for a harmonic.
    pub fn assemble(&self, h: Harmonic) -> Result<GlobalMatrices, CoreError> {
        assemble(&self.meridian, &self.mesh, &self.zones, h, &self.options)
    }

    /// Consistent load vector of a uniform normal pressure (n = 0 cosine), all dof.
    pub fn pressure_load(&self, pressure: f64) -> Result<Vec<f64>, CoreError> {
        let h = Harmonic {
            n: 0,
            family: Family::Cosine,
        };
        assemble_pressure_load(&self.meridian, &self.mesh, h, pressure, &self.options)
    }

    /// The axis regularity conditions of harmonic `h`: (fixed dof, constraints).
    fn regularity(&self, h: Harmonic) -> (Vec<usize>, Vec<ConstraintRow>) {
        let mut fixed = Vec::new();
        let mut cons = Vec::new();
        let last = self.mesh.n_nodes() - 1;
        for (node, s, seg) in [
            (0, self.mesh.node_s[0], 0),
            (last, self.mesh.node_s[last], self.meridian.n_segments() - 1),
        ] {
            let p = self.meridian.eval_in_segment(seg, s);
            if !self.meridian.on_axis(p.r) {
                continue;
            }
            let g = |d: Dof| NODE_DOF * node + d.index();
            let c = p.cos_psi.signum();
            match (h.n, h.family) {
                (0, Family::Cosine) => fixed.extend([g(Dof::U), g(Dof::Beta)]),
                (0, Family::Sine) => fixed.push(g(Dof::V)),
                (1, family) => {
                    fixed.push(g(Dof::W));
                    // Cosine: V = -c U. Sine (n -> -n): V = +c U.
                    let coef = match family {
                        Family::Cosine => -c,
                        Family::Sine => c,
                    };
                    cons.push((g(Dof::V), vec![(g(Dof::U), coef)]));
                }
                _ => fixed.extend([g(Dof::W), g(Dof::U), g(Dof::V), g(Dof::Beta)]),
            }
        }
        (fixed, cons)
    }

    /// The ties of the two nodes at each kinked joint: the displacement vector, v and the
    /// meridional rotation are continuous; u and w turn with the tangent (by the jump angle d):
    /// u_b = cos(d) u_a - sin(d) w_a, w_b = sin(d) u_a + cos(d) w_a, v_b = v_a,
    /// beta_b = beta_a. The derivative dof du/ds, dv/ds stay independent on each side.
    fn kink_constraints(&self) -> Vec<ConstraintRow> {
        let mut cons = Vec::new();
        for k in &self.mesh.kinks {
            let ga = |d: Dof| NODE_DOF * k.before + d.index();
            let gb = |d: Dof| NODE_DOF * k.after + d.index();
            let (sn, cs) = k.angle.sin_cos();
            cons.push((gb(Dof::U), vec![(ga(Dof::U), cs), (ga(Dof::W), -sn)]));
            cons.push((gb(Dof::W), vec![(ga(Dof::U), sn), (ga(Dof::W), cs)]));
            cons.push((gb(Dof::V), vec![(ga(Dof::V), 1.0)]));
            cons.push((gb(Dof::Beta), vec![(ga(Dof::Beta), 1.0)]));
        }
        cons
    }

    /// The elimination for harmonic `h`: boundary conditions, the dof the family lacks, axis
    /// regularity and the user constraints.
    pub fn reduction(&self, h: Harmonic) -> Result<Reduction, CoreError> {
        let mut fixed = Vec::new();
        for bc in &self.bcs {
            fixed.extend(bc.dofs.iter().map(|d| NODE_DOF * bc.node + d.index()));
        }
        let active = h.family.active_dofs(h.n);
        for node in 0..self.mesh.n_nodes() {
            for (d, &on) in active.iter().enumerate() {
                if !on {
                    fixed.push(NODE_DOF * node + d);
                }
            }
        }
        let (reg_fixed, mut cons) = self.regularity(h);
        fixed.extend(reg_fixed);
        cons.extend(self.kink_constraints());
        for c in &self.constraints {
            cons.push((
                c.slave.global(),
                c.masters.iter().map(|(d, v)| (d.global(), *v)).collect(),
            ));
        }
        // A regularity fixing can meet a user constraint on the same dof (e.g. a pole tied to
        // something): Reduction reports the conflict.
        Reduction::new(self.n_dof(), &fixed, &cons)
    }

    /// The lowest `k` modes of harmonic `n` in `family`.
    ///
    /// Errors: `k` = 0 or more than the reduced dof ([`CoreError::OutOfRange`]), and those of
    /// the eigen-solve (a singular mass: every dof must carry mass).
    pub fn modes(&self, n: u32, family: Family, k: usize) -> Result<Modes, CoreError> {
        self.modes_with(n, family, k, &EigenOptions::default())
    }

    /// [`ShellModel::modes`] with a choice of eigen-solver (dense or banded shift-invert
    /// Lanczos; `Auto` picks dense for small problems).
    pub fn modes_with(
        &self,
        n: u32,
        family: Family,
        k: usize,
        solver: &EigenOptions,
    ) -> Result<Modes, CoreError> {
        let h = Harmonic { n, family };
        let red = self.reduction(h)?;
        if k == 0 || k > red.n_reduced() {
            return Err(CoreError::OutOfRange {
                what: "number of modes",
                value: k,
                rule: format!(
                    "must be between 1 and the {} dof of the constrained problem",
                    red.n_reduced()
                ),
            });
        }
        let g = self.assemble(h)?;
        let kr = red.reduce_matrix(&g.k);
        let mr = red.reduce_matrix(&g.m);
        let hb = half_bandwidth(&[&kr, &mr]);
        let eig = lowest_eigenpairs(kr.as_ref(), mr.as_ref(), hb, k, solver)?;
        let mut eigenvalues = Vec::with_capacity(k);
        let mut shapes = Vec::with_capacity(k);
        let mut labels = Vec::with_capacity(k);
        for j in 0..k {
            let y: Vec<f64> = (0..red.n_reduced()).map(|i| eig.vectors[(i, j)]).collect();
            let x = red.expand(&y);
            labels.push(self.label(h, &x)?);
            eigenvalues.push(eig.values[j]);
            shapes.push(x);
        }
        let frequencies_hz = eigenvalues
            .iter()
            .map(|&l: &f64| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
            .collect();
        Ok(Modes {
            harmonic: h,
            eigenvalues,
            frequencies_hz,
            shapes,
            labels,
            node_s: self.mesh.node_s.clone(),
            node_r: self.mesh.node_r.clone(),
            node_z: self.mesh.node_z.clone(),
            n_reduced: red.n_reduced(),
            half_bandwidth: hb,
        })
    }

    /// Mass-weighted component shares and half-wave counts of a full dof vector.
    pub fn label(&self, h: Harmonic, x: &[f64]) -> Result<ModeLabel, CoreError> {
        let quad = GaussLegendre::new(self.options.gauss_points)?;
        let mask = element_mask(h);
        let mut e = [0.0_f64; 3];
        for el in &self.mesh.elements {
            let len = el.s[1] - el.s[0];
            let k1 = [
                self.meridian.eval_in_segment(el.zone, el.s[0]).inv_r1,
                self.meridian.eval_in_segment(el.zone, el.s[1]).inv_r1,
            ];
            let q: [f64; ELEMENT_DOF] =
                std::array::from_fn(|i| x[NODE_DOF * el.nodes[i / NODE_DOF] + i % NODE_DOF]);
            let i0 = self.zones[el.zone].mass.i0;
            for (&xi, &wq) in quad.points().iter().zip(quad.weights()) {
                let p = self.meridian.eval_in_segment(el.zone, el.s[0] + xi * len);
                let f = field_rows(xi, len, k1, &mask);
                let dv = wq * len * p.r * i0;
                e[0] += dv * f.w[0].dot(&q).powi(2);
                e[1] += dv * f.u[0].dot(&q).powi(2);
                e[2] += dv * f.v[0].dot(&q).powi(2);
            }
        }
        let total: f64 = e.iter().sum();
        let shares = if total > 0.0 {
            [e[0] / total, e[1] / total, e[2] / total]
        } else {
            [0.0; 3]
        };
        let dominant = if shares[0] >= shares[1] && shares[0] >= shares[2] {
            Component::W
        } else if shares[1] >= shares[2] {
            Component::U
        } else {
            Component::V
        };
        let nodal = |d: Dof| -> Vec<f64> {
            (0..self.mesh.n_nodes())
                .map(|i| x[NODE_DOF * i + d.index()])
                .collect()
        };
        Ok(ModeLabel {
            dominant,
            shares,
            half_waves_w: half_waves(&nodal(Dof::W)),
            half_waves_v: half_waves(&nodal(Dof::V)),
        })
    }

    /// Reduced K and M of a harmonic (for solvers other than the dense one).
    pub fn reduced_matrices(
        &self,
        h: Harmonic,
    ) -> Result<(Mat<f64>, Mat<f64>, Reduction), CoreError> {
        let red = self.reduction(h)?;
        let g = self.assemble(h)?;
        Ok((red.reduce_matrix(&g.k), red.reduce_matrix(&g.m), red))
    }
}
