"""Everything a drop scene needs from the property layer, in one call. The scene itself
is built one layer up, by :func:`mixwet.scenes.scene_from_mixture`.

:func:`wetting_inputs` combines the mixture surface tension (a mixing model), the liquid
density (ideal mixing of pure molar volumes), the substrate (catalogue or user-defined) and
an equation of state for gamma_sl into the Young contact angle, flagging complete wetting
as ``spreads`` (contact angle 0.0) instead of returning NaN.

Equations of state (``eos``):

* ``"neumann"``: Kwok-Neumann, from gamma_sv and the mixture's gamma_lv;
* ``"girifalco-good"``: interaction parameter phi = 1 (pass ``phi`` to change it);
* ``"owrk"``: needs the substrate's dispersive part (``gamma_sv_d``) and the liquids'
  dispersive fractions (``data/liquid_surface_tension_dispersive_polar_components.csv``;
  the mixture's dispersive fraction is taken as the mole-fraction average of the pure
  liquids' fractions, an assumption, not a measured mixture split);
* ``"ideal"``: the seed paper's rule, the mole-fraction line between the pure liquids'
  gamma_sl, each from Neumann's equation of state with the pure liquid's sigma(T).
"""

from __future__ import annotations

import csv
from functools import lru_cache

import numpy as np

from .._paths import data_dir
from .._validate import choice, in_range
from ..errors import DataError, InputError
from ..physics import young_angle, young_cos
from .interfacial import (
    EOS,
    gamma_sl_girifalco_good,
    gamma_sl_neumann,
    gamma_sl_owrk,
    spreading_coefficient,
    young_gamma_sl,
)
from .substrates import Substrate, load_substrate

__all__ = ["wetting_inputs", "dispersive_fraction"]

_CONF_RANK = {"high": 4, "medium": 3, "low-medium": 2, "medium / low": 2, "low": 1}


@lru_cache(maxsize=1)
def _dispersive_table() -> dict[str, tuple[float, str]]:
    """Liquid -> (dispersive fraction gamma_d/gamma [-], source); the highest-confidence row
    per liquid (first such row on ties)."""
    path = data_dir() / "liquid_surface_tension_dispersive_polar_components.csv"
    best: dict[str, tuple[int, float, str]] = {}
    with path.open(newline="") as fh:
        for line, row in enumerate(csv.DictReader(fh), start=2):
            try:
                tot = float(row["gamma_total_mN_per_m"])
                disp = float(row["gamma_dispersive_mN_per_m"])
            except (TypeError, ValueError):
                raise DataError(path, line, "gamma_total_mN_per_m", row.get("gamma_total_mN_per_m"),
                                "numbers in gamma_total_mN_per_m and gamma_dispersive_mN_per_m") from None
            rank = _CONF_RANK.get(row.get("confidence", "").strip().lower(), 0)
            name = row["liquid"].strip().lower()
            if name not in best or rank > best[name][0]:
                best[name] = (rank, disp / tot, f"{row['source']} (confidence {row['confidence']})")
    return {k: (v[1], v[2]) for k, v in best.items()}


def dispersive_fraction(compound: str) -> float:
    """Dispersive fraction gamma_d/gamma_lv [-] of a pure liquid, from the bundled table
    (``data/liquid_surface_tension_dispersive_polar_components.csv``, highest-confidence
    row per liquid).

    Parameters
    ----------
    compound : str
        Liquid name as in the table (``"water"``, ``"methanol"``, ``"ethanol"``, ...).

    Returns
    -------
    float
        gamma_d / gamma [-].

    Examples
    --------
    >>> round(dispersive_fraction("ethanol"), 6)   # 18.8 / 21.4 (ACCU DYNE TEST table)
    0.878505
    """
    tab = _dispersive_table()
    key = compound.strip().lower()
    if key not in tab:
        raise InputError("compound", compound, "a liquid with a dispersive/polar split in "
                         "data/liquid_surface_tension_dispersive_polar_components.csv: "
                         + ", ".join(sorted(tab)))
    return tab[key][0]


def wetting_inputs(system, x, T, substrate="polycarbonate", *, basis="mole", model="ideal",
                   eos="neumann", phi=1.0, pure_contact_angles=None,
                   require_geometry=True) -> dict:
    """Surface tension, density, gamma_sv, gamma_sl, contact angle and geometry of a liquid
    mixture on a substrate.

    Parameters
    ----------
    system : str or tuple
        ``"methanol-ethanol"``, ``"water-methanol"``, ``"water-methanol-ethanol"``, a pure
        compound, ... (first-named component is x1; see
        :func:`mixwet.properties.composition.parse_system`).
    x : float or array_like
        Composition in ``basis``: binary, the fraction of component 1 (scalar or 1-D);
        ternary, fractions on the last axis (2 or 3 of them).
    T : float or array_like
        Temperature [K], broadcast against the compositions.
    substrate : str, dict or Substrate
        A catalogue name (``"polycarbonate"``, ``"grooved-polycarbonate"``,
        ``"dvd-polycarbonate"`` (needs a depth), ``"ptfe"``, ...), a dict defining your own
        substrate (``{"name": ..., "gamma_sv": 0.04, "gamma_sv_d": 0.035, "geometry":
        "grooved", "pitch": ..., "depth": ...}``), or a
        :class:`~mixwet.properties.substrates.Substrate` from
        :func:`~mixwet.properties.substrates.load_substrate`.
    basis : str
        Composition basis of ``x``: "mole", "mass", "volume", "mole%", "mass%", "volume%".
    model : str
        Mixture surface-tension model (see :func:`mixwet.properties.mixing.mixture_sigma`).
    eos : {"neumann", "girifalco-good", "owrk", "ideal"}
        Equation of state for gamma_sl (see module doc).
    phi : float
        Girifalco-Good interaction parameter [-] (``eos="girifalco-good"`` only).
    pure_contact_angles : dict, optional
        ``eos="ideal"`` only: measured contact angles [deg] of the pure liquids on this
        substrate at T, e.g. ``{"methanol": 12.0, "ethanol": 15.0}``; then each pure
        gamma_sl comes from Young's equation (gamma_sv - sigma_i cos theta_i) instead of
        Neumann's equation of state.
    require_geometry : bool
        If True (default) a grooved substrate without a known depth is an error (a drop
        scene needs it); if False (property tables) it is accepted.

    Returns
    -------
    dict
        ``surface_tension`` [N/m], ``density`` [kg/m^3], ``contact_angle`` [deg] (0.0 where
        it spreads), ``spreads`` (bool), ``gamma_sv`` [N/m], ``gamma_sl`` [N/m],
        ``spreading_coefficient`` [N/m], ``substrate`` (the :class:`Substrate`; the
        geometry a drop solver sees is built from it by
        :func:`mixwet.scenes.substrate_geometry`), ``label`` (str), ``basis``, ``model``,
        ``eos``. Numbers are floats for scalar input, arrays (``spreads`` a bool array)
        otherwise.

    Examples
    --------
    >>> d = wetting_inputs("water-methanol", 0.8, 298.15, "polycarbonate")
    >>> d["spreads"], 0 < d["contact_angle"] < 90, d["substrate"].kind
    (False, True, 'flat')
    >>> wetting_inputs("methanol-ethanol", 0.2, 298.15, "polycarbonate")["spreads"]
    True
    """
    from .composition import mixture_density, mole_fractions, parse_system, system_label
    from .mixing import mixture_sigma

    eos = choice("eos", eos, EOS)
    if pure_contact_angles is not None and eos != "ideal":
        raise InputError("pure_contact_angles", pure_contact_angles, "None unless eos='ideal'")
    sub = substrate if isinstance(substrate, Substrate) else load_substrate(substrate)
    if require_geometry:
        sub.require_depth()
    names = parse_system(system)
    T_arr = in_range("T", T, 0.0, None, lo_open=True, unit="K")
    sigma = np.asarray(mixture_sigma(system, x, T, model=model, basis=basis), dtype=float)
    rho = np.asarray(mixture_density(system, x, T, basis=basis), dtype=float)
    gsv = sub.gamma_sv
    if eos == "neumann":
        gsl = np.asarray(gamma_sl_neumann(gsv, sigma), dtype=float)
    elif eos == "girifalco-good":
        gsl = np.asarray(gamma_sl_girifalco_good(gsv, sigma, phi), dtype=float)
    else:
        xm = mole_fractions(system, x, T_arr, basis)
        if eos == "owrk":
            if sub.gamma_sv_d is None:
                raise InputError("substrate", sub.name, "a substrate with a dispersive part "
                                 "gamma_sv_d [N/m] for eos='owrk' (define one: "
                                 "load_substrate({'name': ..., 'gamma_sv': ..., 'gamma_sv_d': ...}))")
            fd = np.array([dispersive_fraction(c) for c in names])
            ld = sigma * np.sum(xm * fd, axis=-1)
            gsl = np.asarray(gamma_sl_owrk(sub.gamma_sv_d, sub.gamma_sv_p, ld, sigma - ld), dtype=float)
        else:  # ideal: mole-fraction line of the pure liquids' Neumann gamma_sl
            from .pure import get_compound

            pure_sig = np.stack([np.broadcast_to(get_compound(c).sigma(T_arr), xm.shape[:-1])
                                 for c in names], axis=-1)
            if pure_contact_angles is None:
                gsl_pure = gamma_sl_neumann(gsv, pure_sig)
            else:
                th = _pure_angles(pure_contact_angles, names)
                gsl_pure = young_gamma_sl(th, gsv, pure_sig)
            gsl = np.sum(xm * gsl_pure, axis=-1)
    S = np.asarray(spreading_coefficient(gsv, gsl, sigma), dtype=float)
    sp = S >= 0.0
    theta = np.where(sp, 0.0, young_angle(young_cos(gsv, gsl, sigma)))
    xs = np.asarray(x, dtype=float)
    label = (f"{system_label(system)} x={_fmt(xs)} ({basis}) T={_fmt(T_arr)} K on {sub.name} "
             f"[sigma: {model}, gamma_sl: {eos}]")
    scalar = sigma.ndim == 0
    f = (lambda a: float(a)) if scalar else (lambda a: np.asarray(a, dtype=float))
    return {
        "surface_tension": f(sigma),
        "density": f(np.broadcast_to(rho, sigma.shape)),
        "contact_angle": f(theta),
        "spreads": bool(sp) if scalar else np.asarray(sp, dtype=bool),
        "gamma_sv": f(np.broadcast_to(gsv, sigma.shape)),
        "gamma_sl": f(np.broadcast_to(gsl, sigma.shape)),
        "spreading_coefficient": f(S),
        "substrate": sub,
        "label": label,
        "basis": basis,
        "model": model,
        "eos": eos,
    }


def _pure_angles(angles, names) -> np.ndarray:
    from .pure import get_compound

    if not isinstance(angles, dict):
        raise InputError("pure_contact_angles", angles, "a dict compound -> contact angle [deg]")
    by_name = {get_compound(k).name: v for k, v in angles.items()}
    missing = [n for n in names if n not in by_name]
    if missing:
        raise InputError("pure_contact_angles", angles, "an angle for every component: "
                         + ", ".join(names), f"missing {', '.join(missing)}")
    th = np.array([by_name[n] for n in names], dtype=float)
    return in_range("pure_contact_angles", th, 0.0, 180.0, unit="deg")


def _fmt(a) -> str:
    a = np.asarray(a)
    if a.ndim == 0:
        return f"{float(a):g}"
    if a.size <= 3:
        return "[" + ", ".join(f"{float(v):g}" for v in a.ravel()) + "]"
    return f"[{float(a.ravel()[0]):g} .. {float(a.ravel()[-1]):g}] ({a.size} values)"
