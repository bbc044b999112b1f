//! Eigen-solvers for the symmetric-definite pencil K x = lambda M x.
//!
//! `dense` reduces the pencil with a Cholesky factor of M and calls faer's symmetric eigensolver;
//! it is exact to round-off and the right choice for small models (a few hundred dof).

pub mod dense;

pub use dense::{generalized_eigh, GeneralizedEigen};
