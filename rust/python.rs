//! The pyo3 bindings: the only module that knows about Python.
//!
//! Each function copies its NumPy inputs into plain Rust data, releases the GIL for the numerical
//! work, catches any panic (a bug must surface as a `RuntimeError`, never as a `PanicException`
//! or a crash) and maps [`CoreError`] to Python exceptions.

use std::panic::{catch_unwind, AssertUnwindSafe};

use faer::Mat;
use numpy::ndarray::IxDyn;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::eigen::{self, EigenOptions, Method};
use crate::error::CoreError;
use crate::shell::{
    BoundaryCondition, Component, Dof, DofRef, ElementOptions, Family, Harmonic, HarmonicOverride,
    LinearConstraint, MassMoments, Meridian, Mesh, NewtonOptions, Ply, Segment, SegmentMesh,
    ShellModel, SweepOptions, Wall,
};

pyo3::create_exception!(
    _core,
    ConvergenceError,
    PyRuntimeError,
    "A solver of the tirefe core did not converge."
);

fn to_pyerr(e: CoreError) -> PyErr {
    match e.root() {
        CoreError::NoConvergence { .. } | CoreError::NotConverged { .. } => {
            ConvergenceError::new_err(e.to_string())
        }
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// Run `f` without the GIL, turning a panic into a `RuntimeError` that names the call.
fn detached<T: Send>(
    py: Python<'_>,
    what: &str,
    f: impl FnOnce() -> Result<T, CoreError> + Send,
) -> PyResult<T> {
    match py.detach(|| catch_unwind(AssertUnwindSafe(f))) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(to_pyerr(e)),
        Err(payload) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(PyRuntimeError::new_err(format!(
                "internal error in tirefe core ({what}): {msg}; please report this"
            )))
        }
    }
}

fn to_mat(a: &PyReadonlyArray2<'_, f64>) -> Mat<f64> {
    let v = a.as_array();
    Mat::from_fn(a.shape()[0], a.shape()[1], |i, j| v[[i, j]])
}

fn mat_to_numpy<'py>(py: Python<'py>, m: &Mat<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (r, c) = (m.nrows(), m.ncols());
    let flat: Vec<f64> = (0..r)
        .flat_map(|i| (0..c).map(move |j| (i, j)))
        .map(|(i, j)| m[(i, j)])
        .collect();
    PyArray1::from_vec(py, flat).reshape([r, c])
}

/// Eigenvalues and eigenvectors as NumPy arrays.
type EigenPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>);

/// generalized_eigh(k, m) -> (eigenvalues, eigenvectors)
///
/// All eigenpairs of K x = lambda M x (K symmetric, M symmetric positive definite), eigenvalues
/// ascending, eigenvectors as M-orthonormal columns. Raises ValueError on bad input.
#[pyfunction]
fn generalized_eigh<'py>(
    py: Python<'py>,
    k: PyReadonlyArray2<'py, f64>,
    m: PyReadonlyArray2<'py, f64>,
) -> PyResult<EigenPair<'py>> {
    let (k, m) = (to_mat(&k), to_mat(&m));
    let e = detached(py, "generalized_eigh", || {
        eigen::generalized_eigh(k.as_ref(), m.as_ref())
    })?;
    Ok((
        PyArray1::from_vec(py, e.values),
        mat_to_numpy(py, &e.vectors)?,
    ))
}

/// A wall as plain arrays: ([A], [B], [D], [I0, I1, I2]).
type WallParts = ([[f64; 3]; 3], [[f64; 3]; 3], [[f64; 3]; 3], [f64; 3]);

fn wall_parts(w: &Wall) -> WallParts {
    (w.a, w.b, w.d, [w.mass.i0, w.mass.i1, w.mass.i2])
}

fn wall_from_parts((a, b, d, m): WallParts) -> Result<Wall, CoreError> {
    Wall::from_abd(
        a,
        b,
        d,
        MassMoments {
            i0: m[0],
            i1: m[1],
            i2: m[2],
        },
    )
}

/// laminate(plies, drop_coupling=False) -> (A, B, D, [I0, I1, I2], dropped)
///
/// Classical lamination theory. Each ply is (E1, E2, G12, nu12, thickness, angle, density) in
/// Pa, m, rad, kg/m^3, listed from the inner surface (opposite the normal) outward. With
/// `drop_coupling` the 16/26 terms are set to zero (balanced-orthotropic approximation) and
/// `dropped` is the largest of them relative to its matrix's diagonal; without it a wall with
/// such terms is an error and `dropped` is 0.
#[pyfunction]
#[pyo3(signature = (plies, drop_coupling=false))]
fn laminate(
    plies: Vec<(f64, f64, f64, f64, f64, f64, f64)>,
    drop_coupling: bool,
) -> PyResult<(WallParts, f64)> {
    let plies: Vec<Ply> = plies
        .into_iter()
        .map(|(e1, e2, g12, nu12, thickness, angle, density)| Ply {
            e1,
            e2,
            g12,
            nu12,
            thickness,
            angle,
            density,
        })
        .collect();
    let (wall, dropped) = if drop_coupling {
        Wall::from_plies_dropping_coupling(&plies).map_err(to_pyerr)?
    } else {
        (Wall::from_plies(&plies).map_err(to_pyerr)?, 0.0)
    };
    Ok((wall_parts(&wall), dropped))
}

/// check_wall(A, B, D, [I0, I1, I2]) -> None: the validation a wall gets before any solve.
#[pyfunction]
fn check_wall(
    a: [[f64; 3]; 3],
    b: [[f64; 3]; 3],
    d: [[f64; 3]; 3],
    mass: [f64; 3],
) -> PyResult<()> {
    wall_from_parts((a, b, d, mass))
        .map(|_| ())
        .map_err(to_pyerr)
}

/// A meridian segment from the Python side: ("line", [r0, z0, r1, z1]),
/// ("arc", [r0, z0, r1, z1, rc, zc, ccw]) or ("spline", [psi_start, psi_end, r0, z0, r1, z1,
/// ...]) (the end tangent angles, NaN for a free end, then at least two points).
fn segment(i: usize, kind: &str, v: &[f64]) -> Result<Segment, CoreError> {
    let bad = |reason: String| CoreError::InvalidGeometry { segment: i, reason };
    match (kind, v.len()) {
        ("line", 4) => Ok(Segment::line([v[0], v[1]], [v[2], v[3]])),
        ("arc", 7) => Ok(Segment::arc(
            [v[0], v[1]],
            [v[2], v[3]],
            [v[4], v[5]],
            v[6] != 0.0,
        )),
        ("spline", n) if n >= 2 && n % 2 == 0 => {
            let angle = |a: f64| if a.is_nan() { None } else { Some(a) };
            Ok(Segment::spline_with_angles(
                v[2..].chunks_exact(2).map(|p| [p[0], p[1]]).collect(),
                angle(v[0]),
                angle(v[1]),
            ))
        }
        ("line" | "arc", n) => Err(bad(format!("{kind} given {n} numbers"))),
        ("spline", n) => Err(bad(format!(
            "spline given {n} numbers (two end angles, then r, z pairs)"
        ))),
        _ => Err(bad(format!(
            "unknown segment kind {kind:?} (use line, arc or spline)"
        ))),
    }
}

/// A harmonic family by its Python name.
fn parse_family(name: &str) -> PyResult<Family> {
    match name {
        "cos" => Ok(Family::Cosine),
        "sin" => Ok(Family::Sine),
        other => Err(PyValueError::new_err(format!(
            "family = {other:?} must be 'cos' or 'sin'"
        ))),
    }
}

type ConstraintSpec = (usize, String, Vec<(usize, String, f64)>);

struct ShellSpec {
    segments: Vec<(String, Vec<f64>)>,
    walls: Vec<WallParts>,
    mesh: Vec<(usize, f64)>,
    bcs: Vec<BcSpec>,
    constraints: Vec<ConstraintSpec>,
    gauss_points: usize,
    rotary_inertia: bool,
    /// One flag per zone: does the pressure act on it (None: all)?
    loaded_zones: Option<Vec<bool>>,
    /// (n, bcs, constraints) replacing `bcs` and `constraints` for harmonic n.
    overrides: Vec<OverrideSpec>,
    /// (ignored n, bcs, constraints) of the n = 0 static equilibrium, if they differ.
    equilibrium: Option<OverrideSpec>,
}

type BcSpec = (usize, Vec<String>);
type OverrideSpec = (u32, Vec<BcSpec>, Vec<ConstraintSpec>);

fn boundary_conditions(bcs: &[BcSpec]) -> Result<Vec<BoundaryCondition>, CoreError> {
    bcs.iter()
        .map(|(node, names)| {
            let names: Vec<&str> = names.iter().map(String::as_str).collect();
            BoundaryCondition::new(*node, &names)
        })
        .collect()
}

fn linear_constraints(constraints: &[ConstraintSpec]) -> Result<Vec<LinearConstraint>, CoreError> {
    constraints
        .iter()
        .map(|(node, dof, masters)| {
            Ok(LinearConstraint {
                slave: DofRef::new(*node, Dof::from_name(dof)?),
                masters: masters
                    .iter()
                    .map(|(n, d, c)| Ok((DofRef::new(*n, Dof::from_name(d)?), *c)))
                    .collect::<Result<Vec<_>, CoreError>>()?,
            })
        })
        .collect()
}

impl ShellSpec {
    fn build(self) -> Result<ShellModel, CoreError> {
        let segments = self
            .segments
            .iter()
            .enumerate()
            .map(|(i, (k, v))| segment(i, k, v))
            .collect::<Result<Vec<_>, _>>()?;
        let meridian = Meridian::new(segments)?;
        let walls = self
            .walls
            .into_iter()
            .map(wall_from_parts)
            .collect::<Result<Vec<_>, _>>()?;
        let mesh: Vec<SegmentMesh> = self
            .mesh
            .iter()
            .map(|&(n, g)| SegmentMesh::graded(n, g))
            .collect();
        let bcs = boundary_conditions(&self.bcs)?;
        let constraints = linear_constraints(&self.constraints)?;
        let overrides = self
            .overrides
            .iter()
            .map(|(n, b, c)| {
                Ok(HarmonicOverride {
                    n: *n,
                    bcs: boundary_conditions(b)?,
                    constraints: linear_constraints(c)?,
                })
            })
            .collect::<Result<Vec<_>, CoreError>>()?;
        let model = ShellModel::new(meridian, walls, &mesh, bcs, constraints)?.with_options(
            ElementOptions {
                gauss_points: self.gauss_points,
                rotary_inertia: self.rotary_inertia,
            },
        )?;
        let equilibrium = match &self.equilibrium {
            Some((n, b, c)) => Some(HarmonicOverride {
                n: *n,
                bcs: boundary_conditions(b)?,
                constraints: linear_constraints(c)?,
            }),
            None => None,
        };
        let model = model
            .with_harmonic_overrides(overrides)?
            .with_equilibrium_conditions(equilibrium)?;
        match self.loaded_zones {
            Some(flags) => model.with_loaded_zones(flags),
            None => Ok(model),
        }
    }
}

/// Node s, r, z, psi and the zone of each element, as a dict of arrays.
fn nodes_dict<'py>(
    py: Python<'py>,
    meridian: &Meridian,
    mesh: &Mesh,
) -> PyResult<Bound<'py, PyDict>> {
    let nodes = PyDict::new(py);
    let psi: Vec<f64> = mesh
        .node_s
        .iter()
        .zip(&mesh.node_segment)
        .map(|(&s, &seg)| meridian.eval_in_segment(seg, s).psi)
        .collect();
    nodes.set_item("s", PyArray1::from_slice(py, &mesh.node_s))?;
    nodes.set_item("r", PyArray1::from_slice(py, &mesh.node_r))?;
    nodes.set_item("z", PyArray1::from_slice(py, &mesh.node_z))?;
    nodes.set_item("psi", PyArray1::from_vec(py, psi))?;
    nodes.set_item("element_zone", mesh.element_zones())?;
    let element_nodes: Vec<[usize; 2]> = mesh.elements.iter().map(|e| e.nodes).collect();
    nodes.set_item("element_nodes", element_nodes)?;
    let kinks: Vec<(usize, usize, f64)> = mesh
        .kinks
        .iter()
        .map(|k| (k.before, k.after, k.angle))
        .collect();
    nodes.set_item("kinks", kinks)?;
    Ok(nodes)
}

/// shell_mesh(segments, mesh, wall_ids=None) -> nodes
///
/// Validates the meridian and its mesh (the checks a model gets before any solve) and returns
/// the nodes: a dict of s, r, z, psi and the zone (segment) of each element. `wall_ids` (one
/// per segment, equal for equal walls) splits the joints where the wall changes, as a model
/// does.
#[pyfunction]
#[pyo3(signature = (segments, mesh, wall_ids=None))]
fn shell_mesh<'py>(
    py: Python<'py>,
    segments: Vec<(String, Vec<f64>)>,
    mesh: Vec<(usize, f64)>,
    wall_ids: Option<Vec<usize>>,
) -> PyResult<Bound<'py, PyDict>> {
    let build = || -> Result<(Meridian, Mesh), CoreError> {
        let segs = segments
            .iter()
            .enumerate()
            .map(|(i, (k, v))| segment(i, k, v))
            .collect::<Result<Vec<_>, _>>()?;
        let meridian = Meridian::new(segs)?;
        let spec: Vec<SegmentMesh> = mesh
            .iter()
            .map(|&(n, g)| SegmentMesh::graded(n, g))
            .collect();
        // The joints a model splits where the wall changes (ShellModel::new), given walls.
        let ids = wall_ids.clone().unwrap_or_default();
        let mesh = Mesh::with_split_joints(&meridian, &spec, |seg| {
            ids.len() > seg && ids[seg] != ids[seg - 1]
        })?;
        Ok((meridian, mesh))
    };
    let (meridian, mesh) = build().map_err(to_pyerr)?;
    nodes_dict(py, &meridian, &mesh)
}

/// The modes of one harmonic and family, as plain Rust data (converted to a dict later).
struct HarmonicModes {
    n: u32,
    family: &'static str,
    eigenvalues: Vec<f64>,
    frequencies_hz: Vec<f64>,
    shapes: Option<Vec<Vec<f64>>>,
    dominant: Vec<&'static str>,
    shares: Vec<[f64; 3]>,
    half_waves_w: Vec<usize>,
    half_waves_v: Vec<usize>,
    n_reduced: usize,
    half_bandwidth: usize,
}

/// The prestressed state (None without a load) and one dict per (harmonic, family) row.
type ModesOut<'py> = (Option<Bound<'py, PyDict>>, Vec<Bound<'py, PyDict>>);

/// Reduced K and M as NumPy arrays and the full dof index of each row.
type MatricesOut<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Vec<usize>,
);

/// CompiledShell(segments, walls, mesh, bcs, constraints, gauss_points=8,
///     rotary_inertia=False, loaded_zones=None, harmonic_overrides=[], equilibrium_conditions=None)
///
/// A built shell-of-revolution model (meridian, walls, mesh, conditions), kept between solves so
/// that repeated calls (one harmonic at a time, a loop over pressures) pay for the validation and
/// the mesh once. Immutable; safe to share between threads. SI units.
#[pyclass(frozen, module = "tirefe._core")]
struct CompiledShell {
    model: ShellModel,
}

#[pymethods]
impl CompiledShell {
    #[new]
    #[pyo3(signature = (segments, walls, mesh, bcs, constraints, gauss_points=8,
                        rotary_inertia=false, loaded_zones=None, harmonic_overrides=Vec::new(),
                        equilibrium_conditions=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        segments: Vec<(String, Vec<f64>)>,
        walls: Vec<WallParts>,
        mesh: Vec<(usize, f64)>,
        bcs: Vec<(usize, Vec<String>)>,
        constraints: Vec<ConstraintSpec>,
        gauss_points: usize,
        rotary_inertia: bool,
        loaded_zones: Option<Vec<bool>>,
        harmonic_overrides: Vec<OverrideSpec>,
        equilibrium_conditions: Option<OverrideSpec>,
    ) -> PyResult<Self> {
        let spec = ShellSpec {
            segments,
            walls,
            mesh,
            bcs,
            constraints,
            gauss_points,
            rotary_inertia,
            loaded_zones,
            overrides: harmonic_overrides,
            equilibrium: equilibrium_conditions,
        };
        let model = detached(py, "CompiledShell", move || spec.build())?;
        Ok(Self { model })
    }

    /// nodes() -> dict of node s, r, z, psi, element_zone, element_nodes, kinks.
    fn nodes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        nodes_dict(py, &self.model.meridian, &self.model.mesh)
    }

    /// modes(harmonics, families, k, keep_shapes=True, solver="auto", pressure=0.0, omega=0.0,
    ///       equilibrium="linear", increments=10, cutbacks=8) -> (state, [dict per row])
    ///
    /// The lowest `k` modes of every (harmonic, family) pair. Families: "cos" (w, u ~ cos n
    /// theta; at n = 0 the meridional family) or "sin" (at n = 0 the torsional family). With a
    /// load, the n = 0 prestressed state is solved once and reused for every row; `state` is
    /// then a dict (static displacement, resultants per Gauss point, Newton history), else None.
    #[pyo3(signature = (harmonics, families, k, keep_shapes=true, solver="auto", pressure=0.0,
                        omega=0.0, equilibrium="linear", increments=10, cutbacks=8))]
    #[allow(clippy::too_many_arguments)]
    fn modes<'py>(
        &self,
        py: Python<'py>,
        harmonics: Vec<u32>,
        families: Vec<String>,
        k: usize,
        keep_shapes: bool,
        solver: &str,
        pressure: f64,
        omega: f64,
        equilibrium: &str,
        increments: usize,
        cutbacks: usize,
    ) -> PyResult<ModesOut<'py>> {
        let nonlinear = parse_equilibrium(equilibrium)?;
        let newton = NewtonOptions {
            increments,
            cutbacks,
            ..Default::default()
        };
        let eigen_options = EigenOptions {
            method: parse_method(solver)?,
            ..Default::default()
        };
        if harmonics.len() != families.len() {
            return Err(PyValueError::new_err(format!(
                "harmonics and families differ in length ({} and {})",
                harmonics.len(),
                families.len()
            )));
        }
        let fams = families
            .iter()
            .map(|f| parse_family(f))
            .collect::<PyResult<Vec<_>>>()?;
        let model = &self.model;
        let (prestress, history, results) = detached(py, "CompiledShell.modes", move || {
            // The prestressed state is solved once and reused for every harmonic.
            let loaded = pressure != 0.0 || omega != 0.0 || !pressure.is_finite();
            let (prestress, history) = match (loaded, nonlinear) {
                (false, _) => (None, Vec::new()),
                (true, false) => (Some(model.prestress(pressure, omega)?), Vec::new()),
                (true, true) => {
                    let eq = model.nonlinear_static(pressure, omega, &newton)?;
                    (Some(eq.prestress), eq.history)
                }
            };
            let mut out = Vec::with_capacity(harmonics.len());
            for (&n, &family) in harmonics.iter().zip(&fams) {
                let m = match &prestress {
                    Some(p) if nonlinear => {
                        model.modes_deformed(n, family, k, p, &eigen_options)?
                    }
                    Some(p) => model.modes_prestressed(n, family, k, p, &eigen_options)?,
                    None => model.modes_with(n, family, k, &eigen_options)?,
                };
                out.push(HarmonicModes {
                    n,
                    family: if family == Family::Cosine {
                        "cos"
                    } else {
                        "sin"
                    },
                    dominant: m
                        .labels
                        .iter()
                        .map(|l| match l.dominant {
                            Component::W => "w",
                            Component::U => "u",
                            Component::V => "v",
                        })
                        .collect(),
                    shares: m.labels.iter().map(|l| l.shares).collect(),
                    half_waves_w: m.labels.iter().map(|l| l.half_waves_w).collect(),
                    half_waves_v: m.labels.iter().map(|l| l.half_waves_v).collect(),
                    eigenvalues: m.eigenvalues,
                    frequencies_hz: m.frequencies_hz,
                    shapes: keep_shapes.then_some(m.shapes),
                    n_reduced: m.n_reduced,
                    half_bandwidth: m.half_bandwidth,
                });
            }
            Ok((prestress, history, out))
        })?;
        let state = match prestress {
            None => None,
            Some(p) => {
                let d = PyDict::new(py);
                d.set_item(
                    "static_displacement",
                    PyArray1::from_vec(py, p.displacement),
                )?;
                let column = |f: fn(&crate::shell::StressResultants) -> f64| -> Vec<f64> {
                    p.resultants.iter().map(f).collect()
                };
                d.set_item("gauss_points", p.gauss_points)?;
                d.set_item("n_s", PyArray1::from_vec(py, column(|r| r.n_s)))?;
                d.set_item("n_theta", PyArray1::from_vec(py, column(|r| r.n_th)))?;
                d.set_item("m_s", PyArray1::from_vec(py, column(|r| r.m_s)))?;
                d.set_item("m_theta", PyArray1::from_vec(py, column(|r| r.m_th)))?;
                let rows: Vec<(f64, usize, Vec<f64>)> = history
                    .into_iter()
                    .map(|h| {
                        let scale = if h.load_norm > 0.0 { h.load_norm } else { 1.0 };
                        let rel = h.residuals.iter().map(|r| r / scale).collect();
                        (h.load_factor, h.iterations, rel)
                    })
                    .collect();
                d.set_item("history", rows)?;
                Some(d)
            }
        };
        let mut dicts = Vec::with_capacity(results.len());
        for r in results {
            let d = PyDict::new(py);
            d.set_item("n", r.n)?;
            d.set_item("family", r.family)?;
            d.set_item("eigenvalues", PyArray1::from_vec(py, r.eigenvalues))?;
            d.set_item("frequencies_hz", PyArray1::from_vec(py, r.frequencies_hz))?;
            match r.shapes {
                Some(shapes) => d.set_item("shapes", PyArray2::from_vec2(py, &shapes)?)?,
                None => d.set_item("shapes", py.None())?,
            }
            d.set_item("dominant", r.dominant)?;
            let shares: Vec<Vec<f64>> = r.shares.iter().map(|s| s.to_vec()).collect();
            d.set_item("shares", PyArray2::from_vec2(py, &shares)?)?;
            d.set_item("half_waves_w", r.half_waves_w)?;
            d.set_item("half_waves_v", r.half_waves_v)?;
            d.set_item("n_reduced", r.n_reduced)?;
            d.set_item("half_bandwidth", r.half_bandwidth)?;
            dicts.push(d);
        }
        Ok((state, dicts))
    }

    /// matrices(n, family, pressure=0.0, omega=0.0, equilibrium="linear", increments=10,
    ///          cutbacks=8) -> (K, M, free)
    ///
    /// The reduced K and M of harmonic `n` as the eigen-solve sees them (dense) and the full dof
    /// index of each row; with a load, K is the stiffness about the prestressed state.
    #[pyo3(signature = (n, family, pressure=0.0, omega=0.0, equilibrium="linear",
                        increments=10, cutbacks=8))]
    #[allow(clippy::too_many_arguments)]
    fn matrices<'py>(
        &self,
        py: Python<'py>,
        n: u32,
        family: &str,
        pressure: f64,
        omega: f64,
        equilibrium: &str,
        increments: usize,
        cutbacks: usize,
    ) -> PyResult<MatricesOut<'py>> {
        let family = parse_family(family)?;
        let nonlinear = parse_equilibrium(equilibrium)?;
        let newton = NewtonOptions {
            increments,
            cutbacks,
            ..Default::default()
        };
        let model = &self.model;
        let (k, m, free) = detached(py, "CompiledShell.matrices", move || {
            let h = Harmonic { n, family };
            let loaded = pressure != 0.0 || omega != 0.0 || !pressure.is_finite();
            let (k, m, red) = match (loaded, nonlinear) {
                (false, _) => model.reduced_matrices(h)?,
                (true, false) => {
                    let p = model.prestress(pressure, omega)?;
                    model.prestressed_matrices(h, &p, Default::default())?
                }
                (true, true) => {
                    let eq = model.nonlinear_static(pressure, omega, &newton)?;
                    model.deformed_matrices(h, &eq.prestress)?
                }
            };
            Ok((k, m, red.free_dofs().to_vec()))
        })?;
        Ok((mat_to_numpy(py, &k)?, mat_to_numpy(py, &m)?, free))
    }
}

/// One model of [`shell_sweep`]: the arguments of [`CompiledShell`]'s constructor:
/// segments, walls, mesh, bcs, constraints, gauss_points, rotary_inertia, loaded_zones,
/// harmonic_overrides, equilibrium_conditions.
type SweepModelSpec = (
    Vec<(String, Vec<f64>)>,
    Vec<WallParts>,
    Vec<(usize, f64)>,
    Vec<BcSpec>,
    Vec<ConstraintSpec>,
    usize,
    bool,
    Option<Vec<bool>>,
    Vec<OverrideSpec>,
    Option<OverrideSpec>,
);

/// "linear" or "nonlinear" equilibrium: is it nonlinear?
fn parse_equilibrium(equilibrium: &str) -> PyResult<bool> {
    match equilibrium {
        "linear" => Ok(false),
        "nonlinear" => Ok(true),
        other => Err(PyValueError::new_err(format!(
            "equilibrium = {other:?} must be 'linear' or 'nonlinear'"
        ))),
    }
}

fn parse_method(solver: &str) -> PyResult<Method> {
    match solver {
        "auto" => Ok(Method::Auto),
        "dense" => Ok(Method::Dense),
        "shift_invert" => Ok(Method::ShiftInvert),
        other => Err(PyValueError::new_err(format!(
            "solver = {other:?} must be 'auto', 'dense' or 'shift_invert'"
        ))),
    }
}

/// shell_sweep(models, cases, tasks, k, threads=0, keep_shapes=False, solver="auto",
///             equilibrium="linear", increments=10, cutbacks=8) -> dict
///
/// The lowest `k` modes of every (model, load case, row) at once ([`crate::shell::sweep`]).
/// `models`: a list of model specs, each the tuple (segments, walls, mesh, bcs, constraints,
/// gauss_points, rotary_inertia, loaded_zones, harmonic_overrides, equilibrium_conditions)
/// (the `CompiledShell`
/// arguments of the same names); `cases`: a list of (pressure Pa, omega rad/s); `tasks`: a list
/// of (n, "cos" | "sin") rows. For every (model, case) the n = 0 equilibrium (linear or
/// nonlinear, none when pressure = omega = 0) is solved once, then every row; both stages run
/// in parallel in a rayon pool of `threads` threads (0: one per CPU) without the GIL. The
/// results do not depend on `threads`, bit for bit.
///
/// Returns a dict of NumPy arrays: "eigenvalues" and "frequencies_hz" (float64), "dominant"
/// (int8: 0 = w, 1 = u, 2 = v), "mw", "mv" (int64), all shaped (models, cases, rows, k);
/// "n_dof" (int64, per model); "shapes" shaped (models, cases, rows, k, max dof) (NaN past a
/// smaller model's dof) when `keep_shapes`, else None. A failing equilibrium or eigen-solve
/// raises ValueError (ConvergenceError for a solver that did not converge) naming the model
/// index, the case and the row.
#[pyfunction]
#[pyo3(signature = (models, cases, tasks, k, threads=0, keep_shapes=false, solver="auto",
                    equilibrium="linear", increments=10, cutbacks=8))]
#[allow(clippy::too_many_arguments)]
fn shell_sweep<'py>(
    py: Python<'py>,
    models: Vec<SweepModelSpec>,
    cases: Vec<(f64, f64)>,
    tasks: Vec<(u32, String)>,
    k: usize,
    threads: usize,
    keep_shapes: bool,
    solver: &str,
    equilibrium: &str,
    increments: usize,
    cutbacks: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let nonlinear = parse_equilibrium(equilibrium)?;
    let opts = SweepOptions {
        k,
        threads,
        keep_shapes,
        eigen: EigenOptions {
            method: parse_method(solver)?,
            ..Default::default()
        },
        nonlinear,
        newton: NewtonOptions {
            increments,
            cutbacks,
            ..Default::default()
        },
    };
    let harmonics = tasks
        .iter()
        .map(|(n, f)| {
            Ok(Harmonic {
                n: *n,
                family: parse_family(f)?,
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    let specs: Vec<ShellSpec> = models
        .into_iter()
        .map(
            |(
                segments,
                walls,
                mesh,
                bcs,
                constraints,
                gauss_points,
                rotary_inertia,
                loaded_zones,
                overrides,
                equilibrium,
            )| {
                ShellSpec {
                    segments,
                    walls,
                    mesh,
                    bcs,
                    constraints,
                    gauss_points,
                    rotary_inertia,
                    loaded_zones,
                    overrides,
                    equilibrium,
                }
            },
        )
        .collect();
    let built = detached(py, "shell_sweep", move || {
        let mut models = Vec::with_capacity(specs.len());
        for (i, spec) in specs.into_iter().enumerate() {
            // A bad spec is reported with its index (the same wrapper as a failed solve).
            models.push(spec.build().map_err(|e| CoreError::SweepFailed {
                model: i,
                pressure: f64::NAN,
                omega: f64::NAN,
                task: "the model build".into(),
                source: Box::new(e),
            })?);
        }
        crate::shell::sweep(&models, &cases, &harmonics, &opts)
    })?;
    let d = PyDict::new(py);
    let dims = built.dims.to_vec();
    let shaped_f = |v: Vec<f64>, dims: &[usize]| PyArray1::from_vec(py, v).reshape(IxDyn(dims));
    d.set_item("eigenvalues", shaped_f(built.eigenvalues, &dims)?)?;
    d.set_item("frequencies_hz", shaped_f(built.frequencies_hz, &dims)?)?;
    let dominant: Vec<i8> = built.dominant.iter().map(|&c| c as i8).collect();
    d.set_item(
        "dominant",
        PyArray1::from_vec(py, dominant).reshape(IxDyn(&dims))?,
    )?;
    for (name, v) in [("mw", built.mw), ("mv", built.mv)] {
        let v: Vec<i64> = v.into_iter().map(i64::from).collect();
        d.set_item(name, PyArray1::from_vec(py, v).reshape(IxDyn(&dims))?)?;
    }
    let n_dof: Vec<i64> = built.n_dof.iter().map(|&n| n as i64).collect();
    let max_dof = built.n_dof.iter().copied().max().unwrap_or(0);
    d.set_item("n_dof", PyArray1::from_vec(py, n_dof))?;
    match built.shapes {
        Some(s) => {
            let mut sd = dims.clone();
            sd.push(max_dof);
            d.set_item("shapes", shaped_f(s, &sd)?)?
        }
        None => d.set_item("shapes", py.None())?,
    }
    Ok(d)
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ConvergenceError", m.py().get_type::<ConvergenceError>())?;
    m.add_function(wrap_pyfunction!(generalized_eigh, m)?)?;
    m.add_function(wrap_pyfunction!(laminate, m)?)?;
    m.add_function(wrap_pyfunction!(check_wall, m)?)?;
    m.add_class::<CompiledShell>()?;
    m.add_function(wrap_pyfunction!(shell_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(shell_sweep, m)?)?;
    Ok(())
}
