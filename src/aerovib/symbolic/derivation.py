r"""Lagrange's equations in sympy: from the energies to the equations of motion.

A system is described by generalized coordinates q_i, the kinetic energy T(q, q', t), the
potential energy V(q, t), an optional Rayleigh dissipation function D(q, q') and generalized
forces Q_i(q, q', t), all written as expressions (see :mod:`aerovib.symbolic.expressions`).
With L = T - V, Lagrange's equations

.. math::

    \frac{d}{dt}\frac{\partial L}{\partial \dot q_i} - \frac{\partial L}{\partial q_i}
    + \frac{\partial D}{\partial \dot q_i} = Q_i, \qquad i = 1 \dots n

(Goldstein, Poole & Safko, *Classical Mechanics*, 3rd ed., sections 1.4-1.5, Rayleigh's
dissipation function included; Rao, *Mechanical Vibrations*, 6th ed., chapter 6) are derived
with sympy, the time derivative by the chain rule,

.. math::

    \frac{d}{dt}\frac{\partial L}{\partial \dot q_i} = \sum_j
    \frac{\partial^2 L}{\partial \dot q_i \partial q_j}\dot q_j +
    \frac{\partial^2 L}{\partial \dot q_i \partial \dot q_j}\ddot q_j +
    \frac{\partial^2 L}{\partial \dot q_i \partial t},

so that each equation is R_i(q, q', q'', t) = 0, linear in the accelerations:
M(q, q', t) q'' + g(q, q', t) = 0. Terms that depend explicitly on time are split off as the
forcing (``Derivation.forcing``), so that the equilibrium and the linearization
(:mod:`aerovib.symbolic.linearization`) see the time-free terms.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import sympy

from .names import ACCELERATION, TIME, VELOCITY

__all__ = ["MAX_EXPANDED_TERMS", "Derivation", "coordinate_symbols", "derive"]

MAX_EXPANDED_TERMS = 5000
"""Equations are expanded (for printing and to split off time-dependent terms) only when
the expanded form has at most this many terms."""


def coordinate_symbols(coordinates: tuple[str, ...], parameters: tuple[str, ...]) -> dict[str, Any]:
    """The real symbols of the coordinates ``q``, velocities ``qd``, accelerations ``qdd``,
    parameters ``p`` and time ``t``, as the parser and :func:`derive` use them."""
    real = {"real": True}
    return {
        "q": tuple(sympy.Symbol(c, **real) for c in coordinates),
        "qd": tuple(sympy.Symbol(c + VELOCITY, **real) for c in coordinates),
        "qdd": tuple(sympy.Symbol(c + ACCELERATION, **real) for c in coordinates),
        "p": tuple(sympy.Symbol(p, **real) for p in parameters),
        "t": sympy.Symbol(TIME, **real),
    }


def _expanded_terms(expr: sympy.Expr, limit: int) -> int:
    """An upper estimate of the terms of ``expand(expr)``, stopping once above ``limit``."""
    if isinstance(expr, sympy.Add):
        return sum(_expanded_terms(a, limit) for a in expr.args)
    if isinstance(expr, sympy.Mul):
        size = 1
        for a in expr.args:
            size *= _expanded_terms(a, limit)
            if size > limit:
                return size
        return size
    if isinstance(expr, sympy.Pow):
        base, n = _expanded_terms(expr.base, limit), expr.exp
        if base > 1 and isinstance(n, sympy.Integer):  # (a + b)^n and 1/(a + b)^n expand
            return limit + 1 if abs(n) > limit else math.comb(abs(int(n)) + base - 1, base - 1)
        return max(base, _expanded_terms(n, limit))
    if isinstance(expr, sympy.Function):
        return max(1, sum(_expanded_terms(a, limit) for a in expr.args))
    return 1


def _expand(expr: sympy.Expr) -> sympy.Expr | None:
    """``expand(expr)``, or None when that would exceed :data:`MAX_EXPANDED_TERMS` terms."""
    if _expanded_terms(expr, MAX_EXPANDED_TERMS) > MAX_EXPANDED_TERMS:
        return None
    return sympy.expand(expr)


@dataclass(frozen=True)
class Derivation:
    """The symbolic result of Lagrange's equations (parameters kept as symbols).

    ``residuals[i]`` is R_i = d/dt(dL/dq_i') - dL/dq_i + dD/dq_i' - Q_i; ``autonomous[i]`` its
    terms free of t and ``forcing[i]`` the others (``None`` when they could not be split).
    """

    coordinates: tuple[str, ...]
    parameters: tuple[str, ...]
    kinetic: sympy.Expr
    potential: sympy.Expr
    dissipation: sympy.Expr
    forces: tuple[sympy.Expr, ...]
    lagrangian: sympy.Expr
    residuals: tuple[sympy.Expr, ...]
    autonomous: tuple[sympy.Expr, ...] | None
    forcing: tuple[sympy.Expr, ...] | None
    energy: sympy.Expr
    equations: tuple[str, ...]
    latex: tuple[str, ...]
    energies_latex: tuple[tuple[str, str], ...]

    @property
    def symbols(self) -> dict[str, Any]:
        return coordinate_symbols(self.coordinates, self.parameters)

    @property
    def time_dependent(self) -> bool:
        return any(sympy.Symbol(TIME, real=True) in r.free_symbols for r in self.residuals)

    @property
    def conservative(self) -> bool:
        """No dissipation, no generalized forces, no explicit time: the energy is conserved."""
        t = sympy.Symbol(TIME, real=True)
        return (
            self.dissipation == 0
            and all(f == 0 for f in self.forces)
            and t not in self.lagrangian.free_symbols
        )


@functools.lru_cache(maxsize=128)
def derive(
    coordinates: tuple[str, ...],
    parameters: tuple[str, ...],
    kinetic: sympy.Expr,
    potential: sympy.Expr,
    dissipation: sympy.Expr,
    forces: tuple[sympy.Expr, ...],
) -> Derivation:
    """Lagrange's equations of the module docstring (cached: same input, same output).

    The expressions must be in the symbols of :func:`coordinate_symbols` (as the parser
    builds them).
    """
    s = coordinate_symbols(coordinates, parameters)
    q, qd, qdd, t = s["q"], s["qd"], s["qdd"], s["t"]
    lagrangian = kinetic - potential
    lhs, residuals = [], []
    for i in range(len(q)):
        momentum = sympy.diff(lagrangian, qd[i])
        rate = sympy.diff(momentum, t) + sum(
            sympy.diff(momentum, q[j]) * qd[j] + sympy.diff(momentum, qd[j]) * qdd[j]
            for j in range(len(q))
        )
        left = rate - sympy.diff(lagrangian, q[i]) + sympy.diff(dissipation, qd[i])
        lhs.append(left)
        residuals.append(left - forces[i])
    energy = sum(v * sympy.diff(lagrangian, v) for v in qd) - lagrangian

    autonomous: list[sympy.Expr] | None = []
    forcing: list[sympy.Expr] | None = []
    for r in residuals:
        if t not in r.free_symbols:
            autonomous.append(r)
            forcing.append(sympy.Integer(0))
            continue
        expanded = _expand(r)
        if expanded is None:
            autonomous = forcing = None
            break
        timed = sympy.Add(*[a for a in sympy.Add.make_args(expanded) if t in a.free_symbols])
        autonomous.append(expanded - timed)
        forcing.append(-timed)

    names = _latex_names(s)
    equations, latex = [], []
    for i, left in enumerate(lhs):
        shown = _tidy(left, [*qdd, *qd, *q])
        equations.append(f"{printed(shown)} = {printed(forces[i])}")
        latex.append(f"{_latex(shown, names)} = {_latex(forces[i], names)}")
    energies = [("T", kinetic), ("V", potential)] + ([("D", dissipation)] if dissipation else [])
    return Derivation(
        coordinates=coordinates,
        parameters=parameters,
        kinetic=kinetic,
        potential=potential,
        dissipation=dissipation,
        forces=forces,
        lagrangian=lagrangian,
        residuals=tuple(residuals),
        autonomous=tuple(autonomous) if autonomous is not None else None,
        forcing=tuple(forcing) if forcing is not None else None,
        energy=energy,
        equations=tuple(equations),
        latex=tuple(latex),
        energies_latex=tuple((name, _latex(e, names)) for name, e in energies),
    )


def _tidy(expr: sympy.Expr, variables: list[sympy.Symbol]) -> sympy.Expr:
    """The expression as printed: expanded, collected in the accelerations, velocities and
    coordinates, each coefficient factored, ``(k1 + k2)*x1 - k2*x2``. Unchanged when big."""
    expanded = _expand(expr)
    if expanded is None:
        return expr
    parts = sympy.collect(expanded, variables, evaluate=False)
    return sympy.Add(
        *[
            (sympy.factor(c) if len(sympy.Add.make_args(c)) <= 40 else c) * k
            for k, c in parts.items()
        ]
    )


def printed(expr: sympy.Expr) -> str:
    """The expression as the equations print it (shortest float digits)."""
    return sympy.sstr(expr, full_prec=False)


def _latex(expr: sympy.Expr, names: dict[sympy.Symbol, str]) -> str:
    return sympy.latex(expr, symbol_names=names, full_prec=False, mul_symbol=r"\,")


def _latex_names(s: dict[str, Any]) -> dict[sympy.Symbol, str]:
    r"""Velocities and accelerations typeset with dots: ``\dot{\theta}_{1}``, ``\ddot{x}``."""
    names = {}
    for q, qd, qdd in zip(s["q"], s["qd"], s["qdd"], strict=True):
        base = sympy.latex(q)
        head, sub = base.split("_", 1) if base.count("_{") == 1 else (base, "")
        tail = f"_{sub}" if sub else "{}"  # {}: an exponent sits beside the dot, not above it
        names[qd] = rf"\dot{{{head}}}{tail}"
        names[qdd] = rf"\ddot{{{head}}}{tail}"
    return names


# -- numeric functions (compiled once per derivation) ------------------------------------
