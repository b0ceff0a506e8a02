"""Measurements on a solved mesh: sections, footprint extents, apparent angles (the mesh
quality is :func:`.quality.mesh_quality`, re-exported here)."""

from __future__ import annotations

import math

import numpy as np

from .geometry import cross
from .quality import mesh_quality

__all__ = ["edges", "section", "side_view", "mesh_quality"]


def edges(T: np.ndarray) -> np.ndarray:
    """Unique undirected edges (E, 2) of a triangle list."""
    e = np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]])
    e.sort(axis=1)
    return np.unique(e, axis=0)


def section(X: np.ndarray, E: np.ndarray, axis: int, c: float) -> np.ndarray:
    """Points where the plane X[axis] = c cuts the mesh edges, shape (k, 3)."""
    u = X[:, axis] - c
    scale = np.abs(X).max()
    on = np.abs(u) <= 1e-13 * scale
    ui, uj = u[E[:, 0]], u[E[:, 1]]
    cross = (ui * uj < 0) & ~on[E[:, 0]] & ~on[E[:, 1]]
    t = ui[cross] / (ui[cross] - uj[cross])
    P = X[E[cross, 0]] + t[:, None] * (X[E[cross, 1]] - X[E[cross, 0]])
    return np.concatenate([P, X[on]])


def side_view(X: np.ndarray, E: np.ndarray, axis: int, centre: np.ndarray, npts: int = 4):
    """Base diameter and apparent contact angle of the profile seen along ``axis``.

    ``axis`` = 0 cuts with the plane y = centre[1] and measures along x (the
    "parallel" view); ``axis`` = 1 cuts with x = centre[0] and measures along y.
    The angle comes from a quadratic fit of the horizontal coordinate against z through
    the ``npts`` lowest section points on each side, i.e. the tangent at the contact
    point as a side-view goniometer would draw it. Returns (diameter, angle [deg]).
    """
    cut = 1 - axis
    P = section(X, E, cut, centre[cut])
    h = P[:, axis] - centre[axis]
    z = P[:, 2]
    zs = 1e-12 * max(np.abs(X).max(), 1e-300)
    ends, angles = [], []
    for sign in (1.0, -1.0):
        side = sign * h > 0
        hs, zsd = sign * h[side], z[side]
        base = hs[zsd <= zs]
        ends.append(base.max() if base.size else hs[np.argmin(zsd)])
        o = np.argsort(zsd)[:npts]
        A = np.stack([np.ones(len(o)), zsd[o], zsd[o] ** 2], 1)
        coef = np.linalg.lstsq(A, hs[o], rcond=None)[0]
        angles.append(90.0 + math.degrees(math.atan(coef[1])))
    return ends[0] + ends[1], 0.5 * (angles[0] + angles[1])


def _lsq(A, b):
    """Least squares by the normal equations: the systems here are tall and tiny (<= 16
    columns, well conditioned), where LAPACK's SVD-based lstsq costs milliseconds."""
    try:
        return np.linalg.solve(A.T @ A, A.T @ b)
    except np.linalg.LinAlgError:     # rank-deficient (tiny meshes): minimum-norm solution
        return np.linalg.lstsq(A, b, rcond=None)[0]


def _fourier(phi, K):
    """Columns 1, cos phi, sin phi, ..., cos K phi, sin K phi."""
    kp = np.arange(1, K + 1)[None, :] * phi[:, None]
    F = np.empty((len(phi), 2 * K + 1))
    F[:, 0] = 1.0
    F[:, 1::2] = np.cos(kp)
    F[:, 2::2] = np.sin(kp)
    return F


_ROWS: dict = {}


def _axis_rows(K):
    """The Fourier basis rows at the four axis directions phi = 0, pi, pi/2, 3 pi/2
    (cached per K)."""
    rows = _ROWS.get(K)
    if rows is None:
        rows = _ROWS[K] = _fourier(np.array([0.0, np.pi, 0.5 * np.pi, 1.5 * np.pi]), K)
    return rows


def _extent(P, axis, c):
    """Extent along ``axis`` of the closed polygon P where it crosses the line
    P[:, 1 - axis] = c (the two outermost crossings), each crossing read off the cubic
    through the four vertices around it (:func:`_crossing`)."""
    Q = np.roll(P, -1, axis=0)
    u0, u1 = P[:, 1 - axis] - c, Q[:, 1 - axis] - c
    hit = np.flatnonzero((u0 == 0) | (u0 * u1 < 0))
    t = np.where(u0[hit] == 0, 0.0, u0[hit] / np.where(u0[hit] == u1[hit], 1.0, u0[hit] - u1[hit]))
    v = P[hit, axis] + t * (Q[hit, axis] - P[hit, axis])
    return (_crossing(P, axis, c, hit[np.argmax(v)])
            - _crossing(P, axis, c, hit[np.argmin(v)]))


# power-basis coefficients (1, t, t^2, t^3) of the cubic through values at t = -1, 0, 1, 2
_CUBIC = np.linalg.inv(np.vander(np.array([-1.0, 0.0, 1.0, 2.0]), 4, increasing=True))


def _crossing(P, axis, c, j):
    """Coordinate ``axis`` where the polygon's edge P[j] -> P[j+1], which crosses the line
    P[:, 1 - axis] = c, does so on the parametric cubic through the vertices P[j-1..j+2]
    (cyclic, parameter t = -1, 0, 1, 2; the root in t by Newton from the chord's).

    The chord sags inside a convex line by about r (pi / m)^2 / 2 (m vertices): an O(h^2)
    term that comes and goes with whether a vertex lies on the centre line (odd vertex
    counts, as on the circumference-adapted rings above ~100 deg), which breaks the
    levels' Richardson sequence. The cubic leaves O(h^4); on a vertex it returns that
    vertex.

    Examples
    --------
    >>> phi = 2 * np.pi * np.arange(7) / 7      # 7 points of the unit circle: none at pi
    >>> P = np.stack([np.cos(phi), np.sin(phi)], 1)
    >>> round(_crossing(P, 0, 0.0, 3), 4), round(_crossing(P, 0, 0.0, 0), 4)   # chord -0.901
    (-0.9858, 1.0)
    """
    Q = P[np.arange(j - 1, j + 3) % len(P)]
    u0, u1 = Q[1, 1 - axis] - c, Q[2, 1 - axis] - c
    if u0 == 0:
        return float(Q[1, axis])
    cx, cy = _CUBIC @ Q[:, axis], _CUBIC @ Q[:, 1 - axis]
    t = u0 / (u0 - u1)
    for _ in range(8):
        f = cy[0] - c + t * (cy[1] + t * (cy[2] + t * cy[3]))
        df = cy[1] + t * (2.0 * cy[2] + 3.0 * t * cy[3])
        if f == 0.0 or df == 0.0:
            break
        step = f / df
        t = min(1.0, max(0.0, t - step))
        if abs(step) < 1e-15:
            break
    return float(cx[0] + t * (cx[1] + t * (cx[2] + t * cx[3])))


def footprint_and_angles(X, T, line, ring, n, K=5, local=False):
    """Base diameters along x and y and apparent contact angles [deg] seen along x and y.

    The contact-line radius r(phi) about the footprint centre and the contact angle
    theta(phi) are fitted with Fourier modes up to ``K`` (5: below the six-fold pattern of
    the hexagonal ring mesh, whose O(h^2) wobble is a mesh artefact, not drop shape).
    theta comes from the normals of the two triangle bands next to the line, extrapolated
    linearly to the line (distance measured in rings), which removes the O(h) offset of
    a triangle normal from the contact-line tangent plane.

    With ``local=True`` (anisotropic substrates, where pinned stretches of the contact
    line make r(phi) and theta(phi) far from a few Fourier modes) the diameters are the
    polygon's extents through the footprint centre and the angles come from the band
    triangles within +-15 deg of each axis direction.

    Returns (d_parallel, d_perpendicular, theta_parallel, theta_perpendicular, centre).
    """
    P = X[line, :2]
    centre = 0.5 * (P.max(0) + P.min(0))
    d = P - centre
    phi = np.arctan2(d[:, 1], d[:, 0])
    K = min(K, (len(line) - 1) // 2)
    c = _lsq(_fourier(phi, K), np.hypot(d[:, 0], d[:, 1]))
    if local:
        dpar, dper = _extent(P, 0, centre[1]), _extent(P, 1, centre[0])
    else:
        v = _axis_rows(K) @ c          # r at phi = 0, pi, pi/2, 3 pi/2
        dpar, dper = float(v[0] + v[1]), float(v[2] + v[3])
    # triangle bands between rings n-2 .. n
    rt = ring[T]
    band = rt.min(1) >= n - 2
    Tb = T[band]
    a, b, cc = X[Tb[:, 0]], X[Tb[:, 1]], X[Tb[:, 2]]
    nrm = cross(b - a, cc - a)
    th = np.degrees(np.arccos(np.clip(nrm[:, 2] / np.sqrt(np.einsum("mk,mk->m", nrm, nrm)),
                                      -1, 1)))
    cen = (a + b + cc) / 3.0
    ph = np.arctan2(cen[:, 1] - centre[1], cen[:, 0] - centre[0])
    dist = n - rt[band].mean(1)
    if local:
        out = []
        for ang in (0.0, np.pi, 0.5 * np.pi, 1.5 * np.pi):
            dphi = np.angle(np.exp(1j * (ph - ang)))
            w = np.abs(dphi) <= np.radians(15.0)
            A = np.stack([np.ones(w.sum()), dphi[w] ** 2, dist[w]], 1)
            out.append(_lsq(A, th[w])[0])
        return dpar, dper, 0.5 * (out[0] + out[1]), 0.5 * (out[2] + out[3]), centre
    Kt = min(K, (len(line) - 1) // 2)
    F = _fourier(ph, Kt)
    G = _fourier(ph, 2) * dist[:, None]
    coef = _lsq(np.concatenate([F, G], 1), th)[: F.shape[1]]
    v = _axis_rows(Kt) @ coef
    tpar, tper = 0.5 * float(v[0] + v[1]), 0.5 * float(v[2] + v[3])
    return dpar, dper, tpar, tper, centre
