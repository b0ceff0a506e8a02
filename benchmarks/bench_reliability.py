"""Reliability of long runs: kill-and-resume trials, Dask worker and scheduler loss, fuzzing of
the measured-data loader, and peak memory of large sweeps. Writes the report section.

    python benchmarks/bench_reliability.py --out benchmarks/report    # ~35 min on 2 shared cores
    python benchmarks/bench_reliability.py --quick --out /tmp/rel     # ~8 min
    python benchmarks/bench_reliability.py --keep-memory             # trials only (~23 min)

The memory figures take ~13 of the 35 minutes (a traced 10^4-point sweep runs ~7 min).

Writes ``<out>/reliability.md`` (the "Reliability" section of the benchmark report, to be
included as it is) and ``<out>/reliability.json`` (the same figures). The trial functions here
are the ones the tests in ``tests/reliability/`` call, so the report's figures come from
tested code.

Kill-and-resume trial: ``mixwet sweep`` runs in a fresh process, receives SIGINT, SIGTERM or
SIGKILL at a moment drawn uniformly over the length of an uninterrupted run, and is then run
again with the same arguments. The trial passes when the store passes SQLite's integrity
check, the output file is either absent or complete, and the resumed table equals the
uninterrupted one character for character (the ``solve_seconds`` timing column aside).
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import os
import random
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

# a cap sweep of 202 points: ~3-5 s in one process on the shared 2-core machine
SWEEP = ["--system", "methanol-water", "--x", "0:1:0.01", "--T", "293.15,298.15", "--volume", "1uL",
         "--method", "cap", "--tol", "0.05"]
SIGNALS = {"SIGINT": signal.SIGINT, "SIGTERM": signal.SIGTERM, "SIGKILL": signal.SIGKILL}


def _env():
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def cli(args, *, timeout=600, **kw) -> subprocess.CompletedProcess:
    """``python -m mixwet <args>`` in a fresh process of this checkout."""
    return subprocess.run([sys.executable, "-m", "mixwet", *args], capture_output=True, text=True,
                          env=_env(), timeout=timeout, **kw)


def table_text(path, drop=("solve_seconds",)) -> str:
    """The CSV file's text with the timing column removed (cells compared as written)."""
    rows = list(csv.reader(io.StringIO(Path(path).read_text(encoding="utf-8"), newline="")))
    keep = [j for j, h in enumerate(rows[0]) if h not in drop]
    return "\n".join(",".join(r[j] for j in keep) for r in rows)


def store_state(path, table: str = "points") -> tuple[str, int]:
    """(SQLite integrity check, number of rows in ``table``) of a checkpoint store ("absent", 0
    if none)."""
    if not Path(path).exists():
        return "absent", 0
    conn = sqlite3.connect(path, timeout=30)
    try:
        ok = conn.execute("PRAGMA integrity_check").fetchone()[0]
        try:
            n = conn.execute(f"SELECT COUNT(*) FROM {table}").fetchone()[0]
        except sqlite3.OperationalError:  # killed between creating the file and its tables
            n = 0
        return ok, n
    finally:
        conn.close()


def reference(workdir, sweep=SWEEP, scheduler="serial") -> tuple[str, float]:
    """Table text and wall time of an uninterrupted run."""
    out = Path(workdir) / "reference.csv"
    t0 = time.perf_counter()
    r = cli(["sweep", *sweep, "--scheduler", scheduler, "--out", str(out), "--quiet"])
    dt = time.perf_counter() - t0
    if r.returncode not in (0, 1):
        raise RuntimeError(f"reference run failed: {r.stderr}")
    return table_text(out), dt


def kill_resume_trial(signame: str, kill_at: float, workdir, ref_text: str, *, sweep=SWEEP,
                      scheduler="serial", after_points: int | None = None) -> dict:
    """One kill-and-resume trial (see the module docstring): the signal comes ``kill_at``
    seconds after the start, or, with ``after_points``, ``kill_at`` seconds after the store
    first holds that many points (a moment inside the solve). Returns what was seen."""
    d = Path(tempfile.mkdtemp(dir=workdir))
    out = d / "sweep.csv"
    store = d / "sweep.csv.checkpoint.sqlite"
    cmd = [sys.executable, "-m", "mixwet", "sweep", *sweep, "--scheduler", scheduler, "--out",
           str(out), "--quiet"]
    p = subprocess.Popen(cmd, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, start_new_session=True)
    if after_points is not None:
        while p.poll() is None and _count(store) < after_points:
            time.sleep(0.02)
    time.sleep(kill_at)
    finished_first = p.poll() is not None
    if not finished_first:
        if signame == "SIGINT":
            os.killpg(p.pid, signal.SIGINT)  # as Ctrl-C in a terminal: the whole process group
        else:
            os.kill(p.pid, SIGNALS[signame])  # only the main process (workers must notice)
    _, err = p.communicate(timeout=120)
    rc_kill = p.returncode
    orphans = _orphans(p.pid) if scheduler != "serial" else 0
    integrity, n_stored = store_state(store)
    out_state = "absent" if not out.exists() else (
        "complete" if table_text(out) == ref_text else "DIFFERENT")
    leftovers = sorted(f.name for f in d.iterdir() if f.name.endswith(".tmp"))
    r = cli(["sweep", *sweep, "--scheduler", scheduler, "--out", str(out), "--quiet"])
    resumed = r.stdout.split(" from the checkpoint")[0].rsplit("(", 1)[-1] if "from the checkpoint" in r.stdout else "0"
    identical = r.returncode in (0, 1) and out.exists() and table_text(out) == ref_text
    ok = (identical and integrity in ("ok", "absent") and out_state in ("absent", "complete")
          and orphans == 0 and (signame == "SIGKILL" or not leftovers))
    return dict(signal=signame, scheduler=scheduler, kill_at_s=round(kill_at, 3), after_points=after_points,
                finished_before_signal=finished_first, rc_killed=rc_kill,
                stderr_killed=err.strip().splitlines()[-1:] if err.strip() else [],
                store_integrity=integrity, points_stored=n_stored, output_after_kill=out_state,
                temp_files_left=leftovers, orphan_workers=orphans, points_resumed=int(resumed),
                rc_resumed=r.returncode, identical=identical, ok=ok)


def _orphans(session: int, wait: float = 3.0) -> int:
    """Live processes left in the session of a finished run (started with its own session, so
    its local pool workers carry its pid as session id even after being re-parented)."""
    t_end = time.time() + wait
    while True:
        alive = 0
        for st in Path("/proc").glob("[0-9]*/stat"):
            try:
                fields = st.read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[3]) == session and fields[0] != "Z":
                alive += 1
        if not alive or time.time() > t_end:
            return alive
        time.sleep(0.2)


# --- deviations -------------------------------------------------------------------------------

def deviations_cli(out, extra=()) -> list[str]:
    """``mixwet deviations`` over 26 compositions (52 axisymmetric drops, no measured data)."""
    return [sys.executable, "-m", "mixwet", "deviations", "--system", "methanol-water", "--measured",
            "none", "--concentrations", "0:100:4", "--no-figures", "--quiet", "--out", str(out), *extra]


def deviations_reference(workdir) -> str:
    ref = Path(tempfile.mkdtemp(dir=workdir))
    r = subprocess.run(deviations_cli(ref), capture_output=True, text=True, env=_env(), timeout=600)
    if r.returncode != 0:
        raise RuntimeError(r.stderr)
    return (ref / "deviations.csv").read_text()


def deviations_trial(signame: str, after: int, workdir, ref_text: str) -> dict:
    """``mixwet deviations`` killed once its store holds ``after`` solved drops, then rerun: the
    store must be whole, no table written by the killed run, and the resumed table identical."""
    out = Path(tempfile.mkdtemp(dir=workdir))
    store = out / "deviations.checkpoint.sqlite"
    p = subprocess.Popen(deviations_cli(out), env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, start_new_session=True)
    t_end = time.time() + 300
    while p.poll() is None and _count_objects(store) < after and time.time() < t_end:
        time.sleep(0.01)
    finished_first = p.poll() is not None
    if not finished_first:
        os.kill(p.pid, SIGNALS[signame])
    p.communicate(timeout=120)
    integrity, n = store_state(store, table="objects")
    written = (out / "deviations.csv").exists()
    r = subprocess.run(deviations_cli(out), capture_output=True, text=True, env=_env(), timeout=600)
    identical = r.returncode == 0 and (out / "deviations.csv").read_text() == ref_text
    return dict(signal=signame, after=after, finished_before_signal=finished_first,
                store_integrity=integrity, stored=n, table_after_kill=written, identical=identical,
                ok=not finished_first and integrity == "ok" and n >= after and not written and identical)


# --- Dask ------------------------------------------------------------------------------------

DASK_ARGS = dict(system="methanol-water", x=[i / 59 for i in range(60)], T=[293.15, 298.15],
                 volume=1e-9, substrate="polycarbonate", method="cap", tol=0.05)  # 120 points


def _count_objects(store) -> int:
    return _count(store, "objects")


def _count(store, table: str = "points") -> int:
    try:
        conn = sqlite3.connect(f"file:{store}?mode=ro", uri=True, timeout=5)
        try:
            return conn.execute(f"SELECT COUNT(*) FROM {table}").fetchone()[0]
        finally:
            conn.close()
    except sqlite3.Error:
        return 0


def _kill_when_stored(store, at_least: int, kill, timeout=120.0) -> threading.Thread:
    """A thread that calls ``kill()`` once the store holds ``at_least`` points."""
    state = {"points_when_killed": None}

    def run():
        t_end = time.time() + timeout
        while time.time() < t_end:
            n = _count(store)
            if n >= at_least:
                state["points_when_killed"] = n
                kill()
                return
            time.sleep(0.05)

    t = threading.Thread(target=run, daemon=True)
    t.state = state
    t.start()
    return t


def same_table(a, b) -> bool:
    import pandas as pd

    cols = [c for c in a.columns if c != "solve_seconds"]
    try:
        pd.testing.assert_frame_equal(a[cols], b[cols], check_exact=True)
        return True
    except AssertionError:
        return False


def worker_loss_trial(workdir, serial_table, *, kill_after: int = 10, args=DASK_ARGS,
                      allowed_failures: int | None = None) -> dict:
    """A sweep on a LocalCluster (2 worker processes, 1 thread each) during which one worker is
    killed (SIGKILL) once ``kill_after`` points are stored; the sweep must complete with the
    serial run's table. ``allowed_failures=0`` makes Dask give up on the killed worker's tasks
    at once (KilledWorker), so that mixwet's own resubmission is what completes the sweep."""
    import dask
    from distributed import Client, LocalCluster

    from mixwet.analysis.sweep import sweep

    store = Path(tempfile.mkdtemp(dir=workdir)) / "dask.sqlite"
    cfg = {} if allowed_failures is None else {"distributed.scheduler.allowed-failures": allowed_failures}
    with dask.config.set(cfg), LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        pid = next(iter(client.run(os.getpid).values()))
        t = _kill_when_stored(store, kill_after, lambda: os.kill(pid, signal.SIGKILL))
        a = dict(args)
        df = sweep(a.pop("system"), a.pop("x"), a.pop("T"), a.pop("volume"), a.pop("substrate"),
                   scheduler=client, checkpoint=store, **a)
        t.join(1)
    killed = t.state["points_when_killed"]
    return dict(points=len(df), killed_after_points=killed, worker_killed=killed is not None
                and killed < len(df), identical=same_table(df, serial_table),
                ok=killed is not None and killed < len(df) and same_table(df, serial_table))


def _free_port() -> int:
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def scheduler_loss_trial(workdir, ref_text: str, *, kill_after: int = 5, sweep=SWEEP) -> dict:
    """``mixwet sweep`` against a Dask scheduler (own process, one worker process) that is
    killed once ``kill_after`` points are stored: the run must stop with one line on stderr and
    exit 2, the store keep the points, and a rerun (serial) complete the identical table."""
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    quiet = dict(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=_env())
    sch = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host",
                            "127.0.0.1", "--port", str(port), "--no-dashboard"], **quiet)
    wk = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", addr, "--nthreads",
                           "1", "--no-dashboard", "--no-nanny"], **quiet)
    d = Path(tempfile.mkdtemp(dir=workdir))
    out = d / "sweep.csv"
    store = d / "sweep.csv.checkpoint.sqlite"
    try:
        _wait_port(port)
        t = _kill_when_stored(store, kill_after, sch.kill)
        r = cli(["sweep", *sweep, "--scheduler", addr, "--out", str(out), "--quiet"], timeout=180)
        t.join(1)
    finally:
        for proc in (wk, sch):
            proc.kill()
            proc.wait()
    lines = r.stderr.strip().splitlines()
    integrity, n = store_state(store)
    r2 = cli(["sweep", *sweep, "--scheduler", "serial", "--out", str(out), "--quiet"])
    identical = r2.returncode in (0, 1) and table_text(out) == ref_text
    one_line = len(lines) == 1 and lines[0].startswith("error: lost the Dask scheduler")
    return dict(rc=r.returncode, stderr=lines, killed_after_points=t.state["points_when_killed"],
                store_integrity=integrity, points_kept=n, identical_after_resume=identical,
                ok=r.returncode == 2 and one_line and integrity == "ok" and n >= kill_after
                and identical)


def _wait_port(port, timeout=60.0):
    t_end = time.time() + timeout
    while time.time() < t_end:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.2)
    raise RuntimeError(f"no Dask scheduler on port {port}")


# --- fuzzing and memory ----------------------------------------------------------------------

def fuzz_loader(n: int) -> dict:
    """Run the loader fuzz test's property ``n`` times; returns the counts by outcome."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "fuzz", ROOT / "tests" / "reliability" / "test_measured_fuzz.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.run_fuzz(n)


MEMORY_CASES = {
    # name: (CLI sweep arguments, points)
    "cap_1e3": (["--x", "0:1:0.001", "--T", "298.15", "--method", "cap", "--tol", "0.05",
                 "--volume", "1uL"], 1001),
    "cap_1e4": (["--x", "0:1:0.0001", "--T", "298.15", "--method", "cap", "--tol", "0.05",
                 "--volume", "1uL"], 10001),
    "axisym_1e3": (["--x", "0:1:0.001", "--T", "298.15", "--method", "axisym", "--volume", "9uL"], 1001),
}


def memory_child(case: str, traced: bool) -> dict:
    """In this process: the CLI sweep ``case`` (serial), with tracemalloc if ``traced``.
    Returns peak traced memory [MiB] (Python allocations after the imports) and maxrss [MiB]."""
    import tracemalloc

    from mixwet.cli import main

    args, n = MEMORY_CASES[case]
    d = tempfile.mkdtemp()
    # a 2-point run first: imports and the property data tables loaded on first use are the
    # same for any sweep and are not what is measured
    main(["sweep", "--system", "methanol-water", *args[:1], "0,1", *args[2:], "--scheduler", "serial",
          "--out", str(Path(d) / "warm.csv"), "--quiet"])
    rss0 = _hwm()
    if traced:
        tracemalloc.start()
    t0 = time.perf_counter()
    rc = main(["sweep", "--system", "methanol-water", *args, "--scheduler", "serial", "--out",
               str(Path(d) / "t.csv"), "--quiet"])
    dt = time.perf_counter() - t0
    peak = tracemalloc.get_traced_memory()[1] / 2**20 if traced else None
    return dict(case=case, points=n, rc=rc, seconds=round(dt, 1), traced=traced,
                tracemalloc_peak_MiB=None if peak is None else round(peak, 2),
                maxrss_before_MiB=round(rss0, 1), maxrss_MiB=round(_hwm(), 1))


def _hwm() -> float:
    """Peak resident memory of this process [MiB] (VmHWM: reset by exec, unlike ru_maxrss, which
    a child started by fork + exec inherits from its parent)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def ode_retained(n: int = 2000) -> float:
    """Memory [KiB] that each ``scipy.integrate.ode`` dop853 integration leaves allocated after
    it is dropped and garbage-collected (the axisym tier's shooting uses one per shot)."""
    import gc
    import tracemalloc

    import numpy as np
    from scipy.integrate import ode

    def f(t, y):
        return -y

    def run(k):
        for _ in range(k):
            r = ode(f).set_integrator("dop853", rtol=1e-10, atol=1e-8)
            r.set_initial_value(np.array([1.0, 2.0]), 0.0)
            r.integrate(1.0)
        gc.collect()

    run(5)
    tracemalloc.start()
    run(n)
    kept = tracemalloc.get_traced_memory()[0]
    tracemalloc.stop()
    return round(kept / n / 1024, 3)


def memory(case: str, traced: bool) -> dict:
    r = subprocess.run([sys.executable, __file__, "--memory-child", case] + (["--traced"] if traced else []),
                       capture_output=True, text=True, env=_env(), timeout=3600)
    if r.returncode != 0:
        raise RuntimeError(r.stderr)
    return json.loads(r.stdout.strip().splitlines()[-1])


def overhead(n: int = 2000) -> dict:
    """Cost of the checkpoint per point: point key + one committed transaction, and reading the
    table back (both per point, [ms]), next to the solve of one cap sweep point."""
    from mixwet.analysis.checkpoint import Checkpoint
    from mixwet.analysis.sweep import _point_key, _solve_point, sweep_points

    opts = dict(basis="mole", model="ideal", eos="neumann", method="cap", tol=0.05)
    p = sweep_points("methanol-water", [0.3], 298.15, 1e-9)[0]
    row = _solve_point((p, opts))
    t0 = time.perf_counter()
    for _ in range(50):
        _solve_point((p, opts))
    solve = (time.perf_counter() - t0) / 50
    with Checkpoint.open(Path(tempfile.mkdtemp()) / "o.sqlite", "overhead", {}) as ck:
        t0 = time.perf_counter()
        for i in range(n):
            ck.put(i, _point_key(dict(p, x=i / n), opts), row)
        put = (time.perf_counter() - t0) / n
        t0 = time.perf_counter()
        ck.table()
        read = (time.perf_counter() - t0) / n
    return dict(points=n, solve_cap_point_ms=round(solve * 1e3, 2), store_point_ms=round(put * 1e3, 3),
                read_back_point_ms=round(read * 1e3, 3))


# --- the report ---------------------------------------------------------------------------------

def run(out: Path, quick: bool, seed: int, keep_memory: bool = False) -> dict:
    rng = random.Random(seed)
    work = Path(tempfile.mkdtemp(prefix="mixwet-reliability-"))
    res: dict = {"seed": seed, "quick": quick}
    ref_text, t_ref = reference(work)
    res["reference_seconds"] = round(t_ref, 2)
    trials = []
    per = 2 if quick else 8
    for scheduler in ("serial", "local"):
        for signame in SIGNALS:
            for j in range(per if scheduler == "serial" else max(2, per // 2)):
                if j % 2 == 0:  # any moment of the run: start-up, solve or writing
                    at, k = rng.uniform(0.2, t_ref * (1.3 if scheduler == "local" else 1.0)), None
                else:  # a moment inside the solve: once k points are stored
                    at, k = rng.uniform(0.0, 0.1), rng.randint(1, 180)
                trials.append(kill_resume_trial(signame, at, work, ref_text, scheduler=scheduler,
                                                after_points=k))
                print(json.dumps(trials[-1]), flush=True)
    res["kill_resume"] = trials
    dref = deviations_reference(work)
    res["deviations_kill_resume"] = [deviations_trial(sig, rng.randint(1, 40), work, dref)
                                     for sig in SIGNALS for _ in range(1 if quick else 3)]
    print(json.dumps(res["deviations_kill_resume"]), flush=True)
    import numpy as np

    from mixwet.analysis.sweep import sweep

    a = dict(DASK_ARGS)
    serial = sweep(a.pop("system"), np.array(a.pop("x")), a.pop("T"), a.pop("volume"),
                   a.pop("substrate"), scheduler="serial", **a)
    plan = [(10, None), (10, 0)] if quick else [(5, None), (30, None), (60, None), (10, 0), (40, 0)]
    res["worker_loss"] = [dict(worker_loss_trial(work, serial, kill_after=k, allowed_failures=af),
                               allowed_failures=af) for k, af in plan]
    print(json.dumps(res["worker_loss"]), flush=True)
    res["scheduler_loss"] = [scheduler_loss_trial(work, ref_text)]
    print(json.dumps(res["scheduler_loss"]), flush=True)
    res["overhead"] = overhead()
    print(json.dumps(res["overhead"]), flush=True)
    res["fuzz"] = fuzz_loader(300 if quick else 3000)
    print(json.dumps(res["fuzz"]), flush=True)
    cases = ["cap_1e3", "axisym_1e3"] if quick else ["cap_1e3", "cap_1e4", "axisym_1e3"]
    old = out / "reliability.json"
    if keep_memory and old.exists():  # the slow part (~15 min), measured before on this code
        prev = json.loads(old.read_text())
        res["memory"], res["ode_retained_KiB"] = prev["memory"], prev["ode_retained_KiB"]
    else:
        res["memory"] = [memory(c, traced) for c in cases for traced in (False, True)]
        res["ode_retained_KiB"] = ode_retained()
    print(json.dumps(res["memory"]), flush=True)
    out.mkdir(parents=True, exist_ok=True)
    (out / "reliability.json").write_text(json.dumps(res, indent=1) + "\n")
    (out / "reliability.md").write_text(render(res))
    return res


def render(res: dict) -> str:
    kr = res["kill_resume"]
    L = ["## Reliability", "",
         f"Generated by `python benchmarks/bench_reliability.py{' --quick' if res['quick'] else ''}` "
         f"(seed {res['seed']}); figures in `reliability.json`.", "",
         "**Kill and resume.** `mixwet sweep` (a 202-point cap sweep, "
         f"{res['reference_seconds']} s uninterrupted) killed at a random moment, then rerun with "
         "the same arguments; a trial passes when the checkpoint store passes SQLite's integrity "
         "check, the output is absent or complete (never partial), no worker process outlives its "
         "run, and the resumed table equals the uninterrupted one character for character (the "
         "`solve_seconds` timing column aside).", "",
         "| signal | scheduler | trials | passed | killed before the end | inside the solve | points resumed (median) |",
         "|---|---|---|---|---|---|---|"]
    for sched in ("serial", "local"):
        for sig in SIGNALS:
            t = [x for x in kr if x["signal"] == sig and x["scheduler"] == sched]
            if not t:
                continue
            early = [x for x in t if not x["finished_before_signal"]]
            inside = [x for x in early if 0 < x["points_stored"] < 202]
            med = sorted(x["points_resumed"] for x in t)[len(t) // 2]
            L.append(f"| {sig} | {sched} | {len(t)} | {sum(x['ok'] for x in t)} | {len(early)} | "
                     f"{len(inside)} | {med} |")
    L += ["", f"All {len(kr)} trials: {sum(x['ok'] for x in kr)} passed."]
    dk = res.get("deviations_kill_resume", [])
    if dk:
        L += ["", "**Deviation runs.** `mixwet deviations` (26 compositions, 52 drops, no measured data) "
              "killed once its store held a random 1-40 solved drops ("
              + ", ".join(f"{sig} {sum(1 for d in dk if d['signal'] == sig)}" for sig in SIGNALS)
              + f" trials), then rerun: {sum(d['ok'] for d in dk)} of {len(dk)} with a whole store, "
              "no table from the killed run and the resumed `deviations.csv` identical to an "
              "uninterrupted run's."]
    wl = res["worker_loss"]
    sl = res["scheduler_loss"]
    given_up = [w for w in wl if w.get("allowed_failures") == 0]
    L += ["", f"**Dask worker loss.** {len(wl)} sweeps of {wl[0]['points']} points on a LocalCluster "
          "(2 worker processes, 1 thread each), one worker killed with SIGKILL after "
          + ", ".join(str(w["killed_after_points"]) for w in wl)
          + f" stored points ({len(given_up)} of them with Dask allowed no task failure, so that its "
          "KilledWorker tasks are resubmitted by mixwet): "
          f"{sum(w['ok'] for w in wl)} of {len(wl)} completed with the serial run's table (bit for bit).", "",
          f"**Dask scheduler loss.** {len(sl)} run(s) whose scheduler process was killed: exit code "
          + ", ".join(str(s["rc"]) for s in sl) + ", stderr `" + (sl[0]["stderr"][0] if sl[0]["stderr"] else "")
          + f"`; points kept in the store: {', '.join(str(s['points_kept']) for s in sl)}; "
          f"{sum(s['identical_after_resume'] for s in sl)} resumed to the identical table.", ""]
    fz = res["fuzz"]
    L += [f"**Loader fuzzing.** {fz['cases']} random CSV files (random headers, cells, delimiters, "
          "decimal commas, quotes and encodings) given to `load_measured`: "
          f"{fz['tables']} tables, {fz['data_errors']} DataErrors, {fz['other']} other exceptions.", ""]
    if "overhead" in res:
        o = res["overhead"]
        L += [f"Checkpoint cost per point: {o['store_point_ms']} ms to key and commit, "
              f"{o['read_back_point_ms']} ms to read back into the table, against "
              f"{o['solve_cap_point_ms']} ms to solve one cap sweep point ({o['points']} points timed).", ""]
    L += ["**Peak memory** of `mixwet sweep` (serial, streamed to the store and from it to CSV), "
          "measured after a 2-point warm-up run in the same process (imports and the property data "
          "loaded on first use are not the sweep's): tracemalloc's peak of Python allocations during "
          "the sweep, and the process's peak resident memory (VmHWM) before and after it:", "",
          "| sweep | points | seconds (untraced) | tracemalloc peak [MiB] | peak RSS before / after [MiB] |",
          "|---|---|---|---|---|"]
    by = {}
    for m in res["memory"]:
        by.setdefault(m["case"], {})["traced" if m["traced"] else "plain"] = m
    for case, m in by.items():
        p, t = m.get("plain", {}), m.get("traced", {})
        L.append(f"| {case} | {p.get('points')} | {p.get('seconds')} | {t.get('tracemalloc_peak_MiB')} "
                 f"| {p.get('maxrss_before_MiB')} / {p.get('maxrss_MiB')} |")
    peaks = {m["case"]: m["tracemalloc_peak_MiB"] for m in res["memory"] if m["traced"]}
    if "cap_1e3" in peaks and "cap_1e4" in peaks:
        per = (peaks["cap_1e4"] - peaks["cap_1e3"]) * 1024 / 9000
        L += ["", f"The store-and-stream path itself is flat in the number of points (the stress test "
              "measures it with solver-free rows: 1000 and 10000 points within 1.5x + 1 MiB; the same "
              "rows held in a list take about 23 MiB at 10000). What grows, "
              f"{per:.2f} KiB per point from 10^3 to 10^4 cap points, is the solver's: each "
              f"`scipy.integrate.ode` dop853 integration leaves {res.get('ode_retained_KiB')} KiB "
              "allocated after it is dropped and collected (scipy 1.17; measured here); the cap tier "
              "runs one shooting integration per point for its gravity-error estimate, the axisym tier "
              "several per point (its Newton iterations)."]
    L += ["", "Tests that fail if any of this breaks (part of `python -m pytest`): "
          "`tests/reliability/` (kill-and-resume of real processes with each signal, Dask worker and "
          "scheduler loss, the loader fuzz and CSV dialects, this report against its json), "
          "`tests/analysis/test_sweep_checkpoint.py` (resume, changed arguments, `--fresh`, atomic "
          "output, fail-fast output check) and `tests/stress/test_runs_stress.py` (solve_many, "
          "sweeps interrupted anywhere, every scheduler and Dask, bounded memory of the "
          "store-and-stream path)."]
    return "\n".join(L) + "\n"


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "report"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--memory-child", default=None)
    ap.add_argument("--traced", action="store_true")
    ap.add_argument("--render", action="store_true", help="only rewrite reliability.md from the json")
    ap.add_argument("--only-memory", action="store_true", help="redo the memory figures in the json")
    ap.add_argument("--add-deviations", action="store_true", help="run the deviation trials and "
                    "add them to the json")
    ap.add_argument("--keep-memory", action="store_true", help="everything but the memory figures, "
                    "which are kept from the json")
    a = ap.parse_args()
    if a.only_memory:
        res = json.loads((Path(a.out) / "reliability.json").read_text())
        res["memory"] = [memory(c, t) for c in MEMORY_CASES for t in (False, True)]
        res["ode_retained_KiB"] = ode_retained()
        (Path(a.out) / "reliability.json").write_text(json.dumps(res, indent=1) + "\n")
        (Path(a.out) / "reliability.md").write_text(render(res))
    elif a.add_deviations:
        res = json.loads((Path(a.out) / "reliability.json").read_text())
        rng = random.Random(a.seed)
        work = Path(tempfile.mkdtemp(prefix="mixwet-reliability-"))
        dref = deviations_reference(work)
        res["deviations_kill_resume"] = [deviations_trial(sig, rng.randint(1, 40), work, dref)
                                         for sig in SIGNALS for _ in range(3)]
        (Path(a.out) / "reliability.json").write_text(json.dumps(res, indent=1) + "\n")
        (Path(a.out) / "reliability.md").write_text(render(res))
    elif a.render:
        res = json.loads((Path(a.out) / "reliability.json").read_text())
        (Path(a.out) / "reliability.md").write_text(render(res))
    elif a.memory_child:
        print(json.dumps(memory_child(a.memory_child, a.traced)))
    else:
        seed = a.seed if a.seed is not None else random.SystemRandom().randrange(2**31)
        run(Path(a.out), a.quick, seed, keep_memory=a.keep_memory)
