"""Sweeps over compositions x temperatures x volumes x substrates, run serially, in parallel on
this machine (the default) or on a Dask cluster (``dask.distributed``) given its address.

The three ways give identical results (same rows, same order, same numbers apart from the
``solve_seconds`` timing column): the points are cut into chunks, every chunk is solved by the
same function, and the results are put back in grid order.
"""

from __future__ import annotations

import itertools
import math
import os
import sys
from collections.abc import Callable, Iterable, Sequence
from typing import Any

from .._validate import choice, finite_array, in_range
from ..errors import ConvergenceError, InputError, MixwetError

__all__ = ["parallel_map", "sweep", "sweep_points"]

_LOCAL = ("local", "processes")
_SERIAL = ("serial", "none")


def parallel_map(fn: Callable[[Any], Any], items: Sequence, *, scheduler: Any = "local",
                 workers: int | None = None, chunksize: int | None = None,
                 progress: bool = False, desc: str = "sweep") -> list:
    """``[fn(item) for item in items]``, in order, serially, locally in parallel or on Dask.

    Parameters
    ----------
    fn : callable
        A picklable (module-level) function of one item.
    items : sequence
        The work items (picklable).
    scheduler : str or dask.distributed.Client
        ``"local"`` (default): a process pool on this machine; ``"serial"``: in this
        process; ``"threads"``: a thread pool; an address ``"tcp://host:port"`` (or any
        string with ``://``) or a ``dask.distributed.Client``: that Dask cluster.
    workers : int, optional
        Local workers, >= 1 (default: the number of CPUs, at most the number of chunks).
    chunksize : int, optional
        Items per task, >= 1 (default: about four tasks per worker).
    progress : bool
        Show a tqdm progress bar on stderr.
    desc : str
        Label of the progress bar.

    Returns
    -------
    list
        ``fn(item)`` for every item, in the order of ``items``.

    Examples
    --------
    >>> parallel_map(abs, [-1, 2, -3], scheduler="serial")
    [1, 2, 3]
    """
    items = list(items)
    if workers is not None and (int(workers) != workers or workers < 1):
        raise InputError("workers", workers, "an integer >= 1")
    if chunksize is not None and (int(chunksize) != chunksize or chunksize < 1):
        raise InputError("chunksize", chunksize, "an integer >= 1")
    n = len(items)
    if n == 0:
        return []
    kind = _kind(scheduler)
    nw = int(workers or os.cpu_count() or 1)
    cs = int(chunksize or max(1, math.ceil(n / (4 * nw))))
    chunks = [items[i:i + cs] for i in range(0, n, cs)]
    bar = _bar(n, progress, desc)
    out: list = [None] * len(chunks)
    try:
        if kind == "serial":
            for j, c in enumerate(chunks):
                out[j] = _run_chunk(fn, c)
                bar.update(len(c))
        elif kind in ("local", "threads"):
            from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor, as_completed

            pool_cls = ProcessPoolExecutor if kind == "local" else ThreadPoolExecutor
            with pool_cls(max_workers=min(nw, len(chunks))) as pool:
                futs = {pool.submit(_run_chunk, fn, c): j for j, c in enumerate(chunks)}
                for f in as_completed(futs):
                    j = futs[f]
                    out[j] = f.result()
                    bar.update(len(chunks[j]))
        else:
            out = _dask_map(fn, chunks, scheduler, bar)
    finally:
        bar.close()
    return [r for chunk in out for r in chunk]


def _kind(scheduler) -> str:
    if scheduler is None:
        return "local"
    if isinstance(scheduler, str):
        s = scheduler.lower()
        if s in _LOCAL:
            return "local"
        if s in _SERIAL:
            return "serial"
        if s == "threads":
            return "threads"
        if "://" in s:
            return "dask"
        raise InputError("scheduler", scheduler, "'local', 'serial', 'threads', a Dask scheduler "
                         "address such as 'tcp://127.0.0.1:8786', or a dask.distributed.Client")
    if type(scheduler).__name__ == "Client" and hasattr(scheduler, "map"):
        return "dask"
    raise InputError("scheduler", scheduler, "'local', 'serial', 'threads', a Dask scheduler "
                     "address or a dask.distributed.Client")


def _dask_map(fn, chunks, scheduler, bar) -> list:
    try:
        from dask.distributed import Client, as_completed
    except ImportError:  # pragma: no cover - dask is in the parallel extra
        raise InputError("scheduler", scheduler, "a Dask address needs dask[distributed] "
                         "installed (pip install 'mixwet[parallel]')") from None
    own = isinstance(scheduler, str)
    client = Client(scheduler, timeout="10s") if own else scheduler
    try:
        futs = client.map(_run_chunk, [fn] * len(chunks), chunks, pure=False)
        index = {f.key: j for j, f in enumerate(futs)}
        out: list = [None] * len(chunks)
        for f in as_completed(futs):
            j = index[f.key]
            out[j] = f.result()
            bar.update(len(chunks[j]))
        return out
    finally:
        if own:
            client.close()


def _run_chunk(fn, chunk):
    return [fn(item) for item in chunk]


class _NoBar:
    def update(self, n=1):
        pass

    def close(self):
        pass


def _bar(total, progress, desc):
    if not progress:
        return _NoBar()
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit="pt", file=sys.stderr, leave=False)


# --- the drop sweep ------------------------------------------------------------------------

def sweep_points(system: str, x, T, volume=9e-9, substrate="polycarbonate") -> list[dict]:
    """The grid of a sweep: every combination of compositions, temperatures, volumes and
    substrates, compositions varying fastest.

    Parameters
    ----------
    system : str
        Mixture name, recorded in every point.
    x : float or array
        Fractions of the first-named component [-].
    T : float or array
        Temperatures [K].
    volume : float or array
        Drop volumes [m^3].
    substrate : str, substrate object or list of them
        Substrates.

    Returns
    -------
    list of dict
        One dict per point: ``system, substrate, volume, T, x``.
    """
    xs = finite_array("x", x).ravel()
    Ts = finite_array("T", T).ravel()
    Vs = finite_array("volume", volume).ravel()
    subs = [substrate] if isinstance(substrate, str) or not isinstance(substrate, Iterable) \
        else list(substrate)
    if not subs:
        raise InputError("substrate", substrate, "a substrate name or a non-empty list of them")
    return [dict(system=system, substrate=s, volume=float(v), T=float(t), x=float(xi))
            for s, v, t, xi in itertools.product(subs, Vs, Ts, xs)]


def sweep(system: str, x, T, volume=9e-9, substrate="polycarbonate", *, basis: str = "mole",
          model: str = "ideal", eos: str = "neumann", method: str = "auto", tol: float = 1e-6,
          scheduler: Any = "local", workers: int | None = None, progress: bool = False):
    """Solve equilibrium drops over compositions x temperatures x volumes x substrates.

    Parameters
    ----------
    system : str
        Mixture, e.g. ``"methanol-ethanol"`` (``x`` is the first-named component).
    x : float or array
        Fractions of the first-named component in ``basis`` [-], 0..1.
    T : float or array
        Temperatures [K].
    volume : float or array
        Drop volumes [m^3]; default 9e-9 (9 uL, the seed's).
    substrate : str, substrate object or list of them
        Catalogue names (e.g. ``"polycarbonate"``) or substrate objects.
    basis : {"mole", "mass", "volume"}
        Basis of ``x``; recorded in every row.
    model, eos : str
        Mixture surface-tension model and gamma_sl equation of state (property layer).
    method, tol
        Passed to :func:`mixwet.solve`.
    scheduler, workers, progress
        See :func:`parallel_map`; ``"local"`` (default) runs in parallel on this machine, a
        Dask address or Client on that cluster.

    Returns
    -------
    pandas.DataFrame
        One row per grid point: ``system, substrate, basis, x1, T_K, volume_m3, model, eos``,
        the solver's record (``base_diameter_m``, ``energy_J``, ``tier``, ``converged``, ...;
        its computed volume as ``solution_volume_m3``)
        and ``failure`` (empty, or why the point did not converge). An unconverged point is
        a row with ``converged=False`` and its reason, never a silent number.
    """
    import pandas as pd

    from ..wetting.solve import METHODS

    method = choice("method", method, METHODS)
    tol = float(in_range("tol", tol, 0, 1, lo_open=True, hi_open=True))
    pts = sweep_points(system, x, T, volume, substrate)
    opts = dict(basis=basis, model=model, eos=eos, method=method, tol=tol)
    tasks = [(p, opts) for p in pts]
    rows = parallel_map(_solve_point, tasks, scheduler=scheduler, workers=workers,
                        progress=progress, desc=f"{system} sweep")
    df = pd.DataFrame(rows)
    df.attrs["unconverged"] = int((~df["converged"].astype(bool)).sum())
    return df


def _solve_point(task) -> dict:
    """Solve one sweep point; convergence failures become a row that says why."""
    p, o = task
    from ..scenes import scene_from_mixture
    from ..wetting.solve import solve

    sub = p["substrate"]
    row = dict(system=p["system"], substrate=sub if isinstance(sub, str) else
               getattr(sub, "name", type(sub).__name__), basis=o["basis"], x1=p["x"], T_K=p["T"],
               volume_m3=p["volume"], model=o["model"], eos=o["eos"])
    scene = scene_from_mixture(p["system"], p["x"], p["T"], sub, p["volume"], basis=o["basis"],
                               model=o["model"], eos=o["eos"])
    row.update(surface_tension_N_per_m=float(scene.surface_tension),
               young_contact_angle_deg=float(scene.contact_angle),
               density_kg_per_m3=float(scene.density), bond_number=float(scene.bond_number))
    try:
        res = solve(scene, method=o["method"], tol=o["tol"])
    except ConvergenceError as e:
        row.update(converged=False, failure=f"not converged: {e}", tier=o["method"])
        return row
    except MixwetError as e:  # a scene this tier cannot treat (options were checked up front)
        row.update(converged=False, failure=f"not solved: {e}", tier=o["method"])
        return row
    rec = res.to_dict()
    rec["solution_volume_m3"] = rec.pop("volume_m3")  # keep the requested volume as volume_m3
    row.update(rec)
    row["failure"] = "" if res.converged else (res.reason or "not converged")
    return row
