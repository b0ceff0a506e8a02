"""Butler equation: pure limits, surface enrichment, robustness over x in [0, 1], ternary."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mixwet.errors import InputError
from mixwet.properties.butler import butler_sigma, molar_surface_area
from mixwet.properties.pure import get_compound

MW = ("methanol", "water")


def _xs(x):
    x = np.asarray(x, dtype=float)
    return np.stack([x, 1 - x], -1)


def test_molar_surface_area_closed_form():
    # A = f N_A^(1/3) V^(2/3) with CODATA N_A; closed form to 1e-14
    V = 4.07e-5
    assert float(molar_surface_area(V)) == pytest.approx(1.091 * 6.02214076e23 ** (1 / 3) * V ** (2 / 3), rel=1e-14)


@pytest.mark.parametrize("beta", [0.0, 0.5, 1.0])
def test_both_component_equations_hold_at_the_solution(beta):
    # Every component's Butler equation gives the same sigma at the solved surface composition,
    # with ln gamma_i^s = beta * ln gamma_i(x^s) (whole UNIFAC ln gamma, module doc).
    from mixwet.properties.butler import R
    from mixwet.properties.unifac import unifac_model

    x = np.array([1e-6, 0.03, 0.3, 0.7, 0.999999])
    T = 298.15
    s, xs_s = butler_sigma(MW, _xs(x), T, beta=beta, return_surface=True)
    m = unifac_model(MW)
    lb = m.lngammas(_xs(x), T)
    ls = beta * m.lngammas(xs_s, T)
    for i, name in enumerate(MW):
        comp = get_compound(name)
        A = molar_surface_area(comp.Vm(T))
        si = comp.sigma(T) + R * T / A * (np.log(xs_s[:, i]) + ls[:, i] - np.log(_xs(x)[:, i]) - lb[:, i])
        np.testing.assert_allclose(si, s, rtol=1e-10)   # solver tolerance 1e-12 * RT/A


def test_ideal_surface_equals_independent_brentq_over_thermo_unifac():
    # beta = 0 solved independently: scipy brentq on sum_i x_i^s(sigma) = 1 with thermo's
    # Dortmund UNIFAC for the bulk activities; the same equations, so agreement to 1e-11.
    from scipy.optimize import brentq
    from thermo.unifac import DOUFIP2016, DOUFSG, UNIFAC

    from mixwet.properties.butler import R

    groups = {"methanol": {15: 1}, "water": {16: 1}, "ethanol": {1: 1, 2: 1, 14: 1}}
    for system in [("methanol", "water"), ("ethanol", "water"), ("methanol", "ethanol")]:
        for T in (293.15, 318.15):
            x = np.array([1e-5, 0.02, 0.2, 0.5, 0.9, 1 - 1e-7])
            s = butler_sigma(system, _xs(x), T)
            comps = [get_compound(c) for c in system]
            sig = np.array([float(c.sigma(T)) for c in comps])
            k = np.array([float(molar_surface_area(c.Vm(T))) for c in comps]) / (R * T)
            for j, xj in enumerate(x):
                u = UNIFAC.from_subgroups(T=T, xs=[xj, 1 - xj], chemgroups=[groups[c] for c in system],
                                          version=1, interaction_data=DOUFIP2016, subgroups=DOUFSG)
                a = np.array([xj, 1 - xj]) * np.array(u.gammas())
                ref = brentq(lambda v, a=a, k=k, sig=sig: float(np.sum(a * np.exp(k * (v - sig)))) - 1.0,
                             0.005, 0.1, xtol=1e-16, rtol=1e-15)
                assert s[j] == pytest.approx(ref, rel=1e-11)


def test_fast_ideal_surface_path_continuous_with_general_solver():
    # beta = 0 (explicit x^s, Newton in sigma) against beta = 1e-9 (Illinois in t, surface
    # UNIFAC evaluated): they differ by O(beta) ~ 1e-9 relative, not by a solver artefact
    x = np.linspace(0.001, 0.999, 37)
    for system in [MW, ("ethanol", "water"), ("methanol", "ethanol")]:
        a = butler_sigma(system, _xs(x), 303.15)
        b = butler_sigma(system, _xs(x), 303.15, beta=1e-9)
        np.testing.assert_allclose(a, b, rtol=1e-8)


def test_robust_on_dense_grid_and_monotonic():
    x = np.concatenate([[0.0, 1e-300, 1e-15], np.linspace(1e-6, 1 - 1e-6, 2001), [1 - 1e-15, 1.0]])
    s, xs_s = butler_sigma(MW, _xs(x), 298.15, return_surface=True)
    assert np.all(np.isfinite(s))
    assert np.all(np.diff(s) <= 1e-12)                 # methanol lowers sigma monotonically
    assert np.all(xs_s[1:-1, 0] >= x[1:-1] - 1e-12)    # and enriches the surface
    np.testing.assert_allclose(xs_s.sum(-1), 1.0, atol=1e-13)


def test_ethanol_water_and_methanol_ethanol_finite():
    x = np.linspace(0, 1, 101)
    for sysm in [("ethanol", "water"), ("methanol", "ethanol")]:
        s = butler_sigma(sysm, _xs(x), 293.15)
        assert np.all(np.isfinite(s)) and np.all(s > 0.015)


@pytest.mark.parametrize("beta", [0.0, 0.5])
def test_ternary_reduces_to_binary_and_is_symmetric_in_order(beta):
    x = np.array([[0.3, 0.7, 0.0]])
    t = butler_sigma(("methanol", "water", "ethanol"), x, 298.15, beta=beta)
    b = butler_sigma(MW, [[0.3, 0.7]], 298.15, beta=beta)
    assert t[0] == pytest.approx(b[0], rel=1e-10)
    y = np.array([[0.2, 0.3, 0.5]])
    a1 = butler_sigma(("water", "methanol", "ethanol"), y, 298.15, beta=beta)
    a2 = butler_sigma(("ethanol", "water", "methanol"), y[:, [2, 0, 1]], 298.15, beta=beta)
    assert a1[0] == pytest.approx(a2[0], rel=1e-10)


def test_beta_one_is_sprow_prausnitz_and_raises_sigma():
    x = _xs([0.3])
    assert butler_sigma(MW, x, 298.15, beta=1.0)[0] > butler_sigma(MW, x, 298.15)[0]
    with pytest.raises(InputError):
        butler_sigma(MW, x, 298.15, beta=1.5)


def test_unconverged_raises_with_state():
    from mixwet.errors import ConvergenceError

    with pytest.raises(ConvergenceError) as e:
        butler_sigma(MW, _xs([0.3, 0.5]), 298.15, maxiter=1)
    assert e.value.iterations == 1 and "x" in e.value.state


def test_extrapolate_passes_through():
    with pytest.raises(InputError):
        butler_sigma(MW, _xs([0.3]), 200.0)          # below the IAPWS range of water
    s = butler_sigma(MW, _xs([0.3]), 260.0, extrapolate=True)
    assert np.isfinite(s[0])


@settings(max_examples=40, deadline=None)
@given(x=st.lists(st.floats(0.0, 1.0), min_size=1, max_size=8), T=st.floats(274.0, 335.0),
       system=st.sampled_from([("methanol", "water"), ("ethanol", "water"), ("methanol", "ethanol"),
                               ("water", "ethanol")]), beta=st.sampled_from([0.0, 0.75, 1.0]))
def test_converges_everywhere(x, T, system, beta):
    s, xs_s = butler_sigma(system, _xs(x), T, beta=beta, return_surface=True)
    lo = min(float(get_compound(c).sigma(T)) for c in system)
    hi = max(float(get_compound(c).sigma(T)) for c in system)
    assert np.all(np.isfinite(s))
    np.testing.assert_allclose(xs_s.sum(-1), 1.0, atol=1e-13)
    if "water" in system:   # alcohol adsorbs at water's surface: between the pure values
        assert np.all(s >= lo * (1 - 1e-12)) and np.all(s <= hi * (1 + 1e-12))
    else:   # methanol + ethanol: on the ideal line within 0.3 % for every beta (at most 0.27 %
        # on a 201 x 62 grid over 274-335 K, beta in {0, 0.25, 0.5, 0.75, 1}): scaling the whole
        # ln gamma keeps UNIFAC's near-cancelling parts cancelling in the surface layer.
        # Konobeev & Lyapin's data are flat within u = 0.3 mN/m (1.3 %).
        ideal = _xs(x) @ np.array([float(get_compound(c).sigma(T)) for c in system])
        np.testing.assert_allclose(s, ideal, rtol=3e-3)
