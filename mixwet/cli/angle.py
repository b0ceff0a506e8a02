"""``mixwet angle``: the contact angle from a measured footprint.

Examples::

    mixwet angle --diameter 5.2mm --volume 9uL --surface-tension 0.0219 --density 785
    mixwet angle --diameter-parallel 7.8mm --diameter-perpendicular 1.76mm --volume 9uL \
        --surface-tension 0.0219 --density 785 --substrate grooved-polycarbonate

On a grooved or striped substrate the footprint has a diameter along the pattern and one
across it; a plain ``--diameter`` there is refused (it does not say which one it is).
"""

from __future__ import annotations

import json

from ..errors import InputError
from .drop import add_liquid_arguments, json_safe, number


def add_parser(subparsers):
    p = subparsers.add_parser("angle", help="contact angle from a footprint (diameter or area)",
                              description="Equilibrium contact angle and gamma_sl (Young) from a "
                              "measured base diameter or contact area, the volume and the liquid. "
                              "On a grooved or striped --substrate: the Young angle fitted to the "
                              "diameters along and across the pattern through the mesh tier.")
    p.add_argument("--diameter", help="base diameter, e.g. 5.2mm or 0.0052 [m]")
    p.add_argument("--contact-area", help="wetted area, e.g. 21mm2 [m^2]")
    p.add_argument("--diameter-parallel", help="grooved/striped substrate: footprint extent "
                   "along the grooves, e.g. 7.8mm [m]")
    p.add_argument("--diameter-perpendicular", help="grooved/striped substrate: footprint "
                   "extent across the grooves, e.g. 1.76mm [m]")
    add_liquid_arguments(p)
    p.add_argument("--gamma-sv", help="substrate solid-vapour tension [N/m] (gives gamma_sl)")
    p.add_argument("--tol", default=None, help="relative tolerance of the angle (default 1e-10); "
                   "on grooved/striped substrates of the forward mesh solves (default 1e-3)")
    p.add_argument("--format", default="table", help="table | json (default table)")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    from .._validate import choice
    from ..units import parse_volume
    from ..wetting.inverse import contact_angle_from_footprint

    fmt = choice("--format", args.format, ["table", "json"])
    gravity = number(args.gravity, "--gravity", "acceleration")
    gamma_sv = None if args.gamma_sv is None else number(args.gamma_sv, "--gamma-sv", "surface_tension")
    if args.system:
        from ..properties.wetting_inputs import wetting_inputs

        if args.x is None or args.T is None:
            raise InputError("--x" if args.x is None else "--T", None, "given with --system")
        d = wetting_inputs(args.system, number(args.x, "--x"), number(args.T, "--T", "temperature"),
                           args.substrate or "polycarbonate", basis=args.basis,
                           model=args.model, eos=args.eos)
        sigma, rho = d["surface_tension"], d["density"]
        if gamma_sv is None:
            gamma_sv = d["gamma_sv"]
    else:
        if args.surface_tension is None:
            raise InputError("--surface-tension", None, "a tension [N/m] (or --system)")
        sigma = number(args.surface_tension, "--surface-tension", "surface_tension")
        rho = 0.0 if args.density is None else number(args.density, "--density", "density")
    diameter = None if args.diameter is None else number(args.diameter, "--diameter", "length")
    area = None if args.contact_area is None else number(args.contact_area, "--contact-area", "area")
    dpar = None if args.diameter_parallel is None else number(args.diameter_parallel,
                                                              "--diameter-parallel", "length")
    dper = None if args.diameter_perpendicular is None else number(
        args.diameter_perpendicular, "--diameter-perpendicular", "length")
    geometry = None
    if args.substrate:
        from ..scenes import substrate_geometry

        geometry = substrate_geometry(args.substrate)
    patterned = geometry is not None and not geometry.axisymmetric
    if patterned:
        if diameter is not None:
            raise InputError("--diameter", args.diameter, "--diameter-parallel and/or "
                             "--diameter-perpendicular (or --contact-area) on the "
                             f"{geometry.name} substrate {args.substrate}: a drop there is "
                             "elongated along the grooves, so one diameter does not say which "
                             "extent it is")
        if dpar is None and dper is None and area is None:
            raise InputError("--diameter-parallel", None, "--diameter-parallel and/or "
                             "--diameter-perpendicular (or --contact-area) on the "
                             f"{geometry.name} substrate {args.substrate}")
    else:
        if dpar is not None or dper is not None:
            flag = "--diameter-parallel" if dpar is not None else "--diameter-perpendicular"
            raise InputError(flag, args.diameter_parallel if dpar is not None
                             else args.diameter_perpendicular,
                             "only with a grooved or striped --substrate (use --diameter)")
        if (diameter is None) == (area is None):
            raise InputError("--diameter", args.diameter,
                             "exactly one of --diameter and --contact-area")
    tol = None if args.tol is None else number(args.tol, "--tol")
    import sys
    import warnings

    from ..errors import MixwetWarning

    kw = dict(diameter_parallel=dpar, diameter_perpendicular=dper, substrate=geometry) \
        if patterned else dict(diameter=diameter)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", MixwetWarning)
        r = contact_angle_from_footprint(volume=parse_volume(args.volume, "--volume"),
                                         surface_tension=sigma, contact_area=area, density=rho,
                                         gravity=gravity, gamma_sv=gamma_sv, tol=tol, **kw)
    for w in caught:
        print(f"warning: {w.message}", file=sys.stderr)
    out = r.to_dict()
    if fmt == "json":
        print(json.dumps(json_safe(out)))
    elif patterned:
        _patterned_table(r, args.substrate)
    else:
        rows = [("contact angle", f"{r.contact_angle:.10g}", "deg"),
                ("gamma_sl", "-" if r.gamma_sl is None else f"{r.gamma_sl:.10g}", "N/m"),
                ("d(theta)/d(diameter)", f"{r.dtheta_ddiameter:.6g}", "deg/m"),
                ("  per 0.1 mm", f"{r.dtheta_ddiameter * 1e-4:.4g}", "deg"),
                ("base diameter", f"{r.base_diameter:.10g}", "m"), ("tier", r.tier, ""),
                ("converged", str(r.converged), ""), ("error estimate", f"{r.error_estimate:.3g}", "relative"),
                ("solve time", f"{r.wall_time:.4g}", "s")]
        for label, v, unit in rows:
            print(f"{label:<22} {v} {unit}".rstrip())
    return 0 if r.converged else 1


def _patterned_table(r, substrate):
    rows = [("Young angle", f"{r.contact_angle:.6g}", "deg"),
            ("  error (model+root)", f"{r.contact_angle_error:.3g}", "deg")]
    if r.contact_angle_uncertainty is not None:
        rows.append(("  from measurement", f"{r.contact_angle_uncertainty:.3g}", "deg"))
    rows.append(("gamma_sl", "-" if r.gamma_sl is None else f"{r.gamma_sl:.6g}", "N/m"))
    for k, label in (("diameter_parallel", "D parallel"), ("diameter_perpendicular", "D perp."),
                     ("contact_area", "contact area")):
        unit = "m2" if k == "contact_area" else "m"
        meas = getattr(r, k)
        rows.append((f"{label} (fit)", f"{r.fitted[k]:.6g}" + (
            f"  (measured {meas:.6g})" if meas is not None else ""), unit))
    rows += [("d(theta)/d(D par.)", f"{r.dtheta_ddiameter_parallel:.4g}", "deg/m"),
             ("d(theta)/d(D perp.)", f"{r.dtheta_ddiameter_perpendicular:.4g}", "deg/m")]
    for k, v in r.angle_from.items():
        rows.append((f"  angle from {k.replace('diameter_', 'D ')}", f"{v:.6g}", "deg"))
    if r.misfit_dof:
        rows.append(("misfit chi^2", f"{r.misfit:.3g} ({r.misfit_dof} dof)", ""))
    if r.at_jump:
        rows.append(("note", "the answer sits where the model's footprint jumps (contact-line "
                     "state switch)", ""))
    rows += [("substrate", substrate, ""), ("regime", r.regime, ""), ("tier", r.tier, ""),
             ("forward solves", str(r.iterations), ""), ("converged", str(r.converged), ""),
             ("solve time", f"{r.wall_time:.4g}", "s")]
    for label, v, unit in rows:
        print(f"{label:<28} {v} {unit}".rstrip())
