# The test of bistability (the seed's Fig. 3 claim of three steady states just below the
# border): at the Fig. 1 geometry (f = 0.5, L/H = 1.25, N = 6480, rough walls; R varied through
# r at fixed H, as in the fig3 preset), six values of R from 0.91 to 1.01 of the MD's border
# R_c,MD = 377 +- 2, each run twice: from the random start and from the `enskog` kinetic hydro
# plug of the same geometry at R = 474.6 (1.25 R_c, r = 0.987027: a plug 16.7 d wide), same
# seed and settings. Bistable where the two end apart (md_branches.json, key hysteresis).
# Use with: snakemake --cores 2 --configfile workflow/presets/hysteresis.yaml
# Results in results/hysteresis/; the figure is results/hysteresis/md_branches.png (docs/fig3.md).
preset:
  name: hysteresis
  expected_cpu_minutes: 56   # measured 2026-12-17: 12 EDMD runs of 217-245 CPU s, hydro and analysis ~10 min
  note: "seed Fig. 3 bistability: 6 scenes at R = 0.91-1.01 R_c,MD, each from a random and a plug start"
results: results/hysteresis
grid: null
scenes:
  - {r: 0.990677, f: 0.5, N: 6480, L_over_H: 1.25}   # R = 341.7
  - {r: 0.990010, f: 0.5, N: 6480, L_over_H: 1.25}   # 366.0
  - {r: 0.989873, f: 0.5, N: 6480, L_over_H: 1.25}   # 371.0
  - {r: 0.989791, f: 0.5, N: 6480, L_over_H: 1.25}   # 374.0
  - {r: 0.989727, f: 0.5, N: 6480, L_over_H: 1.25}   # 376.3
  - {r: 0.989635, f: 0.5, N: 6480, L_over_H: 1.25}   # 379.7
walls: rough
closure: enskog
engines:
  hydro: true
  edmd: true
  lammps: false
hydro:
  branch_f: [0.5]
edmd:
  t_end: 1000.0
  sample_interval: 20.0
  checkpoint_interval: 100.0
hysteresis:
  plug_from_r: 0.987027
  t_start: 100.0
closures:
  fit: false
figures:
  md_branches: true
  stability: false   # not this study's question (3-5 CPU min per plug scene)
