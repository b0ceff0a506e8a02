"""Surface Evolver export of sinusoidally grooved scenes: the exported line integrands are
the substrate integrals (checked against direct quadrature), the exported starting mesh has
mixwet's energy and volume, and Evolver run on the export reaches mixwet's answer."""

import math
import re
import shutil
import subprocess

import numpy as np
import pytest

from mixwet.cli import main
from mixwet.errors import InputError
from mixwet.io.evolver import _start_mesh, fe_text, groove_rings_needed, write_fe
from mixwet.wetting.mesh.newton import DropProblem
from mixwet.wetting.scene import Scene
from mixwet.wetting.substrate import Grooved

# a drop ~6 grooves wide: pitch = 0.3 ~ base radius / 3, depth / pitch = 0.1, theta 70 deg
GROOVES = Grooved(pitch=0.3, depth=0.03)


def _scene(bond=0.0, **kw):
    return Scene(volume=1.0, surface_tension=1.0, contact_angle=70.0, density=bond, gravity=1.0,
                 substrate=GROOVES, **kw)


# ---------------------------------------------------------------- reading the .fe text

def _expr(text, bond):
    """Python callable of an exported Evolver expression in y (or x2)."""
    from scipy.special import ellipeinc

    code = text.replace("^", "**").replace("x2", "y")
    ns = {"sin": np.sin, "cos": np.cos, "sqrt": np.sqrt, "incompleteEllipticE": ellipeinc,
          "G": bond}
    return lambda y: eval(code, dict(ns, y=y))   # noqa: S307 - our own exported text


def _read(text):
    """(formula rhs, e1, c1, vertices (N, 3), on-constraint mask, edges (E, 2) 0-based,
    edge-on-constraint mask, faces (M, 3) signed 1-based edge ids)."""
    rhs = re.search(r"^formula: x3 = (.*)$", text, re.M).group(1)
    e1 = re.search(r"^e1: (.*)$", text, re.M).group(1)
    c1 = re.search(r"^c1: (.*)$", text, re.M).group(1)
    body = text.split("\nvertices\n")[1]
    vtx, rest = body.split("\nedges\n")
    edg, rest = rest.split("\nfaces\n")
    fac = rest.split("\nbodies\n")[0]
    V = [ln.split() for ln in vtx.strip().splitlines()]
    X = np.array([[float(t) for t in v[1:4]] for v in V])
    von = np.array(["constraint" in v for v in V])
    Eg = [ln.split() for ln in edg.strip().splitlines()]
    E = np.array([[int(t) - 1 for t in e[1:3]] for e in Eg])
    eon = np.array(["constraint" in e for e in Eg])
    F = np.array([[int(t) for t in ln.split()[1:4]] for ln in fac.strip().splitlines()])
    return rhs, e1, c1, X, von, E, eon, F


# ------------------------------------------------- the integrands are the right integrals

@pytest.mark.parametrize("bond", [0.0, 1.0])
def test_line_integrands_are_antiderivatives_of_the_substrate_integrals(bond):
    # The Green's-theorem integrands must satisfy -d(e1)/dy = w0 sqrt(1 + f'^2) - G rho f^2/2
    # and -d(c1)/dy = (y f' - f)/3 (module docstring), f from the Scene, not from the exporter.
    # Reference: 200-point Gauss-Legendre of those integrands over intervals of ~1 pitch
    # (analytic integrands: the rule is exact to round-off); 1e-12 leaves room for the
    # 17-digit constants in the file and Carlson's elliptic-integral round-off.
    gt, gw = np.polynomial.legendre.leggauss(200)

    def quad(g, y0, y1):
        yq = 0.5 * (y0 + y1) + 0.5 * (y1 - y0) * gt
        return 0.5 * (y1 - y0) * float(gw @ g(yq))

    sc = _scene(bond)
    rhs, e1, c1, *_ = _read(fe_text(sc, rings=10))
    f_file, e1f, c1f = _expr(rhs, bond), _expr(e1, bond), _expr(c1, bond)
    A, k = 0.5 * GROOVES.depth, 2 * math.pi / GROOVES.pitch      # scaled units: L = 1

    def f(y):
        return A * np.cos(k * y)

    def fp(y):
        return -A * k * np.sin(k * y)

    w0 = -math.cos(math.radians(70.0))
    ys = np.linspace(-1.3, 1.1, 9)           # 0.3 apart: one pitch each
    assert np.allclose(f_file(ys), A * np.cos(k * ys), rtol=0, atol=1e-15)
    for y0, y1 in zip(ys[:-1], ys[1:], strict=True):
        wall = quad(lambda y: w0 * np.sqrt(1 + fp(y) ** 2) - bond * f(y) ** 2 / 2, y0, y1)
        vol = quad(lambda y: (y * fp(y) - f(y)) / 3, y0, y1)
        assert -(e1f(y1) - e1f(y0)) == pytest.approx(wall, rel=1e-12, abs=1e-14)
        assert -(c1f(y1) - c1f(y0)) == pytest.approx(vol, rel=1e-12, abs=1e-14)


@pytest.mark.parametrize("bond", [0.0, 1.0])
def test_exported_start_mesh_has_mixwets_energy_and_volume(bond):
    # Evaluate the exported file as Evolver would (facet area, symmetric content
    # 1/6 v0.(v1 x v2), facet gravity G rho int z^2/2 n_z dA, and the constraint
    # integrals e1 dx, c1 dx along each contact-line edge in its file orientation by
    # 6-point Gauss) and compare with mixwet's discrete functional on the same start mesh.
    # Same rule, same points: agreement to round-off (1e-12 for sum order and the
    # 17-digit repr of the vertices).
    sc = _scene(bond)
    n = 10
    text = fe_text(sc, rings=n)
    rhs, e1, c1, X, von, E, eon, F = _read(text)
    e1f, c1f, f_file = _expr(e1, bond), _expr(c1, bond), _expr(rhs, bond)
    # contact line exactly on the substrate, and only its edges carry the constraint
    assert np.abs(X[von, 2] - f_file(X[von, 1])).max() < 1e-15
    assert np.array_equal(eon, von[E[:, 0]] & von[E[:, 1]]) and eon.sum() == von.sum() == 6 * n
    # facets -> vertex triples in their edge orientation
    head = lambda s: np.where(s > 0, E[np.abs(s) - 1, 0], E[np.abs(s) - 1, 1])  # noqa: E731
    T = np.stack([head(F[:, j]) for j in range(3)], 1)
    a, b, c = X[T[:, 0]], X[T[:, 1]], X[T[:, 2]]
    nn = np.cross(b - a, c - a)
    area = 0.5 * np.linalg.norm(nn, axis=1).sum()
    vol = np.einsum("mk,mk->", a, np.cross(b, c)) / 6.0
    z = np.stack([a[:, 2], b[:, 2], c[:, 2]], 1)
    grav = bond * (nn[:, 2] * (np.einsum("mi,mi->m", z, z) + z.sum(1) ** 2) / 48.0).sum()
    t, w = np.polynomial.legendre.leggauss(6)
    t, w = 0.5 * (t + 1), 0.5 * w
    P, Q = X[E[eon, 0]], X[E[eon, 1]]
    yq = P[:, 1:2] + t * (Q[:, 1:2] - P[:, 1:2])
    dx = Q[:, 0] - P[:, 0]
    line_E = float((dx * (e1f(yq) @ w)).sum())
    line_V = float((dx * (c1f(yq) @ w)).sum())
    # the contact-line edges run counter-clockwise seen from above (Green's orientation)
    assert 0.5 * np.sum(P[:, 0] * Q[:, 1] - Q[:, 0] * P[:, 1]) > 1.0
    m, groove = _start_mesh(sc, n)
    pr = DropProblem(m.X, m.D, m.T, m.line, sc.bond_number, groove.area, 1.0, groove=groove)
    ref = pr.parts(np.zeros(pr.N))
    assert area + grav + line_E == pytest.approx(ref["E"], rel=1e-12)
    assert vol + line_V == pytest.approx(ref["V"], rel=1e-12)
    # and the substrate terms matter at this depth (the test would see them missing)
    assert abs(line_V) > 1e-3 and abs(ref["V"] - 1.0) > 1e-3


def test_groove_export_refusals():
    with pytest.raises(InputError, match="rectangular"):
        fe_text(_scene().replace(substrate=Grooved(pitch=0.3, depth=0.03, profile="rectangular")))
    need = groove_rings_needed(_scene())
    with pytest.raises(InputError, match="rings"):
        fe_text(_scene(), rings=need - 1)
    assert "incompleteEllipticE" in fe_text(_scene(), rings=need)


def test_cli_export_fe_grooves(tmp_path, capsys):
    out = tmp_path / "g.fe"
    base = ["export-fe", "--volume", "1", "--surface-tension", "1", "--contact-angle", "70"]
    assert main(base + ["--grooves", "0.3,0.03", str(out)]) == 0
    t = out.read_text()
    assert "SYMMETRIC_CONTENT" in t and "formula: x3 = (0.015)*cos(" in t
    # the catalogue's CD polycarbonate is rectangular: one clear line, exit 2
    capsys.readouterr()
    assert main(base + ["--substrate", "grooved-polycarbonate", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "rectangular" in err
    # its sinusoidal variant exports for a drop a few grooves wide (V = 1e-17 m^3: base
    # radius ~2 um on the 1.6 um pitch); auto rings cover the groove crossings
    assert main(["export-fe", "--volume", "1e-17", "--surface-tension", "0.072",
                 "--contact-angle", "82", "--substrate",
                 "grooved-polycarbonate:profile=sinusoidal", str(out)]) == 0
    assert "incompleteEllipticE" in out.read_text()
    capsys.readouterr()
    assert main(base + ["--grooves", "0.05,0.01", "--rings", "8", str(out)]) == 2
    assert "rings" in capsys.readouterr().err


# ------------------------------------------------------------------ Evolver runs the file

needs_evolver = pytest.mark.skipif(shutil.which("evolver") is None, reason="evolver not installed")

_PRINT = ('printf "RESULT %.17g %.17g\\n", total_energy, body[1].volume;\n'
          'foreach edge ee where on_constraint 1 do printf "EDGE %.17g %.17g %.17g %.17g\\n", '
          'ee.vertex[1].x, ee.vertex[1].y, ee.vertex[2].x, ee.vertex[2].y;\n')


def _evolver(tmp_path, scene, cmd, rings=10, units="scaled"):
    """Run Evolver on the export with ``cmd``; each {PRINT} in it reports (energy, body
    volume, contact-line segments (k, 4)); also returns the negative-eigenvalue counts of
    any ``eigenprobe 0`` in ``cmd``."""
    fe = write_fe(scene, tmp_path / "g.fe", rings=rings, units=units)
    (tmp_path / "run.cmd").write_text(cmd.replace("{PRINT}", _PRINT) + "q\n")
    args = ["evolver", "-x", "-Q"] + (["-q"] if scene.bond_number > 0 else []) + [
        "-f", "run.cmd", fe.name]
    out = subprocess.run(args, cwd=tmp_path, capture_output=True, text=True, timeout=120).stdout
    blocks, neg = [], []
    for ln in out.splitlines():
        if ln.startswith("Eigencounts:"):
            neg.append(int(ln.split()[1]))
        if ln.startswith("RESULT"):
            blocks.append([*map(float, ln.split()[1:3]), []])
        elif ln.startswith("EDGE"):
            blocks[-1][2].append(list(map(float, ln.split()[1:])))
    assert blocks, out[-2000:]
    return [(E, V, np.array(S)) for E, V, S in blocks], neg


def _extent(S, axis):
    """Extent along ``axis`` of the contact-line segments S (k, 4: x0 y0 x1 y1) where they
    cross the footprint's centre line, mixwet's definition of the grooved diameters."""
    P0, P1 = S[:, :2], S[:, 2:]
    allp = np.concatenate([P0, P1])
    c = 0.5 * (allp.max(0) + allp.min(0))
    o = 1 - axis
    u0, u1 = P0[:, o] - c[o], P1[:, o] - c[o]
    hit = (u0 == 0) | (u0 * u1 < 0)
    t = np.where(u0[hit] == 0, 0.0, u0[hit] / np.where(u0[hit] == u1[hit], 1.0, u0[hit] - u1[hit]))
    v = P0[hit, axis] + t * (P1[hit, axis] - P0[hit, axis])
    return float(v.max() - v.min())


@pytest.mark.evolver
@needs_evolver
@pytest.mark.parametrize("bond,units", [(0.0, "scaled"), (1.0, "scaled"), (1.0, "si")])
def test_evolver_reads_mixwets_functional(tmp_path, bond, units):
    # Evolver's own evaluation of the exported start mesh: energy and body volume equal
    # mixwet's to round-off (measured 3e-16 relative; 1e-12 for 17-digit printing).
    sc = _scene(bond)
    if units == "si":   # a 1 uL water-like drop on 0.3 mm grooves, same shape numbers
        sc = sc.replace(volume=1e-9, surface_tension=0.072, density=1000.0, gravity=0.072 / 1e-3
                        ** 2 / 1000.0 * bond, substrate=Grooved(pitch=0.3e-3, depth=0.03e-3))
    ((E_se, V_se, _),), _ = _evolver(tmp_path, sc, "{PRINT}", units=units)
    m, groove = _start_mesh(sc, 10)
    pr = DropProblem(m.X, m.D, m.T, m.line, sc.bond_number, groove.area, 1.0, groove=groove)
    ref = pr.parts(np.zeros(pr.N))
    L, gam = (1e-3, 0.072) if units == "si" else (1.0, 1.0)
    assert E_se == pytest.approx(ref["E"] * gam * L * L, rel=1e-12)
    assert V_se == pytest.approx(ref["V"] * L ** 3, rel=1e-12)


@pytest.mark.evolver
@needs_evolver
@pytest.mark.parametrize("bond,depth,rings", [(0.0, 0.03, None), (1.0, 0.03, None),
                                              (0.0, 0.05, None)])
def test_evolver_runs_grooved_export_to_mixwets_answer(tmp_path, bond, depth, rings):
    import mixwet

    # Evolver: one refinement of the 10-ring export (331 -> 1261 vertices), gradient and
    # Newton (hessian) steps in the linear model, then quadratic elements (4921 points with
    # the edge midpoints) and three Newton steps -> report; one more refinement in the
    # quadratic model (19441 points) and three Newton steps -> report. Its resolution is
    # taken from the change between the two reports (measured: energy <= 2e-6, d_perp
    # <= 5e-6, d_par 2e-5 at depth 0.03 and 1.1e-4 at depth 0.05, relative).
    cmd = ("g 5; hessian; hessian; r; g 5; hessian; hessian;\nM 2\nhessian; hessian; hessian;\n"
           "{PRINT}r; hessian; hessian; hessian;\n{PRINT}eigenprobe 0\n")
    sc = _scene(bond).replace(substrate=Grooved(pitch=0.3, depth=depth))
    ((E1, _, S1), (E_se, V_se, S)), neg = _evolver(tmp_path, sc, cmd)
    # a true minimum: no negative Hessian eigenvalue (the lowest is the x-translation
    # along the grooves, ~1e-6, zero in the continuum); Evolver's early Newton steps may
    # warn of an indefinite Hessian before it gets there
    assert neg == [0]
    se = np.array([E_se, _extent(S, 0), _extent(S, 1)])
    res_se = np.abs(se / np.array([E1, _extent(S1, 0), _extent(S1, 1)]) - 1)
    # mixwet's answer is Richardson-extrapolated with its own error estimate (measured
    # 6.5e-4 / 8.1e-4 / 5.6e-4 at tol 1e-3; the depth-0.05 case used to stall in Newton on
    # its tol-chosen 40-ring level and ran at rings = 16: the finer levels now start on the
    # coarser solution, mesh.topography.remesh_on). The tolerance per quantity is that
    # estimate plus twice Evolver's last change.
    # Measured agreement: energy 1.9e-6 / 3.0e-6 / 7.6e-7; d_par 6.9e-5 / 1.1e-4 / 3.5e-5;
    # d_perp 3.7e-6 / 3.6e-6 / 6.5e-8 (the three cases in order).
    r = mixwet.solve(sc, method="mesh", grooves="explicit",
                     **({"tol": 1e-3} if rings is None else {"rings": rings}))
    assert r.error_estimate < 1.5e-3 and np.all(res_se < 5e-4)
    tol = r.error_estimate + 2 * res_se
    mx = np.array([r.energy, r.base_diameter_parallel, r.base_diameter_perpendicular])
    assert V_se == pytest.approx(1.0, rel=1e-10) and r.volume == pytest.approx(1.0, rel=1e-10)
    assert np.all(np.abs(se / mx - 1) <= tol), (se, mx, tol)
    # the anisotropy the grooves cause (0.5 % at Bo 0, 4 % at Bo 1, 1.3 % deeper) is
    # resolved by both: within 10 % of itself (measured 3 % / 0.3 % / 2 %)
    an_se, an_mx = se[1] / se[2] - 1, r.aspect_ratio - 1
    assert an_mx > 3e-3 and an_se == pytest.approx(an_mx, rel=0.1)
