"""One entry point for every tier, and the automatic choice between them.

``solve(scene, method="auto")`` picks the cheapest tier whose error is within ``tol`` for
this scene and says why in ``result.tier`` / ``result.reason``:

* ``cap`` when the scene has no gravity (rho g = 0: the cap is exact), or when twice the
  estimated relative error of neglecting gravity is below ``tol``. The estimate
  (:func:`gravity_error`) is a first-order perturbation in the Bond number obtained from one
  profile integration: the relative change of base diameter, height and liquid-vapour area
  (no fixed Bond-number threshold; it depends on theta, e.g. ~0.078 Bo at 60 deg but
  ~0.85 Bo at 1 deg). It costs about one shooting step (~0.5-3 ms).
* ``axisym`` for a flat homogeneous (axially symmetric) substrate with gravity otherwise.
* ``mesh`` only when the substrate breaks axial symmetry.

``tol=None`` (the default) means the tier's default accuracy: ``DEFAULT_TOL`` = 1e-6 for the
exact tiers and ``MESH_DEFAULT_TOL`` = 1e-3 for the mesh tier (whose cost grows as about
tol^-1.5 and which cannot reach 1e-6 within its finest mesh); pass ``tol`` to ask for more.

Complete wetting (``scene.spreads``) returns a :class:`DropResult` with ``spreads=True``,
``tier="none"``, ``converged=True``, base radius and diameter inf, contact area and
liquid-vapour area inf, height 0, contact angle 0, energy and pressure 0 (a film thinning
without bound has no finite equilibrium); nothing is NaN.
"""

from __future__ import annotations

import time

import numpy as np

from .._validate import choice, in_range
from ..errors import InputError, MixwetError
from .result import DropResult, spreads_result

__all__ = ["solve", "solve_many", "spreads_result", "gravity_error", "METHODS", "DEFAULT_TOL",
           "MESH_DEFAULT_TOL"]

METHODS = ("auto", "cap", "axisym", "mesh")
DEFAULT_TOL = 1e-6  # [-] cap and axisym
MESH_DEFAULT_TOL = 1e-3  # [-] mesh tier (1e-4 costs 0.1-2 s, 1e-5 2-5 s per drop)


def _check_tol(tol, scene=None, method: str = "auto") -> float:
    """The tolerance to use [-]: ``tol`` checked, or the tier's default when it is None."""
    if tol is None:
        mesh = method == "mesh" or (method == "auto" and scene is not None
                                    and not scene.substrate.axisymmetric)
        return MESH_DEFAULT_TOL if mesh else DEFAULT_TOL
    return float(in_range("tol", tol, 0, 1, lo_open=True, hi_open=True, unit="relative"))


def _rel_diff(a: DropResult, b: DropResult) -> float:
    keys = ("base_diameter", "height", "lv_area", "energy")
    return max(abs(getattr(a, k) - getattr(b, k)) / abs(getattr(b, k)) for k in keys)


def gravity_error(scene, tol: float = 1e-6) -> float:
    """Estimated relative error of neglecting gravity (the cap tier) for one scene [-].

    First-order perturbation in the Bond number from one profile integration
    (:func:`mixwet.wetting.axisym.gravity_effect`): the largest relative change of base
    diameter, height and liquid-vapour area that gravity causes, plus the integration error.
    The cap's energy (the full functional on the cap shape) is off only at second order.
    Zero without gravity.

    Parameters
    ----------
    scene : Scene
        A scalar scene.
    tol : float
        The tolerance the decision is for [-]; sets the integration accuracy (tol/100).

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> e = gravity_error(Scene(9e-9, 0.0219, 30.0, density=785.0))  # seed's ethanol drop
    >>> round(e, 3)   # first order only: the full solution differs by 0.149 in height
    0.083
    """
    if scene.density * scene.gravity == 0.0:
        return 0.0
    from .axisym import gravity_effect

    rtol = max(tol / 100.0, 2.5e-14)
    return gravity_effect(float(scene.contact_angle), float(scene.bond_number), rtol)["max"] + 3 * rtol


def solve(scene, method: str = "auto", tol: float | None = None, **options):
    """Equilibrium drop of a scene.

    Parameters
    ----------
    scene : Scene
        The drop problem. Array-valued fields give a batch: the result is then a
        :class:`pandas.DataFrame` (one row per scene, columns as
        :meth:`DropResult.to_dict`).
    method : {"auto", "cap", "axisym", "mesh"}
        Tier; ``"auto"`` chooses (see the module docstring).
    tol : float, optional
        Requested relative accuracy of diameter, height, area and energy [-], 0 < tol < 1.
        Default: 1e-6, or 1e-3 where the mesh tier solves (see the module docstring).
    **options
        Passed to the tier (e.g. ``n_profile`` for cap/axisym, mesh resolution options).

    Returns
    -------
    DropResult or pandas.DataFrame
        With ``method="cap"`` and gravity on, ``error_estimate`` is the first-order
        estimate of neglecting gravity and ``converged`` is False when it exceeds ``tol``
        (the cap is the zero-gravity answer, not the requested one). Batches without
        gravity use the vectorised closed forms; with gravity each element is solved (and
        estimated) on its own.

    Raises
    ------
    InputError
        Bad method or tolerance, or a tier that cannot treat this substrate.
    MixwetError
        ``method="mesh"`` when the mesh tier is not available.

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> r = solve(Scene(volume=1e-9, surface_tension=0.072, contact_angle=60.0))
    >>> r.tier, r.reason.split(":")[0]
    ('cap', 'no gravity (rho*g = 0)')
    """
    method = choice("method", method, METHODS)
    tol = _check_tol(tol, scene, method)
    if scene.is_batch:
        return _solve_batch(scene, method, tol, **options)
    t0 = time.perf_counter()
    if scene.spreads:
        return spreads_result(scene)
    axisymmetric = bool(scene.substrate.axisymmetric)
    if method == "cap":
        from .cap import solve_cap

        _need_axisymmetric(scene, "cap")
        r = solve_cap(scene, tol, **options)
        if scene.density * scene.gravity > 0.0:
            # the cap neglects gravity: say by how much, and do not call it converged if
            # that exceeds tol
            est = gravity_error(scene, tol)
            r = r.replace(error_estimate=est, converged=est <= tol,
                          reason=f"requested; neglecting gravity (Bo = {scene.bond_number:.3g}) "
                                 f"changes the drop by ~{est:.2g} relative (first-order estimate)",
                          extra={**r.extra, "gravity_error": est})
        return r
    if method == "axisym":
        from .axisym import solve_axisym

        _need_axisymmetric(scene, "axisym")
        return solve_axisym(scene, tol=tol, **options)
    if method == "mesh":
        return _solve_mesh(scene, tol, **options)
    # auto
    if not axisymmetric:
        r = _solve_mesh(scene, tol, **options)
        why = f"the substrate ({scene.substrate.name}) breaks axial symmetry: only the mesh tier treats it"
        # a wicking grooved substrate spreads (tier "none"): keep the mesh tier's explanation
        return r.replace(reason=f"{why}; {r.reason}" if r.spreads else why)
    from .cap import solve_cap

    if scene.density * scene.gravity == 0.0:
        r = solve_cap(scene, tol, **options)
        return r.replace(reason="no gravity (rho*g = 0): the spherical cap is exact",
                         wall_time=time.perf_counter() - t0)
    from .axisym import solve_axisym

    est = gravity_error(scene, tol)
    bo = scene.bond_number
    # the first-order estimate is within 1 % of the truth while the effect is < 1e-2 (and at
    # least 0.56x of it up to Bo = 1.5): trusted with a factor 2 below 1e-2 only
    if 2.0 * est < tol and est < 1e-2:
        r = solve_cap(scene, tol, **options)
        return r.replace(
            reason=f"neglecting gravity (Bo = {bo:.3g}) changes the drop by ~{est:.2g} relative "
                   f"(first-order estimate) < tol/2 = {tol / 2:g}: the spherical cap suffices",
            error_estimate=est, wall_time=time.perf_counter() - t0,
            extra={**r.extra, "gravity_error": est})
    if est >= 1e-2 and est < tol:
        # beyond first order: compare with the full solution and keep the cap if it is enough
        ax = solve_axisym(scene, tol=min(tol / 10.0, 1e-6), **options)
        cap = solve_cap(scene, tol, **options)
        diff = _rel_diff(cap, ax) + ax.error_estimate
        if diff < tol:
            return cap.replace(
                reason=f"neglecting gravity (Bo = {bo:.3g}) changes the drop by {diff:.2g} "
                       f"relative (against the axisym solution) < tol = {tol:g}: the spherical "
                       "cap suffices", error_estimate=diff, wall_time=time.perf_counter() - t0,
                extra={**cap.extra, "gravity_error": diff})
    else:
        ax = solve_axisym(scene, tol=tol, **options)
    return ax.replace(
        reason=f"neglecting gravity (Bo = {bo:.3g}) would change the drop by ~{est:.2g} relative "
               f"(first-order estimate) >= tol/2 = {tol / 2:g}: axisymmetric Young-Laplace "
               "with gravity",
        wall_time=time.perf_counter() - t0, extra={**ax.extra, "gravity_error": est})


def _need_axisymmetric(scene, tier):
    if not scene.substrate.axisymmetric:
        raise InputError("method", tier, "'mesh' or 'auto' for a substrate that breaks axial "
                         f"symmetry ({scene.substrate.name})")


def _solve_mesh(scene, tol, **options):
    try:
        from .mesh import solve_mesh  # type: ignore[attr-defined]
    except ImportError:
        raise MixwetError("the mesh tier (mixwet.wetting.mesh.solve_mesh) is not available in "
                          "this installation") from None
    try:
        return solve_mesh(scene, tol=tol, **options)
    except NotImplementedError as e:
        raise MixwetError(f"the mesh tier cannot solve this scene yet: {e}") from None


def _explode(scene):
    """Scalar scenes of a batch scene (numpy broadcasting of the numeric fields)."""
    keys = ("volume", "surface_tension", "contact_angle", "density", "gravity")
    arrays = np.broadcast_arrays(*[np.asarray(getattr(scene, k), dtype=float) for k in keys])
    shape = arrays[0].shape
    flat = [a.ravel() for a in arrays]
    out = []
    for i in range(flat[0].size):
        out.append(scene.replace(**{k: float(f[i]) for k, f in zip(keys, flat, strict=True)},
                                 gamma_sv=None, gamma_sl=None))
    return out, shape


def _solve_batch(scene, method, tol, **options):
    import pandas as pd

    # vectorised closed forms when the cap is exact (no gravity) for every element; otherwise
    # one scalar solve per element, so that each gets its own tier choice / error estimate
    no_gravity = bool(np.all(np.asarray(scene.density) * np.asarray(scene.gravity) == 0))
    if (method in ("cap", "auto") and scene.substrate.axisymmetric and not scene.spreads
            and no_gravity):
        from .cap import solve_cap

        _need_axisymmetric(scene, "cap")
        r = solve_cap(scene, tol)
        n = np.broadcast(*[np.asarray(getattr(scene, k)) for k in
                           ("volume", "surface_tension", "contact_angle", "density", "gravity")])
        cols = {}
        for k, unit in DropResult._UNITS.items():
            cols[f"{k}_{unit}"] = np.broadcast_to(np.asarray(getattr(r, k), dtype=float),
                                                  n.shape).ravel()
        df = pd.DataFrame(cols)
        df["reason"] = "requested" if method == "cap" else "no gravity (rho*g = 0): the spherical cap is exact"
        df["aspect_ratio"] = 1.0
        df["tier"] = "cap"
        df["converged"] = True
        df["spreads"] = False
        df["iterations"] = 0
        df["error_estimate"] = r.error_estimate
        df["solve_seconds"] = r.wall_time / max(len(df), 1)
        return df
    scenes, _ = _explode(scene)
    return solve_many(scenes, method=method, tol=tol, **options)


def solve_many(scenes, method: str = "auto", tol: float | None = None, **options):
    """Solve a sequence of scenes; one DataFrame row per scene (:meth:`DropResult.to_dict`
    columns, plus ``label``).

    Parameters
    ----------
    scenes : iterable of Scene
        Scalar or batch scenes (a batch contributes one row per element).
    method : {"auto", "cap", "axisym", "mesh"}
        Tier for every scene.
    tol : float, optional
        Relative tolerance [-]; default per tier as in :func:`solve`.

    Examples
    --------
    >>> from mixwet.wetting.scene import Scene
    >>> df = solve_many([Scene(1e-9, 0.07, th) for th in (30.0, 60.0)], method="cap")
    >>> list(df["tier"]), bool(df["base_diameter_m"].is_monotonic_decreasing)
    (['cap', 'cap'], True)
    """
    import pandas as pd

    method = choice("method", method, METHODS)
    if tol is not None:
        tol = _check_tol(tol)
    rows = []
    for s in scenes:
        if s.is_batch:
            df = _solve_batch(s, method, _check_tol(tol, s, method), **options)
            df["label"] = s.label
            rows.extend(df.to_dict("records"))
            continue
        r = solve(s, method=method, tol=tol, **options)
        d = r.to_dict()
        d["label"] = s.label
        rows.append(d)
    return pd.DataFrame(rows)
