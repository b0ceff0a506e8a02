"""The mesh tier's two named objects: the problem a substrate model builds, and one
resolution's solution of it.

A :class:`MeshProblem` is everything about a drop that does not depend on the mesh size:
the energy (wall terms on the footprint, the Bond number, the surface the contact line
rides on), the start mesh (the cap angle, profile, stretch, grading, offset) and the
Newton settings. A substrate model (:mod:`.substrates`) builds one; the level loop
(:mod:`.levels`) solves it on ring meshes of n/2, n and 2n rings, each giving a
:class:`MeshLevel`, and Richardson-extrapolates the levels (:mod:`.richardson`).

All lengths in the solver's scaled units: L = V^(1/3), tensions in units of gamma_lv.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .build import ProfileTable, RingMesh, cap_profile, cap_radius, cap_table, profile_table
from .wall import WallField

__all__ = ["MeshProblem", "MeshLevel", "start_profile"]


def start_profile(theta0: float, bond: float, kind: str):
    """Dense (r, z) profile from the apex for the start mesh (scaled units, V = 1).

    ``kind`` "cap": the spherical cap of angle ``theta0`` [deg]; "axisym": the
    axisymmetric Young-Laplace drop at the Bond number ``bond`` [-] (the cap if bond = 0).

    Examples
    --------
    >>> r, z = start_profile(90.0, 0.0, "cap")
    >>> round(float(z[0] / r[-1]), 12)      # hemisphere: apex height = base radius
    1.0
    """
    if kind == "cap" or bond == 0:
        r, z, _ = cap_profile(theta0, 1.0)
        return r, z
    from ..axisym import solve_axisym
    from ..scene import Scene

    res = solve_axisym(Scene(volume=1.0, surface_tension=1.0, contact_angle=theta0,
                             density=bond, gravity=1.0), tol=1e-10, n_profile=4001)
    prof = np.asarray(res.profile)[::-1]
    return prof[:, 0], prof[:, 1]


@dataclass(frozen=True, eq=False)
class MeshProblem:
    """A drop on a substrate as the mesh minimiser sees it, independent of resolution.

    The minimiser finds the surface that minimises the dimensionless energy

        E = A_lv + Bo Z + E_wall,   at V = 1,

    with A_lv the liquid-vapour area, Z = int z dV, Bo = rho g L^2 / gamma_lv the Bond
    number and E_wall = int w(y) dA the footprint's energy, w = (gamma_sl - gamma_sv) /
    gamma_lv = -cos(theta_Y) per projected wetted area (Young; T. Young, Phil. Trans. R.
    Soc. Lond. 95 (1805) 65, doi:10.1098/rstl.1805.0005). On topography (``surface``)
    the contact line lies on z = f(y) and the wetted substrate adds its share of the
    volume and of Z (contact-line integrals, :mod:`.substrates.grooves`). Valid for
    partially wetting drops (finite angle) whose surface is star-shaped about the apex
    axis (one ring mesh).

    Parameters
    ----------
    scene : Scene
        The drop (volume [m^3], gamma_lv [N/m], density) and the state errors carry.
    wall : WallField
        Footprint energy per projected area w(y) [-] (:mod:`.wall`).
    start_angle : float
        Angle of the cap the start mesh is built on [deg] (the averaged model's angle).
    surface : object, optional
        The substrate z = f(y) the contact line rides on (``f``, ``df``, ``scaled`` and the
        fields ``area``, ``volume``, ``gravity``); None on a flat substrate.
    stretch : float
        Start-mesh stretch [-] (:func:`.build.build_from_profile`); 1 is round.
    line_factor : float
        Contact-line vertices over the uniform mesh's 6 n [-]; > 1 grades the mesh towards
        the line (:mod:`.graded`).
    y0 : float
        Offset of the start mesh across (y) [scaled length]: the symmetric position on a
        stripe.
    isotropic : bool
        The substrate is the same in every direction: footprint diameters from the Fourier
        fit over all angles and a ring-averaged profile in the result.
    order_check_below : float, optional
        Raise the error estimate where the levels' observed order falls below this
        (:func:`.levels.observed_order_error`): inf on grooves, 1.5 on stripes (lines pinned
        at edges); None to trust the h^2 law.
    gtol : float
        Relative projected-gradient norm that counts as the discrete minimum [-].
    maxiter : int
        Newton iterations per level.
    early_chord : bool
        Newton's chord steps start at the first iterate below residual 1e-3
        (:func:`.newton.minimise`); the smooth walls of flat and striped substrates.
    mirror : bool
        The wall is even in y: levels whose start mesh is mirror symmetric about y = 0 are
        solved on its half (:mod:`.mirror`); the effective groove model's bands.
    sextant : bool
        The wall is homogeneous and the substrate flat: levels whose round mesh is invariant
        under turns of 60 deg about the axis are solved on one sextant (:mod:`.mirror`).
    resolution_law : {"flat", "striped", "uncalibrated"}
        Which calibrated law of the error estimate picks the first resolution and the
        next one (:func:`.richardson.plan_rings`); "uncalibrated" (the default) is the h^2
        law with its 20-ring floor. "striped" plans below that floor only where the
        coarsest level resolves ``feature_length`` (:meth:`resolved_from`), and is the
        uncalibrated law elsewhere: on the stability grid's 75 deg stripe (width/period 0.2,
        Bo 1, tol 1e-3, edges smoothed over less than the line spacing) a striped law fitted
        on one scene chose 13/26/52 levels whose estimate, 1.1e-4, fell below the 1.6e-4
        change to a finer solve.
    feature_length : float, optional
        The shortest length over which the wall changes along the contact line [scaled
        length]: the stripe-edge smoothing; None on a uniform wall.
    record : dict
        What the substrate model reports in ``DropResult.extra`` (e.g. the stripe
        smoothing, the groove state).

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> from mixwet.wetting.mesh.wall import uniform_wall
    >>> pb = MeshProblem(Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0),
    ...                  uniform_wall(-0.5), 60.0, isotropic=True)
    >>> pb.bond, pb.start_kinds(), round(pb.length_scale, 12)
    (0.0, ['cap'], 1.0)
    """

    scene: object
    wall: WallField
    start_angle: float
    surface: object = None
    stretch: float = 1.0
    line_factor: float = 1.0
    y0: float = 0.0
    isotropic: bool = False
    order_check_below: float | None = None
    gtol: float = 1e-10
    maxiter: int = 60
    early_chord: bool = False
    mirror: bool = False
    sextant: bool = False
    resolution_law: str = "uncalibrated"
    feature_length: float | None = None
    record: dict = field(default_factory=dict)
    start: str | None = None
    profile: tuple | None = None
    table: ProfileTable | None = None

    @property
    def bond(self) -> float:
        """Bond number rho g L^2 / gamma_lv [-] with L = V^(1/3)."""
        return float(self.scene.bond_number)

    @property
    def length_scale(self) -> float:
        """L = V^(1/3) [m], the solver's unit of length."""
        return float(self.scene.volume) ** (1.0 / 3.0)

    @property
    def state(self) -> dict:
        """What a ConvergenceError of this problem carries: the scene and its volume."""
        return {"scene": self.scene, "volume": float(self.scene.volume)}

    def start_kinds(self) -> list[str]:
        """Start profiles to try, preferred first: the cap, or the axisymmetric drop for
        heavy drops (Bo > 2) and steep angles (> 150 deg); with gravity the other one if
        Newton fails from the first; one only on topography (its finer levels start from
        the coarser solution, so another cap start rarely helps: fail fast)."""
        bond, theta0 = self.bond, float(self.start_angle)
        kind = "axisym" if (bond > 2.0 or theta0 > 150.0) else "cap"
        kinds = [kind] if bond == 0 else [kind, "cap" if kind == "axisym" else "axisym"]
        return kinds[:1] if self.surface is not None else kinds

    def resolved_from(self) -> int | None:
        """Smallest even middle ring count n1 whose coarsest level (n1/2 rings,
        6 n1/2 contact-line vertices) is predicted to space its contact line at most
        ``feature_length`` apart, on a line 1.1 times the start cap's perimeter (an
        elongated drop's is longer: 1.01 times on the benchmark's striped scene); None
        without a feature length.

        Examples
        --------
        >>> from mixwet.wetting.scene import Scene
        >>> from mixwet.wetting.mesh.wall import uniform_wall
        >>> pb = MeshProblem(Scene(volume=1.0, surface_tension=1.0, contact_angle=60.0),
        ...                  uniform_wall(-0.5), 60.0, feature_length=0.3)
        >>> pb.resolved_from()   # perimeter 1.1 x 2 pi 0.9975 over 3 n1 vertices <= 0.3
        8
        """
        if self.feature_length is None:
            return None
        theta = math.radians(float(self.start_angle))
        perimeter = 1.1 * 2.0 * math.pi * cap_radius(1.0, float(self.start_angle)) * math.sin(theta)
        n_c = math.ceil(perimeter / (6.0 * float(self.feature_length)) - 1e-9)
        return 2 * n_c

    def started(self, kind: str) -> MeshProblem:
        """The problem with its start profile (and its arc-length table) of ``kind``."""
        prof = start_profile(float(self.start_angle), self.bond, kind)
        table = (cap_table(float(self.start_angle)) if (kind == "cap" or self.bond == 0)
                 else profile_table(*prof))
        return dataclasses.replace(self, start=kind, profile=prof, table=table)


@dataclass(frozen=True, eq=False)
class MeshLevel:
    """One resolution of a :class:`MeshProblem`, solved.

    Attributes
    ----------
    rings : int
        Ring count n (the contact line is ring n).
    mesh : RingMesh
        The ring mesh as built (its T, uv, line, ring_start; after quality maintenance the
        rebuilt one).
    X : ndarray (N, 3)
        Solved vertex positions [scaled length].
    s : ndarray (N,)
        Move amplitudes of the solution on the mesh as built: the seed of finer levels.
    ring : ndarray (N,)
        Ring index of every vertex.
    values : dict
        The raw outputs Richardson extrapolates (diameters, angles [deg], height, areas,
        energy, pressure, volume; scaled units).
    newton : dict
        Newton diagnostics: iterations, residual, history, fallbacks, factorisations (and
        the depth continuation's steps on wide groove drops).
    quality : dict
        :func:`.measure.mesh_quality` of the solution.
    maintenance : dict
        The quality maintenance record (:func:`.maintenance.maintain_quality`).
    self_similar : bool
        The level belongs to the hexagonal ring family (6 k vertices on ring k, not
        rebuilt, not laid on a coarser solution): the extrapolation may use order 3.
    """

    rings: int
    mesh: RingMesh
    X: np.ndarray
    s: np.ndarray
    ring: np.ndarray
    values: dict
    newton: dict
    quality: dict
    maintenance: dict
    self_similar: bool

    @property
    def T(self) -> np.ndarray:
        return self.mesh.T

    @property
    def uv(self) -> np.ndarray:
        return self.mesh.uv

    @property
    def line(self) -> np.ndarray:
        return self.mesh.line

    def richardson_row(self) -> dict:
        """The level as :func:`.richardson.extrapolate_levels` reads it."""
        return {"vals": self.values, "hex": self.self_similar}
