"""Half meshes of drops that are mirror symmetric about the plane y = 0.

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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .build import RingMesh

__all__ = ["HalfMesh", "half_mesh"]


@dataclass(frozen=True)
class HalfMesh:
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

    X: np.ndarray
    D: np.ndarray
    T: np.ndarray
    line: np.ndarray
    vertices: np.ndarray
    of_full: np.ndarray
    side: np.ndarray
    tie: np.ndarray | None = None

    def full_positions(self, Xh: np.ndarray) -> np.ndarray:
        """Whole-mesh positions (N, 3) from half positions (Nh, 3): each vertex or its
        mirror image (x, -y, z)."""
        X = Xh[self.of_full]
        X[:, 1] *= self.side
        return X

    @property
    def unknowns(self) -> int:
        """Number of move amplitudes (the half's vertices, without the feet)."""
        return len(self.vertices)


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
