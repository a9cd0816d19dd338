"""Steady granular hydrodynamics of the Poiseuille channel (MODEL.md sections 2 and 3).

Public API::

    from hydro import one_phase, border, plug_branch, solve, closures
    states = solve(R=400.0, f=0.5, closure="enskog")      # every steady state at (R, f)
    border_solutions = border([0.3, 0.5])                 # phase border R_c(f)
    branch = plug_branch(0.5, gap=0.022)                  # w(R) through its folds

All solutions are eps-free (tau = eps T, v = sqrt(eps) u); see :mod:`hydro.solver`.
"""

from . import closures
from .branch import Branch, bistable_window, plug_branch, solve, trace
from .solver import (
    HydroError,
    HydroSolution,
    border,
    border_point,
    one_phase,
    plug_at_R,
    plug_at_width,
)

__all__ = [
    "closures", "Branch", "bistable_window", "plug_branch", "solve", "trace", "HydroError",
    "HydroSolution", "border", "border_point", "one_phase", "plug_at_R", "plug_at_width",
]
