"""NumPy printing for the generated modules: right-hand sides only, and their common subexpressions.

SymPy 1.14's ``NumPyPrinter`` prints ``Assignment`` nodes wrongly, so the generator prints right-hand
sides alone and writes the assignments in the templates. Parameters print as plain local names
(:class:`RhsPrinter`) or as look-ups in the mapping ``p`` (:class:`MappingPrinter`).
"""

from __future__ import annotations

from collections import Counter

import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.precedence import precedence

__all__ = ["RhsPrinter", "SubtractingPrinter", "MappingPrinter", "common_subexpressions"]


class RhsPrinter(NumPyPrinter):
    """NumPy printer for right-hand sides only (never an Assignment node)."""

    def _print_Symbol(self, expr):  # parameters are plain local names
        return expr.name

    def _module_format(self, fqn, register=True):  # the generated module imports numpy as np
        name = super()._module_format(fqn, register)
        return "np" + name[len("numpy") :] if name == "numpy" or name.startswith("numpy.") else name


class SubtractingPrinter(RhsPrinter):
    """:class:`RhsPrinter` that prints ``-a + b + ...`` as ``b - a + ...``: one NumPy negation fewer, the same value.

    ``b - a`` and ``-a + b`` are the same floating-point number (negation is exact and the rounding of a sum is
    symmetric), and the two leading terms are exchanged only, so the order of every later addition is kept: the
    printed function computes bit for bit what :class:`RhsPrinter`'s does (the wheel-rail kernel's functions,
    evaluated on tiny arrays, where every operation costs its call).
    """

    def _print_Add(self, expr, order=None):
        terms = self._as_ordered_terms(expr, order=order)
        prec = precedence(expr)
        parts = []
        for term in terms:
            t = self._print(term)
            sign = "+"
            if t.startswith("-") and not term.is_Add:
                sign, t = "-", t[1:]
            parts.append((sign, f"({t})" if precedence(term) < prec or term.is_Add else t))
        if len(parts) > 1 and parts[0][0] == "-" and parts[1][0] == "+":
            parts[0], parts[1] = parts[1], parts[0]
        text = " ".join(f"{sign} {t}" for sign, t in parts)[2:]
        return ("-" + text) if parts[0][0] == "-" else text


class MappingPrinter(RhsPrinter):
    """Prints a parameter as a look-up in the mapping ``p``."""

    def _print_Symbol(self, expr):
        return f'p["{expr.name}"]'


def _occurrences(exprs) -> Counter:
    """How often each symbol occurs in ``exprs`` (every occurrence, not every expression)."""
    counts: Counter = Counter()
    for expr in exprs:
        counts.update(a for a in sp.preorder_traversal(expr) if isinstance(a, sp.Symbol))
    return counts


def _trivial(sym: sp.Symbol, rhs: sp.Expr, counts: Counter) -> bool:
    """A subexpression not worth a name: a bare symbol or number, its negation, or one used once."""
    return rhs.is_Atom or (-rhs).is_Atom or counts[sym] <= 1


def common_subexpressions(exprs: list[sp.Expr], prefix: str) -> tuple[list[tuple[sp.Symbol, sp.Expr]], list[sp.Expr]]:
    """SymPy's ``cse`` of ``exprs`` with the trivial subexpressions inlined again (see :func:`_trivial`).

    Parameters
    ----------
    exprs : list of sympy.Expr
        The expressions to print.
    prefix : str
        The names of the subexpressions, ``prefix0, prefix1, ...`` (renumbered after inlining).

    Returns
    -------
    replacements : list of (sympy.Symbol, sympy.Expr)
        The subexpressions in the order they are computed.
    reduced : list of sympy.Expr
        ``exprs`` written with them.
    """
    replacements, reduced = sp.cse(
        exprs, symbols=sp.numbered_symbols(prefix, real=True), order="canonical", optimizations=None
    )
    replacements, reduced = list(replacements), list(reduced)
    while True:
        counts = _occurrences([r for _, r in replacements] + reduced)
        k = next((k for k, (s, r) in enumerate(replacements) if _trivial(s, r, counts)), None)
        if k is None:
            break
        sym, rhs = replacements.pop(k)
        replacements = [(s, r.xreplace({sym: rhs})) for s, r in replacements]
        reduced = [r.xreplace({sym: rhs}) for r in reduced]
    names = {s: sp.Symbol(f"{prefix}{i}", real=True) for i, (s, _) in enumerate(replacements)}
    return [(names[s], r.xreplace(names)) for s, r in replacements], [r.xreplace(names) for r in reduced]
