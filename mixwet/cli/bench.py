"""``mixwet bench``: run every benchmark in one process group and write one report folder.

The benchmarks (scripts, runner and report) live in the repository's ``benchmarks/``
folder, not in the package: from an installed wheel this command says in one line that it
needs a source checkout, and exits 2.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

HELP = "run all benchmarks (properties, tiers vs references, mesh cost, cold start, sweep, stability)"
# the checkout this mixwet was imported from: <root>/mixwet/cli/bench.py
ROOT = Path(__file__).resolve().parents[2]


def add_parser(subparsers):
    p = subparsers.add_parser(
        "bench", help=HELP, description=HELP + ". Writes report.md, headline.json and PNG plots to "
        "--out. Needs a source checkout: the benchmark scripts live in its benchmarks/ folder.")
    p.add_argument("--out", default="bench-report", help="report folder (default bench-report/)")
    p.add_argument("--quick", action="store_true", help="small sizes: about a minute on 2 cores")
    p.add_argument("--timeout", default=None,
                   help="kill the whole benchmark process group after this many seconds")
    p.add_argument("--only", default=None, metavar="STEPS",
                   help="run only these comma-separated steps (properties, wetting, mesh, tiers, "
                        "cold_start, deviations, stability)")
    p.set_defaults(func=run)
    return p


def run(args) -> int:
    from .._validate import in_range

    timeout = None
    if args.timeout is not None:
        try:
            timeout = float(args.timeout)
        except ValueError:
            timeout = args.timeout
        timeout = float(in_range("--timeout", timeout, 0, None, lo_open=True, unit="s"))
    if not (ROOT / "benchmarks" / "runner.py").is_file():
        print(f"error: mixwet bench needs a source checkout of mixwet (its benchmarks/ folder); this "
              f"mixwet is installed in {ROOT / 'mixwet'}", file=sys.stderr)
        return 2
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    from benchmarks.runner import run_bench

    from ..errors import InputError, MixwetError

    t0 = time.perf_counter()
    try:
        report = run_bench(args.out, quick=args.quick, timeout=timeout, only=args.only,
                           echo=lambda line: print(line, file=sys.stderr, flush=True))
    except InputError:
        raise
    except MixwetError as e:  # the run itself failed or timed out: exit 1, not a usage error
        print(f"error: {e}", file=sys.stderr)
        return 1
    print(f"{report} ({time.perf_counter() - t0:.0f} s)")
    return 0
