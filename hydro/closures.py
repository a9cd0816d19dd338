"""Constitutive relations of the steady hydrodynamics (MODEL.md section 3).

Every closure is written relative to the dilute limits of 2D Enskog-Boltzmann theory,

    p = n T Z(n),  eta = eta0 F_eta(n),  kappa = kappa0 F_k(n),  Gamma = Gamma0 G(n),

with n the number density relative to close packing (0 < n < 1). The shear-viscosity factor
carries the shared divergence factor D(n) = (1 - n)/(1 - n/n_eta), which moves the divergence of
eta from close packing (n = 1) to n_eta. The solver never uses F_eta itself but the *fluidity*
1/F_eta, which goes linearly to zero at n_eta and stays finite (MODEL.md notes), so a closure
supplies ``F_eta_base`` (F_eta without D) and :meth:`Closure.fluidity` applies D.

A closure is data for the solver: a small object with the methods below. To add one, subclass
:class:`Closure`, implement ``Z``, ``dZ``, ``F_eta_base``, ``F_k`` and ``G`` as vectorised
numpy functions of n, and register it with :func:`register`. No solver code changes.

Example
-------
>>> c = get("enskog")
>>> round(float(c.Z(1e-9)), 6)  # dilute limit: ideal gas
1.0
>>> float(c.fluidity(N_ETA))  # the shear viscosity diverges at n_eta
0.0
"""

from __future__ import annotations

import functools
import math
import os

import numpy as np

from plugflow.scene import N_ETA, NU_MAX


class Closure:
    """Base class; see the module docstring. All methods take and return numpy arrays."""

    name = "base"
    description = ""
    #: True for a closure whose viscosity stays finite above n_eta (:class:`Regularised`): its
    #: "one-phase" states may be denser than n_eta (a plug of finite viscosity)
    single_phase = False

    def Z(self, n):
        raise NotImplementedError

    def dZ(self, n):
        """dZ/dn; the default is a central difference (override with the exact one)."""
        h = 1e-7
        return (self.Z(n + h) - self.Z(n - h)) / (2 * h)

    def F_eta_base(self, n):
        raise NotImplementedError

    def F_k(self, n):
        raise NotImplementedError

    def G(self, n):
        raise NotImplementedError

    def F_zeta(self, n):
        """Bulk viscosity over eta0 (only the time-dependent equations need it).

        The default is the 2D Enskog form (16/pi) nu^2 chi (Garzo and Dufty, PRE 59, 5895,
        1999, elastic limit; half of it is the (8/pi) nu^2 chi term of Enskog's F_eta) with
        the contact value chi of the ``enskog`` closure; a closure may override it.
        """
        nu = NU_MAX * np.asarray(n, dtype=float)
        return (16.0 / math.pi) * nu**2 * _ENSKOG_CHI(n)

    # -- derived, shared by every closure ---------------------------------------------------
    def D(self, n):
        """Viscosity-divergence factor (1 - n)/(1 - n/n_eta)."""
        return (1.0 - n) / (1.0 - n / N_ETA)

    def F_eta(self, n):
        return self.F_eta_base(n) * self.D(n)

    def fluidity(self, n):
        """1/F_eta = (1 - n/n_eta) / ((1 - n) F_eta_base): zero at n_eta, negative above it."""
        return (1.0 - n / N_ETA) / ((1.0 - n) * self.F_eta_base(n))

    def h(self, n):
        """n Z(n): the pressure over T."""
        return n * self.Z(n)

    def dh(self, n):
        return self.Z(n) + n * self.dZ(n)

    def n_of_h(self, w):
        """Invert h(n) = n Z(n) = w (h increases from 0 to infinity on 0 < n < 1).

        A monotone table in (log w, logit n) gives the start, two Newton steps polish it to
        round-off; vectorised, so the solver can use temperature as its state variable and
        closures whose Z has kinks (``enskog`` at area fraction 0.70) stay smooth in T.
        """
        if getattr(self, "_table", None) is None:
            s = np.linspace(-30.0, 25.0, 4001)  # logit n: n from 1e-13 to 1 - 1e-11
            n = 1.0 / (1.0 + np.exp(-s))
            self._table = (np.log(self.h(n)), s)
        lw, s = self._table
        w = np.asarray(w, dtype=float)
        n = 1.0 / (1.0 + np.exp(-np.interp(np.log(np.maximum(w, 1e-300)), lw, s)))
        for _ in range(2):
            n = n - (self.h(n) - w) / self.dh(n)
            n = np.clip(n, 1e-15, 1.0 - 1e-13)
        return n

    def __repr__(self):
        return f"<closure {self.name}>"


class Enskog(Closure):
    """2D Enskog theory of elastic disks with Henderson's contact value, continued above
    area fraction 0.70 by a form that diverges at close packing (MODEL.md)."""

    name = "enskog"
    description = "2D Enskog, Henderson chi (nu < 0.70), chi ~ 1/(nu_max - nu) above"
    nu_join = 0.70

    def __init__(self):
        nu = self.nu_join
        self._chi_join = (1 - 7 * nu / 16) / (1 - nu) ** 2

    def chi(self, n):
        nu = NU_MAX * np.asarray(n, dtype=float)
        low = (1 - 7 * nu / 16) / (1 - nu) ** 2
        high = self._chi_join * (NU_MAX - self.nu_join) / (NU_MAX - nu)
        return np.where(nu < self.nu_join, low, high)

    def dchi_dnu(self, n):
        nu = NU_MAX * np.asarray(n, dtype=float)
        low = (25 / 16 - 7 * nu / 16) / (1 - nu) ** 3
        high = self._chi_join * (NU_MAX - self.nu_join) / (NU_MAX - nu) ** 2
        return np.where(nu < self.nu_join, low, high)

    def Z(self, n):
        nu = NU_MAX * n
        return 1 + 2 * nu * self.chi(n)

    def dZ(self, n):
        nu = NU_MAX * n
        return NU_MAX * (2 * self.chi(n) + 2 * nu * self.dchi_dnu(n))

    def F_eta_base(self, n):
        nu = NU_MAX * n
        chi = self.chi(n)
        return 1 / chi + 2 * nu + (1 + 8 / math.pi) * nu**2 * chi

    def F_k(self, n):
        nu = NU_MAX * n
        chi = self.chi(n)
        return 1 / chi + 3 * nu + (9 / 4 + 4 / math.pi) * nu**2 * chi

    def G(self, n):
        return self.chi(n)


class GZB(Closure):
    """Free-volume interpolation in the style of Grossman, Zhou and Ben-Naim (PRE 55, 4200)."""

    name = "gzb"
    description = "free-volume interpolation (Grossman, Zhou, Ben-Naim 1997)"
    a = 1 - math.sqrt(3 / 8)
    b = 4 * math.sqrt(2 / 3)

    def Lf(self, n):
        return (1 - n) / (1 - self.a * n)

    def Z(self, n):
        return (1 + n) / (1 - n)

    def dZ(self, n):
        return 2 / (1 - n) ** 2

    def F_k(self, n):
        lf = self.Lf(n)
        return (lf + self.b * n) ** 2 / lf

    def F_eta_base(self, n):
        return self.F_k(n)

    def G(self, n):
        return 1 / self.Lf(n)


class Fitted(Enskog):
    """``enskog`` with corrections measured in the event-driven MD (``plugflow closure-fit``).

    Each measured function X of Z - 1 (the collisional part, 2 nu chi), G, F_eta_base and
    F_k is ``enskog``'s times exp(a nu^k), with a fitted and k chosen, per function, from
    the file's parameters; a function the file does not correct is ``enskog``'s. The
    corrections go to 1 as nu -> 0, so the dilute limits are exact, and they are smooth. The
    shared divergence of eta at n_eta (D) is kept: the solver's plug is the region n >=
    n_eta (MODEL.md), whatever the MD's viscosity does there.

    Load one with ``get("fitted:PATH")`` (the ``--closure`` option of ``plugflow hydro``).
    """

    name = "fitted"
    CORRECTED = ("Z", "G", "F_eta", "F_k")

    def __init__(self, params: dict, source: str = ""):
        super().__init__()
        for key, p in params.items():
            if key not in self.CORRECTED:
                raise ValueError(f"fitted closure {source}: unknown function {key!r}; "
                                 f"the fit corrects {', '.join(self.CORRECTED)}")
            if p is not None and not (math.isfinite(p["a"]) and p["k"] > 0):
                raise ValueError(f"fitted closure {source}: bad parameters for {key}: {p}")
        self.params = params
        self.source = source
        self.description = f"enskog x exp(a nu^k) fitted to EDMD measurements ({source})"

    def correction(self, key: str, n):
        p = self.params.get(key)
        nu = NU_MAX * np.asarray(n, dtype=float)
        return np.ones_like(nu) if p is None else np.exp(p["a"] * nu ** p["k"])

    def Z(self, n):
        return 1 + (super().Z(n) - 1) * self.correction("Z", n)

    dZ = Closure.dZ  # the correction has no exact derivative here; a central difference

    def F_eta_base(self, n):
        return super().F_eta_base(n) * self.correction("F_eta", n)

    def G(self, n):
        return super().G(n) * self.correction("G", n)

    def F_k(self, n):
        return super().F_k(n) * self.correction("F_k", n)


class Regularised(Closure):
    """A closure whose plug has a finite viscosity: the fluidity phi = 1/F_eta of ``base``
    replaced by the smooth floor (phi + sqrt(phi^2 + 4 delta^2)) / 2.

    phi is unchanged where phi >> delta (the fluid), equals delta at n_eta, and goes as
    delta^2 / |phi| inside the plug (phi < 0 above n_eta), so the viscosity is large but finite
    there and the whole channel is one fluid: the steady states are the ``one_phase`` solver's
    (plug states included, as its dense middle), and the time-dependent equations are closed
    (MODEL.md section 2b). delta -> 0 recovers ``base``'s plug; docs/stability.md measures how
    fast. Z, F_k, G and F_zeta are ``base``'s.
    """

    single_phase = True

    def __init__(self, base, delta: float):
        if not (math.isfinite(delta) and delta > 0):
            raise ValueError(f"regularisation delta = {delta} must be positive")
        self.base = get(base)
        self.delta = float(delta)
        self.name = f"{self.base.name}~{self.delta:g}"
        self.description = f"{self.base.name} with the plug's fluidity floored at {delta:g}"

    def Z(self, n):
        return self.base.Z(n)

    def dZ(self, n):
        return self.base.dZ(n)

    def F_eta_base(self, n):
        return self.base.F_eta_base(n)

    def F_k(self, n):
        return self.base.F_k(n)

    def G(self, n):
        return self.base.G(n)

    def F_zeta(self, n):
        return self.base.F_zeta(n)

    def fluidity(self, n):
        phi = self.base.fluidity(n)
        return 0.5 * (phi + np.sqrt(phi * phi + 4.0 * self.delta**2))

    def F_eta(self, n):
        return 1.0 / self.fluidity(n)


def load_fitted(path) -> Fitted:
    """The closure fitted by ``plugflow closure-fit`` and stored in the JSON file ``path``."""
    import json
    from pathlib import Path

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"fitted closure file {path} does not exist "
                         "(write it with `plugflow closure-fit`)")
    data = json.loads(path.read_text())
    if data.get("closure") != "fitted" or "params" not in data:
        raise ValueError(f"{path} is not a fitted-closure file (no 'closure: fitted', 'params')")
    params = {k: (None if v is None else {"a": float(v["a"]), "k": float(v["k"])})
              for k, v in data["params"].items()}
    c = Fitted(params, source=str(path))
    n = np.linspace(1e-4, 0.999, 2000)
    if np.any(np.diff(c.h(n)) <= 0):
        raise ValueError(f"fitted closure {path}: n Z(n) is not increasing, so the pressure "
                         "does not fix the density; the fit is unusable")
    return c


@functools.lru_cache(maxsize=16)
def _load_fitted_cached(path: str, stamp) -> Fitted:
    """One object per file version, so that its n(h) table is built once per process."""
    return load_fitted(path)


_REGISTRY: dict[str, Closure] = {}


def register(closure: Closure) -> Closure:
    _REGISTRY[closure.name] = closure
    return closure


def get(name: str | Closure) -> Closure:
    """The closure called ``name`` (or ``name`` itself if it already is one)."""
    if isinstance(name, Closure):
        return name
    if isinstance(name, str) and name.startswith("fitted:"):
        path = name[len("fitted:"):]
        try:
            stamp = os.stat(path).st_mtime_ns
        except OSError:
            stamp = None  # load_fitted names the missing file
        return _load_fitted_cached(path, stamp)
    try:
        return _REGISTRY[name]
    except KeyError:
        raise ValueError(
            f"unknown closure {name!r}; available: {', '.join(sorted(_REGISTRY))}, "
            "or fitted:PATH (a file written by `plugflow closure-fit`)"
        ) from None


def available() -> list[str]:
    return sorted(_REGISTRY)


def closure_label(closure: str) -> str:
    """A closure's name in tables: ``fitted`` for ``fitted:PATH``, else the name itself."""
    return "fitted" if str(closure).startswith("fitted:") else closure


register(Enskog())
register(GZB())
_ENSKOG_CHI = _REGISTRY["enskog"].chi
