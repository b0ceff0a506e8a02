"""The effective groove model's pinning-edge decision: refined where the angle across limits
it, and started at a neighbour's edge (a sweep's previous composition) without changing it.

Scenes: two neighbouring simulated drops of the grooved main job (``mixwet deviations
--system methanol-water --surface grooved``: 9 uL on the CD's grooves, theta_Y 77.59 and
77.01 deg, gamma_lv 0.0650 and 0.0640 N/m), at its default tol 1e-2, in the Gibbs regime.
"""

from __future__ import annotations

import pytest

import mixwet.wetting.mesh.substrates.effective as effective
from mixwet.scenes import substrate_geometry
from mixwet.wetting.scene import Scene

SUB = substrate_geometry("grooved-polycarbonate")
TOL = 1e-2


def _scene(theta, gamma):
    return Scene(volume=9e-9, surface_tension=gamma, contact_angle=theta, density=990.0,
                 gravity=9.80665, substrate=SUB)


# ~35 s on the 2-core machine (three Gibbs-regime drops)
@pytest.mark.slow
def test_refined_edge_meets_tol_and_a_start_changes_only_the_path(monkeypatch):
    calls = []
    inner = effective._solve_band

    def counted(*a, **kw):
        calls.append(kw.get("rings"))
        return inner(*a, **kw)

    monkeypatch.setattr(effective, "_solve_band", counted)
    a = effective.solve_grooved_effective(_scene(77.5878, 0.06500), TOL)
    calls.clear()
    cold = effective.solve_grooved_effective(_scene(77.0086, 0.06400), TOL)
    n_cold = len(calls)
    calls.clear()
    warm = effective.solve_grooved_effective(_scene(77.0086, 0.06400), TOL,
                                             start=effective.BandStart.from_result(a))
    n_warm = len(calls)
    for r in (a, cold):
        e = r.extra
        # on 10/20/40 rings the angle across is known to ~2.7 deg, 0.12 deg per edge: the
        # edge is uncertain by ~22 edges (3 % > tol); the doubled set decides it
        assert e["pinning"] == "Gibbs limit"
        assert [s[0] for s in e["edge_stages"]] == [effective.COARSE_STAGE, 0, 40]
        assert r.converged and r.error_estimate <= TOL
        assert r.error_estimate == pytest.approx(e["mesh_error_estimate"]
                                                 + e["band_edge"]["estimate"], rel=1e-12)
        assert e["levels"] == [20, 40, 80]
    # the start changes which edges are solved, not the answer: the same crossing, the same
    # solves at it, so the same numbers to the last bit
    for k in ("base_diameter_parallel", "base_diameter_perpendicular", "height", "energy",
              "contact_angle_perpendicular", "error_estimate"):
        assert getattr(warm, k) == getattr(cold, k)
    assert warm.extra["edge_stages"] == cold.extra["edge_stages"]
    assert n_warm < n_cold


def test_band_start_reads_only_searched_bands():
    from mixwet.wetting.result import spreads_result

    r = spreads_result(_scene(70.0, 0.05))
    assert effective.BandStart.from_result(r) is None
    r = r.replace(extra={"edge_stages": ()})                 # as deposited: no search
    assert effective.BandStart.from_result(r) is None
    r = r.replace(extra={"edge_stages": ((0, 647, -0.12), (40, 643, -0.124))})
    st = effective.BandStart.from_result(r)
    assert st.at(0) == (647, -0.12) and st.at(40) == (643, -0.124) and st.at(80) is None


def test_a_coarse_probe_tries_one_start_and_a_band_solve_all(monkeypatch):
    """A narrow band's solve tries five stretches (the last a_W / b) and, with gravity, both
    start profiles before it fails; a coarse probe (retry=False) only the first of each, since the probe
    walk moves a failed probe instead."""
    from mixwet.errors import ConvergenceError
    from mixwet.wetting.mesh import levels

    tried = []

    def failing(started, *a, **kw):
        tried.append((started.stretch, started.start))
        raise ConvergenceError("forced", 0, 1.0, {})

    monkeypatch.setattr(levels, "solve_levels", failing)
    sc = _scene(77.0, 0.064)
    a_w = 2.2e-3   # a 9 uL drop's base radius scale [m]; the forced failures do not use it
    for retry, n in ((True, 10), (False, 1)):
        tried.clear()
        with pytest.raises(ConvergenceError):
            effective._solve_band(sc, 1e-3, 0.3 * a_w, a_w, rings=16, extrapolate=False,
                                  retry=retry)
        assert len(tried) == n
        assert tried[0][0] == pytest.approx(effective.start_stretch_for_band(0.3 * a_w, a_w))
        if retry:
            assert tried[-1][0] == pytest.approx(1 / 0.3)
    assert len({k for _, k in tried}) == 1


def test_newton_stops_at_the_tol_gradient_without_moving_the_answer():
    """The effective model's Newton stops at newton_gtol of its tol (1e-6 at 1e-2), not at
    1e-10: the same band edge, and every output within 1e-3 tol of the 1e-10 solve (the
    bound newton_gtol is chosen for; measured 2.7e-8 on the main job's 14 compositions)."""
    from mixwet.wetting.mesh.newton import newton_gtol

    sc = _scene(77.5878, 0.06500)
    fast = effective.solve_grooved_effective(sc, TOL)
    full = effective.solve_grooved_effective(sc, TOL, gtol=1e-10)
    assert newton_gtol(TOL) == 1e-6
    # the fast solve's levels stopped between the two gradients
    res = fast.extra["residuals"]
    assert max(res) <= 1e-6 and max(res) > 1e-10
    assert max(full.extra["residuals"]) <= 1e-10
    # the same edges tried at each stage of the search, the same edge chosen
    assert ([s[:2] for s in fast.extra["edge_stages"]]
            == [s[:2] for s in full.extra["edge_stages"]])
    assert fast.extra["band_half_width_m"] == full.extra["band_half_width_m"]
    for k in ("base_diameter_parallel", "base_diameter_perpendicular", "height", "energy",
              "contact_angle_perpendicular"):
        assert getattr(fast, k) == pytest.approx(getattr(full, k), rel=1e-3 * TOL)


def _seed_drop():
    """The methanol + ethanol seed drop of benchmarks/grooved_deviations_timing.py (9 uL,
    50 %, theta_Y 64.6 deg; gamma_lv and density from the property layer) and its Wenzel
    cap's base radius a_W [m]."""

    from mixwet.properties.wetting_inputs import wetting_inputs

    w = wetting_inputs("methanol-ethanol", [0.5], 298.15, "grooved-polycarbonate")
    sc = Scene(volume=9e-9, surface_tension=float(w["surface_tension"][0]), contact_angle=64.6,
               density=float(w["density"][0]), gravity=9.80665, substrate=SUB)
    return sc, effective.wenzel_cap_radius(sc)


def test_a_band_started_from_a_nearby_band_solves_the_same_drop_in_fewer_steps():
    """A band's unseeded coarsest level started from a solved band one groove edge away (the
    edge search's neighbours) or from a coarser ring count (a coarse probe's level,
    interpolated): the same minimum to well within the Newton tolerance, in fewer Newton
    steps than from the stretched start cap. Scene: :func:`_seed_drop`, band half-width
    0.45 a_W (its Gibbs edge is at 0.4509 a_W)."""
    sc, a_w = _seed_drop()
    b0 = 0.45 * a_w
    b1 = b0 + SUB.pitch          # the next groove edge
    opts = dict(extrapolate=True, gtol=1e-6)

    bank = []
    probe = effective._solve_band(sc, 1e-3, b0, a_w, rings=16, bank=bank, **opts)
    assert probe.extra["levels"] == [8, 16, 32] and [set(lv) for _, lv in bank] == [{8, 16, 32}]
    first = effective._solve_band(sc, 1e-3, b0, a_w, rings=13, bank=list(bank), **opts)
    cold0 = effective._solve_band(sc, 1e-3, b0, a_w, rings=13, **opts)
    cold = effective._solve_band(sc, 1e-3, b1, a_w, rings=13, **opts)
    near = effective._solve_band(sc, 1e-3, b1, a_w, rings=13,
                                 bank=[(b0, _levels(sc, b0, a_w, 13, opts))], **opts)
    # the coarsest level (6 rings) starts from the other band: fewer steps (the finer ones
    # are seeded from their own coarser levels either way)
    assert near.extra["newton_iterations"][0] < cold.extra["newton_iterations"][0]
    assert first.extra["newton_iterations"][0] < cold0.extra["newton_iterations"][0]
    for a, b in ((near, cold), (first, cold0)):
        for k in ("base_diameter_parallel", "base_diameter_perpendicular", "height",
                  "contact_angle_perpendicular"):
            # the same minimum: Newton stops at a relative gradient of 1e-6 (gtol)
            assert getattr(a, k) == pytest.approx(getattr(b, k), rel=1e-6)


def _levels(sc, b, a_w, rings, opts):
    """{rings: level} of a band solve (the bank entry the driver keeps)."""
    bank = []
    effective._solve_band(sc, 1e-3, b, a_w, rings=rings, bank=bank, **opts)
    return bank[0][1]


def test_a_band_solve_to_tol_started_finer_is_the_refined_solve_to_the_bit():
    """``first`` (the pilot band's ring count) skips the floor's level set where the
    refinement from it lands on that ring count: the same levels (seeded from the same
    coarser levels of the same family), so the same numbers to the last bit. Scene:
    :func:`_seed_drop` at its Gibbs edge, 0.4509 a_W, tol 1e-3 (refines 10/20/40 ->
    13/26/52 rings)."""
    sc, a_w = _seed_drop()
    opts = dict(extrapolate=True, gtol=1e-6)
    ref = effective._solve_band(sc, 1e-3, 0.4509 * a_w, a_w, **opts)
    n1 = ref.extra["levels"][1]
    assert n1 > 20          # refined past the floor's level set (10/20/40 rings)
    hinted = effective._solve_band(sc, 1e-3, 0.4509 * a_w, a_w, first=n1, **opts)
    assert hinted.extra["levels"] == ref.extra["levels"]
    for k in ("base_diameter_parallel", "base_diameter_perpendicular", "height", "energy",
              "contact_angle_perpendicular", "error_estimate"):
        assert getattr(hinted, k) == getattr(ref, k)


def test_walk_guess_is_the_secant_in_one_over_b():
    """The coarse walk's guess: the angle across, close to linear in 1/b, extrapolated
    through the last two probes to 2 deg past the limit. Probes of a seed-grid drop (9 uL,
    gamma_lv 0.0225 N/m, theta_Y 64 deg on grooved-polycarbonate, limit 114 deg; measured
    2026-12-24): 83.29 deg at b/a_W = 0.7, 104.89 at 0.5; the coarse root lies at 0.44-0.446
    (113.9 deg at 0.446) and 0.437 gave 115.57 deg."""
    a_w = 1.0
    b = effective._walk_guess((0.7 * a_w, 83.29 - 114.0), (0.5 * a_w, 104.89 - 114.0))
    u = 1 / 0.5 + (2.0 + 9.11) * (1 / 0.5 - 1 / 0.7) / 21.6     # the secant by hand
    assert b == pytest.approx(1 / u, rel=1e-12)
    assert 0.43 < b < 0.44                  # just past the root, on the bracketing side
    # no guess from one probe, or where the angle does not rise as the band narrows
    assert effective._walk_guess(None, (0.7, -30.0)) is None
    assert effective._walk_guess((0.7, -20.0), (0.5, -25.0)) is None
    assert effective._walk_guess((0.5, -20.0), (0.7, -10.0)) is None


# ~2 s: one Gibbs-regime forward solve of the seed grid
def test_coarse_walk_brackets_the_root_without_the_wide_steps(monkeypatch):
    """The walk's guesses bracket the coarse root a few degrees wide: no probe at the fixed
    0.35 a_W step, which on this drop overshot to 141.6 deg (the walk before: 1.05, 0.7,
    0.5, 0.35 a_W, then two regula falsi probes)."""
    probes = []
    inner = effective._solve_band

    def counted(scene, tol, b, a_w, **kw):
        if kw.get("rings") is not None and kw.get("extrapolate") is False:
            probes.append(b / a_w)
        return inner(scene, tol, b, a_w, **kw)

    monkeypatch.setattr(effective, "_solve_band", counted)
    sc = Scene(volume=9e-9, surface_tension=0.0225, contact_angle=64.0, density=790.0,
               gravity=9.80665, substrate=SUB)
    r = effective.solve_grooved_effective(sc, 1e-3)
    assert r.extra["pinning"] == "Gibbs limit"
    assert probes[:2] == pytest.approx([1.05, 0.7], rel=1e-12) and len(probes) <= 5
    assert all(p > 0.42 for p in probes)


def _edge_solve(th, raw, n1, mesh):
    """A band solve at one edge as _refined_level_set reads it: angle across [deg], its raw
    levels, the middle ring count and the mesh estimate."""
    from types import SimpleNamespace as NS

    return th, NS(error_estimate=mesh, extra={"levels": [n1 // 2, n1, 2 * n1],
                                              "raw": {"contact_angle_perpendicular": raw}})


def test_edge_refinement_where_tol_is_out_of_reach_follows_the_default_tol():
    """Numbers of measured edge stages (mixwet 2026-12-24, methanol + ethanol x = 0.5, 9 uL on
    grooved-polycarbonate, theta_Y 80 deg: 10/20/40 rings, angle error 2.58 deg, 21 edges
    of 1.53e-3, estimate 0.032; on 20/40/80 rings it measured 7.7e-3). The rule is the one of
    _refined_level_set: meet tol, or bring an estimate above the default tol within it."""
    lim = 129.95
    # angles 0.125 deg apart, raw levels whose last change (1.5 deg) and first-order halving
    # put the doubled set's angle error at 0.94 deg, 8 edges: 0.0123 predicted
    hi = _edge_solve(129.875, [126.0, 128.0, 129.5], 20, 1.4e-4)
    lo = _edge_solve(130.0, [126.1, 128.1, 129.6], 20, 1.4e-4)
    band = {"estimate": 0.032, "per_edge": 1.53e-3}
    pred = 1.4e-4 / 4 + 8 * 1.53e-3
    assert effective._refined_level_set(hi, lo, lim, band, pred * 1.01) == 40   # meets tol
    assert effective._refined_level_set(hi, lo, lim, band, pred * 0.99) is None
    # out of reach of tol 1e-3, and 0.0123 is not within the default: not tried
    assert pred > effective._EDGE_REACH
    assert effective._refined_level_set(hi, lo, lim, band, 1e-3) is None
    # a last change of 1 deg: 5 edges, 7.7e-3 predicted, within the default tol, which
    # would search it again, so tol 1e-3 does too
    hi = _edge_solve(129.875, [126.0, 128.5, 129.5], 20, 1.4e-4)
    lo = _edge_solve(130.0, [126.1, 128.6, 129.6], 20, 1.4e-4)
    assert effective._refined_level_set(hi, lo, lim, band, 1e-2) == 40
    assert effective._refined_level_set(hi, lo, lim, band, 1e-3) == 40
    # an estimate within the default already (9e-3; the default stops there) is left as it
    # is where tol is out of reach, and refined where tol is not (8e-3)
    assert effective._refined_level_set(hi, lo, lim, dict(band, estimate=9e-3), 1e-3) is None
    assert effective._refined_level_set(hi, lo, lim, dict(band, estimate=9e-3), 8e-3) == 40
    # a first level set at 30 rings goes to 40, the finest of the edge decision (a last
    # change of 0.75 deg: 0.70 deg, 6 edges, 9.2e-3 predicted); 40 stays
    hi30 = _edge_solve(129.875, [126.0, 128.75, 129.5], 30, 1.4e-4)
    lo30 = _edge_solve(130.0, [126.1, 128.85, 129.6], 30, 1.4e-4)
    assert effective._refined_level_set(hi30, lo30, lim, band, 1e-3) == 40
    hi40 = _edge_solve(129.875, [126.0, 128.5, 129.5], 40, 1.4e-4)
    lo40 = _edge_solve(130.0, [126.1, 128.6, 129.6], 40, 1.4e-4)
    assert effective._refined_level_set(hi40, lo40, lim, band, 1e-3) is None
    # within tol already: nothing to refine
    assert effective._refined_level_set(hi, lo, lim, band, 0.05) is None


# ~4 s on the 2-core machine (the drop at two tolerances)
@pytest.mark.slow
def test_a_tighter_tol_does_not_stop_on_a_coarser_edge():
    """The seed's drop at 80 deg (methanol + ethanol x = 0.5, 9 uL, grooved-polycarbonate):
    at tol 1e-2 its edge is searched again on 20/40/80 rings (estimate 7.7e-3, measured
    2026-12-24); at tol 1e-3, out of reach, it stopped on 10/20/40 rings with 0.032 before
    the edge refinement also followed the default tol's."""
    from mixwet.scenes import scene_from_mixture

    m = scene_from_mixture("methanol-ethanol", 0.5, 298.15, "grooved-polycarbonate",
                           volume=9e-9)
    sc = Scene(volume=9e-9, surface_tension=float(m.surface_tension), contact_angle=80.0,
               density=float(m.density), gravity=float(m.gravity), substrate=m.substrate)
    loose = effective.solve_grooved_effective(sc, 1e-2)
    tight = effective.solve_grooved_effective(sc, 1e-3)
    assert loose.converged and not tight.converged
    assert [s[0] for s in tight.extra["edge_stages"]] == [effective.COARSE_STAGE, 0, 40]
    assert tight.error_estimate <= loose.error_estimate


# ~2 s on the 2-core machine (two drops)
@pytest.mark.slow
def test_a_wide_band_near_the_wicking_angle_starts_at_its_own_aspect():
    """Methanol + ethanol x = 0.3, 9 uL on grooved-polycarbonate (roughness 1.25: wicking
    below 36.87 deg), as deposited: at theta_Y 38 deg every start of the (a_W / b)^(1/2)
    family failed (mixwet 2026-12-24: ConvergenceError, 60 Newton steps at residual 0.064)
    and the solve raised. The solved aspects, 2.56 at 38 deg and 2.05 at 39, are about
    (a_W / b)^2, where the stretch a_W / b starts; the round start and the other family
    are the retries."""

    from mixwet.scenes import scene_from_mixture

    def scene(theta):
        m = scene_from_mixture("methanol-ethanol", 0.3, 298.15, "grooved-polycarbonate",
                               volume=9e-9)
        return Scene(volume=9e-9, surface_tension=float(m.surface_tension),
                     contact_angle=theta, density=float(m.density), gravity=float(m.gravity),
                     substrate=m.substrate)

    sc38, sc39 = scene(38.0), scene(39.0)
    r38, r39 = (effective.solve_grooved_effective(sc, TOL) for sc in (sc38, sc39))
    for sc, r in ((sc38, r38), (sc39, r39)):
        assert r.extra["pinning"].startswith("as-deposited")
        assert r.converged and r.error_estimate <= TOL
        q = effective.wenzel_cap_radius(sc) / r.extra["band_half_width_m"]
        assert r.extra["start_stretch"] == pytest.approx(q, rel=1e-12)
        # the solved aspect within 25 % of the start's, (a_W / b)^2 (measured 0.1 and 2.4 %;
        # 21 % at 37 deg, where the drop is a rivulet)
        aspect = r.base_diameter_parallel / r.base_diameter_perpendicular
        assert abs(aspect / q ** 2 - 1) < 0.25
    # nearer the wicking angle the drop runs further along the grooves
    assert r38.aspect_ratio > r39.aspect_ratio > 1.0


# ~8 s on the 2-core machine (every start fails)
@pytest.mark.slow
def test_a_drop_just_above_the_wicking_angle_says_why_it_fails():
    """Methanol + ethanol x = 0.3, 9 uL on grooved-polycarbonate at theta_Y 36.9 deg, 0.03 deg
    above the wicking angle acos(1 / 1.25) = 36.87 deg: the as-deposited rivulet (aspect
    about (a_W / b)^2) is out of every start's reach (measured 2026-12-24); the error says so."""
    from mixwet.errors import ConvergenceError
    from mixwet.scenes import scene_from_mixture

    m = scene_from_mixture("methanol-ethanol", 0.3, 298.15, "grooved-polycarbonate",
                           volume=9e-9)
    sc = Scene(volume=9e-9, surface_tension=float(m.surface_tension), contact_angle=36.9,
               density=float(m.density), gravity=float(m.gravity), substrate=m.substrate)
    with pytest.raises(ConvergenceError, match=r"wicking angle 36\.87 deg.*rivulet"):
        effective.solve_grooved_effective(sc, TOL)
