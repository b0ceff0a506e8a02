"""Reduced meshes of symmetric drops: the half of a mirror-symmetric one, the sextant of a
round one.

A drop whose wall is even in y (the effective groove model's band |y| <= b) and whose start
mesh is mirror symmetric has a symmetric discrete minimum: Newton from a symmetric start
stays symmetric, so the half y >= 0 carries the whole solution at half the unknowns. On the
half, the plane y = 0 adds nothing to the volume, int z dV or the area (the divergence forms
of :mod:`.geometry` vanish on a plane through the origin with n_z = 0), and the contact
line, closed by its segment along the x axis, bounds half the footprint (an integral of
w(y) dx along y = 0 is the same constant at both ends of that segment and cancels), so
V = 1/2 and every energy term is half the whole drop's. The vertices on the plane move
within it (their directions have no y part).

The ring meshes of round starts are not mirror symmetric (the zipper stitches every sextant
alike, a rotation pattern); the stretched, equiangulated starts of narrow bands were, at
every ring count and stretch tried (8-80 rings, 1.2-2.0), some with edge flips across the
plane (their triangles across are halved at a foot tied to its vertex, see
:func:`half_mesh`). :func:`half_mesh` checks and returns None where there is no half.

The rotation pattern is the sextant's (:func:`sector_mesh`): on a homogeneous flat wall a
round mesh whose rings all have 6 k vertices is invariant under turns of 60 deg about the
axis, and so is its discrete minimum. One triangle of every orbit of six carries a sixth of
the area, the volume and int z dV (each triangle's terms are invariant under turns about
the z axis), one contact-line edge of every orbit a sixth of the footprint (its shoelace
term is; the wall's line integral is taken over the chain closed through the axis, whose
two radii add nothing to the shoelace sum), at a sixth of the unknowns.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from .build import RingMesh

__all__ = ["HalfMesh", "half_mesh", "SectorMesh", "sector_mesh"]


@dataclass(frozen=True)
class _Reduced:
    """What every reduced mesh has (:class:`HalfMesh`, :class:`SectorMesh`): its vertices'
    positions and move directions, triangles and contact line, the whole-mesh index of each
    unknown's vertex, and the unknown of every whole-mesh vertex."""

    X: np.ndarray
    D: np.ndarray
    T: np.ndarray
    line: np.ndarray
    vertices: np.ndarray
    of_full: np.ndarray

    @property
    def unknowns(self) -> int:
        """Number of move amplitudes (the reduced mesh's own vertices, without the feet)."""
        return len(self.vertices)


@dataclass(frozen=True)
class HalfMesh(_Reduced):
    """The y >= 0 half of a mirror-symmetric :class:`.build.RingMesh`.

    Attributes
    ----------
    X, D : ndarray (Nh + feet, 3)
        Positions and move directions of the half's vertices (y = 0 exactly on the plane),
        then of the feet on the plane of the triangles across (if any).
    T : ndarray (Mh, 3)
        Its triangles (indices into X): every triangle of the whole mesh with y >= 0 and
        the y >= 0 half of every triangle across the plane.
    line : ndarray
        Its contact-line vertices, from the +x axis to the -x axis.
    vertices : ndarray (Nh,)
        Whole-mesh index of each half vertex.
    of_full : ndarray (N,)
        Half-vertex index of each whole-mesh vertex or of its mirror image.
    side : ndarray (N,)
        +1 where the whole-mesh vertex is in the half (or on the plane), -1 where its
        mirror image is.
    tie : ndarray or None
        With triangles across the plane: the unknown of every half vertex (the feet on
        the plane, after the half's own vertices, move with their vertex;
        :class:`.newton.DropProblem`), else None.
    """

    side: np.ndarray
    tie: np.ndarray | None = None

    weight = 2.0     # the whole mesh's volume and energy terms over the half's
    kind = "half"

    def full_positions(self, Xh: np.ndarray) -> np.ndarray:
        """Whole-mesh positions (N, 3) from half positions (Nh, 3): each vertex or its
        mirror image (x, -y, z)."""
        X = Xh[self.of_full]
        X[:, 1] *= self.side
        return X

    def whole(self, prob, s: np.ndarray) -> np.ndarray:
        """Whole-mesh positions at the half problem ``prob``'s unknowns ``s``."""
        return self.full_positions(prob.positions(s))


def _ring_places(ring_start: np.ndarray):
    """(vertices per ring, ring of every vertex, its place j in its ring)."""
    counts = np.diff(ring_start)
    ring = np.repeat(np.arange(len(counts)), counts)
    return counts, ring, np.arange(ring_start[-1]) - ring_start[ring]


def _mirror_index(ring_start: np.ndarray) -> np.ndarray | None:
    """Index of the mirror image (phi -> -phi) of every ring vertex, or None if a ring has
    an odd count (no vertex at phi = pi)."""
    counts, ring, j = _ring_places(ring_start)
    if np.any(counts[1:] % 2):
        return None
    return ring_start[ring] + np.where(j == 0, 0, counts[ring] - j)


def _rows(T: np.ndarray) -> np.ndarray:
    """Triangles as sorted vertex triples, the rows in lexicographic order."""
    S = np.sort(T, 1)
    return S[np.lexsort((S[:, 2], S[:, 1], S[:, 0]))]


def half_mesh(m: RingMesh, atol: float = 1e-12) -> HalfMesh | None:
    """The y >= 0 half of the ring mesh ``m``, or None if ``m`` is not mirror symmetric
    about y = 0: every ring's vertex j mirrored onto its vertex -j (positions and move
    directions to ``atol`` of the drop's size), the triangles onto triangles.

    A triangle across the plane (an edge flip of the stretched start replaced an edge on
    the plane by one between mirror images Q, Q') has its third corner on the plane; its
    half is the triangle with Q' replaced by the foot of Q on the plane, a vertex that
    moves with Q (``tie``).

    Examples
    --------
    >>> from mixwet.wetting.mesh.build import build_from_profile, cap_profile
    >>> r, z, _ = cap_profile(55.0)
    >>> h = half_mesh(build_from_profile(r, z, 8, stretch=1.34))
    >>> len(h.X), len(h.T), len(h.line)          # 217 vertices, 384 triangles, 48 on the line
    (117, 192, 25)
    >>> half_mesh(build_from_profile(r, z, 8)) is None     # the round zipper is not
    True
    """
    mi = _mirror_index(m.ring_start)
    if mi is None:
        return None
    X, D, T = m.X, m.D, m.T
    scale = atol * max(1.0, float(np.abs(X).max()))
    flip = np.array([1.0, -1.0, 1.0])
    if (np.abs(X[mi] - X * flip).max() > scale or np.abs(D[mi] - D * flip).max() > atol
            or not np.array_equal(_rows(mi[T]), _rows(T))):
        return None
    counts, ring, j = _ring_places(m.ring_start)
    side = np.sign(counts[ring] - 2 * j) * (j > 0)     # +1 upper, 0 on the plane, -1 lower
    st = side[T]
    upper = ~np.any(st < 0, 1)
    lower = ~np.any(st > 0, 1)
    across = ~upper & ~lower
    # a triangle across: one corner on the plane, the other two mirror images
    Ta, sa = T[across], st[across]
    if len(Ta) and not (np.all(np.sum(sa == 0, 1) == 1)
                        and np.all(mi[Ta[sa > 0]] == Ta[sa < 0])):
        return None
    if np.sum(upper) != np.sum(lower) or np.sum(upper & lower):
        return None
    keep = side >= 0
    vertices = np.nonzero(keep)[0]
    index = np.full(len(X), -1)
    index[vertices] = np.arange(len(vertices))
    on_line = np.zeros(len(X), bool)
    on_line[m.line] = True
    Xh, Dh = X[vertices].copy(), D[vertices].copy()
    plane = side[vertices] == 0
    Xh[plane, 1] = 0.0
    Dh[plane, 1] = 0.0
    tie = None
    Th = index[T[upper]]
    if len(Ta):
        q = Ta[sa > 0]                   # the upper corner of each triangle across
        if on_line[q].any():
            return None
        feet, foot_of = np.unique(q, return_inverse=True)
        nh = len(vertices)
        Xf, Df = X[feet].copy(), D[feet].copy()
        Xf[:, 1] = 0.0
        Df[:, 1] = 0.0
        Xh, Dh = np.concatenate([Xh, Xf]), np.concatenate([Dh, Df])
        Tc = index[Ta]
        Tc[sa < 0] = nh + foot_of        # Q' -> the foot of Q, in the corner's place
        Th = np.concatenate([Th, Tc])
        tie = np.concatenate([np.arange(nh), index[feet]])
    line = index[m.line[keep[m.line]]]
    of_full = np.where(keep, index, index[mi])
    return HalfMesh(X=Xh, D=Dh, T=Th, line=line, vertices=vertices, of_full=of_full,
                    side=np.where(keep, 1.0, -1.0), tie=tie)


@dataclass(frozen=True)
class SectorMesh(_Reduced):
    """One sextant of a round :class:`.build.RingMesh` that is invariant under turns of
    60 deg about the z axis (:func:`sector_mesh`).

    Attributes
    ----------
    X, D : ndarray (Ns + feet + 1, 3)
        Positions and move directions: the sextant's vertices (one of each orbit, the apex
        first), then the feet (the vertices of other sextants its triangles and contact
        line reach, each moving with the vertex of its orbit), then the axis point (0, 0, 0)
        that closes the contact line (D = 0: it never moves).
    T : ndarray (Ms, 3)
        One triangle of every orbit (indices into X).
    line : ndarray
        The contact-line chain from the sextant's first line vertex to the image of that
        vertex, then the axis point.
    vertices : ndarray (Ns,)
        Whole-mesh index of each unknown's vertex.
    of_full : ndarray (N,)
        The unknown of every whole-mesh vertex (that of its orbit).
    tie : ndarray (Ns + feet + 1,)
        The unknown of every vertex of X (:class:`.newton.DropProblem`).
    X_full, D_full : ndarray (N, 3)
        The whole mesh's positions and move directions, for :meth:`full_positions`.
    """

    tie: np.ndarray
    X_full: np.ndarray
    D_full: np.ndarray

    weight = 6.0
    kind = "sextant"

    def full_positions(self, s: np.ndarray) -> np.ndarray:
        """Whole-mesh positions (N, 3) at the sextant's unknowns ``s``."""
        return self.X_full + s[self.of_full][:, None] * self.D_full

    def whole(self, prob, s: np.ndarray) -> np.ndarray:
        """Whole-mesh positions at the sextant problem's unknowns ``s``."""
        return self.full_positions(s)


@functools.lru_cache(maxsize=64)
def _sector_topology(counts: tuple, T_bytes: bytes):
    """(vertices, of_full, triangles in X's indices, line in X's indices, feet, rotation
    map) of the sextant of the ring mesh with vertex counts ``counts`` and triangles
    ``T_bytes`` (int64 rows), or None if the triangles are not invariant under the turn."""
    counts = np.asarray(counts)
    start = np.concatenate([[0], np.cumsum(counts)])
    N = int(start[-1])
    T = np.frombuffer(T_bytes, np.int64).reshape(-1, 3)
    ring = np.repeat(np.arange(len(counts)), counts)
    j = np.arange(N) - start[ring]
    k6 = np.maximum(counts[ring] // 6, 1)            # the apex is its own orbit
    rot = start[ring] + (j + counts[ring] // 6) % counts[ring]        # phi -> phi + 60 deg
    own = (ring == 0) | (j < counts[ring] // 6)
    vertices = np.nonzero(own)[0]
    index = np.full(N, -1)
    index[vertices] = np.arange(len(vertices))
    of_full = index[start[ring] + j % k6]
    # the image of every triangle under the turn, by its sorted vertex triple as one int64
    # (N^3 < 2^63 up to 2 million vertices; the 256-ring cap has about 200,000); no sextant
    # if an image is not a triangle of the mesh
    base = np.array([N * N, N, 1], np.int64)
    k0 = (np.sort(T, 1) * base).sum(1)
    kr = (np.sort(rot[T], 1) * base).sum(1)
    order = np.argsort(k0)
    img = order[np.minimum(np.searchsorted(k0[order], kr), len(T) - 1)]
    if not np.array_equal(k0[img], kr):
        return None
    # orbits of six: members t, img[t], ...; keep the member with most corners in the sextant
    members = [np.arange(len(T))]
    for _ in range(5):
        members.append(img[members[-1]])
    members = np.stack(members)                      # (6, M)
    orbit = members.min(0)
    score = own[T[members]].sum(2) * 8 - np.arange(6)[:, None]       # ties: fewest turns
    pick = members[np.argmax(score, 0), np.arange(len(T))]
    Ts = T[np.unique(pick[orbit == np.arange(len(T))])]
    n = len(counts) - 1
    chain = start[n] + np.arange(counts[n] // 6 + 1) % counts[n]
    outside = np.unique(np.concatenate([Ts[~own[Ts]], chain[~own[chain]]]))
    slot = index.copy()
    slot[outside] = len(vertices) + np.arange(len(outside))
    axis_point = len(vertices) + len(outside)
    line = np.concatenate([slot[chain], [axis_point]])
    out = (vertices, of_full, slot[Ts], line, outside, rot)
    for a in out:
        a.flags.writeable = False
    return out


def sector_mesh(m: RingMesh, atol: float = 1e-12) -> SectorMesh | None:
    """The sextant of the round ring mesh ``m``, or None if ``m`` is not invariant under a
    turn of 60 deg about the z axis: every ring of 6 k vertices (above about 90 deg the
    shrinking rings near the line are not), positions and move directions turned onto
    their images to ``atol`` of the drop's size, the triangles onto triangles.

    Examples
    --------
    >>> from mixwet.wetting.mesh.build import build_from_profile, cap_profile
    >>> r, z, _ = cap_profile(60.0)
    >>> q = sector_mesh(build_from_profile(r, z, 8))
    >>> q.unknowns, len(q.T), len(q.line)     # of 217 vertices, 384 triangles, 48 on the line
    (37, 64, 10)
    >>> sector_mesh(build_from_profile(*cap_profile(120.0)[:2], 8)) is None
    True
    """
    counts = np.diff(m.ring_start)
    if counts[0] != 1 or np.any(counts[1:] % 6):
        return None
    topo = _sector_topology(tuple(int(c) for c in counts),
                            np.ascontiguousarray(m.T, dtype=np.int64).tobytes())
    if topo is None:
        return None
    vertices, of_full, Ts, line, outside, rot = topo
    X, D = m.X, m.D
    c, s = 0.5, 0.5 * np.sqrt(3.0)
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    scale = atol * max(1.0, float(np.abs(X).max()))
    if np.abs(X[rot] - X @ R.T).max() > scale or np.abs(D[rot] - D @ R.T).max() > atol:
        return None
    zero = np.zeros((1, 3))
    Xs = np.concatenate([X[vertices], X[outside], zero])
    Ds = np.concatenate([D[vertices], D[outside], zero])
    tie = np.concatenate([np.arange(len(vertices)), of_full[outside], [0]])
    return SectorMesh(X=Xs, D=Ds, T=np.array(Ts), line=np.array(line), vertices=vertices,
                      of_full=of_full, tie=tie, X_full=X, D_full=D)
