"""Ring meshes graded towards the contact line (explicit grooves on wide drops).

Why. A drop G grooves wide needs a contact line of ~8 G vertices on its coarsest level
(two per groove crossing, :func:`.substrates.grooves.explicit_rings`); the uniform ring mesh ties
that count to the ring count (6 n line vertices, ~3 n^2 vertices in all), so 200 grooves
would take 270 rings on the coarsest level and ~850000 vertices on the finest. The
groove-scale wiggle of the line only disturbs the liquid-vapour surface within a few
pitches of the line; the rest of the cap is smooth and needs no more rings than a flat
drop.

What. Rings k = 0..n sit at arc-length fractions sigma(k/n) of the profile, with spacing
density sigma'(u) proportional to w(u) = 1 + (eps - 1) q((u - 1/2) / (1/2)) (q the C2
smoothstep of :mod:`.wall`, 0 below u = 1/2): uniform over the inner half of the rings,
falling smoothly to eps times the interior spacing at the line. Each ring carries
max(6, round(2 pi r_k / ds_k)) vertices, ds_k the local ring spacing, so the triangles stay
near-equilateral from the coarse interior to the fine band (near the apex about 2 pi k, not
the hexagonal 6 k: 6, 12, 18, 24, 29 on 10 rings, 6, 13, 19, 25, 31 on 20 at 60 deg with
factor 2). eps is chosen (bisection) so that the line carries ``factor`` times the 6 n
vertices of the uniform mesh. The family is self-similar in u under n -> 2n (the same
sigma), which Richardson extrapolation needs, up to the rounding of the ring counts, which
roughly double with n.

The uniform mesh (:func:`.build.build_from_profile`) is what every round flat-substrate
solve still uses; this builder is only called by the explicit groove model when the line
resolution it needs exceeds the uniform mesh's.
"""

from __future__ import annotations

import math

import numpy as np

from .build import RingMesh, stitch

__all__ = ["build_graded", "grading_eps"]


def _q(t):
    t = np.clip(t, 0.0, 1.0)
    return t ** 3 * (10.0 + t * (-15.0 + 6.0 * t))


def _sigma(u, eps):
    """Arc-length fraction sigma(u) and its derivative for the grading eps (dense
    quadrature of w, normalised to sigma(1) = 1)."""
    uu = np.linspace(0.0, 1.0, 20001)
    w = 1.0 + (eps - 1.0) * _q((uu - 0.5) / 0.5)
    c = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(uu))])
    tot = c[-1]
    return np.interp(u, uu, c / tot), np.interp(u, uu, w / tot)


def _counts(rk, dsk, n):
    m = np.maximum(6, np.rint(2 * np.pi * rk / dsk)).astype(int)
    m[0] = 1
    return m


def grading_eps(r, z, n, factor):
    """Grading eps in (0, 1] whose line ring carries ``factor`` x 6 n vertices [-]."""
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(r), np.diff(z)))])
    a, S = float(r[-1]), float(s[-1])
    target = 6.0 * n * factor

    def line_count(eps):
        return 2 * np.pi * a * n / (S * _sigma(np.array([1.0]), eps)[1][0])

    lo, hi = 1e-4, 1.0
    for _ in range(60):
        mid = math.sqrt(lo * hi)
        if line_count(mid) > target:
            lo = mid
        else:
            hi = mid
    return hi


def build_graded(r: np.ndarray, z: np.ndarray, n: int, eps: float) -> RingMesh:
    """Ring mesh with ``n`` rings on the profile (r, z) (apex first), graded towards the
    contact line with spacing ratio ``eps`` (line / interior) [-].

    Move directions as :func:`.build.build_from_profile`: the profile normal blended
    (weight (s/L)^2 in arc length) into the horizontal radial direction.

    Examples
    --------
    >>> from mixwet.wetting.mesh.build import cap_profile
    >>> r, z, _ = cap_profile(60.0)
    >>> m = build_graded(r, z, 10, 0.2)
    >>> len(m.line) > 6 * 10, np.allclose(np.hypot(*m.X[m.line, :2].T), r[-1])
    (True, True)
    """
    r = np.asarray(r, float)
    z = np.asarray(z, float)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(r), np.diff(z)))])
    S = s[-1]
    u = np.arange(n + 1) / n
    sig, dsig = _sigma(u, eps)
    sk = S * sig
    rk = np.interp(sk, s, r)
    zk = np.interp(sk, s, z)
    rk[0] = 0.0
    zk[-1] = 0.0
    dr = np.gradient(r, s)
    dz = np.gradient(z, s)
    tr, tz = np.interp(sk, s, dr), np.interp(sk, s, dz)
    nr, nz = -tz, tr
    nrm = np.hypot(nr, nz)
    nr, nz = nr / nrm, nz / nrm
    nr[0], nz[0] = 0.0, 1.0
    t = (sk / S) ** 2
    nr, nz = (1 - t) * nr + t, (1 - t) * nz
    nrm = np.hypot(nr, nz)
    nr, nz = nr / nrm, nz / nrm
    m = _counts(rk, S * dsig / n, n)
    start = np.concatenate([[0], np.cumsum(m)])
    ring = np.repeat(np.arange(n + 1), m)
    j = np.arange(start[-1]) - start[ring]
    phi = 2 * np.pi * j / m[ring]
    c, si = np.cos(phi), np.sin(phi)
    X = np.stack([rk[ring] * c, rk[ring] * si, zk[ring]], 1)
    D = np.stack([nr[ring] * c, nr[ring] * si, nz[ring]], 1)
    T = np.concatenate([stitch(start[k], m[k], start[k + 1], m[k + 1]) for k in range(n)])
    uv = np.stack([u[ring] * c, u[ring] * si], 1)
    return RingMesh(X=X, T=T, D=D, line=np.arange(start[n], start[n + 1]), ring_start=start,
                    uv=uv)
