"""The fast paths of one mesh level against the definitions they replace: all rings stitched
at once, the volume projection as the root of its cubic, the KKT factorisations (QDLDL's
L D L^T and the pivoted LU fallbacks), the converged iterate's parts and the one-pass mesh quality."""

import numpy as np
import pytest

from mixwet.wetting.mesh import newton as nw
from mixwet.wetting.mesh.build import build_from_profile, cap_profile, stitch, stitch_rings
from mixwet.wetting.mesh.newton import DropProblem, minimise
from mixwet.wetting.mesh.quality import mesh_quality, triangle_min_angle_deg, triangle_quality
from mixwet.wetting.mesh.wall import striped_wall, uniform_wall


def _problem(n, bond=0.0, wall=None, theta=60.0):
    r, z, _ = cap_profile(theta, 1.0)
    m = build_from_profile(r, z, n)
    return DropProblem(m.X, m.D, m.T, m.line, bond, wall or uniform_wall(-0.5), 1.0), m


def test_stitch_rings_is_the_per_ring_stitch():
    # the one-lexsort stitch must give the very triangles of the per-ring loop (the ring
    # family, its Richardson calibration and every cached pattern depend on them)
    rng = np.random.default_rng(5)
    cases = [[1, 6], [1, 6, 12], [1] + list(6 * np.arange(1, 41))]
    cases += [[1] + list(rng.integers(2, 120, rng.integers(1, 25))) for _ in range(60)]
    cases += [[3, 6, 9]]       # no apex vertex: the per-ring fallback
    for m in cases:
        start = np.concatenate([[0], np.cumsum(m)])
        ref = np.concatenate([stitch(start[k], m[k], start[k + 1], m[k + 1])
                              for k in range(len(m) - 1)])
        assert np.array_equal(stitch_rings(m), ref)


@pytest.mark.parametrize("bond", [0.0, 2.0])
def test_cubic_projection_is_the_secant_root(bond):
    # V(s + beta d) is a cubic in beta: its root and the secant iteration on measured
    # volumes land on the same point of the line (to the secant's volume tolerance, 1e-14
    # relative) and both meet V = V0 to round-off
    prob, _ = _problem(8, bond)
    rng = np.random.default_rng(2)
    for scale in (1e-3, 0.05):
        s = scale * rng.normal(size=prob.N)
        a = prob._project_cubic(s)
        b = prob._project_secant(s)
        assert a is not None
        assert abs(prob.volume_only(a) - 1.0) <= 2e-14
        assert abs(prob.volume_only(b) - 1.0) <= 2e-14
        assert np.abs(a - b).max() <= 1e-12 * (1.0 + np.abs(s).max())


def _kkt_dense_reference(H, gV, shift=0.0):
    n = H.N
    K = np.zeros((n + 1, n + 1))
    K[:n, :n] = H.toarray() + shift * np.eye(n)
    K[:n, n] = K[n, :n] = gV
    return K


@pytest.mark.parametrize("rings", [4, 12])
def test_pivoted_kkt_lu_solves_the_kkt_system(monkeypatch, rings):
    # the fallback factorisations (LAPACK getrf/getrs below _DENSE_N unknowns, SuperLU
    # above) against numpy's dense solve of the same matrix
    monkeypatch.setattr(nw, "_USE_LDL", False)
    prob, _ = _problem(rings)
    E, g, V, gV, hess = prob.evaluate_lazy(prob.project_volume(np.zeros(prob.N)))
    H = hess(1.3)
    lu, n = nw._kkt_solve(H, gV)
    assert (n < nw._DENSE_N) == (rings == 4)
    K = _kkt_dense_reference(H, gV)
    b = np.random.default_rng(0).normal(size=n + 1)
    x = lu.solve(b)
    assert np.allclose(x, np.linalg.solve(K, b), rtol=0, atol=1e-11 * np.abs(x).max())


@pytest.mark.parametrize("rings", [4, 12, 24])
def test_ldl_refactorisation_solves_the_kkt_system(rings):
    # QDLDL on the upper triangle, then refactorised in place with other values (a shift,
    # another pressure): each solve against numpy's dense solve of its own matrix, and the
    # refactorised solver gives a fresh solver's solution bit for bit
    prob, _ = _problem(rings)
    E, g, V, gV, hess = prob.evaluate_lazy(prob.project_volume(np.zeros(prob.N)))
    nw._LDL.clear()
    b = np.random.default_rng(1).normal(size=prob.N + 1)
    xs = []
    for p, shift in ((1.3, 0.0), (1.7, 1e-3)):
        H = hess(p)
        f, n = nw._kkt_solve(H, gV, shift)
        x = f.solve(b)
        K = _kkt_dense_reference(H, gV, shift)
        assert np.allclose(x, np.linalg.solve(K, b), rtol=0, atol=1e-10 * np.abs(x).max())
        xs.append(x)
    assert len(nw._LDL) == 1          # one pattern: the second was a refactorisation
    nw._LDL.clear()
    fresh, _ = nw._kkt_solve(H, gV, 1e-3)
    assert np.array_equal(fresh.solve(b), xs[-1])


def test_ldl_zero_pivot_falls_back_to_the_pivoted_lu(monkeypatch):
    # an unpivoted L D L^T that meets a zero pivot is replaced by the pivoted LU of the
    # same matrix, which still solves it
    prob, _ = _problem(12)
    E, g, V, gV, hess = prob.evaluate_lazy(prob.project_volume(np.zeros(prob.N)))
    H = hess(1.3)

    def zero_pivot(pat, vals):
        raise RuntimeError("Input matrix is not quasi-definite")
    monkeypatch.setattr(nw, "_ldl", zero_pivot)
    lu, n = nw._kkt_solve(H, gV)
    b = np.random.default_rng(2).normal(size=n + 1)
    x = lu.solve(b)
    assert np.allclose(x, np.linalg.solve(_kkt_dense_reference(H, gV), b), rtol=0,
                       atol=1e-11 * np.abs(x).max())


@pytest.mark.parametrize("bond", [0.0, 1.3])
@pytest.mark.parametrize("striped", [False, True])
def test_parts_of_the_converged_iterate_are_the_definitions(bond, striped):
    # parts() takes the last fused evaluation's terms at a converged iterate; a fresh
    # problem (no evaluation cached) measures them from the term definitions
    wall = striped_wall(-0.5, -0.2, 0.5, 0.25, 0.0, 0.02) if striped else uniform_wall(-0.5)
    prob, m = _problem(6, bond, wall)
    s, p, info = minimise(prob)
    cached = prob.parts(s)
    assert prob._fused_at is not None and np.array_equal(prob._fused_at[0], s)
    fresh = DropProblem(m.X, m.D, m.T, m.line, bond, wall, 1.0).parts(s)
    for k, v in fresh.items():
        assert cached[k] == pytest.approx(v, rel=1e-13, abs=1e-15), k


def test_mesh_quality_is_the_triangle_definitions():
    # one-pass mesh_quality against triangle_quality / triangle_min_angle_deg, which keep
    # the per-edge norms and the arctan2 angles of their own definitions
    prob, m = _problem(8)
    rng = np.random.default_rng(4)
    X = prob.positions(0.02 * rng.normal(size=prob.N))
    q = mesh_quality(X, m.T, m.D)
    assert q["min_quality"] == pytest.approx(triangle_quality(X, m.T).min(), rel=1e-12)
    assert q["mean_quality"] == pytest.approx(triangle_quality(X, m.T).mean(), rel=1e-12)
    assert q["min_angle_deg"] == pytest.approx(triangle_min_angle_deg(X, m.T).min(), rel=1e-9)
    assert q["inverted"] == 0
    Xi = X.copy()
    Xi[m.line, 2] += 0.5        # fold the last band over: its triangles point inward
    assert mesh_quality(Xi, m.T, m.D)["inverted"] > 0
