"""``mixwet drop``: the equilibrium drop of one scene.

Examples::

    mixwet drop --volume 9uL --system methanol-ethanol --x 0.21 --T 298.15 --substrate polycarbonate
    mixwet drop --volume 1e-9 --surface-tension 0.022 --contact-angle 30 --density 790 \\
        --gravity 9.81 --method auto --tol 1e-6 --format json
"""

from __future__ import annotations

import json
import math

from ..errors import InputError

_TABLE = [("tier", "tier", ""), ("reason", "reason", ""), ("base_diameter_m", "base diameter", "m"),
          ("height_m", "height", "m"), ("contact_area_m2", "contact area", "m^2"),
          ("lv_area_m2", "liquid-vapour area", "m^2"), ("volume_m3", "volume", "m^3"),
          ("contact_angle_deg", "contact angle", "deg"), ("energy_J", "energy", "J"),
          ("pressure_Pa", "pressure", "Pa"), ("converged", "converged", ""),
          ("iterations", "iterations", ""), ("error_estimate", "error estimate", "relative"),
          ("solve_seconds", "solve time", "s")]


def add_parser(subparsers):
    p = subparsers.add_parser("drop", help="equilibrium drop shape of one scene",
                              description="Solve one sessile drop. Quantities accept SI numbers "
                              "or units (9uL, 1 mL, 22 mN/m, 0.785 g/cm3).")
    add_liquid_arguments(p)
    p.add_argument("--contact-angle", help="Young contact angle [deg], 0 < theta < 180")
    p.add_argument("--method", default="auto", help="auto | cap | axisym | mesh (default auto)")
    p.add_argument("--tol", default=None,
                   help="relative tolerance (default 1e-6; 1e-3 where the mesh tier solves)")
    p.add_argument("--format", default="table", help="table | json (default table)")
    p.add_argument("--profile", metavar="CSV", help="write the (r, z) profile [m] to this CSV file")
    p.set_defaults(func=run)
    return p


def add_liquid_arguments(p):
    """Arguments shared by ``drop`` and ``angle``: volume, liquid properties, mixture."""
    p.add_argument("--volume", required=True, help="drop volume, e.g. 9uL, 9 µL, 1e-9 (m^3), 1 mL")
    p.add_argument("--surface-tension", help="liquid-vapour tension [N/m] (or 22 mN/m)")
    p.add_argument("--density", help="liquid density [kg/m^3] (default 0 = no gravity, or from --system)")
    p.add_argument("--gravity", default="9.80665", help="gravity [m/s^2] (default 9.80665)")
    p.add_argument("--system", help="mixture, e.g. methanol-ethanol (properties from mixwet's data)")
    p.add_argument("--x", help="fraction of the first-named component (in --basis)")
    p.add_argument("--T", help="temperature [K]")
    p.add_argument("--substrate", default=None, help="substrate catalogue name (default "
                   "polycarbonate with --system; with explicit numbers only its geometry is "
                   "used, default flat)")
    p.add_argument("--basis", default="mole", help="composition basis: mole | mass | volume")
    p.add_argument("--model", default="ideal", help="mixture surface-tension model")
    p.add_argument("--eos", default="neumann", help="gamma_sl equation of state")


def number(text, parameter, kind=None):
    """A CLI number, with an optional unit of ``kind`` [SI]."""
    from ..units import parse_quantity

    if kind is None:
        try:
            v = float(text)
        except (TypeError, ValueError):
            raise InputError(parameter, text, "a number") from None
        if not math.isfinite(v):
            raise InputError(parameter, text, "a finite number")
        return v
    return parse_quantity(text, parameter, kind)


def build_scene(args):
    from ..units import parse_volume
    from ..wetting.scene import Scene

    volume = parse_volume(args.volume, "--volume")
    gravity = number(args.gravity, "--gravity", "acceleration")
    if args.system:
        for name in ("surface_tension", "contact_angle"):
            if getattr(args, name, None) is not None:
                raise InputError("--" + name.replace("_", "-"), getattr(args, name),
                                 "omitted with --system (the property layer supplies it)")
        if args.x is None or args.T is None:
            raise InputError("--x" if args.x is None else "--T", None, "given with --system")
        from ..scenes import scene_from_mixture

        return scene_from_mixture(args.system, number(args.x, "--x"),
                                  number(args.T, "--T", "temperature"),
                                  args.substrate or "polycarbonate",
                                  volume, basis=args.basis, model=args.model, eos=args.eos,
                                  gravity=gravity)
    if args.surface_tension is None:
        raise InputError("--surface-tension", None, "a tension [N/m] (or --system)")
    if getattr(args, "contact_angle", None) is None:
        raise InputError("--contact-angle", None, "0 < theta < 180 [deg] (or --system)")
    density = 0.0 if args.density is None else number(args.density, "--density", "density")
    extra = {}
    if args.substrate:
        from ..scenes import substrate_geometry

        extra["substrate"] = substrate_geometry(args.substrate)
    return Scene(volume=volume,
                 surface_tension=number(args.surface_tension, "--surface-tension", "surface_tension"),
                 contact_angle=number(args.contact_angle, "--contact-angle", "angle"),
                 density=density, gravity=gravity, **extra)


def json_safe(d: dict) -> dict:
    """Non-finite floats -> null (strict JSON)."""
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in d.items()}


def run(args) -> int:
    from .._validate import choice
    from ..wetting.solve import solve

    fmt = choice("--format", args.format, ["table", "json"])
    scene = build_scene(args)
    tol = None if args.tol is None else number(args.tol, "--tol")
    r = solve(scene, method=args.method, tol=tol)
    d = r.to_dict()
    if scene.label:
        d["label"] = scene.label
    d["bond_number"] = float(scene.bond_number)
    if args.profile:
        _write_profile(args.profile, r)
    if fmt == "json":
        print(json.dumps(json_safe(d)))
    else:
        if scene.label:
            print(f"{'scene':<20} {scene.label}")
        print(f"{'bond number':<20} {float(scene.bond_number):.6g}")
        for key, label, unit in _TABLE:
            v = d[key]
            vs = f"{v:.10g}" if isinstance(v, float) else str(v)
            print(f"{label:<20} {vs} {unit}".rstrip())
        if r.spreads:
            print(f"{'spreads':<20} True (complete wetting: no finite contact angle)")
    return 0 if r.converged else 1


def _write_profile(path, r):
    if r.profile is None:
        raise InputError("--profile", path, f"a tier with a profile (cap or axisym; got {r.tier})")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("r_m,z_m\n")
        for rr, zz in r.profile:
            fh.write(f"{rr:.17g},{zz:.17g}\n")
