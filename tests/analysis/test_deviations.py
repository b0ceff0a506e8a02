"""deviations(): the ideal-vs-measured pipeline, checked against independent closed forms and
the published data it reads. Synthetic "measured" diameters below are made up for the test
only (labelled SYNTHETIC) and are never bundled."""

import csv
import math

import numpy as np
import pandas as pd
import pytest

from mixwet import InputError, Scene, deviations, solve
from mixwet._paths import data_dir
from mixwet.analysis.deviations import bundled_measured_for, run_deviations
from mixwet.analysis.summary import summarize

# Vazquez, Alvarez, Navaza, J. Chem. Eng. Data 40 (1995) 611, Table 1, as bundled (read raw
# here with the csv module, independently of mixwet's loader)
REF = data_dir() / "measured" / "vazquez1995-methanol-water.csv"


def cap_diameter(V, theta_deg):
    # spherical cap of volume V and angle theta: V = pi a^3 (2 - 3c + c^3) / (3 s^3)
    t = math.radians(theta_deg)
    c, s = math.cos(t), math.sin(t)
    a = (3 * V * s**3 / (math.pi * (2 - 3 * c + c**3))) ** (1 / 3)
    return 2 * a


@pytest.fixture(scope="module")
def zero_g():
    # methanol-water without measurement: ideal vs butler, zero gravity -> the exact cap
    return run_deviations("methanol-water", [0.0, 0.05, 0.1, 0.2, 0.3], 298.15, gravity=0.0)


def test_young_and_cap_closed_forms(zero_g):
    t = zero_g.table
    for side in ("ideal", "sim"):
        glv = t[f"gamma_lv_{side}_N_per_m"].to_numpy()
        gsl = t[f"gamma_sl_{side}_N_per_m"].to_numpy()
        gsv = t["gamma_sv_N_per_m"].to_numpy()
        theta = np.degrees(np.arccos((gsv - gsl) / glv))  # Young's equation
        np.testing.assert_allclose(t[f"contact_angle_{side}_deg"], theta, rtol=1e-12)
        D = [cap_diameter(9e-9, th) for th in theta]
        # the cap tier is exact in closed form: 1e-10 covers the two different closed forms
        np.testing.assert_allclose(t[f"diameter_{side}_m"], D, rtol=1e-10)
        assert set(t[f"tier_{side}"]) == {"cap"}


def test_pure_end_has_no_deviation_and_definitions_hold(zero_g):
    t = zero_g.table
    # x = 0 is pure water: ideal line, Butler and the ideal gamma_sl line coincide there
    assert abs(t["rel_deviation_sim"].iloc[0]) < 1e-12
    # default normalisation: by the first composition (pure water here)
    Dn_i = t["diameter_ideal_m"] / t["diameter_ideal_m"].iloc[0]
    Dn_s = t["diameter_sim_m"] / t["diameter_sim_m"].iloc[0]
    np.testing.assert_allclose(t["deviation_sim"], Dn_s - Dn_i, rtol=0, atol=1e-15)
    np.testing.assert_allclose(t["rel_deviation_sim"],
                               t["diameter_sim_m"] / t["diameter_ideal_m"] - 1, atol=1e-15)
    # water + methanol is strongly non-ideal: Butler's sigma is below the ideal line, so the
    # contact angle is lower and the drop wider than the ideal one at every mixture point
    assert (t["gamma_lv_sim_N_per_m"].iloc[1:] < t["gamma_lv_ideal_N_per_m"].iloc[1:]).all()
    assert (t["rel_deviation_sim"].iloc[1:] > 0.01).all()


def test_energy_and_area_columns_are_the_solver_result(zero_g):
    t = zero_g.table
    r = zero_g.simulated[2]
    assert t["energy_sim_J"].iloc[2] == r.energy
    assert t["total_area_sim_m2"].iloc[2] == r.lv_area + r.contact_area
    direct = solve(Scene(volume=9e-9, surface_tension=t["gamma_lv_sim_N_per_m"].iloc[2],
                         contact_angle=t["contact_angle_sim_deg"].iloc[2],
                         density=t["gamma_lv_sim_N_per_m"].iloc[2] * 0 + 1.0, gravity=0.0))
    assert math.isclose(direct.base_diameter, t["diameter_sim_m"].iloc[2], rel_tol=1e-12)


def test_gravity_default_uses_axisym_and_widens_drops(zero_g):
    t = run_deviations("methanol-water", [0.0, 0.1], 298.15, tol=1e-8).table
    # Bo ~ 1 for a 9 uL aqueous drop: auto must not neglect gravity at tol 1e-8
    assert set(t["tier_sim"]) == {"axisym"}
    assert (t["diameter_sim_m"].to_numpy() > zero_g.table["diameter_sim_m"].iloc[[0, 2]].to_numpy()).all()


def test_measured_sigma_is_vazquez_table():
    t = deviations("methanol-water", T=298.15, measured="vazquez1995-methanol-water")
    with open(REF) as fh:
        rows = [r for r in csv.DictReader(fh) if r["T_K"] == "298.15"]
    x = np.array([float(r["methanol_mole_fraction_x1"]) for r in rows])
    sig = 1e-3 * np.array([float(r["sigma_mN_per_m"]) for r in rows])  # Vazquez 1995 Table 1
    np.testing.assert_allclose(t["x1"], x, rtol=0, atol=0)
    np.testing.assert_allclose(t["gamma_lv_sim_N_per_m"], sig, rtol=1e-12)
    assert t["gamma_lv_sim_source"].str.startswith("measured").all()
    assert (t["basis"] == "mole").all() and t.attrs["measured"] == "vazquez1995-methanol-water"
    # where the measured tension falls below gamma_sv the mixture spreads on polycarbonate
    spread = t["spreads_sim"].to_numpy()
    assert spread[-1] and not spread[0]
    assert np.isinf(t["diameter_sim_m"][spread]).all() and t["diameter_norm_sim"][spread].isna().all()
    assert t["note"][spread].str.contains("spreads").all() and not t["flag"][spread].any()
    # both series are normalised over the same compositions (where both drops are finite)
    ok = ~spread & ~t["spreads_ideal"].to_numpy()
    Di, Ds = t["diameter_ideal_m"][ok], t["diameter_sim_m"][ok]
    np.testing.assert_allclose(t["deviation_sim"][ok], Ds / Ds.iloc[0] - Di / Di.iloc[0], atol=1e-15)
    t = deviations("methanol-water", T=298.15, measured="vazquez1995-methanol-water", normalise="max")
    Di, Ds = t["diameter_ideal_m"][ok], t["diameter_sim_m"][ok]
    np.testing.assert_allclose(t["deviation_sim"][ok], Ds / Ds.max() - Di / Di.max(), atol=1e-15)


def test_measured_in_mass_basis_relabels_compositions():
    t = deviations("methanol-water", T=298.15, measured="vazquez1995-methanol-water", basis="mass")
    with open(REF) as fh:
        w = [float(r["methanol_mass_percent"]) / 100 for r in csv.DictReader(fh) if r["T_K"] == "298.15"]
    # the table's mole fractions are printed to 3 decimals: mass fractions agree to ~1e-3
    np.testing.assert_allclose(t["x1"], w, atol=2e-3)
    assert (t["basis"] == "mass").all()


def synthetic_measured(run, factor):
    """SYNTHETIC measured diameters: the ideal diameters times ``factor`` (test only)."""
    t = run.table
    return pd.DataFrame({"x1": t["x1"], "basis": "mole", "T_K": t["T_K"],
                         "diameter_m": t["diameter_ideal_m"] * factor,
                         "diameter_m_uncertainty": 1e-6, "source": "SYNTHETIC test data",
                         "system": "methanol-water"})


def test_measured_diameters_inverse_and_flags(zero_g):
    # pure water measured as simulated; 5 % wider elsewhere except one composition 5 % narrower:
    # an isolated sign change of the measured deviation at x = 0.1
    f = np.array([1.0, 1.05, 0.95, 1.05, 1.05])
    meas = synthetic_measured(zero_g, f)
    # normalise="none": deviations in metres (a uniform factor would cancel otherwise)
    t = deviations("methanol-water", None, 298.15, measured=meas, gravity=0.0, normalise="none")
    # the inverse is the cap's closed form here; check it against Young's gamma_sl
    for i in range(len(t)):
        D = t["diameter_measured_m"].iloc[i]
        th = t["contact_angle_footprint_deg"].iloc[i]
        assert math.isclose(cap_diameter(9e-9, th), D, rel_tol=1e-10)
        gsl = t["gamma_sv_N_per_m"].iloc[i] - t["gamma_lv_sim_N_per_m"].iloc[i] * math.cos(math.radians(th))
        assert math.isclose(t["gamma_sl_footprint_N_per_m"].iloc[i], gsl, rel_tol=1e-9)
    np.testing.assert_allclose(t["difference"], t["diameter_sim_m"] - t["diameter_measured_m"],
                               atol=1e-18)
    np.testing.assert_allclose(t["deviation_measured"], t["diameter_measured_m"] - t["diameter_ideal_m"],
                               atol=1e-18)
    assert t["flag"].tolist() == [False, False, True, False, False]
    assert "measured deviation changes sign" in t["flag_reason"].iloc[2]
    s = summarize(t)
    assert "flagged concentrations: 10 %" in s and len(s.splitlines()) <= 25
    assert t["contact_angle_footprint_uncertainty_deg"].gt(0).all()


def test_no_flags_invented_on_a_smooth_measured_set(zero_g):
    x = zero_g.table["x1"].to_numpy()
    meas = synthetic_measured(zero_g, 1 + 0.5 * x)  # smoothly wider than ideal, equal at x = 0
    t = deviations("methanol-water", None, 298.15, measured=meas, gravity=0.0, normalise="none")
    assert not t["flag"].any()
    assert "flagged concentrations: none" in summarize(t)
    # default normalisation: each series by its own first value
    meas = synthetic_measured(zero_g, np.full(len(zero_g.table), 1.05))
    t = deviations("methanol-water", None, 298.15, measured=meas, gravity=0.0)
    Dn_m = t["diameter_measured_m"] / t["diameter_measured_m"].iloc[0]
    Dn_i = t["diameter_ideal_m"] / t["diameter_ideal_m"].iloc[0]
    np.testing.assert_allclose(t["deviation_measured"], Dn_m - Dn_i, atol=1e-15)
    np.testing.assert_allclose(t["difference"], t["diameter_norm_sim"] - Dn_m, atol=1e-15)


def test_default_grid_is_the_seeds():
    t = deviations("methanol-ethanol", T=298.15, substrate="ptfe")
    assert t["percent"].tolist() == [0, 10, 12, 14, 16, 18, 19, 20, 21, 22, 24, 26, 28, 30, 40,
                                     50, 60, 70, 80, 90, 100]
    assert (t["basis"] == "mole").all() and (t["gamma_lv_sim_source"] == "model: butler").all()
    # on PTFE (gamma_sv 19.4 mN/m, catalogue) the alcohols have finite angles
    assert t["diameter_sim_m"].map(np.isfinite).all()
    rel = t["rel_deviation_sim"].to_numpy()
    # pure ends: both sides are the same pure liquid (exact up to the 1e-6 solver tolerance)
    assert abs(rel[0]) < 1e-9 and abs(rel[-1]) < 1e-9
    # methanol + ethanol is ideal in sigma within Konobeev & Lyapin 1970's u = 0.3 mN/m
    # (data/measured/konobeev1970-methanol-ethanol.csv): Butler stays within that of the ideal
    # line, so the diameters differ by well under 1 % (measured: at most 0.24 %)
    excess = (t["gamma_lv_sim_N_per_m"] - t["gamma_lv_ideal_N_per_m"]).abs()
    assert (excess < 0.3e-3).all()
    assert (np.abs(rel[1:-1]) < 5e-3).all() and (np.abs(rel[1:-1]) > 0).all()


def test_bundled_lookup():
    assert bundled_measured_for("methanol-water") == "vazquez1995-methanol-water"
    # Konobeev & Lyapin 1970 (data/measured/konobeev1970-methanol-ethanol.csv), either order
    assert bundled_measured_for("methanol-ethanol") == "konobeev1970-methanol-ethanol"
    assert bundled_measured_for("ethanol-methanol") == "konobeev1970-methanol-ethanol"
    assert bundled_measured_for("ethanol-water") == "vazquez1995-ethanol-water"
    assert bundled_measured_for("ethanol-methanol-water") is None


@pytest.mark.parametrize("kw,param", [
    (dict(models="butler"), "models"),
    (dict(normalise="median"), "normalise"),
    (dict(T=310.0, measured="vazquez1995-methanol-water"), "T"),
    (dict(concentrations=[0.5], measured="vazquez1995-methanol-water"), "concentrations"),
    (dict(concentrations=[1.5]), "concentrations"),
    (dict(surface="rough"), "surface"),
])
def test_bad_input_names_the_parameter(kw, param):
    kw = {"T": 298.15, **kw}
    with pytest.raises(InputError) as e:
        deviations("methanol-water", **kw)
    assert e.value.parameter == param


def test_measured_contact_angles_and_gamma_sl():
    # SYNTHETIC measured angles / gamma_sl (test only): gamma_sl must follow Young's equation
    x = [0.0, 0.1, 0.2]
    meas = pd.DataFrame({"x1": x, "basis": "mole", "T_K": 298.15, "contact_angle_deg": [80, 60, 40],
                         "source": "SYNTHETIC", "system": "methanol-water"})
    t = deviations("methanol-water", None, 298.15, measured=meas, gravity=0.0)
    g = t["gamma_sv_N_per_m"] - t["gamma_lv_sim_N_per_m"] * np.cos(np.radians([80, 60, 40]))
    np.testing.assert_allclose(t["gamma_sl_sim_N_per_m"], g, rtol=1e-12)
    np.testing.assert_allclose(t["contact_angle_sim_deg"], [80, 60, 40], rtol=1e-12)
    assert (t["gamma_sl_sim_source"] == "Young: measured contact angle").all()
    assert (t["gamma_lv_sim_source"] == "model: butler").all()  # no sigma measured: the model
    meas = meas.drop(columns="contact_angle_deg").assign(gamma_sl_N_per_m=[0.02, 0.01, 0.005])
    t = deviations("methanol-water", None, 298.15, measured=meas, gravity=0.0)
    np.testing.assert_array_equal(t["gamma_sl_sim_N_per_m"], [0.02, 0.01, 0.005])


def test_a_measured_angle_is_the_drops_angle_to_the_bit():
    """Where gamma_sl comes from a measured angle, the simulated drop (and at a pure end the
    ideal one) takes that angle itself, not its round trip through gamma_sl, which moves it
    by an ulp for some angles (then a grooved footprint inverse's drop at its answer would be
    solved again instead of reused). SYNTHETIC angles (test only), 21 compositions."""
    x = np.linspace(0.0, 1.0, 21)
    th = np.linspace(71.3, 40.7, 21) + 1e-3 * np.sin(np.arange(21))
    meas = pd.DataFrame({"x1": x, "basis": "mole", "T_K": 298.15, "contact_angle_deg": th,
                         "source": "SYNTHETIC", "system": "methanol-water"})
    t = deviations("methanol-water", None, 298.15, measured=meas, gravity=0.0)
    np.testing.assert_array_equal(t["contact_angle_sim_deg"], th)
    ideal = t["contact_angle_ideal_deg"].to_numpy()
    assert ideal[0] == th[0] and ideal[-1] == th[-1]


def test_sigma_uncertainty_enables_the_k_sigma_test():
    from mixwet.io.measured import load_measured

    # an ASSUMED standard uncertainty of 0.1 mN/m on Vazquez's tensions (test only)
    m = load_measured("vazquez1995-methanol-water").assign(sigma_N_per_m_uncertainty=1e-4)
    t = deviations("methanol-water", None, 298.15, measured=m, gravity=0.0)
    assert t.attrs["anomaly_tests"]["deviation_sim"] == "sign and smooth-fit"
    # propagated spread: |D(sigma + u) - D(sigma)| with gamma_sl re-derived by the EOS; check
    # one point against the zero-gravity cap computed here from the tensions
    from mixwet.properties.interfacial import gamma_sl_neumann

    i = 3
    s, gsv = t["gamma_lv_sim_N_per_m"].iloc[i], t["gamma_sv_N_per_m"].iloc[i]
    th = math.degrees(math.acos((gsv - gamma_sl_neumann(gsv, s + 1e-4)) / (s + 1e-4)))
    assert math.isclose(t["diameter_sim_uncertainty_m"].iloc[i],
                        abs(cap_diameter(9e-9, th) - t["diameter_sim_m"].iloc[i]), rel_tol=1e-8)


def test_user_csv_end_to_end(tmp_path):
    from mixwet.cli import main

    # SYNTHETIC user file (test only): mass-percent composition, diameters in mm
    p = tmp_path / "mine.csv"
    p.write_text("x1_mass_percent,T_C,sigma_mN_per_m,diameter_mm,diameter_mm_uncertainty,source\n"
                 "0,25,72.0,4.0,0.05,SYNTHETIC\n10,25,60.0,4.3,0.05,SYNTHETIC\n"
                 "20,25,52.0,4.6,0.05,SYNTHETIC\n")
    t = deviations("methanol-water", None, 298.15, measured=str(p), basis="mass")
    np.testing.assert_allclose(t["x1"], [0.0, 0.1, 0.2], atol=1e-12)
    np.testing.assert_allclose(t["diameter_measured_m"], [4.0e-3, 4.3e-3, 4.6e-3], rtol=1e-12)
    assert t["contact_angle_footprint_deg"].between(0, 180).all()
    out = tmp_path / "out"
    assert main(["deviations", "--measured", str(p), "--basis", "mass", "--out", str(out),
                 "--quiet", "--no-figures"]) == 0
    assert "difference" in pd.read_csv(out / "deviations.csv")


def test_unconverged_point_is_named_in_table_and_summary(monkeypatch):
    import mixwet.wetting.solve as S
    from mixwet.errors import ConvergenceError

    real = S.solve

    def flaky(scene, method="auto", tol=1e-6, **kw):
        if 74.0 < scene.contact_angle < 77.0:  # the ideal drop at 20 % methanol (~76 deg)
            raise ConvergenceError("test-injected failure", 9, 2e-3)
        return real(scene, method=method, tol=tol, **kw)

    monkeypatch.setattr(S, "solve", flaky)
    t = deviations("methanol-water", [0.0, 0.1, 0.2, 0.3], 298.15)
    bad = ~t["converged_ideal"]
    assert t["percent"][bad].tolist() == [20.0]
    assert "test-injected failure" in t["note"][bad].iloc[0]
    assert np.isnan(t["diameter_ideal_m"][bad]).all() and np.isnan(t["deviation_sim"][bad]).all()
    assert "unconverged points: 20 %" in summarize(t)


def test_local_parallel_equals_serial():
    a = deviations("methanol-water", [0.0, 0.1, 0.2], 298.15, scheduler="serial")
    b = deviations("methanol-water", [0.0, 0.1, 0.2], 298.15, scheduler="local", workers=2)
    pd.testing.assert_frame_equal(a, b, check_exact=True)


def test_measured_volumes_are_used_per_row(tmp_path):
    # SYNTHETIC user file (test only) with a drop volume per row
    p = tmp_path / "vols.csv"
    p.write_text("x1_mole,T_K,diameter_mm,volume_uL,source\n"
                 "0.0,298.15,3.0,5,SYNTHETIC\n0.1,298.15,3.6,9,SYNTHETIC\n0.2,298.15,4.2,12,SYNTHETIC\n")
    t = deviations("methanol-water", None, 298.15, measured=str(p), gravity=0.0)
    np.testing.assert_allclose(t["volume_m3"], [5e-9, 9e-9, 12e-9], rtol=1e-12)
    for i, V in enumerate([5e-9, 9e-9, 12e-9]):
        assert math.isclose(cap_diameter(V, t["contact_angle_footprint_deg"].iloc[i]),
                            t["diameter_measured_m"].iloc[i], rel_tol=1e-10)
        assert math.isclose(cap_diameter(V, t["contact_angle_ideal_deg"].iloc[i]),
                            t["diameter_ideal_m"].iloc[i], rel_tol=1e-10)
    assert "5-12 uL (measured)" in summarize(t)


def test_unsolvable_point_is_a_note_not_a_crash(monkeypatch):
    import mixwet.wetting.solve as S
    from mixwet.errors import MixwetError

    real = S.solve

    def picky(scene, method="auto", tol=1e-6, **kw):
        if scene.contact_angle < 45.0:  # e.g. the grooved model refusing a Wenzel-wetting scene
            raise MixwetError("test-injected: this tier cannot treat the scene")
        return real(scene, method=method, tol=tol, **kw)

    monkeypatch.setattr(S, "solve", picky)
    t = deviations("methanol-water", [0.0, 0.1, 0.2], 298.15)
    assert t["note"].iloc[2].startswith("simulated drop not solved: test-injected")
    assert not t["converged_sim"].iloc[2] and t["converged_sim"].iloc[0]
    with pytest.raises(InputError):  # options are still checked up front
        deviations("methanol-water", [0.0, 0.1], 298.15, method="fem")


def test_contact_angle_uncertainty_propagates():
    # SYNTHETIC angles with a 1 deg standard uncertainty (test only); zero gravity: the cap
    meas = pd.DataFrame({"x1": [0.0, 0.1, 0.2], "basis": "mole", "T_K": 298.15,
                         "contact_angle_deg": [80.0, 60.0, 40.0], "contact_angle_deg_uncertainty": 1.0,
                         "sigma_N_per_m": [0.072, 0.050, 0.040], "sigma_N_per_m_uncertainty": 1e-4,
                         "source": "SYNTHETIC", "system": "methanol-water"})
    t = deviations("methanol-water", None, 298.15, measured=meas, gravity=0.0)
    # without gravity the diameter depends on the angle only, and the measured angle stays put
    # when gamma_lv moves: the spread is the angle's alone
    want = [abs(cap_diameter(9e-9, th + 1.0) - cap_diameter(9e-9, th)) for th in (80, 60, 40)]
    np.testing.assert_allclose(t["diameter_sim_uncertainty_m"], want, rtol=1e-9)
    assert (t["contact_angle_sim_uncertainty_deg"] == 1.0).all()
    np.testing.assert_allclose(t["contact_angle_sim_deg"], [80, 60, 40], rtol=1e-12)


def test_reversed_system_order_uses_the_same_measurements():
    # Vazquez 1995 is tabulated as methanol(1)+water(2); asking for water-methanol must find the
    # same set and convert the compositions (x_water = 1 - x_methanol in mole fraction).
    from mixwet.analysis.deviation_inputs import measured_at

    assert bundled_measured_for("water-methanol") == "vazquez1995-methanol-water"
    fwd = measured_at("vazquez1995-methanol-water", "methanol-water", 298.15, "mole")
    rev = measured_at("vazquez1995-methanol-water", "water-methanol", 298.15, "mole")
    assert np.allclose(rev["x1"].to_numpy(), 1.0 - fwd["x1"].to_numpy()[::-1], rtol=0, atol=1e-12)
    assert np.array_equal(rev["sigma_N_per_m"].to_numpy(), fwd["sigma_N_per_m"].to_numpy()[::-1])


def test_failed_perturbed_solve_is_a_note_not_a_bare_nan(monkeypatch):
    import mixwet.wetting.solve as S
    from mixwet.errors import ConvergenceError

    real = S.solve

    def picky(scene, method="auto", tol=1e-6, **kw):
        if abs(scene.contact_angle - 61.0) < 1e-9:  # the 60 deg point moved by its 1 deg u
            raise ConvergenceError("test-injected", 1, 1.0)
        return real(scene, method=method, tol=tol, **kw)

    monkeypatch.setattr(S, "solve", picky)
    # SYNTHETIC angles with a 1 deg standard uncertainty (test only)
    meas = pd.DataFrame({"x1": [0.0, 0.1, 0.2], "basis": "mole", "T_K": 298.15,
                         "contact_angle_deg": [80.0, 60.0, 40.0], "contact_angle_deg_uncertainty": 1.0,
                         "source": "SYNTHETIC", "system": "methanol-water"})
    t = deviations("methanol-water", None, 298.15, measured=meas, gravity=0.0)
    u = t["diameter_sim_uncertainty_m"].to_numpy()
    assert np.isnan(u[1]) and np.isfinite(u[[0, 2]]).all()
    assert "sim diameter uncertainty not propagated" in t["note"].iloc[1]
