"""Solid-liquid interfacial tension and the Young contact angle.

All tensions in [N/m] (1 N/m = 1000 mJ/m^2), angles in degrees; every function is
vectorised (numpy broadcasting over its arguments).

* Young's equation both ways: :func:`young_contact_angle` (theta from gamma_sv, gamma_sl,
  gamma_lv) and :func:`young_gamma_sl` (gamma_sl from a measured theta).
* Equations of state for gamma_sl from gamma_sv and gamma_lv: :func:`gamma_sl_neumann`
  (Kwok-Neumann form), :func:`gamma_sl_girifalco_good` (interaction parameter phi),
  :func:`gamma_sl_owrk` (dispersive/polar components), and the seed paper's "ideal" rule
  :func:`gamma_sl_ideal` (mole-fraction line between the pure liquids' gamma_sl).
  :func:`gamma_sl` dispatches on ``eos``.
* Complete wetting is a result, not an error: where the spreading coefficient
  S = gamma_sv - gamma_sl - gamma_lv >= 0 (cos theta >= 1) :func:`young_contact_angle`
  returns 0 deg and :func:`spreads` is True. Where cos theta <= -1 it returns 180 deg.

References
----------
Kwok, Neumann, Adv. Colloid Interface Sci. 81 (1999) 167, doi:10.1016/S0001-8686(98)00087-6.
Li, Neumann, J. Colloid Interface Sci. 148 (1992) 190, doi:10.1016/0021-9797(92)90127-8.
Girifalco, Good, J. Phys. Chem. 61 (1957) 904, doi:10.1021/j150553a013.
Owens, Wendt, J. Appl. Polym. Sci. 13 (1969) 1741, doi:10.1002/app.1969.070130815.
"""

from __future__ import annotations

import numpy as np

from .._validate import choice, finite_array, in_range
from ..errors import ConvergenceError, InputError
from ..physics import wall_tension, young_angle, young_cos

__all__ = [
    "EOS",
    "NEUMANN_BETA",
    "young_contact_angle",
    "young_gamma_sl",
    "spreading_coefficient",
    "spreads",
    "gamma_sl",
    "gamma_sl_neumann",
    "gamma_sl_girifalco_good",
    "gamma_sl_owrk",
    "gamma_sl_ideal",
    "gamma_sv_neumann",
]

EOS = ("neumann", "girifalco-good", "owrk", "ideal")

#: Kwok-Neumann beta = 0.0001247 (m^2/mJ)^2 (Kwok & Neumann 1999), in SI: (m/N)^2 = (m^2/J)^2.
#: 1 mJ/m^2 = 1e-3 N/m, so beta_SI = 0.0001247 * 1e6 = 124.7 (m/N)^2.
NEUMANN_BETA = 0.0001247e6


def _tension(name, value):
    return in_range(name, value, 0.0, None, unit="N/m")


def young_contact_angle(gamma_sv, gamma_sl, gamma_lv):
    """Young contact angle from the three interfacial tensions.

    cos(theta) = (gamma_sv - gamma_sl) / gamma_lv; theta = 0 where cos(theta) >= 1 (the
    liquid spreads: no finite angle) and 180 where cos(theta) <= -1.

    Parameters
    ----------
    gamma_sv : float or array_like
        Solid-vapour tension [N/m], >= 0.
    gamma_sl : float or array_like
        Solid-liquid tension [N/m] (may be negative in some equations of state).
    gamma_lv : float or array_like
        Liquid-vapour tension [N/m], > 0.

    Returns
    -------
    float or ndarray
        theta [deg], in [0, 180].

    Examples
    --------
    >>> round(young_contact_angle(0.040, 0.040 - 0.072 * 0.5, 0.072), 10)
    60.0
    >>> young_contact_angle(0.060, 0.0, 0.022)   # spreads
    0.0
    """
    gsv = _tension("gamma_sv", gamma_sv)
    gsl = finite_array("gamma_sl", gamma_sl)
    glv = in_range("gamma_lv", gamma_lv, 0.0, None, lo_open=True, unit="N/m")
    return _out(young_angle(young_cos(gsv, gsl, glv)))


def young_gamma_sl(theta, gamma_sv, gamma_lv):
    """Solid-liquid tension from a measured contact angle (Young's equation inverted):
    gamma_sl = gamma_sv - gamma_lv cos(theta).

    Parameters
    ----------
    theta : float or array_like
        Measured Young contact angle [deg], 0 <= theta <= 180.
    gamma_sv : float or array_like
        Solid-vapour tension [N/m].
    gamma_lv : float or array_like
        Liquid-vapour tension [N/m], > 0.

    Returns
    -------
    float or ndarray
        gamma_sl [N/m].

    Examples
    --------
    >>> round(young_gamma_sl(90.0, 0.035, 0.072), 12)
    0.035
    """
    th = in_range("theta", theta, 0.0, 180.0, unit="deg")
    gsv = _tension("gamma_sv", gamma_sv)
    glv = in_range("gamma_lv", gamma_lv, 0.0, None, lo_open=True, unit="N/m")
    return _out(gsv + wall_tension(glv, th))


def spreading_coefficient(gamma_sv, gamma_sl, gamma_lv):
    """Spreading coefficient S = gamma_sv - gamma_sl - gamma_lv [N/m]; S >= 0 means the
    liquid spreads (complete wetting).

    Parameters
    ----------
    gamma_sv : float or array_like
        Solid-vapour tension [N/m].
    gamma_sl : float or array_like
        Solid-liquid tension [N/m].
    gamma_lv : float or array_like
        Liquid-vapour tension [N/m], > 0.

    Returns
    -------
    float or ndarray
        S [N/m].

    Examples
    --------
    >>> round(spreading_coefficient(0.060, 0.010, 0.022), 15)
    0.028
    """
    gsv = _tension("gamma_sv", gamma_sv)
    gsl = finite_array("gamma_sl", gamma_sl)
    glv = in_range("gamma_lv", gamma_lv, 0.0, None, lo_open=True, unit="N/m")
    return _out(gsv - gsl - glv)


def spreads(gamma_sv, gamma_sl, gamma_lv):
    """True where the spreading coefficient is >= 0 (no finite contact angle).

    Parameters
    ----------
    gamma_sv, gamma_sl, gamma_lv : float or array_like
        Solid-vapour, solid-liquid and liquid-vapour tensions [N/m].

    Returns
    -------
    bool or ndarray of bool

    Examples
    --------
    >>> bool(spreads(0.060, 0.0, 0.022)), bool(spreads(0.030, 0.010, 0.072))
    (True, False)
    """
    s = np.asarray(spreading_coefficient(gamma_sv, gamma_sl, gamma_lv)) >= 0.0
    return bool(s) if s.ndim == 0 else s


# --- equations of state ---------------------------------------------------------------

def gamma_sl_neumann(gamma_sv, gamma_lv, beta: float = NEUMANN_BETA):
    """Neumann's equation of state (Kwok-Neumann form):

    gamma_sl = gamma_lv + gamma_sv - 2 sqrt(gamma_lv gamma_sv) exp(-beta (gamma_lv - gamma_sv)^2)

    which with Young's equation gives
    cos(theta) = -1 + 2 sqrt(gamma_sv/gamma_lv) exp(-beta (gamma_lv - gamma_sv)^2).

    Parameters
    ----------
    gamma_sv, gamma_lv : float or array_like
        Solid-vapour and liquid-vapour tensions [N/m].
    beta : float
        [(m/N)^2]; default 124.7 = 0.0001247 (m^2/mJ)^2 (Kwok & Neumann 1999).

    Returns
    -------
    float or ndarray
        gamma_sl [N/m].

    Examples
    --------
    >>> round(gamma_sl_neumann(0.030, 0.030), 15)   # identical tensions: zero
    0.0
    """
    gsv = _tension("gamma_sv", gamma_sv)
    glv = _tension("gamma_lv", gamma_lv)
    in_range("beta", beta, 0.0, None, unit="(m/N)^2")
    return _out(glv + gsv - 2.0 * np.sqrt(glv * gsv) * np.exp(-beta * (glv - gsv) ** 2))


def gamma_sv_neumann(theta, gamma_lv, beta: float = NEUMANN_BETA, *, tol: float = 1e-14):
    """Solid-vapour tension from a measured contact angle through Neumann's equation of
    state (the root of cos(theta) = -1 + 2 sqrt(gamma_sv/gamma_lv) exp(-beta (gamma_lv -
    gamma_sv)^2) on 0 < gamma_sv <= gamma_lv, where the right side rises monotonically).

    Parameters
    ----------
    theta : float or array_like
        Contact angle [deg], 0 < theta < 180.
    gamma_lv : float or array_like
        Liquid-vapour tension of the probe liquid [N/m].
    beta : float
        [(m/N)^2], default 124.7.
    tol : float
        Absolute tolerance on gamma_sv [N/m].

    Returns
    -------
    float or ndarray
        gamma_sv [N/m].

    Examples
    --------
    >>> g = gamma_sv_neumann(82.0, 0.0727)
    >>> round(float(young_contact_angle(g, gamma_sl_neumann(g, 0.0727), 0.0727)), 9)
    82.0
    """
    th = in_range("theta", theta, 0.0, 180.0, lo_open=True, hi_open=True, unit="deg")
    glv = in_range("gamma_lv", gamma_lv, 0.0, None, lo_open=True, unit="N/m")
    th, glv = np.broadcast_arrays(th, glv)
    target = np.cos(np.radians(th))
    lo = np.zeros_like(glv)
    hi = glv.copy()
    # bisection: 2^-80 of the bracket is far below tol for any physical gamma_lv
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        c = -1.0 + 2.0 * np.sqrt(mid / glv) * np.exp(-beta * (glv - mid) ** 2)
        up = c < target
        lo = np.where(up, mid, lo)
        hi = np.where(up, hi, mid)
        if np.all(hi - lo < tol):
            break
    else:
        raise ConvergenceError("gamma_sv_neumann bisection", 80, float(np.max(hi - lo)),
                               {"theta": th, "gamma_lv": glv})
    return _out(0.5 * (lo + hi))


def gamma_sl_girifalco_good(gamma_sv, gamma_lv, phi=1.0):
    """Girifalco-Good: gamma_sl = gamma_sv + gamma_lv - 2 phi sqrt(gamma_sv gamma_lv).

    Parameters
    ----------
    gamma_sv, gamma_lv : float or array_like
        Tensions [N/m].
    phi : float or array_like
        Interaction parameter [-], 0 < phi <= 1.2 (1 for purely dispersive pairs with
        similar molecular sizes, Girifalco & Good 1957). Default 1.

    Examples
    --------
    >>> round(gamma_sl_girifalco_good(0.04, 0.04), 15)
    0.0
    """
    gsv = _tension("gamma_sv", gamma_sv)
    glv = _tension("gamma_lv", gamma_lv)
    ph = in_range("phi", phi, 0.0, 1.2, lo_open=True)
    return _out(gsv + glv - 2.0 * ph * np.sqrt(gsv * glv))


def gamma_sl_owrk(gamma_sv_d, gamma_sv_p, gamma_lv_d, gamma_lv_p):
    """Owens-Wendt-Rabel-Kaelble:
    gamma_sl = gamma_sv + gamma_lv - 2 (sqrt(gamma_sv^d gamma_lv^d) + sqrt(gamma_sv^p gamma_lv^p))
    with gamma = gamma^d + gamma^p for both phases.

    Parameters
    ----------
    gamma_sv_d, gamma_sv_p : float or array_like
        Dispersive and polar parts of the solid's surface tension [N/m].
    gamma_lv_d, gamma_lv_p : float or array_like
        Dispersive and polar parts of the liquid's surface tension [N/m].

    Examples
    --------
    >>> round(gamma_sl_owrk(0.02, 0.01, 0.02, 0.01), 15)   # same split: zero
    0.0
    """
    sd = _tension("gamma_sv_d", gamma_sv_d)
    sp = _tension("gamma_sv_p", gamma_sv_p)
    ld = _tension("gamma_lv_d", gamma_lv_d)
    lp = _tension("gamma_lv_p", gamma_lv_p)
    return _out(sd + sp + ld + lp - 2.0 * (np.sqrt(sd * ld) + np.sqrt(sp * lp)))


def gamma_sl_ideal(x, gamma_sl_pure):
    """The seed paper's "ideal" (Raoult-like) solid-liquid tension: the mole-fraction line
    gamma_sl = sum_i x_i gamma_sl,i between the pure liquids' solid-liquid tensions.

    Parameters
    ----------
    x : array_like, shape (..., n)
        Mole fractions of the n components (last axis), each row summing to 1.
    gamma_sl_pure : array_like, shape (n,) or (..., n)
        The pure liquids' gamma_sl on this solid [N/m].

    Returns
    -------
    float or ndarray
        gamma_sl [N/m], shape ``x.shape[:-1]``.

    Examples
    --------
    >>> round(float(gamma_sl_ideal([0.25, 0.75], [0.010, 0.002])), 15)
    0.004
    """
    X = in_range("x", x, 0.0, 1.0)
    if X.ndim == 0:
        raise InputError("x", x, "mole fractions with the components on the last axis")
    if np.any(np.abs(X.sum(axis=-1) - 1.0) > 1e-9):
        raise InputError("x", x, "mole fractions summing to 1 along the last axis (within 1e-9)")
    g = finite_array("gamma_sl_pure", gamma_sl_pure)
    if g.shape[-1] != X.shape[-1]:
        raise InputError("gamma_sl_pure", gamma_sl_pure, f"{X.shape[-1]} values, one per component")
    return _out(np.sum(X * g, axis=-1))


def gamma_sl(gamma_sv, gamma_lv, eos: str = "neumann", **params):
    """Solid-liquid tension from gamma_sv and gamma_lv by an equation of state.

    Parameters
    ----------
    gamma_sv, gamma_lv : float or array_like
        Tensions [N/m].
    eos : {"neumann", "girifalco-good", "owrk"}
        ``"neumann"`` takes ``beta`` [(m/N)^2]; ``"girifalco-good"`` takes ``phi`` [-];
        ``"owrk"`` needs ``gamma_sv_d`` and ``gamma_lv_d`` [N/m] (polar parts are the
        remainders). The mixture rule ``"ideal"`` needs the pure liquids' values: use
        :func:`gamma_sl_ideal` (or :func:`mixwet.properties.wetting_inputs.wetting_inputs`).

    Returns
    -------
    float or ndarray
        gamma_sl [N/m].

    Examples
    --------
    >>> round(float(gamma_sl(0.04, 0.04, "girifalco-good")), 15)
    0.0
    """
    eos = choice("eos", eos, EOS)
    if eos == "neumann":
        return gamma_sl_neumann(gamma_sv, gamma_lv, **params)
    if eos == "girifalco-good":
        return gamma_sl_girifalco_good(gamma_sv, gamma_lv, **params)
    if eos == "owrk":
        try:
            sd, ld = params.pop("gamma_sv_d"), params.pop("gamma_lv_d")
        except KeyError:
            raise InputError("eos", eos, "owrk with gamma_sv_d and gamma_lv_d [N/m] given") from None
        if params:
            raise InputError("params", sorted(params), "only gamma_sv_d, gamma_lv_d for owrk")
        gsv = _tension("gamma_sv", gamma_sv)
        glv = _tension("gamma_lv", gamma_lv)
        sd = in_range("gamma_sv_d", sd, 0.0, None, unit="N/m")
        ld = in_range("gamma_lv_d", ld, 0.0, None, unit="N/m")
        if np.any(sd > gsv) or np.any(ld > glv):
            raise InputError("gamma_sv_d", sd, "dispersive parts not above the totals")
        return gamma_sl_owrk(sd, gsv - sd, ld, glv - ld)
    raise InputError("eos", eos, "neumann, girifalco-good or owrk here; 'ideal' needs the pure "
                     "components: use gamma_sl_ideal or wetting_inputs")


def _out(a):
    a = np.asarray(a, dtype=float)
    return float(a) if a.ndim == 0 else a
