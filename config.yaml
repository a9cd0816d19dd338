# plugflow sweep. Every combination of the grid values is one scene, and so is each entry of
# `scenes`; results go to results/r~R/f~F/N~N/LH~L_over_H/walls~WALLS/. Check a file with
# `plugflow check config.yaml`; the allowed keys, ranges and defaults are in
# workflow/schemas/config.schema.yaml.
grid:
  r: [0.9]                # normal restitution, (0, 1]
  f: [0.3, 0.6]           # mean density / close packing, (0, 1)
  N: [1155]               # disks; with f and L_over_H this fixes H and L
  L_over_H: [1.25]        # aspect ratio of the periodic channel

walls: rough              # the grid's walls: rough (fixed wall disks) | bounce-back (EDMD only)

# Scenes beyond the grid, each with its own walls (default: the top-level walls) and engines.
# The first is the plug channel between bounce-back walls, where the hydro's no-slip adiabatic
# conditions are exact, so its comparison measures the closure alone (LAMMPS has no such wall
# and skips it). The second repeats a grid scene, which adds no scene: it only keeps LAMMPS to
# the plug scene, so that the default sweep stays short (a LAMMPS run of a default scene costs
# 8-12 CPU minutes, the EDMD of it 10-15 CPU seconds; docs/results.md has the f = 0.3 one).
scenes:
  - {r: 0.9, f: 0.6, N: 1155, L_over_H: 1.25, walls: bounce-back}
  - {r: 0.9, f: 0.3, N: 1155, L_over_H: 1.25, engines: {lammps: false}}
closure: enskog           # enskog | gzb (MODEL.md section 3)

engines:
  hydro: true
  edmd: true
  lammps: true

hydro:
  gap: 0.0                # solid-phase density gap (MODEL.md "gap" option)
  tol: 1.0e-5             # solve_bvp tolerance (see the tolerance study in hydro/README.md)
  boundary: auto          # wall conditions: auto (bounce-back: no-slip; rough: kinetic) | no-slip | kinetic
  branch_f: [0.5]         # densities of the bifurcation diagrams w(R)

edmd:
  t_end: 600.0            # simulated time, units sqrt(d/g); steady flow after ~150 here.
                          # Predicted errors on the default scenes (plugflow plan): Q 0.3-0.7 %,
                          # n, u profiles 0.5-1.1 %, T profile 1.7-3.8 %; 7-15 CPU s each
  sample_interval: 10.0   # time between trajectory frames
  checkpoint_interval: 60.0
  tc: 1.0e-4              # TC-model time of the inelastic-collapse guard
  seed: 1
  start: random           # random | hydro (start from the hydro profile; its plug is placed
                          # as one crystal with rows along the flow, which the flow's own
                          # plug is not: in longer channels the two differ, docs/fig4.md)

profiles:
  bins: null              # null: one slab per d across the channel
  kernel_width: null      # or a Gaussian kernel of this width (d)
  symmetrize: true

lammps:
  overlap: 0.02           # peak overlap / d at v_ref: the hardness knob (sets k_n); Q and u0
                          # 4.4 % above the EDMD's hard disks on the plug scene (docs/errors.md)
  v_ref: 40.0             # reference normal speed, sqrt(g d); 10 is too soft here (README)
  dt_factor: 50           # dt = t_c / dt_factor
  t_end: 200.0            # simulated time (the stiff run is steady after ~90). Shorter than
                          # the error model's transient envelope (317 on the plug scene), so
                          # the plan predicts no error for it; accuracy.target would choose 680
                          # (15-60 CPU min with the stiffness it needs against 9: docs/errors.md)
  dump_interval: 10.0
  walls: rough            # rough (frozen wall disks, as in the EDMD) | flat (wall/gran)
  seed: 1
  ranks: 1                # MPI ranks per run (mpiexec from the mpich wheel)
  threads: 1              # OpenMP threads per rank
  output: trajectory      # trajectory (dump) | profiles (in-situ averages, no dump) | auto
  start: random           # random | hydro (start from the hydro profile)

closures:
  fit: true               # fit a closure to the EDMD measurements, test it on the plug widths
  box: [0.1, 0.3, 0.5, 0.6, 0.65, 0.7, 0.72, 0.75]   # periodic boxes in the fit (area fractions)
  box_N: 1000

# The test of bistability (docs/fig3.md, workflow/presets/hysteresis.yaml): with plug_from_r
# set, every scene runs a second time, from the hydro plug state of its geometry at that r
hysteresis:
  plug_from_r: null       # null: one run per scene
  t_start: 100.0          # the plug starts are averaged from no earlier than this time

# Optional figures (workflow/schemas/config.schema.yaml lists them)
figures:
  stability: true         # linear stability s(k) of each scene's hydro state (docs/stability.md)

# Per-rule resources for cluster runs (`--workflow-profile workflow/profiles/slurm`, README);
# runtime in minutes, mem_mb in MB. LAMMPS jobs ask for lammps.ranks tasks of lammps.threads cpus.
resources:
  default: {runtime: 20, mem_mb: 1000}
  scene: {runtime: 2, mem_mb: 500}
  edmd_scene: {runtime: 2, mem_mb: 500}
  hydro_scene: {runtime: 5, mem_mb: 1000}
  hydro_border: {runtime: 30, mem_mb: 1000}
  hydro_branch: {runtime: 30, mem_mb: 1000}
  hydro_stability: {runtime: 30, mem_mb: 2000}
  edmd_run: {runtime: 240, mem_mb: 2000}     # t_end 600 at N = 1155 takes ~2 min here
  lammps_run: {runtime: 240, mem_mb: 2000}
  profiles: {runtime: 60, mem_mb: 4000}

accuracy:
  # target: a relative statistical error (e.g. 0.01) every run must reach. Each scene's EDMD and
  # LAMMPS run lengths and frame intervals are then chosen by the error model before the runs
  # (docs/errors.md; `plugflow plan` shows them), and the report sets the errors predicted
  # beside those reached. null: the edmd and lammps settings below are used as they stand
  # (their predicted errors: `plugflow plan config.yaml`).
  target: null
  fixed: []               # with a target, keep these as configured, e.g. [lammps.t_end]
  # `snakemake accuracy --cores 2`: error against cost of each knob (about 8 minutes)
  scene: {r: 0.9, f: 0.6, N: 400, L_over_H: 1.25}
  reference_t_end: 1000.0   # long EDMD reference of true hard disks
  reference_tc: 1.0e-5
  edmd_t_end: [100.0, 200.0, 400.0, 600.0]
  edmd_tc: [1.0e-5, 1.0e-4, 1.0e-3]
  edmd_tc_t_end: 400.0
  lammps_overlap: [0.08, 0.04, 0.02, 0.01]
  lammps_dt_factor: [20.0, 50.0, 100.0]
  lammps_t_end: 200.0
  hydro_tol: [1.0e-2, 1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7]   # against a solve at 1e-9
  hydro_max_nodes: [60, 100, 300, 1000, 20000]                # mesh cap at hydro.tol
  bins: [5, 10, 20, 40]
  kernel_width: [0.5, 1.0, 2.0, 4.0]
