"""Event-driven molecular dynamics of inelastic hard disks (MODEL.md section 6).

The C core (``edmd/src``) does the physics; :mod:`edmd.sim` is the Python API, :mod:`edmd.run`
the scene runner with H5MD output, checkpoints and progress. See ``edmd/README.md``.
"""

from .sim import EDMDError, Simulation, kinetic_temperature, load_checkpoint, save_checkpoint

__all__ = ["EDMDError", "Simulation", "kinetic_temperature", "load_checkpoint",
           "save_checkpoint"]
