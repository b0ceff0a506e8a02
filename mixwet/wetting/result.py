"""The one result type returned by every solver tier, and the constructors of the results
that no tier computes (complete wetting, wicking grooves)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["DropResult", "spreads_result", "wicking_result"]


@dataclass(frozen=True)
class DropResult:
    """Equilibrium drop, identical in layout for every tier (``cap``, ``axisym``, ``mesh``).

    Lengths in [m], areas in [m^2], volume in [m^3], energy in [J], pressure in [Pa],
    angles in [deg]. On an anisotropic substrate ``base_diameter`` is the mean of the
    diameters parallel and perpendicular to the grooves / stripes (x is parallel).

    Attributes
    ----------
    base_radius, base_diameter : float
        Radius and diameter of the contact line [m].
    contact_area : float
        Solid-liquid (projected) contact area A_sl [m^2].
    height : float
        Apex height above the substrate [m].
    lv_area : float
        Liquid-vapour area A_lv [m^2].
    volume : float
        Volume computed from the solution [m^3] (not copied from the scene).
    contact_angle : float
        Apparent contact angle [deg].
    energy : float
        E = gamma_lv*A_lv + (gamma_sl - gamma_sv)*A_sl + rho*g*int(z dV) [J].
    pressure : float
        Pressure jump across the surface at the substrate (z = 0): gamma_lv * (2 H) at the
        apex plus rho*g*h, i.e. the Lagrange multiplier dE/dV of the volume constraint [Pa].
    tier : str
        ``"cap"``, ``"axisym"``, ``"mesh"`` or ``"none"`` (complete wetting).
    reason : str
        Why this tier was used (from ``solve(method="auto")``) or ``"requested"``.
    converged : bool
        True only if the tier met its tolerance.
    iterations : int
        Solver iterations (0 for closed forms).
    error_estimate : float
        Estimated relative error of the geometric outputs [-].
    wall_time : float
        Solve time [s].
    profile : ndarray or None
        (n, 2) array of (r, z) [m] from the contact line to the apex (cap, axisym).
    mesh : object or None
        Triangulated surface (mesh tier): ``(vertices [m], triangles)``.
    base_diameter_parallel, base_diameter_perpendicular : float
        Footprint extents along x (parallel to grooves/stripes) and y [m].
    contact_angle_parallel, contact_angle_perpendicular : float
        Apparent contact angles seen along x and along y [deg].
    aspect_ratio : float
        base_diameter_parallel / base_diameter_perpendicular [-].
    spreads : bool
        Complete wetting: no finite contact angle; the geometric fields are the limit
        (diameter inf, height 0).
    extra : dict
        Tier-specific diagnostics.
    """

    base_radius: float
    base_diameter: float
    contact_area: float
    height: float
    lv_area: float
    volume: float
    contact_angle: float
    energy: float
    pressure: float
    tier: str
    reason: str
    converged: bool
    iterations: int
    error_estimate: float
    wall_time: float
    profile: Any = field(default=None, repr=False)
    mesh: Any = field(default=None, repr=False)
    base_diameter_parallel: float = math.nan
    base_diameter_perpendicular: float = math.nan
    contact_angle_parallel: float = math.nan
    contact_angle_perpendicular: float = math.nan
    aspect_ratio: float = 1.0
    spreads: bool = False
    extra: dict = field(default_factory=dict, repr=False)

    def replace(self, **changes) -> DropResult:
        """A copy with some fields changed."""
        return dataclasses.replace(self, **changes)

    # Scalar fields with their SI unit suffix, for tables and JSON.
    _UNITS = {
        "base_diameter": "m", "base_radius": "m", "height": "m", "contact_area": "m2",
        "lv_area": "m2", "volume": "m3", "contact_angle": "deg", "energy": "J",
        "pressure": "Pa", "base_diameter_parallel": "m", "base_diameter_perpendicular": "m",
        "contact_angle_parallel": "deg", "contact_angle_perpendicular": "deg",
    }

    def to_dict(self) -> dict:
        """Flat record of scalar fields with snake_case SI-suffixed keys (``base_diameter_m``, ...)."""
        out: dict[str, Any] = {}
        for k, unit in self._UNITS.items():
            out[f"{k}_{unit}"] = _num(getattr(self, k))
        out["aspect_ratio"] = _num(self.aspect_ratio)
        out["tier"] = self.tier
        out["reason"] = self.reason
        out["converged"] = bool(self.converged)
        out["spreads"] = bool(self.spreads)
        out["iterations"] = int(self.iterations)
        out["error_estimate"] = _num(self.error_estimate)
        out["solve_seconds"] = _num(self.wall_time)
        return out


def _num(x):
    if isinstance(x, np.generic):
        x = x.item()
    return float(x) if isinstance(x, (int, float)) else x


def spreads_result(scene) -> DropResult:
    """The result for a scene that spreads completely (no finite contact angle).

    Fields: ``spreads=True``, ``tier="none"``, ``converged=True``, ``base_radius``,
    ``base_diameter``, ``contact_area`` and ``lv_area`` = inf, ``height`` = 0,
    ``contact_angle`` = 0 [deg], ``energy`` = 0 [J] and ``pressure`` = 0 [Pa] (the limits
    for a film thinning without bound), ``volume`` = the scene's volume [m^3].

    Parameters
    ----------
    scene : Scene
        A scene with ``spreads=True``.

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> r = spreads_result(Scene(1e-9, 0.02, 0.0, spreads=True))
    >>> r.tier, r.base_diameter, r.height, r.converged
    ('none', inf, 0.0, True)
    """
    inf = math.inf
    vol = scene.volume
    return DropResult(
        base_radius=inf, base_diameter=inf, contact_area=inf, height=0.0, lv_area=inf,
        volume=float(np.max(vol)) if np.ndim(vol) else float(vol), contact_angle=0.0,
        energy=0.0, pressure=0.0, tier="none",
        reason="complete wetting (spreading coefficient >= 0): the liquid spreads into a film",
        converged=True, iterations=0, error_estimate=0.0, wall_time=0.0,
        base_diameter_parallel=inf, base_diameter_perpendicular=inf,
        contact_angle_parallel=0.0, contact_angle_perpendicular=0.0, aspect_ratio=1.0,
        spreads=True)


def wicking_result(scene):
    """The "spreads" DropResult (tier "none") for a grooved scene whose grooves wick.

    Complete Wenzel wetting (hemiwicking, :func:`mixwet.wetting.mesh.substrates.effective.wicks`):
    r cos(theta_Y) >= 1 with r the roughness of the groove cross-section [-]. The fields
    are those of :func:`spreads_result`; ``reason`` gives r cos(theta_Y) and ``extra``
    holds ``roughness`` [-], ``r_cos_theta_y`` [-] and the model.

    Parameters
    ----------
    scene : Scene
        A scene on a :class:`~mixwet.wetting.substrate.Grooved` substrate.

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> from mixwet.wetting.substrate import Grooved
    >>> sub = Grooved(pitch=1e-6, depth=1e-6)          # roughness r = 2.305
    >>> r = wicking_result(Scene(1e-9, 0.05, 30.0, substrate=sub))
    >>> r.tier, r.spreads, round(r.extra["r_cos_theta_y"], 3)
    ('none', True, 1.996)
    """
    sub = scene.substrate
    th = float(scene.contact_angle)
    c = sub.roughness * math.cos(math.radians(th))
    reason = (f"complete Wenzel wetting (hemiwicking): roughness r = {sub.roughness:.4g} times "
              f"cos(theta_Y = {th:.4g} deg) = {c:.4g} >= 1, so the grooves wick the liquid and "
              "it spreads along them into a film (no finite drop)")
    return spreads_result(scene).replace(
        reason=reason, extra={"grooves": "effective", "roughness": sub.roughness,
                              "r_cos_theta_y": c, "pinning": "none (wicking)"})
