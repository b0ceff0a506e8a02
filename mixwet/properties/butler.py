"""Butler's equation for the surface tension of liquid mixtures (monolayer surface phase).

For every component i::

    sigma = sigma_i + (R T / A_i) ln( x_i^s gamma_i^s / (x_i gamma_i) )

with the bulk mole fractions x_i, the surface-layer mole fractions x_i^s (sum 1), and

* gamma_i = gamma_i(x, T): bulk activity coefficients from Dortmund UNIFAC
  (:mod:`mixwet.properties.unifac`), combinatorial and residual parts;
* gamma_i^s: the surface layer's excess Gibbs energy is ``beta`` times the bulk one at the
  surface composition, G^E,s(x^s) = beta G^E(x^s) (Tanaka, Hack, Iida & Hara 1996), so
  ln gamma_i^s = beta ln gamma_i(x^s) with the *whole* UNIFAC ln gamma (combinatorial and
  residual scaled alike). ``beta = 1`` is Sprow & Prausnitz's choice (the surface layer obeys
  the bulk model); ``beta = 0`` (the default) makes the surface layer an ideal solution of
  molecules with unequal molar areas (Butler's equation in its ideal-surface form), so all
  the non-ideality sits in the bulk activities. Scaling both parts alike keeps a bulk-ideal system
  ideal at its surface: for methanol + ethanol Dortmund UNIFAC's combinatorial and residual
  terms nearly cancel (ln gamma_methanol^inf = -0.233 + 0.228 at 298.15 K), and scaling only the
  residual part left a spurious minimum 1.6-1.9 % below the ideal line (at x = 0.5,
  293.15 and 313.15 K). The default 0 was chosen after comparing
  beta in [0, 1] with the bundled measured sets (see the README's AARD table); it is not a
  blind prediction for beta;
* A_i = f N_A^(1/3) V_i^(2/3): molar surface area [m^2/mol] from the pure-liquid molar
  volume V_i(T), with f = 1.091 for a close-packed monolayer (Tanaka et al. 1996).

Solution. With ``beta = 0`` the surface composition is explicit in sigma,
x_i^s = x_i gamma_i exp(A_i (sigma - sigma_i) / (R T)), and sigma is the root of
h(sigma) = ln sum_i x_i^s = 0. h is a log-sum-exp of affine functions of sigma, hence
increasing and convex, and every sigma_i - (R T / A_i) ln(x_i gamma_i) lies on or above
the root; Newton's method started at the smallest of them decreases monotonically to the
root (quadratically), for any number of components, vectorised over all points. With
``beta > 0`` a binary is solved in t = ln(x_1^s / x_2^s) by a bracketed, vectorised Illinois
(modified regula falsi) iteration, three or more components by damped successive
substitution on x^s. Pure limits are exact (x_1 = 0 gives sigma_2 and x^s = x). Points that
do not converge raise :class:`~mixwet.errors.ConvergenceError`.

References
----------
Butler, Proc. R. Soc. Lond. A 135 (1932) 348, doi:10.1098/rspa.1932.0040.
Sprow, Prausnitz, Trans. Faraday Soc. 62 (1966) 1105, doi:10.1039/TF9666201105.
Tanaka, Hack, Iida, Hara, Z. Metallkd. 87 (1996) 380 (G^E,s = beta G^E(x^s); f = 1.091).
"""

from __future__ import annotations

import numpy as np

from .._validate import in_range
from ..errors import ConvergenceError
from .unifac import unifac_model

__all__ = ["butler_sigma", "molar_surface_area", "F_CLOSE_PACKED", "BETA_SURFACE"]

R = 8.314462618          # molar gas constant [J/(mol K)] (CODATA 2018, exact)
N_A = 6.02214076e23      # Avogadro constant [1/mol] (exact)
F_CLOSE_PACKED = 1.091   # geometric factor for a close-packed surface monolayer [-]
BETA_SURFACE = 0.0       # G^E,s / G^E: ideal surface solution (selected on measured data, see doc) [-]


def molar_surface_area(Vm, f: float = F_CLOSE_PACKED):
    """Molar surface area A = f N_A^(1/3) Vm^(2/3) [m^2/mol].

    Parameters
    ----------
    Vm : float or array_like
        Liquid molar volume [m^3/mol].
    f : float
        Geometric packing factor [-]; 1.091 for a close-packed monolayer.

    Examples
    --------
    >>> round(float(molar_surface_area(1.80685e-5)) / 1e4, 4)   # water at 298 K, 1e4 m^2/mol
    6.3439
    """
    return f * N_A ** (1.0 / 3.0) * np.asarray(Vm, dtype=float) ** (2.0 / 3.0)


def butler_sigma(compounds, xs, T, *, f: float = F_CLOSE_PACKED, beta: float = BETA_SURFACE,
                 tol: float = 1e-12, maxiter: int = 200, return_surface: bool = False,
                 extrapolate: bool = False):
    """Butler-equation mixture surface tension [N/m].

    Parameters
    ----------
    compounds : tuple of str
        Component names (e.g. ``("methanol", "water")``).
    xs : array_like
        Bulk mole fractions, shape ``(..., nc)``, rows summing to 1.
    T : float or array_like
        Temperature [K], broadcast against ``xs[..., 0]``.
    f : float
        Geometric factor in the molar surface area [-].
    beta : float
        Surface-layer excess Gibbs energy over the bulk one at the same composition [-]:
        ln gamma_i^s = beta ln gamma_i(x^s); 0 (default) = ideal surface layer, 1 =
        Sprow-Prausnitz; 0 <= beta <= 1.
    tol : float
        Convergence tolerance on the residual, relative to RT/A [-].
    maxiter : int
        Iteration limit.
    return_surface : bool
        Also return the surface-layer mole fractions, shape ``(..., nc)``.
    extrapolate : bool
        Allow temperatures outside the pure-component correlations' ranges.

    Returns
    -------
    sigma : ndarray
        Surface tension [N/m]; with ``return_surface`` a tuple ``(sigma, xs_surface)``.

    Examples
    --------
    >>> s, xs_s = butler_sigma(("methanol", "water"), [[0.0, 1.0], [0.2, 0.8]], 298.15,
    ...                        return_surface=True)
    >>> from mixwet.properties.pure import get_compound
    >>> bool(s[0] == get_compound("water").sigma(298.15))       # pure limit is exact
    True
    >>> bool(xs_s[1, 0] > 0.2)                                   # methanol enriches the surface
    True
    """
    from .pure import get_compound

    compounds = tuple(compounds)
    xs = np.asarray(xs, dtype=float)
    T = np.asarray(T, dtype=float)
    shape = np.broadcast_shapes(xs.shape[:-1], T.shape)
    nc = xs.shape[-1]
    xs = np.broadcast_to(xs, shape + (nc,)).reshape(-1, nc)
    in_range("beta", beta, 0.0, 1.0)
    in_range("f", f, 0.0, None, lo_open=True)
    comps = [get_compound(c) for c in compounds]
    # a scalar T stays scalar: the pure properties and UNIFAC's Psi are evaluated once
    Tf = T if T.ndim == 0 else np.broadcast_to(T, shape).ravel()
    sig = np.stack([c.sigma(Tf, extrapolate) for c in comps], axis=-1)   # (nc,) or (N, nc)
    A = molar_surface_area(np.stack([c.Vm(Tf, extrapolate) for c in comps], axis=-1), f)
    model = unifac_model(compounds)
    if nc == 1:
        s, xsur = np.broadcast_to(sig[..., 0], shape).ravel().copy(), xs.copy()
    elif beta == 0.0:
        s, xsur = _ideal_surface(model, xs, Tf, sig, A, tol, maxiter)
    elif nc == 2:
        s, xsur = _binary(model, beta, xs, Tf, sig, A, tol, maxiter)
    else:
        s, xsur = _multi(model, beta, xs, Tf, sig, A, tol, maxiter)
    s = s.reshape(shape)
    if return_surface:
        return s, xsur.reshape(shape + (nc,))
    return s


def _ideal_surface(model, xs, T, sig, A, tol, maxiter):
    """beta = 0, any number of components: Newton on h(sigma) = ln sum_i x_i^s (module doc)."""
    N, nc = xs.shape
    sig = np.broadcast_to(sig, (N, nc))
    k = np.broadcast_to(A / (R * np.asarray(T)[..., None]), (N, nc))   # A_i / (R T) [m^2/J]
    out = np.empty(N)
    xsur = xs.copy()
    pure = np.max(xs, axis=-1) >= 1.0                      # pure limits exactly: sigma_i, x^s = x
    if np.any(pure):
        out[pure] = sig[pure, np.argmax(xs[pure], axis=-1)]
    act = np.flatnonzero(~pure)
    if act.size == 0:
        return out, xsur
    xm = xs[act]
    Tm = T if np.ndim(T) == 0 else T[act]
    c, r = model.lngammas_parts(xm, Tm)
    with np.errstate(divide="ignore"):
        lna = np.log(xm) + c + r                           # ln(x_i gamma_i); -inf if absent
    km = k[act]
    u = lna - km * sig[act]                                # ln x_i^s = u_i + k_i sigma
    # start where one term alone is 1, the smallest such sigma: h >= 0 there
    s = np.min(np.where(np.isfinite(lna), sig[act] - lna / km, np.inf), axis=-1)
    for _it in range(maxiter):
        z = u + km * s[:, None]
        zmax = np.max(z, axis=-1)
        e = np.exp(z - zmax[:, None])
        tot = e.sum(axis=-1)
        h = np.log(tot) + zmax
        w = e / tot[:, None]                               # x^s at the current sigma
        done = h <= tol                                    # h decreases to 0 from above
        if np.any(done):
            d = act[done]
            out[d] = s[done]
            xsur[d] = w[done]
            keep = ~done
            act, s, h, w, u, km = act[keep], s[keep], h[keep], w[keep], u[keep], km[keep]
            if act.size == 0:
                return out, xsur
        s = s - h / np.sum(w * km, axis=-1)
    i = int(act[np.argmax(h)])
    raise ConvergenceError("Butler equation (ideal surface layer) did not converge", maxiter,
                           float(np.max(h)), {"x": xs[i].tolist(),
                                              "T": float(np.broadcast_to(T, (N,))[i])})


def _binary(model, beta, xs, T, sig, A, tol, maxiter):
    N = xs.shape[0]
    scalarT = np.ndim(T) == 0
    sig = np.broadcast_to(sig, (N, 2))
    A = np.broadcast_to(A, (N, 2))
    s = np.empty(N)
    xsur = xs.copy()
    x1 = xs[:, 0]
    pure1 = x1 >= 1.0
    pure2 = x1 <= 0.0
    s[pure1] = sig[pure1, 0]
    s[pure2] = sig[pure2, 1]
    m = ~(pure1 | pure2)
    if not np.any(m):
        return s, xsur
    xb, sg, Am = xs[m], sig[m], A[m]
    Tm = T if scalarT else T[m]
    RT = R * Tm
    state = model.prepare(Tm)
    lc, lr = model.lngammas_parts(xb, Tm, state)
    lng_b = lc + lr
    c1 = np.log(xb[:, 0]) + lng_b[:, 0]
    c2 = np.log(xb[:, 1]) + lng_b[:, 1]
    k1, k2 = RT / Am[:, 0], RT / Am[:, 1]
    dsig = sg[:, 0] - sg[:, 1]

    def resid(t, idx):
        e = np.exp(-np.abs(t))
        l1p = np.log1p(e)
        ln1 = np.where(t >= 0, -l1p, t - l1p)     # ln x1s = -ln(1 + exp(-t)), overflow-safe
        ln2 = ln1 - t                              # ln x2s
        st = state if scalarT else (state[0][idx], state[1][idx], state[2][idx])
        c, r = model.parts_columns([np.exp(ln1), np.exp(ln2)], st)
        lg1 = beta * (c[0] + r[0])
        lg2 = beta * (c[1] + r[1])
        return (dsig[idx] + k1[idx] * (ln1 + lg1 - c1[idx])
                - k2[idx] * (ln2 + lg2 - c2[idx])), ln1, np.stack([lg1, lg2], axis=-1)

    M = xb.shape[0]
    allidx = np.arange(M)
    # bracket around the bulk value shifted by the ideal-solution estimate; widened per point
    # (only where the residual does not change sign) up to +/- 60 in t = ln(x1s/x2s)
    t0 = np.log(xb[:, 0]) - np.log(xb[:, 1]) - dsig * 0.5 * (1.0 / k1 + 1.0 / k2)
    half = 2.0
    lo, hi = t0 - half, t0 + half
    flo, _, _ = resid(lo, allidx)
    fhi, _, _ = resid(hi, allidx)
    for _w in range(6):
        bad_lo, bad_hi = flo >= 0, fhi <= 0
        if not (np.any(bad_lo) or np.any(bad_hi)):
            break
        half *= 3.0
        if np.any(bad_lo):
            i = np.flatnonzero(bad_lo)
            lo[i] = t0[i] - half
            flo[i] = resid(lo[i], i)[0]
        if np.any(bad_hi):
            i = np.flatnonzero(bad_hi)
            hi[i] = t0[i] + half
            fhi[i] = resid(hi[i], i)[0]
    bad = ~((flo < 0) & (fhi > 0))
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        raise ConvergenceError("Butler equation: no sign change of the residual in the bracket",
                               0, float("nan"), {"x": xb[i].tolist(),
                                                 "T": float(np.broadcast_to(Tm, (M,))[i])})
    scale = np.maximum(k1, k2) * tol
    side = np.zeros(M)
    t_out = np.empty(M)
    ln1_out = np.empty(M)
    lg_out = np.empty((M, 2))
    act = allidx
    for _it in range(maxiter):
        t = (lo * fhi - hi * flo) / (fhi - flo)
        ft, ln1, lg = resid(t, act)
        done = (np.abs(ft) <= scale[act]) | (hi - lo < 1e-14 * np.maximum(1.0, np.abs(t)))
        if np.any(done):
            d = act[done]
            t_out[d], ln1_out[d], lg_out[d] = t[done], ln1[done], lg[done]
            keep = ~done
            act = act[keep]
            if act.size == 0:
                break
            t, ft, lo, hi, flo, fhi, side = (a[keep] for a in (t, ft, lo, hi, flo, fhi, side))
        neg = ft < 0
        # Illinois: halve the retained end's function value when the same end is kept twice
        lo = np.where(neg, t, lo)
        flo = np.where(neg, ft, np.where(side == -1, flo * 0.5, flo))
        hi = np.where(neg, hi, t)
        fhi = np.where(neg, np.where(side == 1, fhi * 0.5, fhi), ft)
        side = np.where(neg, 1, -1)
    else:
        r = np.abs(ft) / (scale[act] / tol)
        i = int(np.argmax(r))
        raise ConvergenceError("Butler equation did not converge", maxiter, float(r[i]),
                               {"x": xb[act[i]].tolist(), "t": float(t[i])})
    ln2 = ln1_out - t_out
    s[m] = sg[:, 0] + k1 * (ln1_out + lg_out[:, 0] - c1)
    xsur[m] = np.stack([np.exp(ln1_out), np.exp(ln2)], axis=-1)
    return s, xsur


def _multi(model, beta, xs, T, sig, A, tol, maxiter):
    """Successive substitution on x^s; sigma from sum_i x_i^s = 1 by Newton in sigma."""
    N, nc = xs.shape
    T = np.broadcast_to(T, (N,))
    sig = np.broadcast_to(sig, (N, nc))
    A = np.broadcast_to(A, (N, nc))
    RT = (R * T)[:, None]
    lng_b = model.lngammas(xs, T)
    with np.errstate(divide="ignore"):
        lnxb = np.log(xs)
    present = xs > 0

    def surf_lng(x_s, Tx):
        return beta * model.lngammas(x_s, Tx)

    xsur = xs.copy()
    s = np.sum(xs * sig, axis=-1)
    for _ in range(maxiter):
        lgs = surf_lng(np.where(present, xsur, 0.0) + 1e-300 * ~present, T)
        base = np.where(present, lnxb + lng_b - lgs, -np.inf)       # ln(x_i gamma_i / gamma_i^s)
        for _ in range(50):                                           # Newton on sum(xs_i) = 1
            e = np.exp(base + A * (s[:, None] - sig) / RT)
            g = e.sum(axis=-1) - 1.0
            dg = (e * A / RT).sum(axis=-1)
            step = g / dg
            s = s - step
            if np.all(np.abs(step) < 1e-15):
                break
        e = np.exp(base + A * (s[:, None] - sig) / RT)
        new = e / e.sum(axis=-1, keepdims=True)
        change = np.max(np.abs(new - xsur), axis=-1)
        xsur = 0.5 * xsur + 0.5 * new
        if np.all(change < tol):
            xsur = new
            return s, xsur
    i = int(np.argmax(change))
    raise ConvergenceError("Butler equation (multicomponent) did not converge", maxiter,
                           float(change[i]), {"x": xs[i].tolist(), "T": float(T[i])})
