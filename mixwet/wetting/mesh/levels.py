"""The level loop: one problem solved at two or three resolutions, then extrapolated.

:func:`solve_level` is the one entry to the Newton-KKT minimiser (:mod:`.newton`): a
:class:`.problem.MeshProblem` and a ring count in, a :class:`.problem.MeshLevel` out.
:func:`solve_levels` solves the levels n/2, n, 2n (the coarser solutions seed the finer),
keeps them one mesh family, and refines until the error estimate of :mod:`.richardson`
meets the tolerance; :func:`solve_problem` adds the start-profile fallback and builds the
:class:`~mixwet.wetting.result.DropResult`. Substrate models call :func:`solve_problem`
(or the two below it); nothing here knows which substrate it solves.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ...errors import ConvergenceError, InputError
from ..result import DropResult
from .build import build_from_profile
from .graded import build_graded, grading_eps
from .maintenance import Q_MIN, maintain_quality
from .measure import footprint_and_angles, mesh_quality
from .mirror import half_mesh, sector_mesh
from .newton import DropProblem, minimise
from .problem import MeshLevel, MeshProblem
from .richardson import (
    MIN_RINGS,
    check_asymptotic,
    estimate,
    extrapolate_levels,
    four_level_keys,
    next_rings,
    plan_rings,
    rings_for_tol,
    striped_resolved,
)
from .topography import laid_on, newton_budget, no_maintenance, remeshed_start, solve_by_depth_continuation

__all__ = ["solve_level", "solve_levels", "solve_problem", "first_rings", "Extrapolation",
           "observed_order_error", "MAX_RINGS"]

# finest middle level the loop refines to (its 2n level has 2 x this many rings)
MAX_RINGS = 256


def first_rings(tol: float, rings: int | None, extrapolate: bool,
                problem: MeshProblem | None = None) -> int:
    """Middle ring count n1 of the first try [-]: ``rings`` if given, else the one the
    calibrated law of ``problem.resolution_law`` plans for ``tol`` [-]
    (:func:`.richardson.plan_rings`; without a problem :func:`.richardson.rings_for_tol`;
    without extrapolation the h^2 law alone, n1 ~ (0.25 / tol)^(1/2), even, >= 4).

    Examples
    --------
    >>> first_rings(1e-4, None, True), first_rings(1e-4, 12, True), first_rings(1e-2, None, False)
    (20, 12, 6)
    """
    if rings is not None:
        return int(rings)
    if extrapolate and problem is not None:
        return plan_rings(tol, float(problem.scene.contact_angle), problem.bond,
                          problem.resolution_law, problem.resolved_from())
    return rings_for_tol(tol) if extrapolate else max(4, 2 * math.ceil(math.sqrt(0.25 / tol) / 2))


def _interp_rings(uv_c, s_c, uv_f):
    """Interpolate move amplitudes (or any per-vertex field, (N,) or (N, k)) from a coarse
    ring mesh to the parametric points uv_f: periodic-linear in phi along each coarse ring,
    linear in the ring coordinate between.

    All rings go through one ``np.interp``: ring i's angles, sorted and padded by one
    period on each side, sit at i * 8 pi + phi on a common increasing axis."""
    u_c = np.hypot(uv_c[:, 0], uv_c[:, 1])
    ph_c = np.arctan2(uv_c[:, 1], uv_c[:, 0])
    rings, ring_c = np.unique(np.round(u_c, 12), return_inverse=True)
    u_f = np.hypot(uv_f[:, 0], uv_f[:, 1])
    ph_f = np.arctan2(uv_f[:, 1], uv_f[:, 0])
    o = np.lexsort((ph_c, ring_c))
    rc, pc, sc = ring_c[o], ph_c[o], s_c[o]
    first = np.r_[True, rc[1:] != rc[:-1]]
    last = np.r_[rc[1:] != rc[:-1], True]
    two_pi, step = 2 * np.pi, 8 * np.pi
    # per ring: its last point one period back, its points, its first point one period on
    xs = np.concatenate([rc[last] * step + pc[last] - two_pi, rc * step + pc,
                         rc[first] * step + pc[first] + two_pi])
    ys = np.concatenate([sc[last], sc, sc[first]])
    order = np.argsort(xs, kind="stable")
    xs, ys = xs[order], ys[order]
    k = np.clip(np.searchsorted(rings, u_f) - 1, 0, len(rings) - 2)
    t = (u_f - rings[k]) / (rings[k + 1] - rings[k])
    if ys.ndim == 2:    # one field per column, on the same sorted axis
        return np.stack([(1 - t) * np.interp(k * step + ph_f, xs, y)
                         + t * np.interp((k + 1) * step + ph_f, xs, y) for y in ys.T], axis=1)
    lo = np.interp(k * step + ph_f, xs, ys)
    hi = np.interp((k + 1) * step + ph_f, xs, ys)
    return (1 - t) * lo + t * hi


def solve_level(problem: MeshProblem, n: int, seeds=(), *, coarse: MeshLevel | None = None,
                force: bool = False, near: MeshLevel | None = None) -> MeshLevel:
    """Solve ``problem`` (started: :meth:`.problem.MeshProblem.started`) on ``n`` rings.

    Newton on the KKT system of E at V = 1 (:func:`.newton.minimise`), then the quality
    maintenance of a level the solution has deformed (:mod:`.maintenance`; ``force``
    maintains it anyway, to keep one mesh family), then the measurements.

    ``seeds`` are up to two coarser levels, coarsest first. One seed starts Newton from its
    interpolant; two give the h^2-law prediction (5 s1 - s0) / 4 of the next level
    (s = s_inf + C h^2 with h halving each level). On topography ``coarse`` (the next
    coarser level) replaces them: the mesh is laid on its solved surface
    (:func:`.topography.remesh_on`). ``near``, a solved level of another, nearby problem
    (e.g. a neighbouring band of the effective groove model), starts Newton where no seeds
    are given: its positions (interpolated onto this mesh where its ring count differs),
    projected on this mesh's move directions.

    Raises
    ------
    ConvergenceError
        Newton did not reach ``problem.gtol``, or the solution's mesh is invalid (inverted
        or degenerate triangles); the error's state says which level.
    """
    r, z = problem.profile
    if problem.line_factor > 1.0:   # explicit grooves on wide drops
        m = build_graded(r, z, n, grading_eps(r, z, n, problem.line_factor))
    else:
        m = build_from_profile(r, z, n, table=problem.table, stretch=problem.stretch)
    if problem.y0:   # centre the drop on a stripe: the symmetric position
        m.X[:, 1] += problem.y0
    surface, bond, wall = problem.surface, problem.bond, problem.wall
    X0, D0 = m.X, m.D
    if surface is not None and coarse is not None:
        X0, D0 = remeshed_start(m, coarse, surface, dict(problem.state, rings=n))
        seeds = ()
    elif surface is not None:
        X0 = laid_on(m, surface)
    s0 = _seed(seeds, m)
    if s0 is None and surface is None and near is not None:
        Xn = near.X if near.rings == n else _interp_rings(near.uv, near.X, m.uv)
        s0 = np.einsum("ij,ij->i", Xn - X0, D0) / np.einsum("ij,ij->i", D0, D0)
    state = {"rings": n, "vertices": len(m.X), **problem.state}
    half = None
    if problem.mirror and surface is None and not problem.y0 and not force:
        half = half_mesh(m)
    if half is not None:
        lv, s0 = _solve_reduced(problem, m, half, n, s0, state)
        if lv is not None:
            return lv
    sector = None
    if problem.sextant and wall.uniform is not None and surface is None and not force:
        sector = sector_mesh(m)
    if sector is not None:
        lv, s0 = _solve_reduced(problem, m, sector, n, s0, state)
        if lv is not None:
            return lv
    prob = DropProblem(X0, D0, m.T, m.line, bond, wall, 1.0, groove=surface)
    maxiter, gtol = problem.maxiter, problem.gtol
    if surface is not None:
        maxiter = newton_budget(maxiter, coarse is not None, len(X0))
    if surface is not None and coarse is None and problem.line_factor > 1.0:
        prob, s, p, info = solve_by_depth_continuation(
            m, D0, bond, surface, dict(gtol=gtol, maxiter=maxiter, state=state))
    else:
        s, p, info = minimise(prob, s0, gtol=gtol, maxiter=maxiter, state=state,
                              early_chord=problem.early_chord)
    seed = s      # finer levels are seeded from the level as built (its uv, its s)
    q = mesh_quality(prob.positions(s), m.T, prob.D)
    if surface is None:
        kept = maintain_quality(prob, m, s, p, info, gtol=gtol, maxiter=maxiter, state=state,
                                force=force, before=q)
        prob, m, s, p, info, maint = (kept.problem, kept.mesh, kept.s, kept.pressure,
                                      kept.newton, kept.report)
    else:
        # levels on topography rebuild every finer level on the coarser solution instead
        # (topography.remesh_on); their family is not the ring family, so nothing to keep
        maint = no_maintenance(q)
    X = prob.positions(s)
    if maint["rebuilt"]:
        q = mesh_quality(X, m.T, prob.D)
    if q["inverted"] or q["min_quality"] < 1e-3:
        raise ConvergenceError("mesh minimiser produced an invalid mesh", info["iterations"],
                               info["residual"], dict(state, quality=q, s=s))
    return _level(problem, m, n, X, seed, prob.parts(s), p, info, q, maint)


def _seed(seeds, m):
    """Newton's start on the ring mesh ``m`` from up to two coarser levels (see
    :func:`solve_level`), or None."""
    ss = [_interp_rings(lv.uv, lv.s, m.uv) for lv in seeds]
    if len(ss) == 1:
        return ss[0]
    if len(ss) >= 2:
        return (5 * ss[-1] - ss[-2]) / 4
    return None


def _level(problem, m, n, X, seed, parts, p, info, q, maint) -> MeshLevel:
    """The solved level on the ring mesh ``m``: its measurements from the positions X."""
    ring = np.repeat(np.arange(n + 1), np.diff(m.ring_start))
    dpar, dper, apar, aper, _ = footprint_and_angles(X, m.T, m.line, ring, n,
                                                     local=not problem.isotropic)
    vals = {"base_diameter_parallel": dpar, "base_diameter_perpendicular": dper,
            "contact_angle_parallel": apar, "contact_angle_perpendicular": aper,
            "height": float(X[:, 2].max()), "lv_area": parts["A"], "contact_area": parts["Asl"],
            "energy": parts["E"], "pressure": p, "volume": parts["V"]}
    # remeshed groove levels are not a self-similar family: h^2 error estimate
    self_similar = bool(np.all(np.diff(m.ring_start)[1:] == 6 * np.arange(1, n + 1))) \
        and not maint["rebuilt"] and problem.surface is None
    return MeshLevel(rings=n, mesh=m, X=X, s=seed, ring=ring, values=vals, newton=info,
                     quality=q, maintenance=maint, self_similar=self_similar)


def _solve_reduced(problem, m, red, n, s0, state):
    """The level solved on the reduced mesh ``red`` of its symmetric mesh (:mod:`.mirror`:
    the y >= 0 half, or one sextant), at 1 / ``red.weight`` of the volume and of every
    energy term: (level, None), or (None, the reduced solution on the whole mesh) where its
    quality calls for maintenance, which the whole mesh then gets, started there."""
    prob = DropProblem(red.X, red.D, red.T, red.line, problem.bond, problem.wall,
                       1.0 / red.weight, tie=red.tie)
    s, p, info = minimise(prob, None if s0 is None else s0[red.vertices], gtol=problem.gtol,
                          maxiter=problem.maxiter, state=state, early_chord=problem.early_chord)
    X = red.whole(prob, s)
    q = mesh_quality(X, m.T, m.D)
    if q["inverted"] or q["min_quality"] < Q_MIN:
        return None, s[red.of_full]
    maint = maintain_quality(prob, m, s, p, info, before=q).report   # nothing to maintain
    info = dict(info, **{red.kind: True})
    parts = {k: (red.weight * v if k in ("A", "Asl", "Z", "Ew", "V", "E") else v)
             for k, v in prob.parts(s).items()}
    return _level(problem, m, n, X, s[red.of_full], parts, p, info, q, maint), None


def _one_family(sols, ns, problem):
    """If the quality maintenance rebuilt one level's mesh, rebuild the others' as well:
    Richardson extrapolation needs one mesh family (the h^2 coefficient of a rebuilt mesh
    is not that of the ring mesh it came from)."""
    if not any(sols[n].maintenance["rebuilt"] for n in ns):
        return
    for i, n in enumerate(ns):
        if not sols[n].maintenance["rebuilt"]:
            prev = [sols[k] for k in ns[max(0, i - 2):i] if k >= 6]
            sols[n] = solve_level(problem, n, prev, force=True)


def observed_order_error(raw, err_vec, keys, skip=(), below=math.inf, fitted=()):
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
    three-grid GCI with that order, 1.25 |d12| / (2^p - 1) (p floored at 0.5). An
    oscillating sequence (d01 d12 < 0) with ratio q = |d12| / |d01| has, if it goes on
    alternating geometrically, its limit at r_2n - d12 q / (1 + q), so the h^2 value
    r_2n + d12 / 3 is off by |d12| (1/3 + q / (1 + q)); the estimate is that times the
    three-grid safety factor 1.25. Outputs the solver fits with their own law (``fitted``)
    get the larger difference instead. The estimate is only ever raised, never lowered.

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
    fitted : tuple of str
        Outputs whose value is not the h^2 extrapolation (the log-law fits): an oscillating
        one gets the larger of its two differences.

    References
    ----------
    P. J. Roache, Annu. Rev. Fluid Mech. 29 (1997) 123-160,
    doi:10.1146/annurev.fluid.29.1.123 (grid convergence index).

    Examples
    --------
    >>> raw = np.array([[1.0, 2.0], [1.0 + 4e-3, 2.0 + 4e-3], [1.0 + 5e-3, 2.0 + 8e-3]])
    >>> e = observed_order_error(raw, np.zeros(2), ["height", "energy"])
    >>> round(float(e[0] / 1e-3), 6), round(float(e[1] / 1e-3), 6)   # h^2: 1/3 d12; p = 0
    (0.416667, 12.071068)
    >>> osc = np.array([[1.0], [1.0 + 4e-3], [1.0 + 3e-3]])    # q = 1/4
    >>> [round(float(observed_order_error(osc, np.zeros(1), ["height"], fitted=f)[0] / 1e-3), 6)
    ...  for f in ((), ("height",))]
    [0.666667, 4.0]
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
        if a * b < 0 and k in fitted:
            e = max(abs(a), abs(b))
        elif a * b < 0:
            q = abs(b) / abs(a)
            e = 1.25 * abs(b) * (1.0 / 3.0 + q / (1.0 + q))
        else:
            p = math.log2(abs(a) / abs(b)) if b != 0 else 2.0
            if p >= below:
                continue
            p = min(max(p, 0.5), 2.0)
            e = 1.25 * abs(b) / (2.0 ** p - 1.0)
        out[j] = max(out[j], e)
    return out


def _line_spacing(level: MeshLevel) -> float:
    """Mean contact-line vertex spacing of a solved level [scaled length]."""
    cl = level.X[level.line, :2]
    return float(np.linalg.norm(np.roll(cl, -1, axis=0) - cl, axis=1).sum()) / len(cl)


def _cheaper_refinement(n1: int, n_new: int) -> int:
    """The next middle ring count: ``n_new`` (levels n_new/2, n_new, 2 n_new, all new), or
    2 n1 where that is cheaper in vertices, since its levels n1 and 2 n1 are solved already
    and only 4 n1 is new (at least as fine as n_new, which never exceeds 2 n1).

    Examples
    --------
    >>> _cheaper_refinement(8, 10), _cheaper_refinement(8, 14)
    (10, 16)
    """
    def vertices(n):
        return 1 + 3 * n * (n + 1)
    fresh = sum(vertices(n) for n in (n_new // 2, n_new, 2 * n_new))
    return 2 * n1 if vertices(4 * n1) <= fresh else n_new


# the coarsest level of the four-level estimate: below it the log-law fits of the coarser
# triple are not in their asymptotic range (the 4-ring level has 61 vertices)
_FOUR_LEVEL_MIN = 4


def _coarser_level(problem: MeshProblem, sols: dict, n1: int, spoke: tuple,
                   extrapolate: bool) -> MeshLevel | None:
    """The level n1/4 of a striped problem's four-level estimate
    (:func:`.richardson.four_level_keys`), solved here if needed (without seeds, so that
    the three levels above stay as they are), or None: not striped, no spoke diameter,
    n1/4 below 4 rings, not a self-similar level, or its contact line too coarse to
    resolve the stripe-edge smoothing (there the coarser fit is not in its asymptotic
    range: on held-out stripes smoothed over 0.08 its estimate fell to a seventh of the
    apex height's true error)."""
    n0 = n1 // 4
    if (problem.resolution_law != "striped" or not spoke or not extrapolate
            or n0 < _FOUR_LEVEL_MIN or problem.feature_length is None):
        return None
    # not solved where the n1/2 level's line spacing, scaled to n0 rings, is clearly too
    # coarse (the default smoothing below about 48 rings): the check below would refuse it
    if _line_spacing(sols[n1 // 2]) * (n1 // 2) / n0 > 1.25 * problem.feature_length:
        return None
    if n0 not in sols:
        sols[n0] = solve_level(problem, n0)
    lv = sols[n0]
    if not lv.self_similar or _line_spacing(lv) > problem.feature_length:
        return None
    return lv


# Share of the spoke diameter's log correction taken as its estimate on stripes without the
# four-level estimate: the correction is the error of the h^2 value, which the log fit
# removes (measured on held-out stripes: docs/methods/mesh.md)
_STRIPE_SPOKE_SHARE = 0.5


def _smoothing_unresolved(problem: MeshProblem, coarsest: MeshLevel) -> bool:
    """The coarsest level spaces its contact-line vertices wider than the stripe-edge
    smoothing: its three-level estimates are pre-asymptotic and can collapse by chance, so
    every output, the spoke diameter included, gets Roache's GCI with its observed order
    wherever that is below 2 (:func:`observed_order_error`; docs/methods/mesh.md)."""
    return (problem.resolution_law == "striped" and problem.feature_length is not None
            and _line_spacing(coarsest) > problem.feature_length)


@dataclass(frozen=True, eq=False)
class Extrapolation:
    """Richardson extrapolation of the levels (:func:`.richardson.extrapolate_levels`).

    ``keys`` the output names, ``best`` their extrapolated values, ``raw`` (levels, keys)
    the per-level values, ``error`` the relative error estimate [-]
    (:func:`.richardson.estimate`), ``rings`` the levels' ring counts, ``coarser`` the
    ring count of the four-level estimate's extra level n1/4 (None: not used), ``distrust``
    why the estimate is not to be trusted on these levels (None: it is).
    """

    keys: list
    best: np.ndarray
    raw: np.ndarray
    error: float
    rings: list
    coarser: int | None = None
    distrust: str | None = None


def solve_levels(problem: MeshProblem, tol: float, n1: int, *, fixed: bool = False,
                 extrapolate: bool = True, known: dict | None = None, near=None
                 ) -> tuple[list[MeshLevel], Extrapolation]:
    """Levels n1/2, n1, 2 n1 of a started ``problem`` (n1/2, n1 without extrapolation),
    refined (:func:`.richardson.next_rings`) until the error estimate meets ``tol`` [-]
    unless ``fixed`` (the caller chose the rings).

    ``known`` (ring count -> :class:`MeshLevel`): levels of this started problem solved
    before from the same n1 (so on the same seeds: the same levels); the levels solved here
    are added to it. ``near`` (ring count -> level of a nearby problem, or a callable of the
    ring count returning one or None) starts the levels that have no coarser seed
    (:func:`solve_level`).

    Returns the levels, coarsest first, and their extrapolation.

    Raises
    ------
    ConvergenceError
        A level did not converge, the estimate stays above ``tol`` up to MAX_RINGS, or the
        levels are outside the asymptotic range (:func:`.richardson.check_asymptotic`).
    """
    scene = problem.scene
    sols = {} if known is None else known
    tried = []    # (n1, estimate) of the misses so far
    on_surface = problem.surface is not None
    law = problem.resolution_law
    if law == "striped" and not striped_resolved(problem.resolved_from()):
        law = "uncalibrated"
    while True:
        ns = [max(2, n1 // 2), n1, 2 * n1] if extrapolate else [max(2, n1 // 2), n1]
        try:
            for i, n in enumerate(ns):
                if n not in sols:
                    # seeds from levels of >= 6 rings only: coarser interpolants are rougher
                    # than the cap itself (measured: Newton needs more steps from them)
                    prev = [sols[k] for k in ns[max(0, i - 2):i] if k >= 6]
                    coarse = None
                    if on_surface:   # the next coarser solved level
                        coarse = max((sols[k] for k in sols if k < n),
                                     key=lambda lv: lv.rings, default=None)
                    nb = None
                    if near is not None and not prev:
                        nb = near(n) if callable(near) else near.get(n)
                    sols[n] = solve_level(problem, n, prev, coarse=coarse, near=nb)
        except ConvergenceError:
            # a refinement's new level failed: the doubling of the last level set instead,
            # whose levels n1 and 2 n1 are solved already (which ring counts fail is
            # erratic: rectangular ridges at theta 105 deg failed on 20-25 rings, the planned
            # 27 among them, and solved on 40 and 80)
            last = tried[-1][0] if tried else None
            if last is None or n1 == 2 * last or 4 * last > MAX_RINGS:
                raise
            n1 = 2 * last
            continue
        if not on_surface:
            _one_family(sols, ns, problem)
        lv = [sols[n] for n in ns]
        spoke = () if problem.isotropic or not all(s.self_similar for s in lv) else (
            "base_diameter_parallel",)
        coarser = _coarser_level(problem, sols, n1, spoke, extrapolate)
        keys, best, err_vec, raw = extrapolate_levels(
            [s.richardson_row() for s in lv], ns, extrapolate, spoke,
            calibrated=problem.resolution_law == "flat",
            coarser=None if coarser is None else (coarser.rings, coarser.richardson_row()))
        unresolved = _smoothing_unresolved(problem, lv[0])
        if problem.order_check_below is not None:
            # lines pinned at groove or stripe edges: levels need not converge like h^2
            skip = fitted = spoke if coarser is None else four_level_keys(spoke, n1)
            below = problem.order_check_below
            if problem.resolution_law == "striped" and spoke and extrapolate and coarser is None:
                err_vec[keys.index(spoke[0])] *= _STRIPE_SPOKE_SHARE
            if unresolved:
                skip, below = (), 2.0
            err_vec = observed_order_error(raw, err_vec, keys, skip=skip, below=below,
                                           fitted=fitted)
        err = estimate(keys, best, err_vec)
        if law == "striped" and not fixed and unresolved:
            # the plan's prediction of the line missed: the coarsest level does not resolve
            # the smoothing, so the 20-ring floor's plan, as for unresolved stripes
            law = "uncalibrated"
            if n1 < rings_for_tol(tol):
                n1 = rings_for_tol(tol)
                continue
        if err <= tol or fixed:
            break
        n_new = _cheaper_refinement(n1, next_rings(n1, err, tol, float(scene.contact_angle),
                                                   problem.bond, law, tried))
        tried.append((n1, err))
        if 2 * n_new > MAX_RINGS:
            raise ConvergenceError(f"mesh error estimate {err:.2g} above tol = {tol:g} at the "
                                   f"finest allowed resolution ({MAX_RINGS} rings)", len(ns),
                                   err, {"scene": scene, "levels": ns})
        n1 = n_new
    check_asymptotic(keys, best, raw, err, ns, scene)
    distrust = None
    if fixed and unresolved and n1 < MIN_RINGS and math.isfinite(tol):
        # measured to fall below the true error on such levels (docs/methods/mesh.md)
        distrust = (f"requested rings = {n1}: below {MIN_RINGS} rings the error estimate is "
                    "not trusted where the coarsest level does not resolve the stripe-edge "
                    f"smoothing (stripe_resolution {_line_spacing(lv[0]) / problem.feature_length:.3g}"
                    f" > 1); solve with tol alone or rings >= {MIN_RINGS}")
    return [sols[n] for n in ns], Extrapolation(keys, best, raw, err, ns,
                                                None if coarser is None else coarser.rings,
                                                distrust)


def mesh_result(problem: MeshProblem, levels: list[MeshLevel], ex: Extrapolation,
                extrapolate: bool, t0: float, tol: float | None = None) -> DropResult:
    """The DropResult (tier "mesh", SI units) of the extrapolated levels; converged if
    the error estimate meets ``tol`` [-] (None: no tolerance was asked) and is trusted on
    these levels (else ``reason`` says why not: ``ex.distrust``).

    Lengths scale by L = V^(1/3) [m], areas by L^2, the energy by gamma_lv L^2 [J], the
    pressure by gamma_lv / L [Pa]; angles stay in degrees. ``extra`` holds the per-level
    values and diagnostics and the substrate model's ``record``.
    """
    keys, best, raw = ex.keys, ex.best, ex.raw
    L = problem.length_scale
    gamma = float(problem.scene.surface_tension)
    out = {k: float(v) for k, v in zip(keys, best, strict=True)}
    out["volume"] = float(raw[-1][keys.index("volume")])     # exact to round-off on every mesh
    dmean = 0.5 * (out["base_diameter_parallel"] + out["base_diameter_perpendicular"])
    fin = levels[-1]
    Lg = gamma * L * L
    extra = {
        "levels": ex.rings,
        "vertices": [len(s.X) for s in levels],
        "raw": {k: [float(v) for v in raw[:, i]] for i, k in enumerate(keys)},
        "residuals": [s.newton["residual"] for s in levels],
        "newton_iterations": [s.newton["iterations"] for s in levels],
        "fallback_steps": sum(s.newton["fallbacks"] for s in levels),
        "factorisations": [s.newton.get("factorisations", 0) for s in levels],
        "residual_history": [s.newton["history"] for s in levels],
        "half_mesh": [bool(s.newton.get("half", False)) for s in levels],
        "sextant_mesh": [bool(s.newton.get("sextant", False)) for s in levels],
        "quality": fin.quality,
        "mesh_maintenance": [s.maintenance for s in levels],
        "contact_line": fin.X[fin.line] * L,
        "coarsest_line_spacing_m": _line_spacing(levels[0]) * L,
        "volume_error": float(abs(raw[-1][keys.index("volume")] - 1.0)),
        "extrapolated": bool(extrapolate),
        "four_level_estimate_rings": ex.coarser,
        **problem.record,
    }
    if "continuation" in levels[0].newton:
        # depth continuation of the first groove level: the steps and the fewest Newton
        # iterations any step left unused (the margin by which the level converged)
        extra["continuation"] = levels[0].newton["continuation"]
        extra["continuation_margin"] = levels[0].newton["continuation_margin"]
    apar, aper = out["contact_angle_parallel"], out["contact_angle_perpendicular"]
    profile = None
    if problem.isotropic:
        # ring-averaged (r, z) of the finest mesh, contact line to apex, as the other tiers
        X, ring = fin.X, fin.ring
        cnt = np.bincount(ring)
        rr = np.bincount(ring, weights=np.hypot(X[:, 0], X[:, 1])) / cnt
        zz = np.bincount(ring, weights=X[:, 2]) / cnt
        profile = np.stack([rr[::-1], zz[::-1]], 1) * L
    return DropResult(
        base_radius=0.5 * dmean * L, base_diameter=dmean * L,
        contact_area=out["contact_area"] * L * L, height=out["height"] * L,
        lv_area=out["lv_area"] * L * L, volume=out["volume"] * L ** 3,
        contact_angle=0.5 * (apar + aper), energy=out["energy"] * Lg,
        pressure=out["pressure"] * gamma / L, tier="mesh", reason=ex.distrust or "requested",
        converged=bool(tol is None or ex.error <= tol) and ex.distrust is None,
        iterations=int(sum(extra["newton_iterations"])), error_estimate=ex.error,
        wall_time=time.perf_counter() - t0, profile=profile, mesh=(fin.X * L, fin.T.copy()),
        base_diameter_parallel=out["base_diameter_parallel"] * L,
        base_diameter_perpendicular=out["base_diameter_perpendicular"] * L,
        contact_angle_parallel=apar, contact_angle_perpendicular=aper,
        aspect_ratio=out["base_diameter_parallel"] / out["base_diameter_perpendicular"],
        extra=extra)


def solve_problem(problem: MeshProblem, tol: float | None, *, rings: int | None = None,
                  extrapolate: bool = True, n1: int | None = None,
                  known: dict | None = None, other_start: bool = True,
                  near=None) -> DropResult:
    """Solve a substrate model's problem to ``tol`` [-] and return its DropResult
    (``tol`` None, with ``rings``: no tolerance asked, the result counts as converged).

    The levels start from the preferred profile (:meth:`.problem.MeshProblem.start_kinds`)
    and, if Newton fails from it, from the other one (``other_start=False``: not; for a
    caller with a fallback of its own). ``rings`` fixes the middle ring
    count (no refinement); ``n1`` overrides the first try's middle ring count (a model's
    own resolution floor) while still refining to ``tol``. ``known`` (start kind -> ring
    count -> level, filled as levels are solved): a caller that solves the problem again
    from the same first ring count, refining further, passes the same dict, and the levels
    solved already are taken as they are (:func:`solve_levels`). ``near``: levels of a
    nearby problem that start the unseeded levels (:func:`solve_levels`).

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> from mixwet.wetting.mesh.wall import uniform_wall
    >>> pb = MeshProblem(Scene(volume=1.0, surface_tension=1.0, contact_angle=90.0),
    ...                  uniform_wall(0.0), 90.0, isotropic=True)
    >>> r = solve_problem(pb, 1e-3)
    >>> abs(r.base_radius / (3 / (2 * math.pi)) ** (1 / 3) - 1) < 1e-3   # hemisphere
    True
    """
    t0 = time.perf_counter()
    if tol is None and rings is None:
        raise InputError("tol", None, "a relative error in (0, 1) when rings is not given")
    n1 = first_rings(tol, rings, extrapolate, problem) if n1 is None else int(n1)
    loop_tol = math.inf if tol is None else tol
    kinds = problem.start_kinds() if other_start else problem.start_kinds()[:1]
    for i, k in enumerate(kinds):
        # the preferred start, then the other one if Newton fails from it
        started = problem.started(k)
        try:
            levels, ex = solve_levels(started, loop_tol, n1, fixed=rings is not None,
                                      extrapolate=extrapolate,
                                      known=None if known is None else known.setdefault(k, {}),
                                      near=near)
        except ConvergenceError:
            if i == len(kinds) - 1:
                raise
            continue
        return mesh_result(started, levels, ex, extrapolate, t0, tol)
