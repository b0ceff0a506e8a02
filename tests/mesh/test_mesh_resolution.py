"""The mesh tier chooses its resolution for the asked tol, and its estimate is tight.

Held-out scenes: the estimate's coefficients and its law in mixwet.wetting.mesh.richardson
were calibrated on the angles 20, 40, 50, 70, 80, 100, 110, 130, 140, 150 deg
(benchmarks/calibrate_mesh_estimate.py);
these tests use 30, 60 and 90 deg. References: the exact spherical cap
(mixwet.wetting.cap.cap_geometry, closed form) at Bo = 0 and the axisymmetric Young-Laplace
tier (mixwet.wetting.axisym.solve_axisym at tol 1e-11, 1e-7 of the tolerances checked) at
rho g / gamma = 1, V = 1.
"""

import statistics

import pytest

from mixwet.wetting.axisym import solve_axisym
from mixwet.wetting.cap import cap_geometry
from mixwet.wetting.mesh import MeshProblem, solve_mesh
from mixwet.wetting.mesh.levels import solve_problem
from mixwet.wetting.mesh.richardson import next_rings, plan_rings, predicted_estimate
from mixwet.wetting.mesh.substrates.chemical import chemical_problem
from mixwet.wetting.scene import Scene
from mixwet.wetting.substrate import Striped

FIELDS = ("base_diameter", "height", "lv_area", "contact_area", "energy", "pressure")


def _scene(theta, bond):
    return Scene(volume=1.0, surface_tension=1.0, contact_angle=theta, density=bond,
                 gravity=1.0)


def _reference(theta, bond):
    if bond == 0.0:
        g = cap_geometry(1.0, theta)
        return {"base_diameter": float(g["base_diameter"]), "height": float(g["height"]),
                "lv_area": float(g["lv_area"]), "contact_area": float(g["contact_area"]),
                "energy": float(g["surface_energy_per_tension"]),
                "pressure": 2.0 / float(g["radius_of_curvature"])}
    ax = solve_axisym(_scene(theta, bond), tol=1e-11)
    return {k: getattr(ax, k) for k in FIELDS}


def _worst(r, ref):
    return max(abs(getattr(r, k) / ref[k] - 1.0) for k in FIELDS)


CASES = [(30.0, 0.0, 1e-3), (60.0, 0.0, 1e-3), (90.0, 0.0, 1e-3),
         (30.0, 1.0, 1e-3), (60.0, 1.0, 1e-3), (90.0, 1.0, 1e-3),
         (30.0, 1.0, 1e-4), (60.0, 1.0, 1e-4), (90.0, 1.0, 1e-4)]


@pytest.fixture(scope="module")
def solved():
    return [(c, solve_mesh(_scene(c[0], c[1]), tol=c[2]), _reference(c[0], c[1]))
            for c in CASES]


def test_estimate_safe_and_tol_honoured(solved):
    for (theta, bond, tol), r, ref in solved:
        err = _worst(r, ref)
        assert r.converged and err <= r.error_estimate <= tol, (theta, bond, tol, err,
                                                                r.error_estimate)


def test_estimate_tight(solved):
    # measured on these scenes: true / estimate 0.23-0.40, median 0.33 (2026-12-23; the worst
    # output against the one estimate); bounds with a factor ~1.5 of margin
    ratios = [_worst(r, ref) / r.error_estimate for _, r, ref in solved]
    assert min(ratios) >= 0.1, ratios
    assert statistics.median(ratios) >= 0.2, ratios


def test_answer_near_tol(solved):
    # asked for 1e-3, answered at 1e-3: the estimate within a factor 4 of tol (measured
    # 0.30-0.74 of it), not the 20-ring floor's 5e-5
    for (_, _, tol), r, _ in solved:
        if tol == 1e-3:
            assert r.error_estimate >= 0.25 * tol, r.error_estimate


def test_unconverged_when_estimate_misses_tol():
    # a fixed coarse resolution cannot meet 1e-6: the result says so
    r = solve_mesh(_scene(60.0, 0.0), tol=1e-6, rings=4)
    assert r.error_estimate > 1e-6 and not r.converged


def test_resolution_shrinks_with_looser_tol():
    sc = _scene(90.0, 1.0)
    levels = [solve_mesh(sc, tol=t).extra["levels"][1] for t in (1e-2, 1e-3, 1e-4)]
    assert levels[0] < levels[1] < levels[2], levels
    plans = [plan_rings(t, 90.0, 1.0) for t in (1e-2, 1e-3, 1e-4, 1e-5)]
    assert plans == sorted(plans) and plans[0] < plans[-1], plans


@pytest.mark.parametrize("theta, bond", [(30.0, 0.0), (90.0, 1.0), (145.0, 3.0)])
@pytest.mark.parametrize("tol", [1e-2, 1e-3, 1e-4, 1e-5])
def test_plan_is_the_smallest_meeting_the_law(theta, bond, tol):
    # the law aims at tol / 1.25
    n = plan_rings(tol, theta, bond)
    assert n % 2 == 0 and n >= 4
    assert 1.25 * predicted_estimate(n, theta, bond) <= tol or n == 128
    if n > 4:
        assert 1.25 * predicted_estimate(n - 2, theta, bond) > tol


def test_next_rings_aims_at_tol_and_at_most_doubles():
    n = next_rings(8, 2e-3, 1e-3, 60.0, 0.0)
    assert 8 < n <= 16
    # the law scaled to the measured miss meets tol / 1.25 at n
    scale = 2e-3 / predicted_estimate(8, 60.0, 0.0)
    assert scale * predicted_estimate(n, 60.0, 0.0) <= 1e-3 / 1.25
    assert next_rings(8, 1.0, 1e-5, 60.0, 0.0) == 16


# the benchmark's striped scene (benchmarks/bench_mesh.py): its base diameters' limit from
# Surface Evolver's quadratic runs, 2.2906818 along the stripe and 1.8892176 across
# (docs/methods/mesh.md, "Striped substrate against Surface Evolver")
STRIPED = Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0,
                substrate=Striped(period=3.0, width=1.0, contact_angle=50.0))
STRIPED_D = (2.2906818, 1.8892176)


def test_striped_plan_starts_below_the_floor_where_the_smoothing_is_resolved():
    # smoothed over 0.3, the coarsest level resolves the edges from n1 = 8: the plan is the
    # striped law's (10 at 1e-3), not the 20-ring floor; smoothed over the default 0.1 it is
    # resolved from n1 = 24 only, and the floor's 10/20/40 levels stay
    assert chemical_problem(STRIPED, 0.3).resolved_from() == 8
    assert chemical_problem(STRIPED).resolved_from() == 24
    r = solve_mesh(STRIPED, tol=1e-3, delta=0.3)
    assert r.extra["levels"] == [5, 10, 20] and r.extra["stripe_resolution"] <= 1.0
    err = max(abs(r.base_diameter_parallel / STRIPED_D[0] - 1),
              abs(r.base_diameter_perpendicular / STRIPED_D[1] - 1))
    assert r.converged and err <= r.error_estimate <= 1e-3, (err, r.error_estimate)
    assert solve_mesh(STRIPED, tol=1e-3).extra["levels"] == [10, 20, 40]


def test_striped_plan_falls_back_to_the_floor_when_the_line_is_not_resolved(monkeypatch):
    # a prediction that says resolved where the solved coarsest level is not (the default
    # smoothing, 0.1, at n1 = 8: spacing ~0.27) is not trusted: the floor's levels answer
    pb = chemical_problem(STRIPED)
    monkeypatch.setattr(MeshProblem, "resolved_from", lambda self: 8)
    assert plan_rings(1e-3, 60.0, 0.0, "striped", pb.resolved_from()) == 10
    r = solve_problem(pb, 1e-3)
    assert r.extra["levels"] == [10, 20, 40]


def test_striped_four_level_estimate_bounds_the_diameters_at_1e_5():
    # smoothed over 0.3 the level n1/4 resolves the edges: the spoke diameter and the apex
    # height get the two-fit estimate, and the plan (C n^-3 law) starts at 20/40/80 instead
    # of the 44/88/176 that the log correction's size (10-37x the error) asked for
    r = solve_mesh(STRIPED, tol=1e-5, delta=0.3)
    n1 = r.extra["levels"][1]
    assert r.extra["four_level_estimate_rings"] == n1 // 4
    assert n1 <= 48, r.extra["levels"]
    err = max(abs(r.base_diameter_parallel / STRIPED_D[0] - 1),
              abs(r.base_diameter_perpendicular / STRIPED_D[1] - 1))
    assert r.converged and err <= r.error_estimate <= 1e-5, (err, r.error_estimate)


def test_four_level_estimate_needs_a_coarse_level_that_resolves_the_smoothing():
    # the default smoothing (0.1) at 10/20/40: the 5-ring level's line spacing (~0.5) does
    # not resolve it, so the spoke diameter keeps the log correction's size as estimate
    r = solve_mesh(STRIPED, tol=1e-3)
    assert r.extra["levels"] == [10, 20, 40]
    assert r.extra["four_level_estimate_rings"] is None


def test_unresolved_stripes_take_every_outputs_observed_order():
    # a coarsest level spacing its line wider than the edge smoothing is pre-asymptotic: the
    # estimate is at least Roache's GCI 1.25 |d12| / (2^p - 1) of every output whose observed
    # order p is below 2, the spoke diameter included; where the levels oscillate, the
    # larger jump for the spoke (log-fitted) and 1.25 |d12| (1/3 + q/(1 + q)), q = |d12/d01|,
    # the h^2 value's error on a geometric alternation, for the others
    import math

    from mixwet.wetting.mesh.richardson import _EST_KEYS

    sc = Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0,
               substrate=Striped(period=2.0, width=0.8, contact_angle=50.0))
    r = solve_mesh(sc, rings=20)
    assert r.extra["stripe_resolution"] > 1.0
    raised = []
    for k in _EST_KEYS:
        a, b, c = r.extra["raw"][k]
        d01, d12 = b - a, c - b
        if d01 * d12 < 0 and k == "base_diameter_parallel":
            need = max(abs(d01), abs(d12))
        elif d01 * d12 < 0:
            q = abs(d12 / d01)
            need = 1.25 * abs(d12) * (1.0 / 3.0 + q / (1.0 + q))
        else:
            p = math.log2(abs(d01 / d12))
            if p >= 2.0:
                continue
            need = 1.25 * abs(d12) / (2.0 ** max(p, 0.5) - 1.0)
        raised.append(k)
        assert r.error_estimate >= need / abs(float(getattr(r, k))) * (1 - 1e-12), k
    assert "base_diameter_parallel" in raised   # the rule is exercised on the spoke, too


def test_fixed_rings_below_the_floor_on_unresolved_stripes_are_not_converged():
    # the stability grid's 75 deg stripes (width/period 0.5, default smoothing): at 16 rings
    # the estimate was measured at 1/1.44 of the error against a 96-ring solve
    # (docs/methods/mesh.md), so below the tol path's 20-ring floor an unresolved striped
    # solve is not called converged, whatever its estimate; from 20 rings it is
    from mixwet.bench.stability import grid_scene

    sc = grid_scene(60.0, 1.0, 1e-9, Striped(period=0.5e-3, width=0.25e-3, contact_angle=75.0))
    r = solve_mesh(sc, rings=16, tol=1e-3)
    assert r.extra["stripe_resolution"] > 1.0 and r.error_estimate <= 1e-3
    assert not r.converged and "rings >= 20" in r.reason
    r20 = solve_mesh(sc, rings=20, tol=1e-3)
    assert r20.extra["stripe_resolution"] > 1.0 and r20.error_estimate <= 1e-3 and r20.converged
    assert solve_mesh(sc, rings=16).converged    # no tol asked: nothing to meet
