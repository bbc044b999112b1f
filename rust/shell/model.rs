//! A complete linear shell-of-revolution model and its free-vibration modes per harmonic.

use faer::Mat;

use super::assembly::{
    assemble, assemble_pressure_load, check_walls, element_dofs, half_bandwidth, GlobalMatrices,
};
use super::band_assembly::{reduced_half_bandwidth, symmetrise, ReducedBand};
use super::constraints::{BoundaryCondition, ConstraintRow, Dof, LinearConstraint, Reduction};
use super::element::{
    element_mask, element_matrices_with, field_rows, ElementMatrices, ElementOptions, Family,
    Harmonic, ELEMENT_DOF, NODE_DOF,
};
use super::geometry::{Meridian, MeridianPoint};
use super::laminate::Wall;
use super::mesh::{Mesh, MeshElement, SegmentMesh};
use super::prestress::{
    assemble_centrifugal_load, assemble_prestress, check_loads, element_centrifugal_softening,
    element_initial_stress, element_load_stiffness, recover_resultants, Prestress,
    PrestressMatrices, PrestressTerms, StressResultants,
};
use super::quadrature::{GaussLegendre, MAX_POINTS};
use crate::eigen::{lowest_eigenpairs, lowest_eigenpairs_band, EigenOptions, SymBand};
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
    /// Per zone: does the pressure act on it? All true by default; a tire's wheel plate is not
    /// loaded by the inflation pressure (the cavity is closed by the rim).
    pub loaded_zones: Vec<bool>,
    /// Boundary conditions and constraints that replace `bcs` and `constraints` for one
    /// harmonic (both families): a rigid wheel free to translate in its plane is held for every
    /// n except n = 1, where a rigid translation exists.
    pub harmonic_overrides: Vec<HarmonicOverride>,
    /// Boundary conditions and constraints of the n = 0 static equilibrium when they differ
    /// from the vibration's (its `n` is ignored): a half section vibrating antisymmetrically
    /// about the symmetric inflated state.
    pub equilibrium_conditions: Option<HarmonicOverride>,
}

/// Boundary conditions and constraints of one harmonic ([`ShellModel::harmonic_overrides`]).
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicOverride {
    pub n: u32,
    pub bcs: Vec<BoundaryCondition>,
    pub constraints: Vec<LinearConstraint>,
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

/// Every boundary condition and constraint names a node of the mesh (nodes 0..nn).
fn check_nodes(
    nn: usize,
    bcs: &[BoundaryCondition],
    constraints: &[LinearConstraint],
) -> Result<(), CoreError> {
    for bc in bcs {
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
    for c in constraints {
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
    Ok(())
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
        let mesh =
            Mesh::with_split_joints(&meridian, mesh_spec, |seg| zones[seg] != zones[seg - 1])?;
        check_nodes(mesh.n_nodes(), &bcs, &constraints)?;
        let loaded_zones = vec![true; zones.len()];
        Ok(Self {
            meridian,
            zones,
            mesh,
            bcs,
            constraints,
            options: ElementOptions::default(),
            loaded_zones,
            harmonic_overrides: Vec::new(),
            equilibrium_conditions: None,
        })
    }

    /// Replace the boundary conditions and constraints of some harmonics (validated; at most
    /// one override per n).
    pub fn with_harmonic_overrides(
        mut self,
        overrides: Vec<HarmonicOverride>,
    ) -> Result<Self, CoreError> {
        for (i, o) in overrides.iter().enumerate() {
            check_nodes(self.mesh.n_nodes(), &o.bcs, &o.constraints)?;
            if overrides[..i].iter().any(|p| p.n == o.n) {
                return Err(CoreError::InvalidConstraint {
                    reason: format!("two boundary-condition overrides for harmonic n = {}", o.n),
                });
            }
        }
        self.harmonic_overrides = overrides;
        Ok(self)
    }

    /// Give the n = 0 static equilibrium its own boundary conditions and constraints
    /// (validated).
    pub fn with_equilibrium_conditions(
        mut self,
        conditions: Option<HarmonicOverride>,
    ) -> Result<Self, CoreError> {
        if let Some(o) = &conditions {
            check_nodes(self.mesh.n_nodes(), &o.bcs, &o.constraints)?;
        }
        self.equilibrium_conditions = conditions;
        Ok(self)
    }

    /// Say which zones the pressure acts on (one flag per zone; default all).
    ///
    /// Errors: not one flag per zone ([`CoreError::Shape`]).
    pub fn with_loaded_zones(mut self, loaded: Vec<bool>) -> Result<Self, CoreError> {
        if loaded.len() != self.zones.len() {
            return Err(CoreError::Shape {
                what: "loaded zones (one flag per zone)",
                expected: format!("{} flags", self.zones.len()),
                got: format!("{} flags", loaded.len()),
            });
        }
        self.loaded_zones = loaded;
        Ok(self)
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

    /// Consistent load vector of a uniform normal pressure on the loaded zones (n = 0 cosine),
    /// all dof.
    pub fn pressure_load(&self, pressure: f64) -> Result<Vec<f64>, CoreError> {
        let h = Harmonic {
            n: 0,
            family: Family::Cosine,
        };
        assemble_pressure_load(
            &self.meridian,
            &self.mesh,
            h,
            pressure,
            &self.loaded_zones,
            &self.options,
        )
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
        let (bcs, constraints) = match self.harmonic_overrides.iter().find(|o| o.n == h.n) {
            Some(o) => (&o.bcs, &o.constraints),
            None => (&self.bcs, &self.constraints),
        };
        self.reduction_with(h, bcs, constraints)
    }

    /// The elimination of the n = 0 static equilibrium: [`ShellModel::reduction`] of n = 0
    /// cosine, or with [`ShellModel::equilibrium_conditions`] when given.
    pub fn equilibrium_reduction(&self) -> Result<Reduction, CoreError> {
        let h = Harmonic {
            n: 0,
            family: Family::Cosine,
        };
        match &self.equilibrium_conditions {
            Some(o) => self.reduction_with(h, &o.bcs, &o.constraints),
            None => self.reduction(h),
        }
    }

    fn reduction_with(
        &self,
        h: Harmonic,
        bcs: &[BoundaryCondition],
        constraints: &[LinearConstraint],
    ) -> Result<Reduction, CoreError> {
        let mut fixed = Vec::new();
        for bc in bcs {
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
        for c in constraints {
            cons.push((
                c.slave.global(),
                c.masters.iter().map(|(d, v)| (d.global(), *v)).collect(),
            ));
        }
        // A regularity fixing can meet a user constraint on the same dof (e.g. a pole tied to
        // something): Reduction reports the conflict.
        Reduction::new(self.n_dof(), &fixed, &cons)
    }

    /// The reduction of harmonic `h`, checking that `k` modes exist in it.
    pub(super) fn reduction_for_modes(
        &self,
        h: Harmonic,
        k: usize,
    ) -> Result<Reduction, CoreError> {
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
        Ok(red)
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
        let red = self.reduction_for_modes(h, k)?;
        let (kb, mb) = self.assemble_reduced_band(h, &red, true, |_, _, _| Ok(()))?;
        self.modes_of_band(h, &red, &kb, &mb, k, solver)
    }

    /// [`ShellModel::modes_with`] through the dense global matrices and the dense reduction
    /// T^T K T (O(dof^2) memory): the reference the band assembly is tested against.
    pub fn modes_with_dense_assembly(
        &self,
        n: u32,
        family: Family,
        k: usize,
        solver: &EigenOptions,
    ) -> Result<Modes, CoreError> {
        let h = Harmonic { n, family };
        let red = self.reduction_for_modes(h, k)?;
        let g = self.assemble(h)?;
        let kr = red.reduce_matrix(&g.k);
        let mr = red.reduce_matrix(&g.m);
        self.modes_of_pencil(h, &red, &kr, &mr, k, solver)
    }

    /// Reduced K and M of harmonic `h` assembled element by element straight into band
    /// storage ([`super::band_assembly`]). `element(ie, el, em)` may change each element's
    /// matrices first (add prestress terms, replace K by the deformed stiffness, read M); the
    /// stiffness is then symmetrised (its antisymmetric part, e.g. of the follower-pressure
    /// stiffness at a free edge, is dropped as in [`ShellModel::modes_prestressed`]). With
    /// `linear_stiffness` false the element stiffness starts at zero (for a caller replacing it).
    pub(super) fn assemble_reduced_band(
        &self,
        h: Harmonic,
        red: &Reduction,
        linear_stiffness: bool,
        mut element: impl FnMut(usize, &MeshElement, &mut ElementMatrices) -> Result<(), CoreError>,
    ) -> Result<(SymBand, SymBand), CoreError> {
        check_walls(&self.meridian, &self.zones)?;
        let quad = GaussLegendre::new(self.options.gauss_points)?;
        let hb = reduced_half_bandwidth(red, &self.mesh);
        let mut kb = ReducedBand::new(red, hb);
        let mut mb = ReducedBand::new(red, hb);
        for (ie, el) in self.mesh.elements.iter().enumerate() {
            let mut em = element_matrices_with(
                &self.meridian,
                el,
                &self.zones[el.zone],
                h,
                &quad,
                self.options.rotary_inertia,
                linear_stiffness,
            );
            element(ie, el, &mut em)?;
            symmetrise(&mut em.k);
            let dofs = element_dofs(el.nodes);
            kb.add_symmetric(&dofs, &em.k);
            mb.add_symmetric(&dofs, &em.m);
        }
        Ok((kb.into_band(), mb.into_band()))
    }

    /// Reduced K and M of a harmonic in band storage, with the reduction (the matrices of
    /// [`ShellModel::reduced_matrices`] without forming any dense matrix).
    pub fn reduced_band_matrices(
        &self,
        h: Harmonic,
    ) -> Result<(SymBand, SymBand, Reduction), CoreError> {
        let red = self.reduction(h)?;
        let (kb, mb) = self.assemble_reduced_band(h, &red, true, |_, _, _| Ok(()))?;
        Ok((kb, mb, red))
    }

    /// The lowest `k` modes of the reduced band pencil (kb, mb) of harmonic `h`.
    pub(super) fn modes_of_band(
        &self,
        h: Harmonic,
        red: &Reduction,
        kb: &SymBand,
        mb: &SymBand,
        k: usize,
        solver: &EigenOptions,
    ) -> Result<Modes, CoreError> {
        let eig = lowest_eigenpairs_band(kb, mb, k, solver)?;
        self.modes_from_eigen(h, red, eig, k, kb.half_bandwidth().max(mb.half_bandwidth()))
    }

    /// The lowest `k` modes of the reduced pencil (kr, mr) of harmonic `h`.
    pub(super) fn modes_of_pencil(
        &self,
        h: Harmonic,
        red: &Reduction,
        kr: &Mat<f64>,
        mr: &Mat<f64>,
        k: usize,
        solver: &EigenOptions,
    ) -> Result<Modes, CoreError> {
        let hb = half_bandwidth(&[kr, mr]);
        let eig = lowest_eigenpairs(kr.as_ref(), mr.as_ref(), hb, k, solver)?;
        self.modes_from_eigen(h, red, eig, k, hb)
    }

    fn modes_from_eigen(
        &self,
        h: Harmonic,
        red: &Reduction,
        eig: crate::eigen::GeneralizedEigen,
        k: usize,
        hb: usize,
    ) -> Result<Modes, CoreError> {
        let shapes: Vec<Vec<f64>> = (0..k)
            .map(|j| red.expand(eig.vectors.col_as_slice(j)))
            .collect();
        let labels = self.labels(h, &shapes)?;
        let eigenvalues: Vec<f64> = eig.values[..k].to_vec();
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
        Ok(self.labels(h, std::slice::from_ref(&x.to_vec()))?[0])
    }

    /// [`ShellModel::label`] of several vectors, sharing the geometry and field rows of each
    /// Gauss point between them (the geometry, not the dot products, is the cost).
    pub fn labels(&self, h: Harmonic, xs: &[Vec<f64>]) -> Result<Vec<ModeLabel>, CoreError> {
        let quad = GaussLegendre::new(self.options.gauss_points)?;
        let mask = element_mask(h);
        let mut e = vec![[0.0_f64; 3]; xs.len()];
        for el in &self.mesh.elements {
            let len = el.s[1] - el.s[0];
            let k1 = [
                self.meridian.eval_in_segment(el.zone, el.s[0]).inv_r1,
                self.meridian.eval_in_segment(el.zone, el.s[1]).inv_r1,
            ];
            let dofs = element_dofs(el.nodes);
            let i0 = self.zones[el.zone].mass.i0;
            for (&xi, &wq) in quad.points().iter().zip(quad.weights()) {
                let p = self.meridian.eval_in_segment(el.zone, el.s[0] + xi * len);
                let f = field_rows(xi, len, k1, &mask);
                let dv = wq * len * p.r * i0;
                for (x, ex) in xs.iter().zip(e.iter_mut()) {
                    let q: [f64; ELEMENT_DOF] = dofs.map(|g| x[g]);
                    ex[0] += dv * f.w[0].dot(&q).powi(2);
                    ex[1] += dv * f.u[0].dot(&q).powi(2);
                    ex[2] += dv * f.v[0].dot(&q).powi(2);
                }
            }
        }
        let mut out = Vec::with_capacity(xs.len());
        let mut nodal = vec![0.0; self.mesh.n_nodes()];
        for (x, e) in xs.iter().zip(&e) {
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
            let mut waves = |d: Dof| {
                for (i, v) in nodal.iter_mut().enumerate() {
                    *v = x[NODE_DOF * i + d.index()];
                }
                half_waves(&nodal)
            };
            let half_waves_w = waves(Dof::W);
            let half_waves_v = waves(Dof::V);
            out.push(ModeLabel {
                dominant,
                shares,
                half_waves_w,
                half_waves_v,
            });
        }
        Ok(out)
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

/// Vibration about an axisymmetric prestressed state ([`super::prestress`]).
impl ShellModel {
    /// The consistent centrifugal load of the rotation `omega` about the axis (n = 0 cosine),
    /// all dof.
    pub fn centrifugal_load(&self, omega: f64) -> Result<Vec<f64>, CoreError> {
        assemble_centrifugal_load(
            &self.meridian,
            &self.mesh,
            &self.zones,
            omega,
            self.options.gauss_points,
        )
    }

    /// The nodal vector (all dof, n = 0 cosine) of a unit rigid translation along +z:
    /// U = sin psi, W = -cos psi, beta = 0, du/ds = cos(psi)/R1 at each node.
    pub fn axial_translation(&self) -> Vec<f64> {
        let mut t = vec![0.0; self.n_dof()];
        for i in 0..self.mesh.n_nodes() {
            let p = self
                .meridian
                .eval_in_segment(self.mesh.node_segment[i], self.mesh.node_s[i]);
            t[NODE_DOF * i + Dof::W.index()] = -p.cos_psi;
            t[NODE_DOF * i + Dof::U.index()] = p.sin_psi;
            t[NODE_DOF * i + Dof::Du.index()] = p.cos_psi * p.inv_r1;
        }
        t
    }

    /// A shell free to translate along its axis must carry a load without axial resultant.
    /// The exact resultant of the pressure on the reference surface of a loaded segment is
    /// 2 pi p Int n_z r ds = -pi p (r_end^2 - r_start^2), summed over the loaded segments; the
    /// centrifugal load is radial. (The discrete f . t differs from it by the interpolation
    /// error of the translation on curved elements, so it is not used.)
    pub(super) fn check_axial_balance(&self, pressure: f64) -> Result<(), CoreError> {
        let pi = std::f64::consts::PI;
        let mut resultant = 0.0;
        for (i, _) in self.loaded_zones.iter().enumerate().filter(|(_, &on)| on) {
            let (sa, sb) = self.meridian.segment_range(i);
            let ra = self.meridian.eval_in_segment(i, sa).r;
            let rb = self.meridian.eval_in_segment(i, sb).r;
            resultant -= pi * pressure * (rb * rb - ra * ra);
        }
        let area: f64 = self
            .mesh
            .elements
            .iter()
            .filter(|el| self.loaded_zones[el.zone])
            .map(|el| {
                let [a, b] = el.nodes;
                let ds = self.mesh.node_s[b] - self.mesh.node_s[a];
                pi * (self.mesh.node_r[a] + self.mesh.node_r[b]) * ds
            })
            .sum();
        let scale = pressure.abs() * area;
        if resultant.abs() > 1e-9 * scale {
            return Err(CoreError::UnbalancedLoad { resultant, scale });
        }
        Ok(())
    }

    /// Linear static solve of the axisymmetric problem (n = 0, cosine family): K d = f with f
    /// the consistent load of a uniform pressure `pressure` along the normal (positive along
    /// (sin psi, -cos psi): outward on a meridian traversed counter-clockwise) plus the
    /// centrifugal load of a rotation `omega` about the axis (I0 Omega^2 r, radial). Returns the
    /// displacement over all dof (zero on the dof the harmonic lacks).
    ///
    /// A shell free to translate along its axis (no boundary condition or constraint stops the
    /// rigid translation, e.g. a closed sphere or an open free cylinder): the load must then
    /// be self-equilibrated axially (a closed shell under uniform pressure is, and so is an
    /// open one whose two ends have the same radius; the exact resultant
    /// -pi p (r_end^2 - r_start^2) is checked to 1e-9 of p times the area, else
    /// [`CoreError::UnbalancedLoad`]) and the translation is removed by the condition
    /// t^T M d = 0 (no mass-weighted mean axial displacement; t the unit axial translation,
    /// [`ShellModel::axial_translation`]), added as the rank-one term c m m^T, m = M t, to the
    /// stiffness (c = max K_ii / max m_i^2). This is the Lagrange-multiplier solution of
    /// K d + mu m = f, m^T d = 0 up to a relative 1/(c m^T K^-1 m), which is tiny because the
    /// translation is (nearly, on curved elements exactly only in the limit) a null vector
    /// of K; the multiplier mu m balances the interpolation-size axial residual of the
    /// discrete load by a mass-proportional (d'Alembert-like) force instead of a point
    /// reaction at a pinned dof. The matrix becomes dense (a dense Cholesky of the reduced
    /// n = 0 system).
    ///
    /// Errors: non-finite `pressure` or `omega` ([`CoreError::InvalidParameter`]); an unbalanced
    /// load on an axially free shell; a static stiffness that is still singular (another
    /// mechanism; [`CoreError::NotPositiveDefinite`]).
    pub fn static_solve(&self, pressure: f64, omega: f64) -> Result<Vec<f64>, CoreError> {
        check_loads(pressure, omega)?;
        let h = Harmonic {
            n: 0,
            family: Family::Cosine,
        };
        let mut f = self.pressure_load(pressure)?;
        if omega != 0.0 {
            for (a, b) in f.iter_mut().zip(self.centrifugal_load(omega)?) {
                *a += b;
            }
        }
        let red = self.equilibrium_reduction()?;
        // Is the rigid axial translation admissible (not stopped by the constraints)?
        let t = self.axial_translation();
        let y: Vec<f64> = red.free_dofs().iter().map(|&i| t[i]).collect();
        let tt = red.expand(&y);
        let tmax = t.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let free_axially = tt.iter().zip(&t).all(|(a, b)| (a - b).abs() <= 1e-9 * tmax);
        if free_axially {
            self.check_axial_balance(pressure)?;
        }
        // K in band storage and, for the free shell, M t accumulated element by element.
        let mut mfull = vec![0.0; if free_axially { t.len() } else { 0 }];
        let (kb, _) = self.assemble_reduced_band(h, &red, true, |_, el, em| {
            if free_axially {
                let dofs = element_dofs(el.nodes);
                for (a, &ga) in dofs.iter().enumerate() {
                    mfull[ga] += dofs
                        .iter()
                        .enumerate()
                        .map(|(b, &gb)| em.m[a][b] * t[gb])
                        .sum::<f64>();
                }
            }
            Ok(())
        })?;
        let what = "static stiffness of the n = 0 problem (a mechanism is left)";
        if !free_axially {
            let chol = kb
                .try_cholesky()
                .map_err(|_| CoreError::NotPositiveDefinite { what })?;
            let mut y = red.reduce_vector(&f);
            chol.solve_in_place(&mut y);
            return Ok(red.expand(&y));
        }
        let mut kr = kb.to_dense();
        {
            // t^T M d = 0 through the rank-one term c m m^T, m = T^T M t (module docs of
            // `static_solve`).
            let m = red.reduce_vector(&mfull);
            let kmax = (0..kr.nrows()).fold(0.0_f64, |a, i| a.max(kr[(i, i)].abs()));
            let mmax = m.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            if mmax > 0.0 {
                let c = kmax / (mmax * mmax);
                for j in 0..kr.ncols() {
                    for i in 0..kr.nrows() {
                        kr[(i, j)] += c * m[i] * m[j];
                    }
                }
            }
        }
        let hb = half_bandwidth(&[&kr]);
        let chol = SymBand::from_dense(kr.as_ref(), hb, what)?
            .try_cholesky()
            .map_err(|_| CoreError::NotPositiveDefinite { what })?;
        let mut y = red.reduce_vector(&f);
        chol.solve_in_place(&mut y);
        let d = red.expand(&y);
        Ok(d)
    }

    /// The prestressed state of the LINEAR static solve ([`ShellModel::static_solve`]) under
    /// `pressure` and `omega`: N = A e + B k, M = B e + D k at every Gauss point.
    pub fn prestress(&self, pressure: f64, omega: f64) -> Result<Prestress, CoreError> {
        let d = self.static_solve(pressure, omega)?;
        self.prestress_from_displacement(d, pressure, omega)
    }

    /// The prestress recovered from a given n = 0 cosine displacement (all dof) that
    /// equilibrates `pressure` and `omega`.
    pub fn prestress_from_displacement(
        &self,
        displacement: Vec<f64>,
        pressure: f64,
        omega: f64,
    ) -> Result<Prestress, CoreError> {
        check_loads(pressure, omega)?;
        let resultants = recover_resultants(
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

    /// Resultants given by a function of (element, Gauss point): see [`Prestress::from_fn`].
    pub fn prestress_from_fn(
        &self,
        pressure: f64,
        omega: f64,
        f: impl FnMut(usize, &MeridianPoint) -> StressResultants,
    ) -> Result<Prestress, CoreError> {
        Prestress::from_fn(
            &self.meridian,
            &self.mesh,
            self.options.gauss_points,
            pressure,
            omega,
            f,
        )
    }

    /// K_sigma, K_p and K_Omega of harmonic `h` about `prestress` (all dof).
    pub fn prestress_matrices(
        &self,
        h: Harmonic,
        prestress: &Prestress,
        terms: PrestressTerms,
    ) -> Result<PrestressMatrices, CoreError> {
        assemble_prestress(
            &self.meridian,
            &self.mesh,
            &self.zones,
            &self.loaded_zones,
            h,
            prestress,
            terms,
            self.options.gauss_points,
        )
    }

    /// The lowest `k` modes of harmonic `n` in `family` about `prestress`, with stiffness
    /// K + K_sigma + K_p + K_Omega ([`super::prestress`]).
    ///
    /// Frequencies with `prestress.omega` != 0 are rotating-frame frequencies without the
    /// Coriolis (gyroscopic) coupling. The reduced stiffness is symmetrised: K_p's antisymmetric
    /// part, the edge term (1/2) p f_n r (U dW - W dU) at an open edge free in both u and w, is
    /// dropped (it is zero for closed shells and edges with u or w fixed).
    pub fn modes_prestressed(
        &self,
        n: u32,
        family: Family,
        k: usize,
        prestress: &Prestress,
        solver: &EigenOptions,
    ) -> Result<Modes, CoreError> {
        self.modes_prestressed_with(n, family, k, prestress, PrestressTerms::default(), solver)
    }

    /// [`ShellModel::modes_prestressed`] with a choice of terms (e.g. K_sigma without K_p, to
    /// see pitfall 5 of `validation-cases.md`).
    pub fn modes_prestressed_with(
        &self,
        n: u32,
        family: Family,
        k: usize,
        prestress: &Prestress,
        terms: PrestressTerms,
        solver: &EigenOptions,
    ) -> Result<Modes, CoreError> {
        let h = Harmonic { n, family };
        let red = self.reduction_for_modes(h, k)?;
        let (kb, mb) = self.prestressed_band(h, &red, prestress, terms)?;
        self.modes_of_band(h, &red, &kb, &mb, k, solver)
    }

    /// Reduced K + K_sigma + K_p + K_Omega (symmetrised) and M of harmonic `h` about
    /// `prestress`, in band storage.
    pub(super) fn prestressed_band(
        &self,
        h: Harmonic,
        red: &Reduction,
        prestress: &Prestress,
        terms: PrestressTerms,
    ) -> Result<(SymBand, SymBand), CoreError> {
        let gp = self.options.gauss_points;
        prestress.check(&self.mesh, gp)?;
        let quad = GaussLegendre::new(gp)?;
        self.assemble_reduced_band(h, red, true, |ie, el, em| {
            let mut add = |ke: &[[f64; ELEMENT_DOF]; ELEMENT_DOF]| {
                for (a, b) in em.k.iter_mut().zip(ke) {
                    for (x, y) in a.iter_mut().zip(b) {
                        *x += y;
                    }
                }
            };
            if terms.initial_stress {
                let res = &prestress.resultants[ie * gp..(ie + 1) * gp];
                add(&element_initial_stress(&self.meridian, el, h, &quad, res));
            }
            if terms.load_stiffness && self.loaded_zones[el.zone] {
                add(&element_load_stiffness(
                    &self.meridian,
                    el,
                    h,
                    prestress.pressure,
                    &quad,
                ));
            }
            if terms.centrifugal {
                add(&element_centrifugal_softening(
                    &self.meridian,
                    el,
                    &self.zones[el.zone],
                    h,
                    prestress.omega,
                    &quad,
                ));
            }
            Ok(())
        })
    }

    /// [`ShellModel::modes_prestressed_with`] through the dense global matrices (the reference
    /// of the band assembly in tests).
    #[allow(clippy::too_many_arguments)]
    pub fn modes_prestressed_dense_assembly(
        &self,
        n: u32,
        family: Family,
        k: usize,
        prestress: &Prestress,
        terms: PrestressTerms,
        solver: &EigenOptions,
    ) -> Result<Modes, CoreError> {
        let h = Harmonic { n, family };
        self.reduction_for_modes(h, k)?;
        let (kr, mr, red) = self.prestressed_matrices(h, prestress, terms)?;
        self.modes_of_pencil(h, &red, &kr, &mr, k, solver)
    }

    /// The reduced K + K_sigma + K_p + K_Omega about `prestress` (symmetrised, the stiffness
    /// [`ShellModel::modes_prestressed`] uses) and the reduced mass, dense, with the reduction
    /// of harmonic `h`.
    pub fn prestressed_matrices(
        &self,
        h: Harmonic,
        prestress: &Prestress,
        terms: PrestressTerms,
    ) -> Result<(Mat<f64>, Mat<f64>, Reduction), CoreError> {
        let red = self.reduction(h)?;
        let g = self.assemble(h)?;
        let ps = self.prestress_matrices(h, prestress, terms)?;
        let kt = &g.k + &ps.sum();
        let kr = red.reduce_matrix(&kt);
        let kr = Mat::from_fn(kr.nrows(), kr.ncols(), |i, j| {
            0.5 * (kr[(i, j)] + kr[(j, i)])
        });
        let mr = red.reduce_matrix(&g.m);
        Ok((kr, mr, red))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shell::geometry::Segment;

    /// A free open cylinder (R = 1 m, h = 0.01 m, two 2 m zones) with the pressure on the
    /// first zone only. Far from the band edge the loaded zone carries the membrane hoop
    /// solution w = p R^2 / (E h) (free ends: N_s = 0) and the unloaded zone nothing: the
    /// bending boundary layer decays over sqrt(R h) / 1.3 ~ 0.08 m, so at 1.5 m from the
    /// edge it is below 1e-6 (exp(-19)); the finite elements add ~1e-6 relative.
    #[test]
    fn pressure_acts_on_the_loaded_zones_only() {
        let (e, h, r, p) = (2.0e11, 0.01, 1.0, 1.0e5);
        let meridian = Meridian::new(vec![
            Segment::line([r, 0.0], [r, 2.0]),
            Segment::line([r, 2.0], [r, 4.0]),
        ])
        .unwrap();
        let wall = Wall::isotropic(e, 0.3, h, 7850.0).unwrap();
        let model = ShellModel::new(
            meridian,
            vec![wall, wall],
            &[SegmentMesh::uniform(40), SegmentMesh::uniform(40)],
            vec![],
            vec![],
        )
        .unwrap()
        .with_loaded_zones(vec![true, false])
        .unwrap();
        let d = model.static_solve(p, 0.0).unwrap();
        let w_membrane = p * r * r / (e * h);
        let w_at = |z: f64| {
            let i = (0..model.mesh.n_nodes())
                .min_by(|&a, &b| {
                    (model.mesh.node_z[a] - z)
                        .abs()
                        .total_cmp(&(model.mesh.node_z[b] - z).abs())
                })
                .unwrap();
            d[NODE_DOF * i + Dof::W.index()]
        };
        // The cylinder runs in +z: the normal (sin psi, -cos psi) = (1, 0) points outward.
        let loaded = w_at(0.5);
        let unloaded = w_at(3.5);
        assert!(
            (loaded / w_membrane - 1.0).abs() < 1e-5,
            "loaded zone w = {loaded:e}, membrane {w_membrane:e}"
        );
        assert!(
            unloaded.abs() < 1e-5 * w_membrane,
            "unloaded zone w = {unloaded:e}"
        );
        assert!(model.clone().with_loaded_zones(vec![true]).is_err());
    }
}
