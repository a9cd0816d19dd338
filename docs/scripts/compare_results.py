"""Are two pipeline results folders the same? (A restructuring must leave every output alone.)

Run:  .venv/bin/python docs/scripts/compare_results.py OLD/results NEW/results

Compares every file both folders hold: JSON values (timings, CPU seconds, speeds and file paths
left out: they differ between any two runs), HDF5 datasets and attributes (the same left out),
PNG and other files byte for byte, and lists files only one folder has. Prints one line per
difference and a count; exit status 1 if anything differs.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import h5py
import numpy as np

#: keys whose values differ between any two runs of the same thing
VOLATILE = ("cpu_seconds", "seconds", "wall_seconds", "per_second", "md_cpu_seconds", "time_s",
            "elapsed", "started", "finished", "host", "path", "trajectory", "insitu", "source",
            "sources", "cost")
#: files that hold run times or environment details only
SKIP_SUFFIX = (".log", ".tsv")


def _volatile(key: str) -> bool:
    k = key.lower()
    return any(v in k for v in VOLATILE)


def _same_json(a, b, where, out):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if _volatile(str(k)):
                continue
            if k not in a or k not in b:
                out.append(f"{where}/{k}: only in {'new' if k in b else 'old'}")
            else:
                _same_json(a[k], b[k], f"{where}/{k}", out)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{where}: length {len(a)} -> {len(b)}")
        for i, (x, y) in enumerate(zip(a, b, strict=False)):
            _same_json(x, y, f"{where}[{i}]", out)
    elif isinstance(a, float) and isinstance(b, float):
        if not (a == b or (math.isnan(a) and math.isnan(b))):
            out.append(f"{where}: {a!r} -> {b!r}")
    elif a != b:
        out.append(f"{where}: {str(a)[:80]!r} -> {str(b)[:80]!r}")


def _attr(v):
    if isinstance(v, bytes):
        v = v.decode()
    if isinstance(v, str):
        try:
            return json.loads(v)
        except ValueError:
            return v
    return v.tolist() if isinstance(v, np.ndarray) else v


def _same_h5(a: Path, b: Path, rel: str, out):
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        names = {"a": [], "b": []}
        fa.visit(names["a"].append)
        fb.visit(names["b"].append)
        for n in sorted(set(names["a"]) | set(names["b"])):
            if _volatile(n):
                continue
            if n not in fa or n not in fb:
                out.append(f"{rel}:{n}: only in {'new' if n in fb else 'old'}")
                continue
            oa, ob = fa[n], fb[n]
            if isinstance(oa, h5py.Dataset):
                x, y = oa[()], ob[()]
                if isinstance(x, np.ndarray) and x.dtype.kind in "fc":
                    ok = x.shape == y.shape and np.array_equal(x, y, equal_nan=True)
                else:
                    ok = np.array_equal(x, y)
                if not ok:
                    out.append(f"{rel}:{n}: dataset differs")
            for k in sorted(set(oa.attrs) | set(ob.attrs)):
                if not _volatile(k):
                    _same_json(_attr(oa.attrs.get(k)), _attr(ob.attrs.get(k)),
                               f"{rel}:{n}@{k}", out)
        for k in sorted(set(fa.attrs) | set(fb.attrs)):
            if not _volatile(k):
                _same_json(_attr(fa.attrs.get(k)), _attr(fb.attrs.get(k)), f"{rel}@{k}", out)


def compare(old: Path, new: Path) -> list[str]:
    out = []
    files = {p.relative_to(old) for p in old.rglob("*") if p.is_file()}
    files_new = {p.relative_to(new) for p in new.rglob("*") if p.is_file()}
    for rel in sorted(files ^ files_new):
        out.append(f"{rel}: only in {'new' if rel in files_new else 'old'}")
    for rel in sorted(files & files_new):
        a, b = old / rel, new / rel
        if rel.suffix in SKIP_SUFFIX or "benchmarks" in rel.parts or "logs" in rel.parts:
            continue
        if rel.suffix == ".json":
            _same_json(json.loads(a.read_text()), json.loads(b.read_text()), str(rel), out)
        elif rel.suffix in (".h5", ".h5md"):
            _same_h5(a, b, str(rel), out)
        elif a.read_bytes() != b.read_bytes():
            out.append(f"{rel}: bytes differ")
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.splitlines()[2].strip())
    diffs = compare(Path(sys.argv[1]), Path(sys.argv[2]))
    for d in diffs:
        print(d)
    print(f"{len(diffs)} difference(s)")
    sys.exit(1 if diffs else 0)


if __name__ == "__main__":
    main()
