//! Linear thin-shell finite element of revolution (Kung, Soedel & Yang 1986, section 3) on
//! Sanders' theory, one circumferential harmonic at a time.
//!
//! - [`geometry`]: the meridian as exact lines and arcs (r, z, psi, 1/R1, 1/R2 at any s).
//! - [`mesh`]: elements per segment, optionally graded.
//! - [`laminate`]: the wall, [A], [B], [D] and mass moments, from plies or given.
//! - [`quadrature`]: Gauss-Legendre rules in fixed arrays.
//! - [`element`]: the 12-dof element, strain-displacement rows, K, M, pressure load.
//! - [`constraints`]: boundary-condition names, linear constraints, elimination.
//! - [`assembly`]: global K and M (dense) for one harmonic.
//! - [`band_assembly`]: the reduced K and M straight into band storage (large models).
//! - [`model`]: [`ShellModel`] and its [`Modes`] per harmonic, also about a prestressed state.
//! - [`prestress`]: prestress resultants, initial-stress, follower-pressure and centrifugal
//!   stiffness.
//! - [`nonlinear`]: the geometrically nonlinear n = 0 equilibrium (Newton-Raphson, follower
//!   pressure, centrifugal load), its prestress, and vibration about the deformed state.
//! - [`sweep`]: many (model, load case, harmonic) solves in parallel, each equilibrium once.

pub mod assembly;
pub mod band_assembly;
pub mod band_lu;
pub mod constraints;
pub mod element;
pub mod geometry;
pub mod laminate;
pub mod mesh;
pub mod model;
pub mod nonlinear;
pub mod prestress;
pub mod quadrature;
pub mod sweep;

#[cfg(test)]
mod nonlinear_validation;
#[cfg(test)]
mod prestress_validation;
#[cfg(test)]
pub(crate) mod test_models;
#[cfg(test)]
mod validation;

pub use constraints::{BoundaryCondition, Dof, DofRef, LinearConstraint, Reduction};
pub use element::{ElementOptions, Family, Harmonic};
pub use geometry::{Meridian, MeridianPoint, Segment};
pub use laminate::{MassMoments, Ply, Wall};
pub use mesh::{Kink, Mesh, SegmentMesh};
pub use model::{Component, HarmonicOverride, ModeLabel, Modes, ShellModel};
pub use nonlinear::{Equilibrium, IncrementRecord, NewtonOptions, Scheme};
pub use prestress::{Prestress, PrestressMatrices, PrestressTerms, StressResultants};
pub use sweep::{sweep, SweepOptions, SweepOutput};
