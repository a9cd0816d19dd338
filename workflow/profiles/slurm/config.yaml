# Run the same workflow on a SLURM cluster:
#   snakemake --workflow-profile workflow/profiles/slurm
# Needs the executor plugin: pip install -e ".[cluster]" (snakemake-executor-plugin-slurm).
#
# Nothing here is specific to one cluster. Per-rule runtime, mem_mb, cpus and MPI tasks come from
# the `resources:` section of config.yaml (and lammps.ranks / lammps.threads); account, partition
# or QOS belong on the command line or in your user profile, e.g.
#   snakemake --workflow-profile workflow/profiles/slurm \
#       --default-resources slurm_account=myproj slurm_partition=compute
executor: slurm
jobs: 100                 # SLURM jobs in the queue at once
latency-wait: 60          # shared file systems show outputs late
rerun-incomplete: true
printshellcmds: true

# Short jobs travel together: one scene's setup (geometry, hydro solution, EDMD scene file) is one
# SLURM job, and 20 scenes' setups share it; each trajectory's post-processing (profiles,
# comparison, closures) is one job, 10 trajectories per job. Simulations stay one job each.
# A group job uses at most `cores` cores: its short jobs run two at a time and the rest in
# series, so it asks SLURM for 2 cpus and the sum of its jobs' runtimes over 2.
cores: 2
groups:
  - scene=setup
  - hydro_scene=setup
  - edmd_scene=setup
  - profiles=post
  - compare=post
  - edmd_closures=post
group-components:
  - setup=20
  - post=10
