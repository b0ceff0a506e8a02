"""SYNTHETIC measured footprints on grooved substrates, made from the forward model.

No measured footprints of methanol + ethanol drops on grooved polycarbonate are available to
mixwet. To exercise the grooved deviation analysis on data of the seed's kind (and to test it),
:func:`synthetic_grooved_measured` makes a **synthetic** set from stated assumptions and the
forward mesh model; every row's ``source`` says SYNTHETIC. The assumptions:

* the ideal case of the seed: gamma_sl on the mole-fraction line between the pure liquids'
  gamma_sl, each from Young's equation with an assumed Young angle of the pure liquid on the
  groove material (``theta_ends``, [deg]), gamma_sv of the catalogue substrate;
* the "measured" Young angle at each composition is the ideal case's angle (with the
  non-ideal model's gamma_lv, as the simulated side of the analysis has it) plus
  ``offset_deg`` at every mixture and minus ``offset_deg`` at the ``planted`` compositions (so
  the deviations from ideal change sign exactly there); the pure liquids get no offset (they
  are the ideal line's ends);
* the footprint (extents along and across the grooves) is the forward mesh model's at that
  angle, the drop volume, gravity, gamma_lv and density of the mixture;
* at the ``wicking`` compositions the "measured" Young angle is ``wicking_angle_deg``, below the
  grooves' wicking bound (r cos theta_Y >= 1), given as a contact angle (no footprint: the
  liquid runs into the grooves).
"""

from __future__ import annotations

import math

import numpy as np

from .._validate import in_range
from ..errors import InputError
from ..wetting.scene import STANDARD_GRAVITY

__all__ = ["synthetic_grooved_measured"]


def synthetic_grooved_measured(system: str = "methanol-ethanol", percents=(0, 10, 21, 30, 40, 100),
                               T: float = 298.15, substrate: str = "grooved-polycarbonate",
                               volume: float = 9e-9, *, theta_ends=(41.0, 46.0),
                               offset_deg: float = 1.0, planted=(21,), wicking=(),
                               wicking_angle_deg: float = 30.0, uncertainty: float | None = None,
                               tol: float = 1e-2, gravity: float = STANDARD_GRAVITY,
                               model: str = "butler"):
    """A SYNTHETIC measured set of grooved footprints with planted sign changes (module doc).

    Parameters
    ----------
    system : str
        Binary mixture, composition of the first-named component.
    percents : sequence of float
        Compositions, mole percent of the first component [%]; 0 and 100 are the pure liquids.
    T : float
        Temperature [K].
    substrate : str
        Grooved catalogue substrate, e.g. ``"grooved-polycarbonate"``.
    volume : float
        Drop volume [m^3].
    theta_ends : (float, float)
        Assumed Young angles [deg] of pure component 1 and pure component 2 on the groove
        material.
    offset_deg : float
        Magnitude of the planted angle offset [deg], > 0.
    planted : sequence of float
        Mixture compositions [%] where the offset is reversed (the sign changes).
    wicking : sequence of float
        Compositions [%] given a wicking contact angle instead of a footprint.
    wicking_angle_deg : float
        Their contact angle [deg] (r cos theta_Y >= 1 on the grooves).
    uncertainty : float, optional
        Standard uncertainty [m] written for both extents (columns ``*_uncertainty``).
    tol : float
        Tolerance of the forward mesh solves [-].
    gravity : float
        [m/s^2].
    model : str
        gamma_lv model of the mixtures (that of the analysis' simulated side).

    Returns
    -------
    pandas.DataFrame
        In :func:`mixwet.load_measured`'s format: ``x1`` (mole), ``basis``, ``x1_mole``,
        ``T_K``, ``diameter_parallel_m``, ``diameter_perpendicular_m`` (NaN at wicking rows),
        ``contact_angle_deg`` (wicking rows only), optional ``*_uncertainty``,
        ``theta_young_assumed_deg``, ``planted_sign`` (+1, -1 or 0), ``source`` (SYNTHETIC).
    """
    import pandas as pd

    from ..properties.composition import parse_system
    from ..properties.mixing import mixture_sigma
    from ..properties.wetting_inputs import wetting_inputs
    from ..scenes import substrate_geometry
    from ..wetting.scene import Scene
    from ..wetting.solve import solve

    pc = np.unique(in_range("percents", percents, 0, 100).ravel())
    in_range("offset_deg", offset_deg, 0, None, lo_open=True, unit="deg")
    geom = substrate_geometry(substrate)
    if getattr(geom, "axisymmetric", True):
        raise InputError("substrate", substrate, "a grooved substrate, e.g. 'grooved-polycarbonate'")
    x = pc / 100.0
    w = wetting_inputs(system, x, T, substrate, model=model)
    glv = np.broadcast_to(np.asarray(w["surface_tension"], float), x.shape)
    rho = np.broadcast_to(np.asarray(w["density"], float), x.shape)
    gsv = float(np.asarray(w["gamma_sv"], float).ravel()[0])
    g_pure = np.asarray(mixture_sigma(system, [1.0, 0.0], T, model="ideal"), float)
    gsl_end = gsv - g_pure * np.cos(np.radians(np.asarray(theta_ends, float)))
    gsl = x * gsl_end[0] + (1.0 - x) * gsl_end[1]
    theta_ideal = np.degrees(np.arccos(np.clip((gsv - gsl) / glv, -1.0, 1.0)))
    sign = np.where(np.isin(np.round(pc, 6), np.round(np.asarray(planted, float), 6)), -1.0, 1.0)
    sign[(pc == 0) | (pc == 100)] = 0.0
    theta = theta_ideal + offset_deg * sign
    wick = np.isin(np.round(pc, 6), np.round(np.asarray(wicking, float), 6))
    if wick.any() and geom.roughness * math.cos(math.radians(wicking_angle_deg)) < 1.0:
        raise InputError("wicking_angle_deg", wicking_angle_deg, f"an angle with r cos theta >= 1 "
                         f"(r = {geom.roughness:.4g}: at most "
                         f"{math.degrees(math.acos(1 / geom.roughness)):.4g} deg)")
    par = np.full(x.shape, np.nan)
    perp = np.full(x.shape, np.nan)
    angle = np.where(wick, wicking_angle_deg, np.nan)
    for i in np.flatnonzero(~wick):
        r = solve(Scene(float(volume), float(glv[i]), float(theta[i]), density=float(rho[i]),
                        gravity=float(gravity), substrate=geom), tol=tol)
        par[i], perp[i] = r.base_diameter_parallel, r.base_diameter_perpendicular
    name1 = parse_system(system)[0]
    out = pd.DataFrame({"x1": x, "basis": "mole", "x1_mole": x, "T_K": float(T),
                        "diameter_parallel_m": par, "diameter_perpendicular_m": perp,
                        "contact_angle_deg": angle})
    if uncertainty is not None:
        u = float(in_range("uncertainty", uncertainty, 0, None, lo_open=True, unit="m"))
        out["diameter_parallel_m_uncertainty"] = np.where(wick, np.nan, u)
        out["diameter_perpendicular_m_uncertainty"] = np.where(wick, np.nan, u)
    out["theta_young_assumed_deg"] = np.where(wick, wicking_angle_deg, theta)
    out["planted_sign"] = sign
    out["system"] = system
    out["source"] = (f"SYNTHETIC {name1} footprints on {substrate} (forward mesh model, tol {tol:g}; "
                     f"Young angles {theta_ends[0]:g}/{theta_ends[1]:g} deg at the pure ends, "
                     f"offset {offset_deg:g} deg, sign reversed at {list(planted)} %)")
    return out
