"""solve / solve_many: dispatch, batch, spreading, bad input."""

import math

import numpy as np
import pytest

from mixwet.errors import InputError, MixwetError
from mixwet.scenes import scene_from_mixture
from mixwet.wetting.cap import cap_geometry
from mixwet.wetting.scene import Scene
from mixwet.wetting.solve import solve, solve_many
from mixwet.wetting.substrate import Grooved


def test_auto_without_gravity_is_cap():
    r = solve(Scene(volume=1e-9, surface_tension=0.07, contact_angle=60.0, density=1000.0,
                    gravity=0.0))
    assert r.tier == "cap" and "no gravity" in r.reason and r.converged


def test_spreads_result():
    s = Scene(volume=9e-9, surface_tension=0.022, gamma_sv=0.05, gamma_sl=0.01)
    assert s.spreads
    for method in ("auto", "cap", "axisym"):
        r = solve(s, method=method)
        assert r.spreads and r.tier == "none" and r.converged
        assert r.base_diameter == math.inf and r.height == 0.0
        nums = [v for k, v in r.to_dict().items() if k.endswith(("_m", "_m2", "_m3", "_J", "_Pa"))]
        assert not any(math.isnan(v) for v in nums)


def test_batch_scene_cap_dataframe():
    th = np.linspace(10, 170, 9)
    df = solve(Scene(volume=1e-9, surface_tension=0.02, contact_angle=th), method="cap")
    assert len(df) == 9
    np.testing.assert_array_equal(df["base_diameter_m"], cap_geometry(1e-9, th)["base_diameter"])
    assert (df["tier"] == "cap").all()


def test_solve_many_rows_and_labels():
    scenes = [Scene(1e-9, 0.02, 40.0, label="a"), Scene(2e-9, 0.02, 40.0, label="b")]
    df = solve_many(scenes, method="cap")
    assert list(df["label"]) == ["a", "b"]
    assert df["volume_m3"].iloc[1] == pytest.approx(2e-9, rel=1e-14)


@pytest.mark.parametrize("kw,param", [(dict(method="spline"), "method"), (dict(tol=0.0), "tol"),
                                      (dict(tol=2.0), "tol"), (dict(tol=float("nan")), "tol")])
def test_bad_solve_arguments(kw, param):
    with pytest.raises(InputError) as e:
        solve(Scene(1e-9, 0.02, 40.0), **kw)
    assert param in str(e.value)


def test_cap_on_grooved_substrate_refused():
    s = Scene(1e-9, 0.02, 40.0, substrate=Grooved(pitch=1e-5, depth=1e-6))
    with pytest.raises(InputError, match="method"):
        solve(s, method="cap")


def _fake_mesh(monkeypatch, fn):
    import sys
    import types

    mod = types.ModuleType("mixwet.wetting.mesh")
    mod.solve_mesh = fn
    monkeypatch.setitem(sys.modules, "mixwet.wetting.mesh", mod)


def test_auto_dispatches_non_axisymmetric_to_mesh(monkeypatch):
    calls = []

    def fake(scene, tol, **options):
        calls.append((tol, options))
        from mixwet.wetting.cap import solve_cap

        return solve_cap(scene.replace(substrate=scene.substrate.__class__(pitch=1e-5, depth=0.0))
                         ).replace(tier="mesh")

    _fake_mesh(monkeypatch, fake)
    s = Scene(1e-9, 0.02, 40.0, substrate=Grooved(pitch=1e-5, depth=1e-6))
    r = solve(s, tol=1e-3, rings=8)
    assert r.tier == "mesh" and "axial symmetry" in r.reason
    assert calls == [(1e-3, {"rings": 8})]


def test_mesh_not_implemented_is_a_mixwet_error(monkeypatch):
    def fake(scene, tol, **options):
        raise NotImplementedError("striped substrates")

    _fake_mesh(monkeypatch, fake)
    s = Scene(1e-9, 0.02, 40.0, substrate=Grooved(pitch=1e-5, depth=1e-6))
    with pytest.raises(MixwetError, match="mesh tier"):
        solve(s, method="mesh")


# --- auto: the error of neglecting gravity is estimated, not a Bond threshold ---------------
from mixwet.wetting.axisym import gravity_effect, solve_axisym  # noqa: E402
from mixwet.wetting.cap import solve_cap  # noqa: E402


def _true_cap_error(s):
    ax = solve_axisym(s, tol=1e-11)
    cap = solve_cap(s)
    return max(abs(getattr(cap, k) / getattr(ax, k) - 1) for k in ("base_diameter", "height", "lv_area"))


@pytest.mark.parametrize("theta", [10.0, 90.0, 150.0])
def test_first_order_gravity_estimate(theta):
    # regular perturbation: at Bo = 1e-3 the first-order estimate is within 1 % of the full
    # solutions' difference (second-order term ~ Bo relative)
    s = Scene(1.0, 1.0, theta, density=1e-3, gravity=1.0)
    assert gravity_effect(theta, 1e-3, 1e-12)["max"] == pytest.approx(_true_cap_error(s), rel=1e-2)


def test_auto_keeps_gravity_for_the_seed_drop():
    # seed paper: 9 uL alcohol drop; ethanol gamma 0.0219 N/m, rho 785 kg/m^3 (Bo ~ 1.5)
    s = Scene(9e-9, 0.0219, 30.0, density=785.0)
    r = solve(s, tol=1e-6)
    assert r.tier == "axisym" and "gravity" in r.reason
    cap = solve_cap(s)
    assert abs(cap.base_diameter / r.base_diameter - 1) > 0.03   # 4.1 % (README)


@pytest.mark.parametrize("tol", [1e-2, 1e-4, 1e-7])
def test_auto_cap_only_when_within_tol(tol):
    for theta in (2.0, 60.0, 170.0):
        for V in (1e-15, 1e-12, 1e-9):
            s = Scene(V, 0.072, theta, density=1000.0)
            r = solve(s, tol=tol)
            err = _true_cap_error(s)
            if r.tier == "cap":
                assert err <= tol and r.error_estimate >= err * 0.9
            else:
                assert r.tier == "axisym" and err >= tol / 100  # never an absurdly needless axisym


def test_auto_picks_cap_for_a_small_drop_at_loose_tol():
    s = Scene(1e-12, 0.072, 60.0, density=1000.0)  # 1 pL water, Bo = 1.4e-3
    assert solve(s, tol=1e-2).tier == "cap"
    assert solve(s, tol=1e-8).tier == "axisym"


def test_from_mixture_scalar_and_array():
    s = scene_from_mixture("water-methanol", 0.9, 298.15, "polycarbonate", 9e-9)
    r = solve(s, tol=1e-6)
    assert r.converged and (r.spreads or r.base_diameter > 0)
    arr = scene_from_mixture("water-methanol", np.array([0.9, 1.0]), 298.15, "polycarbonate", 9e-9)
    df = solve(arr, tol=1e-6)
    assert len(df) == 2 and df["converged"].all()


def test_result_repr_is_short():
    r = solve(Scene(1e-9, 0.02, 40.0, density=800.0), tol=1e-6)
    assert len(repr(r)) < 1500 and "profile" not in repr(r)


def test_requested_cap_with_gravity_reports_its_error():
    s = Scene(9e-9, 0.0219, 30.0, density=785.0)
    r = solve(s, method="cap", tol=1e-6)
    assert r.tier == "cap" and not r.converged and r.error_estimate > 1e-2
    tiny = Scene(1e-15, 0.072, 60.0, density=1000.0)  # Bo 1.4e-5: effect ~1e-6
    r = solve(tiny, method="cap", tol=1e-4)
    assert r.converged and r.error_estimate < 1e-5


def test_batch_spreading_and_gravity_scenes():
    s = Scene(np.array([1e-9, 2e-9]), 0.02, np.array([0.0, 0.0]), spreads=True)
    for method in ("auto", "cap", "axisym"):
        df = solve(s, method=method)
        assert (df["tier"] == "none").all() and df["spreads"].all()
        assert list(df["volume_m3"]) == [1e-9, 2e-9]
    g = Scene(np.array([1e-9, 2e-9]), 0.02, 30.0, density=800.0)
    cap = solve(g, method="cap", tol=1e-6)
    assert np.all(np.isfinite(cap["error_estimate"])) and not cap["converged"].any()
    auto = solve(g, tol=1e-6)
    assert (auto["tier"] == "axisym").all()
    nog = solve(Scene(np.array([1e-9, 2e-9]), 0.02, 30.0), tol=1e-6)
    assert set(nog.columns) >= set(solve(Scene(1e-9, 0.02, 30.0)).to_dict())


def test_default_tol_is_per_tier():
    # tol=None: 1e-6 for the exact tiers, 1e-3 where the mesh tier solves (which cannot reach
    # 1e-6 within its finest mesh); an explicit tol is used as given.
    from mixwet.wetting.solve import DEFAULT_TOL, MESH_DEFAULT_TOL, _check_tol
    from mixwet.wetting.substrate import Striped

    flat = Scene(volume=1e-9, surface_tension=0.07, contact_angle=60.0, density=1000.0)
    striped = flat.replace(substrate=Striped(period=4e-4, width=2e-4, contact_angle=80.0))
    assert _check_tol(None, flat, "auto") == DEFAULT_TOL == 1e-6
    assert _check_tol(None, striped, "auto") == MESH_DEFAULT_TOL == 1e-3
    assert _check_tol(None, flat, "mesh") == MESH_DEFAULT_TOL
    assert _check_tol(1e-4, striped, "auto") == 1e-4
    r = solve(striped)
    assert r.tier == "mesh" and r.converged and r.error_estimate <= MESH_DEFAULT_TOL
