"""Calibration of the mesh tier's error estimate (mixwet.wetting.mesh.richardson).

Solves drops at fixed middle ring counts n1 (levels n1/2, n1, 2 n1) over a grid of scenes
and writes, per scene, ring count and output, the three raw level values, the extrapolated
value, the reference and the true relative error, to a CSV table (default
``speed_grid.csv``). The estimate's constants in richardson.py were fitted on this table.

References: the exact spherical cap (mixwet.wetting.cap.cap_geometry) at Bo = 0; the
axisymmetric Young-Laplace tier at tol 1e-10 for gravity on flat substrates; for the
striped scene a solve at n1 = 64 extrapolated (its own estimate is stated in the table).

The calibration angles (20, 40, 50, 70, 80, 100, 110, 130, 140, 150 deg) differ from the
angles the tests check (30, 60, 90, 120 deg), so the tests are held-out data.

Run: ``PYTHONPATH=. python benchmarks/calibrate_mesh_estimate.py [out.csv] [--striped | --check
| --striped-grid | --striped-check | --striped-high | --grooved-grid | --grooved-check |
--grooved-high | --effective-check]`` (``--check``: the held-out grid of the
tests' angles and Bond numbers; ``--striped-grid``: striped scenes that neither the tests nor
the benchmark solve, at fixed rings and along the user's path ``solve_mesh(scene, tol=...)``,
against a 96-ring solve, about two minutes; ``--striped-check``: the same on a second held-out
set, STRIPED_CHECK; ``--delta-factor F`` smooths their stripe edges over F times the narrower
of stripe and gap instead of the default 0.1; ``--ref-rings N`` takes the striped references on
N rings instead of 96; ``--grooved-grid``: held-out grooved scenes along
the user's path, the explicit model against its finest reachable solve and the effective model
against itself with every band on 96/192/384 rings, about eight minutes; ``--grooved-check``: the explicit
model on a second held-out set, GROOVED_EXPLICIT_CHECK; ``--striped-high`` and
``--grooved-high``: held-out stripes and explicit grooves at 100-135 deg;
``--effective-check``: the effective model on a second held-out set, EFFECTIVE_CHECK;
``--deposited-check``: as-deposited effective drops, DEPOSITED_CHECK; ``--deposited-bands``:
band solves at a fixed half-width from both start stretches, BAND_DEPOSITED and BAND_GIBBS,
about six minutes). True errors below MEASURABLE times
the reference's own estimate are not counted as measured. ``... table.csv --fit`` recomputes
the estimate of every solve of a written table from its raw levels and refits the law of
richardson.py (``_LAW_A``, ``_LAW_B``) on it
(about 5 minutes for the flat grid on a 2-core machine).
"""

from __future__ import annotations

import argparse
import csv
import sys
import time

from mixwet.wetting.axisym import solve_axisym
from mixwet.wetting.cap import cap_geometry
from mixwet.wetting.mesh import solve_mesh
from mixwet.wetting.mesh.richardson import estimate, extrapolate_levels
from mixwet.wetting.scene import Scene
from mixwet.wetting.substrate import Striped

KEYS = ("base_diameter_parallel", "base_diameter_perpendicular", "height", "lv_area",
        "contact_area", "energy", "pressure")
THETAS = (20.0, 40.0, 50.0, 70.0, 80.0, 100.0, 110.0, 130.0, 140.0, 150.0)
BONDS = (0.0, 1.0, 5.0)
# held-out check: the tests' angles and Bond numbers (V = 1 and 2 at rho g / gamma = 1)
CHECK_THETAS = (30.0, 60.0, 90.0, 120.0)
CHECK_BONDS = (0.0, 1.0, 2.0 ** (2.0 / 3.0))
RINGS = (4, 6, 8, 10, 12, 16, 24, 32, 48)
# held-out striped scenes, V = 1, gamma = 1, default edge smoothing (a tenth of the narrower
# of stripe and gap): (theta, (period, width, stripe angle), rho g / gamma); none is a scene
# of the tests or of benchmarks/bench_mesh.py
STRIPED_GRID = ((45.0, (3.0, 0.8, 35.0), 0.0), (80.0, (3.0, 1.2, 60.0), 0.0),
                (95.0, (3.0, 1.0, 110.0), 0.0), (65.0, (1.5, 0.5, 40.0), 1.0),
                (55.0, (2.5, 1.4, 75.0), 1.0), (70.0, (1.2, 0.6, 45.0), 0.0),
                (40.0, (2.0, 0.7, 55.0), 0.0), (85.0, (1.8, 0.9, 65.0), 2.0))
# a second held-out set (2026-12-24), chosen after the first had been used to set the
# striped estimate: none of its scenes was looked at before it was measured
STRIPED_CHECK = ((50.0, (2.2, 0.9, 40.0), 0.5), (75.0, (2.8, 1.0, 55.0), 0.0),
                 (60.0, (1.6, 0.6, 50.0), 1.5), (90.0, (2.4, 1.1, 70.0), 0.0),
                 (35.0, (1.9, 0.8, 45.0), 0.0), (70.0, (3.2, 1.5, 85.0), 1.0),
                 (100.0, (2.6, 1.2, 90.0), 0.0), (45.0, (1.4, 0.5, 30.0), 3.0))
# held-out high angles (2026-12-24, chosen before any was solved): the sets above stop at
# 100 deg, where the ring meshes turn circumference-adapted
STRIPED_HIGH = ((115.0, (2.5, 0.8, 95.0), 0.0), (125.0, (3.0, 1.0, 105.0), 1.0),
                (135.0, (2.0, 0.8, 120.0), 0.0), (110.0, (1.6, 0.6, 130.0), 2.0))
STRIPED_RINGS = (8, 12, 16, 20, 24, 28, 32, 40, 48, 64)
STRIPED_TOLS = (1e-3, 1e-4, 3e-5, 1e-5)
STRIPED_REF_RINGS = 96
# a true error counts as measured only where it is at least this many times the reference's
# own error estimate (below, the reference's error may be all that is compared)
MEASURABLE = 3.0


def _reference(sc):
    if sc.bond_number == 0:
        g = cap_geometry(1.0, float(sc.contact_angle))
        d = float(g["base_diameter"])
        return {"base_diameter_parallel": d, "base_diameter_perpendicular": d,
                "height": float(g["height"]), "lv_area": float(g["lv_area"]),
                "contact_area": float(g["contact_area"]),
                "energy": float(g["surface_energy_per_tension"]),
                "pressure": 2.0 / float(g["radius_of_curvature"])}
    ax = solve_axisym(sc, tol=1e-10)
    return {"base_diameter_parallel": ax.base_diameter,
            "base_diameter_perpendicular": ax.base_diameter, "height": ax.height,
            "lv_area": ax.lv_area, "contact_area": ax.contact_area, "energy": ax.energy,
            "pressure": ax.pressure}


def _values(r):
    """The outputs KEYS of a result, as floats."""
    return {k: float(getattr(r, k)) for k in KEYS}


def _rows(label, theta, bond, sc, ref, rings):
    out = []
    for n1 in rings:
        t = time.perf_counter()
        try:
            r = solve_mesh(sc, rings=n1)
        except Exception as e:  # noqa: BLE001 - a failed level is a row of the table
            out.append(dict(scene=label, theta=theta, bond=bond, n1=n1, key="FAILED",
                            note=type(e).__name__))
            continue
        wt = time.perf_counter() - t
        best = _values(r)
        for k in KEYS:
            raw = r.extra["raw"][k]
            out.append(dict(scene=label, theta=theta, bond=bond, n1=n1, key=k,
                            levels="/".join(map(str, r.extra["levels"])),
                            vertices="/".join(map(str, r.extra["vertices"])),
                            raw0=repr(raw[0]), raw1=repr(raw[1]), raw2=repr(raw[2]),
                            best=repr(best[k]), ref=repr(ref[k]),
                            true=abs(best[k] / ref[k] - 1.0), est=r.error_estimate,
                            wall=round(wt, 4), note=""))
        print(label, theta, bond, n1, r.error_estimate, wt, flush=True)
    return out


def _solves(path):
    """Per solve of a table written by this script: (theta, bond, n1, vertices, raw {key:
    3 values}, true {key: error})."""
    by = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["key"] == "FAILED" or row["scene"] != "flat":
                continue
            k = (float(row["theta"]), float(row["bond"]), int(row["n1"]))
            e = by.setdefault(k, {"vertices": [int(v) for v in row["vertices"].split("/")],
                                  "raw": {}, "ref": {}})
            e["raw"][row["key"]] = [float(row[f"raw{i}"]) for i in range(3)]
            e["ref"][row["key"]] = float(row["ref"])
    return by


def _estimate_of(n1, sol, calibrated=True):
    """The flat substrate's error estimate [-] of one solve and the worst true relative
    error of its outputs (KEYS), both recomputed from its raw levels with mixwet's own
    functions (mixwet.wetting.mesh.richardson)."""
    ns = [n1 // 2, n1, 2 * n1]
    rows = [{"vals": {k: v[i] for k, v in sol["raw"].items()},
             "hex": nv == 1 + 3 * n * (n + 1)}
            for i, (n, nv) in enumerate(zip(ns, sol["vertices"], strict=True))]
    keys, best, err_vec, _ = extrapolate_levels(rows, ns, True, calibrated=calibrated)
    true = max(abs(best[keys.index(k)] / sol["ref"][k] - 1.0) for k in KEYS)
    return estimate(keys, best, err_vec), true


def fit(path):
    """Refit the law E(n1) = A n1^-4 + B n1^-2 of the estimate per (theta, Bo) on a table of
    this script, in log space, and print true / estimate over the table (the tables of the
    calibration grid and of ``--check`` both)."""
    import numpy as np
    from scipy.optimize import least_squares

    by = _solves(path)
    ratio = {}
    for (th, bo, n1), sol in sorted(by.items()):
        E, true = _estimate_of(n1, sol)
        ratio[(th, bo, n1)] = (true / E, E)
    r = np.array([v[0] for v in ratio.values()])
    print(f"{path}: {len(r)} solves, true/estimate median {np.median(r):.3f}, "
          f"max {r.max():.3f}, above 1: {int((r > 1).sum())}")
    for th, bo in sorted({k[:2] for k in ratio}):
        ns = np.array([k[2] for k in ratio if k[:2] == (th, bo)], float)
        E = np.array([ratio[(th, bo, int(n))][1] for n in ns])

        def res(q, ns=ns, E=E):
            return np.log(np.exp(q[0]) * ns ** -4 + np.exp(q[1]) * ns ** -2) - np.log(E)

        q = least_squares(res, [0.0, -4.0]).x
        worst = float(np.exp(np.abs(res(q)).max()))
        print(f"theta {th:5.1f} Bo {bo:.3g}: A {np.exp(q[0]):.3g} B {np.exp(q[1]):.3g} "
              f"(within a factor {worst:.2f})")


def _summary(rows, modes):
    """Print, per mode, true / estimate over the solves whose true error is measured
    (at least MEASURABLE times the reference's estimate), and the refused solves."""
    import numpy as np

    for mode in modes:
        got = [r for r in rows if r["mode"] == mode and "ratio" in r]
        q = np.array([r["ratio"] for r in got if r["measurable"]])
        unref = sum(1 for r in rows if r["mode"] == mode and r["note"] == _NO_REFERENCE)
        refused = sum(1 for r in rows if r["mode"] == mode and r["note"]) - unref
        wall = sum(r["wall"] for r in rows if r["mode"] == mode)
        head = (f"{mode}: {len(got)} answers, {len(q)} measured" + (
            f", true/estimate median {np.median(q):.3f}, max {q.max():.3f}, above 1: "
            f"{int((q > 1).sum())}" if len(q) else ""))
        print(f"{head}; refused: {refused}" + (f"; without a reference: {unref}" if unref else "")
              + f"; wall time {wall:.1f} s (refused solves included)")
        for name, keep in (("resolved", lambda x: x <= 1.0), ("not resolved", lambda x: x > 1.0)):
            q = np.array([r["ratio"] for r in got if r["measurable"]
                          and r.get("stripe_resolution") is not None
                          and keep(r["stripe_resolution"])])
            if len(q):
                print(f"  stripe_resolution {name}: {len(q)} measured, median "
                      f"{np.median(q):.3f}, max {q.max():.3f}, above 1: {int((q > 1).sum())}")


_NO_REFERENCE = "no reference reachable"


def _first_reachable(solve, tols):
    """The first of ``solve(tol)`` over ``tols`` that does not raise MixwetError, or None
    (a scene without a reference is not compared, never against another scene's)."""
    from mixwet.errors import MixwetError

    for t in tols:
        try:
            return solve(t)
        except MixwetError:
            continue
    return None


def _compare(row, r, ref, ref_estimate, wall):
    """``row`` completed with the worst output's true error of ``r`` against ``ref`` and
    the solve's wall time [s]."""
    true = {k: abs(v / ref[k] - 1.0) for k, v in _values(r).items()}
    worst = max(true, key=true.get)
    return row | dict(levels="/".join(map(str, r.extra["levels"])), estimate=r.error_estimate,
                      true=true[worst], worst=worst, ratio=true[worst] / r.error_estimate,
                      measurable=bool(true[worst] >= MEASURABLE * ref_estimate),
                      converged=r.converged, wall=round(wall, 4),
                      stripe_resolution=r.extra.get("stripe_resolution"), note="")


def _write(path, rows, fields):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)


def striped_grid(path, delta_factor=0.1, scenes=STRIPED_GRID, ref_rings=STRIPED_REF_RINGS):
    """Fixed-ring and user-path solves of ``scenes`` (STRIPED_GRID or STRIPED_CHECK),
    stripe edges smoothed over ``delta_factor`` times the narrower of stripe and gap,
    against a ``ref_rings`` solve: one CSV row per solve with the worst output's true
    error over the estimate, whether that error is measured (MEASURABLE) and the solve's
    ``stripe_resolution``."""
    rows = []
    for theta, (period, width, theta_s), rg in scenes:
        sc = Scene(volume=1.0, surface_tension=1.0, contact_angle=theta, density=rg,
                   gravity=1.0, substrate=Striped(period=period, width=width,
                                                  contact_angle=theta_s))
        delta = delta_factor * min(width, period - width)
        fine = solve_mesh(sc, rings=ref_rings, delta=delta)
        ref = _values(fine)
        runs = [("rings", n, dict(rings=n)) for n in STRIPED_RINGS]
        runs += [("tol", t, dict(tol=t)) for t in STRIPED_TOLS]
        for mode, value, kw in runs:
            row = dict(theta=theta, period=period, width=width, stripe_angle=theta_s,
                       rho_g_over_gamma=rg, delta=delta, ref_estimate=fine.error_estimate,
                       mode=mode, value=value)
            t0 = time.perf_counter()
            try:
                r = solve_mesh(sc, delta=delta, **kw)
            except Exception as e:  # noqa: BLE001 - a refused solve is a row of the table
                rows.append(row | dict(note=type(e).__name__,
                                       wall=round(time.perf_counter() - t0, 4)))
                continue
            rows.append(_compare(row, r, ref, fine.error_estimate, time.perf_counter() - t0))
            print(theta, period, width, theta_s, rg, mode, value, rows[-1]["ratio"], flush=True)
    _write(path, rows, ["theta", "period", "width", "stripe_angle", "rho_g_over_gamma", "delta",
                        "ref_estimate", "mode", "value", "levels", "estimate", "true", "worst",
                        "ratio", "measurable", "converged", "wall", "stripe_resolution", "note"])
    _summary(rows, ("rings", "tol"))


# held-out grooved scenes, 1 uL water-like drops (mixwet.bench.stability.grid_scene; that
# grid solves theta 60 deg, Bo 1, pitch 0.5 mm, depth/pitch 0.05, 0.2 and 0.1 rectangular):
# (theta, Bo, pitch [mm], depth / pitch, profile), the explicit model
GROOVED_EXPLICIT = ((50.0, 0.5, 0.4, 0.08, "sinusoidal"), (75.0, 1.5, 0.6, 0.15, "sinusoidal"),
                    (90.0, 0.2, 0.3, 0.1, "sinusoidal"), (65.0, 1.0, 0.5, 0.08, "rectangular"))
# a second held-out explicit set (2026-12-24, chosen before any of it was solved; the
# explicit model's estimate was last changed on the first): more measured answers
GROOVED_EXPLICIT_CHECK = ((40.0, 0.3, 0.5, 0.1, "sinusoidal"), (60.0, 2.0, 0.8, 0.12, "sinusoidal"),
                          (80.0, 1.0, 0.25, 0.05, "sinusoidal"),
                          (55.0, 0.5, 0.6, 0.1, "rectangular"))
# held-out explicit grooves at high angles (2026-12-24, chosen with STRIPED_HIGH)
GROOVED_HIGH = ((100.0, 0.5, 0.5, 0.08, "sinusoidal"), (115.0, 1.0, 0.6, 0.1, "sinusoidal"),
                (125.0, 0.3, 0.4, 0.06, "sinusoidal"), (105.0, 1.0, 0.5, 0.08, "rectangular"))
GROOVED_TOLS = (1e-2, 3e-3, 1e-3, 3e-4)
# the reference: the first of these tolerances the explicit model reaches (tighter ones
# raise ConvergenceError at the 256-ring cap on some of these scenes)
GROOVED_REF_TOLS = (1e-5, 3e-5, 1e-4, 3e-4)
# the effective model: the seed's 9 uL drop of methanol + ethanol (x = 0.5, 298.15 K) on
# grooved-polycarbonate at Young angles the stability grid does not solve (it has 45, 70
# and 90 deg), against the same model with every band on 96/192/384 rings (four times the
# answers' at most 128 left the references' estimates as large as the changes)
EFFECTIVE_THETAS = (40.0, 55.0, 80.0)
EFFECTIVE_SCENES = tuple((0.5, 9e-9, t) for t in EFFECTIVE_THETAS)   # (x, V [m^3], theta)
# a second held-out effective set (2026-12-24, chosen before any was solved): other
# compositions and volumes of methanol + ethanol on grooved-polycarbonate
EFFECTIVE_CHECK = ((0.2, 9e-9, 48.0), (0.8, 6e-9, 62.0), (0.5, 12e-9, 72.0))
EFFECTIVE_TOLS = (1e-2, 1e-3)
EFFECTIVE_REF_RINGS = 192
# a held-out set of as-deposited drops (2026-12-24, chosen before any was solved, after the
# as-deposited band's start stretch became a_W / b): methanol + ethanol on
# grooved-polycarbonate between the wicking angle (36.87 deg) and the Gibbs regime (~51 deg),
# at tol 1e-4 too (tol 1e-2 and 1e-3 both stop at the 10/20/40 floor there)
DEPOSITED_CHECK = ((0.2, 6e-9, 38.5), (0.8, 12e-9, 44.0), (0.6, 9e-9, 47.0), (0.1, 9e-9, 41.0))
DEPOSITED_TOLS = (1e-2, 1e-3, 1e-4)


def grooved_grid(path, explicit=GROOVED_EXPLICIT, effective=EFFECTIVE_SCENES,
                 effective_tols=EFFECTIVE_TOLS):
    """User-path solves of ``explicit`` (explicit model; default GROOVED_EXPLICIT) and of
    ``effective`` ((x, V, theta) drops of methanol + ethanol on grooved-polycarbonate,
    effective model; default the seed's drop at EFFECTIVE_THETAS): one CSV row per solve, as
    :func:`striped_grid`."""
    from mixwet.bench.stability import grid_scene
    from mixwet.errors import MixwetError
    from mixwet.scenes import scene_from_mixture
    from mixwet.wetting.substrate import Grooved

    rows = []

    def run(label, sc, tols, model, reference):
        for tol in tols:
            row = dict(model=model, scene=label, mode="tol", value=tol)
            t0 = time.perf_counter()
            try:
                r = solve_mesh(sc, tol=tol, grooves=model)
            except MixwetError as e:
                rows.append(row | dict(note=type(e).__name__,
                                       wall=round(time.perf_counter() - t0, 4)))
                continue
            wall = time.perf_counter() - t0
            fine = reference(r)
            if fine is None:
                rows.append(row | dict(note=_NO_REFERENCE, wall=round(wall, 4),
                                       levels="/".join(map(str, r.extra["levels"])),
                                       estimate=r.error_estimate, converged=r.converged))
                print(model, label, tol, "no reference", flush=True)
                continue
            rows.append(_compare(row, r, _values(fine), fine.error_estimate, wall)
                        | dict(ref_estimate=fine.error_estimate,
                               ref_levels="/".join(map(str, fine.extra["levels"]))))
            print(model, label, tol, rows[-1]["ratio"], rows[-1]["measurable"], flush=True)

    mm = 1e-3
    for theta, bo, pitch, depth, prof in explicit:
        kw = {"ridge_width": 0.4 * pitch * mm} if prof == "rectangular" else {}
        sc = grid_scene(theta, bo, 1e-9, Grooved(pitch=pitch * mm, depth=depth * pitch * mm,
                                                 profile=prof, **kw))
        ref = _first_reachable(lambda t, sc=sc: solve_mesh(sc, tol=t, grooves="explicit"),
                               GROOVED_REF_TOLS)
        run(f"{prof} theta {theta:g} Bo {bo:g} pitch {pitch:g} mm depth/pitch {depth:g}", sc,
            GROOVED_TOLS, "explicit", lambda r, ref=ref: ref)
    for x, vol, theta in effective:
        m = scene_from_mixture("methanol-ethanol", x, 298.15, "grooved-polycarbonate",
                               volume=vol)
        sc = Scene(volume=vol, surface_tension=float(m.surface_tension), contact_angle=theta,
                   density=float(m.density), gravity=float(m.gravity), substrate=m.substrate)
        ref = solve_mesh(sc, tol=1e-3, grooves="effective", rings=EFFECTIVE_REF_RINGS)
        label = (f"seed drop theta {theta:g}" if (x, vol) == (0.5, 9e-9) else
                 f"x {x:g} V {vol * 1e9:g} uL theta {theta:g}")
        run(label, sc, effective_tols, "effective", lambda r, ref=ref: ref)
    _write(path, rows, ["model", "scene", "ref_estimate", "ref_levels", "mode", "value",
                        "levels", "estimate", "true", "worst", "ratio", "measurable",
                        "converged", "wall", "note"])
    for model in ("explicit", "effective"):
        print(model, end=" ")
        _summary([r for r in rows if r["model"] == model], ("tol",))


# band solves at a fixed half-width (the study behind the as-deposited start stretch a_W / b,
# docs/methods/mesh.md): as-deposited and Gibbs-pinned drops of methanol + ethanol on
# grooved-polycarbonate, (x, V [m^3], theta)
BAND_DEPOSITED = ((0.5, 9e-9, 40.0), (0.7, 9e-9, 45.0), (0.5, 5e-9, 42.0), (0.9, 9e-9, 50.0))
BAND_GIBBS = ((0.4, 9e-9, 58.0), (0.6, 9e-9, 65.0), (0.9, 7e-9, 75.0), (0.5, 9e-9, 90.0))
BAND_RINGS = (20, 28, 40)


def band_grid(path, scenes=BAND_DEPOSITED + BAND_GIBBS):
    """Band solves at the half-width of each drop's user-path answer (tol 1e-2) on
    BAND_RINGS, started from both stretch families ((a_W / b)^(1/2) and a_W / b; Gibbs-pinned
    bands the first only), against the band on 96/192/384 rings: one CSV row per solve."""

    from mixwet.scenes import scene_from_mixture
    from mixwet.wetting.mesh.levels import solve_problem
    from mixwet.wetting.mesh.newton import newton_gtol
    from mixwet.wetting.mesh.substrates import effective as eff

    rows = []
    for x, vol, theta in scenes:
        m = scene_from_mixture("methanol-ethanol", x, 298.15, "grooved-polycarbonate",
                               volume=vol)
        sc = Scene(volume=vol, surface_tension=float(m.surface_tension), contact_angle=theta,
                   density=float(m.density), gravity=float(m.gravity), substrate=m.substrate)
        u = solve_mesh(sc, tol=1e-2, grooves="effective")
        dep = u.extra["pinning"].startswith("as-deposited")
        b = float(u.extra["band_half_width_m"])
        a_w = eff.wenzel_cap_radius(sc)
        ref = eff._solve_band(sc, 1e-3, b, a_w, rings=EFFECTIVE_REF_RINGS, deposited=dep,
                              gtol=newton_gtol(1e-4))
        label = f"x {x:g} V {vol * 1e9:g} uL theta {theta:g}"
        for family in ((False, True) if dep else (False,)):
            st = eff.start_stretch_for_band(b, a_w, family)
            for n1 in BAND_RINGS:
                t = time.perf_counter()
                r = solve_problem(eff.band_problem(sc, b, st, gtol=newton_gtol(1e-3)), 1e-3,
                                  rings=n1)
                row = dict(model="band", scene=label, mode="deposited" if dep else "Gibbs",
                           family="a_W / b" if family else "(a_W / b)^(1/2)",
                           value=f"stretch {st:.4g} n1 {n1}",
                           newton=sum(r.extra["newton_iterations"]))
                rows.append(_compare(row, r, _values(ref), ref.error_estimate,
                                     time.perf_counter() - t)
                            | dict(ref_estimate=ref.error_estimate))
                print(label, rows[-1]["mode"], rows[-1]["value"], rows[-1]["ratio"],
                      rows[-1]["measurable"], flush=True)
    _write(path, rows, ["model", "scene", "mode", "family", "value", "levels", "estimate",
                        "true", "worst", "ratio", "measurable", "newton", "ref_estimate",
                        "wall"])
    for mode, fam in (("deposited", "(a_W / b)^(1/2)"), ("deposited", "a_W / b"),
                      ("Gibbs", "(a_W / b)^(1/2)")):
        sel = [r for r in rows if r["mode"] == mode and r["family"] == fam]
        ratios = sorted(r["ratio"] for r in sel if r["measurable"])
        print(f"{mode} bands, stretch {fam}: {len(sel)} solves, {len(ratios)} measured, "
              "true/estimate " + (f"{ratios[0]:.3f}-{ratios[-1]:.3f}" if ratios else "-")
              + f", Newton steps {sum(r['newton'] for r in sel)}")


_MODES = ("fit", "striped", "check", "striped-grid", "striped-check", "striped-high",
          "grooved-grid", "grooved-check", "grooved-high", "effective-check", "deposited-bands",
          "deposited-check")


def _parse(argv):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", nargs="?", default="speed_grid.csv",
                    help="CSV table to write (with --fit: to read) [default speed_grid.csv]")
    modes = ap.add_mutually_exclusive_group()
    for m in _MODES:
        modes.add_argument(f"--{m}", dest="mode", action="store_const", const=m)
    ap.add_argument("--delta-factor", type=float, default=0.1,
                    help="stripe-edge smoothing over the narrower of stripe and gap [-]")
    ap.add_argument("--ref-rings", type=int, default=STRIPED_REF_RINGS,
                    help="rings of the striped references")
    return ap.parse_args(argv)


def main(argv=None):
    args = _parse(sys.argv[1:] if argv is None else argv)
    path, mode = args.out, args.mode
    if mode == "fit":
        fit(path)
        return
    if mode in ("striped-grid", "striped-check", "striped-high"):
        scenes = {"striped-grid": STRIPED_GRID, "striped-check": STRIPED_CHECK,
                  "striped-high": STRIPED_HIGH}[mode]
        striped_grid(path, args.delta_factor, scenes, args.ref_rings)
        return
    if mode == "grooved-grid":
        grooved_grid(path)
        return
    if mode in ("grooved-check", "grooved-high"):
        grooved_grid(path, GROOVED_EXPLICIT_CHECK if mode == "grooved-check" else GROOVED_HIGH,
                     effective=())
        return
    if mode == "effective-check":
        grooved_grid(path, (), effective=EFFECTIVE_CHECK)
        return
    if mode == "deposited-bands":
        band_grid(path)
        return
    if mode == "deposited-check":
        grooved_grid(path, (), effective=DEPOSITED_CHECK, effective_tols=DEPOSITED_TOLS)
        return
    rows = []
    if mode == "striped":
        sc = Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0,
                   substrate=Striped(period=3.0, width=1.0, contact_angle=50.0))
        fine = solve_mesh(sc, rings=64)
        ref = _values(fine)
        print("striped reference estimate", fine.error_estimate, flush=True)
        rows += _rows("striped", 60.0, 0.0, sc, ref, (4, 6, 8, 12, 16, 24))
    else:
        check = mode == "check"
        for bond in CHECK_BONDS if check else BONDS:
            for theta in CHECK_THETAS if check else THETAS:
                sc = Scene(volume=1.0, surface_tension=1.0, contact_angle=theta,
                           density=bond, gravity=1.0)
                rows += _rows("flat", theta, bond, sc, _reference(sc), RINGS)
    fields = ["scene", "theta", "bond", "n1", "key", "levels", "vertices", "raw0", "raw1",
              "raw2", "best", "ref", "true", "est", "wall", "note"]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fields)
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()
