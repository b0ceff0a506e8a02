"""The seed paper's figure set, drawn from a deviation run with matplotlib.

One function per figure; each takes a :class:`~mixwet.analysis.deviations.DeviationRun` (or
its table, where no drop shapes are needed) and returns a ``matplotlib.figure.Figure``:

================================  =========================================================
:func:`fig_gamma_sl`              gamma_sl versus concentration (seed Figs. 2 and 9)
:func:`fig_drop_profiles`         drop shapes across concentrations (Figs. 3-4, 10-11)
:func:`fig_normalised_diameter`   normalised diameter, simulated against measured (5, 12)
:func:`fig_deviation`             deviation from the ideal case (6, 13)
:func:`fig_difference`            difference simulated - measured (7, 14)
:func:`fig_gamma_lv`              gamma_lv measured (or model) against Raoult (8)
:func:`fig_energy_area`           total energy and total area versus concentration (9, 15)
================================  =========================================================

:func:`save_figures` writes all of them (PNG and SVG). Every axis states the composition basis.
Flagged concentrations are ringed in red on the deviation figures.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["fig_gamma_sl", "fig_drop_profiles", "fig_normalised_diameter", "fig_deviation",
           "fig_difference", "fig_gamma_lv", "fig_energy_area", "fig_evaporation", "save_figures",
           "FIGURES"]


def _plt():
    import matplotlib.pyplot as plt

    return plt


def _table(run):
    return run.table if hasattr(run, "table") else run


def _xlabel(t) -> str:
    comp = str(t["system"].iloc[0]).split("-")[0]
    return f"{comp} [{t['basis'].iloc[0]} %]"


def _title(t, what) -> str:
    return (f"{what}\n{t['system'].iloc[0]} on {t['substrate'].iloc[0]}, "
            f"T = {float(t['T_K'].iloc[0]):.2f} K")


def _new(figsize=(6.0, 4.0)):
    plt = _plt()
    fig, ax = plt.subplots(figsize=figsize, layout="constrained")
    return fig, ax


def _label(ax, t, ylabel: str, what: str) -> None:
    """Axis labels, title and legend shared by the composition-sweep figures."""
    ax.set_xlabel(_xlabel(t))
    ax.set_ylabel(ylabel)
    ax.set_title(_title(t, what), fontsize=9)
    ax.legend(fontsize=8)


def _mark_flags(ax, t, col):
    f = t["flag"].to_numpy(dtype=bool) & np.isfinite(t[col].to_numpy(dtype=float))
    if f.any():
        ax.plot(t["percent"][f], t[col][f], "o", ms=12, mfc="none", mec="red", mew=1.5,
                label="flagged")


def _no_data(ax, text):
    ax.text(0.5, 0.5, text, ha="center", va="center", wrap=True, transform=ax.transAxes,
            fontsize=9, bbox=dict(fc="lightyellow", ec="0.6"))


def _sim_label(t) -> str:
    src = t["gamma_lv_sim_source"].astype(str)
    meas = src.str.startswith("measured").any()
    return "measured gamma_lv" if meas else src.iloc[0].replace("model: ", "") + " model"


def fig_gamma_sl(run):
    """gamma_sl [mN/m] against concentration: ideal (mole-fraction line), simulated side and,
    with measured diameters, from the footprint.

    Parameters
    ----------
    run : DeviationRun or pandas.DataFrame
        A deviation run (:func:`mixwet.run_deviations`) or its table.

    Returns
    -------
    matplotlib.figure.Figure
    """
    t = _table(run)
    fig, ax = _new()
    ax.plot(t["percent"], 1e3 * t["gamma_sl_ideal_N_per_m"], "k--", label="ideal (Raoult line)")
    ax.plot(t["percent"], 1e3 * t["gamma_sl_sim_N_per_m"], "o-",
            label=f"from {_sim_label(t)} ({t['gamma_sl_sim_source'].iloc[0]})")
    if "gamma_sl_footprint_N_per_m" in t:
        ax.plot(t["percent"], 1e3 * t["gamma_sl_footprint_N_per_m"], "s",
                label="from measured diameter (inverse)")
    _label(ax, t, "gamma_sl [mN/m]", "Solid-liquid interfacial tension")
    return fig


def fig_gamma_lv(run):
    """gamma_lv [mN/m] measured (or the non-ideal model) against the Raoult (mole-fraction) line.

    Parameters
    ----------
    run : DeviationRun or pandas.DataFrame
        A deviation run (:func:`mixwet.run_deviations`) or its table.

    Returns
    -------
    matplotlib.figure.Figure
    """
    t = _table(run)
    fig, ax = _new()
    ax.plot(t["percent"], 1e3 * t["gamma_lv_ideal_N_per_m"], "k--", label="Raoult's law (ideal)")
    ax.plot(t["percent"], 1e3 * t["gamma_lv_sim_N_per_m"], "o-", label=_sim_label(t))
    _label(ax, t, "gamma_lv [mN/m]", "Surface tension: measured / non-ideal against Raoult")
    return fig


def fig_normalised_diameter(run):
    """Normalised diameter against concentration: ideal, simulated and (if any) measured.

    Parameters
    ----------
    run : DeviationRun or pandas.DataFrame
        A deviation run (:func:`mixwet.run_deviations`) or its table.

    Returns
    -------
    matplotlib.figure.Figure
    """
    t = _table(run)
    fig, ax = _new()
    ax.plot(t["percent"], t["diameter_norm_ideal"], "k--", label="ideal (Raoult)")
    ax.plot(t["percent"], t["diameter_norm_sim"], "o-", label=f"simulated ({_sim_label(t)})")
    if "diameter_norm_measured" in t:
        ax.plot(t["percent"], t["diameter_norm_measured"], "s-", label="measured")
    else:
        ax.text(0.02, 0.97, "no measured diameters given", transform=ax.transAxes, fontsize=8,
                va="top")
    _label(ax, t, f"normalised diameter [-] (by {t.attrs.get('normalise', 'first')})", "Normalised drop diameter")
    return fig


def fig_deviation(run):
    """Deviation of the simulated (and measured) normalised diameter from the ideal case.

    Parameters
    ----------
    run : DeviationRun or pandas.DataFrame
        A deviation run (:func:`mixwet.run_deviations`) or its table.

    Returns
    -------
    matplotlib.figure.Figure
    """
    t = _table(run)
    fig, ax = _new()
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.plot(t["percent"], t["deviation_sim"], "o-", label="simulated - ideal")
    _mark_flags(ax, t, "deviation_sim")
    if "deviation_measured" in t:
        ax.plot(t["percent"], t["deviation_measured"], "s-", label="measured - ideal")
        _mark_flags(ax, t, "deviation_measured")
    _label(ax, t, "deviation from ideal [-] (normalised diameter)", "Deviation from the ideal case")
    return fig


def fig_difference(run):
    """Difference simulated - measured normalised diameter (needs measured diameters).

    Parameters
    ----------
    run : DeviationRun or pandas.DataFrame
        A deviation run (:func:`mixwet.run_deviations`) or its table.

    Returns
    -------
    matplotlib.figure.Figure
    """
    t = _table(run)
    fig, ax = _new()
    ax.set_xlabel(_xlabel(t))
    ax.set_ylabel("simulated - measured [-] (normalised diameter)")
    ax.set_title(_title(t, "Difference simulated - measured"), fontsize=9)
    if "difference" not in t:
        _no_data(ax, "No measured drop or pore diameters were given, so there is no\n"
                     "simulated - measured difference to show. Load them with\n"
                     "deviations(..., measured='my.csv') (column diameter_m).")
        return fig
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.plot(t["percent"], t["difference"], "o-")
    _mark_flags(ax, t, "difference")
    if "by_construction" in t and t["by_construction"].astype(str).str.contains(
            "difference (", regex=False).all():
        ax.text(0.5, 0.9, "identical by construction: the simulated drops were built from\n"
                "these measured diameters (zero up to the solver tolerance)", ha="center",
                va="top", transform=ax.transAxes, fontsize=8, bbox=dict(fc="lightyellow", ec="0.6"))
    return fig


def fig_energy_area(run):
    """Total energy [uJ] and total area A_lv + A_sl [mm^2] against concentration.

    Parameters
    ----------
    run : DeviationRun or pandas.DataFrame
        A deviation run (:func:`mixwet.run_deviations`) or its table.

    Returns
    -------
    matplotlib.figure.Figure
    """
    t = _table(run)
    fig, ax = _new()
    ax2 = ax.twinx()
    for side, ls, lab in (("ideal", "--", "ideal"), ("sim", "-", "simulated")):
        ax.plot(t["percent"], 1e6 * t[f"energy_{side}_J"], "o" + ls, color="C0",
                label=f"energy ({lab})", mfc="none" if side == "ideal" else None)
        ax2.plot(t["percent"], 1e6 * t[f"total_area_{side}_m2"], "s" + ls, color="C1",
                 label=f"area ({lab})", mfc="none" if side == "ideal" else None)
    ax.set_xlabel(_xlabel(t))
    ax.set_ylabel("total energy [uJ]", color="C0")
    ax2.set_ylabel("total area A_lv + A_sl [mm^2]", color="C1")
    ax.set_title(_title(t, "Total energy and total area"), fontsize=9)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="best")
    return fig


def _display_mesh(V, F, cells: int = 40):
    """A coarser copy of the triangulated surface (V (N, 3), F (M, 3)) for a thumbnail:
    vertices clustered on a grid of ``cells`` cells along the longest extent and merged
    into their mean, the contact line's vertices kept, triangles that collapse dropped
    (vertex clustering; the solver's finest mesh has up to ~10^5 triangles, a 3-inch panel
    shows a few thousand).

    Examples
    --------
    A flat 41 x 41 grid of 3200 triangles on a 5-cell grid: the 160 boundary vertices stay,
    the 1521 inside merge into 25 cells.

    >>> g = np.linspace(0.0, 1.0, 41)
    >>> V = np.stack([*np.meshgrid(g, g, indexing="ij"), np.zeros((41, 41))], -1).reshape(-1, 3)
    >>> i = (np.arange(40)[:, None] * 41 + np.arange(40)).ravel()
    >>> F = np.concatenate([np.stack([i, i + 41, i + 1], 1), np.stack([i + 1, i + 41, i + 42], 1)])
    >>> Vc, Fc = _display_mesh(V, F, cells=5)
    >>> len(F), len(Vc), len(Fc) < 600
    (3200, 185, True)
    """
    lo = V.min(0)
    h = max(float(np.ptp(V, 0).max()), 1e-300) / cells
    key = np.floor((V - lo) / h).astype(np.int64)
    # the contact line (edges of one triangle) stays as it is: its vertices get own cells
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), 1)
    _, first, ne = np.unique(_row_keys(E), return_index=True, return_counts=True)
    line = np.unique(E[first[ne == 1]])
    key[line] = -1 - np.stack([line, line, line], 1)
    _, inv, cnt = np.unique(_row_keys(key), return_inverse=True, return_counts=True)
    inv = inv.ravel()
    Vc = np.zeros((len(cnt), 3))
    np.add.at(Vc, inv, V)
    Vc /= cnt[:, None]
    Fc = inv[F]
    keep = (Fc[:, 0] != Fc[:, 1]) & (Fc[:, 1] != Fc[:, 2]) & (Fc[:, 0] != Fc[:, 2])
    Fc = Fc[keep]
    _, first = np.unique(_row_keys(np.sort(Fc, 1)), return_index=True)
    return Vc, Fc[np.sort(first)]


def _row_keys(A):
    """One int64 per row of the integer array A (M, k), in the rows' lexicographic order
    (np.unique on these is np.unique(A, axis=0) without its slow sort of row records)."""
    A = A - A.min(0)
    span = [int(v) + 1 for v in A.max(0)]
    if math.prod(span) >= 2 ** 62:
        raise ValueError("row keys would overflow int64")
    key = A[:, 0].astype(np.int64)
    for c in range(1, A.shape[1]):
        key = key * span[c] + A[:, c]
    return key


def fig_drop_profiles(run, percents=None, side: str = "sim"):
    """Drop shapes across concentrations: axisymmetric profiles stacked from the top (as the
    seed's Figs. 4, 10, 11), or, for mesh results, a 3-D view of each drop.

    Parameters
    ----------
    run : DeviationRun
        Needs the solved drops (``run.simulated`` / ``run.ideal``).
    percents : list of float, optional
        Concentrations to draw [%] (default: all, at most 12 evenly chosen).
    side : {"sim", "ideal"}
        Which drops to draw.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = _plt()
    t = _table(run)
    results = run.simulated if side == "sim" else run.ideal
    pc = t["percent"].to_numpy()
    if percents is None:
        idx = np.arange(len(pc)) if len(pc) <= 12 else np.unique(np.linspace(0, len(pc) - 1, 12).round().astype(int))
    else:
        idx = np.array([int(np.argmin(np.abs(pc - p))) for p in percents])
    is_mesh = any(r is not None and getattr(r, "mesh", None) is not None for r in results)
    if is_mesh:
        n = len(idx)
        cols = min(4, n)
        rows = int(np.ceil(n / cols))
        fig = plt.figure(figsize=(3.0 * cols, 2.6 * rows), layout="constrained")
        for j, i in enumerate(idx):
            ax = fig.add_subplot(rows, cols, j + 1, projection="3d")
            r = results[i]
            if r is None or r.mesh is None:
                why = "spreads" if (r is not None and r.spreads) else "not solved (see note)"
                ax.set_axis_off()
                ax.text2D(0.5, 0.5, f"{pc[i]:g} %: {why}", ha="center", va="center",
                          transform=ax.transAxes, fontsize=8)
                continue
            V, F = _display_mesh(np.asarray(r.mesh[0]) * 1e3, np.asarray(r.mesh[1]))
            # rasterised: a vector path per triangle made the SVG of 12 drops 66 MB (93 s)
            ax.plot_trisurf(V[:, 0], V[:, 1], V[:, 2], triangles=F, cmap="viridis",
                            lw=0, antialiased=True, rasterized=True)
            ax.set_title(f"{pc[i]:g} %", fontsize=8)
            ax.set_box_aspect((np.ptp(V[:, 0]), np.ptp(V[:, 1]), max(np.ptp(V[:, 2]), 1e-9)))
            ax.set_axis_off()
        fig.suptitle(_title(t, "Drop shapes (mm)"), fontsize=9)
        return fig
    fig, ax = _new((6.0, 1.0 + 0.55 * len(idx)))
    finite = [np.asarray(results[i].profile) * 1e3 for i in idx
              if results[i] is not None and results[i].profile is not None]
    step = 1.3 * max([float(np.max(p[:, 1])) for p in finite] + [1e-3])
    rmax = max([float(np.max(p[:, 0])) for p in finite] + [1.0])
    for j, i in enumerate(idx):
        r = results[i]
        base = -j * step
        if r is None or r.profile is None:
            label = "spreads (complete wetting)" if (r is not None and r.spreads) else "no profile"
            ax.plot([-rmax, rmax], [base, base], color="0.6", lw=2)
            ax.text(rmax * 1.05, base, f"{pc[i]:g} %: {label}", fontsize=8, va="bottom")
            continue
        rz = np.asarray(r.profile) * 1e3
        rr, zz = rz[:, 0], rz[:, 1]
        ax.plot(np.r_[-rr[::-1], rr], base + np.r_[zz[::-1], zz], "C0", gid="profile")
        ax.plot([-rr.max(), rr.max()], [base, base], "k", lw=0.6)
        ax.text(rmax * 1.05, base, f"{pc[i]:g} %", fontsize=8, va="bottom")
    ax.set_ylim(-(len(idx) - 1) * step - 0.1 * step, step)
    ax.set_xlim(-1.1 * rmax, 1.9 * rmax)
    ax.set_aspect("equal")
    ax.set_yticks([])
    ax.set_xlabel("r [mm]")
    ax.set_title(_title(t, "Drop profiles across concentrations (from the top)"), fontsize=9)
    return fig


def fig_evaporation(drift):
    """Composition drift of an evaporating drop against the evaporated fraction and, if the
    table has it (:func:`mixwet.analysis.evaporation.evaporating_drop`), the diameter ratio.

    Parameters
    ----------
    drift : pandas.DataFrame
        A table of :func:`mixwet.rayleigh_drift` or :func:`mixwet.evaporating_drop`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _new()
    comp = str(drift["system"].iloc[0]).split("-")[0]
    ax.plot(drift["evaporated_fraction"], drift["x1"], "o-", color="C0",
            label=f"liquid {comp} [{drift['basis'].iloc[0]} fraction]")
    ax.set_xlabel("evaporated fraction of the initial moles [-]")
    ax.set_ylabel(f"{comp} fraction in the drop [{drift['basis'].iloc[0]}]", color="C0")
    if "diameter_ratio" in drift:
        ax2 = ax.twinx()
        ax2.plot(drift["evaporated_fraction"], drift["diameter_ratio"], "s--", color="C1",
                 label="diameter / initial diameter")
        ax2.set_ylabel("D / D0 [-]", color="C1")
    ax.set_title(f"Rayleigh drift of an evaporating {drift['system'].iloc[0]} drop, "
                 f"T = {float(drift['T_K'].iloc[0]):.2f} K", fontsize=9)
    return fig


FIGURES = {
    "gamma_sl": fig_gamma_sl,
    "drop_profiles": fig_drop_profiles,
    "normalised_diameter": fig_normalised_diameter,
    "deviation": fig_deviation,
    "difference": fig_difference,
    "gamma_lv": fig_gamma_lv,
    "energy_area": fig_energy_area,
}


def save_figures(run, out, formats=("png", "svg"), prefix: str = "",
                 workers: int = 1) -> list[Path]:
    """Draw every figure of the seed's set and write it in each format.

    Parameters
    ----------
    run : DeviationRun
    out : str or Path
        Output folder (created).
    formats : sequence of str
        File formats for ``Figure.savefig`` (default PNG and SVG).
    prefix : str
        File-name prefix.
    workers : int
        Processes that draw the figures, >= 1 (default 1: this one). More than one draws
        them in forked processes (one figure at a time each; where the platform cannot fork,
        in this process); the files are the same either way.

    Returns
    -------
    list of Path
        The files written, in the order of ``FIGURES`` and ``formats``.
    """
    import multiprocessing as mp

    from ..errors import InputError
    from ..io.render import check_image_format

    formats = [check_image_format("formats", f) for f in formats]   # before any file is drawn
    if isinstance(workers, bool) or int(workers) != workers or workers < 1:
        raise InputError("workers", workers, "an integer >= 1")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    names = list(FIGURES)
    job = (run, out, tuple(formats), prefix)
    if int(workers) == 1 or "fork" not in mp.get_all_start_methods():
        return [p for name in names for p in _draw(job, name)]
    global _JOB
    _plt()    # imported once here, inherited by the forked processes
    _JOB = job
    try:
        with mp.get_context("fork").Pool(min(int(workers), len(names))) as pool:
            # the costliest figure first (the 3-D drop views), then the others as a process frees
            order = sorted(names, key=lambda n: n != "drop_profiles")
            done = dict(zip(order, pool.map(_draw_forked, order, chunksize=1), strict=True))
    finally:
        _JOB = None
    return [p for name in names for p in done[name]]


_JOB = None   # what a forked figure process draws (save_figures)


def _draw_forked(name):
    return _draw(_JOB, name)


def _draw(job, name) -> list[Path]:
    """Draw figure ``name`` of ``job`` = (run, out, formats, prefix) and save it in each format."""
    run, out, formats, prefix = job
    plt = _plt()
    fig = FIGURES[name](run)
    written = []
    for fmt in formats:
        p = out / f"{prefix}{name}.{fmt}"
        fig.savefig(p, dpi=120)
        written.append(p)
        # the layout the first save computed serves the other formats (a constrained
        # layout is most of a figure's drawing time)
        fig.set_layout_engine("none")
    plt.close(fig)
    return written
