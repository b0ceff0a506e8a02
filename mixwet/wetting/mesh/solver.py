"""solve_mesh: the triangulated-surface tier.

Pipeline: scale the scene (length V^(1/3), tension gamma_lv) -> build ring meshes on the
spherical cap at two or three resolutions n0 = n1/2, n1, n2 = 2 n1 -> Newton-KKT minimum
at exact volume on each (the coarser solution seeds the finer) -> quality maintenance of
levels the solution has deformed (:mod:`.maintenance`) -> measure -> Richardson
extrapolation of every scalar output with the h^2 law of linear elements -> error
estimate from the change of the extrapolated value between level pairs.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..._validate import choice, in_range
from ...errors import ConvergenceError, InputError
from ..result import DropResult
from ..substrate import Flat, Grooved, Striped
from .build import build_from_profile, cap_profile, cap_table, profile_table
from .maintenance import maintain_quality
from .measure import footprint_and_angles, mesh_quality
from .newton import DropProblem, minimise
from .richardson import check_asymptotic, estimate, extrapolate_levels, next_rings, plan_rings, rings_for_tol
from .wall import striped_wall, uniform_wall

__all__ = ["solve_mesh", "rings_for_tol"]

def _young_cos(scene):
    return math.cos(math.radians(float(scene.contact_angle)))


def _wall_and_start(scene, L, delta):
    """Dimensionless wall field and the starting cap angle [deg]."""
    sub = scene.substrate
    cb = _young_cos(scene)
    if isinstance(sub, Flat) or (isinstance(sub, Grooved) and sub.depth == 0.0):
        return uniform_wall(-cb), float(scene.contact_angle), {}
    if isinstance(sub, Striped):
        cs = math.cos(math.radians(sub.contact_angle))
        narrow = min(sub.width, sub.period - sub.width)
        d = 0.1 * narrow if delta is None else float(in_range("delta", delta, 0, None,
                                                                lo_open=True, unit="m"))
        f = sub.stripe_fraction
        c_eff = f * cs + (1 - f) * cb  # Cassie average: a start near the answer
        wall = striped_wall(-cb, -cs, sub.period / L, sub.width / L, sub.offset / L, d / L)
        return wall, math.degrees(math.acos(c_eff)), {"stripe_smoothing_m": d,
                                                       "y0": sub.offset / L}
    raise InputError("substrate", sub, "Flat or Striped here (grooved substrates go through "
                     "solve_mesh and the effective model; Evolver export takes Flat or Striped)")


# public name for the Evolver export (mixwet.io.evolver), until the wall terms move to
# the mesh problem a substrate builds
wall_and_start = _wall_and_start


def _start_profile(theta0, bond, kind):
    """Dense (r, z) profile from the apex for the initial mesh: the spherical cap, or the
    axisymmetric Young-Laplace drop at the same Bond number (scaled units, V = 1)."""
    if kind == "cap" or bond == 0:
        r, z, _ = cap_profile(theta0, 1.0)
        return r, z
    from ..axisym import solve_axisym
    from ..scene import Scene

    res = solve_axisym(Scene(volume=1.0, surface_tension=1.0, contact_angle=theta0,
                             density=bond, gravity=1.0), tol=1e-10, n_profile=4001)
    prof = np.asarray(res.profile)[::-1]
    return prof[:, 0], prof[:, 1]


def _level(scene_d, n, theta0, seeds=(), force=False, coarse=None):
    """Solve one resolution; returns a dict of raw measurements and the mesh.

    ``seeds`` are up to two coarser solutions (s, uv), coarsest first. One seed starts
    Newton from its interpolant; two give the h^2-law prediction (5 s1 - s0) / 4 of the
    next level (s = s_inf + C h^2 with h halving each level). On explicit grooves
    ``coarse`` (the next coarser level's solution) replaces them: the mesh is laid on its
    solved surface (:mod:`.substrates.remesh`).
    """
    r, z = scene_d["profile"]
    if scene_d.get("line_factor", 1.0) > 1.0:   # explicit grooves on wide drops
        from .substrates.graded import build_graded, grading_eps

        m = build_graded(r, z, n, grading_eps(r, z, n, scene_d["line_factor"]))
    else:
        m = build_from_profile(r, z, n, table=scene_d.get("table"),
                               stretch=scene_d.get("stretch", 1.0))
    if scene_d.get("y0"):   # centre the drop on a stripe: the symmetric position
        m.X[:, 1] += scene_d["y0"]
    groove = scene_d.get("groove")
    X0, D0 = m.X, m.D
    if groove is not None and coarse is not None:
        from .substrates.grooves import remeshed_start

        X0, D0 = remeshed_start(m, coarse, groove, dict(scene_d["state"], rings=n))
        seeds = ()
    elif groove is not None:
        from .substrates.grooves import laid_on

        X0 = laid_on(m, groove)
    prob = DropProblem(X0, D0, m.T, m.line, scene_d["bond"], scene_d["wall"], 1.0,
                       groove=groove)
    s0 = None
    ss = [_interp_rings(uv, sv, m.uv) for sv, uv in seeds]
    if len(ss) == 1:
        s0 = ss[0]
    elif len(ss) >= 2:
        s0 = (5 * ss[-1] - ss[-2]) / 4
    state = {"rings": n, "vertices": len(m.X), **scene_d["state"]}
    maxiter = scene_d["maxiter"]
    if groove is not None:
        from .substrates.grooves import newton_budget

        maxiter = newton_budget(maxiter, coarse is not None, len(X0))
    if groove is not None and coarse is None and scene_d.get("line_factor", 1.0) > 1.0:
        from .substrates.grooves import laid_on, solve_by_depth_continuation

        prob, s, p, info = solve_by_depth_continuation(
            lambda g: DropProblem(laid_on(m, g), D0, m.T, m.line, scene_d["bond"], g.area, 1.0,
                                  groove=g), groove,
            dict(gtol=scene_d["gtol"], maxiter=maxiter, state=state))
    else:
        s, p, info = minimise(prob, s0, gtol=scene_d["gtol"], maxiter=maxiter, state=state)
    seed = s      # finer levels are seeded from the level as built (its uv, its s)
    q = mesh_quality(prob.positions(s), m.T, prob.D)
    if groove is None:
        prob, m, s, p, info, maint = maintain_quality(
            prob, m, s, p, info,
            lambda X0, D, T: DropProblem(X0, D, T, m.line, scene_d["bond"], scene_d["wall"],
                                         1.0),
            lambda pr, s_: minimise(pr, s_, gtol=scene_d["gtol"], maxiter=maxiter,
                                    state=state), force=force, before=q)
    else:
        # explicit grooves rebuild every finer level on the coarser solution instead
        # (substrates.remesh); their family is not the ring family, so nothing to keep
        from .substrates.grooves import no_maintenance

        maint = no_maintenance(q)
    X = prob.positions(s)
    if maint["rebuilt"]:
        q = mesh_quality(X, m.T, prob.D)
    if q["inverted"] or q["min_quality"] < 1e-3:
        raise ConvergenceError("mesh minimiser produced an invalid mesh", info["iterations"],
                               info["residual"], dict(state, quality=q, s=s))
    parts = prob.parts(s)
    ring = np.repeat(np.arange(n + 1), np.diff(m.ring_start))
    dpar, dper, apar, aper, _ = footprint_and_angles(X, m.T, m.line, ring, n,
                                                     local=not scene_d["isotropic"])
    vals = {"base_diameter_parallel": dpar, "base_diameter_perpendicular": dper,
            "contact_angle_parallel": apar, "contact_angle_perpendicular": aper,
            "height": float(X[:, 2].max()), "lv_area": parts["A"], "contact_area": parts["Asl"],
            "energy": parts["E"], "pressure": p, "volume": parts["V"]}
    # remeshed groove levels are not a self-similar family: h^2 error estimate
    hexa = bool(np.all(np.diff(m.ring_start)[1:] == 6 * np.arange(1, n + 1))) \
        and not maint["rebuilt"] and groove is None
    return dict(vals=vals, X=X, T=m.T, s=seed, uv=m.uv, line=m.line, info=info, quality=q,
                ring=ring, hex=hexa, maintenance=maint, n=n)


def _interp_rings(uv_c, s_c, uv_f):
    """Interpolate move amplitudes from a coarse ring mesh to the parametric points uv_f:
    periodic-linear in phi along each coarse ring, linear in the ring coordinate between."""
    u_c = np.hypot(uv_c[:, 0], uv_c[:, 1])
    ph_c = np.arctan2(uv_c[:, 1], uv_c[:, 0])
    rings = np.unique(np.round(u_c, 12))
    u_f = np.hypot(uv_f[:, 0], uv_f[:, 1])
    ph_f = np.arctan2(uv_f[:, 1], uv_f[:, 0])
    vals = np.empty((len(rings), len(uv_f)))
    for i, u in enumerate(rings):  # one np.interp per coarse ring
        sel = np.abs(u_c - u) < 1e-9
        if sel.sum() == 1:
            vals[i] = s_c[sel][0]
        else:
            o = np.argsort(ph_c[sel])
            vals[i] = np.interp(ph_f, ph_c[sel][o], s_c[sel][o], period=2 * np.pi)
    k = np.clip(np.searchsorted(rings, u_f) - 1, 0, len(rings) - 2)
    t = (u_f - rings[k]) / (rings[k + 1] - rings[k])
    idx = np.arange(len(uv_f))
    return (1 - t) * vals[k, idx] + t * vals[k + 1, idx]


def _groove_rings(scene, n1, delta=None):
    """(n1, line factor) meeting the explicit groove model's resolution floor
    (:func:`.substrates.grooves.explicit_resolution`)."""
    from .substrates.grooves import explicit_resolution

    return explicit_resolution(scene, n1, delta)


def solve_mesh(scene, tol: float | None = None, *, rings: int | None = None, extrapolate: bool = True,
               delta: float | None = None, gtol: float = 1e-10, maxiter: int = 60,
               grooves: str = "auto", _wall=None) -> DropResult:
    """Equilibrium drop by energy minimisation on a triangulated surface.

    Minimises E = gamma_lv A_lv + int (gamma_sl - gamma_sv) dA + rho g int z dV over the
    vertex positions at exact volume (Newton on the KKT system, the pressure is the
    Lagrange multiplier), on meshes of n/2, n and 2n rings built on the spherical cap,
    and extrapolates the outputs to zero mesh size (Richardson, h^2).

    Parameters
    ----------
    scene : Scene
        A scalar scene (flat, striped or grooved substrate).
    tol : float, optional
        Target relative error of the geometric outputs [-]; chooses the resolution
        (default 1e-4). With ``rings`` it only decides ``converged`` (estimate <= tol);
        ``rings`` without ``tol`` asks for no tolerance, and ``converged`` is then True.
    rings : int, optional
        Ring count n1 of the middle mesh (the contact line has 6 n1 vertices when the
        contact angle is below about 100 deg), even, >= 4.
    extrapolate : bool
        Richardson-extrapolate over the resolutions (default). If False, one mesh of
        ``rings`` rings is solved and the error estimate comes from a half-resolution
        solve.
    delta : float, optional
        Smoothing width of stripe edges and groove-edge pinning lines [m]; default a
        tenth of the narrower stripe. On explicit rectangular grooves the width over which
        a ridge flank rises (and the Cassie stripe edges), default 0.4 min(ridge, gap).
    gtol : float
        Relative projected-gradient norm that counts as the discrete minimum [-].
    maxiter : int
        Newton iterations per resolution.
    grooves : {"auto", "explicit", "effective"}
        Grooved substrates: "explicit" resolves the grooves (sinusoids: contact line on
        z = f(y), :mod:`mixwet.wetting.mesh.substrates.grooves`; rectangular ridges: the
        Wenzel or Cassie state, :mod:`mixwet.wetting.mesh.substrates.rectangular`);
        "effective" is the anisotropic model for drops much wider than the pitch
        (:mod:`mixwet.wetting.mesh.substrates.effective`); "auto" takes explicit for
        drops of base radius up to 100 pitches (sinusoids) or 10 pitches (rectangular),
        falling back to effective where both apply and the explicit solve fails
        (``extra["explicit_failure"]`` then says why); ``extra["auto"]`` records the
        choice and its margin (:func:`.substrates.grooves.auto_choice`).

    Returns
    -------
    DropResult
        tier "mesh"; lengths [m], energy [J], pressure [Pa], angles [deg]; ``mesh`` is
        ``(vertices [m], triangles)`` of the finest mesh; ``profile`` (flat substrates)
        the ring-averaged (r, z) [m] from the contact line to the apex; ``extra`` holds
        the per-level values, the contact line ``contact_line`` (m, 3) [m], the mesh
        quality, ``mesh_maintenance`` (per level: rebuilt or not, edge flips, min quality and
        angle before / after, see :func:`.maintenance.maintain_quality`) and the Newton residual
        history.

    Raises
    ------
    InputError
        Bad options or a batch scene.
    ConvergenceError
        Newton did not reach ``gtol``; carries iterations, residual and the state.

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> r = solve_mesh(Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0), tol=1e-3)
    >>> abs(r.base_radius / 0.9974575453 - 1) < 1e-3   # exact cap, surface-evolver.md
    True
    """
    t0 = time.perf_counter()
    if scene.is_batch:
        raise InputError("scene", "batch scene", "a scalar scene (solve_mesh solves one drop)")
    if scene.spreads:
        raise InputError("scene.spreads", True, "a partially wetting scene (finite angle)")
    tol_asked = tol is not None or rings is None
    tol = float(in_range("tol", 1e-4 if tol is None else tol, 0, 1, lo_open=True,
                         hi_open=True))
    grooves = choice("grooves", grooves, ["auto", "explicit", "effective"])
    if rings is not None:
        if int(rings) != rings or rings < 4 or rings % 2:
            raise InputError("rings", rings, "an even integer >= 4")
        n1 = int(rings)
    else:
        n1 = plan_rings(tol, float(scene.contact_angle), float(scene.bond_number),
                        _substrate_kind(scene, _wall),
                        getattr(scene.substrate, "period", 0.0) / float(scene.volume) ** (1 / 3)
                        ) if extrapolate else max(4, 2 * math.ceil(math.sqrt(0.25 / tol) / 2))
    L = float(scene.volume) ** (1.0 / 3.0)
    gamma = float(scene.surface_tension)
    groove, line_factor = None, 1.0
    if isinstance(scene.substrate, Grooved) and scene.substrate.depth > 0 and _wall is None:
        if grooves == "auto":
            # the choice and its margin (distance of the base radius from the explicit
            # model's limit) go into extra["auto"]; where both models apply, auto falls back
            # to the effective one if the explicit one cannot solve the scene (and says why)
            from .substrates.grooves import auto_choice, effective_applies

            choice_ = auto_choice(scene)
            kw = dict(rings=rings, extrapolate=extrapolate, delta=delta, gtol=gtol,
                      maxiter=maxiter)
            tol = tol if tol_asked else None
            more = {}
            if choice_["mode"] == "explicit" and effective_applies(scene):
                try:
                    r = solve_mesh(scene, tol, grooves="explicit", **kw)
                except ConvergenceError as e:
                    r = solve_mesh(scene, tol, grooves="effective", **kw)
                    more["explicit_failure"] = str(e)
            else:
                r = solve_mesh(scene, tol, grooves=choice_["mode"], **kw)
            return r.replace(extra=dict(r.extra, auto=choice_, **more),
                             wall_time=time.perf_counter() - t0)
    if isinstance(scene.substrate, Grooved) and scene.substrate.depth > 0 and _wall is None \
            and grooves == "explicit":
        from .substrates.grooves import explicit_setup

        groove, _wall = explicit_setup(scene, L, delta)
        if rings is None:
            n1, line_factor = _groove_rings(scene, n1, delta)
            _wall[2]["line_factor"] = line_factor   # > 1: mesh graded towards the line
    if isinstance(scene.substrate, Grooved) and scene.substrate.depth > 0 and _wall is None:
        from .substrates.effective import solve_grooved_effective

        def inner(sc, t, wall_override, **kw):
            return solve_mesh(sc, t, _wall=wall_override, **kw)

        r = solve_grooved_effective(scene, tol, inner, rings=rings, extrapolate=extrapolate,
                                    gtol=gtol, maxiter=maxiter)
        return r.replace(wall_time=time.perf_counter() - t0)
    wall, theta0, wextra = _wall_and_start(scene, L, delta) if _wall is None else _wall
    scene_d = {"bond": float(scene.bond_number), "wall": wall, "gtol": gtol, "groove": groove,
               "y0": wextra.get("y0", 0.0),
               "isotropic": isinstance(scene.substrate, Flat) or (
                   isinstance(scene.substrate, Grooved) and scene.substrate.depth == 0.0),
               "maxiter": int(maxiter), "line_factor": line_factor,
               "stretch": float(wextra.get("start_stretch", 1.0)),
               "state": {"scene": scene, "volume": float(scene.volume)}}
    bond = scene_d["bond"]
    kind = "axisym" if (bond > 2.0 or theta0 > 150.0) else "cap"
    kinds = [kind] if bond == 0 else [kind, "cap" if kind == "axisym" else "axisym"]
    if groove is not None:   # explicit grooves: the levels after the first start from the
        kinds = kinds[:1]    # coarser solution, so another cap start rarely helps: fail fast
    for i, k in enumerate(kinds):
        # the preferred start, then the other one if Newton fails from it
        scene_d["profile"] = _start_profile(theta0, bond, k)
        scene_d["table"] = (cap_table(theta0) if (k == "cap" or bond == 0)
                            else profile_table(*scene_d["profile"]))
        try:
            return _solve_levels(scene, scene_d, tol, n1, rings, extrapolate, theta0, L, gamma,
                                 wextra, t0, tol_asked)
        except ConvergenceError:
            if i == len(kinds) - 1:
                raise


def _one_family(sols, levels, scene_d, theta0):
    """If the quality maintenance rebuilt one level's mesh, rebuild the others' as well:
    Richardson extrapolation needs one mesh family (the h^2 coefficient of a rebuilt mesh
    is not that of the ring mesh it came from)."""
    if not any(sols[n]["maintenance"]["rebuilt"] for n in levels):
        return
    for i, n in enumerate(levels):
        if not sols[n]["maintenance"]["rebuilt"]:
            prev = [(sols[k]["s"], sols[k]["uv"]) for k in levels[max(0, i - 2):i] if k >= 6]
            sols[n] = _level(scene_d, n, theta0, prev, force=True)


def _substrate_kind(scene, wall_override):
    """"flat", "striped" or "grooved": which calibrated resolution law applies."""
    sub = scene.substrate
    if wall_override is None and (isinstance(sub, Flat) or (isinstance(sub, Grooved)
                                                            and sub.depth == 0.0)):
        return "flat"
    if wall_override is None and isinstance(sub, Striped):
        return "striped"
    return "grooved"


def _solve_levels(scene, scene_d, tol, n1, rings, extrapolate, theta0, L, gamma, wextra, t0,
                  tol_asked=True):
    max_rings = 256
    sols = {}
    while True:
        levels = [max(2, n1 // 2), n1, 2 * n1] if extrapolate else [max(2, n1 // 2), n1]
        for i, n in enumerate(levels):
            if n not in sols:
                # seeds from levels of >= 6 rings only: coarser interpolants are rougher
                # than the cap itself (measured: Newton needs more steps from them)
                prev = [(sols[k]["s"], sols[k]["uv"]) for k in levels[max(0, i - 2):i] if k >= 6]
                coarse = None
                if scene_d.get("groove") is not None:   # the next coarser solved level
                    coarse = max((sols[k] for k in sols if k < n), key=lambda d: d["n"],
                                 default=None)
                sols[n] = _level(scene_d, n, theta0, prev, coarse=coarse)
        if scene_d.get("groove") is None:
            _one_family(sols, levels, scene_d, theta0)
        lv = [sols[n] for n in levels]
        spoke = () if scene_d["isotropic"] or not all(s.get("hex", False) for s in lv) else (
            "base_diameter_parallel",)
        keys, best, err_vec, raw = extrapolate_levels(lv, levels, extrapolate, spoke)
        if scene_d.get("groove") is not None or isinstance(scene.substrate, Striped):
            # lines pinned at groove or stripe edges: levels need not converge like h^2
            from .substrates.grooves import observed_order_error

            err_vec = observed_order_error(raw, err_vec, keys, skip=spoke,
                                           below=math.inf if scene_d.get("groove") is not None
                                           else 1.5)
        err = estimate(keys, best, err_vec)
        if err <= tol or rings is not None:
            break
        n_new = next_rings(n1, err, tol, float(scene.contact_angle), float(scene.bond_number),
                           _substrate_kind(scene, None))
        if 2 * n_new > max_rings:
            raise ConvergenceError(f"mesh error estimate {err:.2g} above tol = {tol:g} at the "
                                   f"finest allowed resolution ({max_rings} rings)", len(levels),
                                   err, {"scene": scene, "levels": levels})
        n1 = n_new
    sols = [sols[n] for n in levels]
    check_asymptotic(keys, best, raw, err, levels, scene)
    out = {k: float(v) for k, v in zip(keys, best, strict=True)}
    out["volume"] = float(raw[-1][keys.index("volume")])     # exact to round-off on every mesh
    dmean = 0.5 * (out["base_diameter_parallel"] + out["base_diameter_perpendicular"])
    fin = sols[-1]
    Lg = gamma * L * L
    extra = {
        "levels": levels,
        "vertices": [len(s["X"]) for s in sols],
        "raw": {k: [float(v) for v in raw[:, i]] for i, k in enumerate(keys)},
        "residuals": [s["info"]["residual"] for s in sols],
        "newton_iterations": [s["info"]["iterations"] for s in sols],
        "fallback_steps": sum(s["info"]["fallbacks"] for s in sols),
        "factorisations": [s["info"].get("factorisations", 0) for s in sols],
        "residual_history": [s["info"]["history"] for s in sols],
        "quality": fin["quality"],
        "mesh_maintenance": [s["maintenance"] for s in sols],
        "contact_line": fin["X"][fin["line"]] * L,
        "volume_error": float(abs(raw[-1][keys.index("volume")] - 1.0)),
        "extrapolated": bool(extrapolate),
        **wextra,
    }
    if "continuation" in sols[0]["info"]:
        # depth continuation of the first groove level: the steps and the fewest Newton
        # iterations any step left unused (the margin by which the level converged)
        extra["continuation"] = sols[0]["info"]["continuation"]
        extra["continuation_margin"] = sols[0]["info"]["continuation_margin"]
    apar, aper = out["contact_angle_parallel"], out["contact_angle_perpendicular"]
    profile = None
    if scene_d["isotropic"]:
        # ring-averaged (r, z) of the finest mesh, contact line to apex, as the other tiers
        X, ring = fin["X"], fin["ring"]
        cnt = np.bincount(ring)
        rr = np.bincount(ring, weights=np.hypot(X[:, 0], X[:, 1])) / cnt
        zz = np.bincount(ring, weights=X[:, 2]) / cnt
        profile = np.stack([rr[::-1], zz[::-1]], 1) * L
    return DropResult(
        base_radius=0.5 * dmean * L, base_diameter=dmean * L,
        contact_area=out["contact_area"] * L * L, height=out["height"] * L,
        lv_area=out["lv_area"] * L * L, volume=out["volume"] * L ** 3,
        contact_angle=0.5 * (apar + aper), energy=out["energy"] * Lg,
        pressure=out["pressure"] * gamma / L, tier="mesh", reason="requested",
        converged=bool(err <= tol or not tol_asked), iterations=int(sum(extra["newton_iterations"])),
        error_estimate=err,
        wall_time=time.perf_counter() - t0, profile=profile, mesh=(fin["X"] * L, fin["T"].copy()),
        base_diameter_parallel=out["base_diameter_parallel"] * L,
        base_diameter_perpendicular=out["base_diameter_perpendicular"] * L,
        contact_angle_parallel=apar, contact_angle_perpendicular=aper,
        aspect_ratio=out["base_diameter_parallel"] / out["base_diameter_perpendicular"],
        extra=extra)
