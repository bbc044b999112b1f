//! tirefe numerics: the Rust core behind the `tirefe._core` Python extension.
//!
//! The crate is plain Rust: every numerical module works on slices and faer matrices and reports
//! failures as [`error::CoreError`]. Only [`python`] (compiled with the `python` feature, which
//! maturin enables) knows about Python; it converts arrays, maps errors to exceptions and releases
//! the GIL around long calls.

pub mod eigen;
pub mod error;
pub mod shell;

#[cfg(feature = "python")]
mod python;
