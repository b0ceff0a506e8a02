"""Write the notebooks of notebooks/ from the cell lists below (run: python notebooks/build_notebooks.py).

Every code cell is a library call (mixwet.run_deviations, mixwet.analysis.figures.*, ...); no
logic lives in a notebook. The test suite executes each notebook (tests/analysis/test_notebooks.py)
and checks that the committed files equal what this script writes.
"""

from __future__ import annotations

import sys
from pathlib import Path

import nbformat

HERE = Path(__file__).resolve().parent

SETUP = """\
import matplotlib

import mixwet
from mixwet.analysis import figures
from mixwet.analysis.summary import summarize

matplotlib.rcParams["figure.dpi"] = 80"""

COLUMNS = ('["percent", "gamma_lv_ideal_N_per_m", "gamma_lv_sim_N_per_m", "contact_angle_ideal_deg", '
           '"contact_angle_sim_deg", "diameter_ideal_m", "diameter_sim_m", "deviation_sim", "flag", "note"]')

SMOOTH = [
    ("md", """\
# Ideal against measured: water + methanol on smooth polycarbonate

This notebook builds the seed paper's figure set (Nilavarasi & Madhurima, *Novel method for
determination of contact angle of highly volatile liquids*) for a system where **published
measurements exist**: methanol + water surface tensions of Vázquez, Álvarez & Navaza (J. Chem. Eng.
Data 40 (1995) 611, Table 1), bundled as `vazquez1995-methanol-water`. Water + methanol is strongly
non-ideal, so it shows clearly what the seed's deviation analysis measures.

* **ideal** side: the seed's "Raoult's law": the mole-fraction line of the pure surface tensions
  and the mole-fraction line of the pure liquids' gamma_sl;
* **simulated** side: the measured gamma_lv, with gamma_sl from Neumann's equation of state on
  polycarbonate (gamma_sv from the catalogue);
* compositions are **mole fractions of methanol** (the basis is a parameter; every row carries it);
* drops of 9 uL (the seed's volume) *with* gravity (the seed neglected it; `gravity=0.0` below
  shows the difference). No measured drop diameters exist for this system, so the
  simulated-minus-measured figure says so instead of showing a curve."""),
    ("code", SETUP),
    ("code", 'run = mixwet.run_deviations("methanol-water", T=298.15, substrate="polycarbonate",\n'
             '                            measured="vazquez1995-methanol-water")\n'
             'print(summarize(run.table))'),
    ("code", f"run.table[{COLUMNS}]"),
    ("md", """\
## Surface tension: measured against Raoult's law (seed Fig. 8)
The measured tension falls far below the mole-fraction line: a few percent of methanol lowers
water's tension by tens of mN/m. This is the non-ideality the deviations below come from."""),
    ("code", "figures.fig_gamma_lv(run);"),
    ("md", """\
## Solid-liquid interfacial tension (seed Figs. 2 and 9)
gamma_sl from the equation of state with the measured gamma_lv, against the ideal line. Above
about 30 % methanol the measured tension is below gamma_sv of polycarbonate and the liquid
spreads (complete wetting): no drop, no finite diameter. The table's `note` column says so."""),
    ("code", "figures.fig_gamma_sl(run);"),
    ("md", """\
## Drop shapes across concentrations (seed Figs. 3 and 4)
Axisymmetric Young-Laplace profiles with gravity, stacked from the top: the drop flattens and
widens as methanol lowers the contact angle; spreading compositions are drawn as a film."""),
    ("code", "figures.fig_drop_profiles(run);"),
    ("md", """\
## Normalised diameter (seed Fig. 5) and deviation from the ideal case (seed Fig. 6)
Each diameter series is divided by its diameter at the lowest composition, pure water here
(parameter `normalise`, default `"first"`), where the ideal and the real liquid coincide; the
deviation is the difference of normalised diameters. For water + methanol the measured-tension
drop is wider than the ideal one at every mixture composition: the deviation is positive and
grows with methanol, with no sign change, so the anomaly flagger flags nothing here (the data
carry no uncertainty, so only the sign test applies)."""),
    ("code", "figures.fig_normalised_diameter(run);"),
    ("code", "figures.fig_deviation(run);"),
    ("md", """\
## Difference simulated - measured (seed Fig. 7)
This needs measured drop or pore diameters, which do not exist for this system. Given a CSV with
a `diameter_m` (or `diameter_mm`, `diameter_um`) column, `deviations(..., measured=...)` adds
the measured diameters, the contact angle and gamma_sl obtained from them by the solver's
inverse (the seed's method), and this difference."""),
    ("code", "figures.fig_difference(run);"),
    ("md", """\
## Total energy and total area (seed Fig. 9 / 15)
Total energy E = gamma_lv A_lv + (gamma_sl - gamma_sv) A_sl + gravity, and total area
A_lv + A_sl of the equilibrium drops; spreading points have no finite equilibrium and are left
out."""),
    ("code", "figures.fig_energy_area(run);"),
    ("md", """\
## Without gravity, as in the seed
The seed neglected gravity for its 9 uL drops; their Bond number is about 1, so the zero-gravity
spherical cap underestimates the diameter by about 2-3 % here (computed below). The deviation
pattern itself keeps its shape."""),
    ("code", 'run0 = mixwet.run_deviations("methanol-water", T=298.15, substrate="polycarbonate",\n'
             '                             measured="vazquez1995-methanol-water", gravity=0.0)\n'
             'run0.table[["percent", "tier_sim", "diameter_sim_m", "deviation_sim"]].assign(\n'
             '    diameter_with_gravity_m=run.table["diameter_sim_m"],\n'
             '    zero_g_relative_error=run0.table["diameter_sim_m"] / run.table["diameter_sim_m"] - 1)'),
    ("code", "figures.fig_deviation(run0);"),
]

METHANOL_ETHANOL = [
    ("md", """\
# The seed's system: methanol in ethanol on smooth polycarbonate, from measured data

The seed (Nilavarasi & Madhurima) measures pore diameters left by drops of methanol + ethanol on
polycarbonate, simulates the drops, and compares both with its **ideal case**: gamma_lv on the
mole-fraction line of the pure liquids' gamma_lv and gamma_sl on the mole-fraction line of the
pure liquids' gamma_sl. It reports sign changes of the deviation from ideal at 21 % and 40 %
methanol. This notebook runs that workflow with `mixwet.run_deviations`:

* the ideal line's pure ends come from the measured set (measured gamma_sl, else Young with a
  measured angle, else the footprint inverse of the measured pure-liquid diameter);
* the simulated side takes, per composition, the measurement closest to the wetting (the same
  order); compositions are methanol **mole** fractions on the seed's grid; 9 uL drops with
  gravity (Bo ~ 1.5).

No measured pore diameters of methanol + ethanol are available to mixwet, so the first part uses
a **SYNTHETIC** measured set made below from stated assumptions. The last part uses the real,
bundled methanol + ethanol surface tensions of Konobeev & Lyapin (1970)."""),
    ("code", SETUP + "\nimport numpy as np\nimport pandas as pd\n\nfrom mixwet.analysis.grids import seed_grid"),
    ("md", """\
## A SYNTHETIC measured set (made here, not data)
Assumptions, stated: pure-ethanol footprint 6.0 mm and pure-methanol footprint 6.6 mm (9 uL,
25 C); the mixtures' footprints are the ideal case's diameters times 1.01, except at 21 % and 40 %
where they are times 0.99 (a planted sign change of the deviation); standard uncertainty 0.02 mm;
`diameter_kind` pore. First the ideal diameters, from the two pure-liquid footprints alone:"""),
    ("code", 'x = seed_grid("smooth") / 100\n'
             'pure_ends = pd.DataFrame({"x1_mole": x, "T_K": 298.15,\n'
             '                          "diameter_m": np.where(x == 0, 6.0e-3, np.where(x == 1, 6.6e-3, np.nan)),\n'
             '                          "source": "SYNTHETIC pure-liquid footprints"})\n'
             'ideal = mixwet.run_deviations("methanol-ethanol", measured=pure_ends).table\n'
             'ideal[["percent", "gamma_sl_ideal_source", "contact_angle_ideal_deg", "diameter_ideal_m"]].head(3)'),
    ("code", 'planted = np.where(np.isin(np.round(100 * x), [21, 40]), -1.0, 1.0)\n'
             'planted[[0, -1]] = 0.0\n'
             'synthetic = pd.DataFrame({"x1_mole": x, "T_K": 298.15,\n'
             '                          "diameter_m": ideal["diameter_ideal_m"] * (1 + 0.01 * planted),\n'
             '                          "diameter_m_uncertainty": 2e-5, "diameter_kind": "pore",\n'
             '                          "source": "SYNTHETIC seed-like set (sign changes planted at 21 and 40 %)"})\n'
             'synthetic.head(3)'),
    ("md", """\
## The seed's workflow on the SYNTHETIC set
Each measured footprint becomes a contact angle and gamma_sl (the solver's inverse, with
gravity); the simulated drops are built from them, and the ideal line from the two pure ones.
Exactly the planted compositions, 21 % and 40 %, are flagged. The simulated drops have the
measured diameters **by construction** (they were made from them): their difference is zero up
to the solver tolerance, which the summary says instead of calling it agreement."""),
    ("code", 'run = mixwet.run_deviations("methanol-ethanol", measured=synthetic)\n'
             'print(summarize(run.table))'),
    ("code", "figures.fig_normalised_diameter(run);"),
    ("code", "figures.fig_deviation(run);"),
    ("md", """\
## Noise only: nothing is flagged
The same SYNTHETIC construction without planted changes: the ideal diameters plus Gaussian noise
of the stated 0.02 mm uncertainty (seeded). Neither the sign test nor the smooth-fit k-sigma test
flags anything."""),
    ("code", 'rng = np.random.default_rng(1)\n'
             'noise_only = synthetic.assign(diameter_m=ideal["diameter_ideal_m"]\n'
             '                             + np.r_[0, rng.normal(0, 2e-5, x.size - 2), 0],\n'
             '                             source="SYNTHETIC noise-only set")\n'
             'quiet = mixwet.run_deviations("methanol-ethanol", measured=noise_only)\n'
             'print(summarize(quiet.table))'),
    ("md", """\
## The seed's own route: zero-gravity footprints, drops with gravity
The seed read its footprints as zero-gravity spherical caps and neglected gravity. With
`footprint="cap"` the footprints are read that way and the drops simulated with gravity: the
simulated - measured difference is then the cost of neglecting gravity (`gravity_cost_rel`), about
5 % of the diameter for these 9 uL drops (Bo ~ 1.5). That cost grows from 4.7 % (pure ethanol) to
5.4 % (pure methanol), so on this route the measured pure methanol lies 0.7 % below the ideal
line's end simulated with gravity and 100 % is flagged too: an artefact of reading footprints
without gravity, which is why the default (`footprint="consistent"`) reads them with it."""),
    ("code", 'seed_route = mixwet.run_deviations("methanol-ethanol", measured=synthetic, footprint="cap")\n'
             'seed_route.table[["percent", "bond_number_sim", "contact_angle_footprint_deg",\n'
             '                  "difference_rel", "gravity_cost_rel", "flag"]].iloc[[0, 8, 14, 20]]'),
    ("md", """\
## The real methanol + ethanol surface tensions (Konobeev & Lyapin 1970)
Bundled as `konobeev1970-methanol-ethanol` (293.15 and 313.15 K, standard uncertainty 0.3 mN/m,
via NIST mds2-2962). **The table is flat within its uncertainty**: every measured value lies
within 0.3 mN/m of the line between the pure liquids. So gamma_lv alone cannot produce the
seed's sign changes at 21 % and 40 %: they must come from measured wetting data (angles,
gamma_sl or diameters). On polycarbonate the equation of state gives complete wetting for these
tensions at every composition (no finite drop), so the drops below are on PTFE, where the angles
are finite; the bundled uncertainty drives the smooth-fit k-sigma test. The simulated deviations
of about +-0.2 % follow the table's 0.1 mN/m rounding and lie inside the propagated uncertainty,
so nothing is flagged."""),
    ("code", 'kon = mixwet.run_deviations("methanol-ethanol", T=293.15, substrate="ptfe",\n'
             '                            measured="konobeev1970-methanol-ethanol")\n'
             'print(summarize(kon.table))'),
    ("code", "figures.fig_gamma_lv(kon);"),
    ("code", 'kon.table[["percent", "gamma_lv_ideal_N_per_m", "gamma_lv_sim_N_per_m",\n'
             '           "gamma_lv_sim_uncertainty_N_per_m", "gamma_lv_excess_N_per_m", "deviation_sim", "flag"]]'),
    ("md", """\
## Your measurements
A CSV with the composition and its basis, the temperature and any of surface tension, contact
angle, gamma_sl or drop/pore diameter (with `_uncertainty` columns) enters as `measured=`, or
on the command line
`mixwet deviations --system methanol-ethanol --substrate polycarbonate --measured my.csv --out results/`
(`--footprint cap` for the seed's zero-gravity reading). Give the pure liquids' rows (x1 = 0 and
1): they are the ideal line's ends. The loader's format:"""),
    ("code", "import mixwet.io.measured\n\nprint(mixwet.io.measured.__doc__)"),
]

EVAPORATION = [
    ("md", """\
# Evaporation: composition drift of a drop, and sweeps at scale

These liquids are highly volatile: a drop loses its more volatile component first and its
composition drifts while it is measured. Rayleigh's equation dx/d ln(n) = y(x) - x, with the
vapour composition y from the relative volatility of the property layer (Raoult or UNIFAC), gives
the drift against the evaporated fraction (isothermal, well-mixed drop, vapour removed)."""),
    ("code", SETUP.replace("from mixwet.analysis.summary import summarize\n", "")),
    ("code", 'drift = mixwet.rayleigh_drift("methanol-ethanol", 0.2, 298.15,\n'
             '                              [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9], model="unifac")\n'
             'drift'),
    ("code", "figures.fig_evaporation(drift);"),
    ("md", """\
Methanol is about 2.1 times as volatile as ethanol at 25 C (UNIFAC): a drop of 20 % methanol
that has lost half its moles holds about 11 % methanol. For methanol + water the drift also changes the wetting: as
methanol leaves, the tension rises, the contact angle grows and the drop narrows (no
contact-line pinning assumed)."""),
    ("code", 'drop = mixwet.evaporating_drop("methanol-water", 0.2, 298.15, "polycarbonate", 9e-9,\n'
             '                                [0, 0.2, 0.4, 0.6, 0.8], vle_model="unifac")\n'
             'drop[["evaporated_fraction", "x1_mole", "volume_m3", "surface_tension_N_per_m",\n'
             '      "contact_angle_deg", "base_diameter_m", "diameter_ratio", "tier"]]'),
    ("code", "figures.fig_evaporation(drop);"),
    ("md", """\
## Sweeps over compositions x temperatures x volumes x substrates
`mixwet.sweep` runs locally in parallel by default (a process pool), serially with
`scheduler="serial"`, and on a Dask cluster given its address (`scheduler="tcp://host:8786"`,
or a `dask.distributed.Client`); the three give identical tables (tested against a LocalCluster).
Points that do not converge are rows with `converged=False` and the reason."""),
    ("code", 'sw = mixwet.sweep("methanol-water", [0.0, 0.1, 0.2], [293.15, 303.15], [1e-9, 9e-9],\n'
             '                  ["polycarbonate", "ptfe"], scheduler="serial")\n'
             'sw[["substrate", "volume_m3", "T_K", "x1", "young_contact_angle_deg", "bond_number",\n'
             '    "base_diameter_m", "tier", "converged"]]'),
]


GROOVED = [
    ("md", """\
# Grooved ("constrained") polycarbonate: drops on the grooves of a CD

The seed's second half repeats the analysis on microgrooved polycarbonate. Here the substrate is
the catalogue's `grooved-polycarbonate` (CD-R pregroove: pitch 1.6 um, depth 200 nm, rectangular
ridges; see `data/substrates.csv` for the sources). A millimetre drop on micrometre grooves is not
axisymmetric: it stretches along the grooves, so its footprint has two diameters, along
(`parallel`) and across (`perpendicular`) the grooves. The mesh tier solves it with its effective
anisotropic model (Wenzel factor along the grooves, pinning at groove edges across them), so each
drop costs about a second, not milliseconds; the solver tolerance on grooves is 1e-2.

Measured wetting drives both sides, as on smooth surfaces: each measured footprint (both
diameters) goes through the groove-aware inverse, which fits one Young angle of the groove
material to both, and the ideal line's ends come from the pure liquids' footprints. Without
measured wetting, for methanol + ethanol on polycarbonate the equation of state gives complete
wetting at every composition (see the smooth notebook), so there is nothing to mesh:"""),
    ("code", SETUP + "\nfrom mixwet.analysis.synthetic import synthetic_grooved_measured"),
    ("code", 'me = mixwet.run_deviations("methanol-ethanol", T=298.15, substrate="polycarbonate",\n'
             '                           surface="grooved")\n'
             'print(summarize(me.table))'),
    ("md", """\
## A SYNTHETIC grooved measured set (made here, not data)
No measured footprints of methanol + ethanol on grooved polycarbonate are available to mixwet, so
this set is **SYNTHETIC**, made by the forward model from these stated assumptions
(`mixwet.analysis.synthetic`):

* Young angles of the groove material: 46 deg for pure ethanol, 41 deg for pure methanol; the
  mixtures' angles follow the seed's ideal case (gamma_sl on the mole-fraction line between the
  pure liquids' gamma_sl) plus 1 deg, **minus** 1 deg at 21 % (a planted sign change of the
  deviation from ideal);
* the footprints are the forward model's at those angles (9 uL, gravity, 25 C, the non-ideal
  gamma_lv); every angle stays in the model's as-deposited regime (below ~51 deg), where a solve
  takes about a second;
* 40 % is given a measured contact angle of 30 deg instead of a footprint: with the grooves'
  roughness r = 1.25, r cos theta_Y = 1.08 >= 1, so the grooves wick the liquid (no drop).

Six compositions keep this notebook quick; the seed's full grooved grid is timed by
`benchmarks/grooved_deviations_timing.py`."""),
    ("code", 'synthetic = synthetic_grooved_measured("methanol-ethanol", [0, 10, 21, 30, 40, 100],\n'
             '                                       planted=[21], wicking=[40])\n'
             'synthetic[["x1_mole", "diameter_parallel_m", "diameter_perpendicular_m", "contact_angle_deg",\n'
             '           "theta_young_assumed_deg", "planted_sign"]]'),
    ("md", """\
## The seed's workflow on the SYNTHETIC set
The inverse recovers each assumed angle within its error bound; the simulated drops are built
from those angles (so they have the measured footprints by construction, and the
simulated - measured differences are not tested), the ideal line from the two pure ones. The
parallel, perpendicular and aspect-ratio deviations change sign exactly at the planted 21 %,
and only 21 % is flagged. The wicking composition is a row with `regime` = `wicks`: a result of
the groove model, not a failure. A sign change at a row next to a change of the model's regime
(column `regime_change`) is reported in `regime_note` and not flagged unless asked
(`flag_regime_changes=True`, or `--flag-regime-changes` on the command line)."""),
    ("code", 'run = mixwet.run_deviations("methanol-ethanol", measured=synthetic.drop(\n'
             '    columns=["theta_young_assumed_deg", "planted_sign"]), substrate="polycarbonate", surface="grooved")\n'
             'print(summarize(run.table))'),
    ("code", 'run.table[["percent", "contact_angle_footprint_deg", "contact_angle_footprint_error_deg", "regime",\n'
             '           "regime_change", "deviation_parallel_measured", "deviation_perpendicular_measured",\n'
             '           "deviation_aspect_ratio_measured", "flag"]].assign(\n'
             '    assumed_deg=synthetic["theta_young_assumed_deg"].where(synthetic["contact_angle_deg"].isna()))'),
    ("code", "figures.fig_deviation(run);"),
    ("md", """\
## Your measurements on grooves
A CSV with the composition and its basis, the temperature and the footprint's two extents,
`diameter_parallel_mm` and `diameter_perpendicular_mm` (or `_m`, `_um`; either or both; with
`_uncertainty` columns in the same unit), enters as `measured=` with `surface="grooved"`, or
`mixwet deviations --system methanol-ethanol --surface grooved --measured my.csv --out results/`.
One plain `diameter_mm` is refused on grooves (it does not say which extent it is), and
parallel/perpendicular diameters are refused on a smooth surface.

## The forward model with the bundled data: water + methanol on the grooves (Vazquez 1995)
The water-rich compositions, where drops are finite: four of the measured compositions up to 16
mole % methanol (each Gibbs-pinned drop costs 6-25 s here, so only four), with the measured
surface tensions and gamma_sl from the equation of state. The simulated drops change regime
between 5.9 and 12.3 %, from Gibbs-pinned across the grooves to the as-deposited width, so those
rows are `regime_change` rows. Points the mesh tier cannot solve, or solves short of its
tolerance, are listed in the summary and the `note` column with the reason; they are not
replaced by numbers."""),
    ("code", 'bundled = mixwet.run_deviations("methanol-water", [0.0, 0.059, 0.123, 0.158], 298.15,\n'
             '                                substrate="polycarbonate", surface="grooved",\n'
             '                                measured="vazquez1995-methanol-water", tol=1e-2)\n'
             'print(summarize(bundled.table))'),
    ("code", 'bundled.table[["percent", "contact_angle_ideal_deg", "contact_angle_sim_deg", "diameter_ideal_m",\n'
             '               "diameter_sim_m", "regime", "regime_change", "deviation_parallel_sim", "deviation_aspect_ratio_sim", "note"]]'),
    ("md", """\
## Drop shapes on the grooves (3-D, seed Figs. 10 and 11)
Each panel is the finest mesh of one drop; the grooves run along x."""),
    ("code", "figures.fig_drop_profiles(bundled);"),
    ("md", """\
## gamma_sl, normalised diameter, deviation from ideal, energy and area (seed Figs. 9, 12, 13, 15)
Same definitions as on the smooth surface; `base_diameter` is the mean of the extents parallel and
perpendicular to the grooves."""),
    ("code", "figures.fig_gamma_sl(bundled);"),
    ("code", "figures.fig_normalised_diameter(bundled);"),
    ("code", "figures.fig_deviation(bundled);"),
    ("code", "figures.fig_energy_area(bundled);"),
]

NOTEBOOKS = {
    "01_smooth_water_methanol.ipynb": SMOOTH,
    "02_methanol_ethanol_smooth.ipynb": METHANOL_ETHANOL,
    "03_evaporation_and_sweeps.ipynb": EVAPORATION,
    "04_grooved.ipynb": GROOVED,
}


def build(name: str) -> nbformat.NotebookNode:
    """The notebook ``name`` as a NotebookNode (no outputs)."""
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.metadata["language_info"] = {"name": "python"}
    cells = []
    for i, (kind, src) in enumerate(NOTEBOOKS[name]):
        cell = nbformat.v4.new_markdown_cell(src) if kind == "md" else nbformat.v4.new_code_cell(src)
        cell["id"] = f"c{i:02d}"
        cells.append(cell)
    nb.cells = cells
    return nb


def main(argv=None) -> int:
    for name in NOTEBOOKS:
        nbformat.write(build(name), HERE / name)
        print(f"wrote notebooks/{name}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
