# The seed's Fig. 4 by MD: the Fig. 1 parameters (r = 0.95, f = 0.5, rough walls) in channels
# of L/H = 1.25, 2.5, 3.75 and 5 (N = 6480 ... 25920: the same H, L growing), to find where the
# x-independent plug flow gives way to the S-shaped density wave. Each scene gets the
# x-dependence test, a snapshot, the 2D maps and a kymograph of the density along x.
# Use with: snakemake --cores 2 --configfile workflow/presets/fig4.yaml
# Results in results/fig4/ (docs/fig4.md).
preset:
  name: fig4
  note: "seed Fig. 4: 4 EDMD channels of L/H = 1.25-5 at the Fig. 1 parameters"
results: results/fig4
grid: null
scenes:
  - {r: 0.95, f: 0.5, N: 6480, L_over_H: 1.25}
  - {r: 0.95, f: 0.5, N: 12960, L_over_H: 2.5}
  - {r: 0.95, f: 0.5, N: 19440, L_over_H: 3.75}
  - {r: 0.95, f: 0.5, N: 25920, L_over_H: 5.0}
walls: rough
closure: enskog
engines:
  hydro: true
  edmd: true
  lammps: false
hydro:
  branch_f: [0.5]
edmd:
  t_end: 1200.0
  sample_interval: 10.0
  checkpoint_interval: 100.0
closures:
  fit: false
