"""The mesh tier: a triangulated-surface energy minimiser for drops on flat, chemically
striped and grooved substrates (:func:`solve_mesh`).

Layers inside the tier, top to bottom: :mod:`.solver` (the entry, chooses the substrate
model), :mod:`.substrates` (the models: they build a :class:`.problem.MeshProblem` and drive
the level loop), :mod:`.levels` (levels n/2, n, 2n, the Newton minimiser per level,
:mod:`.richardson` for the extrapolation) and the mesh code below it.
"""

from .problem import MeshLevel, MeshProblem
from .richardson import rings_for_tol
from .solver import solve_mesh

__all__ = ["solve_mesh", "rings_for_tol", "MeshProblem", "MeshLevel"]
