from lammps_inputs.runtime import executable, lammps


def test_lammps_starts_with_granular():
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none"])
    try:
        assert lmp.has_package("GRANULAR")
        assert lmp.version() >= 20250722
    finally:
        lmp.close()


def test_lmp_executable_found():
    assert executable().endswith("lmp")
