"""Render the benchmark results into ``report.md`` and ``headline.json``.

``headline.json`` holds the few figures the README quotes (its performance and reliability
sections are rendered from it by ``benchmarks/readme_section.py``, so they cannot drift
from the report).
"""

from __future__ import annotations

import json
from pathlib import Path

__all__ = ["write_report", "headline"]


def _f(v, fmt="{:.3g}"):
    return "-" if v is None else fmt.format(v)


def headline(res: dict) -> dict:
    """The headline figures of a run (plain JSON types), from the collected results.

    A section whose results cannot be read (e.g. a benchmark script changed its output) is
    left out and named in ``failed_steps``; the rest of the report is still written.
    """
    h: dict = {"quick": res["quick"], "total_seconds": round(res["total_seconds"], 1),
               "started_utc": res["started_utc"], "machine": res["machine"], "versions": res["versions"]}
    for name, fn in (("properties", _h_properties), ("wetting", _h_wetting), ("mesh", _h_mesh),
                     ("tiers", _h_tiers), ("cold_start", _h_cold), ("deviations", _h_deviations),
                     ("stability", _h_stability)):
        try:
            h.update(fn(res))
        except (KeyError, IndexError, TypeError, ValueError, ZeroDivisionError) as e:
            res["errors"].setdefault(name, f"results could not be read for the report ({type(e).__name__}: {e})")
    h["failed_steps"] = sorted(res["errors"])
    return h


def _h_properties(res):
    p = res.get("properties", {}).get("data")
    if not p:
        return {}
    return {"properties": [
        {"model": r["model"], "mixwet_per_point_s": r["t_mixwet_per_point_s"],
         "peer": "thermo SurfaceTensionMixture, reused, per point",
         "speedup": r["t_thermo_reused_per_point_s"] / r["t_mixwet_per_point_s"],
         "max_rel_diff": r["max_rel_diff"]} for r in p["shared"]] + [
        {"model": r["model"], "mixwet_per_point_s": r["t_mixwet_per_point_s"],
         "peer": "scipy brentq over thermo UNIFAC, per point",
         "speedup": r["t_scipy_thermo_per_point_s"] / r["t_mixwet_per_point_s"],
         "max_rel_diff": r["max_rel_diff"]} for r in p["butler"]]}


def _h_wetting(res):
    w = res.get("wetting", {})
    if "cap" not in w:
        return {}
    return {
        "cap": {"scenes_per_s": w["cap"]["vectorised_scenes_per_s"], "speedup_vs_python_loop": w["cap"]["ratio"],
                "n_scenes": int(w["cap"]["n_scenes"])},
        "axisym": [{"tol": r["tol"], "median_ms": 1e3 * r["median_time_s"], "median_error": r["median_error"],
                    "max_error": r["max_error"], "scenes": int(r["n_scenes"]),
                    "all_within_tol": str(r["all_within_tol"]) == "True"} for r in w["axisym"]],
        "axisym_vs_evolver": [{"rho_g_over_gamma": r["rho_g_over_gamma"],
                               "evolver": f"{r['evolver_model']} r{int(r['refinements'])}",
                               "evolver_error": r["evolver_error_a"], "axisym_error": r["axisym_error_a"],
                               "ratio_evolver_over_axisym": r["ratio_evolver_over_axisym"]}
                              for r in w.get("evolver", [])]}


def _h_mesh(res):
    m = res.get("mesh", {})
    if "ratios" not in m:
        return {}
    return {**_h_user_path(m),
            "mesh_vs_evolver": [{"rho_g_over_gamma": r["c"], "level": r["level"], "mixwet": r["mixwet_mode"],
                                 "evolver": r["evolver_mode"], "ratio_mixwet_over_evolver": r["ratio"]}
                                for r in m["ratios"]],
            "mesh_cost_exponents": m["exponents"], **_h_striped(m)}


def _num(v):
    """A finite float, or None (JSON has no NaN): a level one code did not reach."""
    return v if isinstance(v, float) and v == v else None


def _bool(v) -> bool:
    """A flag as bool, also from its CSV text ('True' / 'False')."""
    return v if isinstance(v, bool) else str(v) == "True"


def _h_user_path(m):
    """The user's path, ``solve(scene, method="mesh", tol)`` against Evolver's cheapest run
    within tol (absent in reports from before it existed)."""
    if "user_path" not in m:
        return {}
    rows = [{"scene": r["scene"], "tol": r["tol"], "mixwet_s": r["mixwet_s"], "repeats": int(r["repeats"]),
             "error": r["error"], "base_error": r["base_error"], "height_error": _num(r["height_error"]),
             "reference_uncertainty": r["reference_uncertainty"], "estimate": r["estimate"],
             "converged": _bool(r["converged"]), "within_tol": _bool(r["within_tol"]),
             "vertices": str(int(r["vertices"])) if isinstance(r["vertices"], float) else str(r["vertices"]),
             "evolver": r["evolver_mode"], "evolver_s": _num(r["evolver_s"]),
             "evolver_error": _num(r["evolver_error"]), "ratio_mixwet_over_evolver": _num(r["ratio"])}
            for r in m["user_path"]]
    ratios = [r["ratio_mixwet_over_evolver"] for r in rows]
    return {"mesh_user_path": {
        "rows": rows, "all_within_tol": all(r["within_tol"] for r in rows),
        "all_converged": all(r["converged"] for r in rows),
        "max_ratio": max(ratios) if ratios and None not in ratios else None}}


def _h_striped(m):
    """The striped scene's equal-error ratios (absent in reports from before they existed)."""
    if "striped_ratios" not in m:
        return {}
    ref = m["striped_reference"]
    apart = [ref[k] for k in ("d_parallel_codes_apart", "d_perpendicular_codes_apart") if k in ref]
    return {"mesh_vs_evolver_striped": {
        "scene": ref["scene"], "reference": ref["source"], "codes_apart": max(apart) if apart else None,
        "best": ref.get("best", {}),
        "ratios": [{"level": r["level"], "mixwet": r["mixwet_mode"], "evolver": r["evolver_mode"],
                    "ratio_mixwet_over_evolver": _num(r["ratio"])} for r in m["striped_ratios"]]}}


def _h_tiers(res):
    t = res.get("tiers")
    return {"tiers": t["rows"]} if t else {}


def _h_cold(res):
    c = res.get("cold_start")
    if not c:
        return {}
    rows = {r["command"]: r for r in c["rows"]}
    base = rows["python -c pass (interpreter alone)"]["median_s"]
    peer = rows["peer: python -c 'import thermo'"]["median_s"]
    return {"cold_start": [{"command": k, "median_s": r["median_s"], "runs": r["runs"],
                            "over_interpreter": r["median_s"] / base, "over_import_thermo": r["median_s"] / peer}
                           for k, r in rows.items()]}


def _h_deviations(res):
    d = res.get("deviations")
    if not d or "points" not in d:
        return {}
    drop = next((r["median_s"] for r in (res.get("cold_start") or {}).get("rows", [])
                 if r["command"].startswith("mixwet drop")), None)
    return {"deviations": {"command": d["command"], "seconds": d["seconds"], "points": d["points"],
                           "figures": d["figures"], "exit_code": d["rc"],
                           "over_one_drop_cli_per_point": (d["seconds"] / (d["points"] * drop)) if drop else None}}


def _h_stability(res):
    s = res.get("stability")
    if not s:
        return {}
    return {"stability": {"table": s["table"], "failures": len(s["failures"]),
                          "cases": sum(r["cases"] for r in s["summary"]),
                          "convergence_errors": sum(r["ConvergenceError"] for r in s["summary"]),
                          "flagged": sum(r["flagged"] for r in s["summary"]),
                          "over_tol": {r["tier"]: r["over_tol"] for r in s["summary"] if r["over_tol"]},
                          "rejected": sum(r["rejected"] for r in s["summary"]),
                          # striped and grooved results checked against a finer solve (grids that have it)
                          **({"finer_checked": sum(r["finer_checked"] for r in s["summary"]),
                              "estimate_held": sum(r["estimate_held"] for r in s["summary"])}
                             if all("finer_checked" in r for r in s["summary"]) else {})}}


def _text(path: Path) -> str:
    return path.read_text().strip() if path.exists() else f"({path.name} missing)"


def _section(out: Path, name: str) -> str:
    f = out / name / "summary.md"
    if not f.exists():
        return ""
    text = f.read_text().strip().splitlines()
    # demote the script's own headings below the report's
    return "\n".join(("##" + ln) if ln.startswith("#") else ln for ln in text)


def write_report(out, res: dict) -> Path:
    """Write ``report.md`` and ``headline.json`` into ``out`` and return the report path."""
    out = Path(out)
    h = headline(res)
    (out / "headline.json").write_text(json.dumps(h, indent=1, default=str) + "\n")
    mc, v = res["machine"], res["versions"]
    L = ["# mixwet benchmark report", "",
         f"Run {'`mixwet bench --quick`' if res['quick'] else '`mixwet bench`'} started {res['started_utc']} UTC, "
         f"took {res['total_seconds']:.0f} s.", "",
         f"Machine: {mc['cpu']}, {mc['cores']} logical cores, {_f(mc['ram_GiB'])} GiB RAM, {mc['os']}, "
         f"load average at start {mc['load_average']} (the machine is shared: read ratios, not absolute times).", "",
         *([f"CPU extensions: {' '.join(mc['cpu_flags']) or 'unknown'}; BLAS: {'; '.join(mc['blas'])}.", ""]
           if "blas" in mc else []),
         "Versions: " + ", ".join(f"{k} {val or 'not installed'}" for k, val in v.items()) + ".", ""]
    if res.get("only"):
        L += [f"A partial run (`--only {','.join(res['only'])}`): the other sections are empty.", ""]
    if res["errors"]:
        L += ["**Steps that failed in this run:**", ""] + [f"* {k}: {e}" for k, e in res["errors"].items()] + [""]
    L += ["Contents: [property layer](#property-layer-against-thermo), "
          "[cap and axisymmetric tiers](#cap-and-axisymmetric-tiers), [mesh tier](#mesh-tier), "
          "[every tier on one scene](#every-tier-on-the-same-scene), "
          "[CLI cold start](#cli-cold-start), [deviation sweep](#deviation-sweep-end-to-end), "
          "[numerical stability](#numerical-stability-grid).", ""]

    L += ["## Property layer against thermo", ""]
    pr = res.get("properties", {})
    if "data" in pr:
        L += [f"`benchmarks/bench_properties.py {pr['args']}` ({pr['seconds']:.0f} s). Time per point, "
              "best of the repeats; the peer is thermo computing the same quantity point by point in this run, "
              "and the values are compared (max relative difference).", "",
              _text(out / "properties" / "output.md"), ""]
    L += ["## Cap and axisymmetric tiers", ""]
    w = res.get("wetting", {})
    if "cap" in w:
        L += [f"`benchmarks/bench_wetting.py{(' ' + w['args']) if w['args'] else ''}` (default sizes, {w['seconds']:.0f} s). The cap tier is the closed "
              "form (its reference is itself: the peer is a per-scene Python loop of the same formulas); the "
              "axisymmetric tier's error is measured against tol = 1e-11 solutions; Surface Evolver ran in the "
              "same process group where installed.", "",
              _section(out, "wetting"), "", "![axisym time vs error](wetting/axisym_time_vs_error.png)", ""]
    L += ["## Mesh tier", ""]
    m = res.get("mesh", {})
    if "ratios" in m:
        L += [f"`benchmarks/bench_mesh.py {m['args']}` ({m['seconds']:.0f} s). Error of the base radius (and "
              "height) against the exact cap (rho g/gamma = 0) and the axisymmetric reference (rho g/gamma = 1); "
              "on the striped scene, of the base diameters against the Richardson limit named in its section; "
              "Surface Evolver timed by its own clock in the same run. Two views: the user's path (the "
              "headline) times `solve(scene, method=\"mesh\", tol)` at the resolution mixwet's own error "
              "estimate picks, against Evolver's cheapest run within the same tol; the oracle view gives each "
              "code's cheapest run at each error level, chosen with hindsight of the true error.", "",
              _section(out, "mesh"), "",
              "Cost growth with vertex count (slope of log time against log vertices, runs with >= 700 "
              "vertices, recomputed here from `mesh/mesh_runs.csv`):", ""]
        L += [f"* {k}: time ~ vertices^{p:.2f}" for k, p in m["exponents"].items()]
        L += ["", "![mesh cost](mesh_cost.png) ![mesh time vs error](mesh/time_vs_error.png)"
              + (" ![striped time vs error](mesh/striped_time_vs_error.png)"
                 if (out / "mesh" / "striped_time_vs_error.png").exists() else ""), ""]
    L += ["## Every tier on the same scene", ""]
    if "tiers" in h:
        L += ["1 uL, gamma = 0.072 N/m, rho = 1000 kg/m^3, theta = 60 deg; error (max over base diameter and "
              "height) against the closed-form cap (Bo = 0, exact) or axisym at tol = 1e-11 (Bo = 1); time in "
              "process, best of the repeats after a warm-up. The cap's error at Bo = 1 is the cost of "
              "neglecting gravity.", "",
              "| Bo | tier | tol | time [ms] | error | estimate | converged | error <= tol |",
              "|---|---|---|---|---|---|---|---|"]
        L += [f"| {r['bond']:g} | {r['tier']} | {r['tol']:.0e} | {1e3 * r['seconds']:.3g} | {r['error']:.1e} | "
              f"{r['error_estimate']:.1e} | {r['converged']} | "
              f"{('yes' if r['error'] <= r['tol'] else '**no**') if r['converged'] else '- (flagged)'} |"
              for r in h["tiers"]]
        L += ["", "![tiers](tiers_time_vs_error.png)", ""]
    L += ["## CLI cold start", ""]
    if "cold_start" in h:
        L += ["Wall time of a fresh process, median over the runs; ratios against the bare interpreter "
              "and against importing thermo alone, both measured in this run.", "",
              "| command | runs | median [s] | / interpreter | / import thermo |", "|---|---|---|---|---|"]
        L += [f"| {r['command']} | {r['runs']} | {r['median_s']:.3f} | {r['over_interpreter']:.1f} | "
              f"{r['over_import_thermo']:.3f} |" for r in h["cold_start"]]
        L += ["", "![cold start](cold_start.png)", ""]
    L += ["## Deviation sweep end to end", ""]
    if "deviations" in h:
        d = h["deviations"]
        L += [f"`{d['command']}`: {d['points']} compositions, {d['figures']} figures, {d['seconds']:.2f} s wall "
              f"(exit code {d['exit_code']}) including process start; that is "
              f"{_f(d['over_one_drop_cli_per_point'], '{:.2f}')} x the cost of one `mixwet drop` cold start "
              "per composition (the shell-loop peer, measured above).", "",
              "```", _text(out / "deviations" / "summary.txt"), "```", ""]
    L += ["## Numerical-stability grid", ""]
    s = res.get("stability")
    if s:
        L += [f"{h['stability']['cases']} cases over contact angle, Bond number, volume and substrate parameters "
              f"({s['seconds']:.1f} s; every case in `stability_grid.csv`). Errors are against the axisymmetric "
              "reference at tol = 1e-10 (flat substrates) or, where the grid has it, the change to a finer solve "
              "(striped, grooved; the 'error vs' column says which, and older grids used the tier's own "
              "estimate); the cap "
              "error and iteration columns count converged cases only. 'flagged' is converged=False returned "
              "honestly (a requested cap neglecting gravity); NaN and other exceptions are failures.", "",
              s["table"], ""]
        if s["failures"]:
            L += ["Failures:", ""] + [f"* {r['tier']} theta={r['theta']} Bo={r['bond']} V={r['volume']} "
                                      f"{r['substrate']}: {r['outcome']} {r['message']}" for r in s["failures"]] + [""]
    path = out / "report.md"
    path.write_text("\n".join(L) + "\n")
    return path
