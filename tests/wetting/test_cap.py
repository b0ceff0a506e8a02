"""Tier cap: closed forms against an independent high-precision evaluation and the reference table."""

import math

import numpy as np
import pytest

from mixwet.errors import InputError
from mixwet.wetting.cap import cap_angle_from_base, cap_from_base, cap_geometry, solve_cap
from mixwet.wetting.scene import Scene

mpmath = pytest.importorskip("mpmath")

THETAS = [1e-6, 1e-3, 0.5, 1.0, 10.0, 30.0, 60.0, 89.999, 90.0, 120.0, 150.0, 179.0, 179.5,
          179.999, 180 - 1e-6]


def _mp_cap(V, theta_deg):
    """Independent reference: the textbook cos-theta forms evaluated with 60 digits
    (V = pi R^3 (1 - cos)^2 (2 + cos) / 3, a = R sin, h = R (1 - cos), A_lv = 2 pi R h)."""
    mpmath.mp.dps = 60
    th = mpmath.radians(mpmath.mpf(theta_deg))
    c = mpmath.cos(th)
    R = mpmath.cbrt(3 * mpmath.mpf(V) / (mpmath.pi * (1 - c) ** 2 * (2 + c)))
    a, h = R * mpmath.sin(th), R * (1 - c)
    A_lv = 2 * mpmath.pi * R * h
    E = A_lv - c * mpmath.pi * a * a
    zmom = mpmath.pi * h ** 3 * (4 * R - h) / 12
    return {"base_radius": a, "height": h, "radius_of_curvature": R, "lv_area": A_lv,
            "contact_area": mpmath.pi * a * a, "surface_energy_per_tension": E, "z_moment": zmom}


@pytest.mark.parametrize("theta", THETAS)
def test_cap_closed_forms_match_60_digit_reference(theta):
    # 1e-12 relative: closed forms in tan(theta/2), round-off only (a few ulp per operation).
    g = cap_geometry(2.5e-9, theta)
    ref = _mp_cap(2.5e-9, theta)
    for k, v in ref.items():
        assert float(g[k]) == pytest.approx(float(v), rel=1e-12), k


def test_cap_vectorised_equals_scalar():
    th = np.array(THETAS)
    g = cap_geometry(np.full_like(th, 1e-9), th)
    for i, t in enumerate(THETAS):
        assert g["base_radius"][i] == cap_geometry(1e-9, t)["base_radius"]


# Values from /work/shared/reference/surface-evolver.md, axisymmetric table, rows c = 0
# (V = 1, gamma = 1; 10 significant digits, so compared to 1e-10 relative = the printed precision).
REF_C0 = [(30, 1.3238907526, 0.3547354580, 5.9015571037, 1.1330240030),
          (90, 0.7815926418, 0.7815926418, 3.8383165854, 3.8383165854),
          (150, 0.3115164526, 1.1625952284, 4.5511315488, 4.8151549866)]


@pytest.mark.parametrize("theta,a,h,alv,E", REF_C0)
def test_cap_matches_reference_table(theta, a, h, alv, E):
    r = solve_cap(Scene(volume=1.0, surface_tension=1.0, contact_angle=theta))
    assert r.base_radius == pytest.approx(a, rel=1e-10)
    assert r.height == pytest.approx(h, rel=1e-10)
    assert r.lv_area == pytest.approx(alv, rel=1e-10)
    assert r.energy == pytest.approx(E, rel=1e-10)
    assert r.volume == pytest.approx(1.0, rel=1e-14)


def test_cap_angle_from_base_round_trip():
    th = np.array(THETAS)
    g = cap_geometry(1e-9, th)
    back = cap_angle_from_base(1e-9, g["base_radius"])
    # 1e-12 relative in theta except where theta itself is tiny / near 180: cubic root form is
    # well conditioned in t = tan(theta/2); near 180 deg d(theta)/dt -> 0 so theta is even better.
    np.testing.assert_allclose(back, th, rtol=1e-12)


def test_cap_from_base_inverts_geometry():
    g = cap_from_base(1e-3, 45.0)
    g2 = cap_geometry(g["volume"], 45.0)
    assert float(g2["base_radius"]) == pytest.approx(1e-3, rel=1e-14)


def test_cap_outline_ends_and_sphere():
    r = solve_cap(Scene(volume=1e-9, surface_tension=0.07, contact_angle=120.0))
    p = r.profile
    assert p[0, 0] == pytest.approx(r.base_radius) and p[0, 1] == 0.0
    assert p[-1, 0] == 0.0 and p[-1, 1] == pytest.approx(r.height)
    R = r.extra["radius_of_curvature"]
    dist = np.hypot(p[:, 0], p[:, 1] - (r.height - R))
    np.testing.assert_allclose(dist, R, rtol=1e-12)  # every point on the sphere, round-off level


def test_cap_pressure_is_laplace():
    r = solve_cap(Scene(volume=1e-9, surface_tension=0.05, contact_angle=70.0))
    assert r.pressure == pytest.approx(2 * 0.05 / r.extra["radius_of_curvature"], rel=1e-15)


@pytest.mark.parametrize("bad", [dict(volume=0.0), dict(volume=-1.0), dict(contact_angle=0.0),
                                 dict(contact_angle=180.0), dict(contact_angle=float("nan")),
                                 dict(surface_tension=-0.01), dict(density=-1.0)])
def test_bad_input_raises(bad):
    kw = dict(volume=1e-9, surface_tension=0.02, contact_angle=30.0)
    kw.update(bad)
    with pytest.raises(InputError) as e:
        Scene(**kw)
    assert next(iter(bad)) in str(e.value)


def test_cap_geometry_bad_theta():
    with pytest.raises(InputError, match="theta_deg"):
        cap_geometry(1.0, [30.0, 180.0])


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@settings(max_examples=300, deadline=None)
@given(theta=st.floats(1e-6, 180 - 1e-6), logV=st.floats(-18, -3))
def test_cap_identities_hold_everywhere(theta, logV):
    V = 10.0 ** logV
    g = cap_geometry(V, theta)
    a, h, R = float(g["base_radius"]), float(g["height"]), float(g["radius_of_curvature"])
    # volume of a cap from a and h (pi h (3 a^2 + h^2) / 6): round-off only
    assert math.pi * h * (3 * a * a + h * h) / 6 == pytest.approx(V, rel=1e-13)
    assert (a * a + h * h) / (2 * h) == pytest.approx(R, rel=1e-13)   # sphere through the rim
    # inverse round trip through cbrt and sinh(asinh(k/2)/3): a few more roundings than the
    # forward forms, so 1e-11 (the issue asks 1e-10 for round trips)
    assert cap_angle_from_base(V, a) == pytest.approx(theta, rel=1e-11)
