from lammps_inputs.runtime import executable, lammps


def test_lammps_starts_with_granular():
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none"])
    try:
        assert lmp.has_package("GRANULAR")
        assert lmp.version() >= 20250722
    finally:
        lmp.close()


def test_lmp_executable_runs_with_granular():
    # the program the stage runs (not only a path): it starts and lists the GRANULAR package
    import subprocess

    p = subprocess.run([executable(), "-h"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-500:]
    packages = p.stdout.split("Installed packages:")[1].split("\n\n")[1].split()
    assert "GRANULAR" in packages
