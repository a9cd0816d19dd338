"""Make the PyPI ``lammps`` module importable without any environment set by the user.

The ``lammps`` wheel's ``liblammps.so`` is linked against ``libmpi.so.12``, which the ``mpich``
wheel installs under ``<prefix>/lib``, a directory the dynamic loader does not search. Loading
that library once with ``RTLD_GLOBAL`` before ``import lammps`` satisfies the dependency for the
whole process. Everything in the project that talks to LAMMPS goes through :func:`lammps`.

Example
-------
>>> lmp = lammps(cmdargs=["-log", "none", "-screen", "none"])
>>> lmp.has_package("GRANULAR")
True
>>> lmp.close()
"""

from __future__ import annotations

import ctypes
import os
import shutil
import sys
from pathlib import Path

_MPI_LIB = "libmpi.so.12"
_loaded = False


class LammpsUnavailable(RuntimeError):
    """LAMMPS (or the MPI library it needs) is not installed in this environment."""


def _candidates():
    seen = []
    for prefix in (sys.prefix, sys.base_prefix, os.environ.get("VIRTUAL_ENV")):
        if prefix and prefix not in seen:
            seen.append(prefix)
            yield Path(prefix) / "lib" / _MPI_LIB


def preload_mpi() -> str | None:
    """Load ``libmpi.so.12`` globally; return its path (None if the system already has it)."""
    global _loaded
    if _loaded:
        return None
    for path in _candidates():
        if path.is_file():
            ctypes.CDLL(str(path), mode=ctypes.RTLD_GLOBAL)
            _loaded = True
            return str(path)
    try:  # a system MPI that provides the same soname works too
        ctypes.CDLL(_MPI_LIB, mode=ctypes.RTLD_GLOBAL)
    except OSError:
        raise LammpsUnavailable(
            f"{_MPI_LIB} was not found under {sys.prefix}/lib; install the 'mpich' wheel "
            "(pip install mpich) in the same environment as 'lammps'"
        ) from None
    _loaded = True
    return None


def lammps(**kwargs):
    """Return a new ``lammps.lammps`` instance (keyword arguments are passed on)."""
    preload_mpi()
    try:
        import lammps as _lmp
    except ImportError as exc:
        raise LammpsUnavailable(f"the 'lammps' Python package is not installed: {exc}") from None
    return _lmp.lammps(**kwargs)


def _program(name: str, wheel: str) -> str:
    """A program of this environment's wheels, else from PATH."""
    exe = Path(sys.prefix) / "bin" / name
    if exe.is_file():
        return str(exe)
    found = shutil.which(name)
    if not found:
        raise LammpsUnavailable(f"the '{name}' executable of the {wheel} wheel was not found")
    return found


def executable() -> str:
    """Path of the ``lmp`` wrapper installed by the wheel (it sets up libmpi itself)."""
    return _program("lmp", "lammps")


def mpiexec() -> str:
    """Path of ``mpiexec`` from the mpich wheel."""
    return _program("mpiexec", "mpich")
