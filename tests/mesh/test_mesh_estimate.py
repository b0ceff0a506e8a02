"""The mesh tier's error estimate bounds the true error of every reported quantity.

References: the exact spherical cap (mixwet.wetting.cap.cap_geometry, closed form) without
gravity, and the axisymmetric Young-Laplace solution (mixwet.wetting.axisym.solve_axisym at
tol 1e-11, i.e. 1e-6 of the smallest tolerance checked here) with gravity.
"""

import math

import pytest

from mixwet.wetting.axisym import solve_axisym
from mixwet.wetting.cap import cap_geometry
from mixwet.wetting.mesh import solve_mesh
from mixwet.wetting.scene import Scene

FIELDS = ("base_diameter", "height", "lv_area", "contact_area", "energy", "pressure")
GAMMA = 0.072   # N/m, water-like; SI scene so that the scaling is exercised too


def _cap_reference(volume, theta):
    g = cap_geometry(volume, theta)
    return {"base_diameter": float(g["base_diameter"]), "height": float(g["height"]),
            "lv_area": float(g["lv_area"]), "contact_area": float(g["contact_area"]),
            "energy": GAMMA * float(g["surface_energy_per_tension"]),
            "pressure": 2.0 * GAMMA / float(g["radius_of_curvature"])}


def _worst_error(r, ref):
    return max(abs(getattr(r, k) / ref[k] - 1.0) for k in FIELDS)


@pytest.mark.parametrize("theta", [30.0, 60.0, 90.0, 120.0])
@pytest.mark.parametrize("volume", [1e-9, 8e-9])
def test_estimate_bounds_error_exact_cap(theta, volume):
    # Bo = 0 (no gravity): the exact cap is the answer for every volume
    sc = Scene(volume=volume, surface_tension=GAMMA, contact_angle=theta)
    r = solve_mesh(sc, tol=1e-4)
    err = _worst_error(r, _cap_reference(volume, theta))
    assert r.converged and r.error_estimate <= 1e-4
    assert err <= r.error_estimate, (err, r.error_estimate)


@pytest.mark.parametrize("theta, tol", [(30.0, 1e-5), (90.0, 1e-5)])
def test_estimate_bounds_error_exact_cap_tight(theta, tol):
    # the cases the stress grid found optimistic (1 uL, Bo = 0, tol 1e-5)
    sc = Scene(volume=1e-9, surface_tension=GAMMA, contact_angle=theta)
    r = solve_mesh(sc, tol=tol)
    err = _worst_error(r, _cap_reference(1e-9, theta))
    assert r.converged and err <= r.error_estimate <= tol, (err, r.error_estimate)


@pytest.mark.parametrize("theta", [30.0, 60.0, 90.0, 120.0])
@pytest.mark.parametrize("volume", [1.0, 2.0])
def test_estimate_bounds_error_gravity(theta, volume):
    # rho g / gamma = 1 in scaled units: Bo = 1 at V = 1, Bo = 2^(2/3) at V = 2
    sc = Scene(volume=volume, surface_tension=1.0, contact_angle=theta, density=1.0, gravity=1.0)
    ax = solve_axisym(sc, tol=1e-11)
    ref = {k: getattr(ax, k) for k in FIELDS}
    r = solve_mesh(sc, tol=1e-4)
    err = _worst_error(r, ref)
    assert r.converged and r.error_estimate <= 1e-4
    assert err <= r.error_estimate, (err, r.error_estimate)


@pytest.mark.parametrize("theta, bond", [(30.0, 0.0), (60.0, 0.0), (60.0, 1.0)])
def test_apex_height_fitted_with_its_log_term(theta, bond):
    # the apex height is a point value whose raw error goes as h^2 (a + b ln n): from n1 = 16
    # on it is fitted to (1, h^2, h^2 ln h), which on these held-out scenes is at least 5x
    # closer to the reference than the h^2 extrapolation of its two finer levels (exact cap
    # at theta = 60, n1 = 32: 6.1e-7 against 7.1e-6), and the estimate still bounds it
    sc = Scene(volume=1.0, surface_tension=1.0, contact_angle=theta, density=bond,
               gravity=1.0)
    if bond == 0.0:
        ref = float(cap_geometry(1.0, theta)["height"])
    else:
        ref = solve_axisym(sc, tol=1e-11).height
    r = solve_mesh(sc, rings=32)
    raw = r.extra["raw"]["height"]
    h2 = (4.0 * raw[2] - raw[1]) / 3.0
    err = abs(r.height / ref - 1.0)
    assert err <= 0.2 * abs(h2 / ref - 1.0), (err, abs(h2 / ref - 1.0))
    assert err <= r.error_estimate
    # below 16 rings the coarsest level is not in the log law's range: the h^2 value stays
    r8 = solve_mesh(sc, rings=8)
    raw8 = r8.extra["raw"]["height"]
    assert r8.height == pytest.approx((4.0 * raw8[2] - raw8[1]) / 3.0, rel=1e-14)


def test_four_level_estimate_of_a_log_law_output():
    # synthetic levels r(h) = 1 + h^2 (0.3 + 0.2 ln h) + 0.5 h^3: the log-law fits of
    # (n/4, n/2, n) and (n/2, n, 2n) leave O(h^3) errors 8x apart, and the estimate
    # 3 |fit - fit_coarser| / 7 is 3x the finer fit's error (the GCI's Fs = 3, order 3)
    from mixwet.wetting.mesh.richardson import extrapolate_levels

    def row(n):
        h = 1.0 / n
        v = 1.0 + h * h * (0.3 + 0.2 * math.log(h)) + 0.5 * h ** 3
        return {"vals": {"base_diameter_parallel": v, "height": 2.0 * v, "energy": 1.0 + h * h},
                "hex": True}

    levels = [16, 32, 64]
    keys, best, err, _ = extrapolate_levels([row(n) for n in levels], levels, True,
                                            ("base_diameter_parallel",), coarser=(8, row(8)))
    for k, scale in (("base_diameter_parallel", 1.0), ("height", 2.0)):
        i = keys.index(k)
        true = abs(best[i] - scale)
        assert true <= err[i] <= 3.5 * true, (k, true, err[i])
    # without the coarser level the estimate is the log correction's size, 5x larger here
    _, _, err3, _ = extrapolate_levels([row(n) for n in levels], levels, True,
                                       ("base_diameter_parallel",))
    i = keys.index("base_diameter_parallel")
    assert err3[i] > 3 * err[i]
