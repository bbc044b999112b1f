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
