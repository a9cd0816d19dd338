# The small sweep of the SLURM test (tests/slurm/test_slurm.sh): two scenes, every engine,
# LAMMPS on two MPI ranks. Short runs: the point is identical outputs, not converged physics.
grid:
  r: [0.9]
  f: [0.3, 0.6]
  N: [400]
  L_over_H: [1.25]
engines: {hydro: true, edmd: true, lammps: true}
hydro: {branch_f: [0.5]}
edmd: {t_end: 120.0, sample_interval: 5.0, checkpoint_interval: 60.0}
lammps: {t_end: 60.0, dump_interval: 5.0, ranks: 2}
resources:
  default: {runtime: 10, mem_mb: 500}
  edmd_run: {runtime: 20, mem_mb: 1000}
  lammps_run: {runtime: 20, mem_mb: 1000}
  profiles: {runtime: 20, mem_mb: 2000}
