"""The effective groove model just above its regime change (as-deposited width vs Gibbs pinning).

The scene is the one of a bug report: a 9 uL drop, gamma_lv = 0.022 N/m, rho = 790 kg/m^3
(ethanol-like), theta_Y = 52.66 deg on the CD's grooves (substrate "grooved-polycarbonate"
of the catalogue), ``solve(scene, method="mesh", tol=1e-2)``. Its pinning band is narrow
(a rivulet, theta_Y just above the ~51 deg below which the as-deposited width is kept), the
band solves' mesh estimate misses tol by 10-20x, and the level loop refined every edge
probe to 160 rings, repeated by every start and edge retry: the solve did not finish in
300 s. It must now finish within a bounded number of mesh solves and report honestly.
"""

from __future__ import annotations

import pytest

import mixwet.wetting.mesh.levels as levels
import mixwet.wetting.mesh.substrates.effective as effective
from mixwet.scenes import substrate_geometry
from mixwet.wetting.scene import Scene
from mixwet.wetting.solve import solve

SCENE = Scene(volume=9e-9, surface_tension=0.022, contact_angle=52.66, density=790.0,
              substrate=substrate_geometry("grooved-polycarbonate"))
TOL = 1e-2


# 25 s measured on the loaded 2-core machine (11 s alone)
@pytest.mark.slow
def test_regime_edge_scene_finishes_in_bounded_solves(monkeypatch):
    calls = []
    inner = effective.solve_problem

    def counted(problem, tol, **kw):
        calls.append(kw.get("rings"))
        return inner(problem, tol, **kw)

    monkeypatch.setattr(effective, "solve_problem", counted)
    level = levels.solve_level

    def capped(problem, n, *a, **kw):
        # fail at once (an AssertionError is not retried) instead of refining on to 80 and 160
        # rings (minutes per level); at tol 1e-2 the first level set is 10, 20, 40 rings
        assert n <= 40, f"a band solve refined to {n} rings"
        return level(problem, n, *a, **kw)

    monkeypatch.setattr(levels, "solve_level", capped)
    r = solve(SCENE, method="mesh", tol=TOL)
    # bounded work: 12 band solves were measured after the fix (8 coarse probes, 4 edges);
    # the bound leaves room for start retries, not for a refinement ladder per probe
    assert len(calls) <= 40
    assert max(r.extra["levels"]) <= 40
    assert r.extra["grooves"] == "effective"
    # honest: converged only with its estimate within tol, else converged=False
    if r.converged:
        assert r.error_estimate <= TOL
    else:
        assert r.error_estimate > TOL
        assert "error estimate" in r.reason


# 2 x 10 s measured alone on the 2-core machine
@pytest.mark.slow
def test_regime_edge_scene_does_not_change_regime_on_round_off(monkeypatch):
    """The same scene with the KKT systems factorised by QDLDL and by the pivoted LU: the
    same pinning regime and band. Its coarse probes' 8-ring levels are outside the
    asymptotic range (angles across 23-192 deg against ~135 on 16 rings, depending on the
    factorisation and the BLAS kernel); extrapolated from them, the regime was once
    as-deposited on one path and Gibbs-pinned on the other."""
    from mixwet.wetting.mesh import newton

    a = solve(SCENE, method="mesh", tol=TOL)
    monkeypatch.setattr(newton, "_USE_LDL", False)
    b = solve(SCENE, method="mesh", tol=TOL)
    assert a.extra["pinning"] == b.extra["pinning"]
    assert a.extra["band_half_width_m"] == b.extra["band_half_width_m"]
    assert a.converged == b.converged


# 4 x 2 s measured alone on the 2-core machine
@pytest.mark.slow
def test_gibbs_drop_with_a_rise_within_its_angle_error_solves_on_every_path(monkeypatch):
    """A drop of the synthetic Gibbs-pinned grooved set (mixwet.analysis.synthetic,
    theta_ends 60/67 deg: the 21 % point, 59.77 deg, values as the set builds them): its
    10/20/40-ring edge search met a 0.2 deg rise between edges 544 and 545 (angle error
    ~0.4 deg) and raised ConvergenceError with QDLDL, not with the LU. Now: the same band
    on both, converged within tol; with Newton to 1e-10 the same estimate to 1e-6 (measured
    1e-10). At the default Newton stop (newton_gtol: 1e-6 at this tol) the two paths'
    converged iterates differ by up to that stop, and the estimate, a difference of
    extrapolated angles, by 2.3e-6 of itself (measured; newton_gtol's measurement bounds
    the stop's effect on an estimate by 1.2e-3 of itself)."""
    from mixwet.wetting.mesh import newton

    sc = Scene(volume=9e-9, surface_tension=0.022163923216207224,
               contact_angle=59.77421684592101, density=787.0737697795203,
               substrate=substrate_geometry("grooved-polycarbonate"))
    a = solve(sc, tol=TOL)
    a_full = solve(sc, tol=TOL, gtol=1e-10)
    monkeypatch.setattr(newton, "_USE_LDL", False)
    b = solve(sc, tol=TOL)
    b_full = solve(sc, tol=TOL, gtol=1e-10)
    for x, y in ((a, b), (a_full, b_full)):
        assert x.extra["band_half_width_m"] == y.extra["band_half_width_m"]
        assert x.converged and x.error_estimate <= TOL
    assert a_full.error_estimate == pytest.approx(b_full.error_estimate, rel=1e-6)
    assert a.error_estimate == pytest.approx(b.error_estimate, rel=1.2e-3)
