"""Figures of the seed's set and the `mixwet deviations` / `mixwet sweep` commands."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from mixwet.analysis import figures  # noqa: E402
from mixwet.analysis.deviations import run_deviations  # noqa: E402
from mixwet.cli import main  # noqa: E402
from mixwet.errors import InputError  # noqa: E402


@pytest.fixture(scope="module")
def run():
    return run_deviations("methanol-water", None, 298.15, measured="vazquez1995-methanol-water")


def test_figures_plot_the_table(run):
    t = run.table
    fig = figures.fig_deviation(run)
    line = fig.axes[0].get_lines()[1]  # [0] is the zero line
    np.testing.assert_array_equal(line.get_ydata(), t["deviation_sim"].to_numpy())
    fig = figures.fig_gamma_lv(run)
    ideal, meas = fig.axes[0].get_lines()[:2]
    np.testing.assert_allclose(meas.get_ydata(), 1e3 * t["gamma_lv_sim_N_per_m"], rtol=1e-15)
    np.testing.assert_allclose(ideal.get_ydata(), 1e3 * t["gamma_lv_ideal_N_per_m"], rtol=1e-15)
    assert "mole %" in fig.axes[0].get_xlabel()
    # without measured diameters the difference figure says so instead of inventing a curve
    fig = figures.fig_difference(run)
    assert not fig.axes[0].get_lines() and "No measured" in fig.axes[0].texts[0].get_text()
    # one profile per finite drop, mirrored about r = 0
    pc = t["percent"].to_numpy()
    fig = figures.fig_drop_profiles(run, percents=pc)
    prof = [ln for ln in fig.axes[0].get_lines() if ln.get_gid() == "profile"]
    assert len(prof) == np.isfinite(t["diameter_sim_m"]).sum()
    r0 = run.simulated[0].profile[:, 0]
    np.testing.assert_allclose(prof[0].get_xdata(), 1e3 * np.r_[-r0[::-1], r0], rtol=1e-15)
    matplotlib.pyplot.close("all")


def test_save_figures(tmp_path, run):
    files = figures.save_figures(run, tmp_path)
    assert len(files) == 2 * len(figures.FIGURES)
    assert all(p.stat().st_size > 1000 for p in files)
    assert (tmp_path / "deviation.svg").read_text().lstrip().startswith("<?xml")
    # drawn by two processes: the same files, listed in the same order
    two = figures.save_figures(run, tmp_path / "two", formats=("png",), workers=2)
    assert [p.name for p in two] == [p.name for p in files if p.suffix == ".png"]
    for p in two:
        assert p.read_bytes() == (tmp_path / p.name).read_bytes()
    with pytest.raises(InputError, match="workers"):
        figures.save_figures(run, tmp_path, workers=0)


def test_cli_main_job(tmp_path, capsys):
    out = tmp_path / "res"
    rc = main(["deviations", "--system", "methanol-water", "--substrate", "polycarbonate",
               "--surface", "smooth", "--out", str(out), "--quiet"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "flagged concentrations:" in text and "vazquez1995" in text
    csv = pd.read_csv(out / "deviations.csv")
    pq = pd.read_parquet(out / "deviations.parquet")
    assert len(csv) == len(pq) == 14 and (csv["basis"] == "mole").all()
    np.testing.assert_allclose(csv["diameter_ideal_m"], pq["diameter_ideal_m"], rtol=1e-15)
    for name in figures.FIGURES:
        assert (out / f"{name}.png").exists() and (out / f"{name}.svg").exists()
    assert (out / "summary.txt").read_text().strip() in text


def test_cli_model_only_and_errors(tmp_path, capsys):
    rc = main(["deviations", "--system", "methanol-ethanol", "--substrate", "ptfe",
               "--concentrations", "0:100:25", "--out", str(tmp_path), "--no-figures", "--quiet"])
    assert rc == 0
    t = pd.read_csv(tmp_path / "deviations.csv")
    assert t["percent"].tolist() == [0, 25, 50, 75, 100]
    assert (t["gamma_lv_sim_source"] == "model: butler").all()
    capsys.readouterr()
    rc = main(["deviations", "--concentrations", "a,b", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 2 and err.startswith("error: --concentrations") and "Traceback" not in err
    # a temperature the named measured set does not have is an error naming --T's valid values
    rc = main(["deviations", "--T", "400", "--measured", "vazquez1995-methanol-water",
               "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert rc == 2 and "T = 400" in err and "298.15" in err


def test_summary_says_when_everything_spreads():
    from mixwet.analysis.summary import summarize

    # methanol + ethanol on polycarbonate: the Neumann EOS gives complete wetting everywhere
    t = run_deviations("methanol-ethanol", [0.2, 0.4, 0.6], 298.15).table
    assert t["spreads_sim"].all() and "spreads on this substrate at every composition" in summarize(t)


def test_3d_drop_shapes_from_mesh_results():
    # the grooved figure path (3-D views of mesh drops), exercised with the mesh tier on a flat
    # substrate (fast) so it runs whatever the grooved model's speed
    r = run_deviations("methanol-water", [0.0, 0.1, 0.2], 298.15, method="mesh", tol=1e-2)
    assert set(r.table["tier_sim"]) == {"mesh"} and all(d.mesh is not None for d in r.simulated)
    # the mesh tier agrees with the axisymmetric answer within its error estimate (+ margin 3x)
    ax = run_deviations("methanol-water", [0.0, 0.1, 0.2], 298.15).table
    rel = (r.table["diameter_sim_m"] / ax["diameter_sim_m"] - 1).abs()
    assert (rel <= 3 * np.array([d.error_estimate for d in r.simulated]) + 1e-9).all()
    # flat substrate: the mesh drop is round (aspect ratio 1 within the mesh error)
    np.testing.assert_allclose(r.table["aspect_ratio_sim"], 1.0, atol=1e-3)
    np.testing.assert_allclose(r.table["diameter_parallel_sim_m"], r.table["diameter_sim_m"], rtol=1e-3)
    fig = figures.fig_drop_profiles(r)
    assert len(fig.axes) == 3 and all(a.name == "3d" for a in fig.axes)
    matplotlib.pyplot.close("all")
