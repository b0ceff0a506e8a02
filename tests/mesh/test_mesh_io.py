"""Interop: Surface Evolver datafile export (run by Evolver when installed), meshio export,
matplotlib render, and the export-fe / render CLI commands."""

import re
import shutil
import subprocess

import numpy as np
import pytest

from mixwet.cli import main
from mixwet.errors import InputError
from mixwet.io.evolver import contact_line_extents, fe_text, line_edges_command, write_fe
from mixwet.wetting.mesh import solve_mesh
from mixwet.wetting.mesh.build import build_from_profile, cap_profile
from mixwet.wetting.mesh.newton import DropProblem
from mixwet.wetting.mesh.substrates.chemical import chemical_problem
from mixwet.wetting.scene import Scene
from mixwet.wetting.substrate import Grooved, Striped

FLAT_G = Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0, density=1.0, gravity=1.0)
STRIPED = Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0,
                substrate=Striped(period=0.5, width=0.25, contact_angle=75.0))
# the benchmark's striped scene (benchmarks/bench_mesh.py): one wettable stripe about as wide
# as the drop, edges smoothed over 0.3, so that the minimum near the start is unique and
# resolved by both codes' meshes; and a stripe off the origin
WIDE = Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0,
             substrate=Striped(period=3.0, width=1.0, contact_angle=50.0))
WIDE_DELTA = 0.3
OFFSET = STRIPED.replace(substrate=Striped(period=0.5, width=0.25, contact_angle=75.0, offset=0.3))

_PRINT = ('cx := avg(vertex where on_constraint 1, x); cy := avg(vertex where on_constraint 1, y);\n'
          'printf "RESULT %.15f %.15f\\n", total_energy, '
          'avg(vertex where on_constraint 1, sqrt((x-cx)^2+(y-cy)^2));\n')


def _evolver(tmp_path, fe, cmd, gravity):
    (tmp_path / "run.cmd").write_text(cmd)
    args = ["evolver", "-x", "-Q"] + (["-q"] if gravity else []) + ["-f", "run.cmd", fe.name]
    out = subprocess.run(args, cwd=tmp_path, capture_output=True, text=True, timeout=300).stdout
    return [tuple(map(float, ln.split()[1:])) for ln in out.splitlines() if ln.startswith("RESULT")]


def test_fe_file_structure():
    t = fe_text(FLAT_G, rings=4)
    nv = len(re.findall(r"^\d+ \S+ \S+ \S+(  constraint 1)?$", t.split("edges")[0], re.M))
    assert nv == 1 + 3 * 4 * 5                       # hexagonal ring mesh: 1 + 3 n (n + 1)
    assert t.count("constraint 1\n") >= 1 and "gravity_constant 1.0" in t and "volume 1.0" in t
    # 6n contact-line vertices and edges carry the constraint
    assert len(re.findall(r"^\d+ \d+ \d+  constraint 1$", t, re.M)) == 24


def test_fe_rejects_bad_input():
    with pytest.raises(InputError):
        fe_text(FLAT_G, rings=1)
    with pytest.raises(InputError):
        fe_text(FLAT_G, units="furlongs")
    # sinusoidal grooves export, but not with fewer rings than two contact-line vertices
    # per groove crossing; rectangular grooves have corners Evolver cannot constrain
    grooved = Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0,
                    substrate=Grooved(pitch=0.1, depth=0.05))
    with pytest.raises(InputError, match="rings"):
        fe_text(grooved, rings=8)
    with pytest.raises(InputError, match="rectangular|corner"):
        fe_text(grooved.replace(substrate=Grooved(pitch=0.1, depth=0.05, profile="rectangular")))


needs_evolver = pytest.mark.skipif(shutil.which("evolver") is None, reason="evolver not installed")


@pytest.mark.evolver
@needs_evolver
def test_evolver_energy_of_exported_mesh_matches(tmp_path):
    # The exported functional is the one mixwet minimises: on the same (starting) mesh
    # both programs' energies agree to quadrature-level precision (both 6-point Gauss on
    # the contact line; 1e-9 leaves room for Evolver's 15-digit printing and sum order).
    # The start mesh sits where solve_mesh puts it: centred on the stripe at y = offset.
    for scene, delta in ((FLAT_G, None), (STRIPED, None), (WIDE, WIDE_DELTA), (OFFSET, None)):
        fe = write_fe(scene, tmp_path / "s.fe", rings=6, delta=delta)
        (E_se, _), = _evolver(tmp_path, fe, _PRINT + "q\n", scene.bond_number > 0)
        pb = chemical_problem(scene, delta)
        r, z, _ = cap_profile(pb.start_angle)
        m = build_from_profile(r, z, 6)
        m.X[:, 1] += pb.y0
        pr = DropProblem(m.X, m.D, m.T, m.line, scene.bond_number, pb.wall, 1.0)
        assert E_se == pytest.approx(pr.parts(np.zeros(pr.N))["E"], rel=1e-9)


def test_striped_export_starts_centred_on_the_stripe():
    # solve_mesh centres the drop on the stripe at y = offset (the symmetric position); the
    # export must start there too, or Evolver may settle in another metastable state
    t = fe_text(OFFSET, rings=4)
    rows = [ln.split() for ln in t.split("\nvertices\n")[1].split("\nedges\n")[0].splitlines()
            if ln.endswith("constraint 1")]
    y = np.array([float(v[2]) for v in rows])
    assert len(y) == 24 and 0.5 * (y.max() + y.min()) == pytest.approx(0.3, abs=1e-12)


def test_contact_line_extents_of_straight_edges_is_mixwets_measure_on_vertices():
    # linear model: the midpoint is the chord midpoint; this 4-ring line has a vertex on
    # each centre line, where mixwet's cubic crossing (_extent) returns that vertex, so
    # the two measures agree to round-off
    from mixwet.wetting.mesh.measure import _extent

    r = solve_mesh(WIDE, rings=4, delta=WIDE_DELTA, extrapolate=False)
    P = r.extra["contact_line"][:, :2]
    Q = np.roll(P, -1, axis=0)
    E = np.concatenate([P, Q, 0.5 * (P + Q)], 1)
    c = 0.5 * (P.max(0) + P.min(0))
    d = contact_line_extents(E)
    assert d == pytest.approx((_extent(P, 0, c[1]), _extent(P, 1, c[0])), rel=1e-14)
    with pytest.raises(InputError, match="edges"):
        contact_line_extents(E[:, :4])


@pytest.mark.evolver
@needs_evolver
def test_evolver_runs_export_to_the_same_answer(tmp_path):
    # Evolver refines the exported rho g / gamma = 1 drop once and converges in its
    # quadratic model: its base radius must match mixwet's extrapolated one within the
    # combined error (Evolver quadratic r2 ~ 2.5e-5 per surface-evolver.md; mixwet 1e-5).
    fe = write_fe(FLAT_G, tmp_path / "g.fe", rings=6)
    cmd = "g 5; hessian; hessian; r; g 5; hessian; hessian; M 2\nhessian; hessian; hessian;\n" + _PRINT + "q\n"
    (E_se, a_se), = _evolver(tmp_path, fe, cmd, True)
    r = solve_mesh(FLAT_G, tol=1e-5)
    assert a_se == pytest.approx(r.base_radius, rel=1e-4)
    assert E_se == pytest.approx(r.energy, rel=1e-4)
    # and both sit on the axisymmetric reference (surface-evolver.md: a = 1.0252405886)
    assert a_se == pytest.approx(1.0252405886, rel=1e-4)


@pytest.mark.evolver
@needs_evolver
def test_evolver_runs_striped_export_to_mixwets_answer(tmp_path):
    # The benchmark's striped drop: Evolver refines the 2-ring export three times in the linear
    # model (g 5; hessian; hessian each), goes quadratic (3169 points) and reports, refines
    # once more (12481 points) and reports again. Diameters through the footprint centre from
    # the contact-line edges, as mixwet measures its own (contact_line_extents).
    fe = write_fe(WIDE, tmp_path / "w.fe", rings=2, delta=WIDE_DELTA)
    rep = ('printf "RESULT %.15f 0\\n", total_energy;\n' + line_edges_command(True))
    cmd = ("for ( lev := 1 ; lev <= 3 ; lev += 1 ) { r; g 5; hessian; hessian; }\nM 2\n"
           "hessian; hessian; hessian;\n" + rep + "r; hessian; hessian; hessian;\n" + rep + "eigenprobe 0\nq\n")
    (tmp_path / "run.cmd").write_text(cmd)
    out = subprocess.run(["evolver", "-x", "-Q", "-f", "run.cmd", fe.name], cwd=tmp_path,
                         capture_output=True, text=True, timeout=300).stdout
    blocks = out.split("RESULT")[1:]
    assert len(blocks) == 2, out[-2000:]
    se = []
    for b in blocks:
        E = float(b.split()[0])
        edges = [list(map(float, ln.split()[1:])) for ln in b.splitlines() if ln.startswith("EDGE")]
        se.append(np.array([E, *contact_line_extents(edges)]))
    # a strict local minimum: the quadratic model's Hessian has no negative eigenvalue
    assert re.search(r"Eigencounts:\s+0 <", out), out[-1000:]
    # Evolver's last refinement changes energy and diameters by < 2e-6 (measured 1.6e-7,
    # 3.6e-7, 7.8e-7): its r4 answer is converged far below mixwet's error here
    change = np.abs(se[1] / se[0] - 1)
    assert np.all(change < 2e-6), change
    # mixwet at 24 rings (levels 12/24/48), extrapolated: within its own error estimate of
    # Evolver's answer (measured errors: energy 1.3e-6, D_par 7.2e-5, D_perp 1.5e-6, against
    # an estimate of 9.6e-5), and that estimate is small (< 1.5e-4) so the check has teeth
    r = solve_mesh(WIDE, rings=24, delta=WIDE_DELTA)
    mx = np.array([r.energy, r.base_diameter_parallel, r.base_diameter_perpendicular])
    assert r.error_estimate < 1.5e-4
    assert np.all(np.abs(mx / se[1] - 1) <= r.error_estimate + 2 * change), (mx, se[1])
    # the anisotropy the stripe causes (D_par / D_perp - 1 = 0.21) agrees to 1e-4 relative
    assert r.aspect_ratio == pytest.approx(se[1][1] / se[1][2], rel=1e-4)
    assert r.aspect_ratio - 1 > 0.2


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # meshio STL reader size check
@pytest.mark.parametrize("suffix", [".vtu", ".ply", ".obj", ".stl"])
def test_meshio_round_trip(tmp_path, suffix):
    meshio = pytest.importorskip("meshio")
    from mixwet.io.meshexport import export_mesh

    r = solve_mesh(FLAT_G, rings=4)
    p = export_mesh(r, tmp_path / f"drop{suffix}")
    m = meshio.read(p)
    X, T = r.mesh
    tri = m.cells_dict["triangle"]
    assert len(tri) == len(T)
    # same surface: equal point clouds (STL stores float32 and duplicates points)
    assert np.allclose(np.sort(np.unique(m.points[:, 2].round(5))),
                       np.sort(np.unique(X[:, 2].round(5))), atol=1e-5)


def test_meshio_bad_suffix(tmp_path):
    from mixwet.io.meshexport import export_mesh

    with pytest.raises(InputError):
        export_mesh(solve_mesh(FLAT_G, rings=4), tmp_path / "drop.xyz")


def test_render_writes_png(tmp_path):
    pytest.importorskip("matplotlib")
    from mixwet.io.render import render_drop

    r = solve_mesh(STRIPED, rings=4)
    fig = render_drop(r, tmp_path / "d.png")
    assert (tmp_path / "d.png").stat().st_size > 10_000 and len(fig.axes) >= 3


def test_cli_export_fe_and_render(tmp_path, capsys):
    out = tmp_path / "c.fe"
    assert main(["export-fe", "--volume", "1", "--surface-tension", "1", "--contact-angle", "60",
                 "--stripes", "0.5,0.25,75", str(out)]) == 0
    assert "W_STRIPE" in out.read_text()
    png = tmp_path / "c.png"
    assert main(["render", "--volume", "9uL", "--surface-tension", "0.072", "--contact-angle", "70",
                 "--tol", "1e-3", "--out", str(png), "--mesh-out", str(tmp_path / "c.vtu")]) == 0
    assert png.exists() and (tmp_path / "c.vtu").exists()
    # bad substrate parameters: one line, exit 2
    capsys.readouterr()
    assert main(["export-fe", "--volume", "1", "--surface-tension", "1", "--contact-angle", "60",
                 "--stripes", "1,2,30", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "width" in err
