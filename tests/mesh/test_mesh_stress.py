"""Stress: theta 5..175 deg, Bo 0..10, stripe contrasts, groove depth/pitch ratios. Each case
converges or raises ConvergenceError with its state; volume exact to 1e-10; no NaN; the
mesh has no inverted or degenerate triangles."""

import math

import numpy as np
import pytest

from mixwet.errors import ConvergenceError
from mixwet.wetting.mesh import solve_mesh
from mixwet.wetting.mesh.measure import mesh_quality
from mixwet.wetting.scene import Scene
from mixwet.wetting.substrate import Grooved, Striped


def _check(scene, flag_ok=False, **kw):
    try:
        r = solve_mesh(scene, **kw)
    except ConvergenceError as e:          # allowed, but it must carry its state
        assert e.iterations >= 0 and "scene" in e.state
        return None
    X, T = r.mesh
    assert np.isfinite(X).all()
    for k in ("base_diameter", "height", "energy", "pressure", "contact_angle",
              "base_diameter_parallel", "base_diameter_perpendicular", "error_estimate"):
        assert math.isfinite(getattr(r, k)), k
    assert abs(r.volume / scene.volume - 1) <= 1e-10
    q = r.extra["quality"]
    assert q["inverted"] == 0 and q["min_quality"] > 0.05
    # re-check validity independently of the solver's own report (move field = normals)
    a, b, c = X[T[:, 0]], X[T[:, 1]], X[T[:, 2]]
    n = np.cross(b - a, c - a)
    assert (np.linalg.norm(n, axis=1) > 1e-12 * np.abs(X).max() ** 2).all()
    if flag_ok and not r.converged:
        # an honest flag: the estimate says the result misses tol
        assert r.error_estimate > kw["tol"]
    else:
        assert r.converged and r.error_estimate <= kw.get("tol", math.inf)
    return r


@pytest.mark.parametrize("theta", [5, 15, 30, 60, 90, 120, 150, 165, 175])
@pytest.mark.parametrize("bo", [0.0, 1.0, 10.0])
def test_flat_theta_bond_grid(theta, bo):
    sc = Scene(volume=1.0, surface_tension=1.0, contact_angle=float(theta), density=bo, gravity=1.0)
    r = _check(sc, rings=8)
    if theta >= 170 and bo == 0:
        # near 180 deg without gravity the contact ring (6 vertices) moves almost
        # tangentially; a ConvergenceError with state is the allowed outcome (measured:
        # 175 deg fails at 8 rings, converges at 16 with a 10 % base-radius error)
        return
    assert r is not None                    # the rest of the grid converges (measured)
    # gravity flattens: the base is wider than the cap's (Bo > 0)
    cap = _check(sc.replace(density=0.0), rings=8) if bo > 0 else None
    if cap is not None:
        assert r.base_diameter > cap.base_diameter


@pytest.mark.parametrize("theta_s", [10.0, 45.0, 90.0, 135.0, 170.0])
@pytest.mark.parametrize("period", [0.3, 1.0])
def test_stripe_contrasts(theta_s, period):
    sc = Scene(volume=1.0, surface_tension=1.0, contact_angle=70.0,
               substrate=Striped(period=period, width=0.5 * period, contact_angle=theta_s))
    _check(sc, rings=6)


@pytest.mark.parametrize("ratio", [0.01, 0.05, 0.2, 0.5])
def test_groove_depth_pitch_ratios(ratio):
    sc = Scene(volume=9e-9, surface_tension=0.072, contact_angle=75.0, density=997.0,
               substrate=Grooved(pitch=1.6e-6, depth=ratio * 1.6e-6))
    # the effective model (base radius ~1000 pitches): converged, or converged=False where
    # the pinning edge is uncertain by whole grooves (each worth pitch / b ~ 1.6e-3 of the
    # width across, above tol: measured so for all four ratios at tol 1e-3), or a
    # ConvergenceError with its state
    r = _check(sc, flag_ok=True, tol=1e-3)
    if r is not None:
        assert r.aspect_ratio >= 1.0 - 1e-3        # never shorter along the grooves
        if not r.converged:
            assert r.extra["band_edge"]["uncertain_edges"] >= 1


def test_mesh_quality_detects_inversion():
    X = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    D = np.array([[0.0, 0, 1]] * 3)
    assert mesh_quality(X, np.array([[0, 1, 2]]), D)["inverted"] == 0
    assert mesh_quality(X, np.array([[0, 2, 1]]), D)["inverted"] == 1
