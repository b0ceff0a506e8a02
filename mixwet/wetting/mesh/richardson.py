"""Richardson extrapolation over mesh levels and the mesh tier's error estimate.

The mesh tier solves the same drop on ring meshes of n/2, n and 2n rings; this module turns
the per-level measurements into extrapolated outputs and a relative error estimate, picks
the first resolution for a requested tolerance and the next one when the estimate misses it.
"""

from __future__ import annotations

import math

import numpy as np

from ...errors import ConvergenceError

__all__ = ["rings_for_tol", "next_rings", "extrapolate_levels", "estimate", "check_asymptotic"]

# Measured (theta = 60 deg, V = 1, Bo 0 and 1): the n/2n extrapolated base radius has
# relative error ~ 9e-5 at n = 8 and falls as n^-3.3; the error estimate runs up to 1.5x
# the true error, hence the factor 1.5 so that the first try usually meets tol.
_RICH_C, _RICH_P = 1.5 * 9e-5 * 8 ** 3.3, 3.3

# Safety factor of the grid convergence index for two-grid estimates with an assumed order
# (Roache, "Quantification of uncertainty in computational fluid dynamics", Annu. Rev. Fluid
# Mech. 29 (1997) 123-160: Fs = 3 for two grids, 1.25 for three grids with observed order)
_GCI_FS = 3.0
# outputs the error estimate covers (relative errors; the angles and the volume are not:
# angles are reported in degrees with their own O(h) law, the volume is exact)
_EST_KEYS = ("base_diameter_parallel", "base_diameter_perpendicular", "height", "lv_area",
             "contact_area", "energy", "pressure")


# Below n1 = 20 (levels 10, 20, 40) the extrapolated apex height is not yet asymptotic: its
# error can grow from the (n0, n1) to the (n1, n2) pair, and the GCI estimate was measured
# up to 2.1x too small (theta = 90 deg, n1 = 12; theta = 30 deg, n1 = 16; Bo = 0, exact cap),
# so automatic resolutions start at 20 rings; coarser meshes only when ``rings`` asks.
_MIN_RINGS = 20


def rings_for_tol(tol: float) -> int:
    """Middle ring count n1 (even, >= 20) whose n1/2n1 extrapolation meets ``tol`` [-].

    Examples
    --------
    >>> rings_for_tol(1e-4), rings_for_tol(1e-6)
    (20, 36)
    """
    n = (_RICH_C / tol) ** (1.0 / _RICH_P)
    return max(_MIN_RINGS, 2 * math.ceil(n / 2 - 1e-9))


def next_rings(n1: int, err: float, tol: float) -> int:
    """Middle ring count of the next try when the estimate ``err`` [-] missed ``tol`` [-].

    The slowest outputs (apex height, non-hexagonal families) fall as h^2: aim there with
    15 % margin instead of doubling (at most doubling: a coarse estimate may be
    pre-asymptotic and far too large).

    Examples
    --------
    >>> next_rings(20, 1.2e-4, 1e-4), next_rings(20, 1.0, 1e-4)
    (26, 40)
    """
    return min(2 * n1, max(n1 + 2, 2 * math.ceil(0.575 * n1 * math.sqrt(err / tol))))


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


def extrapolate_levels(sols, levels, extrapolate, log_keys=()):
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
    out and keep the h^2 law."""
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
        # theta = 150, Bo = 5). Valid in the asymptotic range only: see _MIN_RINGS.
        hexa = all(sol.get("hex", True) for sol in sols)
        p = np.array([2.0 if (k == "height" or not hexa) else 3.0 for k in keys])
        err_vec = _GCI_FS * np.abs(best - rich(0, 1)) / (2.0 ** p - 1.0)
        A = np.stack([np.ones(3), h, h * h], 1)
        ang = np.linalg.solve(A, raw)[0]
        if log_keys:
            Al = np.stack([np.ones(3), h * h, h * h * np.log(h)], 1)
            fit = np.linalg.solve(Al, raw)[0]
            for i, k in enumerate(keys):
                if k in log_keys:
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


def estimate(keys, best, err_vec):
    """Largest relative error estimate over the outputs in _EST_KEYS [-]."""
    return float(max(err_vec[keys.index(k)] / abs(best[keys.index(k)]) for k in _EST_KEYS
                     if best[keys.index(k)] != 0.0))
