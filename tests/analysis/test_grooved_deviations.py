"""Grooved deviations on measured footprints: CSV columns, input checks, regimes and a
SYNTHETIC seed-like set made from the forward model with a planted sign change.

Every measured footprint here is SYNTHETIC (mixwet.analysis.synthetic: forward mesh solves at
stated Young angles); no real grooved footprints of these liquids are available. Grooved mesh
solves cost about 1 s each on the CD's grooves in the as-deposited regime (Young angles below
~51 deg), so the seed-like test uses six compositions and tol 1e-2 (the grooved default); the
full grid is timed by benchmarks/grooved_deviations_timing.py.
"""

import math

import numpy as np
import pandas as pd
import pytest

from mixwet import load_measured
from mixwet.analysis.deviations import _flag_step, regime_changes, run_deviations
from mixwet.cli import main
from mixwet.errors import DataError, InputError

HEADER = "x1_mole,T_K,diameter_parallel_mm,diameter_parallel_mm_uncertainty,diameter_perpendicular_um,diameter_perpendicular_um_uncertainty,source\n"


def test_csv_parallel_perpendicular_columns_and_units(tmp_path):
    p = tmp_path / "g.csv"
    p.write_text(HEADER + "0.0,298.15,6.38,0.02,4644,20,SYNTHETIC\n1.0,298.15,8.13,,4859,,SYNTHETIC\n")
    df = load_measured(p)
    # mm -> m and um -> m (factors 1e-3, 1e-6); uncertainties in the column's own unit
    assert df["diameter_parallel_m"].tolist() == pytest.approx([6.38e-3, 8.13e-3], rel=1e-12)
    assert df["diameter_perpendicular_m"].tolist() == pytest.approx([4.644e-3, 4.859e-3], rel=1e-12)
    assert df["diameter_parallel_m_uncertainty"].iloc[0] == pytest.approx(2e-5, rel=1e-12)
    assert df["diameter_perpendicular_m_uncertainty"].iloc[0] == pytest.approx(2e-5, rel=1e-12)
    assert math.isnan(df["diameter_parallel_m_uncertainty"].iloc[1])
    # SI column names pass as they are
    q = tmp_path / "si.csv"
    q.write_text("x1_mole,T_K,diameter_parallel_m,diameter_perpendicular_m\n0.5,298.15,0.006,0.0045\n")
    si = load_measured(q)
    assert si["diameter_parallel_m"].iloc[0] == 0.006 and si["diameter_perpendicular_m"].iloc[0] == 0.0045


def test_negative_diameter_names_the_column(tmp_path):
    p = tmp_path / "neg.csv"
    p.write_text("x1_mole,T_K,diameter_parallel_mm\n0.2,298.15,-6.0\n")
    with pytest.raises(DataError) as e:
        load_measured(p)
    assert e.value.parameter.endswith("diameter_parallel_mm") or "diameter_parallel_mm" in str(e.value)


def _frame(**cols):
    base = {"x1": [0.0, 0.5, 1.0], "basis": "mole", "x1_mole": [0.0, 0.5, 1.0], "T_K": 298.15,
            "source": "SYNTHETIC"}
    base.update(cols)
    return pd.DataFrame(base)


@pytest.mark.parametrize("column, values, surface, named", [
    # extents on a smooth surface; one flat diameter on grooves (values: SYNTHETIC)
    ("diameter_perpendicular_m", [4.6e-3, 4.7e-3, 4.8e-3], "smooth", "surface='grooved'"),
    ("diameter_m", [6e-3, 6.5e-3, 7e-3], "grooved", "diameter_parallel_m"),
])
def test_footprint_columns_that_do_not_fit_the_surface_are_refused(column, values, surface,
                                                                   named):
    with pytest.raises(InputError) as e:
        run_deviations("methanol-ethanol", measured=_frame(**{column: values}), surface=surface)
    assert e.value.parameter == "measured" and e.value.value == column
    assert named in e.value.valid


def test_cap_footprints_on_grooves_are_refused():
    with pytest.raises(InputError) as e:
        run_deviations("methanol-ethanol", [0.0, 1.0], surface="grooved", footprint="cap")
    assert e.value.parameter == "footprint"


def test_cli_refuses_flat_diameter_on_grooves(tmp_path, capsys):
    p = tmp_path / "flat.csv"
    p.write_text("x1_mole,T_K,diameter_mm\n0.0,298.15,6.0\n1.0,298.15,6.6\n")
    rc = main(["deviations", "--system", "methanol-ethanol", "--surface", "grooved",
               "--measured", str(p), "--out", str(tmp_path / "out"), "--no-figures", "--quiet"])
    err = capsys.readouterr().err
    assert rc == 2 and "diameter_m" in err and len(err.strip().splitlines()) == 1


def test_regime_changes_marks_both_sides_of_a_change():
    # closed form of the definition: a pair differing from its neighbour marks both rows
    got = regime_changes(["g", "g", "g", "g"], ["d", "d", "wicks", "d"], [False, False, False, True])
    assert got.tolist() == [False, True, True, True]


def _flag_table(change_at):
    # a sign change at 0.3 (index 2) against otherwise positive deviations
    x = np.array([0.1, 0.2, 0.3, 0.4, 0.5])
    y = np.array([0.02, 0.03, -0.03, 0.02, 0.01])
    t = pd.DataFrame({"x1": x, "deviation_parallel_sim": y, "diameter_parallel_norm_sim": 1.0 + y,
                      "by_construction": "", "regime": "effective, as-deposited",
                      "regime_change": [i in change_at for i in range(5)],
                      "error_estimate_ideal": 1e-4, "error_estimate_sim": 1e-4})
    return t


@pytest.mark.parametrize("count", [False, True])
def test_a_sign_change_at_a_regime_change_is_flagged_only_on_request(count):
    t = _flag_table(change_at={2})
    opts = {"k": 3.0, "tol": 1e-2, "normalise": "none"}
    _flag_step(t, {"deviation_parallel_sim": None}, dict(opts, flag_regime_changes=count))
    assert t["flag"].tolist() == [False, False, count, False, False]
    assert ("not counted" in t["regime_note"].iloc[2]) is (not count)
    # away from a regime change the same sign change is flagged either way
    t2 = _flag_table(change_at=set())
    _flag_step(t2, {"deviation_parallel_sim": None}, dict(opts, flag_regime_changes=False))
    assert t2["flag"].tolist() == [False, False, True, False, False]


def test_each_row_is_signed_by_its_own_drops_estimates():
    # SYNTHETIC estimates: the sign change at 0.3 (-0.03) has drops known to 2e-3 each (no sign
    # below 3 x 4e-3 = 0.012); the row at 0.5 has drops known only to 0.02 each. Each row is
    # judged by its own drops: 0.3 keeps its sign and is flagged, 0.5 (0.01) has none. (A
    # sweep-wide bound, 3 x 0.04, would leave every row unsigned.)
    t = _flag_table(change_at=set())
    t["error_estimate_ideal"] = t["error_estimate_sim"] = [1e-3, 1e-3, 2e-3, 1e-3, 0.02]
    opts = {"k": 3.0, "tol": 1e-2, "normalise": "none", "flag_regime_changes": False}
    _flag_step(t, {"deviation_parallel_sim": None}, opts)
    assert t["flag"].tolist() == [False, False, True, False, False]
    # normalised by a drop that differs between the sides ("max" here), that drop's error adds
    # the largest row sum, 0.04, to every row (3 x 0.044 > 0.03): no sign change is left
    t = _flag_table(change_at=set())
    t["error_estimate_ideal"] = t["error_estimate_sim"] = [1e-3, 1e-3, 2e-3, 1e-3, 0.02]
    t["diameter_ideal_m"], t["diameter_sim_m"] = 1.0, 1.0 + t["deviation_parallel_sim"]
    _flag_step(t, {"deviation_parallel_sim": None}, dict(opts, normalise="max"))
    assert not t["flag"].any()


@pytest.mark.slow
def test_seed_like_synthetic_grooved_set():
    """SYNTHETIC: footprints of the forward model at Young angles on the ideal case's line
    (46 deg pure ethanol, 41 deg pure methanol) plus 1 deg, minus 1 deg at 21 % (planted sign
    change); 40 % given a wicking angle (30 deg: r cos = 1.08 on the CD's grooves, r = 1.25)."""
    from mixwet.analysis.synthetic import synthetic_grooved_measured

    m = synthetic_grooved_measured(percents=(0, 10, 21, 30, 40, 100), planted=(21,), wicking=(40,))
    assert m["source"].str.startswith("SYNTHETIC").all()
    truth = m["theta_young_assumed_deg"].to_numpy()
    run = run_deviations("methanol-ethanol", measured=m.drop(columns=["theta_young_assumed_deg",
                                                                       "planted_sign"]),
                         substrate="polycarbonate", surface="grooved")
    t = run.table
    wick = t["percent"].to_numpy() == 40
    # the wicking row is a result of the model, not a failure
    assert t.loc[wick, "regime"].tolist() == ["wicks"]
    assert "not a failure" in t.loc[wick, "note"].iloc[0] and "failed" not in t.loc[wick, "note"].iloc[0]
    assert run.meta["n_unconverged"] == 0 and run.meta["n_regime_results"] == 1
    # finite results at every other composition, for each extent and the aspect ratio
    for col in ("deviation_parallel_measured", "deviation_perpendicular_measured",
                "deviation_aspect_ratio_measured", "deviation_parallel_sim",
                "contact_angle_footprint_deg"):
        assert np.isfinite(t.loc[~wick, col]).all(), col
    # the inverse recovers the Young angles the footprints were made at, within its bound
    err = np.abs(t["contact_angle_footprint_deg"] - truth)[~wick]
    assert (err <= t.loc[~wick, "contact_angle_footprint_error_deg"]).all()
    # exactly the planted composition is flagged, on the parallel deviation among others
    assert t.loc[t["flag"], "percent"].tolist() == [21.0]
    assert "measured parallel deviation changes sign" in t.loc[t["flag"], "flag_reason"].iloc[0]
    # the simulated drops were made from the footprints: same extents by construction
    assert "difference_parallel" in run.meta["anomaly_tests"]
    assert run.meta["anomaly_tests"]["difference_parallel"].startswith("not tested")


@pytest.mark.slow
@pytest.mark.parametrize("planted", [(21,), ()])
def test_gibbs_limit_synthetic_set_flags_exactly_the_planted_composition(planted):
    """SYNTHETIC, Gibbs-pinned (60 deg pure methanol, 67 deg pure ethanol, the seed grid's
    ends in that regime), minus 1 deg at the planted 21 %. Its deviation is about twice the
    sum of its two drops' error bounds (mixwet 2026-12-24), so a threshold of 3 times that sum
    (the rule before) left it unsigned; nothing planted, nothing is flagged."""
    from mixwet.analysis.synthetic import synthetic_grooved_measured

    m = synthetic_grooved_measured(percents=(0, 10, 21, 30, 100), planted=planted,
                                   theta_ends=(60.0, 67.0))
    run = run_deviations("methanol-ethanol", measured=m.drop(columns=["theta_young_assumed_deg",
                                                                       "planted_sign"]),
                         substrate="polycarbonate", surface="grooved")
    t = run.table
    assert set(t["regime"]) == {"effective, Gibbs limit"} and run.meta["n_unconverged"] == 0
    assert t.loc[t["flag"], "percent"].tolist() == [float(p) for p in planted]


@pytest.mark.slow
def test_cli_grooved_measured_csv_in_mm_and_um(tmp_path, capsys):
    """The command line end to end on a SYNTHETIC grooved CSV (mm and um columns), figures
    included; the checkpoint store keeps the groove-aware inverses (rerun solves nothing)."""
    from mixwet.analysis.synthetic import synthetic_grooved_measured

    m = synthetic_grooved_measured(percents=(0, 21, 100), planted=())
    csv = tmp_path / "grooved.csv"
    pd.DataFrame({"x1_mole": m["x1_mole"], "T_K": m["T_K"],
                  "diameter_parallel_mm": m["diameter_parallel_m"] * 1e3,
                  "diameter_perpendicular_um": m["diameter_perpendicular_m"] * 1e6,
                  "source": m["source"]}).to_csv(csv, index=False)
    out = tmp_path / "out"
    argv = ["deviations", "--system", "methanol-ethanol", "--surface", "grooved", "--measured",
            str(csv), "--out", str(out), "--formats", "png", "--quiet"]
    assert main(argv) == 0, capsys.readouterr().err
    t = pd.read_csv(out / "deviations.csv")
    # the measured extents come back in SI, as written (mm x 1e-3, um x 1e-6)
    assert t["diameter_parallel_measured_m"].to_numpy() == pytest.approx(
        m["diameter_parallel_m"].to_numpy(), rel=1e-12)
    assert t["regime"].str.startswith("effective").all()
    assert np.isfinite(t["deviation_perpendicular_measured"]).all()
    assert "regimes (grooved model)" in (out / "summary.txt").read_text()
    assert any(out.glob("*.png"))
    before = t.to_dict("list")
    assert main(argv) == 0
    again = pd.read_csv(out / "deviations.csv").to_dict("list")
    assert again["contact_angle_footprint_deg"] == before["contact_angle_footprint_deg"]


@pytest.mark.parametrize("regime, kind", [("wicks", "wicks"),
                                          ("regime gap: a -> b", "regime gap"),
                                          (None, "input")])
def test_a_wicking_or_gap_footprint_is_a_result_value(monkeypatch, regime, kind):
    # the groove-aware inverse marks an InputError of a footprint wider than any drop above
    # the wicking bound (regime "wicks") or in a regime change's gap; the pipeline keeps it
    # as a value of that kind (a result row), other input errors stay "input"
    import mixwet.wetting.inverse as inv
    from mixwet.analysis import deviation_inputs as di
    from mixwet.analysis.deviations import _run_task
    from mixwet.scenes import substrate_geometry

    def fake(**kw):
        e = InputError("diameter_parallel", kw["diameter_parallel"], "a reachable footprint")
        if regime is not None:
            e.regime = regime
        raise e

    monkeypatch.setattr(inv, "contact_angle_from_footprint", fake)
    task = di.FootprintTask(9e-9, 0.022, None, 790.0, 9.80665, 0.034, 1e-2,
                            diameter_parallel=0.02, substrate=substrate_geometry("grooved-polycarbonate"))
    r = _run_task(task)
    assert isinstance(r, di.SolveFailure) and r.kind == kind


@pytest.mark.parametrize("scheduler", ["serial", "threads"])
def test_chained_drops_start_from_their_neighbour_only(monkeypatch, tmp_path, scheduler):
    # solve_tasks(chains=...): a drop is handed the band start of the previous drop of its
    # chain when that one is solved (serial: always; threads: when done by then, else the
    # next drop's if that one is, else none),
    # never of another chain; a stored result serves as a start too, and the start is not
    # part of the checkpoint key. The solver is a stand-in recording what it was given.
    import mixwet.wetting.solve as solve_mod
    from mixwet.analysis.checkpoint import Checkpoint
    from mixwet.analysis.deviations import DropTask, solve_tasks
    from mixwet.wetting.mesh.substrates.effective import BandStart
    from mixwet.wetting.result import spreads_result
    from mixwet.wetting.scene import Scene

    seen = {}

    def fake(scene, method="auto", tol=None, band_start=None):
        seen[float(scene.contact_angle)] = band_start
        return spreads_result(scene).replace(
            extra={"edge_stages": ((0, int(scene.contact_angle), -0.1),)})

    monkeypatch.setattr(solve_mod, "solve", fake)
    tasks = [DropTask(Scene(9e-9, 0.05, a), "auto", 1e-2) for a in (70.0, 71.0, 72.0, 80.0, 81.0)]
    chains = ["ideal", "ideal", "ideal", "sim", "sim"]
    store = Checkpoint.open(tmp_path / "c.sqlite", "test", {})
    solve_tasks(tasks[:1], store=store, chains=chains[:1])     # the first drop is stored
    assert seen == {70.0: None}
    seen.clear()
    out = solve_tasks(tasks, scheduler=scheduler, store=store, chains=chains)
    assert len(out) == 5 and 70.0 not in seen           # not solved again
    for angle, prev in ((71.0, 70), (72.0, 71), (81.0, 80)):
        assert seen[angle] in (None, BandStart(((0, prev, -0.1),)))
    assert seen[80.0] is None                             # first of its chain
    if scheduler == "serial":
        assert seen[71.0] == BandStart(((0, 70, -0.1),)) and seen[81.0] is not None
    store.close()


def test_a_second_worker_takes_a_chain_from_its_far_end(monkeypatch):
    # two workers on one chain: while the first drop is in flight the other worker starts at
    # the chain's far end and works back, each drop starting from its solved next neighbour
    # (the first drop is held until the second is solved, so the order is fixed)
    import threading

    import mixwet.wetting.solve as solve_mod
    from mixwet.analysis.deviations import DropTask, solve_tasks
    from mixwet.wetting.mesh.substrates.effective import BandStart
    from mixwet.wetting.result import spreads_result
    from mixwet.wetting.scene import Scene

    seen, order, second_done = {}, [], threading.Event()

    def fake(scene, method="auto", tol=None, band_start=None):
        a = float(scene.contact_angle)
        if a == 70.0:
            assert second_done.wait(30)
        seen[a] = band_start
        order.append(a)
        if a == 71.0:
            second_done.set()
        return spreads_result(scene).replace(extra={"edge_stages": ((0, int(a), -0.1),)})

    monkeypatch.setattr(solve_mod, "solve", fake)
    angles = (70.0, 71.0, 72.0, 73.0, 74.0)
    tasks = [DropTask(Scene(9e-9, 0.05, a), "auto", 1e-2) for a in angles]
    out = solve_tasks(tasks, scheduler="threads", workers=2, chains=["ideal"] * 5)
    assert len(out) == 5 and order == [74.0, 73.0, 72.0, 71.0, 70.0]
    assert seen[70.0] is None and seen[74.0] is None
    for a in (71.0, 72.0, 73.0):
        assert seen[a] == BandStart(((0, int(a) + 1, -0.1),))


@pytest.mark.parametrize("surface, workers, cpus, expected", [
    ("grooved", None, 2, "local"), ("grooved", 2, 1, "local"), ("grooved", 1, 2, "serial"),
    ("grooved", None, 1, "serial"), ("smooth", None, 2, "serial"), ("smooth", 4, 4, "serial")])
def test_auto_scheduler_pools_only_grooved_runs(monkeypatch, surface, workers, cpus, expected):
    # scheduler="auto" (the CLI's default): a process pool where the drops are mesh-tier
    # solves of seconds each and more than one worker is available, else serial
    import inspect

    import mixwet.analysis.deviations as dev

    monkeypatch.setattr("os.cpu_count", lambda: cpus)
    kw = {k: p.default for k, p in inspect.signature(dev.run_deviations).parameters.items()}
    kw.update(surface=surface, workers=workers, scheduler="auto")
    assert dev._options(kw)["scheduler"] == expected


def test_cli_default_scheduler_is_auto():
    from mixwet.cli import build_parser

    args = build_parser().parse_args(["deviations"])
    assert args.scheduler == "auto"
