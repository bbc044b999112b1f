//! Eigen-solvers for the symmetric-definite pencil K x = lambda M x.
//!
//! - [`dense`] reduces the pencil with a Cholesky factor of M and calls faer's symmetric
//!   eigensolver; it is exact to round-off, computes all n pairs in O(n^3) and is the right
//!   choice for small models (a few hundred dof).
//! - [`banded`] stores symmetric band matrices and factors them (band Cholesky, O(n b^2)).
//! - [`shift_invert`] finds the lowest pairs of a banded pencil by shift-invert block Lanczos,
//!   O(n b^2 + iterations n b): the choice for large models.
//! - [`select`] is the single entry point [`lowest_eigenpairs`] choosing between the two.

pub mod banded;
pub mod dense;
mod kernels;
pub mod select;
pub mod shift_invert;
pub mod subset;
#[cfg(test)]
pub(crate) mod tire_tests;

pub use banded::{BandCholesky, SymBand};
pub use dense::{generalized_eigh, GeneralizedEigen};
pub use select::{
    lowest_eigenpairs, lowest_eigenpairs_band, EigenOptions, Method, AUTO_DENSE_MAX_DOF,
};
pub use shift_invert::{shift_invert_lowest, ShiftInvertEigen, ShiftInvertOptions};
pub use subset::lowest_dense_subset;
