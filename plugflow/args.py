"""Argument types for the command line: the same limits the config schema sets, checked at
parse time so that a bad flag is a one-line usage error (exit 2) before anything runs."""

from __future__ import annotations

import argparse
import math


def _number(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"{text} is not a finite number")
    return x


def finite(text: str) -> float:
    """Any finite number."""
    return _number(text)


def positive(text: str) -> float:
    """A finite number > 0."""
    x = _number(text)
    if not x > 0:
        raise argparse.ArgumentTypeError(f"{text} must be > 0")
    return x


def non_negative(text: str) -> float:
    """A finite number >= 0."""
    x = _number(text)
    if not x >= 0:
        raise argparse.ArgumentTypeError(f"{text} must be >= 0")
    return x


def density(text: str) -> float:
    """f, a density relative to close packing: in (0, 1)."""
    x = _number(text)
    if not 0 < x < 1:
        raise argparse.ArgumentTypeError(f"density f = {text} is outside (0, 1)")
    return x


def restitution(text: str) -> float:
    """r, in (0, 1]."""
    x = _number(text)
    if not 0 < x <= 1:
        raise argparse.ArgumentTypeError(f"restitution r = {text} is outside (0, 1]")
    return x


def tolerance(text: str) -> float:
    """A solver tolerance: in (0, 0.01], as the config allows (hydro.tol)."""
    x = _number(text)
    if not 0 < x <= 0.01:
        raise argparse.ArgumentTypeError(f"{text} is outside (0, 0.01]")
    return x


def count(text: str) -> int:
    """A whole number >= 1."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"{text} must be >= 1")
    return n
