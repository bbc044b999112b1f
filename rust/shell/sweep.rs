//! The sweep engine: the lowest modes of many (model, load case, harmonic) combinations at once.
//!
//! For every (model, case) the axisymmetric equilibrium is solved ONCE (linear or nonlinear;
//! none for the unloaded case p = Omega = 0, as [`ShellModel::modes`] does), then every
//! (harmonic, family) row vibrates about it. Both stages run in parallel with rayon, the
//! equilibria over (model, case) and the eigen-solves over (model, case, row), inside a pool of
//! the requested size. Each solve is independent and runs faer sequentially
//! ([`crate::eigen`]), so the results do not depend on the number of threads, bit for bit.
//! Results are written into flat arrays in row-major (model, case, row, mode) order; mode
//! shapes only when asked (they dominate the memory: models x cases x rows x k x dof).
//!
//! A failure is an error naming the model, the load case and (for an eigen-solve) the
//! harmonic ([`CoreError::SweepFailed`]); the first failure in that order is reported, so the
//! report is deterministic too.

use rayon::prelude::*;

use super::element::{Family, Harmonic};
use super::model::{Component, Modes, ShellModel};
use super::nonlinear::NewtonOptions;
use super::prestress::Prestress;
use crate::eigen::EigenOptions;
use crate::error::CoreError;

/// Options of [`sweep`].
#[derive(Debug, Clone, Default)]
pub struct SweepOptions {
    /// Modes per row.
    pub k: usize,
    /// Threads of the rayon pool (0: rayon's default, the number of CPUs).
    pub threads: usize,
    /// Keep the mode shapes.
    pub keep_shapes: bool,
    pub eigen: EigenOptions,
    /// Geometrically nonlinear equilibrium (and vibration about the deformed state) instead of
    /// the linear one.
    pub nonlinear: bool,
    pub newton: NewtonOptions,
}

/// The results of [`sweep`], flat arrays in row-major order.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOutput {
    /// (models, cases, rows, k).
    pub dims: [usize; 4],
    /// lambda = omega^2 (rad^2/s^2), ascending along the last axis.
    pub eigenvalues: Vec<f64>,
    pub frequencies_hz: Vec<f64>,
    /// 0 = w, 1 = u, 2 = v ([`super::model::ModeLabel::dominant`]).
    pub dominant: Vec<u8>,
    /// Meridional half-waves of w and of v.
    pub mw: Vec<u32>,
    pub mv: Vec<u32>,
    /// Full dof of each model (6 per node).
    pub n_dof: Vec<usize>,
    /// (models, cases, rows, k, max dof) when kept; a model with fewer dof than the largest is
    /// padded with NaN past its own dof.
    pub shapes: Option<Vec<f64>>,
}

/// One row's results (the shapes dropped unless kept, so memory stays bounded).
struct RowResult {
    modes: Modes,
}

fn family_name(f: Family) -> &'static str {
    match f {
        Family::Cosine => "cos",
        Family::Sine => "sin",
    }
}

/// The first error in index order (deterministic whichever thread failed first).
fn first_ok<T>(v: Vec<Result<T, CoreError>>) -> Result<Vec<T>, CoreError> {
    v.into_iter().collect()
}

/// Solve every (model, case, row): see the module docs.
///
/// Errors: [`CoreError::OutOfRange`] for k = 0; [`CoreError::InvalidParameter`] if the thread
/// pool cannot start; every other failure as [`CoreError::SweepFailed`].
pub fn sweep(
    models: &[ShellModel],
    cases: &[(f64, f64)],
    tasks: &[Harmonic],
    opts: &SweepOptions,
) -> Result<SweepOutput, CoreError> {
    let k = opts.k;
    if k == 0 {
        return Err(CoreError::OutOfRange {
            what: "number of modes",
            value: 0,
            rule: "must be at least 1".into(),
        });
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()
        .map_err(|_| CoreError::InvalidParameter {
            what: "sweep threads",
            value: opts.threads as f64,
            rule: "the thread pool could not be started",
        })?;
    let (nm, nc, nr) = (models.len(), cases.len(), tasks.len());
    let fail = |model: usize, case: usize, task: String, e: CoreError| CoreError::SweepFailed {
        model,
        pressure: cases[case].0,
        omega: cases[case].1,
        task,
        source: Box::new(e),
    };
    let rows = pool.install(|| -> Result<Vec<RowResult>, CoreError> {
        let equilibria: Vec<Result<Option<Prestress>, CoreError>> = (0..nm * nc)
            .into_par_iter()
            .map(|i| {
                let (im, ic) = (i / nc, i % nc);
                let (p, w) = cases[ic];
                let model = &models[im];
                let eq = if p == 0.0 && w == 0.0 {
                    Ok(None)
                } else if opts.nonlinear {
                    model
                        .nonlinear_static(p, w, &opts.newton)
                        .map(|e| Some(e.prestress))
                } else {
                    model.prestress(p, w).map(Some)
                };
                eq.map_err(|e| fail(im, ic, "equilibrium".into(), e))
            })
            .collect();
        let equilibria = first_ok(equilibria)?;
        let rows: Vec<Result<RowResult, CoreError>> = (0..nm * nc * nr)
            .into_par_iter()
            .map(|i| {
                let (im, ic, ir) = (i / (nc * nr), (i / nr) % nc, i % nr);
                let model = &models[im];
                let h = tasks[ir];
                let e = &opts.eigen;
                let modes = match &equilibria[im * nc + ic] {
                    Some(p) if opts.nonlinear => model.modes_deformed(h.n, h.family, k, p, e),
                    Some(p) => model.modes_prestressed(h.n, h.family, k, p, e),
                    None => model.modes_with(h.n, h.family, k, e),
                };
                let mut modes = modes.map_err(|err| {
                    fail(
                        im,
                        ic,
                        format!("modes of n = {} {}", h.n, family_name(h.family)),
                        err,
                    )
                })?;
                if !opts.keep_shapes {
                    modes.shapes = Vec::new();
                }
                Ok(RowResult { modes })
            })
            .collect();
        first_ok(rows)
    })?;

    let n_dof: Vec<usize> = models.iter().map(ShellModel::n_dof).collect();
    let max_dof = n_dof.iter().copied().max().unwrap_or(0);
    let total = nm * nc * nr * k;
    let mut out = SweepOutput {
        dims: [nm, nc, nr, k],
        eigenvalues: Vec::with_capacity(total),
        frequencies_hz: Vec::with_capacity(total),
        dominant: Vec::with_capacity(total),
        mw: Vec::with_capacity(total),
        mv: Vec::with_capacity(total),
        n_dof,
        shapes: opts
            .keep_shapes
            .then(|| Vec::with_capacity(total * max_dof)),
    };
    for r in rows {
        let m = r.modes;
        out.eigenvalues.extend_from_slice(&m.eigenvalues);
        out.frequencies_hz.extend_from_slice(&m.frequencies_hz);
        for l in &m.labels {
            out.dominant.push(match l.dominant {
                Component::W => 0,
                Component::U => 1,
                Component::V => 2,
            });
            out.mw.push(l.half_waves_w as u32);
            out.mv.push(l.half_waves_v as u32);
        }
        if let Some(s) = out.shapes.as_mut() {
            for x in &m.shapes {
                s.extend_from_slice(x);
                s.extend(std::iter::repeat_n(f64::NAN, max_dof - x.len()));
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shell::constraints::BoundaryCondition;
    use crate::shell::geometry::{Meridian, Segment};
    use crate::shell::laminate::Wall;
    use crate::shell::mesh::SegmentMesh;

    fn torus(elements: usize, bcs: bool) -> ShellModel {
        let meridian = Meridian::new(vec![Segment::arc(
            [0.22, 0.06],
            [0.22, -0.06],
            [0.24, 0.0],
            false,
        )])
        .unwrap();
        let wall = Wall::isotropic(5.0e8, 0.45, 0.005, 1200.0).unwrap();
        let bcs = if bcs {
            vec![
                BoundaryCondition::new(0, &["fixed"]).unwrap(),
                BoundaryCondition::new(elements, &["fixed"]).unwrap(),
            ]
        } else {
            vec![]
        };
        ShellModel::new(
            meridian,
            vec![wall],
            &[SegmentMesh::uniform(elements)],
            bcs,
            vec![],
        )
        .unwrap()
    }

    /// The sweep equals the one-at-a-time solves, is the same bit for bit on 1 and 3 threads,
    /// and names the failing model and case.
    #[test]
    fn sweep_matches_single_solves_and_is_thread_independent() {
        let models = [torus(10, true), torus(14, true)];
        let cases = [(0.0, 0.0), (1.0e5, 0.0), (2.0e5, 40.0)];
        let tasks: Vec<Harmonic> = (0..4)
            .map(|n| Harmonic {
                n,
                family: Family::Cosine,
            })
            .chain(std::iter::once(Harmonic {
                n: 0,
                family: Family::Sine,
            }))
            .collect();
        let mut opts = SweepOptions {
            k: 5,
            threads: 1,
            keep_shapes: true,
            ..Default::default()
        };
        let a = sweep(&models, &cases, &tasks, &opts).unwrap();
        opts.threads = 3;
        let b = sweep(&models, &cases, &tasks, &opts).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a.eigenvalues), bits(&b.eigenvalues));
        assert_eq!(
            bits(a.shapes.as_ref().unwrap()),
            bits(b.shapes.as_ref().unwrap())
        );
        assert_eq!((&a.dominant, &a.mw, &a.mv), (&b.dominant, &b.mw, &b.mv));
        let e = &opts.eigen;
        for (im, m) in models.iter().enumerate() {
            for (ic, &(p, w)) in cases.iter().enumerate() {
                let ps = (ic > 0).then(|| m.prestress(p, w).unwrap());
                for (ir, h) in tasks.iter().enumerate() {
                    let single = match &ps {
                        Some(ps) => m.modes_prestressed(h.n, h.family, 5, ps, e).unwrap(),
                        None => m.modes_with(h.n, h.family, 5, e).unwrap(),
                    };
                    let o = ((im * cases.len() + ic) * tasks.len() + ir) * 5;
                    assert_eq!(&a.eigenvalues[o..o + 5], &single.eigenvalues[..]);
                }
            }
        }
        // An open free cone under pressure has an axial resultant: no equilibrium.
        let cone = ShellModel::new(
            Meridian::new(vec![Segment::line([0.2, 0.0], [0.3, 0.1])]).unwrap(),
            vec![Wall::isotropic(5.0e8, 0.45, 0.005, 1200.0).unwrap()],
            &[SegmentMesh::uniform(8)],
            vec![],
            vec![],
        )
        .unwrap();
        let free = [torus(10, true), cone];
        let err = sweep(&free, &cases, &tasks, &opts).unwrap_err();
        let msg = err.to_string();
        assert!(
            matches!(err.root(), CoreError::UnbalancedLoad { .. }),
            "{msg}"
        );
        assert!(
            msg.contains("model 1") && msg.contains("pressure = 100000"),
            "{msg}"
        );
    }
}
