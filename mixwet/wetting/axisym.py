"""Tier ``axisym``: the axisymmetric Young-Laplace sessile drop with gravity.

Formulation
-----------
Lengths are scaled by L = V^(1/3), so the only parameters are theta and the Bond number
Bo = rho g L^2 / gamma_lv. With x the radius, z the depth below the apex and phi the
profile angle, the Young-Laplace equation reads

    d(phi)/ds = F = 2 k0 + Bo z - sin(phi)/x,    dx/ds = cos(phi),   dz/ds = sin(phi)

(k0: apex curvature). phi grows monotonically from 0 at the apex to theta at the
contact line, so we integrate in tau = ln(phi) from tau0 = ln(phi0), phi0 = 1e-6 theta,
to ln(theta) exactly: no event location, and the flat centre of a puddle (where phi is
exponentially small) is crossed analytically. Up to phi0 the profile is the linearised
solution z = (2 k0 / Bo)(I0(sqrt(Bo) x) - 1) (Bessel I; its relative error is O(phi0^2)
= 1e-12 theta^2). The shooting unknown is q = ln(x0), the radius where phi = phi0: the
dimensionless volume V'(q) is then smooth and increasing (d ln V'/dq is 3 for
near-spherical drops, 2 for puddles and smaller in the transition, never exponentially
small), so a bracketed secant iteration on ln V'(q) = 0 is well conditioned at every Bond
number (shooting on k0 itself is hopeless for puddles, k0 ~ exp(-R/l_c)).

Along the profile we integrate x, z, V, the excess area D = A_lv - pi x^2 (so that the
energy A_lv - cos(theta) pi a^2 = D + 2 pi a^2 sin^2(theta/2) does not cancel at small
theta) and M = int z dV, all five as logarithms: near the apex they grow as powers of phi,
i.e. linearly in tau, which cuts the integrator's steps there about fourfold. The ODE is
solved with DOP853 (scipy.integrate.ode, absolute tolerance on the logarithms = relative
tolerance on the values); the shooting runs at 1e-6 first and finishes at the requested
tolerance with a secant pair and a linear extrapolation to the exact volume. A last
integration at the extrapolated root with a 10x tighter tolerance is returned, and its
difference to the extrapolated solution is the a-posteriori ``error_estimate`` (never below
a calibrated floor of 3x the integrator tolerance). Measured over theta 0.5 ... 179.5 deg,
Bo 0 ... 1000 and tol 1e-3 ... 1e-10 the true error stayed below tol; near 180 deg the
contact radius R sin(theta) is small, so the integrator tolerance is tightened by
2 sin(theta), and at 179.5 deg round-off limits the estimate to ~1e-10.

Energy E = gamma_lv A_lv + (gamma_sl - gamma_sv) A_sl + rho g int z_up dV with z_up measured
up from the substrate; ``pressure`` is the volume multiplier, the pressure jump at the
substrate, 2 gamma k0 + rho g h.
"""

from __future__ import annotations

import math
import time

import numpy as np

from .._validate import in_range
from ..errors import ConvergenceError, InputError

__all__ = ["solve_axisym", "shoot", "gravity_effect", "TOL_MIN"]

TOL_MIN = 1e-11
_PHI0_FRAC = 1e-6
_PI = math.pi


def _start(q: float, bo: float, phi0: float):
    """Apex curvature and state [x, z, V, D, M] at phi = phi0 from the linearised profile."""
    from scipy.special import ive

    x0 = math.exp(q)
    y = math.sqrt(bo) * x0
    if y < 1e-3:  # series in (y/2)^2: I0, I1, I2 ratios without cancellation
        y2 = y * y / 4.0
        f = math.factorial
        s1 = sum(y2 ** k / (f(k) * f(k + 1)) for k in range(5))      # 2 I1(y) / y
        H = sum(y2 ** k / f(k + 1) ** 2 for k in range(5)) / (2.0 * s1)  # (I0-1)/(y I1)
        P = sum(y2 ** k / (f(k) * f(k + 2)) for k in range(5)) / (2.0 * s1)  # I2/(y I1)
        k0 = phi0 / (x0 * s1)
    else:
        i0, i1, i2 = float(ive(0, y)), float(ive(1, y)), float(ive(2, y))
        ey = math.exp(-y)
        k0 = phi0 * ey * y / (2.0 * x0 * i1)
        H = (i0 - ey) / (y * i1)
        P = i2 / (y * i1)
    z0 = phi0 * x0 * H
    V0 = _PI * phi0 * x0 ** 3 * P
    D0 = _PI * x0 * x0 * phi0 * phi0 / 4.0
    M0 = _PI * x0 * x0 * z0 * z0 / 3.0
    return k0, y, np.array([x0, z0, V0, D0, M0])


def _rhs_factory(k0: float, bo: float):
    """Right-hand side in tau = ln(phi) for the logarithms of the (positive, growing) states
    [x, z, V, D, M]: near the apex they grow like powers of phi, i.e. linearly in tau, so the
    integrator takes long steps there."""
    sin, cos, exp = math.sin, math.cos, math.exp
    k2 = 2.0 * k0

    def ex(v):  # exp clipped so that a wild trial step gives huge numbers, not an exception
        return exp(v if v < 700.0 else 700.0)

    def f(t, y):
        phi = exp(t)
        x = ex(y[0])
        z = ex(y[1])
        sp = sin(phi)
        w = phi / (k2 + bo * z - sp / x)      # ds/dtau
        dz = w * sp
        px2 = _PI * x * x
        sh = sin(0.5 * phi)
        return [w * cos(phi) / x, dz / z, px2 * dz * ex(-y[2]),
                4.0 * _PI * x * sh * sh * w * ex(-y[3]), px2 * z * dz * ex(-y[4])]

    return f


def shoot(q: float, bo: float, theta: float, rtol: float, record: bool = False):
    """Integrate one profile in units of V^(1/3).

    Parameters
    ----------
    q : float
        ln of the radius x0 where the profile angle reaches phi0 = 1e-6 theta [-].
    bo : float
        Bond number [-].
    theta : float
        Contact angle [rad].
    rtol : float
        Relative tolerance of the DOP853 integrator [-].
    record : bool
        Also return the accepted steps (tau, state) for the profile.

    Returns
    -------
    k0, state at the contact line [x, z, V, D, M], steps (or None)
    """
    from scipy.integrate import ode

    phi0 = theta * _PHI0_FRAC
    k0, y0, s0 = _start(q, bo, phi0)
    f = _rhs_factory(k0, bo)
    # states are logarithms: an absolute tolerance on them is a relative one on the values
    # (capped at 1e-6: looser runs save little and may wander on trial steps)
    r = ode(f).set_integrator("dop853", rtol=1e-15, atol=min(rtol, 1e-6), nsteps=100000)
    steps = None
    if record:
        steps = []
        r.set_solout(lambda t, y: steps.append((t, np.exp(y))))
    r.set_initial_value(np.log(s0), math.log(phi0))
    with np.errstate(over="ignore"):
        end = np.exp(r.integrate(math.log(theta)))
    if not r.successful() or not np.all(np.isfinite(end)):
        raise ConvergenceError("axisym: profile integration failed", 0, math.nan,
                               {"q": q, "bond_number": bo, "theta_rad": theta})
    return k0, end, (steps, s0, y0) if record else None


def _initial_q(theta: float, bo: float) -> float:
    t = math.tan(theta / 2.0)
    a = (6.0 / (_PI * t * (3.0 + t * t))) ** (1.0 / 3.0)
    R = a * (1.0 + t * t) / (2.0 * t)
    q = math.log(_PHI0_FRAC * theta * R)
    if bo > 0:
        sc = math.sqrt(bo)
        h = 2.0 * math.sin(theta / 2.0) / sc        # puddle height 2 l_c sin(theta/2)
        Rp = math.sqrt(1.0 / (_PI * h))
        edge = math.log(1.0 / _PHI0_FRAC) / sc       # flat region ends ~ln(theta/phi0) l_c inside
        if Rp - edge > 0:
            q = max(q, math.log(Rp - edge))
    return q


def _find_q(q, slope, bo, theta, rtol, g_tol, record, max_iter, state):
    """Root of g(q) = ln V'(q) (increasing in q): secant steps, kept inside the bracket once a
    sign change is found (bisection when a secant step would leave it)."""
    lo = hi = None          # q with g < 0, q with g > 0
    prev = None
    g = math.nan
    while True:
        state["it"] += 1
        if state["it"] > max_iter:
            raise ConvergenceError("axisym: shooting on the flat-region radius did not converge",
                                   state["it"], abs(g), {**state, "q": q, "bracket": (lo, hi)})
        k0, end, rec = shoot(q, bo, theta, rtol, record=record)
        g = math.log(end[2])
        if abs(g) < g_tol:
            return q, g, slope, k0, end, rec
        if prev is not None and q != prev[0]:
            s_new = (g - prev[1]) / (q - prev[0])
            if s_new > 0:
                slope = s_new
        if g < 0:
            lo = q
        else:
            hi = q
        prev = (q, g)
        qn = q - g / slope
        if lo is not None and hi is not None:
            if not (min(lo, hi) < qn < max(lo, hi)):
                qn = 0.5 * (lo + hi)
            if abs(hi - lo) < 1e-15:
                return q, g, slope, k0, end, rec
        else:
            qn = q + max(-5.0, min(5.0, qn - q))
        q = qn


def gravity_effect(theta_deg: float, bond_number: float, rtol: float = 1e-8) -> dict:
    """First-order estimate of how much gravity changes a drop, from one integration.

    Integrates the profile with gravity from the zero-gravity (spherical cap) flat-region
    radius q_cap and corrects the result to the right volume by similarity (at first order
    in Bo, lengths scale as V^(1/3), areas as V^(2/3)). The relative changes of base diameter,
    height and liquid-vapour area against the cap are then exact to first order in Bo
    (checked against full solutions in tests/wetting/test_solve.py: within 1 % while the
    effect is below 1e-2, and within a factor 0.68 ... 2.5 up to 10 %).

    Parameters
    ----------
    theta_deg : float
        Contact angle [deg].
    bond_number : float
        Bo = rho g V^(2/3) / gamma [-].
    rtol : float
        Integrator tolerance [-]; the estimate's absolute accuracy is ~ 3 rtol.

    Returns
    -------
    dict
        ``base_diameter``, ``height``, ``lv_area``: signed relative changes [-]; ``max``: the
        largest magnitude [-].

    Examples
    --------
    >>> e = gravity_effect(60.0, 1e-4)
    >>> round(e["max"] / 1e-4, 3)   # ~0.0775 Bo: height falls by 7.75e-6 at Bo = 1e-4
    0.078
    """
    from .cap import cap_geometry

    th = math.radians(theta_deg)
    g0 = cap_geometry(1.0, theta_deg)
    q = math.log(_PHI0_FRAC * th * float(g0["radius_of_curvature"]))
    _, end, _ = shoot(q, float(bond_number), th, rtol)
    x, z, V, D, _M = (float(v) for v in end)
    g = math.log(V)
    out = {"base_diameter": math.log(x) - g / 3.0 - math.log(float(g0["base_radius"])),
           "height": math.log(z) - g / 3.0 - math.log(float(g0["height"])),
           "lv_area": math.log(D + _PI * x * x) - 2.0 * g / 3.0 - math.log(float(g0["lv_area"]))}
    out = {k: math.expm1(v) for k, v in out.items()}
    out["max"] = max(abs(v) for v in out.values())
    return out


def _rtol_for(tol: float, theta: float = math.pi / 2) -> float:
    # DOP853's global error on this smooth problem stays below ~3x its rtol (measured against
    # rtol 1e-13 solutions over theta x Bo grids, tests/wetting/test_axisym.py); 1/10 keeps a
    # margin of ~3.
    # (clamped at 1e-6: looser integrations save little and leave the calibrated regime).
    # Above 150 deg the contact radius a = R sin(theta) is small against the radius R the
    # profile passes through, so its relative error is amplified: tighten by 2 sin(theta).
    return min(max(tol / 10.0 * _amplification(theta), 2.5e-14), 1e-6)


THETA_MIN_DEG, THETA_MAX_DEG = 0.5, 179.5  # [deg] validated range of solve_axisym


def _amplification(theta: float) -> float:
    return min(1.0, 2.0 * math.sin(theta))


def solve_axisym(scene, tol: float = 1e-8, *, n_profile: int = 201, max_iter: int = 60,
                 verify: bool = True):
    """Axisymmetric sessile drop with gravity on a flat homogeneous substrate.

    Parameters
    ----------
    scene : Scene
        Scalar scene; 0 < theta < 180 [deg] (validated range of the method:
        0.5 ... 179.5 deg and Bond number 0 ... 1000).
    tol : float
        Requested relative accuracy of base diameter, height, areas and energy [-],
        1e-11 <= tol < 1.
    n_profile : int
        Number of profile points, uniform in arc length.
    max_iter : int
        Cap on shooting iterations.
    verify : bool
        Run the a-posteriori check (one more integration, 10x tighter, which is returned).
        False saves that integration (~20 %) and reports the calibrated bound
        9 rtol / min(1, 2 sin(theta)) (0.9 tol) as the error estimate instead.

    Returns
    -------
    DropResult
        ``tier="axisym"``; ``profile`` is (n, 2) (r, z) [m] from the contact line to the
        apex; ``extra`` holds ``apex_curvature`` [1/m], ``bond_number`` and ``ode_rtol``.

    Raises
    ------
    InputError
        A contact angle outside 0.5 ... 179.5 deg.
    ConvergenceError
        If the shooting does not converge (with the last iterate in ``state``).

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> r = solve_axisym(Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0,
    ...                        density=1.0, gravity=1.0), tol=1e-10)
    >>> round(r.base_radius, 9), round(r.energy, 9)  # reference: surface-evolver.md table
    (1.025240589, 2.799631664)
    """
    from .result import DropResult, spreads_result

    t_start = time.perf_counter()
    if scene.is_batch:
        raise InputError("scene", "batch scene", "a scalar scene (use solve() or solve_many() "
                         "for batches)")
    if scene.spreads:
        return spreads_result(scene)
    tol = float(in_range("tol", tol, TOL_MIN, 1, hi_open=True, unit="relative"))
    # the validated range of the method; outside it the shooting is not trusted (and a drop of
    # a few micro-degrees is a film: without gravity the cap tier treats any angle exactly)
    in_range("contact_angle", scene.contact_angle, THETA_MIN_DEG, THETA_MAX_DEG,
             unit="deg for the axisymmetric tier; without gravity the cap takes any angle")
    theta = math.radians(scene.contact_angle)
    L = scene.volume ** (1.0 / 3.0)
    bo = scene.density * scene.gravity * L * L / scene.surface_tension
    rtol_final = _rtol_for(tol, theta)
    rtol_loose = 1e-6
    state = {"it": 0, "bo": bo, "theta_deg": scene.contact_angle}
    # 1) loose integration: bracketed secant on ln V'(q) = 0 down to |g| < 1e-4
    q, g, slope, k0, end, rec = _find_q(_initial_q(theta, bo), 3.0 if bo < 1.0 else 2.0, bo,
                                        theta, rtol_loose, 1e-4, False, max_iter, state)
    # 2) at the final tolerance: secant steps until |g| < 1e-7, then linear extrapolation of
    #    every output through the last two iterates to ln V' = 0 (error O(g1 g2), far below
    #    the ODE error)
    if rtol_loose != rtol_final:
        q = q - g / slope
        state["it"] += 1
        k0, end, rec = shoot(q, bo, theta, rtol_final)
        g = math.log(end[2])
    q1, g1, k01, end1 = q, g, k0, end
    while True:
        q2 = q1 - g1 / slope
        state["it"] += 1
        k02, end2, rec = shoot(q2, bo, theta, rtol_final, record=True)
        g2 = math.log(end2[2])
        if g2 != g1 and q2 != q1:
            s_new = (g2 - g1) / (q2 - q1)
            slope = s_new if s_new > 0 else slope
        if abs(g2) < 1e-7 or state["it"] >= max_iter:
            break
        q1, g1, k01, end1 = q2, g2, k02, end2
    if abs(g2) >= 1e-7:
        raise ConvergenceError("axisym: volume not met at the final tolerance", state["it"],
                               abs(g2), {**state, "q": q2})
    # extrapolate only through a pair whose volumes differ by well more than the integrator's
    # noise (~rtol), and never far beyond it; otherwise |g2| is already at the noise level
    pair_ok = abs(g2 - g1) > 50.0 * rtol_final and abs(g2) <= 2.0 * abs(g2 - g1)
    if pair_ok:
        w = -g2 / (g2 - g1)
        end = end2 + w * (end2 - end1)
        k0 = k02 + w * (k02 - k01)
        q = q2 + w * (q2 - q1)
    else:
        end, k0, q = end2, k02, q2
    # a-posteriori error: integrate once more at the extrapolated root with a 10x tighter
    # tolerance and return that (more accurate) solution; its difference to the extrapolated
    # one bounds the error of the looser one, hence (conservatively) of the returned one
    rtol_check = max(rtol_final / 10.0, 2.5e-14)
    if verify:
        state["it"] += 1
        k0c, endc, recc = shoot(q, bo, theta, rtol_check, record=True)
        outs = lambda e: np.array([e[0], e[1], e[3] + _PI * e[0] ** 2, _energy_units(e, bo, theta)])  # noqa: E731
        gc = math.log(endc[2])
        if pair_ok:  # back onto the exact volume along the secant direction d(state)/d(ln V')
            endc = endc - (end2 - end1) / (g2 - g1) * gc
            k0c = k0c - (k02 - k01) / (g2 - g1) * gc
        diff = float(np.max(np.abs(outs(endc) / outs(end) - 1.0)))
        end, k0, rec = endc, k0c, recc
        floor = 3.0 * rtol_check / _amplification(theta)
    else:
        # no check: the calibrated bound (the true error stayed below ~15 rtol / (2 sin theta)
        # over the validation grid), the profile from the last iterate
        diff = math.nan
        floor = 9.0 * rtol_final / _amplification(theta)
    it = state["it"]
    g = math.log(end[2])
    x, z, V, D, M = (float(v) for v in end)
    gamma = scene.surface_tension
    sh = math.sin(theta / 2.0)
    a = x * L
    h = z * L
    A_lv = (D + _PI * x * x) * L * L
    A_sl = _PI * a * a
    zup = (z * V - M) * L ** 4                       # int z_up dV [m^4]
    rho_g = scene.density * scene.gravity
    energy = gamma * (D + 2.0 * _PI * x * x * sh * sh) * L * L + rho_g * zup
    pressure = 2.0 * gamma * k0 / L + rho_g * h
    if verify:
        profile = _profile(rec, k0, bo, theta, q, z, L, int(n_profile))
    else:
        profile = _profile(rec, k02, bo, theta, q2, float(end2[1]), L, int(n_profile))
        profile[:, 0] *= x / float(end2[0])     # stretch by the (<= 1e-7) extrapolation
        profile[:, 1] *= z / float(end2[1])
    # error estimate: the check difference (with 20 % for the tighter run's own error), never
    # below the integrator's calibrated floor, plus the volume residual
    err = (floor if not verify else max(1.2 * diff, floor)) + abs(g)
    return DropResult(
        base_radius=a, base_diameter=2.0 * a, contact_area=A_sl, height=h, lv_area=A_lv,
        volume=V * L ** 3, contact_angle=float(scene.contact_angle), energy=energy,
        pressure=pressure, tier="axisym", reason="requested", converged=err <= tol,
        iterations=it, error_estimate=err, wall_time=time.perf_counter() - t_start,
        profile=profile, base_diameter_parallel=2.0 * a, base_diameter_perpendicular=2.0 * a,
        contact_angle_parallel=float(scene.contact_angle),
        contact_angle_perpendicular=float(scene.contact_angle), aspect_ratio=1.0,
        extra={"apex_curvature": k0 / L, "bond_number": bo,
               "ode_rtol": rtol_check if verify else rtol_final,
               "check_difference": diff, "z_moment": zup},
    )


def _energy_units(e, bo, theta):
    """E / (gamma L^2) from a contact-line state [x, z, V, D, M]."""
    sh = math.sin(theta / 2.0)
    return e[3] + 2.0 * _PI * e[0] ** 2 * sh * sh + bo * (e[1] * e[2] - e[4])


class _QuinticHermite:
    """Piecewise quintic Hermite interpolant from values, first and second derivatives."""

    def __init__(self, t, y, d1, d2):
        self.t, self.y, self.d1, self.d2 = t, y, d1, d2

    def __call__(self, tq):
        t = self.t
        i = np.clip(np.searchsorted(t, tq, side="right") - 1, 0, len(t) - 2)
        h = (t[i + 1] - t[i])[:, None]
        u = ((tq - t[i]) / (t[i + 1] - t[i]))[:, None]
        u2, u3 = u * u, u * u * u
        u4, u5 = u3 * u, u3 * u2
        H0 = 1 - 10 * u3 + 15 * u4 - 6 * u5
        H1 = u - 6 * u3 + 8 * u4 - 3 * u5
        H2 = 0.5 * u2 - 1.5 * u3 + 1.5 * u4 - 0.5 * u5
        H3 = 0.5 * u3 - u4 + 0.5 * u5
        H4 = -4 * u3 + 7 * u4 - 3 * u5
        H5 = 10 * u3 - 15 * u4 + 6 * u5
        y, d1, d2 = self.y, self.d1, self.d2
        return (H0 * y[i] + H1 * h * d1[i] + H2 * h * h * d2[i] + H3 * h * h * d2[i + 1]
                + H4 * h * d1[i + 1] + H5 * y[i + 1])


def _profile(rec, k0, bo, theta, q, z_end, L, n):
    """(n, 2) profile (r, z_up) [m], contact line -> apex, near-uniform in arc length.

    Points are evaluated on the curve itself: the linearised solution in the flat region and
    a quintic Hermite interpolant of the accepted DOP853 steps (values, exact first and
    differenced second derivatives) beyond; only the spacing comes from a polyline estimate
    of the arc length. Points lie within ~1e-8 (tol 1e-10) ... 1e-5 (tol 1e-6) of the curve,
    relative to the drop size.
    """
    from scipy.special import ive

    steps, s0, y0 = rec
    ts = np.array([t for t, _ in steps])
    Y = np.array([y[:2] for _, y in steps])
    keep = np.concatenate([[True], np.diff(ts) > 0])
    ts, ys = ts[keep], Y[keep]
    k2 = 2.0 * k0

    def f(t, y):  # vectorised (x, z) part of the right-hand side
        phi = np.exp(t)
        sp = np.sin(phi)
        w = phi / (k2 + bo * y[:, 1] - sp / y[:, 0])
        return np.column_stack([w * np.cos(phi), w * sp])

    # first derivatives exact; second by a centred difference along the flow (O(eps^2) ~ 1e-10)
    d1 = f(ts, ys)
    eps = 1e-5
    d2 = (f(ts + eps, ys + eps * d1) - f(ts - eps, ys - eps * d1)) / (2 * eps)
    spl = _QuinticHermite(ts, ys, d1, d2)
    x0, z0 = float(s0[0]), float(s0[1])

    def flat(xs):
        if y0 < 1e-3:
            return z0 * (xs / x0) ** 2
        yy = math.sqrt(bo) * xs
        return z0 * (ive(0, yy) * np.exp(yy - y0) - math.exp(-y0)) / (float(ive(0, y0)) - math.exp(-y0))

    m = max(8 * n, 400)
    xs = np.linspace(0.0, x0, 64)
    tt = np.linspace(ts[0], ts[-1], m)
    # one parameter u along the whole curve: u in [0, 1] flat region, u in [1, 2] ODE part
    u = np.concatenate([xs / x0, 1.0 + (tt - ts[0]) / (ts[-1] - ts[0])])
    pts = np.vstack([np.column_stack([xs, flat(xs)]), spl(tt)])
    seg = np.hypot(np.diff(pts[:, 0]), np.diff(pts[:, 1]))
    s = np.concatenate([[0.0], np.cumsum(seg)])
    uu = np.interp(np.linspace(0.0, s[-1], n), s, u)
    out = np.empty((n, 2))
    fl = uu <= 1.0
    out[fl, 0] = uu[fl] * x0
    out[fl, 1] = flat(out[fl, 0])
    out[~fl] = spl(ts[0] + (uu[~fl] - 1.0) * (ts[-1] - ts[0]))
    out[-1] = (float(ys[-1, 0]), z_end)
    out[0] = (0.0, 0.0)
    prof = np.column_stack([out[:, 0], z_end - out[:, 1]])[::-1] * L
    prof[0, 1] = 0.0
    return prof
