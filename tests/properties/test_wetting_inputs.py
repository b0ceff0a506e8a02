"""wetting_inputs: the property layer's hand-over to mixwet.scenes.scene_from_mixture."""

import numpy as np
import pytest

from mixwet.errors import InputError
from mixwet.properties.composition import mixture_density
from mixwet.properties.interfacial import gamma_sl_neumann, young_contact_angle
from mixwet.properties.mixing import mixture_sigma
from mixwet.properties.pure import get_compound
from mixwet.properties.substrates import load_substrate
from mixwet.properties.wetting_inputs import dispersive_fraction, wetting_inputs
from mixwet.scenes import scene_from_mixture, substrate_geometry
from mixwet.wetting.substrate import Flat, Grooved

KEYS = {"surface_tension", "density", "contact_angle", "spreads", "gamma_sv", "gamma_sl",
        "substrate", "label"}


def test_scalar_contract_and_consistency():
    d = wetting_inputs("water-methanol", 0.8, 298.15, "polycarbonate")
    assert KEYS <= set(d)
    assert isinstance(d["surface_tension"], float) and isinstance(d["spreads"], bool)
    assert d["surface_tension"] == mixture_sigma("water-methanol", 0.8, 298.15)
    assert d["density"] == pytest.approx(float(mixture_density("water-methanol", 0.8, 298.15)), rel=1e-15)
    # Young with the Neumann gamma_sl reproduces the angle (identity)
    gsv = load_substrate("polycarbonate").gamma_sv
    assert d["gamma_sv"] == gsv
    assert d["gamma_sl"] == pytest.approx(gamma_sl_neumann(gsv, d["surface_tension"]), rel=1e-14)
    assert d["contact_angle"] == pytest.approx(young_contact_angle(gsv, d["gamma_sl"], d["surface_tension"]),
                                               abs=1e-10)
    assert substrate_geometry(d["substrate"]) == Flat() and "water-methanol" in d["label"] and "mole" in d["label"]


def test_pure_water_on_polycarbonate_gives_the_catalogue_angle_back():
    # gamma_sv(PC) is derived from the 82 deg water angle at 293.15 K (ACCU DYNE TEST Table 3)
    d = wetting_inputs("water", 1.0, 293.15, "polycarbonate")
    assert d["contact_angle"] == pytest.approx(82.0, abs=1e-7) and not d["spreads"]


def test_arrays_and_spreading():
    x = np.linspace(0, 1, 11)
    d = wetting_inputs("methanol-water", x, 298.15, "grooved-polycarbonate")
    assert d["contact_angle"].shape == x.shape and d["spreads"].dtype == bool
    assert np.all(np.isfinite(d["contact_angle"]))
    # methanol-rich ends spread on PC under Neumann (gamma_lv < gamma_sv): angle 0, flagged
    assert d["spreads"][-1] and d["contact_angle"][-1] == 0.0
    assert not d["spreads"][0] and d["contact_angle"][0] > 60
    assert np.all(d["contact_angle"][d["spreads"]] == 0.0)
    g = substrate_geometry(d["substrate"])
    assert isinstance(g, Grooved) and g.pitch == 1.6e-6


def test_ideal_eos_is_the_mole_fraction_line_of_pure_gamma_sl():
    T, x = 298.15, np.array([0.0, 0.3, 1.0])
    d = wetting_inputs("methanol-water", x, T, "ptfe", eos="ideal")
    gsv = load_substrate("ptfe").gamma_sv
    g1 = gamma_sl_neumann(gsv, float(get_compound("methanol").sigma(T)))
    g2 = gamma_sl_neumann(gsv, float(get_compound("water").sigma(T)))
    np.testing.assert_allclose(d["gamma_sl"], x * g1 + (1 - x) * g2, rtol=1e-13)
    # with measured pure angles: Young per pure liquid, then the line
    th = {"methanol": 60.0, "water": 110.0}
    d2 = wetting_inputs("methanol-water", 0.5, T, "ptfe", eos="ideal", pure_contact_angles=th)
    s1, s2 = float(get_compound("methanol").sigma(T)), float(get_compound("water").sigma(T))
    exp = 0.5 * (gsv - s1 * np.cos(np.radians(60))) + 0.5 * (gsv - s2 * np.cos(np.radians(110)))
    assert d2["gamma_sl"] == pytest.approx(exp, rel=1e-13)


def test_owrk_and_user_substrates():
    sub = {"name": "mine", "gamma_sv": 0.042, "gamma_sv_d": 0.037}
    d = wetting_inputs("methanol-water", 0.0, 298.15, sub, eos="owrk")
    # pure water: dispersive fraction from the bundled table
    s = d["surface_tension"]
    fd = dispersive_fraction("water")
    exp = 0.042 + s - 2 * (np.sqrt(0.037 * fd * s) + np.sqrt(0.005 * (1 - fd) * s))
    assert d["gamma_sl"] == pytest.approx(exp, rel=1e-12)
    with pytest.raises(InputError, match="gamma_sv_d"):
        wetting_inputs("methanol-water", 0.5, 298.15, "polycarbonate", eos="owrk")


def test_ternary_and_scene():
    d = wetting_inputs("water-methanol-ethanol", [[0.2, 0.3, 0.5], [0.8, 0.1, 0.1]], 298.15, "ptfe")
    assert d["contact_angle"].shape == (2,)
    sc = scene_from_mixture("water-methanol", 0.9, 298.15, "polycarbonate")
    assert not sc.spreads and 0 < sc.contact_angle < 90


@pytest.mark.parametrize("kw", [
    dict(substrate="dvd-polycarbonate"),          # no published groove depth: user must set it
    dict(substrate="nope"),
    dict(eos="bogus"),
    dict(eos="neumann", pure_contact_angles={"methanol": 10}),
    dict(eos="ideal", pure_contact_angles={"methanol": 10}),
])
def test_bad_input(kw):
    kw = {"substrate": "polycarbonate", **kw}
    sub = kw.pop("substrate")
    with pytest.raises(InputError):
        wetting_inputs("methanol-water", 0.5, 298.15, sub, **kw)


def test_unknown_depth_allowed_for_property_tables():
    d = wetting_inputs("methanol-water", 0.1, 298.15, "dvd-polycarbonate", require_geometry=False)
    assert "geometry" not in d and d["substrate"].depth is None and d["contact_angle"] > 0
    # same numbers as the flat polycarbonate row (same chemistry)
    flat = wetting_inputs("methanol-water", 0.1, 298.15, "polycarbonate")
    assert d["contact_angle"] == flat["contact_angle"]
    d2 = wetting_inputs("methanol-water", 0.1, 298.15, "dvd-polycarbonate:depth=120nm")
    assert substrate_geometry(d2["substrate"]).depth == pytest.approx(1.2e-7, rel=1e-15)
