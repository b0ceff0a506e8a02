"""The substrate catalogue and user-defined substrates."""

import csv

import pytest

from mixwet._paths import data_dir
from mixwet.errors import InputError
from mixwet.properties.interfacial import gamma_sl_neumann, young_contact_angle
from mixwet.properties.pure import get_compound
from mixwet.properties.substrates import Substrate, catalogue_names, load_substrate
from mixwet.scenes import substrate_geometry
from mixwet.wetting.substrate import Flat, Grooved


def test_every_catalogue_row_has_source_and_confidence():
    with (data_dir() / "substrates.csv").open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert {r["name"] for r in rows} >= {"polycarbonate", "grooved-polycarbonate", "dvd-polycarbonate"}
    for r in rows:
        assert r["source"].strip() and r["confidence"].strip()


def test_polycarbonate_gamma_sv_reproduces_the_published_water_angle():
    # catalogue: water angle 82 deg on PC (ACCU DYNE TEST Table 3); gamma_sv is derived so that
    # Neumann's EOS with IAPWS water at 293.15 K gives back 82 deg (bisection to 1e-14 N/m)
    s = load_substrate("polycarbonate")
    glv = float(get_compound("water").sigma(293.15))
    assert young_contact_angle(s.gamma_sv, gamma_sl_neumann(s.gamma_sv, glv), glv) == pytest.approx(82.0, abs=1e-7)
    assert isinstance(substrate_geometry(s), Flat)
    assert "Neumann" in s.gamma_sv_basis


def test_cd_and_dvd_geometry():
    cd = load_substrate("grooved-polycarbonate")
    g = substrate_geometry(cd)
    # CD pitch 1.6 um (what-when-how / itwissen), CD-R groove depth 0.200 um (itwissen.info)
    assert isinstance(g, Grooved) and g.pitch == 1.6e-6 and g.depth == 2.0e-7
    assert load_substrate("cd").name == "grooved-polycarbonate"
    dvd = load_substrate("dvd-polycarbonate")
    assert dvd.pitch == 7.4e-7            # DVD track pitch 0.74 um
    assert dvd.depth is None              # no published groove depth found: the user must set it
    with pytest.raises(InputError, match="depth"):
        dvd.require_depth()
    with pytest.raises(InputError, match="depth"):
        substrate_geometry(dvd)
    g2 = substrate_geometry(load_substrate("dvd-polycarbonate", depth=1.2e-7))
    assert isinstance(g2, Grooved) and g2.depth == 1.2e-7 and g2.pitch == 7.4e-7


def test_user_defined_substrates():
    s = load_substrate({"name": "glass", "gamma_sv": 0.060})
    assert s.gamma_sv == 0.060 and s.gamma_sv_d is None and isinstance(substrate_geometry(s), Flat)
    s = load_substrate({"name": "mine", "gamma_sv": 0.042, "gamma_sv_d": 0.037})
    assert s.gamma_sv_p == pytest.approx(0.005, abs=1e-15)
    s = load_substrate({"name": "etched", "water_contact_angle_deg": 82.0, "geometry": "grooved",
                        "pitch": 2e-6, "depth": 3e-7, "profile": "rectangular", "ridge_width": 1e-6})
    assert s.gamma_sv == pytest.approx(load_substrate("polycarbonate").gamma_sv, rel=1e-12)
    assert substrate_geometry(s) == Grooved(2e-6, 3e-7, "rectangular", 1e-6)
    s = load_substrate({"name": "g", "gamma_sv": 0.03, "geometry": Grooved(1e-6, 1e-7)})
    assert substrate_geometry(s) == Grooved(1e-6, 1e-7)
    over = load_substrate("polycarbonate", gamma_sv=0.040)
    assert over.gamma_sv == 0.040 and over.gamma_sv_basis == "given"
    assert isinstance(over, Substrate) and load_substrate(over) == over


@pytest.mark.parametrize("bad", [
    "unobtainium", 42, {"name": "x"}, {"name": "x", "gamma_sv": -0.01},
    {"name": "x", "gamma_sv": 0.03, "colour": "red"},
    {"name": "x", "gamma_sv": 0.03, "gamma_sv_d": 0.05},
    {"name": "x", "gamma_sv": 0.03, "geometry": "grooved"},
    {"name": "x", "gamma_sv": 0.03, "geometry": "wavy"},
])
def test_bad_substrates(bad):
    with pytest.raises(InputError):
        load_substrate(bad)


def test_catalogue_names():
    assert "ptfe" in catalogue_names()


def test_string_overrides_with_units():
    s = load_substrate("dvd-polycarbonate:depth=120nm,profile=rectangular")
    assert s.depth == pytest.approx(1.2e-7, rel=1e-15) and s.profile == "rectangular"
    s = load_substrate("polycarbonate:gamma_sv=42mN/m")
    assert s.gamma_sv == pytest.approx(0.042, rel=1e-15) and s.gamma_sv_basis == "given"
    s = load_substrate("cd:pitch=1.5um")
    assert s.pitch == pytest.approx(1.5e-6, rel=1e-15) and s.depth == 2.0e-7
    for bad in ("dvd-polycarbonate:depth", "dvd-polycarbonate:colour=red", "dvd-polycarbonate:depth=abc"):
        with pytest.raises(InputError):
            load_substrate(bad)
