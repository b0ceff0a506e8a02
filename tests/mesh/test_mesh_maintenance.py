"""Mesh-quality maintenance of converged levels (maintenance.py) and the robust band search of the
effective groove model (effective._edge_search).

Scenes: a drop (theta_Y 70 deg) centred on a non-wetting stripe (170 deg, width 1, period 2)
and a heavy drop (Bo 5) on a wetting stripe (30 deg on 60 deg): both deform the ring mesh far
from the start cap. Measured without maintenance (this branch's parent): min quality 0.063
(rings 10) and 0.10 (rings 20) on the finest level, against 0.46 on round flat meshes.
"""

import math

import numpy as np
import pytest

from mixwet.errors import ConvergenceError
from mixwet.wetting.mesh import levels, maintenance
from mixwet.wetting.mesh.build import build_from_profile, cap_profile, stitch
from mixwet.wetting.mesh.quality import mesh_quality
from mixwet.wetting.mesh.solver import solve_mesh
from mixwet.wetting.scene import Scene
from mixwet.wetting.substrate import Flat, Striped


def _unit(theta, sub, bo=0.0):
    return Scene(volume=1.0, surface_tension=1.0, contact_angle=theta, density=bo, gravity=1.0,
                 substrate=sub)


NONWET = _unit(70.0, Striped(period=2.0, width=1.0, contact_angle=170.0))
HEAVY = _unit(60.0, Striped(period=2.0, width=1.0, contact_angle=30.0), bo=5.0)


def _without_maintenance(monkeypatch):
    """The solver as before maintenance existed: every level returned as converged."""
    def identity(prob, mesh, s, p, info, **k):
        return maintenance.Maintained(prob, mesh, s, p, info, {"rebuilt": False})
    monkeypatch.setattr(levels, "maintain_quality", identity)


@pytest.mark.parametrize("sc, kw", [(_unit(60.0, Flat()), dict(tol=1e-3)),
                                    (_unit(90.0, Flat(), bo=1.0), dict(rings=8)),
                                    (_unit(70.0, Striped(period=0.3, width=0.15,
                                                         contact_angle=10.0)), dict(rings=6))])
def test_meshes_that_need_nothing_are_bit_identical(sc, kw, monkeypatch):
    # round flat meshes (min quality 0.46) and a mild stripe (0.47) are above Q_MIN = 0.25:
    # the result is the one of the solver without maintenance, bit for bit
    r = solve_mesh(sc, **kw)
    assert not any(m["rebuilt"] for m in r.extra["mesh_maintenance"])
    _without_maintenance(monkeypatch)
    o = solve_mesh(sc, **kw)
    for k in ("energy", "base_diameter_parallel", "base_diameter_perpendicular", "height",
              "pressure", "contact_angle", "error_estimate"):
        assert getattr(r, k) == getattr(o, k), k
    assert np.array_equal(r.mesh[0], o.mesh[0]) and np.array_equal(r.mesh[1], o.mesh[1])


@pytest.mark.parametrize("sc, rings", [(NONWET, 10), (HEAVY, 20)])
def test_deformed_levels_are_maintained(sc, rings, monkeypatch):
    r = solve_mesh(sc, rings=rings)
    reps = r.extra["mesh_maintenance"]
    assert all(m["rebuilt"] for m in reps)           # one family for the extrapolation
    for m in reps:
        assert m["min_quality_after"] >= maintenance.Q_MIN
        assert m["newton_iterations"] > 0 and m["flips"] > 0
    X, T = r.mesh
    rep = mesh_quality(X, T)
    assert rep["min_quality"] >= maintenance.Q_MIN and rep["degenerate"] == 0
    assert r.extra["quality"]["inverted"] == 0 and abs(r.volume - 1.0) < 1e-10
    # without maintenance the same scene ends well below the threshold (measured 0.063, 0.10)
    _without_maintenance(monkeypatch)
    try:
        o = solve_mesh(sc, rings=rings)
    except ConvergenceError as e:
        # the distorted levels do not converge like h^2 and their observed-order estimate
        # leaves the asymptotic range (measured 0.38 for the non-wetting stripes on 10
        # rings): refused, which is the point
        assert "asymptotic" in str(e)
        return
    assert o.extra["quality"]["min_quality"] < 0.5 * maintenance.Q_MIN
    # the answer moves by less than the two error estimates together (both estimate the
    # distance to the same continuum solution; measured: energy 0.55 % and 0.12 %)
    tol = r.error_estimate + o.error_estimate
    assert r.energy == pytest.approx(o.energy, rel=tol)
    assert r.base_diameter_perpendicular == pytest.approx(o.base_diameter_perpendicular, rel=tol)


def test_maintained_solution_converges_under_refinement():
    # the drop on the non-wetting stripe has a waist through the centre (the stripe pushes
    # the line in): the parallel extent there is the delicate output. Maintained at 10 and
    # 20 rings it agrees within the error estimates (measured 0.3249 and 0.3180; without
    # maintenance 0.507 and 0.465, outside their own 9.8 % estimate)
    a = solve_mesh(NONWET, rings=10)
    b = solve_mesh(NONWET, rings=20)
    tol = a.error_estimate + b.error_estimate
    for k in ("base_diameter_parallel", "base_diameter_perpendicular", "energy"):
        assert getattr(a, k) == pytest.approx(getattr(b, k), rel=tol), k


@pytest.mark.parametrize("sc, rings", [(NONWET, 10), (HEAVY, 20)])
def test_contact_line_is_redistributed(sc, rings):
    # the rebuilt contact line is divided at equal arcs of its own polygon; re-minimising
    # moves its vertices along the line normals only, so the arcs stay comparable. Measured
    # arc ratio max/min on the finest level: 1.9 and 1.19 (without maintenance the round
    # start's radial moves bunch them: 62.8 and 33.0). Bound 3: well below the unmaintained.
    r = solve_mesh(sc, rings=rings)
    P = r.extra["contact_line"][:, :2]
    arcs = np.linalg.norm(np.roll(P, -1, 0) - P, axis=1)
    assert arcs.max() / arcs.min() < 3.0


def test_stitch_angles_matches_ring_stitch():
    for m0, m1 in [(1, 6), (6, 12), (12, 18), (7, 9)]:
        a0 = 2 * np.pi * np.arange(m0) / m0
        a1 = 2 * np.pi * np.arange(m1) / m1
        assert np.array_equal(maintenance.stitch_angles(3, a0, 3 + m0, a1), stitch(3, m0, 3 + m0, m1))


def test_redistribute_keeps_the_contact_line_on_the_substrate():
    r, z, _ = cap_profile(120.0)
    m = build_from_profile(r, z, 8)
    X = m.X.copy()
    X[m.line, 0] *= 1.5           # an elongated line, as a wetting stripe leaves it
    ph = np.arctan2(m.uv[:, 1], m.uv[:, 0]) % (2 * np.pi)
    Xn, Dn, phn = maintenance.redistribute(X, m.D, m.ring_start, ph)
    assert np.all(Xn[m.line, 2] == 0.0) and np.all(Dn[m.line, 2] == 0.0)
    assert np.allclose(np.linalg.norm(Dn, axis=1), 1.0, atol=1e-12)
    for k in range(1, len(m.ring_start) - 1):      # angles increase along every ring
        assert np.all(np.diff(phn[m.ring_start[k]:m.ring_start[k + 1]]) > 0)


# --- robust band search -----------------------------------------------------------------

def _search(theta_of_j, j0, fails=()):
    from mixwet.wetting.mesh.substrates.effective import _edge_search

    def at_edge(j):
        if j in fails:
            raise ConvergenceError("probe failed", 1, 1.0, {})
        return theta_of_j(j), j
    return _edge_search(at_edge, 100.0, j0, 10, 2000, scene=None)


def smooth(j):
    return 100.0 - 0.25 * (j - 500.3)     # the limit 100 deg is crossed between 500 and 501


@pytest.mark.parametrize("j0", [420, 499, 500, 501, 502, 640])
@pytest.mark.parametrize("fails", [(), (499, 502), (500,), (501, 480, 560)])
def test_edge_search_answer_does_not_depend_on_start_or_failed_probes(j0, fails):
    # the smallest edge with theta <= limit is 501, whatever the start (the coarse root) and
    # whichever probes fail, as long as the two edges that decide it solve
    if 500 in fails or 501 in fails:
        with pytest.raises(ConvergenceError) as e:
            _search(smooth, j0, fails)
        assert "edges" in e.value.state
        return
    j, r, _ = _search(smooth, j0, fails)
    assert j == 501 and r == 501


def test_edge_search_allows_coarse_quanta():
    # a drop ~10 pitches wide: neighbouring edges differ by ~10 deg (a coarse quantum, not an
    # error): the smallest edge below the limit is still the answer
    j, _, _ = _search(lambda j: 100.0 - 10.0 * (j - 7.5), 6)
    assert j == 8


def test_edge_search_refuses_a_non_monotone_angle():
    # solves that rise with the band width (noise, or two branches) leave "the smallest edge
    # below the limit" undefined: ConvergenceError with the solved edges, not an answer
    noisy = lambda j: smooth(j) + (3.0 if j % 2 else -3.0)   # noqa: E731
    with pytest.raises(ConvergenceError, match="monotonically") as e:
        _search(noisy, 420)
    assert len(e.value.state["edges"]) >= 3


def test_edge_search_takes_a_rise_within_the_angle_errors_as_measurement():
    # edge 501 bumped by 0.5 deg: a 0.25 deg rise from edge 500 (searched from 499). Refused
    # without an angle error (the 0.1 deg default), an answer when both solves carry a 0.5
    # deg error, refused again when they carry 0.2 deg
    def bumped(j):
        return smooth(j) + (0.5 if j == 501 else 0.0)
    with pytest.raises(ConvergenceError, match="monotonically"):
        _search_noisy(bumped, 499, None)
    j, _, _ = _search_noisy(bumped, 499, 0.5)
    assert j == 502 and bumped(j) <= 100.0 < bumped(j - 1)
    with pytest.raises(ConvergenceError, match="monotonically"):
        _search_noisy(bumped, 499, 0.2)


def _search_noisy(theta_of_j, j0, err):
    from mixwet.wetting.mesh.substrates.effective import _edge_search

    def at_edge(j):
        return theta_of_j(j), j
    return _edge_search(at_edge, 100.0, j0, 10, 2000, scene=None,
                        noise=None if err is None else (lambda r: err))


def test_band_edge_error_counts_the_edges_a_double_crossing_leaves_uncertain():
    from types import SimpleNamespace as NS

    from mixwet.wetting.mesh.substrates.effective import band_edge_error

    def res(th):   # a solve whose outputs change by 1e-3 per edge and whose angle is exact
        keys = dict(base_diameter_parallel=1.0, base_diameter_perpendicular=1.0 + th * 1e-3,
                    height=1.0, contact_area=1.0, energy=1.0)
        return NS(extra={"raw": {"contact_angle_perpendicular": [th, th, th]}},
                  contact_angle_perpendicular=th, **keys)

    hi, lo = (99.9, res(99.9)), (100.2, res(100.2))
    one = band_edge_error(hi, lo, 100.0, {500: 100.2, 501: 99.9})
    assert one["uncertain_edges"] == 0 and one["estimate"] == 0.0
    # edge 497 already below the limit, 499 above it again: the answer 501 is 4 edges uncertain
    two = band_edge_error(hi, lo, 100.0, {497: 99.95, 499: 100.05, 500: 100.2, 501: 99.9})
    assert two["uncertain_edges"] == 4
    assert two["estimate"] == pytest.approx(4 * two["per_edge"])


def test_band_edge_error_counts_edges_with_the_wider_slope_where_it_is_flatter():
    """The angles' one-edge step scatters (up to 3x between neighbours, and the seed grid's
    90 % ideal drop picked edges 558, 559 or 561 for input changes of 1e-9 deg while its
    one-edge step counted 1 edge): the count takes the flatter of that step and the slope
    per edge over the coarse probes."""
    from types import SimpleNamespace as NS

    from mixwet.wetting.mesh.substrates.effective import band_edge_error

    def res(th, raw):   # outputs changing by 1e-3 per edge; the angle error from the raw levels
        keys = dict(base_diameter_parallel=1.0, base_diameter_perpendicular=1.0 + th * 1e-3,
                    height=1.0, contact_area=1.0, energy=1.0)
        return NS(extra={"raw": {"contact_angle_perpendicular": raw}},
                  contact_angle_perpendicular=th, **keys)

    # raw levels converging at first order (an angle error of about 0.13 deg); one-edge step 0.8
    hi, lo = (99.9, res(99.9, [99.5, 99.7, 99.8])), (100.7, res(100.7, [100.3, 100.5, 100.6]))
    e = band_edge_error(hi, lo, 100.0)
    assert e["uncertain_edges"] == math.ceil(e["angle_error_deg"] / 0.8)
    flat = band_edge_error(hi, lo, 100.0, slope=-0.1)
    assert flat["uncertain_edges"] == math.ceil(flat["angle_error_deg"] / 0.1)
    assert flat["uncertain_edges"] > e["uncertain_edges"]
    # a steeper slope than the one-edge step, or a rising one, leaves the count alone
    assert band_edge_error(hi, lo, 100.0, slope=-2.0)["uncertain_edges"] == e["uncertain_edges"]
    assert band_edge_error(hi, lo, 100.0, slope=0.5)["uncertain_edges"] == e["uncertain_edges"]


@pytest.mark.slow
def test_effective_band_is_stable_under_round_off(monkeypatch):
    """The catalogue CD-R drop of the grooved main job (test_mesh_grooved_aspect.SCENE):
    theta_Y * (1 + 1e-12) and another factorisation of the KKT systems (the pivoted LU
    instead of QDLDL's L D L^T: a different ordering once altered which probes converged)
    give the same groove edge and the same angle across."""
    from mixwet.wetting.mesh import newton
    from mixwet.wetting.mesh.substrates.effective import solve_grooved_effective
    from tests.mesh.test_mesh_grooved_aspect import SCENE

    def run(sc):
        return solve_grooved_effective(sc, 1e-2)
    a = run(SCENE)
    b = run(SCENE.replace(contact_angle=SCENE.contact_angle * (1 + 1e-12)))
    monkeypatch.setattr(newton, "_USE_LDL", False)
    c = run(SCENE)
    for o in (b, c):
        assert o.extra["band_half_width_m"] == a.extra["band_half_width_m"]
        # same band, same mesh problem: differences are Newton round-off (gtol 1e-10)
        assert o.contact_angle_perpendicular == pytest.approx(a.contact_angle_perpendicular,
                                                              abs=1e-6)
        assert abs(o.energy / a.energy - 1) < a.error_estimate
    # the returned band solves the pinning condition: the angle across at most the limit,
    # and above it one edge narrower (the search's account says so)
    assert a.contact_angle_perpendicular <= a.extra["pinning_limit_deg"]
    assert a.extra["band_refinement"].startswith("edge search")
    assert math.isfinite(a.error_estimate)


# --- the effective model's estimate: band-edge uncertainty, no silent tolerance floor ------

class _Fake:
    """A band solve's result as the effective model reads it (synthetic numbers): the
    angle across falls by 0.13 deg per groove edge (as measured on the catalogue CD-R
    drop), the raw angles of the three levels approach it by ``spread`` [deg]."""

    def __init__(self, b, spread, est, pitch):
        self.contact_angle_perpendicular = 120.0 - 0.13 * (b - 1e-3) / pitch
        a = self.contact_angle_perpendicular
        self.extra = {"raw": {"contact_angle_perpendicular": [a - 4 * spread, a - 2 * spread,
                                                              a - spread]},
                      "levels": [20, 40, 80]}
        self.base_diameter_perpendicular = 2 * b
        self.base_diameter_parallel = 1.1e-5 / b
        self.height, self.contact_area, self.energy = 1e-3, 7e-6 * (b / 1e-3), 1e-7
        self.error_estimate, self.reason = est, "requested"

    def replace(self, **kw):
        for k, v in kw.items():
            setattr(self, k, v)
        return self


def _effective_with(monkeypatch, spread, tol, est=3.5e-5):
    from mixwet.scenes import substrate_geometry
    from mixwet.wetting.mesh.substrates import effective

    sub = substrate_geometry("grooved-polycarbonate")
    sc = Scene(volume=9e-9, surface_tension=0.022, contact_angle=70.0, density=785.0,
               substrate=sub)
    monkeypatch.setattr(effective, "_solve_band", lambda scene, t, b, a_w, **o:
                        _Fake(b, spread, est, sub.pitch))
    return effective.solve_grooved_effective(sc, tol)


def test_effective_estimate_covers_an_uncertain_band_edge(monkeypatch):
    # raw angles still moving by 0.25 deg between the two finest levels: the edge is
    # uncertain by several grooves, each worth pitch / b = 1.6e-3 of the width across, so
    # the result may not say converged at tol 1e-3 (it used to: estimate 3.5e-5)
    r = _effective_with(monkeypatch, 0.25, 1e-3)
    band = r.extra["band_edge"]
    assert band["uncertain_edges"] >= 2 and band["per_edge"] > 1.5e-3
    assert r.error_estimate >= band["uncertain_edges"] * band["per_edge"]
    assert not r.converged and "pinning edge uncertain" in r.reason


def test_effective_certain_edge_keeps_the_mesh_estimate(monkeypatch):
    # raw angles settled (1e-6 deg): the edge is certain and the estimate is the mesh one
    r = _effective_with(monkeypatch, 1e-6, 1e-3)
    assert r.extra["band_edge"]["uncertain_edges"] == 0
    assert r.error_estimate == pytest.approx(3.5e-5) and r.converged
    assert r.extra["tol_floor"] is None


def test_effective_tol_below_the_floor_is_not_converged(monkeypatch):
    # the band solves run at tol >= 1e-4; asked for 1e-6, the result says so
    from mixwet.wetting.mesh.substrates.effective import TOL_FLOOR

    r = _effective_with(monkeypatch, 1e-6, 1e-6)
    assert r.extra["tol_floor"] == TOL_FLOOR == 1e-4
    assert not r.converged and r.error_estimate > 1e-6 and "floor" in r.reason
