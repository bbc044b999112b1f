//! Assembly straight into band storage of the REDUCED system T^T A T (no dense global matrix).
//!
//! The elimination x = T y ([`Reduction`]) is applied element by element as a sparse
//! transformation: full dof i is the combination `red.map_row(i)` of a few reduced dof, so the
//! element entry A_ab adds c_a A_ab c_b to every pair of reduced dof (r_a, r_b) its two full dof
//! map to. The reduced dof are numbered node-major like the full ones, so the pattern is banded:
//! an element couples its two nodes (half-bandwidth about 2 x 6 - 1) and kink ties and axis
//! regularity couple a node with its neighbour. A user constraint between distant nodes (a hub
//! tied to something far along the meridian) widens the band to the actual spread of the
//! pattern, which [`reduced_half_bandwidth`] computes; the band solvers then degrade gracefully
//! towards dense cost instead of failing.

use super::assembly::element_dofs;
use super::constraints::Reduction;
use super::element::{Matrix12, ELEMENT_DOF};
use super::mesh::Mesh;
use crate::eigen::SymBand;

/// Half-bandwidth of T^T A T for every A that couples only the dof of one element: over the
/// elements, the spread (largest minus smallest) of the reduced dof their 12 full dof map to.
/// An upper bound of the bandwidth of the assembled nonzeros (exact unless entries cancel).
pub fn reduced_half_bandwidth(red: &Reduction, mesh: &Mesh) -> usize {
    let mut hb = 0;
    for el in &mesh.elements {
        let (mut lo, mut hi) = (usize::MAX, 0);
        for g in element_dofs(el.nodes) {
            for &(r, _) in red.map_row(g) {
                lo = lo.min(r);
                hi = hi.max(r);
            }
        }
        if lo <= hi {
            hb = hb.max(hi - lo);
        }
    }
    hb
}

/// Accumulates symmetric element matrices into T^T A T in band storage.
pub struct ReducedBand<'a> {
    red: &'a Reduction,
    band: SymBand,
}

impl<'a> ReducedBand<'a> {
    /// The zero reduced matrix; `half_bandwidth` from [`reduced_half_bandwidth`].
    pub fn new(red: &'a Reduction, half_bandwidth: usize) -> Self {
        Self {
            red,
            band: SymBand::zeros(red.n_reduced(), half_bandwidth),
        }
    }

    /// Add the EXACTLY symmetric element matrix `ke` at the full dof `dofs`. Only the pairs
    /// landing in the lower triangle are added (their mirror images land in the upper one and
    /// carry the same value). Panics if the band is narrower than the pattern (a bug).
    pub fn add_symmetric(&mut self, dofs: &[usize; ELEMENT_DOF], ke: &Matrix12) {
        let rows: [&[(usize, f64)]; ELEMENT_DOF] =
            std::array::from_fn(|a| self.red.map_row(dofs[a]));
        for (a, ra) in rows.iter().enumerate() {
            if ra.is_empty() {
                continue;
            }
            for (b, rb) in rows.iter().enumerate() {
                let v = ke[a][b];
                if v == 0.0 {
                    continue;
                }
                for &(i, ci) in *ra {
                    for &(j, cj) in *rb {
                        if i >= j {
                            self.band.add_lower(i, j, ci * v * cj);
                        }
                    }
                }
            }
        }
    }

    /// The assembled reduced matrix.
    pub fn into_band(self) -> SymBand {
        self.band
    }
}

/// (A + A^T) / 2 in place: the symmetric part, which is all a symmetric eigen-solve sees (and
/// exactly A when A is exactly symmetric).
pub fn symmetrise(a: &mut Matrix12) {
    for i in 1..ELEMENT_DOF {
        let (upper, lower) = a.split_at_mut(i);
        for (j, row) in upper.iter_mut().enumerate() {
            let s = 0.5 * (row[i] + lower[0][j]);
            row[i] = s;
            lower[0][j] = s;
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::eigen::{EigenOptions, Method};
    use crate::shell::constraints::{BoundaryCondition, Dof, DofRef, LinearConstraint};
    use crate::shell::geometry::{Meridian, Segment};
    use crate::shell::laminate::Wall;
    use crate::shell::mesh::SegmentMesh;
    use crate::shell::{Family, NewtonOptions, PrestressTerms, ShellModel};

    /// The tire-like torus of benches/bench_shell.py: an arc clamped (`fixed`) at both edges.
    fn torus(elements: usize, constraints: Vec<LinearConstraint>) -> ShellModel {
        let meridian = Meridian::new(vec![
            Segment::arc([0.22, 0.06], [0.22, -0.06], [0.24, 0.0], false),
            Segment::line([0.22, -0.06], [0.18, -0.06]),
        ])
        .unwrap();
        let wall = Wall::isotropic(5.0e8, 0.45, 0.005, 1200.0).unwrap();
        let nn = elements + 2;
        ShellModel::new(
            meridian,
            vec![wall, wall],
            &[SegmentMesh::uniform(elements), SegmentMesh::uniform(1)],
            vec![
                BoundaryCondition::new(0, &["fixed"]).unwrap(),
                BoundaryCondition::new(nn, &["fixed"]).unwrap(),
            ],
            constraints,
        )
        .unwrap()
    }

    fn worst(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs() / y.abs())
            .fold(0.0, f64::max)
    }

    /// Band assembly against the dense global matrices and dense reduction on a 200-element
    /// model with a kink (the arc meets a line at an angle, a tie) : free vibration, the linear
    /// prestressed state and the deformed state, both eigen-solvers; and with a user constraint
    /// tying the crown to a node far away (a wide band of the actual spread).
    #[test]
    fn band_assembly_matches_dense_assembly() {
        let opts = |method| EigenOptions {
            method,
            ..Default::default()
        };
        let model = torus(200, vec![]);
        let ps = model.prestress(5.0e4, 30.0).unwrap();
        let eq = model
            .nonlinear_static(
                5.0e4,
                30.0,
                &NewtonOptions {
                    increments: 4,
                    tol: 1e-7,
                    ..Default::default()
                },
            )
            .unwrap();
        let mut report = Vec::new();
        for method in [Method::Dense, Method::ShiftInvert] {
            for (n, family) in [
                (0, Family::Cosine),
                (0, Family::Sine),
                (1, Family::Cosine),
                (5, Family::Cosine),
            ] {
                let o = opts(method);
                let b = model.modes_with(n, family, 8, &o).unwrap();
                let d = model.modes_with_dense_assembly(n, family, 8, &o).unwrap();
                let e1 = worst(&b.eigenvalues, &d.eigenvalues);
                assert!(b.half_bandwidth <= 12, "{}", b.half_bandwidth);
                let bp = model.modes_prestressed(n, family, 8, &ps, &o).unwrap();
                let dp = model
                    .modes_prestressed_dense_assembly(
                        n,
                        family,
                        8,
                        &ps,
                        PrestressTerms::default(),
                        &o,
                    )
                    .unwrap();
                let e2 = worst(&bp.eigenvalues, &dp.eigenvalues);
                let bd = model
                    .modes_deformed(n, family, 8, &eq.prestress, &o)
                    .unwrap();
                let dd = model
                    .modes_deformed_dense_assembly(n, family, 8, &eq.prestress, &o)
                    .unwrap();
                let e3 = worst(&bd.eigenvalues, &dd.eigenvalues);
                report.push((method, n, e1, e2, e3));
                assert!(
                    e1 < 1e-8 && e2 < 1e-8 && e3 < 1e-8,
                    "{method:?} n {n}: {e1:e} {e2:e} {e3:e}"
                );
                assert_eq!(b.labels.len(), 8);
                for (lb, ld) in b.labels.iter().zip(&d.labels) {
                    assert_eq!(lb.dominant, ld.dominant);
                }
            }
        }
        eprintln!("band vs dense assembly (method, n, free, prestressed, deformed): {report:?}");
        // The static state itself: band Cholesky of the reduced K against the old dense path is
        // covered by the prestress tests; here a distant tie widens the band.
        let tie = LinearConstraint {
            slave: DofRef::new(100, Dof::V),
            masters: vec![(DofRef::new(10, Dof::V), 0.5)],
        };
        let wide = torus(200, vec![tie]);
        for method in [Method::Dense, Method::ShiftInvert] {
            let o = opts(method);
            let b = wide.modes_with(3, Family::Cosine, 6, &o).unwrap();
            let d = wide
                .modes_with_dense_assembly(3, Family::Cosine, 6, &o)
                .unwrap();
            assert!(b.half_bandwidth > 100, "{}", b.half_bandwidth);
            let e = worst(&b.eigenvalues, &d.eigenvalues);
            assert!(e < 1e-8, "wide band {method:?}: {e:e}");
        }
    }
}
