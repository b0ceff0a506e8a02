"""Surface Evolver datafile export of a scene (flat, chemically striped or sinusoidally
grooved substrate).

The datafile follows the layout of Evolver's ``mound.fe`` example: the liquid-vapour
surface as vertices, oriented edges and facets; the contact line on ``constraint 1`` (the
substrate) whose line integrands carry everything the missing substrate facets would;
one body of fixed volume with the liquid density and ``gravity_constant`` g. The starting
surface is mixwet's ring mesh on the spherical cap, so Evolver starts next to the answer.

Units: ``units="scaled"`` (default) writes lengths in units of L = V^(1/3) and energies
in gamma L^2 (volume 1, tension 1, gravity constant = Bond number); Evolver's built-in
tolerances are absolute, so O(1) numbers are what it expects. ``units="si"`` writes
metres, N/m and kg/m^3 as given.

Flat and striped substrates
---------------------------
Constraint 1 is z = 0. With x along the stripes the wall tension w(y) = gamma_sl -
gamma_sv depends on y only, so by Green's theorem on the footprint F (boundary dF taken
counter-clockwise seen from above)

    int_F w(y) dA = - loop_dF W(y) dx,      W' = w,                          (1)

and the ``energy`` integrand is e1 = -W(y) (the device of :mod:`mixwet.wetting.mesh.wall`).
The substrate adds nothing to the volume or to the gravity term (z = 0 there).

Sinusoidal grooves: the line integrands
---------------------------------------
Constraint 1 is z = f(y) = (d/2) cos(k y), k = 2 pi / pitch, grooves along x. The drop
is bounded by the liquid-vapour facets S and the wetted substrate patch B = {(x, y, f(y)):
(x, y) in F}; its outward (liquid-to-solid) normal with the projected-area element is
n dA = (0, f'(y), -1) dx dy. Every substrate integral below is of the form int_F g(y) dx dy
and so becomes the line integral (1) of an antiderivative G' = g.

* Wall energy. The true area element of B is |n| dx dy = sqrt(1 + f'^2) dx dy, so the
  wall energy is int_F w0 sqrt(1 + f'^2) dx dy with w0 = gamma_sl - gamma_sv =
  -gamma cos(theta_Y). With f'^2 = m sin^2(k y), m = (k d/2)^2,

      W_A(y) = w0 int_0^y sqrt(1 + m sin^2(k t)) dt = (w0 / k) E(k y | -m),

  E(phi | m) = int_0^phi sqrt(1 - m sin^2 t) dt the incomplete elliptic integral of the
  second kind (Evolver's ``incompleteEllipticE(phi, m)``, valid for m < 0 and any phi).
  Integrand e1 = -W_A(y).

* Volume. With ``SYMMETRIC_CONTENT`` Evolver computes the facet part of the volume as
  (1/3) int_S X . n dA (the same 1/6 a . (b x c) per facet that mixwet sums). The
  divergence theorem with X/3 over the closed surface S + B gives the missing part
  (1/3) int_B X . n dA = int_F (y f' - f) / 3 dx dy, hence

      W_V(y) = int_0^y (t f'(t) - f(t)) / 3 dt = (d/6) (y cos(k y) - (2/k) sin(k y)),

  (integration by parts: int t f' = t f - int f). Content integrand c1 = -W_V(y).
  Evolver adds a constraint content integral to the body along each edge in the
  orientation of the body's facet that contains it (manual 2.70, sec. 16.5.3); the
  facets are written with outward normals, so the contact-line edges run counter-
  clockwise seen from above, the orientation of (1).

* Gravity. Evolver's body gravity is G rho int_S (z^2 / 2) k . n dA over the facets
  (manual, sec. 5: the flux of (0, 0, z^2/2), whose divergence is z). Over B, k . n dA =
  -dx dy, so the missing part is int_F (-f^2 / 2) dx dy, i.e.

      W_G(y) = -int_0^y f^2 / 2 dt = -(d^2 / 16) (y + sin(2 k y) / (2 k)),

  and energy integrand -G rho W_G(y) (written with Evolver's ``G`` so that the ``G``
  command still scales all of gravity).

So e1 = -W_A(y) - G rho W_G(y), c1 = -W_V(y) (e2 = e3 = c2 = c3 = 0): the same three
footprint fields and the same Green's-theorem polygon integrals that mixwet's explicit
groove model minimises (:mod:`mixwet.wetting.mesh.substrates.grooves`), evaluated on
each contact-line edge by 6-point Gauss quadrature in both programs
(``INTEGRAL_ORDER_1D 11``). On any mesh whose contact-line vertices lie on z = f(y) the
exported functional therefore equals mixwet's discrete one up to quadrature round-off,
which the tests check on the starting mesh.

Rectangular grooves are refused: their profile has corners (f' jumps from 0 to the side
slope), where Evolver's constraint projection and its Hessian of the line integrands are
undefined and the contact line pins by the Gibbs criterion rather than by an energy
minimum; mixwet itself has no explicit model of them to compare against (only the
effective anisotropic one). A smoothed corner would be a different substrate whose
answer depends on the smoothing, so it is not offered as an export of the scene.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .._validate import choice
from ..errors import InputError
from ..physics import wall_tension

__all__ = ["fe_text", "write_fe", "groove_rings_needed", "line_edges_command",
           "contact_line_extents"]


def _wenzel_angle(scene) -> float:
    """Starting cap angle [deg] on grooves: Wenzel cos = r cos(theta_Y), as solve_mesh."""
    cw = scene.substrate.roughness * math.cos(math.radians(float(scene.contact_angle)))
    return math.degrees(math.acos(max(-0.999, min(0.999, cw))))


def groove_rings_needed(scene) -> int:
    """Fewest rings of the starting mesh on a grooved ``scene``: 2 contact-line vertices
    per groove crossing, the floor ``solve_mesh`` applies to its coarsest level (the
    perimeter crosses ~4 a / pitch grooves, a the cap base radius; n rings put 6 n
    vertices on the line).

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> from mixwet.wetting.substrate import Grooved
    >>> groove_rings_needed(Scene(volume=1.0, surface_tension=1.0, contact_angle=70.0,
    ...                           substrate=Grooved(pitch=0.3, depth=0.05)))
    9
    """
    from ..wetting.mesh.build import cap_radius

    th = float(scene.contact_angle)
    a = cap_radius(float(scene.volume), th) * math.sin(math.radians(th))
    return max(2, math.ceil(8.0 * a / (3.0 * scene.substrate.pitch) - 1e-12))


def _is_grooved(sub) -> bool:
    from ..wetting.substrate import Grooved

    return isinstance(sub, Grooved) and sub.depth > 0.0


def _check_grooves(scene, rings):
    sub = scene.substrate
    if sub.profile != "sinusoidal":
        raise InputError("substrate", sub, "Flat, Striped or sinusoidal Grooved for Surface "
                         "Evolver export: a rectangular profile has corners where Evolver's "
                         "constraint projection and Hessian are undefined and the line pins by "
                         "the Gibbs criterion (mixwet models it only effectively); use "
                         "profile='sinusoidal' (e.g. 'grooved-polycarbonate:profile=sinusoidal')")
    need = groove_rings_needed(scene)
    if rings < need:
        raise InputError("rings", rings, f"an integer >= {need} for this grooved scene (2 "
                         "contact-line vertices per groove crossing; the drop is "
                         f"~{need * 3 / 4:.3g} pitches wide)")


def _wall_expr(scene, L, gamma, delta):
    """Evolver expression of W(y) for lengths in units of L [m] and tension in gamma [N/m]."""
    from ..wetting.substrate import Flat, Grooved, Striped

    sub = scene.substrate
    wb = float(wall_tension(gamma, float(scene.contact_angle)))
    if isinstance(sub, Flat) or (isinstance(sub, Grooved) and sub.depth == 0.0):
        return f"(({wb!r})*y)", {"WALLT": wb}
    if isinstance(sub, Striped):
        ws = float(wall_tension(gamma, sub.contact_angle))
        narrow = min(sub.width, sub.period - sub.width)
        d = (0.1 * narrow if delta is None else float(delta)) / L
        P, W, off = sub.period / L, sub.width / L, sub.offset / L
        hw = 0.5 * W
        j = f"floor((y-({off!r}))/({P!r})+0.5)"
        u = f"(y-({off!r})-{j}*({P!r}))"

        def Q(t):  # antiderivative of the C2 smoothstep, as mixwet.wetting.mesh.wall._Q
            c = f"minimum(maximum({t},0),1)"
            return f"({c}^4*(2.5+{c}*(-3+{c}))+maximum({t}-1,0))"

        F = (f"(({d!r})*({Q(f'(({u})+({hw!r}))/({d!r})+0.5')}-{Q(f'(({u})-({hw!r}))/({d!r})+0.5')})"
             f"-({hw!r}))")
        return f"(({wb!r})*y+({ws - wb!r})*({j}*({W!r})+{F}))", {"W_BASE": wb, "W_STRIPE": ws}
    raise InputError("substrate", sub, "Flat, Striped or sinusoidal Grooved for Surface "
                     "Evolver export")


def _groove_exprs(scene, L, gamma, rho):
    """Constraint formula, energy and content integrands on z = f(y) (see module docstring)
    for lengths in units of L [m], tension gamma [N/m] and density rho [kg/m^3]."""
    sub = scene.substrate
    w0 = float(wall_tension(gamma, float(scene.contact_angle)))
    A = 0.5 * sub.depth / L
    k = 2.0 * math.pi * L / sub.pitch
    m = (A * k) ** 2
    formula = f"x3 = ({A!r})*cos(({k!r})*x2)"
    WA = f"(({w0 / k!r})*incompleteEllipticE(({k!r})*y,({-m!r})))"
    WG = f"(({-A * A / 4.0!r})*(y+sin(({2 * k!r})*y)/({2 * k!r})))"
    WV = f"(({A / 3.0!r})*(y*cos(({k!r})*y)-({2.0 / k!r})*sin(({k!r})*y)))"
    consts = {"W_WALL": w0, "GROOVE_AMPLITUDE": A, "GROOVE_WAVENUMBER": k}
    return formula, f"-{WA}-G*({rho!r})*{WG}", f"-{WV}", consts


def _start_mesh(scene, rings, delta=None):
    """Scaled (L = V^(1/3)) starting ring mesh of the export: the cap at the start angle
    solve_mesh uses, laid onto the grooves by z += f(y) u^2 (u the ring coordinate,
    0 at the apex, 1 on the line) as solve_mesh does, or centred on the stripe at
    y = offset as solve_mesh does on stripes (the symmetric position: a start elsewhere
    can send Evolver to another metastable state). Returns (mesh, groove or None)."""
    from ..wetting.mesh.build import build_from_profile, cap_profile

    L = float(scene.volume) ** (1.0 / 3.0)
    groove = None
    y0 = 0.0
    if _is_grooved(scene.substrate):
        from ..wetting.mesh.substrates.grooves import GrooveSurface

        sub = scene.substrate
        groove = GrooveSurface(sub.pitch / L, sub.depth / L,
                               float(wall_tension(1.0, float(scene.contact_angle))))
        theta0 = _wenzel_angle(scene)
    else:
        from ..wetting.mesh.substrates.chemical import chemical_problem

        problem = chemical_problem(scene, delta)
        theta0, y0 = problem.start_angle, problem.y0
    r, z, _ = cap_profile(theta0, 1.0)
    m = build_from_profile(r, z, int(rings))
    if y0:
        m.X[:, 1] += y0
    if groove is not None:
        u2 = np.hypot(m.uv[:, 0], m.uv[:, 1]) ** 2
        m.X[:, 2] += groove.f(m.X[:, 1]) * u2
    return m, groove


def fe_text(scene, *, rings: int = 8, units: str = "scaled", delta: float | None = None) -> str:
    """Surface Evolver datafile text for ``scene``.

    Parameters
    ----------
    scene : Scene
        A scalar scene on a Flat, Striped or sinusoidal Grooved substrate.
    rings : int
        Rings of the starting mesh (6 rings -> 127 vertices), >= 2; on grooves at least
        :func:`groove_rings_needed` (2 contact-line vertices per groove crossing).
    units : {"scaled", "si"}
        Scaled (L = V^(1/3), gamma = 1) or SI numbers in the file.
    delta : float, optional
        Stripe-edge smoothing width [m] (default as in ``solve_mesh``).

    Returns
    -------
    str

    Raises
    ------
    InputError
        Bad options, a batch or spreading scene, rectangular grooves, or too few rings for
        the grooves.

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> t = fe_text(Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0), rings=2)
    >>> "constraint 1" in t and "volume 1" in t
    True
    """
    units = choice("units", units, ["scaled", "si"])
    if int(rings) != rings or rings < 2:
        raise InputError("rings", rings, "an integer >= 2")
    if scene.is_batch:
        raise InputError("scene", "batch scene", "a scalar scene")
    if scene.spreads:
        raise InputError("scene.spreads", True, "a partially wetting scene (finite contact "
                         "angle): a spreading liquid has no drop to export")
    grooved = _is_grooved(scene.substrate)
    if grooved:
        _check_grooves(scene, int(rings))
    V = float(scene.volume)
    L = V ** (1.0 / 3.0)
    m, _ = _start_mesh(scene, int(rings), delta)
    si = units == "si"
    gamma = float(scene.surface_tension) if si else 1.0
    if si:
        G, rho, vol = float(scene.gravity), float(scene.density), V
    else:
        G, rho, vol = float(scene.bond_number), 1.0, 1.0
    if grooved:
        formula, energy, content, consts = _groove_exprs(scene, 1.0 if si else L, gamma, rho)
    else:
        expr, consts = _wall_expr(scene, 1.0 if si else L, gamma, delta)
        formula, energy, content = "x3 = 0", f"-{expr}", None
    X = m.X * (L if si else 1.0)
    T = m.T
    # oriented edges, each stored once; facets reference them with a sign
    e = np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]])
    key = np.sort(e, 1)
    uniq, inv = np.unique(key, axis=0, return_inverse=True)
    inv = inv.ravel()
    first = np.full(len(uniq), -1)
    first[inv[::-1]] = np.arange(len(e))[::-1]
    E = e[first]                                   # orientation of first occurrence
    sign = np.where((e == E[inv]).all(1), 1, -1)
    fe = ((inv + 1) * sign).reshape(3, -1).T       # (M, 3) signed edge ids
    online = np.zeros(len(X), bool)
    online[m.line] = True
    what = ("the grooved substrate z = f(y); line integrands: true wetted-area energy, "
            "substrate gravity, substrate volume" if grooved else
            "the substrate z = 0; the line integrand is the wetted-area energy")
    lines = [
        f"// mixwet export: V = {V!r} m^3, gamma_lv = {float(scene.surface_tension)!r} N/m, "
        f"theta = {float(scene.contact_angle)!r} deg, rho = {float(scene.density)!r} kg/m^3, "
        f"g = {float(scene.gravity)!r} m/s^2, substrate = {scene.substrate!r}",
        f"// units: {'SI' if si else f'scaled: length L = V^(1/3) = {L!r} m, tension 1'}",
        *(f"// {k} = {v!r}" for k, v in consts.items()),
        *(["SYMMETRIC_CONTENT  // facet volume (1/3) X.n dA, as mixwet"] if grooved else []),
        f"gravity_constant {G!r}",
        "INTEGRAL_ORDER_1D 11  // 6-point Gauss on the contact line, as mixwet's wall term",
        "",
        f"constraint 1  // {what}",
        f"formula: {formula}",
        "energy:",
        f"e1: {energy}",
        "e2: 0",
        "e3: 0",
    ]
    if content is not None:
        lines += ["content:", f"c1: {content}", "c2: 0", "c3: 0"]
    lines += ["", "vertices"]
    for i, (x, y, zz) in enumerate(X.tolist()):
        lines.append(f"{i + 1} {x!r} {y!r} {zz!r}" + ("  constraint 1" if online[i] else ""))
    lines += ["", "edges"]
    for k, (a, b) in enumerate(E.tolist()):
        lines.append(f"{k + 1} {a + 1} {b + 1}" + ("  constraint 1" if online[a] and online[b]
                                                   else ""))
    lines += ["", "faces"]
    for k, (a, b, c) in enumerate(fe.tolist()):
        lines.append(f"{k + 1} {a} {b} {c}" + (f" tension {gamma!r}" if gamma != 1.0 else ""))
    lines += ["", "bodies",
              "1 " + " ".join(str(k + 1) for k in range(len(fe))) + f"  volume {vol!r} "
              f"density {rho!r}", "", "read", ""]
    return "\n".join(lines)


def write_fe(scene, path, **options) -> Path:
    """Write :func:`fe_text` to ``path``; returns the path. Options as for :func:`fe_text`."""
    p = Path(path)
    p.write_text(fe_text(scene, **options))
    return p


def line_edges_command(quadratic: bool = False) -> str:
    """Evolver command that prints every contact-line edge of the exported drop as one line
    ``EDGE x1 y1 x2 y2 xm ym``: its end points and its midpoint (the midpoint vertex of the
    quadratic model, ``M 2``; the chord midpoint in the linear model). Feed the rows to
    :func:`contact_line_extents`.

    Examples
    --------
    >>> "midv" in line_edges_command(True), "midv" in line_edges_command(False)
    (True, False)
    """
    mid = ("vertex[ee.midv].x, vertex[ee.midv].y" if quadratic else
           "(ee.vertex[1].x+ee.vertex[2].x)/2, (ee.vertex[1].y+ee.vertex[2].y)/2")
    return ('foreach edge ee where on_constraint 1 do printf "EDGE %.15g %.15g %.15g %.15g '
            '%.15g %.15g\\n", ee.vertex[1].x, ee.vertex[1].y, ee.vertex[2].x, ee.vertex[2].y, '
            f"{mid};\n")


def contact_line_extents(edges) -> tuple[float, float]:
    """Base diameters (along x, along y) of a contact line given as Evolver edges: the
    extent of the line where it crosses the footprint's centre lines y = c_y and x = c_x,
    c the centre of the end points' bounding box, on Evolver's own edges. mixwet measures
    its line (:func:`mixwet.wetting.mesh.measure.footprint_and_angles` on patterned
    substrates) through the same centre lines, but reads each crossing off a cubic through
    four line vertices rather than the straight edge: the two agree where a vertex lies on
    each centre line.

    Each edge is the quadratic through its end points A, B and midpoint M (Evolver's
    quadratic model), P(t) = A + t (4M - 3A - B) + t^2 (2A + 2B - 4M), t in [0, 1]; with M
    the chord midpoint this is the straight edge of the linear model. The maximum of the
    end points alone (what ``max(vertex, y) - min(vertex, y)`` gives) is not this: Evolver's
    line vertices slide along the line, so the extreme point usually falls between two
    vertices (measured: 1.1e-5 relative low in the perpendicular diameter of the benchmark's
    striped drop, 27937 vertices).

    Parameters
    ----------
    edges : array_like (k, 6)
        Rows x1 y1 x2 y2 xm ym [length], as printed by :func:`line_edges_command`.

    Returns
    -------
    (float, float)
        Diameters along x and along y [length].

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 2 * np.pi, 7)     # six quadratic edges through points of the unit circle
    >>> tm = 0.5 * (t[:-1] + t[1:])
    >>> E = np.stack([np.cos(t[:-1]), np.sin(t[:-1]), np.cos(t[1:]), np.sin(t[1:]),
    ...               np.cos(tm), np.sin(tm)], 1)
    >>> [round(d, 6) for d in contact_line_extents(E)]   # the vertices alone span 1.732 in y
    [2.0, 2.0]
    """
    S = np.asarray(edges, float)
    if S.ndim != 2 or S.shape[1] != 6 or len(S) < 3:
        raise InputError("edges", S.shape, "an array of shape (k, 6), k >= 3: x1 y1 x2 y2 xm ym")
    A, B, M = S[:, 0:2], S[:, 2:4], S[:, 4:6]
    P = np.concatenate([A, B])
    c = 0.5 * (P.max(0) + P.min(0))
    b1, b2 = 4 * M - 3 * A - B, 2 * A + 2 * B - 4 * M      # P(t) = A + b1 t + b2 t^2
    out = []
    for axis in (0, 1):
        o = 1 - axis
        c0, c1, c2 = A[:, o] - c[o], b1[:, o], b2[:, o]
        disc = c1 * c1 - 4 * c2 * c0
        ok = disc >= 0
        q = -0.5 * (c1 + np.copysign(np.sqrt(np.where(ok, disc, 0.0)), c1))
        with np.errstate(divide="ignore", invalid="ignore"):
            ts = np.stack([q / c2, c0 / q], 1)          # the stable pair of roots
        good = ok[:, None] & np.isfinite(ts) & (ts >= -1e-12) & (ts <= 1 + 1e-12)
        k, j = np.nonzero(good)
        tt = ts[k, j]
        v = A[k, axis] + tt * (b1[k, axis] + tt * b2[k, axis])
        if v.size < 2:
            raise InputError("edges", "a line that does not cross its centre lines",
                             "a closed contact line around its centre")
        out.append(float(v.max() - v.min()))
    return out[0], out[1]
