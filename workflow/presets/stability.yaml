# The linear stability of the default one-phase scene tested by MD (docs/stability.md):
# r = 0.9, f = 0.3, rough walls, the channel width of the default sweep (N = 1155 at
# L/H = 1.25) and longer channels of the same width. `plugflow hydro stability` predicts the
# x-independent flow stable at L/H = 1.25 and a growing sinuous mode for L/H above 1.40.
# Use with: snakemake --cores 2 --configfile workflow/presets/stability.yaml
# Results in results/stability/.
preset:
  name: stability
  note: "MD test of the one-phase stability prediction: r = 0.9, f = 0.3, L/H = 1.25-3.75"
results: results/stability
grid: null
scenes:
  - {r: 0.9, f: 0.3, N: 1155, L_over_H: 1.25}
  - {r: 0.9, f: 0.3, N: 2310, L_over_H: 2.5}
  - {r: 0.9, f: 0.3, N: 3465, L_over_H: 3.75}
walls: rough
closure: enskog
engines:
  hydro: true
  edmd: true
  lammps: false
edmd:
  t_end: 600.0
  sample_interval: 2.0
  checkpoint_interval: 100.0
closures:
  fit: false
figures:
  stability: true
