"""A one-screen text summary of a deviation table: what was computed, the flagged concentrations
and why, and every point that spread or did not converge."""

from __future__ import annotations

import numpy as np

__all__ = ["summarize"]


def summarize(table, *, width: int = 100) -> str:
    """One screen (<= ~25 lines) describing a :func:`mixwet.deviations` table.

    Parameters
    ----------
    table : pandas.DataFrame
        The table (its ``attrs`` carry the run's metadata).
    width : int
        Wrap long reasons at this many characters.

    Returns
    -------
    str
    """
    t = table
    a = t.attrs
    comp = str(t["system"].iloc[0]).split("-")[0]
    basis = t["basis"].iloc[0]
    lines = [
        f"mixwet deviations: {t['system'].iloc[0]} on {t['substrate'].iloc[0]} "
        f"({t['surface'].iloc[0]}), T = {float(t['T_K'].iloc[0]):.2f} K, "
        f"V = {_volumes(t['volume_m3'])}, g = {float(t['gravity_m_per_s2'].iloc[0]):g} m/s^2",
        f"composition: {comp} in {basis} basis; {len(t)} points from {t['percent'].min():g} "
        f"to {t['percent'].max():g} %",
        *_fold(f"ideal gamma_lv: {_first(t, 'gamma_lv_ideal_source')}", width),
        *_fold(f"ideal gamma_sl: {_first(t, 'gamma_sl_ideal_source')}", width),
        *_fold(f"simulated side: {_sources(t)}; gamma_sl by {_counts(t['gamma_sl_sim_source'])}", width),
        f"tiers: ideal {_counts(t['tier_ideal'])}; simulated {_counts(t['tier_sim'])}; "
        f"tol {a.get('tol', 1e-6):g}; normalisation: by {a.get('normalise', 'first')}",
    ]
    if a.get("measured"):
        lines.append(_wrap(f"measured data: {a['measured']} ({str(a.get('measured_source', ''))})", width))
    lines += _flatness(t)
    if "diameter_measured_m" not in t:
        lines.append("no measured diameters: deviations are simulated (measured / model "
                     "gamma_lv and wetting) against ideal only")
    else:
        lines += _construction(t, a)
    dev = t["deviation_sim"].to_numpy(dtype=float)
    fin = np.isfinite(dev)
    if not fin.any() and t["spreads_sim"].astype(bool).all():
        hint = ("" if a.get("measured_wetting") else "; give measured contact angles, gamma_sl "
                "or diameters, or a lower-energy substrate")
        lines.append("no finite drops: the liquid spreads on this substrate at every composition "
                     f"(the equation of state gives complete wetting){hint}")
    elif fin.any():
        j = int(np.nanargmax(np.abs(np.where(fin, dev, np.nan))))
        lines.append(f"largest |simulated - ideal| normalised deviation: {dev[j]:+.4f} at "
                     f"{t['percent'].iloc[j]:g} %; rel. diameter deviation range "
                     f"{np.nanmin(t['rel_deviation_sim']):+.3%} .. {np.nanmax(t['rel_deviation_sim']):+.3%}")
    if a.get("footprint") == "cap" and "gravity_cost_rel" in t:
        g = t["gravity_cost_rel"].to_numpy(dtype=float)
        bo = t["bond_number_sim"].to_numpy(dtype=float)
        if np.isfinite(g).any():
            lines.append(f"seed's route: footprints read through the zero-gravity cap, drops simulated "
                         f"with gravity; cost of neglecting gravity D_sim/D_cap - 1 = "
                         f"{np.nanmin(g):+.2%} .. {np.nanmax(g):+.2%} (Bo {np.nanmin(bo):.2g}-{np.nanmax(bo):.2g})")
            if "deviation_measured" in t:
                lines.append("  (the measured deviations then carry that cost's change across the "
                             "sweep; footprint='consistent' reads footprints with gravity)")
    for name, what in (a.get("anomaly_tests") or {}).items():
        lines.append(f"anomaly tests on {name}: {what}, k = {a.get('k', 3):g}")
    flagged = t[t["flag"].astype(bool)]
    if flagged.empty:
        lines.append("flagged concentrations: none")
    else:
        lines.append("flagged concentrations: " + ", ".join(f"{p:g} %" for p in flagged["percent"]))
        for _, r in flagged.iterrows():
            lines.append(_wrap(f"  {r['percent']:g} %: {r['flag_reason']}", width))
    noted = t[t["note"].astype(str) != ""]
    if not noted.empty:
        lines.append(f"points with notes ({len(noted)}):")
        shown = noted.head(6)
        for _, r in shown.iterrows():
            lines.append(_wrap(f"  {r['percent']:g} %: {r['note']}", width))
        if len(noted) > len(shown):
            lines.append(f"  ... and {len(noted) - len(shown)} more (see the 'note' column)")
    if "regime" in t:  # grooves: the model's regimes, wicking rows, regime changes
        reg = t["regime"].astype(str)
        lines.append("regimes (grooved model): " + "; ".join(
            f"{r}: {', '.join(f'{p:g}' for p in t['percent'][reg == r])} %" for r in dict.fromkeys(reg)))
        noted_r = t[t["regime_note"].astype(str) != ""] if "regime_note" in t else t.iloc[:0]
        for _, r in noted_r.iterrows():
            lines.append(_wrap(f"  {r['percent']:g} % (not flagged): {r['regime_note']}", width))
    result_rows = t["regime"].astype(str).eq("wicks") | t["regime"].astype(str).str.startswith(
        "regime gap") if "regime" in t else np.zeros(len(t), dtype=bool)
    unconv = t[~(t["converged_ideal"].astype(bool) & t["converged_sim"].astype(bool)) & ~result_rows]
    lines.append("unconverged points: none" if unconv.empty else
                 "unconverged points: " + ", ".join(f"{p:g} %" for p in unconv["percent"]))
    return "\n".join(lines)


def _first(t, col) -> str:
    return str(t[col].iloc[0]) if col in t else "?"


def _flatness(t) -> list:
    """A line when the measured gamma_lv lies within its uncertainty of the ideal line."""
    if "gamma_lv_sim_uncertainty_N_per_m" not in t:
        return []
    meas = t["gamma_lv_sim_source"].astype(str).str.startswith("measured").to_numpy()
    u = t["gamma_lv_sim_uncertainty_N_per_m"].to_numpy(dtype=float)
    ex = t["gamma_lv_excess_N_per_m"].to_numpy(dtype=float)
    ok = meas & np.isfinite(u) & (u > 0)
    if ok.sum() < 3:
        return []
    worst = float(np.max(np.abs(ex[ok]) / u[ok]))
    if worst > 1.0:
        return [f"measured gamma_lv departs from the ideal line by up to {worst:.1f} standard "
                "uncertainties"]
    return [f"measured gamma_lv is within its standard uncertainty of the ideal line at every "
            f"composition (max |excess| {1e3 * np.max(np.abs(ex[ok])):.2g} mN/m, u "
            f"{1e3 * np.min(u[ok]):.2g}-{1e3 * np.max(u[ok]):.2g} mN/m): gamma_lv alone carries no "
            "anomaly; sign changes must come from measured wetting data"]


def _construction(t, a) -> list:
    """Lines saying which simulated - measured differences are zero by construction."""
    bc = t["by_construction"].astype(str)
    same = bc.str.contains("difference (", regex=False).to_numpy()
    out = []
    if same.any():
        d = np.abs(t["difference"].to_numpy(dtype=float)[same])
        out.append(f"simulated - measured: identical by construction at {int(same.sum())} of "
                   f"{len(t)} points (simulated from the measured diameters; max |difference| "
                   f"{np.nanmax(d) if np.isfinite(d).any() else float('nan'):.1g}, the solver's "
                   "tolerance): not a test of agreement")
    return out


def _sources(t) -> str:
    src = t["gamma_lv_sim_source"].astype(str)
    n_meas = int(src.str.startswith("measured").sum())
    if n_meas == len(t):
        return "measured gamma_lv"
    if n_meas == 0:
        return src.iloc[0].replace("model: ", "") + " model gamma_lv"
    return f"measured gamma_lv at {n_meas} points, model elsewhere"


def _counts(col) -> str:
    vc = col.astype(str).value_counts()
    return ", ".join(f"{k} x{v}" for k, v in vc.items())


def _fold(s: str, width: int, lines: int = 2) -> list:
    """``s`` on at most ``lines`` lines of ``width`` (continuations indented), the last cut."""
    import textwrap

    out = textwrap.wrap(s, width, subsequent_indent="    ")
    if len(out) > lines:
        out = out[:lines]
        out[-1] = _wrap(out[-1] + " ...", width)
    return out


def _wrap(s: str, width: int) -> str:
    return s if len(s) <= width else s[: width - 3] + "..."


def _volumes(v) -> str:
    lo, hi = 1e9 * float(v.min()), 1e9 * float(v.max())
    return f"{lo:.3g} uL" if lo == hi else f"{lo:.3g}-{hi:.3g} uL (measured)"
