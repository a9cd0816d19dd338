"""Timing the engine on the channel it is built for: ``plugflow edmd bench``.

The figure that matters is the rate of a production run, i.e. at the steady state of the
channel, not during the first time units after the lattice start (the plug forms only after
t ~ 300 on the seed's Fig. 1 channel). :func:`steady_checkpoint` runs the channel once to
``t_steady`` and caches the state as an EDMD checkpoint (``$PLUGFLOW_CACHE`` or
``~/.cache/plugflow``; keyed by every parameter of the run, so a changed scene makes a new
one); :func:`bench` times ``collisions`` pair collisions from it in process CPU time.

>>> res = bench(N=400, f=0.5, L_over_H=1.25, collisions=20_000, state="lattice")
>>> sorted(res["events_per_collision"])
['all', 'cell_crossing', 'cell_crossing_x', 'cell_crossing_y', 'pair', 'stale', 'wall']
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import time
from pathlib import Path


def cache_dir() -> Path:
    return Path(os.environ.get("PLUGFLOW_CACHE", Path.home() / ".cache" / "plugflow"))


def _channel(N, f, L_over_H, r, walls, tc, seed, frame_interval=None):
    from plugflow.scene import Scene

    from .sim import Simulation

    geo = Scene(r=r, f=f, N=N, L_over_H=L_over_H, walls=walls)
    return Simulation.random(N, geo.L, geo.H, r, 1.0, walls, tc, seed=seed,
                             frame_interval=frame_interval)


def steady_checkpoint(N=6480, f=0.5, L_over_H=1.25, r=0.95, walls="rough", tc=1e-4, seed=1,
                      t_steady=300.0, progress=True) -> Path:
    """Path of a cached checkpoint of the channel run from its random start to ``t_steady``
    (made on first use: 151 CPU s for the Fig. 1 channel on 2026-12-16)."""
    from .sim import save_checkpoint

    key = dict(N=int(N), f=float(f), L_over_H=float(L_over_H), r=float(r), walls=str(walls),
               tc=float(tc), seed=int(seed), t_steady=float(t_steady))
    digest = hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:16]
    path = cache_dir() / f"edmd-steady-{digest}.ckpt.h5"
    if path.exists():
        return path
    path.parent.mkdir(parents=True, exist_ok=True)
    sim = _channel(N, f, L_over_H, r, walls, tc, seed)
    if progress:
        print(f"steady state of the channel N = {N}, f = {f}: running to t = {t_steady:g} "
              f"once (cached in {path})", file=sys.stderr, flush=True)
    step = t_steady / 10
    while sim.report_time < t_steady - 1e-9:
        sim.run(t_end=min(t_steady, sim.report_time + step))
        if progress:
            print(f"  t = {sim.report_time:g} / {t_steady:g}, {sim.cpu_time:.0f} CPU s",
                  file=sys.stderr, flush=True)
    save_checkpoint(sim, path, extra={"bench_key": json.dumps(key, sort_keys=True)})
    return path


def bench(N=6480, f=0.5, L_over_H=1.25, r=0.95, walls="rough", tc=1e-4, collisions=3_000_000,
          seed=1, state="steady", t_steady=300.0, warmup=2.0, frame_interval=None,
          progress=True) -> dict:
    """Collisions and events per second of the channel (default: the seed's Fig. 1 channel).

    ``events_per_collision``: events of each kind per pair collision, ``cell_crossing`` being
    ``cell_crossing_x + cell_crossing_y`` (along and across the flow). Keys ``state``
    (``steady`` or ``lattice``: what was timed), ``state_time`` (the time of the
    cached steady state, or the warm-up after the lattice start) and ``state_detail`` (both in
    words), besides the rates and ``events_per_collision``.

    ``state``: ``steady`` (from the cached state at ``t_steady``) or ``lattice`` (from the random
    start, timed after ``warmup`` time units). ``frame_interval``: the cells' moving frame
    (:class:`edmd.Simulation`; None: the default, 0: cells fixed in the lab).
    """
    if state == "steady":
        from .sim import load_checkpoint

        sim, _ = load_checkpoint(steady_checkpoint(N, f, L_over_H, r, walls, tc, seed,
                                                   t_steady, progress),
                                 frame_interval=frame_interval)
        label, since = f"steady, from t = {t_steady:g}", t_steady
    elif state == "lattice":
        sim = _channel(N, f, L_over_H, r, walls, tc, seed, frame_interval)
        sim.run(duration=warmup)
        label, since = f"lattice start, timed after t = {warmup:g}", warmup
    else:
        raise ValueError(f"state must be 'steady' or 'lattice', not {state!r}")
    sim.reset_stats()
    t0 = time.process_time()
    sim.run_collisions(collisions)
    dt = time.process_time() - t0
    st = sim.stats()
    from .sim import events_per_collision

    kinds = events_per_collision(st)
    return {"collisions_per_second": st["pair_collisions"] / dt,
            "events_per_second": st["events"] / dt, "N": N, "f": f, "L_over_H": L_over_H,
            "r": r, "walls": walls, "collisions": int(st["pair_collisions"]),
            "cpu_seconds": dt, "events_per_collision": kinds,
            "tc_elastic_fraction": st["tc_elastic"] / max(st["pair_collisions"], 1.0),
            "state": state,
            "state_time": since, "state_detail": label,
            "frame_interval": sim.frame_interval, "frame_velocity": sim.frame_velocity}
