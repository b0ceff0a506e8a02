"""Elliptic start meshes for rivulet-like drops of the effective groove model.

The scene is the simulated-side drop of the grooved methanol-water main job that failed
from a round start (9 uL, gamma_lv = 0.05117 N/m, theta_Y = 54.76 deg, rho = 958.8 kg/m^3,
CD polycarbonate of the substrate catalogue): its values are copied from that job's scene.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from mixwet.errors import InputError
from mixwet.wetting.mesh.build import build_from_profile, cap_profile
from mixwet.wetting.mesh.levels import solve_problem
from mixwet.wetting.mesh.quality import equiangulate, mesh_quality, triangle_quality
from mixwet.wetting.mesh.substrates.effective import (
    band_problem,
    solve_grooved_effective,
    start_stretch_for_band,
)
from mixwet.wetting.scene import Scene
from mixwet.wetting.substrate import Grooved

SUB = Grooved(pitch=1.6e-6, depth=2e-7, profile="rectangular", ridge_width=1.15e-6,
              side_angle=50.0)
SCENE = Scene(volume=9e-9, surface_tension=0.05117, contact_angle=54.76328246451936,
              density=958.7850975073311, gravity=9.80665, substrate=SUB)


def _volume(X, T):
    a, b, c = X[T[:, 0]], X[T[:, 1]], X[T[:, 2]]
    return float(np.einsum("mk,mk->", a, np.cross(b, c))) / 6.0


def test_stretched_start_geometry():
    r, z, _ = cap_profile(60.0)
    round_ = build_from_profile(r, z, 16)
    m = build_from_profile(r, z, 16, stretch=2.0)
    # the map (2x, y/2, z) keeps the enclosed volume (closed by the flat base); the
    # discrete meshes differ only by the re-spaced ring angles: O(h^2), n = 16 -> < 1 %
    assert abs(_volume(m.X, m.T) / _volume(round_.X, round_.T) - 1) < 1e-2
    P = m.X[m.line]
    assert P[:, 0].max() / P[:, 1].max() == pytest.approx(4.0, rel=1e-12)
    # equal arcs on the contact line: the chords of equal arcs differ by the chord deficit
    # (kappa h)^2 / 24, largest at the ends (1.5 % measured at n = 16, ~0.4 % at n = 32)
    P32 = build_from_profile(r, z, 32, stretch=2.0).X[-192:]
    arcs = np.linalg.norm(np.roll(P32, -1, 0) - P32, axis=1)
    assert arcs.max() / arcs.min() < 1.01
    # move directions of the line: horizontal unit outward normals of the ellipse
    # (x/4)^2 + y^2 = r^2, normal proportional to (x/16, y)
    D = m.D[m.line]
    nrm = np.stack([P[:, 0] / 16, P[:, 1]], 1)
    nrm /= np.linalg.norm(nrm, axis=1)[:, None]
    assert np.allclose(D[:, :2], nrm, atol=1e-12) and np.allclose(D[:, 2], 0, atol=1e-12)
    q = mesh_quality(m.X, m.T, m.D)
    assert q["inverted"] == 0


def test_stretched_start_rejects_shrink():
    with pytest.raises(InputError, match="stretch"):
        build_from_profile(*cap_profile(60.0)[:2], 8, stretch=0.5)


@pytest.mark.parametrize("frac", [0.45, 0.35])
def test_rivulet_band_solves_valid_mesh(frac):
    """Bands at 0.45 and 0.35 a_W (aspect ratios 3.8 and 5.7; both raise from the round
    start): converge from the elliptic, equiangulated start with no inverted or degenerate
    triangles. Bound: min quality 0.5 (measured 0.63 and 0.67 on the 16-ring mesh; the
    stretched start without edge flips gave 0.17 and 0.11)."""
    from mixwet.wetting.mesh.build import cap_radius
    from mixwet.wetting.mesh.substrates.effective import _wenzel_cos

    th_w = math.degrees(math.acos(_wenzel_cos(SCENE)))
    a_w = cap_radius(SCENE.volume, th_w) * math.sin(math.radians(th_w))
    b = frac * a_w
    st = start_stretch_for_band(b, a_w)
    r = solve_problem(band_problem(SCENE, b, st), 1e-3, rings=8)
    q = r.extra["quality"]
    assert q["inverted"] == 0 and q["min_quality"] > 0.5
    rep = mesh_quality(*r.mesh)
    assert rep["degenerate"] == 0 and rep["min_angle_deg"] > 20.0   # measured 29.4, 28.1
    assert r.aspect_ratio > 3.0
    assert r.extra["volume_error"] < 1e-10
    # the footprint stays in the band (barrier at |y| = b, smoothing b / 50)
    assert np.abs(r.extra["contact_line"][:, 1]).max() < 1.05 * b


@pytest.mark.slow
def test_main_job_case_converges_or_raises():
    """The 54.76 deg case of the grooved main job: converges now (it raised from the round
    start); the footprint is elongated along the grooves and the mesh valid."""
    r = solve_grooved_effective(SCENE, 1e-2)
    q = r.extra["quality"]
    # measured 0.68 on the finest mesh (0.10 before the edge flips)
    assert q["inverted"] == 0 and q["min_quality"] > 0.5
    assert r.aspect_ratio > 3.0
    # theta_W = 43.8 deg > 38.15 deg: no rivulet limit, the band comes from the Gibbs search
    assert r.extra["pinning"] == "Gibbs limit" and r.extra["rivulet_limit_deg"] is None


def test_rivulet_limit_closed_form():
    from mixwet.wetting.mesh.substrates.effective import rivulet_limit_deg

    for th_w in (5.0, 20.9, 33.6, 38.0):
        t = math.radians(rivulet_limit_deg(th_w))
        # the root of theta / sin theta + cos theta = 2 cos theta_W (module text), to
        # round-off: bisection to 1e-15 rad on a function of slope O(1)
        assert t / math.sin(t) + math.cos(t) == pytest.approx(2 * math.cos(math.radians(th_w)),
                                                              abs=1e-12)
        assert 0 < t <= math.pi / 2
    # no root once 2 cos theta_W <= pi / 2, the minimum of the left side (at 90 deg)
    edge = math.degrees(math.acos(math.pi / 4))
    assert rivulet_limit_deg(edge + 1e-9) is None and rivulet_limit_deg(60.0) is None
    assert rivulet_limit_deg(edge - 1e-6) == pytest.approx(90.0, abs=0.5)


def test_low_wenzel_angle_keeps_deposited_width():
    """theta_Y = 48.22 deg on the same grooves (the main job's 12.3 % simulated drop, values
    copied from its scene): theta_W = 33.6 deg, rivulet limit 66.3 deg below the Gibbs limit
    98.2 deg, so the band is the Young cap's footprint and the mesh is a mild ellipse."""
    from mixwet.wetting.mesh.build import cap_radius

    sc = Scene(volume=9e-9, surface_tension=0.04721, contact_angle=48.21997878915469,
               density=SCENE.density, gravity=9.80665, substrate=SUB)
    with pytest.warns(Warning, match="rivulet"):
        r = solve_grooved_effective(sc, 1e-2)
    assert r.extra["pinning"].startswith("as-deposited")
    a_y = cap_radius(sc.volume, sc.contact_angle) * math.sin(math.radians(sc.contact_angle))
    # the band is a_Y snapped up to the next ridge edge (at most one pitch further)
    assert a_y <= r.extra["band_half_width_m"] <= a_y + SUB.pitch
    q = r.extra["quality"]
    assert q["inverted"] == 0 and q["min_quality"] > 0.5     # measured 0.79


@pytest.mark.parametrize("stretch", [1.5, 2.0])
def test_equiangulation_of_stretched_start(stretch):
    """Lawson flips on the stretched start: same vertices and contact line, a valid
    oriented triangulation of the same disk, and better triangles. Bound: min quality 0.6,
    min angle 30 deg (measured 0.72/35.5 deg at 1.5 and 0.69/34.6 deg at 2.0 on 16 rings;
    the unflipped meshes: 0.16/14.3 deg and 0.06/8.1 deg)."""
    r, z, _ = cap_profile(45.0)
    m = build_from_profile(r, z, 16, stretch=stretch)
    raw = build_from_profile(r, z, 16, stretch=stretch, equiangulate=False)
    assert np.array_equal(m.X, raw.X) and np.array_equal(m.line, raw.line)
    assert len(m.T) == len(raw.T)
    # same boundary: edges used once are exactly the contact-line edges, in both meshes
    for T in (m.T, raw.T):
        e = np.sort(np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]]), 1)
        u, cnt = np.unique(e, axis=0, return_counts=True)
        assert cnt.max() == 2
        bnd = u[cnt == 1]
        ln = np.sort(np.stack([m.line, np.roll(m.line, -1)], 1), 1)
        assert np.array_equal(np.unique(ln, axis=0), bnd)
    # same projected area (the flips tile the same footprint, all triangles up-facing)
    def proj_area(T):
        a, b, c = m.X[T[:, 0]], m.X[T[:, 1]], m.X[T[:, 2]]
        return 0.5 * np.cross(b - a, c - a)[:, 2]
    assert np.all(proj_area(m.T) > 0)
    assert proj_area(m.T).sum() == pytest.approx(proj_area(raw.T).sum(), rel=1e-12)
    rep = mesh_quality(m.X, m.T, m.D)
    assert rep["inverted"] == 0 and rep["degenerate"] == 0
    assert rep["min_quality"] > 0.6 and rep["min_angle_deg"] > 30.0
    assert rep["min_quality"] > 3 * triangle_quality(raw.X, raw.T).min()
    # idempotent: a second pass finds nothing to flip
    assert equiangulate(m.X, m.T)[1] == 0


def test_disjoint_flip_selection_is_the_sequential_greedy():
    """The flips of one sweep are chosen by rounds; the choice must be the sequential
    greedy's (candidates in gain order, each taking its two triangles if both are free),
    so that the flipped meshes do not depend on how the selection is computed. Random
    conflict sets, including ones sharing triangles in chains."""
    from mixwet.wetting.mesh.quality import _greedy_disjoint

    rng = np.random.default_rng(7)
    for _ in range(100):
        M = int(rng.integers(2, 400))
        n = int(rng.integers(1, 600))
        t1, t2 = rng.integers(0, M, n), rng.integers(0, M, n)
        cand = rng.permutation(n)[: int(rng.integers(1, n + 1))]
        used = np.zeros(M, bool)
        take = []
        for k in cand:
            if not (used[t1[k]] or used[t2[k]]):
                used[t1[k]] = used[t2[k]] = True
                take.append(k)
        got, got_used = _greedy_disjoint(cand, t1, t2, M)
        assert got.tolist() == take
        assert np.array_equal(got_used, used)
