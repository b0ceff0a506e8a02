"""Mixture surface-tension models, vectorised over composition and temperature.

* ``"ideal"``: the mole-fraction line sigma = sum_i x_i sigma_i (what the seed paper calls
  Raoult's law).
* ``"wsd"``: Winterfeld-Scriven-Davis (1978), sigma = sum_i sum_j phi_i phi_j sqrt(sigma_i
  sigma_j) = (sum_i phi_i sqrt(sigma_i))^2 with the ideal volume fractions phi_i; the same
  rule as ``chemicals.interface.Winterfeld_Scriven_Davis``.
* ``"diguilio-teja"``: Diguilio & Teja (1988), the corresponding-states rule of
  ``chemicals.interface.Diguilio_Teja`` (pure sigma at the normal boiling points, mole-fraction
  averaged Tb and Tc). A corresponding-states estimate: its pure-component limits are not
  the pure correlations (e.g. +10 % for water at 298 K), exactly as in chemicals.
* ``"butler"``: Butler's equation with Dortmund-UNIFAC bulk activities and, by default, an
  ideal surface monolayer (:mod:`mixwet.properties.butler`).
* ``"fit"``: a correlation fitted to measured data (:mod:`mixwet.properties.fit`).

References
----------
Winterfeld, Scriven, Davis, AIChE J. 24 (1978) 1010, doi:10.1002/aic.690240610.
Diguilio, Teja, Chem. Eng. J. 38 (1988) 205, doi:10.1016/0300-9467(88)80079-0.
"""

from __future__ import annotations

import numpy as np

from .._validate import choice, float_array, in_range
from ..errors import InputError
from .composition import mole_fractions, parse_basis, parse_system

__all__ = ["mixture_sigma", "MODELS", "sigma_ideal", "sigma_wsd", "sigma_diguilio_teja"]

MODELS = ("ideal", "wsd", "diguilio-teja", "butler", "fit")


def sigma_ideal(xs, sigmas):
    """Mole-fraction line sum_i x_i sigma_i [N/m].

    Parameters
    ----------
    xs : array_like
        Mole fractions, shape (..., nc) [-].
    sigmas : array_like
        Pure-component surface tensions, broadcastable to ``xs`` [N/m].

    Examples
    --------
    >>> round(float(sigma_ideal([0.25, 0.75], [0.022, 0.072])), 15)
    0.0595
    """
    xs, sigmas = np.asarray(xs, dtype=float), np.asarray(sigmas, dtype=float)
    out = xs[..., 0] * sigmas[..., 0]
    for i in range(1, xs.shape[-1]):
        out = out + xs[..., i] * sigmas[..., i]
    return out


def sigma_wsd(xs, sigmas, Vms):
    """Winterfeld-Scriven-Davis rule [N/m].

    Parameters
    ----------
    xs : array_like
        Mole fractions, shape (..., nc) [-].
    sigmas : array_like
        Pure-component surface tensions [N/m], broadcastable to ``xs``.
    Vms : array_like
        Pure-liquid molar volumes [m^3/mol], broadcastable to ``xs``.

    Examples
    --------
    >>> round(float(sigma_wsd([0.1606, 0.8394], [0.01547, 0.02877], [1/8610., 1/15530.])), 12)
    0.02496738845
    """
    xs, sigmas, Vms = (np.asarray(a, dtype=float) for a in (xs, sigmas, Vms))
    rs = np.sqrt(sigmas)
    num = xs[..., 0] * (Vms[..., 0] * rs[..., 0])
    den = xs[..., 0] * Vms[..., 0]
    for i in range(1, xs.shape[-1]):
        num = num + xs[..., i] * (Vms[..., i] * rs[..., i])
        den = den + xs[..., i] * Vms[..., i]
    return (num / den) ** 2


def sigma_diguilio_teja(T, xs, sigmas_Tb, Tbs, Tcs):
    """Diguilio-Teja rule [N/m].

    Returns 0 where T exceeds the mixture's mole-fraction-averaged Tc (as chemicals does).

    Parameters
    ----------
    T : float or array_like
        Temperature [K].
    xs : array_like
        Mole fractions, shape (..., nc) [-].
    sigmas_Tb : sequence of float
        Pure-component surface tensions at their normal boiling points [N/m].
    Tbs : sequence of float
        Normal boiling temperatures [K].
    Tcs : sequence of float
        Critical temperatures [K].

    Examples
    --------
    >>> round(float(sigma_diguilio_teja(298.15, [0.1606, 0.8394], [0.01424, 0.02530],
    ...                                 [309.21, 312.95], [469.7, 508.0])), 12)
    0.025716823875
    """
    xs = np.asarray(xs, dtype=float)
    T = np.asarray(T, dtype=float)
    Tc = sigma_ideal(xs, np.asarray(Tcs, dtype=float))
    Tb = sigma_ideal(xs, np.asarray(Tbs, dtype=float))
    sr = sigma_ideal(xs, np.asarray(sigmas_Tb, dtype=float))
    Tst = (Tc / T - 1.0) / (Tc / Tb - 1.0)
    with np.errstate(invalid="ignore"):
        out = 1.002855 * np.exp(1.118091 * np.log(Tst)) * (T / Tb) * sr
    return np.where(T > Tc, 0.0, out)


def mixture_sigma(system, x, T, model: str = "ideal", basis: str = "mole", *, fit=None,
                  extrapolate: bool = False, return_surface: bool = False):
    """Mixture surface tension [N/m].

    Parameters
    ----------
    system : str or tuple
        E.g. ``"methanol-water"`` (first-named component is x1), ``"methanol-ethanol"``,
        ``"water-methanol-ethanol"``; see :func:`mixwet.properties.composition.parse_system`.
    x : float or array_like
        Composition in ``basis``: binary, the fraction of component 1 (scalar or 1-D);
        ternary, an array whose last axis has 2 or 3 fractions.
    T : float or array_like
        Temperature [K], broadcast elementwise against the compositions.
    model : {"ideal", "wsd", "diguilio-teja", "butler", "fit"}
        Mixing model (see module doc).
    basis : str
        Composition basis of ``x``: ``"mole"``, ``"mass"``, ``"volume"`` or a percent form.
    fit : SigmaFit, optional
        For ``model="fit"``: the fitted correlation to use; default the fit to the bundled
        measured data of the system (methanol + water, ethanol + water, methanol + ethanol).
    extrapolate : bool
        Allow temperatures outside the pure-component correlations' ranges.
    return_surface : bool
        ``model="butler"`` only: also return the surface-layer mole fractions (..., nc).

    Returns
    -------
    ndarray or float-shaped ndarray
        Surface tension [N/m], shaped like the broadcast of the compositions and ``T``.

    Examples
    --------
    >>> s = mixture_sigma("methanol-water", [0.0, 0.5, 1.0], 298.15, model="ideal")
    >>> [round(float(v) * 1e3, 3) for v in s]        # mN/m: water (IAPWS), midpoint, methanol (Mulero)
    [71.972, 47.06, 22.148]
    """
    model = choice("model", model, MODELS)
    names = parse_system(system)
    T = in_range("T", T, 0.0, None, lo_open=True, unit="K")
    if len(names) == 2 and parse_basis(basis)[0] == "mole" and np.ndim(x) <= 1 and model in _FAST:
        # binary fast path on the contiguous x1 array (the same formulas, fewer temporaries)
        scale = parse_basis(basis)[1]
        x1 = float_array("x", x) if not isinstance(x, np.ndarray) or x.dtype != float else x
        if x1.ndim == 0:
            x1 = x1.reshape(1)   # in-place kernels need arrays; reshaped back below
        # one pass each, no temporaries; NaN fails both tests, so in_range reports it
        if x1.size == 0 or not (x1.min() >= 0.0 and x1.max() <= scale):
            in_range("x", x, 0.0, scale)
        if scale != 1.0:
            x1 = x1 / scale
        out = _binary(model, names, x1, T, extrapolate)
        shape = np.broadcast_shapes(np.shape(x), T.shape)
        if out.shape == shape:
            return out
        if out.size == int(np.prod(shape)):
            return out.reshape(shape)
        return np.broadcast_to(out, shape).copy()
    xm = mole_fractions(names, x, T, basis)
    shape = np.broadcast_shapes(xm.shape[:-1], T.shape)
    if return_surface and model != "butler":
        raise InputError("return_surface", True, "False unless model='butler'")
    if model == "butler":
        from .butler import butler_sigma

        return butler_sigma(names, xm, T, return_surface=return_surface, extrapolate=extrapolate)
    if model == "fit":
        if len(names) != 2:
            raise InputError("model", "fit", "a binary system for the fitted model")
        if fit is None:
            from .fit import bundled_fit

            fit = bundled_fit(names)
        if tuple(fit.system) != names:
            raise InputError("fit", "-".join(fit.system), f"a fit for the system {'-'.join(names)}")
        return np.broadcast_to(fit.sigma(xm[..., 0], T, extrapolate), shape).copy()
    # pure properties at the temperatures only (a scalar T costs nothing per composition)
    if len(names) == 2:
        return np.broadcast_to(_binary(model, names, xm[..., 0], T, extrapolate), shape).copy()
    sig = np.stack([_pure_sigma(c, T, extrapolate) for c in names], axis=-1)
    if model == "ideal":
        return np.broadcast_to(sigma_ideal(xm, sig), shape).copy()
    if model == "wsd":
        from .pure import get_compound

        Vm = np.stack([get_compound(c).Vm(T, extrapolate) for c in names], axis=-1)
        return np.broadcast_to(sigma_wsd(xm, sig, Vm), shape).copy()
    # diguilio-teja
    from .pure import get_compound

    comps = [get_compound(c) for c in names]
    sTb = [float(c.sigma(c.Tb, extrapolate)) for c in comps]
    return np.broadcast_to(sigma_diguilio_teja(T, xm, sTb, [c.Tb for c in comps],
                                               [c.Tc for c in comps]), shape).copy()


_FAST = ("ideal", "wsd", "diguilio-teja")


def _binary(model, names, x1, T, extrapolate):
    """ideal / wsd / diguilio-teja for a binary from the mole fraction x1 of component 1
    (in-place arithmetic: the cost per composition is a handful of array passes)."""
    from .pure import get_compound

    c1, c2 = get_compound(names[0]), get_compound(names[1])
    x1 = np.broadcast_to(x1, np.broadcast_shapes(x1.shape, np.shape(T)))
    if model == "diguilio-teja":
        sTb1, sTb2 = float(c1.sigma(c1.Tb, extrapolate)), float(c2.sigma(c2.Tb, extrapolate))
        Tc = x1 * (c1.Tc - c2.Tc)
        Tc += c2.Tc
        Tb = x1 * (c1.Tb - c2.Tb)
        Tb += c2.Tb
        num = Tc / T
        num -= 1.0
        den = Tc / Tb
        den -= 1.0
        num /= den                              # T* = (Tc/T - 1) / (Tc/Tb - 1)
        with np.errstate(invalid="ignore", divide="ignore"):
            np.log(num, out=num)
            num *= 1.118091
            np.exp(num, out=num)
        sr = x1 * (sTb1 - sTb2)
        sr += sTb2
        sr *= 1.002855
        sr *= T
        sr /= Tb
        sr *= num
        above = T > Tc
        if np.any(above):
            sr = np.where(above, 0.0, sr)
        return sr
    s1, s2 = c1.sigma(T, extrapolate), c2.sigma(T, extrapolate)
    if model == "ideal":
        out = x1 * (s1 - s2)
        out += s2
        return out
    V1, V2 = c1.Vm(T, extrapolate), c2.Vm(T, extrapolate)
    r1, r2 = np.sqrt(s1), np.sqrt(s2)
    den = x1 * (V1 - V2)
    den += V2
    phi = x1 * V1
    phi /= den                                   # ideal volume fraction of component 1
    phi *= r1 - r2
    phi += r2
    np.square(phi, out=phi)
    return phi


def _pure_sigma(name, T, extrapolate):
    from .pure import get_compound

    return get_compound(name).sigma(T, extrapolate)
