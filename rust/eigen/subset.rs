//! The lowest pairs of a small banded pencil by the dense shift-invert reduction of
//! [`crate::eigen::dense::lowest_dense_shift_invert`], computing only the wanted pairs of the
//! reduced standard problem.
//!
//! With K - sigma M = L L^T, C = L^-1 M L^-T has eigenvalues mu = 1 / (lambda - sigma); the
//! lowest lambda are the largest mu. Instead of a full symmetric eigendecomposition of C:
//!
//! 1. C formed with all right-hand sides at once, only its lower triangle (what step 2
//!    reads), from the band factors in place,
//! 2. Householder tridiagonalisation C = Q T Q^T (unblocked, lower triangle, reflectors kept),
//! 3. the `count` largest eigenvalues of T by bisection with Sturm counts until each is alone
//!    in its bracket, then safeguarded Newton steps on det(T - x I) whose log-derivative the
//!    same recurrence yields (all brackets refined together; the result, as with bisection
//!    alone, the midpoint of a bracket of 4 ulp certified by Sturm counts; multiple and
//!    clustered eigenvalues, never alone in a bracket, are bisected as before),
//! 4. their eigenvectors by inverse iteration on T (tridiagonal LU with partial pivoting, as
//!    LAPACK's `dstein`), Gram-Schmidt within clusters of eigenvalues closer than 1e-3 ||T||;
//!    the vectors needing no Gram-Schmidt four at a time, their recurrences interleaved,
//! 5. y = Q z, x = L^-T y, M-normalised, and lambda = sigma + 1 / mu: the largest mu carry no
//!    cancellation, so every lambda, a rigid-body 0 included, is exact to round-off of
//!    |lambda - sigma| (a Rayleigh quotient x^T K x would carry the round-off of ||K||).
//!
//! Cost: 4/3 n^3 for the tridiagonalisation (one fused pass over the trailing block per step,
//! its dot products in independent partial sums, `kernels.rs`) plus O(n^2 count),
//! against the full decomposition's tridiagonalisation, tridiagonal solver and
//! back-transformation of all n vectors. Measured with the ignored test `subset_timing`
//! (release, 2-core machine, 10 pairs, best of 10-50, 2026-12-15): 3.7-4.2x faster than
//! `lowest_dense_shift_invert` from 58 to 250 dof on FE-like pencils (0.078 / 0.29 ms at 58,
//! 0.53 / 2.2 ms at 150, 1.8 / 6.6 ms at 250; before these changes 0.16-0.24 / 0.42-0.64,
//! 1.1-1.2 / 3.1-3.4 and 3.7-4.0 / 9.1-10.2 ms), 2.6-3.8x on clamped cylinders (0.14 ms at
//! 82 dof, 0.31 at 118, 1.4 at 226, 4.9 at 370); the eigenvalues (step 3) 2.2-2.3x faster
//! than bisection alone.
//! On the reference tire's half section (75 dof, n = 0..30, ignored test `tire_eigen_timing`
//! of `tire_tests.rs`) 0.12-0.13 ms per solve, from 0.19-0.22 ms before the Newton steps,
//! the partial sums, the triangle-only C and the interleaved inverse iteration.

use faer::Mat;

use super::kernels::{axpy_dot, axpy_neg, dot};
use crate::eigen::dense::GeneralizedEigen;
use crate::eigen::SymBand;
use crate::error::CoreError;

/// Gram-Schmidt is applied within runs of eigenvalues whose neighbours differ by at most this
/// times ||T||_1 (LAPACK `dstein`'s ORTOL).
const CLUSTER_TOLERANCE: f64 = 1e-3;
/// Inverse-iteration steps per eigenvector (the eigenvalue is accurate to a few ulp, so one
/// step from a random start already converges; the second re-orthogonalises).
const INVERSE_ITERATIONS: usize = 2;
/// Bisection rounds cap (each halves every bracket; 4 ulp is reached in well under 200).
const MAX_BISECTION_ROUNDS: usize = 300;

fn no_convergence(count: usize) -> CoreError {
    CoreError::NoConvergence {
        what: "tridiagonal subset eigen-solver",
        converged: 0,
        requested: count,
        iterations: 0,
    }
}

/// The lowest `count` pairs of a banded pencil: the same reduction, shift handling, errors and
/// results (eigenvalues ascending as Rayleigh quotients, M-orthonormal vectors) as
/// [`crate::eigen::dense::lowest_dense_shift_invert`], but only the wanted eigenpairs of the
/// reduced standard problem are computed (module docs).
///
/// Errors: `count` = 0 or > n ([`CoreError::OutOfRange`]), M not positive definite
/// ([`CoreError::NotPositiveDefinite`]), no shift below the spectrum
/// ([`CoreError::ShiftNotBelowSpectrum`]), a non-finite result ([`CoreError::NoConvergence`]).
pub fn lowest_dense_subset(
    k: &SymBand,
    m: &SymBand,
    count: usize,
    sigma: Option<f64>,
) -> Result<GeneralizedEigen, CoreError> {
    let n = k.n();
    if m.n() != n {
        return Err(CoreError::Shape {
            what: "mass matrix M",
            expected: format!("({n}, {n}) like K"),
            got: format!("({}, {})", m.n(), m.n()),
        });
    }
    if count == 0 || count > n {
        return Err(CoreError::OutOfRange {
            what: "number of eigenpairs",
            value: count,
            rule: format!("must be between 1 and the order {n} of the pencil"),
        });
    }
    m.cholesky("mass matrix M")?;
    let (chol, shift) = crate::eigen::shift_invert::factor_shifted(k, m, sigma)?;

    // C = L^-1 M L^-T, the same matrix the full dense routine forms, but with all right-hand
    // sides at once (row operations on row-major storage, contiguous and independent across
    // columns, instead of n latency-bound single-vector band solves): X = L^-1 M (row i of X
    // vanishes beyond column i + b), then C^T = L^-1 X^T, of which only the upper triangle
    // (the lower triangle of C, all the tridiagonalisation reads) is computed: column c of
    // a forward substitution needs only its rows up to c. The band factors are read in place.
    let b = chol.half_bandwidth();
    let w = b + 1;
    let lband = chol.band();
    let rdiag = chol.reciprocal_diagonal();
    let (mband, mw) = (m.as_slice(), m.half_bandwidth() + 1);
    let mut rows = vec![0.0; n * n];
    // M is symmetric: row i holds M(i, i - b..i + b), from the band columns i - r and i.
    for j in 0..n {
        for r in 0..mw.min(n - j) {
            let v = mband[j * mw + r];
            rows[(j + r) * n + j] = v;
            rows[j * n + j + r] = v;
        }
    }
    forward_rows(&mut rows, n, lband, w, rdiag, |j| (j + w).min(n));
    // rows_t row j, columns >= j: X^T restricted to the part the triangular solve reads.
    let mut a = vec![0.0; n * n];
    for j in 0..n {
        for (c, v) in a[j * n + j..(j + 1) * n].iter_mut().enumerate() {
            *v = rows[(j + c) * n + j];
        }
    }
    drop(rows);
    forward_rows_upper(&mut a, n, lband, w, rdiag);
    // a row j, columns >= j holds C^T(j, i) = C(i, j), i >= j: the lower triangle of C in
    // column-major order.
    let (mu, y) = largest_symmetric_eigenvectors(&mut a, n, count)?;

    // lambda = sigma + 1 / mu: mu comes from the bisection to a few ulp and, being among the
    // largest of C, carries no cancellation, so every lambda (a rigid-body 0 included) is
    // accurate to round-off of |lambda - sigma|. A Rayleigh quotient x^T K x would instead carry
    // the round-off of ||K|| (rigid modes 1e-12 of the first elastic eigenvalue away from 0).
    let mut values: Vec<f64> = Vec::with_capacity(count);
    let mut vectors = Mat::<f64>::zeros(n, count);
    let mut mx = vec![0.0; n];
    // y is ordered by descending mu: ascending lambda.
    for j in 0..count {
        if !(mu[j] > 0.0 && mu[j].is_finite()) {
            return Err(no_convergence(count));
        }
        values.push(shift + 1.0 / mu[j]);
        let col = vectors.col_as_slice_mut(j);
        col.copy_from_slice(&y[j * n..(j + 1) * n]);
        chol.solve_upper_in_place(col);
        // x^T M x = mu y^T y in exact arithmetic; normalised with the computed product.
        m.mul_vec(col, &mut mx);
        let xmx: f64 = col.iter().zip(&mx).map(|(a, b)| a * b).sum();
        if !(xmx.is_finite() && xmx > 0.0) {
            return Err(no_convergence(count));
        }
        let scale = 1.0 / xmx.sqrt();
        col.iter_mut().for_each(|v| *v *= scale);
    }
    Ok(GeneralizedEigen { values, vectors })
}

/// X <- L^-1 X for X row-major n x n and L lower triangular with half-bandwidth w - 1 (band
/// columns in `lband`, reciprocal diagonal in `rdiag`); row j of the result is nonzero only in
/// columns below `support(j)`.
fn forward_rows(
    x: &mut [f64],
    n: usize,
    lband: &[f64],
    w: usize,
    rdiag: &[f64],
    support: impl Fn(usize) -> usize,
) {
    for j in 0..n {
        let hi = support(j);
        let (top, bottom) = x.split_at_mut((j + 1) * n);
        let rj = &mut top[j * n..j * n + hi];
        let s = rdiag[j];
        rj.iter_mut().for_each(|v| *v *= s);
        let rj: &[f64] = rj;
        for r in 1..w.min(n - j) {
            let l = lband[j * w + r];
            if l == 0.0 {
                continue;
            }
            axpy_neg(&mut bottom[(r - 1) * n..(r - 1) * n + hi], l, rj);
        }
    }
}

/// The upper triangle (columns >= row) of L^-1 X for X row-major n x n, of which only the
/// upper triangle is read; L as in [`forward_rows`]. Column c of the substitution involves
/// rows 0..=c only, so row j is finished on columns j.. and passes columns r.. to row r.
fn forward_rows_upper(x: &mut [f64], n: usize, lband: &[f64], w: usize, rdiag: &[f64]) {
    for j in 0..n {
        let (top, bottom) = x.split_at_mut((j + 1) * n);
        let rj = &mut top[j * n + j..(j + 1) * n];
        let s = rdiag[j];
        rj.iter_mut().for_each(|v| *v *= s);
        let rj: &[f64] = rj;
        for r in 1..w.min(n - j) {
            let l = lband[j * w + r];
            if l == 0.0 {
                continue;
            }
            // Row j + r, columns j + r..n.
            axpy_neg(&mut bottom[(r - 1) * n + j + r..r * n], l, &rj[r..]);
        }
    }
}

/// The `count` largest eigenvalues (descending) and their orthonormal eigenvectors (column-major
/// n x count) of the symmetric matrix whose lower triangle is in `a` (column-major n x n,
/// overwritten by the reflectors).
fn largest_symmetric_eigenvectors(
    a: &mut [f64],
    n: usize,
    count: usize,
) -> Result<(Vec<f64>, Vec<f64>), CoreError> {
    let mut d = vec![0.0; n];
    let mut e = vec![0.0; n.saturating_sub(1)];
    let mut tau = vec![0.0; n.saturating_sub(1)];
    tridiagonalize(a, n, &mut d, &mut e, &mut tau);
    let mu = largest_tridiagonal_eigenvalues(&d, &e, count);
    if mu.iter().any(|v| !v.is_finite()) {
        return Err(no_convergence(count));
    }
    let mut zv = tridiagonal_eigenvectors(&d, &e, &mu)?;
    apply_reflectors(a, n, &tau, &mut zv, count);
    if zv.iter().any(|v| !v.is_finite()) {
        return Err(no_convergence(count));
    }
    Ok((mu, zv))
}

/// z <- Q z for the `count` columns of z (column-major n x count), Q = H_0 H_1 ... H_{n-2} the
/// reflectors of [`tridiagonalize`] stored in `a` (applied last to first).
fn apply_reflectors(a: &[f64], n: usize, tau: &[f64], zv: &mut [f64], count: usize) {
    for jj in (0..n.saturating_sub(1)).rev() {
        let t = tau[jj];
        if t == 0.0 {
            continue;
        }
        let v = &a[jj * n + jj + 1..(jj + 1) * n];
        for c in 0..count {
            let zc = &mut zv[c * n + jj + 1..(c + 1) * n];
            let f = t * dot(v, zc);
            axpy_neg(zc, f, v);
        }
    }
}

/// Every eigenvalue (descending) of the symmetric n x n matrix whose lower triangle is in `a`
/// (column-major, overwritten by the reflectors) and orthonormal eigenvectors of the `nvec`
/// largest (column-major n x nvec): the projected eigenproblem of the shift-invert Lanczos
/// (n a few tens).
///
/// Householder tridiagonalisation as in [`lowest_dense_subset`], then the implicit QL
/// algorithm with the rotations accumulated (EISPACK `tql2`) on the tridiagonal scaled to unit
/// largest entry (so that sqrt(f^2 + g^2) neither overflows nor underflows), and the reflectors
/// applied to the `nvec` vectors wanted. The QL recurrence is a latency-bound chain (a square
/// root and a division per rotation) alongside which the vectorised update of the rotation's
/// two columns runs nearly for free. `None` if QL does not converge (60 sweeps for one
/// eigenvalue) or something is not finite; the caller then falls back to a full
/// decomposition.
pub(crate) fn symmetric_eigen_largest(
    a: &mut [f64],
    n: usize,
    nvec: usize,
) -> Option<(Vec<f64>, Vec<f64>)> {
    let mut d = vec![0.0; n];
    let mut e = vec![0.0; n.saturating_sub(1)];
    let mut tau = vec![0.0; n.saturating_sub(1)];
    tridiagonalize(a, n, &mut d, &mut e, &mut tau);
    let mut z = vec![0.0; n * n];
    for i in 0..n {
        z[i * n + i] = 1.0;
    }
    tridiagonal_ql(&mut d, &e, Some(&mut z))?;
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&x, &y| d[y].total_cmp(&d[x]));
    let values: Vec<f64> = order.iter().map(|&i| d[i]).collect();
    if values.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut zv = vec![0.0; n * nvec];
    for (c, &src) in order[..nvec].iter().enumerate() {
        zv[c * n..(c + 1) * n].copy_from_slice(&z[src * n..(src + 1) * n]);
    }
    apply_reflectors(a, n, &tau, &mut zv, nvec);
    if zv.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some((values, zv))
}

/// Stage timings of [`symmetric_eigen_largest`] on the symmetric `h` (j x j), printed.
#[cfg(test)]
pub(crate) fn stage_timing(h: &Mat<f64>, j: usize) {
    let mut a = vec![0.0; j * j];
    let (mut d, mut e, mut tau) = (vec![0.0; j], vec![0.0; j - 1], vec![0.0; j - 1]);
    let tri = crate::eigen::tire_tests::best_us(0.1, || {
        for c in 0..j {
            for r in c..j {
                a[c * j + r] = h[(r, c)];
            }
        }
        tridiagonalize(&mut a, j, &mut d, &mut e, &mut tau);
    });
    let values = crate::eigen::tire_tests::best_us(0.1, || {
        let mut dd = d.clone();
        tridiagonal_ql(&mut dd, &e, None).unwrap();
        dd
    });
    let mut z = vec![0.0; j * j];
    let vectors = crate::eigen::tire_tests::best_us(0.1, || {
        let mut dd = d.clone();
        z.fill(0.0);
        for i in 0..j {
            z[i * j + i] = 1.0;
        }
        tridiagonal_ql(&mut dd, &e, Some(&mut z)).unwrap();
        dd
    });
    eprintln!("  j {j}: tridiagonalise {tri:.1} us, QL values {values:.1} us, QL with vectors {vectors:.1} us");
}

/// All eigenvalues (unordered, in `d`) of the symmetric tridiagonal (d, e) by the implicit QL
/// algorithm with Wilkinson shifts (EISPACK `tql1`/`tql2`), and, with `z` (column-major
/// n x n, the identity or an orthogonal Q), the eigenvectors Q Z as its columns. `None` after
/// 60 sweeps on one eigenvalue or on a non-finite entry.
fn tridiagonal_ql(d: &mut [f64], e_in: &[f64], mut z: Option<&mut [f64]>) -> Option<()> {
    let n = d.len();
    if n <= 1 {
        return Some(());
    }
    let scale = d.iter().chain(e_in).fold(0.0_f64, |s, v| s.max(v.abs()));
    if !scale.is_finite() {
        return None;
    }
    if scale == 0.0 {
        return Some(());
    }
    let inv = 1.0 / scale;
    d.iter_mut().for_each(|v| *v *= inv);
    // e[i] couples i and i + 1; e[n - 1] = 0.
    let mut e = vec![0.0; n];
    for (dst, &src) in e.iter_mut().zip(e_in) {
        *dst = src * inv;
    }
    for l in 0..n {
        let mut sweeps = 0;
        loop {
            // The first negligible off-diagonal at or after l: relative to the neighbours,
            // with an absolute floor far below round-off of ||T|| = 1 (so that a zero
            // diagonal block terminates too).
            let mut m = l;
            while m < n - 1 {
                let em = e[m].abs();
                if em <= f64::EPSILON * (d[m].abs() + d[m + 1].abs()) || em <= 1e-3 * f64::EPSILON {
                    break;
                }
                m += 1;
            }
            if m == l {
                break;
            }
            sweeps += 1;
            if sweeps > 60 {
                return None;
            }
            let mut g = (d[l + 1] - d[l]) / (2.0 * e[l]);
            let mut r = (g * g + 1.0).sqrt();
            g = d[m] - d[l] + e[l] / (g + r.copysign(g));
            let (mut s, mut c, mut p) = (1.0_f64, 1.0_f64, 0.0_f64);
            let mut deflated = false;
            for i in (l..m).rev() {
                let f = s * e[i];
                let b = c * e[i];
                r = (f * f + g * g).sqrt();
                e[i + 1] = r;
                if r == 0.0 {
                    // Underflow: the block splits at i + 1.
                    d[i + 1] -= p;
                    e[m] = 0.0;
                    deflated = true;
                    break;
                }
                let ir = 1.0 / r;
                s = f * ir;
                c = g * ir;
                g = d[i + 1] - p;
                r = (d[i] - g) * s + 2.0 * c * b;
                p = s * r;
                d[i + 1] = g + p;
                g = c * r - b;
                if let Some(z) = z.as_deref_mut() {
                    let (zi, zi1) = z[i * n..(i + 2) * n].split_at_mut(n);
                    for (a, b) in zi.iter_mut().zip(zi1.iter_mut()) {
                        let f = *b;
                        *b = s * *a + c * f;
                        *a = c * *a - s * f;
                    }
                }
            }
            if deflated {
                continue;
            }
            d[l] -= p;
            e[l] = g;
            e[m] = 0.0;
        }
    }
    d.iter_mut().for_each(|v| *v *= scale);
    Some(())
}

/// Householder reduction of the symmetric matrix in the lower triangle of `a` (column-major
/// n x n) to tridiagonal T = Q^T A Q: diagonal `d`, subdiagonal `e`. Reflector j is
/// H_j = I - tau_j v v^T acting on rows j+1.., with v (v_0 = 1) stored in a[j+1.., j].
///
/// Each step makes one pass over the trailing block: the rank-2 update of step j is fused
/// with the symmetric matrix-vector product of step j + 1 (whose reflector needs only the
/// first updated column).
fn tridiagonalize(a: &mut [f64], n: usize, d: &mut [f64], e: &mut [f64], tau: &mut [f64]) {
    if n == 0 {
        return;
    }
    d[0] = a[0];
    if n == 1 {
        return;
    }
    let mut p = vec![0.0; n];
    let mut w = vec![0.0; n];
    // Reflector 0 and p = B v for the block of rows/columns 1...
    {
        let (head, tail) = a.split_at_mut(n);
        let (beta, t) = make_reflector(&mut head[1..n]);
        e[0] = beta;
        tau[0] = t;
        let v = &head[1..n];
        let mm = n - 1;
        for c in 0..mm {
            let colb = &tail[c * n + 1 + c..(c + 1) * n];
            let vc = v[c];
            let acc = axpy_dot(&mut p[c + 1..mm], vc, &colb[1..], &v[c + 1..]);
            p[c] += colb[0] * vc + acc;
        }
    }
    for j in 0..n - 1 {
        let mm = n - j - 1;
        let (head, tail) = a.split_at_mut((j + 1) * n);
        let v = &head[j * n + j + 1..(j + 1) * n];
        let t = tau[j];
        // w = t p - (t/2)(t p^T v) v.
        let (pp, ww) = (&mut p[..mm], &mut w[..mm]);
        let pv = dot(pp, v);
        let kk = 0.5 * t * t * pv;
        for ((wi, &pi), &vi) in ww.iter_mut().zip(pp.iter()).zip(v) {
            *wi = t * pi - kk * vi;
        }
        // First column of the trailing block, then the next reflector from it.
        let (t0, trest) = tail.split_at_mut(n);
        let col0 = &mut t0[j + 1..n];
        let (w0, v0) = (ww[0], v[0]);
        for ((bi, &vi), &wi) in col0.iter_mut().zip(v).zip(ww.iter()) {
            *bi -= vi * w0 + wi * v0;
        }
        d[j + 1] = col0[0];
        if mm == 1 {
            break;
        }
        let (beta, tn) = make_reflector(&mut col0[1..]);
        e[j + 1] = beta;
        tau[j + 1] = tn;
        let vn = &col0[1..];
        let pn = &mut pp[..mm - 1];
        pn.fill(0.0);
        // Remaining columns: rank-2 update of step j, then symv of step j + 1.
        for c in 1..mm {
            let col = j + 1 + c;
            let colb = &mut trest[(c - 1) * n + col..c * n];
            let (wc, vc) = (ww[c], v[c]);
            for ((bi, &vi), &wi) in colb.iter_mut().zip(&v[c..]).zip(&ww[c..]) {
                *bi -= vi * wc + wi * vc;
            }
            let cn = c - 1;
            let vnc = vn[cn];
            let acc = axpy_dot(&mut pn[cn + 1..], vnc, &colb[1..], &vn[cn + 1..]);
            pn[cn] += colb[0] * vnc + acc;
        }
    }
}

/// Householder reflector of x in place: (I - tau v v^T) x = beta e_1 with v (v_0 = 1) written
/// over x; returns (beta, tau), tau = 0 when x is already a multiple of e_1.
fn make_reflector(x: &mut [f64]) -> (f64, f64) {
    let alpha = x[0];
    let sigma2 = dot(&x[1..], &x[1..]);
    if sigma2 == 0.0 {
        x[0] = 1.0;
        return (alpha, 0.0);
    }
    let norm = (alpha * alpha + sigma2).sqrt();
    let beta = if alpha >= 0.0 { -norm } else { norm };
    let t = (beta - alpha) / beta;
    let inv = 1.0 / (alpha - beta);
    x[0] = 1.0;
    x[1..].iter_mut().for_each(|v| *v *= inv);
    (beta, t)
}

/// Gershgorin interval of the tridiagonal (d, e), widened by round-off, and the pivot floor of
/// the Sturm recurrence (LAPACK `dstebz`'s PIVMIN).
fn gershgorin(d: &[f64], e: &[f64], e2: &[f64]) -> (f64, f64, f64) {
    let n = d.len();
    let pivmin = f64::MIN_POSITIVE * e2.iter().copied().fold(1.0, f64::max);
    let (mut glo, mut ghi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..n {
        let r = if i > 0 { e[i - 1].abs() } else { 0.0 } + if i + 1 < n { e[i].abs() } else { 0.0 };
        glo = glo.min(d[i] - r);
        ghi = ghi.max(d[i] + r);
    }
    let bnorm = glo.abs().max(ghi.abs());
    let widen = 2.0 * f64::EPSILON * bnorm * n as f64 + 2.0 * pivmin;
    (glo - widen, ghi + widen, pivmin)
}

/// The `count` largest eigenvalues of the symmetric tridiagonal (d, e), descending: bisection
/// with Sturm counts until an eigenvalue is isolated in its bracket, then safeguarded Newton
/// steps on det(T - x I).
///
/// All brackets are refined together (one probe per distinct unfinished bracket per round,
/// every probe narrowing every bracket it lies in), the independent recurrences vectorised
/// across the probes. The recurrence q_i = d_i - x - e_{i-1}^2 / q_{i-1} of the pivots of
/// T - x I gives the Sturm count (the number of q_i <= 0 is the number of eigenvalues below
/// x) and, with q_i' = -1 + e_{i-1}^2 q_{i-1}' / q_{i-1}^2, the log-derivative
/// S = sum q_i' / q_i = det' / det, so a Newton step x - 1 / S costs one more multiply-add
/// per step and no extra division. A bracket [lo, hi) holding exactly one eigenvalue (the
/// counts at its ends differ by one) is refined by Newton while the step lands inside it and
/// at least halves; otherwise (several eigenvalues, a rigid-body multiple among them; a step
/// outside; a stall) by bisection. Each Newton point xn (from x) is probed together with the
/// point one step (at least 2 ulp) beyond: once Newton converges quadratically the root lies
/// between the two, so the bracket closes from both sides and the result is, as before, the
/// midpoint of a bracket of 4 ulp certified by Sturm counts (a stall at round-off merely
/// hands a bracket of a few steps' width back to bisection). Isolated eigenvalues take a
/// handful of Newton rounds instead of the ~40 bisection rounds from isolation to 4 ulp.
fn largest_tridiagonal_eigenvalues(d: &[f64], e: &[f64], count: usize) -> Vec<f64> {
    let n = d.len();
    let e2: Vec<f64> = e.iter().map(|v| v * v).collect();
    let (glo, ghi, pivmin) = gershgorin(d, e, &e2);
    // Bracket t holds ascending index n - 1 - t: clo = count(lo) <= idx < count(hi) = chi,
    // where count(x) = number of eigenvalues below x.
    let mut lo = vec![glo; count];
    let mut hi = vec![ghi; count];
    let mut clo = vec![0usize; count];
    let mut chi = vec![n; count];
    // Newton's next point (NaN: none), the direction and length of the step to it.
    let mut next = vec![f64::NAN; count];
    let mut dir = vec![0.0_f64; count];
    let mut step = vec![f64::INFINITY; count];
    let mut value = vec![f64::NAN; count];
    // Probes (at most two per bracket) and the bracket each serves (None: an overshoot probe).
    let mut x = Vec::with_capacity(2 * count);
    let mut owner: Vec<Option<usize>> = Vec::with_capacity(2 * count);
    let (mut r, mut dq, mut sum) = (
        vec![0.0; 2 * count],
        vec![0.0; 2 * count],
        vec![0.0; 2 * count],
    );
    let mut cnt = vec![0usize; 2 * count];
    let width_done =
        |lo: f64, hi: f64| hi - lo <= 4.0 * f64::EPSILON * lo.abs().max(hi.abs()) + pivmin;
    for _ in 0..MAX_BISECTION_ROUNDS {
        x.clear();
        owner.clear();
        for t in 0..count {
            if !value[t].is_nan() {
                continue;
            }
            if width_done(lo[t], hi[t]) {
                value[t] = 0.5 * (lo[t] + hi[t]);
                continue;
            }
            // Equal brackets (before they separate) share one probe.
            let distinct = t == 0 || lo[t] != lo[t - 1] || hi[t] != hi[t - 1];
            if !distinct {
                continue;
            }
            let nt = next[t];
            let inside = |y: f64| y > lo[t] && y < hi[t];
            // One step beyond the Newton point, at least 2 ulp (the bracket then passes the
            // 4-ulp test when Newton has converged onto one of its ends).
            let over = nt + dir[t] * step[t].max(2.0 * f64::EPSILON * nt.abs());
            if inside(nt) {
                x.push(nt);
                owner.push(Some(t));
                if inside(over) {
                    x.push(over);
                    owner.push(None);
                }
            } else if inside(over) {
                x.push(over);
                owner.push(Some(t));
            } else {
                x.push(0.5 * (lo[t] + hi[t]));
                owner.push(Some(t));
            }
        }
        if x.is_empty() {
            break;
        }
        let probes = x.len();
        let (r, dq, sum, cnt) = (
            &mut r[..probes],
            &mut dq[..probes],
            &mut sum[..probes],
            &mut cnt[..probes],
        );
        // i = 0: q = d_0 - x, q' = -1.
        for ((((rt, dt), st), ct), &xt) in r
            .iter_mut()
            .zip(dq.iter_mut())
            .zip(sum.iter_mut())
            .zip(cnt.iter_mut())
            .zip(&x)
        {
            let v = d[0] - xt;
            let v = if v.abs() < pivmin { -pivmin } else { v };
            *ct = (v <= 0.0) as usize;
            *rt = 1.0 / v;
            *dt = -1.0;
            *st = -*rt;
        }
        // Branch-free so that the independent recurrences (and their divisions) vectorise.
        for i in 1..n {
            let (di, ei2) = (d[i], e2[i - 1]);
            for ((((rt, dt), st), ct), &xt) in r
                .iter_mut()
                .zip(dq.iter_mut())
                .zip(sum.iter_mut())
                .zip(cnt.iter_mut())
                .zip(&x)
            {
                let t = ei2 * *rt;
                let v = di - xt - t;
                let v = if v.abs() < pivmin { -pivmin } else { v };
                *ct += (v <= 0.0) as usize;
                let dv = t * (*dt * *rt) - 1.0;
                let rv = 1.0 / v;
                *st += dv * rv;
                *dt = dv;
                *rt = rv;
            }
        }
        // Every probe narrows every bracket it lies in.
        for (&xs, &cs) in x.iter().zip(cnt.iter()) {
            for t in 0..count {
                let idx = n - 1 - t;
                if cs <= idx {
                    if xs > lo[t] {
                        lo[t] = xs;
                        clo[t] = cs;
                    }
                } else if xs < hi[t] {
                    hi[t] = xs;
                    chi[t] = cs;
                }
            }
        }
        // Newton from each probe for the bracket it served, if that holds one eigenvalue.
        for (p, &t) in owner.iter().enumerate() {
            let Some(t) = t else {
                continue;
            };
            let idx = n - 1 - t;
            next[t] = f64::NAN;
            if !(clo[t] == idx && chi[t] == idx + 1) {
                step[t] = f64::INFINITY;
                continue;
            }
            let xs = x[p];
            let xn = xs - 1.0 / sum[p];
            let dx = (xn - xs).abs();
            let usable = xn >= lo[t] && xn <= hi[t] && dx <= 0.5 * step[t];
            if !usable {
                // Outside the bracket, not finite, or not converging: bisect next.
                step[t] = f64::INFINITY;
                continue;
            }
            next[t] = xn;
            // Towards the root: the way Newton went, or into the bracket from the probe (an
            // end of it) when the step vanished.
            dir[t] = if xn != xs {
                (xn - xs).signum()
            } else if xs >= hi[t] {
                -1.0
            } else {
                1.0
            };
            step[t] = dx;
        }
    }
    (0..count)
        .map(|t| {
            if value[t].is_nan() {
                0.5 * (lo[t] + hi[t])
            } else {
                value[t]
            }
        })
        .collect()
}

/// The previous [`largest_tridiagonal_eigenvalues`], bisection alone to 4 ulp (the reference of
/// the tests): the `count` largest eigenvalues of the symmetric tridiagonal (d, e), descending, by
/// bisection with Sturm counts; all brackets are bisected together so that the divisions of
/// the independent Sturm recurrences overlap.
#[cfg(test)]
fn largest_tridiagonal_eigenvalues_bisection(d: &[f64], e: &[f64], count: usize) -> Vec<f64> {
    let n = d.len();
    let e2: Vec<f64> = e.iter().map(|v| v * v).collect();
    let (glo, ghi, pivmin) = gershgorin(d, e, &e2);
    // Bracket t holds ascending index n - 1 - t: count(lo) <= idx < count(hi), where
    // count(x) = number of eigenvalues below x.
    let mut lo = vec![glo; count];
    let mut hi = vec![ghi; count];
    let mut x = Vec::with_capacity(count);
    let mut q = vec![0.0; count];
    let mut cnt = vec![0usize; count];
    let done = |lo: f64, hi: f64| hi - lo <= 4.0 * f64::EPSILON * lo.abs().max(hi.abs()) + pivmin;
    for _ in 0..MAX_BISECTION_ROUNDS {
        // One probe per distinct unfinished bracket: the brackets start equal and separate
        // only gradually, so probing each would repeat the same Sturm count many times.
        x.clear();
        for t in 0..count {
            let distinct = t == 0 || lo[t] != lo[t - 1] || hi[t] != hi[t - 1];
            if distinct && !done(lo[t], hi[t]) {
                x.push(0.5 * (lo[t] + hi[t]));
            }
        }
        if x.is_empty() {
            break;
        }
        let probes = x.len();
        let (q, cnt) = (&mut q[..probes], &mut cnt[..probes]);
        q.fill(1.0);
        cnt.fill(0);
        // Sturm counts of all probes, branch-free so that the independent recurrences (and
        // their divisions) vectorise across the probes.
        for i in 0..n {
            let di = d[i];
            let ei2 = if i > 0 { e2[i - 1] } else { 0.0 };
            for ((qt, ct), &xt) in q.iter_mut().zip(cnt.iter_mut()).zip(&x) {
                let v = di - xt - ei2 / *qt;
                let v = if v.abs() < pivmin { -pivmin } else { v };
                *ct += (v <= 0.0) as usize;
                *qt = v;
            }
        }
        // Every probe narrows every bracket it lies in.
        for (&xs, &cs) in x.iter().zip(cnt.iter()) {
            for t in 0..count {
                let idx = n - 1 - t;
                if cs <= idx {
                    if xs > lo[t] {
                        lo[t] = xs;
                    }
                } else if xs < hi[t] {
                    hi[t] = xs;
                }
            }
        }
    }
    lo.iter().zip(&hi).map(|(&l, &h)| 0.5 * (l + h)).collect()
}

/// Orthonormal eigenvectors of the tridiagonal (d, e) for the eigenvalues `mu` (descending),
/// column-major n x mu.len(), by inverse iteration with Gram-Schmidt within clusters.
fn tridiagonal_eigenvectors(d: &[f64], e: &[f64], mu: &[f64]) -> Result<Vec<f64>, CoreError> {
    let n = d.len();
    let count = mu.len();
    let mut out = vec![0.0; n * count];
    if n == 1 {
        out[0] = 1.0;
        return Ok(out);
    }
    let mut tnorm = 0.0_f64;
    for i in 0..n {
        let r = d[i].abs()
            + if i > 0 { e[i - 1].abs() } else { 0.0 }
            + if i + 1 < n { e[i].abs() } else { 0.0 };
        tnorm = tnorm.max(r);
    }
    if tnorm == 0.0 {
        for c in 0..count {
            out[c * n + c] = 1.0;
        }
        return Ok(out);
    }
    let ortol = CLUSTER_TOLERANCE * tnorm;
    let piv_tol = f64::EPSILON * tnorm;
    // Shifts (equal eigenvalues perturbed apart, as dstein, so that the solves differ) and the
    // clusters for Gram-Schmidt.
    let mut shifts = vec![0.0; count];
    let mut cluster = vec![0usize; count];
    let mut cluster_start = 0;
    let mut prev_shift = f64::NAN;
    for j in 0..count {
        let mut shift = mu[j];
        if j > 0 {
            if (mu[j - 1] - mu[j]).abs() > ortol {
                cluster_start = j;
            }
            let pertol = 10.0 * (f64::EPSILON * shift).abs();
            if prev_shift - shift < pertol {
                shift = prev_shift - pertol;
            }
        }
        prev_shift = shift;
        shifts[j] = shift;
        cluster[j] = cluster_start;
    }
    // A vector that starts its cluster needs no Gram-Schmidt: runs of them (up to LANES) are
    // computed together, their independent recurrences interleaved; the other members of a
    // cluster one at a time, orthogonalised against the members before them.
    let mut w = Lanes::new(n);
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut j = 0;
    while j < count {
        let (done, rest) = out.split_at_mut(j * n);
        let m = if cluster[j] < j {
            1
        } else {
            let mut m = 1;
            while m < LANES && j + m < count && cluster[j + m] == j + m {
                m += 1;
            }
            m
        };
        let shifts_j = &shifts[j..j + m];
        let gs = cluster[j]..j;
        inverse_iteration(
            d, e, shifts_j, piv_tol, &mut seed, &mut w, done, gs, rest, count,
        )?;
        j += m;
    }
    Ok(out)
}

/// Independent inverse iterations computed together (interleaving hides the latency of their
/// recurrences).
const LANES: usize = 4;

/// Workspace of [`inverse_iteration`]: the LU factors of T - shift I (partial pivoting) and the
/// iterates, one lane per shift.
struct Lanes {
    u1: Vec<[f64; LANES]>,
    u2: Vec<[f64; LANES]>,
    u3: Vec<[f64; LANES]>,
    mult: Vec<[f64; LANES]>,
    swap: Vec<[bool; LANES]>,
    b: Vec<[f64; LANES]>,
    z: Vec<[f64; LANES]>,
    col: Vec<f64>,
}

impl Lanes {
    fn new(n: usize) -> Self {
        let f = || vec![[0.0; LANES]; n];
        Self {
            u1: f(),
            u2: f(),
            u3: f(),
            mult: f(),
            swap: vec![[false; LANES]; n],
            b: f(),
            z: f(),
            col: vec![0.0; n],
        }
    }
}

/// Eigenvectors of the tridiagonal (d, e) (n >= 2) for the shifts (at most [`LANES`]) by
/// inverse iteration from random starts ([`INVERSE_ITERATIONS`] steps), written to the first
/// `shifts.len()` columns of `out` (column-major, n rows). With one shift, each step is
/// orthogonalised (twice) against the columns `gs` of `done`, the earlier members of its
/// cluster. Every lane does the operations of the one-vector algorithm, in the same order.
/// `count` (all vectors wanted) is for the error.
#[allow(clippy::too_many_arguments, clippy::needless_range_loop)]
fn inverse_iteration(
    d: &[f64],
    e: &[f64],
    shifts: &[f64],
    piv_tol: f64,
    seed: &mut u64,
    w: &mut Lanes,
    done: &[f64],
    gs: std::ops::Range<usize>,
    out: &mut [f64],
    count: usize,
) -> Result<(), CoreError> {
    let n = d.len();
    let m = shifts.len();
    debug_assert!((1..=LANES).contains(&m) && (m == 1 || gs.is_empty()));
    // Unused lanes repeat the last shift (computed and discarded).
    let sh: [f64; LANES] = std::array::from_fn(|l| shifts[l.min(m - 1)]);
    let fail = || no_convergence(count);
    // Factor T - shift I.
    let mut p: [f64; LANES] = std::array::from_fn(|l| d[0] - sh[l]);
    let mut sup = [e[0]; LANES];
    for i in 0..n - 1 {
        let sub = e[i];
        let ne = if i + 2 < n { e[i + 1] } else { 0.0 };
        for l in 0..LANES {
            let nd = d[i + 1] - sh[l];
            if p[l].abs() >= sub.abs() {
                let ml = if p[l] == 0.0 { 0.0 } else { sub / p[l] };
                w.u1[i][l] = p[l];
                w.u2[i][l] = sup[l];
                w.u3[i][l] = 0.0;
                w.mult[i][l] = ml;
                w.swap[i][l] = false;
                p[l] = nd - ml * sup[l];
                sup[l] = ne;
            } else {
                let ml = p[l] / sub;
                w.u1[i][l] = sub;
                w.u2[i][l] = nd;
                w.u3[i][l] = ne;
                w.mult[i][l] = ml;
                w.swap[i][l] = true;
                p[l] = sup[l] - ml * nd;
                sup[l] = -ml * ne;
            }
        }
    }
    w.u1[n - 1] = p;
    // Reciprocal pivots: the solves below multiply instead of divide.
    for u in w.u1.iter_mut().flatten() {
        if u.abs() < piv_tol {
            *u = if *u < 0.0 { -piv_tol } else { piv_tol };
        }
        *u = 1.0 / *u;
    }
    // Random starts, one vector after the other (the sequence of the one-vector algorithm).
    for l in 0..m {
        for bi in w.b.iter_mut() {
            *seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            bi[l] = ((*seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
        }
    }
    for bi in w.b.iter_mut() {
        for l in m..LANES {
            bi[l] = bi[0];
        }
    }
    for _ in 0..INVERSE_ITERATIONS {
        // Normalise the right-hand side (keeps the solve far from overflow).
        let mut scale = [0.0_f64; LANES];
        for bi in &w.b {
            for l in 0..LANES {
                scale[l] = scale[l].max(bi[l].abs());
            }
        }
        if !scale[..m].iter().all(|s| s.is_finite() && *s > 0.0) {
            return Err(fail());
        }
        let inv: [f64; LANES] = std::array::from_fn(|l| 1.0 / scale[l]);
        for bi in w.b.iter_mut() {
            for l in 0..LANES {
                bi[l] *= inv[l];
            }
        }
        // Forward: L^-1 P b.
        for i in 0..n - 1 {
            let (mut lo, mut hi) = (w.b[i], w.b[i + 1]);
            for l in 0..LANES {
                if w.swap[i][l] {
                    std::mem::swap(&mut lo[l], &mut hi[l]);
                }
                hi[l] -= w.mult[i][l] * lo[l];
            }
            w.b[i] = lo;
            w.b[i + 1] = hi;
        }
        // Backward: U z = b.
        let z = &mut w.z;
        for l in 0..LANES {
            z[n - 1][l] = w.b[n - 1][l] * w.u1[n - 1][l];
            z[n - 2][l] = (w.b[n - 2][l] - w.u2[n - 2][l] * z[n - 1][l]) * w.u1[n - 2][l];
        }
        for i in (0..n.saturating_sub(2)).rev() {
            for l in 0..LANES {
                z[i][l] =
                    (w.b[i][l] - w.u2[i][l] * z[i + 1][l] - w.u3[i][l] * z[i + 2][l]) * w.u1[i][l];
            }
        }
        // Gram-Schmidt (twice) against the cluster (one lane only).
        if !gs.is_empty() {
            for (c, zi) in w.col.iter_mut().zip(z.iter()) {
                *c = zi[0];
            }
            for _ in 0..2 {
                for c in gs.clone() {
                    let zc = &done[c * n..(c + 1) * n];
                    let s: f64 = zc.iter().zip(w.col.iter()).map(|(a, b)| a * b).sum();
                    for (zi, &ci) in w.col.iter_mut().zip(zc) {
                        *zi -= s * ci;
                    }
                }
            }
            for (zi, &c) in z.iter_mut().zip(&w.col) {
                zi[0] = c;
            }
        }
        // Normalise.
        let mut nrm = [0.0_f64; LANES];
        for zi in z.iter() {
            for l in 0..LANES {
                nrm[l] += zi[l] * zi[l];
            }
        }
        let nrm = nrm.map(f64::sqrt);
        if !nrm[..m].iter().all(|s| s.is_finite() && *s > 0.0) {
            return Err(fail());
        }
        let inv: [f64; LANES] = std::array::from_fn(|l| 1.0 / nrm[l]);
        for (zi, bi) in z.iter_mut().zip(w.b.iter_mut()) {
            for l in 0..LANES {
                zi[l] *= inv[l];
            }
            *bi = *zi;
        }
    }
    for l in 0..m {
        for (o, zi) in out[l * n..(l + 1) * n].iter_mut().zip(w.z.iter()) {
            *o = zi[l];
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eigen::banded::tests::{spd_block, Lcg};
    use crate::eigen::dense::lowest_dense_shift_invert;
    use crate::shell::{BoundaryCondition, Family, Harmonic, Meridian, Segment, SegmentMesh};
    use crate::shell::{ShellModel, Wall};
    use faer::MatRef;

    /// Dense random SPD B^T B + n I (scaled) as a full-band SymBand.
    fn dense_spd(n: usize, scale: f64, rng: &mut Lcg) -> Mat<f64> {
        let b = Mat::from_fn(n, n, |_, _| rng.next());
        let mut a = b.transpose() * &b;
        for i in 0..n {
            a[(i, i)] += n as f64;
        }
        Mat::from_fn(n, n, |i, j| scale * 0.5 * (a[(i, j)] + a[(j, i)]))
    }

    fn band(a: &Mat<f64>) -> SymBand {
        SymBand::from_dense(a.as_ref(), a.nrows() - 1, "test matrix").unwrap()
    }

    /// FE-like banded pencil of exact order n >= 12: random SPD 12 x 12 blocks every 6 dof.
    fn fe_like(n: usize, seed: u64) -> (SymBand, SymBand) {
        let mut rng = Lcg(seed);
        let mut k = SymBand::zeros(n, 11);
        let mut m = SymBand::zeros(n, 11);
        let mut starts: Vec<usize> = (0..=n - 12).step_by(6).collect();
        if *starts.last().unwrap() != n - 12 {
            starts.push(n - 12);
        }
        for s in starts {
            let dofs: Vec<usize> = (s..s + 12).collect();
            k.add_element(&dofs, &spd_block(12, 1.0, &mut rng)).unwrap();
            m.add_element(&dofs, &spd_block(12, 0.01, &mut rng))
                .unwrap();
        }
        (k, m)
    }

    /// Worst relative eigenvalue difference to the full dense routine, M-orthonormality and
    /// relative residual of the subset result.
    fn check(kb: &SymBand, mb: &SymBand, count: usize) -> (f64, f64, f64) {
        let full = lowest_dense_shift_invert(kb, mb, count, None).unwrap();
        let sub = lowest_dense_subset(kb, mb, count, None).unwrap();
        assert_eq!(sub.values.len(), count);
        assert_eq!(sub.vectors.ncols(), count);
        let (k, m) = (kb.to_dense(), mb.to_dense());
        let mut dv = 0.0_f64;
        for j in 0..count {
            dv = dv.max((sub.values[j] - full.values[j]).abs() / full.values[j].abs());
        }
        for w in sub.values.windows(2) {
            assert!(w[0] <= w[1]);
        }
        let x = &sub.vectors;
        let xtmx = x.transpose() * &m * x;
        let mut orth = 0.0_f64;
        for i in 0..count {
            for j in 0..count {
                let t = if i == j { 1.0 } else { 0.0 };
                orth = orth.max((xtmx[(i, j)] - t).abs());
            }
        }
        let knorm = k.norm_l2();
        let mut res = 0.0_f64;
        for j in 0..count {
            let r = &k * x.col(j) - (&m * x.col(j)) * faer::Scale(sub.values[j]);
            res = res.max(r.norm_l2() / (knorm * x.col(j).norm_l2()));
        }
        (dv, orth, res)
    }

    #[test]
    fn subset_matches_full_dense_on_random_pencils() {
        for (n, seed) in [(20usize, 1u64), (60, 2), (150, 3)] {
            let mut rng = Lcg(seed);
            let k = dense_spd(n, 1.0, &mut rng);
            let m = dense_spd(n, 0.01, &mut rng);
            let (kb, mb) = (band(&k), band(&m));
            for count in [1usize, 10] {
                let (dv, orth, res) = check(&kb, &mb, count);
                eprintln!(
                    "dense random n {n} k {count}: dvalue {dv:.1e} orth {orth:.1e} res {res:.1e}"
                );
                assert!(dv < 1e-10 && orth < 1e-10 && res < 1e-10);
            }
            let (kb, mb) = fe_like(n, seed + 10);
            for count in [1usize, 10] {
                let (dv, orth, res) = check(&kb, &mb, count);
                eprintln!("FE-like n {n} k {count}: dvalue {dv:.1e} orth {orth:.1e} res {res:.1e}");
                assert!(dv < 1e-10 && orth < 1e-10 && res < 1e-10);
            }
        }
    }

    #[test]
    fn subset_double_eigenvalues_give_orthonormal_eigenspaces() {
        // K = diag(K1, K1), M = diag(M1, M1): every eigenvalue is double.
        let h = 30;
        let mut rng = Lcg(7);
        let k1 = dense_spd(h, 1.0, &mut rng);
        let m1 = dense_spd(h, 0.01, &mut rng);
        let n = 2 * h;
        let blk = |a: &Mat<f64>| {
            Mat::from_fn(n, n, |i, j| {
                if (i < h) == (j < h) {
                    a[(i % h, j % h)]
                } else {
                    0.0
                }
            })
        };
        let (k, m) = (blk(&k1), blk(&m1));
        let (kb, mb) = (band(&k), band(&m));
        let (dv, orth, res) = check(&kb, &mb, 10);
        eprintln!("double eigenvalues: dvalue {dv:.1e} orth {orth:.1e} res {res:.1e}");
        assert!(dv < 1e-10 && orth < 1e-10 && res < 1e-10);
        let sub = lowest_dense_subset(&kb, &mb, 10, None).unwrap();
        for p in 0..5 {
            let (a, b) = (sub.values[2 * p], sub.values[2 * p + 1]);
            assert!((a - b).abs() < 1e-10 * a.abs(), "pair {p}: {a} {b}");
        }
        // Odd count splits a pair: still a valid (orthonormal) pair set.
        let (dv, orth, res) = check(&kb, &mb, 3);
        assert!(dv < 1e-10 && orth < 1e-10 && res < 1e-10);
    }

    fn clamped_cylinder(elements: usize, h: f64) -> ShellModel {
        let m = Meridian::new(vec![Segment::line([1.0, 0.0], [1.0, 2.0])]).unwrap();
        let wall = Wall::isotropic(1.0, 0.3, h, 1.0).unwrap();
        ShellModel::new(
            m,
            vec![wall],
            &[SegmentMesh::uniform(elements)],
            vec![
                BoundaryCondition::new(0, &["fixed"]).unwrap(),
                BoundaryCondition::new(elements, &["fixed"]).unwrap(),
            ],
            vec![],
        )
        .unwrap()
    }

    #[test]
    fn subset_matches_full_dense_on_shell_pencils() {
        for (elements, h, n) in [(20usize, 0.01, 2u32), (20, 0.001, 0), (40, 0.002, 5)] {
            let model = clamped_cylinder(elements, h);
            let (kb, mb, _) = model
                .reduced_band_matrices(Harmonic {
                    n,
                    family: Family::Cosine,
                })
                .unwrap();
            let (dv, orth, res) = check(&kb, &mb, 10);
            eprintln!(
                "shell cylinder {elements} el h {h} n {n} ({} dof): dvalue {dv:.1e} orth {orth:.1e} res {res:.1e}",
                kb.n()
            );
            assert!(dv < 1e-10 && orth < 1e-10 && res < 1e-10);
        }
    }

    /// Tridiagonals for the eigenvalue tests: random, Wilkinson W+ (pairs agreeing to many
    /// digits), two copies of one block (every eigenvalue exactly double), a diagonal with a
    /// triple entry and a graded one (eigenvalues over 12 decades), (name, d, e).
    fn tridiagonal_cases() -> Vec<(&'static str, Vec<f64>, Vec<f64>)> {
        let mut rng = Lcg(17);
        let n = 75;
        let random_d: Vec<f64> = (0..n).map(|_| rng.next()).collect();
        let random_e: Vec<f64> = (0..n - 1).map(|_| rng.next()).collect();
        let w = 21;
        let wd: Vec<f64> = (0..w).map(|i| (10.0 - i as f64).abs()).collect();
        let h = 30;
        let bd: Vec<f64> = (0..2 * h)
            .map(|i| 1.0 + ((i % h) as f64 * 0.37).sin())
            .collect();
        let be: Vec<f64> = (0..2 * h - 1)
            .map(|i| {
                if i == h - 1 {
                    0.0
                } else {
                    0.3 + 0.1 * ((i % h) as f64).cos()
                }
            })
            .collect();
        let td: Vec<f64> = (0..40)
            .map(|i| if i < 3 { 5.0 } else { i as f64 * 0.1 })
            .collect();
        let te = vec![0.0; 39];
        let gd: Vec<f64> = (0..40).map(|i| 10f64.powf(-0.3 * i as f64)).collect();
        let ge: Vec<f64> = (0..39)
            .map(|i| 0.1 * 10f64.powf(-0.3 * i as f64 - 0.15))
            .collect();
        vec![
            ("random 75", random_d, random_e),
            ("Wilkinson W21+", wd, vec![1.0; w - 1]),
            ("double blocks", bd, be),
            ("triple diagonal", td, te),
            ("graded", gd, ge),
        ]
    }

    #[test]
    fn newton_bisection_matches_bisection() {
        // Both certify the value by Sturm counts (to a 4-ulp bracket); the recurrences round
        // differently, so the counts may differ within round-off of ||T|| of an eigenvalue:
        // agreement to 1e-14 ||T|| asserted, and the exact multiples come out equal to 4 ulp.
        for (name, d, e) in tridiagonal_cases() {
            let n = d.len();
            let tnorm = (0..n)
                .map(|i| {
                    d[i].abs()
                        + if i > 0 { e[i - 1].abs() } else { 0.0 }
                        + if i + 1 < n { e[i].abs() } else { 0.0 }
                })
                .fold(0.0, f64::max);
            for count in [1usize, 10, n] {
                let a = largest_tridiagonal_eigenvalues(&d, &e, count);
                let b = largest_tridiagonal_eigenvalues_bisection(&d, &e, count);
                let worst = a
                    .iter()
                    .zip(&b)
                    .map(|(x, y)| (x - y).abs() / tnorm)
                    .fold(0.0, f64::max);
                let worst_rel = a
                    .iter()
                    .zip(&b)
                    .map(|(x, y)| (x - y).abs() / y.abs())
                    .fold(0.0, f64::max);
                eprintln!("{name} count {count}: |newton - bisection| / ||T|| {worst:.1e}, relative {worst_rel:.1e}");
                assert!(worst <= 1e-14, "{name} {count}: {a:?} {b:?}");
                for w in a.windows(2) {
                    assert!(w[0] >= w[1], "{name}: not descending");
                }
            }
        }
        // Exact multiples stay equal.
        let (_, d, e) = tridiagonal_cases().swap_remove(2);
        let a = largest_tridiagonal_eigenvalues(&d, &e, 10);
        for p in 0..5 {
            assert!((a[2 * p] - a[2 * p + 1]).abs() <= 4.0 * f64::EPSILON * a[2 * p].abs());
        }
    }

    #[test]
    fn projected_eigenproblem_matches_faer() {
        // symmetric_eigen_largest (the Lanczos' Rayleigh-Ritz) against faer's full
        // decomposition: every eigenvalue to 1e-14 ||A||, the wanted vectors orthonormal with
        // residual 1e-13 ||A||, on a random matrix, an arrowhead like a thick-restart basis
        // (diagonal Ritz values coupled through one row), a matrix with a triple eigenvalue,
        // a graded diagonal one, zero and order 1.
        let mut rng = Lcg(23);
        let mut cases: Vec<(&str, Mat<f64>)> = Vec::new();
        let r = Mat::from_fn(30, 30, |_, _| rng.next());
        cases.push((
            "random 30",
            Mat::from_fn(30, 30, |i, j| r[(i, j)] + r[(j, i)]),
        ));
        let mut arrow = Mat::<f64>::zeros(30, 30);
        for i in 0..30 {
            arrow[(i, i)] = if i < 20 {
                1.0 / (1.0 + i as f64)
            } else {
                0.01 * rng.next()
            };
        }
        for i in 0..20 {
            let v = 1e-6 * rng.next();
            arrow[(20, i)] = v;
            arrow[(i, 20)] = v;
        }
        for i in 20..29 {
            let v = 0.01 * rng.next();
            arrow[(i + 1, i)] = v;
            arrow[(i, i + 1)] = v;
        }
        cases.push(("arrowhead", arrow));
        // Q diag(3, 3, 3, 1, 0.5, ...) Q^T with a random orthogonal Q (Householder).
        let n = 24;
        let v: Vec<f64> = (0..n).map(|_| rng.next()).collect();
        let vv: f64 = v.iter().map(|x| x * x).sum();
        let q = Mat::from_fn(n, n, |i, j| (i == j) as u8 as f64 - 2.0 * v[i] * v[j] / vv);
        let lam = Mat::from_fn(n, n, |i, j| {
            if i == j {
                if i < 3 {
                    3.0
                } else {
                    1.0 / i as f64
                }
            } else {
                0.0
            }
        });
        cases.push(("triple", &q * &lam * q.transpose()));
        cases.push((
            "graded",
            Mat::from_fn(
                20,
                20,
                |i, j| if i == j { 10f64.powi(-(i as i32)) } else { 0.0 },
            ),
        ));
        cases.push(("zero", Mat::<f64>::zeros(8, 8)));
        cases.push(("order 1", Mat::from_fn(1, 1, |_, _| 2.5)));
        for (name, h) in cases {
            let n = h.nrows();
            let nvec = (2 * n / 3).max(1);
            let mut a = vec![0.0; n * n];
            for c in 0..n {
                for r in c..n {
                    a[c * n + r] = h[(r, c)];
                }
            }
            let (values, vectors) = symmetric_eigen_largest(&mut a, n, nvec).unwrap();
            let (reference, _) = crate::eigen::dense::sym_evd_seq(h.as_ref()).unwrap();
            let norm = h.norm_max().max(f64::MIN_POSITIVE) * n as f64;
            let dv = values
                .iter()
                .zip(reference.iter().rev())
                .map(|(a, b)| (a - b).abs() / norm)
                .fold(0.0, f64::max);
            let y = MatRef::from_column_major_slice(&vectors, n, nvec);
            let gram = y.transpose() * y;
            let orth = (0..nvec)
                .flat_map(|i| (0..nvec).map(move |j| (i, j)))
                .map(|(i, j)| (gram[(i, j)] - (i == j) as u8 as f64).abs())
                .fold(0.0, f64::max);
            let res = (0..nvec)
                .map(|c| (&h * y.col(c) - y.col(c) * faer::Scale(values[c])).norm_l2() / norm)
                .fold(0.0, f64::max);
            eprintln!("{name}: values {dv:.1e}, orthonormality {orth:.1e}, residual {res:.1e}");
            assert!(dv < 1e-14 && orth < 1e-13 && res < 1e-13, "{name}");
            for w in values.windows(2) {
                assert!(w[0] >= w[1], "{name}: not descending");
            }
        }
    }

    #[test]
    fn subset_validates_like_the_full_routine() {
        let (kb, mb) = fe_like(24, 5);
        for count in [0, 25] {
            assert!(matches!(
                lowest_dense_subset(&kb, &mb, count, None).unwrap_err(),
                CoreError::OutOfRange { .. }
            ));
        }
        let mut neg = mb.to_dense();
        neg[(5, 5)] = -1.0;
        let negb = SymBand::from_dense(neg.as_ref(), 11, "M").unwrap();
        assert_eq!(
            lowest_dense_subset(&kb, &negb, 3, None).unwrap_err(),
            CoreError::NotPositiveDefinite {
                what: "mass matrix M"
            }
        );
        // A shift above the lowest eigenvalue is rejected, as by the full routine.
        let full = lowest_dense_shift_invert(&kb, &mb, 3, None).unwrap();
        let sigma = Some(2.0 * full.values[2]);
        assert_eq!(
            lowest_dense_subset(&kb, &mb, 3, sigma).unwrap_err(),
            lowest_dense_shift_invert(&kb, &mb, 3, sigma).unwrap_err()
        );
        let small = fe_like(18, 5).1;
        assert!(matches!(
            lowest_dense_subset(&kb, &small, 3, None).unwrap_err(),
            CoreError::Shape { .. }
        ));
        // Order 1 and all pairs.
        let one = SymBand::from_dense(Mat::from_fn(1, 1, |_, _| 6.0).as_ref(), 0, "K").unwrap();
        let onem = SymBand::from_dense(Mat::from_fn(1, 1, |_, _| 3.0).as_ref(), 0, "M").unwrap();
        let r = lowest_dense_subset(&one, &onem, 1, None).unwrap();
        assert!((r.values[0] - 2.0).abs() < 1e-14);
        let (dv, orth, res) = check(&kb, &mb, 24);
        assert!(dv < 1e-10 && orth < 1e-10 && res < 1e-10);
    }

    fn best_of(reps: usize, mut f: impl FnMut()) -> f64 {
        let mut best = f64::INFINITY;
        for _ in 0..reps {
            let t = std::time::Instant::now();
            f();
            best = best.min(t.elapsed().as_secs_f64());
        }
        best * 1e3
    }

    #[test]
    #[ignore = "timing; run with --release --ignored --nocapture"]
    fn subset_timing() {
        for n in [58usize, 80, 150, 250] {
            let (kb, mb) = fe_like(n, 42);
            let reps = if n <= 100 { 50 } else { 10 };
            let old = best_of(reps, || {
                lowest_dense_shift_invert(&kb, &mb, 10, None).unwrap();
            });
            let new = best_of(reps, || {
                lowest_dense_subset(&kb, &mb, 10, None).unwrap();
            });
            eprintln!(
                "FE-like n {n:4} k 10: full dense {old:7.3} ms, subset {new:7.3} ms, ratio {:.2}",
                old / new
            );
        }
        // Stage break-down of the reduced standard problem (random symmetric A).
        for n in [58usize, 150, 250] {
            let mut rng = Lcg(9);
            let a0 = dense_spd(n, 1.0, &mut rng);
            let mut a = vec![0.0; n * n];
            let (mut d, mut e, mut tau) = (vec![0.0; n], vec![0.0; n - 1], vec![0.0; n - 1]);
            let tri = best_of(10, || {
                for j in 0..n {
                    for i in j..n {
                        a[j * n + i] = a0[(i, j)];
                    }
                }
                tridiagonalize(&mut a, n, &mut d, &mut e, &mut tau);
            });
            let mut mu = Vec::new();
            let bis = best_of(10, || mu = largest_tridiagonal_eigenvalues(&d, &e, 10));
            let old_bis = best_of(10, || {
                std::hint::black_box(largest_tridiagonal_eigenvalues_bisection(&d, &e, 10));
            });
            eprintln!("eigenvalues n {n:4}: Newton-bisection {bis:.3} ms, bisection alone {old_bis:.3} ms");
            let inv = best_of(10, || {
                tridiagonal_eigenvectors(&d, &e, &mu).unwrap();
            });
            eprintln!(
                "stages n {n:4}: tridiagonalise {tri:.3} ms, bisection {bis:.3} ms, inverse iteration {inv:.3} ms"
            );
        }
        for elements in [14usize, 20, 38, 62] {
            let model = clamped_cylinder(elements, 0.003);
            let (kb, mb, _) = model
                .reduced_band_matrices(Harmonic {
                    n: 3,
                    family: Family::Cosine,
                })
                .unwrap();
            let n = kb.n();
            let reps = if n <= 100 { 50 } else { 10 };
            let old = best_of(reps, || {
                lowest_dense_shift_invert(&kb, &mb, 10, None).unwrap();
            });
            let new = best_of(reps, || {
                lowest_dense_subset(&kb, &mb, 10, None).unwrap();
            });
            eprintln!(
                "shell cylinder n {n:4} k 10: full dense {old:7.3} ms, subset {new:7.3} ms, ratio {:.2}",
                old / new
            );
        }
    }
}
