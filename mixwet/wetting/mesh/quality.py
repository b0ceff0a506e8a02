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

from .geometry import cross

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
    XT = X[T]
    e = XT[:, [1, 2, 0]] - XT[:, [2, 0, 1]]          # edges opposite a, b, c: b - c, c - a, a - b
    L = np.sqrt(np.einsum("mki,mki->mk", e, e))     # la, lb, lc
    la, lb, lc = L[:, 0], L[:, 1], L[:, 2]
    n = cross(e[:, 1], e[:, 2])                      # (c - a) x (a - b) = (b - a) x (c - a)
    inverted = 0
    if D is not None:
        inverted = int(np.sum(np.einsum("mk,mk->m", n, D[T].sum(1)) <= 0))
    # smallest angle: opposite the shortest edge (law of cosines on the sorted lengths)
    Ls = np.sort(L, 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        q = _quality_raw(la, lb, lc, np.sqrt(np.einsum("mk,mk->m", n, n)))
        cmin = (Ls[:, 1] ** 2 + Ls[:, 2] ** 2 - Ls[:, 0] ** 2) / (2.0 * Ls[:, 1] * Ls[:, 2])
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


def _min_angle(X, T):
    """(M,) smallest interior angle [rad] of every triangle. With e_k the edge opposite
    corner k, the angle at k is atan2(2A, -e_{k+1} . e_{k+2}) (2A = |e_1 x e_2|, the same
    at every corner), smallest where the dot product is largest: one atan2 per triangle."""
    P0, P1, P2 = X[T[:, 0]], X[T[:, 1]], X[T[:, 2]]
    e0, e1, e2 = P1 - P2, P2 - P0, P0 - P1

    def dot(u, v):
        return u[:, 0] * v[:, 0] + u[:, 1] * v[:, 1] + u[:, 2] * v[:, 2]
    dots = np.maximum(np.maximum(-dot(e1, e2), -dot(e2, e0)), -dot(e0, e1))
    cr = cross(e1, e2)
    return np.arctan2(np.sqrt(np.add.reduce(cr * cr, axis=-1)), dots)


def triangle_min_angle_deg(X: np.ndarray, T: np.ndarray) -> np.ndarray:
    """Smallest interior angle [deg] of every triangle."""
    return np.degrees(_angles(X, T).min(1))


def _normals(X, T):
    a, b, c = X[T[:, 0]], X[T[:, 1]], X[T[:, 2]]
    return cross(b - a, c - a)


def _has_key(skey, x):
    """Which of ``x`` occur in the sorted array ``skey``."""
    if len(x) == 0:
        return np.zeros(0, bool)
    p = np.minimum(np.searchsorted(skey, x), len(skey) - 1)
    return skey[p] == x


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
    M = len(T)
    gain = np.radians(gain_deg)
    flips = 0
    # only edges of triangles changed by the last sweep (or of pairs refused because their
    # new edge existed) can have become flippable: the others were judged on the same two
    # triangles already, so each sweep after the first looks at a few edges only
    dirty = np.ones(M, bool)
    for _ in range(max_sweeps):
        # directed half-edges (i -> j) with their triangle and the opposite corner
        i = T.ravel()
        j = np.roll(T, -1, axis=1).ravel()
        o = np.roll(T, -2, axis=1).ravel()
        t = np.repeat(np.arange(M), 3)
        N = int(T.max()) + 1
        key = i * N + j
        rkey = j * N + i
        order = np.argsort(key)
        skey = key[order]
        pos = np.searchsorted(skey, rkey)
        pos = np.minimum(pos, len(key) - 1)
        twin = order[pos]
        has = key[twin] == rkey
        e = np.nonzero(has & (i < j))[0]          # each interior edge once
        e = e[dirty[t[e]] | dirty[t[twin[e]]]]
        if len(e) == 0:
            break
        f = twin[e]
        a, b, c, d = i[e], j[e], o[e], o[f]
        t1, t2 = t[e], t[f]
        # the pair's triangles are rows of T up to rotation, and an angle does not depend on
        # where the corner list starts
        amin = _min_angle(X, T) if len(e) > M // 2 else None
        old = (np.minimum(amin[t1], amin[t2]) if amin is not None else
               np.minimum(_min_angle(X, T[t1]), _min_angle(X, T[t2])))
        n1 = np.stack([a, d, c], 1)
        n2 = np.stack([d, b, c], 1)
        new = np.minimum(_min_angle(X, n1), _min_angle(X, n2))
        # orientation kept: the new normals agree with the old pair's summed normal
        ref = _normals(X, np.stack([a, b, c], 1)) + _normals(X, np.stack([b, a, d], 1))
        ok = ((np.einsum("mk,mk->m", _normals(X, n1), ref) > 0)
              & (np.einsum("mk,mk->m", _normals(X, n2), ref) > 0)
              & (new > old + gain) & (c != d))
        # the edge c-d must not exist already (a flip would duplicate it): looked up in the
        # sorted half-edge keys, for the candidates only
        cand = np.nonzero(ok)[0]
        cd = _has_key(skey, c[cand] * N + d[cand]) | _has_key(skey, d[cand] * N + c[cand])
        refused = cand[cd]
        cand = cand[~cd]
        if len(cand) == 0:
            break
        # disjoint triangle sets, greediest gain first
        cand = cand[np.argsort(-(new - old)[cand])]
        used = np.zeros(M, bool)
        take = []
        for k in cand:   # a loop over candidates of one sweep (few per sweep after the first)
            if not (used[t1[k]] or used[t2[k]]):
                used[t1[k]] = used[t2[k]] = True
                take.append(k)
        take = np.array(take)
        T[t1[take]] = n1[take]
        T[t2[take]] = n2[take]
        flips += len(take)
        dirty = used
        dirty[t1[refused]] = dirty[t2[refused]] = True
    return T, flips
