"""Tiny checks of the benchmark tooling: the process group dies on timeout, the report and the
README section render from collected results, --check catches drift, --only picks steps, and
the mesh benchmark's user's-path table reaches the headline with its columns."""

import importlib.util
import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from mixwet.errors import InputError, MixwetError

# the benchmark runner and report live in the repository's benchmarks/ folder, not the package
REPO = Path(__file__).resolve().parents[2]
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))

from benchmarks.reporting import write_report  # noqa: E402
from benchmarks.runner import _read_csv, run_bench, scripts_dir  # noqa: E402


def _readme_section():
    spec = importlib.util.spec_from_file_location("readme_section", scripts_dir() / "readme_section.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _fake_results():
    # a run in which every step failed: the report must still say so (no numbers invented)
    return {"quick": True, "machine": {"cpu": "test cpu", "cores": 2, "ram_GiB": 1.0, "os": "test",
                                       "load_average": None},
            "versions": {"python": "3", "numpy": "2", "scipy": "1", "thermo": "0", "chemicals": "1",
                         "CoolProp": "8", "evolver": None},
            "started_utc": "2026-01-01 00:00:00", "errors": {"mesh": "exit code 1"}, "total_seconds": 1.0}


def test_unreadable_results_are_named_not_fatal(tmp_path):
    # a benchmark script that changed its JSON: that section is left out and named, the rest stays
    res = _fake_results()
    res["errors"] = {}
    res["properties"] = {"rc": 0, "seconds": 1.0, "args": "", "data": {"shared": [{"model": "ideal"}]}}
    write_report(tmp_path, res)
    h = json.loads((tmp_path / "headline.json").read_text())
    assert h["failed_steps"] == ["properties"] and "properties" not in h
    assert "properties: results could not be read" in (tmp_path / "report.md").read_text()


def test_timeout_kills_the_whole_group(tmp_path):
    pids = []
    t = time.monotonic()
    with pytest.raises(MixwetError, match="timeout"):
        run_bench(tmp_path / "r", quick=True, timeout=1.5, echo=pids.append)
    assert time.monotonic() - t < 20
    assert not (tmp_path / "r" / "report.md").exists()   # no report from a killed run
    # nothing of the group is left: every process whose command line names the report folder
    # (the runner child and the benchmark script it started) is gone
    time.sleep(0.2)
    left = []
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                cmd = (p / "cmdline").read_bytes().decode(errors="replace")
            except OSError:
                continue
            if str(tmp_path / "r") in cmd:
                left.append(cmd.replace("\0", " "))
    assert not left, left


def test_report_and_readme_section_from_results(tmp_path):
    write_report(tmp_path, _fake_results())
    text = (tmp_path / "report.md").read_text()
    assert "mesh: exit code 1" in text and "test cpu" in text
    h = json.loads((tmp_path / "headline.json").read_text())
    assert h["failed_steps"] == ["mesh"]
    rs = _readme_section()
    section = rs.render(h)
    assert section.startswith(rs.START) and section.endswith(rs.END)
    readme = tmp_path / "README.md"
    readme.write_text(f"intro\n{rs.START}\nstale\n{rs.END}\nrest\n")
    assert rs.main([str(tmp_path), "--readme", str(readme), "--check"]) == 1
    assert rs.main([str(tmp_path), "--readme", str(readme), "--write"]) == 0
    assert rs.main([str(tmp_path), "--readme", str(readme), "--check"]) == 0
    assert readme.read_text().startswith("intro\n") and readme.read_text().endswith("\nrest\n")


def test_readme_section_matches_the_committed_report():
    # README.md's performance/reliability section is rendered from the committed report
    # benchmarks/report/headline.json (written by `mixwet bench --out benchmarks/report`);
    # this fails when the two drift apart.
    rs = _readme_section()
    root = scripts_dir().parent
    readme, report = root / "README.md", root / "benchmarks" / "report"
    assert rs.START in readme.read_text()
    assert (report / "headline.json").exists()
    assert rs.main([str(report), "--readme", str(readme), "--check"]) == 0


def test_striped_ratios_reach_the_headline_and_the_readme(tmp_path):
    # the mesh step's striped results (as benchmarks/runner.py's _step_mesh reads them from
    # bench_mesh.py's striped_ratios.csv / striped_reference.json) reach headline.json, a level
    # one code did not reach becomes null (JSON has no NaN), and the README line names who
    # did not reach it; the numbers here are placeholders of the right shape, not measurements
    res = _fake_results()
    res["errors"] = {}
    nan = float("nan")
    res["mesh"] = {"rc": 0, "seconds": 1.0, "args": "--repeat 1", "exponents": {"mixwet rho g/gamma=0": 1.0},
                   "ratios": [{"c": 0.0, "level": 1e-3, "mixwet_mode": "extrapolated n=4",
                               "evolver_mode": "quadratic r1", "ratio": 0.5}],
                   "striped_ratios": [{"level": 1e-3, "mixwet_mode": "extrapolated n=8", "mixwet_s": 2.0,
                                       "evolver_mode": "quadratic r1 (from 2 rings)", "evolver_s": 1.0, "ratio": 2.0},
                                      {"level": 1e-5, "mixwet_mode": "not reached", "mixwet_s": nan,
                                       "evolver_mode": "quadratic r3 (from 2 rings)", "evolver_s": 1.0,
                                       "ratio": nan}],
                   "striped_reference": {"scene": "test stripes", "source": "evolver",
                                         "d_parallel_codes_apart": 1e-8, "d_perpendicular_codes_apart": 3e-8,
                                         "best": {"mixwet": {"mode": "extrapolated n=64", "error": 2e-5,
                                                             "seconds": 3.0}}}}
    write_report(tmp_path, res)
    text = (tmp_path / "headline.json").read_text()
    assert "NaN" not in text
    st = json.loads(text)["mesh_vs_evolver_striped"]
    assert [r["ratio_mixwet_over_evolver"] for r in st["ratios"]] == [2.0, None]
    assert st["codes_apart"] == 3e-8 and st["reference"] == "evolver"
    line = next(ln for ln in _readme_section().render(json.loads(text)).splitlines() if "Striped" in ln)
    assert "test stripes" in line and "1e-03 2.00" in line and "1e-05 not reached by mixwet" in line
    assert "mixwet's best run, extrapolated n=64: 2.0e-05 in 3 s" in line
    # a headline from before the striped scene (the committed report) renders without it
    old = json.loads(text)
    del old["mesh_vs_evolver_striped"]
    assert "Striped" not in _readme_section().render(old)


def test_installed_bench_says_it_needs_a_checkout(tmp_path):
    # a copy of the package with no benchmarks/ beside it stands for a wheel install
    import shutil

    import mixwet

    shutil.copytree(Path(mixwet.__file__).parent, tmp_path / "mixwet",
                    ignore=shutil.ignore_patterns("__pycache__"))
    r = subprocess.run([sys.executable, "-m", "mixwet", "bench", "--quick", "--out", str(tmp_path / "r")],
                       cwd=tmp_path, capture_output=True, text=True,
                       env={"PATH": "/usr/bin:/bin", "PYTHONPATH": str(tmp_path)})
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and "needs a source checkout" in r.stderr, r.stderr
    assert not (tmp_path / "r").exists()


def test_estimate_checks_reach_the_headline_and_the_readme(tmp_path):
    # the stability grid's finer-solve checks (striped/grooved) are counted into headline.json
    # and named in the README line; the counts here are placeholders of the right shape
    res = _fake_results()
    res["errors"] = {}
    row = {"tier": "mesh (grooved)", "cases": 12, "ConvergenceError": 0, "flagged": 6, "over_tol": 0,
           "rejected": 0, "finer_checked": 9, "estimate_held": 8}
    res["stability"] = {"seconds": 1.0, "table": "| table |", "summary": [row], "failures": []}
    write_report(tmp_path, res)
    s = json.loads((tmp_path / "headline.json").read_text())["stability"]
    assert (s["finer_checked"], s["estimate_held"]) == (9, 8)
    h = json.loads((tmp_path / "headline.json").read_text())
    line = next(ln for ln in _readme_section().render(h).splitlines() if "stability grid" in ln)
    assert "held against a finer solve in 8 of 9 checked cases" in line


def _bench_mesh():
    spec = importlib.util.spec_from_file_location("bench_mesh", scripts_dir() / "bench_mesh.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_only_names_known_steps(tmp_path):
    with pytest.raises(InputError, match="--only"):
        run_bench(tmp_path / "r", quick=True, only=("mesh", "nosuchstep"))
    assert not (tmp_path / "r").exists()
    r = subprocess.run([sys.executable, str(scripts_dir() / "runner.py"), str(tmp_path / "r"), "--only", "x"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "--only" in r.stderr


# the user's-path columns the report reads (benchmarks/reporting.py, _h_user_path)
USER_PATH_COLUMNS = {"scene", "tol", "mixwet_s", "repeats", "error", "base_error", "height_error",
                     "reference_uncertainty", "estimate", "error_over_estimate", "converged", "within_tol",
                     "vertices", "evolver_mode", "evolver_s", "evolver_error", "ratio"}


def test_user_path_table_reaches_headline_and_readme(tmp_path):
    # the mesh benchmark's user's path as --quick runs it (tol 1e-3, best of 1, flat Bo 0):
    # one real solve(scene, method="mesh", tol) through bench_mesh.py's own functions, then
    # user_path.csv -> runner's CSV reader -> headline.json -> README section
    bm = _bench_mesh()
    flat_user = {(0.0, 1e-3): bm._user_solve(bm.flat_scene(0.0), 1e-3)}
    # placeholders of the shape of bench_flat's Evolver rows (not measurements): the cheaper
    # run misses the tol, so the peer must be the dearer one
    se = [{"c": 0.0, "code": "evolver", "mode": "coarse", "error": 2e-3, "height_error": 1e-4, "seconds": 0.5},
          {"c": 0.0, "code": "evolver", "mode": "fine", "error": 1e-4, "height_error": 2e-4, "seconds": 2.0}]
    rows = bm.user_path_rows(flat_user, se, {}, [], {}, repeat=1)
    assert len(rows) == 1 and set(rows[0]) == USER_PATH_COLUMNS
    r, res = rows[0], flat_user[(0.0, 1e-3)][1]
    # base radius of the exact spherical cap, V = 1, theta = 60 deg (surface-evolver.md)
    assert r["base_error"] == pytest.approx(abs(res.base_radius / 0.9974575453 - 1), rel=1e-12)
    assert r["error"] == max(r["base_error"], r["height_error"]) and r["within_tol"] == (r["error"] <= 1e-3)
    assert r["evolver_mode"] == "fine" and r["evolver_error"] == 2e-4 and r["ratio"] == r["mixwet_s"] / 2.0
    assert r["estimate"] == res.error_estimate and r["converged"] == res.converged
    assert any("| within tol |" in ln for ln in bm.user_path_summary(rows, True))
    bm._csv(tmp_path / "user_path.csv", rows)
    res_all = _fake_results()
    res_all["errors"] = {}
    res_all["mesh"] = {"rc": 0, "seconds": 1.0, "args": "--repeat 1", "exponents": {},
                       "ratios": [{"c": 0.0, "level": 1e-3, "mixwet_mode": "extrapolated n=4",
                                   "evolver_mode": "quadratic r1", "ratio": 0.5}],
                       "user_path": _read_csv(tmp_path / "user_path.csv")}
    write_report(tmp_path, res_all)
    h = json.loads((tmp_path / "headline.json").read_text())
    up = h["mesh_user_path"]
    assert up["rows"][0]["converged"] is bool(res.converged) and up["rows"][0]["evolver"] == "fine"
    assert up["all_within_tol"] is r["within_tol"] and up["max_ratio"] == pytest.approx(r["ratio"])
    section = _readme_section().render(h)
    # the user's path heads the section, the oracle ratios come after it as the second view
    assert section.index("as users call it") < section.index("Second view")
    assert "| flat, rho g/gamma = 0 | 1e-03 |" in section



@pytest.mark.bench
def test_quick_mesh_run_writes_the_users_path(tmp_path):
    # the real quick mesh step (about a minute on 2 cores; `-m bench` runs it): user_path.csv
    # has every column the report reads, one row per scene and quick tol, and the README
    # section leads with it
    report = run_bench(tmp_path / "r", quick=True, only=("mesh",), echo=lambda line: None)
    rows = _read_csv(tmp_path / "r" / "mesh" / "user_path.csv")
    assert set(rows[0]) == USER_PATH_COLUMNS
    scenes = {r["scene"] for r in rows}
    assert {(s, t) for s in scenes for t in (1e-3, 1e-4)} == {(r["scene"], r["tol"]) for r in rows}
    assert scenes == {"flat, rho g/gamma = 0", "flat, rho g/gamma = 1", "striped"}
    h = json.loads((tmp_path / "r" / "headline.json").read_text())
    assert len(h["mesh_user_path"]["rows"]) == len(rows)
    assert "as users call it" in _readme_section().render(h) and report.exists()


def test_calibration_counts_only_errors_the_reference_can_measure(capsys):
    # a true error below MEASURABLE (3) times the reference's own estimate is not a measurement:
    # the reference's error may be all that is compared
    from types import SimpleNamespace

    from benchmarks.calibrate_mesh_estimate import KEYS, MEASURABLE, _compare, _summary

    ref = dict.fromkeys(KEYS, 1.0)

    def answer(err):
        return SimpleNamespace(error_estimate=1e-4, converged=True,
                               extra={"levels": [10, 20, 40]},
                               **{k: 1.0 + (err if k == "height" else 0.0) for k in KEYS})

    rows = [_compare(dict(mode="tol"), answer(e), ref, 1e-5, 0.1) for e in (2e-5, 5e-5)]
    assert MEASURABLE == 3.0
    assert [r["measurable"] for r in rows] == [False, True]
    assert rows[1]["worst"] == "height" and rows[1]["ratio"] == pytest.approx(0.5)
    _summary(rows + [dict(mode="tol", note="ConvergenceError", wall=1.0)], ("tol",))
    out = capsys.readouterr().out
    assert "2 answers, 1 measured, true/estimate median 0.500, max 0.500" in out
    assert "refused: 1" in out


def test_a_scene_without_a_reachable_reference_gets_none():
    # the grooved grid once compared a scene whose references all failed with the previous
    # scene's reference (true/estimate 71-756 on a held-out rectangular groove)
    from benchmarks.calibrate_mesh_estimate import _first_reachable
    from mixwet.errors import ConvergenceError

    def solve(tol):
        if tol < 1e-3:
            raise ConvergenceError("at the ring cap", 3, tol)
        return tol

    assert _first_reachable(solve, (1e-5, 1e-4)) is None
    assert _first_reachable(solve, (1e-5, 3e-3, 1e-2)) == 3e-3


def test_calibration_script_parses_its_modes_and_refuses_unknown_flags():
    # a hand-parsed argv once ran the 5-minute default grid on `--help` and wrote its CSV
    from benchmarks.calibrate_mesh_estimate import _parse

    a = _parse(["--striped-high", "--ref-rings", "128", "high.csv"])
    assert (a.mode, a.ref_rings, a.out, a.delta_factor) == ("striped-high", 128, "high.csv", 0.1)
    assert _parse(["t.csv", "--fit"]).mode == "fit"
    assert _parse([]).mode is None and _parse([]).out == "speed_grid.csv"
    for bad in (["--bogus"], ["--striped-grid", "--grooved-grid"], ["--help"]):
        with pytest.raises(SystemExit) as e:
            _parse(bad)
        assert e.value.code == (0 if bad == ["--help"] else 2)
