"""Load measured data (bundled sets or your own CSV) into a pandas DataFrame with SI columns.

CSV schema (header names are case-sensitive as written; one header line). Columns are
separated by commas, or by semicolons or tabs (found from the header line); in a semicolon- or
tab-separated file numbers may have a decimal comma (``0,0728``), as European lab software
writes them. Text is UTF-8 (with or without BOM) or UTF-16 with BOM.

Composition (at least one; the basis is always explicit)
    ``x1`` with a ``basis`` column (``mole``, ``mass``, ``volume``, or ``mole%`` ...), or
    ``x1_mole`` / ``x1_mass`` / ``x1_volume`` (fractions), ``x1_mole_percent`` ...,
    or ``<compound>_<basis>_fraction`` / ``<compound>_<basis>_percent`` (e.g.
    ``methanol_mass_percent``, ``methanol_mole_fraction_x1``). x1 is the fraction of the
    first-named component of ``system``. With several composition columns the output
    ``x1``/``basis`` pair uses the ``basis`` argument (default: mole if present, else the
    first); every composition column is also kept as ``x1_<basis>`` (fraction).
Temperature (required)
    ``T_K`` [K] or ``T_C`` [deg C].
Measured quantities (at least one; empty cells are missing values, NaN in the output)
    ``sigma_N_per_m`` or ``sigma_mN_per_m`` (also ``mJ_per_m2``) -> ``sigma_N_per_m``;
    ``gamma_sl_N_per_m`` / ``gamma_sl_mN_per_m`` -> ``gamma_sl_N_per_m``;
    ``contact_angle_deg``; ``diameter_m`` / ``diameter_mm`` / ``diameter_um`` ->
    ``diameter_m`` (drop or pore; say which in an optional ``diameter_kind`` column);
    on grooved (or striped) substrates the footprint's extents along and across the grooves,
    ``diameter_parallel_m`` / ``_mm`` / ``_um`` -> ``diameter_parallel_m`` and
    ``diameter_perpendicular_m`` / ``_mm`` / ``_um`` -> ``diameter_perpendicular_m``;
    ``volume_m3`` / ``volume_uL`` -> ``volume_m3``. Each may have an uncertainty column
    ``<name>_uncertainty`` in the same unit (e.g. ``sigma_mN_per_m_uncertainty``), which
    comes out as ``<SI name>_uncertainty``.
Text
    ``source`` (required in bundled files; a user file without it gets ``"user file
    <name>"``), and any other columns (``system``, ``substrate``, ``flag``, ``notes``, ...),
    passed through unchanged.

A malformed file raises :class:`mixwet.errors.DataError` naming the file, the line (the
header is line 1) and the column.

Bundled sets (``data/measured/<name>.csv``): see :func:`bundled_names`.
"""

from __future__ import annotations

import csv
import functools
import io
import re
from pathlib import Path

from .._paths import data_dir
from .._validate import data_number
from ..errors import DataError, DataFileError, InputError

__all__ = ["load_measured", "bundled_names"]

_BASES = ("mole", "mass", "volume")
_COMP_RE = [
    re.compile(r"^x1_(?P<basis>mole|mass|volume)(?P<pct>_percent|%)?$"),
    re.compile(r"^(?P<comp>[A-Za-z0-9]+)_(?P<basis>mole|mass|volume)_(?P<kind>fraction|percent)(_x1)?$"),
]
# quantity column -> (SI name, factor to SI, valid range (lo, hi, lo_open))
_QUANT = {
    "sigma_N_per_m": ("sigma_N_per_m", 1.0, (0.0, None, True)),
    "sigma_mN_per_m": ("sigma_N_per_m", 1e-3, (0.0, None, True)),
    "sigma_mJ_per_m2": ("sigma_N_per_m", 1e-3, (0.0, None, True)),
    "gamma_sl_N_per_m": ("gamma_sl_N_per_m", 1.0, (None, None, False)),
    "gamma_sl_mN_per_m": ("gamma_sl_N_per_m", 1e-3, (None, None, False)),
    "gamma_sl_mJ_per_m2": ("gamma_sl_N_per_m", 1e-3, (None, None, False)),
    "contact_angle_deg": ("contact_angle_deg", 1.0, (0.0, 180.0, False)),
    "diameter_m": ("diameter_m", 1.0, (0.0, None, True)),
    "diameter_mm": ("diameter_m", 1e-3, (0.0, None, True)),
    "diameter_um": ("diameter_m", 1e-6, (0.0, None, True)),
    "diameter_parallel_m": ("diameter_parallel_m", 1.0, (0.0, None, True)),
    "diameter_parallel_mm": ("diameter_parallel_m", 1e-3, (0.0, None, True)),
    "diameter_parallel_um": ("diameter_parallel_m", 1e-6, (0.0, None, True)),
    "diameter_perpendicular_m": ("diameter_perpendicular_m", 1.0, (0.0, None, True)),
    "diameter_perpendicular_mm": ("diameter_perpendicular_m", 1e-3, (0.0, None, True)),
    "diameter_perpendicular_um": ("diameter_perpendicular_m", 1e-6, (0.0, None, True)),
    "volume_m3": ("volume_m3", 1.0, (0.0, None, True)),
    "volume_uL": ("volume_m3", 1e-9, (0.0, None, True)),
}


def bundled_names() -> list[str]:
    """Names of the bundled measured data sets.

    Examples
    --------
    >>> "vazquez1995-methanol-water" in bundled_names()
    True
    """
    folder = data_dir().joinpath("measured")
    if not folder.is_dir():
        raise DataFileError(folder, "missing folder of the bundled measured data sets")
    return sorted(p.name[:-4] for p in folder.iterdir() if p.name.endswith(".csv"))


def _resolve(path_or_name) -> tuple[Path, bool]:
    if isinstance(path_or_name, (str, Path)):
        p = Path(path_or_name)
        if p.suffix.lower() == ".csv" or p.exists():
            if not p.exists():
                raise InputError("path_or_name", str(path_or_name), "an existing CSV file or a "
                                 "bundled name: " + ", ".join(bundled_names()))
            return p, False
        b = data_dir().joinpath("measured", f"{path_or_name}.csv")
        if b.is_file():
            return b, True
    raise InputError("path_or_name", path_or_name, "an existing CSV file or a bundled name: "
                     + ", ".join(bundled_names()))


def _basis_word(path, line, col, s) -> tuple[str, float]:
    b = s.strip().lower().replace("_percent", "%").replace(" percent", "%").replace("fraction", "").strip("_ ")
    if b in _BASES:
        return b, 1.0
    if b.endswith("%") and b[:-1] in _BASES:
        return b[:-1], 100.0
    raise DataError(path, line, col, s, "a basis: mole, mass, volume (or mole%, mass%, volume%)")


_SEPS = (",", ";", "\t")
_DECIMAL_COMMA = re.compile(r"^\s*[+-]?(\d+,\d*|,\d+)([eE][+-]?\d+)?\s*$")
_THOUSANDS = re.compile(r"^\s*[+-]?\d{1,3}([.'\s]\d{3})+(,\d*)?\s*$")


def _decode(path: Path, raw: bytes) -> str:
    """The text of a CSV file: UTF-8 (with or without BOM), or UTF-16 with its BOM (Excel's
    "Unicode text"); anything else raises DataError naming the line of the first bad byte."""
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        try:
            return raw.decode("utf-16")
        except UnicodeDecodeError as e:
            raise DataError(path, None, None, f"bytes at offset {e.start}",
                            "UTF-16 or UTF-8 text (save the file as CSV UTF-8)") from None
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        # e.start counts bytes of the undecoded data (the BOM, if any, included): line 1-based
        line = raw[: e.start].count(b"\n") + 1
        bad = raw[e.start: e.start + 1].hex()
        raise DataError(path, line, None, f"byte 0x{bad} at offset {e.start}",
                        "UTF-8 text (save the file as CSV UTF-8)") from None


def _separator(text: str) -> str:
    """The column separator: the one of ``,`` ``;`` tab found most often in the header line
    (outside quotes), comma on a tie. European lab software writes ``;`` with decimal commas."""
    header = ""
    for line in text.splitlines():
        if line.strip():
            header = line
            break
    counts = dict.fromkeys(_SEPS, 0)
    quoted = False
    for ch in header:
        if ch == '"':
            quoted = not quoted
        elif not quoted and ch in counts:
            counts[ch] += 1
    best = max(_SEPS, key=lambda c: (counts[c], c == ","))
    return best if counts[best] else ","


def _read_rows(path: Path) -> tuple[list[list[str]], str]:
    """The CSV rows of ``path`` and the column separator; an unreadable file, one that is not
    UTF-8 (or UTF-16 with BOM) text, or one the csv module cannot split raises DataError naming
    the file (and the line where known)."""
    try:
        raw = path.read_bytes()
    except OSError as e:
        raise DataError(path, None, None, str(e.strerror or e), "a readable CSV file") from None
    text = _decode(path, raw)
    if "\x00" in text:
        line = text[: text.index("\x00")].count("\n") + 1
        raise DataError(path, line, None, "a NUL character", "text (this looks like a binary file)")
    sep = _separator(text)
    reader = csv.reader(io.StringIO(text, newline=""), delimiter=sep)
    try:
        return list(reader), sep
    except csv.Error as e:
        raise DataError(path, reader.line_num or None, None, str(e), "a well-formed CSV file") from None


def _number(path, line, col, s: str, lo=None, hi=None, lo_open: bool = False, *, allow_empty: bool,
            decimal_comma: bool) -> float:
    """A number cell; with ``decimal_comma`` (a ``;``- or tab-separated file) ``0,5`` reads as 0.5,
    and a thousands separator (``1.234,5``) is refused with a hint."""
    if decimal_comma:
        if _DECIMAL_COMMA.match(s):
            s = s.replace(",", ".")
        elif _THOUSANDS.match(s) and "," in s:
            raise DataError(path, line, col, s, "a number without a thousands separator (this "
                            "file's decimal commas are read: write 1234,5)")
    return data_number(path, line, col, s, lo, hi, lo_open, allow_empty=allow_empty)


def load_measured(path_or_name, *, basis=None):
    """Load a measured data set as a DataFrame with SI columns.

    Parameters
    ----------
    path_or_name : str or path
        A CSV file (schema in the module docstring) or a bundled set name, e.g.
        ``"vazquez1995-methanol-water"``.
    basis : {"mole", "mass", "volume"}, optional
        Which composition column becomes ``x1`` when the file has several (default: mole
        if present); for a file whose only composition column is a bare ``x1`` without a
        ``basis`` column, the basis of that column (then required).

    Returns
    -------
    pandas.DataFrame
        Columns ``x1`` (fraction of component 1), ``basis``, ``x1_<basis>`` for every
        composition column, ``component1`` (where the header names it), ``T_K`` [K], the
        measured quantities in SI (``sigma_N_per_m``, ``gamma_sl_N_per_m``,
        ``contact_angle_deg``, ``diameter_m``, ``volume_m3``, and ``*_uncertainty``),
        ``source`` and the pass-through text columns.

    Examples
    --------
    >>> df = load_measured("vazquez1995-methanol-water")
    >>> len(df), sorted(set(df["T_K"]))
    (42, [293.15, 298.15, 303.15])
    >>> float(df["sigma_N_per_m"].iloc[0])        # water at 20 C, Vazquez 1995 Table 1
    0.07275
    """
    path, bundled = _resolve(path_or_name)
    want = None
    if basis is not None:
        want, _ = _basis_word("basis", None, None, str(basis)) if isinstance(basis, str) else (None, 1)
        if want is None:
            raise InputError("basis", basis, "mole, mass or volume")
    rows, sep = _read_rows(path)
    num = functools.partial(_number, decimal_comma=sep != ",")
    rows = [r for r in rows if any(c.strip() for c in r)] if rows else rows
    if not rows:
        raise DataError(path, 1, None, "", "a header line")
    header = [h.strip() for h in rows[0]]
    if len(set(header)) != len(header):
        dup = next(h for h in header if header.count(h) > 1)
        raise DataError(path, 1, dup, dup, "unique column names")
    if len(rows) < 2:
        raise DataError(path, 2, None, "", "at least one data row")
    # --- classify columns ------------------------------------------------------------
    comp_cols: dict[str, tuple[str, float, str | None]] = {}   # col -> (basis, scale, compound)
    for h in header:
        for rx in _COMP_RE:
            m = rx.match(h)
            if m:
                scale = 100.0 if (m.groupdict().get("pct") or m.groupdict().get("kind") == "percent") else 1.0
                comp_cols[h] = (m["basis"], scale, m.groupdict().get("comp"))
                break
    bare_x1 = "x1" in header
    if bare_x1 and "basis" not in header and basis is None and not comp_cols:
        raise DataError(path, 1, "x1", "x1", "a 'basis' column next to x1, a header such as "
                        "x1_mole / x1_mass / methanol_mass_percent, or load_measured(..., basis=)")
    if not bare_x1 and not comp_cols:
        raise DataError(path, 1, None, ",".join(header), "a composition column: x1 (+ basis), "
                        "x1_mole, x1_mass, x1_volume or <compound>_<basis>_percent/fraction")
    if "T_K" in header:
        tcol, toff = "T_K", 0.0
    elif "T_C" in header:
        tcol, toff = "T_C", 273.15
    else:
        raise DataError(path, 1, None, ",".join(header), "a temperature column T_K [K] or T_C [C]")
    quant = [h for h in header if h in _QUANT]
    unc = {}
    for h in header:
        if h.endswith("_uncertainty"):
            base = h[: -len("_uncertainty")]
            if base not in _QUANT:
                raise DataError(path, 1, h, h, "an uncertainty of a known quantity column, e.g. "
                                "sigma_mN_per_m_uncertainty")
            unc[h] = base
    if not quant:
        raise DataError(path, 1, None, ",".join(header), "at least one measured quantity: "
                        + ", ".join(_QUANT))
    si_names = [_QUANT[q][0] for q in quant]
    if len(set(si_names)) != len(si_names):
        raise DataError(path, 1, quant[-1], quant[-1], "one column per quantity (not two units)")
    if bundled and "source" not in header:
        raise DataError(path, 1, "source", "", "a source column in every bundled data set")
    known = set(comp_cols) | set(quant) | set(unc) | {"T_K", "T_C", "x1", "basis"}
    text_cols = [h for h in header if h not in known]
    # --- parse rows ------------------------------------------------------------------
    out: dict[str, list] = {}
    for c in comp_cols:
        out[f"x1_{comp_cols[c][0]}"] = []
    if bare_x1:
        out["x1_bare"] = []
        out["basis_bare"] = []
    out["T_K"] = []
    for q in quant:
        out[_QUANT[q][0]] = []
    for b in unc.values():
        out[_QUANT[b][0] + "_uncertainty"] = []
    for t in text_cols:
        out[t] = []
    idx = {h: i for i, h in enumerate(header)}
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            hint = (" (decimal commas? separate the columns with ';' to use them)"
                    if sep == "," and len(row) > len(header) else "")
            raise DataError(path, line, None, f"{len(row)} fields",
                            f"{len(header)} fields as in the header{hint}")
        for c, (b, scale, _) in comp_cols.items():
            out[f"x1_{b}"].append(num(path, line, c, row[idx[c]], 0.0, scale, allow_empty=False) / scale)
        if bare_x1:
            if "basis" in idx:
                b, scale = _basis_word(path, line, "basis", row[idx["basis"]])
            else:
                b, scale = want, 1.0
            out["x1_bare"].append(num(path, line, "x1", row[idx["x1"]], 0.0, scale, allow_empty=False) / scale)
            out["basis_bare"].append(b)
        T = num(path, line, tcol, row[idx[tcol]], allow_empty=False) + toff
        if T <= 0:
            raise DataError(path, line, tcol, row[idx[tcol]], "a temperature above 0 K")
        out["T_K"].append(T)
        for q in quant:
            name, fac, (lo, hi, lo_open) = _QUANT[q]
            out[name].append(num(path, line, q, row[idx[q]], lo, hi, lo_open, allow_empty=True) * fac)
        for u, b in unc.items():
            name, fac, _ = _QUANT[b]
            out[name + "_uncertainty"].append(num(path, line, u, row[idx[u]], 0.0, None,
                                                      allow_empty=True) * fac)
        for t in text_cols:
            out[t].append(row[idx[t]].strip())
    import pandas as pd

    df_cols: dict[str, object] = {}
    # the x1/basis pair
    if bare_x1:
        x1, bcol = out.pop("x1_bare"), out.pop("basis_bare")
        if want is not None and any(b != want for b in bcol) and f"x1_{want}" not in out:
            raise DataError(path, 2, "basis", bcol[0], f"the requested basis {want!r} (the file "
                            "states another; convert with convert_composition)")
        df_cols["x1"], df_cols["basis"] = x1, bcol
    else:
        avail = [comp_cols[c][0] for c in comp_cols]
        chosen = want if want is not None else ("mole" if "mole" in avail else avail[0])
        if chosen not in avail:
            raise InputError("basis", basis, "a basis present in the file: " + ", ".join(avail))
        df_cols["x1"] = list(out[f"x1_{chosen}"])
        df_cols["basis"] = [chosen] * len(df_cols["x1"])
    comps = {comp_cols[c][2] for c in comp_cols if comp_cols[c][2]}
    for k, v in out.items():
        if k.startswith("x1_"):
            df_cols[k] = v
    if len(comps) == 1:
        df_cols["component1"] = [comps.pop()] * len(df_cols["x1"])
    for k, v in out.items():
        if not k.startswith("x1_"):
            df_cols[k] = v
    df = pd.DataFrame(df_cols)
    if "source" not in df.columns:
        df["source"] = f"user file {path.name}"
    df.attrs["path"] = str(path)
    return df
