# The seed's scenes (E. Khain, "Dense Granular Poiseuille Flow"):
#   Fig. 1: r = 0.95, N = 6480, f = 0.50, L/H = 1.25 (plug, R far above R_c)
#   Fig. 4: r = 0.95, N = 19440, f = 0.50, L/H = 3.75 (wavy, x-dependent two-phase flow)
# Use with: snakemake --cores 2 --configfile workflow/presets/paper.yaml
# EDMD: the Fig. 1 scene to t = 1500 took about 19 CPU minutes here (steady from t ~ 300);
# Fig. 4 has three times the disks. LAMMPS is off: at the default stiffness a steady Fig. 1
# run is ~20 CPU minutes per 200 time units; switch it on with engines: {lammps: true}.
preset:
  name: paper
  note: "seed Figs. 1 and 4 by EDMD (Fig. 4: 19440 disks); hours of MD"
results: results/paper
grid: null
scenes:
  - {r: 0.95, f: 0.5, N: 6480, L_over_H: 1.25}
  - {r: 0.95, f: 0.5, N: 19440, L_over_H: 3.75}
walls: rough
closure: enskog
engines:
  hydro: true
  edmd: true
  lammps: false
hydro:
  branch_f: [0.5]
edmd:
  t_end: 1500.0
  sample_interval: 25.0
  checkpoint_interval: 150.0
