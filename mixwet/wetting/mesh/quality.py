"""Triangle quality and equiangulation (Lawson edge flips) of drop meshes.

Quality of a triangle is 2 r_in / r_circ (1 for equilateral, 0 for degenerate);
:func:`mesh_quality` reports it with the smallest angle and the inverted triangles, for the
solver's validity check and the maintenance of :mod:`.maintenance`. Equiangulation flips an interior edge when the
smallest angle of its two triangles grows by the flip (the max-min angle rule, which in
the plane is the Delaunay criterion) and both new triangles keep the orientation of the
old pair; boundary (contact-line) edges are never flipped, and the vertices do not move,
so the ring structure of :mod:`.build` (rings, parametric coordinates, move directions)
stays valid.
"""

from __future__ import annotations

import numpy as np

from .geometry import cross, cross_rows, dot_rows

__all__ = ["triangle_quality", "triangle_min_angle_deg", "equiangulate", "mesh_quality"]


def _lengths_and_normals(X, T):
    a, b, c = X[T[:, 0]], X[T[:, 1]], X[T[:, 2]]
    la = np.linalg.norm(b - c, axis=1)
    lb = np.linalg.norm(c - a, axis=1)
    lc = np.linalg.norm(a - b, axis=1)
    return la, lb, lc, np.cross(b - a, c - a)


def _quality_raw(la, lb, lc, area2):
    # r_in = A / s, r_circ = la lb lc / (4 A)  ->  2 r_in / r_circ = 8 A^2 / (s la lb lc)
    s = 0.5 * (la + lb + lc)
    return 2.0 * area2 ** 2 / (s * la * lb * lc)


def _quality(la, lb, lc, area2):
    # a triangle with a zero-length edge counts as degenerate (0), not NaN
    with np.errstate(divide="ignore", invalid="ignore"):
        q = _quality_raw(la, lb, lc, area2)
    return np.where(np.isfinite(q), q, 0.0)


def triangle_quality(X: np.ndarray, T: np.ndarray) -> np.ndarray:
    """2 r_in / r_circ [-] of every triangle (1 equilateral, 0 degenerate).

    Examples
    --------
    >>> X = np.array([[0, 0, 0], [1, 0, 0], [0.5, 3 ** 0.5 / 2, 0]], float)
    >>> round(float(triangle_quality(X, np.array([[0, 1, 2]]))[0]), 12)
    1.0
    """
    la, lb, lc, n = _lengths_and_normals(X, T)
    return _quality(la, lb, lc, np.linalg.norm(n, axis=1))


def mesh_quality(X: np.ndarray, T: np.ndarray, D: np.ndarray | None = None) -> dict:
    """Triangle validity and shape of a mesh.

    Parameters
    ----------
    X : ndarray (N, 3)
        Vertex positions [length].
    T : ndarray (M, 3)
        Triangles.
    D : ndarray (N, 3), optional
        Move directions (:mod:`.build`); a triangle is inverted when its normal points
        against the summed direction of its corners. Without D nothing counts as inverted.

    Returns
    -------
    dict
        ``inverted`` (count), ``min_quality`` and ``mean_quality`` (2 r_in / r_circ [-]),
        ``min_angle_deg`` (smallest interior angle [deg], law of cosines opposite the
        shortest edge), ``degenerate`` (count of quality below 1e-3), ``triangles``,
        ``vertices``.

    Examples
    --------
    >>> X = np.array([[0, 0, 0], [1, 0, 0], [0.5, 3 ** 0.5 / 2, 0]], float)
    >>> q = mesh_quality(X, np.array([[0, 1, 2]]), np.tile([0.0, 0.0, 1.0], (3, 1)))
    >>> q["inverted"], round(q["min_quality"], 12), round(q["min_angle_deg"], 9)
    (0, 1.0, 60.0)
    """
    T0, T1, T2 = T[:, 0], T[:, 1], T[:, 2]
    a, b, c = X[T0], X[T1], X[T2]
    e0, e1, e2 = b - c, c - a, a - b                  # edges opposite a, b, c
    la = np.sqrt(np.einsum("mi,mi->m", e0, e0))
    lb = np.sqrt(np.einsum("mi,mi->m", e1, e1))
    lc = np.sqrt(np.einsum("mi,mi->m", e2, e2))
    n = cross(e1, e2)                                # (c - a) x (a - b) = (b - a) x (c - a)
    inverted = 0
    if D is not None:
        inverted = int(np.sum(np.einsum("mk,mk->m", n, D[T0] + D[T1] + D[T2]) <= 0))
    with np.errstate(divide="ignore", invalid="ignore"):
        q = _quality_raw(la, lb, lc, np.sqrt(np.einsum("mk,mk->m", n, n)))
        # smallest angle: opposite the shortest edge l0, by the law of cosines with
        # l1^2 + l2^2 = sum of squares - l0^2 and l1 l2 = la lb lc / l0 (no sort)
        l0 = np.minimum(np.minimum(la, lb), lc)
        cmin = (la * la + lb * lb + lc * lc - 2.0 * l0 * l0) * l0 / (2.0 * la * lb * lc)
    q = np.where(np.isfinite(q), q, 0.0)
    cmin = np.where(np.isfinite(cmin), cmin, 1.0)
    amin = float(np.degrees(np.arccos(np.clip(cmin, -1.0, 1.0))).min())
    return {"inverted": inverted, "min_quality": float(q.min()), "mean_quality": float(q.mean()),
            "min_angle_deg": amin, "degenerate": int(np.sum(q < 1e-3)), "triangles": len(T),
            "vertices": len(X)}


def _angles(X, T):
    """(M, 3) interior angles [rad] at the three corners: atan2(|u x v|, u . v) with u, v
    the edges from the corner to the next two (all corners at once)."""
    P = X[T]
    u = P[:, [1, 2, 0]] - P
    v = P[:, [2, 0, 1]] - P
    cr = cross(u, v)
    return np.arctan2(np.sqrt(np.add.reduce(cr * cr, axis=-1)), np.einsum("mkj,mkj->mk", u, v))


def triangle_min_angle_deg(X: np.ndarray, T: np.ndarray) -> np.ndarray:
    """Smallest interior angle [deg] of every triangle."""
    return np.degrees(_angles(X, T).min(1))


def _has_key(skey, x):
    """Which of ``x`` occur in the sorted array ``skey``."""
    if len(x) == 0:
        return np.zeros(0, bool)
    p = np.minimum(np.searchsorted(skey, x), len(skey) - 1)
    return skey[p] == x


# equiangulation works on coordinate rows (3, N), so that its per-edge gathers and products
# run on contiguous arrays (geometry.cross_rows, dot_rows)

def _min_angle_rows(e0, e1, e2):
    """(M,) smallest interior angle [rad] of the triangles with edges e_k (rows (3, M), e_k
    opposite corner k): the angle at k is atan2(2A, -e_{k+1} . e_{k+2}) (2A = |e_1 x e_2|,
    the same at every corner), smallest where the dot product is largest: one atan2 per
    triangle."""
    dots = np.maximum(np.maximum(-dot_rows(e1, e2), -dot_rows(e2, e0)), -dot_rows(e0, e1))
    cr = cross_rows(e1, e2)
    return np.arctan2(np.sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]), dots)


def _min_angle_of(Xr, T):
    P0, P1, P2 = Xr[:, T[:, 0]], Xr[:, T[:, 1]], Xr[:, T[:, 2]]
    return _min_angle_rows(P1 - P2, P2 - P0, P0 - P1)


def _greedy_disjoint(cand, t1, t2, M):
    """The candidates (indices into t1, t2, in priority order) that a greedy pass in that
    order takes when each takes its two triangles t1[k], t2[k] and skips a candidate whose
    triangle is taken; returns (taken in priority order, (M,) mask of taken triangles).

    By rounds (the greedy's result exactly): a candidate ranked first among the undecided
    ones at both of its triangles is taken, the undecided ones sharing a triangle with it
    are skipped."""
    a, b = t1[cand], t2[cand]
    pri = np.arange(len(cand))
    open_ = np.ones(len(cand), bool)
    taken = np.zeros(len(cand), bool)
    used = np.zeros(M, bool)
    u = pri
    while len(u):
        first = np.full(M, len(cand))
        np.minimum.at(first, a[u], u)
        np.minimum.at(first, b[u], u)
        win = u[(first[a[u]] == u) & (first[b[u]] == u)]
        taken[win] = True
        open_[win] = False
        used[a[win]] = True
        used[b[win]] = True
        open_[u[used[a[u]] | used[b[u]]]] = False
        u = u[open_[u]]
    return cand[taken], used


def equiangulate(X: np.ndarray, T: np.ndarray, max_sweeps: int = 100,
                 gain_deg: float = 1e-6) -> tuple[np.ndarray, int]:
    """Lawson edge flips on a triangulated surface (max-min angle rule).

    Parameters
    ----------
    X : ndarray (N, 3)
        Vertex positions [length].
    T : ndarray (M, 3)
        Consistently oriented triangles.
    max_sweeps : int
        Sweeps over the flippable edges; each sweep flips a set of edges whose triangles
        are disjoint.
    gain_deg : float
        Smallest increase of the pair's minimum angle that counts [deg].

    Returns
    -------
    (T_new, flips)
        The new triangles (same orientation, same vertices) and the number of flips.

    Examples
    --------
    >>> X = np.array([[0, 0, 0], [4, 0, 0], [2, 0.5, 0], [2, -0.5, 0]], float)
    >>> T = np.array([[0, 1, 2], [1, 0, 3]])     # a long diagonal: two slivers
    >>> Tn, k = equiangulate(X, T)
    >>> k, sorted(map(sorted, Tn.tolist()))
    (1, [[0, 2, 3], [1, 2, 3]])
    """
    T = np.array(T, dtype=np.int64, copy=True)
    Xr = np.ascontiguousarray(np.asarray(X, float).T)
    M = len(T)
    gain = np.radians(gain_deg)
    flips = 0
    tri = np.repeat(np.arange(M), 3)
    # only edges of triangles changed by the last sweep (or of pairs refused because their
    # new edge existed) can have become flippable: the others were judged on the same two
    # triangles already, so each sweep after the first looks at a few edges only
    dirty = np.ones(M, bool)
    for _ in range(max_sweeps):
        # directed half-edges (i -> j) with their triangle and the opposite corner; the two
        # half-edges of an interior edge are neighbours in the order of the undirected key
        i = T.ravel()
        j = T[:, [1, 2, 0]].ravel()
        o = T[:, [2, 0, 1]].ravel()
        N = int(T.max()) + 1
        ukey = np.minimum(i, j) * N + np.maximum(i, j)
        order = np.argsort(ukey, kind="stable")
        skey = ukey[order]
        pair = np.nonzero(skey[1:] == skey[:-1])[0]
        twin = np.full(len(i), -1, np.int64)
        twin[order[pair]] = order[pair + 1]
        twin[order[pair + 1]] = order[pair]
        has = twin >= 0
        has[has] = (i[twin[has]] == j[has]) & (j[twin[has]] == i[has])
        e = np.nonzero(has & (i < j))[0]          # each interior edge once
        e = e[dirty[tri[e]] | dirty[tri[twin[e]]]]
        if len(e) == 0:
            break
        f = twin[e]
        a, b, c, d = i[e], j[e], o[e], o[f]
        t1, t2 = tri[e], tri[f]
        # the pair's triangles are rows of T up to rotation, and an angle does not depend on
        # where the corner list starts
        if len(e) > M // 2:
            amin = _min_angle_of(Xr, T)
            old = np.minimum(amin[t1], amin[t2])
        else:
            old = np.minimum(_min_angle_of(Xr, T[t1]), _min_angle_of(Xr, T[t2]))
        # the new pair (a, d, c), (d, b, c); orientation kept: their normals agree with the
        # old pair's summed normal
        Pa, Pb, Pc, Pd = Xr[:, a], Xr[:, b], Xr[:, c], Xr[:, d]
        ca, cd = Pc - Pa, Pc - Pd
        new = np.minimum(_min_angle_rows(Pd - Pc, ca, Pa - Pd),
                         _min_angle_rows(Pb - Pc, cd, Pd - Pb))
        ref = cross_rows(Pb - Pa, ca) + cross_rows(Pa - Pb, Pd - Pb)
        ok = ((dot_rows(cross_rows(Pd - Pa, ca), ref) > 0)
              & (dot_rows(cross_rows(Pb - Pd, cd), ref) > 0)
              & (new > old + gain) & (c != d))
        # the edge c-d must not exist already (a flip would duplicate it): looked up in the
        # sorted edge keys, for the candidates only
        cand = np.nonzero(ok)[0]
        cc, dd = c[cand], d[cand]
        dup = _has_key(skey, np.minimum(cc, dd) * N + np.maximum(cc, dd))
        refused = cand[dup]
        cand = cand[~dup]
        if len(cand) == 0:
            break
        # disjoint triangle sets, greediest gain first
        cand = cand[np.argsort(-(new - old)[cand])]
        take, used = _greedy_disjoint(cand, t1, t2, M)
        T[t1[take]] = np.stack([a[take], d[take], c[take]], 1)
        T[t2[take]] = np.stack([d[take], b[take], c[take]], 1)
        flips += len(take)
        dirty = used
        dirty[t1[refused]] = dirty[t2[refused]] = True
    return T, flips
