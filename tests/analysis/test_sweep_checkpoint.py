"""Checkpointed sweeps: a run stopped part-way resumes, solves only the points missing and gives
the table of an uninterrupted run bit for bit; other arguments start a fresh store and say so;
the output is checked before any solve and written all at once."""

import sqlite3
import warnings

import numpy as np
import pandas as pd
import pytest

import mixwet.analysis.sweep as SW
from mixwet.analysis.checkpoint import Checkpoint, atomic_write, writable_file
from mixwet.analysis.sweep import sweep
from mixwet.cli import main
from mixwet.errors import InputError, MixwetWarning

# 2 x 2 x 3 = 12 cap points; cap is fast and exact for the gravity-free part
ARGS = ("methanol-water", [0.0, 0.3, 0.7], [293.15, 298.15], [1e-9, 4e-9])
KW = dict(method="cap", tol=0.05, scheduler="serial")


def same(a: pd.DataFrame, b: pd.DataFrame):
    cols = [c for c in a.columns if c != "solve_seconds"]  # wall time differs, nothing else
    assert list(a.columns) == list(b.columns)
    pd.testing.assert_frame_equal(a[cols], b[cols], check_exact=True)


@pytest.fixture(scope="module")
def whole():
    return sweep(*ARGS, **KW)


class Stop(KeyboardInterrupt):
    pass


def _interrupt_after(monkeypatch, k):
    """Make the sweep's point solver raise (as Ctrl-C would) at its k-th call."""
    real = SW._solve_point
    calls = {"n": 0}

    def solve(task):
        calls["n"] += 1
        if calls["n"] > k:
            raise Stop
        return real(task)

    monkeypatch.setattr(SW, "_solve_point", solve)
    return calls


@pytest.mark.parametrize("k", [0, 1, 7, 11])
def test_resume_solves_only_what_is_missing_and_matches(tmp_path, monkeypatch, whole, k):
    store = tmp_path / "s.sqlite"
    _interrupt_after(monkeypatch, k)
    with pytest.raises(Stop):
        sweep(*ARGS, checkpoint=store, **KW)
    monkeypatch.undo()
    assert Checkpoint._read_meta(store) is not None
    with sqlite3.connect(store) as c:
        assert c.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        assert c.execute("SELECT COUNT(*) FROM points").fetchone()[0] == k
    calls = _interrupt_after(monkeypatch, 10**9)
    df = sweep(*ARGS, checkpoint=store, **KW)
    assert calls["n"] == 12 - k and df.attrs["resumed_points"] == k
    same(df, whole)
    # the solved rows come back bit for bit, timing included
    again = sweep(*ARGS, checkpoint=store, **KW)
    pd.testing.assert_frame_equal(again, df, check_exact=True)
    assert calls["n"] == 12 - k


def test_without_checkpoint_same_table_as_before(whole):
    # the rows built directly, as the sweep did before it had a store
    rows = [SW._solve_point((p, dict(basis="mole", model="ideal", eos="neumann", method="cap", tol=0.05)))
            for p in SW.sweep_points(*ARGS)]
    same(whole, pd.DataFrame(rows))
    assert whole.dtypes.equals(pd.DataFrame(rows).dtypes)


def test_changed_arguments_start_fresh_and_say_so(tmp_path, whole):
    store = tmp_path / "s.sqlite"
    sweep(*ARGS, checkpoint=store, **KW)
    with pytest.warns(MixwetWarning, match=r"other arguments \(changed: tol\); starting a fresh store"):
        df = sweep(*ARGS, checkpoint=store, **{**KW, "tol": 0.04})
    assert df.attrs["resumed_points"] == 0
    with pytest.warns(MixwetWarning, match=r"changed: tol, x\)"):
        sweep("methanol-water", [0.0, 0.3], *ARGS[2:], checkpoint=store, **KW)


def test_version_is_part_of_the_key(tmp_path, monkeypatch):
    import mixwet

    store = tmp_path / "s.sqlite"
    sweep(*ARGS, checkpoint=store, **KW)
    monkeypatch.setattr(mixwet, "__version__", "99.0")
    with pytest.warns(MixwetWarning, match=r"mixwet version"):
        assert sweep(*ARGS, checkpoint=store, **KW).attrs["resumed_points"] == 0


def test_fresh_ignores_the_store(tmp_path, monkeypatch):
    store = tmp_path / "s.sqlite"
    sweep(*ARGS, checkpoint=store, **KW)
    calls = _interrupt_after(monkeypatch, 10**9)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # --fresh is asked for: no warning
        df = sweep(*ARGS, checkpoint=store, fresh=True, **KW)
    assert calls["n"] == 12 and df.attrs["resumed_points"] == 0


def test_a_foreign_file_is_never_overwritten(tmp_path):
    p = tmp_path / "results.sqlite"
    p.write_text("my notes\n")
    for fresh in (False, True):
        with pytest.raises(InputError, match="a mixwet checkpoint store .this file is not one"):
            sweep(*ARGS, checkpoint=p, fresh=fresh, **KW)
    assert p.read_text() == "my notes\n"


def test_frames_equal_the_table_built_at_once(tmp_path):
    # rows with the awkward cases: a column absent in some rows, ints next to floats,
    # bools with gaps, NaN, inf and -0.0
    rows = [dict(a=1.5, b=3, c=True, s="x"), dict(a=float("nan"), b=4.5, s="y"),
            dict(a=-0.0, b=5, c=False, d=float("inf"), s=""), dict(a=2.0, b=6, c=True, s="z")]
    with Checkpoint.open(tmp_path / "f.sqlite", "test", {}) as ck:
        for i, r in enumerate(rows):
            ck.put(i, f"k{i}", r)
        ref = pd.DataFrame(rows)
        for chunk in (1, 2, 3, 10):
            parts = list(ck.frames(chunk))
            got = pd.concat(parts, ignore_index=True) if len(parts) > 1 else parts[0]
            pd.testing.assert_frame_equal(got, ref, check_exact=True)
            assert "".join(p.to_csv(index=False, header=j == 0) for j, p in enumerate(parts)) == \
                ref.to_csv(index=False)
        assert np.signbit(ck.table()["a"].iloc[2])  # -0.0 kept


def test_atomic_write_leaves_the_old_file_on_interruption(tmp_path):
    out = tmp_path / "t.csv"
    out.write_text("old\n")

    def half(tmp):
        tmp.write_text("new, half")
        raise Stop

    with pytest.raises(Stop):
        atomic_write(out, half)
    assert out.read_text() == "old\n" and [f.name for f in tmp_path.iterdir()] == ["t.csv"]
    atomic_write(out, lambda tmp: tmp.write_text("new\n"))
    assert out.read_text() == "new\n"


def test_writable_file_checks_before_work(tmp_path):
    (tmp_path / "afile").write_text("")
    with pytest.raises(InputError, match="afile is a file, not a directory"):
        writable_file("--out", tmp_path / "afile" / "t.csv")
    with pytest.raises(InputError, match="existing directory"):
        writable_file("--out", tmp_path)
    # /proc refuses new files even to root
    with pytest.raises(InputError, match="a location this process can write to"):
        writable_file("--out", "/proc/mixwet-test/t.csv")
    assert writable_file("--out", tmp_path / "a" / "b" / "t.csv").parent.is_dir()


def test_cli_unwritable_out_fails_before_any_solve(monkeypatch, capsys):
    def boom(task):
        raise AssertionError("solved although the output cannot be written")

    monkeypatch.setattr(SW, "_solve_point", boom)
    rc = main(["sweep", "--system", "methanol-water", "--x", "0,0.5", "--scheduler", "serial",
               "--out", "/proc/mixwet-test/t.csv", "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and err[0].startswith("error: --out = /proc/mixwet-test/t.csv")


def test_cli_resume_fresh_and_changed(tmp_path, capsys):
    out = tmp_path / "o" / "sweep.csv"
    cmd = ["sweep", "--system", "methanol-water", "--x", "0,0.3,0.7", "--T", "293.15,298.15",
           "--volume", "1uL,4uL", "--method", "cap", "--tol", "0.05", "--scheduler", "serial",
           "--out", str(out), "--quiet"]
    assert main(cmd) == 0
    first = out.read_text()
    assert (tmp_path / "o" / "sweep.csv.checkpoint.sqlite").exists()
    capsys.readouterr()
    assert main(cmd) == 0
    assert "12 points (12 from the checkpoint)" in capsys.readouterr().out
    assert out.read_text() == first  # bit for bit, timing column included: nothing re-solved
    assert main(cmd + ["--fresh"]) == 0
    assert "from the checkpoint" not in capsys.readouterr().out
    assert main([*cmd[:-3], "--tol", "0.049", *cmd[-3:]]) in (0, 1)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("warning: checkpoint:") and "changed: tol" in err[0]


def test_cli_parquet_output(tmp_path, whole):
    out = tmp_path / "s.parquet"
    rc = main(["sweep", "--system", "methanol-water", "--x", "0,0.3,0.7", "--T", "293.15,298.15",
               "--volume", "1uL,4uL", "--method", "cap", "--tol", "0.05", "--scheduler", "serial",
               "--out", str(out), "--quiet"])
    assert rc == 0
    same(pd.read_parquet(out), whole)


def test_checkpoint_in_a_new_folder_and_bad_places(tmp_path):
    df = sweep(*ARGS, checkpoint=tmp_path / "new" / "deeper" / "s.sqlite", **KW)
    assert len(df) == 12 and (tmp_path / "new" / "deeper" / "s.sqlite").exists()
    with pytest.raises(InputError, match="checkpoint = .* existing directory"):
        sweep(*ARGS, checkpoint=tmp_path, **KW)
    with pytest.raises(InputError, match="a location this process can write to"):
        sweep(*ARGS, checkpoint="/proc/mixwet-test/s.sqlite", **KW)


def test_a_store_killed_while_being_created_is_started_again(tmp_path, whole):
    # an SQLite file without tables, as a run killed between creating the file and its tables
    # leaves (the tables and their meta rows are one transaction)
    p = tmp_path / "s.sqlite"
    sqlite3.connect(p).execute("PRAGMA journal_mode=WAL").fetchall()
    same(sweep(*ARGS, checkpoint=p, **KW), whole)


@pytest.mark.parametrize("bad", [dict(system="water-unobtainium"), dict(substrate=["ptfe", "cheese"]),
                                 dict(model="nonsense")])
def test_bad_input_creates_no_store(tmp_path, bad):
    kw = dict(system="methanol-water", substrate="ptfe", **KW)
    kw.update(bad)
    with pytest.raises(InputError):
        sweep(kw.pop("system"), [0.1, 0.2], 298.15, 1e-9, kw.pop("substrate"),
              checkpoint=tmp_path / "s.sqlite", **kw)
    assert list(tmp_path.iterdir()) == []


def test_stored_objects_round_trip_and_foreign_code_is_refused(tmp_path):
    import os

    from mixwet import Scene, Striped, solve

    ax = solve(Scene(1e-9, 0.07, 60.0, density=1000.0, gravity=9.8), method="axisym")
    mesh = solve(Scene(1e-9, 0.07, 60.0, density=1000.0, gravity=9.8,
                       substrate=Striped(period=3e-4, width=1e-4, contact_angle=50.0)),
                 method="mesh", tol=1e-2)

    class Evil:
        def __reduce__(self):
            return (os.system, ("echo should-not-run",))

    with Checkpoint.open(tmp_path / "o.sqlite", "test", {}) as ck:
        ck.put_object("ax", ax)
        ck.put_object("mesh", mesh)
        ck.put_object("arr", {"a": np.arange(3.0), "t": (1, "x")})
        got = ck.get_objects(["ax", "mesh", "arr", "absent"])
        assert set(got) == {"ax", "mesh", "arr"}
        assert got["ax"].base_diameter == ax.base_diameter and got["ax"].tier == ax.tier
        for a, b in zip(got["mesh"].mesh, mesh.mesh, strict=True):  # vertices and faces, bit for bit
            np.testing.assert_array_equal(a, b)
        assert got["arr"]["t"] == (1, "x") and got["arr"]["a"].tolist() == [0.0, 1.0, 2.0]
        ck.put_object("evil", Evil())
        with pytest.raises(InputError, match="may not hold posix.system"):
            ck.get_objects(["evil"])
