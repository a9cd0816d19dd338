"""LAMMPS stage: the soft-disk model of MODEL.md section 7 and the runtime that loads LAMMPS."""
