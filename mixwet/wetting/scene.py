"""The scene: everything a solver needs, in SI units, and nothing it must look up.

A scene for a liquid mixture, with its numbers from the property layer, comes from
:func:`mixwet.scenes.scene_from_mixture` (``mixwet.scene_from_mixture``), one layer up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._validate import in_range
from ..errors import InputError
from ..physics import wall_tension, young_angle, young_cos
from .substrate import Flat, Grooved, Striped

__all__ = ["Scene", "STANDARD_GRAVITY"]

STANDARD_GRAVITY = 9.80665  # [m/s^2], CGPM 1901 conventional value


@dataclass(frozen=True)
class Scene:
    """A sessile drop problem.

    Parameters
    ----------
    volume : float or array
        Drop volume V [m^3], > 0.
    surface_tension : float or array
        Liquid-vapour tension gamma_lv [N/m], > 0.
    contact_angle : float or array, optional
        Young contact angle theta [deg], 0 < theta < 180. Give either this or both
        ``gamma_sv`` and ``gamma_sl``.
    density : float or array
        Liquid density rho [kg/m^3] (minus the vapour's), >= 0. Default 0 (no gravity effect).
    gravity : float or array
        Gravitational acceleration g [m/s^2], >= 0. Default 9.80665.
    substrate : Flat, Striped or Grooved
        Substrate geometry and pattern. Default flat and homogeneous.
    gamma_sv, gamma_sl : float, optional
        Solid-vapour and solid-liquid tensions [N/m]; with ``contact_angle`` omitted,
        theta follows from Young's equation cos(theta) = (gamma_sv - gamma_sl)/gamma_lv.
        A spreading coefficient gamma_sv - gamma_sl - gamma_lv >= 0 makes a scene that
        ``spreads`` (no finite angle).

    Examples
    --------
    >>> s = Scene(volume=9e-9, surface_tension=0.022, contact_angle=30.0, density=790.0)
    >>> round(s.bond_number, 3)
    1.524
    >>> round(s.capillary_length * 1e3, 3)
    1.685
    """

    volume: float
    surface_tension: float
    contact_angle: float | None = None
    density: float = 0.0
    gravity: float = STANDARD_GRAVITY
    substrate: Flat | Striped | Grooved = field(default_factory=Flat)
    gamma_sv: float | None = None
    gamma_sl: float | None = None
    spreads: bool = False
    label: str = ""

    def __post_init__(self):
        set_ = lambda k, v: object.__setattr__(self, k, _scalar(v))  # noqa: E731
        set_("volume", in_range("volume", self.volume, 0, None, lo_open=True, unit="m^3"))
        set_("surface_tension", in_range("surface_tension", self.surface_tension, 0, None,
                                         lo_open=True, unit="N/m"))
        set_("density", in_range("density", self.density, 0, None, unit="kg/m^3"))
        set_("gravity", in_range("gravity", self.gravity, 0, None, unit="m/s^2"))
        if not isinstance(self.substrate, (Flat, Striped, Grooved)):
            raise InputError("substrate", self.substrate, "a Flat, Striped or Grooved substrate "
                             "(or a catalogue name through mixwet.scene_from_mixture)")
        if self.contact_angle is None:
            if self.gamma_sv is None or self.gamma_sl is None:
                raise InputError("contact_angle", None, "0 < contact_angle < 180 [deg], or both "
                                 "gamma_sv and gamma_sl [N/m]")
            gsv = in_range("gamma_sv", self.gamma_sv, 0, None, unit="N/m")
            gsl = in_range("gamma_sl", self.gamma_sl, unit="N/m")
            cos_t = young_cos(gsv, gsl, self.surface_tension)
            if np.any(cos_t <= -1.0):
                raise InputError("gamma_sl", self.gamma_sl, "gamma_sl - gamma_sv < gamma_lv "
                                 "(otherwise the liquid does not wet at all: theta = 180 deg)")
            if np.all(cos_t >= 1.0):
                object.__setattr__(self, "spreads", True)
                set_("contact_angle", np.zeros_like(cos_t))
            elif np.any(cos_t >= 1.0):
                raise InputError("gamma_sl", self.gamma_sl, "all points partially wetting or all "
                                 "spreading in one array scene")
            else:
                set_("contact_angle", young_angle(cos_t))
        elif self.spreads:
            set_("contact_angle", in_range("contact_angle", self.contact_angle, 0, 0, unit="deg"))
        else:
            set_("contact_angle", in_range("contact_angle", self.contact_angle, 0, 180,
                                           lo_open=True, hi_open=True, unit="deg"))

    # --- derived numbers -------------------------------------------------------------
    @property
    def is_batch(self) -> bool:
        """True if any numeric field is an array."""
        return any(np.ndim(getattr(self, k)) > 0 for k in
                   ("volume", "surface_tension", "contact_angle", "density", "gravity"))

    @property
    def theta_rad(self):
        """Young contact angle [rad]."""
        return np.radians(self.contact_angle)

    @property
    def wall_tension(self):
        """gamma_sl - gamma_sv = -gamma_lv cos(theta) [N/m], the energy per wetted area."""
        return wall_tension(self.surface_tension, self.contact_angle)

    @property
    def capillary_constant(self):
        """c = rho g / gamma_lv [1/m^2]."""
        return self.density * self.gravity / self.surface_tension

    @property
    def capillary_length(self):
        """l_c = sqrt(gamma_lv / (rho g)) [m]; inf without gravity."""
        c = self.capillary_constant
        with np.errstate(divide="ignore"):
            return _scalar(np.where(c > 0, 1.0 / np.sqrt(np.where(c > 0, c, 1.0)), math.inf))

    @property
    def bond_number(self):
        """Bo = rho g V^(2/3) / gamma_lv [-]."""
        return _scalar(self.capillary_constant * np.asarray(self.volume) ** (2.0 / 3.0))

    def replace(self, **changes) -> Scene:
        """A copy with some fields changed (validated again)."""
        import dataclasses

        return dataclasses.replace(self, **changes)


def _scalar(a):
    a = np.asarray(a, dtype=float)
    return float(a) if a.ndim == 0 else a
