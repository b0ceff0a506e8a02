"""Mesh-quality maintenance of a converged level: redistribution and edge flips.

The minimiser moves each vertex along one fixed direction (:mod:`.build`), so it cannot
slide vertices along the surface. Where the drop deforms far from the start cap (a wide
wetting stripe, strong gravity, a non-wetting stripe pushing the line in) the contact-line
vertices bunch on the sides and spread at the ends, and the last band of triangles turns
into slivers (measured min quality 0.004-0.1 on striped scenes, against 0.46 on every round
flat mesh). Edge flips alone do not cure that (the slivers share their contact-line edge,
which cannot be flipped; measured: flips left the min quality at 0.03-0.2). What does:

1. **Redistribution** (a rebuild of the level's mesh on the converged surface). The
   converged ring mesh is read as a map of (ring, angle) onto the surface. Each meridian
   (fixed parametric angle) is re-divided at equal arc length from the apex to the contact
   line, then each new ring at equal arc length along itself, so that the contact line gets
   equal-arc spacing and the interior follows smoothly. The ring counts, the ring order and
   the triangles stay those of the level; the new vertices lie on the converged polygons, so
   the new start is the solution up to O(h^2).
2. **New move directions.** The contact-line vertices move along the outward horizontal
   normal of the new contact line (not the radial direction of the round start, which
   slides them along the line); the interior takes the old direction field interpolated to
   its new position plus the line correction blended in with weight (k/n)^2, the smooth
   blend of :mod:`.build`.
3. **Re-minimisation** on the rebuilt mesh, then **Lawson flips**
   (:func:`.quality.equiangulate`, vertices unchanged so the move coordinates stay valid)
   and re-minimisation, repeated until no edge flips.

Maintenance runs only on a level whose converged min quality is below :data:`Q_MIN`; every
other level is returned as it came, bit for bit (round flat meshes, 0.46, never qualify).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ...errors import ConvergenceError
from .newton import DropProblem, minimise
from .quality import equiangulate, mesh_quality

__all__ = ["Q_MIN", "Maintained", "maintain_quality", "redistribute"]

# Trigger of the maintenance [-] (quality 2 r_in / r_circ). The ring meshes of every round
# drop have 0.46 (min angle 30 deg, the zipper's triangles); a level below 0.25 (min angle
# about 15 deg) has been deformed by the solution, not built so.
Q_MIN = 0.25
_MAX_FLIP_ROUNDS = 5
_MAX_REBUILDS = 3
_TWO_PI = 2.0 * np.pi


def _ring_table(X, ring_start, phi):
    """Per ring k >= 1: (sorted parametric angles, positions / any field in that order)."""
    out = []
    for k in range(1, len(ring_start) - 1):
        sl = slice(ring_start[k], ring_start[k + 1])
        o = np.argsort(phi[sl], kind="stable")
        out.append((phi[sl][o], o + ring_start[k]))
    return out


def _eval_rings(table, F, F0, ang):
    """Field F (N, c) on every ring at the angles ang: (n + 1, len(ang), c); ring 0 = F0."""
    c = F.shape[1]
    out = np.empty((len(table) + 1, len(ang), c))
    out[0] = F0
    for k, (ph, idx) in enumerate(table, start=1):
        if len(ph) == 1:
            out[k] = F[idx[0]]
            continue
        for j in range(c):
            out[k, :, j] = np.interp(ang, ph, F[idx, j], period=_TWO_PI)
    return out


def _resample_polyline(P, t):
    """Points of the polylines P (K, L, 3) (K polylines of L points each, along axis 1) at
    normalised arc lengths t (K, q) in [0, 1]; returns the points (K, q, 3) and the
    fractional vertex index (K, q) of each."""
    seg = np.linalg.norm(np.diff(P, axis=1), axis=2)
    arc = np.concatenate([np.zeros((len(P), 1)), np.cumsum(seg, axis=1)], axis=1)
    arc = arc / np.where(arc[:, -1:] > 0, arc[:, -1:], 1.0)
    L = P.shape[1]
    out = np.empty(t.shape + (3,))
    frac = np.empty(t.shape)
    for i in range(len(P)):
        f = np.interp(t[i], arc[i], np.arange(L, dtype=float))
        k = np.clip(np.floor(f).astype(int), 0, L - 2)
        w = (f - k)[:, None]
        out[i] = (1 - w) * P[i, k] + w * P[i, k + 1]
        frac[i] = f
    return out, frac


def redistribute(X, D, ring_start, phi):
    """Equal-arc redistribution of a ring mesh on its own surface (see the module text).

    Parameters
    ----------
    X, D : ndarray (N, 3)
        Converged vertex positions [scaled length] and their move directions.
    ring_start : ndarray (n + 2,)
        Ring k occupies vertices ring_start[k]:ring_start[k+1] (ring 0 the apex, ring n the
        contact line).
    phi : ndarray (N,)
        Parametric angle [rad] of every vertex, increasing along each ring.

    Returns
    -------
    (X_new, D_new, phi_new)
        New positions and unit move directions, same vertex count and ring layout, and the
        new parametric angles.

    Examples
    --------
    >>> from mixwet.wetting.mesh.build import build_from_profile, cap_profile
    >>> r, z, _ = cap_profile(60.0)
    >>> m = build_from_profile(r, z, 4)
    >>> ph = np.arctan2(m.uv[:, 1], m.uv[:, 0]) % (2 * np.pi)
    >>> Xn, Dn, _ = redistribute(m.X, m.D, m.ring_start, ph)
    >>> bool(np.abs(Xn - m.X).max() < 0.05)   # a round cap is already nearly equal-arc
    True
    """
    n = len(ring_start) - 2
    m = np.diff(ring_start)
    table = _ring_table(X, ring_start, phi)
    # meridians at dense parametric angles: equal arc from the apex to the line
    Mm = max(64, 4 * int(m[-1]))
    A = np.arange(Mm) * (_TWO_PI / Mm)
    G = _eval_rings(table, X, X[0], A)                       # (n + 1, Mm, 3)
    sig = np.broadcast_to(np.arange(n + 1) / n, (Mm, n + 1))
    Q, kap = _resample_polyline(np.transpose(G, (1, 0, 2)), sig)  # (Mm, n + 1, ...)
    Q = np.transpose(Q, (1, 0, 2))                            # (n + 1, Mm, 3)
    kap = kap.T                                               # fractional ring index
    Xn = X.copy()
    phin = phi.copy()
    kapn = np.zeros(len(X))
    Aext = np.concatenate([A, [_TWO_PI]])
    for k in range(1, n + 1):
        # the new ring k: closed polygon Q[k] through the dense meridians, equal arcs
        P = np.concatenate([Q[k], Q[k][:1]])[None]
        t = (np.arange(m[k]) / m[k])[None]
        pts, f = _resample_polyline(P, t)
        sl = slice(ring_start[k], ring_start[k + 1])
        Xn[sl] = pts[0]
        phin[sl] = np.interp(f[0], np.arange(Mm + 1, dtype=float), Aext)
        kapn[sl] = np.interp(f[0], np.arange(Mm + 1, dtype=float),
                             np.concatenate([kap[k], kap[k][:1]]))
    # directions: the old field at the new parametric position (fractional ring, angle)
    Dn = np.empty_like(D)
    Dn[0] = D[0]
    for k in range(1, n + 1):
        sl = slice(ring_start[k], ring_start[k + 1])
        ka = kapn[sl]
        lo = np.clip(np.floor(ka).astype(int), 0, n - 1)
        w = (ka - lo)[:, None]
        ang = phin[sl]
        Dlo = _eval_at(table, D, D[0], lo, ang)
        Dhi = _eval_at(table, D, D[0], lo + 1, ang)
        vals = (1 - w) * Dlo + w * Dhi
        Dn[sl] = vals
    # contact line: outward horizontal normal of the new line polygon (counter-clockwise)
    line = np.arange(ring_start[n], ring_start[n + 1])
    P = Xn[line, :2]
    tng = np.roll(P, -1, 0) - np.roll(P, 1, 0)
    nl = np.stack([tng[:, 1], -tng[:, 0], np.zeros(len(P))], 1)
    nl /= np.linalg.norm(nl, axis=1)[:, None]
    dl = nl - Dn[line]
    # blend the line correction into the interior with weight (k/n)^2 (fractional k)
    for k in range(1, n + 1):
        sl = slice(ring_start[k], ring_start[k + 1])
        corr = np.stack([np.interp(phin[sl], phin[line], dl[:, j], period=_TWO_PI)
                         for j in range(3)], 1)
        Dn[sl] += (kapn[sl] / n)[:, None] ** 2 * corr
    Dn[line] = nl
    Dn /= np.linalg.norm(Dn, axis=1)[:, None]
    return Xn, Dn, phin


def stitch_angles(i0, a0, i1, a1):
    """Triangles joining ring A (vertices i0 + j at angles a0 [rad], increasing from 0) to
    ring B outside it (i1 + j, angles a1): the zipper of :func:`.build.stitch` on the
    actual angles, so rings whose vertices are not evenly spaced in angle are still joined
    vertex to nearest vertex."""
    m0, m1 = len(a0), len(a1)
    if m0 == 1:
        j = np.arange(m1)
        return np.stack([np.full(m1, i0), i1 + j, i1 + (j + 1) % m1], 1)
    # events: advancing along A (tag 0) or B (tag 1), at the angle of the vertex reached
    ang = np.concatenate([np.append(a0[1:], _TWO_PI), np.append(a1[1:], _TWO_PI)])
    tag = np.concatenate([np.zeros(m0, int), np.ones(m1, int)])
    order = np.lexsort((1 - tag, ang))
    tag = tag[order]
    ia = np.concatenate([[0], np.cumsum(tag == 0)[:-1]])
    ib = np.concatenate([[0], np.cumsum(tag == 1)[:-1]])
    third = np.where(tag == 1, i1 + (ib + 1) % m1, i0 + (ia + 1) % m0)
    return np.stack([i0 + ia % m0, i1 + ib % m1, third], 1)


def _eval_at(table, F, F0, rings, ang):
    """F interpolated on ring rings[i] at angle ang[i] (rings may differ per point)."""
    out = np.empty((len(ang), F.shape[1]))
    for k in np.unique(rings):
        sel = rings == k
        if k == 0:
            out[sel] = F0
            continue
        ph, idx = table[k - 1]
        if len(ph) == 1:
            out[sel] = F[idx[0]]
            continue
        for j in range(F.shape[1]):
            out[sel, j] = np.interp(ang[sel], ph, F[idx, j], period=_TWO_PI)
    return out


@dataclasses.dataclass(frozen=True, eq=False)
class Maintained:
    """A level after :func:`maintain_quality`: its problem, mesh, move amplitudes ``s``,
    ``pressure`` [-], Newton report ``newton`` (iterations of the re-solves added) and the
    maintenance ``report``."""

    problem: DropProblem
    mesh: object
    s: np.ndarray
    pressure: float
    newton: dict
    report: dict


def maintain_quality(prob, mesh, s, p, info, *, gtol=1e-10, maxiter=60, state=None,
                     force=False, q_min=Q_MIN, before=None) -> Maintained:
    """Keep a converged level's mesh well shaped (see the module text).

    Parameters
    ----------
    prob : DropProblem
        The level's problem, converged at ``s``; a rebuilt mesh gets the same energy and
        constraint (its bond, wall and volume).
    mesh : RingMesh
        Its ring mesh (X0, D, T, ring_start, uv as built).
    s, p : ndarray, float
        Converged move amplitudes and pressure.
    info : dict
        The minimiser's report for ``s``.
    gtol, maxiter, state
        The level's Newton settings and error state (:func:`.newton.minimise`).
    force : bool
        Maintain even above ``q_min`` (a level rebuilt for consistency with its neighbours).
    q_min : float
        Min quality [-] below which the level is maintained.
    before : dict, optional
        ``mesh_quality`` of the level at ``s``, if the caller has it.

    Returns
    -------
    Maintained
        The unchanged objects if no maintenance was needed (``report["rebuilt"]`` False);
        otherwise the maintained problem, mesh and solution, the Newton report with the
        added iterations, and a ``report`` with the flips, the rounds and the min quality
        and angle before and after.
    """

    def make_problem(X0, D, T):
        return DropProblem(X0, D, T, mesh.line, prob.bond, prob.wall, prob.V0,
                           groove=prob.groove)

    def solve(pr, s0):
        return minimise(pr, s0, gtol=gtol, maxiter=maxiter, state=state)

    X = prob.positions(s)
    if before is None:
        before = mesh_quality(X, mesh.T, mesh.D)
    rep = {"rebuilt": False, "rebuilds": 0, "failed_rebuilds": 0, "flips": 0, "flip_rounds": 0, "newton_iterations": 0,
           "min_quality_before": before["min_quality"],
           "min_angle_before_deg": before["min_angle_deg"]}
    if not force and before["inverted"] == 0 and before["min_quality"] >= q_min:
        return Maintained(prob, mesh, s, p, info,
                          dict(rep, min_quality_after=before["min_quality"],
                               min_angle_after_deg=before["min_angle_deg"]))
    phi = np.arctan2(mesh.uv[:, 1], mesh.uv[:, 0]) % _TWO_PI
    rs = mesh.ring_start
    D = mesh.D
    best = None
    its = fb = nf = 0
    hist = list(info["history"])
    for _ in range(_MAX_REBUILDS):
        Xn, Dn, phi = redistribute(X, D, rs, phi)
        if prob.groove is not None:      # the line stays on the grooves z = f(y)
            Xn[mesh.line, 2] = prob.groove.f(Xn[mesh.line, 1])
        T = np.concatenate([stitch_angles(rs[k], phi[rs[k]:rs[k + 1]], rs[k + 1],
                                          phi[rs[k + 1]:rs[k + 2]]) for k in range(len(rs) - 2)])
        Tf, k = equiangulate(Xn, T)
        rep["flips"] += k
        pr = make_problem(Xn, Dn, Tf)
        try:
            s1, p1, inf1 = solve(pr, None)
        except ConvergenceError:
            rep["failed_rebuilds"] += 1
            break
        its, fb, nf = its + inf1["iterations"], fb + inf1["fallbacks"], nf + inf1.get("factorisations", 0)
        hist += inf1["history"]
        rep["rebuilds"] += 1
        settled = False
        for _ in range(_MAX_FLIP_ROUNDS):
            Tn, k = equiangulate(pr.positions(s1), Tf)
            if k == 0:
                settled = True
                break
            rep["flips"] += k
            rep["flip_rounds"] += 1
            Tf = Tn
            pr1 = make_problem(Xn, Dn, Tf)      # same vertices and directions: s1 stays valid
            try:
                s1, p1, inf1 = solve(pr1, s1)
            except ConvergenceError:
                rep["failed_rebuilds"] += 1
                Tf = pr.T
                break
            pr = pr1
            its, fb, nf = its + inf1["iterations"], fb + inf1["fallbacks"], nf + inf1.get("factorisations", 0)
            hist += inf1["history"]
        X = pr.positions(s1)
        q = mesh_quality(X, Tf, Dn)
        if best is None or (q["inverted"], -q["min_quality"]) < (best[0]["inverted"],
                                                                 -best[0]["min_quality"]):
            best = (q, pr, dataclasses.replace(mesh, X=Xn, D=Dn, T=Tf), s1, p1, inf1, settled)
        if q["inverted"] == 0 and q["min_quality"] >= q_min:
            break
        D = Dn
    if best is None:     # no rebuild converged: the level stays as it was
        return Maintained(prob, mesh, s, p, info,
                          dict(rep, min_quality_after=before["min_quality"],
                               min_angle_after_deg=before["min_angle_deg"]))
    q, pr, mesh, s1, p1, inf1, settled = best
    rep.update(rebuilt=True, flips_settled=settled, newton_iterations=its,
               min_quality_after=q["min_quality"], min_angle_after_deg=q["min_angle_deg"])
    info = dict(inf1, iterations=info["iterations"] + its, fallbacks=info["fallbacks"] + fb,
                factorisations=info.get("factorisations", 0) + nf, history=hist)
    return Maintained(pr, mesh, s1, p1, info, rep)
