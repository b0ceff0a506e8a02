"""Anomaly flags over a composition sweep.

Two tests, each with a written reason:

* **sign**: a point whose value has the opposite sign to both of its neighbours (at an end
  of the sweep: to its two nearest neighbours) - the seed's deviations change sign at 21 %
  and 40 % methanol against otherwise positive values. With an uncertainty the point must
  also differ from zero by more than ``sign_k`` standard uncertainties, so noise around zero
  does not count.
* **outlier**: a point that departs from a smooth local fit of the *other* points by more
  than ``k`` standard deviations, combining the measurement uncertainty of the point with the
  fit's own prediction variance. The fit is a weighted local polynomial (degree ``degree``)
  through the ``neighbours`` nearest other points (half on each side where possible); outliers
  are removed from the pool one at a time (the one whose removal best clears the rest) and the
  test repeated, so an outlier does not drag its neighbours over the threshold. A point is left
  untested (``zscore`` NaN) at the ends of the sweep, and where its local fit does not describe
  its own neighbours within their uncertainties (chi^2 test at 99.9 %, after dropping at most
  one bad neighbour): there the smooth model itself is in doubt.
  Without an uncertainty this test is not applied (a "k standard deviations" needs a
  standard deviation); the result says so. It is applied to interior points only (points with
  pooled neighbours on both sides): at the ends of a sweep a local fit is an extrapolation.
  Where the points kept do not scatter about their fits like their uncertainty says, the local
  fit cannot follow the data (model error, e.g. a sharply curved sweep on a coarse grid): the
  residual scale is then inflated by the robust Birge ratio of the kept points
  (:func:`_birge_ratio`) and the test repeated, so such a sweep does not turn into a list of
  invented anomalies.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validate import finite_array, in_range
from ..errors import InputError

__all__ = ["AnomalyFlags", "flag_anomalies"]


@dataclass(frozen=True)
class AnomalyFlags:
    """Result of :func:`flag_anomalies`, one entry per input point (input order).

    Attributes
    ----------
    flag : ndarray of bool
        True where a point is anomalous.
    reason : list of str
        Why (``""`` where not flagged); several reasons are joined with ``"; "``.
    fitted : ndarray
        Leave-one-out smooth-fit prediction at each point (NaN where the outlier test was
        not applied), same unit as ``y``.
    zscore : ndarray
        (y - fitted) / combined standard deviation [-] (NaN where not applied).
    outlier_test : bool
        Whether the outlier test was applied (needs an uncertainty).
    """

    flag: np.ndarray
    reason: list
    fitted: np.ndarray
    zscore: np.ndarray
    outlier_test: bool

    @property
    def indices(self) -> np.ndarray:
        """Indices of the flagged points."""
        return np.flatnonzero(self.flag)


def flag_anomalies(x, y, uncertainty=None, *, k: float = 3.0, sign: bool = True,
                   outlier: bool = True,
                   sign_k: float = 1.0, degree: int = 2, neighbours: int = 6,
                   label: str = "value", zero_tol=0.0) -> AnomalyFlags:
    """Flag anomalous points of a sweep ``y(x)``: isolated sign changes and outliers.

    Parameters
    ----------
    x : array
        Abscissa, e.g. composition [-]; distinct values, any order.
    y : array
        Values at ``x`` (e.g. a diameter deviation [-] or [m]); finite.
    uncertainty : float or array, optional
        Standard uncertainty of ``y`` (same unit), > 0. Without it the outlier test is
        not applied.
    k : float
        Outlier threshold in combined standard deviations [-], > 0. Default 3.
    sign : bool
        Apply the sign test. Default True.
    outlier : bool
        Apply the smooth-fit outlier test (needs ``uncertainty``). Default True.
    sign_k : float
        With an uncertainty, a sign change counts only if ``|y| > sign_k * uncertainty``
        [-], >= 0. Default 1.
    degree : int
        Degree of the local smooth fit, 0..3. Default 2.
    neighbours : int
        Points in each local fit, ``degree + 2 <= neighbours``. Default 6.
    label : str
        Name of ``y`` used in the reasons.
    zero_tol : float or array
        Values with ``|y| <= zero_tol`` (same unit as ``y``; one per point or one for all)
        have no sign in the sign test, >= 0; e.g. a deviation that is zero up to the solver's
        tolerance, or up to each point's own error bound. Default 0.

    Returns
    -------
    AnomalyFlags

    Examples
    --------
    >>> f = flag_anomalies([0.1, 0.2, 0.3, 0.4, 0.5], [1.0, 1.2, -0.3, 1.1, 0.9])
    >>> f.indices.tolist(), f.reason[2]
    ([2], 'value changes sign against both neighbours (x=0.2, 0.4)')
    """
    xs = finite_array("x", x)
    ys = finite_array("y", y)
    if xs.ndim != 1 or ys.shape != xs.shape:
        raise InputError("y", ys.shape, f"a 1-D array of the same length as x ({xs.shape})")
    if len(np.unique(xs)) != len(xs):
        raise InputError("x", xs.tolist(), "distinct values")
    in_range("k", k, 0, None, lo_open=True)
    in_range("sign_k", sign_k, 0, None)
    zt = in_range("zero_tol", zero_tol, 0, None)
    if zt.ndim and zt.shape != xs.shape:
        raise InputError("zero_tol", zt.shape, f"a number or an array of the shape of x ({xs.shape})")
    zt = np.broadcast_to(zt, xs.shape)
    if int(degree) != degree or not 0 <= degree <= 3:
        raise InputError("degree", degree, "an integer 0..3")
    if int(neighbours) != neighbours or neighbours < degree + 2:
        raise InputError("neighbours", neighbours, f"an integer >= degree + 2 = {degree + 2}")
    n = len(xs)
    u = None
    if uncertainty is not None:
        u = np.broadcast_to(in_range("uncertainty", uncertainty, 0, None, lo_open=True),
                            xs.shape).astype(float)

    order = np.argsort(xs)
    xo, yo = xs[order], ys[order]
    uo = None if u is None else u[order]
    reasons: list[list[str]] = [[] for _ in range(n)]

    if sign and n >= 3:
        s = np.where(np.abs(yo) > zt[order], np.sign(yo), 0.0)
        if uo is not None:
            s = np.where(np.abs(yo) > sign_k * uo, s, 0.0)
        for i in range(n):
            if s[i] == 0:
                continue
            if 0 < i < n - 1:
                nb = [i - 1, i + 1]
                what = "both neighbours"
            elif i == 0:
                nb = [1, 2]
                what = "its two nearest neighbours"
            else:
                nb = [n - 2, n - 3]
                what = "its two nearest neighbours"
            if all(s[j] == -s[i] for j in nb):
                xs_nb = ", ".join(f"{xo[j]:.4g}" for j in sorted(nb))
                reasons[i].append(f"{label} changes sign against {what} (x={xs_nb})")

    fitted = np.full(n, np.nan)
    zscore = np.full(n, np.nan)
    applied = outlier and uo is not None and n >= neighbours + 1
    if applied:
        pool = _outlier_pool(xo, yo, uo, degree, neighbours, k)
        # the points kept should scatter about their fits like unit normals; if they do not
        # (model error, e.g. a sharply curved sweep on a coarse grid), the fit, not the data,
        # is at fault: inflate the residual scale by the robust Birge ratio of the kept points,
        # as metrology does for inconsistent data, and repeat the test
        z_kept, _ = _zscores(xo, yo, uo, pool, degree, neighbours, 1.0, k)
        birge = _birge_ratio(z_kept[pool])
        if birge > 1.0:
            pool = _outlier_pool(xo, yo, uo, degree, neighbours, k, birge)
        zscore[:], fitted[:] = _zscores(xo, yo, uo, pool, degree, neighbours, birge, k)
        note = f", residual scale x{birge:.3g} (fit worse than the uncertainty)" if birge > 1 else ""
        for i in np.flatnonzero(~pool):
            reasons[i].append(f"{label} departs from a smooth fit of its neighbours by "
                              f"{zscore[i]:+.2f} standard deviations (k={k:g}{note})")

    flag_o = np.array([bool(r) for r in reasons])
    inv = np.empty(n, dtype=int)
    inv[order] = np.arange(n)
    return AnomalyFlags(flag=flag_o[inv], reason=["; ".join(reasons[j]) for j in inv],
                        fitted=fitted[inv], zscore=zscore[inv], outlier_test=bool(applied))


def _outlier_pool(x, y, u, degree, m, k, birge=1.0):
    """Points consistent with a smooth fit (True) after backward elimination.

    Step: among the points with |z| > k, remove the one whose removal leaves the smallest
    total chi^2 of the rest (a true outlier also drags its neighbours' fits, so removing it
    clears them; removing a dragged neighbour does not). Repeat until every pooled point has
    |z| <= k; then re-admit removed points that the final fit accepts (|z| <= k) or can no
    longer test.
    """
    n = len(x)
    pool = np.ones(n, dtype=bool)

    def z_of(p):
        return _zscores(x, y, u, p, degree, m, birge, k)[0]

    while pool.sum() > m + 1:
        z = z_of(pool)
        bad = np.flatnonzero(pool & np.isfinite(z) & (np.abs(z) > k))
        if bad.size == 0:
            break
        best, best_chi2 = -1, np.inf
        for c in bad:
            trial = pool.copy()
            trial[c] = False
            zt = z_of(trial)
            chi2 = float(np.nansum(np.where(trial, zt, 0.0) ** 2))
            if chi2 < best_chi2:
                best, best_chi2 = int(c), chi2
        pool[best] = False
    while True:  # re-admit removed points the final fit accepts, one at a time
        z = z_of(pool)
        back = np.flatnonzero(~pool & ~(np.abs(z) > k))  # accepted, or no longer testable
        if back.size == 0:
            return pool
        pool[back[np.argmin(np.nan_to_num(np.abs(z[back]), nan=np.inf))]] = True


def _zscores(x, y, u, pool, degree, m, birge=1.0, k=None):
    """Leave-one-out z-scores (y_i - prediction_i) / sqrt(u_i^2 + var_i) / birge and predictions
    (NaN where untested, see :func:`_loo_predict`)."""
    pred, var = _loo_predict(x, y, u, pool, degree, m, k)
    return (y - pred) / np.sqrt(u**2 + var) / birge, pred


def _birge_ratio(z) -> float:
    """Robust Birge ratio of z-scores: 1.4826 median(|z|) where that exceeds 1 significantly,
    else 1.

    Under the null the z-scores are unit normals about 0, so 1.4826 median(|z|) estimates
    their scale robustly (a few real outliers do not move it) and also catches a systematic
    bias of the fit. Its scatter for n unit normals is ~1.165/sqrt(n) (the MAD's asymptotic
    efficiency is 37 %), so noise alone rarely passes 1 + 2.5 of that.
    """
    z = z[np.isfinite(z)]
    if z.size < 3:
        return 1.0
    r = 1.4826 * float(np.median(np.abs(z)))
    return r if r > 1.0 + 2.5 * 1.165 / np.sqrt(z.size) else 1.0


def _loo_predict(x, y, u, pool, degree, m, k=None):
    """Prediction and its variance at every point from a weighted local polynomial through
    the ``m`` nearest pooled points other than itself (x scaled to the sweep range).

    Points are left untested (NaN) at the ends of the sweep (the fit would be an
    extrapolation) and, given ``k``, where the local fit does not describe its own ``m`` points
    within their uncertainties (chi^2 above its 99.9 % quantile for m - degree - 1 degrees of
    freedom): there the local model itself is in doubt (e.g. the steep approach to spreading on
    a coarse grid, or a neighbourhood holding a real outlier), so a departure from it proves
    nothing.
    """
    n = len(x)
    span = float(x.max() - x.min()) or 1.0
    pred = np.full(n, np.nan)
    var = np.full(n, np.nan)
    idx_pool = np.flatnonzero(pool)
    dof = m - degree - 1
    chi2_max = chi2_max_1 = np.inf
    if k is not None and dof > 0:
        from scipy.stats import chi2

        chi2_max = float(chi2.ppf(0.999, dof))
        chi2_max_1 = float(chi2.ppf(0.999, dof - 1)) if dof > 1 else np.inf
    for i in range(n):
        cand = idx_pool[idx_pool != i]
        if len(cand) < m or not (np.any(x[cand] < x[i]) and np.any(x[cand] > x[i])):
            continue
        near = _neighbours(x, cand, i, m)
        fit = _local_fit(x, y, u, near, i, span, degree)
        if fit is None:
            continue
        if fit[2] > chi2_max:
            # one bad neighbour (e.g. a second outlier next to this point) may spoil the fit:
            # drop the worst-fitting neighbour once and accept the refit if it is consistent
            fit = _local_fit(x, y, u, np.delete(near, fit[3]), i, span, degree)
            if fit is None or fit[2] > (chi2_max_1 if dof > 1 else np.inf) or dof <= 1:
                continue
        pred[i], var[i] = fit[0], fit[1]
    return pred, var


def _neighbours(x, cand, i, m):
    """The ``m`` candidates nearest to x[i], balanced: half on each side where possible."""
    left = cand[x[cand] < x[i]]
    right = cand[x[cand] > x[i]]
    left = left[np.argsort(x[i] - x[left], kind="stable")]
    right = right[np.argsort(x[right] - x[i], kind="stable")]
    nl = min(len(left), max(m // 2, m - len(right)))
    return np.concatenate([left[:nl], right[:m - nl]])


def _local_fit(x, y, u, near, i, span, degree):
    """(prediction at x[i], its variance, chi^2 of the fit, index of the worst residual)."""
    t = (x[near] - x[i]) / span
    w = 1.0 / u[near] ** 2
    A = np.vander(t, degree + 1, increasing=True)
    try:
        cov = np.linalg.inv(A.T @ (A * w[:, None]))
    except np.linalg.LinAlgError:
        return None
    coef = cov @ (A.T @ (w * y[near]))
    r2 = w * (y[near] - A @ coef) ** 2
    return coef[0], cov[0, 0], float(r2.sum()), int(np.argmax(r2))
