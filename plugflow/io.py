"""Small I/O helpers shared by the stages: atomic writes, so that an interrupted job never
leaves a file that looks complete."""

from __future__ import annotations

import errno
import json
import math
import os
import re
import tempfile
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def atomic_path(path: str | os.PathLike):
    """Yield a temporary path beside ``path``; rename it onto ``path`` only on success."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600 files; results are for reading
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def print_json(data, sort_keys: bool = False) -> None:
    """The one way a command prints JSON (``--json``): NaN and infinities as null
    (:func:`json_clean`; JSON has no NaN), numpy values as Python ones, indented."""
    import sys

    json.dump(json_clean(data), sys.stdout, indent=2, sort_keys=sort_keys, allow_nan=False,
              default=float)
    sys.stdout.write("\n")


def write_json(path, data) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(data, indent=2, sort_keys=True, default=float) + "\n")


class InputError(ValueError):
    """An input file that is missing, truncated, corrupt or of the wrong kind."""


#: errno values of a write that found no space: no space left on the device, a file larger
#: than the process may write (``ulimit -f``), disk quota exceeded
DISK_FULL = (errno.ENOSPC, errno.EFBIG, errno.EDQUOT)


class DiskFullError(OSError):
    """A write failed for lack of space; the message says what was kept."""


def disk_full_errno(exc: BaseException | None) -> int:
    """The errno if ``exc``, or an exception it was raised from or during, is a write that
    found no space (:data:`DISK_FULL`); else 0."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        seen.add(id(exc))
        if isinstance(exc, OSError) and exc.errno in DISK_FULL:
            return exc.errno
        # HDF5's own failed writes reach Python as RuntimeError/OSError with the C errno only
        # in the message ("... errno = 28, error message = 'No space left on device'")
        for m in re.finditer(r"errno = (\d+)", str(exc)):
            if int(m.group(1)) in DISK_FULL:
                return int(m.group(1))
        exc = exc.__cause__ or exc.__context__
    return 0


def read_json(path, kind: str = "JSON", needs=()) -> dict:
    """A JSON file as a dict; one-sentence errors that name the file (missing, not JSON, not
    a mapping, or lacking one of ``needs``)."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise InputError(f"{path} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path} cannot be read: {exc}") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"{path} is not valid JSON (line {exc.lineno}, column {exc.colno}: "
                         f"{exc.msg})") from None
    if not isinstance(data, dict):
        raise InputError(f"{path} is not a {kind} file (not a JSON object)")
    return require_keys(data, path, kind, needs)


#: A LAMMPS run's folder, as lammps_inputs writes it and the analysis reads it: the dump, its
#: meta file (the scene and the derived numbers LAMMPS does not record) and the in-situ slabs
LAMMPS_DUMP = "trajectory.dump"
LAMMPS_META = LAMMPS_DUMP + ".meta.json"
LAMMPS_INSITU = "profiles_insitu.txt"
#: what the meta file holds (lammps_inputs.generate.write_inputs); ``derived`` has ``dt``
LAMMPS_META_KEYS = ("N", "L", "H", "walls", "y_low", "dump_dt", "scene", "settings",
                    "derived")


def read_lammps_meta(workdir, needs=LAMMPS_META_KEYS) -> dict:
    """The meta file of the LAMMPS run folder ``workdir`` with (at least) the keys ``needs``
    (``derived`` with its ``dt``); one-sentence errors naming it."""
    path = Path(workdir) / LAMMPS_META
    meta = read_json(path, "LAMMPS run meta", needs=needs)
    if "derived" in needs:
        require_keys(meta["derived"], path, "LAMMPS run meta (derived)", ("dt",))
    return meta


def read_run_settings(path, engine: str) -> dict:
    """{"t_end", "frame_interval"} (and "overlap" where chosen, LAMMPS) of a ``plugflow
    settings`` JSON for ``engine``; one-sentence errors naming the file (another engine's file,
    a value not a positive finite number)."""
    data = read_json(path, "run settings", needs=("engine", "t_end", "frame_interval"))
    if data["engine"] != engine:
        raise InputError(f"{path} holds the run settings of {data['engine']!r}, not {engine!r}")
    out = {}
    for k in ("t_end", "frame_interval", "overlap"):
        if k not in data or (k == "overlap" and data[k] is None):
            continue
        v = data[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
                or v <= 0:
            raise InputError(f"{path}: {k} = {v!r} is not a positive finite number")
        out[k] = float(v)
    if out["frame_interval"] > out["t_end"]:
        raise InputError(f"{path}: frame_interval {out['frame_interval']:g} exceeds t_end "
                         f"{out['t_end']:g}")
    return out


def require_keys(data: dict, path, kind: str, needs) -> dict:
    """``data`` (read from ``path``) if it has every key of ``needs``; else the one-sentence
    error of :func:`read_json`."""
    missing = [k for k in needs if k not in data]
    if missing:
        raise InputError(f"{path} is not a {kind} file (it lacks {', '.join(missing)})")
    return data


def json_clean(x):
    """A structure made JSON-ready: numpy arrays and scalars as Python values, NaN and
    infinities as null (JSON has no NaN; a missing number is reported as null)."""
    import math

    import numpy as np

    if isinstance(x, np.ndarray):
        return json_clean(x.tolist())
    if isinstance(x, np.generic):
        x = x.item()
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: json_clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_clean(v) for v in x]
    return x
