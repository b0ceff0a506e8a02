"""One answer on every CPU: a mesh solve keeps its regime (explicit or effective grooves,
converged or not) and its answer within its estimate under round-off perturbations.

Two perturbations, both cheap: the inputs moved by ~1 ulp (theta (1 + 1e-12)), and other
floating-point code paths in a subprocess, OPENBLAS_CORETYPE=Sandybridge (no FMA, no AVX2
kernels) with NPY_DISABLE_CPU_FEATURES=X86_V3 (numpy's AVX2/FMA loops off). On an AVX-512
Intel machine the same switch brings numpy and OpenBLAS down to code paths an AMD EPYC
without AVX-512 does not use either, so a result that survives it is not tied to one CPU.
"""

import json
import math
import os
import subprocess
import sys

import pytest

from mixwet.bench.stability import grid_scene
from mixwet.wetting.mesh import solve_mesh

V = 1e-9   # the stability grid's drop: 1 uL, water-like

# the kernels of a machine without FMA/AVX2 (see the module text)
OTHER_KERNELS = {"OPENBLAS_CORETYPE": "Sandybridge", "NPY_DISABLE_CPU_FEATURES": "X86_V3"}
_KEYS = ("base_diameter_parallel", "base_diameter_perpendicular", "height", "energy")

_CHILD = """
import json, math
from mixwet.bench.stability import grid_scene
from mixwet.wetting.mesh import solve_mesh
from mixwet.wetting.mesh.build import cap_radius
from mixwet.wetting.substrate import Grooved
G, dp, tol = {G!r}, {dp!r}, {tol!r}
a = cap_radius({V!r}, 60.0) * math.sin(math.radians(60.0))
p = 2 * a / G
r = solve_mesh(grid_scene(60.0, 1.0, {V!r}, Grooved(pitch=p, depth=dp * p)), tol=tol)
print(json.dumps({{"grooves": r.extra["grooves"], "converged": r.converged,
                   "estimate": r.error_estimate,
                   **{{k: getattr(r, k) for k in {keys!r}}}}}))
"""


def _grooved(G, dp, theta=60.0):
    from mixwet.wetting.mesh.build import cap_radius
    from mixwet.wetting.substrate import Grooved

    a = cap_radius(V, 60.0) * math.sin(math.radians(60.0))
    p = 2 * a / G
    return grid_scene(theta, 1.0, V, Grooved(pitch=p, depth=dp * p))


def _summary(r):
    return {"grooves": r.extra["grooves"], "converged": r.converged,
            "estimate": r.error_estimate, **{k: getattr(r, k) for k in _KEYS}}


def _in_subprocess(env_extra, G, dp, tol):
    code = _CHILD.format(G=G, dp=dp, tol=tol, V=V, keys=_KEYS)
    env = dict(os.environ, **env_extra)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, timeout=900, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _agree(a, b):
    """Same regime, and every output within the larger of the two estimates."""
    assert (a["grooves"], a["converged"]) == (b["grooves"], b["converged"]), (a, b)
    est = max(a["estimate"], b["estimate"])
    for k in _KEYS:
        assert abs(a[k] / b[k] - 1) <= est, (k, a, b)


@pytest.mark.parametrize("G, dp", [(4.0, 0.05), (4.0, 0.2)])
def test_narrow_grooves_survive_one_ulp(G, dp):
    # the stability grid's narrow groove scenes (~4 grooves wide): theta (1 + 1e-12)
    a = solve_mesh(_grooved(G, dp), tol=1e-2)
    b = solve_mesh(_grooved(G, dp, 60.0 * (1 + 1e-12)), tol=1e-2)
    _agree(_summary(a), _summary(b))


def test_narrow_grooves_survive_other_kernels():
    # the same scene with the FMA/AVX2 kernels switched off in a subprocess
    a = _in_subprocess({}, 4.0, 0.2, 1e-2)
    b = _in_subprocess(OTHER_KERNELS, 4.0, 0.2, 1e-2)
    _agree(a, b)


@pytest.mark.slow
def test_wide_grooves_same_regime_on_other_kernels():
    # 200 grooves wide (tests/mesh/test_mesh_grooves_explicit.test_two_hundred_grooves_wide).
    # Measured before the adaptive depth continuation, on an AMD EPYC: auto fell back to the
    # effective model (d_perp 1.930 mm) with OPENBLAS_CORETYPE Haswell and Zen, and stayed
    # explicit (d_perp 2.043 mm) with the kernels below: a 5.9 % jump on round-off. Now
    # explicit on both, d_perp 2.04558 mm, equal to 1e-15.
    a = _in_subprocess({}, 200.0, 0.05, 1e-2)
    b = _in_subprocess(OTHER_KERNELS, 200.0, 0.05, 1e-2)
    _agree(a, b)
    assert a["grooves"] == "explicit"


@pytest.mark.slow
def test_wide_grooves_survive_one_ulp():
    # the explicit model asked for: this scene's base radius is 100 pitches, auto's limit
    # itself (extra["auto"]["margin"] = 0), so theta (1 +- 1e-12) moves it across that limit
    # by 5e-13 -- a choice made on purpose at a stated margin, not a solver outcome
    a = solve_mesh(_grooved(200.0, 0.05), tol=1e-2, grooves="explicit")
    b = solve_mesh(_grooved(200.0, 0.05, 60.0 * (1 + 1e-12)), tol=1e-2, grooves="explicit")
    _agree(_summary(a), _summary(b))
    # every depth-continuation step converged with Newton iterations to spare
    assert a.extra["continuation_margin"] >= 3 and b.extra["continuation_margin"] >= 3


def test_auto_reports_its_margin():
    from mixwet.wetting.mesh.substrates.grooves import auto_choice

    # base radius = 100 pitches exactly (the 200-groove scene): on the limit, margin 0
    c = auto_choice(_grooved(200.0, 0.05))
    assert c["mode"] == "explicit" and c["limit_pitches"] == 100.0 and c["margin"] < 1e-12
    c = auto_choice(_grooved(100.0, 0.05))
    assert c["mode"] == "explicit" and c["margin"] == pytest.approx(0.5, rel=1e-12)
