"""The machine and the versions a benchmark ran on (stated in every report).

``python benchmarks/machine.py`` prints the CPU model, its vector extensions and the BLAS
numpy uses (library, version, kernel, threads): ``.ci/run`` states them before the tests,
since round-off, and so a regime a solver picks, can depend on them.
"""

from __future__ import annotations

import os
import platform
import shutil
import subprocess
import sys

__all__ = ["machine_info", "versions", "cpu_flags", "blas_info"]

# the vector extensions that decide which numpy and OpenBLAS kernels run
_FLAGS = ("sse4_2", "avx", "avx2", "fma", "avx512f")


def machine_info() -> dict:
    """CPU model, logical cores, RAM [GiB], OS and load average of this machine.

    Examples
    --------
    >>> sorted(machine_info())[:3]
    ['cores', 'cpu', 'load_average']
    """
    cpu = platform.processor() or platform.machine()
    ram = None
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemTotal"):
                    ram = int(line.split()[1]) / 2**20
                    break
    except OSError:
        pass
    try:
        load = tuple(round(v, 2) for v in os.getloadavg())
    except OSError:
        load = None
    return {"cpu": cpu, "cores": os.cpu_count(), "ram_GiB": None if ram is None else round(ram, 1),
            "os": f"{platform.system()} {platform.release()}", "load_average": load,
            "cpu_flags": cpu_flags(), "blas": blas_info()}


def cpu_flags() -> list[str]:
    """Which of SSE4.2, AVX, AVX2, FMA and AVX-512F the CPU reports (Linux; [] elsewhere)."""
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("flags"):
                    have = set(line.split(":", 1)[1].split())
                    return [f for f in _FLAGS if f in have]
    except OSError:
        pass
    return []


def blas_info() -> list[str]:
    """The BLAS/LAPACK libraries numpy and scipy have loaded: library, version, kernel
    (OpenBLAS's core type, e.g. Haswell, Zen, SkylakeX) and threads, by threadpoolctl;
    numpy's build configuration where threadpoolctl is not installed."""
    import numpy as np
    import scipy.linalg  # noqa: F401 -- loads scipy's own BLAS, if it ships one

    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        blas = np.show_config(mode="dicts")["Build Dependencies"]["blas"]
        return [f"{blas.get('name')} {blas.get('version')} (numpy build configuration)"]
    return [f"{d.get('internal_api')} {d.get('version')} kernel {d.get('architecture')}, "
            f"{d.get('num_threads')} threads ({os.path.basename(d.get('filepath', ''))})"
            for d in threadpool_info() if d.get("user_api") == "blas"]


def _evolver_version() -> str | None:
    exe = shutil.which("evolver")
    if exe is None:
        return None
    try:
        p = subprocess.run([exe, "-v"], input="", capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return "installed (version unknown)"
    first = (p.stdout or p.stderr).strip().splitlines()
    return first[0].replace("Surface Evolver Version ", "").rstrip(".") if first else "installed (version unknown)"


def versions() -> dict:
    """Versions of python, mixwet and the numerical dependencies (None if not installed)."""
    from importlib import metadata

    from mixwet import __version__

    out = {"python": sys.version.split()[0], "mixwet": __version__}
    for dist in ("numpy", "scipy", "thermo", "chemicals", "CoolProp", "matplotlib", "hypothesis"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = None
    out["evolver"] = _evolver_version()
    return out


if __name__ == "__main__":
    info = machine_info()
    print(f"CPU: {info['cpu']}, {info['cores']} logical cores, {' '.join(info['cpu_flags']) or 'flags unknown'}")
    for line in info["blas"]:
        print(f"BLAS: {line}")
