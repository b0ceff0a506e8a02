"""The mesh tier's named objects: MeshProblem (built by a substrate model), MeshLevel (one
resolution solved), the level loop, and auto's fallback as a decision of the groove
dispatcher (docs/architecture.md)."""

import numpy as np
import pytest

from mixwet.errors import ConvergenceError, InputError
from mixwet.wetting.mesh import MeshLevel, MeshProblem, solver
from mixwet.wetting.mesh.levels import solve_level, solve_problem
from mixwet.wetting.mesh.substrates.chemical import chemical_problem
from mixwet.wetting.scene import Scene
from mixwet.wetting.substrate import Grooved, Striped


def _unit(theta, sub=None, bond=0.0):
    kw = {} if sub is None else {"substrate": sub}
    return Scene(volume=1.0, surface_tension=1.0, contact_angle=theta, density=bond,
                 gravity=1.0, **kw)


@pytest.mark.parametrize("sc", [_unit(60.0, bond=1.0),
                                _unit(60.0, Striped(period=2.0, width=1.0, contact_angle=30.0))])
def test_solve_mesh_is_its_substrate_problem_solved(sc):
    # solve_mesh only validates, picks Newton's stopping gradient for the tol and dispatches:
    # the same problem through the level loop gives the same numbers bit for bit
    # (deterministic code path, same inputs)
    a = solver.solve_mesh(sc, tol=1e-3)
    b = solve_problem(chemical_problem(sc, gtol=solver.newton_gtol(1e-3)), 1e-3)
    for k in ("base_diameter_parallel", "base_diameter_perpendicular", "height", "energy",
              "pressure", "error_estimate", "contact_angle_parallel"):
        assert getattr(a, k) == getattr(b, k), k
    assert a.extra["levels"] == b.extra["levels"]


def test_a_level_is_one_resolution_solved():
    pb = chemical_problem(_unit(60.0)).started("cap")
    lv = solve_level(pb, 8)
    assert isinstance(lv, MeshLevel) and lv.rings == 8
    # hexagonal ring mesh: 1 + 3 n (n + 1) vertices, 6 n on the contact line
    assert len(lv.X) == 1 + 3 * 8 * 9 and len(lv.line) == 48
    assert lv.self_similar and not lv.maintenance["rebuilt"]
    # the minimiser holds the volume exactly (Newton-KKT at V = 1, to round-off)
    assert abs(lv.values["volume"] - 1.0) < 1e-10
    assert lv.newton["residual"] <= pb.gtol and lv.quality["inverted"] == 0
    # a finer level seeded from it costs no more factorisations than one from the cap (the
    # chord steps that follow the first factorisation are counted as iterations: measured
    # 6 iterations / 1 factorisation seeded, 4 / 1 cold) and reaches the same minimum
    fine_seeded = solve_level(pb, 16, (lv,))
    fine_cold = solve_level(pb, 16)
    assert fine_seeded.newton["factorisations"] <= fine_cold.newton["factorisations"]
    assert np.allclose(fine_seeded.X, fine_cold.X, atol=1e-7)


def test_problem_fields_come_from_the_substrate_model():
    flat = chemical_problem(_unit(70.0, bond=2.0))
    assert flat.isotropic and flat.surface is None and flat.order_check_below is None
    assert flat.bond == 2.0 and flat.start_angle == 70.0 and flat.start_kinds() == ["cap", "axisym"]
    st = chemical_problem(_unit(60.0, Striped(period=2.0, width=1.0, contact_angle=30.0,
                                              offset=0.25)))
    assert not st.isotropic and st.y0 == 0.25 and st.record["y0"] == 0.25
    assert isinstance(st, MeshProblem)
    # flat and striped walls: early chord steps; the effective groove model's band
    # problems: the old chord rule (see newton.minimise)
    from mixwet.wetting.mesh.substrates.effective import band_problem
    from mixwet.wetting.substrate import Grooved

    band = band_problem(_unit(70.0, Grooved(pitch=0.09, depth=0.0135)), 0.5, 1.2)
    assert flat.early_chord and st.early_chord and not band.early_chord


def test_auto_falls_back_to_the_effective_model_by_decision(monkeypatch):
    # a sinusoid ~20 pitches wide: auto takes the explicit model and both apply; when the
    # explicit driver raises, the dispatcher asks the effective driver and says why
    sc = _unit(60.0, Grooved(pitch=0.05, depth=0.005))
    seen = []

    def explicit(scene, tol, **kw):
        seen.append("explicit")
        raise ConvergenceError("explicit model failed here", 3, 0.5, {"scene": scene})

    def effective(scene, tol, **kw):
        seen.append("effective")
        return solver.solve_mesh(_unit(60.0), tol, rings=4)

    monkeypatch.setattr(solver, "solve_grooved_explicit", explicit)
    monkeypatch.setattr(solver, "solve_grooved_effective", effective)
    r = solver.solve_mesh(sc, 1e-3)
    assert seen == ["explicit", "effective"]
    assert r.extra["auto"]["mode"] == "explicit"
    assert "explicit model failed here" in r.extra["explicit_failure"]


@pytest.mark.parametrize("sc", [_unit(30.0, bond=5.0), _unit(120.0, bond=1.0),
                                _unit(60.0, Striped(period=3.0, width=1.0, contact_angle=50.0))])
def test_newton_stops_where_the_tol_no_longer_sees_it(sc):
    # Newton's stopping gradient follows tol (1e-6 at tol 1e-3): against levels converged to
    # 1e-12 the outputs move by far less than tol (measured <= 1.2e-7 relative) and the
    # resolution chosen is the same
    a = solver.solve_mesh(sc, tol=1e-3)
    b = solver.solve_mesh(sc, tol=1e-3, gtol=1e-12)
    assert a.extra["levels"] == b.extra["levels"]
    for k in ("base_diameter_parallel", "base_diameter_perpendicular", "height", "energy",
              "pressure", "contact_area"):
        assert abs(getattr(a, k) / getattr(b, k) - 1.0) < 1e-6, k
    assert abs(a.error_estimate / b.error_estimate - 1.0) < 1e-2
    assert sum(a.extra["newton_iterations"]) <= sum(b.extra["newton_iterations"])


def test_gtol_out_of_range_names_it():
    with pytest.raises(InputError, match="gtol"):
        solver.solve_mesh(_unit(60.0), tol=1e-3, gtol=0.0)


def test_known_levels_are_taken_not_solved_again(monkeypatch):
    # solve_problem(known=...): a solve refined from the same first ring count as an earlier
    # fixed-rings solve of the problem takes the levels that one solved (the band model's
    # solve to tol, effective._solve_band_to_tol); the same seeds give the same levels, so
    # the answer is the one of a solve from nothing, bit for bit
    import mixwet.wetting.mesh.levels as levels

    pb = chemical_problem(_unit(60.0))
    fresh = solve_problem(pb, 1e-5, n1=8)
    assert fresh.extra["levels"][1] > 8          # it refines past the first level set
    solved = []
    inner = levels.solve_level

    def counted(problem, n, *a, **kw):
        solved.append(n)
        return inner(problem, n, *a, **kw)

    monkeypatch.setattr(levels, "solve_level", counted)
    known = {}
    solve_problem(pb, 1e-5, rings=8, known=known)
    assert solved == [4, 8, 16]
    solved.clear()
    again = solve_problem(pb, 1e-5, n1=8, known=known)
    assert not {4, 8, 16} & set(solved) and solved
    for k in ("base_diameter_parallel", "height", "energy", "error_estimate"):
        assert getattr(again, k) == getattr(fresh, k), k
    assert again.extra["levels"] == fresh.extra["levels"]
