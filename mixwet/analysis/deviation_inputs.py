"""Inputs of the two sides of a deviation analysis, taken from the measured set where it has them.

**Ideal side** (the seed's ideal case): gamma_lv on the mole-fraction line of the pure liquids'
gamma_lv and gamma_sl on the mole-fraction line of the pure liquids' gamma_sl,

    gamma_lv_ideal(x) = x gamma_lv,1 + (1 - x) gamma_lv,2
    gamma_sl_ideal(x) = x gamma_sl,1 + (1 - x) gamma_sl,2        (x: mole fraction of 1)

Each pure end comes from the measured set where it has the pure liquid (a row at x1 = 1 or 0):
gamma_lv measured, else the pure-compound correlation; gamma_sl measured, else Young's equation
with the measured contact angle, else the footprint inverse of the measured diameter, else the
equation of state ``eos`` with the end's gamma_lv.

**Simulated side**, per composition: gamma_lv measured, else the non-ideal model; gamma_sl from
the measurement closest to the wetting: measured gamma_sl, else Young with the measured angle,
else the footprint inverse of the measured diameter (the seed's method), else the equation of
state. The footprint is read with the run's gravity (``footprint="consistent"``) or, as the
seed did, through the zero-gravity spherical cap (``footprint="cap"``).

Every value carries its source (a string), and :func:`perturbations` gives the same inputs with
one measured quantity moved by its standard uncertainty, for first-order propagation.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .._validate import finite_array
from ..errors import InputError

__all__ = ["SolveFailure", "FootprintTask", "Context", "MeasuredValues", "SideInputs", "Footprints",
           "ideal_inputs", "simulated_inputs", "perturbations", "measured_at",
           "pick_concentrations", "QUANTITIES", "FOOTPRINT_QUANTITIES"]

# measured quantity -> column of the loaded table (its uncertainty is "<column>_uncertainty")
QUANTITIES = {"sigma": "sigma_N_per_m", "gamma_sl": "gamma_sl_N_per_m",
              "contact_angle": "contact_angle_deg", "diameter": "diameter_m",
              "diameter_parallel": "diameter_parallel_m",
              "diameter_perpendicular": "diameter_perpendicular_m"}
# the footprint quantities: one diameter on a flat substrate, the extents along and across the
# grooves on a grooved one (read by the groove-aware inverse)
FLAT_FOOTPRINT = ("diameter",)
GROOVED_FOOTPRINT = ("diameter_parallel", "diameter_perpendicular")
FOOTPRINT_QUANTITIES = FLAT_FOOTPRINT + GROOVED_FOOTPRINT
_PURE_TOL = 1e-9  # a row at |x1 - 1| or |x1| below this is a pure liquid


@dataclass(frozen=True)
class SolveFailure:
    """A drop or footprint that could not be solved, as a value (the table says why).

    Attributes
    ----------
    kind : {"not converged", "not solved", "input"}
        ConvergenceError; another MixwetError (a scene the tier cannot treat); an InputError
        (e.g. a footprint no drop of that volume can have).
    message : str
    valid : str
        The valid range of an InputError ("" otherwise).
    """

    kind: str
    message: str
    valid: str = ""

    def __str__(self) -> str:
        return f"{self.kind}: {self.message}"


@dataclass(frozen=True)
class FootprintTask:
    """One footprint inverse (:func:`mixwet.contact_angle_from_footprint`): SI inputs.

    On a flat substrate ``diameter`` [m]; on a grooved one (``substrate`` the geometry)
    ``diameter_parallel`` / ``diameter_perpendicular`` [m] (None where not measured) with their
    standard uncertainties [m], and ``tol`` is that of the forward mesh solves.
    """

    volume: float
    surface_tension: float
    diameter: float | None
    density: float
    gravity: float
    gamma_sv: float
    tol: float
    diameter_parallel: float | None = None
    diameter_perpendicular: float | None = None
    uncertainty_parallel: float | None = None
    uncertainty_perpendicular: float | None = None
    substrate: object = None

    @property
    def grooved(self) -> bool:
        return self.substrate is not None


@dataclass
class Context:
    """What both sides share: the grid, the liquid's properties and the options.

    Arrays have one entry per composition of the grid; ``*_pure`` arrays one per pure
    component (component 1, component 2).
    """

    system: str
    names: tuple
    T: float
    x: np.ndarray            # fractions of component 1 in the run's basis [-]
    x_mole: np.ndarray       # the same as mole fractions [-]
    gamma_sv: np.ndarray     # [N/m]
    density: np.ndarray      # [kg/m^3]
    volume: np.ndarray       # [m^3]
    gravity: float           # of the simulated drops [m/s^2]
    footprint: str           # "consistent" or "cap"
    inverse_tol: float
    eos: str
    substrate: object        # properties.substrates.Substrate
    gamma_lv_model: np.ndarray   # non-ideal model [N/m]
    nonideal_model: str
    ideal_model: str
    ideal_eos: str
    gamma_lv_ideal_model: np.ndarray  # the ideal model's gamma_lv [N/m] (used unless "ideal")
    sigma_pure: np.ndarray   # pure-compound correlation at T [N/m]
    density_pure: np.ndarray  # [kg/m^3]
    measured_label: str = "measured"
    geometry: object = None  # the substrate geometry of the drop scenes
    forward_tol: float = 1e-2  # of the forward mesh solves of a grooved footprint inverse

    @property
    def grooved(self) -> bool:
        """True where the drops' substrate breaks axial symmetry (grooves): footprints are
        then the two extents, read by the groove-aware inverse."""
        return self.geometry is not None and not getattr(self.geometry, "axisymmetric", True)

    @property
    def footprint_quantities(self) -> tuple:
        return GROOVED_FOOTPRINT if self.grooved else FLAT_FOOTPRINT

    @property
    def n(self) -> int:
        return len(self.x)

    @property
    def footprint_gravity(self) -> float:
        return 0.0 if self.footprint == "cap" else self.gravity


@dataclass
class MeasuredValues:
    """The measured quantities on the grid (NaN where not measured) and at the pure ends.

    ``grid[q]`` and ``grid_u[q]`` are arrays over the grid; ``ends[j][q]`` (j = 0: pure
    component 1, j = 1: pure component 2) scalars, NaN where the set has no such row or value;
    ``end_volume[j]`` the drop volume of that row [m^3]. Quantities are the keys of
    :data:`QUANTITIES`. ``grid_dD`` (quantity -> array over the grid) / ``ends_dD`` (per end,
    quantity -> move) [m] move measured footprint diameters to first order (the footprint's
    angle by the inverse's gain d(theta)/dD times the move, no new inverse).
    """

    grid: dict
    grid_u: dict
    ends: list
    ends_u: list
    end_volume: list
    any_wetting: bool = False
    grid_dD: dict | None = None
    ends_dD: tuple = ({}, {})

    @classmethod
    def empty(cls, n: int, volume: float) -> MeasuredValues:
        nan = np.full(n, np.nan)
        return cls({q: nan.copy() for q in QUANTITIES}, {q: nan.copy() for q in QUANTITIES},
                   [dict.fromkeys(QUANTITIES, math.nan) for _ in range(2)],
                   [dict.fromkeys(QUANTITIES, math.nan) for _ in range(2)], [volume, volume])

    @classmethod
    def from_tables(cls, grid_rows, all_rows, volume_default: float) -> MeasuredValues:
        """From the measured rows on the grid and all measured rows at T (for the pure ends)."""
        n = len(grid_rows)
        mv = cls.empty(n, volume_default)
        for q, col in QUANTITIES.items():
            mv.grid[q] = _column(grid_rows, col, n)
            mv.grid_u[q] = _column(grid_rows, f"{col}_uncertainty", n)
        x_all = all_rows["x1"].to_numpy(dtype=float)
        vols = _column(all_rows, "volume_m3", len(all_rows))
        for j, target in enumerate((1.0, 0.0)):
            hit = np.flatnonzero(np.abs(x_all - target) <= _PURE_TOL)
            if hit.size:
                i = int(hit[0])
                for q, col in QUANTITIES.items():
                    mv.ends[j][q] = float(_column(all_rows, col, len(all_rows))[i])
                    mv.ends_u[j][q] = float(_column(all_rows, f"{col}_uncertainty", len(all_rows))[i])
                if np.isfinite(vols[i]):
                    mv.end_volume[j] = float(vols[i])
        mv.any_wetting = any(np.isfinite(mv.grid[q]).any()
                             for q in ("gamma_sl", "contact_angle", *FOOTPRINT_QUANTITIES))
        return mv

    def replaced(self, **changes) -> MeasuredValues:
        return dataclasses.replace(self, **changes)


def _column(df, col, n):
    if col not in df:
        return np.full(n, np.nan)
    return df[col].to_numpy(dtype=float)


@dataclass
class SideInputs:
    """The inputs of one side's drops, one entry per composition.

    ``failure[i]`` is a :class:`SolveFailure` where an input could
    not be made (then that drop is not solved), else None.
    """

    gamma_lv: np.ndarray
    gamma_lv_source: np.ndarray
    gamma_sl: np.ndarray
    gamma_sl_source: np.ndarray
    theta: np.ndarray
    spreads: np.ndarray
    failure: list = field(default_factory=list)
    footprint_angle: np.ndarray | None = None   # from the measured diameter [deg]
    footprint_gamma_sl: np.ndarray | None = None  # [N/m]
    footprint_dtheta: np.ndarray | None = None    # d(theta)/d(diameter) [deg/m] (flat)
    footprint_gain: list | None = None          # per row: quantity -> d(theta)/d(value) [deg/m]
    footprint_result: list | None = None        # per row: the inverse's result (or None)
    end_routes: tuple = ()                      # (route of end 1, route of end 2), ideal only


class Footprints:
    """Results of footprint inverses by task; records the tasks not yet solved.

    Building the inputs once with an empty store lists the inverses needed
    (:attr:`wanted`); they are solved in one batch and the inputs built again.
    """

    def __init__(self):
        self.results: dict = {}
        self.wanted: list = []

    def get(self, task: FootprintTask):
        if task in self.results:
            return self.results[task]
        if task not in self.wanted:
            self.wanted.append(task)
        return None


def _opt(v):
    return float(v) if v is not None and np.isfinite(v) else None


def _fp_task(ctx: Context, volume, glv, D: dict, density, gsv, U: dict | None = None) -> FootprintTask:
    """The inverse of one footprint: ``D`` maps the footprint quantities to measured values
    [m] (NaN where not measured), ``U`` to their standard uncertainties."""
    U = U or {}
    common = (float(volume), float(glv))
    if not ctx.grooved:
        return FootprintTask(*common, float(D["diameter"]), float(density),
                             float(ctx.footprint_gravity), float(gsv), float(ctx.inverse_tol))
    par, perp = _opt(D.get("diameter_parallel")), _opt(D.get("diameter_perpendicular"))
    return FootprintTask(*common, None, float(density), float(ctx.footprint_gravity), float(gsv),
                         float(ctx.forward_tol), diameter_parallel=par,
                         diameter_perpendicular=perp,
                         uncertainty_parallel=_opt(U.get("diameter_parallel")) if par else None,
                         uncertainty_perpendicular=(_opt(U.get("diameter_perpendicular"))
                                                    if perp else None),
                         substrate=ctx.geometry)


def _has_footprint(ctx: Context, values: dict):
    """Where the measured footprint is given (array or scalar of bool)."""
    out = False
    for q in ctx.footprint_quantities:
        out = out | np.isfinite(values[q])
    return out


def _fp_source(ctx: Context) -> str:
    if ctx.footprint == "cap":
        return "footprint: measured diameter, zero-gravity cap (seed)"
    return f"footprint: measured diameter (g = {ctx.gravity:g} m/s^2)"


def _gains(r) -> dict:
    """d(theta)/d(measured value) [deg/m] of an inverse's answer, per footprint quantity."""
    if hasattr(r, "gain"):  # the groove-aware inverse: its fit's gains
        return {q: float(r.gain.get(q, 0.0)) for q in GROOVED_FOOTPRINT}
    return {"diameter": float(r.dtheta_ddiameter)}


def _moved(theta, gains, dD) -> float:
    """A footprint angle moved to first order by measured-diameter moves ``dD`` [m]."""
    if not dD:
        return theta
    return theta + sum(gains.get(q, 0.0) * float(d) for q, d in dD.items())


def _footprint_value(fp: Footprints, task: FootprintTask, where: str):
    """(theta [deg], gamma_sl [N/m], failure, gains, result) of a footprint; an impossible
    diameter raises (on grooves a footprint that wicks or falls in a regime change's gap is a
    result, returned as the failure value of that row)."""
    r = fp.get(task)
    if r is None:  # not solved yet (first pass)
        return math.nan, math.nan, None, {}, None
    if not isinstance(r, SolveFailure):  # a FootprintResult
        return float(r.contact_angle), float(r.gamma_sl), None, _gains(r), r
    if r.kind in ("wicks", "regime gap"):
        return math.nan, math.nan, r, {}, None
    if r.kind == "input":
        raise InputError(f"measured diameter at {where}", f"{task.diameter:.6g} m",
                         r.valid or r.message,
                         f"no {1e9 * task.volume:.3g} uL drop of gamma_lv "
                         f"{1e3 * task.surface_tension:.4g} mN/m has this footprint; for pores of "
                         "another scale give contact angles or gamma_sl, or the pores' drop "
                         "volume (volume_uL column)")
    return math.nan, math.nan, r, {}, None


def _eos_gamma_sl(ctx: Context, gsv, glv, x_mole):
    """gamma_sl [N/m] from the equation of state ``ctx.eos`` with the given gamma_lv."""
    from ..properties import interfacial

    gsv, glv, x_mole = np.broadcast_arrays(np.asarray(gsv, float), np.asarray(glv, float),
                                           np.asarray(x_mole, float))
    if ctx.eos in ("neumann", "girifalco-good"):
        return np.asarray(interfacial.gamma_sl(gsv, glv, eos=ctx.eos), dtype=float)
    if ctx.eos == "owrk":
        from ..properties.wetting_inputs import dispersive_fraction

        sub = ctx.substrate
        if sub.gamma_sv_d is None:
            raise InputError("substrate", sub.name, "a substrate with a dispersive part "
                             "gamma_sv_d [N/m] for eos='owrk'")
        fd = np.array([dispersive_fraction(c) for c in ctx.names])
        frac = x_mole * fd[0] + (1.0 - x_mole) * fd[1]
        return np.asarray(interfacial.gamma_sl(gsv, glv, eos="owrk", gamma_sv_d=sub.gamma_sv_d,
                                               gamma_lv_d=glv * frac), dtype=float)
    raise InputError("eos", ctx.eos, "neumann, girifalco-good or owrk (the 'ideal' line is the "
                     "ideal side's rule, ideal_eos)")


def _young(theta, gsv, glv):
    return np.asarray(gsv, float) - np.asarray(glv, float) * np.cos(np.radians(theta))


def angles(gsv, gsl, glv, n):
    """Young contact angle [deg] and a spreads mask from the three tensions; NaN inputs give
    NaN angles (not spreading)."""
    gsv, gsl, glv = (np.broadcast_to(np.asarray(a, dtype=float), (n,)) for a in (gsv, gsl, glv))
    c = (gsv - gsl) / glv
    bad = np.isfinite(c) & (c <= -1.0)
    if bad.any():
        i = int(np.argmax(bad))
        raise InputError("gamma_sl", float(gsl[i]), "gamma_sl - gamma_sv < gamma_lv (otherwise "
                         "theta = 180 deg: no drop rests on the substrate)")
    spreads = np.isfinite(c) & (c >= 1.0)
    with np.errstate(invalid="ignore"):
        theta = np.where(spreads, 0.0, np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))
    return theta, spreads


def _pct(x) -> str:
    return f"{100 * float(x):g} %"


def ideal_inputs(ctx: Context, mv: MeasuredValues, fp: Footprints) -> SideInputs:
    """The seed's ideal case: mole-fraction lines between the pure liquids (module doc)."""
    glv_end, gsl_end, lv_src, sl_src = [], [], [], []
    th_end = [None, None]      # the angle an end's gamma_sl came from, if any [deg]
    for j, name in enumerate(ctx.names):
        m = mv.ends[j]
        if np.isfinite(m["sigma"]):
            glv, s_lv = m["sigma"], "measured"
        else:
            glv, s_lv = float(ctx.sigma_pure[j]), "correlation"
        gsv = float(ctx.gamma_sv[0])
        xm = 1.0 if j == 0 else 0.0
        if np.isfinite(m["gamma_sl"]):
            gsl, s_sl = m["gamma_sl"], "measured"
        elif np.isfinite(m["contact_angle"]):
            gsl, s_sl = float(_young(m["contact_angle"], gsv, glv)), "Young: measured angle"
            th_end[j] = float(m["contact_angle"])
        elif _has_footprint(ctx, m):
            task = _fp_task(ctx, mv.end_volume[j], glv, m, ctx.density_pure[j], gsv, mv.ends_u[j])
            th, gsl, fail, gains, _ = _footprint_value(fp, task, f"pure {name}")
            if fail is not None:
                raise InputError(f"measured diameter of pure {name}",
                                 {q: m[q] for q in ctx.footprint_quantities},
                                 "a footprint the inverse can solve (the pure liquids are the "
                                 "ideal line's ends)", str(fail))
            th_end[j] = float(th)
            if mv.ends_dD[j]:
                th_end[j] = float(_moved(th, gains, mv.ends_dD[j]))
                gsl = float(_young(th_end[j], gsv, glv))
            s_sl = _fp_source(ctx).replace("footprint: measured diameter", "footprint")
        else:
            gsl = float(_eos_gamma_sl(ctx, gsv, glv, xm))
            s_sl = f"eos: {ctx.eos} (nothing measured)"
        glv_end.append(glv)
        gsl_end.append(gsl)
        lv_src.append(f"{name} {s_lv}")
        sl_src.append(f"{name} {s_sl}")
    x = ctx.x_mole
    if ctx.ideal_model == "ideal":
        glv = x * glv_end[0] + (1.0 - x) * glv_end[1]
        src_lv = "line of pure gamma_lv: " + ", ".join(lv_src)
    else:
        glv = np.asarray(ctx.gamma_lv_ideal_model, dtype=float).copy()
        src_lv = f"model: {ctx.ideal_model}"
    if ctx.ideal_eos == "ideal":
        gsl = x * gsl_end[0] + (1.0 - x) * gsl_end[1]
        src_sl = "line of pure gamma_sl: " + ", ".join(sl_src)
    else:
        gsl = _eos_gamma_sl(dataclasses.replace(ctx, eos=ctx.ideal_eos), ctx.gamma_sv, glv, x)
        src_sl = f"eos: {ctx.ideal_eos}"
    th, spr = angles(ctx.gamma_sv, gsl, glv, ctx.n)
    if ctx.ideal_model == "ideal" and ctx.ideal_eos == "ideal":
        # at a pure end both lines take the end's own tensions: its angle as measured or
        # inferred, not that angle's round trip through gamma_sl (which moves it by an ulp
        # and makes the ideal drop there another solve than the inverse's)
        for j, xm in enumerate((1.0, 0.0)):
            if th_end[j] is not None and math.isfinite(th_end[j]):
                th = np.where(x == xm, th_end[j], th)
    n = ctx.n
    return SideInputs(glv, np.full(n, src_lv, dtype=object), gsl, np.full(n, src_sl, dtype=object),
                      th, spr, [None] * n, end_routes=tuple(sl_src))


def simulated_inputs(ctx: Context, mv: MeasuredValues, fp: Footprints) -> SideInputs:
    """The simulated side: each composition from the measurement closest to the wetting."""
    n = ctx.n
    s = mv.grid["sigma"]
    has_s = np.isfinite(s)
    glv = np.where(has_s, s, ctx.gamma_lv_model)
    src_lv = np.where(has_s, f"measured: {ctx.measured_label}", f"model: {ctx.nonideal_model}")
    gsl = _eos_gamma_sl(ctx, ctx.gamma_sv, glv, ctx.x_mole)
    src_sl = np.full(n, f"eos: {ctx.eos}", dtype=object)
    fail = [None] * n
    th_fp = np.full(n, np.nan)
    gsl_fp = np.full(n, np.nan)
    dth_fp = np.full(n, np.nan)
    gains = [{} for _ in range(n)]
    results = [None] * n
    use_fp = np.asarray(_has_footprint(ctx, mv.grid), dtype=bool)
    for i in np.flatnonzero(use_fp):
        D = {q: mv.grid[q][i] for q in ctx.footprint_quantities}
        U = {q: mv.grid_u[q][i] for q in ctx.footprint_quantities}
        task = _fp_task(ctx, ctx.volume[i], glv[i], D, ctx.density[i], ctx.gamma_sv[i], U)
        th_fp[i], gsl_fp[i], fail[i], gains[i], results[i] = _footprint_value(fp, task,
                                                                              _pct(ctx.x[i]))
        dth_fp[i] = gains[i].get("diameter", math.nan)
    if mv.grid_dD is not None:  # a first-order move of the measured diameters
        th_fp = np.clip([_moved(th_fp[i], gains[i], {q: d[i] for q, d in mv.grid_dD.items()})
                         for i in range(n)], 0.0, 180.0)
        gsl_fp = _young(th_fp, ctx.gamma_sv, glv)
    gsl = np.where(use_fp, gsl_fp, gsl)
    src_sl = np.where(use_fp, _fp_source(ctx), src_sl)
    th_m = mv.grid["contact_angle"]
    has_th = np.isfinite(th_m)
    gsl = np.where(has_th, _young(np.where(has_th, th_m, 90.0), ctx.gamma_sv, glv), gsl)
    src_sl = np.where(has_th, "Young: measured contact angle", src_sl)
    g_m = mv.grid["gamma_sl"]
    has_g = np.isfinite(g_m)
    gsl = np.where(has_g, g_m, gsl)
    src_sl = np.where(has_g, "measured", src_sl)
    for i in range(n):  # a failed footprint matters only where the footprint is the route
        if fail[i] is not None and (has_th[i] or has_g[i]):
            fail[i] = None
    th, spr = angles(ctx.gamma_sv, gsl, glv, n)
    # where gamma_sl came from an angle (measured, or a footprint's), the drop takes that
    # angle itself, not its round trip through gamma_sl (an ulp off: then the drop a
    # footprint inverse solved at its answer is solved again)
    by_fp = use_fp & ~has_th & ~has_g & np.isfinite(th_fp)
    th = np.where(by_fp, th_fp, np.where(has_th & ~has_g, th_m, th))
    return SideInputs(glv, src_lv.astype(object), gsl, src_sl.astype(object), th, spr, fail,
                      footprint_angle=th_fp, footprint_gamma_sl=gsl_fp, footprint_dtheta=dth_fp,
                      footprint_gain=gains, footprint_result=results)


def perturbations(mv: MeasuredValues, sim: SideInputs, ideal: SideInputs, consistent: bool):
    """Measured values moved by one standard uncertainty of one quantity at a time.

    Returns ``(simulated, ideal)``: lists of ``(label, MeasuredValues)``. A simulated
    perturbation moves the quantity at every composition at once (each composition's drop
    depends on its own row only); an ideal one moves one pure end (the ideal line depends on
    both ends, every composition at once, so its uncertainty is common to the whole sweep).
    Only quantities that feed a side's route are moved, and only where the uncertainty is a
    positive number. A measured diameter moves its footprint angle to first order (by the
    inverse's d(theta)/dD). With ``consistent`` footprints a simulated drop built from a
    measured diameter has that diameter whatever gamma_lv is (by construction), so gamma_lv is
    not moved there.
    """
    out_sim, out_ideal = [], []
    route_q = {"measured": ("gamma_sl",), "Young": ("contact_angle",),
               "footprint": FOOTPRINT_QUANTITIES}
    used = [() for _ in sim.gamma_sl_source]
    for i, src in enumerate(sim.gamma_sl_source):
        used[i] = next((q for k, q in route_q.items() if str(src).startswith(k)), ())
    by_fp = np.array([bool(set(u) & set(FOOTPRINT_QUANTITIES)) for u in used], dtype=bool)
    for q in QUANTITIES:
        u = mv.grid_u[q]
        if q == "sigma":
            feeds = np.isfinite(mv.grid[q]) & ~(by_fp & consistent)
        else:
            feeds = np.array([q in used_i for used_i in used], dtype=bool) & np.isfinite(mv.grid[q])
        ok = feeds & np.isfinite(u) & (u > 0)
        if not ok.any():
            continue
        du = np.where(ok, u, 0.0)
        if q in FOOTPRINT_QUANTITIES:
            out_sim.append((q, mv.replaced(grid_dD={q: du})))
            continue
        grid = dict(mv.grid)
        grid[q] = np.where(ok, mv.grid[q] + du, mv.grid[q])
        if q == "contact_angle":
            grid[q] = np.clip(grid[q], 0.0, 180.0)
        out_sim.append((q, mv.replaced(grid=grid)))
    for j, route in enumerate(ideal.end_routes):
        m, mu = mv.ends[j], mv.ends_u[j]
        route_word = route.split(" ", 1)[1] if " " in route else route
        qs = ["sigma"] + [q for k, qq in route_q.items() if route_word.startswith(k) for q in qq]
        for q in qs:
            if np.isfinite(m[q]) and np.isfinite(mu[q]) and mu[q] > 0:
                if q in FOOTPRINT_QUANTITIES:
                    dD = [{}, {}]
                    dD[j] = {q: mu[q]}
                    out_ideal.append((f"{q} of end {j + 1}", mv.replaced(ends_dD=tuple(dD))))
                    continue
                ends = [dict(e) for e in mv.ends]
                ends[j][q] = m[q] + mu[q]
                out_ideal.append((f"{q} of end {j + 1}", mv.replaced(ends=ends)))
    return out_sim, out_ideal


# --- the measured table ---------------------------------------------------------------------

def measured_at(measured, system, T, basis):
    """Measured rows of ``system`` at ``T`` (within 0.05 K), with composition column ``x1`` in
    ``basis``, sorted by composition; rows a data set flags as suspect are left out."""
    from ..io.measured import load_measured

    if hasattr(measured, "columns"):
        df = measured.copy()
        _check_si_columns(df)
    else:
        df = load_measured(measured)
    return _normalise_measured(df, system, T, basis)


def _check_si_columns(df):
    """A DataFrame is taken as in :func:`mixwet.load_measured`'s output (SI names): a column in
    another unit would otherwise be ignored, so it is an error."""
    from ..io.measured import _QUANT

    si = {v[0] for v in _QUANT.values()}
    for c in df.columns:
        base = c[: -len("_uncertainty")] if c.endswith("_uncertainty") else c
        if base in _QUANT and base not in si:
            raise InputError("measured", c, "SI column names in a DataFrame ("
                             + ", ".join(sorted(si)) + "), or a CSV file for other units")


def _normalise_measured(df, system, T, basis):
    cols = set(df.columns)
    if "T_K" not in cols:
        raise InputError("measured", sorted(cols), "a table with a T_K column")
    at = df[np.abs(df["T_K"].to_numpy(dtype=float) - T) <= 0.05]
    if at.empty:
        raise InputError("T", T, "one of the measured temperatures "
                         f"{sorted(set(np.round(df['T_K'].astype(float), 2)))} [K]")
    if "flag" in cols:
        at = at[at["flag"].fillna("ok").astype(str).str.strip().str.lower().isin(["", "ok"])]
    reversed_order = False
    if "system" in cols:
        want = canon(system)
        have = {canon(s) for s in at["system"].astype(str)}
        if want not in have:
            if len(have) == 1 and reverse(want) in have:
                reversed_order = True  # e.g. water-methanol against methanol(1)+water(2) data
            else:
                raise InputError("system", system,
                                 f"the measured system ({', '.join(sorted(have))})")
    x1, b = _composition_column(at)
    at = at.copy()
    if reversed_order:  # the data's x1 is our second component: go through its mole fraction
        x1 = 1.0 - np.asarray(to_basis(reverse(canon(system)), x1, T, b, "mole"), dtype=float)
        b = "mole"
    at["x1"] = np.asarray(to_basis(system, x1, T, b, basis), dtype=float)
    if at["x1"].duplicated().any():
        raise InputError("measured", "duplicate compositions", "one row per composition at T")
    return at.sort_values("x1").reset_index(drop=True)


def pick_concentrations(concentrations, xm):
    """The measured compositions to use: all, or the requested ones (each must be measured)."""
    xm = np.asarray(xm, dtype=float)
    if concentrations is None:
        return np.unique(xm)
    want = np.unique(finite_array("concentrations", concentrations).ravel())
    pick = []
    for c in want:
        j = np.flatnonzero(np.abs(xm - c) <= 1e-9)
        if j.size == 0:
            raise InputError("concentrations", float(c), "compositions present in the measured "
                             f"data: {np.unique(xm).round(6).tolist()}")
        pick.append(xm[j[0]])
    return np.asarray(pick)


def to_basis(system, x, T, b_from, b_to):
    if b_from == b_to:
        return np.asarray(x, dtype=float)
    from ..properties.composition import convert_composition

    return convert_composition(system, x, T, b_from, b_to)


def reverse(system: str) -> str:
    """``"a-b"`` -> ``"b-a"`` (binary systems; other names unchanged)."""
    parts = str(system).split("-")
    return "-".join(reversed(parts)) if len(parts) == 2 else str(system)


def canon(system):
    """Canonical system label; also reads the ``"methanol(1)+water(2)"`` style of data files."""
    import re

    s = re.sub(r"\(\d+\)", "", str(system)).replace("+", "-").strip().lower()
    try:
        from ..properties.composition import system_label

        return system_label(s)
    except InputError:  # unknown names: compare as written
        return s


def _composition_column(df):
    """(x1 array, basis) from a measured table: ``x1`` + ``basis`` columns or ``x1_<basis>``."""
    cols = list(df.columns)
    if "x1" in cols and "basis" in cols:
        b = df["basis"].astype(str).unique()
        if len(b) != 1:
            raise InputError("measured", list(b), "one composition basis per table")
        return df["x1"].to_numpy(dtype=float), _basis_of(b[0])
    for c in cols:
        if c.startswith("x1_"):
            return df[c].to_numpy(dtype=float), _basis_of(c[3:])
    raise InputError("measured", cols, "a composition column (x1 with basis, or x1_<basis>)")


def _basis_of(b):
    from ..properties.composition import parse_basis

    base, scale = parse_basis(b.replace("_fraction", ""))
    if scale != 1.0:
        raise InputError("basis", b, "a fraction basis (mole, mass, volume) in measured tables")
    return base
