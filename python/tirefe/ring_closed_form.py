"""The paper's closed-form solutions of the ring model, equations (2.15)-(2.37).

These are written as the paper writes them, in the physical parameters, and serve as an
independent check of the matrix forms in :mod:`tirefe.ring` (the tests compare the two to 1e-10).
``pretension="consistent"`` replaces ``n^2 N`` by ``(n^2 - 1) N`` in the radial stiffness, which
is the only change the consistent form makes (see :mod:`tirefe.ring`). SI units; angular
frequencies squared in (rad/s)^2.

The printed cubic coefficients (2.34)-(2.36) are unreadable in the OCR of the paper; the ones here
are derived from the determinant of the 3x3 pencil. The first amplitude ratio (2.37a) reads
``k_v beta`` in the OCR where the derivation from the first equation gives ``k_w beta``; the
second form (2.37b) is as printed. Both are implemented as derived.
"""

from __future__ import annotations

import math

import numpy as np

from . import _validation as check
from .ring import PRETENSIONS, RingParameters


def _s(p: RingParameters, n: int, pretension: str) -> float:
    """The pretension's share of the radial stiffness, per unit area."""
    check.choice("pretension", pretension, PRETENSIONS)
    nn = n * n if pretension == "paper" else n * n - 1
    return nn * p.N / p.R**2


def characteristic_coefficients(
    p: RingParameters, n: int, pretension: str = "consistent"
) -> tuple[float, float]:
    """``(c1, c2)`` of ``omega^4 + c1 omega^2 + c2 = 0``, the paper's (2.15)-(2.17)."""
    n = check.harmonic("n", n)
    d, k, s = p.D / p.R**4, p.K / p.R**2, _s(p, n, pretension)
    rh = p.rho_h
    c1 = -((n**2 + 1) * (n**2 * d + k) + s + p.k_w + p.k_v) / rh
    c2 = (
        n**2 * (n**2 - 1) ** 2 * d * k
        + n**2 * (p.k_w + s) * (d + k)
        + p.k_v * (n**4 * d + k + s)
        + p.k_w * p.k_v
    ) / rh**2
    return c1, c2


def fixed_wheel_omega2(p: RingParameters, n: int, pretension: str = "consistent") -> np.ndarray:
    """The two roots ``omega_n^2`` of (2.15), ascending: the paper's (2.18)."""
    c1, c2 = characteristic_coefficients(p, n, pretension)
    root = math.sqrt(max(c1 * c1 - 4.0 * c2, 0.0))
    return np.array([0.5 * (-c1 - root), 0.5 * (-c1 + root)])


def fixed_wheel_amplitude_ratios(
    p: RingParameters, n: int, omega2: float, pretension: str = "consistent"
) -> tuple[float, float]:
    """``A/B`` from the first and from the second row of (2.14): the paper's (2.19a, b).

    For n = 1 these are the paper's (2.25a, b). The two agree at a root of (2.15).
    """
    n = check.harmonic("n", n)
    d, k, s = p.D / p.R**4, p.K / p.R**2, _s(p, n, pretension)
    k12 = n**3 * d + n * k
    first = k12 / (p.rho_h * omega2 - (n**4 * d + k + s + p.k_w))
    second = (p.rho_h * omega2 - n**2 * (d + k) - p.k_v) / k12
    return first, second


def n1_phi0_coefficients(p: RingParameters, pretension: str = "consistent") -> tuple[float, float]:
    """``(p1, p2)`` of ``omega^4 + p1 omega^2 + p2 = 0`` for n = 1, phi = 0: the paper's
    (2.21)-(2.23), written as printed (a special case of (2.16)-(2.17))."""
    a = p.D / p.R**4 + p.K / p.R**2
    s = _s(p, 1, pretension)
    rh = p.rho_h
    p1 = -(2.0 * a + s + p.k_w + p.k_v) / rh
    p2 = ((p.k_w + p.k_v + s) * a + p.k_v * s + p.k_w * p.k_v) / rh**2
    return p1, p2


def cubic_coefficients(
    p: RingParameters, pretension: str = "consistent"
) -> tuple[float, float, float]:
    """``(q1, q2, q3)`` of ``omega^6 + q1 omega^4 + q2 omega^2 + q3 = 0``, the paper's (2.33):
    n = 1, phi = pi/2, movable wheel of mass ``M``.

    Derived from the pencil ``K - omega^2 diag(rho_h, rho_h, M/(pi R b))``:
    ``q1 = -(2a + s + k_w + k_v)/rho_h - (k_w + k_v)/m``,
    ``q2 = [a (s + k_w + k_v) + k_v (s + k_w)]/rho_h^2
    + [(2a + s + k_w + k_v)(k_w + k_v) - k_w^2 - k_v^2]/(rho_h m)``,
    ``q3 = -s [a (k_w + k_v) + k_w k_v]/(rho_h^2 m)``, with ``a = D/R^4 + K/R^2``,
    ``m = M/(pi R b)`` and ``s`` the pretension's share (``N/R^2`` in the paper's form, 0 in the
    consistent one, where the rigid translation makes ``q3`` vanish).
    """
    if p.M is None:
        raise ValueError("M is None: the cubic (2.33) needs the wheel mass M (kg)")
    a = p.D / p.R**4 + p.K / p.R**2
    s = _s(p, 1, pretension) if pretension == "paper" else 0.0
    kw, kv, rh = p.k_w, p.k_v, p.rho_h
    m = p.M / (math.pi * p.R * p.b)
    q1 = -(2.0 * a + s + kw + kv) / rh - (kw + kv) / m
    q2 = (a * (s + kw + kv) + kv * (s + kw)) / rh**2 + (
        (2.0 * a + s + kw + kv) * (kw + kv) - kw**2 - kv**2
    ) / (rh * m)
    q3 = -s * (a * (kw + kv) + kw * kv) / (rh**2 * m)
    return q1, q2, q3


def movable_wheel_omega2(p: RingParameters, pretension: str = "consistent") -> np.ndarray:
    """The three roots of the cubic (2.33), ascending (the smallest is 0 in the consistent form)."""
    q1, q2, q3 = cubic_coefficients(p, pretension)
    roots = np.roots([1.0, q1, q2, q3])
    return np.sort(np.real(roots))


def wheel_coupling(p: RingParameters, omega2: float) -> tuple[float, float]:
    """``(alpha, beta)`` of ``Y = alpha A - beta B``, the paper's (2.26)-(2.28)."""
    if p.M is None:
        raise ValueError("M is None: the wheel coupling needs the wheel mass M (kg)")
    prb = math.pi * p.R * p.b
    den = prb * (p.k_w + p.k_v) - omega2 * p.M
    return prb * p.k_w / den, prb * p.k_v / den


def movable_wheel_amplitude_ratios(
    p: RingParameters, omega2: float, pretension: str = "consistent"
) -> tuple[float, float, float]:
    """``(A/B from the first row, A/B from the second row, Y/B)``: the paper's (2.37a-c)."""
    alpha, beta = wheel_coupling(p, omega2)
    a = p.D / p.R**4 + p.K / p.R**2
    s = _s(p, 1, pretension) if pretension == "paper" else 0.0
    rh = p.rho_h
    first = (a + p.k_w * beta) / (rh * omega2 - a - s - p.k_w * (1.0 - alpha))
    second = (rh * omega2 - a - p.k_v * (1.0 - beta)) / (a + p.k_v * alpha)
    return first, second, alpha * second - beta
