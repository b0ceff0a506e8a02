"""Ideal-vs-measured (or non-ideal) drop diameters over a composition sweep: the seed's main analysis.

For every composition of a binary mixture two drops are solved on the same substrate:

* **ideal**: the seed's "Raoult's law" case: the mole-fraction line of the pure surface tensions
  (model ``models[0]``, default ``"ideal"``) and the mole-fraction line of the pure components'
  gamma_sl (``ideal_eos="ideal"``);
* **simulated** (non-ideal): measured gamma_lv where a measurement exists (gamma_sl then from the
  equation of state ``eos``, or from Young's equation where contact angles are measured, or as
  measured), otherwise the non-ideal model ``models[1]`` (default ``"butler"``).

Given measured drop or pore diameters, the measured side is also a diameter: the inverse of the
solver (:func:`mixwet.contact_angle_from_footprint`, the seed's method) turns each into a contact
angle and a gamma_sl.

Normalisation (parameter ``normalise``): every diameter series is divided by one of its own
values, so that simulated drops (mm) and measured pores (um) compare on one scale, as the seed's
"normalised diameter" does. The default, ``"first"``, divides by the diameter at the lowest
composition of the sweep (normally 0 %: the pure second component, e.g. pure ethanol for "%
methanol in ethanol"), where the ideal and the non-ideal liquid are the same, so the deviation
measures the mixture effect alone and starts from zero. ``"max"``, ``"mean"``, ``"last"``,
``"none"`` or a reference diameter [m] are the alternatives. The statistic is taken over the
compositions where all series are finite (spreading points have no diameter). The deviations
are differences of normalised diameters:

    deviation_sim      = Dn_sim - Dn_ideal
    deviation_measured = Dn_measured - Dn_ideal
    difference         = Dn_sim - Dn_measured

(``rel_deviation_sim = D_sim / D_ideal - 1`` is given unnormalised as well). Anomaly flags come
from :func:`mixwet.analysis.anomalies.flag_anomalies` on each deviation series.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validate import choice, finite_array, in_range
from ..errors import ConvergenceError, InputError, MixwetError
from ..wetting.scene import STANDARD_GRAVITY
from .anomalies import flag_anomalies
from .grids import seed_grid

__all__ = ["deviations", "run_deviations", "DeviationRun", "NORMALISATIONS", "bundled_measured_for"]

NORMALISATIONS = ("max", "mean", "first", "last", "none")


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
        given ``concentrations`` must be a subset of them).
    T : float
        Temperature [K]; with ``measured`` the rows at this temperature (within 0.05 K) are used.
    substrate : str or substrate object
        Catalogue name (``"polycarbonate"``) or a substrate object of the property layer.
    volume : float
        Drop volume [m^3]; default 9e-9 (the seed's 9 uL). Where the measured data have a
        ``volume_m3`` column, its values are used at their compositions.
    measured : str, path or DataFrame, optional
        Measured data: a bundled set name (e.g. ``"vazquez1995-methanol-water"``), a CSV path
        (see :func:`mixwet.load_measured` for the format) or a DataFrame in that format.
    basis : {"mole", "mass", "volume"}
        Composition basis of ``concentrations`` and of the output column ``x1``. The seed does
        not state its basis; the default here is mole fraction (the basis of its group's
        related spectroscopy paper) and every row carries its basis.
    models : (str, str)
        Mixture surface-tension models of the ideal reference and of the non-ideal side used
        where no measurement exists. Default ``("ideal", "butler")``.
    method : str
        Solver tier, see :func:`mixwet.solve`.
    **options
        Keyword options of :func:`run_deviations`: ``surface`` (``"smooth"``/``"grooved"``),
        ``eos``, ``ideal_eos``, ``tol``, ``gravity`` [m/s^2] (0: the seed's zero-gravity
        drops), ``normalise``, ``k``, ``scheduler``, ``workers``, ``progress``.

    Returns
    -------
    pandas.DataFrame
        One row per composition, sorted by composition. Columns (SI units in the names):
        ``system, basis, x1, percent, x1_mole, T_K, substrate, volume_m3``; for the ideal and
        simulated sides (suffix ``_ideal`` / ``_sim``): ``gamma_lv_*_N_per_m``,
        ``gamma_sl_*_N_per_m``, ``contact_angle_*_deg``, ``diameter_*_m``,
        ``diameter_norm_*``, ``energy_*_J``, ``lv_area_*_m2``, ``contact_area_*_m2``,
        ``total_area_*_m2`` (A_lv + A_sl; energy and areas NaN where the drop spreads, with
        the reason in ``note``; diameter inf there), ``tier_*``, ``converged_*``, ``spreads_*``;
        ``gamma_lv_sim_source``; ``deviation_sim``, ``rel_deviation_sim``; with measured
        diameters also ``diameter_measured_m``, ``diameter_norm_measured``,
        ``contact_angle_footprint_deg``, ``gamma_sl_footprint_N_per_m``,
        ``deviation_measured``, ``difference``; with measured uncertainties (of sigma, contact
        angle, gamma_sl, diameter) the ``*_uncertainty`` columns, including
        ``diameter_sim_uncertainty_m`` (one extra solve per point and uncertain input,
        first-order propagation), which the anomaly flagger's smooth-fit test then uses;
        then ``flag`` (bool), ``flag_reason`` and ``note`` (complete wetting, unconverged
        points); for anisotropic (mesh-tier) drops also ``diameter_parallel_*_m``,
        ``diameter_perpendicular_*_m`` and ``aspect_ratio_*``. ``table.attrs`` holds the run's
        metadata.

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
                   eos: str = "neumann", ideal_eos: str = "ideal", method: str = "auto",
                   tol: float | None = None, gravity: float = STANDARD_GRAVITY, normalise="first",
                   k: float = 3.0, scheduler: Any = "serial", workers: int | None = None,
                   progress: bool = False) -> DeviationRun:
    """:func:`deviations` keeping the solved drops (for the figures).

    Parameters
    ----------
    system, concentrations, T, substrate, volume, measured, basis, models, method
        As in :func:`deviations`.
    surface : {"smooth", "grooved"}
        Picks the default grid and, for a catalogue name, the grooved variant
        ``"grooved-<name>"`` (mesh tier).
    eos : {"neumann", "girifalco-good", "owrk"}
        gamma_sl equation of state of the simulated side. Default ``"neumann"``.
    ideal_eos : str
        gamma_sl rule of the ideal side; default ``"ideal"``, the seed's mole-fraction line of
        the pure liquids' gamma_sl.
    tol : float, optional
        Solver tolerance [-] (relative); default 1e-6 on smooth surfaces, 1e-2 on grooved ones,
        where the mesh tier's effective groove model takes seconds per drop at 1e-2 and tens
        of seconds at 1e-3.
    gravity : float
        Gravitational acceleration [m/s^2]; default 9.80665; 0 reproduces the seed's
        zero-gravity drops.
    normalise : str or float
        ``"first"`` (default: by the diameter at the lowest composition, see the module
        doc), ``"max"``, ``"mean"``, ``"last"``, ``"none"``, or a reference diameter [m];
        taken over the compositions where every diameter series is finite.
    k : float
        Anomaly threshold of the smooth-fit test in standard deviations [-]; default 3.
    scheduler : str or dask.distributed.Client
        ``"serial"`` (default), ``"local"``, ``"threads"`` or a Dask address / Client, see
        :func:`mixwet.analysis.sweep.parallel_map`.
    workers : int, optional
        Local workers.
    progress : bool
        tqdm progress bar on stderr.

    Returns
    -------
    DeviationRun
        ``table`` (the :func:`deviations` table), the solved drops ``ideal`` and
        ``simulated`` and ``meta``.
    """
    import pandas as pd

    from ..properties.wetting_inputs import wetting_inputs
    from ..scenes import substrate_geometry
    from ..wetting.scene import Scene
    from ..wetting.solve import METHODS
    from .sweep import parallel_map

    surface = choice("surface", surface, ["smooth", "grooved"])
    method = choice("method", method, METHODS)
    if tol is None:  # the mesh tier's grooved model costs seconds per drop at 1e-2
        tol = 1e-2 if surface == "grooved" else 1e-6
    tol = float(in_range("tol", tol, 0, 1, lo_open=True, hi_open=True))
    T = float(in_range("T", T, 0, None, lo_open=True, unit="K"))
    volume = float(in_range("volume", volume, 0, None, lo_open=True, unit="m^3"))
    gravity = float(in_range("gravity", gravity, 0, None, unit="m/s^2"))
    # checked here, before any drop is solved: the flagger sees k only with >= 3 points
    k = float(in_range("k", k, 0, None, lo_open=True, unit="standard deviations"))
    if isinstance(models, str) or len(models) != 2:
        raise InputError("models", models, "a pair (ideal model, non-ideal model), e.g. "
                         "('ideal', 'butler')")
    ideal_model, nonideal_model = models
    norm = _check_normalise(normalise)
    sub = _substrate_for(substrate, surface)

    meas = None
    if measured is not None:
        meas = _measured_at(measured, system, T, basis)
        xs = _pick_concentrations(concentrations, meas["x1"].to_numpy())
        meas = meas.set_index("x1").loc[xs].reset_index()
    elif concentrations is None:
        xs = seed_grid(surface) / 100.0
    else:
        xs = np.unique(in_range("concentrations", concentrations, 0, 1).ravel())
    n = len(xs)

    ideal = wetting_inputs(system, xs, T, sub, basis=basis, model=ideal_model, eos=ideal_eos)
    nonid = wetting_inputs(system, xs, T, sub, basis=basis, model=nonideal_model, eos=eos)
    geometry = substrate_geometry(ideal["substrate"])
    gsv = np.broadcast_to(np.asarray(nonid["gamma_sv"], dtype=float), (n,))
    rho = np.broadcast_to(np.asarray(nonid["density"], dtype=float), (n,))

    # --- the simulated (non-ideal) side: measured where measured, model otherwise ---------
    g_lv = np.broadcast_to(np.asarray(nonid["surface_tension"], dtype=float), (n,)).copy()
    g_sl = np.broadcast_to(np.asarray(nonid["gamma_sl"], dtype=float), (n,)).copy()
    src_lv = np.full(n, f"model: {nonideal_model}", dtype=object)
    src_sl = np.full(n, f"eos: {eos}", dtype=object)
    x_mole = np.asarray(_to_basis(system, xs, T, basis, "mole"), dtype=float)
    ctx = dict(substrate=nonid["substrate"], system=system, x_mole=x_mole)
    unc, th_meas = {}, None
    if meas is not None:
        g_lv, g_sl, src_lv, src_sl, unc, th_meas = _apply_measured(meas, g_lv, g_sl, src_lv,
                                                                   src_sl, gsv, ctx, eos)

    theta_i, spr_i = _angles(ideal["gamma_sv"], ideal["gamma_sl"], ideal["surface_tension"], n)
    theta_s, spr_s = _angles(gsv, g_sl, g_lv, n)

    def scenes(glv, th, spr):
        return [Scene(volume=float(vol[i]), surface_tension=float(glv[i]),
                      contact_angle=0.0 if spr[i] else float(th[i]), density=float(rho[i]),
                      gravity=gravity, substrate=geometry, spreads=bool(spr[i]))
                for i in range(n)]

    vol = np.full(n, volume)
    if meas is not None and "volume_m3" in meas:
        mv = meas["volume_m3"].to_numpy(dtype=float)
        vol = np.where(np.isfinite(mv), mv, vol)
    g_lv_i = np.broadcast_to(np.asarray(ideal["surface_tension"], dtype=float), (n,))
    tasks = [(s, method, tol) for s in scenes(g_lv_i, theta_i, spr_i) + scenes(g_lv, theta_s, spr_s)]
    # one extra solve per point and measured uncertainty: the diameter moved by one standard
    # uncertainty of that input (first-order propagation, inputs taken as independent)
    perturbed = _perturbed(g_lv, g_sl, src_sl, th_meas, gsv, ctx, eos, unc, n)
    for _, glv_p, th_p, spr_p in perturbed:
        tasks += [(s, method, tol) for s in scenes(glv_p, th_p, spr_p)]
    out = parallel_map(_solve_task, tasks, scheduler=scheduler, workers=workers,
                       progress=progress, desc=f"{system} drops")
    res_i, res_s = out[:n], out[n:2 * n]

    tab = pd.DataFrame({
        "system": system, "basis": basis, "x1": xs, "percent": np.round(100.0 * xs, 10), "x1_mole": x_mole,
        "T_K": T, "substrate": _substrate_label(substrate, surface), "surface": surface,
        "volume_m3": vol, "gravity_m_per_s2": gravity,
        "gamma_lv_ideal_N_per_m": g_lv_i,
        "gamma_sl_ideal_N_per_m": np.broadcast_to(np.asarray(ideal["gamma_sl"], dtype=float), (n,)),
        "gamma_sv_N_per_m": gsv,
        "gamma_lv_sim_N_per_m": g_lv, "gamma_lv_sim_source": src_lv,
        "gamma_sl_sim_N_per_m": g_sl, "gamma_sl_sim_source": src_sl,
    })
    for key, col in (("sigma", "gamma_lv_sim_uncertainty_N_per_m"),
                     ("contact_angle", "contact_angle_sim_uncertainty_deg"),
                     ("gamma_sl", "gamma_sl_sim_uncertainty_N_per_m")):
        if key in unc:
            tab[col] = unc[key]
    notes = [""] * n
    for side, res, th in (("ideal", res_i, theta_i), ("sim", res_s, theta_s)):
        tab[f"contact_angle_{side}_deg"] = th
        _result_columns(tab, side, res, notes)

    D_i = tab["diameter_ideal_m"].to_numpy()
    D_s = tab["diameter_sim_m"].to_numpy()
    # every series is normalised over the same compositions: those where all are finite
    support = np.isfinite(D_i) & np.isfinite(D_s)
    if meas is not None and "diameter_m" in meas:
        support &= np.isfinite(meas["diameter_m"].to_numpy(dtype=float))
    tab["diameter_norm_ideal"] = _normalise(D_i, norm, support)
    tab["diameter_norm_sim"] = _normalise(D_s, norm, support)
    tab["deviation_sim"] = tab["diameter_norm_sim"] - tab["diameter_norm_ideal"]
    both = np.isfinite(D_s) & np.isfinite(D_i)
    tab["rel_deviation_sim"] = np.where(both, D_s / np.where(both, D_i, 1.0) - 1.0, np.nan)
    series = {"deviation_sim": None}
    if perturbed:
        var = np.zeros(n)
        for j in range(len(perturbed)):
            D_up = np.array([r.base_diameter if hasattr(r, "base_diameter") else np.nan
                             for r in out[(2 + j) * n:(3 + j) * n]])
            fin = np.isfinite(D_up) & np.isfinite(D_s)
            var += np.where(fin, (np.where(fin, D_up, 0.0) - np.where(fin, D_s, 0.0)) ** 2, np.nan)
        uD = np.sqrt(var)
        tab["diameter_sim_uncertainty_m"] = uD
        series["deviation_sim"] = uD / _norm_scale(D_s, norm, support)

    if meas is not None and "diameter_m" in meas:
        _measured_diameters(tab, meas, gsv, rho, vol, gravity, norm, series, notes, support)

    tests = _flags(tab, series, k, notes)
    tab["note"] = notes
    meta = dict(system=system, basis=basis, T_K=T, substrate=tab["substrate"].iloc[0],
                surface=surface, volume_m3=volume, gravity_m_per_s2=gravity, tol=tol,
                models=list(models), eos=eos, ideal_eos=ideal_eos, normalise=str(normalise),
                k=k, measured=_measured_name(measured),
                measured_source=(str(meas["source"].iloc[0]) if meas is not None and
                                 "source" in meas else ""),
                anomaly_tests=tests, n_points=n, n_flagged=int(tab["flag"].sum()),
                n_unconverged=int((~tab["converged_ideal"] | ~tab["converged_sim"]).sum()))
    tab.attrs.update(meta)
    return DeviationRun(table=tab, ideal=[r if hasattr(r, "base_diameter") else None for r in res_i],
                        simulated=[r if hasattr(r, "base_diameter") else None for r in res_s],
                        meta=meta)


# --- helpers ----------------------------------------------------------------------------

def _solve_task(task):
    """Solve one scene; a convergence failure comes back as its message (the table says why)."""
    from ..wetting.solve import solve

    scene, method, tol = task
    try:
        return solve(scene, method=method, tol=tol)
    except ConvergenceError as e:
        return f"not converged: {e}"
    except MixwetError as e:  # a scene this tier cannot treat (options were checked up front)
        return f"not solved: {e}"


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


def _angles(gsv, gsl, glv, n):
    """Young contact angle [deg] and a spreads mask from the three tensions."""
    gsv, gsl, glv = (np.broadcast_to(np.asarray(a, dtype=float), (n,)) for a in (gsv, gsl, glv))
    c = (gsv - gsl) / glv
    if np.any(c <= -1.0):
        i = int(np.argmax(c <= -1.0))
        raise InputError("gamma_sl", float(gsl[i]), "gamma_sl - gamma_sv < gamma_lv (otherwise "
                         "theta = 180 deg: no drop rests on the substrate)")
    spreads = c >= 1.0
    theta = np.where(spreads, 0.0, np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))
    return theta, spreads


def _result_columns(tab, side, results, notes):
    def col(name, default=math.nan):
        return [getattr(r, name) if hasattr(r, "base_diameter") else default for r in results]

    spr = np.array([bool(getattr(r, "spreads", False)) for r in results])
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
    tab[f"tier_{side}"] = col("tier", "failed")
    conv = [bool(r.converged) if hasattr(r, "base_diameter") else False for r in results]
    tab[f"converged_{side}"] = conv
    tab[f"spreads_{side}"] = [bool(r.spreads) if hasattr(r, "base_diameter") else False
                              for r in results]
    for i, r in enumerate(results):
        what = "ideal" if side == "ideal" else "simulated"
        if not hasattr(r, "base_diameter"):
            notes[i] = _join(notes[i], f"{what} drop {r}")
        elif r.spreads:
            notes[i] = _join(notes[i], f"{what} drop spreads (complete wetting: no finite diameter)")
        elif not r.converged:
            notes[i] = _join(notes[i], f"{what} drop not converged: {r.reason}")


def _join(a, b):
    return b if not a else f"{a}; {b}"


def _flags(tab, series, k, notes):
    """Flag and reason columns from the anomaly flagger on each deviation series."""
    n = len(tab)
    flag = np.zeros(n, dtype=bool)
    reason = [""] * n
    x = tab["x1"].to_numpy()
    tests = {}
    labels = {"deviation_sim": "simulated deviation", "deviation_measured": "measured deviation",
              "difference": "simulated - measured"}
    for name, unc in series.items():
        y = tab[name].to_numpy(dtype=float)
        ok = np.isfinite(y)
        u = None
        if unc is not None:
            u = np.asarray(unc, dtype=float)
            ok &= np.isfinite(u) & (u > 0)
        if ok.sum() < 3:
            continue
        f = flag_anomalies(x[ok], y[ok], None if u is None else u[ok], k=k, label=labels[name])
        tests[name] = ("sign and smooth-fit" if f.outlier_test else
                       "sign only (no uncertainty: smooth-fit k-sigma test not applied)")
        for j, i in enumerate(np.flatnonzero(ok)):
            if f.flag[j]:
                flag[i] = True
                reason[i] = _join(reason[i], f.reason[j])
    tab["flag"] = flag
    tab["flag_reason"] = reason
    return tests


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


def _to_basis(system, x, T, b_from, b_to):
    if b_from == b_to:
        return np.asarray(x, dtype=float)
    from ..properties.composition import convert_composition

    return convert_composition(system, x, T, b_from, b_to)


def _measured_name(measured):
    if measured is None:
        return ""
    if isinstance(measured, str):
        return measured
    return getattr(measured, "attrs", {}).get("name", "user data") if hasattr(measured, "attrs") \
        else str(measured)


def _pick_concentrations(concentrations, xm):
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


def _measured_at(measured, system, T, basis):
    """Measured rows of ``system`` at ``T``, with composition column ``x1`` in ``basis``."""
    from ..io.measured import load_measured

    df = load_measured(measured) if not hasattr(measured, "columns") else measured.copy()
    return _normalise_measured(df, system, T, basis)


def _normalise_measured(df, system, T, basis):
    import pandas as pd  # noqa: F401

    cols = set(df.columns)
    if "T_K" not in cols:
        raise InputError("measured", sorted(cols), "a table with a T_K column")
    at = df[np.abs(df["T_K"].to_numpy(dtype=float) - T) <= 0.05]
    if at.empty:
        raise InputError("T", T, "one of the measured temperatures "
                         f"{sorted(set(np.round(df['T_K'].astype(float), 2)))} [K]")
    if "flag" in cols:  # rows a data set marks as suspect are left out
        at = at[at["flag"].fillna("ok").astype(str).str.strip().str.lower().isin(["", "ok"])]
    reversed_order = False
    if "system" in cols:
        want = _canon(system)
        have = {_canon(s) for s in at["system"].astype(str)}
        if want not in have:
            if len(have) == 1 and _reverse(want) in have:
                reversed_order = True  # e.g. water-methanol against methanol(1)+water(2) data
            else:
                raise InputError("system", system,
                                 f"the measured system ({', '.join(sorted(have))})")
    x1, b = _composition_column(at)
    at = at.copy()
    if reversed_order:
        # the data's x1 is our second component: go through its mole fraction
        data_system = _reverse(_canon(system))
        x1 = 1.0 - np.asarray(_to_basis(data_system, x1, T, b, "mole"), dtype=float)
        b = "mole"
    at["x1"] = np.asarray(_to_basis(system, x1, T, b, basis), dtype=float)
    if at["x1"].duplicated().any():
        raise InputError("measured", "duplicate compositions", "one row per composition at T")
    return at.sort_values("x1").reset_index(drop=True)


def _reverse(system: str) -> str:
    """``"a-b"`` -> ``"b-a"`` (binary systems; other names unchanged)."""
    parts = str(system).split("-")
    return "-".join(reversed(parts)) if len(parts) == 2 else str(system)


def _canon(system):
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


def _eos_gamma_sl(gsv, glv, ctx, eos):
    """gamma_sl [N/m] from an equation of state with a given (measured) gamma_lv."""
    from ..properties import interfacial

    if eos in ("neumann", "girifalco-good"):
        return np.asarray(interfacial.gamma_sl(gsv, glv, eos=eos), dtype=float)
    if eos == "owrk":
        from ..properties.composition import parse_system
        from ..properties.wetting_inputs import dispersive_fraction

        sub = ctx["substrate"]
        if sub.gamma_sv_d is None:
            raise InputError("substrate", sub.name, "a substrate with a dispersive part "
                             "gamma_sv_d [N/m] for eos='owrk'")
        fd = np.array([dispersive_fraction(c) for c in parse_system(ctx["system"])])
        xm = np.stack([ctx["x_mole"], 1.0 - ctx["x_mole"]], axis=-1)
        return np.asarray(interfacial.gamma_sl(gsv, glv, eos="owrk", gamma_sv_d=sub.gamma_sv_d,
                                               gamma_lv_d=glv * (xm @ fd)), dtype=float)
    raise InputError("eos", eos, "neumann, girifalco-good or owrk for a measured gamma_lv "
                     "(the 'ideal' line is the ideal side's rule)")


def _apply_measured(meas, g_lv, g_sl, src_lv, src_sl, gsv, ctx, eos):
    """Replace model values by measurements: gamma_lv; gamma_sl as measured, from Young with a
    measured contact angle, or from the equation of state with the measured gamma_lv."""
    from ..properties import interfacial

    name = str(meas["source"].iloc[0]) if "source" in meas else "measured"
    short = name.split(";")[0][:60]
    unc = {}
    th_meas = None
    if "sigma_N_per_m" in meas and meas["sigma_N_per_m"].notna().any():
        s = meas["sigma_N_per_m"].to_numpy(dtype=float)
        have = np.isfinite(s)
        g_lv = np.where(have, s, g_lv)
        src_lv = np.where(have, f"measured: {short}", src_lv)
        g_sl = np.where(have, _eos_gamma_sl(gsv, g_lv, ctx, eos), g_sl)
        unc["sigma"] = _uncertainty(meas, "sigma_N_per_m", have)
    if "contact_angle_deg" in meas and meas["contact_angle_deg"].notna().any():
        th = meas["contact_angle_deg"].to_numpy(dtype=float)
        have = np.isfinite(th)
        young = np.asarray(interfacial.young_gamma_sl(np.where(have, th, 90.0), gsv, g_lv))
        g_sl = np.where(have, young, g_sl)
        src_sl = np.where(have, "Young: measured contact angle", src_sl)
        th_meas = np.where(have, th, np.nan)
        unc["contact_angle"] = _uncertainty(meas, "contact_angle_deg", have)
    if "gamma_sl_N_per_m" in meas and meas["gamma_sl_N_per_m"].notna().any():
        gs = meas["gamma_sl_N_per_m"].to_numpy(dtype=float)
        have = np.isfinite(gs)
        g_sl = np.where(have, gs, g_sl)
        src_sl = np.where(have, "measured", src_sl)
        unc["gamma_sl"] = _uncertainty(meas, "gamma_sl_N_per_m", have)
    unc = {k: v for k, v in unc.items() if v is not None}
    return g_lv, g_sl, src_lv, src_sl, unc, th_meas


def _uncertainty(meas, col, have):
    """The ``<col>_uncertainty`` column where the value is measured (0 elsewhere), or None if
    it is missing or not a positive number at every measured point."""
    name = f"{col}_uncertainty"
    if name not in meas:
        return None
    u = meas[name].to_numpy(dtype=float)
    if not np.all(np.isfinite(u[have]) & (u[have] > 0)):
        return None
    return np.where(have, u, 0.0)


def _perturbed(g_lv, g_sl, src_sl, th_meas, gsv, ctx, eos, unc, n):
    """Simulated-side inputs moved by one standard uncertainty of each measured quantity:
    a list of (name, gamma_lv, theta, spreads). gamma_sl follows its own source: the equation
    of state, Young's equation with the measured angle (which stays), or as measured."""
    from ..properties import interfacial

    out = []
    if "sigma" in unc:
        glv = g_lv + unc["sigma"]
        gsl = np.asarray(g_sl, dtype=float).copy()
        is_eos = np.array([str(x).startswith("eos") for x in src_sl])
        is_young = np.array([str(x).startswith("Young") for x in src_sl])
        if is_eos.any():
            gsl = np.where(is_eos, _eos_gamma_sl(gsv, glv, ctx, eos), gsl)
        if is_young.any():
            gsl = np.where(is_young, np.asarray(interfacial.young_gamma_sl(
                np.where(is_young, th_meas, 90.0), gsv, glv)), gsl)
        out.append(("gamma_lv", glv, *_angles(gsv, gsl, glv, n)))
    if "contact_angle" in unc:
        th = np.where(np.isfinite(th_meas), th_meas + unc["contact_angle"], np.nan)
        gsl = np.where(np.isfinite(th), np.asarray(interfacial.young_gamma_sl(
            np.where(np.isfinite(th), np.clip(th, 1e-6, 180 - 1e-6), 90.0), gsv, g_lv)), g_sl)
        out.append(("contact_angle", g_lv, *_angles(gsv, gsl, g_lv, n)))
    if "gamma_sl" in unc:
        gsl = g_sl + unc["gamma_sl"]
        out.append(("gamma_sl", g_lv, *_angles(gsv, gsl, g_lv, n)))
    return out


def _measured_diameters(tab, meas, gsv, rho, vol, gravity, norm, series, notes, support):
    """Measured drop/pore diameters: normalised, deviations, and the inverse (contact angle and
    gamma_sl from the footprint)."""
    from ..wetting.inverse import contact_angle_from_footprint

    D_m = meas["diameter_m"].to_numpy(dtype=float)
    tab["diameter_measured_m"] = D_m
    tab["diameter_norm_measured"] = _normalise(D_m, norm, support)
    tab["deviation_measured"] = tab["diameter_norm_measured"] - tab["diameter_norm_ideal"]
    tab["difference"] = tab["diameter_norm_sim"] - tab["diameter_norm_measured"]
    u_n = None
    if "diameter_m_uncertainty" in meas:
        u = meas["diameter_m_uncertainty"].to_numpy(dtype=float)
        tab["diameter_measured_uncertainty_m"] = u
        u_n = u / _norm_scale(D_m, norm, support)
    series["deviation_measured"] = u_n
    series["difference"] = u_n
    th, gs, dth = [], [], []
    for i in range(len(tab)):
        if not np.isfinite(D_m[i]):
            th.append(math.nan)
            gs.append(math.nan)
            dth.append(math.nan)
            continue
        try:
            r = contact_angle_from_footprint(
                volume=float(vol[i]), surface_tension=float(tab["gamma_lv_sim_N_per_m"].iloc[i]),
                diameter=float(D_m[i]), density=float(rho[i]), gravity=gravity,
                gamma_sv=float(gsv[i]))
        except InputError as e:  # e.g. a pore far smaller than any drop of this volume
            notes[i] = _join(notes[i], f"no contact angle from the measured diameter: {e}")
            th.append(math.nan)
            gs.append(math.nan)
            dth.append(math.nan)
            continue
        th.append(float(r.contact_angle))
        gs.append(math.nan if r.gamma_sl is None else float(r.gamma_sl))
        dth.append(float(r.dtheta_ddiameter))
    tab["contact_angle_footprint_deg"] = th
    tab["gamma_sl_footprint_N_per_m"] = gs
    if "diameter_measured_uncertainty_m" in tab:
        tab["contact_angle_footprint_uncertainty_deg"] = (
            np.abs(np.asarray(dth)) * tab["diameter_measured_uncertainty_m"].to_numpy(dtype=float))



def bundled_measured_for(system: str) -> str | None:
    """Name of a bundled measured data set for ``system`` (e.g. ``"methanol-water"`` ->
    ``"vazquez1995-methanol-water"``), or None if mixwet bundles none (as for methanol-ethanol:
    no published mixture surface-tension table was found).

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
    >>> bundled_measured_for("methanol-ethanol") is None
    True
    """
    from ..io.measured import bundled_names, load_measured

    want = _canon(system)
    for name in bundled_names():
        df = load_measured(name)
        if "system" in df and {want, _reverse(want)} & {_canon(s) for s in df["system"].astype(str)}:
            return name
    return None
