"""Loading and validating the sweep configuration (``config.yaml``).

Validation happens twice on purpose, both before any job starts:

1. :func:`validate` walks the JSON schema (``workflow/schemas/config.schema.yaml``) with
   ``jsonschema`` and turns each violation into one sentence that names the key, the value and
   the allowed range; then it checks what a schema cannot express (every grid point must give a
   channel, see :class:`plugflow.scene.Scene`).
2. The Snakefile then calls ``snakemake.utils.validate`` with the same schema, which also fills
   in the defaults.

Example
-------
>>> cfg = {"grid": {"r": [0.95], "f": [0.5], "N": [6480], "L_over_H": [1.25]}}
>>> validate(cfg)  # doctest: +ELLIPSIS
{...}
>>> [s.H for s in scenes(cfg)]  # doctest: +ELLIPSIS
[94.75...]
"""

from __future__ import annotations

import itertools
import math
import os
from pathlib import Path

import jsonschema
import yaml

from .scene import Scene, SceneError
from .walls import WALLS

REPO = Path(__file__).resolve().parent.parent
SCHEMA_PATH = REPO / "workflow" / "schemas" / "config.schema.yaml"

#: Result paths use these names for the scene columns:
#: results/r~0.95/f~0.5/N~6480/LH~1.25/walls~rough/ (the wall model is part of a scene, so a
#: rough and a bounce-back channel of the same r, f, N, L/H never share a folder)
GRID_COLUMNS = {"r": "r", "f": "f", "N": "N", "L_over_H": "LH", "walls": "walls"}


class ConfigError(ValueError):
    """A configuration value that the pipeline cannot run with."""


def load_schema() -> dict:
    with open(SCHEMA_PATH) as fh:
        return yaml.safe_load(fh)


def _key(path) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "(top level)"


def _describe(error: jsonschema.ValidationError) -> str:
    key = _key(error.absolute_path)
    allowed = error.schema.get("description") if isinstance(error.schema, dict) else None
    if error.validator == "additionalProperties":
        known = sorted(error.schema.get("properties", {}))
        extra = sorted(set(error.instance) - set(known))
        return (
            f"config key {key!s}: unknown key(s) {', '.join(map(repr, extra))}; "
            f"allowed keys are {', '.join(known)}"
        )
    if error.validator == "enum":
        return (
            f"config key {key}: {error.instance!r} is not allowed; "
            f"choose one of {', '.join(map(str, error.validator_value))}"
        )
    if error.validator == "type":
        return (
            f"config key {key}: {error.instance!r} has the wrong type, expected "
            f"{error.validator_value}" + (f" ({allowed})" if allowed else "")
        )
    if error.validator == "required":
        return f"config key {key}: {error.message}"
    msg = f"config key {key}: {error.instance!r} is invalid ({error.message})"
    if allowed:
        msg += f"; expected {allowed}"
    return msg


class _UniqueKeyLoader(yaml.SafeLoader):
    """A YAML loader that refuses a mapping with the same key twice (PyYAML keeps the last)."""


def _mapping_without_duplicates(loader, node, deep=False):
    seen = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise ConfigError(f"duplicate key {key!r} at line {key_node.start_mark.line + 1} "
                              f"(first at line {seen[key] + 1}): YAML would silently keep the "
                              "last one")
        seen[key] = key_node.start_mark.line
    return loader.construct_mapping(node, deep=deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG,
                                 _mapping_without_duplicates)


def read_yaml(path: str | Path) -> dict:
    """A config file as a dict: one-sentence errors for a missing file, a syntax error (with
    its line) and duplicate keys."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"configuration file {path} does not exist")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"configuration file {path} is not a text file (byte {exc.start} is "
                          "not UTF-8)") from None
    try:
        cfg = yaml.load(text, Loader=_UniqueKeyLoader)
    except ConfigError as exc:
        raise ConfigError(f"configuration file {path}: {exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        what = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError(f"configuration file {path} is not valid YAML{where}: {what}") from None
    return {} if cfg is None else cfg


def merged(base: dict, override: dict) -> dict:
    """``override`` laid over ``base`` as Snakemake merges --configfile over config.yaml:
    mappings recursively, anything else (lists, null) replaced."""
    out = dict(base)
    for k, v in override.items():
        out[k] = merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _nonfinite(node, path=()):
    """Paths of NaN or infinite numbers anywhere in the config (a schema range lets them by)."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _nonfinite(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _nonfinite(v, (*path, i))
    elif isinstance(node, float) and not math.isfinite(node):
        yield path, node


def _default(config: dict, section: str, key: str):
    """A setting as Snakemake will see it: the config's value or the schema's default."""
    sec = config.get(section) or {}
    if key in sec:
        return sec[key]
    return load_schema()["properties"][section]["properties"][key].get("default")


#: A run's memory per disk, bytes: the EDMD's records, cells, queue and the frame buffers, with
#: room to spare (measured: 104 MB RSS for 6480 disks, of which ~90 MB is the interpreter).
BYTES_PER_DISK = 2000


def _consistency(config: dict) -> list[str]:
    """What the schema cannot say: settings that contradict each other or the machine."""
    out = []
    for sec, step, end in (("edmd", "sample_interval", "t_end"),
                           ("edmd", "checkpoint_interval", "t_end"),
                           ("lammps", "dump_interval", "t_end")):
        a, b = _default(config, sec, step), _default(config, sec, end)
        if isinstance(a, (int, float)) and isinstance(b, (int, float)) and a > b:
            out.append(f"config key {sec}.{step}: {a} is longer than {sec}.{end} = {b} "
                       "(the run would record nothing)")
    if (config.get("engines") or {}).get("hydro", True) is False:
        for sec in ("edmd", "lammps"):
            if _default(config, sec, "start") == "hydro":
                out.append(f"config key {sec}.start: hydro starts the run from the hydro "
                           "solution, but engines.hydro is false (the hydro stage is off)")
    if (config.get("hysteresis") or {}).get("plug_from_r") is not None:
        eng = config.get("engines") or {}
        for key in ("edmd", "hydro"):
            if eng.get(key, True) is False:
                out.append(f"config key hysteresis.plug_from_r: the plug starts are EDMD runs "
                           f"from a hydro state, but engines.{key} is false")
    prof = config.get("profiles") or {}
    if prof.get("bins") is not None and prof.get("kernel_width") is not None:
        out.append("config keys profiles.bins and profiles.kernel_width are both set; choose "
                   "one (slabs or a Gaussian kernel)")
    try:
        pages = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        pages = None
    for sc in _grid(config):
        if pages and sc["N"] * BYTES_PER_DISK > pages:
            out.append(f"config key grid/scenes N = {sc['N']}: a run needs about "
                       f"{sc['N'] * BYTES_PER_DISK / 2**30:.3g} GiB, more than this machine's "
                       f"{pages / 2**30:.3g} GiB")
    return out


def validate(config: dict) -> dict:
    """Check ``config`` against the schema and the physics; raise :class:`ConfigError`.

    The error message lists every problem found, one sentence each, so that a user fixes them
    all in one go. Returns ``config`` unchanged.
    """
    if not isinstance(config, dict):
        raise ConfigError(f"the configuration must be a mapping, got {type(config).__name__}")
    validator = jsonschema.Draft7Validator(load_schema())
    errors = sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.path)))
    # "grid or scenes" is one sentence, not the schema's dump of the whole config
    problems = [_describe(e) for e in errors if not (e.validator == "anyOf" and not e.path)]
    problems += [f"config key {_key(path)}: {value} is not a finite number"
                 for path, value in _nonfinite(config)]
    if not config.get("grid") and not config.get("scenes"):
        problems.insert(0, "config needs a grid or a list of scenes (keys grid, scenes)")
    res = config.get("results", "results")
    if isinstance(res, str) and (Path(res).is_absolute() or ".." in Path(res).parts
                                 or not res.strip("/")):
        problems.append(f"config key results: {res!r} must be a relative folder inside the "
                        "workflow directory")
    if not problems:
        for sc in _grid(config):
            walls = sc["walls"]
            where = (f"config key grid (r={sc['r']}, f={sc['f']}, N={sc['N']}, "
                     f"L_over_H={sc['L_over_H']}, walls={walls})")
            try:
                geo = Scene(**sc)
            except SceneError as exc:
                problems.append(f"{where}: {exc}")
                continue
            # the lattice is counted for scenes up to 2e5 disks (0.1 s); larger ones are
            # placed at the same density, where the channel's own size check suffices
            room = max_disks(geo.L, geo.H, walls) if sc["N"] <= 200_000 else sc["N"]
            if room < sc["N"]:
                problems.append(f"{where}: {sc['N']} disks do not fit between {walls} walls "
                                f"(room for {room} on a lattice of spacing d): f is too high")
        problems += _consistency(config)
    if problems:
        raise ConfigError("invalid configuration: " + "; ".join(problems) + ".")
    return config


def max_disks(L: float, H: float, walls: str) -> int:
    """How many disks the initial placement can put in the channel (lattice of spacing d)."""
    from .placement import _lattice

    return len(_lattice(L, H, walls, 1.0))


def load(path: str | Path, base: str | Path | None = None) -> dict:
    """Read a YAML file and :func:`validate` it; with ``base``, validate the file laid over
    ``base`` as Snakemake lays a --configfile over config.yaml."""
    cfg = read_yaml(path)
    if base is not None:
        cfg = merged(read_yaml(base), cfg)
    try:
        return validate(cfg)
    except ConfigError as exc:  # say which file (the sweep may be laid over config.yaml)
        over = f" (laid over {base})" if base is not None else ""
        raise ConfigError(f"{path}{over}: {exc}") from None


def _scene_key(r, f, N, L_over_H, walls) -> dict:
    """A scene's numbers in the one form every list of scenes compares them in."""
    return {"r": float(r), "f": float(f), "N": int(N), "L_over_H": float(L_over_H),
            "walls": str(walls)}


def _listed(config: dict, s: dict) -> dict:
    return _scene_key(s["r"], s["f"], s["N"], s["L_over_H"],
                      s.get("walls", config.get("walls", "rough")))


def _grid(config: dict):
    """Grid product, then the explicit ``scenes`` list; duplicates removed, order kept. Grid
    scenes have the top-level ``walls``; a listed scene its own ``walls`` if it names one."""
    walls = config.get("walls", "rough")
    g = config.get("grid")
    combos = [_scene_key(*c, walls) for c in itertools.product(g["r"], g["f"], g["N"],
                                                               g["L_over_H"])] if g else []
    combos += [_listed(config, s) for s in config.get("scenes", [])]
    seen = set()
    for sc in combos:
        key = tuple(sc.values())
        if key not in seen:
            seen.add(key)
            yield sc


def lammps_runs(config: dict) -> list[bool]:
    """Per scene (the order of :func:`_grid`): does LAMMPS run it? Only with ``engines.lammps``
    on, never between bounce-back walls (LAMMPS has no such wall), and not where a listed scene
    says ``engines: {lammps: false}``."""
    if not (config.get("engines") or {}).get("lammps", True):
        return [False for _ in _grid(config)]
    off = {tuple(_listed(config, s).values()) for s in config.get("scenes") or []
           if (s.get("engines") or {}).get("lammps", True) is False}
    return [WALLS[sc["walls"]].lammps is not None and tuple(sc.values()) not in off
            for sc in _grid(config)]


def grid_frame(config: dict):
    """The sweep as a pandas DataFrame with columns r, f, N, LH, walls (for snakemake's
    Paramspace)."""
    import pandas as pd

    rows = [{GRID_COLUMNS[k]: v for k, v in sc.items()} for sc in _grid(config)]
    return pd.DataFrame(rows, columns=list(GRID_COLUMNS.values())).drop_duplicates()


def scenes(config: dict) -> list[Scene]:
    return [Scene(**sc) for sc in _grid(config)]
