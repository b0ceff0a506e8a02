"""Richardson extrapolation over mesh levels and the mesh tier's error estimate.

The mesh tier solves the same drop on ring meshes of n/2, n and 2n rings; this module turns
the per-level measurements into extrapolated outputs and a relative error estimate, picks
the first resolution for a requested tolerance and the next one when the estimate misses it.
"""

from __future__ import annotations

import math

import numpy as np

from ...errors import ConvergenceError

__all__ = ["MIN_RINGS", "rings_for_tol", "plan_rings", "next_rings", "predicted_estimate", "striped_resolved",
           "extrapolate_levels", "four_level_keys", "calibrated_coefficients", "estimate",
           "check_asymptotic", "observed_orders"]

# Safety factor of the grid convergence index for two-grid estimates with an assumed order
# (Roache, "Quantification of uncertainty in computational fluid dynamics", Annu. Rev. Fluid
# Mech. 29 (1997) 123-160: Fs = 3 for two grids, 1.25 for three grids with observed order)
_GCI_FS = 3.0
# outputs the error estimate covers (relative errors; the angles and the volume are not:
# angles are reported in degrees with their own O(h) law, the volume is exact)
_EST_KEYS = ("base_diameter_parallel", "base_diameter_perpendicular", "height", "lv_area",
             "contact_area", "energy", "pressure")

# Floor of the resolution for substrates whose estimate law is not calibrated (grooves,
# explicit and effective): there the levels 10/20/40 are the coarsest measured to be in the
# asymptotic range (stripes too, unless the coarsest level resolves their edge smoothing:
# see MeshProblem.resolution_law). Flat substrates plan from the calibrated law instead.
MIN_RINGS = 20
# Old h^2 law of the n/2n extrapolated base radius (theta = 60 deg, Bo 0 and 1): 9e-5 at
# n = 8, falling as n^-3.3, times 1.5; kept for the grooved floor above.
_RICH_C, _RICH_P = 1.5 * 9e-5 * 8 ** 3.3, 3.3

# Calibrated law of the error estimate E(n1) ~ A n1^-4 + B n1^-2 (levels n1/2, n1, 2 n1;
# the n^-4 term is the pre-asymptotic part, the n^-2 one what the h^2 law leaves of the
# outputs' remainders), fitted per (theta, Bo) in log space on n1 = 4..48
# (benchmarks/calibrate_mesh_estimate.py --fit, flat substrate, V = 1, 30 scenes at theta
# 20-150 deg, Bo 0, 1, 5; within a factor 1.75 of the estimate it predicts at 21 scenes,
# 1.9-2.4 at 130-150 deg, 3.3-4.0 at Bo 5 and 20-40 deg). Rows: theta [deg]; columns
# (A, B) at Bo = 0, 1, 5.
_LAW_THETA = np.array([20.0, 40.0, 50.0, 70.0, 80.0, 100.0, 110.0, 130.0, 140.0, 150.0])
_LAW_BOND = np.array([0.0, 1.0, 5.0])
_LAW_A = np.array([[1.56, 1.13, 3.98],
                   [1.8, 1.37, 2.36],
                   [1.98, 1.52, 1.26],
                   [2.55, 1.9, 1.28],
                   [2.94, 2.12, 1.34],
                   [10.7, 9.71, 1.27],
                   [10.1, 5.98, 1.42],
                   [25.3, 27.3, 1.3],
                   [34.9, 22.8, 16.9],
                   [167, 76.2, 7.97]])
_LAW_B = np.array([[0.00372, 0.00325, 0.00288],
                   [0.00472, 0.00334, 0.00103],
                   [0.00557, 0.00388, 0.00189],
                   [0.0085, 0.00561, 0.00212],
                   [0.0114, 0.00705, 0.00221],
                   [0.0528, 0.0268, 0.00226],
                   [0.0879, 0.0536, 0.00269],
                   [0.251, 0.153, 0.0219],
                   [0.512, 0.349, 0.136],
                   [0.464, 0.212, 0.503]])
# the plan aims at tol / margin (the law is a fit: a plan that misses re-plans). Up to
# n1 = 24: vertices solved over tol 1e-3 and 1e-4 on the calibration grid (30 scenes) and
# the held-out one (12): margin 1.5 1.08e6 and 1.87e5 (1 miss), 1.25 0.96e6 and 1.64e5
# (7 misses), 1.0 0.87e6 and 2.18e5 (19 misses). Beyond, on the held-out grid (theta 30,
# 60, 90 deg, Bo 0, 1, 1.59) the estimate over the law is 0.47-1.14 at n1 = 24-48
_PLAN_MARGIN = 1.25


# Law of the error estimate on stripes whose edge smoothing the coarsest level resolves,
# E(n1) ~ C n1^-3 (the contact area's three-level GCI and the log-law fits' four-level
# one, :func:`extrapolate_levels`, set it): C = est n1^3 over n1 = 12-32 on the 5 of the 8
# held-out striped scenes whose estimate converges (benchmarks/calibrate_mesh_estimate.py
# --striped-grid --delta-factor 0.3) was 0.18-0.83, median 0.47, quartiles 0.36 and 0.54;
# C is that median, so about half of the first tries miss and re-plan with the law scaled
# to the miss (:func:`next_rings`). The plan's ring counts are even; odd coarsest levels
# estimate like their neighbours since the diameters are read off a cubic through the line
# vertices (:func:`.measure._crossing`; docs/methods/mesh.md).
_STRIPE_C = 0.47
# the coarsest n1 of that grid (below it the law and the estimate's safety are unmeasured)
_STRIPE_MIN_RINGS = 8
_MIN_PLAN_RINGS = 4


def _law(theta_deg: float, bond: float) -> tuple[float, float]:
    """(A, B) of the calibrated estimate law, log-linear in theta and piecewise linear in
    Bo (clamped to the calibrated ranges 20-150 deg, 0-5)."""
    th = min(max(float(theta_deg), _LAW_THETA[0]), _LAW_THETA[-1])
    bo = min(max(float(bond), 0.0), _LAW_BOND[-1])
    out = []
    for tab in (_LAW_A, _LAW_B):
        col = np.array([np.interp(th, _LAW_THETA, np.log(tab[:, j])) for j in range(3)])
        out.append(float(np.exp(np.interp(bo, _LAW_BOND, col))))
    return out[0], out[1]


def predicted_estimate(n1: int, theta_deg: float, bond: float) -> float:
    """Error estimate [-] the calibrated law predicts for the levels n1/2, n1, 2 n1 of a drop
    on a flat substrate: E(n1) = A n1^-4 + B n1^-2 with A, B from the calibration grid
    (theta, Bo).

    Examples
    --------
    >>> round(predicted_estimate(16, 60.0, 0.0), 6)
    6.1e-05
    """
    A, B = _law(theta_deg, bond)
    n = float(n1)
    return A * n ** -4 + B * n ** -2


def rings_for_tol(tol: float) -> int:
    """Middle ring count n1 (even, >= 20) for substrates without a calibrated law (grooves).

    Examples
    --------
    >>> rings_for_tol(1e-4), rings_for_tol(1e-6)
    (20, 36)
    """
    n = (_RICH_C / tol) ** (1.0 / _RICH_P)
    return max(MIN_RINGS, 2 * math.ceil(n / 2 - 1e-9))


def _first_even(pred, tol, n_from, n_to):
    """Smallest even n in [n_from, n_to] with pred(n) <= tol (n_to if none)."""
    n = n_from + (n_from % 2)
    while n < n_to and pred(n) > tol:
        n += 2
    return n


def plan_rings(tol: float, theta_deg: float, bond: float, law: str = "flat",
               resolved_from: int | None = None) -> int:
    """Middle ring count n1 (even) of the first try for a requested tolerance.

    ``law`` "flat": the smallest n1 >= 4 whose predicted estimate (:func:`predicted_estimate`)
    is below tol / 1.25. "striped" with ``resolved_from`` below
    the 20-ring floor (stripes whose edge smoothing the coarsest level resolves from that
    n1 on, :meth:`.problem.MeshProblem.resolved_from`): the smallest even n1, at least
    that and 8, with 1.25 C n1^-3 <= tol (C = 0.47). Otherwise ("uncalibrated", grooves;
    stripes not resolved below the floor): the old h^2 law with its 20-ring floor
    (:func:`rings_for_tol`).

    Parameters
    ----------
    tol : float
        Requested relative error [-].
    theta_deg : float
        Contact angle [deg] (Young angle of the scene).
    bond : float
        Bond number rho g V^(2/3) / gamma [-].
    law : {"flat", "uncalibrated"}
        The problem's resolution law (:class:`.problem.MeshProblem`).

    Examples
    --------
    >>> plan_rings(1e-3, 60.0, 0.0), plan_rings(1e-4, 60.0, 0.0), plan_rings(1e-5, 60.0, 0.0)
    (8, 16, 34)
    >>> [plan_rings(t, 60.0, 0.0, "striped", 8) for t in (1e-3, 1e-4, 1e-5)]
    [10, 20, 40]
    >>> plan_rings(1e-3, 60.0, 0.0, "striped", 24), plan_rings(1e-3, 60.0, 0.0, "striped")
    (20, 20)
    """
    if law == "striped" and striped_resolved(resolved_from):
        n = 2 * math.ceil(max(resolved_from, _STRIPE_MIN_RINGS) / 2)
        while n < 128 and _PLAN_MARGIN * _STRIPE_C / n ** 3 > tol:
            n += 2
        return n
    if law != "flat":
        return rings_for_tol(tol)
    return _first_even(lambda n: _PLAN_MARGIN * predicted_estimate(n, theta_deg, bond), tol,
                       _MIN_PLAN_RINGS, 128)


def striped_resolved(resolved_from) -> bool:
    """The striped plan applies: the smoothing is resolved below the 20-ring floor."""
    return resolved_from is not None and resolved_from < MIN_RINGS


def next_rings(n1: int, err: float, tol: float, theta_deg: float | None = None,
               bond: float = 0.0, law: str = "flat", tried=()) -> int:
    """Middle ring count of the next try when the estimate ``err`` [-] missed ``tol`` [-].

    With the scene and the "flat" law: the calibrated law scaled to the measured estimate,
    err / E_law(n1), is solved for tol / 1.25. Otherwise (stripes, grooves): the slowest
    outputs fall as h^2, aim there with 15 % margin. Never more than doubling (a coarse
    estimate may be pre-asymptotic and far too large), at least n1 + 2.

    On resolved stripes (``law`` "striped") the estimate's C n^-3 law (:func:`plan_rings`)
    scaled to the measured estimate, for tol / 1.25, on even ring counts; with ``tried``,
    the (n1, estimate) pairs of the earlier tries, scaled to the smallest estimate of all.
    A finer try whose estimate rose is dominated by lines pinning at the stripe edges,
    not by the mesh size: on the held-out 95 deg drop on 110 deg stripes (tol 1e-4) the
    estimate went 1.1e-4 at n1 = 56, 4.8e-4 at 64 and 6.2e-5 at 68, and scaling to the
    4.8e-4 went on to 64/128/256 rings (17 s).

    Examples
    --------
    >>> next_rings(20, 1.2e-4, 1e-4), next_rings(20, 1.0, 1e-4)
    (26, 40)
    >>> next_rings(12, 1.2e-4, 1e-4, law="striped"), next_rings(8, 1.0, 1e-4, law="striped")
    (14, 16)
    >>> next_rings(24, 1.8e-5, 1e-5, law="striped")
    32
    >>> next_rings(64, 4.8e-4, 1e-4, law="striped", tried=[(56, 1.14e-4)])
    66
    >>> next_rings(8, 2e-3, 1e-3, 60.0, 0.0)
    12
    """
    hi = 2 * n1
    if law == "striped":   # the C n^-3 law scaled to the miss, tol / 1.25, even
        n_at, e_at = min([*tried, (n1, err)], key=lambda t: t[1])
        n = n_at * (_PLAN_MARGIN * e_at / tol) ** (1.0 / 3.0)
        return min(hi, max(n1 + 2, 2 * math.ceil(n / 2 - 1e-9)))
    if theta_deg is None or law != "flat":
        return min(hi, max(n1 + 2, 2 * math.ceil(0.575 * n1 * math.sqrt(err / tol))))
    scale = err / predicted_estimate(n1, theta_deg, bond)
    return _first_even(lambda n: _PLAN_MARGIN * scale * predicted_estimate(n, theta_deg, bond),
                       tol, n1 + 2, hi)


def observed_orders(raw):
    """Observed convergence order p = log2(d01 / d12) of each output from three levels
    n/2, n, 2n (d01 = r_n - r_n/2, d12 = r_2n - r_n) [-]; NaN where the differences
    change sign (oscillating) or vanish. Linear elements in the asymptotic range: p ~ 2."""
    raw = np.asarray(raw, float)
    d01, d12 = raw[1] - raw[0], raw[2] - raw[1]
    with np.errstate(divide="ignore", invalid="ignore"):
        p = np.log2(d01 / d12)
    return np.where(np.isfinite(p), p, np.nan)


def check_asymptotic(keys, best, raw, err, levels, scene):
    """Refuse results outside the asymptotic range (e.g. a contact line that moved nearly
    tangentially at theta -> 180 deg): positive footprints on every level, extrapolation
    within 20 % of the finest level, error estimate below 30 %."""
    i = [keys.index(k) for k in ("base_diameter_parallel", "base_diameter_perpendicular",
                                 "contact_area")]
    bad = (np.any(raw[:, i] <= 0) or np.any(best[i] <= 0)
           or np.any(np.abs(best[i[:2]] / raw[-1, i[:2]] - 1) > 0.2) or not err < 0.3
           or not np.all(np.isfinite(best)))
    if bad:
        raise ConvergenceError("mesh results are not in the asymptotic range (resolution too "
                               "coarse for this scene, or contact angle too close to 180 deg)",
                               len(levels), float(err) if np.isfinite(err) else float("inf"),
                               {"scene": scene, "levels": levels,
                                "raw": {k: raw[:, j].tolist() for j, k in enumerate(keys)}})


# Calibrated coefficients of the flat substrate's estimate on self-similar (hexagonal) ring
# families, err = c |R(n1, 2 n1) - R(n1/2, n1)|: c = min(3/7, 0.25 (n1/4)^0.3) for the base
# diameters, areas, energy and pressure and c = min(1, 0.15 n1^0.7) for the apex height (the
# grid convergence index above gives 3/7 and 1). Chosen on the calibration grid of
# benchmarks/calibrate_mesh_estimate.py (its hexagonal solves: theta 20-130 deg, Bo 0, 1, 5,
# n1 4-32) as the power laws with the largest median true/estimate, 0.31 (GCI 0.23), whose
# worst case stays at the GCI's, 0.78; on the held-out grid (30, 60, 90 deg, Bo 0, 1, 1.59)
# median 0.32 (0.26), worst 0.54 (0.54). At small n1 the GCI overstates the error most: the
# coarsest level n1/2 is pre-asymptotic, most of all for the apex height.
_CAL_INT = (0.25, 0.3)
_CAL_HEIGHT = (0.15, 0.7)
# From this middle ring count on (coarsest level 8 rings) the apex height of those families
# is fitted to (1, h^2, h^2 ln h), its estimate the size of the log term's correction. On the
# calibration grid (flat, hexagonal families, n1 16-48) the worst output's true error over
# the estimate stays at most 0.58 (median 0.24); from n1 = 8-12 it reached 1.24, the coarsest
# level not yet in the range where the log law holds.
_LOG_HEIGHT_RINGS = 16


def calibrated_coefficients(keys, n1: int) -> np.ndarray:
    """Coefficients c of the flat substrate's calibrated estimate c |R2 - R1| per output
    (keys) at the middle ring count ``n1`` [-] (self-similar ring families only).

    Examples
    --------
    >>> calibrated_coefficients(["height", "energy"], 8).round(4).tolist()
    [0.6431, 0.3078]
    """
    n = float(n1)
    # capped at the GCI's coefficients, Fs / (2^p - 1) with p = 3 and 2
    ci = min(_GCI_FS / 7.0, _CAL_INT[0] * (n / 4.0) ** _CAL_INT[1])
    ch = min(_GCI_FS / 3.0, _CAL_HEIGHT[0] * n ** _CAL_HEIGHT[1])
    return np.array([ch if k == "height" else ci for k in keys])


def extrapolate_levels(sols, levels, extrapolate, log_keys=(), calibrated=False, coarser=None):
    """Richardson over the levels: h^2 for lengths, areas, energy and pressure (linear
    elements); (h, h^2) for the contact angles, whose raw error is O(h); (h^2, h^2 ln h)
    for the outputs in ``log_keys``.

    ``log_keys``: the base diameter measured along a spoke of the hexagonal ring mesh (the
    x axis, where every ring starts). The rings are hexagons mapped onto circles, a map
    with a kink at the hexagon corners, and along those spokes the raw error goes as
    h^2 ln h instead of h^2 (measured on the striped benchmark scene: n^2 x error drifts
    by -0.1 per doubling at 0 deg, settles at 90 deg). There the three levels are fitted
    to (1, h^2, h^2 ln h) exactly, and the error estimate is the size of that correction
    over the h^2 value, |fit - h^2 extrapolation|, which was 10-37x the true error
    at n = 6..32 and 1.3x at n = 4 (benchmarks/bench_mesh.py, striped scene, against
    Evolver's limit).
    Diameters from the Fourier fit over all angles (flat substrates) average the spokes
    out and keep the h^2 law.
    Outputs whose levels are not in the asymptotic range (observed order below 1 or
    oscillating, :func:`observed_orders`) get at least their last raw change as estimate.
    ``calibrated`` (flat substrates, the "flat" resolution law): on self-similar ring
    families the coefficients of :func:`calibrated_coefficients` replace the GCI's, and from
    n1 = 16 on the apex height, a point value whose raw error goes as h^2 (a + b ln n), is
    fitted to (1, h^2, h^2 ln h), its estimate the size of that fit's log correction.

    ``coarser`` (rings, row) of a level n1/4 below the three (stripes whose smoothing
    that level resolves, :func:`four_level_keys`): the log-law outputs, the spoke diameter
    and from n1 = 16 on the apex height, are fitted on both triples (n1/4, n1/2, n1) and
    (n1/2, n1, 2 n1), and their estimate is the two-grid GCI of those fits with assumed
    order 3, Fs |fit - fit_coarser| / 7, instead of the size of the log correction (a raw
    h^2 ln h sequence changes direction where a + b ln h crosses zero: no floor from its
    last change)."""
    keys = list(sols[0]["vals"])
    raw = np.array([[sol["vals"][k] for k in keys] for sol in sols])   # (levels, keys)
    h = 1.0 / np.array(levels, float)

    def rich(i, j):
        r2 = (h[i] / h[j]) ** 2
        return (r2 * raw[j] - raw[i]) / (r2 - 1)

    if extrapolate:
        best = rich(1, 2)
        # error of the extrapolated value: Roache's grid convergence index on the sequence of
        # extrapolated values (n0/n1, n1/n2) with an assumed order p and the two-grid safety
        # factor Fs = 3, GCI = Fs |change| / (2^p - 1). p = 3 for the integral outputs and
        # the base diameter on self-similar (hexagonal) ring families (measured >= 3.3);
        # p = 2, the order of the linear elements themselves, for the apex height (its raw
        # error n^2 * err drifts with n like h^2 log h, so the h^2 extrapolation leaves an
        # O(h^2)-like remainder) and for everything on circumference-adapted rings (theta
        # above ~100 deg: not self-similar, measured up to 3.4x the p = 3 estimate at
        # theta = 150, Bo = 5). Outside the asymptotic range see _not_asymptotic.
        hexa = all(sol.get("hex", True) for sol in sols)
        if calibrated and hexa:
            err_vec = calibrated_coefficients(keys, levels[1]) * np.abs(best - rich(0, 1))
        else:
            p = np.array([2.0 if (k == "height" or not hexa) else 3.0 for k in keys])
            err_vec = _GCI_FS * np.abs(best - rich(0, 1)) / (2.0 ** p - 1.0)
        floor = _not_asymptotic(raw, keys)
        if calibrated and hexa and levels[1] >= _LOG_HEIGHT_RINGS and "height" in keys:
            # the apex height is a point value: its raw error goes as h^2 (a + b ln n), and
            # the h^2 extrapolation keeps b ln 2 / 3 h^2 of it; fitted with the log term
            j = keys.index("height")
            fit_h = float(_log_fit(h, raw[:, j]))
            err_vec[j] = abs(fit_h - best[j])
            best[j] = fit_h
        err_vec = np.maximum(err_vec, floor)
        A = np.stack([np.ones(3), h, h * h], 1)
        ang = np.linalg.solve(A, raw)[0]
        if log_keys:
            fit = _log_fit(h, raw)
            four = four_level_keys(log_keys, levels[1]) if coarser is not None else ()
            if four:
                rows_c = np.vstack([[coarser[1]["vals"][k] for k in keys], raw[:2]])
                fit_c = _log_fit(1.0 / np.array([coarser[0], *levels[:2]], float), rows_c)
            for i, k in enumerate(keys):
                if k in four:
                    err_vec[i] = _GCI_FS * abs(fit[i] - fit_c[i]) / 7.0
                    best[i] = fit[i]
                elif k in log_keys:
                    err_vec[i] = abs(fit[i] - best[i])
                    best[i] = fit[i]
    else:
        best = raw[-1].copy()
        # raw fine level, h^2 law: two-grid GCI with Fs = 3 (p = 2)
        err_vec = _GCI_FS * np.abs(raw[-1] - raw[-2]) / 3.0
        ang = 2 * raw[-1] - raw[-2]
    for i, k in enumerate(keys):
        if k.startswith("contact_angle"):
            best[i] = ang[i]
    return keys, best, err_vec, raw


def four_level_keys(log_keys, n1: int) -> tuple:
    """Outputs whose estimate comes from two log-law fits when a level n1/4 is given
    (:func:`extrapolate_levels`): the ``log_keys`` and, from n1 = 16 on, the apex height.

    Examples
    --------
    >>> four_level_keys(("base_diameter_parallel",), 12), four_level_keys((), 16)
    (('base_diameter_parallel',), ())
    >>> four_level_keys(("base_diameter_parallel",), 16)
    ('base_diameter_parallel', 'height')
    """
    if not log_keys:
        return ()
    return tuple(log_keys) + (("height",) if n1 >= _LOG_HEIGHT_RINGS else ())


def _log_fit(h, raw):
    """h -> 0 limit of the exact fit of three levels (mesh sizes h) to (1, h^2, h^2 ln h)."""
    A = np.stack([np.ones(3), h * h, h * h * np.log(h)], 1)
    return np.linalg.solve(A, raw)[0]


# an output's levels count as converging like h^2 when their observed order is at least 1;
# outputs whose last change is below a tenth of the largest relative change are not judged
# (their differences sit near round-off or a zero crossing of the error coefficient)
_MIN_ORDER = 1.0
_SIGNIFICANT = 0.1


def _not_asymptotic(raw, keys):
    """Absolute error floor [same units as raw] of outputs whose three levels are not in the
    asymptotic range: the last raw change |r_2n - r_n| where the observed order is below 1
    or the changes oscillate, else 0.

    Measured on the calibration grid (flat, theta 20-150 deg, Bo 0-5, n1 6-32): 7 % of the
    scenes have such an output (Bo 5 at theta 20-50 and 140-150 deg, theta 150 deg at Bo
    0-1); the grid convergence index alone was not wrong there, but it assumes an order that
    these levels do not show."""
    raw = np.asarray(raw, float)
    d12 = np.abs(raw[2] - raw[1])
    idx = [keys.index(k) for k in _EST_KEYS if k in keys]
    scale = np.abs(raw[2])
    rel = np.where(scale > 0, d12 / np.where(scale > 0, scale, 1.0), 0.0)
    big = rel[idx].max() if idx else 0.0
    p = observed_orders(raw)
    out = np.zeros(raw.shape[1])
    for i in idx:
        if rel[i] >= _SIGNIFICANT * big and not p[i] >= _MIN_ORDER:
            out[i] = d12[i]
    return out


def estimate(keys, best, err_vec):
    """Largest relative error estimate over the outputs in _EST_KEYS [-]."""
    return float(max(err_vec[keys.index(k)] / abs(best[keys.index(k)]) for k in _EST_KEYS
                     if best[keys.index(k)] != 0.0))
