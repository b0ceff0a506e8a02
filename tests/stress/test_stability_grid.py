"""Numerical-stability grid over every tier (mixwet.bench.stability, the table the report shows).

Every case ends converged, honestly flagged (converged=False), in a ConvergenceError that
carries its state, or in an InputError for a scene outside the tier's domain; never a NaN,
never another exception. Converged results are as accurate as asked.
"""

import math

import pytest

from mixwet.bench.stability import FAILURES, OUTCOMES, run_grid, summarize, summary_table


@pytest.fixture(scope="module")
def grid():
    return run_grid("small")


def test_no_nan_no_unexpected_exception(grid):
    bad = [c.as_row() for c in grid if c.outcome in FAILURES]
    assert not bad, bad
    assert all(c.outcome in OUTCOMES for c in grid)


def test_convergence_errors_carry_state(grid):
    for c in grid:
        if c.outcome == "ConvergenceError":
            assert c.has_state and c.iterations >= 0 and c.message, c.as_row()


def test_every_tier_covered_and_mostly_converged(grid):
    rows = {r["tier"]: r for r in summarize(grid)}
    assert {"cap", "axisym", "mesh", "mesh (striped)", "mesh (grooved)"} <= set(rows)
    # the exact tiers must solve every flat scene of the grid (theta 0.5..179.5 deg, Bo 0..100)
    assert rows["axisym"]["converged"] == rows["axisym"]["cases"]
    assert rows["mesh"]["converged"] == rows["mesh"]["cases"]
    # the explicit groove model solves the small grid's grooved scenes (sinusoids of
    # depth/pitch 0.05 and 0.2, rectangular ridges 0.1, ~4 grooves wide)
    assert rows["mesh (grooved)"]["converged"] == rows["mesh (grooved)"]["cases"] == 3


def test_converged_flat_results_meet_their_tolerance(grid):
    for c in grid:
        if c.outcome == "converged" and c.error_kind == "reference":
            # the reference is axisym at tol 1e-10: errors below 1e-9 are unresolvable
            assert c.error <= max(c.tol, 1e-9), c.as_row()


def test_flagged_caps_really_miss_the_tolerance(grid):
    # a requested cap says converged=False when neglecting gravity costs more than tol: check
    # against the reference that the flag is not raised spuriously (error > tol/10) and that
    # every cap without gravity converges
    for c in grid:
        if c.tier == "cap":
            if c.bond == 0.0:
                assert c.outcome == "converged", c.as_row()
            if c.outcome == "flagged":
                assert c.error > c.tol / 10, c.as_row()


def test_converged_means_estimate_within_tol(grid):
    for c in grid:
        if c.outcome == "converged":
            assert c.estimate is not None and c.estimate <= c.tol, c.as_row()
    assert all(r["estimate_over_tol"] == 0 for r in summarize(grid))


def test_patterned_results_hold_against_a_finer_solve(grid):
    # striped and grooved cases are solved again with at least twice the rings: a
    # converged result may not differ from it by more than tol, and its estimate must bound
    # the change (measured on the small grid: see the report's "estimate held" column)
    checked = [c for c in grid if c.error_kind == "finer solve"]
    assert len(checked) == 5    # 2 striped + 3 grooved, all solved twice
    for c in checked:
        if c.outcome == "converged":
            assert c.error <= c.tol, c.as_row()
        assert c.estimate_held, c.as_row()
    rows = {r["tier"]: r for r in summarize(grid)}
    assert rows["mesh (grooved)"]["finer_checked"] == rows["mesh (grooved)"]["estimate_held"] == 3


@pytest.mark.slow
def test_seed_grooved_scene_against_a_finer_solve():
    # the seed's scene (9 uL methanol + ethanol on grooved-polycarbonate): ethanol at 20 deg
    # wicks (r cos theta_Y >= 1: the "spreads" result, nothing to refine); methanol at 70 deg
    # is the effective model, whose band edge at tol 1e-3 used to move by 8 grooves on the
    # finer mesh (d_perp 2.0298 -> 2.0044 mm, 1.25 %, with converged=True and estimate
    # 4.1e-4). Converged or not, the estimate must now bound the change to the finer solve.
    from mixwet.bench.stability import run_case, seed_cases

    cases = [run_case(c) for c in seed_cases("small")]
    assert [c.outcome for c in cases if c.outcome in FAILURES] == []
    for c in cases:
        if c.outcome == "converged":
            assert c.estimate <= c.tol, c.as_row()
        if c.error_kind == "finer solve":
            assert c.estimate_held, c.as_row()
            if c.outcome == "converged":
                assert c.error <= c.tol, c.as_row()
    assert any(c.error_kind == "finer solve" for c in cases)


def test_rectangular_grooves_too_coarse_for_the_effective_model_is_not_converged():
    # pitch 0.5 mm under a 1 uL drop: the effective model does not apply (it used to return
    # converged=True with error_estimate 0.2 at tol 1e-2, then raised); auto now takes the
    # explicit model, which must meet tol or say it did not
    from mixwet.bench.stability import Case, run_case
    from mixwet.wetting.substrate import Grooved

    sub = Grooved(pitch=0.5e-3, depth=0.05e-3, profile="rectangular", ridge_width=0.25e-3)
    c = run_case(Case("mesh", 60.0, 1.0, 1e-9, "grooved(rectangular)", 1e-2, _sub=sub))
    assert c.outcome in ("ConvergenceError", "rejected", "flagged") or c.error <= c.tol, c.as_row()
    if c.outcome == "ConvergenceError":
        assert c.has_state


@pytest.mark.parametrize("theta, bond, tol", [
    (150.0, 5.0, 1e-3),   # used to converge with a 1.5e-3 diameter error (estimate 9.3e-4)
    (90.0, 0.0, 1e-4),  # estimate used to be optimistic for the height (fixed 411f545)
    (60.0, 0.0, 1e-5),  # estimate used to be optimistic for the height (fixed 411f545)
    (30.0, 0.0, 1e-5),  # estimate used to be optimistic for the height (fixed 411f545)
])
def test_mesh_meets_tol(theta, bond, tol):
    from mixwet.bench.stability import Case, run_case

    # error = max relative error of base diameter and height against axisym at 1e-10 (exact cap at Bo = 0)
    c = run_case(Case("mesh", theta, bond, 1e-9, tol=tol))
    assert c.outcome != "converged" or c.error <= tol, c.as_row()


def test_summary_table_counts_add_up(grid):
    rows = summarize(grid)
    assert sum(r["cases"] for r in rows) == len(grid)
    for r in rows:
        assert sum(r[o] for o in OUTCOMES) == r["cases"]
    table = summary_table(grid).splitlines()
    assert len(table) == 2 + len(rows)
    assert all(line.count("|") == table[0].count("|") for line in table)
    assert not any(math.isnan(c.seconds) for c in grid)
