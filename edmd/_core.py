"""ctypes binding of the C core (edmd/src/edmd.h). Private: use :mod:`edmd.sim`."""

from __future__ import annotations

import ctypes
import importlib.machinery
from pathlib import Path

import numpy as np

_HERE = Path(__file__).resolve().parent

#: The ABI version this binding is written for (EDMD_ABI_VERSION in edmd.h).
ABI_VERSION = 5


class Stats(ctypes.Structure):
    _fields_ = [(name, ctypes.c_double) for name in (
        "events", "stale", "pair_collisions", "wall_collisions", "cell_crossings",
        "cell_crossings_y", "tc_elastic", "virial", "wall_impulse", "dissipated", "since")]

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
for _name in ("edmd_abi_version", "edmd_stats_size", "edmd_acc_fields"):
    if not hasattr(_lib, _name):
        raise ImportError(f"{_find_library()} is an EDMD core older than this binding (no "
                          f"{_name}): rebuild it with `pip install -e .` (or `./run.sh setup`)")
    getattr(_lib, _name).restype = ctypes.c_int
    getattr(_lib, _name).argtypes = []
_lib.edmd_wall_model.restype = ctypes.c_int
_lib.edmd_wall_model.argtypes = [ctypes.c_char_p]
_lib.edmd_error_message.restype = ctypes.c_char_p
_lib.edmd_error_message.argtypes = [ctypes.c_int]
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

_lib.edmd_set_frame.restype = ctypes.c_int
_lib.edmd_set_frame.argtypes = [_p, ctypes.c_double]
_lib.edmd_frame_velocity.restype = ctypes.c_double
_lib.edmd_frame_velocity.argtypes = [_p]

_lib.edmd_check_order.argtypes = [_p, ctypes.c_int]
_lib.edmd_set_bins.restype = ctypes.c_int
_lib.edmd_set_bins.argtypes = [_p, ctypes.c_int]
_lib.edmd_get_bins.argtypes = [_p, _dp]
_lib.edmd_cubic_roots.restype = ctypes.c_int
_lib.edmd_cubic_roots.argtypes = [ctypes.c_double] * 3 + [_dp]
_lib.edmd_quartic_first_root.restype = ctypes.c_double
_lib.edmd_quartic_first_root.argtypes = [ctypes.c_double] * 6

#: columns of the per-bin accumulators (edmd.h, EDMD_ACC_*)
BIN_FIELDS = ("flux_xy", "flux_yy", "dissipation", "collisions")


def check_abi(library=_lib) -> None:
    """Refuse a compiled core whose structs or enums differ from this binding's."""
    found = {"ABI version": (library.edmd_abi_version(), ABI_VERSION),
             "sizeof(edmd_stats_t)": (library.edmd_stats_size(), ctypes.sizeof(Stats)),
             "accumulator fields": (library.edmd_acc_fields(), len(BIN_FIELDS))}
    bad = [f"{k} {got} (binding expects {want})" for k, (got, want) in found.items()
           if got != want]
    if bad:
        raise ImportError(f"the compiled EDMD core {_find_library()} does not match its "
                          f"binding: {'; '.join(bad)}; rebuild it with `pip install -e .`")


check_abi()

def _wall_codes() -> dict:
    """The core's code of every wall model the table gives the EDMD (plugflow/walls.py),
    asked from the core by name; a name the core does not know is a mismatch."""
    from plugflow.walls import WALLS as TABLE

    codes = {w.name: _lib.edmd_wall_model(w.edmd.encode()) for w in TABLE.values() if w.edmd}
    unknown = [n for n, c in codes.items() if c < 0]
    if unknown:
        raise ImportError(f"the compiled EDMD core {_find_library()} has no wall model "
                          f"{', '.join(unknown)} of plugflow/walls.py; rebuild it with "
                          "`pip install -e .`")
    return codes


#: wall model codes of the core, by the table's names
WALLS = _wall_codes()
#: EDMD_ERR_STUCK of edmd.h, the last error code: time stopped advancing
ERR_STUCK = -7
#: error messages of the core's codes
ERRORS = {code: _lib.edmd_error_message(code).decode() for code in range(ERR_STUCK, 0)}

lib = _lib
