"""``mixwet deviations``: ideal-vs-measured diameters over a composition sweep, with figures.

Every solved drop goes, as it completes, to the checkpoint store
``<out>/deviations.checkpoint.sqlite``; rerunning the same command solves only what is missing
(``--fresh`` solves everything again). SIGTERM is handled like Ctrl-C."""

from __future__ import annotations

import math
import os
import sys
import time

HELP = "ideal-vs-measured drop diameters over a composition sweep: table, figures, flagged points"


def add_parser(subparsers):
    p = subparsers.add_parser(
        "deviations", help=HELP, description=HELP + ". Without --measured it uses the bundled "
        "measured set of the system if there is one at --T (methanol-water, ethanol-water: "
        "Vazquez et al. 1995; methanol-ethanol: Konobeev & Lyapin 1970 at 293.15 and 313.15 K), "
        "otherwise the non-ideal model (--model).")
    p.add_argument("--system", default="methanol-water",
                   help="binary mixture, first-named component is the concentration "
                        "(default methanol-water; e.g. methanol-ethanol)")
    p.add_argument("--substrate", default="polycarbonate", help="catalogue substrate (default polycarbonate)")
    p.add_argument("--surface", default="smooth", choices=["smooth", "grooved"],
                   help="smooth, or grooved (uses grooved-<substrate> and the mesh tier)")
    p.add_argument("--measured", default=None,
                   help="CSV of measurements (sigma, contact angle, gamma_sl and/or diameters, "
                        "composition with its basis) or a bundled set name; 'none' for the "
                        "model only (default: the bundled set of the system, if any). With "
                        "--surface grooved the footprints are diameter_parallel_mm and/or "
                        "diameter_perpendicular_mm (or _m, _um; with _uncertainty columns)")
    p.add_argument("--T", default="298.15", help="temperature [K] (default 298.15)")
    p.add_argument("--volume", default="9uL", help="drop volume, SI or with unit (default 9uL)")
    p.add_argument("--basis", default="mole", help="composition basis: mole, mass or volume (default mole)")
    p.add_argument("--concentrations", default=None,
                   help="percent of the first component: list '12,14,21' or range 'start:stop:step' "
                        "(default: the seed's grid for the surface, or the measured compositions)")
    p.add_argument("--model", default="butler", help="non-ideal sigma model where nothing is measured (default butler)")
    p.add_argument("--ideal-model", default="ideal", help="reference model (default ideal: Raoult line)")
    p.add_argument("--eos", default="neumann", help="gamma_sl equation of state (default neumann)")
    p.add_argument("--ideal-eos", default="ideal", help="gamma_sl rule of the ideal side (default ideal line)")
    p.add_argument("--footprint", default="consistent", choices=["consistent", "cap"],
                   help="measured diameters -> contact angles with the run's gravity (default), "
                        "or through the zero-gravity cap as the seed did (then simulated with gravity)")
    p.add_argument("--gravity", default="9.80665", help="[m/s^2]; 0 for the seed's zero-gravity drops")
    p.add_argument("--normalise", default="first",
                   help="first (default: by the diameter at the lowest composition), max, mean, "
                        "last, none, or a diameter [m]")
    p.add_argument("--k", type=float, default=3.0, help="anomaly threshold [standard deviations]")
    p.add_argument("--flag-regime-changes", action="store_true",
                   help="grooved: also flag sign changes at rows at a change of the groove "
                        "model's regime (column regime_change; default: reported in "
                        "regime_note, not flagged)")
    p.add_argument("--method", default="auto", help="solver tier: auto, cap, axisym, mesh")
    p.add_argument("--tol", type=float, default=None,
                   help="solver tolerance, relative (default 1e-6 smooth, 1e-2 grooved)")
    p.add_argument("--scheduler", default="auto",
                   help="auto (default: a local process pool on grooved surfaces, serial on "
                        "smooth ones), serial, local (process pool) or a Dask address "
                        "tcp://host:port")
    p.add_argument("--workers", type=int, default=None, help="local workers")
    p.add_argument("--out", default="results", help="output folder (default results/)")
    p.add_argument("--formats", default="png,svg", help="figure formats (default png,svg)")
    p.add_argument("--no-figures", action="store_true", help="write the table and summary only")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--fresh", action="store_true", help="ignore the checkpoint store "
                   "<out>/deviations.checkpoint.sqlite and solve every drop again")
    p.set_defaults(func=run)
    return p


def parse_percent_list(text: str):
    """'12,14,21' or '0:100:10' (stop included) -> fractions [-]."""
    import numpy as np

    from ..errors import InputError

    s = text.strip()
    try:
        if ":" in s:
            a, b, c = (float(v) for v in s.split(":"))
            if not all(math.isfinite(v) for v in (a, b, c)) or c <= 0 or b < a:
                raise ValueError
            if (b - a) / c >= 1e6:   # a typo in the step, not a grid (and memory for 1e6+ drops)
                raise InputError("--concentrations", text, "a range of fewer than 1000000 points")
            vals = np.arange(a, b + c / 2, c)
        else:
            items = s.split(",")
            if any(not v.strip() for v in items):
                raise ValueError
            vals = np.array([float(v) for v in items])
            if not np.all(np.isfinite(vals)):
                raise ValueError
    except InputError:
        raise
    except ValueError:
        raise InputError("--concentrations", text, "percent list '12,14,21' or range "
                         "'start:stop:step' with step > 0 (finite numbers)") from None
    return np.round(vals, 10) / 100.0


def run(args) -> int:
    from .._validate import in_range, output_path
    from ..analysis.deviations import run_deviations
    from ..analysis.summary import summarize
    from ..units import parse_quantity, parse_volume

    t0 = time.perf_counter()
    # every numeric option is parsed here and named as the user wrote it; ranges the library
    # checks too, but before any drop is solved and with the option's name in the message
    T = parse_quantity(args.T, "--T", kind="temperature")
    volume = parse_volume(args.volume, "--volume")
    gravity = parse_quantity(args.gravity, "--gravity", kind="acceleration")
    in_range("--gravity", gravity, 0.0, None, unit="m/s^2")
    in_range("--k", args.k, 0.0, None, lo_open=True, unit="standard deviations")
    if args.tol is not None:
        in_range("--tol", args.tol, 0.0, 1.0, lo_open=True, hi_open=True)
    if args.workers is not None:
        in_range("--workers", args.workers, 1, None)
    normalise = args.normalise
    try:
        normalise = float(normalise)
    except ValueError:
        pass
    else:
        in_range("--normalise", normalise, 0.0, None, lo_open=True, unit="m")
    conc = parse_percent_list(args.concentrations) if args.concentrations else None
    out = writable_folder("--out", output_path("--out", args.out, folder=True))
    measured = args.measured
    if measured is None:
        measured = _bundled_at(args.system, T)
    elif measured.lower() == "none":
        measured = None
    if not args.no_figures:
        from ..io.render import check_image_format

        formats = [check_image_format("--formats", f) for f in args.formats.split(",") if f.strip()]
    import signal
    import warnings

    from ..errors import MixwetWarning

    def terminate(signum, frame):  # SIGTERM like Ctrl-C: the checkpoint keeps the solved drops
        raise KeyboardInterrupt

    old_term = signal.signal(signal.SIGTERM, terminate)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", MixwetWarning)
            run_ = run_deviations(
                args.system, conc, T, args.substrate, volume, measured,
                surface=args.surface, basis=args.basis, models=(args.ideal_model, args.model),
                eos=args.eos, ideal_eos=args.ideal_eos, footprint=args.footprint,
                method=args.method, tol=args.tol,
                gravity=gravity, normalise=normalise, k=args.k, scheduler=args.scheduler,
                workers=args.workers, progress=not args.quiet,
                checkpoint=out / "deviations.checkpoint.sqlite", fresh=args.fresh,
                flag_regime_changes=args.flag_regime_changes)
    finally:
        signal.signal(signal.SIGTERM, old_term)
    seen = []
    for w in caught:  # one line per distinct warning, not a source listing per point
        msg = str(w.message).splitlines()[0]
        if msg not in seen:
            seen.append(msg)
            print(f"warning: {msg}", file=sys.stderr)
    tab = run_.table
    written = [out / "deviations.csv", out / "deviations.parquet"]
    tab.to_csv(written[0], index=False)
    tab.to_parquet(written[1], index=False)
    if not args.no_figures:
        import matplotlib

        matplotlib.use("Agg")
        from ..analysis.figures import save_figures
        from ..analysis.sweep import SERIAL

        # the figures drawn by as many processes as the drops, unless one was asked for
        serial = str(args.scheduler).lower() in SERIAL
        written += save_figures(run_, out, formats=formats,
                                workers=1 if serial else (args.workers or os.cpu_count() or 1))
    text = summarize(tab)
    (out / "summary.txt").write_text(text + "\n")
    written.append(out / "summary.txt")
    print(text)
    print(f"wrote {len(written)} files to {out}/ in {time.perf_counter() - t0:.1f} s "
          f"(table: deviations.csv, deviations.parquet; summary.txt"
          + ("" if args.no_figures else f"; {len(written) - 3} figures") + ")")
    sys.stdout.flush()
    return 0 if run_.meta["n_unconverged"] == 0 else 1



def writable_folder(name: str, out):
    """Create ``out`` and check a file can be written in it, before anything is solved; an
    InputError naming the option otherwise."""
    import tempfile

    from ..errors import InputError

    try:
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=out, prefix=".mixwet-write-check-"):
            pass
    except OSError as e:
        raise InputError(name, str(out), "a folder that can be created and written",
                         e.strerror or str(e)) from None
    return out


def _bundled_at(system: str, T: float):
    """The bundled measured set of ``system`` if it has rows at ``T`` (within 0.05 K); else
    None, with a note on stderr naming the set's temperatures."""
    import numpy as np

    from ..analysis.deviations import bundled_measured_for
    from ..io.measured import load_measured

    name = bundled_measured_for(system)
    if name is None:
        return None
    temps = np.unique(np.round(load_measured(name)["T_K"].to_numpy(dtype=float), 2))
    if np.any(np.abs(temps - T) <= 0.05):
        return name
    print(f"note: the bundled set {name} has no data at {T:g} K (it has "
          f"{', '.join(f'{v:g}' for v in temps)} K); using the model (--model). Pass --T "
          f"{temps[0]:g} to use it.", file=sys.stderr)
    return None
