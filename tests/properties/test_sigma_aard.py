"""AARD of every mixture sigma model against every bundled measured set, and the README table.

The measured sets (data/measured/, read with mixwet.load_measured):

* vazquez1995-methanol-water: Vazquez, Alvarez, Navaza, J. Chem. Eng. Data 40 (1995) 611,
  Table 1, 293.15 / 298.15 / 303.15 K, 14 compositions each;
* vazquez1995-ethanol-water: the same paper via NIST mds2-2962 (TRC), 293.15-323.15 K,
  7 temperatures x 14 compositions = 98 points;
* konobeev1970-methanol-ethanol: Konobeev & Lyapin, Zh. Prikl. Khim. 43 (1970) 803, via NIST
  mds2-2962, 293.15 and 313.15 K, 13 compositions each, u = 0.3 mN/m.

Every model uses the pure-component correlations of mixwet.properties.pure for the pure sigma
(not the measured pure ends), so the AARD includes the correlations' own error at x = 0 and 1.
``fit`` is the Connors-Wright fit with T-linear coefficients to the same set (its own data).

Run as a script to print the README tables: ``python tests/properties/test_sigma_aard.py``.
"""

import functools
import re
from pathlib import Path

import numpy as np
import pytest

from mixwet.io.measured import load_measured
from mixwet.properties.butler import butler_sigma
from mixwet.properties.mixing import MODELS, mixture_sigma

README = Path(__file__).resolve().parents[2] / "README.md"

# (system, bundled set, label in the README table)
SETS = [("methanol-water", "vazquez1995-methanol-water", "methanol + water (Vázquez 1995)"),
        ("ethanol-water", "vazquez1995-ethanol-water", "ethanol + water (Vázquez 1995)"),
        ("methanol-ethanol", "konobeev1970-methanol-ethanol", "methanol + ethanol (Konobeev 1970)")]

# Butler variants reported in the README's second table: (label, beta, f)
BUTLER_VARIANTS = [("β = 0 (default), f = 1.091", 0.0, 1.091),
                   ("β = 0.15, f = 1.091", 0.15, 1.091),
                   ("β = 0.25, f = 1.091", 0.25, 1.091),
                   ("β = 0.5, f = 1.091", 0.5, 1.091),
                   ("β = 0.75, f = 1.091", 0.75, 1.091),
                   ("β = 1 (Sprow–Prausnitz), f = 1.091", 1.0, 1.091),
                   ("β = 0, f = 1 (cube-face area)", 0.0, 1.0),
                   # the best max-AARD pair on a grid f = 0.85..1.05 (0.01), beta = 0..0.3 (0.025):
                   # a two-parameter fit to these very data, shown for scale, not adopted
                   ("β = 0.025, f = 0.91 (both fitted to these data, not adopted)", 0.025, 0.91)]


@functools.cache
def measured(name):
    df = load_measured(name, basis="mole")
    return (df["x1"].to_numpy(dtype=float), df["T_K"].to_numpy(dtype=float),
            df["sigma_N_per_m"].to_numpy(dtype=float),
            df["sigma_N_per_m_uncertainty"].to_numpy(dtype=float)
            if "sigma_N_per_m_uncertainty" in df else None)


def aard(pred, meas):
    return 100.0 * float(np.mean(np.abs(pred / meas - 1.0)))


@functools.cache
def model_table():
    """Rows (label, T or 'all', n, {model: AARD %}) for every set, temperature and model."""
    rows = []
    for system, name, label in SETS:
        x, T, s, _ = measured(name)
        pred = {m: mixture_sigma(system, x, T, model=m) for m in MODELS}
        groups = [(f"{t:.2f}", np.isclose(T, t)) for t in sorted(set(T))] + [("all", np.ones_like(x, bool))]
        for key, m in groups:
            rows.append((label, key, int(m.sum()), {k: aard(v[m], s[m]) for k, v in pred.items()}))
    return rows


@functools.cache
def butler_table():
    """Rows (variant label, [AARD % per set over all its points])."""
    out = []
    for label, beta, f in BUTLER_VARIANTS:
        vals = []
        for system, name, _ in SETS:
            x, T, s, _ = measured(name)
            p = butler_sigma(tuple(system.split("-")), np.stack([x, 1 - x], -1), T, beta=beta, f=f)
            vals.append(aard(p, s))
        out.append((label, vals))
    return out


def markdown():
    lines = ["| system (data) | T [K] | points | " + " | ".join(MODELS) + " |",
             "|---|---|---|" + "---|" * len(MODELS)]
    for label, key, n, a in model_table():
        lines.append(f"| {label} | {key} | {n} | " + " | ".join(f"{a[m]:.2f} %" for m in MODELS) + " |")
    lines += ["", "| Butler variant | " + " | ".join(s[2] for s in SETS) + " |", "|---|---|---|---|"]
    for label, vals in butler_table():
        lines.append(f"| {label} | " + " | ".join(f"{v:.2f} %" for v in vals) + " |")
    return "\n".join(lines)


def _readme_rows():
    """README table rows with a % figure, as lists of their cells (without the outer bars)."""
    rows = []
    for line in README.read_text(encoding="utf-8").splitlines():
        if line.startswith("|") and "%" in line:
            rows.append([c.strip() for c in line.strip().strip("|").split("|")])
    return rows


def _pct(cell):
    m = re.fullmatch(r"(-?\d+\.\d+) %", cell)
    assert m, f"not a percentage: {cell!r}"
    return float(m.group(1))


def test_readme_model_table_matches_computation():
    # README "Mixture σ models" AARD table = this computation, to its printed 2 decimals
    rows = {(r[0], r[1]): r[2:] for r in _readme_rows() if len(r) == 3 + len(MODELS)}
    for label, key, n, a in model_table():
        assert (label, key) in rows, f"README lacks the row {label} | {key}"
        cells = rows[(label, key)]
        assert int(cells[0]) == n
        np.testing.assert_allclose([_pct(c) for c in cells[1:]], [a[m] for m in MODELS],
                                   atol=0.0051, err_msg=f"{label} | {key}")


def test_readme_butler_variant_table_matches_computation():
    rows = {r[0]: r[1:] for r in _readme_rows() if len(r) == 1 + len(SETS)}
    for label, vals in butler_table():
        assert label in rows, f"README lacks the Butler row {label}"
        np.testing.assert_allclose([_pct(c) for c in rows[label]], vals, atol=0.0051, err_msg=label)


def _row(label_prefix, key):
    return next(a for label, k, n, a in model_table() if label.startswith(label_prefix) and k == key)


def test_butler_not_worse_than_ideal_where_the_data_are_ideal():
    # issue 10: methanol + ethanol is flat within u = 0.3 mN/m (Konobeev); Butler must not be
    # worse than the ideal line there, over all points and at each measured temperature
    # within the data's resolution (0.1 mN/m printed digits, 0.45 % of 22 mN/m)
    allr = _row("methanol + ethanol", "all")
    assert allr["butler"] <= allr["ideal"]
    for t in ("293.15", "313.15"):
        r = _row("methanol + ethanol", t)
        assert r["butler"] <= r["ideal"] + 0.45
    # and Butler stays on the ideal line within the measurement uncertainty at every point
    x, T, s, u = measured("konobeev1970-methanol-ethanol")
    b = mixture_sigma("methanol-ethanol", x, T, model="butler")
    i = mixture_sigma("methanol-ethanol", x, T, model="ideal")
    assert np.all(np.abs(b - i) < u)


def test_butler_accuracy_on_the_aqueous_sets():
    # Achieved with the default (beta = 0, f = 1.091): 3.21 % and 3.82 % over all points (the
    # README table). The goal of <= 3 % on every binary is NOT met on these two; the
    # bars below are the achieved level plus 0.1 %, a regression guard, not a target.
    # Previous model (residual-only beta = 0.75, commit be343ff): 4.52 % and 7.44 %.
    assert _row("methanol + water", "all")["butler"] <= 3.31
    assert _row("ethanol + water", "all")["butler"] <= 3.92
    assert _row("methanol + water", "298.15")["butler"] <= 5.0      # issue 2's bar


def test_butler_beats_the_other_predictive_rules_everywhere():
    # ideal, wsd and diguilio-teja are tens of % off on the aqueous sets; Butler is the
    # predictive model to use there
    for label, _key, _n, a in model_table():
        if "water" in label:
            assert a["butler"] < min(a["ideal"], a["wsd"], a["diguilio-teja"]) / 3


def test_readme_states_the_remaining_s_shaped_error():
    # README: the default Butler is too low below x = 0.1 and too high at x = 0.3-0.7 on both
    # aqueous sets; worst signed deviations as printed there (2 decimals)
    text = README.read_text(encoding="utf-8")
    for system, name, _ in SETS[:2]:
        x, T, s, _ = measured(name)
        e = 100.0 * (mixture_sigma(system, x, T, model="butler") / s - 1.0)
        lo, mid = e[(x > 0) & (x < 0.1)], e[(x > 0.3) & (x < 0.7)]
        assert lo.max() < 0.0 and mid.min() > 0.0              # the S shape, on every point
        assert f"−{-lo.min():.2f} %" in text and f"+{mid.max():.2f} %" in text


@pytest.mark.parametrize("system,name,label", SETS)
def test_fit_is_the_per_data_set_model(system, name, label):
    # fit_sigma's T-linear Connors-Wright fit reproduces its own set within 0.5 % at every T
    # (2 temperatures for Konobeev, 3 and 7 for Vazquez)
    for lab, key, _n, a in model_table():
        if lab == label:
            assert a["fit"] <= 0.5, (lab, key, a["fit"])


if __name__ == "__main__":
    print(markdown())
