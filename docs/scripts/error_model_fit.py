"""Fit and check the error model of analysis/errors.py on measured error times
(the JSON of docs/scripts/error_model_data.py); prints the tables of docs/errors.md.

C_X is the 90th percentile over the steady runs at f >= 0.3 of (K_meas - V_X dt) N g / u_bar
(the collective part left after the model's local part, which has no fitted number); the
check is the ratio of the predicted error time to the measured one, per run and quantity,
with analysis/errors.py's C_X. The transient: the steady window's start against the model's.

Usage:
    .venv/bin/python docs/scripts/error_model_fit.py DATA.json [DATA.json ...]
"""

import json
import sys

import numpy as np

from analysis.errors import C_COLL, LOCAL_DT_MIN, QUANTITIES, TRANSIENT

KEY = {"Q": "Q", "u0": "u0", "n": "n_profile", "u": "u_profile", "T": "T_profile"}


def main():
    rows = [r for p in sys.argv[1:] for r in json.load(open(p))]
    steady = [r for r in rows if r["steady"]]
    print(f"{len(rows)} runs, {len(steady)} steady\n")
    fitted = {}
    for X in QUANTITIES:
        c = [(r[KEY[X]]["K"] - r["V"][X] * max(r["frame_interval"], LOCAL_DT_MIN))
             * r["N"] / r["u_bar"] for r in steady]
        c90 = [x for x, r in zip(c, steady, strict=True) if r["f"] >= 0.3]
        fitted[X] = float(np.percentile(c90, 90))
        print(f"C_{X}: 90th percentile (f >= 0.3, {len(c90)} runs) {fitted[X]:.4g}; median "
              f"{np.median(c):.3g}, max {max(c):.3g} (all steady); analysis/errors.py: "
              f"{C_COLL[X]:g}")
    print("\n| scene (r, f, N, L/H, walls, seed) | steady | window | "
          + " | ".join(f"K_{X} meas. | pred./meas." for X in QUANTITIES)
          + " | window start / model |")
    print("|---" * (4 + 2 * len(QUANTITIES)) + "|")
    ratios = {X: [] for X in QUANTITIES}
    for r in rows:
        dt = max(r.get("frame_interval", 2.0), LOCAL_DT_MIN)
        cells = []
        for X in QUANTITIES:
            K = r[KEY[X]]["K"]
            pred = C_COLL[X] * r["u_bar"] / r["N"] + r["V"][X] * dt
            cells += [f"{K:.3g}", f"{pred / K:.2f}"]
            if r["steady"]:
                ratios[X].append(pred / K)
        seed = r["trajectory"].rsplit("_s", 1)[-1].split(".")[0] if "_s" in \
            r["trajectory"].rsplit("/", 1)[-1] else "1"
        ts = (f"{r['t_steady']:.0f} / {TRANSIENT[0] + TRANSIENT[1] * r['u_bar']:.0f}"
              if r["steady"] else "-")
        print(f"| {r['r']}, {r['f']}, {r['N']}, {r['L_over_H']}, {r['walls']}, {seed} | "
              f"{'yes' if r['steady'] else 'no'} | {r.get('window', 0):.0f} | "
              + " | ".join(cells) + f" | {ts} |")
    print("\npredicted/measured K over the steady runs (analysis/errors.py's C_X):")
    for X in QUANTITIES:
        a = np.array(ratios[X])
        print(f"  {X}: median {np.median(a):.2f}, range {a.min():.2f}-{a.max():.2f}, "
              f"error ratio sqrt: {np.sqrt(a.min()):.2f}-{np.sqrt(a.max()):.2f}")
    over = [r for r in steady
            if r["t_steady"] > TRANSIENT[0] + TRANSIENT[1] * r["u_bar"] + r["t_end"] / 10]
    print(f"transient: {len(steady) - len(over)} of {len(steady)} steady runs start their window "
          f"within a block (t_end / 10) of {TRANSIENT[0]:g} + {TRANSIENT[1]:g} u_bar / g")


if __name__ == "__main__":
    main()
