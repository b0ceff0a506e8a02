"""Composition drift of an evaporating drop (Rayleigh distillation) and the drop it leaves.

A binary liquid drop of n moles and mole fraction x of component 1 loses vapour of the
composition y(x) in equilibrium with it. A mole balance d(n x) = y dn gives Rayleigh's equation

    dx / d ln(n) = y(x) - x,        y = alpha x / (1 + (alpha - 1) x),

with the relative volatility alpha(x, T) = (y1/x1)/(y2/x2) from the property layer
(:func:`mixwet.properties.volatility.relative_volatility`, Raoult or modified Raoult with
UNIFAC). It is integrated in ln(n) from n0 to n0 (1 - f) for the evaporated (mole) fraction f.

Assumptions, stated so a user can judge them: isothermal at T; the liquid stays well mixed
(no internal composition gradient); the vapour is removed as it forms (open system, the
usual Rayleigh limit of a drop in still or moving air, not a closed cell); the drop keeps its
equilibrium shape as it shrinks (no contact-line pinning), with volume n * sum(x_i V_i(T)) from
the pure molar volumes (ideal mixing, the property layer's density model).

For constant alpha the equation integrates in closed form,

    ln(n/n0) = [ln(x/x0) + alpha ln((1 - x0)/(1 - x))] / (alpha - 1),

which the tests use to check the integration.
"""

from __future__ import annotations

import numpy as np

from .._validate import choice, in_range
from ..errors import ConvergenceError, InputError

__all__ = ["rayleigh_drift", "rayleigh_closed_form", "evaporating_drop"]


def rayleigh_closed_form(x, x0, alpha):
    """ln(n/n0) at liquid mole fraction ``x`` for a constant relative volatility.

    Parameters
    ----------
    x, x0 : float or array
        Current and initial mole fractions of component 1 [-], strictly between 0 and 1.
    alpha : float
        Relative volatility of component 1 to component 2 [-], > 0 and != 1.

    Returns
    -------
    float or ndarray
        ln(n/n0) [-] (negative once liquid has evaporated).

    Examples
    --------
    >>> round(float(rayleigh_closed_form(0.5, 0.5, 2.0)), 12)
    0.0
    """
    x = in_range("x", x, 0, 1, lo_open=True, hi_open=True)
    x0 = in_range("x0", x0, 0, 1, lo_open=True, hi_open=True)
    a = float(in_range("alpha", alpha, 0, None, lo_open=True))
    if a == 1.0:
        raise InputError("alpha", alpha, "alpha != 1 (no drift at alpha = 1)")
    return (np.log(x / x0) + a * np.log((1 - x0) / (1 - x))) / (a - 1)


def rayleigh_drift(system: str, x0: float, T: float, evaporated_fraction, *,
                   basis: str = "mole", model: str = "ideal", alpha=None, rtol: float = 1e-10):
    """Liquid and vapour composition of an evaporating binary drop against evaporated fraction.

    Parameters
    ----------
    system : str
        Binary mixture, e.g. ``"methanol-ethanol"``; component 1 is the first named.
    x0 : float
        Initial fraction of component 1 in ``basis`` [-], 0..1.
    T : float
        Temperature [K], constant.
    evaporated_fraction : float or array
        Fractions of the initial moles evaporated [-], 0 <= f < 1, increasing or not.
    basis : {"mole", "mass", "volume"}
        Basis of ``x0`` and of the output column ``x1``.
    model : {"ideal", "unifac"}
        Vapour-liquid equilibrium model of the property layer (Raoult or modified Raoult).
    alpha : float, optional
        A constant relative volatility [-] instead of the property layer's (for checks).
    rtol : float
        Relative tolerance of the integration [-].

    Returns
    -------
    pandas.DataFrame
        One row per evaporated fraction: ``evaporated_fraction``, ``ln_n_ratio``,
        ``x1_mole``, ``y1_mole`` (vapour leaving at that moment), ``alpha``, ``x1`` in
        ``basis`` and ``basis``.

    Examples
    --------
    >>> d = rayleigh_drift("methanol-ethanol", 0.2, 298.15, [0.0, 0.5], alpha=2.0)
    >>> bool(d["x1_mole"].iloc[1] < 0.2)   # the more volatile methanol is depleted
    True
    """
    import pandas as pd
    from scipy.integrate import solve_ivp

    from ..properties.composition import convert_composition

    f = in_range("evaporated_fraction", evaporated_fraction, 0, 1, hi_open=True).ravel()
    T = float(in_range("T", T, 0, None, lo_open=True, unit="K"))
    x0 = float(in_range("x0", x0, 0, 1))
    xm0 = float(convert_composition(system, x0, T, basis, "mole")) if basis != "mole" else x0
    if alpha is not None:
        a_const = float(in_range("alpha", alpha, 0, None, lo_open=True))

        def alpha_of(x):
            return np.full(np.shape(x), a_const)
    else:
        model = choice("model", model, ["ideal", "unifac"])
        from ..properties.volatility import relative_volatility

        def alpha_of(x):
            return np.asarray(relative_volatility(system, x, T, model=model), dtype=float)

    def y_of(x):
        a = alpha_of(x)
        return a * x / (1 + (a - 1) * x)

    t_end = float(np.log1p(-f.max())) if f.max() > 0 else 0.0
    ts = np.log1p(-f)
    if xm0 in (0.0, 1.0) or t_end == 0.0:
        xs = np.full(f.shape, xm0)  # a pure liquid does not drift
    else:
        sol = solve_ivp(lambda t, x: y_of(np.clip(x, 0.0, 1.0)) - x, (0.0, t_end), [xm0],
                        method="LSODA", rtol=rtol, atol=rtol * 1e-3, dense_output=True)
        if not sol.success:
            raise ConvergenceError(f"Rayleigh integration failed: {sol.message}", sol.nfev,
                                   state=dict(system=system, x0=xm0, T=T, t_end=t_end))
        xs = np.clip(sol.sol(ts)[0], 0.0, 1.0)
    y = y_of(xs)
    xb = xs if basis == "mole" else np.asarray(convert_composition(system, xs, T, "mole", basis))
    return pd.DataFrame({"evaporated_fraction": f, "ln_n_ratio": ts, "x1_mole": xs,
                         "y1_mole": y, "alpha": alpha_of(xs), "x1": xb, "basis": basis,
                         "T_K": T, "system": system})


def evaporating_drop(system: str, x0: float, T: float, substrate="polycarbonate",
                     volume0: float = 9e-9, evaporated_fraction=None, *, basis: str = "mole",
                     model: str = "ideal", vle_model: str = "ideal", eos: str = "neumann",
                     method: str = "auto", tol: float = 1e-6):
    """How an evaporating drop's composition, volume and diameter follow the evaporated fraction.

    Parameters
    ----------
    system : str
        Binary mixture, component 1 first.
    x0 : float
        Initial fraction of component 1 in ``basis`` [-].
    T : float
        Temperature [K].
    substrate : str or substrate object
        Substrate (catalogue name or object).
    volume0 : float
        Initial drop volume [m^3]; default 9e-9 (the seed's 9 uL).
    evaporated_fraction : array, optional
        Fractions of the initial moles evaporated [-]; default 0, 0.1, ..., 0.9.
    basis : str
        Basis of ``x0`` and of the output ``x1``.
    model : str
        Mixture surface-tension model for the drop at each stage.
    vle_model : {"ideal", "unifac"}
        Volatility model for the drift.
    eos : str
        gamma_sl equation of state.
    method, tol
        Passed to :func:`mixwet.solve`.

    Returns
    -------
    pandas.DataFrame
        The drift columns of :func:`rayleigh_drift` plus ``volume_m3``, ``surface_tension_N_per_m``,
        ``contact_angle_deg``, ``base_diameter_m``, ``diameter_ratio`` (to the initial
        drop), ``tier``, ``converged``.
    """
    from ..properties.composition import convert_composition, parse_system
    from ..properties.pure import get_compound
    from ..scenes import scene_from_mixture
    from ..wetting.solve import solve

    if evaporated_fraction is None:
        evaporated_fraction = np.round(np.arange(0.0, 0.95, 0.1), 12)
    volume0 = float(in_range("volume0", volume0, 0, None, lo_open=True, unit="m^3"))
    d = rayleigh_drift(system, x0, T, evaporated_fraction, basis=basis, model=vle_model)
    names = parse_system(system)
    if len(names) != 2:
        raise InputError("system", system, "a binary mixture such as 'methanol-ethanol'")
    V1, V2 = (float(get_compound(n).Vm(T)) for n in names)
    x = d["x1_mole"].to_numpy()
    vm = x * V1 + (1 - x) * V2                      # ideal-mixing molar volume [m^3/mol]
    xm0 = x0 if basis == "mole" else float(convert_composition(system, x0, T, basis, "mole"))
    vm0 = xm0 * V1 + (1 - xm0) * V2
    vol = volume0 * np.exp(d["ln_n_ratio"].to_numpy()) * vm / vm0
    rows = []
    for xi, vi in zip(x, vol, strict=True):
        sc = scene_from_mixture(system, float(xi), T, substrate, float(vi), basis="mole",
                                model=model, eos=eos)
        r = solve(sc, method=method, tol=tol)
        rows.append((float(sc.surface_tension), float(sc.contact_angle), r.base_diameter,
                     r.tier, bool(r.converged)))
    sig, th, D, tier, conv = (list(c) for c in zip(*rows, strict=True))
    D0 = solve(scene_from_mixture(system, x0, T, substrate, volume0, basis=basis, model=model,
                                  eos=eos), method=method, tol=tol).base_diameter
    d["volume_m3"] = vol
    d["surface_tension_N_per_m"] = sig
    d["contact_angle_deg"] = th
    d["base_diameter_m"] = D
    d["diameter_ratio"] = np.asarray(D, dtype=float) / D0
    d["tier"] = tier
    d["converged"] = conv
    return d
