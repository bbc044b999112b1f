//! The lowest pairs of a small banded pencil by the dense shift-invert reduction of
//! [`crate::eigen::dense::lowest_dense_shift_invert`], computing only the wanted pairs of the
//! reduced standard problem.
//!
//! With K - sigma M = L L^T, C = L^-1 M L^-T has eigenvalues mu = 1 / (lambda - sigma); the
//! lowest lambda are the largest mu. Instead of a full symmetric eigendecomposition of C:
//!
//! 1. Householder tridiagonalisation C = Q T Q^T (unblocked, lower triangle, reflectors kept),
//! 2. the `count` largest eigenvalues of T by bisection with Sturm counts (all brackets
//!    bisected together, to 4 ulp relative),
//! 3. their eigenvectors by inverse iteration on T (tridiagonal LU with partial pivoting, as
//!    LAPACK's `dstein`), Gram-Schmidt within clusters of eigenvalues closer than 1e-3 ||T||,
//! 4. y = Q z, x = L^-T y, M-normalised, and lambda = sigma + 1 / mu: the largest mu carry no
//!    cancellation, so every lambda, a rigid-body 0 included, is exact to round-off of
//!    |lambda - sigma| (a Rayleigh quotient x^T K x would carry the round-off of ||K||).
//!
//! Cost: 4/3 n^3 for the tridiagonalisation (one fused pass over the trailing block per step)
//! plus O(n^2 count), against the full decomposition's tridiagonalisation, tridiagonal solver
//! and back-transformation of all n vectors. Measured with the ignored test `subset_timing`
//! (release, 2-core machine, 10 pairs, best of 10-50): 2.5-2.9x faster than
//! `lowest_dense_shift_invert` from 58 to 250 dof (0.16-0.24 / 0.42-0.64 ms at 58,
//! 1.1-1.2 / 3.1-3.4 ms at 150, 3.7-4.0 / 9.1-10.2 ms at 250 on FE-like pencils).

use faer::Mat;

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
    // vanishes beyond column i + b), then C^T = L^-1 X^T, then symmetrised.
    let b = chol.half_bandwidth();
    let w = b + 1;
    let ld = chol.l_dense();
    let mut lband = vec![0.0; n * w];
    let mut rdiag = vec![0.0; n];
    for j in 0..n {
        for r in 0..w.min(n - j) {
            lband[j * w + r] = ld[(j + r, j)];
        }
        rdiag[j] = 1.0 / ld[(j, j)];
    }
    drop(ld);
    let md = m.to_dense();
    let mut rows = vec![0.0; n * n];
    // M is symmetric: its row i is its column i.
    for i in 0..n {
        rows[i * n..(i + 1) * n].copy_from_slice(md.col_as_slice(i));
    }
    drop(md);
    forward_rows(&mut rows, n, &lband, w, &rdiag, |j| (j + w).min(n));
    let mut rows_t = vec![0.0; n * n];
    for i in 0..n {
        for (c, v) in rows_t[i * n..(i + 1) * n].iter_mut().enumerate() {
            *v = rows[c * n + i];
        }
    }
    forward_rows(&mut rows_t, n, &lband, w, &rdiag, |_| n);
    // rows_t holds C^T row-major, i.e. C column-major; lower triangle, symmetrised.
    let mut a = rows;
    for j in 0..n {
        for i in j..n {
            a[j * n + i] = 0.5 * (rows_t[j * n + i] + rows_t[i * n + j]);
        }
    }
    drop(rows_t);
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
            let ri = &mut bottom[(r - 1) * n..(r - 1) * n + hi];
            for (vi, &vj) in ri.iter_mut().zip(rj) {
                *vi -= l * vj;
            }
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
    // y = Q z with Q = H_0 H_1 ... H_{n-2}: apply the reflectors last to first.
    for jj in (0..n.saturating_sub(1)).rev() {
        let t = tau[jj];
        if t == 0.0 {
            continue;
        }
        let v = &a[jj * n + jj + 1..(jj + 1) * n];
        for c in 0..count {
            let zc = &mut zv[c * n + jj + 1..(c + 1) * n];
            let s: f64 = v.iter().zip(zc.iter()).map(|(a, b)| a * b).sum();
            let f = t * s;
            for (zi, &vi) in zc.iter_mut().zip(v) {
                *zi -= f * vi;
            }
        }
    }
    if zv.iter().any(|v| !v.is_finite()) {
        return Err(no_convergence(count));
    }
    Ok((mu, zv))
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
            let mut acc = colb[0] * vc;
            let (ps, vs) = (&mut p[c + 1..mm], &v[c + 1..]);
            for ((pi, &vi), &bi) in ps.iter_mut().zip(vs).zip(&colb[1..]) {
                *pi += bi * vc;
                acc += bi * vi;
            }
            p[c] += acc;
        }
    }
    for j in 0..n - 1 {
        let mm = n - j - 1;
        let (head, tail) = a.split_at_mut((j + 1) * n);
        let v = &head[j * n + j + 1..(j + 1) * n];
        let t = tau[j];
        // w = t p - (t/2)(t p^T v) v.
        let (pp, ww) = (&mut p[..mm], &mut w[..mm]);
        let pv: f64 = pp.iter().zip(v).map(|(a, b)| a * b).sum();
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
            let mut acc = colb[0] * vnc;
            let (ps, vs) = (&mut pn[cn + 1..], &vn[cn + 1..]);
            for ((pi, &vi), &bi) in ps.iter_mut().zip(vs).zip(&colb[1..]) {
                *pi += bi * vnc;
                acc += bi * vi;
            }
            pn[cn] += acc;
        }
    }
}

/// Householder reflector of x in place: (I - tau v v^T) x = beta e_1 with v (v_0 = 1) written
/// over x; returns (beta, tau), tau = 0 when x is already a multiple of e_1.
fn make_reflector(x: &mut [f64]) -> (f64, f64) {
    let alpha = x[0];
    let sigma2: f64 = x[1..].iter().map(|v| v * v).sum();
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

/// The `count` largest eigenvalues of the symmetric tridiagonal (d, e), descending, by
/// bisection with Sturm counts; all brackets are bisected together so that the divisions of
/// the independent Sturm recurrences overlap.
fn largest_tridiagonal_eigenvalues(d: &[f64], e: &[f64], count: usize) -> Vec<f64> {
    let n = d.len();
    let e2: Vec<f64> = e.iter().map(|v| v * v).collect();
    let pivmin = f64::MIN_POSITIVE * e2.iter().copied().fold(1.0, f64::max);
    let (mut glo, mut ghi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..n {
        let r = if i > 0 { e[i - 1].abs() } else { 0.0 } + if i + 1 < n { e[i].abs() } else { 0.0 };
        glo = glo.min(d[i] - r);
        ghi = ghi.max(d[i] + r);
    }
    let bnorm = glo.abs().max(ghi.abs());
    let widen = 2.0 * f64::EPSILON * bnorm * n as f64 + 2.0 * pivmin;
    glo -= widen;
    ghi += widen;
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
    // LU factors of T - mu I with partial pivoting.
    let mut u1 = vec![0.0; n];
    let mut u2 = vec![0.0; n];
    let mut u3 = vec![0.0; n];
    let mut mult = vec![0.0; n];
    let mut swap = vec![false; n];
    let mut b = vec![0.0; n];
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut cluster_start = 0;
    let mut prev_shift = f64::NAN;
    for j in 0..count {
        let mut shift = mu[j];
        if j > 0 {
            if (mu[j - 1] - mu[j]).abs() > ortol {
                cluster_start = j;
            }
            // Equal eigenvalues: perturb the shift (as dstein) so the solves differ.
            let pertol = 10.0 * (f64::EPSILON * shift).abs();
            if prev_shift - shift < pertol {
                shift = prev_shift - pertol;
            }
        }
        prev_shift = shift;
        // Factor T - shift I.
        let mut p = d[0] - shift;
        let mut sup = e[0];
        for i in 0..n - 1 {
            let sub = e[i];
            let nd = d[i + 1] - shift;
            let ne = if i + 2 < n { e[i + 1] } else { 0.0 };
            if p.abs() >= sub.abs() {
                let l = if p == 0.0 { 0.0 } else { sub / p };
                u1[i] = p;
                u2[i] = sup;
                u3[i] = 0.0;
                mult[i] = l;
                swap[i] = false;
                p = nd - l * sup;
                sup = ne;
            } else {
                let l = p / sub;
                u1[i] = sub;
                u2[i] = nd;
                u3[i] = ne;
                mult[i] = l;
                swap[i] = true;
                p = sup - l * nd;
                sup = -l * ne;
            }
        }
        u1[n - 1] = p;
        // Reciprocal pivots: the solves below multiply instead of divide.
        for u in u1.iter_mut() {
            if u.abs() < piv_tol {
                *u = if *u < 0.0 { -piv_tol } else { piv_tol };
            }
            *u = 1.0 / *u;
        }
        // Random start.
        for bi in b.iter_mut() {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            *bi = ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
        }
        let (done_part, rest) = out.split_at_mut(j * n);
        let zj = &mut rest[..n];
        for _ in 0..INVERSE_ITERATIONS {
            // Normalise the right-hand side (keeps the solve far from overflow).
            let scale = b.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
            if !(scale.is_finite() && scale > 0.0) {
                return Err(no_convergence(count));
            }
            let inv = 1.0 / scale;
            b.iter_mut().for_each(|v| *v *= inv);
            // Forward: L^-1 P b.
            for i in 0..n - 1 {
                if swap[i] {
                    b.swap(i, i + 1);
                }
                b[i + 1] -= mult[i] * b[i];
            }
            // Backward: U z = b.
            zj[n - 1] = b[n - 1] * u1[n - 1];
            zj[n - 2] = (b[n - 2] - u2[n - 2] * zj[n - 1]) * u1[n - 2];
            for i in (0..n.saturating_sub(2)).rev() {
                zj[i] = (b[i] - u2[i] * zj[i + 1] - u3[i] * zj[i + 2]) * u1[i];
            }
            // Gram-Schmidt (twice) against the cluster, then normalise.
            for _ in 0..2 {
                for c in cluster_start..j {
                    let zc = &done_part[c * n..(c + 1) * n];
                    let s: f64 = zc.iter().zip(zj.iter()).map(|(a, b)| a * b).sum();
                    for (zi, &ci) in zj.iter_mut().zip(zc) {
                        *zi -= s * ci;
                    }
                }
            }
            let nrm = zj.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !(nrm.is_finite() && nrm > 0.0) {
                return Err(no_convergence(count));
            }
            let inv = 1.0 / nrm;
            zj.iter_mut().for_each(|v| *v *= inv);
            b.copy_from_slice(zj);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eigen::banded::tests::{spd_block, Lcg};
    use crate::eigen::dense::lowest_dense_shift_invert;
    use crate::shell::{BoundaryCondition, Family, Harmonic, Meridian, Segment, SegmentMesh};
    use crate::shell::{ShellModel, Wall};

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
