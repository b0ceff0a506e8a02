"""Flat and chemically striped substrates: the wall is an energy per projected wetted area.

On a flat substrate of Young angle theta_Y the footprint costs gamma_sl - gamma_sv =
-gamma_lv cos(theta_Y) per unit area (:func:`mixwet.physics.wall_tension`), the same
everywhere. Stripes of angle theta_S (width ``width``, period ``period``, along x) on a
base of angle theta_Y make it a function of y only, smoothed over a width delta at the
stripe edges (:func:`..wall.striped_wall`). Both are contact-line integrals on the flat
footprint (Green's theorem, :mod:`..wall`); no substrate surface to ride on.

The start mesh is the cap at the Young angle (flat), or at the Cassie average cos(theta) =
f cos(theta_S) + (1 - f) cos(theta_Y), f the stripe fraction, centred on a stripe (the
symmetric position: a start elsewhere can reach another metastable state).

Reference: A. B. D. Cassie, Discuss. Faraday Soc. 3 (1948) 11-16, doi:10.1039/DF9480300011.
"""

from __future__ import annotations

import math

from ...._validate import in_range
from ....errors import InputError
from ....physics import wall_tension
from ...result import DropResult
from ...substrate import Flat, Grooved, Striped
from ..levels import solve_problem
from ..problem import MeshProblem
from ..wall import striped_wall, uniform_wall

__all__ = ["chemical_problem", "solve_chemical", "stripe_resolution"]


def chemical_problem(scene, delta: float | None = None, *, gtol: float = 1e-10,
                     maxiter: int = 60) -> MeshProblem:
    """The mesh problem of a drop on a flat or chemically striped substrate.

    Parameters
    ----------
    scene : Scene
        A scalar scene on a Flat, Striped, or depth-0 Grooved substrate.
    delta : float, optional
        Smoothing width of the stripe edges [m]; default a tenth of the narrower of stripe
        and gap.
    gtol, maxiter : float, int
        Newton settings of the levels (:class:`..problem.MeshProblem`).

    Returns
    -------
    MeshProblem
        Wall w(y) = -cos(theta(y)) [-]; on stripes ``record`` holds the smoothing
        ``stripe_smoothing_m`` [m] and the start offset ``y0`` [scaled length].

    Raises
    ------
    InputError
        Another substrate (grooved ones have their own models), or a bad ``delta``.

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> pb = chemical_problem(Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0,
    ...                             substrate=Striped(period=2.0, width=1.0, contact_angle=30.0)))
    >>> round(pb.start_angle, 6), pb.record["stripe_smoothing_m"], pb.order_check_below  # acos((cos 30 + cos 60) / 2)
    (46.920483, 0.1, 1.5)
    """
    sub = scene.substrate
    theta = float(scene.contact_angle)
    w_base = float(wall_tension(1.0, theta))
    common = dict(gtol=gtol, maxiter=int(maxiter), early_chord=True)
    if isinstance(sub, Flat) or (isinstance(sub, Grooved) and sub.depth == 0.0):
        return MeshProblem(scene, uniform_wall(w_base), theta, isotropic=True, sextant=True,
                           resolution_law="flat", **common)
    if isinstance(sub, Striped):
        L = float(scene.volume) ** (1.0 / 3.0)
        w_stripe = float(wall_tension(1.0, sub.contact_angle))
        narrow = min(sub.width, sub.period - sub.width)
        d = 0.1 * narrow if delta is None else float(in_range("delta", delta, 0, None,
                                                                lo_open=True, unit="m"))
        f = sub.stripe_fraction
        c_eff = -(f * w_stripe + (1 - f) * w_base)   # Cassie average: a start near the answer
        wall = striped_wall(w_base, w_stripe, sub.period / L, sub.width / L, sub.offset / L,
                            d / L)
        y0 = sub.offset / L
        return MeshProblem(scene, wall, math.degrees(math.acos(c_eff)), y0=y0,
                           order_check_below=1.5, resolution_law="striped", feature_length=d / L,
                           record={"stripe_smoothing_m": d, "y0": y0}, **common)
    raise InputError("substrate", sub, "Flat or Striped here (grooved substrates go through "
                     "solve_mesh and the groove models; Evolver export takes Flat or Striped)")


def stripe_resolution(result) -> float | None:
    """Mean contact-line vertex spacing of a striped solve's coarsest level
    (``extra["coarsest_line_spacing_m"]``, the quantity the level loop's striped plan checks)
    over the stripe-edge smoothing delta [-]; None for a flat substrate. At or below 1 the
    coarsest level resolves the smoothing.

    Measured (``benchmarks/calibrate_mesh_estimate.py --striped-grid``, 8 held-out striped
    scenes at fixed rings n1 = 8-64 against 96-ring solves; worst output's true error over
    the estimate): with delta = 0.3 x the narrower stripe (``--delta-factor 0.3``), 80
    solves, at most 0.65; with the default delta (0.1 x), 4 of 80 above 1, three of them
    (1.1-2.1) at a resolution above 1, the fourth (2.2) on a scene whose reference's own
    estimate exceeds the error compared. Above 1 every output's estimate now takes its
    observed order (docs/methods/mesh.md has the figures since).

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> from mixwet.wetting.substrate import Striped
    >>> sc = Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0,
    ...            substrate=Striped(period=3.0, width=1.0, contact_angle=50.0))
    >>> r = solve_chemical(sc, None, 0.3, rings=8)
    >>> round(stripe_resolution(r), 2)   # 4 rings: 24 line vertices on a line 6.5 long
    0.91
    """
    d = result.extra.get("stripe_smoothing_m")
    if d is None:
        return None
    return float(result.extra["coarsest_line_spacing_m"]) / float(d)


def solve_chemical(scene, tol: float | None, delta: float | None = None, *,
                   rings: int | None = None, extrapolate: bool = True, gtol: float = 1e-10,
                   maxiter: int = 60) -> DropResult:
    """A drop on a flat or striped substrate: :func:`chemical_problem` solved by the level
    loop (:func:`..levels.solve_problem`; options as :func:`..solver.solve_mesh`). On stripes
    ``extra["stripe_resolution"]`` is :func:`stripe_resolution`: above 1 the coarsest level
    does not resolve the edge smoothing, and the estimate of every output takes its
    observed order (see there). There a ``rings`` below the tol path's 20-ring floor with a
    ``tol`` gives ``converged=False`` whatever the estimate, which was measured to fall
    below the true error on such levels (the level loop decides it, with the estimate:
    :class:`..levels.Extrapolation`; docs/methods/mesh.md)."""
    r = solve_problem(chemical_problem(scene, delta, gtol=gtol, maxiter=maxiter), tol,
                      rings=rings, extrapolate=extrapolate)
    res = stripe_resolution(r)
    return r if res is None else r.replace(extra=dict(r.extra, stripe_resolution=res))
