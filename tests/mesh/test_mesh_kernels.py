"""Analytic gradients and Hessians of the mesh energies against finite differences, and
closed-form totals. Tolerances: central differences with step 1e-6 on O(1) coordinates
have truncation ~1e-12 and round-off ~1e-10, so 1e-7 separates a wrong formula (O(1)
discrepancy) from numerical noise."""

import math

import numpy as np
import pytest

from mixwet.wetting.mesh.build import build_from_profile, cap_profile, stitch
from mixwet.wetting.mesh.geometry import (
    AREA,
    GRAVITY,
    VOLUME,
    area_terms,
    gravity_terms,
    in_moves,
    in_xyz,
    volume_terms,
)
from mixwet.wetting.mesh.newton import DropProblem
from mixwet.wetting.mesh.wall import striped_wall, uniform_wall, wall_terms

FD_TOL = 1e-7


def _fd(f, x, eps=1e-6):
    x = np.asarray(x, float)
    out = []
    for i in range(x.size):
        e = np.zeros_like(x)
        e.flat[i] = eps
        out.append((f(x + e) - f(x - e)) / (2 * eps))
    return np.array(out)


@pytest.mark.parametrize("kernel", [area_terms, volume_terms, gravity_terms])
def test_triangle_kernels_match_finite_differences(kernel):
    rng = np.random.default_rng(3)
    X = rng.normal(size=(3, 3))
    T = np.array([[0, 1, 2]])
    _, g, H = kernel(X, T)
    gn = _fd(lambda x: kernel(x.reshape(3, 3), T, hessian=False)[0], X.ravel())
    Hn = _fd(lambda x: kernel(x.reshape(3, 3), T, hessian=False)[1].ravel(), X.ravel())
    assert np.abs(gn - g.ravel()).max() < FD_TOL
    assert np.abs(Hn - H[0]).max() < FD_TOL


def test_closed_forms_on_a_cap_mesh():
    # A fine cap mesh: area, volume and int z dV approach the sphere-cap closed forms
    # (error O(h^2); 64 rings put it below 1e-3).
    th = math.radians(60.0)
    r, z, R = cap_profile(60.0, 1.0)
    m = build_from_profile(r, z, 64)
    A = area_terms(m.X, m.T, hessian=False)[0]
    V = volume_terms(m.X, m.T, hessian=False)[0]
    Z = gravity_terms(m.X, m.T, hessian=False)[0]
    h = R * (1 - math.cos(th))
    assert A == pytest.approx(2 * math.pi * R * h, rel=1e-3)   # cap area 2 pi R h
    assert V == pytest.approx(1.0, rel=1e-3)
    # int z dV of a cap of height h: pi h^3 (4R - h)/12 - ... from z' = z + R cos(th):
    # int_0^h z pi (2R(z+d) - (z+d)^2 ...) ; do it numerically with a fine quadrature
    zz = np.linspace(0.0, h, 200001)
    rr2 = R ** 2 - (zz + R * math.cos(th)) ** 2
    Zq = np.trapezoid(math.pi * rr2 * zz, zz)
    assert Z == pytest.approx(Zq, rel=1e-3)


def test_wall_terms_uniform_is_area_and_derivatives():
    rng = np.random.default_rng(5)
    P = np.array([[1.0, 0.0], [0.3, 0.9], [-0.8, 0.4], [-0.6, -0.7], [0.5, -0.8]])
    P = P + 0.05 * rng.normal(size=P.shape)
    shoelace = 0.5 * np.sum(P[:, 0] * np.roll(P[:, 1], -1) - np.roll(P[:, 0], -1) * P[:, 1])
    assert wall_terms(P, uniform_wall(-0.5))[0] == pytest.approx(-0.5 * shoelace, rel=1e-14)
    for field in (uniform_wall(0.7), striped_wall(-0.5, 0.4, 0.6, 0.2, 0.1, 0.05)):
        E, g, H = wall_terms(P, field)
        gn = _fd(lambda x, field=field: wall_terms(x.reshape(-1, 2), field, hessian=False)[0], P.ravel())
        assert np.abs(gn - g.ravel()).max() < FD_TOL
        # assemble the per-edge blocks and compare with differences of the gradient
        m = len(P)
        Hf = np.zeros((2 * m, 2 * m))
        for i in range(m):
            j = (i + 1) % m
            idx = [2 * i, 2 * i + 1, 2 * j, 2 * j + 1]
            Hf[np.ix_(idx, idx)] += H[i]
        Hn = _fd(lambda x, field=field: wall_terms(x.reshape(-1, 2), field, hessian=False)[1].ravel(), P.ravel())
        assert np.abs(Hn - Hf).max() < 1e-6


def test_striped_wall_integrates_stripes():
    # A square [0, 1]^2 over stripes of period 0.25, width 0.1: area fraction 0.4, so
    # int w dA = 0.6 w_base + 0.4 w_stripe (tanh smoothing is symmetric about each edge).
    # edges along y are long: subdivide so the 6-point Gauss rule resolves the stripes
    t = np.linspace(0, 1, 401)[:-1]
    P = np.concatenate([np.stack([t, 0 * t], 1), np.stack([1 + 0 * t, t], 1),
                        np.stack([1 - t, 1 + 0 * t], 1), np.stack([0 * t, 1 - t], 1)])
    f = striped_wall(-0.5, 0.5, 0.25, 0.1, 0.125, 1e-3)
    assert wall_terms(P, f, hessian=False)[0] == pytest.approx(0.6 * -0.5 + 0.4 * 0.5, abs=1e-6)


def test_problem_hessian_in_move_coordinates():
    r, z, _ = cap_profile(70.0)
    m = build_from_profile(r, z, 3)
    for wall in (uniform_wall(-0.3), striped_wall(-0.3, 0.2, 0.5, 0.2, 0.05, 0.05)):
        pr = DropProblem(m.X, m.D, m.T, m.line, 1.7, wall, 1.0)
        s = np.random.default_rng(2).normal(size=pr.N) * 0.03
        E, g, V, gV, H = pr.evaluate(s, p=0.9)
        gn = _fd(lambda x, pr=pr: pr.evaluate(x, hessian=False)[0], s)
        Hn = _fd(lambda x, pr=pr: (lambda o: o[1] - 0.9 * o[3])(pr.evaluate(x, hessian=False)), s)
        assert np.abs(gn - g).max() < FD_TOL
        assert np.abs(Hn - H.toarray()).max() < FD_TOL
        assert pr.energy(s) == pytest.approx(E, rel=1e-14)


def test_stitch_is_a_closed_disk():
    # rings of 1, 6, 12 vertices: Euler characteristic of a disk V - E + F = 1
    T = np.concatenate([stitch(0, 1, 1, 6), stitch(1, 6, 7, 12)])
    e = np.unique(np.sort(np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]]), 1), axis=0)
    assert 19 - len(e) + len(T) == 1
    # every interior edge is shared by two triangles, boundary edges (12) by one
    all_e = np.sort(np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]]), 1)
    _, counts = np.unique(all_e, axis=0, return_counts=True)
    assert set(counts) == {1, 2} and np.sum(counts == 1) == 12


# Round-off bar of the fused-vs-definitions comparison: a 6-ring mesh has 216 triangles
# with O(1) coordinates; every quantity is a sum of at most a few hundred O(1) products,
# whose rounding error stays below ~1e-14 of the largest term. 1e-13 is 10x that and far
# below any formula error (O(1)) or a dropped term (the smallest, the gravity Hessian at
# bond 1.3, is ~1e-2 of the largest).
ROUND_OFF = 1e-13


def _close(u, v):
    u, v = np.asarray(u, float), np.asarray(v, float)
    return np.abs(u - v).max() <= ROUND_OFF * max(np.abs(v).max(), 1.0)


@pytest.mark.parametrize("bond", [0.0, 1.3])
@pytest.mark.parametrize("striped", [False, True])
def test_fused_evaluate_matches_the_term_definitions(bond, striped):
    # The fast flat-substrate path (DropProblem._evaluate_fused) against the terms as
    # defined once in geometry (AREA, VOLUME, GRAVITY) and wall.wall_terms, assembled by
    # DropProblem._evaluate_kernels: energy, gradients, volume and Hessian triplets agree
    # to round-off.
    r, z, _ = cap_profile(60.0, 1.0)
    m = build_from_profile(r, z, 6)
    wall = striped_wall(-0.5, -0.2, 0.5, 0.25, 0.0, 0.02) if striped else uniform_wall(-0.5)
    prob = DropProblem(m.X, m.D, m.T, m.line, bond, wall, 1.0)
    s = 0.01 * np.random.default_rng(1).normal(size=prob.N)
    fast = prob.evaluate(s, 0.7)
    ref = prob._evaluate_kernels(s, 0.7)
    for u, v in zip(fast[:4], ref[:4], strict=True):
        assert _close(u, v)
    assert np.array_equal(fast[4].rows, ref[4].rows) and np.array_equal(fast[4].cols, ref[4].cols)
    assert _close(fast[4].data, ref[4].data)
    E, g, V, gV, hess = prob.evaluate_lazy(s)
    assert _close(E, ref[0]) and _close(hess(0.7).data, ref[4].data)
    # the line-search energy and the measured parts are the same definitions
    parts = prob.parts(s)
    assert _close(prob.energy(s), ref[0]) and _close(parts["E"], ref[0])
    assert _close(parts["V"], ref[2]) and _close(prob.volume_only(s), ref[2])


@pytest.mark.parametrize("term", [AREA, VOLUME, GRAVITY], ids=lambda t: t.name)
def test_move_and_xyz_assemblies_are_one_form(term):
    # in_moves (one direction per vertex) is the xyz assembly projected on the
    # directions: g_s = D . g_X, H_s = D^T H_X D per triangle (round-off level)
    rng = np.random.default_rng(7)
    X = rng.normal(size=(5, 3))
    T = np.array([[0, 1, 2], [1, 3, 2], [2, 3, 4]])
    D = rng.normal(size=(5, 3))
    D /= np.linalg.norm(D, axis=1)[:, None]
    Dt = D[T]
    val, gs, Hs = in_moves(term, X, T, Dt)
    valx, gx, Hx = in_xyz(term, X, T)
    assert val == pytest.approx(valx, rel=1e-14)
    gs_v = np.bincount(T.ravel(), weights=gs.ravel(), minlength=len(X))
    assert _close(gs_v, np.einsum("ik,ik->i", gx, D))
    Dflat = Dt.reshape(len(T), 9)
    blocks = np.einsum("mp,mpq,mq->mpq", Dflat, Hx, Dflat).reshape(len(T), 3, 3, 3, 3).sum((2, 4))
    assert _close(Hs, blocks)


def test_footprint_extent_reads_crossings_off_a_cubic():
    # an ellipse (semi-axes 1.5, 1) sampled at m points, none on the centre lines: the
    # exact extents are 3 and 2; the chord between the two vertices around a crossing
    # sags by about r (pi / m)^2 / 2, which the cubic through four vertices removes to O(h^4)
    from mixwet.wetting.mesh.measure import _extent

    def errors(m):
        phi = 2 * np.pi * (np.arange(m) + 0.3) / m
        P = np.stack([1.5 * np.cos(phi), np.sin(phi)], 1)
        return abs(_extent(P, 0, 0.0) - 3.0), abs(_extent(P, 1, 0.0) - 2.0)

    e50, e100, e200 = errors(50), errors(100), errors(200)
    for k in (0, 1):
        assert e50[k] < 0.05 * (math.pi / 50) ** 2      # far below the chord's sag
        assert e50[k] / e100[k] > 10 and e100[k] / e200[k] > 10    # h^4: 16, the chord: 4
    # a vertex on the centre line is returned as it is
    phi = 2 * np.pi * np.arange(40) / 40
    P = np.stack([1.5 * np.cos(phi), np.sin(phi)], 1)
    assert _extent(P, 0, 0.0) == P[0, 0] - P[20, 0]
