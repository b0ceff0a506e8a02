"""Half meshes of mirror-symmetric drops (mixwet.wetting.mesh.mirror): the effective groove
model's band solves run on the y >= 0 half where the start mesh allows it, and must give
the whole mesh's answer.

Scene: the simulated-side Gibbs-regime drop of the grooved main job at 77.59 deg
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
