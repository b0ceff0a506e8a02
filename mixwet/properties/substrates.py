"""The substrate catalogue (``data/substrates.csv``) and user-defined substrates.

A :class:`Substrate` carries the solid's surface tension gamma_sv [N/m] (optionally split
into dispersive and polar parts for OWRK) and its geometry (flat or grooved). Catalogue rows
each cite their source and confidence. Where the catalogue has no published gamma_sv it
stores the published water contact angle and mixwet derives gamma_sv from it through
Neumann's equation of state (:func:`mixwet.properties.interfacial.gamma_sv_neumann`).

Define your own substrate with a dict (or keyword overrides of a catalogue row)::

    load_substrate({"name": "my-glass", "gamma_sv": 0.060})                 # flat, total only
    load_substrate({"name": "my-pc", "gamma_sv": 0.042, "gamma_sv_d": 0.037})  # OWRK-ready
    load_substrate({"name": "etched", "water_contact_angle_deg": 75.0,
                    "geometry": "grooved", "pitch": 2e-6, "depth": 3e-7})
    load_substrate("dvd-polycarbonate", depth=1.2e-7)   # the catalogue has no DVD depth
    load_substrate("dvd-polycarbonate:depth=120nm")     # the same as one string (CLI --substrate)

Keys: ``gamma_sv`` [N/m] (or ``water_contact_angle_deg`` [deg] with ``water_angle_T_K``
[K], default 293.15), optional ``gamma_sv_d`` [N/m] (the polar part is the remainder, or
give ``gamma_sv_p``), ``geometry`` ("flat", "grooved", or an object with the attributes
``pitch``, ``depth``, ``profile``, ``ridge_width``, ``side_angle`` such as the solvers'
``Grooved``), ``pitch`` [m], ``depth`` [m], ``profile`` ("sinusoidal"|"rectangular"),
``ridge_width`` [m], ``side_angle`` [deg], ``description``, ``source``.

This module describes the solid only; the geometry the solvers see is built from it one
layer up, by :func:`mixwet.scenes.substrate_geometry`.

A string ``"name:key=value,key=value"`` applies overrides to a catalogue row; lengths
(``pitch``, ``depth``, ``ridge_width``) and tensions (``gamma_sv``, ``gamma_sv_d``,
``gamma_sv_p``) may carry units (``120nm``, ``1.6um``, ``42mN/m``), bare numbers are SI.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import lru_cache

from .._paths import data_dir
from .._validate import choice, data_number, in_range
from ..errors import DataError, InputError

__all__ = ["Substrate", "load_substrate", "catalogue_names"]

_ALIASES = {
    "pc": "polycarbonate",
    "smooth-polycarbonate": "polycarbonate",
    "flat-polycarbonate": "polycarbonate",
    "cd-polycarbonate": "grooved-polycarbonate",
    "cd": "grooved-polycarbonate",
    "dvd": "dvd-polycarbonate",
    "teflon": "ptfe",
    "pe": "polyethylene",
    "ps": "polystyrene",
}
_FIELDS = ("name", "gamma_sv", "gamma_sv_d", "gamma_sv_p", "geometry", "pitch", "depth",
           "profile", "ridge_width", "side_angle", "water_contact_angle_deg", "water_angle_T_K",
           "description", "source", "confidence", "notes")


@dataclass(frozen=True)
class Substrate:
    """A solid substrate: surface energy and geometry.

    Attributes
    ----------
    name : str
    gamma_sv : float
        Solid-vapour tension [N/m].
    gamma_sv_d, gamma_sv_p : float or None
        Dispersive and polar parts [N/m] (None if unknown; OWRK then needs them set).
    kind : {"flat", "grooved"}
    pitch, depth, ridge_width : float or None
        Groove period, peak-to-valley depth and ridge width [m] (grooved only; ``depth`` is
        None where no published value exists).
    profile : str or None
        ``"sinusoidal"`` or ``"rectangular"`` (grooved only).
    side_angle : float or None
        Wall slope of rectangular (trapezoidal) grooves [deg], 0 < side_angle <= 90; None
        means vertical walls (90 deg). Used by the effective groove model's Gibbs pinning.
    water_contact_angle_deg : float or None
        Reference water angle [deg] that gamma_sv was derived from, if any.
    gamma_sv_basis : str
        How gamma_sv was obtained.
    source, confidence, notes, description : str
    """

    name: str
    gamma_sv: float
    gamma_sv_d: float | None = None
    gamma_sv_p: float | None = None
    kind: str = "flat"
    pitch: float | None = None
    depth: float | None = None
    profile: str | None = None
    ridge_width: float | None = None
    side_angle: float | None = None
    water_contact_angle_deg: float | None = None
    gamma_sv_basis: str = "given"
    description: str = ""
    source: str = ""
    confidence: str = ""
    notes: str = ""

    def require_depth(self) -> Substrate:
        """This substrate, if its geometry is complete; a grooved one needs its depth.

        Raises :class:`~mixwet.errors.InputError` for a grooved substrate whose depth is
        unknown (set it: ``load_substrate(name, depth=...)``).

        Examples
        --------
        >>> load_substrate("dvd-polycarbonate", depth=1.2e-7).require_depth().depth
        1.2e-07
        """
        if self.kind == "grooved" and self.depth is None:
            raise InputError(f"{self.name}.depth", None, "a groove depth [m] >= 0: no published "
                             f"depth is catalogued for {self.name!r}; set it with "
                             f"load_substrate({self.name!r}, depth=...) or the substrate "
                             f"string '{self.name}:depth=120nm' (your value)")
        return self

    def replace(self, **changes) -> Substrate:
        """A copy with fields changed (re-validated through :func:`load_substrate`)."""
        return load_substrate(self, **changes)


@lru_cache(maxsize=1)
def _catalogue() -> dict[str, dict]:
    path = data_dir() / "substrates.csv"
    try:
        fh = path.open(newline="")
    except FileNotFoundError:
        raise DataError(path, None, None, "missing file", "the bundled substrate catalogue") from None
    rows = {}
    with fh:
        reader = csv.DictReader(fh)
        for line, row in enumerate(reader, start=2):
            if not row.get("source"):
                raise DataError(path, line, "source", row.get("source"), "a non-empty source")
            rows[row["name"].strip().lower()] = _parse_row(path, line, row)
    return rows


def _parse_row(path, line, row) -> dict:
    out = {"name": row["name"].strip()}
    num = {"pitch_m": "pitch", "depth_m": "depth", "ridge_width_m": "ridge_width",
           "side_angle_deg": "side_angle", "gamma_sv_N_per_m": "gamma_sv", "gamma_sv_d_N_per_m": "gamma_sv_d",
           "gamma_sv_p_N_per_m": "gamma_sv_p", "water_contact_angle_deg": "water_contact_angle_deg",
           "water_angle_T_K": "water_angle_T_K"}
    for col, key in num.items():
        s = (row.get(col) or "").strip()
        if s:
            out[key] = data_number(path, line, col, s, allow_empty=False)
    for col in ("description", "source", "confidence", "notes", "profile"):
        if (row.get(col) or "").strip():
            out[col] = row[col].strip()
    out["geometry"] = (row.get("geometry") or "flat").strip()
    return out


def catalogue_names() -> list[str]:
    """Names of the catalogued substrates.

    Examples
    --------
    >>> "polycarbonate" in catalogue_names()
    True
    """
    return [r["name"] for r in _catalogue().values()]


def load_substrate(substrate="polycarbonate", **overrides) -> Substrate:
    """A catalogued or user-defined substrate.

    Parameters
    ----------
    substrate : str, dict or Substrate
        A catalogue name (``"polycarbonate"``, ``"grooved-polycarbonate"`` (CD, pitch
        1.6 um), ``"dvd-polycarbonate"`` (pitch 0.74 um, depth unknown), ``"ptfe"``,
        ``"polyethylene"``, ``"polystyrene"``, ``"pmma"``, ``"pdms"``), a dict defining your
        own (see the module docstring for the keys), or a :class:`Substrate`.
    **overrides
        Keys as in the dict form, replacing the catalogue values, e.g. ``depth=1.2e-7`` [m]
        or ``gamma_sv=0.040`` [N/m].

    Returns
    -------
    Substrate

    Examples
    --------
    >>> s = load_substrate("grooved-polycarbonate")
    >>> s.kind, s.pitch, s.depth
    ('grooved', 1.6e-06, 2e-07)
    >>> load_substrate({"name": "glass", "gamma_sv": 0.06}).kind
    'flat'
    >>> load_substrate("dvd-polycarbonate:depth=120nm").depth
    1.2e-07
    """
    if isinstance(substrate, Substrate):
        spec = {"name": substrate.name, "gamma_sv": substrate.gamma_sv,
                "gamma_sv_d": substrate.gamma_sv_d, "gamma_sv_p": substrate.gamma_sv_p,
                "geometry": substrate.kind, "pitch": substrate.pitch, "depth": substrate.depth,
                "profile": substrate.profile, "ridge_width": substrate.ridge_width,
                "water_contact_angle_deg": substrate.water_contact_angle_deg,
                "description": substrate.description, "source": substrate.source,
                "confidence": substrate.confidence, "notes": substrate.notes,
                "_basis": substrate.gamma_sv_basis}
        spec = {k: v for k, v in spec.items() if v is not None}
        if overrides.keys() & {"water_contact_angle_deg", "water_angle_T_K"} and "gamma_sv" not in overrides:
            spec.pop("gamma_sv", None)
            spec.pop("_basis", None)
    elif isinstance(substrate, str) and ":" in substrate:
        name, _, opts = substrate.partition(":")
        return load_substrate(name, **{**_parse_overrides(substrate, opts), **overrides})
    elif isinstance(substrate, str):
        key = substrate.strip().lower()
        key = _ALIASES.get(key, key)
        cat = _catalogue()
        if key not in cat:
            raise InputError("substrate", substrate, "a catalogue name (" + ", ".join(
                catalogue_names()) + ") or a dict with gamma_sv [N/m] (see load_substrate)")
        spec = dict(cat[key])
    elif isinstance(substrate, dict):
        spec = dict(substrate)
        spec.setdefault("name", "user-defined")
        spec.setdefault("source", "user-defined")
    else:
        raise InputError("substrate", substrate, "a catalogue name, a dict or a Substrate")
    unknown = set(overrides) - set(_FIELDS)
    if unknown:
        raise InputError("substrate override", sorted(unknown)[0], "one of " + ", ".join(_FIELDS[1:]))
    if isinstance(substrate, dict):
        bad = set(spec) - set(_FIELDS)
        if bad:
            raise InputError("substrate key", sorted(bad)[0], "one of " + ", ".join(_FIELDS))
    if "gamma_sv" in overrides:
        spec.pop("_basis", None)
    spec.update(overrides)
    return _build(spec)


_LENGTH_KEYS = ("pitch", "depth", "ridge_width")
_TENSION_KEYS = ("gamma_sv", "gamma_sv_d", "gamma_sv_p")


def _parse_overrides(text: str, opts: str) -> dict:
    from ..units import parse_length, parse_quantity

    out = {}
    for item in filter(None, (o.strip() for o in opts.split(","))):
        key, eq, val = (t.strip() for t in item.partition("="))
        if not eq or not val:
            raise InputError("substrate", text, "name:key=value[,key=value...], e.g. "
                             "'dvd-polycarbonate:depth=120nm'")
        if key in _LENGTH_KEYS:
            out[key] = parse_length(val, key)
        elif key in _TENSION_KEYS:
            out[key] = parse_quantity(val, key, kind="surface_tension")
        elif key in ("water_contact_angle_deg", "water_angle_T_K", "side_angle"):
            try:
                out[key] = float(val)
            except ValueError:
                raise InputError(key, val, "a number") from None
        elif key in ("profile", "geometry", "name"):
            out[key] = val
        else:
            raise InputError("substrate override", key, "one of " + ", ".join(
                (*_LENGTH_KEYS, *_TENSION_KEYS, "profile", "geometry", "side_angle", "water_contact_angle_deg",
                 "water_angle_T_K", "name")))
    return out


def _build(spec: dict) -> Substrate:
    name = str(spec.get("name", "user-defined"))
    geom = spec.get("geometry", "flat")
    if not isinstance(geom, str):
        # a geometry object (the solvers' Flat or Grooved): read by its attributes, so
        # that this layer needs nothing from the wetting layer
        if hasattr(geom, "pitch") and hasattr(geom, "depth"):
            spec = {**spec, "pitch": geom.pitch, "depth": geom.depth,
                    "profile": getattr(geom, "profile", None),
                    "ridge_width": getattr(geom, "ridge_width", None),
                    "side_angle": getattr(geom, "side_angle", None)}
            geom = "grooved"
        elif getattr(geom, "name", None) == "flat":
            geom = "flat"
    kind = choice("geometry", geom, ["flat", "grooved"])
    # surface energy
    basis = spec.get("_basis")
    theta_w = spec.get("water_contact_angle_deg")
    if spec.get("gamma_sv") is not None:
        gsv = float(in_range("gamma_sv", spec["gamma_sv"], 0.0, None, lo_open=True, unit="N/m"))
        basis = basis or "given"
    elif theta_w is not None:
        from .interfacial import gamma_sv_neumann
        from .pure import get_compound

        th = float(in_range("water_contact_angle_deg", theta_w, 0, 180, lo_open=True,
                            hi_open=True, unit="deg"))
        Tw = float(spec.get("water_angle_T_K", 293.15))
        glv = float(get_compound("water").sigma(Tw))
        gsv = float(gamma_sv_neumann(th, glv))
        basis = (f"Neumann equation of state from the water contact angle {th:g} deg, "
                 f"gamma_lv(water, {Tw:g} K) = {glv:.6g} N/m (IAPWS R1-76)")
    else:
        raise InputError(f"{name}.gamma_sv", None, "gamma_sv [N/m] > 0, or "
                         "water_contact_angle_deg [deg] to derive it (Neumann EOS)")
    d, p = spec.get("gamma_sv_d"), spec.get("gamma_sv_p")
    if d is not None:
        d = float(in_range("gamma_sv_d", d, 0.0, gsv, unit="N/m"))
        if p is not None and abs(float(p) + d - gsv) > 1e-9 * max(gsv, 1e-3):
            raise InputError("gamma_sv_p", p, f"gamma_sv - gamma_sv_d = {gsv - d:.6g} [N/m]")
        p = gsv - d
    elif p is not None:
        p = float(in_range("gamma_sv_p", p, 0.0, gsv, unit="N/m"))
        d = gsv - p
    fields = dict(name=name, gamma_sv=gsv, gamma_sv_d=d, gamma_sv_p=p, kind=kind,
                  water_contact_angle_deg=None if theta_w is None else float(theta_w),
                  gamma_sv_basis=basis, description=str(spec.get("description", "")),
                  source=str(spec.get("source", "")), confidence=str(spec.get("confidence", "")),
                  notes=str(spec.get("notes", "")))
    if kind == "grooved":
        if spec.get("pitch") is None:
            raise InputError(f"{name}.pitch", None, "a groove pitch [m] > 0 for a grooved substrate")
        fields["pitch"] = float(in_range("pitch", spec["pitch"], 0.0, None, lo_open=True, unit="m"))
        dep = spec.get("depth")
        fields["depth"] = None if dep is None else float(in_range("depth", dep, 0.0, None, unit="m"))
        fields["profile"] = choice("profile", spec.get("profile") or "sinusoidal",
                                   ["sinusoidal", "rectangular"])
        rw = spec.get("ridge_width")
        if fields["profile"] == "rectangular" and rw is not None:
            fields["ridge_width"] = float(in_range("ridge_width", rw, 0.0, fields["pitch"],
                                                   lo_open=True, hi_open=True, unit="m"))
        sa = spec.get("side_angle")
        if fields["profile"] == "rectangular" and sa is not None:
            fields["side_angle"] = float(in_range("side_angle", sa, 0.0, 90.0, lo_open=True,
                                                  unit="deg"))
    return Substrate(**fields)
