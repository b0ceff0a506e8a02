"""The seed's method end to end on a measured set: ``mixwet deviations`` on seed-like CSV files.

Every "measured" file here is SYNTHETIC, written by the test from the assumptions stated at
the top (never bundled). The ideal diameters are checked against an independent solve of the
seed's ideal case: the axisymmetric Young-Laplace equation integrated here with scipy's
solve_ivp (arc-length form, apex curvature found by brentq for the volume), the pure-end angles
found by root-finding on that solver, the ideal line built from them.

Stated assumptions of the synthetic sets (a seed-like experiment, methanol (1) + ethanol (2)):
* the seed's smooth grid of 21 compositions, mole fraction of methanol, T = 298.15 K;
* drops of 9 uL (the seed's volume), g = 9.80665 m/s^2, polycarbonate substrate;
* pure-liquid footprints 6.0 mm (ethanol) and 6.6 mm (methanol), or angles 24 and 20 deg;
* mixtures: the ideal diameter times (1 + 0.01 s), s = +1 except s = -1 at 21 % and 40 %
  (where the seed saw sign changes), or the ideal angle minus 0.4 s deg;
* gamma_lv (where given): 22.0 + 0.1 x - 0.05 x (1 - x) mN/m, u = 0.3 mN/m; diameters
  u = 0.02 mm; angles u = 0.1 deg; diameter_kind = pore.
"""

import math

import numpy as np
import pandas as pd
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from mixwet import InputError
from mixwet.analysis.deviations import SolveFailure, run_deviations, solve_tasks
from mixwet.analysis.grids import seed_grid
from mixwet.cli import main
from mixwet.properties.composition import mixture_density
from mixwet.properties.pure import get_compound

G = 9.80665
V = 9e-9
T = 298.15
X = seed_grid("smooth") / 100.0          # the seed's smooth grid (Fig. 4 caption + 0-100 % / 10)
SIGN = np.where(np.isin(np.round(100 * X), [21, 40]), -1.0, 1.0)
SIGN[[0, -1]] = 0.0                       # the pure liquids are the ideal line's own ends
D_END = {1.0: 6.6e-3, 0.0: 6.0e-3}       # pure methanol, pure ethanol footprints [m]
TH_END = {1.0: 20.0, 0.0: 24.0}          # pure methanol, pure ethanol angles [deg]


def sigma_csv(x):
    return 1e-3 * (22.0 + 0.1 * x - 0.05 * x * (1 - x))   # [N/m], synthetic


# --- an independent Young-Laplace solver ----------------------------------------------------

def yl_diameter(theta_deg, gamma, rho, volume=V, g=G):
    """Base diameter [m] of an axisymmetric sessile drop: x' = cos phi, z' = sin phi,
    phi' = 2/R0 + (rho g / gamma) z - sin(phi)/x (z down from the apex), V' = pi x^2 sin phi,
    integrated to phi = theta; R0 by brentq on the volume."""
    c = rho * g / gamma
    th = math.radians(theta_deg)

    def shoot(R0):
        def f(s, y):
            x, z, phi, _ = y
            return [math.cos(phi), math.sin(phi), 2 / R0 + c * z - math.sin(phi) / x,
                    math.pi * x * x * math.sin(phi)]

        def hit(s, y):
            return y[2] - th
        hit.terminal, hit.direction = True, 1
        s0 = 1e-7 * R0
        sol = solve_ivp(f, (s0, 4 * R0), [s0, s0 * s0 / (2 * R0), s0 / R0, 0.0], events=hit,
                        rtol=1e-11, atol=1e-16, method="DOP853")
        x, _, _, v = sol.y_events[0][0]
        return x, v

    a_cap = (3 * volume * math.sin(th) ** 3 / (math.pi * (2 - 3 * math.cos(th) + math.cos(th) ** 3))) ** (1 / 3)
    R_cap = a_cap / math.sin(th)
    lnR = brentq(lambda q: math.log(shoot(math.exp(q))[1] / volume),
                 math.log(0.5 * R_cap), math.log(100 * R_cap), xtol=1e-13, rtol=1e-13)
    return 2 * shoot(math.exp(lnR))[0]


def yl_angle(diameter, gamma, rho):
    """Contact angle [deg] of the drop of footprint ``diameter``: brentq on yl_diameter."""
    return brentq(lambda t: yl_diameter(t, gamma, rho) - diameter, 5.0, 60.0, xtol=1e-10)


def rho_of(x):
    return np.asarray(mixture_density("methanol-ethanol", x, T), dtype=float)


def pure_sigma():
    return {1.0: float(get_compound("methanol").sigma(T)), 0.0: float(get_compound("ethanol").sigma(T))}


def ideal_line(theta_end, glv_end):
    """The seed's ideal case: gamma_lv and gamma_sl on mole-fraction lines between the pure
    ends; gamma_sv cancels in cos(theta) = (gamma_sv - gamma_sl) / gamma_lv."""
    glv = X * glv_end[1.0] + (1 - X) * glv_end[0.0]
    c = (X * glv_end[1.0] * math.cos(math.radians(theta_end[1.0]))
         + (1 - X) * glv_end[0.0] * math.cos(math.radians(theta_end[0.0]))) / glv
    return np.degrees(np.arccos(c)), glv


@pytest.fixture(scope="module")
def independent_ideal():
    """Independent ideal diameters of the footprint sets, with and without measured gamma_lv."""
    out = {}
    rho = rho_of(X)
    for with_sigma in (True, False):
        glv_end = {e: float(sigma_csv(e)) for e in (0.0, 1.0)} if with_sigma else pure_sigma()
        th_end = {e: yl_angle(D_END[e], glv_end[e], float(rho_of(e))) for e in (0.0, 1.0)}
        th, glv = ideal_line(th_end, glv_end)
        out[with_sigma] = np.array([yl_diameter(t, g, r) for t, g, r in zip(th, glv, rho, strict=True)])
    return out


def write_csv(path, D=None, theta=None, sigma=True):
    cols = {"x1_mole": X, "T_K": T}
    if sigma:
        cols["sigma_mN_per_m"] = 1e3 * sigma_csv(X)
        cols["sigma_mN_per_m_uncertainty"] = 0.3
    if D is not None:
        cols["diameter_mm"] = 1e3 * D
        cols["diameter_mm_uncertainty"] = 0.02
        cols["diameter_kind"] = "pore"
    if theta is not None:
        cols["contact_angle_deg"] = theta
        cols["contact_angle_deg_uncertainty"] = 0.1
    cols["source"] = "SYNTHETIC seed-like test set"
    pd.DataFrame(cols).to_csv(path, index=False, float_format="%.10g")
    return path


def run_cli(tmp_path, csv, *extra):
    out = tmp_path / "out"
    rc = main(["deviations", "--system", "methanol-ethanol", "--substrate", "polycarbonate",
               "--surface", "smooth", "--measured", str(csv), "--out", str(out), "--no-figures",
               "--quiet", *extra])
    return rc, pd.read_csv(out / "deviations.csv", keep_default_na=False,
                           na_values=["", "nan", "NaN"]), (out / "summary.txt").read_text()


def flagged_percents(t):
    return t.loc[t["flag"].astype(bool), "percent"].round(6).tolist()


# --- the CLI on seed-like measured sets -----------------------------------------------------

@pytest.mark.slow
@pytest.mark.parametrize("with_sigma", [True, False])
def test_cli_on_seed_like_pore_diameters(tmp_path, independent_ideal, with_sigma):
    D_ideal = independent_ideal[with_sigma]
    D_meas = D_ideal * (1 + 0.01 * SIGN)
    assert 5.9e-3 <= D_meas.min() and D_meas.max() <= 6.7e-3
    rc, t, summary = run_cli(tmp_path, write_csv(tmp_path / "seed.csv", D=D_meas, sigma=with_sigma))
    assert rc == 0 and len(t) == 21
    for side in ("ideal", "sim"):
        assert np.isfinite(t[f"diameter_{side}_m"]).all() and not t[f"spreads_{side}"].any()
    # the seed's ideal case against the independent Young-Laplace solve (done means: 0.3 %;
    # held here to the solver tolerance 1e-6; measured 6e-9)
    np.testing.assert_allclose(t["diameter_ideal_m"], D_ideal, rtol=1e-6)
    # the ideal line's ends come from the measured pure-liquid footprints
    assert t["gamma_sl_ideal_source"].str.contains("methanol footprint").all()
    assert t["gamma_sl_ideal_source"].str.contains("ethanol footprint").all()
    want_lv = "measured" if with_sigma else "correlation"
    assert t["gamma_lv_ideal_source"].str.contains(f"methanol {want_lv}").all()
    # the simulated drops are built from the same diameters: identical by construction
    assert t["gamma_sl_sim_source"].str.startswith("footprint").all()
    np.testing.assert_allclose(t["diameter_sim_m"], D_meas, rtol=1e-5)
    assert t["by_construction"].str.contains("difference").all()
    assert "identical by construction at 21 of 21" in summary
    # flagged: exactly the compositions where the measured deviation changes sign
    assert flagged_percents(t) == [21.0, 40.0]
    dev = t["deviation_measured"].to_numpy()
    assert (np.sign(dev[1:-1]) == SIGN[1:-1]).all() and np.abs(dev[[0, -1]]).max() < 1e-5
    assert "measured deviation changes sign" in t.loc[t["percent"] == 21, "flag_reason"].iloc[0]
    # propagated: the simulated drop moves with the measured diameter (by construction)
    # (first order: the angle moves by dtheta/dD u, 0.25 deg; D(theta)'s curvature over that
    # step leaves ~0.6 %)
    np.testing.assert_allclose(t["diameter_sim_uncertainty_m"], 2e-5, rtol=1e-2)


@pytest.mark.slow
def test_cli_on_seed_like_contact_angles(tmp_path):
    glv_end = {e: float(sigma_csv(e)) for e in (0.0, 1.0)}
    th_ideal, glv_ideal = ideal_line(TH_END, glv_end)
    theta = th_ideal - 0.4 * SIGN  # lower angle: wider drop, positive deviation
    rc, t, summary = run_cli(tmp_path, write_csv(tmp_path / "angles.csv", theta=theta))
    assert rc == 0
    assert np.isfinite(t["diameter_ideal_m"]).all() and np.isfinite(t["diameter_sim_m"]).all()
    assert t["gamma_sl_ideal_source"].str.contains("methanol Young: measured angle").all()
    assert (t["gamma_sl_sim_source"] == "Young: measured contact angle").all()
    rho = rho_of(X)
    idx = [0, 8, 14, 20]  # 0, 21, 40, 100 %: independent solves at a few points (cost)
    D_i = [yl_diameter(th_ideal[i], glv_ideal[i], rho[i]) for i in idx]
    np.testing.assert_allclose(t["diameter_ideal_m"].to_numpy()[idx], D_i, rtol=1e-6)  # solver tol
    glv = sigma_csv(X)
    D_s = [yl_diameter(theta[i], glv[i], rho[i]) for i in idx]
    np.testing.assert_allclose(t["diameter_sim_m"].to_numpy()[idx], D_s, rtol=1e-6)
    assert flagged_percents(t) == [21.0, 40.0]
    assert "sign and smooth-fit" in summary  # the angle uncertainty was propagated
    assert (t["diameter_sim_uncertainty_m"] > 0).all()


@pytest.mark.slow
def test_seed_route_shows_the_cost_of_neglecting_gravity(tmp_path, independent_ideal):
    D_meas = independent_ideal[True] * (1 + 0.01 * SIGN)
    rc, t, summary = run_cli(tmp_path, write_csv(tmp_path / "seed.csv", D=D_meas), "--footprint", "cap")
    assert rc == 0 and "seed's route" in summary
    # footprints read through the zero-gravity cap: theta from the closed form of the cap
    rho, glv = rho_of(X), sigma_csv(X)
    for i in (0, 8, 20):
        th = cap_theta(D_meas[i])
        assert math.isclose(t["contact_angle_footprint_deg"].iloc[i], th, rel_tol=1e-9)
        # ... then simulated with gravity: the independent solve at that angle
        D_g = yl_diameter(th, glv[i], rho[i])
        assert math.isclose(t["diameter_sim_m"].iloc[i], D_g, rel_tol=1e-6)  # solver tolerance
        # the whole simulated - measured difference is the cost of neglecting gravity
        assert math.isclose(t["difference_rel"].iloc[i], D_g / D_meas[i] - 1, rel_tol=1e-3)
    np.testing.assert_allclose(t["difference_rel"], t["gravity_cost_rel"], rtol=1e-9)
    # Bo = rho g V^(2/3) / gamma ~ 1.5 for these drops; gravity widens them by 4-6 %
    np.testing.assert_allclose(t["bond_number_sim"], rho * G * V ** (2 / 3) / glv, rtol=1e-12)
    assert t["bond_number_sim"].between(1.4, 1.6).all()
    assert t["gravity_cost_rel"].between(0.04, 0.06).all()
    assert not t["by_construction"].str.contains("difference").any()


# --- zero gravity (closed-form caps, fast): flags, noise, fallbacks --------------------------

def cap_D(theta_deg, volume=V):
    t = math.radians(theta_deg)
    c, s = math.cos(t), math.sin(t)
    return 2 * (3 * volume * s**3 / (math.pi * (2 - 3 * c + c**3))) ** (1 / 3)


def cap_theta(D, volume=V):
    a = D / 2
    return 2 * math.degrees(math.atan(brentq(lambda q: q**3 + 3 * q - 6 * volume / (math.pi * a**3), 0, 50)))


def zero_g_ideal(with_sigma=True):
    glv_end = {e: float(sigma_csv(e)) for e in (0.0, 1.0)} if with_sigma else pure_sigma()
    th_end = {e: cap_theta(D_END[e]) for e in (0.0, 1.0)}
    th, _ = ideal_line(th_end, glv_end)
    return np.array([cap_D(v) for v in th])


def test_zero_gravity_flags_the_planted_sign_changes(tmp_path):
    D_ideal = zero_g_ideal()
    meas = write_csv(tmp_path / "m.csv", D=D_ideal * (1 + 0.01 * SIGN))
    t = run_deviations("methanol-ethanol", measured=str(meas), gravity=0.0).table
    np.testing.assert_allclose(t["diameter_ideal_m"], D_ideal, rtol=1e-9)
    assert flagged_percents(t) == [21.0, 40.0]
    assert t.attrs["anomaly_tests"]["difference"].startswith("not tested: identical by construction")


def test_noise_only_flags_nothing(tmp_path):
    # SYNTHETIC: the ideal diameters with Gaussian noise of their stated uncertainty, seeded
    D_ideal = zero_g_ideal()
    for seed in range(3):
        rng = np.random.default_rng(seed)
        noisy = D_ideal + rng.normal(0, 2e-5, X.size) * np.r_[0, np.ones(X.size - 2), 0]
        t = run_deviations("methanol-ethanol", measured=str(write_csv(tmp_path / "n.csv", D=noisy)),
                           gravity=0.0).table
        assert not t["flag"].any(), (seed, t.loc[t["flag"], ["percent", "flag_reason"]])


@pytest.mark.filterwarnings("ignore:Young's equation gives gamma_sl")  # PTFE: footprints too wide
def test_missing_pure_ends_fall_back_and_then_fail_clearly(tmp_path):
    D = zero_g_ideal() * (1 + 0.01 * SIGN)
    keep = (X > 0) & (X < 1)
    p = tmp_path / "inner.csv"
    pd.DataFrame({"x1_mole": X[keep], "T_K": T, "diameter_mm": 1e3 * D[keep],
                  "source": "SYNTHETIC"}).to_csv(p, index=False)
    # on PTFE the equation of state gives finite pure-liquid angles: the stated fallback
    with pytest.warns(match="pure ethanol: no measured"):
        t = run_deviations("methanol-ethanol", measured=str(p), substrate="ptfe", gravity=0.0).table
    assert t["gamma_sl_ideal_source"].str.contains("ethanol eos: neumann (nothing measured)", regex=False).all()
    assert np.isfinite(t["diameter_ideal_m"]).all() and np.isfinite(t["deviation_measured"]).all()
    # on polycarbonate it gives complete wetting: no ideal drop, so an error, not NaN deviations
    with pytest.raises(InputError) as e, pytest.warns(match="no measured"):
        run_deviations("methanol-ethanol", measured=str(p), gravity=0.0)
    assert e.value.parameter == "measured" and "x1 = 0 and 1" in e.value.valid


def test_impossible_diameter_is_an_input_error(tmp_path):
    D = zero_g_ideal()
    D[5] = 40e-3  # no 9 uL drop with gravity has a 40 mm footprint
    with pytest.raises(InputError) as e:
        run_deviations("methanol-ethanol", measured=str(write_csv(tmp_path / "b.csv", D=D)),
                       concentrations=X[4:7])
    assert "18 %" in e.value.parameter and "<= diameter <=" in e.value.valid


def test_grid_not_covered_is_an_input_error(tmp_path):
    p = write_csv(tmp_path / "m.csv", D=zero_g_ideal())
    with pytest.raises(InputError) as e:
        run_deviations("methanol-ethanol", [0.05], measured=str(p), gravity=0.0)
    assert e.value.parameter == "concentrations" and "0.21" in e.value.valid


def test_failures_are_typed_values(monkeypatch):
    import mixwet.wetting.solve as S
    from mixwet import Scene
    from mixwet.analysis.deviation_inputs import FootprintTask
    from mixwet.analysis.deviations import DropTask
    from mixwet.errors import ConvergenceError

    def failing(scene, method="auto", tol=1e-6, **kw):
        raise ConvergenceError("test-injected", 3, 1e-2)

    out = solve_tasks([FootprintTask(V, 0.022, 40e-3, 790.0, G, 0.034, 1e-7)])
    assert isinstance(out[0], SolveFailure) and out[0].kind == "input" and out[0].valid
    monkeypatch.setattr(S, "solve", failing)
    out = solve_tasks([DropTask(Scene(volume=V, surface_tension=0.022, contact_angle=20.0), "auto", 1e-6)])
    assert out == [SolveFailure("not converged", out[0].message)] and "test-injected" in str(out[0])


# --- the bundled measured gamma_lv ----------------------------------------------------------

def test_konobeev_methanol_ethanol_is_flat_within_its_uncertainty(tmp_path, capsys):
    out = tmp_path / "k"
    rc = main(["deviations", "--system", "methanol-ethanol", "--T", "293.15", "--substrate", "ptfe",
               "--gravity", "0", "--out", str(out), "--no-figures", "--quiet"])
    assert rc == 0
    t = pd.read_csv(out / "deviations.csv")
    # Konobeev & Lyapin 1970 at 293.15 K, as bundled: 13 compositions, u = 0.3 mN/m
    assert len(t) == 13 and t["gamma_lv_sim_source"].str.startswith("measured").all()
    assert t["gamma_lv_ideal_source"].str.contains("methanol measured, ethanol measured").all()
    np.testing.assert_allclose(t["gamma_lv_sim_uncertainty_N_per_m"], 3e-4)
    assert (t["gamma_lv_excess_N_per_m"].abs() < 3e-4).all()
    text = (out / "summary.txt").read_text()
    assert "within its standard uncertainty of the ideal line" in text
    assert "anomaly tests on deviation_sim: sign and smooth-fit" in text  # bundled u propagated
    assert (t["diameter_sim_uncertainty_m"] > 0).all()


@pytest.mark.slow
def test_ethanol_water_runs_on_the_bundled_vazquez_tensions(tmp_path):
    out = tmp_path / "ew"
    rc = main(["deviations", "--system", "ethanol-water", "--out", str(out), "--no-figures", "--quiet"])
    assert rc == 0
    t = pd.read_csv(out / "deviations.csv")
    # Vazquez 1995 at 298.15 K, as bundled: 14 compositions with TRC uncertainties
    assert len(t) == 14 and t["gamma_lv_sim_source"].str.startswith("measured: Vazquez").all()
    assert t["gamma_lv_ideal_source"].str.contains("ethanol measured, water measured").all()
    finite = np.isfinite(t["diameter_sim_m"])
    assert finite.sum() == 6 and (t.loc[finite, "diameter_sim_uncertainty_m"] > 0).all()
    # from 14 mole % ethanol the measured tension spreads on polycarbonate: 6 finite drops are
    # too few for the smooth-fit test, and the summary says why
    text = (out / "summary.txt").read_text()
    assert "departs from the ideal line by up to" in text
    assert "sign only (6 finite points: the smooth-fit k-sigma test needs at least 7)" in text


def test_unwritable_out_fails_before_solving(monkeypatch, capsys):
    import mixwet.analysis.deviations as D

    def must_not_run(*a, **k):
        raise AssertionError("solved before checking --out")

    monkeypatch.setattr(D, "solve_tasks", must_not_run)
    rc = main(["deviations", "--out", "/sys/mixwet-test-out", "--quiet"])  # /sys refuses mkdir
    err = capsys.readouterr().err
    assert rc == 2 and err.startswith("error: --out") and len(err.strip().splitlines()) == 1


def test_dataframe_in_other_units_is_an_error():
    # a DataFrame is read as SI columns (load_measured's output): diameter_mm would be ignored
    df = pd.DataFrame({"x1_mole": [0.0, 0.5, 1.0], "T_K": T, "diameter_mm": [6.0, 6.3, 6.6],
                       "source": "SYNTHETIC"})
    with pytest.raises(InputError) as e:
        run_deviations("methanol-ethanol", measured=df, gravity=0.0)
    assert e.value.parameter == "measured" and e.value.value == "diameter_mm"


def test_measured_gamma_sl_route_and_its_uncertainties(tmp_path):
    # SYNTHETIC measured gamma_sl (16-17 mN/m, u 0.2 mN/m) and gamma_lv, zero gravity: every
    # number below is a closed form (Young's equation and the spherical cap)
    from mixwet.properties.substrates import load_substrate

    x = np.array([0.0, 0.2, 0.4, 0.6, 1.0])
    gsl = 0.016 + 0.001 * x + np.array([0, 2e-4, -2e-4, 1e-4, 0])
    glv = sigma_csv(x)
    p = tmp_path / "gsl.csv"
    pd.DataFrame({"x1_mole": x, "T_K": T, "sigma_N_per_m": glv, "gamma_sl_N_per_m": gsl,
                  "gamma_sl_N_per_m_uncertainty": 2e-4, "source": "SYNTHETIC"}).to_csv(p, index=False)
    t = run_deviations("methanol-ethanol", measured=str(p), gravity=0.0).table
    gsv = load_substrate("polycarbonate").gamma_sv
    assert (t["gamma_sl_sim_source"] == "measured").all()
    np.testing.assert_array_equal(t["gamma_sl_sim_N_per_m"], gsl)
    # the ideal line through the measured pure ends, in mole fraction
    assert t["gamma_sl_ideal_source"].str.contains("methanol measured, ethanol measured").all()
    g_line = x * gsl[-1] + (1 - x) * gsl[0]
    l_line = x * glv[-1] + (1 - x) * glv[0]
    np.testing.assert_allclose(t["gamma_sl_ideal_N_per_m"], g_line, rtol=1e-14)

    def D(gs, gl):
        return cap_D(math.degrees(math.acos((gsv - gs) / gl)))

    np.testing.assert_allclose(t["diameter_ideal_m"], [D(a, b) for a, b in zip(g_line, l_line, strict=True)], rtol=1e-10)
    np.testing.assert_allclose(t["diameter_sim_m"], [D(a, b) for a, b in zip(gsl, glv, strict=True)], rtol=1e-10)
    # simulated: gamma_sl moved by its u at each composition
    u_sim = [abs(D(a + 2e-4, b) - D(a, b)) for a, b in zip(gsl, glv, strict=True)]
    np.testing.assert_allclose(t["diameter_sim_uncertainty_m"], u_sim, rtol=1e-6)
    # ideal: each pure end moved by its u, the two effects added in quadrature (common to all)
    up = [[D(a, b) for a, b in zip(x * (gsl[-1] + 2e-4 * (j == 0)) + (1 - x) * (gsl[0] + 2e-4 * (j == 1)),
                                  l_line, strict=True)] for j in (0, 1)]
    base = np.array([D(a, b) for a, b in zip(g_line, l_line, strict=True)])
    u_id = np.sqrt(sum((np.array(u) - base) ** 2 for u in up))
    np.testing.assert_allclose(t["diameter_ideal_uncertainty_m"], u_id, rtol=1e-6)


def test_difference_figure_says_identical_by_construction(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from mixwet.analysis import figures

    t = run_deviations("methanol-ethanol", measured=str(write_csv(tmp_path / "m.csv", D=zero_g_ideal())),
                       gravity=0.0).table
    fig = figures.fig_difference(t)
    assert any("identical by construction" in x.get_text() for x in fig.axes[0].texts)
    matplotlib.pyplot.close("all")
