"""Patterned substrates: chemically striped (explicit) and grooved (effective model)."""

import math

import numpy as np
import pytest

from mixwet.errors import ConvergenceError, InputError
from mixwet.wetting.mesh import solve_mesh
from mixwet.wetting.mesh.build import build_from_profile, cap_profile
from mixwet.wetting.mesh.newton import DropProblem, minimise
from mixwet.wetting.mesh.substrates.chemical import chemical_problem
from mixwet.wetting.scene import Scene
from mixwet.wetting.substrate import Flat, Grooved, Striped


def _unit(theta, sub, c=0.0):
    return Scene(volume=1.0, surface_tension=1.0, contact_angle=theta, density=c, gravity=1.0,
                 substrate=sub)


def test_equal_stripes_reduce_to_flat():
    # stripes of the same Young angle as the base: the flat drop (exact cap, 1e-4 tier)
    r = solve_mesh(_unit(60.0, Striped(period=0.5, width=0.25, contact_angle=60.0)), tol=1e-4)
    assert abs(0.5 * r.base_diameter_parallel / 0.9974575453 - 1) < 2e-4   # surface-evolver.md
    assert abs(0.5 * r.base_diameter_perpendicular / 0.9974575453 - 1) < 2e-4
    assert r.aspect_ratio == pytest.approx(1.0, abs=3e-4)


def test_wide_wetting_stripe_elongates_drop_along_it():
    # one 30-deg stripe (width 1) under a drop on 60 deg: liquid runs along the stripe
    r = solve_mesh(_unit(60.0, Striped(period=2.0, width=1.0, contact_angle=30.0)), tol=1e-3)
    assert r.aspect_ratio > 1.5
    # the ends sit on the stripe: local angle there is the stripe's Young angle (30 deg);
    # across, the line is pinned beyond the stripe in the 60-deg region: angle ~ 60
    assert r.contact_angle_parallel == pytest.approx(30.0, abs=1.0)
    assert r.contact_angle_perpendicular == pytest.approx(60.0, abs=1.5)
    assert abs(r.volume - 1.0) < 1e-10 and r.extra["quality"]["inverted"] == 0


def test_stripe_resolution_is_the_coarsest_line_spacing_over_the_smoothing():
    # the benchmark's striped scene (benchmarks/bench_mesh.py): rings 8 solves levels 4/8/16,
    # whose coarsest contact line has 6 x 4 vertices (6 n below ~100 deg)
    sc = _unit(60.0, Striped(period=3.0, width=1.0, contact_angle=50.0))
    a = solve_mesh(sc, rings=8, delta=0.3)
    cl = a.extra["contact_line"]
    perimeter = np.linalg.norm(np.roll(cl, -1, axis=0) - cl, axis=1).sum()
    assert len(cl) == 6 * 16
    # the coarsest level's 24-gon is shorter than the finest's 96-gon by ~0.3 %
    assert a.extra["stripe_resolution"] == pytest.approx(perimeter / 24 / 0.3, rel=0.01)
    # twice the rings halve it, a third of the smoothing (the default, a tenth of the
    # 1-wide stripe) triples it, up to the change of the line's length between the solves
    b = solve_mesh(sc, rings=16, delta=0.3)
    c = solve_mesh(sc, rings=8)
    assert b.extra["stripe_resolution"] == pytest.approx(a.extra["stripe_resolution"] / 2, rel=0.01)
    assert c.extra["stripe_resolution"] == pytest.approx(3 * a.extra["stripe_resolution"], rel=0.01)
    assert a.extra["stripe_resolution"] < 1.0 < c.extra["stripe_resolution"]
    assert "stripe_resolution" not in solve_mesh(_unit(60.0, Flat()), rings=8).extra


def test_high_angle_stripe_diameters_converge_across_vertex_parity():
    # theta 115 deg on 95 deg stripes (benchmarks/calibrate_mesh_estimate.py STRIPED_HIGH):
    # above ~100 deg the line's vertex count follows the circumference (101 on the 32-ring
    # level, 202 on 64), and the chord read off an odd line sagged by ~3e-4 of the diameter,
    # so its changes were -2.7e-4 and -3.0e-4 from 32 to 64 to 128 rings (order < 0). Read
    # off the cubic through the line's vertices they shrink like h^2 (4 per doubling)
    sc = Scene(volume=1.0, surface_tension=1.0, contact_angle=115.0,
               substrate=Striped(period=2.5, width=0.8, contact_angle=95.0))
    r = solve_mesh(sc, rings=64, delta=0.08)
    d = np.diff(r.extra["raw"]["base_diameter_parallel"])
    assert d[0] < 0 and d[1] < 0 and d[0] / d[1] > 2.0


def test_striped_solution_is_a_local_minimum():
    # the projected Hessian at the converged point has no negative eigenvalue (besides
    # round-off), i.e. Newton found a minimum, not a saddle
    sc = _unit(60.0, Striped(period=0.5, width=0.25, contact_angle=75.0))
    pb = chemical_problem(sc)
    wall = pb.wall
    r, z, _ = cap_profile(pb.start_angle)
    m = build_from_profile(r, z, 6)
    pr = DropProblem(m.X, m.D, m.T, m.line, 0.0, wall, 1.0)
    s, p, _ = minimise(pr)
    _, g, _, gV, H = pr.evaluate(s, p)
    P = np.eye(len(g)) - np.outer(gV, gV) / (gV @ gV)
    ev = np.linalg.eigvalsh(P @ H.toarray() @ P)
    assert ev.min() > -1e-10


def test_stripe_offset_is_a_translation():
    # the drop is centred on a stripe, so shifting the pattern changes nothing but position
    a = solve_mesh(_unit(60.0, Striped(period=0.5, width=0.25, contact_angle=90.0)), rings=6)
    b = solve_mesh(_unit(60.0, Striped(period=0.5, width=0.25, contact_angle=90.0, offset=0.1)),
                   rings=6)
    assert b.base_diameter_parallel == pytest.approx(a.base_diameter_parallel, rel=1e-8)
    assert b.energy == pytest.approx(a.energy, rel=1e-10)


@pytest.mark.parametrize("bad", [dict(period=0.0, width=0.1, contact_angle=30.0),
                                 dict(period=1.0, width=1.0, contact_angle=30.0),
                                 dict(period=1.0, width=0.5, contact_angle=180.0)])
def test_bad_stripes(bad):
    with pytest.raises(InputError):
        Striped(**bad)


@pytest.mark.parametrize("bad", [dict(pitch=-1e-6, depth=1e-7), dict(pitch=1e-6, depth=-1.0),
                                 dict(pitch=1e-6, depth=1e-7, profile="triangular"),
                                 dict(pitch=1e-6, depth=1e-7, profile="rectangular", ridge_width=2e-6)])
def test_bad_grooves(bad):
    with pytest.raises(InputError):
        Grooved(**bad)


CD = dict(pitch=1.6e-6, depth=0.4e-6)   # CD-like pitch (catalogue), a deep sinusoid


def _water(sub, theta=80.0):
    return Scene(volume=9e-9, surface_tension=0.072, contact_angle=theta, density=997.0, substrate=sub)


def test_grooved_effective_model():
    from mixwet.wetting.mesh.substrates.effective import groove_slope_deg

    sub = Grooved(**CD)
    r = solve_mesh(_water(sub), tol=1e-4)
    e = r.extra
    # along the grooves the free ends relax to the Wenzel angle cos = r cos(theta_Y)
    th_w = math.degrees(math.acos(sub.roughness * math.cos(math.radians(80.0))))
    assert e["wenzel_angle_deg"] == pytest.approx(th_w, rel=1e-12)
    # (angle measured at tol 1e-4 to ~0.1 deg; 0.3 allows for that)
    assert r.contact_angle_parallel == pytest.approx(th_w, abs=0.3)
    # across, the line is held at the Gibbs limit theta_Y + beta (secant to 0.01 deg, the
    # final snap to a groove edge moves b by < pitch = 1e-3 b: 0.3 deg covers both)
    beta = groove_slope_deg(sub)
    assert r.contact_angle_perpendicular == pytest.approx(80.0 + beta, abs=0.3)
    # so the drop is longer along the grooves, as on the seed's grooved polycarbonate
    assert r.aspect_ratio > 1.3
    assert r.base_diameter_perpendicular == pytest.approx(2 * e["band_half_width_m"], rel=0.02)
    assert abs(r.volume / 9e-9 - 1) < 1e-10


def test_shallow_grooves_approach_flat():
    # depth -> 0: r -> 1 and beta -> 0, so the flat axisymmetric drop (aspect 1)
    g = solve_mesh(_water(Grooved(pitch=1.6e-6, depth=1e-9)), tol=1e-3)
    f = solve_mesh(_water(Flat()), tol=1e-3)
    assert g.aspect_ratio == pytest.approx(1.0, abs=2e-3)
    assert g.base_diameter == pytest.approx(f.base_diameter, rel=2e-3)


def test_grooved_bad_wenzel():
    # r cos(theta) beyond -1: no Wenzel angle; a clear input error
    deep = Grooved(pitch=1e-6, depth=2e-6)
    assert deep.roughness * math.cos(math.radians(160.0)) < -1
    with pytest.raises(InputError) as e:
        solve_mesh(_water(deep, theta=160.0), tol=1e-3)
    assert "Wenzel" in str(e.value)


def test_zero_depth_grooves_are_flat():
    r = solve_mesh(_unit(60.0, Grooved(pitch=0.1, depth=0.0)), tol=1e-4)
    assert abs(r.base_radius / 0.9974575453 - 1) < 2e-4     # exact cap, surface-evolver.md


# --- explicit sinusoidal grooves ---------------------------------------------------------

def _sinusoidal_grooves():
    from mixwet.wetting.mesh.substrates.grooves import GrooveSurface

    return GrooveSurface(0.3, 0.08, -0.3)


def _rectangular_grooves():
    from mixwet.wetting.mesh.substrates.rectangular import rectangular_profile

    return rectangular_profile(0.3, 0.08, 0.15, -0.3, 0.05)


# Hessian tolerance: 1e-7 absolute separates formula errors on the sinusoid; the rectangular
# profile's rounded flanks (width 0.05) have curvatures ~ depth / 0.05^2 and |H| up to 25,
# where the central differences differ from H by 1.2e-7 (measured, 4.6e-9 |H|): 2e-8 |H|
@pytest.mark.parametrize("surface,h_tol,relative", [(_sinusoidal_grooves, 1e-7, False),
                                                    (_rectangular_grooves, 2e-8, True)],
                         ids=["sinusoidal", "rectangular"])
def test_groove_problem_derivatives(surface, h_tol, relative):
    # contact line on z = f(y): chain rule incl. f'' term, substrate volume and gravity
    # fields; finite differences as in test_mesh_kernels (1e-7 separates formula errors)
    r, z, _ = cap_profile(70.0)
    m = build_from_profile(r, z, 3)
    g = surface()
    pr = DropProblem(m.X, m.D, m.T, m.line, 1.3, g.area, 1.0, groove=g)
    s = np.random.default_rng(2).normal(size=pr.N) * 0.03
    E, gr, V, gV, H = pr.evaluate(s, p=0.9)

    def fd(f, x, eps=1e-6):
        return np.array([(f(x + e) - f(x - e)) / (2 * eps) for e in np.eye(x.size) * eps])

    assert np.abs(fd(lambda x: pr.evaluate(x, hessian=False)[0], s) - gr).max() < 1e-7
    assert np.abs(fd(pr.volume_only, s) - gV).max() < 1e-7
    Hn = fd(lambda x: (lambda o: o[1] - 0.9 * o[3])(pr.evaluate(x, hessian=False)), s)
    assert np.abs(Hn - H.toarray()).max() < h_tol * (max(1.0, np.abs(Hn).max()) if relative else 1.0)


def test_explicit_groove_volume_by_independent_integration():
    # a drop one pitch wide sitting on a crest: the substrate correction to the volume is
    # ~15 % here, so a wrong sign or a missing term fails. Reference: midpoint-rule
    # integral of (top surface - f(y)) on a 600^2 grid (edge error ~ 3e-4 relative).
    mtri = pytest.importorskip("matplotlib.tri")
    sub = Grooved(pitch=2.0, depth=0.2)
    r = solve_mesh(_unit(70.0, sub), rings=8, grooves="explicit")
    X, T = r.mesh
    tri = mtri.Triangulation(X[:, 0], X[:, 1], T)
    xs = np.linspace(X[:, 0].min(), X[:, 0].max(), 600)
    ys = np.linspace(X[:, 1].min(), X[:, 1].max(), 600)
    gx, gy = np.meshgrid(xs, ys)
    zt = mtri.LinearTriInterpolator(tri, X[:, 2])(gx, gy)
    f = 0.1 * np.cos(np.pi * gy)
    V = np.sum((zt.data - f)[~zt.mask]) * (xs[1] - xs[0]) * (ys[1] - ys[0])
    assert V == pytest.approx(1.0, rel=2e-3)
    assert abs(r.volume - 1.0) < 1e-10


def test_explicit_shallow_grooves_are_flat():
    r = solve_mesh(_unit(70.0, Grooved(pitch=0.3, depth=1e-5)), rings=12, grooves="explicit")
    f = solve_mesh(_unit(70.0, Flat()), rings=12)
    # same measurement on both (the polygon area): the 5e-6 groove perturbs it at ~1e-5
    assert r.contact_area == pytest.approx(f.contact_area, rel=1e-4)
    assert r.energy == pytest.approx(f.energy, rel=1e-4)


def test_explicit_grooves_newton_stops_at_the_tols_gradient():
    # a held-out high-angle groove drop (benchmarks/calibrate_mesh_estimate.py GROOVED_HIGH:
    # 1 uL water-like, theta 125 deg, Bo 0.3, pitch 0.4 mm, depth/pitch 0.06) at tol 1e-3:
    # with Newton to 1e-10 its 104-ring level (26,229 vertices) stalled at 5.2e-10, the
    # line search no longer resolving the energy's change, and the solve raised
    # ConvergenceError; Newton to newton_gtol(tol) = 1e-6 solves it (36/72/144 rings; its
    # change to a 58/116/232-ring solve, 0.14 of its estimate, is within that solve's own)
    from mixwet.bench.stability import grid_scene

    sc = grid_scene(125.0, 0.3, 1e-9, Grooved(pitch=0.4e-3, depth=0.024e-3))
    r = solve_mesh(sc, tol=1e-3, grooves="explicit")
    assert r.converged and r.error_estimate <= 1e-3
    assert max(r.extra["residuals"]) <= 1e-6


def test_explicit_and_effective_agree_along_the_grooves():
    # Where both apply (base radius ~10 pitches: the explicit model's upper end, the effective
    # model's lower end): the ends of the footprint slide along the grooves, so both give
    # the Wenzel angle there (68.9 deg). Measured: explicit 68.5, effective 68.9 deg.
    # Tolerance 1.0 deg: the angle at tol 1e-3 is measured to ~0.7 deg (0.1 deg at 1e-4,
    # tested above). Across the grooves the two differ by design (the effective model is
    # the advancing state, the explicit one the local minimum next to the Wenzel cap).
    # The explicit solve runs at tol 3e-3: its levels' pinned line positions make the raw
    # values oscillate by ~2e-3 between resolutions, which the error estimate now counts
    # (mesh.levels.observed_order_error), so tol 1e-3 takes 220 rings (30 s).
    sub = Grooved(pitch=0.09, depth=0.0135)
    ex = solve_mesh(_unit(70.0, sub), tol=3e-3, grooves="explicit")
    ef = solve_mesh(_unit(70.0, sub), tol=1e-3, grooves="effective")
    th_w = math.degrees(math.acos(sub.roughness * math.cos(math.radians(70.0))))
    assert ex.extra["grooves"] == "explicit" and ef.extra["grooves"] == "effective"
    assert ex.contact_angle_parallel == pytest.approx(th_w, abs=1.0)
    assert ef.contact_angle_parallel == pytest.approx(th_w, abs=1.0)
    assert ex.aspect_ratio >= 1.0 and ef.aspect_ratio >= 1.0
    assert abs(ex.volume - 1.0) < 1e-10 and ex.extra["quality"]["inverted"] == 0


def test_effective_model_refuses_narrow_drops():
    # a drop only ~5 pitches in radius: the pitch-quantised width makes the model meaningless
    with pytest.raises(ConvergenceError) as e:
        solve_mesh(_unit(70.0, Grooved(pitch=0.2, depth=0.03)), tol=1e-3, grooves="effective")
    assert "10 pitches" in str(e.value) and "scene" in e.value.state


def test_steep_ridges_keep_the_deposited_width():
    # rectangular ridges (beta = 90 deg) under theta_Y = 88 deg: the limit min(theta_Y + beta,
    # 175 deg) = 175 deg is out of reach (measured on the band probes: 172.1 deg at a_W/4,
    # 172.3 deg at 0.12 a_W), so the width across stays the Young cap's (catalogue CD-R
    # geometry, data/substrates.csv). theta_Y = 82 deg (limit 172 deg) used to be this test:
    # on quality-maintained meshes its probes reach 172 deg at b = 0.32 a_W (173.7 deg at
    # 0.312 a_W, tol 1e-3), so it pins at the Gibbs limit instead (test below).
    from mixwet.errors import MixwetWarning
    from mixwet.wetting.mesh.build import cap_radius

    sub = Grooved(pitch=1.6e-6, depth=2e-7, profile="rectangular", ridge_width=1.15e-6)
    with pytest.warns(MixwetWarning, match="as-deposited"):
        r = solve_mesh(_water(sub, theta=88.0), tol=1e-3)
    a_y = cap_radius(9e-9, 88.0) * math.sin(math.radians(88.0))
    assert r.extra["pinning"].startswith("as-deposited")
    assert r.base_diameter_perpendicular == pytest.approx(2 * a_y, rel=0.02)
    assert r.aspect_ratio > 1.0


@pytest.mark.slow
def test_steep_ridges_pin_at_the_gibbs_limit_when_reached():
    # theta_Y = 82 deg on the same rectangular ridges: limit 172 deg, reached for a band of
    # about 0.32 a_W (measured: 172.08 deg at the edge one pitch narrower, 171.85 deg at the
    # returned edge, tol 1e-3). The returned edge solves the pinning condition: at most the
    # limit there; the step between neighbouring edges (0.23 deg measured) bounds how far
    # below. 0.5 deg covers that step and the angle measurement at tol 1e-3.
    sub = Grooved(pitch=1.6e-6, depth=2e-7, profile="rectangular", ridge_width=1.15e-6)
    r = solve_mesh(_water(sub, theta=82.0), tol=1e-3)
    e = r.extra
    assert e["pinning"] == "Gibbs limit" and e["band_refinement"].startswith("edge search")
    assert 172.0 - 0.5 < r.contact_angle_perpendicular <= 172.0
    assert r.aspect_ratio > 2.0 and abs(r.volume / 9e-9 - 1) < 1e-10
    assert e["quality"]["inverted"] == 0 and e["quality"]["min_quality"] >= 0.25


@pytest.mark.parametrize("theta", [30.0, 36.0])
def test_wenzel_complete_wetting_spreads(theta):
    # catalogue CD-R geometry: rectangular grooves, r = 1 + 2 depth / pitch = 1.25, so
    # r cos(theta_Y) >= 1 below theta_Y = acos(0.8) = 36.87 deg: the grooves wick the liquid
    # (hemiwicking) and no finite drop exists: the library's "spreads" result, not an error
    import mixwet

    sub = Grooved(pitch=1.6e-6, depth=2e-7, profile="rectangular", ridge_width=1.15e-6)
    assert sub.roughness * math.cos(math.radians(theta)) >= 1.0
    for r in (solve_mesh(_water(sub, theta=theta), tol=1e-3),
              mixwet.solve(_water(sub, theta=theta), tol=1e-3)):
        assert r.spreads and r.tier == "none" and r.converged
        assert r.base_diameter == math.inf and r.height == 0.0
        assert "hemiwicking" in r.reason and "r = 1.25" in r.reason
        assert r.volume == 9e-9


def test_wenzel_cassie_side_refused():
    # r cos(theta_Y) <= -1 (theta_Y = 150 deg, r = 1.25): no Wenzel angle; refused by name
    sub = Grooved(pitch=1.6e-6, depth=2e-7, profile="rectangular", ridge_width=1.15e-6)
    with pytest.raises(InputError, match="Cassie") as e:
        solve_mesh(_water(sub, theta=150.0), tol=1e-3)
    assert e.value.parameter == "substrate"


@pytest.mark.slow
@pytest.mark.parametrize("theta", [58.39, 54.76])
def test_catalogue_cd_r_narrow_bands_converge_or_say_so(theta):
    # catalogue CD-R grooves (data/substrates.csv: rectangular, 50 deg side slope) under a
    # 9 uL drop at the angles of the methanol-water deviations run (ideal 56.8 %, simulated
    # 9 %): the Gibbs width is a narrow band (aspect ~4). The band search walks in from a_W
    # and retries probes the ring mesh cannot solve; 58.39 deg used to fail (an invalid mesh
    # at the a_W/4 probe) and now converges; 54.76 deg needs aspect > 4, which the ring mesh
    # cannot represent: it must then raise a ConvergenceError with its state, never return
    # a wrong converged answer.
    from mixwet.scenes import substrate_geometry

    sub = substrate_geometry("grooved-polycarbonate")
    try:
        r = solve_mesh(_water(sub, theta=theta), tol=1e-2)
    except ConvergenceError as e:
        assert theta < 58.0 and e.state and "scene" in e.state
        return
    e = r.extra
    if not r.converged:
        # saying so: the estimate misses tol because the pinning edge is uncertain by whole
        # grooves (measured at 54.76 deg: aspect 5.6, converged=False)
        assert r.error_estimate > 1e-2 and e["band_edge"]["uncertain_edges"] >= 1
        return
    assert r.error_estimate <= 1e-2 and e["pinning"] == "Gibbs limit"
    # across: the line at the Gibbs limit theta_Y + 50 deg (secant to 0.01 deg, the snap
    # to a groove edge and the tol-1e-2 angle measurement: 0.5 deg)
    assert r.contact_angle_perpendicular == pytest.approx(theta + 50.0, abs=0.5)
    assert r.base_diameter_perpendicular == pytest.approx(2 * e["band_half_width_m"], rel=0.02)
    assert r.aspect_ratio > 3.0 and abs(r.volume / 9e-9 - 1) < 1e-10
