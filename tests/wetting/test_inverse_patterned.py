"""Footprint inverse on grooved and striped substrates: round trips through the mesh tier,
impossible footprints, input checks.

Every reference angle is the Young angle a forward ``mixwet.solve`` was given: the inverse
must return it within its own combined error estimate. Grooved mesh solves cost seconds each
(2-core machine shared), so the fast set runs one round trip; the rest is marked slow.
"""

import math
import warnings

import pytest

from mixwet import Scene, load_substrate, solve
from mixwet.errors import ConvergenceError, InputError, MixwetWarning
from mixwet.scenes import substrate_geometry
from mixwet.wetting.inverse import PatternedFootprintResult, contact_angle_from_footprint
from mixwet.wetting.inverse_patterned import theta_domain
from mixwet.wetting.substrate import Grooved, Striped

# the seed's drop: 9 uL, ethanol-like liquid (gamma 0.0219 N/m, rho 785 kg/m^3)
V, GAMMA, RHO = 9e-9, 0.0219, 785.0
CD = substrate_geometry("grooved-polycarbonate")   # rectangular, pitch 1.6 um: effective model
# sinusoid with ~18 grooves under the drop: the explicit groove model (about 1 s per solve)
SINE = Grooved(pitch=250e-6, depth=12.5e-6)


def _forward(theta, sub):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MixwetWarning)   # as-deposited width warning
        return solve(Scene(V, GAMMA, theta, density=RHO, substrate=sub))


def _inverse(sub, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MixwetWarning)
        return contact_angle_from_footprint(volume=V, surface_tension=GAMMA, density=RHO,
                                            substrate=sub, **kw)


def _round_trip(theta, sub, **kw):
    f = _forward(theta, sub)
    r = _inverse(sub, diameter_parallel=f.base_diameter_parallel,
                 diameter_perpendicular=f.base_diameter_perpendicular, gamma_sv=0.04, **kw)
    assert isinstance(r, PatternedFootprintResult) and r.tier == "mesh"
    # converged unless the forward model itself misses tol there (then it says so)
    assert r.converged or not f.converged
    assert 0 < r.contact_angle_error < 10.0
    # the combined estimate (forward error and width quantisation through the
    # sensitivities, plus the root's bracket) covers the true error
    assert abs(r.contact_angle - theta) <= r.contact_angle_error
    # a self-consistent footprint: the fit reproduces both diameters within resolution
    assert r.misfit_dof == 1 and r.misfit < 1.0
    assert r.fitted["diameter_parallel"] == pytest.approx(f.base_diameter_parallel, rel=2e-2)
    assert math.isfinite(r.dtheta_ddiameter_parallel) and r.dtheta_ddiameter_parallel < 0
    assert r.iterations <= 14
    assert isinstance(r.at_jump, bool)
    # the fit's gain on D_par, w s_par / sum_j w_j s_j^2, has the sign of dD_par/dtheta (< 0)
    assert set(r.gain) == {"diameter_parallel", "diameter_perpendicular"}
    assert r.gain["diameter_parallel"] < 0
    # Young's equation with the fitted angle
    assert r.gamma_sl == pytest.approx(0.04 - GAMMA * math.cos(math.radians(r.contact_angle)),
                                       rel=1e-12)
    return r


def test_round_trip_sinusoid_70():
    r = _round_trip(70.0, SINE)
    assert r.regime == "explicit, wenzel"


@pytest.mark.slow
@pytest.mark.parametrize("theta", [40.0, 50.0, 60.0, 80.0])
def test_round_trip_sinusoid(theta):
    _round_trip(theta, SINE)


@pytest.mark.slow
def test_measurement_uncertainty_propagates():
    # 50 um on each diameter: the propagated part is sum_i (dtheta/dD_i u_i)^2 under the root,
    # at most the parallel diameter's own |dtheta/dD_par| * u (the fit only adds information)
    r = _round_trip(50.0, SINE, uncertainty_parallel=50e-6, uncertainty_perpendicular=50e-6)
    u = r.contact_angle_uncertainty
    assert u is not None and 0 < u <= abs(r.dtheta_ddiameter_parallel) * 50e-6 * 1.5


@pytest.mark.slow
@pytest.mark.parametrize("theta", [40.0, 60.0, 80.0])
def test_round_trip_grooved_polycarbonate(theta):
    r = _round_trip(theta, CD)
    assert r.regime.startswith("effective")
    # the effective model's estimate includes the pinning edge's uncertainty (up to ~20
    # grooves at 80 deg, 3 % of the diameters, so there converged=False): reported errors
    # 0.006, 0.14, 2.8 deg at 40, 60, 80 deg (measured 2026-12-16); the check is the round
    # trip's, within that estimate


@pytest.mark.slow
def test_round_trip_striped_one_diameter():
    # one diameter along stripes 0.4 mm apart resolves the angle to ~12 deg only (a stripe's
    # step of the width moves D_par by 5 %), and below ~46 deg D_par falls again within that
    # resolution: the search must not widen its slope span into that range (it raised
    # "not monotone" when it did). ~4 forward solves of ~5-8 s at the default tol
    sub = Striped(period=400e-6, width=100e-6, contact_angle=100.0)
    f = _forward(50.0, sub)
    r = _inverse(sub, diameter_parallel=f.base_diameter_parallel)
    assert r.regime == "striped" and r.misfit_dof == 0
    assert abs(r.contact_angle - 50.0) <= r.contact_angle_error


@pytest.mark.slow
def test_impossible_footprint_names_the_range():
    # a footprint far smaller than any drop with theta_Y <= 120 deg has (a 9 uL drop at
    # 120 deg is ~3 mm wide)
    with pytest.raises(InputError) as e:
        _inverse(SINE, diameter_parallel=0.5e-3)
    msg = str(e.value)
    assert e.value.parameter == "diameter_parallel" and "diameter_parallel between" in msg
    # the lower end of the searched range sits 1 deg above wicking (r cos theta_Y = 1)
    assert f"theta_Y = {theta_domain(SINE)[0]:.4g} deg" in msg and "wicking" in msg


def test_plain_diameter_refused_on_grooves():
    with pytest.raises(InputError, match="diameter_parallel= and/or diameter_perpendicular="):
        contact_angle_from_footprint(volume=V, surface_tension=GAMMA, density=RHO,
                                     diameter=5.2e-3, substrate=CD)


def test_catalogue_substrate_object_is_refused_with_a_pointer():
    # the property layer's Substrate is not a geometry: the wetting layer does not read it
    with pytest.raises(InputError, match="substrate_geometry"):
        contact_angle_from_footprint(volume=V, surface_tension=GAMMA, diameter=5.2e-3,
                                     substrate=load_substrate("grooved-polycarbonate"))


@pytest.mark.parametrize("kw, name", [
    ({}, "diameter_parallel"),
    ({"diameter_parallel": -1e-3}, "diameter_parallel"),
    ({"uncertainty_parallel": 1e-5, "diameter_perpendicular": 2e-3}, "uncertainty_parallel"),
    ({"diameter_parallel": 5e-3, "tol": 0.5}, "tol"),
])
def test_bad_input(kw, name):
    with pytest.raises(InputError) as e:
        contact_angle_from_footprint(volume=V, surface_tension=GAMMA, substrate=SINE, **kw)
    assert e.value.parameter == name


def test_parallel_diameter_refused_on_flat():
    with pytest.raises(InputError) as e:
        contact_angle_from_footprint(volume=V, surface_tension=GAMMA, diameter_parallel=5e-3)
    assert e.value.parameter == "diameter_parallel"


def test_theta_domain_starts_above_wicking():
    # r = 1 + 2 depth / pitch = 1.25 for the CD: r cos(theta) = 1 at acos(0.8) = 36.87 deg
    lo, hi = theta_domain(CD)
    assert lo == pytest.approx(math.degrees(math.acos(0.8)) + 1.0, rel=1e-12)
    assert hi == 120.0
    assert theta_domain(Striped(period=1e-4, width=2e-5, contact_angle=90.0)) == (5.0, 120.0)


@pytest.mark.slow
def test_round_trip_contact_area_alone():
    f = _forward(70.0, SINE)
    r = _inverse(SINE, contact_area=f.contact_area)
    assert r.misfit_dof == 0 and r.diameter_parallel is None
    assert abs(r.contact_angle - 70.0) <= r.contact_angle_error
    assert math.isfinite(r.dtheta_dcontact_area) and r.dtheta_dcontact_area < 0


# --- the search's logic on stated forward maps (no mesh solves) ------------------------------
# A fake forward solve: D_par(theta), D_perp(theta) given as functions, error estimate 1e-4,
# regime from extra["grooves"] / extra["pinning"]. Checks what the inverse does with maps the
# mesh tier may produce (a gap between regimes, a fold, failures), in milliseconds.

def _fake_solve(monkeypatch, dpar, dper, regime=lambda th: "Gibbs limit", fail=(), err=1e-4):
    import types

    import mixwet.wetting.solve as solve_mod
    from mixwet.errors import ConvergenceError

    calls = []

    def fake(scene, tol=None, **kw):
        th = float(scene.contact_angle)
        calls.append(th)
        if any(abs(th - f) < 1e-9 for f in fail):
            raise ConvergenceError("fake mesh failure", 1, 1.0)
        a, b = dpar(th), dper(th)
        e = err(th) if callable(err) else err
        return types.SimpleNamespace(
            base_diameter_parallel=a, base_diameter_perpendicular=b,
            contact_area=math.pi / 4 * a * b, error_estimate=e, spreads=False,
            converged=e <= 1e-3, extra={"grooves": "effective", "pinning": regime(th)})

    monkeypatch.setattr(solve_mod, "solve", fake)
    return calls


def _lin(d0, slope):        # D = d0 + slope * (theta - 60) [m], slope [m/deg]
    return lambda th: d0 + slope * (th - 60.0)


def test_fake_linear_map_is_inverted_exactly(monkeypatch):
    calls = _fake_solve(monkeypatch, _lin(6e-3, -50e-6), _lin(2e-3, 20e-6))
    r = contact_angle_from_footprint(volume=V, surface_tension=GAMMA, substrate=CD,
                                     diameter_parallel=6e-3 - 50e-6 * 7.0,
                                     diameter_perpendicular=2e-3 + 20e-6 * 7.0)
    # a linear map: the root of the Gauss-Newton residual is theta = 67 exactly (to xtol)
    assert r.contact_angle == pytest.approx(67.0, abs=1e-3)
    assert r.misfit == pytest.approx(0.0, abs=1e-6)
    assert r.dtheta_ddiameter_parallel == pytest.approx(-1 / 50e-6, rel=1e-9)
    assert r.dtheta_ddiameter_perpendicular == pytest.approx(1 / 20e-6, rel=1e-9)
    assert len(set(calls)) == r.iterations <= 8


def test_fake_biased_reading_is_corrected_at_the_second_solve(monkeypatch):
    # a forward map whose footprint reads 0.7 deg too steep everywhere: D_par is the
    # no-gravity cap's diameter at the Wenzel angle of theta_Y + 0.7 (the reading, without
    # density, inverts exactly that), so the reading corrected by its own error at the
    # first solve puts the second solve on the answer, 67 deg, and the search stops there
    from mixwet.wetting.cap import cap_geometry

    def dpar(th):
        ca = CD.roughness * math.cos(math.radians(th + 0.7))
        return float(cap_geometry(V, math.degrees(math.acos(ca)))["base_diameter"])

    calls = _fake_solve(monkeypatch, dpar, _lin(2e-3, 0.0))
    r = contact_angle_from_footprint(volume=V, surface_tension=GAMMA, substrate=CD,
                                     diameter_parallel=dpar(67.0))
    assert calls[0] == pytest.approx(67.7, abs=1e-6)      # the reading of the measured D_par
    assert calls[1] == pytest.approx(67.0, abs=1e-6)      # corrected by its error at calls[0]
    assert abs(r.contact_angle - 67.0) <= r.contact_angle_error
    assert len(set(calls)) == r.iterations <= 3


def test_fake_root_is_resolved_to_the_forward_solves_resolution_only(monkeypatch):
    # a curved map (Brent needs steps to close in); forward estimates of 0.5 % (unconverged
    # pinning edges): the fit's sigma puts ~0.5 deg on the angle, and Brent stops at a third
    # of that instead of resolving the map to the forward tolerance's 0.04 deg
    def dpar(th):
        return 6e-3 - 50e-6 * (th - 60.0) - 2e-6 * (th - 60.0) ** 2

    def dper(th):
        return 2e-3 + 20e-6 * (th - 60.0) + 1e-6 * (th - 60.0) ** 2

    def fit(err):
        calls = _fake_solve(monkeypatch, dpar, dper, err=err)
        r = contact_angle_from_footprint(volume=V, surface_tension=GAMMA, substrate=CD,
                                         diameter_parallel=dpar(67.3),
                                         diameter_perpendicular=dper(67.3))
        return r, len(set(calls))

    fine, n_fine = fit(1e-4)
    coarse, n_coarse = fit(5e-3)
    assert abs(fine.contact_angle - 67.3) <= fine.contact_angle_error < 0.2
    assert abs(coarse.contact_angle - 67.3) <= coarse.contact_angle_error
    assert not coarse.converged and n_coarse < n_fine, (n_coarse, n_fine)


def test_fake_inconsistent_diameters_give_the_weighted_fit_and_misfit(monkeypatch):
    _fake_solve(monkeypatch, _lin(6e-3, -50e-6), _lin(2e-3, 20e-6))
    # D_par says 67 deg, D_perp says 63 deg; equal resolution sigma_i (set by the fake's 1e-4
    # error and the CD's 1.6 um pitch): the fit lies between, nearer the better-resolved one
    r = contact_angle_from_footprint(volume=V, surface_tension=GAMMA, substrate=CD,
                                     diameter_parallel=6e-3 - 50e-6 * 7.0,
                                     diameter_perpendicular=2e-3 + 20e-6 * 3.0)
    assert 63.0 < r.contact_angle < 67.0
    assert r.angle_from["diameter_parallel"] == pytest.approx(67.0, abs=1e-3)
    assert r.angle_from["diameter_perpendicular"] == pytest.approx(63.0, abs=1e-3)
    assert r.misfit > 100.0      # 4 deg apart against resolutions of ~0.1 deg


def test_fake_fold_is_refused(monkeypatch):
    # D_par falls to a minimum of 5 mm at 60 deg and rises again; a footprint below the
    # minimum sends the search into the fold, which it reports instead of answering
    fold = lambda th: 5e-3 + 2e-6 * (th - 60.0) ** 2   # noqa: E731
    _fake_solve(monkeypatch, fold, _lin(2e-3, 0.0))
    with pytest.raises(ConvergenceError, match="not monotone"):
        contact_angle_from_footprint(volume=V, surface_tension=GAMMA, substrate=CD,
                                     diameter_parallel=4.9e-3, theta_start=52.0)


def test_fake_coarse_gibbs_slopes_do_not_reach_across_the_regime_change(monkeypatch):
    # the shape of methanol + ethanol (x = 0.7) on grooved-polycarbonate at theta_Y 56.2 deg
    # (mixwet 2026-12-24, solved from 57.06 deg): round as deposited below ~50 deg, a long
    # rivulet pinned across in the Gibbs limit whose D_par falls by ~0.8 mm/deg, with
    # estimates of ~20 % just below the start. The probes near the root resolved no change,
    # the widening stepped into the as-deposited regime (43.9 deg), and slopes of the wrong
    # sign made the inverse refuse ("not monotone"); kept within the regime, the cached
    # as-deposited solve must not hide the root from the bracket search either
    gibbs = lambda th: th >= 50.0  # noqa: E731
    dpar = lambda th: 12e-3 - 0.8e-3 * (th - 54.0) if gibbs(th) else 6e-3 + 30e-6 * (th - 45.0)  # noqa: E731
    dper = lambda th: 1.37e-3 + 0.07e-3 * (th - 54.0) if gibbs(th) else 4.7e-3 - 20e-6 * (th - 45.0)  # noqa: E731
    reg = lambda th: "Gibbs limit" if gibbs(th) else "as-deposited"  # noqa: E731
    err = lambda th: (0.01 if th >= 57.0 else 0.2) if gibbs(th) else 1e-3  # noqa: E731
    calls = _fake_solve(monkeypatch, dpar, dper, reg, err=err)
    r = contact_angle_from_footprint(volume=V, surface_tension=GAMMA, substrate=CD,
                                     diameter_parallel=dpar(56.2), diameter_perpendicular=dper(56.2),
                                     theta_start=57.06)
    assert min(calls) < 50.0                  # the widening did reach the other regime
    assert "Gibbs" in r.regime
    assert abs(r.contact_angle - 56.2) <= r.contact_angle_error
    assert r.dtheta_ddiameter_parallel < 0


def test_fake_gap_between_regimes_is_an_input_error(monkeypatch):
    # D_par jumps up by 1 mm where the regime changes at 55 deg: 6.3 mm is never reached
    dpar = lambda th: (7e-3 if th < 55 else 6.6e-3) - 50e-6 * (th - 55.0)  # noqa: E731
    reg = lambda th: "as-deposited" if th < 55 else "Gibbs limit"  # noqa: E731
    _fake_solve(monkeypatch, dpar, _lin(2e-3, 10e-6), reg)
    with pytest.raises(InputError, match="gap of a regime change"):
        contact_angle_from_footprint(volume=V, surface_tension=GAMMA, substrate=CD,
                                     diameter_parallel=6.8e-3)


def test_fake_impossible_footprint_names_both_ends(monkeypatch):
    _fake_solve(monkeypatch, _lin(6e-3, -50e-6), _lin(2e-3, 20e-6))
    lo, hi = theta_domain(CD)
    with pytest.raises(InputError) as e:
        contact_angle_from_footprint(volume=V, surface_tension=GAMMA, substrate=CD,
                                     diameter_parallel=9e-3)    # needs theta < lo
    lo_d, hi_d = 6e-3 - 50e-6 * (lo - 60.0), 6e-3 - 50e-6 * (hi - 60.0)
    assert f"between {hi_d:.6g} and {lo_d:.6g}" in str(e.value) and "wicking" in str(e.value)


def test_fake_failed_forward_solve_is_replaced_by_a_neighbour(monkeypatch):
    # the inverse's first probe is its start angle: fail exactly there
    calls = _fake_solve(monkeypatch, _lin(6e-3, -50e-6), _lin(2e-3, 20e-6), fail=(64.0,))
    r = contact_angle_from_footprint(volume=V, surface_tension=GAMMA, substrate=CD,
                                     diameter_parallel=6e-3 - 50e-6 * 7.0, theta_start=64.0)
    assert calls[0] == 64.0 and calls[1] == pytest.approx(63.5)
    assert r.contact_angle == pytest.approx(67.0, abs=1e-3)
