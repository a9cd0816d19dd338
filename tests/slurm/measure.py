"""Checks and measurements of the SLURM test (tests/slurm/test_slurm.sh).

    python tests/slurm/measure.py compare LOCAL_DIR SLURM_DIR   identical outputs? (exit 1 if not)
    python tests/slurm/measure.py overhead SLURM_DIR            per-job cost the scheduler adds
    python tests/slurm/measure.py roundtrip [N]                 sbatch -> COMPLETED of `true`
    python tests/slurm/measure.py grouping DRYRUN_LOG           SLURM jobs of a dry run

Each prints a JSON object on stdout (the shell script collects them) and a readable line on
stderr.
"""

from __future__ import annotations

import json
import re
import statistics
import subprocess
import sys
import time
from collections import Counter
from datetime import datetime
from pathlib import Path

import h5py
import numpy as np

#: The Snakefile's `localrules`: they run in the Snakemake process, never as SLURM jobs (a dry
#: run still prints them as `rule`).
LOCAL_RULES = {"all", "accuracy"}
#: Datasets that measure the machine, not the physics (events per wall-clock second).
TIMING = ("collisions_per_second", "events_per_second")


def _datasets(path: Path) -> dict[str, np.ndarray]:
    out = {}
    with h5py.File(path) as fh:
        fh.visititems(lambda name, obj: out.__setitem__(name, obj[()])
                      if isinstance(obj, h5py.Dataset) else None)
    return out


def compare(local: Path, slurm: Path) -> dict:
    """Every HDF5 dataset and LAMMPS dump under results/ must be equal bit for bit."""
    files = sorted(p.relative_to(local) for p in (local / "results").rglob("*")
                   if p.suffix in (".h5", ".dump"))
    if not files:
        raise SystemExit(f"no .h5 or .dump files under {local / 'results'}")
    report = {"files": len(files), "identical": [], "differ": {}, "missing": [],
              "skipped_timing_datasets": sorted(TIMING)}
    for rel in files:
        other = slurm / rel
        if not other.exists():
            report["missing"].append(str(rel))
            continue
        if rel.suffix == ".dump":
            same = (local / rel).read_bytes() == other.read_bytes()
            (report["identical"].append(str(rel)) if same
             else report["differ"].setdefault(str(rel), ["bytes"]))
            continue
        a, b = _datasets(local / rel), _datasets(other)
        bad = sorted(set(a) ^ set(b))
        for name in sorted(set(a) & set(b)):
            if any(t in name for t in TIMING):
                continue
            x, y = a[name], b[name]
            numeric = np.asarray(x).dtype.kind in "fc"
            if not (np.array_equal(x, y, equal_nan=True) if numeric else np.array_equal(x, y)):
                bad.append(name)
        (report["differ"].__setitem__(str(rel), bad) if bad
         else report["identical"].append(str(rel)))
    report["ok"] = not report["differ"] and not report["missing"]
    print(f"compare: {len(report['identical'])}/{len(files)} files identical"
          + ("" if report["ok"] else f"; differ {report['differ']}; missing {report['missing']}"),
          file=sys.stderr)
    return report


def _jobs(workdir: Path) -> list[dict]:
    """Jobs SLURM still remembers (MinJobAge) that ran in `workdir`."""
    text = subprocess.run(["scontrol", "show", "job", "--oneliner"], capture_output=True,
                          text=True, check=True).stdout
    jobs = []
    for line in text.splitlines():
        kv = dict(re.findall(r"(\w+)=(\S*)", line))
        if kv.get("WorkDir") != str(workdir) or kv.get("JobState") != "COMPLETED":
            continue
        t = {k: datetime.fromisoformat(kv[k]) for k in ("SubmitTime", "StartTime", "EndTime")}
        jobs.append({"id": int(kv["JobId"]), "comment": kv.get("Comment", ""),
                     "cpus": int(kv["NumCPUs"]),
                     "wait_s": (t["StartTime"] - t["SubmitTime"]).total_seconds(),
                     "elapsed_s": (t["EndTime"] - t["StartTime"]).total_seconds()})
    return jobs


def _benchmark_seconds(workdir: Path, comment: str) -> float | None:
    """The rule's own run time from its Snakemake benchmark file, if it has one."""
    m = re.match(r"rule_(\w+?)_wildcards_(.*)", comment)
    if not m:
        return None
    rule, wc = m.group(1), m.group(2).split("_")
    if rule in ("edmd_run", "lammps_run") and len(wc) == 5:
        path = (workdir / "results" / f"r~{wc[0]}" / f"f~{wc[1]}" / f"N~{wc[2]}"
                / f"LH~{wc[3]}" / f"walls~{wc[4]}" / "benchmarks" / f"{rule}.tsv")
    elif rule == "hydro_border":
        path = workdir / "results" / "hydro" / "benchmarks" / f"border_{wc[0]}.tsv"
    else:
        return None
    if not path.exists():
        return None
    lines = path.read_text().splitlines()
    return float(lines[1].split("\t")[0])


def overhead(workdir: Path) -> dict:
    """Wait in the queue, and job time minus the rule's own time (the Snakemake job step)."""
    jobs = _jobs(workdir.resolve())
    if not jobs:
        raise SystemExit(f"SLURM remembers no completed jobs in {workdir} (MinJobAge passed?)")
    step = []
    for j in jobs:
        s = _benchmark_seconds(workdir.resolve(), j["comment"])
        if s is not None:
            j["rule_s"] = s
            step.append(j["elapsed_s"] - s)
    out = {"jobs": len(jobs),
           "median_queue_wait_s": statistics.median(j["wait_s"] for j in jobs),
           "max_queue_wait_s": max(j["wait_s"] for j in jobs),
           "median_step_overhead_s": statistics.median(step) if step else None,
           "step_overhead_s": sorted(step),
           "resolution_s": 1.0,
           "per_job": jobs}
    print(f"overhead: {len(jobs)} SLURM jobs; queue wait median {out['median_queue_wait_s']:.0f} s;"
          f" job minus rule time median {out['median_step_overhead_s']} s (1 s resolution)",
          file=sys.stderr)
    return out


def roundtrip(n: int = 10) -> dict:
    """Submit `true` n times, one after another; time sbatch until squeue says COMPLETED."""
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        jid = subprocess.run(["sbatch", "--parsable", "-n1", "--mem=10", "-t", "1",
                              "-o", "/dev/null", "--wrap", "true"], capture_output=True,
                             text=True, check=True).stdout.strip().split(";")[0]
        while True:
            state = subprocess.run(["squeue", "-h", "-t", "all", "-j", jid, "-o", "%T"],
                                   capture_output=True, text=True).stdout.strip()
            if state in ("COMPLETED", "FAILED", "CANCELLED", "TIMEOUT"):
                break
            time.sleep(0.02)
        if state != "COMPLETED":
            raise SystemExit(f"trivial job {jid} ended {state}")
        times.append(time.perf_counter() - t0)
    out = {"n": n, "median_s": statistics.median(times), "min_s": min(times),
           "max_s": max(times)}
    print(f"roundtrip: sbatch -> COMPLETED median {out['median_s']:.3f} s over {n} jobs",
          file=sys.stderr)
    return out


def grouping(log: Path) -> dict:
    """Count what a dry run would submit: group jobs (with their members) and single jobs."""
    groups, single, cur = [], Counter(), None
    for line in log.read_text().splitlines():
        m = re.search(r"Group job (\w+)", line)
        if m:
            cur = Counter()
            groups.append((m.group(1), cur))
            continue
        m = re.match(r"(\s*)(local)?rule (\w+):", line)
        if m:
            if m.group(1) and cur is not None:
                cur[m.group(3)] += 1
            else:
                cur = None
                if not m.group(2) and m.group(3) not in LOCAL_RULES:
                    single[m.group(3)] += 1
    by_group = {}
    for name, members in groups:
        g = by_group.setdefault(name, {"slurm_jobs": 0, "rule_jobs": 0, "sizes": []})
        g["slurm_jobs"] += 1
        g["rule_jobs"] += sum(members.values())
        g["sizes"].append(sum(members.values()))
    rule_jobs = sum(single.values()) + sum(g["rule_jobs"] for g in by_group.values())
    out = {"rule_jobs": rule_jobs, "slurm_jobs": sum(single.values())
           + sum(g["slurm_jobs"] for g in by_group.values()),
           "groups": {k: {**v, "sizes": sorted(v["sizes"])} for k, v in by_group.items()},
           "ungrouped": dict(single)}
    print(f"grouping: {rule_jobs} rule jobs -> {out['slurm_jobs']} SLURM jobs", file=sys.stderr)
    return out


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__, file=sys.stderr)
        return 2
    cmd, args = argv[0], argv[1:]
    if cmd == "compare":
        rep = compare(Path(args[0]), Path(args[1]))
        print(json.dumps(rep, indent=1))
        return 0 if rep["ok"] else 1
    funcs = {"overhead": lambda: overhead(Path(args[0])),
             "roundtrip": lambda: roundtrip(int(args[0]) if args else 10),
             "grouping": lambda: grouping(Path(args[0]))}
    if cmd not in funcs:
        print(__doc__, file=sys.stderr)
        return 2
    print(json.dumps(funcs[cmd](), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
