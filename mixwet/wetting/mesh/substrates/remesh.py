"""Start meshes rebuilt on a coarser solution (explicit grooves).

Why. On explicit grooves the contact line wiggles at the groove scale: it bulges along the
valleys, runs straight along a ridge flank and turns sharp corners where the two meet
(measured at depth/pitch 0.2, theta_Y 60 deg, Bo 1, 4 grooves wide: the footprint radius
varies by 15 % around the line). A ring mesh built on the round cap reaches that shape only
by moving its last rings far along their fixed, nearly radial directions; the band of
triangles next to the line is squeezed where the line bulges, and on fine meshes (20 rings
and more) the branch of minima that Newton follows from the round start ends in collapsed
triangles (min quality 0.47 -> 0.0003 as depth/pitch grows from 0.15 to 0.196 on 20 rings,
with the Hessian positive definite all the way: a limit of the mesh, not of the physics).

What. The finer levels start instead from a ring mesh laid on the coarser level's solved
surface: every fine vertex (ring fraction u, angle phi) goes to the point at arc-length
fraction u along the coarse surface's meridian at phi (the coarse rings interpolated
periodically in phi), so the rings follow the solved footprint at uniform spacing. The
move directions are rebuilt the way :mod:`..build` builds them on the cap: the start
surface's vertex normal blended (weight u^2) into the horizontal outward normal of the
contact line, which is also the direction of the line vertices themselves (a line vertex
moved along the line only re-parametrises it).

The fine level then has the coarse level's state as its start: Newton corrects it by a
fraction of the fine mesh size and stays on the same branch of (possibly pinned,
metastable) minima. The levels are no longer a self-similar family, so the solver's
error estimate uses the h^2 order for every output.
"""

from __future__ import annotations

import numpy as np

__all__ = ["remesh_on"]


def _rings_at(Xc, uvc, phi):
    """Coarse surface points on every coarse ring at the angles ``phi``.

    Returns (n_c + 1, len(phi), 3): ring 0 (apex) to the contact line, each ring
    interpolated periodically-linearly in its own parametric angle.
    """
    u_c = np.hypot(uvc[:, 0], uvc[:, 1])
    ph_c = np.arctan2(uvc[:, 1], uvc[:, 0])
    rings = np.unique(np.round(u_c, 12))
    out = np.empty((len(rings), len(phi), 3))
    for i, u in enumerate(rings):
        sel = np.flatnonzero(np.abs(u_c - u) < 1e-9)
        if len(sel) == 1:
            out[i] = Xc[sel[0]]
            continue
        o = sel[np.argsort(ph_c[sel])]
        for k in range(3):
            out[i, :, k] = np.interp(phi, ph_c[o], Xc[o, k], period=2 * np.pi)
    return out


def _vertex_normals(X, T):
    a, b, c = X[T[:, 0]], X[T[:, 1]], X[T[:, 2]]
    n = np.cross(b - a, c - a)
    out = np.zeros_like(X)
    for k in range(3):
        np.add.at(out, T[:, k], n)
    return out / np.linalg.norm(out, axis=1)[:, None]


def remesh_on(mesh, Xc, uvc):
    """Positions and move directions of ``mesh`` (a :class:`..build.RingMesh` topology)
    laid on the solved coarse surface ``Xc`` with parametric coordinates ``uvc``.

    Parameters
    ----------
    mesh : RingMesh
        The fine ring mesh (its T, line, ring_start and uv are kept).
    Xc : ndarray (Nc, 3)
        Solved vertex positions of the coarser level [scaled length].
    uvc : ndarray (Nc, 2)
        Their parametric disk coordinates.

    Returns
    -------
    X, D : ndarray (N, 3)
        Start positions and unit move directions of the fine mesh.

    Examples
    --------
    >>> from mixwet.wetting.mesh.build import build_from_profile, cap_profile
    >>> r, z, _ = cap_profile(60.0)
    >>> c, f = build_from_profile(r, z, 6), build_from_profile(r, z, 12)
    >>> X, D = remesh_on(f, c.X, c.uv)
    >>> P = X[f.line]
    >>> bool(np.allclose(np.hypot(P[:, 0], P[:, 1]), np.hypot(*c.X[c.line[0], :2]), rtol=1e-2))
    True
    """
    uv = mesh.uv
    u = np.hypot(uv[:, 0], uv[:, 1])
    phi = np.arctan2(uv[:, 1], uv[:, 0])
    P = _rings_at(Xc, uvc, phi)                                   # (nc + 1, N, 3)
    seg = np.linalg.norm(np.diff(P, axis=0), axis=2)              # (nc, N)
    S = np.concatenate([np.zeros((1, len(u))), np.cumsum(seg, 0)])
    target = u * S[-1]
    # segment holding each target arc length, then linear interpolation inside it
    k = np.clip((S[1:] < target[None]).sum(0), 0, len(seg) - 1)
    idx = np.arange(len(u))
    t = np.where(seg[k, idx] > 0, (target - S[k, idx]) / np.where(seg[k, idx] > 0,
                                                                  seg[k, idx], 1.0), 0.0)
    X = P[k, idx] + t[:, None] * (P[k + 1, idx] - P[k, idx])
    X[u == 0] = P[0, u == 0]
    # horizontal outward normal of the fine contact line, then for every vertex the one
    # at its angle (the line vertices sit at increasing phi, counter-clockwise)
    line = mesh.line
    L = X[line, :2]
    tan = np.roll(L, -1, 0) - np.roll(L, 1, 0)
    h = np.stack([tan[:, 1], -tan[:, 0]], 1)
    h /= np.linalg.norm(h, axis=1)[:, None]
    ph_l = phi[line]
    o = np.argsort(ph_l)
    hx = np.interp(phi, ph_l[o], h[o, 0], period=2 * np.pi)
    hy = np.interp(phi, ph_l[o], h[o, 1], period=2 * np.pi)
    H = np.stack([hx, hy, np.zeros_like(hx)], 1)
    H /= np.linalg.norm(H, axis=1)[:, None]
    Nv = _vertex_normals(X, mesh.T)
    w = (u ** 2)[:, None]
    D = (1 - w) * Nv + w * H
    D[line] = H[line]
    D /= np.linalg.norm(D, axis=1)[:, None]
    return X, D
