"""Build hook for the compiled part; all metadata lives in pyproject.toml.

The event-driven engine's C core (edmd/src) knows nothing of Python: it is compiled by
setuptools as a plain shared library named like an extension module (so that `pip install`
and `pip install -e .` put it beside the package with no extra tooling) and loaded with ctypes
by edmd/_core.py. It has no PyInit function and is never imported as a module.
"""

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


class BuildCLibrary(build_ext):
    def get_export_symbols(self, ext):
        return []  # a C library, not a Python extension: no PyInit_ symbol to export


setup(
    ext_modules=[
        Extension(
            "edmd._edmd",
            # one translation unit: edmd.c includes internal.h and the four parts in order
            sources=["edmd/src/edmd.c"],
            depends=["edmd/src/edmd.h", "edmd/src/internal.h", "edmd/src/queue.c",
                     "edmd/src/flight.c", "edmd/src/events.c", "edmd/src/api.c"],
            extra_compile_args=["-std=c11", "-O3", "-Wall", "-Wextra", "-Wpedantic"],
            libraries=["m"],
        )
    ],
    cmdclass={"build_ext": BuildCLibrary},
)
