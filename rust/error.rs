//! The typed errors of the numerical core. Each variant carries the evidence a user needs to act.

use std::fmt;

/// Every failure the core can report. The Python layer maps these to `ValueError`
/// (bad input) or `LinAlgError`-style `RuntimeError`s (numerical failure).
#[derive(Debug, Clone, PartialEq)]
pub enum CoreError {
    /// An input array has the wrong shape.
    Shape {
        what: &'static str,
        expected: String,
        got: String,
    },
    /// An input contains NaN or an infinity.
    NotFinite { what: &'static str, index: usize },
    /// A matrix that must be symmetric is not (to the stated relative tolerance).
    NotSymmetric {
        what: &'static str,
        row: usize,
        col: usize,
        relative_difference: f64,
    },
    /// The Cholesky factorisation met a non-positive pivot: the matrix is not positive definite.
    NotPositiveDefinite { what: &'static str },
    /// A requested count is out of range.
    OutOfRange {
        what: &'static str,
        value: usize,
        rule: String,
    },
    /// An eigen-decomposition did not converge.
    NoConvergence { what: &'static str },
}

impl fmt::Display for CoreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CoreError::Shape {
                what,
                expected,
                got,
            } => write!(f, "{what}: expected shape {expected}, got {got}"),
            CoreError::NotFinite { what, index } => {
                write!(f, "{what}: entry {index} is NaN or infinite; all entries must be finite")
            }
            CoreError::NotSymmetric {
                what,
                row,
                col,
                relative_difference,
            } => write!(
                f,
                "{what} is not symmetric: entries ({row}, {col}) and ({col}, {row}) differ by \
                 {relative_difference:.3e} relative to the largest entry"
            ),
            CoreError::NotPositiveDefinite { what } => {
                write!(f, "{what} is not positive definite (Cholesky met a non-positive pivot)")
            }
            CoreError::OutOfRange { what, value, rule } => {
                write!(f, "{what} = {value} is out of range: {rule}")
            }
            CoreError::NoConvergence { what } => write!(f, "{what} did not converge"),
        }
    }
}

impl std::error::Error for CoreError {}
