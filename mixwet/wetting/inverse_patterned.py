"""The Young angle from a footprint on a striped or grooved substrate (patterned inverse).

A drop on grooves or stripes running along x is elongated along them: its footprint has a
diameter along the pattern, D_par, and one across it, D_perp, and neither is the footprint
of a drop on the flat material. Given either or both (or the contact area), the volume and
the liquid, :func:`patterned_angle_from_footprint` returns the Young angle theta_Y of the
substrate material (on stripes: of the material between them, the stripes keep their own
angle) that reproduces them through the mesh tier, with the groove model that
:func:`mixwet.solve` chooses (explicit grooves or the effective model). This module drives
the dispatcher, so it sits above the tiers; no tier imports it.

Method (each forward solve is a mesh solve costing seconds, so few are used):

1. Start: the footprint read on the flat material (:func:`_reading`: the axisymmetric
   inverse of the area-equivalent diameter and of D_par, tens of milliseconds) gives an
   apparent angle theta_a, mapped to theta_Y by Wenzel's cos theta_a = r cos theta_Y
   (grooves of roughness r) or Cassie's area-weighted cosines (stripes).
2. Slopes: the second forward solve lies where the reading, corrected by its own error at
   the first (the reading of the first solve's footprint), puts the answer: theta_2 =
   theta_1 + R(O^meas) - R(O(theta_1)) (the reading's bias varies slowly with theta_Y), at
   most ``PROBE_MAX`` from theta_1 and at least ``PROBE_MIN`` and the span over which the
   first solve resolves a change (2.5 times the reading's change as D_par moves by its
   resolution sigma; on coarse explicit grooves several degrees), upwards where that span
   is more than twice the corrected distance (towards wetting the pattern holds the line,
   and the footprint can fall and rise within its resolution). The two give
   s_i = dO_i/dtheta for the observables O_i (D_par, D_perp, contact area), widened while
   no given observable changes by more than twice its resolution sigma_i over the span, but
   not into another regime than the first solve's.
3. One residual, with the slopes held fixed,

       c(theta) = sum_i s_i (O_i(theta) - O_i^meas) / sigma_i^2,

   the Gauss-Newton normal equation of the weighted least-squares fit of one theta_Y to the
   given observables (with one observable, its root). c increases with theta wherever each
   O_i is monotone; it is bracketed (a rise through zero between neighbouring solved
   points) by secant steps from the two (1.3x the predicted
   distance, at least the xtol below, at most 4x the last step) and solved by Brent's method
   (:func:`scipy.optimize.brentq`) to ``xtol`` = a third of the angle error the forward
   solves cause, by their tolerance or by the resolution sigma_i of the bracket's two solves
   (below) where that is larger (at least 1e-4 deg). The slopes are then replaced by local secants at
   the answer and the fit repeated (from the solved points) where they differ by > 30 %.
4. Checks: c must rise with theta over the solved points of the answer's regime (model
   branch: explicit or effective grooves, pinning state) to within the solves' resolution,
   else ConvergenceError (the fit may have another solution); a final bracket whose ends lie
   in different regimes means the footprint falls in the gap a regime change leaves:
   InputError. A forward solve the mesh tier fails is replaced by one 0.5 deg away
   (isolated failures occur); at the ends of the range the search retreats instead.

Resolution sigma_i of an observable (its bound as the model computes it): the forward
solve's error estimate times the value, plus for D_perp one period q of the pattern (the
contact line across grooves or stripes sits at one of the pinned positions a period apart
on each side, so D_perp moves in steps of 2 q, and nearby theta_Y can land on different
ones: half a step), for D_par that half step's effect through the volume (``_COUPLING``
times q / D_perp, relative) and for the area the half step times D_par * pi / 4.
A given measurement uncertainty u_i adds in quadrature to the weights.

Errors reported: ``contact_angle_error`` [deg] = sum_i |dtheta/dO_i| sigma_i (bounds add)
plus half the final bracket; ``contact_angle_uncertainty`` [deg] = the quadrature sum of
|dtheta/dO_i| u_i over the measurement uncertainties given. With two or more observables
the fit tests the groove model: ``misfit`` is chi^2 = sum_i ((O_i(theta) - O_i^meas) /
sigma_i)^2 at the fit (n - 1 degrees of freedom), and ``angle_from`` the angle each
observable alone gives (linearised about the fit).

Validity: theta_Y in ``THETA_RANGE_PATTERNED`` = [5, 120] deg, and on grooves above the
wicking bound r cos theta_Y < 1 (1 deg margin); the mesh tier was measured to fail at
150 deg on a sinusoidal groove. One diameter on a substrate with several regimes (the
effective model's as-deposited and Gibbs-pinned widths) can have one answer in each; the
result names the regime of the one found. Give both diameters to tell them apart.
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, field

from .._validate import in_range
from ..errors import ConvergenceError, InputError, MixwetWarning
from .scene import STANDARD_GRAVITY, Scene
from .substrate import Grooved, Striped

__all__ = ["patterned_angle_from_footprint", "PatternedFootprintResult", "theta_domain",
           "THETA_RANGE_PATTERNED", "PROBE_MIN", "PROBE_MAX", "regime_of"]

THETA_RANGE_PATTERNED = (5.0, 120.0)  # [deg]
PROBE_MIN = 0.25                      # [deg], least distance of the first slope probe
PROBE_MAX = 10.0                      # [deg], largest distance of the first slope probe
_WICK_MARGIN = 1.0                    # [deg] above the wicking bound acos(1/r)
_END_RESOLUTION = 1.0                 # [deg] to which a range end the mesh cannot reach is found
_NEIGHBOUR = 0.5                      # [deg] offset of the substitute for a failed forward solve
# relative change of D_par per relative change of D_perp when the line across the pattern
# moves by a period at fixed theta_Y: measured -0.35 (explicit sinusoid, pitch 250 um, depth
# 12.5 um, 9 uL, theta_Y 59.02 / 59.04 deg: D_perp 4.077 -> 4.488 mm, D_par 4.444 -> 4.300
# mm); 0.5 with margin
_COUPLING = 0.5
OBSERVABLES = ("diameter_parallel", "diameter_perpendicular", "contact_area")
_FIELD = {"diameter_parallel": "base_diameter_parallel",
          "diameter_perpendicular": "base_diameter_perpendicular",
          "contact_area": "contact_area"}
_UNIT = {"diameter_parallel": "m", "diameter_perpendicular": "m", "contact_area": "m^2"}


@dataclass(frozen=True)
class PatternedFootprintResult:
    """Young angle inferred from a footprint on a striped or grooved substrate.

    Attributes
    ----------
    contact_angle : float
        Young angle theta_Y of the substrate material [deg].
    gamma_sl : float or None
        gamma_sv - gamma_lv cos(theta_Y) [N/m] (None without gamma_sv).
    contact_angle_error : float
        Bound on the error of ``contact_angle`` from the forward model's resolution (its error
        estimate and the pattern's width quantisation, propagated through the sensitivities)
        plus the root's half bracket [deg].
    contact_angle_uncertainty : float or None
        The measurement uncertainties given, propagated [deg] (None if none given).
    error_estimate : float
        ``contact_angle_error / contact_angle`` [-].
    dtheta_ddiameter_parallel, dtheta_ddiameter_perpendicular : float
        Sensitivities d(theta_Y)/d(D_par), d(theta_Y)/d(D_perp) [deg/m] at fixed volume,
        each with the other observables free (secants over the widest span of solved
        points in the answer's regime); NaN where that diameter does not change over it.
    dtheta_dcontact_area : float
        d(theta_Y)/d(A) [deg/m^2], likewise.
    diameter_parallel, diameter_perpendicular, contact_area : float or None
        The measured values used [m], [m^2] (None if not given).
    fitted : dict
        The forward model's D_par, D_perp [m] and area [m^2] at ``contact_angle``
        (interpolated between the final bracket's solves), keys as the observables.
    angle_from : dict
        Per given observable: the angle it alone gives [deg], linearised about the fit.
    gain : dict
        Per given observable: d(contact_angle)/d(measured value) of the fit [deg/m],
        [deg/m^2] (w_i s_i / sum_j w_j s_j^2), to move the answer to first order when a
        measurement moves (propagation without new solves).
    misfit : float
        chi^2 of the fit (0 with one observable) [-].
    misfit_dof : int
        Degrees of freedom of ``misfit`` (observables given - 1).
    at_jump : bool
        True if the final bracket straddles a jump of the forward footprint larger than its
        resolution (the model switches contact-line state there, e.g. between pinned
        positions on explicit grooves): the answer is the switching angle, and another
        state's branch may reach the measurement within ``contact_angle_error``.
    regime : str
        Model branch at the answer, e.g. ``"effective, Gibbs limit"``,
        ``"explicit, wenzel"``, ``"striped"``.
    tier : str
        ``"mesh"``.
    converged : bool
        True if the root met its tolerance and the forward solves at its final bracket met
        theirs (a forward solve that misses ``tol`` is used with its larger error estimate,
        which ``contact_angle_error`` then carries, and makes this False).
    iterations : int
        Forward (mesh) solves used.
    forward_tol : float
        Tolerance of the forward solves [-].
    wall_time : float
        [s]
    samples : tuple
        The forward solves: (theta_Y [deg], D_par [m], D_perp [m], area [m^2],
        error estimate [-], regime).
    forward : DropResult or None
        The forward solve at exactly ``contact_angle`` where the search evaluated it there
        (Brent's answer is an evaluated point), else None: the drop the answer describes,
        for reuse without a new solve.
    """

    contact_angle: float
    gamma_sl: float | None
    contact_angle_error: float
    contact_angle_uncertainty: float | None
    error_estimate: float
    dtheta_ddiameter_parallel: float
    dtheta_ddiameter_perpendicular: float
    dtheta_dcontact_area: float
    diameter_parallel: float | None
    diameter_perpendicular: float | None
    contact_area: float | None
    fitted: dict
    angle_from: dict
    gain: dict
    misfit: float
    misfit_dof: int
    at_jump: bool
    regime: str
    tier: str
    converged: bool
    iterations: int
    forward_tol: float
    wall_time: float
    samples: tuple = field(default=(), repr=False)
    forward: object = field(default=None, repr=False, compare=False)

    def to_dict(self) -> dict:
        """JSON-ready record with SI-suffixed keys."""
        out = {"contact_angle_deg": self.contact_angle, "gamma_sl_N_per_m": self.gamma_sl,
               "contact_angle_error_deg": self.contact_angle_error,
               "contact_angle_uncertainty_deg": self.contact_angle_uncertainty,
               "error_estimate": self.error_estimate,
               "dtheta_ddiameter_parallel_deg_per_m": self.dtheta_ddiameter_parallel,
               "dtheta_ddiameter_perpendicular_deg_per_m": self.dtheta_ddiameter_perpendicular,
               "dtheta_dcontact_area_deg_per_m2": self.dtheta_dcontact_area,
               "diameter_parallel_m": self.diameter_parallel,
               "diameter_perpendicular_m": self.diameter_perpendicular,
               "contact_area_m2": self.contact_area}
        for k, v in self.fitted.items():
            out[f"fitted_{k}_{'m2' if k == 'contact_area' else 'm'}"] = v
        for k, v in self.angle_from.items():
            out[f"angle_from_{k}_deg"] = v
        for k, v in self.gain.items():
            out[f"gain_{k}_deg_per_{'m2' if k == 'contact_area' else 'm'}"] = v
        out.update({"misfit": self.misfit, "misfit_dof": self.misfit_dof,
                    "at_jump": self.at_jump, "regime": self.regime,
                    "tier": self.tier, "converged": self.converged,
                    "iterations": self.iterations, "forward_tol": self.forward_tol,
                    "solve_seconds": self.wall_time})
        return out


def theta_domain(substrate) -> tuple[float, float]:
    """The searched range of theta_Y [deg]: ``THETA_RANGE_PATTERNED``, on grooves raised to
    1 deg above the wicking bound acos(1/r) (r cos theta_Y >= 1 wicks: no drop).

    Parameters
    ----------
    substrate : Striped or Grooved
        The pattern; a groove's roughness r [-] sets the lower end.

    Examples
    --------
    >>> from mixwet.wetting.substrate import Grooved
    >>> lo, hi = theta_domain(Grooved(pitch=1.6e-6, depth=2e-7, profile="rectangular",
    ...                               ridge_width=1.15e-6))
    >>> round(lo, 4), hi        # r = 1.25: acos(0.8) = 36.8699 deg
    (37.8699, 120.0)
    """
    lo, hi = THETA_RANGE_PATTERNED
    if isinstance(substrate, Grooved) and substrate.roughness > 1.0:
        lo = max(lo, math.degrees(math.acos(1.0 / substrate.roughness)) + _WICK_MARGIN)
    return lo, hi


def _period(sub) -> float:
    return sub.pitch if isinstance(sub, Grooved) else sub.period


def regime_of(r) -> str:
    """The model branch of a forward solve: ``"wicks"`` (the grooves take the liquid),
    ``"effective, <pinning state>"``, ``"explicit, <groove state>"``, ``"striped"`` or
    ``"mesh"``; for a drop of another tier its tier name.

    Parameters
    ----------
    r : DropResult

    Examples
    --------
    >>> from mixwet import Scene, solve
    >>> regime_of(solve(Scene(9e-9, 0.072, 60.0)))
    'cap'
    """
    if r.spreads:
        return "wicks" if r.extra.get("r_cos_theta_y") is not None else "spreads"
    if r.tier != "mesh":
        return str(r.tier)
    return _regime(r)


def _regime(r) -> str:
    if r.spreads:
        return "wicks"
    ex = r.extra
    model = ex.get("grooves")
    if model is None:
        return "striped" if "stripe_smoothing_m" in ex else "mesh"
    state = ex.get("pinning") if model == "effective" else ex.get("groove_state")
    return f"{model}, {state}" if state else str(model)


class _Sample:
    __slots__ = ("theta", "values", "sigma", "err", "regime", "warnings", "converged", "result")

    def __init__(self, theta, r, q, caught):
        self.theta = theta
        self.result = r
        self.converged = bool(r.converged)
        self.values = {k: float(getattr(r, f)) for k, f in _FIELD.items()}
        self.err = float(r.error_estimate)
        v = self.values
        half = q / v["diameter_perpendicular"]     # half a width step, relative
        self.sigma = {"diameter_parallel": self.err * v["diameter_parallel"]
                      + _COUPLING * half * v["diameter_parallel"],
                      "diameter_perpendicular": self.err * v["diameter_perpendicular"] + q,
                      "contact_area": self.err * v["contact_area"]
                      + q * v["diameter_parallel"] * math.pi / 4.0}
        self.regime = _regime(r)
        self.warnings = tuple(dict.fromkeys(str(w.message) for w in caught))

    def row(self):
        v = self.values
        return (self.theta, v["diameter_parallel"], v["diameter_perpendicular"],
                v["contact_area"], self.err, self.regime)


def patterned_angle_from_footprint(*, volume, surface_tension, substrate, diameter_parallel=None,
                                   diameter_perpendicular=None, contact_area=None,
                                   uncertainty_parallel=None, uncertainty_perpendicular=None,
                                   uncertainty_area=None, density=0.0, gravity=STANDARD_GRAVITY,
                                   gamma_sv=None, tol=None,
                                   theta_start=None) -> PatternedFootprintResult:
    """Young angle (and gamma_sl) of a striped or grooved substrate from a drop's footprint.

    Parameters
    ----------
    volume : float
        Drop volume V [m^3], > 0.
    surface_tension : float
        gamma_lv [N/m], > 0.
    substrate : Striped or Grooved
        The pattern (x along the grooves / stripes), not axially symmetric.
    diameter_parallel, diameter_perpendicular : float, optional
        Measured footprint extents along and across the pattern [m].
    contact_area : float, optional
        Measured (projected) wetted area [m^2]. Give at least one of the three.
    uncertainty_parallel, uncertainty_perpendicular, uncertainty_area : float, optional
        Standard uncertainties of the measurements [m], [m^2], >= 0: weights of the fit and
        ``contact_angle_uncertainty``.
    density : float
        Liquid density [kg/m^3], >= 0.
    gravity : float
        [m/s^2], >= 0.
    gamma_sv : float, optional
        Solid-vapour tension of the substrate material [N/m]; gives gamma_sl (Young).
    tol : float, optional
        Relative tolerance of the forward mesh solves [-], 1e-5 <= tol <= 1e-2; default the
        mesh tier's (:data:`mixwet.wetting.solve.MESH_DEFAULT_TOL`, 1e-3).
    theta_start : float, optional
        Start angle [deg] instead of the flat reading, e.g. the answer at a neighbouring
        composition of a grid (saves bracketing solves; the answer does not depend on it
        where the fit has one solution).

    Returns
    -------
    PatternedFootprintResult

    Raises
    ------
    InputError
        Bad input; a footprint no drop of this volume has on this substrate for theta_Y in
        :func:`theta_domain` (the message gives the range reached at its ends; beyond the
        lower end the grooves wick); a footprint in the gap of a regime change.
    ConvergenceError
        A forward solve failed, the root did not converge, or the footprint is not
        monotone in theta_Y within a regime.

    Examples
    --------
    >>> from mixwet.wetting.substrate import Grooved
    >>> from mixwet import Scene, solve
    >>> sub = Grooved(pitch=250e-6, depth=12.5e-6)     # sinusoid, ~18 grooves under the drop
    >>> fwd = solve(Scene(9e-9, 0.0219, 60.0, density=785.0, substrate=sub))
    >>> r = patterned_angle_from_footprint(volume=9e-9, surface_tension=0.0219, density=785.0,
    ...     substrate=sub, diameter_parallel=fwd.base_diameter_parallel,
    ...     diameter_perpendicular=fwd.base_diameter_perpendicular)   # doctest: +SKIP
    >>> abs(r.contact_angle - 60.0) <= r.contact_angle_error          # doctest: +SKIP
    True
    """
    t0 = time.perf_counter()
    from .solve import MESH_DEFAULT_TOL, solve

    V = float(in_range("volume", volume, 0, None, lo_open=True, unit="m^3"))
    gamma = float(in_range("surface_tension", surface_tension, 0, None, lo_open=True, unit="N/m"))
    rho = float(in_range("density", density, 0, None, unit="kg/m^3"))
    g = float(in_range("gravity", gravity, 0, None, unit="m/s^2"))
    ftol = MESH_DEFAULT_TOL if tol is None else float(
        in_range("tol", tol, 1e-5, 1e-2, unit="relative (forward mesh solves)"))
    sub = substrate
    if not isinstance(sub, (Striped, Grooved)) or sub.axisymmetric:
        raise InputError("substrate", sub, "a Striped or Grooved substrate of depth > 0 (the "
                         "flat inverse takes axially symmetric ones)")
    meas, unc = {}, {}
    for k, v, u, uname in (
            ("diameter_parallel", diameter_parallel, uncertainty_parallel, "uncertainty_parallel"),
            ("diameter_perpendicular", diameter_perpendicular, uncertainty_perpendicular,
             "uncertainty_perpendicular"),
            ("contact_area", contact_area, uncertainty_area, "uncertainty_area")):
        if v is not None:
            meas[k] = float(in_range(k, v, 0, None, lo_open=True, unit=_UNIT[k]))
            if u is not None:
                unc[k] = float(in_range(uname, u, 0, None, unit=_UNIT[k]))
        elif u is not None:
            raise InputError(uname, u, f"given with {k}")
    if not meas:
        raise InputError("diameter_parallel", None, "at least one of diameter_parallel, "
                         "diameter_perpendicular [m] and contact_area [m^2]")
    gsv = None if gamma_sv is None else float(in_range("gamma_sv", gamma_sv, 0, None, unit="N/m"))
    lo, hi = theta_domain(sub)
    q = _period(sub)
    cache: dict[float, _Sample] = {}

    bad: dict[float, ConvergenceError] = {}    # angles whose forward solve failed

    def F(theta):
        theta = float(theta)
        if theta in bad:
            raise bad[theta]
        if theta not in cache:
            scene = Scene(V, gamma, theta, density=rho, gravity=g, substrate=sub)
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", MixwetWarning)
                try:
                    r = solve(scene, tol=ftol)
                except ConvergenceError as e:
                    bad[theta] = ConvergenceError(
                        f"patterned inverse: the forward mesh solve at theta_Y = {theta:.6g} "
                        f"deg failed ({e})", len(cache), e.residual,
                        {"theta_deg": theta, "samples": _rows(cache)})
                    raise bad[theta] from e
            if r.spreads:
                raise ConvergenceError(f"patterned inverse: the forward solve at theta_Y = "
                                       f"{theta:.6g} deg spreads", len(cache),
                                       r.error_estimate, {"theta_deg": theta})
            # a solve that misses tol (converged=False) still carries its honest error
            # estimate, which the resolution sigma propagates; the answer is converged only
            # if the solves at its final bracket are
            cache[theta] = _Sample(theta, r, q, caught)
        return cache[theta]

    def sig2(s, k):
        return s.sigma[k] ** 2 + unc.get(k, 0.0) ** 2

    # 1. start from the flat material's reading of the footprint
    read_meas = _reading(meas, sub, V, gamma, rho, g, lo, hi)
    if theta_start is None:
        th = min(max(read_meas, lo + 1.0), hi - 1.0)
    else:
        th = float(in_range("theta_start", theta_start, lo, hi, unit="deg"))
    # 2. slopes over a span where some given observable moves by more than its resolution
    failed = []            # angles the mesh tier could not solve
    mid = 0.5 * (lo + hi)
    for _ in range(3):     # a start the mesh cannot solve: a neighbour, else towards mid-range
        got = _solve_near(F, th, lo, hi, failed)
        if got is not None:
            a, th = got, got.theta
            break
        th = 0.5 * (th + mid)
    else:
        raise ConvergenceError("patterned inverse: no forward solve at the start angles "
                               f"{', '.join(f'{t:.4g}' for t in failed)} deg", len(failed),
                               float("nan"), {"samples": _rows(cache)})
    # the second solve where the reading puts the root once corrected by its own error at the
    # first solve (the reading of that solve's footprint; its bias varies slowly with theta)
    o_a = {k: a.values[k] for k in meas}
    dist = read_meas - _reading(o_a, sub, V, gamma, rho, g, lo, hi)
    # and at least where the first solve resolves the change: 2.5 times the (no-gravity)
    # reading's change as the observable that follows it (D_par, else the area, else D_perp;
    # a pinned D_perp does not) moves by its resolution sigma (the slopes want 2 sigma)
    k0 = next(k for k in ("diameter_parallel", "contact_area", "diameter_perpendicular")
              if k in meas)
    span = 2.5 * abs(_reading(dict(o_a, **{k0: o_a[k0] + a.sigma[k0]}), sub, V, gamma, 0.0, g,
                              lo, hi) - _reading(o_a, sub, V, gamma, 0.0, g, lo, hi))
    step = math.copysign(min(max(abs(dist), span, PROBE_MIN), PROBE_MAX), dist)
    if span > 2.0 * abs(dist):
        # a coarse resolution, not the root, sets the span: up, where the footprint follows
        # the angle (towards wetting the pattern holds the line, and the model's range ends)
        step = abs(step)
    target = min(max(th + step, lo), hi)
    if abs(target - th) < PROBE_MIN:    # at an end of the range: the other side
        step = -step
        target = min(max(th + step, lo), hi)
    b = _solve_near(F, target, lo, hi, failed) or F(th - step)
    if a.regime != b.regime:        # the probe pair straddles a regime change: other side
        b = _solve_near(F, th - step, lo, hi, failed, None) or b
    for _ in range(3):
        moved = [k for k in meas if abs(b.values[k] - a.values[k])
                 > 2 * max(a.sigma[k], b.sigma[k])]
        if moved:
            break
        nxt = min(max(a.theta + 4 * (b.theta - a.theta), lo), hi)
        if nxt == b.theta:
            break
        got = _solve_near(F, nxt, lo, hi, failed)
        if got is None or got.regime != a.regime:
            break      # slopes across a regime change say nothing of either regime's trend
        b = got
    slopes = {k: (b.values[k] - a.values[k]) / (b.theta - a.theta) for k in meas}
    if all(s == 0.0 for s in slopes.values()):
        raise ConvergenceError("patterned inverse: the footprint does not change with theta_Y "
                               f"between {a.theta:.4g} and {b.theta:.4g} deg", len(cache), 0.0,
                               {"samples": _rows(cache)})
    w = {k: 1.0 / (0.5 * (sig2(a, k) + sig2(b, k))) for k in meas}

    def c(theta):
        s = F(theta)
        return sum(w[k] * slopes[k] * (s.values[k] - meas[k]) for k in meas)

    # 3. bracket by secant steps from the solved points, then Brent
    _check_step(F, min(a.theta, b.theta), max(a.theta, b.theta), w, slopes, cache, meas)
    last_step = abs(b.theta - a.theta)
    pts = sorted((t, c(t)) for t in cache)
    # the smallest bracketing step: the angle the probe pair's resolution leaves uncertain,
    # a third of it as the root's xtol below (the second solve sits near the root)
    min_step = max(_angle_error(meas, slopes, w, {k: max(a.sigma[k], b.sigma[k]) for k in meas})
                   / 3.0, _angle_error(meas, slopes, w, {k: ftol * meas[k] for k in meas}) / 3.0,
                   1e-4)
    for _ in range(16):
        # a rise through zero between neighbouring solves brackets a root (c need not be
        # monotone across a regime change, where a solved point of the other regime may lie)
        if pts[0][1] <= 0.0 <= pts[-1][1] or any(
                p0[1] <= 0.0 <= p1[1] for p0, p1 in zip(pts, pts[1:], strict=False)):
            break
        down = pts[0][1] > 0.0            # every c > 0: the root lies below the solved points
        (ta, ca), (tb, cb) = (pts[0], pts[1]) if down else (pts[-2], pts[-1])
        edge_t, edge_c = (ta, ca) if down else (tb, cb)
        slope = (cb - ca) / (tb - ta)
        want = 1.3 * abs(edge_c / slope) if slope > 0 else 2.0 * last_step
        d = min(max(want, min_step), 4.0 * last_step)
        tn = min(max(edge_t - d if down else edge_t + d, lo), hi)
        if tn == edge_t:                  # at the end of the range without a sign change
            _unreachable(F, meas, lo, hi, sub, V, pts, failed, down)
        # at an end of the range no neighbours: failed ends are costly and the search retreats
        got = _solve_near(F, tn, lo, hi, failed, None if tn in (lo, hi) else _NEIGHBOUR)
        if got is None:
            # the mesh tier cannot solve there or near (e.g. explicit grooves at high
            # angles): search on within the midpoint, to _END_RESOLUTION of the failed angle
            mid = edge_t if abs(tn - edge_t) <= _END_RESOLUTION else 0.5 * (tn + edge_t)
            lo, hi = (mid, hi) if down else (lo, mid)
            continue
        tn = got.theta
        cn = c(tn)
        last_step = abs(tn - edge_t)
        _check_step(F, min(tn, edge_t), max(tn, edge_t), w, slopes, cache, meas)
        pts = sorted(pts + [(tn, cn)])
    else:
        raise ConvergenceError("patterned inverse: no bracket of the root in 16 steps",
                               len(cache), float("nan"), {"samples": _rows(cache)})
    # the sign change nearest the root (solves that did not resolve the slopes lie near it)
    bracket = min(((p0, p1) for p0, p1 in zip(pts, pts[1:], strict=False)
                   if p0[1] <= 0.0 <= p1[1]), key=lambda pr: min(-pr[0][1], pr[1][1]))
    bracket = (bracket[0][0], bracket[1][0])
    # xtol: a third of the angle error the forward solves cause through the slopes, by the
    # tolerance asked or by the bracket's resolution sigma where that is larger (a root
    # resolved below the solves' own resolution only chases their pinning steps)
    dth_fwd = _angle_error(meas, slopes, w, {k: ftol * meas[k] for k in meas})
    ends = (F(bracket[0]), F(bracket[1]))
    dth_res = _angle_error(meas, slopes, w, {k: max(e.sigma[k] for e in ends) for k in meas})
    xtol = max(dth_fwd / 3.0, dth_res / 3.0, 1e-4)
    theta = _brent(c, bracket, xtol, cache)
    # refresh the slopes to local secants at the answer and refit (the first probes may lie
    # far away, where an observable's trend differs); the fit stands when they agree to 30 %
    for _ in range(2):
        regime = _nearest(cache, theta).regime
        local = {k: _local_slope(cache, theta, k, regime) for k in meas}
        local = {k: v for k, v in local.items() if v is not None}
        if all(abs(local[k] - slopes[k]) <= 0.3 * abs(slopes[k]) for k in local):
            break
        slopes.update(local)
        pts = sorted((t, c(t)) for t in cache)
        pairs = [(p0[0], p1[0]) for p0, p1 in zip(pts, pts[1:], strict=False)
                 if p0[1] <= 0.0 <= p1[1]]
        if not pairs:
            raise ConvergenceError("patterned inverse: no sign change of the refitted residual "
                                   "among the solved points", len(cache), float("nan"),
                                   {"samples": _rows(cache)})
        theta = _brent(c, min(pairs, key=lambda br: abs(0.5 * (br[0] + br[1]) - theta)), xtol,
                       cache)
    # 4. final bracket, regime and monotonicity checks
    below = max((s for s in cache.values() if s.theta <= theta and c(s.theta) <= 0),
                key=lambda s: s.theta, default=None)
    above = min((s for s in cache.values() if s.theta >= theta and c(s.theta) >= 0),
                key=lambda s: s.theta, default=None)
    if below is None or above is None:
        below = above = F(theta)
    if below.regime != above.regime:
        e = InputError(next(iter(meas)), next(iter(meas.values())),
                       _gap_message(below, above, meas))
        e.regime = f"regime gap: {below.regime} -> {above.regime}"
        raise e
    regime = below.regime
    _check_monotone(cache, meas, regime, c, w, slopes)
    # sensitivities: local secants over the nearest solves that resolve the change (the
    # map's trend, not its width steps); else over the widest span in this regime
    dth = {}
    for k in OBSERVABLES:
        sl = _local_slope(cache, theta, k, regime, widest=True)
        dth[k] = 1.0 / sl if sl else math.nan
    # the fit's values at theta: linear between the final bracket's solves
    tw = 0.0 if above.theta == below.theta else (theta - below.theta) / (above.theta - below.theta)
    fitted = {k: below.values[k] + tw * (above.values[k] - below.values[k]) for k in OBSERVABLES}
    sigma_model = {k: max(below.sigma[k], above.sigma[k]) for k in meas}
    # a jump: a change across the final bracket beyond the forward error and the trend
    span = above.theta - below.theta
    jump = above is not below and any(
        abs(above.values[k] - below.values[k])
        > 2 * (below.err * below.values[k] + above.err * above.values[k])
        + (2 * span / abs(dth[k]) if math.isfinite(dth[k]) else 0.0) for k in OBSERVABLES)
    # d(theta)/dO_i of the fitted estimator (weights w, slopes s): w_i s_i / sum_j w_j s_j^2
    norm = sum(w[k] * slopes[k] ** 2 for k in meas)
    gain = {k: w[k] * slopes[k] / norm for k in meas}
    err = sum(abs(gain[k]) * sigma_model[k] for k in meas) + 0.5 * (above.theta - below.theta)
    if above is below:
        err += xtol
    u_theta = (math.sqrt(sum((gain[k] * unc[k]) ** 2 for k in unc)) if unc else None)
    chi2 = (sum((fitted[k] - meas[k]) ** 2 / (sigma_model[k] ** 2 + unc.get(k, 0.0) ** 2)
                for k in meas) if len(meas) > 1 else 0.0)
    angle_from = {k: theta + (meas[k] - fitted[k]) / slopes[k] if slopes[k] != 0 else math.nan
                  for k in meas}
    near = below if abs(below.theta - theta) <= abs(above.theta - theta) else above
    for msg in near.warnings:
        warnings.warn(msg, MixwetWarning, stacklevel=3)
    from .inverse_flat import _young

    return PatternedFootprintResult(
        contact_angle=float(theta), gamma_sl=_young(gsv, gamma, theta),
        contact_angle_error=float(err), contact_angle_uncertainty=u_theta,
        error_estimate=float(err / theta),
        dtheta_ddiameter_parallel=dth["diameter_parallel"],
        dtheta_ddiameter_perpendicular=dth["diameter_perpendicular"],
        dtheta_dcontact_area=dth["contact_area"],
        diameter_parallel=meas.get("diameter_parallel"),
        diameter_perpendicular=meas.get("diameter_perpendicular"),
        contact_area=meas.get("contact_area"), fitted=fitted, angle_from=angle_from,
        gain={k: float(v) for k, v in gain.items()},
        misfit=float(chi2), misfit_dof=len(meas) - 1, at_jump=jump, regime=regime, tier="mesh",
        converged=bool(below.converged and above.converged), iterations=len(cache),
        forward_tol=ftol,
        wall_time=time.perf_counter() - t0, samples=_rows(cache),
        forward=cache[theta].result if theta in cache else None)


def _solve_near(F, theta, lo, hi, failed, offset=_NEIGHBOUR):
    """The forward solve at theta, or if the mesh tier fails there (isolated failures occur:
    measured on the CD's grooves at 60.66 deg with 60.0 and 65.2 deg solved) at theta -+
    ``offset`` deg inside [lo, hi] (offset None: theta only); None if all fail (the angles
    go to ``failed``)."""
    for t in (theta,) if offset is None else (theta, theta - offset, theta + offset):
        if not lo <= t <= hi:
            continue
        try:
            return F(t)
        except ConvergenceError:
            if t not in failed:
                failed.append(t)
    return None


def _rows(cache):
    return tuple(s.row() for s in sorted(cache.values(), key=lambda s: s.theta))


def _angle_error(meas, slopes, w, sigma):
    norm = sum(w[k] * slopes[k] ** 2 for k in meas)
    return sum(abs(w[k] * slopes[k] / norm) * sigma[k] for k in meas)


def _check_step(F, t_lo, t_hi, w, slopes, cache, meas):
    """c must not fall from t_lo to t_hi (t_lo < t_hi) by more than the two solves'
    resolution allows, where both lie in one regime (across a regime change it may)."""
    a, b = F(t_lo), F(t_hi)
    if a.regime != b.regime:
        return
    ca = sum(w[k] * slopes[k] * a.values[k] for k in w)
    cb = sum(w[k] * slopes[k] * b.values[k] for k in w)
    noise = sum(abs(w[k] * slopes[k]) * (a.sigma[k] + b.sigma[k]) for k in w)
    if cb < ca - noise:
        _not_monotone(cache, meas)


def _reading(meas, sub, V, gamma, rho, g, lo, hi):
    """The flat reading [deg] of a footprint (the observables ``meas``): the axisymmetric
    drop's angle (density ``rho`` [kg/m^3], gravity ``g`` [m/s^2], angle to 1e-3 relative) of
    the area-equivalent diameter, through Wenzel (grooves) or Cassie (stripes); with both
    diameters the mean of that and the reading of D_par (a drop elongated along the pattern
    reads too steep from its area, too flat from its length: on the CD's grooves at theta_Y =
    60 deg, 82 and 42 deg). It starts the search, and read on a forward solve's own footprint
    it gives its own error there (the slopes' second solve): with gravity its slope in theta_Y
    is close to 1, so that error varies slowly."""
    from .inverse_flat import flat_angle_from_footprint

    def reading(D):
        try:
            th_a = flat_angle_from_footprint(volume=V, surface_tension=gamma, diameter=D,
                                             density=rho, gravity=g, tol=1e-3).contact_angle
        except InputError:
            th_a = 0.5 * (lo + hi)
        ca = math.cos(math.radians(th_a))
        if isinstance(sub, Grooved):
            cy = ca / sub.roughness
        else:
            f = sub.stripe_fraction
            cy = (ca - f * math.cos(math.radians(sub.contact_angle))) / (1.0 - f)
        return math.degrees(math.acos(min(max(cy, -1.0), 1.0)))

    if "contact_area" in meas:
        return reading(2.0 * math.sqrt(meas["contact_area"] / math.pi))
    if len(meas) == 2:
        return 0.5 * (reading(math.sqrt(meas["diameter_parallel"] * meas["diameter_perpendicular"]))
                      + reading(meas["diameter_parallel"]))
    return reading(next(iter(meas.values())))


def _range_text(s, meas):
    return ", ".join(f"{k} = {s.values[k]:.6g}" for k in meas)


def _unreachable(F, meas, lo, hi, sub, V, pts, failed=(), down=False):
    """InputError naming the footprints reached at the two ends of the searched range. An
    end the mesh tier cannot solve is approached by halving (to _END_RESOLUTION). A footprint
    beyond the lower end on grooves (``down``: the root lies below it) is one of the wicking
    regime, and the error says so in its attribute ``regime = "wicks"`` (a deviation analysis
    reports that row as wicking, not as failed)."""
    solved = sorted(t for t, _ in pts)

    def end(target, inner):
        t = target
        while True:
            try:
                return F(t), None
            except ConvergenceError:
                if abs(t - inner) <= _END_RESOLUTION:
                    return F(inner), t
                t = 0.5 * (t + inner)

    (a, fa), (b, fb) = end(lo, solved[0]), end(hi, solved[-1])
    k = next(iter(meas))
    ranges = "; ".join(
        f"{kk} between {min(a.values[kk], b.values[kk]):.6g} and "
        f"{max(a.values[kk], b.values[kk]):.6g} [{_UNIT[kk]}]" for kk in meas)
    notes = []
    bad = sorted({round(t, 4) for t in (fa, fb, *failed) if t is not None})
    if bad:
        notes.append("the mesh tier could not solve theta_Y = "
                     + ", ".join(f"{t:.4g}" for t in bad) + " deg")
    if isinstance(sub, Grooved):
        notes.append(f"below theta_Y = {theta_domain(sub)[0]:.4g} deg the grooves approach "
                     f"wicking (r cos theta_Y >= 1 below {theta_domain(sub)[0] - _WICK_MARGIN:.4g}"
                     f" deg, r = {sub.roughness:.4g})")
    e = InputError(k, meas[k], f"{ranges} (a {V:.3g} m^3 drop on this substrate at "
                   f"theta_Y = {a.theta:.4g} deg: {_range_text(a, meas)}; at {b.theta:.4g} deg: "
                   f"{_range_text(b, meas)}" + "".join(f"; {n}" for n in notes) + ")")
    wick_lo = theta_domain(sub)[0] if isinstance(sub, Grooved) else None
    if down and wick_lo is not None and wick_lo > THETA_RANGE_PATTERNED[0] and a.theta <= wick_lo:
        e.regime = "wicks"
    raise e


def _gap_message(below, above, meas):
    return (f"a footprint the model reaches; it falls in the gap of a regime change between "
            f"theta_Y = {below.theta:.6g} deg ({below.regime}: {_range_text(below, meas)}) and "
            f"{above.theta:.6g} deg ({above.regime}: {_range_text(above, meas)})")


def _check_monotone(cache, meas, regime, c, w, slopes):
    """The residual c must rise with theta over the solved points of the answer's regime, to
    within the solves' resolution; else the fit may have another solution."""
    same = sorted((s for s in cache.values() if s.regime == regime), key=lambda s: s.theta)
    for s, t in zip(same, same[1:], strict=False):
        noise = sum(abs(w[k] * slopes[k]) * (s.sigma[k] + t.sigma[k]) for k in meas)
        if c(t.theta) < c(s.theta) - noise:
            _not_monotone(cache, meas)


def _nearest(cache, theta):
    return min(cache.values(), key=lambda s: abs(s.theta - theta))


def _local_slope(cache, theta, k, regime, widest=False):
    """dO_k/dtheta [unit/deg]: secant over the nearest solves of the regime around theta whose
    difference exceeds 4 sigma_k (the window grows one solve at a time); None if none does
    (with ``widest``: the secant over the widest span, or None with a single solve)."""
    same = sorted((s for s in cache.values() if s.regime == regime), key=lambda s: s.theta)
    if len(same) < 2:
        return None
    i = min(range(len(same)), key=lambda j: abs(same[j].theta - theta))
    lo_i, hi_i = i, i
    while lo_i > 0 or hi_i < len(same) - 1:
        # grow towards the side that keeps the window centred on theta
        if hi_i == len(same) - 1 or (lo_i > 0 and theta - same[lo_i - 1].theta
                                      <= same[hi_i + 1].theta - theta):
            lo_i -= 1
        else:
            hi_i += 1
        a, b = same[lo_i], same[hi_i]
        if abs(b.values[k] - a.values[k]) > 4 * max(a.sigma[k], b.sigma[k]):
            return (b.values[k] - a.values[k]) / (b.theta - a.theta)
    if widest:
        a, b = same[0], same[-1]
        return (b.values[k] - a.values[k]) / (b.theta - a.theta)
    return None


def _brent(c0, bracket, xtol, cache):
    """Brent's method on c over the bracket; a forward solve that fails is replaced by one
    half an xtol to either side (the root's precision is xtol anyway)."""
    from scipy.optimize import brentq

    def c(theta):
        for t in (theta, theta + 0.5 * xtol, theta - 0.5 * xtol):
            try:
                return c0(t)
            except ConvergenceError as e:
                err = e
        raise err

    if c(bracket[0]) == 0.0:
        return bracket[0]
    if c(bracket[1]) == 0.0:
        return bracket[1]
    theta, info = brentq(c, bracket[0], bracket[1], xtol=xtol, maxiter=40, full_output=True,
                         disp=False)
    if not info.converged:
        raise ConvergenceError("patterned inverse: Brent's method did not converge",
                               info.iterations, float("nan"), {"samples": _rows(cache)})
    return float(theta)


def _not_monotone(cache, meas):
    rows = _rows(cache)
    pts = "; ".join(f"{r[0]:.4g} deg: " + ", ".join(
        f"{k} {r[1 + OBSERVABLES.index(k)]:.5g}" for k in meas) + f" ({r[5]})" for r in rows)
    raise ConvergenceError("patterned inverse: the footprint is not monotone in theta_Y beyond "
                           "the model's resolution, so the answer is not unique (solved: "
                           f"{pts})", len(rows), float("nan"), {"samples": rows})
