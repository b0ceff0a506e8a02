"""Wetted-area energy as a contact-line integral (Green's theorem).

With x along the stripes and a wall tension w(y) = gamma_sl - gamma_sv that depends on y
only, the energy of the wetted footprint F is

    E_w = int_F w(y) dA = - loop_{dF} W(y) dx,   W' = w,

taken counter-clockwise. On a polygonal contact line each edge contributes
-(x_j - x_i) * int_0^1 W(y_i + t (y_j - y_i)) dt, evaluated here by Gauss-Legendre
quadrature (exact for homogeneous substrates, where W is linear). The same device is
Surface Evolver's constraint ``energy`` line integrand.

Stripe boundaries are smoothed over a width ``delta`` [length] by C2 smoothsteps of
compact support; this keeps the energy twice differentiable so Newton converges, leaves
the wall tension exact farther than delta/2 from an edge, and pins the contact line
within delta/2 of a stripe edge, as a sharp boundary does.
"""

from __future__ import annotations

import numpy as np

__all__ = ["WallField", "uniform_wall", "striped_wall", "wall_terms", "wall_energy"]

_GT, _GW = np.polynomial.legendre.leggauss(6)
_GT = 0.5 * (_GT + 1.0)
_GW = 0.5 * _GW


class WallField:
    """w(y) with its antiderivative W(y) and derivative w'(y) (vectorised callables).

    ``uniform`` is the constant w of a homogeneous wall (None otherwise): there the edge
    integrals are closed forms and :func:`wall_terms` skips the quadrature.
    """

    def __init__(self, W, w, dw, description="", uniform=None):
        self.W, self.w, self.dw = W, w, dw
        self.description = description
        self.uniform = None if uniform is None else float(uniform)


def uniform_wall(w0: float) -> WallField:
    """Homogeneous wall tension w0 [energy/area]."""
    return WallField(lambda y: w0 * y, lambda y: np.full_like(y, w0), lambda y: np.zeros_like(y),
                     f"uniform w={w0:g}", uniform=w0)


def _q(t):
    """C2 smoothstep 6t^5 - 15t^4 + 10t^3 on [0, 1], 0 below, 1 above."""
    t = np.clip(t, 0.0, 1.0)
    return t ** 3 * (10.0 + t * (-15.0 + 6.0 * t))


def _Q(t):
    """Antiderivative of _q with _Q(0) = 0."""
    c = np.clip(t, 0.0, 1.0)
    return c ** 4 * (2.5 + c * (-3.0 + c)) + np.maximum(t - 1.0, 0.0)


def _dq(t):
    inside = (t > 0.0) & (t < 1.0)
    return np.where(inside, 30.0 * t * t * (1.0 - t) ** 2, 0.0)


def striped_wall(w_base: float, w_stripe: float, period: float, width: float, offset: float,
                 delta: float) -> WallField:
    """Stripes of wall tension ``w_stripe`` and ``width`` centred on y = offset + j*period,
    ``w_base`` between them; each edge is a C2 smoothstep of full width ``delta``
    [length] (compact support: exact values farther than delta/2 from an edge).

    Examples
    --------
    >>> f = striped_wall(-0.5, 0.5, 1.0, 0.4, 0.0, 0.05)
    >>> [round(float(v), 12) for v in f.w(np.array([0.0, 0.5, 0.2]))]
    [0.5, -0.5, 0.0]
    """
    if not 0 < delta < min(width, period - width):
        raise ValueError("delta must be below the stripe width and the gap")
    dw_ = w_stripe - w_base
    hw = 0.5 * width

    def split(y):
        j = np.floor((y - offset) / period + 0.5)
        return j, (y - offset) - j * period

    def W(y):
        j, u = split(y)
        F = delta * (_Q((u + hw) / delta + 0.5) - _Q((u - hw) / delta + 0.5)) - hw
        return w_base * y + dw_ * (j * width + F)

    def w(y):
        u = split(y)[1]
        return w_base + dw_ * (_q((u + hw) / delta + 0.5) - _q((u - hw) / delta + 0.5))

    def dw(y):
        u = split(y)[1]
        return dw_ * (_dq((u + hw) / delta + 0.5) - _dq((u - hw) / delta + 0.5)) / delta

    return WallField(W, w, dw, f"stripes w={w_base:g}/{w_stripe:g}")


def _edge_means(P, field):
    """Per edge i -> i + 1 of the closed polygon P: the next vertices Pj, dx = x_j - x_i and
    the edge mean Wq of W (closed form on a homogeneous wall, else Gauss-Legendre at the
    points yq, also returned; None on a homogeneous wall)."""
    Pj = np.concatenate((P[1:], P[:1]))          # np.roll(P, -1, axis=0), without its overhead
    dx = Pj[:, 0] - P[:, 0]
    w0 = field.uniform
    if w0 is not None:
        # W linear: the edge mean of W is W at the midpoint
        return Pj, dx, (0.5 * w0) * (P[:, 1] + Pj[:, 1]), None
    yq = P[:, 1:2] + _GT[None] * (Pj[:, 1:2] - P[:, 1:2])       # (m, q)
    return Pj, dx, field.W(yq) @ _GW, yq


def wall_energy(P: np.ndarray, field: WallField) -> float:
    """Wall energy alone of the closed polygon ``P`` (the first output of
    :func:`wall_terms`, the same sum; for line searches and measurements).

    Examples
    --------
    >>> sq = np.array([[0., 0], [2, 0], [2, 1], [0, 1]])
    >>> float(wall_energy(sq, uniform_wall(3.0)))   # 3 * area
    6.0
    """
    _, dx, Wq, _ = _edge_means(P, field)
    return -(dx * Wq).sum()


def wall_terms(P: np.ndarray, field: WallField, hessian: bool = True):
    """Wall energy of the closed polygon ``P`` ((m, 2) x, y, counter-clockwise).

    Returns the energy, its (m, 2) gradient and the per-edge (m, 4, 4) Hessian blocks
    ordered (x_i, y_i, x_j, y_j) with j = i + 1.

    Examples
    --------
    >>> sq = np.array([[0., 0], [2, 0], [2, 1], [0, 1]])
    >>> float(wall_terms(sq, uniform_wall(3.0))[0])   # 3 * area
    6.0
    """
    Pj, dx, Wq, yq = _edge_means(P, field)
    m = len(P)
    w0 = field.uniform
    if w0 is not None:
        a = b = 0.5 * w0             # W linear: a = b = w0 / 2, w' = 0
    else:
        wq = field.w(yq)
        a = wq @ (_GW * (1 - _GT))
        b = wq @ (_GW * _GT)
    E = -(dx * Wq).sum()
    # per edge e = (i, j = i + 1): dE/d(x_i, y_i, x_j, y_j) = (Wq, -dx a, -Wq, -dx b);
    # vertex i collects the start terms of edge i and the end terms of edge i - 1
    g = np.empty((m, 2))
    g[:, 0] = Wq
    g[1:, 0] -= Wq[:-1]
    g[0, 0] -= Wq[-1]
    g[:, 1] = -dx * a
    bd = dx * b
    g[1:, 1] -= bd[:-1]
    g[0, 1] -= bd[-1]
    if not hessian:
        return E, g, None
    H = np.zeros((m, 4, 4))
    H[:, 0, 1] = H[:, 1, 0] = a
    H[:, 0, 3] = H[:, 3, 0] = b
    H[:, 2, 1] = H[:, 1, 2] = -a
    H[:, 2, 3] = H[:, 3, 2] = -b
    if w0 is not None:
        return E, g, H
    dq = field.dw(yq)
    H[:, 1, 1] = -dx * (dq @ (_GW * (1 - _GT) ** 2))
    H[:, 1, 3] = H[:, 3, 1] = -dx * (dq @ (_GW * _GT * (1 - _GT)))
    H[:, 3, 3] = -dx * (dq @ (_GW * _GT ** 2))
    return E, g, H
