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
) -> WallParts:
    """Classical lamination theory: (A, B, D, [I0, I1, I2]) from plies
    (E1, E2, G12, nu12, thickness, angle, density), inner surface first. SI units."""

def check_wall(
    a: list[list[float]], b: list[list[float]], d: list[list[float]], mass: list[float]
) -> None:
    """Validate a wall; raises ValueError naming the problem."""

def shell_mesh(segments: list[tuple[str, list[float]]], mesh: list[tuple[int, float]]) -> Nodes:
    """Validate a meridian and its mesh; the nodes (s, r, z, psi, element_zone)."""

def shell_modes(
    segments: list[tuple[str, list[float]]],
    walls: list[WallParts],
    mesh: list[tuple[int, float]],
    bcs: list[tuple[int, list[str]]],
    constraints: list[tuple[int, str, list[tuple[int, str, float]]]],
    harmonics: list[int],
    families: list[str],
    k: int,
    gauss_points: int = 8,
    rotary_inertia: bool = False,
    keep_shapes: bool = True,
    solver: str = "auto",
    pressure: float = 0.0,
    omega: float = 0.0,
    equilibrium: str = "linear",
    increments: int = 10,
    loaded_zones: list[bool] | None = None,
    harmonic_overrides: list[tuple[int, list[tuple[int, list[str]]], list[object]]] = ...,
) -> tuple[Nodes, list[dict[str, object]]]:
    """The lowest k modes of each (harmonic, family) of a linear shell-of-revolution model."""

def shell_matrices(
    segments: list[tuple[str, list[float]]],
    walls: list[WallParts],
    mesh: list[tuple[int, float]],
    bcs: list[tuple[int, list[str]]],
    constraints: list[tuple[int, str, list[tuple[int, str, float]]]],
    n: int,
    family: str,
    gauss_points: int = 8,
    rotary_inertia: bool = False,
    harmonic_overrides: list[tuple[int, list[tuple[int, list[str]]], list[object]]] = ...,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], list[int]]:
    """Reduced stiffness and mass matrices of one harmonic, and the full dof of each row."""
