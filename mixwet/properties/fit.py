"""Mixture surface tension fitted to measured data, with temperature dependence.

Two forms, both anchored on the pure-component correlations (so the pure limits are
exact and only the mixing is fitted), with coefficients linear in T around ``T_ref``:

* ``"connors-wright"`` (default; Connors & Wright, Anal. Chem. 61 (1989) 194,
  doi:10.1021/ac00178a001)::

      sigma = sigma_2 - [1 + b x_2 / (1 - a x_2)] x_1 (sigma_2 - sigma_1)
      a = a0 + a1 (T - T_ref),  b = b0 + b1 (T - T_ref)

* ``"redlich-kister"`` with ``n`` terms::

      sigma = x_1 sigma_1 + x_2 sigma_2 + x_1 x_2 sum_k (A_k + B_k (T - T_ref)) (x_1 - x_2)^k

Least squares on relative residuals (scipy), so the reported AARD is what is minimised.
For Connors-Wright, a(T) <= ``A_MAX`` = 0.99 is imposed at both ends of the usable range (the
measured range +/- ``T_margin``; a is linear in T, so everywhere in it): with a > 1 the term
1 / (1 - a x_2) has a pole inside 0 < x_2 < 1, and as a -> 1 the pure-2 limit is lost
(sigma -> sigma_2 - b (sigma_2 - sigma_1) as x_1 -> 0). 0.99 keeps the pole beyond
x_2 = 1.0101. Nearly flat data (methanol + ethanol, whose pure sigmas differ by 1 %) drive
the unconstrained fit into a pole inside the usable range (at 315 K for Konobeev's set).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from .._validate import choice, finite_array, in_range
from ..errors import ConvergenceError, InputError

__all__ = ["SigmaFit", "fit_sigma", "bundled_fit", "FORMS"]

FORMS = ("connors-wright", "redlich-kister")
A_MAX = 0.99   # upper bound on the Connors-Wright a(T) over the usable range [-] (module doc)


@dataclass(frozen=True)
class SigmaFit:
    """A fitted mixture surface-tension correlation (binary).

    Attributes
    ----------
    system : tuple of str
        Components (component 1 first).
    form : str
        ``"connors-wright"`` or ``"redlich-kister"``.
    coefficients : dict
        Name -> value (``a0``, ``a1`` [1/K], ``b0``, ``b1`` [1/K]; or ``A0``, ``B0`` [N/(m K)], ...
        in N/m).
    T_ref : float
        Reference temperature of the linear T dependence [K].
    T_range : tuple of float
        Lowest and highest measured temperature [K].
    aard_percent : float
        Average absolute relative deviation on the fitted data [%].
    n_points : int
        Number of fitted points.
    source : str
        Where the data came from.
    """

    system: tuple
    form: str
    coefficients: dict
    T_ref: float
    T_range: tuple
    aard_percent: float
    n_points: int
    source: str = ""
    T_margin: float = field(default=10.0, repr=False)

    def sigma(self, x1, T, extrapolate: bool = False) -> np.ndarray:
        """Fitted sigma [N/m] at mole fraction ``x1`` [-] of component 1 and ``T`` [K].

        Usable within ``T_range`` widened by 10 K on each side; beyond that an
        :class:`~mixwet.errors.InputError` unless ``extrapolate=True``.
        """
        from .pure import get_compound

        x1 = in_range("x", x1, 0.0, 1.0)
        T = in_range("T", T, 0.0, None, lo_open=True, unit="K")
        lo, hi = self.T_range[0] - self.T_margin, self.T_range[1] + self.T_margin
        if not extrapolate and np.any((T < lo) | (T > hi)):
            bad = float(np.ravel(T[(T < lo) | (T > hi)])[0])
            raise InputError("T", bad, f"{lo:g} <= T <= {hi:g} [K] (the fit's measured range "
                             f"{self.T_range[0]:g}-{self.T_range[1]:g} K +/- {self.T_margin:g} K)",
                             "pass extrapolate=True to extrapolate")
        s1 = get_compound(self.system[0]).sigma(T, extrapolate)
        s2 = get_compound(self.system[1]).sigma(T, extrapolate)
        return _evaluate(self.form, self._vector(), x1, T - self.T_ref, s1, s2)

    __call__ = sigma

    def _vector(self):
        return np.array(list(self.coefficients.values()), dtype=float)


def _evaluate(form, p, x1, dT, s1, s2):
    x2 = 1.0 - x1
    if form == "connors-wright":
        a = p[0] + p[1] * dT
        b = p[2] + p[3] * dT
        return s2 - (1.0 + b * x2 / (1.0 - a * x2)) * x1 * (s2 - s1)
    n = len(p) // 2
    d = x1 - x2
    ex = 0.0
    for k in range(n):
        ex = ex + (p[2 * k] + p[2 * k + 1] * dT) * d ** k
    return x1 * s1 + x2 * s2 + x1 * x2 * ex


def _names(form, n):
    if form == "connors-wright":
        return ["a0", "a1", "b0", "b1"]
    return [nm for k in range(n) for nm in (f"A{k}", f"B{k}")]


def fit_sigma(system, x1, T, sigma, *, form: str = "connors-wright", n_terms: int = 4,
              T_ref: float | None = None, source: str = "") -> SigmaFit:
    """Fit a mixture surface-tension correlation to measured points.

    Parameters
    ----------
    system : str or tuple
        Binary system, e.g. ``"methanol-water"``.
    x1 : array_like
        Mole fraction of component 1 [-].
    T : array_like
        Temperature [K].
    sigma : array_like
        Measured surface tension [N/m].
    form : {"connors-wright", "redlich-kister"}
        Correlation (see module doc).
    n_terms : int
        Number of Redlich-Kister terms (each with a T slope).
    T_ref : float, optional
        Reference temperature [K]; default the mean of ``T``.
    source : str
        Citation of the data, kept on the result.

    Returns
    -------
    SigmaFit
    """
    from scipy.optimize import least_squares

    from .composition import parse_system
    from .pure import get_compound

    names = parse_system(system)
    if len(names) != 2:
        raise InputError("system", system, "a binary system")
    form = choice("form", form, FORMS)
    x1 = in_range("x1", x1, 0.0, 1.0)
    T = in_range("T", T, 0.0, None, lo_open=True, unit="K")
    sigma = in_range("sigma", sigma, 0.0, None, lo_open=True, unit="N/m")
    x1, T, sigma = np.broadcast_arrays(x1, T, sigma)
    x1, T, sigma = (np.ravel(a).astype(float) for a in (x1, T, sigma))
    npar = 4 if form == "connors-wright" else 2 * int(n_terms)
    if x1.size < npar + 1:
        raise InputError("sigma", sigma, f"at least {npar + 1} measured points for {npar} coefficients")
    T_ref = float(np.mean(T)) if T_ref is None else float(finite_array("T_ref", T_ref))
    s1 = get_compound(names[0]).sigma(T, extrapolate=True)
    s2 = get_compound(names[1]).sigma(T, extrapolate=True)
    dT = T - T_ref
    p0 = np.zeros(npar)
    to_coef, bounds = (lambda q: q), (-np.inf, np.inf)
    if form == "connors-wright":
        # fitted as (a at the low end, a at the high end of the usable range, b0, b1), a <= A_MAX
        margin = SigmaFit.__dataclass_fields__["T_margin"].default
        d_lo, d_hi = T.min() - margin - T_ref, T.max() + margin - T_ref

        def to_coef(q):
            a1 = (q[1] - q[0]) / (d_hi - d_lo)
            return np.array([q[0] - a1 * d_lo, a1, q[2], q[3]])

        p0[:] = 0.5, 0.5, 0.5, 0.0
        bounds = ([-np.inf, -np.inf, -np.inf, -np.inf], [A_MAX, A_MAX, np.inf, np.inf])
    res = least_squares(lambda q: _evaluate(form, to_coef(q), x1, dT, s1, s2) / sigma - 1.0, p0,
                        bounds=bounds, x_scale="jac", xtol=1e-14, ftol=1e-14, gtol=1e-14,
                        max_nfev=20000)
    if not res.success:
        raise ConvergenceError(f"fit of the {form} correlation failed: {res.message}",
                               int(res.nfev), float(np.max(np.abs(res.fun))), {"p": res.x.tolist()})
    aard = float(np.mean(np.abs(res.fun)) * 100.0)
    coeffs = dict(zip(_names(form, npar // 2), (float(v) for v in to_coef(res.x)), strict=True))
    return SigmaFit(system=names, form=form, coefficients=coeffs, T_ref=T_ref,
                    T_range=(float(T.min()), float(T.max())), aard_percent=aard,
                    n_points=int(x1.size), source=source)


# bundled measured sets per system (name for mixwet.io.measured.load_measured)
BUNDLED = {("methanol", "water"): "vazquez1995-methanol-water",
           ("ethanol", "water"): "vazquez1995-ethanol-water",
           ("methanol", "ethanol"): "konobeev1970-methanol-ethanol"}


@functools.cache
def bundled_fit(system, form: str = "connors-wright") -> SigmaFit:
    """The fit to the bundled measured data set of ``system`` (cached).

    Bundled: methanol + water and ethanol + water (Vazquez et al. 1995), methanol + ethanol
    (Konobeev & Lyapin 1970); for other systems load your own data
    (:func:`mixwet.load_measured`) and call :func:`fit_sigma`.
    """
    from .composition import parse_system

    names = parse_system(system)
    key = names if names in BUNDLED else tuple(reversed(names))
    if key not in BUNDLED:
        raise InputError("system", "-".join(names), "a system with bundled measured data ("
                         + ", ".join("-".join(k) for k in BUNDLED) + "); for others pass "
                         "fit=fit_sigma(...) from your own measurements")
    from ..io.measured import load_measured

    df = load_measured(BUNDLED[key], basis="mole")
    x1 = df["x1"].to_numpy(dtype=float)
    f = fit_sigma(key, x1, df["T_K"].to_numpy(dtype=float), df["sigma_N_per_m"].to_numpy(dtype=float),
                  form=form, source="; ".join(sorted(set(map(str, df["source"])))))
    if key != names:   # same fit, components listed the other way round
        return _Reversed(f)
    return f


class _Reversed:
    """A fit evaluated with the components in the opposite order."""

    def __init__(self, fit: SigmaFit):
        self.fit = fit
        self.system = tuple(reversed(fit.system))
        self.aard_percent = fit.aard_percent
        self.coefficients = fit.coefficients
        self.form = fit.form

    def sigma(self, x1, T, extrapolate: bool = False):
        return self.fit.sigma(1.0 - np.asarray(x1, dtype=float), T, extrapolate)

    __call__ = sigma
