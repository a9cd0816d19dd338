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
from pathlib import Path

import jsonschema
import yaml

from .scene import Scene, SceneError

REPO = Path(__file__).resolve().parent.parent
SCHEMA_PATH = REPO / "workflow" / "schemas" / "config.schema.yaml"

#: Result paths use these names for the grid columns: results/r~0.95/f~0.5/N~6480/LH~1.25/
GRID_COLUMNS = {"r": "r", "f": "f", "N": "N", "L_over_H": "LH"}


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
    if not config.get("grid") and not config.get("scenes"):
        problems.insert(0, "config needs a grid or a list of scenes (keys grid, scenes)")
    res = config.get("results", "results")
    if isinstance(res, str) and (Path(res).is_absolute() or ".." in Path(res).parts
                                 or not res.strip("/")):
        problems.append(f"config key results: {res!r} must be a relative folder inside the "
                        "workflow directory")
    if not problems:
        for sc in _grid(config):
            try:
                Scene(**sc, walls=config.get("walls", "rough"))
            except SceneError as exc:
                problems.append(f"config key grid (r={sc['r']}, f={sc['f']}, N={sc['N']}, "
                                f"L_over_H={sc['L_over_H']}): {exc}")
    if problems:
        raise ConfigError("invalid configuration: " + "; ".join(problems) + ".")
    return config


def load(path: str | Path) -> dict:
    """Read a YAML file and :func:`validate` it."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"configuration file {path} does not exist")
    with open(path) as fh:
        try:
            cfg = yaml.safe_load(fh)
        except yaml.YAMLError as exc:
            raise ConfigError(f"configuration file {path} is not valid YAML: {exc}") from None
    return validate(cfg)


def _grid(config: dict):
    """Grid product, then the explicit ``scenes`` list; duplicates removed, order kept."""
    g = config.get("grid")
    combos = list(itertools.product(g["r"], g["f"], g["N"], g["L_over_H"])) if g else []
    combos += [(s["r"], s["f"], s["N"], s["L_over_H"]) for s in config.get("scenes", [])]
    seen = set()
    for r, f, N, lh in combos:
        sc = {"r": float(r), "f": float(f), "N": int(N), "L_over_H": float(lh)}
        key = tuple(sc.values())
        if key not in seen:
            seen.add(key)
            yield sc


def grid_frame(config: dict):
    """The sweep as a pandas DataFrame with columns r, f, N, LH (for snakemake's Paramspace)."""
    import pandas as pd

    rows = [{GRID_COLUMNS[k]: v for k, v in sc.items()} for sc in _grid(config)]
    return pd.DataFrame(rows, columns=list(GRID_COLUMNS.values())).drop_duplicates()


def scenes(config: dict) -> list[Scene]:
    walls = config.get("walls", "rough")
    return [Scene(**sc, walls=walls) for sc in _grid(config)]
