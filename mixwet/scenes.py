"""Scenes from the property layer: the one place where properties meet wetting.

``mixwet.properties`` knows liquids and solids (tensions, densities, the substrate
catalogue) and nothing of drops; ``mixwet.wetting`` knows drops (:class:`Scene`, the
substrate geometry the solvers see) and nothing of where the numbers come from. This
module sits above both and joins them:

* :func:`substrate_geometry`: the :class:`~mixwet.wetting.substrate.Flat` or
  :class:`~mixwet.wetting.substrate.Grooved` geometry of a catalogued or user-defined
  :class:`~mixwet.properties.substrates.Substrate`;
* :func:`scene_from_mixture`: a :class:`~mixwet.wetting.scene.Scene` for a liquid mixture
  on a substrate, the contact angle from Young's equation with gamma_sl from an equation of
  state (:func:`mixwet.properties.wetting_inputs.wetting_inputs`).
"""

from __future__ import annotations

import numpy as np

from .errors import InputError
from .properties.substrates import Substrate, load_substrate
from .wetting.scene import STANDARD_GRAVITY, Scene
from .wetting.substrate import Flat, Grooved

__all__ = ["scene_from_mixture", "substrate_geometry"]


def substrate_geometry(substrate) -> Flat | Grooved:
    """The geometry the solvers see for a substrate of the property layer.

    Parameters
    ----------
    substrate : str, dict or Substrate
        Anything :func:`~mixwet.properties.substrates.load_substrate` takes: a catalogue
        name, a substrate string with overrides (``"dvd-polycarbonate:depth=120nm"``), a
        dict, or a :class:`~mixwet.properties.substrates.Substrate`.

    Returns
    -------
    Flat or Grooved
        ``Flat()`` for a flat substrate; ``Grooved(pitch [m], depth [m], profile,
        ridge_width [m], side_angle [deg])`` for a grooved one (ridge width and side angle
        for the rectangular profile only).

    Raises
    ------
    InputError
        A grooved substrate whose depth is unknown (the catalogue has none for
        ``dvd-polycarbonate``: set it, e.g. ``"dvd-polycarbonate:depth=120nm"``).

    Examples
    --------
    >>> substrate_geometry("polycarbonate")
    Flat(name='flat')
    >>> g = substrate_geometry("grooved-polycarbonate")
    >>> g.pitch, g.depth, g.profile
    (1.6e-06, 2e-07, 'rectangular')
    >>> substrate_geometry("dvd-polycarbonate:depth=120nm").depth
    1.2e-07
    """
    sub = substrate if isinstance(substrate, Substrate) else load_substrate(substrate)
    if sub.kind == "flat":
        return Flat()
    sub.require_depth()
    rect = sub.profile == "rectangular"
    return Grooved(pitch=sub.pitch, depth=sub.depth, profile=sub.profile,
                   ridge_width=sub.ridge_width if rect else None,
                   side_angle=sub.side_angle if rect else None)


def scene_from_mixture(system, x, T, substrate="polycarbonate", volume=9e-9, *,
                       basis="mole", model="ideal", eos="neumann",
                       gravity=STANDARD_GRAVITY) -> Scene:
    """A drop scene for a liquid mixture on a substrate, from the property layer.

    The surface tension comes from the mixing ``model``, the density from ideal mixing of
    the pure molar volumes, gamma_sl from the equation of state ``eos`` and the contact
    angle from Young's equation, cos(theta) = (gamma_sv - gamma_sl) / gamma_lv; a
    spreading coefficient gamma_sv - gamma_sl - gamma_lv >= 0 gives a scene that
    ``spreads`` (see :func:`mixwet.properties.wetting_inputs.wetting_inputs`).

    Parameters
    ----------
    system : str
        Mixture, e.g. ``"methanol-ethanol"`` (first-named component is x1), or a pure
        compound name.
    x : float or array_like
        Fraction of the first-named component in ``basis``, [0, 1]; an array gives a
        batch scene.
    T : float
        Temperature [K].
    substrate : str, dict or Substrate
        A name from the substrate catalogue (``data/substrates.csv``), e.g.
        ``"polycarbonate"`` or ``"grooved-polycarbonate"``, or a user-defined substrate
        (see :func:`mixwet.load_substrate`).
    volume : float
        Drop volume [m^3]; default 9e-9 (9 uL, as in the seed paper).
    basis : {"mole", "mass", "volume"}
        Composition basis of ``x``.
    model : str
        Mixture surface-tension model (see :func:`mixwet.mixture_properties`).
    eos : str
        Equation of state for gamma_sl (``"neumann"``, ``"girifalco-good"``, ``"owrk"``,
        ``"ideal"``).
    gravity : float
        Gravitational acceleration [m/s^2].

    Returns
    -------
    Scene

    Raises
    ------
    InputError
        Bad input, or an array of compositions of which some spread and some do not.

    Examples
    --------
    >>> s = scene_from_mixture("water-methanol", 0.9, 298.15, "polycarbonate", 9e-9)
    >>> s.spreads, 0 < s.contact_angle < 90, s.substrate.name
    (False, True, 'flat')
    >>> scene_from_mixture("methanol-ethanol", 0.2, 298.15).spreads   # complete wetting
    True
    """
    from .properties.wetting_inputs import wetting_inputs

    d = wetting_inputs(system, x, T, substrate, basis=basis, model=model, eos=eos)
    sp = np.asarray(d["spreads"], dtype=bool)
    if sp.ndim and sp.any() and not sp.all():
        raise InputError("x", x, "compositions that all wet partially or all spread in one "
                         "array scene (spreading at x = "
                         f"{np.asarray(x, dtype=float)[sp].ravel()[:3].tolist()}); use one "
                         "scene per composition, e.g. mixwet.analysis sweeps")
    spreads = bool(sp.all())
    theta = d["contact_angle"]
    if spreads:
        theta = 0.0 if sp.ndim == 0 else np.zeros(sp.shape)
    return Scene(volume=volume, surface_tension=d["surface_tension"], contact_angle=theta,
                 density=d["density"], gravity=gravity,
                 substrate=substrate_geometry(d["substrate"]), spreads=spreads,
                 label=d.get("label", ""))
