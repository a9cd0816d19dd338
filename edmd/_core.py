"""ctypes binding of the C core (edmd/src/edmd.h). Private: use :mod:`edmd.sim`."""

from __future__ import annotations

import ctypes
import importlib.machinery
from pathlib import Path

import numpy as np

_HERE = Path(__file__).resolve().parent

WALLS = {"rough": 0, "bounce-back": 1, "periodic": 2}
ERRORS = {
    -1: "out of memory",
    -2: "invalid arguments (box, restitution, tc, or a disk outside the channel)",
    -3: "the initial configuration has overlapping disks",
    -4: "a disk left the channel through a wall",
    -5: "a velocity became NaN or infinite",
    -6: "the event queue gave an event out of order (internal error)",
    -7: "time stopped advancing: over 100 N + 1000 events in a row at one time (internal "
        "error: please report the scene and seed)",
}


class Stats(ctypes.Structure):
    _fields_ = [(name, ctypes.c_double) for name in (
        "events", "stale", "pair_collisions", "wall_collisions", "cell_crossings",
        "tc_elastic", "virial", "wall_impulse", "dissipated", "since")]

    def as_dict(self) -> dict:
        return {name: getattr(self, name) for name, _ in self._fields_}


def _find_library() -> Path:
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        p = _HERE / f"_edmd{suffix}"
        if p.is_file():
            return p
    raise ImportError(
        "the compiled EDMD core (edmd/_edmd*.so) is missing: install the project with "
        "`pip install -e .` (or `./run.sh setup`), which compiles it with gcc"
    )


_lib = ctypes.CDLL(str(_find_library()))
_dp = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")
_p = ctypes.c_void_p

_lib.edmd_create.restype = _p
_lib.edmd_create.argtypes = [ctypes.c_int, ctypes.c_double, ctypes.c_double, ctypes.c_int,
                             ctypes.c_double, ctypes.c_double, ctypes.c_double, _dp, _dp,
                             ctypes.c_double, ctypes.POINTER(ctypes.c_int)]
_lib.edmd_destroy.argtypes = [_p]
_lib.edmd_run.restype = ctypes.c_int
_lib.edmd_run.argtypes = [_p, ctypes.c_double, ctypes.c_int64]
_lib.edmd_time.restype = ctypes.c_double
_lib.edmd_time.argtypes = [_p]
_lib.edmd_state.argtypes = [_p, ctypes.c_double, _dp, _dp]
_lib.edmd_synchronize.restype = ctypes.c_int
_lib.edmd_synchronize.argtypes = [_p, ctypes.c_double]
_lib.edmd_get_last_collision.argtypes = [_p, _dp]
_lib.edmd_set_last_collision.argtypes = [_p, _dp]
_lib.edmd_get_stats.argtypes = [_p, ctypes.POINTER(Stats)]
_lib.edmd_reset_stats.argtypes = [_p]
_lib.edmd_min_gap.restype = ctypes.c_double
_lib.edmd_min_gap.argtypes = [_p, ctypes.c_double]

_lib.edmd_check_order.argtypes = [_p, ctypes.c_int]
_lib.edmd_set_bins.restype = ctypes.c_int
_lib.edmd_set_bins.argtypes = [_p, ctypes.c_int]
_lib.edmd_get_bins.argtypes = [_p, _dp]

#: columns of the per-bin accumulators (edmd.h, EDMD_ACC_*)
BIN_FIELDS = ("flux_xy", "flux_yy", "dissipation", "collisions")

lib = _lib
