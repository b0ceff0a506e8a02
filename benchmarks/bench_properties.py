"""Benchmark of the property layer against thermo, measured in one run.

Run from the repository root (about 40 s on a 2-core machine)::

    python benchmarks/bench_properties.py            # --n 100000 --sub 2000 by default

What it measures (per point, wall clock, best of ``--repeat`` runs):

1. Shared mixing rules (``ideal`` = thermo's LINEAR, ``wsd``, ``diguilio-teja``) on methanol +
   ethanol, the seed's system, over ``--n`` random compositions at 298.15 K: mixwet's vectorised
   ``mixture_sigma`` against (a) a reused ``thermo.SurfaceTensionMixture`` called point by
   point and (b) ``thermo.Mixture(...).sigma`` built per point (a small subsample: it is slow).
   thermo's pure-component methods are set to the same correlations mixwet uses for the
   alcohols (Mulero et al. 2012 sigma = thermo's REFPROP method; VDI PPDS density), so the
   values must agree to 1e-10.
2. ``butler`` on methanol + water, at 298.15 K and at random T in 283-323 K: mixwet's
   vectorised solver against a per-point ``scipy.optimize.brentq`` over thermo's UNIFAC
   (Dortmund), same equations (surface excess factor beta), values compared.
3. Cold start: ``mixwet props`` over a 21-point grid in a fresh process, next to thermo's
   ``ChemicalConstantsPackage.from_IDs`` for the same three compounds in a fresh process.

Prints a Markdown table of times and ratios; ``--json FILE`` also writes the numbers.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time

import numpy as np


def best(fn, repeat):
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t)
    return min(ts), out


def thermo_mixture_objects():
    from thermo import Mixture

    m = Mixture(["methanol", "ethanol"], zs=[0.5, 0.5], T=298.15)
    stm = m.SurfaceTensionMixture
    for s in stm.SurfaceTensions:
        s.method = "REFPROP"              # Mulero-Cachadina 2012 coefficients in thermo
    for v in stm.VolumeLiquids:
        v.method = "VDI_PPDS"
    # thermo evaluates sigma at the boiling points once, at construction: redo it with REFPROP
    stm.sigmas_Tb = [s(Tb) for s, Tb in zip(stm.SurfaceTensions, stm.Tbs, strict=True)]
    return stm


THERMO_METHOD = {"ideal": "LINEAR", "wsd": "Winterfeld, Scriven, and Davis (1978)",
                 "diguilio-teja": "Diguilio and Teja (1988)"}


def bench_shared(n, sub, repeat, rng):
    from thermo import Mixture

    from mixwet.properties.mixing import mixture_sigma

    x = rng.uniform(0.0, 1.0, n)
    T0 = 298.15
    T = np.full(n, T0)
    stm = thermo_mixture_objects()
    rows = []
    idx = rng.choice(n, size=min(sub, n), replace=False)
    for model, meth in THERMO_METHOD.items():
        t_ours, s = best(lambda model=model: mixture_sigma("methanol-ethanol", x, T0, model=model), repeat)

        def thermo_reused(meth=meth):
            return np.array([stm.calculate(T[i], 101325.0, [x[i], 1 - x[i]], None, meth) for i in idx])

        t_th, s_th = best(thermo_reused, 1)
        err = float(np.max(np.abs(s[idx] / s_th - 1.0)))
        rows.append({"model": model, "n_mixwet": n, "t_mixwet_per_point_s": t_ours / n,
                     "n_thermo": len(idx), "t_thermo_reused_per_point_s": t_th / len(idx),
                     "max_rel_diff": err})
    # Mixture(...).sigma built per point (default WSD): a tiny subsample, it costs ~ms each
    k = min(20, n)
    ids = idx[:k]

    def thermo_mixture():
        out = []
        for i in ids:
            m = Mixture(["methanol", "ethanol"], zs=[x[i], 1 - x[i]], T=T[i])
            out.append(m.sigma)
        return np.array(out)

    thermo_mixture()  # warm thermo's caches: we time the per-point cost, not the import
    t_mix, _ = best(thermo_mixture, 1)
    for r in rows:
        if r["model"] == "wsd":
            r["t_thermo_Mixture_per_point_s"] = t_mix / k
            r["n_thermo_Mixture"] = k
    return rows


def bench_butler(n, sub, repeat, rng, fixed_T):
    from scipy.optimize import brentq
    from thermo.unifac import DOUFIP2016, DOUFSG, UNIFAC

    from mixwet.properties.butler import BETA_SURFACE, R, butler_sigma, molar_surface_area
    from mixwet.properties.pure import get_compound

    x = rng.uniform(1e-4, 1 - 1e-4, n)
    T = np.full(n, 298.15) if fixed_T else rng.uniform(283.15, 323.15, n)
    xs = np.stack([x, 1 - x], -1)
    Tin = 298.15 if fixed_T else T
    t_ours, s = best(lambda: butler_sigma(("methanol", "water"), xs, Tin), repeat)
    c1, c2 = get_compound("methanol"), get_compound("water")
    groups = [{15: 1}, {16: 1}]
    idx = rng.choice(n, size=min(sub, n), replace=False)

    def per_point():
        out = []
        for i in idx:
            Ti, xi = float(T[i]), float(x[i])
            s1, s2 = float(c1.sigma(Ti)), float(c2.sigma(Ti))
            A1, A2 = float(molar_surface_area(c1.Vm(Ti))), float(molar_surface_area(c2.Vm(Ti)))
            u = UNIFAC.from_subgroups(T=Ti, xs=[xi, 1 - xi], chemgroups=groups, version=1,
                                      interaction_data=DOUFIP2016, subgroups=DOUFSG)
            lb = u.lngammas_c()
            lr = u.lngammas_r()
            b1 = np.log(xi) + lb[0] + lr[0]
            b2 = np.log(1 - xi) + lb[1] + lr[1]

            def f(z, u=u, Ti=Ti, b1=b1, b2=b2, s1=s1, s2=s2, A1=A1, A2=A2):
                us = u.to_T_xs(Ti, [z, 1 - z])
                c, r = us.lngammas_c(), us.lngammas_r()
                g1 = BETA_SURFACE * (c[0] + r[0])
                g2 = BETA_SURFACE * (c[1] + r[1])
                return (s1 + R * Ti / A1 * (np.log(z) + g1 - b1)
                        - s2 - R * Ti / A2 * (np.log(1 - z) + g2 - b2))

            z = brentq(f, 1e-14, 1 - 1e-14, xtol=1e-15, rtol=1e-15)
            us = u.to_T_xs(Ti, [z, 1 - z])
            c, r = us.lngammas_c(), us.lngammas_r()
            out.append(s1 + R * Ti / A1 * (np.log(z) + BETA_SURFACE * (c[0] + r[0]) - b1))
        return np.array(out)

    t_pp, s_pp = best(per_point, 1)
    err = float(np.max(np.abs(s[idx] / s_pp - 1.0)))
    return {"model": "butler (T = 298.15 K)" if fixed_T else "butler (random T 283-323 K)",
            "n_mixwet": n, "t_mixwet_per_point_s": t_ours / n, "n_thermo": len(idx),
            "t_scipy_thermo_per_point_s": t_pp / len(idx), "max_rel_diff": err}


def bench_cold(repeat):
    cli = [sys.executable, "-m", "mixwet", "props", "--system", "methanol-water", "--x", "0:1:0.05",
           "--T", "298.15", "--basis", "mole", "--model", "ideal,butler"]
    peer = [sys.executable, "-c", "from thermo import ChemicalConstantsPackage as C; "
            "C.from_IDs(['water', 'methanol', 'ethanol'])"]
    res = {}
    for name, cmd in (("mixwet_props_21pt_s", cli), ("thermo_from_IDs_s", peer)):
        ts = []
        for _ in range(repeat):
            t = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True)
            ts.append(time.perf_counter() - t)
        res[name] = min(ts)
        res[name + "_median"] = statistics.median(ts)
    return res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=100_000, help="points for mixwet (default 1e5)")
    ap.add_argument("--sub", type=int, default=2000, help="points for the per-point thermo loops")
    ap.add_argument("--sub-butler", type=int, default=200, help="points for the per-point Butler solve")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", default=None, help="also write the results to this JSON file")
    a = ap.parse_args(argv)
    rng = np.random.default_rng(20261214)
    shared = bench_shared(a.n, a.sub, a.repeat, rng)
    butler = [bench_butler(a.n, a.sub_butler, a.repeat, rng, fixed) for fixed in (True, False)]
    cold = bench_cold(a.repeat)

    print("| model | mixwet per point | thermo reused per point | ratio | thermo Mixture(...) per point | ratio | max rel diff |")
    print("|---|---|---|---|---|---|---|")
    for r in shared:
        tm = r.get("t_thermo_Mixture_per_point_s")
        mix = f"{tm * 1e6:.0f} us | {tm / r['t_mixwet_per_point_s']:.0f}x" if tm else "- | -"
        print(f"| {r['model']} | {r['t_mixwet_per_point_s'] * 1e9:.0f} ns | "
              f"{r['t_thermo_reused_per_point_s'] * 1e6:.1f} us | "
              f"{r['t_thermo_reused_per_point_s'] / r['t_mixwet_per_point_s']:.0f}x | {mix} | "
              f"{r['max_rel_diff']:.1e} |")
    for b in butler:
        print(f"| {b['model']} | {b['t_mixwet_per_point_s'] * 1e6:.2f} us | scipy brentq over thermo "
              f"UNIFAC: {b['t_scipy_thermo_per_point_s'] * 1e6:.0f} us | "
              f"{b['t_scipy_thermo_per_point_s'] / b['t_mixwet_per_point_s']:.0f}x | - | - | "
              f"{b['max_rel_diff']:.1e} |")
    print()
    print(f"cold start: mixwet props (21 points, ideal+butler) {cold['mixwet_props_21pt_s']:.2f} s wall "
          f"(median {cold['mixwet_props_21pt_s_median']:.2f} s); thermo ChemicalConstantsPackage.from_IDs "
          f"alone {cold['thermo_from_IDs_s']:.2f} s (median {cold['thermo_from_IDs_s_median']:.2f} s)")
    if a.json:
        with open(a.json, "w") as fh:
            json.dump({"shared": shared, "butler": butler, "cold": cold, "args": vars(a)}, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
