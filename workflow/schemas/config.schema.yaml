$schema: "http://json-schema.org/draft-07/schema#"
title: plugflow sweep configuration
description: >
  One file describes a sweep: a grid of scenes (every combination of the listed values) and the
  settings of each stage. Defaults below are filled in by snakemake.utils.validate.
type: object
additionalProperties: false
anyOf:
  - required: [grid]
  - required: [scenes]
properties:
  scenes:
    type: array
    minItems: 1
    description: explicit scenes, run in addition to the grid product
    items:
      type: object
      additionalProperties: false
      required: [r, f, N, L_over_H]
      properties:
        r: {type: number, exclusiveMinimum: 0, maximum: 1,
            description: "normal restitution coefficient, allowed range (0, 1]"}
        f: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1,
            description: "mean density relative to close packing, allowed range (0, 1)"}
        N: {type: integer, minimum: 2, description: "number of disks, an integer >= 2"}
        L_over_H: {type: number, exclusiveMinimum: 0,
                   description: "channel aspect ratio L/H, allowed range (0, inf)"}
        walls: {type: string, enum: [rough, bounce-back],
                description: "this scene's wall model (default: the top-level walls)"}
        engines:
          type: object
          additionalProperties: false
          description: "engines for this scene only, beside the top-level engines"
          properties:
            lammps: {type: boolean,
                     description: "false: no LAMMPS run of this scene (true/false)"}
  results:
    type: string
    default: results
    description: "folder for this sweep's results (presets name their own), a relative path"
  grid:
    type: [object, "null"]
    additionalProperties: false
    required: [r, f, N, L_over_H]
    description: the sweep; every combination of the values is one scene
    properties:
      r:
        type: array
        minItems: 1
        description: normal restitution coefficient, allowed range (0, 1]
        items: {type: number, exclusiveMinimum: 0, maximum: 1,
                description: "normal restitution coefficient, allowed range (0, 1]"}
      f:
        type: array
        minItems: 1
        description: mean density relative to close packing, allowed range (0, 1)
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1,
                description: "mean density relative to close packing, allowed range (0, 1)"}
      N:
        type: array
        minItems: 1
        description: number of disks, an integer >= 2 (and enough to form a channel of H, L >= 8 d)
        items: {type: integer, minimum: 2,
                description: "number of disks, an integer >= 2"}
      L_over_H:
        type: array
        minItems: 1
        description: channel aspect ratio L/H, allowed range (0, inf)
        items: {type: number, exclusiveMinimum: 0,
                description: "channel aspect ratio L/H, allowed range (0, inf)"}
  walls:
    type: string
    enum: [rough, bounce-back]
    default: rough
    description: "wall model of the grid's scenes: rough (fixed wall disks) or bounce-back (EDMD only; LAMMPS skips such scenes)"
  closure:
    type: string
    enum: [enskog, gzb]
    default: enskog
    description: "constitutive relations of the hydrodynamic model: enskog or gzb"
  engines:
    type: object
    additionalProperties: false
    default: {}
    description: which stages run
    properties:
      hydro: {type: boolean, default: true, description: "solve the steady hydrodynamics (true/false)"}
      edmd: {type: boolean, default: true, description: "run the event-driven hard-disk MD (true/false)"}
      lammps: {type: boolean, default: true, description: "run LAMMPS soft disks (true/false)"}
  lammps:
    type: object
    additionalProperties: false
    default: {}
    description: settings of the LAMMPS soft-disk runs (one per scene)
    properties:
      output:
        type: string
        enum: [trajectory, profiles, auto]
        default: trajectory
        description: "trajectory (dump: snapshots, maps, x-dependence test), profiles (in-situ slab averages only, no dump) or auto (profiles when the EDMD runs the same scenes)"
      overlap: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5, default: 0.02,
                description: "peak overlap / d at v_ref (sets k_n), allowed range (0, 0.5)"}
      v_ref: {type: number, exclusiveMinimum: 0, default: 40.0,
              description: "reference normal speed for the overlap, > 0"}
      dt_factor: {type: number, minimum: 10, default: 50.0,
                  description: "time step dt = t_c / dt_factor, dt_factor >= 10"}
      t_end: {type: number, exclusiveMinimum: 0, default: 200.0,
              description: "simulated time per run in sqrt(d/g), > 0"}
      dump_interval: {type: number, exclusiveMinimum: 0, default: 10.0,
                      description: "time between trajectory frames, > 0"}
      walls: {type: string, enum: [rough, flat], default: rough,
              description: "rough (frozen wall disks) or flat (fix wall/gran)"}
      seed: {type: integer, minimum: 0, default: 1, description: "random seed, integer >= 0"}
      ranks: {type: integer, minimum: 1, default: 1, description: "MPI ranks per run, >= 1"}
      threads: {type: integer, minimum: 1, default: 1,
                description: "OpenMP threads per rank, >= 1"}
      start: {type: string, enum: [random, hydro], default: random,
              description: "initial state: random, or hydro (from the scene's hydro profile)"}
  edmd:
    type: object
    additionalProperties: false
    default: {}
    description: settings of the event-driven MD runs (one per scene)
    properties:
      t_end: {type: number, exclusiveMinimum: 0, default: 600.0,
              description: "simulated time per run in sqrt(d/g), > 0"}
      sample_interval: {type: number, exclusiveMinimum: 0, default: 10.0,
                        description: "time between trajectory frames, > 0 and <= t_end"}
      checkpoint_interval: {type: number, exclusiveMinimum: 0, default: 60.0,
                            description: "time between checkpoints, > 0"}
      tc: {type: number, minimum: 0, default: 1.0e-4,
           description: "TC-model time of the inelastic-collapse guard, >= 0"}
      seed: {type: integer, minimum: 0, default: 1, description: "random seed, integer >= 0"}
      start: {type: string, enum: [random, hydro], default: random,
              description: "initial state: random, or hydro (from the scene's hydro profile)"}
  profiles:
    type: object
    additionalProperties: false
    default: {}
    description: coarse-graining of trajectories
    properties:
      bins: {type: [integer, "null"], minimum: 2, default: null,
             description: "slabs across the channel (null: one per d), integer >= 2"}
      kernel_width: {type: [number, "null"], exclusiveMinimum: 0, default: null,
                     description: "Gaussian kernel width in d instead of bins, > 0"}
      symmetrize: {type: boolean, default: true, description: "average y and -y (true/false)"}
  hydro:
    type: object
    additionalProperties: false
    default: {}
    description: settings of the steady hydrodynamic solver
    properties:
      gap:
        type: number
        minimum: 0
        maximum: 0.2
        default: 0.0
        description: "solid-phase density gap (relative to n_max), allowed range [0, 0.2]"
      tol:
        type: number
        exclusiveMinimum: 0
        maximum: 0.01
        default: 1.0e-5
        description: "solve_bvp tolerance, allowed range (0, 0.01]"
      boundary:
        type: string
        enum: [auto, no-slip, kinetic]
        default: auto
        description: "wall conditions of each scene's hydro solution: auto (no-slip for bounce-back walls, kinetic for rough walls), no-slip or kinetic"
      border_f:
        type: array
        minItems: 2
        default: [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75]
        description: "densities f at which the phase border R_c(f) is computed, each in (0, 1)"
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1,
                description: "density f, allowed range (0, 1)"}
      branch_f:
        type: array
        minItems: 1
        default: [0.5]
        description: "densities f at which the bifurcation diagram w(R) is traced, each in (0, 1)"
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1,
                description: "density f, allowed range (0, 1)"}
  figures:
    type: object
    additionalProperties: false
    default: {}
    description: optional study figures
    properties:
      md_branches: {type: boolean, default: false,
                    description: "MD plug widths on the hydro's w(R) of every closure and wall condition; the scenes must share N, f, L_over_H (true/false)"}
      stability: {type: boolean, default: false,
                  description: "linear stability s(k) of each scene's x-independent hydro state: dispersion relation and leading mode (docs/stability.md; minutes per plug scene) (true/false)"}
      stability_regularise: {type: number, exclusiveMinimum: 0, maximum: 0.01, default: 3.0e-4,
                             description: "fluidity floor that gives plug scenes a plug of finite viscosity for the stability figure, allowed range (0, 0.01]"}
  hysteresis:
    type: object
    additionalProperties: false
    default: {}
    description: the test of bistability (docs/fig3.md) - a second EDMD run of every scene, started from a plug
    properties:
      plug_from_r: {type: [number, "null"], exclusiveMinimum: 0, maximum: 1, default: null,
                    description: "restitution of the scene (same N, f, L_over_H, walls) whose hydro plug state starts each scene's second run (null: no second run), allowed range (0, 1]"}
      t_start: {type: number, minimum: 0, default: 100.0,
                description: "the plug starts are averaged from no earlier than this time (they melt in their density, not in their mean velocity or kinetic energy), >= 0"}
  preset:
    type: object
    additionalProperties: false
    description: what a preset is, printed when Snakemake starts
    properties:
      name: {type: string, description: "preset name"}
      expected_cpu_minutes: {type: number, minimum: 0,
                             description: "CPU minutes the preset took when measured, >= 0"}
      note: {type: string, description: "one line on what it runs"}
  closures:
    type: object
    additionalProperties: false
    default: {}
    description: the closure fitted to the EDMD measurements (needs engines.edmd)
    properties:
      fit: {type: boolean, default: true,
            description: "fit a closure and test it on the scenes' plug widths (true/false)"}
      box:
        type: array
        default: [0.1, 0.3, 0.5, 0.6, 0.65, 0.7, 0.72, 0.75]
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.78,
                description: "area fraction of a periodic box, (0, 0.78)"}
        description: "periodic boxes added to the fit (area fractions)"
      box_N: {type: integer, minimum: 100, default: 1000,
              description: "disks per periodic box, >= 100"}
  resources:
    type: object
    default: {}
    description: >
      per-rule resources for cluster executors (workflow/profiles/slurm): a `default` entry and
      entries named after rules; locally only threads matter
    propertyNames:
      enum: [default, scene, hydro_scene, hydro_border, hydro_branch, hydro_stability, edmd_scene, edmd_run,
             lammps_run, profiles, profiles_insitu, compare, summary, md_figures, edmd_closures,
             edmd_box, closure_fit, hydro_closure_states, hydro_closure_border, closure_table,
             md_branches, hydro_md_branch]
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        runtime: {type: integer, minimum: 1, description: "wall-clock limit in minutes, >= 1"}
        mem_mb: {type: integer, minimum: 1, description: "memory in MB, >= 1"}
  accuracy:
    type: object
    additionalProperties: false
    default: {}
    description: "the error target of the sweep's runs (target, fixed) and the
      speed-against-accuracy study (snakemake accuracy: the other keys)"
    properties:
      target:
        type: ["number", "null"]
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: null
        description: "relative statistical error the runs must reach (0, 1): each scene's
          run lengths and frame intervals (and the LAMMPS stiffness) are chosen by the error
          model (docs/errors.md); null keeps the configured edmd and lammps settings"
      fixed:
        type: array
        default: []
        items:
          enum: [edmd.t_end, edmd.sample_interval, lammps.t_end, lammps.dump_interval,
                 lammps.overlap]
        description: "settings that keep their configured values when target is set (one of
          edmd.t_end, edmd.sample_interval, lammps.t_end, lammps.dump_interval,
          lammps.overlap)"
      scene:
        type: object
        additionalProperties: false
        default: {r: 0.9, f: 0.6, N: 400, L_over_H: 1.25}
        description: "the scene of the study (keys r, f, N, L_over_H)"
        properties:
          r: {type: number, exclusiveMinimum: 0, maximum: 1,
              description: "normal restitution coefficient, allowed range (0, 1]"}
          f: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1,
              description: "mean density relative to close packing, allowed range (0, 1)"}
          N: {type: integer, minimum: 2, description: "number of disks, an integer >= 2"}
          L_over_H: {type: number, exclusiveMinimum: 0,
                     description: "channel aspect ratio L/H, allowed range (0, inf)"}
      seed: {type: integer, minimum: 0, default: 2,
             description: "random seed of the study's runs, integer >= 0"}
      frame_interval: {type: number, exclusiveMinimum: 0, default: 5.0,
                       description: "time between the study's frames (EDMD samples, LAMMPS dump), > 0"}
      reference_t_end: {type: number, exclusiveMinimum: 0, default: 1000.0,
                        description: "length of the EDMD reference run, > 0"}
      reference_tc: {type: number, minimum: 0, default: 1.0e-5,
                     description: "TC time of the reference run, >= 0"}
      edmd_t_end:
        type: array
        default: [100.0, 200.0, 400.0, 600.0]
        items: {type: number, exclusiveMinimum: 0, description: "EDMD run length, > 0"}
        description: "EDMD run lengths to test"
      edmd_tc:
        type: array
        default: [1.0e-5, 1.0e-4, 1.0e-3]
        items: {type: number, minimum: 0, description: "TC time, >= 0"}
        description: "TC-model times to test"
      hydro_tol:
        type: array
        default: [1.0e-2, 1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7]
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1,
                description: "solve_bvp tolerance, (0, 1)"}
        description: "solve_bvp tolerances to test (against a solve at 1e-9)"
      hydro_max_nodes:
        type: array
        default: [60, 100, 300, 1000, 20000]
        items: {type: integer, minimum: 10, description: "solve_bvp mesh cap, >= 10"}
        description: "solve_bvp mesh caps to test, at hydro.tol"
      edmd_tc_t_end: {type: number, exclusiveMinimum: 0, default: 400.0,
                      description: "run length of the tc runs, > 0"}
      lammps_overlap:
        type: array
        default: [0.08, 0.04, 0.02, 0.01]
        items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.5,
                description: "peak overlap / d at v_ref, (0, 0.5)"}
        description: "LAMMPS stiffness settings to test (as peak overlaps)"
      lammps_dt_factor:
        type: array
        default: [20.0, 50.0, 100.0]
        items: {type: number, minimum: 10, description: "t_c / dt, >= 10"}
        description: "LAMMPS time steps to test (as t_c / dt)"
      lammps_t_end: {type: number, exclusiveMinimum: 0, default: 200.0,
                     description: "LAMMPS run length, > 0"}
      bins:
        type: array
        default: [5, 10, 20, 40]
        items: {type: integer, minimum: 2, description: "slabs across the channel, >= 2"}
        description: "coarse-graining bins to test"
      kernel_width:
        type: array
        default: [0.5, 1.0, 2.0, 4.0]
        items: {type: number, exclusiveMinimum: 0, description: "kernel width in d, > 0"}
        description: "Gaussian kernel widths to test"
