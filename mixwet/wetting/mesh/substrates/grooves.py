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

import math

import numpy as np

from ....errors import InputError
from ..wall import WallField
from .remesh import remesh_on

__all__ = ["GrooveSurface", "remesh_on", "check_start", "newton_budget", "remeshed_start", "no_maintenance",
           "observed_order_error", "explicit_setup",
           "auto_mode", "effective_applies", "explicit_rings", "explicit_resolution",
           "AUTO_EXPLICIT_PITCHES", "laid_on",
           "solve_by_depth_continuation"]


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


# A level laid on the coarser level's solution starts next to its minimum: measured 3 to 9
# Newton iterations on sinusoids (depth/pitch 0.02 to 0.3, theta_Y 30 to 120 deg, 20 to 224
# rings), 6 to 23 on rectangular ridges (up to 7651 vertices). One that needs more than
# this has left the branch (its mesh is folding, or its line vertices are hopping between
# ridge edges): fail fast instead of spending the full budget (an iteration costs ~2 s
# at 30000 vertices: measured 58 s for 30 futile iterations on rectangular ridges).
_REMESHED_BUDGET = (30, 15)       # up to / above _LARGE vertices
_LARGE = 10000
# Smallest start-mesh quality (2 r_in / r_circ) worth a Newton solve: measured starts that
# converged had >= 0.16; below (depth/pitch 0.3, theta_Y 60 deg, liquid fingers along the
# valleys: 0.12 and 0.006) they folded within a few steps.
_MIN_START_QUALITY = 0.1


def newton_budget(maxiter: int, remeshed: bool, vertices: int = 0) -> int:
    """Newton iterations allowed for a groove level [-] (see _REMESHED_BUDGET)."""
    if not remeshed:
        return int(maxiter)
    return min(int(maxiter), _REMESHED_BUDGET[int(vertices > _LARGE)])


def remeshed_start(mesh, coarse, groove, state):
    """Start positions and move directions of a finer groove level laid on the solved
    ``coarse`` level (:func:`.remesh.remesh_on`); a start whose triangles are already
    near-degenerate is refused (:func:`check_start`)."""
    X, D = remesh_on(mesh, coarse["X"], coarse["uv"])
    check_start(X, mesh.T, D, dict(state, coarse_rings=coarse["n"]))
    return X, D


def check_start(X, T, D, state):
    """Refuse a remeshed start whose triangles are already near-degenerate.

    Raises
    ------
    ConvergenceError
        With the start quality as residual and ``state`` (scene, rings) attached.
    """
    from ....errors import ConvergenceError
    from ..measure import mesh_quality

    q = mesh_quality(X, T, D)
    if q["inverted"] or q["min_quality"] < _MIN_START_QUALITY:
        raise ConvergenceError(
            "explicit grooves: the coarser level's contact line is too contorted for a ring "
            f"mesh (start quality {q['min_quality']:.3g} < {_MIN_START_QUALITY}; typically "
            "liquid fingers along deep valleys, which a mesh star-shaped about the apex cannot "
            "follow)", 0, float(q["min_quality"]), dict(state, quality=q))


def observed_order_error(raw, err_vec, keys, skip=(), below=math.inf):
    """Raise the error estimate where the levels do not converge like h^2 (explicit grooves
    and chemical stripes).

    The solver's estimate assumes the h^2 law of linear elements. On grooves the contact
    line follows terraces and steps whose positions can shift between levels, and the raw
    values were measured to change by the same amount at every doubling (depth/pitch 0.2,
    20 grooves wide: the base diameter along the grooves by 1.5e-3 per doubling from 56 to
    224 rings), where an h^2 extrapolation means nothing. On stripes the line pins at the
    smoothed stripe edges alike: the stability grid's striped case (stripes at 120 deg,
    width/period 0.3, tol 1e-2) had an h^2 estimate of 9.7e-4 while the solve with twice
    the rings differed by 1.7e-3 (contact area; this estimate: 4.5e-3). From the three levels
    n/2, n, 2n with differences d01 = r_n - r_n/2 and d12 = r_2n - r_n the observed order
    is p = log2(d01 / d12); where it falls below 2 the estimate becomes Roache's
    three-grid GCI with that order, 1.25 |d12| / (2^p - 1) (p floored at 0.5), and for an
    oscillating sequence (d01 d12 < 0) the larger difference. The estimate is only ever
    raised, never lowered.

    Parameters
    ----------
    raw : ndarray (3, K)
        Raw values of the K outputs on the levels n/2, n, 2n.
    err_vec : ndarray (K,)
        The solver's estimate (absolute, same units as raw).
    keys : list of str
        Output names; the contact angles (O(h) by design) and the volume (exact) are left
        alone.
    skip : tuple of str
        Further outputs left alone: those the solver already fits with their own law (the
        spoke diameter, (1, h^2, h^2 ln h), whose estimate was measured 10-37x the true
        error on the striped benchmark scene).
    below : float
        Raise only outputs whose observed order is below this (default: all). For stripes
        1.5: a sequence near the h^2 law (measured p = 1.9 for the apex height of the
        striped benchmark scene, whose extrapolated error was 1e-5) is left to the
        extrapolation, whose error is far below the raw level's that the GCI measures.

    Examples
    --------
    >>> raw = np.array([[1.0, 2.0], [1.0 + 4e-3, 2.0 + 4e-3], [1.0 + 5e-3, 2.0 + 8e-3]])
    >>> e = observed_order_error(raw, np.zeros(2), ["height", "energy"])
    >>> round(float(e[0] / 1e-3), 6), round(float(e[1] / 1e-3), 6)   # h^2: 1/3 d12; p = 0
    (0.416667, 12.071068)
    """
    raw = np.asarray(raw, float)
    out = np.array(err_vec, float, copy=True)
    if raw.shape[0] < 3:
        return out
    d01, d12 = raw[1] - raw[0], raw[2] - raw[1]
    scale = np.maximum(np.abs(raw).max(0), 1e-300)
    for j, k in enumerate(keys):
        if k.startswith("contact_angle") or k == "volume" or k in skip:
            continue
        a, b = d01[j], d12[j]
        if max(abs(a), abs(b)) <= 1e-12 * scale[j]:
            continue
        if a * b < 0:
            e = max(abs(a), abs(b))
        else:
            p = math.log2(abs(a) / abs(b)) if b != 0 else 2.0
            if p >= below:
                continue
            p = min(max(p, 0.5), 2.0)
            e = 1.25 * abs(b) / (2.0 ** p - 1.0)
        out[j] = max(out[j], e)
    return out


# default flank width of rectangular grooves, a fraction of the narrower of ridge and gap
# (see mesh.substrates.rectangular). Measured at theta_Y 60 deg, Bo 1, tol 1e-2, 4 to 8
# grooves wide, depth/pitch 0.05 and 0.1: with 0.4 all six scenes converged (0.4 to 6 s);
# with 0.2 four of the six failed (Newton stalls as line vertices hop between ridge edges
# whose flanks the fine levels' line vertices only just resolve)
_RECT_DELTA = 0.4


def explicit_setup(scene, L, delta=None):
    """The explicit groove model of a scene: ``(surface, (wall, start angle [deg], extra))``.

    ``surface`` is the substrate z = f(y) the contact line lies on (None for the Cassie
    state of rectangular grooves, whose footprint is flat and striped); ``wall`` the
    footprint energy field; the start angle that of the averaged (Wenzel or Cassie) cap.
    Lengths scaled by ``L`` [m]; ``delta`` [m] the corner smoothing of rectangular grooves
    (default 0.2 min(ridge, gap)).
    """
    from ...._validate import in_range
    from .rectangular import cassie_wall, flank_width, groove_state, rectangular_profile

    sub = scene.substrate
    cy = math.cos(math.radians(float(scene.contact_angle)))
    if sub.profile == "sinusoidal":
        g = GrooveSurface(sub.pitch / L, sub.depth / L, -cy)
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
            return None, (wall, _angle(c), extra)
        w = flank_width(sub.depth, d, sub.side_angle)
        if not w < narrow:
            raise InputError("substrate", sub, f"a ridge flank ({w:.3g} m wide at side angle "
                             f"{sub.side_angle} deg) narrower than ridge and gap ({narrow:.3g} m)")
        g = rectangular_profile(sub.pitch / L, sub.depth / L, sub.ridge_width / L, -cy, w / L)
        c = g.roughness * cy
        extra["flank_width_m"] = w
    return g, (g.area, _angle(c), extra)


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
    c = sub.roughness * math.cos(math.radians(float(scene.contact_angle)))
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


def laid_on(mesh, groove):
    """Start positions of a ring mesh built on the cap, laid onto the grooves smoothly: the
    line on z = f(y), the lift f(y) u^2 fading to nothing at the apex (u the ring
    fraction)."""
    X = mesh.X.copy()
    X[:, 2] += groove.f(mesh.X[:, 1]) * (mesh.uv ** 2).sum(1)
    return X


# depth continuation of the first level of wide drops. A step is accepted only if Newton
# converges from the previous minimum within _STEP_BUDGET iterations: then the start lies in
# the quadratic basin of the continued minimum and the line stays on one branch. A step that
# needs more is retried at half the depth increment (from the same minimum), one that
# converges within _EASY_STEP iterations doubles the next increment. Measured (200 grooves
# wide, depth/pitch 0.05, 20 graded rings): the fixed steps 1/4, 1/2, 3/4, 1 stalled at 1/4
# on an AMD EPYC (residual 6e-4 rising to 1.9e-3 after 60 iterations, the same commit
# converged on an Intel Xeon: the outcome hung on round-off); steps 1/16, 1/8, 1/4, 1/2, 1
# took 12, 7, 6, 8, 13 iterations.
_FIRST_STEP = 1.0 / 16.0
_MIN_STEP = 1.0 / 512.0
_STEP_BUDGET = 20
_EASY_STEP = 10


def solve_by_depth_continuation(make_problem, groove, options):
    """First (coarsest) level of a wide drop, by continuation in the groove depth.

    Newton from the cap laid onto the full-depth grooves was measured to stall (100 and 200
    grooves wide, depth/pitch 0.1: residual 1e-2 and 7e-2 after 60 iterations), the contact
    line's hundreds of vertices each starting anywhere on a groove flank. The depth is
    raised instead from the flat Wenzel cap (the minimum at depth -> 0) in steps from
    _FIRST_STEP, each solve starting from the previous minimum; a step Newton does not
    finish within _STEP_BUDGET iterations is halved (down to _MIN_STEP), one it finishes
    within _EASY_STEP doubles the next. So the line follows one branch of minima, and
    whether the level converges does not hang on a Newton solve at the edge of its
    budget. Returns (problem, s, pressure, info) at the full depth; info counts the Newton
    iterations of all steps and lists the steps as ``continuation`` [(depth fraction,
    iterations)] and ``continuation_margin``, the fewest iterations any accepted step left
    unused in its budget [-].

    Raises
    ------
    ConvergenceError
        When a step would fall below _MIN_STEP; its state says at which depth fraction.
    """
    from ....errors import ConvergenceError
    from ..newton import minimise

    s, t, dt, its, hist, steps, failed = None, 0.0, _FIRST_STEP, 0, [], [], 0
    budget = min(_STEP_BUDGET, int(options["maxiter"]))
    while t < 1.0:
        t_try = min(1.0, t + dt)
        g = groove if t_try == 1.0 else groove.scaled(t_try)
        prob = make_problem(g)
        st = dict(options.get("state") or {}, depth_fraction=t_try)
        try:
            s_new, p, info = minimise(prob, s, gtol=options["gtol"], maxiter=budget, state=st)
        except ConvergenceError as e:
            its += e.iterations
            failed += 1
            dt *= 0.5
            if dt < _MIN_STEP:
                raise ConvergenceError(
                    f"explicit grooves: depth continuation stalled at depth fraction {t:.4g} "
                    f"(no step >= {_MIN_STEP:g} converged within {budget} Newton iterations)",
                    its, e.residual, dict(e.state, depth_fraction=t, continuation=steps)
                ) from None
            continue
        s, t = s_new, t_try
        its += info["iterations"]
        hist += info["history"]
        steps.append((t, info["iterations"]))
        if info["iterations"] <= _EASY_STEP:
            dt *= 2.0
    margin = budget - max(k for _, k in steps)
    return prob, s, p, dict(info, iterations=its, history=hist, continuation=steps,
                            continuation_margin=margin, continuation_retries=failed)


def no_maintenance(q):
    """The solver's mesh-maintenance report for a groove level, which is not maintained
    (its finer neighbour is rebuilt on it instead: :mod:`.remesh`); ``q`` its quality."""
    return {"rebuilt": False, "rebuilds": 0, "failed_rebuilds": 0, "flips": 0,
            "flip_rounds": 0, "newton_iterations": 0, "min_quality_before": q["min_quality"],
            "min_quality_after": q["min_quality"], "skipped": "explicit grooves"}
