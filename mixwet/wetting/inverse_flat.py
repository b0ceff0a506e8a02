"""The flat-substrate inverse: the contact angle from a footprint (base diameter or area).

For a volatile liquid the contact angle is hard to measure but the wetted area (or the
mark it leaves) is not. Given the footprint, the volume and the liquid's properties this
returns the equilibrium contact angle, gamma_sl through Young's equation and the
sensitivity d(theta)/d(diameter), so a measurement error can be propagated. The public
entry point is :func:`mixwet.wetting.inverse.contact_angle_from_footprint`, which also
takes striped and grooved substrates (:mod:`.inverse_patterned`).

* No gravity (rho g = 0): closed form from the spherical cap, t = tan(theta/2) the real
  root of t^3 + 3 t = 6 V / (pi a^3); every footprint is possible.
* With gravity: a 1-D root on theta over the axisymmetric tier (safeguarded secant from
  the cap's angle, bisection fallback inside [0.5, 179.5] deg); the base
  diameter falls monotonically with theta, and footprints outside what theta in
  [0.5, 179.5] deg gives are refused with an :class:`InputError`.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass

from .._validate import in_range
from ..errors import ConvergenceError, InputError
from .scene import STANDARD_GRAVITY, Scene

__all__ = ["flat_angle_from_footprint", "FootprintResult", "THETA_RANGE"]



THETA_RANGE = (0.5, 179.5)  # [deg], validated range of the axisymmetric tier


@dataclass(frozen=True)
class FootprintResult:
    """Contact angle inferred from a footprint.

    Attributes
    ----------
    contact_angle : float
        Equilibrium (Young) contact angle [deg].
    gamma_sl : float or None
        Solid-liquid tension gamma_sv - gamma_lv cos(theta) [N/m] (None without gamma_sv);
        a negative value is returned as computed, with a :class:`MixwetWarning` (the inputs
        are then inconsistent).
    dtheta_ddiameter : float
        Sensitivity d(theta)/d(base diameter) at fixed volume [deg/m] (negative).
    base_diameter : float
        The footprint diameter used [m].
    tier : str
        ``"cap"`` (closed form) or ``"axisym"``.
    converged : bool
        True if the root met ``tol``.
    iterations : int
        Forward solves used (0 for the closed form).
    error_estimate : float
        Estimated relative error of ``contact_angle`` [-].
    wall_time : float
        [s]
    """

    contact_angle: float
    gamma_sl: float | None
    dtheta_ddiameter: float
    base_diameter: float
    tier: str
    converged: bool
    iterations: int
    error_estimate: float
    wall_time: float

    def to_dict(self) -> dict:
        """JSON-ready record with SI-suffixed keys."""
        d = asdict(self)
        return {"contact_angle_deg": d["contact_angle"], "gamma_sl_N_per_m": d["gamma_sl"],
                "dtheta_ddiameter_deg_per_m": d["dtheta_ddiameter"],
                "base_diameter_m": d["base_diameter"], "tier": d["tier"],
                "converged": d["converged"], "iterations": d["iterations"],
                "error_estimate": d["error_estimate"], "solve_seconds": d["wall_time"]}


def flat_angle_from_footprint(*, volume, surface_tension, diameter=None, contact_area=None,
                              density=0.0, gravity=STANDARD_GRAVITY, gamma_sv=None,
                              tol=None) -> FootprintResult:
    """Equilibrium contact angle of a sessile drop on a flat substrate from its base diameter
    or contact area.

    Parameters
    ----------
    volume : float
        Drop volume V [m^3], > 0.
    surface_tension : float
        gamma_lv [N/m], > 0.
    diameter : float, optional
        Measured base (footprint) diameter [m]. Give exactly one of ``diameter`` and
        ``contact_area``.
    contact_area : float, optional
        Measured wetted area [m^2]; diameter = 2 sqrt(area / pi).
    density : float
        Liquid density [kg/m^3], >= 0 (0: no gravity, closed form).
    gravity : float
        Gravitational acceleration [m/s^2], >= 0.
    gamma_sv : float, optional
        Solid-vapour tension of the substrate [N/m]; gives gamma_sl by Young's equation.
    tol : float, optional
        Relative tolerance of the angle [-] (with gravity), 1e-11 <= tol < 1, default 1e-10.

    Returns
    -------
    FootprintResult

    Raises
    ------
    InputError
        Bad input, or a footprint no drop of this volume can have (with gravity: outside
        the diameters of theta in [0.5, 179.5] deg).

    Examples
    --------
    >>> r = flat_angle_from_footprint(volume=1.0, surface_tension=1.0, diameter=2 * 0.9974575453)
    >>> round(r.contact_angle, 8), r.tier   # cap of V = 1 with a = 0.9974575453 has theta = 60
    (60.0, 'cap')
    """
    if tol is None:
        tol = 1e-10
    t0 = time.perf_counter()
    V = float(in_range("volume", volume, 0, None, lo_open=True, unit="m^3"))
    gamma = float(in_range("surface_tension", surface_tension, 0, None, lo_open=True, unit="N/m"))
    rho = float(in_range("density", density, 0, None, unit="kg/m^3"))
    g = float(in_range("gravity", gravity, 0, None, unit="m/s^2"))
    tol = float(in_range("tol", tol, 1e-11, 1, hi_open=True, unit="relative"))
    if (diameter is None) == (contact_area is None):
        raise InputError("diameter", diameter, "exactly one of diameter [m] and contact_area [m^2]")
    if diameter is not None:
        D = float(in_range("diameter", diameter, 0, None, lo_open=True, unit="m"))
    else:
        A = float(in_range("contact_area", contact_area, 0, None, lo_open=True, unit="m^2"))
        D = 2.0 * math.sqrt(A / math.pi)
    gsv = None if gamma_sv is None else float(in_range("gamma_sv", gamma_sv, 0, None, unit="N/m"))

    from .cap import cap_angle_from_base

    a = D / 2.0
    theta = cap_angle_from_base(V, a)
    if rho * g == 0.0:
        t = math.tan(math.radians(theta) / 2.0)
        dth_dD = -math.degrees(t * (3.0 + t * t) / (a * (1.0 + t * t) ** 2))
        return FootprintResult(theta, _young(gsv, gamma, theta), dth_dD, D, "cap", True, 0,
                               4e-16 * 10, time.perf_counter() - t0)

    from .axisym import solve_axisym

    fwd_tol = max(tol / 30.0, 1e-11)
    count = [0]

    def diam(theta_deg, t=fwd_tol):
        count[0] += 1
        return solve_axisym(Scene(V, gamma, theta_deg, density=rho, gravity=g), tol=t,
                            n_profile=2, verify=False).base_diameter

    lo, hi = THETA_RANGE
    # range check at 1e-6 first (cheap), tightened only for a footprint right at a limit
    d_lo, d_hi = diam(lo, max(fwd_tol, 1e-6)), diam(hi, max(fwd_tol, 1e-6))   # d_lo > d_hi
    if not d_hi * (1 - 1e-5) <= D <= d_lo * (1 + 1e-5):
        raise InputError("diameter", D, f"{d_hi:.6g} <= diameter <= {d_lo:.6g} [m] (the base "
                         f"diameters of a {V:.3g} m^3 drop with theta in [{lo}, {hi}] deg)")
    if not d_hi * (1 + 1e-5) <= D <= d_lo * (1 - 1e-5):
        d_lo, d_hi = diam(lo), diam(hi)
        if not d_hi <= D <= d_lo:
            raise InputError("diameter", D, f"{d_hi:.6g} <= diameter <= {d_lo:.6g} [m] (the base "
                             f"diameters of a {V:.3g} m^3 drop with theta in [{lo}, {hi}] deg)")
    f = lambda th: math.log(diam(th) / D)  # noqa: E731  decreasing in theta
    # safeguarded secant from the cap's angle (gravity widens the base, so the answer is larger)
    blo, bhi = lo, hi                         # f(blo) > 0 > f(bhi)
    t0_ = min(max(theta, lo + 0.1), hi - 0.1)
    t1_ = min(max(t0_ * 1.02, lo + 0.2), hi - 0.05)
    f0, f1 = f(t0_), f(t1_)
    slope = math.nan
    for _ in range(60):
        for t_, f_ in ((t0_, f0), (t1_, f1)):
            if f_ > 0:
                blo = max(blo, t_)
            else:
                bhi = min(bhi, t_)
        if f1 == f0 or t1_ == t0_:
            break
        slope = (f1 - f0) / (t1_ - t0_)
        tn = t1_ - f1 / slope
        if not blo < tn < bhi:
            tn = 0.5 * (blo + bhi)
        if abs(tn - t1_) <= tol * 1e-2 * tn:
            t1_ = tn
            break
        t0_, f0 = t1_, f1
        t1_, f1 = tn, f(tn)
    else:
        raise ConvergenceError("inverse: secant on theta did not converge", count[0],
                               abs(f1), {"theta_deg": t1_, "diameter": D})
    theta = t1_
    # d(theta)/dD from the last secant slope d(ln D)/d(theta) (~1e-5 relative: the secant
    # pair is ~0.02 theta apart at worst; tests/wetting/test_inverse.py checks 1e-4)
    dth_dD = 1.0 / (slope * D) if math.isfinite(slope) and slope != 0 else math.nan
    if not math.isfinite(dth_dD):
        h = max(theta * 1e-5, 1e-7)
        dth_dD = 2 * h / (diam(theta + h) - diam(theta - h))
    err = max(tol * 1e-2, fwd_tol * abs(D * dth_dD) / theta)
    return FootprintResult(theta, _young(gsv, gamma, theta), dth_dD, D, "axisym", err <= tol,
                           count[0], err, time.perf_counter() - t0)


def _young(gsv, gamma, theta):
    if gsv is None:
        return None
    gsl = gsv - gamma * math.cos(math.radians(theta))
    if gsl < 0:
        import warnings

        from ..errors import MixwetWarning

        warnings.warn(f"Young's equation gives gamma_sl = {gsl:.4g} N/m < 0: the footprint's "
                      f"angle ({theta:.4g} deg) and gamma_sv = {gsv:.4g} N/m are inconsistent "
                      "(the liquid wets better than that substrate energy allows)",
                      MixwetWarning, stacklevel=3)
    return gsl
