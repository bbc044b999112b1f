"""The paper's closed forms (2.15)-(2.37) against the matrix forms, over random parameters.

Agreement to 1e-10 relative (issue 2): both are exact, so only round-off separates them.
"""

import numpy as np
import pytest

from tirefe import RingParameters
from tirefe import ring_closed_form as cf

RTOL = 1e-10


def random_rings(count, seed):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        R, b = rng.uniform(0.2, 0.5), rng.uniform(0.08, 0.25)
        rho_h = rng.uniform(5.0, 100.0)
        yield RingParameters(
            R=R,
            b=b,
            rho_h=rho_h,
            D=10 ** rng.uniform(0, 3),
            K=10 ** rng.uniform(6, 8),
            k_w=10 ** rng.uniform(5, 8),
            k_v=10 ** rng.uniform(5, 8),
            N=10 ** rng.uniform(3, 5.5),
            M=rng.uniform(2.0, 30.0),
        )


@pytest.mark.parametrize("pretension", ["consistent", "paper"])
def test_fixed_wheel_roots_and_ratios(pretension):
    for ring in random_rings(40, 1):
        for n in range(0, 16):
            modes = sorted(ring.modes(n, pretension=pretension), key=lambda m: m.omega2)
            om2 = cf.fixed_wheel_omega2(ring, n, pretension)
            scale = om2[1]
            for m, w2 in zip(modes, om2):
                assert abs(m.omega2 - w2) <= RTOL * scale
                if n >= 1:
                    r1, r2 = cf.fixed_wheel_amplitude_ratios(ring, n, m.omega2, pretension)
                    assert r1 == pytest.approx(m.A / m.B, rel=RTOL)
                    assert r2 == pytest.approx(m.A / m.B, rel=RTOL)


@pytest.mark.parametrize("pretension", ["consistent", "paper"])
def test_n1_phi0_is_the_general_form(pretension):
    for ring in random_rings(20, 2):
        c = cf.characteristic_coefficients(ring, 1, pretension)
        p = cf.n1_phi0_coefficients(ring, pretension)
        assert p == pytest.approx(c, rel=RTOL)


@pytest.mark.parametrize("pretension", ["consistent", "paper"])
def test_movable_wheel_cubic_and_ratios(pretension):
    for ring in random_rings(40, 3):
        sin = [
            m
            for m in ring.modes(1, wheel="movable", pretension=pretension)
            if m.orientation == "sin"
        ]
        om2 = cf.movable_wheel_omega2(ring, pretension)
        scale = om2[-1]
        for m, w2 in zip(sin, om2):
            assert abs(m.omega2 - w2) <= RTOL * scale
        for m in sin[1:] if pretension == "consistent" else sin:
            first, second, y_over_b = cf.movable_wheel_amplitude_ratios(ring, m.omega2, pretension)
            assert first == pytest.approx(m.A / m.B, rel=RTOL)
            assert second == pytest.approx(m.A / m.B, rel=RTOL)
            assert y_over_b == pytest.approx(m.Y / m.B, rel=RTOL)
        if pretension == "consistent":
            assert cf.cubic_coefficients(ring, pretension)[2] == 0.0
