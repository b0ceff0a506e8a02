"""Effective anisotropic model of a millimetre drop on micrometre grooves (along x).

Why this model. When the pitch is 10^3 times smaller than the drop, resolving every
groove is out of reach, and the drop sees two different things:

* A contact line moving along x (the ends of the footprint) slides over a surface that
  does not change along x. Its energy per projected wetted area is the Wenzel one,
  r (gamma_sl - gamma_sv) with r the roughness of the cross-section, so it relaxes to
  the Wenzel angle, cos(theta_W) = r cos(theta_Y).
* A contact line moving across the grooves (the long sides) must cross ridge after ridge.
  By the Gibbs criterion a line on a groove edge stays put while its apparent angle lies
  between theta_Y - beta and theta_Y + beta, where beta is the steepest wall slope
  (atan(pi depth / pitch) for the sinusoid, 90 deg for rectangular ridges). A deposited,
  spreading drop therefore advances across the grooves only while its perpendicular
  angle exceeds theta_Y + beta, and stops at the first groove edge where it does not.

So the equilibrium is: Wenzel wall energy inside a band |y| <= b, a pinning line at
y = +-b (an energy step to a non-wetting band, a C2 step of width delta = b/50, which holds the
line at any angle below ~177 deg), and b the smallest groove-edge position at which the
perpendicular apparent angle is at most min(theta_Y + beta, 175 deg). b is found by a
bracketed secant search on coarse mesh solves, refined by secant steps at the requested
resolution, then snapped up to the next groove edge
(inflection points y = (j + 1/4) pitch of the sinusoid, ridge edges j pitch + ridge/2).

A band that narrows does not always steepen the drop across: for theta_W below 38.15 deg it
lengthens it into a rivulet whose angle across tends to a finite value (see
:func:`rivulet_limit_deg`, a force balance along the rivulet); if the Gibbs limit lies above
it, no band releases the line, and the drop keeps its as-deposited width (below). The
coarse-mesh probes of such long rivulets were measured to read the angle across up to 35 deg
too high (raw 95 deg on 6 rings against 60 deg extrapolated), which is why this case is
decided by the closed form and not by the search.

If the limit is out of reach for every band wider than a_W/8 (steep ridges, e.g.
rectangular ones with beta = 90 deg), spreading across never stops by itself and the
width is history-dependent; the model then keeps the as-deposited width, taken as the
base radius of the Young cap (gentle deposition), warns (MixwetWarning) and says so in
``extra["pinning"]``.

Limits: depth -> 0 gives r -> 1, beta -> 0: the flat drop. If r cos theta_Y >= 1 the grooves
wick the liquid (complete Wenzel wetting, hemiwicking): no drop exists and the result is the
library's "spreads" one (tier "none", see :func:`wicks`); r cos theta_Y <= -1 (no Wenzel
angle, a Cassie state) is refused. The model describes the advancing (as-deposited) state; the
receding state would use theta_Y - beta.

References: Chen, He, Lee, Patankar, J. Colloid Interface Sci. 281 (2005) 458-464,
doi:10.1016/j.jcis.2004.07.038 (anisotropy of drops on grooved surfaces, Surface Evolver).
Gibbs criterion: Oliver, Huh, Mason, J. Colloid Interface Sci. 59 (1977) 568-581.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ....errors import ConvergenceError, InputError
from ....physics import wall_tension
from ...result import wicking_result
from ..levels import first_rings, solve_problem
from ..newton import newton_gtol
from ..problem import MeshProblem
from ..wall import striped_wall

__all__ = ["BandStart", "COARSE_STAGE", "groove_slope_deg", "pinning_limit_deg", "solve_grooved_effective", "edge_positions",
           "wicks", "wicking_result", "rivulet_limit_deg", "start_stretch_for_band", "band_wall",
           "band_problem", "GROOVED_DEFAULT_TOL", "wenzel_cap_radius"]

_BARRIER = 0.999      # w / gamma outside the band: acos(-0.999) = 177.4 deg holds the line
_LIMIT_CAP = 175.0


def groove_slope_deg(sub) -> float:
    """Steepest wall angle beta [deg] of the groove cross-section.

    Examples
    --------
    >>> from mixwet.wetting.substrate import Grooved
    >>> round(groove_slope_deg(Grooved(pitch=1.6e-6, depth=0.1e-6)), 4)
    11.1087
    """
    if sub.profile == "rectangular":
        return 90.0 if sub.side_angle is None else float(sub.side_angle)
    return math.degrees(math.atan(math.pi * sub.depth / sub.pitch))


def pinning_limit_deg(theta_y: float, sub) -> float:
    """Gibbs advancing limit across the grooves, min(theta_Y + beta, 175) [deg]."""
    return min(theta_y + groove_slope_deg(sub), _LIMIT_CAP)


def edge_positions(sub, b: float) -> float:
    """Smallest pinning position >= b [m] (groove edge of the profile)."""
    p = sub.pitch
    off = p / 4 if sub.profile == "sinusoidal" else sub.ridge_width / 2
    j = math.ceil((b - off) / p - 1e-12)
    return j * p + off


def _cos_theta_y(scene) -> float:
    """cos(theta_Y) [-] of the scene (Young: :func:`mixwet.physics.wall_tension`)."""
    return -float(wall_tension(1.0, float(scene.contact_angle)))


def _wenzel_cos(scene):
    sub = scene.substrate
    c = sub.roughness * _cos_theta_y(scene)
    if c <= -1.0:
        # no Wenzel angle: the liquid would leave the grooves (a Cassie state, not modelled)
        raise InputError("substrate", sub, "r cos theta_Y > -1 for the Wenzel model "
                         f"(roughness r = {sub.roughness:.4g}, theta_Y = "
                         f"{float(scene.contact_angle):g} deg; r cos theta_Y = {c:.4g}: a "
                         "Cassie state, not modelled)")
    return c


def wenzel_cap_radius(scene) -> float:
    """Base radius a_W [m] of the spherical cap of the scene's volume at its Wenzel angle
    (cos theta_W = r cos theta_Y): the band widths' scale."""
    from ..build import cap_radius

    th_w = math.degrees(math.acos(_wenzel_cos(scene)))
    return cap_radius(float(scene.volume), th_w) * math.sin(math.radians(th_w))


def wicks(scene) -> bool:
    """True if the grooves wick the liquid: r cos(theta_Y) >= 1 [-] (complete Wenzel wetting).

    The wetted groove surface then lowers the energy by more than the liquid-vapour area
    costs: along the grooves the liquid advances without bound (hemiwicking; Bico, Tordeux,
    Quere, "Rough wetting", Europhys. Lett. 55 (2001) 214, whose
    criterion for a film on a textured solid reduces to this at vanishing solid fraction of
    dry tops). No drop of finite base exists: the effective model returns the library's
    "spreads" result.

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> from mixwet.wetting.substrate import Grooved
    >>> sub = Grooved(pitch=1.6e-6, depth=0.2e-6, profile="rectangular", ridge_width=0.8e-6)
    >>> wicks(Scene(1e-9, 0.05, 30.0, substrate=sub)), wicks(Scene(1e-9, 0.05, 60.0, substrate=sub))
    (True, False)
    """
    c = scene.substrate.roughness * _cos_theta_y(scene)
    return c >= 1.0


def band_wall(scene, b, L):
    """Dimensionless wall field: Wenzel band |y| <= b [m], barrier outside."""
    cw = _wenzel_cos(scene)
    bb = b / L
    return striped_wall(_BARRIER, -cw, 1e3 * (1.0 + bb), 2 * bb, 0.0, bb / 50.0)


# start stretch = (a_W / b)^(1/2): semi-axes a_W sqrt(a_W / b) along and b across, i.e. the
# Wenzel cap squeezed into the band at its own volume (a chosen start, not a fitted one)
_STRETCH_P = 0.5
# as deposited (the band the Young cap's width, the line along the grooves at the Wenzel
# angle) the solved aspect is about (a_W / b)^2 (exponent 1.9-2.0 at theta_Y 38-48 deg,
# methanol + ethanol on grooved-polycarbonate; Gibbs-pinned bands 1.4-1.7): the stretch
# a_W / b starts at it
_DEPOSITED_STRETCH_P = 1.0


def rivulet_limit_deg(theta_w: float) -> float | None:
    """Angle across [deg] of a long rivulet pinned in a band, ends at the Wenzel angle.

    A straight rivulet of half-width b whose cross-section is a circular arc of angle
    theta (zero gravity) lengthens or shortens until the energy per unit length it adds,
    gamma (l - 2 b cos theta_W) with l = 2 b theta / sin theta the arc, equals the work
    p A of moving its volume, with p = gamma sin theta / b and
    A = b^2 (theta - sin theta cos theta) / sin^2 theta. That reduces to

        theta / sin theta + cos theta = 2 cos theta_W,

    whose left side falls from 2 at theta = 0 to its minimum pi/2 at 90 deg. So for
    cos theta_W > pi/4 (theta_W below 38.15 deg) a narrowing band does not make the
    drop steeper across without bound: it lengthens it into a rivulet whose angle across
    tends to the smaller root (returned here); if the Gibbs limit lies above it the line
    is never released. Otherwise None (the drop stays compact and its angle across grows
    as the band narrows). Gravity flattens the rivulet, so the root bounds the angle from
    above (measured: 59.9 deg at b = 0.4 a_W against the root 66.3 deg for
    theta_W = 33.6 deg, Bond number 0.85).

    Parameters
    ----------
    theta_w : float
        Wenzel angle [deg].

    Examples
    --------
    >>> round(rivulet_limit_deg(33.60834756583041), 2), rivulet_limit_deg(45.0)
    (66.3, None)
    """
    c2 = 2.0 * math.cos(math.radians(theta_w))
    if c2 <= math.pi / 2:
        return None
    lo, hi = 1e-9, math.pi / 2   # f decreasing on (0, pi/2]: bisection to round-off
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid / math.sin(mid) + math.cos(mid) > c2:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-15:
            break
    return math.degrees(0.5 * (lo + hi))


def start_stretch_for_band(b: float, a_w: float, deposited: bool = False) -> float:
    """Start-mesh stretch [-] for a band of half-width b [m] and Wenzel-cap base radius a_w [m]
    (``deposited``: the as-deposited band, whose drop runs further along the grooves)."""
    return max(1.0, a_w / b) ** (_DEPOSITED_STRETCH_P if deposited else _STRETCH_P)


def band_problem(scene, b: float, stretch: float = 1.0, *, gtol: float = 1e-10,
                 maxiter: int = 60) -> MeshProblem:
    """The mesh problem of the band |y| <= b [m]: the Wenzel wall inside, the barrier
    outside (:func:`band_wall`), the start cap at the Wenzel angle stretched by
    ``stretch`` [-] (:func:`start_stretch_for_band`; recorded as ``start_stretch``).

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> from mixwet.wetting.substrate import Grooved
    >>> sc = Scene(volume=1.0, surface_tension=1.0, contact_angle=70.0,
    ...            substrate=Grooved(pitch=0.09, depth=0.0135))
    >>> pb = band_problem(sc, 0.5, 1.2)
    >>> th_w = math.degrees(math.acos(sc.substrate.roughness * math.cos(math.radians(70.0))))
    >>> abs(pb.start_angle - th_w) < 1e-12, pb.record, pb.surface is None   # Wenzel angle
    (True, {'start_stretch': 1.2}, True)
    """
    L = float(scene.volume) ** (1.0 / 3.0)
    th_w = math.degrees(math.acos(_wenzel_cos(scene)))
    return MeshProblem(scene, band_wall(scene, b, L), th_w, stretch=float(stretch),
                       gtol=gtol, maxiter=int(maxiter), mirror=True,
                       record={"start_stretch": stretch})


def _solve_band(scene, tol, b, a_w, *, rings=None, extrapolate=True, gtol=1e-10, maxiter=60,
                retry=True, first=None, bank=None, deposited=False):
    """One mesh solve in the band |y| <= b: from the round Wenzel cap when the band is wide,
    from an elliptic start mesh (``stretch`` of :func:`..build.build_from_profile`) when it
    is narrow; if one start fails, stretches 8 % lower and higher, the round start and the
    other family's stretch (``deposited``'s or not, :func:`start_stretch_for_band`) are tried
    before the ConvergenceError is passed on. ``retry=False``: the first start
    only (the coarse probes, which move a probe that fails instead). ``first``: the middle
    ring count of the first try of a solve to tol (:func:`_solve_band_to_tol`). ``bank``
    (a list of (b, {rings: level}) of the bands solved before): the unseeded levels start
    from the nearest one's (:func:`_near_levels`), and this band's levels are added."""
    a = start_stretch_for_band(b, a_w, deposited)
    # which start a narrow band's solve survives is erratic (measured at b = 0.347 a_W: the
    # stretch 1.697 failed with 92 inverted triangles on 10 rings, 1.6, 1.7 and 1.8 solved):
    # neighbouring stretches first, then the round start, last the other family's stretch
    starts = [a, max(1.0, 0.92 * a), 1.08 * a, 1.0] if a > 1.05 else [1.0]
    other = start_stretch_for_band(b, a_w, not deposited)
    if other > 1.0 + 1e-12 and other not in starts:
        starts.append(other)
    if not retry:
        starts = starts[:1]
    near = None if bank is None else _near_levels(bank, b)
    for i, st in enumerate(starts):
        known = {}
        try:
            pb = band_problem(scene, b, st, gtol=gtol, maxiter=maxiter)
            if rings is not None:
                r = solve_problem(pb, tol, rings=rings, extrapolate=extrapolate,
                                  other_start=retry, known=known, near=near)
            else:
                r = _solve_band_to_tol(pb, tol, extrapolate, first, near, known,
                                       bounded=not deposited)
        except ConvergenceError:
            if i == len(starts) - 1:
                raise
            continue
        if bank is not None:
            bank.append((b, {n: lv for by_kind in known.values() for n, lv in by_kind.items()}))
        return r


# a solved band starts another's levels if their half-widths differ by at most this
# (relative): the edge search's neighbouring edges differ by a pitch in ~600, the coarse
# walk's probes by 30 %, from which the stretched cap is the better start
_NEAR_BAND = 0.05


def _near_levels(bank, b):
    """Ring count n -> the start of a band solve's unseeded n-ring level
    (:func:`..levels.solve_levels`): of the bands in ``bank`` within ``_NEAR_BAND`` of the
    half-width ``b`` [m], the nearest one's n-ring level, else the nearest band's finest
    level; None if no band is that near."""
    close = [(abs(bb - b), lv) for bb, lv in bank if lv and abs(bb - b) <= _NEAR_BAND * b]

    def near(n):
        same = [(d, lv[n]) for d, lv in close if n in lv]
        if same:
            return min(same, key=lambda c: c[0])[1]
        if not close:
            return None
        lv = min(close, key=lambda c: c[0])[1]
        return lv[max(lv)]
    return near


def _solve_band_to_tol(pb, tol, extrapolate, first=None, near=None, known=None,
                       bounded=True):
    """A band solve refined to ``tol`` [-] by the level loop only when one doubling of the
    rings under the h^2 law (the error / 4, the law :func:`..richardson.next_rings` plans
    with) can reach it from the first level set; else the first level set, whose estimate
    above ``tol`` makes the model's answer unconverged. The first level set has the middle
    ring count ``first`` where that is finer than the 20-ring floor's (the edge search
    passes the one its pilot band, at the coarse root's edge, met tol at: the bands near it
    need about the same).

    Narrow bands near the rivulet regime miss tol by far (the 9 uL drop on
    grooved-polycarbonate, gamma 0.022 N/m, theta_Y 52.66 deg, tol 1e-2: estimates 0.21 on
    10-40 rings, 0.075 on 20-80): the level loop would refine them up to MAX_RINGS, minutes
    per level, once per start and edge retry. The grooved main job's band (54.76 deg)
    refines from 0.035 to 0.0055 in one doubling. ``bounded=False`` (the as-deposited band,
    the model's only solve there, wide and converging as h^2: estimates 1.3e-3 to 5.3e-5 on
    n1 = 10 to 40 for the seed's drop at 40 deg) refines to tol wherever the level loop can."""
    n1 = first_rings(tol, None, extrapolate)
    planned = first_rings(tol, None, extrapolate, pb)
    if first is not None and first > n1:
        n1 = planned = int(first)
    known = {} if known is None else known
    r = solve_problem(pb, tol, rings=n1, extrapolate=extrapolate, known=known, near=near)
    if float(r.error_estimate) <= tol or (bounded and float(r.error_estimate) > 4.0 * tol):
        return r
    # the refining solve takes the levels solved already where it starts from the same n1
    if planned != n1:
        known.clear()
    return solve_problem(pb, tol, extrapolate=extrapolate, n1=planned, known=known, near=near)


# a coarse probe's two levels (n, 2n rings) extrapolate linearly only within this many
# degrees of each other: the grooved main job's coarse probes differ by at most 4.3 deg
# (methanol-water, 101 probes), the regime-edge scene's 8-ring levels by 30-110 deg
_COARSE_JUMP_DEG = 10.0


# The coarse root only starts the edge search (which needs no accurate start): the coarse
# and the requested-resolution angles differ by about an edge (measured on the 9 uL seed
# drop on grooved-polycarbonate, theta_Y 60 deg: roots 1.3 edges apart, 0.2 deg), so the
# coarse probes stop once the secant of the last two puts the root within this many edges
_COARSE_EDGES = 2.0


def _inverse_quadratic(lo, f_lo, hi, f_hi, third):
    """Root of the quadratic b(f) through the bracket [lo, hi] (f_lo > 0 >= f_hi) and the
    last replaced end ``third`` (b, f): the inverse quadratic step of Brent's method, or
    None where it leaves the bracket's inner 90 % (the caller's regula falsi steps instead)
    or two values coincide. The angle across is smooth and convex in b, which the secant
    of the regula falsi follows from one side only.

    >>> round(_inverse_quadratic(1.0, 1.0, 3.0, -1.0, (4.0, -1.5)), 6)
    1.6
    """
    if third is None:
        return None
    (x0, y0), (x1, y1), (x2, y2) = (lo, f_lo), (hi, f_hi), third
    if y0 == y1 or y0 == y2 or y1 == y2:
        return None
    b = (x0 * y1 * y2 / ((y0 - y1) * (y0 - y2)) + x1 * y0 * y2 / ((y1 - y0) * (y1 - y2))
         + x2 * y0 * y1 / ((y2 - y0) * (y2 - y1)))
    margin = 0.05 * (hi - lo)
    return b if lo + margin < b < hi - margin else None


# the walk's guess aims this far past the limit [deg], so that it lands beyond the root
_WALK_AIM_DEG = 2.0


def _walk_guess(p1, p2) -> float | None:
    """Band half-width [m] at which the angle across is predicted _WALK_AIM_DEG above the
    limit, by the secant in 1/b through the walk's last two probes (b [m], f [deg], f the
    angle across minus the limit, both below it), or None (fewer than two, or f not rising
    as the band narrows). The angle across is close to linear in 1/b: on the seed's grooved
    drops 57, 83, 105 and 141 deg at b/a_W = 1.05, 0.7, 0.5, 0.35 (theta_Y 64 deg)."""
    if p1 is None:
        return None
    (b1, f1), (b2, f2) = p1, p2
    du = 1.0 / b2 - 1.0 / b1
    if du <= 0 or f2 <= f1:
        return None
    u = 1.0 / b2 + (_WALK_AIM_DEG - f2) * du / (f2 - f1)
    return 1.0 / u if u > 0 else None


def _coarse_close(coarse, pitch) -> bool:
    """True when the last coarse probe (b [m], f [deg]) lies within _COARSE_EDGES pitches of
    the coarse root, by the secant through the last two probes."""
    if len(coarse) < 2:
        return False
    (b1, f1), (b2, f2) = coarse[-2], coarse[-1]
    if b1 == b2 or f1 == f2:
        return False
    return abs(f2 * (b2 - b1) / (f2 - f1)) < _COARSE_EDGES * pitch


COARSE_STAGE = -1   # the level set recorded for the coarse probes in BandStart.stages


@dataclass(frozen=True)
class BandStart:
    """Where a neighbouring drop's pinning edge was: the start of the edge search.

    ``stages`` holds, per stage of the edge decision, ``(level_set, edge, slope)``: the
    fixed middle ring count of the stage's band solves (0 for the first stage, whose solves
    run to tol; COARSE_STAGE = -1 for the coarse probes, whose "answer" is the edge of their
    root), the edge index j of its answer (band half-width j pitch + the edge offset)
    and the angle across per edge there [deg] (negative; the coarse probes' slope, 0 if
    none). Read from a result by :meth:`from_result`. The edge search answers the smallest
    edge whose angle across is at most the limit; a start only changes which edges it solves
    on the way, so a sweep that passes the previous composition's start gets the answers of
    one that does not. Each stage's search (:func:`solve_grooved_effective`) starts at this
    drop's previous-stage edge (the first: its coarse root's) moved as the neighbour's answer
    moved between the same stages.

    Examples
    --------
    >>> BandStart.from_result(None) is None
    True
    >>> BandStart(((-1, 638, -0.12), (0, 647, -0.12), (40, 643, -0.12))).at(40)
    (643, -0.12)
    """

    stages: tuple = ()

    @classmethod
    def from_result(cls, result):
        """The start a solved drop gives its neighbour (None unless its band was searched)."""
        stages = getattr(result, "extra", {}).get("edge_stages") if result is not None else None
        return cls(tuple(tuple(st) for st in stages)) if stages else None

    def at(self, level_set):
        """(edge, slope) of the stage with this level set, or None."""
        for n, j, sl in self.stages:
            if n == level_set:
                return int(j), float(sl)
        return None

    def moved(self, j, frm, to, lo, hi) -> int:
        """Edge ``j`` of this drop's stage ``frm`` moved as the neighbour's answer moved from
        its stage ``frm`` to ``to``, kept within [lo, hi]; ``j`` where either is missing
        (never the neighbour's edge itself: one far from this drop's made a search solve
        edges far from the answer, whose scatter failed its monotonicity check).

        >>> BandStart(((-1, 638, 0.0), (0, 647, -0.12))).moved(635, -1, 0, 600, 700)
        644
        >>> BandStart(((0, 647, -0.12),)).moved(635, -1, 0, 600, 700)
        635
        """
        a, b = self.at(frm), self.at(to)
        return j if a is None or b is None else min(max(j + b[0] - a[0], lo), hi)


def solve_grooved_effective(scene, tol, *, rings=None, extrapolate=True, gtol=None,
                            maxiter=60, start=None):
    """Drop on a grooved substrate through the effective model (see the module text).

    The mesh solves run at ``max(tol, TOL_FLOOR)``; the result is converged only if its
    estimate meets the ``tol`` asked (``extra["tol_floor"]`` says when the floor applied).
    The width across is quantised by the pitch (the line sits on a groove edge);
    ``extra["width_quantum"]`` = pitch / (4 b) says how coarse that is. The error estimate
    adds the band-edge uncertainty (:func:`band_edge_error`) to the mesh solve's own: the
    edge is chosen by comparing a computed angle with the limit, so an error of that angle
    can move the answer by whole edges. The model needs a base radius of at least 10
    pitches (else ConvergenceError).

    The driver of this model: every solve is a band problem (:func:`band_problem`) solved
    by the level loop (:func:`..levels.solve_problem`); ``rings``, ``extrapolate``, ``gtol``
    and ``maxiter`` as :func:`..solver.solve_mesh` (``gtol`` None: :func:`..newton.newton_gtol`
    of the floored tol). ``start`` (:class:`BandStart`, e.g. of
    the previous composition in a sweep) starts each stage of the edge search where the
    neighbour's moved from its previous stage (the first: from its coarse probes' root). Returns the
    DropResult of the chosen band with ``extra`` holding the band half-width, the Wenzel
    angle and beta, and ``edge_stages`` (the :class:`BandStart` of this drop).
    """
    sub = scene.substrate
    if wicks(scene):
        return wicking_result(scene)
    tol_asked = float(tol)
    tol = max(tol_asked, TOL_FLOOR)
    if gtol is None:
        gtol = newton_gtol(tol)
    options = dict(rings=rings, extrapolate=extrapolate, gtol=gtol, maxiter=maxiter)
    cw = _wenzel_cos(scene)
    th_w = math.degrees(math.acos(cw))
    lim = pinning_limit_deg(float(scene.contact_angle), sub)
    from ..build import cap_radius

    a_w = wenzel_cap_radius(scene)

    # (b, {rings: level}) of the coarse probes and of the pilot band (below): the starts of
    # the bands near them. Solves at the requested resolution do not add to it, so that an
    # edge's solve does not depend on which edges the search solved before it
    bank = []

    def theta_perp(b, t, rings=None, retry=True, first=None, keep=True):
        bk = bank if keep else list(bank)
        # coarse probes: levels n and 2n without extrapolation (the angle 2 raw_2n - raw_n,
        # linear in h), not n/2, n, 2n: the n/2 = 4-ring level of a rivulet is outside
        # the asymptotic range (measured at b = 0.35 a_W: 38.5 deg against 121.8 and 123.1
        # on 8 and 16 rings, and 127.5 deg for a start angle changed by 1e-3 deg; Newton
        # also fails on it first), and the three-level fit passed that noise on
        if not rings:
            r = _solve_band(scene, t, b, a_w, **options, first=first, bank=bk)
            return r.contact_angle_perpendicular, r
        # a narrow rivulet's n-ring level can be outside that range too (the regime-edge
        # scene: 8 rings 23 or 192 deg against 135 on 16, by round-off): levels that differ
        # by more than _COARSE_JUMP_DEG are solved again on 2n and 4n rings, and if those
        # still do, the finest level's raw angle is the probe's
        for n in (rings, 2 * rings):
            r = _solve_band(scene, t, b, a_w, **dict(options, rings=n, extrapolate=False),
                            bank=bk, retry=retry)
            raw = r.extra["raw"]["contact_angle_perpendicular"]
            if abs(raw[-1] - raw[-2]) <= _COARSE_JUMP_DEG:
                return r.contact_angle_perpendicular, r
        return float(raw[-1]), r

    if a_w < 10 * sub.pitch:
        # the model needs many grooves under the drop (width quantised to pitch/2)
        raise ConvergenceError(
            f"effective groove model: the drop ({2 * a_w:.3g} m wide) is not much wider than the "
            f"pitch ({sub.pitch:.3g} m); it needs a base radius >= 10 pitches (use "
            "grooves='explicit')", 0, 0.25 * sub.pitch / a_w,
            {"scene": scene})
    coarse = []     # (b, f) of the coarse regula falsi probes: a slope for the edge search
    # theta_perp falls as the band widens; at b = 1.05 a_W the band does not bind
    hi = 1.05 * a_w
    f_hi = theta_perp(hi, 1e-3, rings=16)[0] - lim
    deposited = False
    if f_hi > 0:   # even the unconstrained Wenzel drop is steeper than the limit
        b_star = hi
    else:
        # walk the band in from a_W (a probe below the limit tightens the bracket from above);
        # a probe the mesh cannot solve (a rivulet too narrow for the ring mesh: invalid
        # triangles) is retried halfway back towards the last solved width, twice; its first
        # try is from the first start only (moving the probe is the cheaper retry)
        f_lo = f_hi
        third = None    # the last bracket end the walk or the regula falsi replaced (b, f)
        th_inf = rivulet_limit_deg(th_w)
        rivulet = th_inf is not None and lim >= th_inf
        bracketed = False
        for frac in () if rivulet else (0.7, 0.5, 0.35, 0.25, 0.12):
            lo = frac * a_w
            # where the last two probes put the root before this step, up to two probes
            # just past it first (a bracket a few degrees wide, not the step's 30 %)
            for _ in range(2):
                guess = _walk_guess(third, (hi, f_hi))
                if guess is None or not 0.5 * hi < guess < hi:
                    break
                guess = min(guess, 0.99 * hi)
                try:
                    f_g = theta_perp(guess, 1e-3, rings=16, retry=False)[0] - lim
                except ConvergenceError:
                    break
                coarse.append((guess, f_g))
                if f_g > 0:
                    lo, f_lo, bracketed = guess, f_g, True
                    break
                third = (hi, f_hi)
                hi, f_hi = guess, f_g
            if bracketed:
                break
            if lo >= hi:      # the guesses went past this step already
                continue
            for attempt in range(3):
                try:
                    f_lo = theta_perp(lo, 1e-3, rings=16, retry=attempt > 0)[0] - lim
                    break
                except ConvergenceError:
                    if attempt == 2:
                        raise
                    lo = 0.5 * (lo + hi)
            if f_lo > 0:
                break
            third = (hi, f_hi)
            hi, f_hi = lo, f_lo
        deposited = f_lo <= 0
        if deposited:
            # pinning so strong that spreading across never stops by itself (steep ridges:
            # the limit is reached only for rivulets narrower than a_W/8): the line stays
            # where the drop first wets, taken as the Young cap's footprint (gentle
            # deposition); only the ends then relax along the grooves
            import warnings

            from ....errors import MixwetWarning

            why = (f"a narrowing band only lengthens the drop into a rivulet whose angle "
                   f"across tends to {th_inf:.4g} deg (rivulet_limit_deg)" if rivulet else
                   "not reached for band half-widths >= a_W/8")
            warnings.warn(f"grooved substrate: Gibbs limit {lim:.4g} deg {why}; using the "
                          "as-deposited width (Young cap base radius) across the grooves",
                          MixwetWarning, stacklevel=3)
            th_y = float(scene.contact_angle)
            b_star = cap_radius(float(scene.volume), th_y) * math.sin(math.radians(th_y))
        b_star = b_star if deposited else None
        t_lo, t_hi = f_lo, f_hi      # the bracket ends' own values (Illinois halves f_lo, f_hi)
        for it in range(0 if deposited else 40):  # noqa: B007  (regula falsi (Illinois) in b)
            b_new = _inverse_quadratic(lo, t_lo, hi, t_hi, third)
            if b_new is None:
                b_new = hi - f_hi * (hi - lo) / (f_hi - f_lo)
            try:
                f_new = theta_perp(b_new, 1e-3, rings=16, retry=False)[0] - lim
                coarse.append((b_new, f_new))
            except ConvergenceError:
                # a probe the coarse mesh cannot solve: bisect the bracket instead, once; if
                # that fails too, its midpoint is the start of the edge search (which does
                # not depend on the start being accurate)
                b_new = 0.5 * (lo + hi)
                try:
                    f_new = theta_perp(b_new, 1e-3, rings=16, retry=False)[0] - lim
                    coarse.append((b_new, f_new))
                except ConvergenceError:
                    b_star = b_new
                    break
            if abs(f_new) < 0.05 or abs(hi - lo) < 1e-6 * hi or _coarse_close(coarse, sub.pitch):
                b_star = b_new
                break
            if f_new > 0:
                third = (lo, t_lo)
                lo, f_lo, t_lo = b_new, f_new, f_new
                f_hi *= 0.5
            else:
                third = (hi, t_hi)
                hi, f_hi, t_hi = b_new, f_new, f_new
                f_lo *= 0.5
        if b_star is None:    # the coarse root is only a start: the bracket's secant point
            b_star = hi - f_hi * (hi - lo) / (f_hi - f_lo)
    # the answer at the requested resolution: the smallest groove edge at which the angle
    # across is at most the limit, found by a search over the edge index (see _edge_search):
    # the coarse root only says where to start, so which coarse probes converged does not
    # change the answer, and the returned band is checked against the pinning condition
    off = sub.pitch / 4 if sub.profile == "sinusoidal" else sub.ridge_width / 2

    edges = {}     # every solved edge j -> (theta_perp, result) at the current resolution
    level_set = None   # None: the band solves to tol; else their fixed middle ring count
    met = None     # middle ring count at which the pilot band met tol (None: it did not)
    pilot_failed = {}

    def at_edge(j):
        b_j = j * sub.pitch + off
        if level_set is None:
            if j in pilot_failed:
                raise pilot_failed[j]
            if j not in edges:
                edges[j] = theta_perp(b_j, tol, first=met, keep=False)
        else:
            r_j = _solve_band(scene, tol, b_j, a_w, **dict(options, rings=level_set),
                              bank=list(bank))
            edges[j] = (r_j.contact_angle_perpendicular, r_j)
        return edges[j]

    def pilot(j):
        # the band at the coarse root's edge first: the edges near it need about the
        # resolution it meets tol at, so they start there, not at the floor (whose level set
        # they would solve and drop); a function of the scene alone, as the coarse probes,
        # so every edge's solve is the same whichever edges are solved and in which order
        nonlocal met
        try:
            edges[j] = theta_perp(j * sub.pitch + off, tol)
        except ConvergenceError as e:
            pilot_failed[j] = e     # the search meets it there and moves off the edge
            return
        if float(edges[j][1].error_estimate) <= tol:
            met = int(edges[j][1].extra["levels"][1])

    if f_hi <= 0 and not deposited:
        j0 = round((edge_positions(sub, b_star) - off) / sub.pitch)
        j_max = math.floor((1.05 * a_w - off) / sub.pitch)
        j_min = math.ceil((0.1 * a_w - off) / sub.pitch)
        # slope per edge of the two coarse probes nearest the coarse root (a first step)
        near = sorted(coarse, key=lambda bf: abs(bf[0] - b_star))[:2]
        slope = None
        if len(near) == 2 and near[0][0] != near[1][0]:
            slope = (near[1][1] - near[0][1]) / (near[1][0] - near[0][0]) * sub.pitch
        falling = slope if slope is not None and slope < 0 else None   # usable as a step slope
        # start: the coarse root's edge, moved as the neighbour's answer moved from its own
        # coarse root (the coarse levels put the root 4-10 edges off, alike for neighbours)
        j_first = j0 if start is None else start.moved(j0, COARSE_STAGE, 0, j_min, j_max)
        if rings is None:
            pilot(j0)
        j, r, search = _edge_search(at_edge, lim, j_first, j_min, j_max, scene, falling,
                                    noise=_angle_error)
        refinement = "edge search: " + search
        band = band_edge_error(edges[j], edges[j - 1], lim, _angles(edges), falling)
        stages = [(COARSE_STAGE, j0, slope if slope is not None else 0.0),
                  (0, j, edges[j][0] - edges[j - 1][0])]
        # the angle across converges more slowly than the outputs (O(h), and pre-asymptotic
        # while the mesh does not resolve the pinning step): where the edge is uncertain by
        # more than tol allows and a doubling of the rings is predicted to bring it within
        # tol (or within the default tol, :func:`_refined_level_set`), the edge is searched
        # again on the doubled level set, from this edge
        while rings is None:
            n_next = _refined_level_set(edges[j], edges[j - 1], lim, band, tol_asked, falling)
            if n_next is None:
                break
            # the first step's slope: the coarse probes' (a difference over many edges; the
            # angles' one-edge differences scatter by up to 3x between neighbours)
            slope_j = falling if falling is not None else edges[j][0] - edges[j - 1][0]
            # start: this edge, moved as the neighbour's answer moved between the same stages
            j_start = j if start is None else start.moved(j, stages[-1][0], n_next, j_min,
                                                          j_max)
            kept = (level_set, edges)
            level_set, edges = n_next, {}
            try:
                j_n, r_n, search = _edge_search(at_edge, lim, j_start, j_min, j_max, scene,
                                                slope_j if slope_j < 0 else None,
                                                noise=_angle_error)
            except ConvergenceError as e:   # keep the coarser answer and its estimate
                level_set, edges = kept
                refinement += f"; on {n_next // 2}-{2 * n_next} rings failed ({e})"
                break
            j, r = j_n, r_n
            refinement += f"; on {n_next // 2}-{2 * n_next} rings: " + search
            band = band_edge_error(edges[j], edges[j - 1], lim, _angles(edges), falling)
            stages.append((n_next, j, edges[j][0] - edges[j - 1][0]))
        b = j * sub.pitch + off
    else:
        stages = []
        refinement = "none (as deposited)" if deposited else "none (band does not bind)"
        b = edge_positions(sub, b_star)
        try:
            r = _solve_band(scene, tol, b, a_w, **options, deposited=deposited)
        except ConvergenceError as e:
            if not deposited:
                raise
            # the line runs along the grooves at the Wenzel angle: near the wicking angle
            # the drop is a rivulet of aspect ~(a_W / b)^2 beyond the ring mesh's reach
            wick = math.degrees(math.acos(1.0 / sub.roughness))
            raise ConvergenceError(
                f"effective groove model: the as-deposited drop (theta_Y "
                f"{float(scene.contact_angle):.4g} deg, {float(scene.contact_angle) - wick:.3g}"
                f" deg above the wicking angle {wick:.4g} deg; Wenzel angle {th_w:.3g} deg) "
                f"runs along the grooves into a rivulet of aspect about {(a_w / b) ** 2:.3g}, "
                f"which no start reached ({e})", e.iterations, e.residual,
                dict(e.state, scene=scene)) from e
        band = {"angle_error_deg": _angle_error(r), "uncertain_edges": 0,
                "per_edge": 0.0, "estimate": 0.0}
    quantum = 0.5 * sub.pitch / (2 * b)
    mesh_err = float(r.error_estimate)
    err = mesh_err + band["estimate"]
    extra = dict(r.extra, grooves="effective", band_half_width_m=b, wenzel_angle_deg=th_w,
                 mesh_error_estimate=mesh_err, band_edge=band,
                 tol_floor=TOL_FLOOR if tol_asked < TOL_FLOOR else None,
                 groove_slope_deg=groove_slope_deg(sub), pinning_limit_deg=lim,
                 roughness=sub.roughness, band_unconstrained=bool(f_hi > 0),
                 pinning="as-deposited (Young cap width)" if deposited else "Gibbs limit",
                 width_quantum=quantum, band_refinement=refinement,
                 edge_stages=tuple(stages),
                 rivulet_limit_deg=rivulet_limit_deg(th_w))
    ok = bool(err <= tol_asked)
    reason = r.reason if ok else (
        f"effective groove model: error estimate {err:.2g} above tol {tol_asked:g} (mesh "
        f"{mesh_err:.2g}; the pinning edge uncertain by {band['uncertain_edges']} grooves, "
        f"the angle across known to {band['angle_error_deg']:.2g} deg"
        + (f"; band solves at the floor tol {TOL_FLOOR:g})" if tol_asked < TOL_FLOOR else ")"))
    return r.replace(extra=extra, error_estimate=err, converged=ok, reason=reason)


def _angle_error(r) -> float:
    """Error estimate of a solve's extrapolated angle across [deg].

    From the raw angles of the levels n/2, n, 2n (O(h)): Roache's three-grid GCI with the
    observed order p = log2(d01 / d12) clipped to [0.5, 1] (the raw angle's order is 1;
    a sequence whose differences grow is outside the asymptotic range and gets p = 0.5),
    1.25 |d12| / (2^p - 1), and at least the distance between the three-level fit and the
    two-level linear extrapolation 2 a_2n - a_n. Two levels: 3 |d| (Fs = 3, p = 1).

    Examples
    --------
    >>> from types import SimpleNamespace as NS
    >>> r = NS(extra={"raw": {"contact_angle_perpendicular": [117.64, 117.75, 118.58]}},
    ...        contact_angle_perpendicular=119.92)
    >>> round(_angle_error(r), 2)
    2.5
    """
    a = np.asarray(r.extra["raw"]["contact_angle_perpendicular"], float)
    if len(a) < 3:
        return float(3.0 * abs(a[-1] - a[-2]))
    d01, d12 = a[1] - a[0], a[2] - a[1]
    if d12 == 0.0:
        p = 1.0
    elif d01 * d12 <= 0:
        p = 0.5
    else:
        p = min(max(math.log2(abs(d01 / d12)), 0.5), 1.0)
    gci = 1.25 * abs(d12) / (2.0 ** p - 1.0)
    return float(max(gci, abs(r.contact_angle_perpendicular - (2 * a[2] - a[1]))))


# solves of the band search run at no finer tolerance than this: a finer tol asked of the
# model still runs at it and the result says converged=False if its estimate misses tol
TOL_FLOOR = 1e-4
_BAND_KEYS = ("base_diameter_parallel", "base_diameter_perpendicular", "height",
              "contact_area", "energy")


def band_edge_error(at_hi, at_lo, lim, solved=None, slope=None) -> dict:
    """Uncertainty of the outputs from the choice of the pinning edge [-].

    The answer is the edge j with theta(j) <= lim < theta(j - 1); each theta carries an
    error dtheta (:func:`_angle_error`). Where both lie further from the limit than their
    errors, the edge is certain. Otherwise the true edge may lie up to
    k = ceil(max(dtheta) / s) edges away, s = theta(j - 1) - theta(j) the angle step per
    edge (or the flatter ``slope`` per edge over many edges: one-edge steps scatter by up to
    3x between neighbours), and the estimate is k times the largest relative change of an
    output between the two edges (base diameters, height, contact area, energy).

    Parameters
    ----------
    at_hi, at_lo : (float, DropResult)
        The angle across [deg] and the solve at edges j and j - 1.
    lim : float
        The pinning limit [deg].
    solved : dict, optional
        Every solved edge j -> angle across [deg] of the search; where they cross the limit
        more than once (a rise within the angles' errors, see :func:`_edge_search`), k is at
        least the distance from edge j to the farthest crossing
        (:func:`_crossing_span`).
    slope : float, optional
        The angle across's slope per edge [deg] over the coarse probes (negative: falling
        as the band widens); where flatter than the one-edge step, it counts the edges.

    Returns
    -------
    dict
        ``angle_error_deg``, ``uncertain_edges`` (k), ``per_edge`` (the relative change per
        edge) and ``estimate`` (k per_edge) [-].
    """
    (th_hi, r_hi), (th_lo, r_lo) = at_hi, at_lo
    e_hi, e_lo = _angle_error(r_hi), _angle_error(r_lo)
    per_edge = max(abs(getattr(r_hi, k) / getattr(r_lo, k) - 1.0) for k in _BAND_KEYS)
    k = _uncertain_edges(th_hi, th_lo, e_hi, e_lo, lim, slope)
    if solved:
        k = max(k, _crossing_span(solved, lim))
    est = k * per_edge if k else 0.0
    return {"angle_error_deg": max(e_hi, e_lo), "uncertain_edges": k, "per_edge": per_edge,
            "estimate": float(est)}


def _uncertain_edges(th_hi, th_lo, e_hi, e_lo, lim, slope=None):
    """Edges by which angles th_hi, th_lo [deg] at edges j, j - 1 with errors e_hi, e_lo
    leave the crossing of ``lim`` uncertain: 0 where both are further from it than their
    errors, else ceil(max error / step), the step the flatter of th_lo - th_hi and a falling
    ``slope`` per edge (inf where the angles do not fall)."""
    if th_hi + e_hi <= lim < th_lo - e_lo:
        return 0
    step = th_lo - th_hi
    if slope is not None and slope < 0:
        step = min(step, -slope)
    return math.ceil(max(e_hi, e_lo) / step) if step > 0 else math.inf


def _crossing_span(solved, lim) -> int:
    """Edges between the first solved edge at or below the limit and the edge after the last
    one above it (0 where the solved angles cross the limit once).

    Examples
    --------
    >>> _crossing_span({543: 110.3, 544: 110.1, 545: 110.3, 546: 109.7}, 110.2)
    2
    >>> _crossing_span({500: 100.1, 501: 99.9, 510: 97.0}, 100.0)
    0
    """
    below = [j for j, th in solved.items() if th <= lim]
    above = [j for j, th in solved.items() if th > lim]
    if not below or not above:
        return 0
    return max(0, max(above) + 1 - min(below))


# finest middle ring count of the edge decision's level sets (their finest level: 2 x this;
# a 160-ring level costs minutes: measured 231 s for one refined stage that then failed)
_EDGE_MAX_RINGS = 40
# the default tol of the grooved deviations pipeline (mixwet.analysis.deviations: seconds per
# drop at it)
GROOVED_DEFAULT_TOL = 1e-2
# where a finer level set cannot reach a tighter tol, the edge is still searched again where
# the default would search it, an estimate above this predicted to come within it
_EDGE_REACH = GROOVED_DEFAULT_TOL


def _refined_level_set(at_hi, at_lo, lim, band, tol, slope=None) -> int | None:
    """Middle ring count of the level set on which to search the pinning edge again, or None.

    The edge estimate ``band`` (:func:`band_edge_error`) plus the mesh estimate of the edge's
    solve misses ``tol`` [-]: the rings are doubled (or raised to _EDGE_MAX_RINGS, the
    finest middle ring count of the edge decision, where doubling would pass it) if, under
    the raw angle's first order (the finest level difference d12 falls by the ring ratio q,
    the angle error of :func:`_angle_error` becomes 1.25 |d12| / q) and the outputs' h^2
    (the mesh estimate / q^2), the finer set is predicted to meet ``tol``, or to bring an
    estimate above _EDGE_REACH, the grooved default tol, within it: so a tighter tol than
    the default never stops on the coarser edge stage the default refines. A prediction
    only decides whether to try: the answer's estimate is the one measured on the finer set.
    """
    (th_hi, r_hi), (th_lo, r_lo) = at_hi, at_lo
    mesh = float(r_hi.error_estimate)
    if mesh + band["estimate"] <= tol:
        return None
    n1 = int(r_hi.extra["levels"][1])
    n_next = min(2 * n1, _EDGE_MAX_RINGS)
    if n_next <= n1 or len(r_hi.extra["levels"]) < 3 or th_lo <= th_hi:
        return None
    q = n_next / n1
    e_next = 0.0
    for r in (r_hi, r_lo):
        a = np.asarray(r.extra["raw"]["contact_angle_perpendicular"], float)
        e_next = max(e_next, 1.25 * abs(a[-1] - a[-2]) / q)
    k = _uncertain_edges(th_hi, th_lo, e_next, e_next, lim, slope)
    pred = mesh / q ** 2 + k * band["per_edge"]
    if pred <= tol or pred <= _EDGE_REACH < mesh + band["estimate"]:
        return n_next
    return None


# the first step of an edge search at most this many edges: a refined stage's answer lay
# 2-7 edges from the coarser stage's in the grooved main job, so a drop without a neighbour's
# start needs one step, not two, where the first step's slope is right
_FIRST_STEP_EDGES = 8

# the angle across must fall as the band widens; a rise between solved edges larger than
# the angle's own measurement scatter (~0.1 deg at tol 1e-4, see the tests) means the solves
# are not points of one branch, and "the smallest edge below the limit" is not defined
_MONOTONE_TOL = 0.1


def _angles(edges) -> dict:
    """Edge j -> angle across [deg] of the solved edges {j: (angle, result)}."""
    return {j: th for j, (th, _) in edges.items()}


def _edge_search(at_edge, lim, j0, j_min, j_max, scene, slope=None, noise=None):
    """Smallest groove-edge index j with theta_perp(edge j) <= lim, by bracketing and
    integer regula falsi on solves at the requested resolution.

    ``at_edge(j)`` -> (theta_perp [deg], DropResult). theta_perp falls as the band widens, so
    the answer is the j with f(j) = theta_perp - lim <= 0 < f(j - 1). The bracket is found by
    steps from j0 to the predicted edge of the other sign (``slope`` [deg per edge], from the
    coarse probes, for the first step; then the slope of the last two solves; each step at
    most the larger of _FIRST_STEP_EDGES and 4 times the previous one), the
    root by regula falsi on the index (safeguarded by bisection), so the probes depend on the
    signs and sizes of f only, never on which probe of an earlier stage happened to fail. A probe that fails is replaced by its neighbour
    (j + 1, then j - 1); the returned band is checked: f(j) <= 0 < f(j - 1), both solved, and
    f non-increasing over all solved edges (to _MONOTONE_TOL, or to the larger of the two
    neighbouring solves' angle errors ``noise(result)`` [deg] where given: a rise within
    them is measurement, and :func:`band_edge_error` counts the edges it leaves uncertain).
    ConvergenceError otherwise (with the solved edges in its state). Returns (j, result at
    j, a one-line account).
    """
    vals = {}

    def f(j):
        if j not in vals:
            th, r = at_edge(j)
            vals[j] = (th - lim, r)
        return vals[j][0]

    def f_safe(j, lo, hi):
        # j strictly inside (lo, hi): if its solve fails, a neighbour inside the bracket
        for k in (j, j + 1, j - 1):
            if lo < k < hi:
                try:
                    return k, f(k)
                except ConvergenceError:
                    continue
        return None, None

    def fail(msg):
        raise ConvergenceError("pinning-width search: " + msg, len(vals),
                               min((abs(v[0]) for v in vals.values()), default=float("inf")),
                               {"scene": scene, "limit_deg": lim,
                                "edges": {k: v[0] + lim for k, v in sorted(vals.items())}})

    try:
        f0 = f(j0)
    except ConvergenceError:
        k, f0 = f_safe(j0, j0 - 2, j0 + 2)
        if k is None:
            fail(f"no solve at the coarse root's edge {j0} or its neighbours")
        j0 = k
    # bracket: lo with f > 0, hi with f <= 0. Steps from the last edge to the predicted
    # edge of the other sign nearest the root (from the slope of the last two solves on this
    # side, or the given slope at first): the angle across is close to linear over a few edges,
    # so the step usually lands on one of the two edges of the answer. At least 1 edge, at
    # most the larger of _FIRST_STEP_EDGES and 4 times the previous step
    def step_from(j_last, f_last, prev_j, prev_f, prev_step):
        sl = (f_last - prev_f) / (j_last - prev_j) if prev_j is not None else slope
        if sl is None or not sl < 0:
            return max(1, 2 * prev_step)
        want = math.ceil(abs(f_last / sl) - 1e-9)
        return int(min(max(1, want), max(_FIRST_STEP_EDGES, 4 * prev_step)))

    step, prev = 0, (None, None)
    if f0 <= 0:
        hi, lo = j0, None
        while lo is None:
            step = step_from(hi, f(hi), *prev, step)
            k = max(j_min, hi - step)
            if k >= hi:
                fail("angle across below the limit down to the narrowest band searched")
            k, fk = f_safe(k, k - 2, hi)
            if k is None:
                fail(f"no solve near edge {hi - step}")
            if fk > 0:
                lo = k
            else:
                prev, hi = (hi, f(hi)), k
    else:
        lo, hi = j0, None
        while hi is None:
            step = step_from(lo, f(lo), *prev, step)
            k = min(j_max, lo + step)
            if k <= lo:
                fail("angle across above the limit up to the widest band searched")
            k, fk = f_safe(k, lo, k + 2)
            if k is None:
                fail(f"no solve near edge {lo + step}")
            if fk <= 0:
                hi = k
            else:
                prev, lo = (lo, f(lo)), k
    # regula falsi on the index, bisection when it stalls
    while hi - lo > 1:
        flo, fhi = f(lo), f(hi)
        k = lo + round(flo / (flo - fhi) * (hi - lo))
        k = min(max(k, lo + 1), hi - 1)
        if k in vals:
            k = (lo + hi) // 2
        k, fk = f_safe(k, lo, hi)
        if k is None:
            fail(f"no solve between edges {lo} and {hi}")
        if fk > 0:
            lo = k
        else:
            hi = k
    flo, fhi = f(lo), f(hi)
    if not fhi <= 0 < flo:
        fail(f"edges {lo}, {hi} do not bracket the limit (angles {flo + lim:.4g}, "
             f"{fhi + lim:.4g} deg)")
    ks = sorted(vals)
    fs = np.array([vals[k][0] for k in ks])
    allowed = np.full(max(len(ks) - 1, 0), _MONOTONE_TOL)
    if noise is not None and len(ks) > 1:
        e = np.array([noise(vals[k][1]) for k in ks])
        allowed = np.maximum(allowed, np.maximum(e[1:], e[:-1]))
    if np.any(np.diff(fs) > allowed):
        fail("the angle across does not fall monotonically as the band widens (solved "
             "edges " + ", ".join(f"{k}: {v + lim:.4g}" for k, v in zip(ks, fs, strict=True))
             + " deg)")
    return hi, vals[hi][1], (f"edge {hi}: {fhi + lim:.5g} deg <= limit {lim:.5g} < "
                             f"{flo + lim:.5g} deg at edge {lo} ({len(vals)} solves)")
