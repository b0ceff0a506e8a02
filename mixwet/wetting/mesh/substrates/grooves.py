"""Explicitly resolved sinusoidal grooves z = f(y) = (depth/2) cos(2 pi y / pitch).

The contact line lies on the substrate: a contact-line vertex moves in (x, y) along its
in-plane direction and sits at z = f(y). The wetted part of the substrate closes the
drop, so besides the liquid-vapour triangles three footprint integrals enter, each a
function of y only and hence a contact-line integral -loop W(y) dx (Green's theorem,
:mod:`..wall`):

* wetted (true) area weighted by the wall tension: w_A = w0 sqrt(1 + f'^2), whose
  antiderivative is an incomplete elliptic integral of the second kind;
* volume under the closed surface (divergence theorem with x/3 over the substrate
  graph, outward normal (0, f', -1)): w_V = (y f' - f) / 3;
* gravity int z dV (flux of (0, 0, z^2/2)): w_G = -f^2 / 2.

All in the solver's scaled units (lengths in V^(1/3)).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ....errors import InputError
from ....physics import wall_tension
from ...result import DropResult
from ..levels import first_rings, solve_problem
from ..problem import MeshProblem
from ..wall import WallField

__all__ = ["GrooveSurface", "explicit_problem", "solve_grooved_explicit", "auto_choice",
           "auto_mode", "effective_applies", "explicit_rings", "explicit_resolution",
           "AUTO_EXPLICIT_PITCHES"]


class GrooveSurface:
    """Sinusoidal groove profile with its footprint fields (scaled units).

    Parameters
    ----------
    pitch, depth : float
        Groove pitch and peak-to-valley depth [scaled length].
    w0 : float
        Wall tension (gamma_sl - gamma_sv) / gamma_lv [-].

    Examples
    --------
    >>> g = GrooveSurface(1.0, 0.2, -0.5)
    >>> round(float(g.f(np.array([0.0]))[0]), 12), round(float(g.f(np.array([0.5]))[0]), 12)
    (0.1, -0.1)
    """

    def __init__(self, pitch: float, depth: float, w0: float):
        self.pitch, self.depth, self.w0 = float(pitch), float(depth), float(w0)
        self.A = 0.5 * depth
        self.k = 2 * math.pi / pitch
        A, k = self.A, self.k
        a2 = (A * k) ** 2

        def WA(y):
            from scipy.special import ellipeinc

            return w0 * ellipeinc(k * y, -a2) / k

        def wA(y):
            return w0 * np.sqrt(1 + a2 * np.sin(k * y) ** 2)

        def dwA(y):
            s, c = np.sin(k * y), np.cos(k * y)
            return w0 * a2 * k * s * c / np.sqrt(1 + a2 * s * s)

        self.area = WallField(WA, wA, dwA, "groove wetted area")
        self.volume = WallField(
            lambda y: (A * y * np.cos(k * y) - 2 * A / k * np.sin(k * y)) / 3.0,
            lambda y: (y * self.df(y) - self.f(y)) / 3.0,
            lambda y: y * self.d2f(y) / 3.0, "groove volume")
        self.gravity = WallField(
            lambda y: -(A * A / 4.0) * (y + np.sin(2 * k * y) / (2 * k)),
            lambda y: -0.5 * self.f(y) ** 2,
            lambda y: -self.f(y) * self.df(y), "groove gravity")

    def scaled(self, t: float) -> GrooveSurface:
        """The same grooves with the depth times ``t`` [-]."""
        return GrooveSurface(self.pitch, t * self.depth, self.w0)

    def f(self, y):
        return self.A * np.cos(self.k * y)

    def df(self, y):
        return -self.A * self.k * np.sin(self.k * y)

    def d2f(self, y):
        return -self.A * self.k ** 2 * np.cos(self.k * y)


# default flank width of rectangular grooves, a fraction of the narrower of ridge and gap
# (see mesh.substrates.rectangular). Measured at theta_Y 60 deg, Bo 1, tol 1e-2, 4 to 8
# grooves wide, depth/pitch 0.05 and 0.1: with 0.4 all six scenes converged (0.4 to 6 s);
# with 0.2 four of the six failed (Newton stalls as line vertices hop between ridge edges
# whose flanks the fine levels' line vertices only just resolve)
_RECT_DELTA = 0.4


def explicit_problem(scene, delta=None, *, line_factor: float = 1.0, gtol: float = 1e-10,
                     maxiter: int = 60) -> MeshProblem:
    """The explicit groove model of a scene as a mesh problem.

    Sinusoids and the Wenzel state of rectangular ridges: the contact line rides on the
    substrate z = f(y) (``surface``, a :class:`GrooveSurface` or
    :class:`.rectangular.PiecewiseProfile`) and the wall is its wetted-area field
    w_A = -cos(theta_Y) sqrt(1 + f'^2) [-]; the Cassie state of rectangular ridges: a flat
    striped footprint (:func:`.rectangular.cassie_wall`), no surface. The start cap has the
    averaged (Wenzel or Cassie) angle. ``delta`` [m] is the corner smoothing of rectangular
    grooves (default 0.4 min(ridge, gap)); ``line_factor`` grades the mesh towards the line
    (:func:`explicit_resolution`). ``record`` says which model and state.

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> from mixwet.wetting.substrate import Grooved
    >>> pb = explicit_problem(Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0,
    ...                             substrate=Grooved(pitch=0.2, depth=0.02)))
    >>> pb.record["groove_state"], round(pb.surface.depth, 12), pb.order_check_below
    ('wenzel', 0.02, inf)
    """
    from ...._validate import in_range
    from .rectangular import cassie_wall, flank_width, groove_state, rectangular_profile

    sub = scene.substrate
    L = float(scene.volume) ** (1.0 / 3.0)
    w0 = float(wall_tension(1.0, float(scene.contact_angle)))
    cy = -w0
    common = dict(gtol=gtol, maxiter=int(maxiter), line_factor=float(line_factor))
    if sub.profile == "sinusoidal":
        g = GrooveSurface(sub.pitch / L, sub.depth / L, w0)
        c = sub.roughness * cy
        extra = {"grooves": "explicit", "groove_state": "wenzel"}
    else:
        narrow = min(sub.ridge_width, sub.pitch - sub.ridge_width)
        d = _RECT_DELTA * narrow if delta is None else float(
            in_range("delta", delta, 0, narrow, lo_open=True, hi_open=True, unit="m"))
        state, c = groove_state(sub, float(scene.contact_angle))
        extra = {"grooves": "explicit", "groove_state": state, "corner_smoothing_m": d}
        if state == "cassie":
            wall = cassie_wall(sub.pitch / L, sub.ridge_width / L, cy, d / L)
            return MeshProblem(scene, wall, _angle(c), record=extra, **common)
        w = flank_width(sub.depth, d, sub.side_angle)
        if not w < narrow:
            raise InputError("substrate", sub, f"a ridge flank ({w:.3g} m wide at side angle "
                             f"{sub.side_angle} deg) narrower than ridge and gap ({narrow:.3g} m)")
        g = rectangular_profile(sub.pitch / L, sub.depth / L, sub.ridge_width / L, w0, w / L)
        c = g.roughness * cy
        extra["flank_width_m"] = w
    return MeshProblem(scene, g.area, _angle(c), surface=g, order_check_below=math.inf,
                       record=extra, **common)


def solve_grooved_explicit(scene, tol: float, *, rings: int | None = None,
                           extrapolate: bool = True, delta: float | None = None,
                           gtol: float = 1e-10, maxiter: int = 60) -> DropResult:
    """Drop on a grooved substrate with the grooves resolved (the driver of this model).

    Builds :func:`explicit_problem` at the model's resolution floor (unless ``rings`` fixes
    it: :func:`explicit_resolution`, ``extra["line_factor"]``) and solves it with the level
    loop (:func:`..levels.solve_problem`). Options as :func:`..solver.solve_mesh`.

    Raises
    ------
    ConvergenceError
        A level did not converge or the estimate stays above ``tol``.
    """
    n1 = first_rings(tol, rings, extrapolate)
    pb = explicit_problem(scene, delta, gtol=gtol, maxiter=maxiter)
    if rings is None:
        n1, line_factor = explicit_resolution(scene, n1, delta)
        pb = dataclasses.replace(pb, line_factor=line_factor,
                                 record=dict(pb.record, line_factor=line_factor))
    return solve_problem(pb, tol, rings=rings, extrapolate=extrapolate, n1=n1)


def _angle(c):
    return math.degrees(math.acos(max(-0.999, min(0.999, c))))


# auto takes the explicit model for drops up to this base radius in pitches (2x that many
# grooves wide); above, the effective model (which needs >= 10 pitches). Where both apply
# and the explicit model raises, auto falls back to the effective one. Measured (theta_Y
# 60 deg, Bo 1, tol 1e-3, sinusoids; graded meshes and depth continuation above 20
# grooves): depth/pitch 0.05 converges at 20, 50, 100 and 200 grooves wide (0.4, 2.2, 4.2,
# 9.0 s; estimates 3.2e-4 to 6.3e-4), 0.1 up to 100 (6.4 to 12.4 s) and raises at 200
# (2.0 s); 0.2 converges up to ~8 grooves wide and raises beyond (1.4 to 3.3 s, 25 s at 20
# grooves where the estimate stays above tol up to the ring cap). Rectangular ridges:
# measured up to 20 grooves wide only (uniform meshes).
AUTO_EXPLICIT_PITCHES = {"sinusoidal": 100.0, "rectangular": 10.0}


def _base_radius(scene):
    from ..build import cap_radius

    th = float(scene.contact_angle)
    return cap_radius(float(scene.volume), th) * math.sin(math.radians(th))


def effective_applies(scene) -> bool:
    """True where the effective model accepts the drop: Wenzel-cap base radius >= 10
    pitches (:func:`.effective.solve_grooved_effective`), and a Wenzel angle exists."""
    from ..build import cap_radius

    sub = scene.substrate
    c = sub.roughness * -float(wall_tension(1.0, float(scene.contact_angle)))
    if not -1.0 < c < 1.0:
        return False
    th_w = math.degrees(math.acos(c))
    return cap_radius(float(scene.volume), th_w) * math.sin(math.radians(th_w)) >= 10 * sub.pitch


def auto_choice(scene) -> dict:
    """Auto's choice for a grooved scene and its margin.

    Returns ``{"mode", "base_radius_pitches", "limit_pitches", "margin"}``: the Young-cap
    base radius in pitches [-], the explicit model's limit AUTO_EXPLICIT_PITCHES [-], and
    the relative distance from it, ``|radius / limit - 1|`` [-]. The choice depends on the
    scene's geometry alone (closed forms, no solve), so round-off changes it only for a
    scene within ~1e-15 of the limit, which the margin shows.
    """
    sub = scene.substrate
    lim = AUTO_EXPLICIT_PITCHES[sub.profile]
    a = _base_radius(scene) / sub.pitch
    return {"mode": "explicit" if a <= lim else "effective", "base_radius_pitches": a,
            "limit_pitches": lim, "margin": abs(a / lim - 1.0)}


def auto_mode(scene) -> str:
    """"explicit" for drops of base radius up to AUTO_EXPLICIT_PITCHES pitches, else
    "effective" (:func:`auto_choice`)."""
    return auto_choice(scene)["mode"]


# contact-line vertices per groove crossing on the coarsest level (4 was tried at 200
# grooves wide: the depth continuation then got to 3/4 of the depth, not to the end)
_CROSSING_VERTICES = 2.0


def explicit_rings(scene, delta=None) -> int:
    """Smallest middle ring count n1 [-] of the explicit model (even).

    Every groove crossing gets >= 2 contact-line vertices on the coarsest level (the
    perimeter crosses ~4 a / pitch grooves, level n has 6 n line vertices); on the Wenzel
    state of rectangular grooves the line spacing on the middle level is also at most the
    flank width, so that the line vertices resolve the rounded corners they pin at.
    """
    sub = scene.substrate
    a = _base_radius(scene)
    need = _CROSSING_VERTICES * 4.0 * a / (3.0 * sub.pitch)
    if sub.profile == "rectangular":
        from .rectangular import flank_width, groove_state

        if groove_state(sub, float(scene.contact_angle))[0] == "wenzel":
            narrow = min(sub.ridge_width, sub.pitch - sub.ridge_width)
            d = _RECT_DELTA * narrow if delta is None else float(delta)
            w = flank_width(sub.depth, d, sub.side_angle)
            need = max(need, 2 * math.pi * a / (6.0 * w))
    return 2 * math.ceil(need / 2)


# the uniform ring mesh meets the line-resolution floor by adding rings while that at most
# doubles the ring count (cost ~4x); beyond, the ring count stays and the mesh is graded
# towards the line (.graded) so that the line alone gets the vertices it needs
_GRADE_ABOVE = 2.0
# graded families start at 20 rings on the coarsest level: on 10 graded rings the ring
# counts jump 380 -> 798 over the last ring (min quality 0.17) and Newton was measured to
# stall there (50 grooves wide, residual 4e-4 after 60 iterations)
_GRADED_MIN_RINGS = 40


def explicit_resolution(scene, n1: int, delta=None) -> tuple[int, float]:
    """(n1, line factor) for the explicit model: the middle ring count and the factor by
    which the contact line's vertex count exceeds the uniform mesh's 6 n (1: uniform)."""
    need = explicit_rings(scene, delta)
    if need <= _GRADE_ABOVE * n1 or scene.substrate.profile != "sinusoidal":
        # rectangular ridges stay on uniform meshes: graded ones were measured to fail at
        # 20 grooves wide (depth/pitch 0.05 and 0.1) where uniform ones converge
        return max(n1, need), 1.0
    n1 = max(n1, _GRADED_MIN_RINGS)
    return n1, need / n1


