//! Assembly of the global stiffness and mass for one harmonic (dense, with the half-bandwidth
//! recorded so a banded solver can follow).
//!
//! Global numbering: dof d of node i is 6 i + d, d in the paper's order (w, u, v, beta, du, dv).
//! The nodes form a single chain along the meridian, so the full matrices have half-bandwidth
//! 11.

use faer::Mat;

use super::element::{
    element_matrices, element_pressure_load, ElementOptions, Harmonic, ELEMENT_DOF, NODE_DOF,
};
use super::geometry::Meridian;
use super::laminate::Wall;
use super::mesh::Mesh;
use super::quadrature::GaussLegendre;
use crate::error::CoreError;

/// Global K and M of one harmonic.
#[derive(Debug, Clone)]
pub struct GlobalMatrices {
    pub k: Mat<f64>,
    pub m: Mat<f64>,
    /// Largest |i - j| with a nonzero entry in K or M.
    pub half_bandwidth: usize,
}

/// Largest |i - j| over the nonzero entries of square matrices.
pub fn half_bandwidth(mats: &[&Mat<f64>]) -> usize {
    let mut hb = 0;
    for a in mats {
        for j in 0..a.ncols() {
            for i in 0..a.nrows() {
                if a[(i, j)] != 0.0 {
                    hb = hb.max(i.abs_diff(j));
                }
            }
        }
    }
    hb
}

pub(super) fn check_walls(meridian: &Meridian, walls: &[Wall]) -> Result<(), CoreError> {
    if walls.len() != meridian.n_segments() {
        return Err(CoreError::Shape {
            what: "walls (one per meridian segment)",
            expected: format!("{} walls", meridian.n_segments()),
            got: format!("{} walls", walls.len()),
        });
    }
    Ok(())
}

pub(super) fn element_dofs(nodes: [usize; 2]) -> [usize; ELEMENT_DOF] {
    std::array::from_fn(|i| NODE_DOF * nodes[i / NODE_DOF] + i % NODE_DOF)
}

/// Assemble K and M for harmonic `h`. Inactive dof of the family (v at n = 0 cosine, w, u, beta,
/// du at n = 0 sine) get zero rows and columns: eliminate them (the model does).
pub fn assemble(
    meridian: &Meridian,
    mesh: &Mesh,
    walls: &[Wall],
    h: Harmonic,
    options: &ElementOptions,
) -> Result<GlobalMatrices, CoreError> {
    check_walls(meridian, walls)?;
    let quad = GaussLegendre::new(options.gauss_points)?;
    let n = NODE_DOF * mesh.n_nodes();
    let mut k = Mat::<f64>::zeros(n, n);
    let mut m = Mat::<f64>::zeros(n, n);
    for el in &mesh.elements {
        let em = element_matrices(
            meridian,
            el,
            &walls[el.zone],
            h,
            &quad,
            options.rotary_inertia,
        );
        let dofs = element_dofs(el.nodes);
        for (a, &ga) in dofs.iter().enumerate() {
            for (b, &gb) in dofs.iter().enumerate() {
                k[(ga, gb)] += em.k[a][b];
                m[(ga, gb)] += em.m[a][b];
            }
        }
    }
    let half_bandwidth = half_bandwidth(&[&k, &m]);
    Ok(GlobalMatrices {
        k,
        m,
        half_bandwidth,
    })
}

/// Consistent load vector of a uniform normal pressure on the zones flagged in `loaded_zones`
/// (nonzero only for n = 0, cosine).
pub fn assemble_pressure_load(
    meridian: &Meridian,
    mesh: &Mesh,
    h: Harmonic,
    pressure: f64,
    loaded_zones: &[bool],
    options: &ElementOptions,
) -> Result<Vec<f64>, CoreError> {
    let quad = GaussLegendre::new(options.gauss_points)?;
    let mut f = vec![0.0; NODE_DOF * mesh.n_nodes()];
    for el in mesh.elements.iter().filter(|el| loaded_zones[el.zone]) {
        let fe = element_pressure_load(meridian, el, h, pressure, &quad);
        for (a, g) in element_dofs(el.nodes).into_iter().enumerate() {
            f[g] += fe[a];
        }
    }
    Ok(f)
}
