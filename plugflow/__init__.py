"""plugflow: dense granular Poiseuille flow, particle simulations against hydrodynamics.

The spine of the project: scene geometry (:mod:`plugflow.scene`), configuration
(:mod:`plugflow.config`) and the ``plugflow`` command line (:mod:`plugflow.cli`). The stages
live in the packages ``hydro``, ``edmd``, ``lammps_inputs`` and ``analysis``.
"""

__version__ = "0.1.0"
