"""Explicit groove model: robustness on deep sinusoids (levels laid on the coarser solution),
rectangular ridges (Wenzel profile / Cassie stripes), their limits and symmetries."""

import math

import numpy as np
import pytest

from mixwet.bench.stability import grid_scene as _scene
from mixwet.errors import ConvergenceError
from mixwet.wetting.mesh import solve_mesh
from mixwet.wetting.mesh.build import build_from_profile, cap_profile, cap_radius
from mixwet.wetting.mesh.measure import mesh_quality
from mixwet.wetting.mesh.newton import DropProblem, minimise
from mixwet.wetting.mesh.substrates.grooves import GrooveSurface
from mixwet.wetting.mesh.substrates.rectangular import groove_state, rectangular_profile
from mixwet.wetting.mesh.topography import remesh_on
from mixwet.wetting.scene import Scene
from mixwet.wetting.substrate import Flat, Grooved

V = 1e-9   # the stability grid's drop: 1 uL, water-like (mixwet.bench.stability)


def _grooved(G, dp, theta=60.0, bond=1.0, **kw):
    """Stability-grid scene on grooves: the Young cap is G pitches wide, depth = dp pitch."""
    a = cap_radius(V, theta) * math.sin(math.radians(theta))
    p = 2 * a / G
    extra = {"ridge_width": kw.pop("ridge", 0.5) * p} if kw.get("profile") == "rectangular" else {}
    return _scene(theta, bond, V, Grooved(pitch=p, depth=dp * p, **kw, **extra))


def _valid(r):
    assert r.converged and abs(r.volume / V - 1) < 1e-10
    q = r.extra["quality"]
    assert q["inverted"] == 0 and q["min_quality"] > 1e-3
    assert all(math.isfinite(getattr(r, k)) for k in ("base_diameter_parallel", "height",
                                                      "energy", "aspect_ratio"))


# --- deep sinusoids -----------------------------------------------------------------------

def test_stability_grid_deep_sinusoid_converges():
    # the stability grid's case depth/pitch = 0.2 (theta 60, Bo 1, ~4 grooves wide) used to
    # stall (ConvergenceError after 60 Newton iterations at residual 0.68, 6 s): the round
    # start's branch of minima ends in collapsed triangles on 20 rings. Levels laid on the
    # coarser solution converge in a few steps (measured 5, 4, 4 on 20, 40, 80 rings).
    r = solve_mesh(_grooved(4.0, 0.2), tol=1e-3, grooves="explicit")
    _valid(r)
    assert r.error_estimate <= 1e-3
    assert max(r.extra["newton_iterations"][1:]) <= 9


@pytest.mark.parametrize("G", [4.0, 8.0])
@pytest.mark.parametrize("dp", [0.02, 0.1, 0.2, 0.3])
def test_groove_grid_converges_or_fails_fast(G, dp):
    # every case converges with a valid mesh and an exact volume, or raises a
    # ConvergenceError with its state within the Newton budget. Measured at tol 1e-3:
    # depth/pitch 0.02 .. 0.2 converge at 4 and 8 grooves wide; at 0.3 liquid fingers
    # along the valleys and the ring mesh cannot follow (ConvergenceError in <= 1.4 s).
    # Here tol 1e-2 keeps the test fast; the outcome must be the same.
    try:
        r = solve_mesh(_grooved(G, dp), tol=1e-2, grooves="explicit")
    except ConvergenceError as e:
        assert dp >= 0.3, f"depth/pitch {dp} must converge: {e}"
        assert e.state and "scene" in e.state and e.iterations <= 60
        return
    _valid(r)
    assert r.error_estimate <= 1e-2


def _groove_problem(n, dp=0.2, coarse=None):
    sc = _grooved(4.0, dp)
    L = V ** (1 / 3)
    g = GrooveSurface(sc.substrate.pitch / L, sc.substrate.depth / L, -0.5)
    th = math.degrees(math.acos(sc.substrate.roughness * 0.5))
    r, z, _ = cap_profile(th)
    m = build_from_profile(r, z, n)
    if coarse is None:
        X, D = m.X.copy(), m.D
        X[:, 2] += g.f(X[:, 1]) * (m.uv ** 2).sum(1)
    else:
        X, D = remesh_on(m, *coarse)
    return m, DropProblem(X, D, m.T, m.line, sc.bond_number, g.area, 1.0, groove=g)


def test_groove_levels_are_genuine_minima():
    # the converged points of a round-start level and of a level laid on it are minima, not
    # saddles: the Hessian projected on the volume constraint's tangent space has no
    # negative eigenvalue beyond round-off (dense eigenvalues, small meshes)
    m, pr = _groove_problem(8)
    s, p, _ = minimise(pr)
    m2, pr2 = _groove_problem(12, coarse=(pr.positions(s), m.uv))
    s2, p2, info = minimise(pr2)
    for prob, ss, pp in ((pr, s, p), (pr2, s2, p2)):
        _, g, _, gV, H = prob.evaluate(ss, pp)
        P = np.eye(len(g)) - np.outer(gV, gV) / (gV @ gV)
        ev = np.linalg.eigvalsh(P @ H.toarray() @ P)
        assert ev.min() > -1e-10 * np.abs(ev).max()
    assert info["iterations"] <= 9


def test_remeshed_start_follows_the_solved_footprint():
    # the finer level's start lies on the coarse solution: its contact line on the coarse
    # polygon (chords), its rings at uniform spacing, its triangles as good as the coarse
    # ones (measured 0.47 coarse -> 0.42 start on 10 -> 20 rings)
    m, pr = _groove_problem(10)
    s, _, _ = minimise(pr)
    Xc = pr.positions(s)
    qc = mesh_quality(Xc, m.T, pr.D)["min_quality"]
    f = build_from_profile(*cap_profile(60.0)[:2], 20)
    X, D = remesh_on(f, Xc, m.uv)
    assert mesh_quality(X, f.T, D)["min_quality"] > 0.8 * qc
    # every second fine line vertex is a coarse line vertex (6 n vertices per line)
    assert np.allclose(X[f.line[::2], :2], Xc[m.line, :2], atol=1e-12)
    assert np.allclose(np.linalg.norm(D, axis=1), 1.0)


# --- rectangular ridges ---------------------------------------------------------------------

def test_rectangular_profile_fields_are_consistent():
    # W' = w and w' = dw for the three footprint fields, f' and f'' (central differences,
    # step 1e-6: truncation ~1e-9 away from the flank ends where f''' jumps); the area
    # density is sqrt(1 + f'^2) to the Chebyshev tolerance 1e-13
    g = rectangular_profile(0.5, 0.05, 0.25, -0.5, 0.1, offset=0.03)
    y = np.random.default_rng(1).uniform(-1.7, 2.2, 4000)
    e = 1e-6
    for fld in (g.area, g.volume, g.gravity):
        assert np.abs((fld.W(y + e) - fld.W(y - e)) / (2 * e) - fld.w(y)).max() < 1e-8
    for fld in (g.area, g.gravity):
        assert np.abs((fld.w(y + e) - fld.w(y - e)) / (2 * e) - fld.dw(y)).max() < 1e-5
    assert np.abs((g.f(y + e) - g.f(y - e)) / (2 * e) - g.df(y)).max() < 1e-8
    assert np.abs(g.area.w(y) / -0.5 - np.sqrt(1 + g.df(y) ** 2)).max() < 1e-12
    # one period of true area: the flanks' arc length plus the flats
    assert g.area.W(np.array([0.5]))[0] - g.area.W(np.array([0.0]))[0] == pytest.approx(
        -0.5 * g.roughness * 0.5, rel=1e-13)


# the rectangular profile's derivatives: test_mesh_substrates.test_groove_problem_derivatives


def test_state_choice():
    # Wenzel when r cos(theta_Y) >= phi (cos(theta_Y) + 1) - 1 (module text); here
    # r = 1.2, phi = 0.5: the crossover is cos(theta_Y) = -0.5 / 0.7, theta_Y = 135.6 deg
    sub = Grooved(pitch=1.0, depth=0.1, profile="rectangular", ridge_width=0.5)
    assert groove_state(sub, 135.0)[0] == "wenzel" and groove_state(sub, 136.0)[0] == "cassie"
    assert groove_state(sub, 60.0) == ("wenzel", pytest.approx(0.6, abs=1e-15))


def test_stability_grid_rectangular_case_is_solved():
    # the stability grid's rectangular case (depth/pitch 0.1, ridge = pitch/2, ~4 grooves
    # wide) used to raise (the effective model refuses drops this narrow); auto now takes
    # the explicit model (Wenzel: theta_Y = 60 deg < 90)
    sub = Grooved(pitch=0.5e-3, depth=0.05e-3, profile="rectangular", ridge_width=0.25e-3)
    r = solve_mesh(_scene(60.0, 1.0, V, sub), tol=1e-2)
    _valid(r)
    assert r.extra["grooves"] == "explicit" and r.extra["groove_state"] == "wenzel"
    assert r.error_estimate <= 1e-2
    # the line pins at ridge edges across the grooves and slides along them: longer along
    # (measured aspect 1.051)
    assert r.aspect_ratio > 1.0


def test_rectangular_shallow_limit_is_flat():
    # depth -> 0: the Wenzel profile tends to the plane (same measurement on both: the
    # polygon area and the energy; a 1e-5 deep ridge perturbs them at ~1e-5)
    sub = Grooved(pitch=0.3, depth=1e-5, profile="rectangular", ridge_width=0.15)
    r = solve_mesh(Scene(volume=1.0, surface_tension=1.0, contact_angle=70.0, substrate=sub),
                   rings=12, grooves="explicit")
    f = solve_mesh(Scene(volume=1.0, surface_tension=1.0, contact_angle=70.0, substrate=Flat()),
                   rings=12)
    assert r.extra["groove_state"] == "wenzel"
    assert r.contact_area == pytest.approx(f.contact_area, rel=1e-4)
    assert r.energy == pytest.approx(f.energy, rel=1e-4)


def test_cassie_full_ridge_limit_is_flat():
    # ridge_width -> pitch in the Cassie state: the gaps vanish and the drop sits on the
    # flat ridge tops at theta_Y (gap fraction 1e-4 shifts cos(theta_CB) by
    # 1e-4 (1 + cos theta_Y) = 1.3e-5)
    sub = Grooved(pitch=0.3, depth=0.1, profile="rectangular", ridge_width=0.3 * (1 - 1e-4))
    sc = Scene(volume=1.0, surface_tension=1.0, contact_angle=150.0, substrate=sub)
    assert groove_state(sub, 150.0)[0] == "cassie"
    r = solve_mesh(sc, rings=12, grooves="explicit")
    f = solve_mesh(sc.replace(substrate=Flat()), rings=12)
    assert r.extra["groove_state"] == "cassie"
    assert r.energy == pytest.approx(f.energy, rel=1e-4)
    assert r.height == pytest.approx(f.height, rel=1e-4)


@pytest.mark.parametrize("offset", [0.0, 0.25])
def test_rectangular_symmetric_footprint_on_ridge_or_gap(offset):
    # a drop centred on a ridge (offset 0) or on a gap (offset = pitch/2): the energy is
    # even in x and y, so the solved footprint is symmetric about both axes to round-off
    g = rectangular_profile(0.5, 0.05, 0.25, -0.5, 0.1, offset=offset)
    th = math.degrees(math.acos(g.roughness * 0.5))
    r, z, _ = cap_profile(th)
    m = build_from_profile(r, z, 10)
    X = m.X.copy()
    X[:, 2] += g.f(X[:, 1]) * (m.uv ** 2).sum(1)
    pr = DropProblem(X, m.D, m.T, m.line, 1.0, g.area, 1.0, groove=g)
    s, _, _ = minimise(pr)
    P = pr.positions(s)[m.line]
    for k in (0, 1):
        assert abs(P[:, k].max() + P[:, k].min()) < 1e-9
    assert mesh_quality(pr.positions(s), m.T, pr.D)["inverted"] == 0


def test_cassie_drop_is_steeper_than_young():
    # on the ridge tops with the gaps bridged the apparent angle rises towards theta_CB =
    # acos(phi (cos theta_Y + 1) - 1) = 158.9 deg (phi = 0.5, theta_Y = 150); measured
    # 157.0 along / 168.2 across at 4 grooves wide, tol 1e-2
    r = solve_mesh(_grooved(4.0, 0.1, theta=150.0, profile="rectangular"), tol=1e-2,
                   grooves="explicit")
    _valid(r)
    assert r.extra["groove_state"] == "cassie"
    assert r.contact_angle_parallel > 152.0 and r.contact_angle_perpendicular > 152.0


# --- wide drops: graded meshes, depth continuation, auto -------------------------------------

def test_graded_mesh_family():
    # the line gets factor x 6 n vertices (here 6.7: ~200 grooves wide on 40 rings), the
    # interior stays as coarse as the uniform mesh, triangles stay near-equilateral
    # (measured min quality 0.47 / 0.47 on 20 / 40 rings)
    from mixwet.wetting.mesh.graded import build_graded, grading_eps

    r, z, _ = cap_profile(57.0)
    e = grading_eps(r, z, 20, 6.7)
    assert grading_eps(r, z, 40, 6.7) == pytest.approx(e, rel=1e-9)   # one family
    for n in (20, 40):
        m = build_graded(r, z, n, e)
        assert abs(len(m.line) - 6 * n * 6.7) <= 1
        counts = np.diff(m.ring_start)
        assert counts[0] == 1 and counts[1] == 6                 # apex and first ring
        assert np.all(np.diff(counts[n // 2:]) > 0)          # finer towards the line
        assert mesh_quality(m.X, m.T, m.D)["min_quality"] > 0.4
        assert len(m.X) < 0.1 * 3 * (6.7 * n) ** 2           # vs the uniform mesh


def test_wide_drop_on_shallow_grooves():
    # 100 grooves wide (depth/pitch 0.02): the uniform mesh would need 134 rings on the
    # middle level (~54000 vertices); the graded one has 20/40/80 rings with 804 to 3216
    # line vertices. Measured: 2.8 s, error estimate 2.5e-4, aspect 1.007.
    r = solve_mesh(_grooved(100.0, 0.02), tol=1e-2, grooves="explicit")
    _valid(r)
    assert r.error_estimate <= 1e-2
    assert len(r.extra["contact_line"]) > 6 * r.extra["levels"][-1] * 3
    assert r.extra["line_factor"] > 3
    # a shallow pattern: nearly round, angles near the Wenzel angle (60.0 deg here)
    assert r.aspect_ratio == pytest.approx(1.0, abs=0.02)


def test_auto_limits():
    from mixwet.wetting.mesh.substrates.grooves import AUTO_EXPLICIT_PITCHES, auto_mode

    # auto's limits are in base radii of pitches: 2x that many grooves wide
    assert AUTO_EXPLICIT_PITCHES == {"sinusoidal": 100.0, "rectangular": 10.0}
    assert auto_mode(_grooved(199.0, 0.1)) == "explicit"
    assert auto_mode(_grooved(201.0, 0.1)) == "effective"
    assert auto_mode(_grooved(19.0, 0.1, profile="rectangular")) == "explicit"
    assert auto_mode(_grooved(21.0, 0.1, profile="rectangular")) == "effective"


@pytest.mark.slow
def test_auto_falls_back_to_effective_where_explicit_fails():
    # 50 grooves wide at depth/pitch 0.2: the explicit model raises (measured: Newton at
    # residual 0.025 after its budget on 40 rings); both models apply here, so auto
    # returns the effective model's answer and records why (measured 8 s in all)
    r = solve_mesh(_grooved(50.0, 0.2), tol=1e-2)
    assert r.converged and r.extra["grooves"] == "effective"
    assert "did not converge" in r.extra["explicit_failure"]
    with pytest.raises(ConvergenceError) as e:
        solve_mesh(_grooved(50.0, 0.2), tol=1e-2, grooves="explicit")
    assert e.value.state


@pytest.mark.slow
def test_two_hundred_grooves_wide():
    # the widest measured: 200 grooves (depth/pitch 0.05): graded levels of 20/40/80 rings
    # with 804 / 1608 / 3216 line vertices (~49000 vertices on the finest). Measured at
    # tol 1e-3: 9.0 s, estimate 3.7e-4, aspect 1.007; here tol 1e-2
    r = solve_mesh(_grooved(200.0, 0.05), tol=1e-2)
    _valid(r)
    assert r.extra["grooves"] == "explicit" and r.extra["line_factor"] > 6
    assert r.error_estimate <= 1e-2


# ~10 s on the 2-core machine
@pytest.mark.slow
def test_a_refinement_whose_new_level_fails_takes_the_doubling(monkeypatch):
    """The held-out high-angle rectangular ridges of benchmarks/calibrate_mesh_estimate.py
    (GROOVED_HIGH: theta 105 deg, Bo 1, pitch 0.5 mm, depth/pitch 0.08, ridges 0.4 pitch) at
    tol 1e-3: 10/20/40 rings miss tol, the planned 27 rings fail (Newton's remeshed budget:
    residual 4e-5 after 30 steps; 21, 23 and 25 rings fail too) and the solve raised
    ConvergenceError (mixwet 2026-12-24), while tol 3e-3 and 3e-4 solved. The level loop
    now takes the doubling of the last level set instead of the failed plan."""
    from mixwet.wetting.mesh import levels

    failed = []
    inner = levels.solve_level

    def watched(problem, n, *a, **kw):
        try:
            return inner(problem, n, *a, **kw)
        except ConvergenceError:
            failed.append(n)
            raise

    monkeypatch.setattr(levels, "solve_level", watched)
    mm = 1e-3
    sc = _scene(105.0, 1.0, 1e-9, Grooved(pitch=0.5 * mm, depth=0.04 * mm, profile="rectangular",
                                           ridge_width=0.2 * mm))
    r = solve_mesh(sc, tol=1e-3, grooves="explicit")
    assert failed                       # the plan's level did fail
    assert r.converged and r.error_estimate <= 1e-3
    n1 = r.extra["levels"][1]
    assert n1 % 20 == 0 and n1 >= 40    # a doubling of the 10/20/40 set (then on)
