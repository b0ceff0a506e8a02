"""``mixwet sweep``: equilibrium drops over compositions x temperatures x volumes x substrates,
serially, in parallel on this machine (default) or on a Dask cluster.

Every solved point goes, as it completes, to the checkpoint store ``<out>.checkpoint.sqlite``
next to the output; rerunning the same command solves only what is missing (``--fresh``
solves everything again). The output table is written at the end, all at once (a temporary
file renamed over it), and streamed from the store a few thousand rows at a time (CSV).
SIGTERM is handled like Ctrl-C: the run stops, the store keeps what was solved.
"""

from __future__ import annotations

import math
import time

# a range longer than this is a typo in the step, not a sweep (and would exhaust memory)
MAX_POINTS = 1_000_000

HELP = "drop sweep over compositions x temperatures x volumes x substrates (local or Dask)"


def add_parser(subparsers):
    p = subparsers.add_parser("sweep", help=HELP, description=HELP + ".")
    p.add_argument("--system", required=True, help="binary mixture, e.g. methanol-ethanol")
    p.add_argument("--x", required=True, help="fractions of the first component: list or start:stop:step")
    p.add_argument("--T", default="298.15", help="temperatures [K]: list or start:stop:step")
    p.add_argument("--volume", default="9uL", help="volumes, comma-separated, SI or with unit")
    p.add_argument("--substrate", default="polycarbonate", help="catalogue names, comma-separated")
    p.add_argument("--basis", default="mole", help="composition basis (default mole)")
    p.add_argument("--model", default="ideal", help="mixture sigma model (default ideal)")
    p.add_argument("--eos", default="neumann", help="gamma_sl equation of state (default neumann)")
    p.add_argument("--method", default="auto", help="solver tier")
    p.add_argument("--tol", type=float, default=1e-6, help="solver tolerance")
    p.add_argument("--scheduler", default="local",
                   help="local (process pool, default), serial, threads, or a Dask address tcp://host:port")
    p.add_argument("--workers", type=int, default=None, help="local workers (default: CPUs)")
    p.add_argument("--out", required=True, help="output table (.csv or .parquet); the checkpoint "
                   "store <out>.checkpoint.sqlite goes next to it")
    p.add_argument("--fresh", action="store_true",
                   help="ignore the checkpoint store and solve every point again")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)
    return p


def _numbers(text: str, name: str):
    import numpy as np

    from ..errors import InputError

    valid = "a list 'a,b,c' or a range 'start:stop:step' with step > 0 (finite numbers)"
    try:
        if ":" in text:
            a, b, c = (float(v) for v in text.split(":"))
            if not all(math.isfinite(v) for v in (a, b, c)) or c <= 0 or b < a:
                raise ValueError
            if (b - a) / c >= MAX_POINTS:
                raise InputError(name, text, f"a range of fewer than {MAX_POINTS} points")
            return np.round(np.arange(a, b + c / 2, c), 12)
        vals = text.split(",")
        if any(not v.strip() for v in vals):
            raise ValueError
        arr = np.array([float(v) for v in vals])
        if not np.all(np.isfinite(arr)):
            raise ValueError
        return arr
    except InputError:
        raise
    except ValueError:
        raise InputError(name, text, valid) from None


def checkpoint_path(out):
    """The checkpoint store of the output table ``out``: ``<out>.checkpoint.sqlite``."""
    from pathlib import Path

    out = Path(out)
    return out.with_name(out.name + ".checkpoint.sqlite")


def run(args) -> int:
    import signal
    import sys
    import warnings

    from .._validate import in_range
    from ..analysis.checkpoint import atomic_write, writable_file
    from ..analysis.sweep import sweep_store
    from ..errors import InputError, MixwetWarning
    from ..units import parse_volume

    t0 = time.perf_counter()
    vols = [parse_volume(v.strip(), "--volume") for v in args.volume.split(",") if v.strip()]
    subs = [s.strip() for s in args.substrate.split(",") if s.strip()]
    if not args.out.lower().endswith((".csv", ".parquet")):
        raise InputError("--out", args.out, "a file name ending in .csv or .parquet")
    xs, Ts = _numbers(args.x, "--x"), _numbers(args.T, "--T")
    # the option names, not the library's parameter names, in the messages
    in_range("--T", Ts, 0.0, None, lo_open=True, unit="K")
    in_range("--tol", args.tol, 0.0, 1.0, lo_open=True, hi_open=True)
    if args.workers is not None:
        in_range("--workers", args.workers, 1, None)
    out = writable_file("--out", args.out)   # before the sweep runs, not after
    store = checkpoint_path(out)

    def one_line(message, category, filename, lineno, file=None, line=None):
        print(f"warning: {message}", file=sys.stderr)

    def terminate(signum, frame):
        raise KeyboardInterrupt

    if "://" in str(args.scheduler):
        import logging

        # the client's own logging of a lost connection would add tracebacks to the one line;
        # distributed sets its loggers' levels when imported, so import it first
        try:
            import distributed  # noqa: F401
        except ImportError:
            pass
        for name in list(logging.root.manager.loggerDict):
            if name == "distributed" or name.startswith("distributed."):
                logging.getLogger(name).setLevel(logging.CRITICAL + 1)
    old_term = signal.signal(signal.SIGTERM, terminate)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always", MixwetWarning)
            warnings.showwarning = one_line
            with sweep_store(args.system, xs, Ts, vols, subs, basis=args.basis, model=args.model,
                             eos=args.eos, method=args.method, tol=args.tol,
                             scheduler=args.scheduler, workers=args.workers,
                             progress=not args.quiet, checkpoint=store, fresh=args.fresh) as ck:
                atomic_write(out, lambda tmp: _write_table(ck, tmp, out.suffix.lower()))
                n, nbad, resumed = ck.count(), ck.count(ok=False), ck.resumed
                bad = list(ck.rows(ok=False, limit=10))
    finally:
        signal.signal(signal.SIGTERM, old_term)
    note = f" ({resumed} from the checkpoint)" if resumed else ""
    print(f"{n} points{note}, {nbad} unconverged, written to {out} in "
          f"{time.perf_counter() - t0:.1f} s")
    for r in bad:
        print(f"  not converged: x1={r['x1']:g} T={r['T_K']:g} K V={r['volume_m3']:g} m^3 "
              f"{r['substrate']}: {r['failure']}")
    return 0 if nbad == 0 else 1


def _write_table(ck, path, suffix: str) -> None:
    """The store's table into ``path``: CSV piece by piece (bounded memory), Parquet at once."""
    if suffix == ".csv":
        with open(path, "w", newline="", encoding="utf-8") as f:
            for j, df in enumerate(ck.frames()):
                df.to_csv(f, index=False, header=(j == 0))
    else:
        ck.table().to_parquet(path, index=False)
