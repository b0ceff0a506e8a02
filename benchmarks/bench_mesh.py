"""Mesh-tier benchmark against Surface Evolver, both measured in this one run.

Run (one command, three to five minutes on 2 cores):

    python benchmarks/bench_mesh.py --out bench-report/mesh

Two views of the same codes:

* the user's path (the headline): ``solve(scene, method="mesh", tol=tol)`` as a user calls
  it, for tol 1e-3, 1e-4, 1e-5, whatever resolution mixwet's own error estimate then picks;
  its wall time, its true error against the reference, its own error estimate and converged
  flag, against Evolver's cheapest run (of those below, same run) whose true error is
  within the same tol (``user_path.csv``);
* the oracle (cost per accuracy): for each code the cheapest of a fixed set of resolutions
  whose true error meets the level, a choice made with hindsight of the error.

Scenes (V = 1, gamma = 1, theta = 60 deg): rho g / gamma = 0 (exact spherical cap) and 1
(axisymmetric Young-Laplace reference of ../shared/reference/surface-evolver.md), and a
chemically striped substrate exported by mixwet as an Evolver datafile (one 50 deg stripe
of width 1 centred under the drop, period 3, edges smoothed over 0.3: see STRIPED below for
why this scene), with its base diameters parallel and perpendicular to the stripes.

Timing of the oracle view: mixwet's ``solve_mesh`` is timed inside this process (perf_counter around the
call, after one warm-up call so scipy's import is not counted); Evolver by its own
``clock`` inside its command file (process start not counted). Both best of ``--repeat`` (on the flat scenes the repeats of the two codes are interleaved).
For each accuracy level 1e-3, 1e-4, 1e-5 the report gives the cheapest run of each that
reaches it in relative base-radius error (striped: the larger of the two base-diameter
errors) and the ratio mixwet time / Evolver best-mode time (goal <= 1), and the exponent
of cost against vertex count (log-log fit).

The striped reference has no closed form: it is the Richardson limit of Evolver's finest
quadratic runs (observed order), checked against the Richardson limit of mixwet's own
finest extrapolated runs; both limits, their distance and the runs that serve only them
are in the report.

User's path timing: perf_counter around ``solve`` in this process, best of
``--user-repeat`` calls, after one untimed ``solve`` of each scene at the loosest tol (so
imports and mixwet's topology cache are warm, as in a user's session after the first call);
on the flat scenes these calls are interleaved with the Evolver repeats. Its true error is
the larger relative error of base radius and height against the references of
../shared/reference/surface-evolver.md (striped: of the two base diameters against the
Richardson reference, plus that reference's uncertainty), the same measure for Evolver's
runs; "within tol" means that error is at most tol.

Writes ``user_path.csv``, ``mesh_runs.csv``, ``ratios.csv``, ``striped.csv``, ``striped_ratios.csv``,
``striped_reference.json``, ``summary.md``, ``time_vs_error.png`` and
``striped_time_vs_error.png`` (if matplotlib is installed) to ``--out``.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from mixwet.io.evolver import contact_line_extents, line_edges_command, write_fe  # noqa: E402
from mixwet.wetting.mesh import solve_mesh  # noqa: E402
from mixwet.wetting.scene import Scene  # noqa: E402
from mixwet.wetting.solve import solve  # noqa: E402
from mixwet.wetting.substrate import Striped  # noqa: E402

MOUND = Path("/usr/share/doc/evolver/examples/mound.fe")
# base radius references, surface-evolver.md: exact cap (c = 0), axisymmetric shooting (c = 1)
A_REF = {0.0: 0.9974575453, 1.0: 1.0252405886}
# apex heights, same sources (surface-evolver.md, exact cap and axisymmetric tables)
H_REF = {0.0: 0.5758823823, 1.0: 0.5349699114}
LEVELS = (1e-3, 1e-4, 1e-5)
SE_RUNS = [("linear", k) for k in (2, 3, 4, 5)] + [("quadratic", k) for k in (1, 2, 3, 4)]
MIX_RINGS = (4, 6, 8, 10, 12, 14, 16, 20, 24, 32)

_SE_PRINT = ('cx := avg(vertex where on_constraint 1, x); cy := avg(vertex where on_constraint 1, y);\n'
             'printf "RESULT %d %.15f %.15f %.15f %.15f %.15f %g\\n", vertex_count, total_energy, '
             'avg(vertex where on_constraint 1, sqrt((x-cx)^2+(y-cy)^2)), max(vertex, z), '
             'max(vertex where on_constraint 1, x)-min(vertex where on_constraint 1, x), '
             'max(vertex where on_constraint 1, y)-min(vertex where on_constraint 1, y), clock-t0;\n')


def _evolver(fe: Path, cmd: str, gravity: bool):
    exe = shutil.which("evolver")
    run = fe.parent / "run.cmd"
    run.write_text(cmd)
    args = [exe, "-x", "-Q"] + (["-q"] if gravity else []) + ["-f", run.name, fe.name]
    proc = subprocess.run(args, cwd=fe.parent, capture_output=True, text=True, timeout=600)
    out = proc.stdout
    res = [ln.split()[1:] for ln in out.splitlines() if ln.startswith("RESULT")]
    warn = sum("not positive definite" in ln for ln in (out + proc.stderr).splitlines())
    return [tuple(float(v) for v in r) for r in res], warn


def evolver_mound(G: float, model: str, levels: int, work: Path):
    """The surface-evolver.md command template on Evolver's own mound.fe."""
    fe = work / "mound.fe"
    if not fe.exists():
        shutil.copy(MOUND, fe)
    loop = f"for ( lev := 1 ; lev <= {levels} ; lev += 1 ) {{ r; g 5; hessian; hessian; }}\n"
    quad = "M 2\nhessian; hessian; hessian;\n" if model == "quadratic" else ""
    cmd = f"G {G}\nangle := 60\nt0 := clock\n{loop}{quad}{_SE_PRINT}q\n"
    res, _ = _evolver(fe, cmd, G > 0)
    n, E, a, h, dx, dy, clock = res[-1]
    return dict(vertices=int(n), energy=E, base_radius=a, height=h, clock=clock)


def best_of(f, repeat):
    best, out = math.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        dt = time.perf_counter() - t
        best = min(best, dt)
    return best, out


def _user_solve(scene, tol, **options):
    """One timed call of what a user calls: ``solve(scene, method="mesh", tol=tol)`` [s]."""
    t = time.perf_counter()
    r = solve(scene, method="mesh", tol=tol, **options)
    return time.perf_counter() - t, r


def flat_scene(c: float) -> Scene:
    """The flat benchmark drop: V = 1, gamma = 1, theta = 60 deg, rho g / gamma = c."""
    return Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0, density=c, gravity=1.0)


def bench_flat(repeat: int, have_se: bool, user_tols=LEVELS, user_repeat: int = 3):
    """Both codes on the flat scenes, best of ``repeat``. The repeats are interleaved (one
    pass of every mixwet run and every Evolver run, ``repeat`` times), so a slow spell of
    the shared machine falls on both codes alike rather than on whichever ran then. The
    user's-path solves (``user_tols``) run in the first ``user_repeat`` passes.

    Returns (oracle rows, user's-path results {(c, tol): (best seconds, DropResult)})."""
    solve_mesh(flat_scene(0.0), rings=4)  # warm-up
    for c in A_REF:
        if user_tols:
            solve(flat_scene(c), method="mesh", tol=max(user_tols))   # warm-up of the user's path
    best: dict = {}

    def keep(key, seconds, out):
        if key not in best or seconds < best[key][0]:
            best[key] = (seconds, out)

    user: dict = {}
    with tempfile.TemporaryDirectory() as d:
        for i in range(max(repeat, user_repeat if user_tols else 0)):
            for c in A_REF:
                scene = flat_scene(c)
                if i < repeat:
                    for n in MIX_RINGS:
                        keep((c, "mixwet", n), *best_of(lambda s=scene, n=n: solve_mesh(s, rings=n), 1))
                if i < user_repeat:
                    for tol in user_tols:
                        t, r = _user_solve(scene, tol)
                        if (c, tol) not in user or t < user[(c, tol)][0]:
                            user[(c, tol)] = (t, r)
                if have_se and i < repeat:
                    for model, lev in SE_RUNS:
                        o = evolver_mound(c, model, lev, Path(d))
                        keep((c, "evolver", (model, lev)), o["clock"], o)
    rows = []
    for c, aref in A_REF.items():
        for n in MIX_RINGS:
            t, r = best[(c, "mixwet", n)]
            rows.append(dict(c=c, code="mixwet", mode=f"extrapolated n={n}", vertices=sum(r.extra["vertices"]),
                             finest_vertices=r.extra["vertices"][-1], error=abs(r.base_radius / aref - 1),
                             height_error=abs(r.height / H_REF[c] - 1), estimate=r.error_estimate, seconds=t))
        for model, lev in (SE_RUNS if have_se else []):
            t, o = best[(c, "evolver", (model, lev))]
            rows.append(dict(c=c, code="evolver", mode=f"{model} r{lev}", vertices=o["vertices"],
                             finest_vertices=o["vertices"], error=abs(o["base_radius"] / aref - 1),
                             height_error=abs(o["height"] / H_REF[c] - 1), estimate=math.nan, seconds=t))
    return rows, user


def ratios(rows):
    out = []
    for c in A_REF:
        for lvl in LEVELS:
            def cheapest(code, c=c, lvl=lvl):
                ok = [r for r in rows if r["c"] == c and r["code"] == code and r["error"] <= lvl]
                return min(ok, key=lambda r: r["seconds"]) if ok else None
            m, e = cheapest("mixwet"), cheapest("evolver")
            out.append(dict(c=c, level=lvl, mixwet_mode=m["mode"] if m else "-",
                            mixwet_s=m["seconds"] if m else math.nan,
                            evolver_mode=e["mode"] if e else "-", evolver_s=e["seconds"] if e else math.nan,
                            ratio=(m["seconds"] / e["seconds"]) if (m and e) else math.nan))
    return out


def exponents(rows):
    res = {}
    for code in ("mixwet", "evolver"):
        for c in A_REF:
            pts = [r for r in rows if r["code"] == code and r["c"] == c and r["finest_vertices"] >= 700
                   and (code == "mixwet" or r["mode"].startswith("quadratic"))]
            if len(pts) >= 2:
                x = np.log([r["finest_vertices"] for r in pts])
                y = np.log([r["seconds"] for r in pts])
                res[f"{code} c={c:g}"] = float(np.polyfit(x, y, 1)[0])
    return res


# ---------------------------------------------------------------- the striped scene
# A drop centred on one wettable stripe about as wide as the drop: base (scene) angle 60
# deg, stripe 50 deg, width 1, period 3 (the next stripe begins 2.5 from the centre,
# beyond the footprint), edges smoothed over DELTA = 0.3 (C2 smoothstep, both codes).
# The contact line crosses each of the two stripe edges twice, transversally; the
# centred, mirror-symmetric state both codes start next to is a strict local minimum
# (Evolver's quadratic Hessian has index 0 there; a wettable stripe pulls an off-centre
# drop back). Why not the narrow stripes of period 0.5 the first version used: there the
# line crosses ~16 edges smoothed over 0.025, below the contact-line vertex spacing (0.06
# at 817 vertices), so the discrete energy has mesh-scale pinning states: Evolver's
# Hessian had index 2, its diameters jumped by 1 % between refinements and the linear
# model blew up at its fifth refinement.
STRIPED = Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0,
                substrate=Striped(period=3.0, width=1.0, contact_angle=50.0))
DELTA = 0.3
STRIPED_LABEL = ("theta 60 deg, one 50 deg stripe of width 1 under the drop (period 3), edges "
                 "smoothed over 0.3; V = 1, gamma = 1, no gravity")
ST_RINGS = (4, 6, 8, 10, 12, 16, 20, 24, 32, 48, 64)
ST_REF_RINGS = (32, 48, 64)          # mixwet's own limit: Richardson over its finest runs
# Evolver: the export at 2 and 3 rings (19 / 37 vertices), the flat scenes' protocol
ST_SE_RUNS = ([(2, "linear", k) for k in (1, 2, 3, 4, 5)] + [(3, "linear", k) for k in (1, 2, 3, 4)]
              + [(2, "quadratic", k) for k in (1, 2, 3, 4)] + [(3, "quadratic", k) for k in (1, 2, 3)])
ST_SE_REF = [(2, "quadratic", k) for k in (3, 4, 5)]   # Evolver's own limit; r5 only for it


def _hessian_warnings(out: str, skip_line: int) -> int:
    """'not positive definite' warnings of Evolver's output, except those its report
    attributes to command-file line ``skip_line`` (the eigenprobe)."""
    n, line = 0, None
    for ln in out.splitlines():
        if " Line " in ln and ln.rstrip().endswith(":"):
            try:
                line = int(ln.rstrip(":").split()[-1])
            except ValueError:
                line = None
        elif "not positive definite" in ln and line != skip_line:
            n += 1
    return n


def evolver_striped(fe: Path, model: str, levels: int, probe: bool):
    """The flat scenes' command template on the exported striped drop; the diameters from
    the contact-line edges (quadratic in the quadratic model), as mixwet measures its own."""
    quad = model == "quadratic"
    cmd = ["t0 := clock",
           f"for ( lev := 1 ; lev <= {levels} ; lev += 1 ) {{ r; g 5; hessian; hessian; }}",
           *(["M 2", "hessian; hessian; hessian;"] if quad else []),
           'printf "RESULT %d %.15f %.15f %.15f\\n", vertex_count, total_energy, body[1].volume, clock-t0;',
           line_edges_command(quad).rstrip("\n")]
    probe_line = len(cmd) + 1
    cmd += (["eigenprobe 0"] if probe else []) + ["q", ""]
    exe = shutil.which("evolver")
    (fe.parent / "run.cmd").write_text("\n".join(cmd))
    proc = subprocess.run([exe, "-x", "-Q", "-f", "run.cmd", fe.name], cwd=fe.parent, capture_output=True,
                          text=True, timeout=900)
    out = proc.stdout + proc.stderr
    res = [ln.split()[1:] for ln in out.splitlines() if ln.startswith("RESULT")]
    edges = [[float(v) for v in ln.split()[1:]] for ln in out.splitlines() if ln.startswith("EDGE")]
    eig = [ln.split(":")[1].split(",")[0].split()[0] for ln in out.splitlines() if ln.startswith("Eigencounts")]
    n, E, V, clock = res[-1]
    dpar, dper = contact_line_extents(edges)
    return dict(vertices=int(n), energy=float(E), volume=float(V), clock=float(clock), d_parallel=dpar,
                d_perpendicular=dper, hessian_warnings=_hessian_warnings(out, probe_line),
                hessian_index=int(eig[0]) if eig else None)


def _limit_halving(vals):
    """Richardson limit of a sequence on meshes halving h (three values): observed order
    p = log2(|d1| / |d2|) of the last two differences; (limit, p, |limit - last|), or the
    last value with the last change as its error if the differences do not contract."""
    a, b, c = vals
    d1, d2 = b - a, c - b
    if d1 == 0 or d2 == 0 or d1 * d2 < 0 or abs(d2) >= abs(d1):
        return c, math.nan, abs(d2)
    p = math.log2(abs(d1) / abs(d2))
    lim = c + d2 / (2 ** p - 1)
    return lim, p, abs(lim - c)


def _limit_rings(ns, vals):
    """Richardson limit of a sequence at ring counts ns (h ~ 1/n, not halving): the order p
    that fits the three values, solved by bisection on [0.5, 8]; as _limit_halving."""
    (n0, n1, n2), (a, b, c) = ns, vals
    d1, d2 = b - a, c - b
    if d1 == 0 or d2 == 0 or d1 * d2 < 0:
        return c, math.nan, abs(d2)
    f = lambda p: (n0 ** -p - n1 ** -p) / (n1 ** -p - n2 ** -p) - d1 / d2  # noqa: E731
    lo, hi = 0.5, 8.0
    if f(lo) * f(hi) > 0:
        return c, math.nan, abs(d2)
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(lo) * f(mid) > 0 else (lo, mid)
    p = 0.5 * (lo + hi)
    lim = c + d2 * n2 ** -p / (n1 ** -p - n2 ** -p)
    return lim, p, abs(lim - c)


def bench_striped(repeat: int, have_se: bool):
    """Both codes on the striped scene at several resolutions; the reference diameters from
    each code's own Richardson limit. Returns (runs, reference)."""
    rows = []
    solve_mesh(STRIPED, rings=4, delta=DELTA)   # warm-up
    for n in ST_RINGS:
        t, r = best_of(lambda n=n: solve_mesh(STRIPED, rings=n, delta=DELTA), repeat)
        rows.append(dict(code="mixwet", mode=f"extrapolated n={n}", vertices=sum(r.extra["vertices"]),
                         finest_vertices=r.extra["vertices"][-1], d_parallel=r.base_diameter_parallel,
                         d_perpendicular=r.base_diameter_perpendicular, energy=r.energy,
                         estimate=r.error_estimate, seconds=t, hessian_warnings=0, hessian_index=None,
                         reference_only=False))
    mref = {n: next(r for r in rows if r["mode"] == f"extrapolated n={n}") for n in ST_REF_RINGS}
    ref = {"mixwet_runs": [f"extrapolated n={n}" for n in ST_REF_RINGS],
           "mixwet_finest_estimate": mref[ST_REF_RINGS[-1]]["estimate"]}
    for k in ("d_parallel", "d_perpendicular"):
        lim, p, err = _limit_rings(ST_REF_RINGS, [mref[n][k] for n in ST_REF_RINGS])
        ref[f"mixwet_{k}"], ref[f"mixwet_{k}_order"], ref[f"mixwet_{k}_uncertainty"] = lim, p, err
    if have_se:
        with tempfile.TemporaryDirectory() as d:
            fes = {}
            for k in sorted({s for s, _, _ in ST_SE_RUNS + ST_SE_REF}):
                (Path(d) / f"start{k}").mkdir()
                fes[k] = write_fe(STRIPED, Path(d) / f"start{k}" / "striped.fe", rings=k, delta=DELTA)
            seref = {}
            for start, model, lev in ST_SE_RUNS + [r for r in ST_SE_REF if r not in ST_SE_RUNS]:
                only_ref = (start, model, lev) not in ST_SE_RUNS
                best = None
                for i in range(1 if only_ref else repeat):
                    o = evolver_striped(fes[start], model, lev, probe=(i == 0 and not only_ref))
                    if best is None or o["clock"] < best["clock"]:
                        best = dict(o, hessian_index=o["hessian_index"] if best is None else best["hessian_index"])
                row = dict(code="evolver", mode=f"{model} r{lev} (from {start} rings)", vertices=best["vertices"],
                           finest_vertices=best["vertices"], d_parallel=best["d_parallel"],
                           d_perpendicular=best["d_perpendicular"], energy=best["energy"], estimate=math.nan,
                           seconds=best["clock"], hessian_warnings=best["hessian_warnings"],
                           hessian_index=best["hessian_index"], reference_only=only_ref)
                rows.append(row)
                if (start, model, lev) in ST_SE_REF:
                    seref[lev] = row
            levs = [k for _, _, k in ST_SE_REF]
            ref["evolver_runs"] = [seref[k]["mode"] for k in levs]
            for k in ("d_parallel", "d_perpendicular"):
                lim, p, err = _limit_halving([seref[j][k] for j in levs])
                ref[f"evolver_{k}"], ref[f"evolver_{k}_order"], ref[f"evolver_{k}_uncertainty"] = lim, p, err
    # the reference: Evolver's limit where Evolver ran (its finest run then serves only the
    # limit), else mixwet's (and then mixwet's finest run serves only the limit)
    src = "evolver" if have_se else "mixwet"
    ref["source"] = src
    if src == "mixwet":
        mref[ST_REF_RINGS[-1]]["reference_only"] = True
    for k in ("d_parallel", "d_perpendicular"):
        ref[k] = ref[f"{src}_{k}"]
        if have_se:
            ref[f"{k}_codes_apart"] = abs(ref[f"mixwet_{k}"] / ref[f"evolver_{k}"] - 1)
    ref["uncertainty"] = max(ref[f"{src}_{k}_uncertainty"] / ref[k] for k in ("d_parallel", "d_perpendicular"))
    for r in rows:
        r["error_parallel"] = abs(r["d_parallel"] / ref["d_parallel"] - 1)
        r["error_perpendicular"] = abs(r["d_perpendicular"] / ref["d_perpendicular"] - 1)
        r["error"] = max(r["error_parallel"], r["error_perpendicular"])
    ref["best"] = {}
    for code in ("mixwet", "evolver"):
        c = [r for r in rows if r["code"] == code and not r["reference_only"]]
        if c:
            b = min(c, key=lambda r: r["error"])
            ref["best"][code] = {"mode": b["mode"], "error": b["error"], "seconds": b["seconds"]}
    return rows, ref


def striped_ratios(rows, ref):
    """Cheapest run of each code reaching each level: error plus the reference's own
    uncertainty at most the level (runs that serve only the reference excluded)."""
    out = []
    for lvl in LEVELS:
        def cheapest(code, lvl=lvl):
            ok = [r for r in rows if r["code"] == code and not r["reference_only"]
                  and r["error"] + ref["uncertainty"] <= lvl]
            return min(ok, key=lambda r: r["seconds"]) if ok else None
        m, e = cheapest("mixwet"), cheapest("evolver")
        out.append(dict(level=lvl, mixwet_mode=m["mode"] if m else "not reached",
                        mixwet_s=m["seconds"] if m else math.nan,
                        evolver_mode=e["mode"] if e else "not reached", evolver_s=e["seconds"] if e else math.nan,
                        ratio=(m["seconds"] / e["seconds"]) if (m and e) else math.nan))
    return out


def bench_user_striped(tols, repeat: int):
    """The user's path on the striped scene: ``solve(STRIPED, method="mesh", tol=tol,
    delta=DELTA)`` (the smoothing width is part of the scene Evolver is given), best of
    ``repeat`` after one untimed warm-up solve. Returns {tol: (best seconds, DropResult)}."""
    out: dict = {}
    if not tols:
        return out
    solve(STRIPED, method="mesh", tol=max(tols), delta=DELTA)   # warm-up
    for _ in range(repeat):
        for tol in tols:
            t, r = _user_solve(STRIPED, tol, delta=DELTA)
            if tol not in out or t < out[tol][0]:
                out[tol] = (t, r)
    return out


def _cheapest_within(runs, tol, err):
    """The fastest of ``runs`` whose true error ``err(run)`` is at most ``tol``, or None."""
    ok = [r for r in runs if err(r) <= tol]
    return min(ok, key=lambda r: r["seconds"]) if ok else None


def user_path_rows(flat_user, flat_rows, st_user, st_rows, st_ref, repeat: int):
    """The user's-path table: one row per scene and tol, mixwet's ``solve`` against
    Evolver's cheapest run of this run whose true error (same measure) is within tol.

    Flat scenes: error = max relative error of base radius and height against the exact
    cap / axisymmetric reference. Striped: max relative error of the two base diameters
    against the Richardson reference plus that reference's own uncertainty (both codes)."""
    out = []

    def row(scene, tol, t, r, base_err, h_err, unc, peer):
        err = max(base_err, h_err if h_err == h_err else 0.0) + unc
        return dict(scene=scene, tol=tol, mixwet_s=t, repeats=repeat, error=err, base_error=base_err,
                    height_error=h_err, reference_uncertainty=unc, estimate=r.error_estimate,
                    error_over_estimate=err / r.error_estimate if r.error_estimate > 0 else math.nan,
                    converged=bool(r.converged), within_tol=bool(err <= tol),
                    vertices="/".join(str(v) for v in r.extra.get("vertices", [])),
                    evolver_mode=peer["mode"] if peer else "not reached",
                    evolver_s=peer["seconds"] if peer else math.nan,
                    evolver_error=peer["user_error"] if peer else math.nan,
                    ratio=t / peer["seconds"] if peer else math.nan)

    for c in A_REF:
        se = [dict(r, user_error=max(r["error"], r["height_error"])) for r in flat_rows
              if r["code"] == "evolver" and r["c"] == c]
        for tol in sorted({k[1] for k in flat_user if k[0] == c}, reverse=True):
            t, r = flat_user[(c, tol)]
            peer = _cheapest_within(se, tol, lambda x: x["user_error"])
            out.append(row(f"flat, rho g/gamma = {c:g}", tol, t, r, abs(r.base_radius / A_REF[c] - 1),
                           abs(r.height / H_REF[c] - 1), 0.0, peer))
    if st_user:
        unc = st_ref["uncertainty"]
        se = [dict(r, user_error=r["error"] + unc) for r in st_rows
              if r["code"] == "evolver" and not r["reference_only"]]
        for tol in sorted(st_user, reverse=True):
            t, r = st_user[tol]
            err = max(abs(r.base_diameter_parallel / st_ref["d_parallel"] - 1),
                      abs(r.base_diameter_perpendicular / st_ref["d_perpendicular"] - 1))
            peer = _cheapest_within(se, tol, lambda x: x["user_error"])
            out.append(row("striped", tol, t, r, err, math.nan, unc, peer))
    return out


def user_path_summary(rows, have_se):
    """Markdown lines of the user's-path section."""
    rep = rows[0]["repeats"] if rows else 0
    L = ["## The user's path: `solve(scene, method=\"mesh\", tol)` against Evolver's cheapest run within tol", "",
         f"mixwet: wall time of `solve` in this process, best of {rep} call(s), imports and caches warm (one "
         "untimed solve of the scene first), at whatever resolution its own error estimate chooses (striped: "
         f"`delta={DELTA:g}`, the edge smoothing of the scene Evolver is given). True error: "
         "the larger relative error of base radius and height (flat, against the exact cap or the axisymmetric "
         "reference) or of the two base diameters plus the reference's uncertainty (striped, against the "
         "Richardson reference of its section). Evolver: its cheapest run in this benchmark whose true error, "
         "the same measure, is within tol; its own `clock`"
         + ("." if have_se else " (Evolver not installed: no peer)."), "",
         "| scene | tol | mixwet s | true error | base err | height err | estimate | true/estimate | converged | "
         "within tol | vertices per level | Evolver run | Evolver error | Evolver s | ratio |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        L.append(f"| {r['scene']} | {r['tol']:.0e} | {r['mixwet_s']:.3g} | {r['error']:.1e} | {r['base_error']:.1e} | "
                 f"{_g(r['height_error'], '{:.1e}')} | {r['estimate']:.1e} | {_g(r['error_over_estimate'], '{:.2f}')} | "
                 f"{r['converged']} | {'yes' if r['within_tol'] else '**no**'} | {r['vertices']} | "
                 f"{r['evolver_mode']} | {_g(r['evolver_error'], '{:.1e}')} | {_g(r['evolver_s'], '{:.3g}')} | "
                 f"{_g(r['ratio'], '{:.2f}')} |")
    if rows:
        L += ["", f"True error within tol every time: {'yes' if all(r['within_tol'] for r in rows) else '**no**'}; "
              f"time ratio mixwet / Evolver at most 1 every time: "
              f"{'yes' if all(r['ratio'] <= 1 for r in rows) else '**no**'}."]
    return L


def _g(v, fmt):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else fmt.format(v)


def striped_summary(st, ref, rat):
    """Markdown lines of the striped section."""
    L = ["", f"## Striped scene ({STRIPED_LABEL}; exported .fe for Evolver)", "",
         "Diameters are the contact line's extents through the footprint centre (parallel: along the stripes), "
         "Evolver's from its contact-line edges (quadratic edges in the quadratic model). Error: the larger "
         "relative error of the two diameters against the reference below.", "",
         "Reference (Richardson over each code's own finest runs, observed order):", ""]
    for code, runs in (("mixwet", ref["mixwet_runs"]), ("evolver", ref.get("evolver_runs"))):
        if f"{code}_d_parallel" not in ref:
            continue
        L.append(f"* {code} ({', '.join(runs)}): D parallel {ref[f'{code}_d_parallel']:.8f} "
                 f"(order {_g(ref[f'{code}_d_parallel_order'], '{:.2f}')}, +- {ref[f'{code}_d_parallel_uncertainty']:.1e}), "
                 f"D perpendicular {ref[f'{code}_d_perpendicular']:.8f} "
                 f"(order {_g(ref[f'{code}_d_perpendicular_order'], '{:.2f}')}, "
                 f"+- {ref[f'{code}_d_perpendicular_uncertainty']:.1e})")
    L.append(f"* mixwet's own error estimate of its finest run: {ref['mixwet_finest_estimate']:.1e}")
    if "d_parallel_codes_apart" in ref:
        L.append(f"* the two codes' limits differ by {ref['d_parallel_codes_apart']:.1e} (parallel) and "
                 f"{ref['d_perpendicular_codes_apart']:.1e} (perpendicular), relative")
    L += [f"* reference used: {ref['source']}'s limit (D parallel {ref['d_parallel']:.8f}, "
          f"D perpendicular {ref['d_perpendicular']:.8f}, relative uncertainty {ref['uncertainty']:.1e}); "
          "a run reaches a level when its error plus that uncertainty is at most the level; the run that "
          "only serves the reference (marked 'ref') is no candidate", "",
          "| level | mixwet run | mixwet s | Evolver run | Evolver s | ratio |", "|---|---|---|---|---|---|"]
    for r in rat:
        for code, b in ref["best"].items():
            if r[f"{code}_mode"] == "not reached":
                r = dict(r, **{f"{code}_mode": f"not reached (best: {b['mode']}, {b['error']:.1e} in "
                                               f"{b['seconds']:.3g} s)"})
        L.append(f"| {r['level']:.0e} | {r['mixwet_mode']} | {_g(r['mixwet_s'], '{:.3g}')} | {r['evolver_mode']} | "
                 f"{_g(r['evolver_s'], '{:.3g}')} | {_g(r['ratio'], '{:.2f}')} |")
    L += ["", "| code | run | vertices | D parallel | D perpendicular | err par | err perp | energy | s | "
          "Hessian warnings | Hessian index |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in st:
        L.append(f"| {r['code']} | {r['mode']}{' (ref)' if r['reference_only'] else ''} | {r['vertices']} | "
                 f"{r['d_parallel']:.8f} | {r['d_perpendicular']:.8f} | {r['error_parallel']:.1e} | "
                 f"{r['error_perpendicular']:.1e} | {r['energy']:.10f} | {r['seconds']:.4f} | "
                 f"{r['hessian_warnings']} | {_g(r['hessian_index'], '{:d}')} |")
    L += ["", "Hessian index: Evolver's count of negative eigenvalues at the end (`eigenprobe 0`, first repeat); "
          "Hessian warnings: its 'not positive definite' warnings during the solve. Both come from the linear "
          "model's lowest mode, the translation along the stripes (neutral in the continuum): measured -4.9e-3, "
          "-1.7e-3, -5.1e-4 at 217, 817, 3169 vertices (falling as h^2), positive in the quadratic model "
          "(1.2e-4, 1.9e-5, 2.6e-6), whose index 0 makes the state a strict local minimum."]
    return L


def _csv(path, rows):
    if not rows:
        return
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="bench-report/mesh")
    ap.add_argument("--repeat", type=int, default=3, help="best of this many runs (oracle view, Evolver)")
    ap.add_argument("--user-repeat", type=int, default=3, help="best of this many solve(tol) calls")
    ap.add_argument("--user-tols", default="1e-3,1e-4,1e-5",
                    help="tolerances of the user's path, comma-separated ('' for none)")
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    tols = tuple(float(t) for t in a.user_tols.split(",") if t.strip())
    have_se = shutil.which("evolver") is not None and MOUND.exists()
    rows, flat_user = bench_flat(a.repeat, have_se, tols, a.user_repeat)
    rat = ratios(rows)
    exps = exponents(rows)
    st, st_ref = bench_striped(a.repeat, have_se)
    st_rat = striped_ratios(st, st_ref)
    user = user_path_rows(flat_user, rows, bench_user_striped(tols, a.user_repeat), st, st_ref, a.user_repeat)
    _csv(out / "user_path.csv", user)
    _csv(out / "mesh_runs.csv", rows)
    _csv(out / "ratios.csv", rat)
    _csv(out / "striped.csv", st)
    _csv(out / "striped_ratios.csv", st_rat)
    (out / "striped_reference.json").write_text(json.dumps(dict(st_ref, scene=STRIPED_LABEL), indent=1) + "\n")
    L = ["# Mesh tier vs Surface Evolver (one run)", "", f"Evolver available: {have_se}.", ""]
    L += user_path_summary(user, have_se)
    L += ["", "## Oracle view: cost per accuracy", "",
         "Each code's cheapest run of a fixed set of resolutions whose true base-radius error meets the level "
         "(chosen with hindsight of the true error, which a user does not have). "
         f"Times: mixwet `solve_mesh(rings=n)` perf_counter in-process, Evolver `clock`; best of {a.repeat}.", "",
         "| rho g/gamma | error level | mixwet run | mixwet s | Evolver best run | Evolver s | ratio |",
         "|---|---|---|---|---|---|---|"]
    for r in rat:
        L.append(f"| {r['c']:g} | {r['level']:.0e} | {r['mixwet_mode']} | {r['mixwet_s']:.3g} | "
                 f"{r['evolver_mode']} | {r['evolver_s']:.3g} | {r['ratio']:.2f} |")
    L += ["", "Cost exponent (time ~ vertices^p, finest level >= 700 vertices; Evolver quadratic):", ""]
    L += [f"* {k}: p = {v:.2f}" for k, v in exps.items()]
    L += ["", "## All runs", "", "| rho g/gamma | code | run | vertices (all levels) | rel. error a | rel. error h | "
          "estimate | s |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        L.append(f"| {r['c']:g} | {r['code']} | {r['mode']} | {r['vertices']} | {r['error']:.2e} | "
                 f"{r['height_error']:.2e} | {r['estimate']:.1e} | {r['seconds']:.4f} |")
    L += striped_summary(st, st_ref, st_rat)
    (out / "summary.md").write_text("\n".join(L) + "\n")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axs = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
        for ax, c in zip(axs, A_REF, strict=True):
            for code, mk in (("mixwet", "o-"), ("evolver", "s--")):
                for mode in (("linear", "quadratic") if code == "evolver" else ("extrapolated",)):
                    pts = [r for r in rows if r["c"] == c and r["code"] == code and r["mode"].startswith(mode)]
                    if pts:
                        ax.loglog([r["error"] for r in pts], [r["seconds"] for r in pts], mk,
                                  label=f"{code} {mode}")
            ax.set_xlabel("relative error of base radius")
            ax.set_title(f"theta = 60 deg, rho g / gamma = {c:g}")
            ax.invert_xaxis()
            ax.legend()
        axs[0].set_ylabel("solve time [s]")
        fig.tight_layout()
        fig.savefig(out / "time_vs_error.png", dpi=120)
        fig, ax = plt.subplots(figsize=(5.5, 4))
        for code, mode, mk in (("mixwet", "extrapolated", "o-"), ("evolver", "linear", "s--"),
                               ("evolver", "quadratic", "s--")):
            for start in ((None,) if code == "mixwet" else (2, 3)):
                pts = [r for r in st if r["code"] == code and r["mode"].startswith(mode) and not r["reference_only"]
                       and (start is None or r["mode"].endswith(f"(from {start} rings)"))]
                if pts:
                    ax.loglog([r["error"] for r in pts], [r["seconds"] for r in pts], mk,
                              label=f"{code} {mode}" + ("" if start is None else f", {start}-ring start"))
        ax.set_xlabel("relative error of base diameters (max of the two)")
        ax.set_ylabel("solve time [s]")
        ax.set_title("striped scene")
        ax.invert_xaxis()
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out / "striped_time_vs_error.png", dpi=120)
    except ImportError:
        pass
    print((out / "summary.md").read_text())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
