"""The measured-data loader on the CSV dialects users have, and fuzzed: whatever the bytes, it
returns a table or raises DataError (one clear line), never another exception.

``run_fuzz(n)`` is also called by ``benchmarks/bench_reliability.py`` for the report's count.
"""

import csv
import io
import math
import tempfile
from pathlib import Path

import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mixwet.errors import DataError
from mixwet.io.measured import load_measured

_TMP = Path(tempfile.mkdtemp(prefix="mixwet-fuzz-"))

KNOWN = ["x1", "basis", "x1_mole", "x1_mass", "x1_volume_percent", "methanol_mass_percent",
         "T_K", "T_C", "sigma_N_per_m", "sigma_mN_per_m", "sigma_mN_per_m_uncertainty",
         "gamma_sl_mN_per_m", "contact_angle_deg", "diameter_mm", "volume_uL", "source", "notes"]
SPECIAL = ["", " ", "mole", "mass%", "volume", "abc", "1.234,5", "1e400", "-0", "nan", "inf",
           '"', '""', "0,5", ",5", "1,", "1;2", "\t", "°C", "µL", "\x00", "\r", "\n"]


def _number_text(v: float, comma: bool) -> str:
    s = repr(v) if math.isfinite(v) else str(v)
    return s.replace(".", ",") if comma else s


cells = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=64).map(lambda v: _number_text(v, False)),
    st.floats(min_value=-1e3, max_value=1e3).map(lambda v: _number_text(v, True)),
    st.sampled_from(SPECIAL),
    st.text(max_size=6),
)
headers = st.lists(st.one_of(st.sampled_from(KNOWN), st.text(max_size=8)), min_size=0, max_size=7)


@st.composite
def csv_files(draw):
    """Bytes of a CSV-like file: random header and cells, separator, quoting, line ends,
    encoding, and sometimes a few bytes overwritten."""
    header = draw(headers)
    ncol = max(1, len(header))
    rows = draw(st.lists(st.lists(cells, min_size=max(0, ncol - 1), max_size=ncol + 1), max_size=6))
    sep = draw(st.sampled_from([",", ";", "\t"]))
    end = draw(st.sampled_from(["\n", "\r\n"]))
    buf = io.StringIO()
    if draw(st.booleans()):
        w = csv.writer(buf, delimiter=sep, lineterminator=end)
        w.writerow(header)
        w.writerows(rows)
    else:  # unquoted, as hand-written files are
        buf.write(end.join(sep.join(r) for r in [header, *rows]) + end)
    enc = draw(st.sampled_from(["utf-8", "utf-8-sig", "utf-16", "latin-1", "cp1252"]))
    data = bytearray(buf.getvalue().encode(enc, errors="replace"))
    for _ in range(draw(st.integers(0, 2))):
        if data:
            i = draw(st.integers(0, len(data) - 1))
            data[i] = draw(st.integers(0, 255))
    return bytes(data)


@st.composite
def near_valid_files(draw):
    """Bytes of a file that follows the schema (composition, temperature, one quantity, text),
    in a random dialect and encoding, with a few cells sometimes replaced by random ones."""
    comp = draw(st.sampled_from(["x1_mole", "x1_mass", "methanol_mass_percent"]))
    temp = draw(st.sampled_from(["T_K", "T_C"]))
    qty = draw(st.sampled_from(["sigma_mN_per_m", "contact_angle_deg", "diameter_mm"]))
    extra = draw(st.lists(st.sampled_from(["source", "notes", "sigma_mN_per_m_uncertainty"]),
                          unique=True, max_size=2))
    header = [comp, temp, qty, *extra]
    sep = draw(st.sampled_from([",", ";", "\t"]))
    comma = sep != "," and draw(st.booleans())
    hi = 100.0 if comp.endswith("percent") else 1.0
    rows = []
    for _ in range(draw(st.integers(1, 5))):
        row = [_number_text(draw(st.floats(0, hi)), comma),
               _number_text(draw(st.floats(1.0, 400.0)) if temp == "T_K" else draw(st.floats(-50, 120)), comma),
               _number_text(draw(st.floats(0.5, 179.0)), comma)]
        row += [draw(st.text(alphabet="abc xyz-", max_size=8)) if e != "sigma_mN_per_m_uncertainty"
                else _number_text(draw(st.floats(0, 1)), comma) for e in extra]
        if draw(st.integers(0, 3)) == 0:
            j = draw(st.integers(0, len(row) - 1))
            row[j] = draw(cells)
        rows.append(row)
    end = draw(st.sampled_from(["\n", "\r\n"]))
    buf = io.StringIO()
    csv.writer(buf, delimiter=sep, lineterminator=end).writerows([header, *rows])
    enc = draw(st.sampled_from(["utf-8", "utf-8-sig", "utf-16", "latin-1"]))
    return buf.getvalue().encode(enc, errors="replace")


any_file = st.one_of(csv_files(), near_valid_files())


def load_bytes(data: bytes):
    """Write ``data`` to a .csv file and load it: a DataFrame, or DataError raised."""
    f = tempfile.NamedTemporaryFile(dir=_TMP, suffix=".csv", delete=False)
    with f:
        f.write(data)
    try:
        return load_measured(f.name)
    finally:
        Path(f.name).unlink()


def run_fuzz(n: int) -> dict:
    """The fuzz property ``n`` times; counts of tables, DataErrors and other exceptions."""
    counts = dict(cases=0, tables=0, data_errors=0, other=0, other_examples=[])

    @settings(max_examples=n, deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(any_file)
    def prop(data):
        counts["cases"] += 1
        try:
            load_bytes(data)
            counts["tables"] += 1
        except DataError:
            counts["data_errors"] += 1
        except Exception as e:  # what the test forbids: counted, shown in the report
            counts["other"] += 1
            if len(counts["other_examples"]) < 5:
                counts["other_examples"].append(f"{type(e).__name__}: {e}"[:200])

    prop()
    return counts


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(any_file)
def test_fuzzed_files_give_a_table_or_a_data_error(data):
    try:
        df = load_bytes(data)
    except DataError as e:
        assert str(e).strip()  # says what is wrong (the CLI prints its first line)
        return
    assert isinstance(df, pd.DataFrame) and len(df) >= 1


# --- the dialects ----------------------------------------------------------------------------

COMMA = ("x1_mass,T_K,sigma_mN_per_m,sigma_mN_per_m_uncertainty,source\n"
         "0.1,298.15,62.5,0.05,synthetic test table\n"
         "0.25,303.15,55.25,,synthetic test table\n")


def _write(tmp_path, name, text, enc="utf-8"):
    p = tmp_path / name
    p.write_bytes(text.encode(enc))
    return p


@pytest.mark.parametrize("sep", [";", "\t"])
@pytest.mark.parametrize("enc", ["utf-8", "utf-8-sig", "utf-16"])
def test_semicolon_and_tab_files_with_decimal_commas_read_as_the_comma_file(tmp_path, sep, enc):
    ref = load_measured(_write(tmp_path, "ref.csv", COMMA))
    euro = COMMA.replace(",", sep).replace(".", ",")
    df = load_measured(_write(tmp_path, "euro.csv", euro, enc))
    cols = [c for c in ref.columns if c != "source"]
    pd.testing.assert_frame_equal(df[cols], ref[cols], check_exact=True)
    assert df["sigma_N_per_m"].iloc[0] == 62.5e-3 and math.isnan(df["sigma_N_per_m_uncertainty"].iloc[1])


def test_semicolon_file_with_decimal_points_also_reads(tmp_path):
    ref = load_measured(_write(tmp_path, "ref.csv", COMMA))
    df = load_measured(_write(tmp_path, "semi.csv", COMMA.replace(",", ";")))
    pd.testing.assert_frame_equal(df.drop(columns="source"), ref.drop(columns="source"), check_exact=True)


def test_thousands_separator_refused_with_a_hint(tmp_path):
    text = "x1_mass;T_K;sigma_mN_per_m;source\n0,1;1.298,15;62,5;synthetic\n"
    with pytest.raises(DataError, match=r"line 2, column 'T_K'.*thousands separator"):
        load_measured(_write(tmp_path, "k.csv", text))


def test_decimal_commas_in_a_comma_file_get_a_hint(tmp_path):
    text = "x1_mass,T_K,sigma_mN_per_m,source\n0,1,298,15,62,5,synthetic\n"
    with pytest.raises(DataError, match=r"line 2.*separate the columns with ';'"):
        load_measured(_write(tmp_path, "c.csv", text))


def test_latin1_file_is_refused_with_the_line(tmp_path):
    text = "x1_mass;T_C;sigma_mN_per_m;notes\n0,1;25;62,5;25 °C\n"
    with pytest.raises(DataError, match=r"line 2.*UTF-8"):
        load_measured(_write(tmp_path, "l.csv", text, "latin-1"))
