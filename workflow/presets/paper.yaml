# The seed's scenes (E. Khain, "Dense Granular Poiseuille Flow"):
#   Fig. 1: r = 0.95, N = 6480, f = 0.50, L/H = 1.25 (plug, R far above R_c)
#   Fig. 4: r = 0.95, N = 19440, f = 0.50, L/H = 3.75 (wavy, x-dependent two-phase flow)
# Use with: snakemake --cores 2 --configfile workflow/presets/paper.yaml
# Both scenes are long MD runs (hours); the hydrodynamics alone takes seconds.
scenes:
  - {r: 0.95, f: 0.5, N: 6480, L_over_H: 1.25}
  - {r: 0.95, f: 0.5, N: 19440, L_over_H: 3.75}
walls: rough
closure: enskog
engines:
  hydro: true
hydro:
  branch_f: [0.5]
