//! The eigen-solvers on the pencils that matter: the reference P185/80R13 tire
//! ([`crate::shell::test_models`]), half section (75 reduced dof, the dense subset path) and full
//! section (150 dof, the Lanczos path), one harmonic at a time, unloaded and about the inflated
//! state (2 bar, nonlinear equilibrium in 2 increments, the stiffness of
//! [`crate::shell::ShellModel::modes_deformed`]).

use std::time::Instant;

use super::dense::lowest_dense_shift_invert;
use super::shift_invert::{shift_invert_lowest, ShiftInvertOptions};
use super::subset::lowest_dense_subset;
use super::SymBand;
use crate::shell::band_assembly::reduced_half_bandwidth;
use crate::shell::test_models::{reference_tire, reference_tire_half};
use crate::shell::{Family, Harmonic, NewtonOptions, ShellModel};

/// Harmonics of the measurements and of the regression test.
pub(crate) const HARMONICS: [u32; 6] = [0, 1, 4, 10, 20, 30];

/// A tire pencil and its name.
pub(crate) struct TirePencil {
    pub name: String,
    pub n: u32,
    pub k: SymBand,
    pub m: SymBand,
}

/// The reduced band pencil of harmonic `n` (cosine family), unloaded or about the inflated
/// state `inflated` (the deformed-state stiffness of `modes_deformed`, from its dense twin
/// `deformed_matrices`, stored with the band width of the production band assembly).
fn pencil(
    model: &ShellModel,
    n: u32,
    inflated: Option<&crate::shell::Prestress>,
) -> (SymBand, SymBand) {
    let h = Harmonic {
        n,
        family: Family::Cosine,
    };
    match inflated {
        None => {
            let (k, m, _) = model.reduced_band_matrices(h).unwrap();
            (k, m)
        }
        Some(ps) => {
            let (kr, mr, red) = model.deformed_matrices(h, ps).unwrap();
            let hb = reduced_half_bandwidth(&red, &model.mesh);
            (
                SymBand::from_dense(kr.as_ref(), hb, "K").unwrap(),
                SymBand::from_dense(mr.as_ref(), hb, "M").unwrap(),
            )
        }
    }
}

/// The inflated equilibrium (2 bar, two load increments) the inflated pencils vibrate about.
fn inflated(model: &ShellModel) -> crate::shell::Equilibrium {
    model
        .nonlinear_static(
            2e5,
            0.0,
            &NewtonOptions {
                increments: 2,
                ..Default::default()
            },
        )
        .unwrap()
}

/// All tire pencils: {half, full} x {unloaded, inflated} x `harmonics`.
pub(crate) fn tire_pencils(harmonics: &[u32]) -> Vec<TirePencil> {
    let mut out = Vec::new();
    for (section, model) in [("half", reference_tire_half()), ("full", reference_tire())] {
        let eq = inflated(&model);
        for (state, ps) in [("unloaded", None), ("inflated", Some(&eq.prestress))] {
            for &n in harmonics {
                let (k, m) = pencil(&model, n, ps);
                out.push(TirePencil {
                    name: format!("{section} {state} n={n}"),
                    n,
                    k,
                    m,
                });
            }
        }
    }
    out
}

/// Best wall time in microseconds of `f` over repetitions filling about `budget` seconds.
pub(crate) fn best_us<T>(budget: f64, mut f: impl FnMut() -> T) -> f64 {
    let t0 = Instant::now();
    std::hint::black_box(f());
    let once = t0.elapsed().as_secs_f64();
    let reps = ((budget / once.max(1e-7)) as usize).clamp(5, 20_000);
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let t = Instant::now();
        std::hint::black_box(f());
        best = best.min(t.elapsed().as_secs_f64());
    }
    best * 1e6
}

#[test]
fn tire_pencils_have_the_expected_orders() {
    // The inflated pencil built here from `deformed_matrices` is the one `modes_deformed`
    // assembles into band storage: the same lowest eigenvalues (1e-10 relative) and the same
    // half-bandwidth.
    let model = reference_tire();
    let eq = inflated(&model);
    let (k, m) = pencil(&model, 4, Some(&eq.prestress));
    let ours = lowest_dense_subset(&k, &m, 10, None).unwrap().values;
    let modes = model
        .modes_deformed(4, Family::Cosine, 10, &eq.prestress, &Default::default())
        .unwrap();
    assert_eq!(modes.half_bandwidth, k.half_bandwidth());
    for (a, b) in ours.iter().zip(&modes.eigenvalues) {
        assert!((a - b).abs() <= 1e-10 * b.abs(), "{a} {b}");
    }
    let p = tire_pencils(&[0, 4]);
    for t in &p {
        eprintln!(
            "{}: {} dof, half-bandwidth {}",
            t.name,
            t.k.n(),
            t.k.half_bandwidth()
        );
        if t.n > 0 {
            let want = if t.name.starts_with("half") { 75 } else { 150 };
            assert_eq!(t.k.n(), want, "{}", t.name);
        }
    }
}

/// Subset, Lanczos and the full dense shift-invert reduction agree on the tire pencils.
#[test]
fn tire_pencils_subset_lanczos_dense_agree() {
    let mut worst = (0.0_f64, 0.0_f64);
    for t in tire_pencils(&[0, 1, 4, 10, 20, 30]) {
        let full = lowest_dense_shift_invert(&t.k, &t.m, 10, None).unwrap();
        let sub = lowest_dense_subset(&t.k, &t.m, 10, None).unwrap();
        let si = shift_invert_lowest(&t.k, &t.m, 10, &ShiftInvertOptions::default()).unwrap();
        let rel = |a: &[f64]| {
            a.iter()
                .zip(&full.values)
                .map(|(x, y)| (x - y).abs() / y.abs())
                .fold(0.0_f64, f64::max)
        };
        let (ds, dl) = (rel(&sub.values), rel(&si.values));
        eprintln!(
            "{} ({} dof): subset {ds:.1e}, Lanczos {dl:.1e} (restarts {}, applications {})",
            t.name,
            t.k.n(),
            si.restarts,
            si.operator_applications
        );
        assert!(ds < 1e-10 && dl < 1e-10, "{}: {ds:e} {dl:e}", t.name);
        worst = (worst.0.max(ds), worst.1.max(dl));
    }
    eprintln!("worst: subset {:.1e}, Lanczos {:.1e}", worst.0, worst.1);
}

/// Per-solve times (best of many) of the three solvers on the tire pencils, with the Lanczos
/// restarts and operator applications.
#[test]
#[ignore = "timing: cargo test --release --lib tire_eigen_timing -- --ignored --nocapture"]
fn tire_eigen_timing() {
    let budget: f64 = std::env::var("TIRE_TIMING_BUDGET")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.3);
    eprintln!("| pencil | dof | b | dense full (us) | subset (us) | Lanczos (us) | restarts | applications |");
    eprintln!("|---|---|---|---|---|---|---|---|");
    for t in tire_pencils(&HARMONICS) {
        let o = ShiftInvertOptions::default();
        let si = shift_invert_lowest(&t.k, &t.m, 10, &o).unwrap();
        let tf = best_us(budget, || {
            lowest_dense_shift_invert(&t.k, &t.m, 10, None).unwrap()
        });
        let ts = best_us(budget, || {
            lowest_dense_subset(&t.k, &t.m, 10, None).unwrap()
        });
        let tl = best_us(budget, || shift_invert_lowest(&t.k, &t.m, 10, &o).unwrap());
        eprintln!(
            "| {} | {} | {} | {tf:.1} | {ts:.1} | {tl:.1} | {} | {} |",
            t.name,
            t.k.n(),
            t.k.half_bandwidth(),
            si.restarts,
            si.operator_applications
        );
    }
}

/// Prints the lowest 10 eigenvalues of every tire pencil by each solver to 17 digits (for
/// comparing two versions of the code).
#[test]
#[ignore = "dump: cargo test --release --lib tire_eigen_dump -- --ignored --nocapture"]
fn tire_eigen_dump() {
    for t in tire_pencils(&HARMONICS) {
        let sub = lowest_dense_subset(&t.k, &t.m, 10, None).unwrap();
        let si = shift_invert_lowest(&t.k, &t.m, 10, &ShiftInvertOptions::default()).unwrap();
        let full = lowest_dense_shift_invert(&t.k, &t.m, 10, None).unwrap();
        for (what, v) in [
            ("subset", &sub.values),
            ("lanczos", &si.values),
            ("full", &full.values),
        ] {
            let s: Vec<String> = v.iter().map(|x| format!("{x:.17e}")).collect();
            println!("DUMP {} | {what} | {}", t.name, s.join(" "));
        }
    }
}

/// A loop for `perf record`: TIRE_PROFILE = "lanczos" (full section) or "subset" (half
/// section), inflated, harmonics 4, 10, 20, for about 5 s.
#[test]
#[ignore = "profiling loop"]
fn tire_eigen_profile_loop() {
    let which = std::env::var("TIRE_PROFILE").unwrap_or_else(|_| "lanczos".into());
    let section = if which == "subset" { "half" } else { "full" };
    let p: Vec<TirePencil> = tire_pencils(&[4, 10, 20])
        .into_iter()
        .filter(|t| t.name.starts_with(section) && t.name.contains("inflated"))
        .collect();
    let t0 = Instant::now();
    let o = ShiftInvertOptions::default();
    while t0.elapsed().as_secs_f64() < 5.0 {
        for t in &p {
            if which == "subset" {
                std::hint::black_box(lowest_dense_subset(&t.k, &t.m, 10, None).unwrap());
            } else {
                std::hint::black_box(shift_invert_lowest(&t.k, &t.m, 10, &o).unwrap());
            }
        }
    }
}

/// Lanczos time, restarts and applications over Krylov dimensions and block sizes on the
/// full-section pencils (sum over the harmonics of [`HARMONICS`], unloaded and inflated).
#[test]
#[ignore = "timing: cargo test --release --lib tire_lanczos_parameters -- --ignored --nocapture"]
fn tire_lanczos_parameters() {
    let budget: f64 = std::env::var("TIRE_TIMING_BUDGET")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.2);
    let p: Vec<TirePencil> = tire_pencils(&HARMONICS)
        .into_iter()
        .filter(|t| t.name.starts_with("full"))
        .collect();
    let list = |var: &str, default: &[usize]| -> Vec<usize> {
        std::env::var(var)
            .ok()
            .map(|v| v.split(',').filter_map(|x| x.parse().ok()).collect())
            .unwrap_or_else(|| default.to_vec())
    };
    let section = std::env::var("TIRE_SECTION").unwrap_or_else(|_| "full".into());
    let p: Vec<TirePencil> = p
        .into_iter()
        .chain(
            tire_pencils(&HARMONICS)
                .into_iter()
                .filter(|t| t.name.starts_with("half")),
        )
        .filter(|t| t.name.starts_with(section.as_str()))
        .collect();
    for block in list("TIRE_BLOCKS", &[1, 2, 3, 4]) {
        for dim in list("TIRE_DIMS", &[20, 24, 30, 36, 40, 50, 60]) {
            let o = ShiftInvertOptions {
                krylov_dim: Some(dim),
                block_size: Some(block),
                ..Default::default()
            };
            let (mut total, mut restarts, mut apps) = (0.0, 0, 0);
            for t in &p {
                let r = shift_invert_lowest(&t.k, &t.m, 10, &o).unwrap();
                restarts += r.restarts;
                apps += r.operator_applications;
                total += best_us(budget, || shift_invert_lowest(&t.k, &t.m, 10, &o).unwrap());
            }
            eprintln!(
                "block {block} dim {dim}: mean {:.1} us, restarts {restarts}, applications {apps} over {} pencils",
                total / p.len() as f64,
                p.len()
            );
        }
    }
}

/// Kernel timings at the sizes of the tire pencils: the projected eigenproblem of the Lanczos
/// (own tridiagonal QL against faer's full decomposition) and one application of the
/// shift-invert operator.
#[test]
#[ignore = "timing: cargo test --release --lib tire_kernel_timing -- --ignored --nocapture"]
fn tire_kernel_timing() {
    use crate::eigen::banded::tests::Lcg;
    for (j, nvec) in [(24usize, 16usize), (30, 20), (36, 23), (50, 30)] {
        let mut rng = Lcg(3);
        let h = faer::Mat::from_fn(j, j, |_, _| rng.next());
        let h = faer::Mat::from_fn(j, j, |a, b| h[(a, b)] + h[(b, a)]);
        let mut a = vec![0.0; j * j];
        let own = best_us(0.2, || {
            for c in 0..j {
                for r in c..j {
                    a[c * j + r] = h[(r, c)];
                }
            }
            super::subset::symmetric_eigen_largest(&mut a, j, nvec).unwrap()
        });
        let faer_t = best_us(0.2, || super::dense::sym_evd_seq(h.as_ref()).unwrap());
        super::subset::stage_timing(&h, j);
        eprintln!(
            "projected eigenproblem j {j} ({nvec} vectors): own {own:.1} us, faer {faer_t:.1} us"
        );
    }
    for t in tire_pencils(&[4]) {
        let (chol, _) = super::shift_invert::factor_shifted(&t.k, &t.m, None).unwrap();
        let n = t.k.n();
        let y: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let (mut out, mut tmp) = (vec![0.0; n], vec![0.0; n]);
        let up = best_us(0.1, || {
            tmp.copy_from_slice(&y);
            chol.solve_upper_in_place(&mut tmp);
        });
        let lo = best_us(0.1, || {
            tmp.copy_from_slice(&y);
            chol.solve_lower_in_place(&mut tmp);
        });
        let mv = best_us(0.1, || t.m.mul_vec(&y, &mut out));
        let fac = best_us(0.1, || {
            super::shift_invert::factor_shifted(&t.k, &t.m, None).unwrap()
        });
        let mchol = best_us(0.1, || t.m.cholesky("M").unwrap());
        let sturm = best_us(0.1, || {
            SymBand::combine(1.0, &t.k, -1.0, &t.m).negative_eigenvalue_count()
        });
        let kx = best_us(0.1, || t.k.mul_vec(&y, &mut out));
        eprintln!(
            "fixed costs: factor K - sigma M {fac:.1} us, M Cholesky {mchol:.1} us, \
             Sturm count {sturm:.1} us, K x {kx:.2} us"
        );
        let op = super::shift_invert::Operator {
            chol: &chol,
            m: &t.m,
        };
        let whole = best_us(0.1, || op.apply(&y, &mut out, &mut tmp));
        eprintln!("operator (fused): {whole:.2} us");
        eprintln!(
            "{} ({n} dof, b {}): solve upper {up:.2} us, solve lower {lo:.2} us, M x {mv:.2} us",
            t.name,
            t.m.half_bandwidth()
        );
    }
}

/// Block size 1 against 2 beyond the tire: the FE-like random pencils of the other tests (a
/// clustered low spectrum) from 60 to 3000 dof, and the free chain (six rigid-body modes).
#[test]
#[ignore = "timing: cargo test --release --lib block_size_elsewhere -- --ignored --nocapture"]
fn block_size_elsewhere() {
    use crate::eigen::banded::tests::fe_pencil;
    let dims = std::env::var("TIRE_DIMS").unwrap_or_else(|_| "0".into());
    let dims: Vec<usize> = dims.split(',').filter_map(|x| x.parse().ok()).collect();
    for ne in [9usize, 24, 49, 166, 499] {
        let (k, m) = fe_pencil(ne, 61);
        for block in [1usize, 2] {
            for &dim in &dims {
                let o = ShiftInvertOptions {
                    block_size: Some(block),
                    krylov_dim: (dim > 0).then_some(dim),
                    ..Default::default()
                };
                let r = shift_invert_lowest(&k, &m, 10, &o).unwrap();
                let t = best_us(if ne > 100 { 1.0 } else { 0.3 }, || {
                    shift_invert_lowest(&k, &m, 10, &o).unwrap()
                });
                eprintln!(
                    "FE pencil {} dof, block {block} dim {dim}: {t:.0} us, restarts {}, applications {}, runs {}",
                    k.n(),
                    r.restarts,
                    r.operator_applications,
                    r.lanczos_runs
                );
            }
        }
    }
}

/// Dense subset against Lanczos on refined half sections (75 to 135 dof), harmonics 4, 10 and
/// 20, unloaded and inflated: the crossover behind [`super::AUTO_DENSE_MAX_DOF`].
#[test]
#[ignore = "timing: cargo test --release --lib tire_crossover -- --ignored --nocapture"]
fn tire_crossover() {
    use crate::shell::test_models::reference_tire_half_refined;
    let budget: f64 = std::env::var("TIRE_TIMING_BUDGET")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.2);
    eprintln!("| dof | subset (us, mean) | Lanczos (us, mean) | Lanczos min-max | restarts |");
    eprintln!("|---|---|---|---|---|");
    for extra in [0usize, 1, 2, 3, 4, 6, 10] {
        let model = reference_tire_half_refined(extra);
        let eq = inflated(&model);
        let (mut ts, mut tl, mut lo, mut hi, mut restarts, mut cases) =
            (0.0, 0.0, f64::INFINITY, 0.0_f64, Vec::new(), 0);
        let mut dof = 0;
        for ps in [None, Some(&eq.prestress)] {
            for n in [4u32, 10, 20] {
                let (k, m) = pencil(&model, n, ps);
                dof = k.n();
                let o = ShiftInvertOptions::default();
                restarts.push(shift_invert_lowest(&k, &m, 10, &o).unwrap().restarts);
                ts += best_us(budget, || lowest_dense_subset(&k, &m, 10, None).unwrap());
                let t = best_us(budget, || shift_invert_lowest(&k, &m, 10, &o).unwrap());
                tl += t;
                lo = lo.min(t);
                hi = hi.max(t);
                cases += 1;
            }
        }
        let c = cases as f64;
        eprintln!(
            "| {dof} | {:.1} | {:.1} | {lo:.0}-{hi:.0} | {restarts:?} |",
            ts / c,
            tl / c
        );
    }
}
