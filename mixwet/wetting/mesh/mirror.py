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
every ring count and stretch tried (8-80 rings, 1.2-2.0). :func:`half_mesh` checks and
returns None otherwise.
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
    X, D : ndarray (Nh, 3)
        Positions and move directions of the half's vertices (y = 0 exactly on the plane).
    T : ndarray (Mh, 3)
        Its triangles (half-vertex indices), every triangle of the whole mesh with y >= 0.
    line : ndarray
        Its contact-line vertices, from the +x axis to the -x axis.
    vertices : ndarray (Nh,)
        Whole-mesh index of each half vertex.
    of_full : ndarray (N,)
        Half-vertex index of each whole-mesh vertex or of its mirror image.
    side : ndarray (N,)
        +1 where the whole-mesh vertex is in the half (or on the plane), -1 where its
        mirror image is.
    """

    X: np.ndarray
    D: np.ndarray
    T: np.ndarray
    line: np.ndarray
    vertices: np.ndarray
    of_full: np.ndarray
    side: np.ndarray

    def full_positions(self, Xh: np.ndarray) -> np.ndarray:
        """Whole-mesh positions (N, 3) from half positions (Nh, 3): each vertex or its
        mirror image (x, -y, z)."""
        X = Xh[self.of_full]
        X[:, 1] *= self.side
        return X


def _mirror_index(ring_start: np.ndarray) -> np.ndarray | None:
    """Index of the mirror image (phi -> -phi) of every ring vertex, or None if a ring has
    an odd count (no vertex at phi = pi)."""
    counts = np.diff(ring_start)
    if np.any(counts[1:] % 2):
        return None
    ring = np.repeat(np.arange(len(counts)), counts)
    j = np.arange(ring_start[-1]) - ring_start[ring]
    m = counts[ring]
    return ring_start[ring] + np.where(j == 0, 0, m - j)


def _rows(T: np.ndarray) -> np.ndarray:
    """Triangles as sorted vertex triples, the rows in lexicographic order."""
    S = np.sort(T, 1)
    return S[np.lexsort((S[:, 2], S[:, 1], S[:, 0]))]


def half_mesh(m: RingMesh, atol: float = 1e-12) -> HalfMesh | None:
    """The y >= 0 half of the ring mesh ``m``, or None if ``m`` is not mirror symmetric
    about y = 0: every ring's vertex j mirrored onto its vertex -j (positions and move
    directions to ``atol`` of the drop's size), the triangles onto triangles.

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
    X, D = m.X, m.D
    scale = atol * max(1.0, float(np.abs(X).max()))
    flip = np.array([1.0, -1.0, 1.0])
    if (np.abs(X[mi] - X * flip).max() > scale or np.abs(D[mi] - D * flip).max() > atol
            or not np.array_equal(_rows(mi[m.T]), _rows(m.T))):
        return None
    counts = np.diff(m.ring_start)
    ring = np.repeat(np.arange(len(counts)), counts)
    j = np.arange(len(X)) - m.ring_start[ring]
    upper = j <= counts[ring] // 2             # phi in [0, pi]
    on_plane = (j == 0) | (2 * j == counts[ring])
    vertices = np.nonzero(upper)[0]
    index = np.full(len(X), -1)
    index[vertices] = np.arange(len(vertices))
    keep = np.all(upper[m.T], 1)
    if 2 * int(keep.sum()) != len(m.T):      # a triangle on the plane: no clean half
        return None
    T = index[m.T[keep]]
    Xh, Dh = X[vertices].copy(), D[vertices].copy()
    Xh[on_plane[vertices], 1] = 0.0
    Dh[on_plane[vertices], 1] = 0.0
    line = index[m.line[upper[m.line]]]
    side = np.where(upper, 1.0, -1.0)
    of_full = np.where(upper, index, index[mi])
    return HalfMesh(X=Xh, D=Dh, T=T, line=line, vertices=vertices, of_full=of_full,
                    side=side)
