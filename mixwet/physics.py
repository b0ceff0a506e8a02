"""Young's equation, once, for every layer.

The Young contact angle theta of a liquid on a solid balances the three interfacial
tensions at the contact line:

    gamma_lv cos(theta) = gamma_sv - gamma_sl,

so the wetted area costs gamma_sl - gamma_sv = -gamma_lv cos(theta) per unit area. The
property layer uses it to turn tensions into an angle, the wetting layer to turn an angle
into the energy of the wetted area. This module depends on numpy only, so that both may
import it. Tensions in [N/m], angles in [deg]; vectorised over numpy arrays.

References
----------
T. Young, Phil. Trans. R. Soc. Lond. 95 (1805) 65-87, doi:10.1098/rstl.1805.0005.
"""

from __future__ import annotations

import numpy as np

__all__ = ["young_cos", "young_angle", "wall_tension"]


def young_cos(gamma_sv, gamma_sl, gamma_lv):
    """cos(theta) = (gamma_sv - gamma_sl) / gamma_lv [-], Young's equation.

    Not clipped: a value >= 1 means the liquid spreads (spreading coefficient
    gamma_sv - gamma_sl - gamma_lv >= 0), a value <= -1 that it does not wet at all.

    Parameters
    ----------
    gamma_sv, gamma_sl, gamma_lv : float or array_like
        Solid-vapour, solid-liquid and liquid-vapour tensions [N/m], gamma_lv > 0.

    Examples
    --------
    >>> round(float(young_cos(0.040, 0.004, 0.072)), 12)
    0.5
    """
    return (gamma_sv - gamma_sl) / gamma_lv


def young_angle(cos_theta):
    """Contact angle [deg] in [0, 180] of a Young cosine, clipped to [-1, 1] first
    (0 deg where the liquid spreads, 180 deg where it does not wet).

    Parameters
    ----------
    cos_theta : float or array_like
        cos(theta) [-] from :func:`young_cos`.

    Examples
    --------
    >>> round(float(young_angle(young_cos(0.040, 0.004, 0.072))), 10)
    60.0
    >>> float(young_angle(1.3))
    0.0
    """
    return np.degrees(np.arccos(np.clip(cos_theta, -1.0, 1.0)))


def wall_tension(gamma_lv, theta_deg):
    """gamma_sl - gamma_sv = -gamma_lv cos(theta) [N/m], the energy per wetted area.

    Parameters
    ----------
    gamma_lv : float or array_like
        Liquid-vapour tension [N/m] (1 gives the tension in units of gamma_lv).
    theta_deg : float or array_like
        Young contact angle [deg].

    Examples
    --------
    >>> round(float(wall_tension(0.072, 60.0)), 12)
    -0.036
    """
    return -gamma_lv * np.cos(np.radians(theta_deg))
