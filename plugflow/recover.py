"""Recovery of a pipeline folder after a crash or ``kill -9`` (``plugflow unlock``).

Snakemake leaves its lock in ``.snakemake/locks`` when it is killed, and refuses the next run
until ``snakemake --unlock``. Unlocking is safe only when no other Snakemake works in the
folder (two runs at once would write the same files): :func:`stale_lock` checks the working
directories of the running Snakemake processes (Linux /proc).
"""

from __future__ import annotations

import os
from pathlib import Path


def snakemake_processes_in(directory) -> list[int]:
    """PIDs of running processes whose command line mentions snakemake and whose working
    directory is ``directory`` (the caller excluded)."""
    here = Path(directory).resolve()
    out = []
    for proc in Path("/proc").glob("[0-9]*"):
        pid = int(proc.name)
        if pid == os.getpid():
            continue
        try:
            cmd = (proc / "cmdline").read_bytes().replace(b"\0", b" ")
            if b"snakemake" not in cmd:
                continue
            if Path(os.readlink(proc / "cwd")).resolve() == here:
                out.append(pid)
        except (OSError, ValueError):
            continue  # gone, or not ours to read
    return out


def stale_lock(directory) -> bool:
    """True if ``directory`` holds a Snakemake lock and no Snakemake runs there."""
    locks = Path(directory) / ".snakemake" / "locks"
    if not locks.is_dir() or not any(locks.iterdir()):
        return False
    return not snakemake_processes_in(directory)


def remove_stale_lock(directory) -> bool:
    """Remove a stale lock (what ``snakemake --unlock`` does); True if one was removed."""
    if not stale_lock(directory):
        return False
    for f in (Path(directory) / ".snakemake" / "locks").iterdir():
        f.unlink()
    return True
