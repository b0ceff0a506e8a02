"""The mesh tier: a triangulated-surface energy minimiser for drops on flat, chemically
striped and grooved substrates (:func:`solve_mesh`)."""

from .richardson import rings_for_tol
from .solver import solve_mesh

__all__ = ["solve_mesh", "rings_for_tol"]
