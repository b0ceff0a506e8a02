"""Numerical-stability grid: every solver tier over contact angle, Bond number, volume and
substrate parameters, recording what happened at each point.

Each case ends in exactly one of these outcomes:

* ``converged``: the tier met its tolerance; every field of the result is finite.
* ``flagged``: the tier returned ``converged=False`` (e.g. a requested cap that neglects too
  much gravity); honest, not a failure.
* ``ConvergenceError``: the tier raised :class:`mixwet.errors.ConvergenceError`; the case
  records its iterations, residual and whether it carried a non-empty ``state``.
* ``rejected``: the scene is outside the tier's domain and the tier raised
  :class:`mixwet.errors.InputError` naming the parameter (e.g. no Wenzel angle).
* ``NaN``: a result with a non-finite field with a non-finite field. A failure (a bug).
* ``exception``: any other exception. A failure (a bug).

The error of each case is measured against a reference of the same scene: the axisymmetric
tier at ``tol = 1e-10`` for flat substrates (exact for rho g = 0, where it must equal the
closed-form cap). Striped and grooved scenes have no closed-form reference; they are solved
again at a finer resolution (at least twice the rings, the same groove model: see
:func:`_against_finer`), and the error column is the change (marked ``finer solve``). Each such case records
whether its own estimate bounded that change (``estimate_held``), which the summary counts.

:func:`seed_cases` adds the seed's grooved scene: a 9 uL drop of methanol + ethanol (0 to
100 %, tension and density from mixwet's property layer at 298.15 K) on the catalogue's
``grooved-polycarbonate`` at Young angles 20 to 90 deg.

:func:`run_grid` runs the grid, :func:`summary_table` renders the per-tier Markdown table
that both the benchmark report and ``tests/stress`` use.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field

__all__ = ["Case", "grid_scene", "grid_cases", "seed_cases", "run_case", "run_grid", "summarize", "summary_table", "OUTCOMES"]

OUTCOMES = ("converged", "flagged", "ConvergenceError", "rejected", "NaN", "exception")
FAILURES = ("NaN", "exception")

GAMMA = 0.072   # liquid-vapour tension [N/m] (water-like)
RHO = 1000.0    # density [kg/m^3]
_FIELDS = ("base_radius", "base_diameter", "contact_area", "height", "lv_area", "volume",
           "contact_angle", "energy", "pressure", "error_estimate", "wall_time")


@dataclass
class Case:
    """One point of the grid and what the tier did there.

    Attributes
    ----------
    tier : str
        ``"cap"``, ``"axisym"`` or ``"mesh"``.
    theta : float
        Young contact angle [deg].
    bond : float
        Bond number rho g V^(2/3) / gamma [-].
    volume : float
        Drop volume [m^3].
    substrate : str
        ``"flat"`` or a description of the striped/grooved substrate and its parameters.
    tol : float
        Tolerance asked of the tier [-].
    outcome : str
        One of :data:`OUTCOMES`.
    iterations : int
        Solver iterations (from the result or from the ConvergenceError).
    error : float or None
        Relative error against the reference (max over base diameter and height) [-];
        None where there is no reference and no estimate.
    error_kind : str
        ``"reference"``, ``"estimate"`` or ``""``.
    seconds : float
        Wall time of the solve [s].
    message : str
        The error message for ConvergenceError / rejected / exception outcomes.
    has_state : bool
        For ConvergenceError: whether the exception carried a non-empty state.
    estimate : float or None
        The tier's own error estimate [-].
    estimate_held : bool or None
        Whether the estimate bounded the change to the finer solve (patterned substrates;
        None where there was none).
    """

    tier: str
    theta: float
    bond: float
    volume: float
    substrate: str = "flat"
    tol: float = 1e-6
    outcome: str = ""
    iterations: int = 0
    error: float | None = None
    error_kind: str = ""
    seconds: float = 0.0
    message: str = ""
    has_state: bool = False
    estimate: float | None = None
    estimate_held: bool | None = None
    _sub: object = field(default=None, repr=False)
    _scene: object = field(default=None, repr=False)

    def as_row(self) -> dict:
        d = asdict(self)
        d.pop("_sub")
        d.pop("_scene")
        return d


def grid_scene(theta, bond, V, sub=None):
    """The grid's scene: a water-like drop (GAMMA, RHO) of volume ``V`` [m^3], Young angle
    ``theta`` [deg] and Bond number ``bond`` [-] (gravity set to match), on ``sub`` (flat
    if None). The scene builder of the stability tests (tests/stress, tests/mesh).

    Examples
    --------
    >>> sc = grid_scene(60.0, 1.0, 1e-9)
    >>> round(float(sc.bond_number), 12)
    1.0
    """
    from ..wetting.scene import Scene

    g = bond * GAMMA / (RHO * V ** (2.0 / 3.0))
    kw = {} if sub is None else {"substrate": sub}
    return Scene(volume=V, surface_tension=GAMMA, contact_angle=theta, density=RHO, gravity=g, **kw)


def grid_cases(size: str = "small") -> list[Case]:
    """The grid of cases.

    Parameters
    ----------
    size : str
        ``"small"`` (the test suite and ``mixwet bench --quick``, ~10 s on one core) or
        ``"full"`` (the full report).

    Returns
    -------
    list of Case
        Cases not yet run.

    Examples
    --------
    >>> cs = grid_cases("small")
    >>> sorted({c.tier for c in cs})
    ['axisym', 'cap', 'mesh']
    """
    from ..wetting.substrate import Grooved, Striped

    if size not in ("small", "full"):
        raise ValueError(f"size must be 'small' or 'full', not {size!r}")
    full = size == "full"
    th_exact = (0.5, 5.0, 30.0, 60.0, 90.0, 120.0, 150.0, 179.5) if full else (0.5, 30.0, 90.0, 150.0, 179.5)
    bo_exact = (0.0, 1e-3, 0.1, 1.0, 10.0, 100.0) if full else (0.0, 0.01, 1.0, 100.0)
    vols = (1e-15, 1e-12, 1e-9, 1e-6) if full else (1e-15, 1e-9, 1e-6)
    cases = []
    for V in vols:
        for bo in bo_exact:
            for th in th_exact:
                cases.append(Case("cap", th, bo, V, tol=1e-6))
                cases.append(Case("axisym", th, bo, V, tol=1e-6))
    th_mesh = (20.0, 60.0, 90.0, 120.0, 150.0) if full else (20.0, 60.0, 120.0)
    bo_mesh = (0.0, 1.0, 5.0) if full else (0.0, 1.0)
    v_mesh = (1e-12, 1e-9) if full else (1e-9,)
    tol_mesh = 1e-3 if full else 1e-2
    for V in v_mesh:
        for bo in bo_mesh:
            for th in th_mesh:
                cases.append(Case("mesh", th, bo, V, tol=tol_mesh))
    # substrate parameters: stripes (angle contrast, width fraction), grooves (depth / pitch)
    L = 1e-3  # ~ drop size of 1 uL [m]
    stripes = [(75.0, 0.5), (120.0, 0.5), (75.0, 0.2)] if full else [(75.0, 0.5), (120.0, 0.3)]
    for ang, frac in stripes:
        sub = Striped(period=0.5 * L, width=frac * 0.5 * L, contact_angle=ang)
        cases.append(Case("mesh", 60.0, 1.0, 1e-9, f"striped(angle={ang:g}, width/period={frac:g})",
                          tol_mesh, _sub=sub))
    # drops ~4 grooves wide: all solved by the explicit model (the deep sinusoid used to stall,
    # the rectangular ridges had no model this narrow); depth/pitch 0.3 (full grid) is where
    # liquid fingers along the valleys and the ring mesh gives up with a ConvergenceError
    grooves = [(0.05, "sinusoidal"), (0.2, "sinusoidal"), (0.1, "rectangular")]
    if full:
        grooves.append((0.3, "sinusoidal"))
    for depth, prof in grooves:
        kw = {"ridge_width": 0.25 * L} if prof == "rectangular" else {}
        sub = Grooved(pitch=0.5 * L, depth=depth * 0.5 * L, profile=prof, **kw)
        cases.append(Case("mesh", 60.0, 1.0, 1e-9, f"grooved({prof}, depth/pitch={depth:g})",
                          tol_mesh, _sub=sub))
    return cases


def seed_cases(size: str = "small") -> list[Case]:
    """The seed's grooved scene: 9 uL of methanol + ethanol on ``grooved-polycarbonate``.

    Tension and density from :func:`mixwet.scenes.scene_from_mixture` (ideal mixing,
    298.15 K, methanol mole fraction ``x``); the Young angle is the grid's parameter
    (20 to 90 deg), replacing the property layer's estimate. ``"small"``: two cases
    (ethanol at 20 deg, where the grooves wick, and methanol at 70 deg: the effective
    model; 46 s with the finer solve); ``"full"``: x = 0, 0.5, 1 at 20, 45, 70, 90 deg.
    Cases run at the mesh tier's default tol 1e-3. Measured (full, 188 s): 20 deg wicks
    (r cos theta_Y = 1.175); 45 deg converged, estimate 9.1e-5 against a change of 2.9e-5
    to the finer solve; 70 and 90 deg converged=False, estimates 3.0e-2 and 2.0e-2 (the
    pinning edge uncertain by whole grooves) against changes of 1.1-1.3e-2. The estimate
    bounded the change in 9 of 9 cases.
    """
    from ..scenes import scene_from_mixture
    from ..wetting.scene import Scene

    if size not in ("small", "full"):
        raise ValueError(f"size must be 'small' or 'full', not {size!r}")
    pts = ([(0.0, 20.0), (1.0, 70.0)] if size == "small" else
           [(x, th) for x in (0.0, 0.5, 1.0) for th in (20.0, 45.0, 70.0, 90.0)])
    cases = []
    for x, th in pts:
        m = scene_from_mixture("methanol-ethanol", x, 298.15, "grooved-polycarbonate",
                               volume=9e-9)
        # the angle is the grid's: a scene of its own (the mixture's may be a spreading one)
        sc = Scene(volume=9e-9, surface_tension=float(m.surface_tension), contact_angle=th,
                   density=float(m.density), gravity=float(m.gravity), substrate=m.substrate)
        cases.append(Case("mesh", th, float(sc.bond_number), 9e-9,
                          f"seed grooved(grooved-polycarbonate, x_methanol={x:g})", 1e-3,
                          _sub=sc.substrate, _scene=sc))
    return cases


_REF_CACHE: dict = {}


def _reference(theta, bond, V):
    from ..wetting.axisym import solve_axisym

    key = (theta, bond, V)
    if key not in _REF_CACHE:
        _REF_CACHE[key] = solve_axisym(grid_scene(theta, bond, V), tol=1e-10)
    return _REF_CACHE[key]


def _finite(r) -> bool:
    return all(math.isfinite(getattr(r, k)) for k in _FIELDS)


def run_case(case: Case) -> Case:
    """Run one case in place and return it (see the module docstring for the outcomes)."""
    from ..errors import ConvergenceError, InputError
    from ..wetting.solve import solve

    t0 = time.perf_counter()
    scene = case._scene if case._scene is not None else grid_scene(case.theta, case.bond,
                                                                    case.volume, case._sub)
    try:
        r = solve(scene, method=case.tier, tol=case.tol)
    except ConvergenceError as e:
        case.seconds = time.perf_counter() - t0
        case.outcome, case.iterations, case.message = "ConvergenceError", int(e.iterations), str(e)
        case.has_state = bool(e.state)
        return case
    except InputError as e:
        case.seconds = time.perf_counter() - t0
        case.outcome, case.message = "rejected", str(e)
        return case
    except Exception as e:  # noqa: BLE001 -- recorded as a failure, that is the point
        case.seconds = time.perf_counter() - t0
        case.outcome, case.message = "exception", f"{type(e).__name__}: {e}"
        return case
    case.seconds = time.perf_counter() - t0
    case.iterations = int(r.iterations)
    if getattr(r, "spreads", False):
        # complete wetting (e.g. grooves that wick): infinite base by design, nothing to refine
        case.outcome, case.estimate = ("converged" if r.converged else "flagged"), 0.0
        case.message = r.reason
        return case
    if not _finite(r):
        case.outcome = "NaN"
        bad = [k for k in _FIELDS if not math.isfinite(getattr(r, k))]
        case.message = "non-finite fields: " + ", ".join(bad)
        return case
    case.outcome = "converged" if r.converged else "flagged"
    case.estimate = float(r.error_estimate)
    if case._sub is None:
        ref = _reference(case.theta, case.bond, case.volume)
        case.error = max(abs(r.base_diameter / ref.base_diameter - 1.0), abs(r.height / ref.height - 1.0))
        case.error_kind = "reference"
    else:
        _against_finer(case, scene, r)
    return case


# outputs compared with the finer solve (geometric outputs the mesh estimate covers)
_FINER_KEYS = ("base_diameter_parallel", "base_diameter_perpendicular", "height")


def _against_finer(case, scene, r):
    """Solve a patterned scene again at a finer resolution (same groove model) and record
    the change and whether the estimate bounded it.

    The finer solve: for the effective groove model, the middle ring count doubled (its
    band solves at fixed rings); otherwise the tier's own level loop asked for half the
    estimate, so that it doubles the rings at least once and lays each new groove level on
    the coarser solution, as the first solve did (a fixed ``rings`` would start the coarsest
    level from the round cap, which deep grooves do not survive on 20 rings).
    """
    from ..errors import MixwetError
    from ..wetting.solve import solve

    levels = r.extra.get("levels")
    if r.tier != "mesh" or not levels:      # e.g. grooves that wick: no mesh solve
        return
    if r.extra.get("grooves") == "effective":
        kw = {"rings": 2 * int(levels[1]), "tol": case.tol, "grooves": "effective"}
    else:
        kw = {"tol": 0.5 * min(case.tol, r.error_estimate)}
        if "grooves" in r.extra:
            kw["grooves"] = r.extra["grooves"]
    try:
        f = solve(scene, method="mesh", **kw)
    except MixwetError as e:
        case.message = f"finer solve failed: {type(e).__name__}: {e}"
        return
    case.error = max(abs(getattr(r, k) / getattr(f, k) - 1.0) for k in _FINER_KEYS)
    case.error_kind = "finer solve"
    case.estimate_held = bool(case.error <= case.estimate)


def run_grid(size: str = "small", seed: bool | None = None) -> list[Case]:
    """Run :func:`grid_cases` (``size``), and :func:`seed_cases` (``size``) if ``seed``
    (default: for the full grid only; the small seed cases alone take minutes); return the
    cases with their outcomes."""
    if seed is None:
        seed = size == "full"
    return [run_case(c) for c in grid_cases(size) + (seed_cases(size) if seed else [])]


def summarize(cases) -> list[dict]:
    """Per-tier (and per substrate kind for the mesh tier) counts and error/iteration ranges."""
    groups: dict = {}
    for c in cases:
        kind = c.substrate.split("(")[0]
        key = c.tier if kind == "flat" else f"{c.tier} ({kind})"
        groups.setdefault(key, []).append(c)
    rows = []
    for key, cs in groups.items():
        ok = [c for c in cs if c.outcome in ("converged", "flagged")]
        conv = [c for c in cs if c.outcome == "converged" and c.error is not None]
        errs = sorted(c.error for c in conv)
        its = sorted(c.iterations for c in ok)
        rows.append({
            "tier": key, "cases": len(cs),
            **{o: sum(c.outcome == o for c in cs) for o in OUTCOMES},
            # converged=True yet the error (against the reference, or the tier's own estimate)
            # exceeds the tolerance asked for; 1e-9 is the reference's own resolution
            "over_tol": sum(c.error > max(c.tol, 1e-9) for c in conv),
            # converged=True with the tier's own estimate above tol (must be none)
            "estimate_over_tol": sum(c.estimate is not None and c.estimate > c.tol
                                     for c in cs if c.outcome == "converged"),
            # cases checked against a finer solve, and how often the estimate bounded it
            "finer_checked": sum(c.estimate_held is not None for c in cs),
            "estimate_held": sum(bool(c.estimate_held) for c in cs),
            "iterations_median": its[len(its) // 2] if its else None,
            "iterations_max": its[-1] if its else None,
            "error_median": errs[len(errs) // 2] if errs else None,
            "error_max": errs[-1] if errs else None,
            "error_kind": "/".join(sorted({c.error_kind for c in conv})) or "-",
            "tol": "/".join(f"{t:g}" for t in sorted({c.tol for c in cs})),
            "seconds_max": max(c.seconds for c in cs),
            "thetas": f"{min(c.theta for c in cs):g}-{max(c.theta for c in cs):g}",
            "bonds": f"{min(c.bond for c in cs):g}-{max(c.bond for c in cs):g}",
            "volumes": f"{min(c.volume for c in cs):.0e}-{max(c.volume for c in cs):.0e}",
        })
    return rows


def _g(v, fmt="{:.1e}"):
    return "-" if v is None else fmt.format(v)


def summary_table(cases) -> str:
    """Markdown summary of a run grid: one row per tier (the report and the tests use it).

    Examples
    --------
    >>> c = Case("cap", 60.0, 0.0, 1e-9, outcome="converged", error=1e-16, error_kind="reference")
    >>> print(summary_table([c]).splitlines()[2].split("|")[1].strip())
    cap
    """
    rows = summarize(cases)
    out = ["| tier | theta [deg] | Bo | V [m^3] | cases | converged | flagged (converged=False) | "
           "ConvergenceError | rejected input | NaN | other exception | converged but error > tol | "
           "converged but estimate > tol | estimate held (vs finer solve) | iterations median/max | "
           "error median | error max | error vs | tol | slowest [s] |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        held = f"{r['estimate_held']}/{r['finer_checked']}" if r["finer_checked"] else "-"
        out.append(
            f"| {r['tier']} | {r['thetas']} | {r['bonds']} | {r['volumes']} | {r['cases']} | "
            f"{r['converged']} | {r['flagged']} | {r['ConvergenceError']} | {r['rejected']} | {r['NaN']} | "
            f"{r['exception']} | {r['over_tol']} | {r['estimate_over_tol']} | "
            f"{held} | {_g(r['iterations_median'], '{:d}')}/{_g(r['iterations_max'], '{:d}')} | "
            f"{_g(r['error_median'])} | {_g(r['error_max'])} | {r['error_kind']} | {r['tol']} | "
            f"{r['seconds_max']:.3g} |")
    return "\n".join(out)


_scene = grid_scene   # the benchmark runner's name for it (benchmarks/runner.py)
