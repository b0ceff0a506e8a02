"""Time the seed's grooved grid: footprint inverses and deviations on grooved polycarbonate.

Run: ``python benchmarks/grooved_deviations_timing.py [--tol 1e-2] [--scheduler auto]
[--profile out.prof]``.

The measured footprints are SYNTHETIC (:func:`mixwet.analysis.synthetic.synthetic_grooved_measured`:
forward mesh solves at Young angles on the ideal case's line, by default 46 deg pure ethanol
and 41 deg pure methanol (``--theta-ends``), plus 1 deg, minus 1 deg at the planted 21 % and 90 %; the seed's second sign
change is at 100 %, the pure end, which is the ideal line's end by construction here). Making
them is not timed; what is timed is what the user calls: ``run_deviations(..., measured=...,
surface="grooved")`` over the seed's grooved grid (0-100 % in steps of 10 plus 12-21 %), both
sides, at the default tolerance. The number of mesh solves and the wall time are printed.
"""

from __future__ import annotations

import argparse
import time
import warnings


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--tol", type=float, default=None, help="solver tolerance (default: the grooved default)")
    p.add_argument("--scheduler", default="serial",
                   help="serial (default: the API's, with the solves counted), or auto (the CLI's "
                        "default: a local pool on grooves; solves in the pool are not counted)")
    p.add_argument("--profile", default=None, help="write a cProfile of the timed run here")
    p.add_argument("--theta-ends", default="41,46",
                   help="assumed Young angles [deg] of pure methanol, pure ethanol (default 41,46: "
                        "the effective model's as-deposited regime, below ~51 deg)")
    a = p.parse_args(argv)
    import mixwet.wetting.solve as solve_mod
    from mixwet.analysis.deviations import run_deviations
    from mixwet.analysis.grids import seed_grid
    from mixwet.analysis.synthetic import synthetic_grooved_measured
    from mixwet.errors import MixwetWarning

    warnings.simplefilter("ignore", MixwetWarning)
    t0 = time.perf_counter()
    ends = tuple(float(v) for v in a.theta_ends.split(","))
    m = synthetic_grooved_measured(percents=seed_grid("grooved"), planted=(21, 90), theta_ends=ends)
    t_make = time.perf_counter() - t0
    measured = m.drop(columns=["theta_young_assumed_deg", "planted_sign"])

    calls = {"n": 0, "s": 0.0}
    orig = solve_mod.solve

    def counted(scene, **kw):
        t = time.perf_counter()
        try:
            return orig(scene, **kw)
        finally:
            calls["n"] += 1
            calls["s"] += time.perf_counter() - t

    solve_mod.solve = counted
    import mixwet.wetting.mesh.substrates.effective as effective

    bands = {"n": 0}
    band_orig = effective._solve_band

    def band_counted(*args, **kw):   # the effective model's band solves (each a level set)
        bands["n"] += 1
        return band_orig(*args, **kw)

    effective._solve_band = band_counted
    prof = None
    if a.profile:
        import cProfile

        prof = cProfile.Profile()
        prof.enable()
    t0 = time.perf_counter()
    run = run_deviations("methanol-ethanol", measured=measured, substrate="polycarbonate",
                         surface="grooved", tol=a.tol, scheduler=a.scheduler)
    wall = time.perf_counter() - t0
    if prof is not None:
        prof.disable()
        prof.dump_stats(a.profile)
    solve_mod.solve = orig
    effective._solve_band = band_orig
    t = run.table
    print(f"synthetic set: {len(m)} compositions, made in {t_make:.1f} s (not timed)")
    print(f"grooved grid inverse + deviations: {wall:.1f} s wall, {calls['n']} mesh solves "
          f"({calls['s']:.1f} s in solve; {bands['n']} effective-model band solves), "
          f"tol {run.meta['tol']:g}, scheduler {a.scheduler}")
    print("flagged:", t.loc[t["flag"], "percent"].tolist(), "planted: [21, 90]")
    print("regimes:", sorted(set(t["regime"])))
    print("unconverged:", run.meta["n_unconverged"])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
