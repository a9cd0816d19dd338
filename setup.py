"""Build hook for the compiled parts; all metadata lives in pyproject.toml."""

from setuptools import setup

setup()
