//! Dense symmetric-definite generalized eigen-solve by Cholesky reduction.
//!
//! With M = L L^T, K x = lambda M x becomes C y = lambda y, C = L^-1 K L^-T, x = L^-T y.
//! faer has no symmetric-definite generalized solver (its `generalized_eigen` is the complex QZ),
//! so the reduction is done here. The eigenvectors come out M-orthonormal: X^T M X = I.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::linalg::cholesky::llt::factor::LltError;
use faer::linalg::evd::{self, ComputeEigenvectors, EvdError};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, MatRef, Par};

fn default<T: Default>() -> T {
    T::default()
}

use crate::error::CoreError;

/// Eigenvalues in ascending order and the matching M-orthonormal eigenvectors (columns).
#[derive(Debug, Clone)]
pub struct GeneralizedEigen {
    pub values: Vec<f64>,
    pub vectors: Mat<f64>,
}

/// Symmetric eigendecomposition of the lower triangle of `a` with faer forced sequential
/// (values ascending, vectors as columns).
///
/// Why not `Mat::self_adjoint_eigen`: it takes faer's global parallelism (rayon by default),
/// whose fork-join overhead dominates the small matrices of one harmonic, and whose blocking
/// depends on the size of the enclosing rayon pool, so a sweep would not give bitwise the same
/// result on 1 and 2 threads. Sweeps run in parallel over harmonics and load cases instead.
pub(crate) fn sym_evd_seq(a: MatRef<'_, f64>) -> Result<(Vec<f64>, Mat<f64>), EvdError> {
    let n = a.nrows();
    let mut u = Mat::<f64>::zeros(n, n);
    let mut s = Diag::<f64>::zeros(n);
    let par = Par::Seq;
    let req = evd::self_adjoint_evd_scratch::<f64>(n, ComputeEigenvectors::Yes, par, default());
    let mut buf = MemBuffer::new(req);
    evd::self_adjoint_evd(
        a,
        s.as_mut(),
        Some(u.as_mut()),
        par,
        MemStack::new(&mut buf),
        default(),
    )?;
    Ok(((0..n).map(|i| s[i]).collect(), u))
}

/// Lower Cholesky factor of the lower triangle of `a`, faer sequential (see [`sym_evd_seq`]).
pub(crate) fn cholesky_seq(a: MatRef<'_, f64>) -> Result<Mat<f64>, LltError> {
    let n = a.nrows();
    let mut l = a.to_owned();
    let par = Par::Seq;
    let mut buf = MemBuffer::new(llt::factor::cholesky_in_place_scratch::<f64>(
        n,
        par,
        default(),
    ));
    llt::factor::cholesky_in_place(
        l.as_mut(),
        Default::default(),
        par,
        MemStack::new(&mut buf),
        default(),
    )?;
    // Only the lower triangle holds the factor.
    for j in 0..n {
        for i in 0..j {
            l[(i, j)] = 0.0;
        }
    }
    Ok(l)
}

/// Relative asymmetry above which an input is rejected rather than silently symmetrised.
const SYMMETRY_TOLERANCE: f64 = 1e-10;

fn check_square_symmetric(a: MatRef<'_, f64>, what: &'static str) -> Result<(), CoreError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(CoreError::Shape {
            what,
            expected: "(n, n)".into(),
            got: format!("({}, {})", a.nrows(), a.ncols()),
        });
    }
    let mut scale = 0.0_f64;
    for j in 0..n {
        for i in 0..n {
            let v = a[(i, j)];
            if !v.is_finite() {
                return Err(CoreError::NotFinite {
                    what,
                    index: i * n + j,
                });
            }
            scale = scale.max(v.abs());
        }
    }
    for j in 0..n {
        for i in (j + 1)..n {
            let d = (a[(i, j)] - a[(j, i)]).abs();
            if d > SYMMETRY_TOLERANCE * scale {
                return Err(CoreError::NotSymmetric {
                    what,
                    row: i,
                    col: j,
                    relative_difference: d / scale,
                });
            }
        }
    }
    Ok(())
}

/// Solve K x = lambda M x for all eigenpairs; K symmetric, M symmetric positive definite.
///
/// Errors: shapes that differ or are not square, NaN/inf entries, asymmetric input, or an M that
/// is not positive definite.
pub fn generalized_eigh(
    k: MatRef<'_, f64>,
    m: MatRef<'_, f64>,
) -> Result<GeneralizedEigen, CoreError> {
    check_square_symmetric(k, "stiffness matrix K")?;
    check_square_symmetric(m, "mass matrix M")?;
    let n = k.nrows();
    if m.nrows() != n {
        return Err(CoreError::Shape {
            what: "mass matrix M",
            expected: format!("({n}, {n}) like K"),
            got: format!("({}, {})", m.nrows(), m.ncols()),
        });
    }
    if n == 0 {
        return Ok(GeneralizedEigen {
            values: Vec::new(),
            vectors: Mat::zeros(0, 0),
        });
    }
    let l = cholesky_seq(m).map_err(|_| CoreError::NotPositiveDefinite {
        what: "mass matrix M",
    })?;
    let l = l.as_ref();

    // C = L^-1 K L^-T, formed as L^-1 (L^-1 K)^T using K's symmetry.
    let mut c = k.to_owned();
    solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    let mut c = c.transpose().to_owned();
    solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    // Symmetrise away the round-off of the two solves before the symmetric solver reads it.
    let c = Mat::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));

    let (values, mut vectors) = sym_evd_seq(c.as_ref()).map_err(|_| CoreError::NoConvergence {
        what: "symmetric eigen-decomposition",
        converged: 0,
        requested: n,
        iterations: 0,
    })?;
    solve_upper_triangular_in_place(l.transpose(), vectors.as_mut(), Par::Seq);
    Ok(GeneralizedEigen { values, vectors })
}

/// The lowest `count` pairs of a banded pencil by a dense shift-invert reduction.
///
/// With K - sigma M = L L^T (band Cholesky, the shift chosen and moved as in
/// [`crate::eigen::shift_invert`]), C = L^-1 M L^-T has eigenvalues mu = 1 / (lambda - sigma):
/// the lowest lambda are the largest mu, which a symmetric eigensolver resolves to round-off
/// relative to mu_max. Reducing with the Cholesky factor of M instead ([`generalized_eigh`])
/// resolves eigenvalues only to round-off relative to lambda_max, which for thin shells (whose
/// membrane and bending eigenvalues differ by 1e10 and more) spoils the lowest modes on fine
/// meshes. Each eigenvalue is then refined to the Rayleigh quotient x^T K x of its
/// M-normalised vector.
pub fn lowest_dense_shift_invert(
    k: &crate::eigen::SymBand,
    m: &crate::eigen::SymBand,
    count: usize,
    sigma: Option<f64>,
) -> Result<GeneralizedEigen, CoreError> {
    let n = k.n();
    if count == 0 || count > n {
        return Err(CoreError::OutOfRange {
            what: "number of eigenpairs",
            value: count,
            rule: format!("must be between 1 and the order {n} of the pencil"),
        });
    }
    m.cholesky("mass matrix M")?;
    let (chol, _sigma) = crate::eigen::shift_invert::factor_shifted(k, m, sigma)?;
    // Z = L^-1 M column by column (M symmetric), then C = L^-1 Z^T.
    let md = m.to_dense();
    let mut z = Mat::<f64>::zeros(n, n);
    let mut col = vec![0.0; n];
    for j in 0..n {
        col.copy_from_slice(md.col_as_slice(j));
        chol.solve_lower_in_place(&mut col);
        z.col_as_slice_mut(j).copy_from_slice(&col);
    }
    let mut c = Mat::<f64>::zeros(n, n);
    for j in 0..n {
        for (i, v) in col.iter_mut().enumerate() {
            *v = z[(j, i)];
        }
        chol.solve_lower_in_place(&mut col);
        c.col_as_slice_mut(j).copy_from_slice(&col);
    }
    let c = Mat::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let (_, evd_u) = sym_evd_seq(c.as_ref()).map_err(|_| CoreError::NoConvergence {
        what: "symmetric eigen-decomposition",
        converged: 0,
        requested: count,
        iterations: 0,
    })?;
    let mut values: Vec<f64> = Vec::with_capacity(count);
    let mut vectors = Mat::<f64>::zeros(n, count);
    let mut kx = vec![0.0; n];
    let mut mx = vec![0.0; n];
    // faer sorts ascending: the largest mu (lowest lambda) are the last columns.
    for j in 0..count {
        let src = n - 1 - j;
        col.copy_from_slice(evd_u.col_as_slice(src));
        chol.solve_upper_in_place(&mut col);
        m.mul_vec(&col, &mut mx);
        let xmx: f64 = col.iter().zip(&mx).map(|(a, b)| a * b).sum();
        let scale = 1.0 / xmx.sqrt();
        col.iter_mut().for_each(|v| *v *= scale);
        k.mul_vec(&col, &mut kx);
        values.push(col.iter().zip(&kx).map(|(a, b)| a * b).sum());
        vectors.col_as_slice_mut(j).copy_from_slice(&col);
    }
    // Rayleigh quotients can swap nearly equal neighbours: keep the order ascending.
    let mut order: Vec<usize> = (0..count).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    let values_sorted = order.iter().map(|&i| values[i]).collect();
    let vectors_sorted = Mat::from_fn(n, count, |i, j| vectors[(i, order[j])]);
    Ok(GeneralizedEigen {
        values: values_sorted,
        vectors: vectors_sorted,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spd(n: usize, seed: u64) -> Mat<f64> {
        // Deterministic pseudo-random SPD matrix: A A^T + n I.
        let mut s = seed;
        let mut next = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let a = Mat::from_fn(n, n, |_, _| next());
        let mut b = &a * a.transpose();
        for i in 0..n {
            b[(i, i)] += n as f64;
        }
        b
    }

    #[test]
    fn residual_and_m_orthonormality() {
        let n = 17;
        let k = spd(n, 1);
        let m = spd(n, 2);
        let e = generalized_eigh(k.as_ref(), m.as_ref()).unwrap();
        for w in e.values.windows(2) {
            assert!(w[0] <= w[1]);
        }
        let x = &e.vectors;
        let xtmx = x.transpose() * &m * x;
        for i in 0..n {
            for j in 0..n {
                let target = if i == j { 1.0 } else { 0.0 };
                assert!((xtmx[(i, j)] - target).abs() < 1e-11);
            }
            let r = &k * x.col(i) - (&m * x.col(i)) * faer::Scale(e.values[i]);
            assert!(r.norm_l2() < 1e-10 * e.values[i].abs().max(1.0));
        }
    }

    #[test]
    fn diagonal_pencil_is_exact() {
        let k = Mat::from_fn(3, 3, |i, j| if i == j { [6.0, 2.0, 12.0][i] } else { 0.0 });
        let m = Mat::from_fn(3, 3, |i, j| if i == j { [3.0, 2.0, 4.0][i] } else { 0.0 });
        let e = generalized_eigh(k.as_ref(), m.as_ref()).unwrap();
        assert_eq!(e.values.len(), 3);
        for (v, t) in e.values.iter().zip([1.0, 2.0, 3.0]) {
            assert!((v - t).abs() < 1e-14);
        }
    }

    #[test]
    fn rejects_indefinite_mass_and_asymmetry() {
        let k = Mat::<f64>::identity(2, 2);
        let m = Mat::from_fn(2, 2, |i, j| if i == j { [1.0, -1.0][i] } else { 0.0 });
        assert_eq!(
            generalized_eigh(k.as_ref(), m.as_ref()).unwrap_err(),
            CoreError::NotPositiveDefinite {
                what: "mass matrix M"
            }
        );
        let a = Mat::from_fn(
            2,
            2,
            |i, j| if i < j { 1.0 } else { 0.0 } + (i == j) as u8 as f64,
        );
        let err = generalized_eigh(a.as_ref(), Mat::<f64>::identity(2, 2).as_ref()).unwrap_err();
        assert!(matches!(err, CoreError::NotSymmetric { .. }));
        let mut nan = Mat::<f64>::identity(2, 2);
        nan[(1, 1)] = f64::NAN;
        let err = generalized_eigh(nan.as_ref(), Mat::<f64>::identity(2, 2).as_ref()).unwrap_err();
        assert!(matches!(err, CoreError::NotFinite { index: 3, .. }));
    }
}
