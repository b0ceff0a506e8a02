"""solve_mesh: the triangulated-surface tier's entry, and the choice of substrate model.

solve_mesh checks its options and hands the scene to its substrate model (the layer above
the minimiser, :mod:`.substrates`): flat and striped substrates
(:mod:`.substrates.chemical`) build one :class:`.problem.MeshProblem` and solve it with the
level loop (:mod:`.levels`); grooved ones go to :func:`solve_grooved`, which chooses the
explicit model (:mod:`.substrates.grooves`), the effective one (:mod:`.substrates.effective`)
or, for "auto", the explicit one with the effective one as its fallback. The models are
drivers: they build problems and call the level loop; nothing below them knows which
substrate it solves.
"""

from __future__ import annotations

import time

from ..._validate import choice, in_range
from ...errors import ConvergenceError, InputError
from ..result import DropResult
from ..substrate import Grooved
from .newton import newton_gtol
from .richardson import rings_for_tol
from .substrates.chemical import solve_chemical
from .substrates.effective import solve_grooved_effective
from .substrates.grooves import auto_choice, effective_applies, solve_grooved_explicit

__all__ = ["solve_mesh", "solve_grooved", "newton_gtol", "rings_for_tol"]

_DEFAULT_TOL = 1e-4   # the tol of solve_mesh when neither tol nor rings is given


def solve_grooved(scene, tol: float | None, grooves: str = "auto", *, rings: int | None = None,
                  extrapolate: bool = True, delta: float | None = None, gtol: float | None = None,
                  maxiter: int = 60, band_start=None) -> DropResult:
    """Drop on a grooved substrate (depth > 0) through the model ``grooves`` names.

    "explicit" and "effective" call that model's driver. "auto" takes the explicit model
    for drops of base radius up to AUTO_EXPLICIT_PITCHES pitches and the effective one
    above (:func:`.substrates.grooves.auto_choice`, recorded with its margin in
    ``extra["auto"]``); where both apply and the explicit solve raises a ConvergenceError,
    the effective model answers and ``extra["explicit_failure"]`` says why. Options as
    :func:`solve_mesh` (``tol`` None with ``rings``: no tolerance asked; the effective
    model still judges its band edge against 1e-4); ``band_start`` goes to the effective model.
    ``gtol`` None: :func:`newton_gtol` of ``tol`` for the explicit model (1e-10 without a
    ``tol``), else the effective model's own default.
    """
    tol_eff = _DEFAULT_TOL if tol is None else tol
    kw = dict(rings=rings, extrapolate=extrapolate, gtol=newton_gtol(tol) if gtol is None else gtol,
              maxiter=maxiter)
    # no tol asked (rings given): Newton to 1e-10, as on flat and striped substrates
    kw_eff = dict(kw, start=band_start, gtol=gtol if tol is not None else kw["gtol"])
    if grooves == "explicit":
        return solve_grooved_explicit(scene, tol, delta=delta, **kw)
    if grooves == "effective":
        return solve_grooved_effective(scene, tol_eff, **kw_eff)
    choice_ = auto_choice(scene)
    more = {}
    if choice_["mode"] == "explicit" and effective_applies(scene):
        try:
            r = solve_grooved_explicit(scene, tol, delta=delta, **kw)
        except ConvergenceError as e:
            r = solve_grooved_effective(scene, tol_eff, **kw_eff)
            more["explicit_failure"] = str(e)
    elif choice_["mode"] == "explicit":
        r = solve_grooved_explicit(scene, tol, delta=delta, **kw)
    else:
        r = solve_grooved_effective(scene, tol_eff, **kw_eff)
    return r.replace(extra=dict(r.extra, auto=choice_, **more))


def solve_mesh(scene, tol: float | None = None, *, rings: int | None = None, extrapolate: bool = True,
               delta: float | None = None, gtol: float | None = None, maxiter: int = 60,
               grooves: str = "auto", band_start=None) -> DropResult:
    """Equilibrium drop by energy minimisation on a triangulated surface.

    Minimises E = gamma_lv A_lv + int (gamma_sl - gamma_sv) dA + rho g int z dV over the
    vertex positions at exact volume (Newton on the KKT system, the pressure is the
    Lagrange multiplier), on meshes of n/2, n and 2n rings built on the spherical cap,
    and extrapolates the outputs to zero mesh size (Richardson, h^2).

    Parameters
    ----------
    scene : Scene
        A scalar scene (flat, striped or grooved substrate).
    tol : float, optional
        Target relative error of the geometric outputs [-]; chooses the resolution
        (default 1e-4). With ``rings`` it only decides ``converged`` (estimate <= tol);
        ``rings`` without ``tol`` asks for no tolerance, and ``converged`` is then True.
    rings : int, optional
        Ring count n1 of the middle mesh (the contact line has 6 n1 vertices when the
        contact angle is below about 100 deg), even, >= 4.
    extrapolate : bool
        Richardson-extrapolate over the resolutions (default). If False, one mesh of
        ``rings`` rings is solved and the error estimate comes from a half-resolution
        solve.
    delta : float, optional
        Smoothing width of stripe edges and groove-edge pinning lines [m]; default a
        tenth of the narrower stripe. On explicit rectangular grooves the width over which
        a ridge flank rises (and the Cassie stripe edges), default 0.4 min(ridge, gap).
    gtol : float, optional
        Relative projected-gradient norm that counts as the discrete minimum [-]. Default
        :func:`newton_gtol` of ``tol`` (1e-3 tol within 1e-10..1e-6; the effective groove
        model's of its floored tol).
    maxiter : int
        Newton iterations per resolution.
    grooves : {"auto", "explicit", "effective"}
        Grooved substrates: "explicit" resolves the grooves (sinusoids: contact line on
        z = f(y), :mod:`mixwet.wetting.mesh.substrates.grooves`; rectangular ridges: the
        Wenzel or Cassie state, :mod:`mixwet.wetting.mesh.substrates.rectangular`);
        "effective" is the anisotropic model for drops much wider than the pitch
        (:mod:`mixwet.wetting.mesh.substrates.effective`); "auto" takes explicit for
        drops of base radius up to 100 pitches (sinusoids) or 10 pitches (rectangular),
        falling back to effective where both apply and the explicit solve fails
        (``extra["explicit_failure"]`` then says why); ``extra["auto"]`` records the
        choice and its margin (:func:`.substrates.grooves.auto_choice`).
    band_start : BandStart, optional
        Effective groove model: where a neighbouring drop's pinning edge was
        (:class:`.substrates.effective.BandStart`, e.g. the previous composition of a sweep);
        it changes where the edge search starts, not its answer.

    Returns
    -------
    DropResult
        tier "mesh"; lengths [m], energy [J], pressure [Pa], angles [deg]; ``mesh`` is
        ``(vertices [m], triangles)`` of the finest mesh; ``profile`` (flat substrates)
        the ring-averaged (r, z) [m] from the contact line to the apex; ``extra`` holds
        the per-level values, the contact line ``contact_line`` (m, 3) [m] and the coarsest
        level's mean contact-line vertex spacing ``coarsest_line_spacing_m`` [m], the mesh
        quality, ``mesh_maintenance`` (per level: rebuilt or not, edge flips, min quality and
        angle before / after, see :func:`.maintenance.maintain_quality`) and the Newton residual
        history; on stripes ``stripe_resolution``, the coarsest level's contact-line spacing
        over the edge smoothing (:func:`.substrates.chemical.stripe_resolution`) and
        ``four_level_estimate_rings``, the extra coarse level n1/4 of the log-law outputs'
        estimate (None where it was not used, :func:`.richardson.extrapolate_levels`).

    Raises
    ------
    InputError
        Bad options or a batch scene.
    ConvergenceError
        Newton did not reach ``gtol``; carries iterations, residual and the state.

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> r = solve_mesh(Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0), tol=1e-3)
    >>> abs(r.base_radius / 0.9974575453 - 1) < 1e-3   # exact cap, surface-evolver.md
    True
    """
    t0 = time.perf_counter()
    if scene.is_batch:
        raise InputError("scene", "batch scene", "a scalar scene (solve_mesh solves one drop)")
    if scene.spreads:
        raise InputError("scene.spreads", True, "a partially wetting scene (finite angle)")
    if tol is not None:
        tol = float(in_range("tol", tol, 0, 1, lo_open=True, hi_open=True))
    elif rings is None:
        tol = _DEFAULT_TOL
    grooves = choice("grooves", grooves, ["auto", "explicit", "effective"])
    if rings is not None and (int(rings) != rings or rings < 4 or rings % 2):
        raise InputError("rings", rings, "an even integer >= 4")
    rings = None if rings is None else int(rings)
    if gtol is not None:
        gtol = float(in_range("gtol", gtol, 0, 1, lo_open=True, hi_open=True))
    if isinstance(scene.substrate, Grooved) and scene.substrate.depth > 0:
        r = solve_grooved(scene, tol, grooves, rings=rings, extrapolate=extrapolate,
                          delta=delta, gtol=gtol, maxiter=int(maxiter), band_start=band_start)
    else:
        gtol = newton_gtol(tol) if gtol is None else gtol
        r = solve_chemical(scene, tol, delta, rings=rings, extrapolate=extrapolate, gtol=gtol,
                           maxiter=maxiter)
    return r.replace(wall_time=time.perf_counter() - t0)
