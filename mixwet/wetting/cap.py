"""Tier ``cap``: the spherical cap, exact for zero gravity on a flat homogeneous substrate.

Every quantity is a closed form in t = tan(theta/2), which stays accurate (no cancellation)
over the whole open interval 0 < theta < 180 deg:

* height / base radius: h = a t
* volume: V = pi a^3 t (3 + t^2) / 6, so a = (6 V / (pi t (3 + t^2)))^(1/3)
* radius of curvature: R = a (1 + t^2) / (2 t)
* liquid-vapour area: A_lv = pi a^2 (1 + t^2); contact area A_sl = pi a^2
* surface energy over gamma_lv: A_lv - cos(theta) A_sl = pi a^2 t^2 (3 + t^2) / (1 + t^2)
* first moment of volume about the substrate: int z dV = pi a^4 t^2 (2 + t^2) / 12

All functions are vectorised over numpy arrays.
"""

from __future__ import annotations

import math
import time

import numpy as np

from .._validate import in_range

__all__ = ["cap_geometry", "cap_from_base", "cap_outline", "solve_cap", "cap_angle_from_base"]


def _t(theta_deg):
    return np.tan(np.radians(np.asarray(theta_deg, dtype=float)) / 2.0)


def cap_geometry(volume, theta_deg):
    """Closed-form geometry of a spherical cap of given volume and contact angle.

    Parameters
    ----------
    volume : float or array
        Cap volume V [m^3], > 0.
    theta_deg : float or array
        Contact angle theta [deg], 0 < theta < 180.

    Returns
    -------
    dict of arrays
        ``base_radius`` [m], ``base_diameter`` [m], ``height`` [m], ``radius_of_curvature`` [m],
        ``lv_area`` [m^2], ``contact_area`` [m^2], ``surface_energy_per_tension`` (A_lv - cos(theta)
        A_sl) [m^2], ``z_moment`` (int z dV, z up from the substrate) [m^4].

    Examples
    --------
    >>> g = cap_geometry(1.0, 90.0)        # hemisphere: a = h = (3/(2 pi))^(1/3)
    >>> bool(abs(g["base_radius"] - (3 / (2 * math.pi)) ** (1 / 3)) < 1e-15)
    True
    >>> round(float(cap_geometry(1.0, 60.0)["base_radius"]), 10)
    0.9974575453
    """
    V = in_range("volume", volume, 0, None, lo_open=True, unit="m^3")
    th = in_range("theta_deg", theta_deg, 0, 180, lo_open=True, hi_open=True, unit="deg")
    t = _t(th)
    a = np.cbrt(6.0 * V / (math.pi * t * (3.0 + t * t)))
    return _from_a_t(a, t)


def _from_a_t(a, t):
    t2 = t * t
    a2 = a * a
    return {
        "base_radius": a,
        "base_diameter": 2.0 * a,
        "height": a * t,
        "radius_of_curvature": a * (1.0 + t2) / (2.0 * t),
        "lv_area": math.pi * a2 * (1.0 + t2),
        "contact_area": math.pi * a2,
        "surface_energy_per_tension": math.pi * a2 * t2 * (3.0 + t2) / (1.0 + t2),
        "z_moment": math.pi * a2 * a2 * t2 * (2.0 + t2) / 12.0,
        "volume": math.pi * a2 * a * t * (3.0 + t2) / 6.0,
    }


def cap_from_base(base_radius, theta_deg):
    """Spherical cap of given base radius and contact angle.

    Parameters
    ----------
    base_radius : float or array
        Contact radius a [m], > 0.
    theta_deg : float or array
        Contact angle [deg], 0 < theta < 180.

    Returns
    -------
    dict of arrays
        The keys of :func:`cap_geometry`, including ``volume`` [m^3].

    Examples
    --------
    >>> round(float(cap_from_base(1.0, 90.0)["volume"] / (2 * math.pi / 3)), 12)
    1.0
    """
    a = in_range("base_radius", base_radius, 0, None, lo_open=True, unit="m")
    th = in_range("theta_deg", theta_deg, 0, 180, lo_open=True, hi_open=True, unit="deg")
    return _from_a_t(a * np.ones_like(th), _t(th))


def cap_angle_from_base(volume, base_radius):
    """Contact angle [deg] of the spherical cap with volume V [m^3] and base radius a [m].

    Solves t^3 + 3 t = k with k = 6 V / (pi a^3), t = tan(theta/2), by the real root
    t = 2 sinh(asinh(k/2)/3) (one real root since the cubic is monotone), so every
    V > 0, a > 0 has exactly one cap.

    Parameters
    ----------
    volume : float or array
        Cap volume V [m^3], > 0.
    base_radius : float or array
        Contact radius a [m], > 0.

    Returns
    -------
    float or array
        Contact angle [deg].

    Examples
    --------
    >>> g = cap_geometry(2e-9, 37.0)
    >>> bool(abs(cap_angle_from_base(2e-9, g["base_radius"]) - 37.0) < 1e-12)
    True
    """
    V = in_range("volume", volume, 0, None, lo_open=True, unit="m^3")
    a = in_range("base_radius", base_radius, 0, None, lo_open=True, unit="m")
    k = 6.0 * V / (math.pi * a ** 3)
    t = 2.0 * np.sinh(np.arcsinh(k / 2.0) / 3.0)
    th = np.degrees(2.0 * np.arctan(t))
    return float(th) if np.ndim(th) == 0 else th


def cap_outline(base_radius, theta_deg, n: int = 201) -> np.ndarray:
    """(n, 2) outline (r, z) [m] of a spherical cap from the contact line (z = 0) to the apex,
    the ``profile`` of a cap result (the mesh tier's dense start profile, apex first, is
    :func:`mixwet.wetting.mesh.build.cap_profile`).

    Parameters
    ----------
    base_radius : float
        Contact radius a [m].
    theta_deg : float
        Contact angle [deg].
    n : int
        Number of points, >= 2.

    Examples
    --------
    >>> p = cap_outline(1.0, 90.0, 5)      # hemisphere of radius 1
    >>> p[0].tolist(), [round(float(v), 12) for v in p[-1]]
    ([1.0, 0.0], [0.0, 1.0])
    """
    a = float(base_radius)
    t = math.tan(math.radians(float(theta_deg)) / 2.0)
    R = a * (1.0 + t * t) / (2.0 * t)
    h = a * t
    phi = np.linspace(math.radians(float(theta_deg)), 0.0, int(n))
    r = R * np.sin(phi)
    z = h - 2.0 * R * np.sin(phi / 2.0) ** 2
    r[0], z[0] = a, 0.0
    r[-1], z[-1] = 0.0, h
    return np.column_stack([r, z])


def solve_cap(scene, tol=None, *, n_profile: int = 201):
    """Spherical-cap solution of a scene (gravity neglected in the shape).

    Parameters
    ----------
    scene : Scene
        The drop problem; array-valued fields give array-valued result fields
        (``profile`` is then None).
    tol : float, optional
        Unused (the cap is exact for zero gravity); accepted for a uniform tier signature [-].
    n_profile : int
        Profile points for a scalar scene.

    Returns
    -------
    DropResult
        ``tier="cap"``. The energy is the full functional evaluated on the cap shape,
        gamma_lv A_lv + (gamma_sl - gamma_sv) A_sl + rho g int z dV [J]; the pressure is
        the Laplace pressure 2 gamma_lv / R [Pa], the volume multiplier without gravity.
        ``error_estimate`` is the round-off level (4e-16) without gravity; with gravity the
        cap is not the equilibrium shape: this function then reports inf (not estimated),
        while ``solve(scene, method="cap"|"auto")`` fills in the first-order estimate of
        :func:`mixwet.wetting.solve.gravity_error`.

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> r = solve_cap(Scene(volume=1.0, surface_tension=1.0, contact_angle=90.0))
    >>> round(r.energy, 10), r.tier
    (3.8383165854, 'cap')
    """
    from .result import DropResult, spreads_result

    t0 = time.perf_counter()
    if scene.spreads:
        return spreads_result(scene)
    g = cap_geometry(scene.volume, scene.contact_angle)
    gamma = np.asarray(scene.surface_tension, dtype=float)
    rho_g = np.asarray(scene.density, dtype=float) * np.asarray(scene.gravity, dtype=float)
    energy = gamma * g["surface_energy_per_tension"] + rho_g * g["z_moment"]
    pressure = 2.0 * gamma / g["radius_of_curvature"]
    batch = scene.is_batch
    conv = lambda x: (np.asarray(x, dtype=float) if batch else float(x))  # noqa: E731
    gravity_on = np.any(rho_g > 0)
    err = math.inf if gravity_on else 4e-16
    profile = None
    if not batch:
        profile = cap_outline(float(g["base_radius"]), float(scene.contact_angle), n_profile)
    theta = np.asarray(scene.contact_angle, dtype=float) * np.ones_like(g["base_radius"])
    return DropResult(
        base_radius=conv(g["base_radius"]), base_diameter=conv(g["base_diameter"]),
        contact_area=conv(g["contact_area"]), height=conv(g["height"]),
        lv_area=conv(g["lv_area"]), volume=conv(g["volume"]), contact_angle=conv(theta),
        energy=conv(energy), pressure=conv(pressure), tier="cap", reason="requested",
        converged=True, iterations=0, error_estimate=err, wall_time=time.perf_counter() - t0,
        profile=profile, base_diameter_parallel=conv(g["base_diameter"]),
        base_diameter_perpendicular=conv(g["base_diameter"]), contact_angle_parallel=conv(theta),
        contact_angle_perpendicular=conv(theta), aspect_ratio=1.0,
        extra={"radius_of_curvature": conv(g["radius_of_curvature"])},
    )
