"""Explicitly resolved rectangular grooves: ridges of width ``ridge_width`` standing
``depth`` above the groove floor, repeating with ``pitch`` across y (grooves along x).

A drop a few grooves wide on such ridges takes one of two states (Quere, "Wetting and
roughness", Annu. Rev. Mater. Res. 38 (2008) 71-99, doi:10.1146/annurev.matsci.38.060407.132434):

* **Wenzel**: the liquid fills the grooves under it. The contact line lies on the
  substrate z = f(y), which here is the rectangular profile with its four corners per
  period rounded by the C2 smoothstep of :mod:`..wall` over a width ``delta`` (a ridge
  flank rises from floor to top over ``delta``; for a ``side_angle`` below 90 deg the
  flank is at least as wide as the trapezoid's, 1.875 depth / tan(side_angle), the
  smoothstep's steepest slope being 1.875 depth / width). The wetted area, the volume
  under the drop and its gravity term are footprint integrals of functions of y, so the
  machinery of the sinusoid (:mod:`.grooves`) applies unchanged: the line vertices sit on
  z = f(y), the three fields are contact-line integrals (Green's theorem). Gibbs pinning
  at the ridge edges is not imposed: it comes out of the minimisation, as the line finds
  the edges where the apparent angle can take any value between theta_Y and
  theta_Y + (flank slope). The solver's default flank width is 0.4 min(ridge, gap): with
  0.2, four of six measured scenes (4 to 8 grooves wide, depth/pitch 0.05 and 0.1) failed,
  Newton stalling as line vertices hop between ridge edges. The default profile is thus a
  rounded trapezoid whose true area lies below the sharp rectangle's (roughness 1.063
  against 1 + 2 depth / pitch = 1.2 at depth/pitch 0.1, ridge = pitch / 2), so its
  Wenzel angle is nearer theta_Y; pass ``delta`` for sharper flanks (more rings, less
  robust).
* **Cassie-Baxter**: the liquid rests on the ridge tops and its interface spans the gaps,
  flat at the ridge-top level (the sag of a meniscus of curvature 1/R over a gap g is
  g^2 / (8 R), negligible for gaps much narrower than the drop). The footprint is then a
  flat striped substrate: wall tension gamma_sl - gamma_sv = -gamma cos(theta_Y) on the
  ridges and +gamma (the spanning liquid-vapour area) over the gaps, i.e. stripes of
  Young angle theta_Y on a 180 deg base, edges smoothed over ``delta`` as the chemical
  stripes of :func:`..wall.striped_wall`. The volume in the gaps below the spanning
  interface is neglected (it is not liquid).

Which state: the one of lower energy, compared through the apparent angles of the two
averaged models, cos(theta_W) = r cos(theta_Y) (r = 1 + 2 depth / pitch) against
cos(theta_CB) = phi (cos(theta_Y) + 1) - 1 (phi = ridge_width / pitch): Wenzel when
r cos(theta_Y) >= phi (cos(theta_Y) + 1) - 1, i.e. cos(theta_Y) >= (phi - 1) / (r - phi),
always for theta_Y <= 90 deg. The other state can be metastable (a deposited
superhydrophobic drop may stay Cassie when Wenzel is lower); that choice is the caller's
(``state=``).

Limits: depth -> 0 (Wenzel) and ridge_width -> pitch (Cassie: no gaps) are the flat
substrate; both are tested against the flat solver.

All lengths in the solver's scaled units (V^(1/3)).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.polynomial import Chebyshev

from ....errors import InputError
from ....physics import wall_tension
from ..wall import WallField, striped_wall

__all__ = ["PiecewiseProfile", "rectangular_profile", "cassie_wall", "groove_state",
           "flank_width"]

# the C2 smoothstep of wall._q, 6 t^5 - 15 t^4 + 10 t^3, in the Chebyshev basis on [0, 1]
_Q = Chebyshev.interpolate(lambda t: t ** 3 * (10.0 + t * (-15.0 + 6.0 * t)), 5, domain=[0, 1])


class PiecewiseProfile:
    """Periodic groove profile z = f(y) made of polynomial pieces, with the footprint
    fields the explicit groove model needs (same interface as
    :class:`.grooves.GrooveSurface`).

    Parameters
    ----------
    pitch : float
        Period [scaled length].
    pieces : list of (y0, y1, Chebyshev)
        Consecutive pieces covering [-pitch/2, pitch/2): on [y0, y1], f(y) = P(t) with
        t = (y - y0) / (y1 - y0) and P a Chebyshev series on the domain [0, 1].
    w0 : float
        Wall tension (gamma_sl - gamma_sv) / gamma_lv [-].
    offset : float
        Shift of the pattern along y [scaled length]: the profile is f(y - offset).

    Notes
    -----
    The true-area density sqrt(1 + f'^2) of a curved piece is replaced by its Chebyshev
    interpolant, of the degree (up to 200) that matches it to 1e-13 relative at 2001
    points; the energy, its gradient and its Hessian then use one function and its exact
    derivatives, so Newton sees a consistent C2 energy.

    Examples
    --------
    >>> g = rectangular_profile(1.0, 0.2, 0.5, -0.5, 0.1)
    >>> [round(float(v), 12) for v in g.f(np.array([0.0, 0.5, 1.0]))]
    [0.1, -0.1, 0.1]
    >>> W = g.area.W(np.array([0.3, 1.3]))          # one period of true area, over -0.5
    >>> bool(abs((W[1] - W[0]) / -0.5 - g.roughness) < 1e-12)
    True
    """

    def __init__(self, pitch: float, pieces, w0: float, offset: float = 0.0):
        self.pitch = float(pitch)
        self.offset = float(offset)
        self.pieces = []
        F0 = F20 = S0 = 0.0
        for y0, y1, P in pieces:
            h = y1 - y0
            dP = P.deriv()
            flat = P.degree() == 0 or np.all(np.abs(dP.coef) < 1e-300)
            if flat:
                Sd = Chebyshev([1.0], domain=[0, 1])
            else:
                def dens(t, dP=dP, h=h):
                    return np.sqrt(1.0 + (dP(t) / h) ** 2)

                tt = np.linspace(0, 1, 2001)
                ref = dens(tt)
                for deg in range(16, 201, 8):
                    Sd = Chebyshev.interpolate(dens, deg, domain=[0, 1])
                    if np.abs(Sd(tt) - ref).max() <= 1e-13 * ref.max():
                        break
            Fi = P.integ(lbnd=0)
            F2i = (P * P).integ(lbnd=0)
            Si = Sd.integ(lbnd=0)
            self.pieces.append(dict(y0=y0, h=h, P=P, dP=dP, d2P=P.deriv(2), Fi=Fi, F2i=F2i,
                                    S=Sd, dS=Sd.deriv(), Si=Si, F0=F0, F20=F20, S0=S0))
            F0 += h * Fi(1.0)
            F20 += h * F2i(1.0)
            S0 += h * Si(1.0)
        self.F_per, self.F2_per, self.S_per = F0, F20, S0
        self.breaks = np.array([p["y0"] for p in self.pieces])
        self.roughness = S0 / self.pitch
        w0 = float(w0)
        self.area = WallField(lambda y: w0 * self._acc(y, "Si", "S0", self.S_per),
                              lambda y: w0 * self._ev(y, "S", 0),
                              lambda y: w0 * self._ev(y, "dS", 1), "rectangular grooves wetted area")
        self.volume = WallField(lambda y: (y * self.f(y) - 2.0 * self.F(y)) / 3.0,
                                lambda y: (y * self.df(y) - self.f(y)) / 3.0,
                                lambda y: y * self.d2f(y) / 3.0, "rectangular grooves volume")
        self.gravity = WallField(lambda y: -0.5 * self._acc(y, "F2i", "F20", self.F2_per),
                                 lambda y: -0.5 * self.f(y) ** 2,
                                 lambda y: -self.f(y) * self.df(y), "rectangular grooves gravity")

    def _split(self, y):
        y = np.asarray(y, float) - self.offset
        j = np.floor(y / self.pitch + 0.5)
        u = y - j * self.pitch
        k = np.clip(np.searchsorted(self.breaks, u, side="right") - 1, 0, len(self.pieces) - 1)
        return j, u, k

    def _ev(self, y, name, order):
        """Piece series ``name`` at y, divided by h^order (d/dy = d/dt / h)."""
        _, u, k = self._split(y)
        out = np.empty(np.shape(u))
        for i, pc in enumerate(self.pieces):
            m = k == i
            if np.any(m):
                out[m] = pc[name]((u[m] - pc["y0"]) / pc["h"]) / pc["h"] ** order
        return out

    def _acc(self, y, name, c0, per):
        """Antiderivative from y = -pitch/2: whole periods plus the running piece."""
        j, u, k = self._split(y)
        out = np.empty(np.shape(u))
        for i, pc in enumerate(self.pieces):
            m = k == i
            if np.any(m):
                out[m] = pc[c0] + pc["h"] * pc[name]((u[m] - pc["y0"]) / pc["h"])
        return out + j * per

    def f(self, y):
        return self._ev(y, "P", 0)

    def df(self, y):
        return self._ev(y, "dP", 1)

    def d2f(self, y):
        return self._ev(y, "d2P", 2)

    def F(self, y):
        """Antiderivative of f from y = -pitch/2 [scaled length^2]."""
        return self._acc(y, "Fi", "F0", self.F_per)


def flank_width(depth: float, delta: float, side_angle: float | None) -> float:
    """Width [length] over which a ridge flank rises: the corner smoothing ``delta``, or
    the trapezoid flank 1.875 depth / tan(side_angle) if wider (1.875: steepest slope of
    the smoothstep)."""
    if side_angle is None or side_angle >= 90.0:
        return float(delta)
    return max(float(delta), 1.875 * depth / math.tan(math.radians(side_angle)))


def rectangular_profile(pitch: float, depth: float, ridge_width: float, w0: float,
                        width: float, offset: float = 0.0) -> PiecewiseProfile:
    """Smoothed rectangular profile: a ridge of ``ridge_width`` centred on y = ``offset``
    with its top at z = depth/2, the groove floor at -depth/2, flanks rising over
    ``width`` (all scaled lengths), wall tension ``w0`` [-]."""
    gap = pitch - ridge_width
    if not 0 < width < min(ridge_width, gap):
        raise InputError("delta", width, f"0 < flank width < min(ridge width, gap) = "
                         f"{min(ridge_width, gap):.6g} (scaled)")
    hw, hd = 0.5 * ridge_width, 0.5 * depth
    up = depth * _Q - hd
    down = hd - depth * _Q
    lo = Chebyshev([-hd], domain=[0, 1])
    top = Chebyshev([hd], domain=[0, 1])
    b = [-0.5 * pitch, -hw - 0.5 * width, -hw + 0.5 * width, hw - 0.5 * width,
         hw + 0.5 * width, 0.5 * pitch]
    pieces = list(zip(b[:-1], b[1:], [lo, up, top, down, lo], strict=True))
    prof = PiecewiseProfile(pitch, pieces, w0, offset)
    prof.scaled = lambda t: rectangular_profile(pitch, t * depth, ridge_width, w0, width, offset)
    return prof


def cassie_wall(pitch: float, ridge_width: float, cos_y: float, delta: float):
    """Cassie footprint field (scaled): ridges of wall tension -cos(theta_Y) centred on
    y = 0, +1 over the gaps (the spanning liquid-vapour interface)."""
    return striped_wall(1.0, -cos_y, pitch, ridge_width, 0.0, delta)


def groove_state(sub, theta_y: float) -> tuple[str, float]:
    """("wenzel" | "cassie", cos of its apparent angle) by the energy comparison of the
    module text.

    Examples
    --------
    >>> from mixwet.wetting.substrate import Grooved
    >>> sub = Grooved(pitch=1.0, depth=0.5, profile="rectangular", ridge_width=0.3)
    >>> groove_state(sub, 60.0)[0], groove_state(sub, 150.0)[0]
    ('wenzel', 'cassie')
    """
    c = -float(wall_tension(1.0, theta_y))   # cos(theta_Y), Young
    phi = sub.ridge_width / sub.pitch
    cw, cc = sub.roughness * c, phi * (c + 1.0) - 1.0
    return ("wenzel", cw) if cw >= cc else ("cassie", cc)
