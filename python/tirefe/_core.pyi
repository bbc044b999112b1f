"""Type stubs of the Rust extension ``tirefe._core`` (hand-written, matching rust/python.rs)."""

import numpy as np
import numpy.typing as npt

__version__: str

class ConvergenceError(RuntimeError):
    """A solver of the tirefe core did not converge."""

def generalized_eigh(
    k: npt.NDArray[np.float64], m: npt.NDArray[np.float64]
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """All eigenpairs of K x = lambda M x (K symmetric, M symmetric positive definite).

    Returns the eigenvalues ascending and the M-orthonormal eigenvectors as columns.
    Raises ValueError for bad input (shape, NaN/inf, asymmetry, M not positive definite).
    """

Nodes = dict[str, npt.NDArray[np.float64] | list[int]]
WallParts = tuple[list[list[float]], list[list[float]], list[list[float]], list[float]]

def laminate(
    plies: list[tuple[float, float, float, float, float, float, float]],
    drop_coupling: bool = False,
) -> tuple[WallParts, float]:
    """Classical lamination theory: ((A, B, D, [I0, I1, I2]), dropped) from plies
    (E1, E2, G12, nu12, thickness, angle, density), inner surface first. SI units. With
    drop_coupling the 16/26 terms are zeroed and dropped is the largest relative to the
    diagonal."""

def check_wall(
    a: list[list[float]], b: list[list[float]], d: list[list[float]], mass: list[float]
) -> None:
    """Validate a wall; raises ValueError naming the problem."""

def shell_mesh(
    segments: list[tuple[str, list[float]]],
    mesh: list[tuple[int, float]],
    wall_ids: list[int] | None = None,
) -> Nodes:
    """Validate a meridian and its mesh; the nodes (s, r, z, psi, element_zone). Segments:
    ("line", [r0, z0, r1, z1]), ("arc", [r0, z0, r1, z1, rc, zc, ccw]) or
    ("spline", [psi_start, psi_end, r0, z0, r1, z1, ...]) (NaN angle: a free end)."""

class CompiledShell:
    """A built shell-of-revolution model, kept between solves (immutable, thread-safe)."""

    def __init__(
        self,
        segments: list[tuple[str, list[float]]],
        walls: list[WallParts],
        mesh: list[tuple[int, float]],
        bcs: list[tuple[int, list[str]]],
        constraints: list[tuple[int, str, list[tuple[int, str, float]]]],
        gauss_points: int = 8,
        rotary_inertia: bool = False,
        loaded_zones: list[bool] | None = None,
        harmonic_overrides: list[tuple[int, list[tuple[int, list[str]]], list[object]]] = ...,
        equilibrium_conditions: tuple[int, list[tuple[int, list[str]]], list[object]] | None = None,
    ) -> None: ...
    def nodes(self) -> Nodes:
        """Node s, r, z, psi, element_zone, element_nodes and kinks."""
    def modes(
        self,
        harmonics: list[int],
        families: list[str],
        k: int,
        keep_shapes: bool = True,
        solver: str = "auto",
        pressure: float = 0.0,
        omega: float = 0.0,
        equilibrium: str = "linear",
        increments: int = 10,
        cutbacks: int = 8,
    ) -> tuple[dict[str, object] | None, list[dict[str, object]]]:
        """The prestressed state (None unloaded) and the lowest k modes of each row."""
    def matrices(
        self,
        n: int,
        family: str,
        pressure: float = 0.0,
        omega: float = 0.0,
        equilibrium: str = "linear",
        increments: int = 10,
        cutbacks: int = 8,
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], list[int]]:
        """Reduced stiffness and mass matrices of one harmonic, and the full dof of each row."""

SweepModelSpec = tuple[
    list[tuple[str, list[float]]],  # segments
    list[WallParts],  # walls
    list[tuple[int, float]],  # mesh
    list[tuple[int, list[str]]],  # bcs
    list[tuple[int, str, list[tuple[int, str, float]]]],  # constraints
    int,  # gauss_points
    bool,  # rotary_inertia
    list[bool] | None,  # loaded_zones
    list[tuple[int, list[tuple[int, list[str]]], list[object]]],  # harmonic_overrides
    tuple[int, list[tuple[int, list[str]]], list[object]] | None,  # equilibrium_conditions
]

def shell_sweep(
    models: list[SweepModelSpec],
    cases: list[tuple[float, float]],
    tasks: list[tuple[int, str]],
    k: int,
    threads: int = 0,
    keep_shapes: bool = False,
    solver: str = "auto",
    equilibrium: str = "linear",
    increments: int = 10,
    cutbacks: int = 8,
) -> dict[str, npt.NDArray[np.generic] | None]:
    """The lowest k modes of every (model, (pressure, omega) case, (n, family) row).

    The equilibrium of each (model, case) is solved once; equilibria and eigen-solves run in
    parallel in a rayon pool of ``threads`` threads (0: one per CPU), the result independent of
    ``threads`` bit for bit. Returns ``eigenvalues``, ``frequencies_hz`` (float64),
    ``dominant`` (int8, 0 = w, 1 = u, 2 = v), ``mw``, ``mv`` (int64), all shaped
    (models, cases, rows, k); ``n_dof`` (per model); ``shapes`` (models, cases, rows, k,
    max dof; NaN past a smaller model's dof) or None. A failed solve raises ValueError
    (ConvergenceError for a solver that did not converge) naming the model, case and row.
    """
