"""The wall models: one table, from which every stage takes its names and mappings.

A wall model is named once here. The scene's geometry (the width the disks fill, the other
width conventions), the initial placement, the EDMD core's wall (checked against the names the
compiled core knows when it is loaded, ``edmd._core``), the LAMMPS input's wall, the hydro's
default wall conditions, the config schema's choices and the Snakefile's wildcard all come
from :data:`WALLS` (``tests/test_structure.py`` checks that the schema lists what the table
lists). A new wall model is a row here plus its physics in the engines that can run it.

Example
-------
>>> WALLS["rough"].filled_offset, WALLS["bounce-back"].hydro
(1.0, 'no-slip')
>>> [w.name for w in WALLS.values() if w.lammps]
['rough', 'flat']
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Wall:
    """One wall model and what each stage makes of it."""

    name: str
    #: what the wall is, in one line
    description: str
    #: width the flowing disks do not fill, in d: H_fill = H - filled_offset
    filled_offset: float
    #: the initial lattice's wall ("rough": rows clear of the wall disks; "bounce-back": clear
    #: of the wall lines; "periodic": no walls)
    placement: str
    #: the EDMD core's wall of this name (edmd_wall_model), or None: the EDMD has no such wall
    edmd: str | None
    #: the LAMMPS input's wall ("rough": fixed wall atoms; "flat": fix wall/gran), or None
    lammps: str | None
    #: the hydro's wall conditions for ``boundary: auto`` (hydro/walls.py), or None: no walls
    hydro: str | None
    #: may a sweep in config.yaml use it (``walls`` of the grid and of listed scenes)
    sweep: bool
    #: other places for the hydro's walls: width subtracted from H (d), per convention; the
    #: first is the primary one (docs/boundary_conditions.md)
    widths: dict = field(default_factory=dict)


WALLS = {w.name: w for w in (
    Wall("rough", "fixed wall disks of diameter d centred on the wall lines, spacing "
         "L / ceil(L) <= d, elastic contacts", 1.0, "rough", "rough", "rough", "kinetic", True,
         # the wall-disk tops; a centre in a groove between two wall disks; a disk resting on
         # a wall disk's top
         {"H-d": 1.0, "H-sqrt3d": math.sqrt(3.0), "H-2d": 2.0}),
    Wall("bounce-back", "flat walls on the wall lines that reverse a touching disk's "
         "velocity (v -> -v): no slip and no heat flux on average", 0.0, "bounce-back",
         "bounce-back", None, "no-slip", True,
         {"H": 0.0, "H-d": 1.0}),  # the wall line; the closest approach of a centre
    Wall("flat", "flat frictionless elastic walls on the wall lines (LAMMPS fix wall/gran: "
         "v_y -> -v_y)", 0.0, "bounce-back", None, "flat", None, False,
         {"H": 0.0, "H-d": 1.0}),
    Wall("periodic", "no walls: periodic in y too (homogeneous boxes)", 0.0, "periodic",
         "periodic", None, None, False),
)}


class WallError(ValueError):
    """A wall model that does not exist, or that a stage cannot run."""


def wall(name: str, stage: str | None = None) -> Wall:
    """The wall model ``name``; with ``stage`` ("edmd", "lammps", "hydro"), refused with a
    one-line reason when that stage has no such wall."""
    try:
        w = WALLS[name]
    except (KeyError, TypeError):
        raise WallError(f"walls = {name!r} is not one of {', '.join(WALLS)}") from None
    if stage is not None and getattr(w, stage) is None:
        can = ", ".join(n for n, x in WALLS.items() if getattr(x, stage) is not None)
        raise WallError(f"walls = {name!r}: the {stage.upper() if stage != 'hydro' else stage} "
                        f"stage has no such wall (it has {can})")
    return w


def names(stage: str | None = None, sweep: bool = False) -> tuple[str, ...]:
    """The wall models (that ``stage`` can run; that a sweep may use)."""
    return tuple(n for n, w in WALLS.items()
                 if (stage is None or getattr(w, stage) is not None) and (w.sweep or not sweep))
