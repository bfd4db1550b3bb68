"""Gauss-Legendre rules on panels: the quadrature behind the band integrals of the response spectra.

A panel rule maps an n-point Gauss-Legendre rule onto every interval between consecutive edges, so
that an integral cut at an edge (a band limit, a resonance, a weighting's corner) stays exact to the
order of the rule. :mod:`railhunt.response.spectra` compares an order-20 and an order-10 rule on the
same panels to estimate its error.
"""

from __future__ import annotations

import numpy as np

__all__ = ["panel_rule", "GAUSS_20", "GAUSS_10", "GAUSS_8"]

#: Nodes on [-1, 1] and weights of the 20-, 10- and 8-point Gauss-Legendre rules.
GAUSS_20 = np.polynomial.legendre.leggauss(20)
GAUSS_10 = np.polynomial.legendre.leggauss(10)
GAUSS_8 = np.polynomial.legendre.leggauss(8)


def panel_rule(edges, rule: tuple[np.ndarray, np.ndarray] = GAUSS_20) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights of ``rule`` on every panel between consecutive ``edges``.

    Parameters
    ----------
    edges : array_like
        Increasing panel edges, shape (panels + 1,).
    rule : tuple of (numpy.ndarray, numpy.ndarray), optional
        Nodes on [-1, 1] and their weights (``GAUSS_20``, ``GAUSS_10``, ``GAUSS_8`` or any other).

    Returns
    -------
    x, w : numpy.ndarray
        Nodes and weights, panel after panel: ``sum(w * f(x))`` approximates the integral of f from
        the first edge to the last.

    Examples
    --------
    >>> x, w = panel_rule([0.0, 1.0, 3.0])
    >>> round(float(w @ x**3), 12)  # the integral of x^3 from 0 to 3
    20.25
    """
    edges = np.asarray(edges, dtype=float)
    nodes, weights = rule
    a, b = edges[:-1, None], edges[1:, None]
    x = 0.5 * (a + b) + 0.5 * (b - a) * nodes[None, :]
    w = 0.5 * (b - a) * weights[None, :]
    return x.ravel(), w.ravel()
