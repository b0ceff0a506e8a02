"""The inverse problem: the contact angle from a measured footprint (diameters or area).

For a volatile liquid the contact angle is hard to measure but the wetted area (or the
mark it leaves) is not. :func:`contact_angle_from_footprint` takes the footprint, the volume
and the liquid's properties and returns the Young angle, gamma_sl through Young's equation
and the sensitivities, so a measurement error can be propagated:

* flat substrate (:mod:`.inverse_flat`): one base diameter or the area; the spherical cap's
  closed form without gravity, a 1-D root over the axisymmetric tier with it;
* striped or grooved substrate (:mod:`.inverse_patterned`): the footprint has two
  diameters, along and across the pattern; give ``diameter_parallel`` and/or
  ``diameter_perpendicular`` (or ``contact_area``) and one Young angle is fitted through the
  mesh tier. One plain ``diameter`` there is refused: it does not say which extent it is.
"""

from __future__ import annotations

from ..errors import InputError
from .inverse_flat import THETA_RANGE, FootprintResult, flat_angle_from_footprint
from .inverse_patterned import PatternedFootprintResult
from .scene import STANDARD_GRAVITY
from .substrate import Flat, Grooved, Striped

__all__ = ["contact_angle_from_footprint", "FootprintResult", "PatternedFootprintResult",
           "THETA_RANGE"]


def contact_angle_from_footprint(*, volume, surface_tension, diameter=None, contact_area=None,
                                 density=0.0, gravity=STANDARD_GRAVITY, gamma_sv=None,
                                 tol=None, substrate=None, diameter_parallel=None,
                                 diameter_perpendicular=None, uncertainty_parallel=None,
                                 uncertainty_perpendicular=None, uncertainty_area=None,
                                 theta_start=None):
    """Equilibrium contact angle of a sessile drop from its base diameter or contact area.

    Parameters
    ----------
    volume : float
        Drop volume V [m^3], > 0.
    surface_tension : float
        gamma_lv [N/m], > 0.
    diameter : float, optional
        Measured base (footprint) diameter [m]. Give exactly one of ``diameter`` and
        ``contact_area``.
    contact_area : float, optional
        Measured wetted area [m^2]; diameter = 2 sqrt(area / pi).
    density : float
        Liquid density [kg/m^3], >= 0 (0: no gravity, closed form).
    gravity : float
        Gravitational acceleration [m/s^2], >= 0.
    gamma_sv : float, optional
        Solid-vapour tension of the substrate [N/m]; gives gamma_sl by Young's equation.
    tol : float, optional
        Flat substrate: relative tolerance of the angle [-] (with gravity),
        1e-11 <= tol < 1, default 1e-10. Striped or grooved: that of the forward mesh solves,
        default 1e-3 (see :func:`.inverse_patterned.patterned_angle_from_footprint`).
    substrate : Flat, Striped or Grooved, optional
        The substrate geometry (default flat; :func:`mixwet.scenes.substrate_geometry`
        gives it for a catalogue substrate). One that breaks axial symmetry
        takes the footprint as ``diameter_parallel`` / ``diameter_perpendicular`` or
        ``contact_area``, not ``diameter``.
    diameter_parallel, diameter_perpendicular : float, optional
        Striped or grooved substrate: measured footprint extents along and across the
        pattern [m] (either or both).
    uncertainty_parallel, uncertainty_perpendicular, uncertainty_area : float, optional
        Striped or grooved substrate: standard uncertainties of the measured diameters [m]
        and area [m^2]; they weight the fit and give ``contact_angle_uncertainty``.
    theta_start : float, optional
        Striped or grooved substrate: start angle [deg] of the search, e.g. the answer at
        a neighbouring composition (default: the flat reading of the footprint).

    Returns
    -------
    FootprintResult or PatternedFootprintResult
        The latter on a striped or grooved substrate.

    Raises
    ------
    InputError
        Bad input, or a footprint no drop of this volume can have (with gravity: outside
        the diameters of theta in [0.5, 179.5] deg).

    Examples
    --------
    >>> r = contact_angle_from_footprint(volume=1.0, surface_tension=1.0, diameter=2 * 0.9974575453)
    >>> round(r.contact_angle, 8), r.tier   # cap of V = 1 with a = 0.9974575453 has theta = 60
    (60.0, 'cap')
    """
    patterned = {"diameter_parallel": diameter_parallel,
                 "diameter_perpendicular": diameter_perpendicular,
                 "uncertainty_parallel": uncertainty_parallel,
                 "uncertainty_perpendicular": uncertainty_perpendicular,
                 "uncertainty_area": uncertainty_area, "theta_start": theta_start}
    if substrate is not None and not isinstance(substrate, (Flat, Striped, Grooved)):
        raise InputError("substrate", substrate, "a Flat, Striped or Grooved geometry "
                         "(mixwet.scenes.substrate_geometry gives it for a catalogue substrate)")
    if substrate is not None and not getattr(substrate, "axisymmetric", True):
        if diameter is not None:
            raise InputError("diameter", diameter, "diameter_parallel= and/or "
                             "diameter_perpendicular= (or contact_area=) on a substrate that "
                             f"breaks axial symmetry ({substrate.name}): the drop is elongated "
                             "along the pattern, so one diameter does not say which extent it is")
        from .inverse_patterned import patterned_angle_from_footprint

        return patterned_angle_from_footprint(
            volume=volume, surface_tension=surface_tension, substrate=substrate,
            contact_area=contact_area, density=density, gravity=gravity, gamma_sv=gamma_sv,
            tol=tol, **patterned)
    given = [k for k, v in patterned.items() if v is not None]
    if given:
        raise InputError(given[0], patterned[given[0]], "None on an axially symmetric substrate "
                         "(use diameter=; parallel and perpendicular diameters need a striped "
                         "or grooved substrate)")
    return flat_angle_from_footprint(volume=volume, surface_tension=surface_tension,
                                     diameter=diameter, contact_area=contact_area,
                                     density=density, gravity=gravity, gamma_sv=gamma_sv, tol=tol)
