# The seed's Fig. 3 by MD: the plug width w against R at the Fig. 1 geometry (f = 0.5,
# L/H = 1.25, N = 6480, rough walls), R varied through r at fixed H (so eps is fixed, as in the
# seed), from 0.5 to 3 times the enskog no-slip border R_c(f = 0.5) = 379.66 (filled width
# H - d = 93.757 d: r = sqrt(1 - R / 18410.6)). EDMD to t = 1000 each (steady from t = 200-300).
# Use with: snakemake --cores 2 --configfile workflow/presets/fig3.yaml
# Results in results/fig3/; the figure is results/fig3/md_branches.png (docs/fig3.md).
preset:
  name: fig3
  expected_cpu_minutes: 45   # measured 2026-12-18: 9 EDMD runs of 192-298 CPU s (33 min), the other jobs 12 (docs/fig3.md)
  note: "seed Fig. 3: 9 EDMD scenes at R = 0.5-3 R_c, one geometry"
results: results/fig3
grid: null
scenes:
  - {r: 0.994831, f: 0.5, N: 6480, L_over_H: 1.25}   # R = 0.50 R_c
  - {r: 0.992237, f: 0.5, N: 6480, L_over_H: 1.25}   # 0.75
  - {r: 0.990677, f: 0.5, N: 6480, L_over_H: 1.25}   # 0.90
  - {r: 0.989635, f: 0.5, N: 6480, L_over_H: 1.25}   # 1.00
  - {r: 0.988593, f: 0.5, N: 6480, L_over_H: 1.25}   # 1.10
  - {r: 0.987027, f: 0.5, N: 6480, L_over_H: 1.25}   # 1.25
  - {r: 0.984412, f: 0.5, N: 6480, L_over_H: 1.25}   # 1.50
  - {r: 0.979161, f: 0.5, N: 6480, L_over_H: 1.25}   # 2.00
  - {r: 0.968574, f: 0.5, N: 6480, L_over_H: 1.25}   # 3.00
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
closures:
  fit: false
figures:
  md_branches: true
