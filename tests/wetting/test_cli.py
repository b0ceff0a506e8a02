"""CLI: mixwet drop / mixwet angle (in-process through mixwet.cli.main)."""

import json
import math

import pytest

from mixwet.cli import main
from mixwet.wetting.axisym import solve_axisym
from mixwet.wetting.cap import cap_geometry
from mixwet.wetting.scene import Scene


def _json(capsys, argv):
    rc = main(argv)
    out = capsys.readouterr().out
    return rc, json.loads(out)


def test_drop_json_fields_and_values(capsys):
    rc, d = _json(capsys, ["drop", "--volume", "1e-9", "--surface-tension", "0.022",
                           "--contact-angle", "30", "--density", "790", "--gravity", "9.81",
                           "--method", "auto", "--tol", "1e-6", "--format", "json"])
    assert rc == 0
    for k in ("base_diameter_m", "height_m", "energy_J", "volume_m3", "contact_area_m2",
              "lv_area_m2", "tier", "converged", "error_estimate", "solve_seconds"):
        assert k in d
    ref = solve_axisym(Scene(1e-9, 0.022, 30.0, density=790.0, gravity=9.81), tol=1e-10)
    assert d["tier"] == "axisym" and d["converged"] is True
    assert d["base_diameter_m"] == pytest.approx(ref.base_diameter, rel=1e-6)


def test_drop_units_and_cap(capsys):
    rc, d = _json(capsys, ["drop", "--volume", "9 µL", "--surface-tension", "22 mN/m",
                           "--contact-angle", "45", "--format", "json"])
    assert rc == 0 and d["tier"] == "cap"
    assert d["base_diameter_m"] == pytest.approx(float(cap_geometry(9e-9, 45.0)["base_diameter"]),
                                                 rel=1e-14)


def test_drop_profile_csv(tmp_path, capsys):
    out = tmp_path / "p.csv"
    rc = main(["drop", "--volume", "9uL", "--surface-tension", "0.0219", "--contact-angle", "30",
               "--density", "785", "--profile", str(out)])
    capsys.readouterr()
    assert rc == 0
    lines = out.read_text().splitlines()
    assert lines[0] == "r_m,z_m" and len(lines) == 202
    r0, z0 = map(float, lines[1].split(","))
    assert z0 == 0.0 and r0 > 0


@pytest.mark.parametrize("argv,needle", [
    (["drop", "--volume", "9xL", "--surface-tension", "0.02", "--contact-angle", "30"], "--volume"),
    (["drop", "--volume", "9uL", "--surface-tension", "0.02", "--contact-angle", "190"], "contact_angle"),
    (["drop", "--volume", "9uL", "--contact-angle", "30"], "--surface-tension"),
    (["drop", "--volume", "9uL", "--surface-tension", "0.02", "--contact-angle", "30",
      "--method", "magic"], "method"),
    (["angle", "--volume", "9uL", "--surface-tension", "0.0219", "--density", "785",
      "--diameter", "0.1mm"], "diameter"),
])
def test_bad_input_one_line_exit_2(argv, needle, capsys):
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and needle in err and "Traceback" not in err


def test_angle_round_trip(capsys):
    D = solve_axisym(Scene(9e-9, 0.0219, 40.0, density=785.0), tol=1e-11).base_diameter
    rc, d = _json(capsys, ["angle", "--diameter", repr(D), "--volume", "9uL",
                           "--surface-tension", "0.0219", "--density", "785", "--format", "json"])
    assert rc == 0 and d["tier"] == "axisym"
    assert d["contact_angle_deg"] == pytest.approx(40.0, rel=1e-10)


def test_angle_table_with_gamma_sv(capsys):
    rc = main(["angle", "--diameter", "5.2mm", "--volume", "9uL", "--surface-tension", "0.0219",
               "--gamma-sv", "0.04"])
    out = capsys.readouterr().out
    assert rc == 0 and "gamma_sl" in out and "contact angle" in out


def test_drop_from_mixture(capsys):
    rc, d = _json(capsys, ["drop", "--volume", "9uL", "--system", "methanol-ethanol", "--x", "0.21",
                           "--T", "298.15", "--substrate", "polycarbonate", "--format", "json"])
    assert rc == 0
    if d["spreads"]:  # complete wetting: finite JSON (null for inf), height 0
        assert d["tier"] == "none" and d["base_diameter_m"] is None and d["height_m"] == 0.0
    else:
        assert math.isfinite(d["base_diameter_m"])


def test_cap_with_gravity_is_not_converged_exit_1(capsys):
    rc, d = _json(capsys, ["drop", "--volume", "9uL", "--surface-tension", "0.0219",
                           "--contact-angle", "30", "--density", "785", "--method", "cap",
                           "--format", "json"])
    assert rc == 1 and d["converged"] is False and d["error_estimate"] > 1e-2


def test_explicit_numbers_with_grooved_substrate_go_to_mesh(monkeypatch, capsys):
    import sys
    import types

    seen = []

    def fake(scene, tol, **options):
        seen.append(scene.substrate)
        from mixwet.wetting.cap import solve_cap

        return solve_cap(scene.replace(substrate=type(scene.substrate)(pitch=1e-6, depth=0.0))
                         ).replace(tier="mesh")

    mod = types.ModuleType("mixwet.wetting.mesh")
    mod.solve_mesh = fake
    monkeypatch.setitem(sys.modules, "mixwet.wetting.mesh", mod)
    rc, d = _json(capsys, ["drop", "--volume", "1uL", "--surface-tension", "0.022",
                           "--contact-angle", "30", "--substrate", "grooved-polycarbonate",
                           "--format", "json"])
    assert rc == 0 and d["tier"] == "mesh" and not seen[0].axisymmetric


# mixwet angle on grooved substrates: never the flat answer
_SEED = ["--volume", "9uL", "--surface-tension", "0.0219", "--density", "785"]


@pytest.mark.parametrize("argv,needle", [
    # the command: it answered 38.75 deg, tier axisym (the grooves ignored)
    (["angle", "--diameter", "5.2mm", *_SEED, "--substrate", "grooved-polycarbonate"],
     "--diameter-parallel and/or --diameter-perpendicular"),
    (["angle", "--diameter", "5.2mm", *_SEED, "--substrate", "grooved-polycarbonate",
      "--format", "json"], "--diameter ="),
    (["angle", *_SEED, "--substrate", "grooved-polycarbonate"], "--diameter-parallel"),
    (["angle", "--diameter-parallel", "5.2mm", *_SEED], "grooved or striped --substrate"),
    (["angle", "--diameter-perpendicular", "5.2mm", *_SEED, "--substrate", "polycarbonate"],
     "--diameter-perpendicular"),
])
def test_angle_grooved_refusals_one_line_exit_2(argv, needle, capsys):
    rc = main(argv)
    cap = capsys.readouterr()
    assert rc == 2 and cap.out == ""          # no answer at all, flat or otherwise
    assert cap.err.count("\n") == 1 and needle in cap.err and "Traceback" not in cap.err


@pytest.mark.slow
def test_angle_grooved_round_trip_json(capsys):
    # an explicit sinusoidal groove (pitch 250 um, depth 12.5 um: ~18 grooves under the drop)
    # through the catalogue's override syntax; the reference is the forward solve at 60 deg
    import warnings

    from mixwet import solve
    from mixwet.scenes import substrate_geometry

    spec = "dvd-polycarbonate:pitch=250um,depth=12.5um"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        f = solve(Scene(9e-9, 0.0219, 60.0, density=785.0,
                        substrate=substrate_geometry(spec)))
    rc, d = _json(capsys, ["angle", "--diameter-parallel", repr(f.base_diameter_parallel),
                           "--diameter-perpendicular", repr(f.base_diameter_perpendicular),
                           *_SEED, "--substrate", spec, "--format", "json"])
    assert rc == 0 and d["tier"] == "mesh" and d["regime"] == "explicit, wenzel"
    assert abs(d["contact_angle_deg"] - 60.0) <= d["contact_angle_error_deg"]
