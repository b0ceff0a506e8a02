"""Run every mixwet benchmark in one process group and write one report folder.

``run_bench(out, quick)`` starts one child process in a new session (its own process
group); that child runs the benchmark scripts beside this file as its own subprocesses
(so they share its group), measures the CLI cold start and the deviation sweep end to
end, runs the numerical-stability grid (:mod:`mixwet.bench.stability`) in process, and
writes ``report.md``, ``headline.json`` and the PNG plots. An interrupt or a timeout
kills the whole group at once: no benchmark is left running.

Run it as ``mixwet bench`` or ``python benchmarks/run_all.py`` from a source checkout; it
measures the checkout's mixwet (the repository root goes first on ``sys.path``).

Every timing is reported next to a peer measured in the same run (a ratio) and every
accuracy figure against a reference; the machine and the versions head the report.
"""

from __future__ import annotations

import csv
import json
import os
import signal
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
if str(HERE.parent) not in sys.path:
    sys.path.insert(0, str(HERE.parent))

from mixwet.errors import InputError, MixwetError  # noqa: E402

__all__ = ["run_bench", "scripts_dir", "STEPS"]

STEPS = ("properties", "wetting", "mesh", "tiers", "cold_start", "deviations", "stability")


def scripts_dir() -> Path:
    """The repository's ``benchmarks/`` folder (where this file is) [path]."""
    return HERE


def run_bench(out, quick: bool = False, timeout: float | None = None, *, echo=print,
              only: tuple[str, ...] | None = None) -> Path:
    """Run all benchmarks in one process group and write the report folder.

    Parameters
    ----------
    out : str or Path
        Report folder [path]; created if missing, its previous report files are replaced.
    quick : bool
        Small sizes (about a minute on 2 cores) instead of the full run.
    timeout : float, optional
        Kill the whole process group after this many seconds [s].
    echo : callable
        Progress lines go here (``print`` by default).
    only : tuple of str, optional
        Run only these steps (names in ``STEPS``); the report then has only their sections.

    Returns
    -------
    Path
        ``out/report.md``.

    Raises
    ------
    mixwet.errors.InputError
        If ``out`` exists and is not a folder, or cannot be written, or ``only`` names an
        unknown step.
    mixwet.errors.MixwetError
        If the benchmark group failed or timed out.
    """
    out = Path(out)
    only = _check_only(only)
    _check_out(out)
    cmd = ([sys.executable, str(HERE / "runner.py"), str(out)] + (["--quick"] if quick else [])
           + (["--only", ",".join(only)] if only else []))
    # every script measures this checkout's mixwet, installed or not
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(HERE.parent)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]))
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, bufsize=1, env=env)

    def pump():
        for line in proc.stdout:
            echo(line.rstrip("\n"))

    reader = threading.Thread(target=pump, daemon=True)
    reader.start()
    try:
        rc = proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        _kill_group(proc)
        raise MixwetError(f"benchmark group killed after the {timeout:g} s timeout") from None
    except BaseException:  # Ctrl-C: the whole group goes, not only the child
        _kill_group(proc)
        raise
    reader.join(timeout=5)
    if rc != 0:
        raise MixwetError(f"benchmark group failed (exit code {rc}); see {out / 'logs'}")
    report = out / "report.md"
    if not report.exists():
        raise MixwetError(f"the benchmark group ended without writing {report}")
    return report


def _check_only(only) -> tuple[str, ...] | None:
    if only is None:
        return None
    names = tuple(only.split(",")) if isinstance(only, str) else tuple(only)
    bad = [n for n in names if n not in STEPS]
    if bad or not names:
        raise InputError("--only", ",".join(names), f"comma-separated steps out of {', '.join(STEPS)}")
    return names


def _check_out(out: Path):
    if out.exists() and not out.is_dir():
        raise InputError("--out", str(out), "a folder (this path is a file)")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise InputError("--out", str(out), f"a writable folder ({e.strerror})") from None
    if not os.access(out, os.W_OK | os.X_OK):
        raise InputError("--out", str(out), "a writable folder")


def _kill_group(proc):
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait()


# --- inside the group -------------------------------------------------------------------------
def _sh(cmd, log: Path, cwd=None, timeout=900) -> tuple[int, float]:
    t = time.perf_counter()
    with open(log, "w") as fh:
        p = subprocess.run(cmd, stdout=fh, stderr=subprocess.STDOUT, cwd=cwd, timeout=timeout)
    return p.returncode, time.perf_counter() - t


def _wall(cmd, n: int) -> list[float]:
    ts = []
    for _ in range(n):
        t = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True)
        ts.append(time.perf_counter() - t)
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed: {p.stderr.strip().splitlines()[-1:]}")
    return ts


def _read_csv(path: Path) -> list[dict]:
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    for r in rows:
        for k, v in r.items():
            try:
                r[k] = float(v)
            except (TypeError, ValueError):
                pass
    return rows


def _step_properties(out: Path, quick: bool, res: dict):
    d = out / "properties"
    d.mkdir(exist_ok=True)
    # --repeat 2: best of two, so the first (cold-cache) call of the first model is not what is timed
    args = ["--n", "20000", "--sub", "200", "--sub-butler", "20", "--repeat", "2"] if quick else []
    rc, s = _sh([sys.executable, str(scripts_dir() / "bench_properties.py"), *args, "--json", str(d / "results.json")],
                d / "output.md")
    res["properties"] = {"rc": rc, "seconds": s, "args": " ".join(args)}
    if rc == 0:
        res["properties"]["data"] = json.loads((d / "results.json").read_text())


def _step_wetting(out: Path, quick: bool, res: dict):
    d = out / "wetting"
    # the script's full size takes ~12 s on 2 cores, so even --quick runs it: its own --quick
    # (one scene, two tolerances) is too thin for a time-vs-error curve
    args = ["--out", str(d)]
    d.mkdir(exist_ok=True)
    rc, s = _sh([sys.executable, str(scripts_dir() / "bench_wetting.py"), *args], out / "logs" / "wetting.log")
    res["wetting"] = {"rc": rc, "seconds": s, "args": ""}
    if rc == 0:
        res["wetting"]["cap"] = _read_csv(d / "cap_throughput.csv")[0]
        res["wetting"]["axisym"] = _read_csv(d / "axisym_time_vs_error.csv")
        se = d / "evolver_vs_axisym.csv"   # absent or empty where Surface Evolver (or its mound.fe) is missing
        res["wetting"]["evolver"] = _read_csv(se) if se.exists() and se.stat().st_size else []


def _step_mesh(out: Path, quick: bool, res: dict):
    d = out / "mesh"
    d.mkdir(exist_ok=True)
    # best of 5 for both codes: Evolver's clock on its 182-vertex run varied 9.0-13.8 ms
    # between full runs with best of 3, mixwet's striped 1e-3 solve 24.8-40.5 ms. The
    # user's path (solve(tol)) also best of 5; --quick
    # leaves out tol 1e-5 (6-10 s per call on the flat scenes and the striped one)
    args = ["--out", str(d), "--repeat", "1" if quick else "5", "--user-repeat", "1" if quick else "5",
            "--user-tols", "1e-3,1e-4" if quick else "1e-3,1e-4,1e-5"]
    rc, s = _sh([sys.executable, str(scripts_dir() / "bench_mesh.py"), *args], out / "logs" / "mesh.log")
    res["mesh"] = {"rc": rc, "seconds": s, "args": " ".join(args[2:])}
    if rc == 0:
        runs = _read_csv(d / "mesh_runs.csv")
        if (d / "user_path.csv").exists():
            res["mesh"]["user_path"] = _read_csv(d / "user_path.csv")
        res["mesh"]["ratios"] = _read_csv(d / "ratios.csv")
        if (d / "striped_ratios.csv").exists() and (d / "striped_reference.json").exists():
            res["mesh"]["striped_ratios"] = _read_csv(d / "striped_ratios.csv")
            res["mesh"]["striped_reference"] = json.loads((d / "striped_reference.json").read_text())
        res["mesh"]["exponents"] = _cost_exponents(runs)
        res["mesh"]["runs"] = runs
        _plot_mesh_cost(out / "mesh_cost.png", runs)


def _cost_exponents(runs) -> dict:
    """Slope p of log(seconds) against log(vertices) over the runs with >= 700 vertices."""
    import numpy as np

    exps = {}
    for code in ("mixwet", "evolver"):
        for c in sorted({r["c"] for r in runs}):
            pts = [r for r in runs if r["code"] == code and r["c"] == c and r["vertices"] >= 700
                   and (code == "mixwet" or str(r["mode"]).startswith("quadratic"))]
            if len(pts) >= 2:
                p = np.polyfit(np.log([r["vertices"] for r in pts]), np.log([r["seconds"] for r in pts]), 1)[0]
                exps[f"{code} rho g/gamma={c:g}"] = float(p)
    return exps


def _step_tiers(out: Path, quick: bool, res: dict):
    """Every tier on the same scenes, time against error: the tier choice a user faces.

    Scenes: V = 1 uL, gamma = 0.072 N/m, rho = 1000 kg/m^3, theta = 60 deg, Bond number 0
    (reference: the closed-form cap, exact) and 1 (reference: axisym at tol = 1e-11). Error:
    max relative error of base diameter and height. Time: best of the repeats, in process,
    after one warm-up solve of each tier.
    """
    from mixwet.bench.stability import grid_scene as _scene
    from mixwet.wetting.axisym import solve_axisym
    from mixwet.wetting.cap import solve_cap
    from mixwet.wetting.solve import solve

    repeat = 1 if quick else 3
    # axisym stops at 1e-9: the Bo = 1 reference is axisym at 1e-11 itself
    tols = {"axisym": (1e-3, 1e-5, 1e-7, 1e-9),
            "mesh": (1e-3, 1e-4, 3e-5) if quick else (1e-3, 1e-4, 3e-5, 1e-5)}
    rows = []
    for bond in (0.0, 1.0):
        sc = _scene(60.0, bond, 1e-9)
        ref = solve_cap(sc) if bond == 0.0 else solve_axisym(sc, tol=1e-11)
        for tier in ("cap", "axisym", "mesh"):
            solve(sc, method=tier, tol=1e-3)  # warm-up (imports, caches)
            for tol in (1e-6,) if tier == "cap" else tols[tier]:
                ts = []
                for _ in range(repeat):
                    t = time.perf_counter()
                    r = solve(sc, method=tier, tol=tol)
                    ts.append(time.perf_counter() - t)
                err = max(abs(r.base_diameter / ref.base_diameter - 1), abs(r.height / ref.height - 1))
                rows.append({"bond": bond, "tier": tier, "tol": tol, "seconds": min(ts), "error": err,
                             "error_estimate": r.error_estimate, "converged": r.converged})
    with open(out / "tiers_time_vs_error.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    res["tiers"] = {"rows": rows}
    _plot_tiers(out / "tiers_time_vs_error.png", rows)


def _pyplot():
    """matplotlib.pyplot on the Agg backend, or None where matplotlib is not installed."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    return plt


def _plot_tiers(path, rows):
    plt = _pyplot()
    if plt is None:
        return
    fig, axs = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, bond in zip(axs, (0.0, 1.0), strict=True):
        for tier, mk in (("cap", "D"), ("axisym", "o-"), ("mesh", "s-")):
            pts = [r for r in rows if r["bond"] == bond and r["tier"] == tier]
            # an exact result (error 0) is drawn at 1e-16, the round-off floor
            ax.loglog([max(r["error"], 1e-16) for r in pts], [1e3 * r["seconds"] for r in pts], mk, label=tier)
        ax.invert_xaxis()
        ax.set_xlabel("relative error (base diameter, height)")
        ax.set_title(f"1 uL, theta = 60 deg, Bo = {bond:g}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    axs[0].set_ylabel("solve time [ms]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _step_cold(out: Path, quick: bool, res: dict):
    py = sys.executable
    n, n_peer = (5, 1) if quick else (11, 3)
    cmds = {
        "python -c pass (interpreter alone)": ([py, "-c", "pass"], n),
        "python -c 'import mixwet'": ([py, "-c", "import mixwet"], n),
        "mixwet props (1 point, ideal)": ([py, "-m", "mixwet", "props", "--system", "methanol-water", "--x", "0.5",
                                           "--T", "298.15"], n),
        "mixwet props (21 points, ideal+butler)": ([py, "-m", "mixwet", "props", "--system", "methanol-water",
                                                    "--x", "0:1:0.05", "--T", "298.15", "--model", "ideal,butler"], n),
        "mixwet drop (9 uL axisym)": ([py, "-m", "mixwet", "drop", "--volume", "9uL", "--contact-angle", "60",
                                       "--surface-tension", "0.072", "--density", "1000"], n),
        "peer: python -c 'import thermo'": ([py, "-c", "import thermo"], n_peer),
    }
    rows = []
    for name, (cmd, k) in cmds.items():
        ts = _wall(cmd, k)
        rows.append({"command": name, "runs": k, "median_s": statistics.median(ts), "min_s": min(ts)})
    res["cold_start"] = {"rows": rows}
    _plot_cold(out / "cold_start.png", rows)


def _step_deviations(out: Path, quick: bool, res: dict):
    d = out / "deviations"
    cmd = [sys.executable, "-m", "mixwet", "deviations", "--system", "methanol-water", "--out", str(d), "--quiet"]
    if quick:
        cmd.append("--no-figures")
    t = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    s = time.perf_counter() - t
    (out / "logs" / "deviations.log").write_text(p.stdout + p.stderr)
    r = {"rc": p.returncode, "seconds": s, "command": " ".join(["mixwet", *cmd[3:]])}
    if p.returncode in (0, 1) and (d / "deviations.csv").exists():
        r["points"] = len(_read_csv(d / "deviations.csv"))
        r["figures"] = len([f for f in d.iterdir() if f.suffix in (".png", ".svg")])
    res["deviations"] = r


def _step_stability(out: Path, quick: bool, res: dict):
    from mixwet.bench.stability import run_grid, summarize, summary_table

    t = time.perf_counter()
    cases = run_grid("small" if quick else "full")
    s = time.perf_counter() - t
    rows = [c.as_row() for c in cases]
    with open(out / "stability_grid.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    res["stability"] = {"seconds": s, "table": summary_table(cases), "summary": summarize(cases),
                        "failures": [r for r in rows if r["outcome"] in ("NaN", "exception")]}


def _plot_cold(path, rows):
    plt = _pyplot()
    if plt is None:
        return
    fig, ax = plt.subplots(figsize=(7, 3.2))
    ax.barh([r["command"] for r in rows], [r["median_s"] for r in rows], color="C0")
    for i, r in enumerate(rows):
        ax.text(r["median_s"], i, f" {r['median_s']:.2f} s", va="center", fontsize=8)
    ax.set_xlim(0, 1.25 * max(r["median_s"] for r in rows))
    ax.set_xlabel("wall time of a fresh process, median over runs [s]")
    ax.invert_yaxis()
    ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _plot_mesh_cost(path, runs):
    plt = _pyplot()
    if plt is None:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    for i, c in enumerate(sorted({r["c"] for r in runs})):
        for code, mk in (("mixwet", "o-"), ("evolver", "s--")):
            pts = [r for r in runs if r["c"] == c and r["code"] == code
                   and (code == "mixwet" or str(r["mode"]).startswith("quadratic"))]
            if pts:
                ax.loglog([r["vertices"] for r in pts], [r["seconds"] for r in pts], mk, color=f"C{i}",
                          label=f"{code}{' quadratic' if code == 'evolver' else ''}, rho g/gamma = {c:g}")
    ax.set_xlabel("vertices (all levels of a solve)")
    ax.set_ylabel("solve time [s]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _child(out: Path, quick: bool, only: tuple[str, ...] | None = None) -> int:
    from benchmarks.machine import machine_info, versions
    from benchmarks.reporting import write_report

    out.mkdir(parents=True, exist_ok=True)
    (out / "logs").mkdir(exist_ok=True)
    for stale in ("report.md", "headline.json"):
        (out / stale).unlink(missing_ok=True)
    t0 = time.perf_counter()
    res: dict = {"quick": quick, "machine": machine_info(), "versions": versions(),
                 "started_utc": time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime()), "errors": {}}
    steps = [("properties", _step_properties), ("wetting", _step_wetting), ("mesh", _step_mesh),
             ("tiers", _step_tiers), ("cold_start", _step_cold), ("deviations", _step_deviations), ("stability", _step_stability)]
    if only:
        res["only"] = list(only)
        steps = [s for s in steps if s[0] in only]
    for name, fn in steps:
        t = time.perf_counter()
        print(f"[{time.perf_counter() - t0:6.1f} s] {name} ...", flush=True)
        try:
            fn(out, quick, res)
        except Exception as e:  # noqa: BLE001 -- one failing benchmark must not lose the others
            res["errors"][name] = f"{type(e).__name__}: {e}"
        step = res.get(name, {})
        if isinstance(step, dict) and step.get("rc") not in (None, 0):
            res["errors"][name] = f"exit code {step['rc']} (log in logs/)"
        print(f"[{time.perf_counter() - t0:6.1f} s] {name} done in {time.perf_counter() - t:.1f} s"
              + (f": FAILED {res['errors'][name]}" if name in res["errors"] else ""), flush=True)
    res["total_seconds"] = time.perf_counter() - t0
    write_report(out, res)
    print(f"wrote {out / 'report.md'} ({res['total_seconds']:.0f} s)", flush=True)
    return 0


def _main(argv=None) -> int:
    import argparse

    ap = argparse.ArgumentParser(prog="python benchmarks/runner.py", description="run the benchmarks in this "
                                 "process (no process group of its own: use run_bench or `mixwet bench` for that)")
    ap.add_argument("out", help="report folder")
    ap.add_argument("--quick", action="store_true", help="small sizes: about a minute on 2 cores")
    ap.add_argument("--only", default=None, help=f"comma-separated steps out of {','.join(STEPS)}")
    a = ap.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        only = _check_only(a.only)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return _child(Path(a.out), a.quick, only)


if __name__ == "__main__":
    raise SystemExit(_main())

