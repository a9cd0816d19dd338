"""The same physics with the cells fixed in the lab and moving with the flow (edmd_set_frame).

Run:  .venv/bin/python docs/scripts/frame_check.py --frame-interval F --t 150 --out OUT.json
From the cached steady state of the seed's Fig. 1 channel (edmd/bench.py, t = 300), runs
``--t`` time units in blocks of ``--block`` and prints, per block: the wall normal stress, the
pair collision rate, the dissipation rate, the mean x-velocity (the flow rate per disk), the
centre-line velocity (|y| < 2) and the granular temperature; then the means over blocks with
their standard errors. Two runs, with --frame-interval 0 and 10, are compared in
benchmarks/README.md (the trajectories part by chaos, so agreement is within the block errors).
"""

import argparse
import json
import time

import numpy as np

from edmd.bench import steady_checkpoint
from edmd.sim import kinetic_temperature, load_checkpoint


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--frame-interval", dest="frame_interval", type=float, required=True)
    ap.add_argument("--t", type=float, default=150.0)
    ap.add_argument("--block", type=float, default=15.0)
    ap.add_argument("--sample", type=float, default=0.5)
    ap.add_argument("--out")
    a = ap.parse_args()
    sim, _ = load_checkpoint(steady_checkpoint(), frame_interval=a.frame_interval)
    blocks = []
    t_start, cpu0 = sim.report_time, time.process_time()
    while sim.report_time < t_start + a.t - 1e-9:
        sim.reset_stats()
        t0 = sim.report_time
        samples = []
        while sim.report_time < t0 + a.block - 1e-9:
            sim.run(duration=a.sample)
            pos, vel = sim.state()
            centre = np.abs(pos[:, 1]) < 2.0
            samples.append((vel[:, 0].mean(), vel[centre, 0].mean(),
                            kinetic_temperature(pos[:, 1], vel, sim.H)))
        st = sim.stats()
        dt = sim.report_time - t0
        s = np.mean(samples, axis=0)
        blocks.append({"wall_stress": sim.pressure(st, 0.0, dt),
                       "collision_rate": st["pair_collisions"] / dt,
                       "dissipation_rate": st["dissipated"] / dt,
                       "mean_vx": s[0], "centre_vx": s[1], "temperature": s[2]})
        print(json.dumps(blocks[-1]), flush=True)
    keys = blocks[0].keys()
    arr = {k: np.array([b[k] for b in blocks]) for k in keys}
    out = {"frame_interval": a.frame_interval, "t": a.t, "block": a.block,
           "cpu_seconds": time.process_time() - cpu0,
           "mean": {k: float(v.mean()) for k, v in arr.items()},
           "stderr": {k: float(v.std(ddof=1) / np.sqrt(len(v))) for k, v in arr.items()}}
    print(json.dumps(out, indent=2))
    if a.out:
        with open(a.out, "w") as fh:
            json.dump(out, fh, indent=2)


if __name__ == "__main__":
    main()
