"""Levels whose contact line rides on a substrate surface z = f(y) (explicit grooves).

The level loop (:mod:`.levels`) calls these when a :class:`.problem.MeshProblem` carries a
``surface`` (an object with ``f``, ``df``, ``scaled`` and the contact-line fields ``area``,
``volume``, ``gravity``, e.g. :class:`.substrates.grooves.GrooveSurface`): the start mesh
laid onto the surface, the finer levels rebuilt on the coarser solution, the Newton budget
of such levels and the depth continuation of the first level of wide drops.

Start meshes rebuilt on a coarser solution. Why. On explicit grooves the contact line wiggles at the groove scale: it bulges along the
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
move directions are rebuilt the way :mod:`.build` builds them on the cap: the start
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

from ...errors import ConvergenceError
from .measure import mesh_quality
from .newton import DropProblem, minimise

__all__ = ["remesh_on", "laid_on", "remeshed_start", "check_start", "newton_budget",
           "solve_by_depth_continuation", "no_maintenance"]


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
    """Positions and move directions of ``mesh`` (a :class:`.build.RingMesh` topology)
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


def laid_on(mesh, groove):
    """Start positions of a ring mesh built on the cap, laid onto the grooves smoothly: the
    line on z = f(y), the lift f(y) u^2 fading to nothing at the apex (u the ring
    fraction)."""
    X = mesh.X.copy()
    X[:, 2] += groove.f(mesh.X[:, 1]) * (mesh.uv ** 2).sum(1)
    return X


# A level laid on the coarser level's solution starts next to its minimum: measured 3 to 9
# Newton iterations on sinusoids (depth/pitch 0.02 to 0.3, theta_Y 30 to 120 deg, 20 to 224
# rings), 6 to 23 on rectangular ridges (up to 7651 vertices). One that needs more than
# this has left the branch (its mesh is folding, or its line vertices are hopping between
# ridge edges): fail fast instead of spending the full budget (an iteration costs ~2 s
# at 30000 vertices: measured 58 s for 30 futile iterations on rectangular ridges).
_REMESHED_BUDGET = (30, 15)       # up to / above _LARGE vertices
_LARGE = 10000
# Smallest start-mesh quality (2 r_in / r_circ) worth a Newton solve: measured starts that
# converged had >= 0.16; below (depth/pitch 0.3, theta_Y 60 deg, liquid fingers along the
# valleys: 0.12 and 0.006) they folded within a few steps.
_MIN_START_QUALITY = 0.1


def newton_budget(maxiter: int, remeshed: bool, vertices: int = 0) -> int:
    """Newton iterations allowed for a groove level [-] (see _REMESHED_BUDGET)."""
    if not remeshed:
        return int(maxiter)
    return min(int(maxiter), _REMESHED_BUDGET[int(vertices > _LARGE)])


def remeshed_start(mesh, coarse, groove, state):
    """Start positions and move directions of a finer groove level laid on the solved
    ``coarse`` level (:func:`remesh_on`); a start whose triangles are already
    near-degenerate is refused (:func:`check_start`)."""
    X, D = remesh_on(mesh, coarse.X, coarse.uv)
    check_start(X, mesh.T, D, dict(state, coarse_rings=coarse.rings))
    return X, D


def check_start(X, T, D, state):
    """Refuse a remeshed start whose triangles are already near-degenerate.

    Raises
    ------
    ConvergenceError
        With the start quality as residual and ``state`` (scene, rings) attached.
    """
    q = mesh_quality(X, T, D)
    if q["inverted"] or q["min_quality"] < _MIN_START_QUALITY:
        raise ConvergenceError(
            "explicit grooves: the coarser level's contact line is too contorted for a ring "
            f"mesh (start quality {q['min_quality']:.3g} < {_MIN_START_QUALITY}; typically "
            "liquid fingers along deep valleys, which a mesh star-shaped about the apex cannot "
            "follow)", 0, float(q["min_quality"]), dict(state, quality=q))


# depth continuation of the first level of wide drops. A step is accepted only if Newton
# converges from the previous minimum within _STEP_BUDGET iterations: then the start lies in
# the quadratic basin of the continued minimum and the line stays on one branch. A step that
# needs more is retried at half the depth increment (from the same minimum), one that
# converges within _EASY_STEP iterations doubles the next increment. Measured (200 grooves
# wide, depth/pitch 0.05, 20 graded rings): the fixed steps 1/4, 1/2, 3/4, 1 stalled at 1/4
# on an AMD EPYC (residual 6e-4 rising to 1.9e-3 after 60 iterations, the same commit
# converged on an Intel Xeon: the outcome hung on round-off); steps 1/16, 1/8, 1/4, 1/2, 1
# took 12, 7, 6, 8, 13 iterations.
_FIRST_STEP = 1.0 / 16.0
_MIN_STEP = 1.0 / 512.0
_STEP_BUDGET = 20
_EASY_STEP = 10


def solve_by_depth_continuation(mesh, D, bond, groove, options):
    """First (coarsest) level of a wide drop, by continuation in the groove depth.

    Newton from the cap laid onto the full-depth grooves was measured to stall (100 and 200
    grooves wide, depth/pitch 0.1: residual 1e-2 and 7e-2 after 60 iterations), the contact
    line's hundreds of vertices each starting anywhere on a groove flank. The depth is
    raised instead from the flat Wenzel cap (the minimum at depth -> 0) in steps from
    _FIRST_STEP, each solve starting from the previous minimum; a step Newton does not
    finish within _STEP_BUDGET iterations is halved (down to _MIN_STEP), one it finishes
    within _EASY_STEP doubles the next. So the line follows one branch of minima, and
    whether the level converges does not hang on a Newton solve at the edge of its
    budget. ``mesh`` is the level's ring mesh, ``D`` its move directions, ``bond`` the Bond
    number [-]; each step's problem is the mesh laid on the scaled grooves
    (:func:`laid_on`) with their wetted-area wall. Returns (problem, s, pressure, info) at the
    full depth; info counts the Newton
    iterations of all steps and lists the steps as ``continuation`` [(depth fraction,
    iterations)] and ``continuation_margin``, the fewest iterations any accepted step left
    unused in its budget [-].

    Raises
    ------
    ConvergenceError
        When a step would fall below _MIN_STEP; its state says at which depth fraction.
    """
    s, t, dt, its, hist, steps, failed = None, 0.0, _FIRST_STEP, 0, [], [], 0
    budget = min(_STEP_BUDGET, int(options["maxiter"]))
    while t < 1.0:
        t_try = min(1.0, t + dt)
        g = groove if t_try == 1.0 else groove.scaled(t_try)
        prob = DropProblem(laid_on(mesh, g), D, mesh.T, mesh.line, bond, g.area, 1.0, groove=g)
        st = dict(options.get("state") or {}, depth_fraction=t_try)
        try:
            s_new, p, info = minimise(prob, s, gtol=options["gtol"], maxiter=budget, state=st)
        except ConvergenceError as e:
            its += e.iterations
            failed += 1
            dt *= 0.5
            if dt < _MIN_STEP:
                raise ConvergenceError(
                    f"explicit grooves: depth continuation stalled at depth fraction {t:.4g} "
                    f"(no step >= {_MIN_STEP:g} converged within {budget} Newton iterations)",
                    its, e.residual, dict(e.state, depth_fraction=t, continuation=steps)
                ) from None
            continue
        s, t = s_new, t_try
        its += info["iterations"]
        hist += info["history"]
        steps.append((t, info["iterations"]))
        if info["iterations"] <= _EASY_STEP:
            dt *= 2.0
    margin = budget - max(k for _, k in steps)
    return prob, s, p, dict(info, iterations=its, history=hist, continuation=steps,
                            continuation_margin=margin, continuation_retries=failed)


def no_maintenance(q):
    """The solver's mesh-maintenance report for a groove level, which is not maintained
    (its finer neighbour is rebuilt on it instead: :func:`remesh_on`); ``q`` its quality."""
    return {"rebuilt": False, "rebuilds": 0, "failed_rebuilds": 0, "flips": 0,
            "flip_rounds": 0, "newton_iterations": 0, "min_quality_before": q["min_quality"],
            "min_quality_after": q["min_quality"], "skipped": "explicit grooves"}
