"""Initial meshes built from an axisymmetric profile (spherical cap or Young-Laplace).

The surface is a set of rings k = 0..n at equal arc-length steps from the apex (ring 0 is
the apex vertex, ring n the contact line). Ring k carries 6k vertices (the hexagonal disk
pattern: near-equilateral triangles, and a self-similar family under n -> 2n, which is
what Richardson extrapolation needs) unless the ring is too short for that (contact angles
above about 100 deg), where the count follows the circumference. Consecutive rings are
stitched by a vectorised "zipper" that merges the two rings' angular positions.

Every vertex also gets a fixed move direction: the outward profile normal at the apex,
blended smoothly (weight (s/L)^2 in arc length) into the horizontal radial direction,
which is the direction of the contact-line vertices. A smooth field matters: with the
normal right up to the line, a contact line moving by d stretches the last band of
triangles by d/h and spoils the h^2 convergence. The minimiser moves
vertices only along these directions (the "hessian_normal" idea of Surface Evolver),
which removes the tangential null space of the area Hessian.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..._validate import in_range

__all__ = ["RingMesh", "ProfileTable", "profile_table", "cap_table", "ring_counts",
           "build_from_profile", "cap_profile", "cap_radius", "stitch", "stitch_rings"]


@dataclass(frozen=True)
class RingMesh:
    """A ring-structured drop mesh.

    Attributes
    ----------
    X : ndarray (N, 3)
        Vertex positions [m or scaled units].
    T : ndarray (M, 3)
        Outward-oriented triangles.
    D : ndarray (N, 3)
        Unit move direction of every vertex.
    line : ndarray (m,)
        Contact-line vertex indices, counter-clockwise seen from +z.
    ring_start : ndarray (n + 2,)
        Ring k occupies vertex indices ring_start[k]:ring_start[k+1].
    uv : ndarray (N, 2)
        Parametric disk coordinates (k/n cos phi, k/n sin phi), the same map at every n.
    """

    X: np.ndarray
    T: np.ndarray
    D: np.ndarray
    line: np.ndarray
    ring_start: np.ndarray
    uv: np.ndarray


def ring_counts(r: np.ndarray, ds: float) -> np.ndarray:
    """Vertices per ring: 6k where the ring is long enough, else circumference / ds (>= 6).

    Parameters
    ----------
    r : ndarray (n + 1,)
        Ring radii, r[0] = 0 at the apex [length].
    ds : float
        Arc-length spacing of the rings [length].
    """
    n = len(r) - 1
    k = np.arange(n + 1)
    m = 6 * k
    short = 2 * np.pi * r < 0.6 * ds * m
    m = np.where(short, np.maximum(6, np.rint(2 * np.pi * r / ds)).astype(int), m)
    m[0] = 1
    return m


def stitch(i0: int, m0: int, i1: int, m1: int) -> np.ndarray:
    """Triangles joining ring A (m0 vertices from index i0) to ring B (m1 from i1).

    Ring vertices sit at angles 2 pi j / m; the triangles are counter-clockwise seen from
    +z when ring B lies outside ring A.

    Examples
    --------
    >>> stitch(0, 1, 1, 6).shape
    (6, 3)
    >>> stitch(1, 6, 7, 12).shape
    (18, 3)
    """
    if m0 == 1:
        j = np.arange(m1)
        return np.stack([np.full(m1, i0), i1 + j, i1 + (j + 1) % m1], 1)
    # events: advancing along A (tag 0) or B (tag 1), at the angle of the vertex reached
    ang = np.concatenate([(np.arange(m0) + 1) / m0, (np.arange(m1) + 1) / m1])
    tag = np.concatenate([np.zeros(m0, int), np.ones(m1, int)])
    order = np.lexsort((1 - tag, ang))  # ties: advance ring B first
    tag = tag[order]
    ia = np.concatenate([[0], np.cumsum(tag == 0)[:-1]])   # A-index before the event
    ib = np.concatenate([[0], np.cumsum(tag == 1)[:-1]])
    a0 = i0 + ia % m0
    b0 = i1 + ib % m1
    a1 = i0 + (ia + 1) % m0
    b1 = i1 + (ib + 1) % m1
    third = np.where(tag == 1, b1, a1)
    return np.stack([a0, b0, third], 1)


def stitch_rings(m) -> np.ndarray:
    """Triangles of all rings at once: ``stitch(start[k], m[k], start[k + 1], m[k + 1])``
    for k = 0 .. n - 1, concatenated (the same array, in one lexsort instead of one per
    ring), for ring vertex counts ``m`` (m[0] = 1, the apex; m[k] >= 2 beyond).

    Examples
    --------
    >>> m = [1, 6, 12, 18]
    >>> s = np.concatenate([[0], np.cumsum(m)])
    >>> ref = np.concatenate([stitch(s[k], m[k], s[k + 1], m[k + 1]) for k in range(3)])
    >>> bool(np.array_equal(stitch_rings(m), ref))
    True
    """
    m = np.asarray(m, dtype=np.int64)
    n = len(m) - 1
    start = np.concatenate([[0], np.cumsum(m)])
    if n >= 1 and (m[0] != 1 or np.any(m[1:] < 2)):
        return np.concatenate([stitch(start[k], m[k], start[k + 1], m[k + 1]) for k in range(n)])
    fan = stitch(0, 1, 1, int(m[1])) if n >= 1 else np.zeros((0, 3), np.int64)
    if n < 2:
        return fan
    # ring pairs k = 1 .. n - 1 (A = ring k, B = ring k + 1): the events of every pair,
    # sorted by pair, then angle, then B first (stitch's tie rule)
    mA, mB = m[1:n], m[2:n + 1]
    pairA = np.repeat(np.arange(n - 1), mA)
    pairB = np.repeat(np.arange(n - 1), mB)
    offA = np.concatenate([[0], np.cumsum(mA)[:-1]])
    offB = np.concatenate([[0], np.cumsum(mB)[:-1]])
    angA = (np.arange(len(pairA)) - offA[pairA] + 1) / mA[pairA]
    angB = (np.arange(len(pairB)) - offB[pairB] + 1) / mB[pairB]
    pair = np.concatenate([pairA, pairB])
    ang = np.concatenate([angA, angB])
    tag = np.concatenate([np.zeros(len(pairA), np.int64), np.ones(len(pairB), np.int64)])
    order = np.lexsort((1 - tag, ang, pair))
    tag, pair = tag[order], pair[order]
    # per pair, the A and B indices before each event (exclusive running counts)
    first = np.concatenate([[0], np.cumsum(mA + mB)[:-1]])
    cA = np.cumsum(tag == 0)
    cB = np.cumsum(tag == 1)
    ia = cA - (tag == 0) - (cA - (tag == 0))[first][pair]
    ib = cB - (tag == 1) - (cB - (tag == 1))[first][pair]
    m0, m1 = mA[pair], mB[pair]
    i0, i1 = start[1:n][pair], start[2:n + 1][pair]
    a1 = i0 + (ia + 1) % m0
    b1 = i1 + (ib + 1) % m1
    third = np.where(tag == 1, b1, a1)
    return np.concatenate([fan, np.stack([i0 + ia % m0, i1 + ib % m1, third], 1)])


def cap_profile(theta_deg: float, volume: float = 1.0, npts: int = 4001):
    """Dense (r, z) profile of the spherical cap from the apex to the contact line.

    Returns ``r, z, R`` with R the sphere radius [length], for a cap of ``volume``
    [length^3] and contact angle ``theta_deg`` [deg].
    """
    th = math.radians(theta_deg)
    R = cap_radius(volume, theta_deg)
    al = np.linspace(0.0, th, npts)
    return R * np.sin(al), R * (np.cos(al) - math.cos(th)), R


def cap_radius(volume: float, theta_deg: float) -> float:
    """Sphere radius [length] of a cap of ``volume`` [length^3] and angle ``theta_deg`` [deg].

    Examples
    --------
    >>> R = cap_radius(1.0, 60.0)
    >>> round(R * math.sin(math.radians(60.0)), 10)   # base radius of surface-evolver.md
    0.9974575453
    """
    from ..cap import cap_geometry

    return float(cap_geometry(volume, theta_deg)["radius_of_curvature"])


def _line_angle(tr, tz):
    """Contact angle [rad] of a profile whose unit tangent at the line is (tr, tz)
    (pointing from the apex to the line)."""
    return math.atan2(-tz, tr)


def _equal_arc_angle(phi: np.ndarray, ax: float, ay: float) -> np.ndarray:
    """Eccentric anomaly t(phi) that divides the ellipse (ax cos t, ay sin t) into arcs of
    length proportional to phi (phi in [0, 2 pi)), by inverting the tabulated arc length."""
    t = np.linspace(0.0, 2 * np.pi, 4097)
    ds = np.hypot(ax * np.sin(t), ay * np.cos(t))
    arc = np.concatenate([[0.0], np.cumsum(0.5 * (ds[1:] + ds[:-1]) * np.diff(t))])
    return np.interp(phi * arc[-1] / (2 * np.pi), arc, t)


@dataclass(frozen=True)
class ProfileTable:
    """A dense axisymmetric profile prepared for :func:`build_from_profile`: arc length
    s [length] from the apex, r, z [length] and the tangent components dr/ds, dz/ds [-].
    Prepared once per solve, it serves every resolution."""

    s: np.ndarray
    r: np.ndarray
    z: np.ndarray
    dr: np.ndarray
    dz: np.ndarray


def profile_table(r: np.ndarray, z: np.ndarray) -> ProfileTable:
    """Arc length and unit tangent of the dense profile (r, z) [length], apex first."""
    r = np.asarray(r, float)
    z = np.asarray(z, float)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(r), np.diff(z)))])
    return ProfileTable(s, r, z, np.gradient(r, s), np.gradient(z, s))


def cap_table(theta_deg: float, volume: float = 1.0, npts: int = 4001) -> ProfileTable:
    """:class:`ProfileTable` of the spherical cap of ``volume`` [length^3] and contact angle
    ``theta_deg`` [deg] in closed form: the points of :func:`cap_profile`, arc length R alpha
    and the exact unit tangent (cos alpha, -sin alpha), with alpha the polar angle.

    Examples
    --------
    The chord-summed table of the same points agrees to its own discretisation error
    (arc length ~4e-9; tangents ~1e-8 inside, first order at the two ends):

    >>> t = cap_table(60.0)
    >>> p = profile_table(*cap_profile(60.0)[:2])
    >>> bool(np.allclose(t.s, p.s, rtol=0, atol=1e-8) and np.allclose(t.dz, p.dz, atol=1e-3))
    True
    """
    th = math.radians(theta_deg)
    R = cap_radius(volume, theta_deg)
    al = np.linspace(0.0, th, npts)
    return ProfileTable(R * al, R * np.sin(al), R * (np.cos(al) - math.cos(th)), np.cos(al),
                        -np.sin(al))


@functools.lru_cache(maxsize=64)
def _ring_topology(m: tuple) -> tuple:
    """Ring starts, ring index and in-ring index of every vertex, and the stitched
    triangles, for the ring vertex counts ``m`` (cached: the same counts recur at every
    solve of a given resolution and contact angle). Read only: callers copy T."""
    m = np.asarray(m)
    n = len(m) - 1
    start = np.concatenate([[0], np.cumsum(m)])
    ring = np.repeat(np.arange(n + 1), m)
    j = np.arange(start[-1]) - start[ring]
    T = stitch_rings(m)
    for a in (start, ring, j, T):
        a.flags.writeable = False
    return start, ring, j, T


def build_from_profile(r: np.ndarray, z: np.ndarray, n: int,
                       table: ProfileTable | None = None, *, stretch: float = 1.0,
                       equiangulate: bool = True) -> RingMesh:
    """Ring mesh with ``n`` rings on the axisymmetric profile (r, z), apex first.

    With ``stretch`` > 1 the start mesh is elliptic (the effective groove model, whose
    rivulet-like drops a round start cannot reach): the round mesh is mapped by
    (x, y, z) -> (stretch x, y / stretch, z), which keeps the volume and the height, so a
    cap of base radius a becomes an elliptic drop of semi-axes stretch a (along x, the
    grooves) and a / stretch (across). The move directions are mapped as normals (inverse
    transpose, renormalised): the outward normal of the stretched surface at the apex,
    the outward normal of the ellipse at the contact line. The ring angles are re-spaced
    so that each ring is divided into arcs of equal length (an affine map alone packs the
    contact-line vertices at the ends and leaves the long sides with arcs ``stretch^2``
    times longer), and the stretched zipper's slivers are removed by Lawson edge flips
    (:func:`.quality.equiangulate`; the vertices, rings and contact line are unchanged):
    min quality 0.16 -> 0.72 at stretch 1.5, 0.06 -> 0.69 at 2.0 (16 rings). Round meshes
    (stretch 1) are not flipped: their self-similar ring family is what the Richardson
    extrapolation is calibrated on.

    Parameters
    ----------
    r, z : ndarray
        Dense profile from the apex (r = 0) to the contact line (z = 0) [length].
    n : int
        Number of rings (the contact line is ring n), >= 2.
    table : ProfileTable, optional
        ``profile_table(r, z)``, when the caller builds several resolutions on one profile.
    stretch : float
        Footprint stretch [-], 1 <= stretch <= 100: semi-axis ratio along / across is
        stretch^2. Default 1 (round).
    equiangulate : bool
        Flip the slivers of a stretched mesh (default); False keeps the raw zipper.

    Examples
    --------
    >>> r, z, _ = cap_profile(60.0)
    >>> m = build_from_profile(r, z, 8, stretch=2.0)
    >>> P = m.X[m.line]
    >>> round(float(P[:, 0].max() / P[:, 1].max()), 6)
    4.0
    """
    pt = profile_table(r, z) if table is None else table
    s, r, z = pt.s, pt.r, pt.z
    sk = np.linspace(0.0, s[-1], n + 1)
    rk = np.interp(sk, s, r)
    zk = np.interp(sk, s, z)
    rk[0] = 0.0
    zk[-1] = 0.0
    # unit tangent along the profile, outward normal = tangent rotated by -90 deg
    tr, tz = np.interp(sk, s, pt.dr), np.interp(sk, s, pt.dz)
    nr, nz = -tz, tr
    nrm = np.hypot(nr, nz)
    nr, nz = nr / nrm, nz / nrm
    nr[0], nz[0] = 0.0, 1.0
    # blend the normal into the horizontal radial direction towards the contact line, so
    # that the move field is smooth and a moving contact line drags its neighbours along
    # the blend exponent rises above 90 deg: there the surface near the line is nearly
    # horizontal, so horizontal moves of its neighbours would be nearly tangential
    theta = _line_angle(tr[-1], tz[-1])
    t = (sk / sk[-1]) ** (2.0 + max(0.0, math.degrees(theta) - 90.0) / 5.0)
    nr, nz = (1 - t) * nr + t, (1 - t) * nz
    nrm = np.hypot(nr, nz)
    nr, nz = nr / nrm, nz / nrm
    m = ring_counts(rk, s[-1] / n)
    start, ring, j, T = _ring_topology(tuple(int(v) for v in m))
    phi = 2 * np.pi * j / m[ring]
    c, si = np.cos(phi), np.sin(phi)
    a = 1.0 if stretch == 1.0 else float(in_range("stretch", stretch, 1.0, 100.0))
    if a != 1.0:
        t = _equal_arc_angle(phi, a, 1.0 / a)
        ct, st = np.cos(t), np.sin(t)
        X = np.stack([a * rk[ring] * ct, rk[ring] * st / a, zk[ring]], 1)
        D = np.stack([nr[ring] * ct / a, a * nr[ring] * st, nz[ring]], 1)
        D /= np.linalg.norm(D, axis=1)[:, None]
    else:
        X = np.stack([rk[ring] * c, rk[ring] * si, zk[ring]], 1)
        D = np.stack([nr[ring] * c, nr[ring] * si, nz[ring]], 1)
    T = T.copy()
    if a != 1.0 and equiangulate:
        # the stretched zipper leaves slivers (min quality 0.1 at stretch 1.75): Lawson
        # flips on the start surface (measured: min quality 0.71, min angle 35 deg)
        from .quality import equiangulate

        T = equiangulate(X, T)[0]
    u = ring / n
    uv = np.stack([u * c, u * si], 1)
    return RingMesh(X=X, T=T, D=D, line=np.arange(start[n], start[n + 1]),
                    ring_start=start.copy(), uv=uv)
