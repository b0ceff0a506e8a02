"""Reduced meshes of symmetric drops (mixwet.wetting.mesh.mirror): the effective groove
model's band solves run on the y >= 0 half where the start mesh allows it, drops on flat
substrates on one sextant of their round mesh, and both must give the whole mesh's answer.

Scenes: flat ones of V = 1, gamma = 1 (the benchmark's units) at the angles and Bond
numbers named; for the halves the simulated-side Gibbs-regime drop of the grooved main job at 77.59 deg
(tests/mesh/test_effective_start.py): 9 uL, gamma_lv 0.065 N/m on grooved-polycarbonate.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import mixwet.wetting.mesh.substrates.effective as effective
from mixwet.scenes import substrate_geometry
from mixwet.wetting.mesh.build import build_from_profile, cap_profile
from mixwet.wetting.mesh.levels import solve_problem
from mixwet.wetting.mesh.mirror import half_mesh
from mixwet.wetting.scene import Scene

SCENE = Scene(volume=9e-9, surface_tension=0.065, contact_angle=77.5878, density=990.0,
              gravity=9.80665, substrate=substrate_geometry("grooved-polycarbonate"))


@pytest.mark.parametrize("n", [8, 10, 20, 40])
def test_half_of_a_stretched_start_rebuilds_the_whole_mesh(n):
    r, z, _ = cap_profile(55.0)
    m = build_from_profile(r, z, n, stretch=1.34)
    h = half_mesh(m)
    assert h is not None
    assert 2 * len(h.T) == len(m.T)
    # on the plane: the apex and two vertices per ring, counted once
    assert 2 * len(h.X) - (2 * n + 1) == len(m.X)
    assert np.all(h.X[:, 1] >= 0.0)
    # the mirrored half is the whole mesh, vertex for vertex
    assert np.allclose(h.full_positions(h.X), m.X, rtol=0, atol=1e-13)
    # the half's line runs from the +x axis to the -x axis along y >= 0
    P = h.X[h.line]
    assert P[0, 1] == 0.0 and P[-1, 1] == 0.0 and P[0, 0] > 0 > P[-1, 0]
    assert len(h.line) == len(m.line) // 2 + 1


def test_round_zipper_has_no_half():
    """The round start's zipper stitches every sextant alike (a rotation, not a mirror
    pattern)."""
    r, z, _ = cap_profile(55.0)
    assert half_mesh(build_from_profile(r, z, 10)) is None


def _flipped_across():
    """A narrow band's stretched start whose edge flips crossed the plane y = 0."""
    pb = effective.band_problem(SCENE, 0.65 * 1.9e-3, 1.45)
    m = build_from_profile(*pb.started("cap").profile, 10, pb.started("cap").table,
                           stretch=1.45)
    return pb, m


def test_triangles_across_the_plane_are_halved_at_the_foot():
    """Each triangle across the plane has one corner on it and two mirror images Q, Q'; its
    half ends at the foot of Q (x_Q, 0, z_Q), which moves with Q: the halves' areas are half
    the whole triangles' and the mirrored half is the whole mesh."""
    from mixwet.wetting.mesh.geometry import AREA, total

    _, m = _flipped_across()
    y = m.X[:, 1][m.T]
    across = (y > 1e-12).any(1) & (y < -1e-12).any(1)
    assert across.sum() >= 2
    h = half_mesh(m)
    assert h is not None and h.tie is not None
    feet = np.arange(h.unknowns, len(h.X))
    assert len(feet) >= 1 and np.all(h.X[feet, 1] == 0.0)
    assert np.array_equal(h.X[feet][:, [0, 2]], h.X[h.tie[feet]][:, [0, 2]])
    assert len(h.T) == (len(m.T) - across.sum()) // 2 + across.sum()
    assert 2 * total(AREA, h.X, h.T) == pytest.approx(total(AREA, m.X, m.T), rel=1e-13)
    assert np.allclose(h.full_positions(h.X[: h.unknowns]), m.X, rtol=0, atol=1e-13)


@pytest.mark.parametrize("b_over, stretch", [(0.75, 1.34), (0.9, 1.15), (0.65, 1.45)])
def test_band_solve_on_the_half_is_the_whole_mesh_solve(b_over, stretch):
    """The same levels on half and whole meshes (Newton to 1e-10): the outputs agree to
    round-off amplified by Newton (measured at most 4.8e-13 and 1.6e-12 relative on 10/20/40
    rings; the error estimate, a difference of extrapolations, 2.7e-9 and 4.6e-10)."""
    pb = effective.band_problem(SCENE, b_over * 1.9e-3, stretch)
    half = solve_problem(pb, 1e-2, rings=20)
    whole = solve_problem(dataclasses.replace(pb, mirror=False), 1e-2, rings=20)
    assert all(half.extra["half_mesh"]) and not any(whole.extra["half_mesh"])
    assert half.extra["vertices"] == whole.extra["vertices"]
    for k in ("base_diameter_parallel", "base_diameter_perpendicular", "height", "energy",
              "lv_area", "contact_area", "contact_angle_parallel",
              "contact_angle_perpendicular", "volume"):
        assert getattr(half, k) == pytest.approx(getattr(whole, k), rel=1e-10), k
    assert half.error_estimate == pytest.approx(whole.error_estimate, rel=1e-6)
    assert half.extra["quality"]["triangles"] == whole.extra["quality"]["triangles"]
    assert half.extra["quality"]["min_quality"] == pytest.approx(
        whole.extra["quality"]["min_quality"], rel=1e-6)


# ---- sextants of round meshes on flat substrates ----------------------------------------

def _flat(theta, bond):
    from mixwet.wetting.mesh.substrates.chemical import chemical_problem

    return chemical_problem(Scene(volume=1.0, surface_tension=1.0, contact_angle=theta,
                                  density=bond, gravity=1.0))


@pytest.mark.parametrize("n", [2, 3, 4, 8, 17])
def test_sextant_of_a_round_mesh_is_a_sixth_of_it(n):
    from mixwet.wetting.mesh.mirror import sector_mesh

    r, z, _ = cap_profile(60.0)
    m = build_from_profile(r, z, n)
    q = sector_mesh(m)
    assert q is not None
    assert 6 * len(q.T) == len(m.T)
    assert 6 * (q.unknowns - 1) + 1 == len(m.X)      # the apex is its own orbit
    assert np.array_equal(q.full_positions(np.zeros(q.unknowns)), m.X)
    # the chain: a sixth of the line and the image of its first vertex, then the axis point
    assert len(q.line) == len(m.line) // 6 + 2
    P = q.X[q.line]
    assert np.all(P[-1] == 0.0) and np.all(q.D[q.line[-1]] == 0.0)
    turn = np.array([[0.5, -np.sqrt(0.75)], [np.sqrt(0.75), 0.5]])
    assert np.allclose(P[-2, :2], turn @ P[0, :2], rtol=0, atol=1e-14)


def test_sextant_problem_is_the_whole_problem_on_symmetric_moves():
    """At any symmetric move field the sextant's energy, volume, gradient and KKT Hessian
    are a sixth of the whole mesh's, summed over each orbit (the chain rule of s_full =
    s[of_full]); round-off level."""
    from mixwet.wetting.mesh.mirror import sector_mesh
    from mixwet.wetting.mesh.newton import DropProblem
    from mixwet.wetting.mesh.wall import uniform_wall

    r, z, _ = cap_profile(50.0)
    m = build_from_profile(r, z, 5)
    q = sector_mesh(m)
    wall = uniform_wall(-np.cos(np.radians(50.0)))
    whole = DropProblem(m.X, m.D, m.T, m.line, 1.3, wall, 1.0)
    part = DropProblem(q.X, q.D, q.T, q.line, 1.3, wall, 1.0 / 6.0, tie=q.tie)
    s = np.random.default_rng(3).normal(0.0, 0.02, q.unknowns)
    sf = s[q.of_full]
    E, g, V, gV, H = whole.evaluate(sf, p=0.7)
    Eh, gh, Vh, gVh, Hh = part.evaluate(s, p=0.7)
    P = np.zeros((len(m.X), q.unknowns))
    P[np.arange(len(m.X)), q.of_full] = 1.0
    assert 6 * Eh == pytest.approx(E, rel=1e-13)
    assert 6 * Vh == pytest.approx(V, rel=1e-13)
    assert np.allclose(6 * gh, P.T @ g, rtol=0, atol=1e-13)
    assert np.allclose(6 * gVh, P.T @ gV, rtol=0, atol=1e-13)
    assert np.allclose(6 * Hh.toarray(), P.T @ H.toarray() @ P, rtol=0, atol=1e-12)
    assert np.allclose(q.full_positions(s), whole.positions(sf), rtol=0, atol=0)


@pytest.mark.parametrize("theta, bond", [(30.0, 0.0), (60.0, 1.0), (90.0, 5.0)])
def test_flat_solve_on_the_sextant_is_the_whole_mesh_solve(theta, bond):
    """The same levels on sextant and whole meshes (Newton to 1e-10, rings fixed): the
    outputs agree to round-off amplified by Newton, the estimate to a small part of itself
    (measured: at most 9.3e-12 and 1.5e-8 relative; the min quality 6.7e-16)."""
    pb = _flat(theta, bond)
    part = solve_problem(pb, None, rings=8)
    whole = solve_problem(dataclasses.replace(pb, sextant=False), None, rings=8)
    assert all(part.extra["sextant_mesh"]) and not any(whole.extra["sextant_mesh"])
    assert part.extra["vertices"] == whole.extra["vertices"]
    for k in ("base_diameter_parallel", "base_diameter_perpendicular", "height", "energy",
              "lv_area", "contact_area", "contact_angle_parallel",
              "contact_angle_perpendicular", "volume", "pressure"):
        assert getattr(part, k) == pytest.approx(getattr(whole, k), rel=1e-10), k
    assert part.error_estimate == pytest.approx(whole.error_estimate, rel=1e-6)
    assert part.extra["quality"]["min_quality"] == pytest.approx(
        whole.extra["quality"]["min_quality"], rel=1e-9)


def test_steep_drops_without_a_sextant_are_solved_whole():
    """Above about 90 deg the rings near the line shrink and are not of 6 k vertices: no
    sextant, the whole mesh is solved."""
    from mixwet.wetting.mesh.mirror import sector_mesh

    assert sector_mesh(build_from_profile(*cap_profile(120.0)[:2], 8)) is None
    # nor where one triangle breaks the rotation pattern (its turned image is not a triangle)
    m = build_from_profile(*cap_profile(60.0)[:2], 8)
    T = m.T.copy()
    T[100, 0] = T[200, 0] if T[200, 0] not in T[100] else T[201, 0]
    assert sector_mesh(dataclasses.replace(m, T=T)) is None
    assert sector_mesh(m) is not None
    r = solve_problem(_flat(120.0, 0.0), None, rings=8)
    assert not any(r.extra["sextant_mesh"]) and r.converged


def test_a_sextant_below_the_quality_floor_hands_the_whole_mesh_its_solution(monkeypatch):
    """Where the sextant's solution would need quality maintenance (here forced: the floor
    raised above a round mesh's 0.46), the whole mesh is solved from it: the same answer,
    in at most two Newton steps per level (measured: none, the outputs the same to 2.6e-14)."""
    import mixwet.wetting.mesh.levels as levels

    pb = _flat(60.0, 1.0)
    part = solve_problem(pb, None, rings=8)
    monkeypatch.setattr(levels, "Q_MIN", 0.9)
    whole = solve_problem(pb, None, rings=8)
    assert all(part.extra["sextant_mesh"]) and not any(whole.extra["sextant_mesh"])
    assert max(whole.extra["newton_iterations"]) <= 2
    for k in ("base_diameter_parallel", "height", "energy", "pressure"):
        assert getattr(whole, k) == pytest.approx(getattr(part, k), rel=1e-10), k
