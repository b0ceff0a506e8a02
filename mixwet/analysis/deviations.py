"""Ideal-vs-measured drop diameters over a composition sweep: the seed's main analysis.

For every composition of a binary mixture two drops are solved on the same substrate (their
inputs are built by :mod:`mixwet.analysis.deviation_inputs`, which says where each comes from):

* **ideal**: the seed's ideal ("Raoult's law") case: gamma_lv on the mole-fraction line of the
  pure liquids' gamma_lv, gamma_sl on the mole-fraction line of the pure liquids' gamma_sl, the
  pure ends taken from the measured set where it has them;
* **simulated**: gamma_lv measured (else the non-ideal model), gamma_sl from the measurement
  closest to the wetting: measured gamma_sl, Young with a measured angle, the footprint inverse
  of a measured diameter (the seed's method), else the equation of state.

Identical by construction: a simulated drop built from the footprint of a measured diameter has
that diameter again (up to the solver's tolerance), so simulated - measured is then zero by
construction, not agreement; the table says so (``by_construction``) and the flagger does not
test it. The seed's own route, ``footprint="cap"``, reads each footprint through the
zero-gravity spherical cap and simulates the drop with gravity; ``gravity_cost_rel`` is then the
whole simulated - measured difference (9 uL alcohol drops have Bo ~ 1.5).

Normalisation (``normalise``): every diameter series is divided by one of its own values, so
that drops (mm) and pores (um) compare on one scale, as the seed's "normalised diameter" does.
The default, ``"first"``, divides by the diameter at the lowest composition; ``"max"``,
``"mean"``, ``"last"``, ``"none"`` or a reference diameter [m] are the alternatives, each taken
over the compositions where every series is finite. Deviations are differences of normalised
diameters:

    deviation_sim      = Dn_sim - Dn_ideal
    deviation_measured = Dn_measured - Dn_ideal
    difference         = Dn_sim - Dn_measured

Uncertainties are propagated to first order: one extra solve per uncertain measured quantity
(simulated side: that quantity moved by its standard uncertainty at every composition; ideal
side: at one pure end, an uncertainty common to the whole sweep). Anomaly flags come from
:func:`mixwet.analysis.anomalies.flag_anomalies` on each deviation series.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validate import choice, in_range
from ..errors import ConvergenceError, InputError, MixwetError, MixwetWarning
from ..wetting.scene import STANDARD_GRAVITY
from . import deviation_inputs as di
from .anomalies import flag_anomalies
from .deviation_inputs import SolveFailure
from .grids import seed_grid

__all__ = ["deviations", "run_deviations", "DeviationRun", "NORMALISATIONS",
           "bundled_measured_for", "SolveFailure", "DropTask", "solve_tasks", "FOOTPRINT_ROUTES"]

NORMALISATIONS = ("max", "mean", "first", "last", "none")
FOOTPRINT_ROUTES = ("consistent", "cap")


@dataclass
class DeviationRun:
    """Everything a deviation analysis produced.

    Attributes
    ----------
    table : pandas.DataFrame
        One row per composition (see :func:`deviations` for the columns).
    ideal, simulated : list of DropResult or None
        The solved drops (None where a solve failed; the table says why).
    meta : dict
        System, basis, T, substrate, surface, models, sources and notes (also in ``table.attrs``).
    """

    table: Any
    ideal: list = field(default_factory=list)
    simulated: list = field(default_factory=list)
    meta: dict = field(default_factory=dict)


@dataclass(frozen=True)
class DropTask:
    """One forward solve: :func:`mixwet.solve` of ``scene`` with ``method`` and ``tol``."""

    scene: Any
    method: str
    tol: float


def deviations(system: str = "methanol-water", concentrations=None, T: float = 298.15,
               substrate="polycarbonate", volume: float = 9e-9, measured=None, *,
               basis: str = "mole", models=("ideal", "butler"), method: str = "auto",
               **options):
    """Ideal-vs-measured drop diameters, their deviations and anomaly flags over a sweep.

    Parameters
    ----------
    system : str
        Binary mixture; the composition is that of the first-named component, e.g.
        ``"methanol-ethanol"`` for "% methanol in ethanol".
    concentrations : array, optional
        Fractions of the first-named component in ``basis`` [-], 0..1. Default: the seed's grid
        for ``surface`` (smooth: 0-100 % in steps of 10 plus 12, 14, ..., 28 %; grooved: 0-100 %
        in steps of 10 plus 12-21 %). With ``measured`` the measured compositions are used (a
        given ``concentrations`` must be a subset of them, else an InputError lists them).
    T : float
        Temperature [K]; with ``measured`` the rows at this temperature (within 0.05 K) are used.
    substrate : str or substrate object
        Catalogue name (``"polycarbonate"``) or a substrate object of the property layer.
    volume : float
        Drop volume [m^3]; default 9e-9 (the seed's 9 uL). Where the measured data have a
        ``volume_m3`` column, its values are used at their compositions.
    measured : str, path or DataFrame, optional
        Measured data: a bundled set name (e.g. ``"konobeev1970-methanol-ethanol"``), a CSV
        path (see :func:`mixwet.load_measured` for the format) or a DataFrame in that format.
    basis : {"mole", "mass", "volume"}
        Composition basis of ``concentrations`` and of the output column ``x1``. The seed does
        not state its basis; the default here is mole fraction. The ideal lines are always in
        mole fraction (column ``x1_mole``).
    models : (str, str)
        Mixture surface-tension models of the ideal reference (``"ideal"``: the line between
        the pure liquids' gamma_lv) and of the simulated side where nothing is measured.
        Default ``("ideal", "butler")``.
    method : str
        Solver tier, see :func:`mixwet.solve`.
    **options
        Keyword options of :func:`run_deviations`: ``surface``, ``eos``, ``ideal_eos``,
        ``footprint``, ``tol``, ``gravity`` [m/s^2], ``normalise``, ``k``, ``scheduler``,
        ``workers``, ``progress``, ``checkpoint``, ``fresh``.

    Returns
    -------
    pandas.DataFrame
        One row per composition, sorted by composition. Columns (SI units in the names):
        ``system, basis, x1, percent, x1_mole, T_K, substrate, volume_m3, density_kg_per_m3``;
        per side (suffix ``_ideal`` / ``_sim``): ``gamma_lv_*_N_per_m`` and
        ``gamma_lv_*_source``, ``gamma_sl_*_N_per_m`` and ``gamma_sl_*_source``,
        ``contact_angle_*_deg``, ``diameter_*_m``, ``diameter_norm_*``, ``energy_*_J``,
        ``lv_area_*_m2``, ``contact_area_*_m2``, ``total_area_*_m2`` (NaN where the drop
        spreads, with the reason in ``note``; diameter inf there), ``tier_*``,
        ``converged_*``, ``spreads_*``; ``gamma_lv_excess_N_per_m`` (simulated - ideal line),
        ``bond_number_sim``, ``diameter_sim_zero_gravity_m`` (the cap at the simulated angle)
        and ``gravity_cost_rel`` (D_sim / that - 1); ``deviation_sim``,
        ``rel_deviation_sim``; with measured diameters also ``diameter_measured_m``,
        ``diameter_norm_measured``, ``contact_angle_footprint_deg``,
        ``gamma_sl_footprint_N_per_m``, ``deviation_measured``, ``difference``,
        ``difference_rel`` (D_sim / D_measured - 1); with measured uncertainties the
        ``*_uncertainty`` columns, including ``diameter_sim_uncertainty_m`` and
        ``diameter_ideal_uncertainty_m`` (common to all compositions); ``by_construction``
        (which series are zero by construction at that row, and why); ``flag``,
        ``flag_reason``, ``note``; for anisotropic (mesh-tier) drops also
        ``diameter_parallel_*_m``, ``diameter_perpendicular_*_m``, ``aspect_ratio_*``. On
        ``surface="grooved"`` also ``deviation_parallel_*``, ``deviation_perpendicular_*``,
        ``deviation_aspect_ratio_*`` (sim; with measured extents also measured and the
        ``difference_*``), the measured extents and the inverse's ``contact_angle_footprint_*``,
        ``footprint_misfit``, and the regime columns ``regime``, ``regime_ideal``,
        ``regime_sim``, ``regime_footprint``, ``footprint_at_jump``, ``regime_change``,
        ``regime_note`` (see :func:`run_deviations`, ``flag_regime_changes``).
        ``table.attrs`` holds the run's metadata.

    Examples
    --------
    >>> t = deviations("methanol-water", [0.0, 0.1, 0.2], 298.15, gravity=0.0)
    >>> t["tier_sim"].tolist(), bool((t["rel_deviation_sim"].iloc[1:] > 0).all())
    (['cap', 'cap', 'cap'], True)
    """
    return run_deviations(system, concentrations, T, substrate, volume, measured, basis=basis,
                          models=models, method=method, **options).table


def run_deviations(system: str = "methanol-water", concentrations=None, T: float = 298.15,
                   substrate="polycarbonate", volume: float = 9e-9, measured=None, *,
                   surface: str = "smooth", basis: str = "mole", models=("ideal", "butler"),
                   eos: str = "neumann", ideal_eos: str = "ideal", footprint: str = "consistent",
                   method: str = "auto", tol: float | None = None,
                   gravity: float = STANDARD_GRAVITY, normalise="first", k: float = 3.0,
                   scheduler: Any = "serial", workers: int | None = None,
                   progress: bool = False, checkpoint=None, fresh: bool = False,
                   flag_regime_changes: bool = False) -> DeviationRun:
    """:func:`deviations` keeping the solved drops (for the figures).

    Parameters
    ----------
    system, concentrations, T, substrate, volume, measured, basis, models, method
        As in :func:`deviations`.
    surface : {"smooth", "grooved"}
        Picks the default grid and, for a catalogue name, the grooved variant
        ``"grooved-<name>"`` (mesh tier).
    eos : {"neumann", "girifalco-good", "owrk"}
        gamma_sl equation of state where nothing closer to the wetting is measured (both
        sides' pure ends and the simulated side). Default ``"neumann"``.
    ideal_eos : str
        gamma_sl rule of the ideal side; default ``"ideal"``, the seed's mole-fraction line of
        the pure liquids' gamma_sl; an equation of state name applies it to the ideal gamma_lv.
    footprint : {"consistent", "cap"}
        How a measured diameter becomes a contact angle: with the run's gravity (default; the
        simulated drop then has the measured diameter by construction) or, as the seed did,
        through the zero-gravity spherical cap (then simulated with ``gravity``). On
        ``surface="grooved"`` footprints are the measured extents along and across the
        grooves (``diameter_parallel_m``, ``diameter_perpendicular_m``, either or both), read
        by the groove-aware inverse through the mesh tier (one Young angle fitted to both, see
        :func:`mixwet.contact_angle_from_footprint`); ``"cap"`` is for flat substrates only.
    tol : float, optional
        Solver tolerance [-] (relative); default 1e-6 on smooth surfaces, 1e-2 on grooved ones.
    gravity : float
        Gravitational acceleration [m/s^2] of the simulated drops; default 9.80665; 0 gives
        the seed's zero-gravity drops.
    normalise : str or float
        ``"first"`` (default), ``"max"``, ``"mean"``, ``"last"``, ``"none"``, or a reference
        diameter [m].
    k : float
        Anomaly threshold of the smooth-fit test in standard deviations [-]; default 3.
    scheduler : str or dask.distributed.Client
        ``"serial"`` (default), ``"local"``, ``"threads"`` or a Dask address / Client, see
        :func:`mixwet.analysis.sweep.parallel_map`; ``"auto"`` (the CLI's default): a local
        process pool on grooved surfaces, whose mesh-tier drops take seconds each, when
        more than one worker is available, else serial (a pool's start, about 1 s, is more
        than a smooth run's drops cost). The results do not depend on it.
    workers : int, optional
        Local workers.
    progress : bool
        tqdm progress bar on stderr.
    checkpoint : str or path, optional
        A checkpoint store (SQLite file, see :mod:`mixwet.analysis.checkpoint`): every solved
        drop and footprint inverse is stored as it completes, under a key of its exact inputs
        and the mixwet version; a rerun with the same arguments solves only what is missing
        and gives the same table as an uninterrupted run. A store of a run with other
        arguments (those that change a solve: not ``normalise``, ``k`` or the scheduler) is
        replaced, with a :class:`~mixwet.errors.MixwetWarning`.
    fresh : bool
        Ignore the results in ``checkpoint`` and solve everything again.
    flag_regime_changes : bool
        On grooves, also count as anomalies the sign changes at rows that sit at a change of
        the groove model's regime (column ``regime_change``: the ideal or simulated drop's
        regime differs from a neighbour's, the footprint lies at a jump of the forward model
        or in the gap a regime change leaves). Default False: such a sign change is a
        property of the model's regimes, reported in ``regime_note``, not flagged.

    Returns
    -------
    DeviationRun
        ``table`` (the :func:`deviations` table), the solved drops ``ideal`` and
        ``simulated`` and ``meta``.
    """
    opts = _options(locals())
    opts["store"] = _LazyStore(opts)  # opened at the first solve: bad input creates no file
    try:
        ctx, mv, meas = _context(opts)
        sides = _side_inputs(ctx, mv, opts)
        results = _solve_sides(ctx, sides, opts)
    finally:
        opts["store"].close()
    tab = _tabulate(ctx, sides, results, meas, opts)
    support = _normalise_step(tab, opts["normalise"])
    series = _propagate(tab, ctx, sides, results, opts["normalise"], support)
    tests = _flag_step(tab, series, opts, support)
    meta = _meta(tab, ctx, mv, meas, opts, tests)
    tab.attrs.update(meta)
    return DeviationRun(table=tab, ideal=[_drop_or_none(r) for r in results["ideal"]],
                        simulated=[_drop_or_none(r) for r in results["sim"]], meta=meta)


# --- step 0: options ----------------------------------------------------------------------

def _options(kw) -> dict:
    """Every option checked before anything is solved; returns them normalised."""
    from ..wetting.solve import METHODS

    o = dict(kw)
    o["surface"] = choice("surface", o["surface"], ["smooth", "grooved"])
    o["method"] = choice("method", o["method"], METHODS)
    o["footprint"] = choice("footprint", o["footprint"], FOOTPRINT_ROUTES)
    if o["tol"] is None and o["surface"] == "grooved":
        # imported here only: the mesh tier costs ~70 ms of import that smooth runs skip
        from ..wetting.mesh.substrates.effective import GROOVED_DEFAULT_TOL

        o["tol"] = GROOVED_DEFAULT_TOL
    elif o["tol"] is None:
        o["tol"] = 1e-6
    o["tol"] = float(in_range("tol", o["tol"], 0, 1, lo_open=True, hi_open=True))
    if o["surface"] == "grooved" and o["footprint"] == "cap":
        raise InputError("footprint", "cap", "'consistent' on surface='grooved' (the zero-gravity "
                         "cap reading is the seed's approximation for flat substrates; grooved "
                         "footprints are read by the groove-aware inverse)")
    o["flag_regime_changes"] = bool(o["flag_regime_changes"])
    o["T"] = float(in_range("T", o["T"], 0, None, lo_open=True, unit="K"))
    o["volume"] = float(in_range("volume", o["volume"], 0, None, lo_open=True, unit="m^3"))
    o["gravity"] = float(in_range("gravity", o["gravity"], 0, None, unit="m/s^2"))
    o["k"] = float(in_range("k", o["k"], 0, None, lo_open=True, unit="standard deviations"))
    models = o["models"]
    if isinstance(models, str) or len(models) != 2:
        raise InputError("models", models, "a pair (ideal model, non-ideal model), e.g. "
                         "('ideal', 'butler')")
    o["normalise"] = _check_normalise(o["normalise"])
    o["normalise_label"] = str(kw["normalise"])
    o["sub"] = _substrate_for(o["substrate"], o["surface"])
    from .sweep import _kind

    if isinstance(o["scheduler"], str) and o["scheduler"].lower() == "auto":
        import os

        nw = o["workers"] if o["workers"] is not None else (os.cpu_count() or 1)
        o["scheduler"] = "local" if o["surface"] == "grooved" and nw > 1 else "serial"
    _kind(o["scheduler"])  # a bad scheduler is an input error before a store is created
    return o


class _LazyStore:
    """The run's checkpoint store, opened when first asked for (None without ``checkpoint``)."""

    def __init__(self, o):
        self.o, self.store, self.opened = o, None, False

    def __call__(self):
        if not self.opened:
            self.store, self.opened = _open_store(self.o), True
        return self.store

    def close(self):
        if self.store is not None:
            self.store.close()


def _open_store(o):
    """The run's checkpoint store (None without ``checkpoint``), keyed by the options that
    change a solve; measured data by their content."""
    if o["checkpoint"] is None:
        return None
    from .checkpoint import Checkpoint

    keys = ("system", "concentrations", "T", "substrate", "volume", "surface", "basis", "models",
            "eos", "ideal_eos", "footprint", "method", "tol", "gravity")
    spec = {k: o[k] for k in keys}
    spec["measured"] = _measured_key(o["measured"])
    return Checkpoint.open(o["checkpoint"], "deviations", spec, fresh=o["fresh"])


def _measured_key(measured):
    """What identifies measured data: a DataFrame or a file by its content, a bundled set by
    its name (the data ship with the mixwet version, which is in the key)."""
    import hashlib
    from pathlib import Path

    if measured is None:
        return None
    if hasattr(measured, "to_csv"):
        return {"table_sha256": hashlib.sha256(measured.to_csv(index=False).encode()).hexdigest()}
    p = Path(str(measured))
    if p.is_file():
        return {"file": str(p.resolve()), "sha256": hashlib.sha256(p.read_bytes()).hexdigest()}
    return {"name": str(measured)}


# --- step 1: inputs of each side ----------------------------------------------------------

def _context(o):
    """The grid, the liquid's properties and the measured values on the grid and at the ends."""
    from ..properties.composition import mixture_density
    from ..properties.mixing import mixture_sigma
    from ..properties.wetting_inputs import wetting_inputs
    from ..scenes import substrate_geometry

    system, T, basis = o["system"], o["T"], o["basis"]
    meas = meas_all = None
    if o["measured"] is not None:
        meas_all = di.measured_at(o["measured"], system, T, basis)
        _check_footprint_columns(meas_all, o["surface"])
        xs = di.pick_concentrations(o["concentrations"], meas_all["x1"].to_numpy())
        meas = meas_all.set_index("x1").loc[xs].reset_index()
    elif o["concentrations"] is None:
        xs = seed_grid(o["surface"]) / 100.0
    else:
        xs = np.unique(in_range("concentrations", o["concentrations"], 0, 1).ravel())
    n = len(xs)
    ideal_model, nonideal_model = o["models"]
    nonid = wetting_inputs(system, xs, T, o["sub"], basis=basis, model=nonideal_model, eos="neumann")
    ideal_glv = (np.asarray(mixture_sigma(system, xs, T, model=ideal_model, basis=basis), float)
                 if ideal_model != "ideal" else np.full(n, np.nan))
    vol = np.full(n, o["volume"])
    if meas is not None and "volume_m3" in meas:
        mv_ = meas["volume_m3"].to_numpy(dtype=float)
        vol = np.where(np.isfinite(mv_), mv_, vol)
    from ..properties.composition import parse_system

    label = "measured"
    if meas is not None and "source" in meas:
        label = str(meas["source"].iloc[0]).split(";")[0][:60]
    ctx = di.Context(
        system=system, names=parse_system(system), T=T, x=np.asarray(xs, float),
        x_mole=np.asarray(di.to_basis(system, xs, T, basis, "mole"), dtype=float),
        gamma_sv=np.broadcast_to(np.asarray(nonid["gamma_sv"], float), (n,)).copy(),
        density=np.broadcast_to(np.asarray(nonid["density"], float), (n,)).copy(),
        volume=vol, gravity=o["gravity"], footprint=o["footprint"],
        inverse_tol=max(min(o["tol"] * 0.1, 1e-7), 1e-11), eos=o["eos"],
        substrate=nonid["substrate"],
        gamma_lv_model=np.broadcast_to(np.asarray(nonid["surface_tension"], float), (n,)).copy(),
        nonideal_model=nonideal_model, ideal_model=ideal_model, ideal_eos=o["ideal_eos"],
        gamma_lv_ideal_model=ideal_glv,
        sigma_pure=np.asarray(mixture_sigma(system, [1.0, 0.0], T, model="ideal"), float),
        density_pure=np.asarray(mixture_density(system, [1.0, 0.0], T), float),
        measured_label=label, geometry=substrate_geometry(nonid["substrate"]),
        forward_tol=min(max(o["tol"], 1e-5), 1e-2))
    if meas is None:
        mv = di.MeasuredValues.empty(n, o["volume"])
    else:
        mv = di.MeasuredValues.from_tables(meas, meas_all, o["volume"])
    return ctx, mv, meas


def _check_footprint_columns(meas, surface):
    """Measured footprints must fit the surface: one diameter on a smooth one, the extents
    along / across the grooves on a grooved one (a drop on grooves is elongated along them, so
    one diameter does not say which extent it is)."""
    def given(col):
        return col in meas and np.isfinite(meas[col].to_numpy(dtype=float)).any()

    if surface == "smooth":
        for col in ("diameter_parallel_m", "diameter_perpendicular_m"):
            if given(col):
                raise InputError("measured", col, "diameter_m (or _mm, _um) on a smooth surface; "
                                 "parallel and perpendicular diameters need surface='grooved'")
    elif given("diameter_m"):
        raise InputError("measured", "diameter_m", "diameter_parallel_m and/or "
                         "diameter_perpendicular_m (or _mm, _um) on surface='grooved': a drop on "
                         "grooves is elongated along them, so one diameter does not say which "
                         "extent it is")


@dataclass
class _Sides:
    ideal: di.SideInputs
    sim: di.SideInputs
    sim_pert: list      # [(label, SideInputs)]
    ideal_pert: list
    footprints: di.Footprints


def _side_inputs(ctx, mv, o) -> _Sides:
    """Both sides' inputs and their perturbations. Footprint inverses are listed on a first
    pass, solved in one batch (:func:`solve_tasks`) and the inputs built again."""
    fp = di.Footprints()

    def build():
        ideal = di.ideal_inputs(ctx, mv, fp)
        sim = di.simulated_inputs(ctx, mv, fp)
        ps, pi = di.perturbations(mv, sim, ideal, ctx.footprint == "consistent")
        return (ideal, sim, [(q, di.simulated_inputs(ctx, m, fp)) for q, m in ps],
                [(q, di.ideal_inputs(ctx, m, fp)) for q, m in pi])

    build()
    if fp.wanted:
        fp.results.update(zip(fp.wanted, solve_tasks(fp.wanted, scheduler=o["scheduler"],
                                                     workers=o["workers"], progress=o["progress"],
                                                     desc=f"{ctx.system} footprints",
                                                     store=o["store"]()), strict=True))
        fp.wanted = []
    ideal, sim, sp, ip = build()
    if fp.wanted:  # every footprint was listed on the first pass
        raise RuntimeError("footprint inverses requested after the batch")
    if mv.any_wetting:
        missing = [ctx.names[j] for j, r in enumerate(ideal.end_routes) if "nothing measured" in r]
        for name in missing:
            warnings.warn(f"pure {name}: no measured gamma_sl, contact angle or diameter; the "
                          f"ideal line's end comes from the equation of state ({ctx.eos})",
                          MixwetWarning, stacklevel=3)
        lost = ideal.spreads & ~sim.spreads & np.isfinite(sim.theta)
        if missing and lost.any():  # the fallback gives no ideal drop where a measured one exists
            raise InputError(
                "measured", f"no wetting data of pure {' and '.join(missing)}",
                "rows at x1 = 0 and 1 (the pure liquids, the ideal line's ends) with gamma_sl, "
                "contact_angle or diameter",
                f"the equation of state ({ctx.eos}) gives complete wetting there on "
                f"{ctx.substrate.name}: no ideal drop at {int(lost.sum())} measured compositions")
    return _Sides(ideal, sim, sp, ip, fp)


# --- step 2: solve ------------------------------------------------------------------------

def solve_tasks(tasks, *, scheduler: Any = "serial", workers: int | None = None,
                progress: bool = False, desc: str = "drops", store=None, chains=None) -> list:
    """Solve drop tasks (:class:`DropTask`) and footprint inverses
    (:class:`~mixwet.analysis.deviation_inputs.FootprintTask`), in order.

    Parameters
    ----------
    tasks : list
        The tasks (picklable).
    scheduler, workers, progress, desc
        See :func:`mixwet.analysis.sweep.parallel_map`.
    store : Checkpoint, optional
        A checkpoint store (:class:`mixwet.analysis.checkpoint.Checkpoint`): tasks found in it
        are not solved again, and every new result is stored as it completes.
    chains : list, optional
        A label per task (None: none); the tasks of a label form a chain in list order. A
        drop task starts from the result of its previous task in the chain, or else of its
        next one, if that is solved when it is handed out (stored or just solved; with the
        serial scheduler always the previous one): where the effective groove model
        searches its pinning edge, it starts at that neighbour's
        (:class:`~mixwet.wetting.mesh.substrates.effective.BandStart`). Tasks are handed
        out so that few start without one: a worker that finds no task with a solved
        neighbour takes the chain task farthest from those handed out (with two workers on
        one chain, the second starts at its other end). A start changes which solves the
        search makes, not its answer, so the results do not depend on the labels, the order
        or the scheduler.

    Returns
    -------
    list
        A :class:`~mixwet.DropResult` or :class:`~mixwet.FootprintResult` per task, or a
        :class:`SolveFailure` where it could not be solved.
    """
    from .sweep import iter_map

    tasks = list(tasks)
    if not tasks:
        return []
    # identical tasks are solved once (e.g. both sides' drops of a pure liquid)
    uniq = list(dict.fromkeys(tasks))
    if len(uniq) < len(tasks):
        labels = None
        if chains is not None:   # a repeated task keeps the label of its first occurrence
            first = {}
            for t, c in zip(tasks, chains, strict=True):
                first.setdefault(t, c)
            labels = [first[t] for t in uniq]
        solved = solve_tasks(uniq, scheduler=scheduler, workers=workers, progress=progress,
                             desc=desc, store=store, chains=labels)
        by_task = dict(zip(uniq, solved, strict=True))
        return [by_task[t] for t in tasks]
    keys = [_task_key(t) for t in tasks] if store is not None else [None] * len(tasks)
    have = store.get_objects(keys) if store is not None else {}
    out = [have.get(k) if k is not None else None for k in keys]
    todo = [(i, t) for i, t in enumerate(tasks) if keys[i] is None or keys[i] not in have]
    before = _chain_links(chains, len(tasks))
    after, pos = _chain_order(chains, before)

    def neighbour(i):
        # the solved chain neighbour a task starts from: the previous one, else the next one
        for j in (before[i], after[i]):
            if j is not None and out[j] is not None:
                return j
        return None

    def handed_out():
        # read lazily by iter_map, one task per free worker (see _pick); serially, the order
        pending = [i for i, _ in todo]
        task = dict(todo)
        taken = {i for i in range(len(tasks)) if out[i] is not None}   # stored
        while pending:
            i = pending.pop(_pick(pending, chains, pos, neighbour, taken))
            taken.add(i)
            j = neighbour(i)
            start = _band_start(out[j]) if j is not None else None
            yield i, (task[i] if start is None else _Started(task[i], start))

    # one task per chunk: a drop costs milliseconds to seconds, far more than handing it out,
    # and the costly ones (pinned grooved drops) sit together in composition; chained tasks
    # one per worker in flight, so that a freed worker's next task sees every finished result
    chained = any(b is not None for b in before)
    for i, r in iter_map(_run_task, handed_out(), len(todo), scheduler=scheduler, workers=workers,
                         chunksize=1, progress=progress, desc=desc,
                         done=len(tasks) - len(todo), in_flight=1 if chained else 2):
        if store is not None:
            store.put_object(keys[i], r)
        out[i] = r
    return out


def _task_key(task) -> str:
    """Key of a solve task: its exact inputs (scene, tier, tol; or the footprint's inputs) and
    the mixwet version."""
    from .. import __version__
    from .checkpoint import digest

    return digest({"mixwet": __version__, "task": task})


@dataclass(frozen=True)
class _Started:
    """A drop task handed out with the band start of its chain's neighbour (see
    :func:`solve_tasks`); its result is stored under the task's own key."""

    task: Any
    band_start: Any


def _chain_links(chains, n) -> list:
    """Per task, the index of the previous task with the same label (None: none)."""
    before = [None] * n
    if chains is None:
        return before
    last = {}
    for i, c in enumerate(chains):
        if c is not None:
            before[i] = last.get(c)
            last[c] = i
    return before


def _pick(pending, chains, pos, neighbour, taken) -> int:
    """Which of the ``pending`` task indices to hand out next (its place in ``pending``): the
    first that has no chain, heads its chain (``pos`` 0) or has a solved chain neighbour
    (``neighbour(i)`` not None); else the chain task farthest (in chain positions ``pos``)
    from every task of its chain in ``taken`` (handed out or solved), the first of equals.
    So a second worker takes a chain from its far end, and the chain's other tasks then
    start from a neighbour.

    Examples
    --------
    >>> chains, pos = ["a"] * 5, [0, 1, 2, 3, 4]
    >>> _pick([0, 1, 2, 3, 4], chains, pos, lambda i: None, set())   # the chain's head
    0
    >>> _pick([1, 2, 3, 4], chains, pos, lambda i: None, {0})        # 0 in flight: the far end
    3
    >>> _pick([2, 3], chains, pos, lambda i: 4 if i == 3 else None, {0, 1, 4})  # 4 solved
    1
    """
    for k, i in enumerate(pending):
        if chains is None or chains[i] is None or pos[i] == 0 or neighbour(i) is not None:
            return k

    def distance(i):
        return min((abs(pos[i] - pos[q]) for q in taken if chains[q] == chains[i]),
                   default=math.inf)
    return max(range(len(pending)), key=lambda k: (distance(pending[k]), -k))


def _chain_order(chains, before) -> tuple[list, list]:
    """From the previous-task links ``before`` (:func:`_chain_links`): per task the index of
    the next task with its label, and its place in its label's chain (0, 1, ...); None
    where a task has no label (or no next task)."""
    n = len(before)
    after, place = [None] * n, [None] * n
    for i, b in enumerate(before):
        if b is not None:
            after[b] = i
        if chains is not None and chains[i] is not None:
            place[i] = 0 if b is None else place[b] + 1
    return after, place


def _band_start(result):
    """The effective groove model's start a solved drop gives its neighbour, or None."""
    if result is None or not getattr(result, "extra", None):
        return None
    from ..wetting.mesh.substrates.effective import BandStart

    return BandStart.from_result(result)


def _run_task(task):
    """One task; a failure comes back as a :class:`SolveFailure` value."""
    from ..wetting.inverse import contact_angle_from_footprint
    from ..wetting.solve import solve

    extra = {}
    if isinstance(task, _Started):
        task, extra = task.task, {"band_start": task.band_start}
    try:
        if isinstance(task, di.FootprintTask) and task.grooved:
            return contact_angle_from_footprint(
                volume=task.volume, surface_tension=task.surface_tension,
                substrate=task.substrate, diameter_parallel=task.diameter_parallel,
                diameter_perpendicular=task.diameter_perpendicular,
                uncertainty_parallel=task.uncertainty_parallel,
                uncertainty_perpendicular=task.uncertainty_perpendicular,
                density=task.density, gravity=task.gravity, gamma_sv=task.gamma_sv, tol=task.tol)
        if isinstance(task, di.FootprintTask):
            return contact_angle_from_footprint(
                volume=task.volume, surface_tension=task.surface_tension, diameter=task.diameter,
                density=task.density, gravity=task.gravity, gamma_sv=task.gamma_sv, tol=task.tol)
        return solve(task.scene, method=task.method, tol=task.tol, **extra)
    except ConvergenceError as e:
        return SolveFailure("not converged", str(e))
    except InputError as e:
        regime = getattr(e, "regime", None)  # a wicking footprint, or one in a regime's gap
        if regime is not None:
            return SolveFailure("wicks" if regime == "wicks" else "regime gap", str(e), regime)
        return SolveFailure("input", str(e), e.valid)
    except MixwetError as e:  # a scene this tier cannot treat (options were checked up front)
        return SolveFailure("not solved", str(e))


def _drop_tasks(ctx, inp: di.SideInputs, o, rows) -> list:
    from ..wetting.scene import Scene

    out = []
    for i in rows:
        scene = Scene(volume=float(ctx.volume[i]), surface_tension=float(inp.gamma_lv[i]),
                      contact_angle=0.0 if inp.spreads[i] else float(inp.theta[i]),
                      density=float(ctx.density[i]), gravity=ctx.gravity,
                      substrate=ctx.geometry, spreads=bool(inp.spreads[i]))
        out.append(DropTask(scene, o["method"], o["tol"]))
    return out


def _solve_sides(ctx, sides: _Sides, o) -> dict:
    """Every drop of both sides and of their perturbations, solved in one batch. A perturbed
    simulated drop whose inputs did not move reuses the unperturbed result."""
    n = ctx.n
    jobs = []  # (key, row, inputs)

    def add(key, inp, rows):
        for i in rows:
            jobs.append((key, i, inp))

    def solvable(inp):
        return [i for i in range(n) if inp.failure[i] is None and np.isfinite(inp.theta[i])]

    add("ideal", sides.ideal, solvable(sides.ideal))
    add("sim", sides.sim, solvable(sides.sim))
    base = sides.sim
    for j, (_, inp) in enumerate(sides.sim_pert):
        moved = [i for i in solvable(inp) if (inp.gamma_lv[i], inp.theta[i], inp.spreads[i])
                 != (base.gamma_lv[i], base.theta[i], base.spreads[i])]
        add(("sim", j), inp, moved)
    for j, (_, inp) in enumerate(sides.ideal_pert):
        add(("ideal", j), inp, solvable(inp))
    tasks = [_drop_tasks(ctx, inp, o, [i])[0] for _, i, inp in jobs]
    known = _inverse_drops(ctx, sides, o)
    todo = [t for t in tasks if t not in known]
    # on grooves each side (and perturbation) is a chain in composition order: a drop's
    # pinning-edge search starts at its neighbour's edge (a start, not an answer)
    label = {t: key for t, (key, _, _) in zip(tasks, jobs, strict=True)} if ctx.grooved else {}
    got = dict(zip(todo, solve_tasks(todo, scheduler=o["scheduler"], workers=o["workers"],
                                     progress=o["progress"], desc=f"{ctx.system} drops",
                                     store=o["store"](),
                                     chains=[label.get(t) for t in todo] if label else None),
                   strict=True))
    solved = [known[t] if t in known else got[t] for t in tasks]
    out = {"ideal": [None] * n, "sim": [None] * n}
    for j in range(len(sides.sim_pert)):
        out[("sim", j)] = [None] * n
    for j in range(len(sides.ideal_pert)):
        out[("ideal", j)] = [None] * n
    for (key, i, _), r in zip(jobs, solved, strict=True):
        out[key][i] = r
    for side, inp in (("ideal", sides.ideal), ("sim", sides.sim)):
        for i in range(n):
            if out[side][i] is None:
                out[side][i] = inp.failure[i] or SolveFailure("not solved", "no input")
    for j in range(len(sides.sim_pert)):  # unmoved rows: the unperturbed drop
        key = ("sim", j)
        out[key] = [out["sim"][i] if r is None else r for i, r in enumerate(out[key])]
    return out


def _inverse_drops(ctx, sides: _Sides, o) -> dict:
    """Drops the groove-aware footprint inverses already solved: the forward solve at each
    answer, keyed by the drop task it is (same scene, tier choice and tol), so the simulated
    drop built from a measured footprint is not solved twice."""
    known = {}
    if not ctx.grooved or o["method"] != "auto":
        return known
    for task, r in sides.footprints.results.items():
        fwd = getattr(r, "forward", None)
        if fwd is None or task.tol != o["tol"]:
            continue
        from ..wetting.scene import Scene

        scene = Scene(volume=task.volume, surface_tension=task.surface_tension,
                      contact_angle=float(r.contact_angle), density=task.density,
                      gravity=task.gravity, substrate=task.substrate)
        known[DropTask(scene, o["method"], o["tol"])] = fwd
    return known


# --- step 3: tabulate ---------------------------------------------------------------------

def _tabulate(ctx, sides: _Sides, results, meas, o):
    import pandas as pd

    n = ctx.n
    ideal, sim = sides.ideal, sides.sim
    tab = pd.DataFrame({
        "system": ctx.system, "basis": o["basis"], "x1": ctx.x,
        "percent": np.round(100.0 * ctx.x, 10), "x1_mole": ctx.x_mole, "T_K": ctx.T,
        "substrate": _substrate_label(o["substrate"], o["surface"]), "surface": o["surface"],
        "volume_m3": ctx.volume, "density_kg_per_m3": ctx.density,
        "gravity_m_per_s2": ctx.gravity,
        "gamma_lv_ideal_N_per_m": ideal.gamma_lv, "gamma_lv_ideal_source": ideal.gamma_lv_source,
        "gamma_sl_ideal_N_per_m": ideal.gamma_sl, "gamma_sl_ideal_source": ideal.gamma_sl_source,
        "gamma_sv_N_per_m": ctx.gamma_sv,
        "gamma_lv_sim_N_per_m": sim.gamma_lv, "gamma_lv_sim_source": sim.gamma_lv_source,
        "gamma_sl_sim_N_per_m": sim.gamma_sl, "gamma_sl_sim_source": sim.gamma_sl_source,
        "gamma_lv_excess_N_per_m": sim.gamma_lv - ideal.gamma_lv,
    })
    if meas is not None:
        for q, col in (("sigma", "gamma_lv_sim_uncertainty_N_per_m"),
                       ("contact_angle", "contact_angle_sim_uncertainty_deg"),
                       ("gamma_sl", "gamma_sl_sim_uncertainty_N_per_m")):
            ucol = f"{di.QUANTITIES[q]}_uncertainty"
            if ucol in meas:
                u = meas[ucol].to_numpy(dtype=float)
                have = np.isfinite(meas[di.QUANTITIES[q]].to_numpy(dtype=float))
                tab[col] = np.where(have, u, np.nan) if q != "sigma" else np.where(have, u, 0.0)
        if "diameter_kind" in meas:
            tab["diameter_kind"] = meas["diameter_kind"].astype(str).to_numpy()
    notes = [""] * n
    for side, inp in (("ideal", ideal), ("sim", sim)):
        tab[f"contact_angle_{side}_deg"] = inp.theta
        _result_columns(tab, side, results[side], notes)
    _gravity_columns(tab, ctx, sim)
    if meas is not None and "diameter_m" in meas and not ctx.grooved:
        _measured_columns(tab, meas, ctx, sim)
    if meas is not None and ctx.grooved and any(f"diameter_{q}_m" in meas for q in _EXTENTS):
        _grooved_measured_columns(tab, meas, sim)
    tab["by_construction"] = _by_construction(tab, ctx, sides)
    if ctx.grooved:
        _regime_columns(tab, sides, results, notes)
    tab["note"] = notes
    return tab


_EXTENTS = ("parallel", "perpendicular")


def _grooved_measured_columns(tab, meas, sim):
    """Measured extents along / across the grooves, their aspect ratio and the groove-aware
    inverse's answer (angle, gamma_sl, error bound, misfit of the fit to both extents)."""
    n = len(tab)

    def col(c):
        return meas[c].to_numpy(dtype=float) if c in meas else np.full(n, np.nan)

    par, perp = col("diameter_parallel_m"), col("diameter_perpendicular_m")
    tab["diameter_parallel_measured_m"] = par
    tab["diameter_perpendicular_measured_m"] = perp
    with np.errstate(invalid="ignore", divide="ignore"):
        tab["aspect_ratio_measured"] = par / perp
    # the mean of the two extents, as the mesh tier's base_diameter on grooves
    tab["diameter_measured_m"] = 0.5 * (par + perp)
    u = {q: col(f"diameter_{q}_m_uncertainty") for q in _EXTENTS}
    if any(np.isfinite(v).any() for v in u.values()):
        for q in _EXTENTS:
            tab[f"diameter_{q}_measured_uncertainty_m"] = u[q]
        with np.errstate(invalid="ignore", divide="ignore"):
            tab["aspect_ratio_measured_uncertainty"] = tab["aspect_ratio_measured"] * np.sqrt(
                (u["parallel"] / par) ** 2 + (u["perpendicular"] / perp) ** 2)
    res = sim.footprint_result or [None] * n

    def attr(name, default=math.nan):
        return [getattr(r, name) if r is not None else default for r in res]

    tab["contact_angle_footprint_deg"] = sim.footprint_angle
    tab["gamma_sl_footprint_N_per_m"] = sim.footprint_gamma_sl
    tab["contact_angle_footprint_error_deg"] = np.asarray(attr("contact_angle_error"), float)
    unc = [v if v is not None else math.nan for v in attr("contact_angle_uncertainty")]
    tab["contact_angle_footprint_uncertainty_deg"] = np.asarray(unc, float)
    tab["footprint_misfit"] = np.asarray(attr("misfit"), float)
    tab["footprint_converged"] = attr("converged", False)
    with np.errstate(invalid="ignore", divide="ignore"):
        tab["difference_rel"] = tab["diameter_sim_m"].to_numpy(dtype=float) / tab[
            "diameter_measured_m"].to_numpy(dtype=float) - 1.0


def _regime_columns(tab, sides, results, notes):
    """Per row, the groove model's regime (``regime``: e.g. ``"effective, Gibbs limit"``,
    ``"wicks"``, ``"regime gap: ..."``), the regimes of both drops and of the footprint's
    answer, and ``regime_change``: the row sits at a change of regime (a drop's regime differs
    from a neighbour's, the footprint lies at a jump of the forward model, or in a gap)."""
    from ..wetting.inverse_patterned import regime_of

    n = len(tab)

    def reg(r):
        if isinstance(r, SolveFailure):
            return "wicks" if r.kind == "wicks" else (r.valid if r.kind == "regime gap" else "failed")
        return regime_of(r) if _is_drop(r) else "failed"

    ideal = [reg(r) for r in results["ideal"]]
    sim = [reg(r) for r in results["sim"]]
    fp = sides.sim.footprint_result or [None] * n
    tab["regime_ideal"] = ideal
    tab["regime_sim"] = sim
    tab["regime_footprint"] = [r.regime if r is not None else "" for r in fp]
    jump = np.array([bool(r is not None and r.at_jump) for r in fp])
    tab["footprint_at_jump"] = jump
    regime = []
    for i in range(n):
        if sim[i] == "wicks" or sim[i].startswith("regime gap"):
            regime.append(sim[i])
        else:
            regime.append(sim[i] + (" (footprint at a jump of the model)" if jump[i] else ""))
        if sim[i] == "wicks":
            notes[i] = _join(notes[i], "wicks (r cos theta_Y >= 1: the grooves take the liquid, no "
                             "drop): a result of the groove model, not a failure")
        elif sim[i].startswith("regime gap"):
            notes[i] = _join(notes[i], "the measured footprint falls in the gap a change of the "
                             "groove model's regime leaves (no Young angle reproduces it)")
    tab["regime"] = regime
    tab["regime_change"] = regime_changes(ideal, sim, jump)
    # a wicking or gap row is a result: its note says so; the failure wording goes
    for i in range(n):
        if sim[i] == "wicks" or sim[i].startswith("regime gap"):
            notes[i] = "; ".join(p for p in notes[i].split("; ") if not p.startswith(
                ("simulated drop wicks", "simulated drop regime gap", "simulated drop spreads")))


def regime_changes(regime_ideal, regime_sim, at_jump) -> np.ndarray:
    """Rows that sit at a change of regime: the (ideal, simulated) regime pair differs from
    that of the previous or next row, the footprint is at a jump, or the row is a gap.

    Parameters
    ----------
    regime_ideal, regime_sim : sequence of str
        Regimes of the two drops per row, in composition order.
    at_jump : sequence of bool

    Returns
    -------
    ndarray of bool

    Examples
    --------
    >>> regime_changes(["a", "a", "a"], ["a", "b", "b"], [False, False, False]).tolist()
    [True, True, False]
    """
    pair = list(zip(regime_ideal, regime_sim, strict=True))
    n = len(pair)
    out = np.array([bool(j) or str(s).startswith("regime gap") for j, s in
                    zip(at_jump, regime_sim, strict=True)], dtype=bool)
    for i in range(n - 1):
        if pair[i] != pair[i + 1]:
            out[i] = out[i + 1] = True
    return out


def _gravity_columns(tab, ctx, sim):
    """Bond number, the zero-gravity cap at the simulated angle and the cost of neglecting
    gravity, D_sim / D_cap - 1."""
    from ..wetting.cap import cap_geometry

    th = tab["contact_angle_sim_deg"].to_numpy(dtype=float)
    ok = np.isfinite(th) & (th > 0) & (th < 180) & ~tab["spreads_sim"].to_numpy(dtype=bool)
    D0 = np.full(ctx.n, np.nan)
    if ok.any():
        D0[ok] = np.asarray(cap_geometry(ctx.volume[ok], th[ok])["base_diameter"], dtype=float)
    rho_g = ctx.density * ctx.gravity
    tab["bond_number_sim"] = rho_g * ctx.volume ** (2.0 / 3.0) / sim.gamma_lv
    tab["diameter_sim_zero_gravity_m"] = D0
    tab["gravity_cost_rel"] = tab["diameter_sim_m"].to_numpy(dtype=float) / D0 - 1.0


def _measured_columns(tab, meas, ctx, sim):
    D_m = meas["diameter_m"].to_numpy(dtype=float)
    tab["diameter_measured_m"] = D_m
    if "diameter_m_uncertainty" in meas:
        u = meas["diameter_m_uncertainty"].to_numpy(dtype=float)
        tab["diameter_measured_uncertainty_m"] = u
        tab["contact_angle_footprint_uncertainty_deg"] = np.abs(sim.footprint_dtheta) * u
    tab["contact_angle_footprint_deg"] = sim.footprint_angle
    tab["gamma_sl_footprint_N_per_m"] = sim.footprint_gamma_sl
    with np.errstate(invalid="ignore", divide="ignore"):
        tab["difference_rel"] = tab["diameter_sim_m"].to_numpy(dtype=float) / D_m - 1.0


def _by_construction(tab, ctx, sides):
    """Per row, the series that are zero by construction there, and why."""
    n = ctx.n
    out = [""] * n
    fp_same = ctx.footprint == "consistent"
    for i in range(n):
        what = []
        pure = abs(ctx.x_mole[i] - 1.0) <= 1e-9 or abs(ctx.x_mole[i]) <= 1e-9
        if pure and ctx.ideal_model == "ideal" and ctx.ideal_eos == "ideal":
            what.append("deviation_sim (pure end of the ideal line)")
            if "diameter_measured_m" in tab and fp_same and np.isfinite(tab["diameter_measured_m"].iloc[i]) \
                    and str(sides.sim.gamma_sl_source[i]).startswith("footprint"):
                what.append("deviation_measured (the ideal end is this measured diameter)")
        if "diameter_measured_m" in tab and fp_same and \
                str(sides.sim.gamma_sl_source[i]).startswith("footprint"):
            what.append("difference (simulated from this measured diameter)")
        out[i] = "; ".join(what)
    return out


def _result_columns(tab, side, results, notes):
    def col(name, default=math.nan):
        return [getattr(r, name) if _is_drop(r) else default for r in results]

    spr = np.array([_is_drop(r) and bool(r.spreads) for r in results])
    tab[f"diameter_{side}_m"] = np.asarray(col("base_diameter"), dtype=float)
    # a spreading film has no finite equilibrium: energy and areas are left out (NaN, the
    # note column says why) rather than shown as the solver's limiting 0 / inf
    tab[f"energy_{side}_J"] = np.where(spr, np.nan, np.asarray(col("energy"), dtype=float))
    lv = np.where(spr, np.nan, np.asarray(col("lv_area"), dtype=float))
    sl = np.where(spr, np.nan, np.asarray(col("contact_area"), dtype=float))
    tab[f"lv_area_{side}_m2"] = lv
    tab[f"contact_area_{side}_m2"] = sl
    tab[f"total_area_{side}_m2"] = lv + sl
    tab[f"apparent_angle_{side}_deg"] = np.asarray(col("contact_angle"), dtype=float)
    par = np.asarray(col("base_diameter_parallel"), dtype=float)
    if np.isfinite(par).any():  # anisotropic drops (mesh tier): extents along / across x
        tab[f"diameter_parallel_{side}_m"] = par
        tab[f"diameter_perpendicular_{side}_m"] = np.asarray(col("base_diameter_perpendicular"),
                                                             dtype=float)
        tab[f"aspect_ratio_{side}"] = np.asarray(col("aspect_ratio"), dtype=float)
    tab[f"error_estimate_{side}"] = np.asarray(col("error_estimate"), dtype=float)
    tab[f"tier_{side}"] = col("tier", "failed")
    tab[f"converged_{side}"] = [_is_drop(r) and bool(r.converged) for r in results]
    tab[f"spreads_{side}"] = spr
    what = "ideal" if side == "ideal" else "simulated"
    for i, r in enumerate(results):
        if not _is_drop(r):
            notes[i] = _join(notes[i], f"{what} drop {r}")
        elif r.spreads:
            notes[i] = _join(notes[i], f"{what} drop spreads (complete wetting: no finite diameter)")
        elif not r.converged:
            notes[i] = _join(notes[i], f"{what} drop not converged: {r.reason}")


def _is_drop(r) -> bool:
    return r is not None and not isinstance(r, SolveFailure)


def _drop_or_none(r):
    return r if _is_drop(r) else None


def _join(a, b):
    return b if not a else f"{a}; {b}"


# --- step 4: normalise --------------------------------------------------------------------

def _normalise_step(tab, norm):
    """Normalised diameters and their differences; returns the support (rows where every
    diameter series is finite, over which the normalising statistic is taken)."""
    D_i = tab["diameter_ideal_m"].to_numpy(dtype=float)
    D_s = tab["diameter_sim_m"].to_numpy(dtype=float)
    support = np.isfinite(D_i) & np.isfinite(D_s)
    has_m = "diameter_measured_m" in tab
    if has_m:
        D_m = tab["diameter_measured_m"].to_numpy(dtype=float)
        if np.isfinite(D_m).any():  # on grooves one extent alone may be measured
            support &= np.isfinite(D_m)
    tab["diameter_norm_ideal"] = _normalise(D_i, norm, support)
    tab["diameter_norm_sim"] = _normalise(D_s, norm, support)
    tab["deviation_sim"] = tab["diameter_norm_sim"] - tab["diameter_norm_ideal"]
    both = np.isfinite(D_s) & np.isfinite(D_i)
    tab["rel_deviation_sim"] = np.where(both, D_s / np.where(both, D_i, 1.0) - 1.0, np.nan)
    if has_m:
        tab["diameter_norm_measured"] = _normalise(D_m, norm, support)
        tab["deviation_measured"] = tab["diameter_norm_measured"] - tab["diameter_norm_ideal"]
        tab["difference"] = tab["diameter_norm_sim"] - tab["diameter_norm_measured"]
    if "regime" in tab and "diameter_parallel_sim_m" in tab and "diameter_parallel_ideal_m" in tab:
        _extent_deviations(tab, norm, support)  # grooves only (regime columns)
    return support


def _extent_deviations(tab, norm, support):
    """On grooves: the deviations of each extent (normalised as the diameters) and of the
    aspect ratio D_par / D_perp (dimensionless, not normalised):

        deviation_<q>_sim = Dn_<q>,sim - Dn_<q>,ideal     (q: parallel, perpendicular)
        deviation_aspect_ratio_sim = AR_sim - AR_ideal

    and with measured extents ``deviation_<q>_measured``, ``difference_<q>`` (sim - measured)
    and ``deviation_aspect_ratio_measured``, ``difference_aspect_ratio``."""
    sides = ["ideal", "sim"] + (["measured"] if "aspect_ratio_measured" in tab else [])
    for q in _EXTENTS:
        sup = support.copy()
        for side in sides:
            D = tab[f"diameter_{q}_{side}_m"].to_numpy(dtype=float)
            if np.isfinite(D).any():
                sup &= np.isfinite(D)
        for side in sides:
            D = tab[f"diameter_{q}_{side}_m"].to_numpy(dtype=float)
            tab[f"diameter_{q}_norm_{side}"] = _normalise(D, norm, sup)
        tab[f"deviation_{q}_sim"] = tab[f"diameter_{q}_norm_sim"] - tab[f"diameter_{q}_norm_ideal"]
        if "measured" in sides:
            tab[f"deviation_{q}_measured"] = (tab[f"diameter_{q}_norm_measured"]
                                              - tab[f"diameter_{q}_norm_ideal"])
            tab[f"difference_{q}"] = tab[f"diameter_{q}_norm_sim"] - tab[f"diameter_{q}_norm_measured"]
    tab["deviation_aspect_ratio_sim"] = tab["aspect_ratio_sim"] - tab["aspect_ratio_ideal"]
    if "measured" in sides:
        tab["deviation_aspect_ratio_measured"] = tab["aspect_ratio_measured"] - tab["aspect_ratio_ideal"]
        tab["difference_aspect_ratio"] = tab["aspect_ratio_sim"] - tab["aspect_ratio_measured"]


def _check_normalise(normalise):
    if isinstance(normalise, str):
        return choice("normalise", normalise, NORMALISATIONS)
    return float(in_range("normalise", normalise, 0, None, lo_open=True, unit="m"))


def _norm_scale(D, norm, support):
    """The number a diameter series is divided by [m] (1 for ``"none"``), taken over the
    compositions in ``support`` (where every series is finite), in composition order."""
    if not isinstance(norm, str):
        return norm
    if norm == "none":
        return 1.0
    fin = np.asarray(D, dtype=float)[support]
    if fin.size == 0:
        return math.nan
    return {"max": fin.max(), "mean": fin.mean(), "first": fin[0], "last": fin[-1]}[norm]


def _normalise(D, norm, support):
    D = np.asarray(D, dtype=float)
    return np.where(np.isfinite(D), D / _norm_scale(D, norm, support), np.nan)


# --- step 5: propagate --------------------------------------------------------------------

def _spread(results_base, perturbed):
    """sqrt(sum of squared diameter changes) over the perturbations [m]."""
    D = np.array([r.base_diameter if _is_drop(r) else np.nan for r in results_base])
    var = np.zeros(len(D))
    for res in perturbed:
        Dp = np.array([r.base_diameter if _is_drop(r) else np.nan for r in res])
        with np.errstate(invalid="ignore"):
            var += (Dp - D) ** 2
    return np.sqrt(var)


def _propagate(tab, ctx, sides: _Sides, results, norm, support) -> dict:
    """Diameter uncertainties of both sides; returns the flagger's series -> uncertainty."""
    series = {"deviation_sim": None}
    if sides.sim_pert:
        u = _spread(results["sim"], [results[("sim", j)] for j in range(len(sides.sim_pert))])
        u = np.where(np.isinf(tab["diameter_sim_m"]), np.nan, u)
        tab["diameter_sim_uncertainty_m"] = u
        series["deviation_sim"] = u / _norm_scale(tab["diameter_sim_m"], norm, support)
    if sides.ideal_pert:
        u = _spread(results["ideal"], [results[("ideal", j)] for j in range(len(sides.ideal_pert))])
        tab["diameter_ideal_uncertainty_m"] = np.where(np.isinf(tab["diameter_ideal_m"]), np.nan, u)
    for side in ("sim", "ideal"):  # a perturbed drop that did not solve: say so, not a bare NaN
        col = f"diameter_{side}_uncertainty_m"
        if col in tab:
            lost = np.isfinite(tab[f"diameter_{side}_m"]) & ~np.isfinite(tab[col])
            for i in np.flatnonzero(lost.to_numpy()):
                tab.loc[i, "note"] = _join(tab.loc[i, "note"], f"{side} diameter uncertainty not "
                                           "propagated: a perturbed drop did not solve")
    if "diameter_measured_m" in tab:
        u_n = None
        if "diameter_measured_uncertainty_m" in tab:
            u_n = (tab["diameter_measured_uncertainty_m"].to_numpy(dtype=float)
                   / _norm_scale(tab["diameter_measured_m"], norm, support))
        series["deviation_measured"] = u_n
        series["difference"] = u_n
    if "deviation_aspect_ratio_sim" in tab:  # grooves: each extent and the aspect ratio
        for q in _EXTENTS:
            series[f"deviation_{q}_sim"] = None
            if f"deviation_{q}_measured" in tab:
                ucol = f"diameter_{q}_measured_uncertainty_m"
                u_q = None
                if ucol in tab:
                    sup = support & np.isfinite(tab[f"diameter_{q}_measured_m"].to_numpy(dtype=float))
                    u_q = (tab[ucol].to_numpy(dtype=float)
                           / _norm_scale(tab[f"diameter_{q}_measured_m"], norm, sup))
                series[f"deviation_{q}_measured"] = u_q
                series[f"difference_{q}"] = u_q
        series["deviation_aspect_ratio_sim"] = None
        if "deviation_aspect_ratio_measured" in tab:
            u_ar = (tab["aspect_ratio_measured_uncertainty"].to_numpy(dtype=float)
                    if "aspect_ratio_measured_uncertainty" in tab else None)
            series["deviation_aspect_ratio_measured"] = u_ar
            series["difference_aspect_ratio"] = u_ar
    return series


# --- step 6: flag -------------------------------------------------------------------------

_LABELS = {"deviation_sim": "simulated deviation", "deviation_measured": "measured deviation",
           "difference": "simulated - measured"}
for _q in ("parallel", "perpendicular", "aspect_ratio"):
    _w = _q.replace("_", " ")
    _LABELS[f"deviation_{_q}_sim"] = f"simulated {_w} deviation"
    _LABELS[f"deviation_{_q}_measured"] = f"measured {_w} deviation"
    _LABELS[f"difference_{_q}"] = f"simulated - measured {_w}"


def _scale_column(tab, name):
    """The normalised series whose magnitude sets a deviation's no-sign threshold."""
    side = "measured" if name.endswith("_measured") else "sim"
    for q in ("parallel", "perpendicular"):
        if q in name:
            return f"diameter_{q}_norm_{side}"
    if "aspect_ratio" in name:
        return f"aspect_ratio_{side}"
    return f"diameter_norm_{side}"


def _flag_step(tab, series, o, support=None):
    """Flag and reason columns from the anomaly flagger on each deviation series; points where a
    series is zero by construction are not tested, and differences below the solver's
    resolution have no sign (on grooves: :func:`_drop_resolution`, over the rows ``support``
    the diameters are normalised on; None: every row)."""
    n = len(tab)
    flag = np.zeros(n, dtype=bool)
    reason = [""] * n
    x = tab["x1"].to_numpy()
    tests = {}
    constr = tab["by_construction"].astype(str).to_numpy()
    at_change = (tab["regime_change"].to_numpy(dtype=bool) if "regime_change" in tab
                 else np.zeros(n, dtype=bool))
    regime_note = [""] * n
    # on grooves the drops' own error estimates (bounds, far below tol where the model is
    # sharp) say what difference has no sign, per row
    est = None
    if "regime" in tab:
        est = _drop_resolution(tab, o["normalise"],
                               np.ones(n, dtype=bool) if support is None else support)
    for name, unc in series.items():
        y = tab[name].to_numpy(dtype=float)
        ok = np.isfinite(y)
        if est is not None and name.startswith("deviation") and name.endswith("_measured"):
            # at a pure end built from this measured footprint: zero up to the inverse's error
            ok &= ~np.array(["deviation_measured (" in c for c in constr])
        if name.startswith("difference"):  # zero by construction: not data about agreement
            skip = np.array(["difference (" in c for c in constr])
            if ok.any() and skip[ok].all():
                tests[name] = ("not tested: identical by construction (simulated from the "
                               "measured diameters)")
                continue
            ok &= ~skip
        u = None
        if unc is not None:
            u = np.asarray(unc, dtype=float)
            ok &= np.isfinite(u) & (u > 0)
        if ok.sum() < 3:
            continue
        # a difference below ~10 solver tolerances of the normalised diameters has no sign
        scale = float(np.nanmax(np.abs(tab[_scale_column(tab, name)])))
        zero_tol = 10.0 * o["tol"] * scale if est is None else est[ok] * scale
        f = flag_anomalies(x[ok], y[ok], None if u is None else u[ok], k=o["k"],
                           label=_LABELS[name], zero_tol=zero_tol)
        if f.outlier_test:
            tests[name] = "sign and smooth-fit"
        elif u is None:
            tests[name] = "sign only (no uncertainty: smooth-fit k-sigma test not applied)"
        else:
            tests[name] = (f"sign only ({int(ok.sum())} finite points: the smooth-fit k-sigma test "
                           "needs at least 7)")
        for j, i in enumerate(np.flatnonzero(ok)):
            if not f.flag[j]:
                continue
            if at_change[i] and not o["flag_regime_changes"]:
                regime_note[i] = _join(regime_note[i], f"{f.reason[j]} (at a regime change: not "
                                       "counted; flag_regime_changes=True counts it)")
                continue
            flag[i] = True
            reason[i] = _join(reason[i], f.reason[j])
    tab["flag"] = flag
    tab["flag_reason"] = reason
    if "regime" in tab:
        tab["regime_note"] = regime_note
    return tests


def _drop_resolution(tab, norm, support) -> np.ndarray:
    """Per row, the deviation below which a difference of normalised diameters has no sign on
    grooves [-, of the normalised scale]: the sum of the row's ideal and simulated drops' error
    estimates, which are bounds (measured on the effective model's held-out drops: true error
    over estimate at most 0.80, docs/methods/mesh.md), plus, where the two sides are normalised
    by different drops, the largest such sum over ``support`` (one of them normalises each
    side). With ``"first"`` or ``"last"`` at a pure end both sides share the normalising drop
    (one solve), whose error then scales the deviation itself; with ``"none"`` or a number
    nothing is normalised.

    Examples
    --------
    >>> import pandas as pd
    >>> t = pd.DataFrame({"error_estimate_ideal": [1e-3, 2e-3, 4e-3],
    ...                   "error_estimate_sim": [1e-3, 1e-3, float("nan")],
    ...                   "diameter_ideal_m": [1.0, 1.1, 1.2], "diameter_sim_m": [1.0, 1.2, 1.3]})
    >>> _drop_resolution(t, "first", np.ones(3, bool)).round(6).tolist()   # shared drop
    [0.002, 0.003, 0.004]
    >>> _drop_resolution(t, "max", np.ones(3, bool)).round(6).tolist()     # + 0.004
    [0.006, 0.007, 0.008]
    """
    e = (np.nan_to_num(tab["error_estimate_ideal"].to_numpy(dtype=float))
         + np.nan_to_num(tab["error_estimate_sim"].to_numpy(dtype=float)))
    extra = 0.0
    if isinstance(norm, str) and norm != "none" and support.any():
        rows = np.flatnonzero(support)
        shared = False
        if norm in ("first", "last"):
            r = rows[0] if norm == "first" else rows[-1]
            shared = tab["diameter_ideal_m"].iloc[r] == tab["diameter_sim_m"].iloc[r]
        if not shared:
            extra = float(e[rows].max())
    return e + extra


# --- metadata -----------------------------------------------------------------------------

def _meta(tab, ctx, mv, meas, o, tests):
    return dict(
        system=o["system"], basis=o["basis"], T_K=o["T"], substrate=tab["substrate"].iloc[0],
        surface=o["surface"], volume_m3=o["volume"], gravity_m_per_s2=o["gravity"], tol=o["tol"],
        models=list(o["models"]), eos=o["eos"], ideal_eos=o["ideal_eos"],
        footprint=o["footprint"], normalise=o["normalise_label"], k=o["k"],
        flag_regime_changes=o["flag_regime_changes"],
        measured=_measured_name(o["measured"]),
        measured_source=(str(meas["source"].iloc[0]) if meas is not None and "source" in meas
                         else ""),
        measured_wetting=bool(mv.any_wetting),
        ideal_gamma_lv_source=str(tab["gamma_lv_ideal_source"].iloc[0]),
        ideal_gamma_sl_source=str(tab["gamma_sl_ideal_source"].iloc[0]),
        anomaly_tests=tests, n_points=len(tab), n_flagged=int(tab["flag"].sum()),
        n_unconverged=int(((~tab["converged_ideal"] | ~tab["converged_sim"]) & ~_regime_result(tab)).sum()),
        n_regime_results=int(_regime_result(tab).sum()))


def _regime_result(tab):
    """Rows whose simulated drop is a result of the groove model, not a failure: the
    footprint wicks or falls in the gap of a regime change."""
    if "regime" not in tab:
        return np.zeros(len(tab), dtype=bool)
    r = tab["regime"].astype(str)
    return (r.eq("wicks") | r.str.startswith("regime gap")).to_numpy()


def _substrate_for(substrate, surface):
    if isinstance(substrate, str):
        return _substrate_label(substrate, surface)
    if surface == "grooved" and (getattr(substrate, "kind", None) == "flat"
                                 or substrate.__class__.__name__ == "Flat"):
        raise InputError("surface", surface, "'smooth' for a flat substrate object (give a grooved "
                         "substrate, or a catalogue name, for 'grooved')")
    return substrate


def _substrate_label(substrate, surface):
    if not isinstance(substrate, str):
        return getattr(substrate, "name", type(substrate).__name__)
    s = substrate.strip()
    if surface == "grooved" and not s.lower().startswith("grooved"):
        return f"grooved-{s}"
    return s


def _measured_name(measured):
    if measured is None:
        return ""
    if isinstance(measured, str):
        return measured
    return getattr(measured, "attrs", {}).get("name", "user data") if hasattr(measured, "attrs") \
        else str(measured)


def bundled_measured_for(system: str) -> str | None:
    """Name of a bundled measured data set for ``system`` (e.g. ``"methanol-water"`` ->
    ``"vazquez1995-methanol-water"``), or None if mixwet bundles none.

    Parameters
    ----------
    system : str
        Binary mixture name, e.g. ``"methanol-water"``.

    Examples
    --------
    >>> bundled_measured_for("methanol-water")
    'vazquez1995-methanol-water'
    >>> bundled_measured_for("water-methanol")  # either order; compositions are converted
    'vazquez1995-methanol-water'
    >>> bundled_measured_for("methanol-ethanol")   # Konobeev & Lyapin 1970, 293.15 and 313.15 K
    'konobeev1970-methanol-ethanol'
    """
    from ..io.measured import bundled_names, load_measured

    want = di.canon(system)
    for name in bundled_names():
        df = load_measured(name)
        if "system" in df and {want, di.reverse(want)} & {di.canon(s) for s in df["system"].astype(str)}:
            return name
    return None
