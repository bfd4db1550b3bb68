"""The standard profiles built from their definitions: the S1002 wheel (EN 13715) and the 60E1 rail (EN 13674-1).

Both are sampled every 0.01 mm with slope and curvature computed analytically, in the frames of
:mod:`railhunt.contact.profiles` (wheel: y from the taping line toward the field side, z the radius
increase; rail: y from the rail centre line, z up from the top of the head).
"""

from __future__ import annotations

import math

import numpy as np

from railhunt.contact.sampled import STEP, Profile

__all__ = ["s1002", "s1002_mm", "rail_60e1", "rail_arcs", "S1002_BREAKS_MM"]


# ---------------------------------------------------------------------------------------------- S1002
# EN 13715 (UIC 510-2) S1002 wheel: the classical coefficient table, in mm, as published with the
# standard and transcribed by H. Netter (DLR Oberpfaffenhofen); the same table is printed in many
# open-source codes and theses.  F(s) is the radius increase (mm) at s (mm) from the taping line,
# s positive toward the field side.  Sections from the field side to the flange back:
#   A  [32.15796, 60]          F = a0 - a1 s
#   B  [-26, 32.15796]         F = b0 - b1 s + b2 s^2 - b3 s^3 + b4 s^4 - b5 s^5 + b6 s^6 - b7 s^7 + b8 s^8
#   C  [-35, -26]              F = -c0 - c1 s - c2 s^2 - ... - c7 s^7
#   D  [-38.426669071, -35]    F = d0 - sqrt(d1^2 - (s + d2)^2)
#   E  [-39.764473993, -38.426669071]  F = -e0 - e1 s
#   F  [-49.662510381, -39.764473993]  F = f0 + sqrt(f1^2 - (s + f2)^2)
#   G  [-62.764705882, -49.662510381]  F = g0 + sqrt(g1^2 - (s + g2)^2)
#   H  [-70, -62.764705882]            F = h0 + sqrt(h1^2 - (s + h2)^2)
S1002_BREAKS_MM = (-70.0, -62.764705882, -49.662510381, -39.764473993, -38.426669071, -35.0, -26.0, 32.15796, 60.0)
_A = (1.364323640, 0.066666667)
_B = (0.0, 3.358537058e-02, 1.565681624e-03, 2.810427944e-05, 5.844240864e-08, 1.562379023e-08, 5.309217349e-15,
      5.957839843e-12, 2.646656573e-13)  # fmt: skip
_C = (4.320221063e03, 1.038384026e03, 1.065501873e02, 6.051367875, 2.054332446e-01, 4.169739389e-03,
      4.687195829e-05, 2.252755540e-07)  # fmt: skip
_D = (16.446, 13.0, 26.210665)
_E = (93.576667419, 2.747477419)
_F = (8.834924130, 20.0, 58.558326413)
_G = (16.0, 12.0, 55.0)
_H = (9.519259302, 20.5, 49.5)

# polynomial coefficients in increasing powers of s (signs folded in)
_B_POLY = np.array([c * (-1) ** k for k, c in enumerate(_B)])
_C_POLY = -np.array(_C)
_CIRCLES = {"D": (_D, -1.0), "F": (_F, 1.0), "G": (_G, 1.0), "H": (_H, 1.0)}


def _poly(coef: np.ndarray, s: np.ndarray):
    d1 = np.polynomial.polynomial.polyder(coef)
    d2 = np.polynomial.polynomial.polyder(d1)
    pv = np.polynomial.polynomial.polyval
    return pv(s, coef), pv(s, d1), pv(s, d2)


def _circle(params, sign: float, s: np.ndarray):
    (c0, radius, _centre), u = params, s + params[2]
    root = np.sqrt(np.maximum(radius**2 - u**2, 0.0))
    safe = np.maximum(root, 1e-12)
    return c0 + sign * root, -sign * u / safe, -sign * radius**2 / safe**3


def s1002_mm(s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """F(s), F'(s), F''(s) of the S1002 wheel, s and F in mm (see the table above).

    Parameters
    ----------
    s : array_like
        Distance from the taping line, mm, positive toward the field side.

    Returns
    -------
    F, dF, d2F : numpy.ndarray
        Radius increase (mm), its slope and its curvature (1/mm); NaN outside [-70, 60] mm.
    """
    s = np.asarray(s, dtype=float)
    out = [np.full(s.shape, np.nan) for _ in range(3)]
    b = S1002_BREAKS_MM
    pieces = [
        ((b[7], b[8]), lambda x: (_A[0] - _A[1] * x, -_A[1] + 0 * x, 0 * x)),
        ((b[6], b[7]), lambda x: _poly(_B_POLY, x)),
        ((b[5], b[6]), lambda x: _poly(_C_POLY, x)),
        ((b[4], b[5]), lambda x: _circle(*_CIRCLES["D"], x)),
        ((b[3], b[4]), lambda x: (-_E[0] - _E[1] * x, -_E[1] + 0 * x, 0 * x)),
        ((b[2], b[3]), lambda x: _circle(*_CIRCLES["F"], x)),
        ((b[1], b[2]), lambda x: _circle(*_CIRCLES["G"], x)),
        ((b[0], b[1]), lambda x: _circle(*_CIRCLES["H"], x)),
    ]
    for (lo, hi), fn in pieces:
        m = (s >= lo) & (s <= hi)
        if m.any():
            for k, v in enumerate(fn(s[m])):
                out[k][m] = v
    return out[0], out[1], out[2]


def s1002() -> Profile:
    """The S1002 wheel profile of EN 13715 (flange height 28 mm, taping line 70 mm from the flange back).

    Returns
    -------
    Profile
        The profile in SI (m), sampled every 0.01 mm.

    Examples
    --------
    >>> w = s1002()
    >>> round(float(w.z.max()) * 1e3, 3)  # flange height over the taping line, mm
    28.0
    """
    s_mm = np.round(np.arange(-70.0, 60.0 + 1e-9, STEP * 1e3), 6)
    f, df, d2f = s1002_mm(s_mm)
    return Profile(
        "S1002", "wheel", s_mm * 1e-3, f * 1e-3, df, d2f * 1e3, 0.070,
        "EN 13715 S1002 coefficient table (UIC 510-2), as transcribed by H. Netter, DLR",
    )  # fmt: skip


# ---------------------------------------------------------------------------------------------- rails
# 60E1 (UIC60) head, EN 13674-1: arcs R300 (crown), R80, R13 tangent to each other, then a straight flank of
# slope 1:20 (from the vertical).  Breakpoints (lateral, from the rail centre line) of the drawing:
# R300 -> R80 at 20.456/2 mm, R80 -> R13 at 52.053/2 mm, R13 -> flank at 72.000/2 mm (head width 72 mm);
# the centres follow from tangency.  Construction as in the GENSYS documentation "Creation of a rail profile
# from a drawing" (gensys.se, kpf/create_UIC60).
_RAIL_DEFS = {
    "60E1": {"radii": (300.0, 80.0, 13.0), "breaks": (20.456 / 2, 52.053 / 2, 72.000 / 2), "flank": 1 / 20,
             "depth": 30.0, "source": "EN 13674-1 60E1 head: R300/R80/R13, breakpoints 20.456, 52.053, 72.000 mm "
             "(GENSYS, create_UIC60)"},
}  # fmt: skip


def rail_arcs(name: str = "60E1") -> list[dict]:
    """Centres (y, z, mm, z up from the top of rail), radii and end abscissae of the head arcs of a rail.

    Parameters
    ----------
    name : str, optional
        A rail section of the arc table; only ``"60E1"`` is defined.

    Returns
    -------
    list of dict
        One ``{"y0", "z0", "r", "end"}`` per arc from the crown outward, mm; each arc is tangent to the last.
    """
    d = _RAIL_DEFS[name]
    (r1, r2, r3), (x1, x2, x3) = d["radii"], d["breaks"]
    arcs = [{"y0": 0.0, "z0": -r1, "r": r1, "end": x1}]
    for r, x in ((r2, x2), (r3, x3)):
        prev = arcs[-1]
        phi = math.asin((prev["end"] - prev["y0"]) / prev["r"])
        y0 = prev["y0"] + (prev["r"] - r) * math.sin(phi)
        z0 = prev["z0"] + (prev["r"] - r) * math.cos(phi)
        arcs.append({"y0": y0, "z0": z0, "r": r, "end": x})
    return arcs


def rail_60e1(name: str = "60E1") -> Profile:
    """A rail head from its arc definition (both sides, symmetric), down to the flank.

    Parameters
    ----------
    name : str, optional
        Rail section (``"60E1"``).

    Returns
    -------
    Profile
        The head profile in SI (m), sampled every 0.01 mm.

    Examples
    --------
    >>> r = rail_60e1()
    >>> round(float(r.y.max() - r.y.min()) * 1e3, 1) > 72.0  # the 1:20 flanks widen below the R13 arcs
    True
    """
    d = _RAIL_DEFS[name]
    arcs = rail_arcs(name)
    last = arcs[-1]
    phi3 = math.asin((last["end"] - last["y0"]) / last["r"])
    z_end = last["z0"] + last["r"] * math.cos(phi3)  # top of the flank, mm
    y_end = last["end"] + d["flank"] * (z_end + d["depth"])  # the flank down to `depth` below the top
    u = np.round(np.arange(0.0, y_end + 1e-9, STEP * 1e3), 6)
    z, dz, d2z = np.zeros_like(u), np.zeros_like(u), np.zeros_like(u)
    start = 0.0
    for arc in arcs:
        m = (u >= start) & (u <= arc["end"])
        w = u[m] - arc["y0"]
        root = np.sqrt(arc["r"] ** 2 - w**2)
        z[m], dz[m], d2z[m] = arc["z0"] + root, -w / root, -(arc["r"] ** 2) / root**3
        start = arc["end"]
    m = u > last["end"]
    z[m] = z_end - (u[m] - last["end"]) / d["flank"]
    dz[m], d2z[m] = -1 / d["flank"], 0.0
    y = np.concatenate([-u[:0:-1], u]) * 1e-3
    return Profile(
        name, "rail", y, np.concatenate([z[:0:-1], z]) * 1e-3, np.concatenate([-dz[:0:-1], dz]),
        np.concatenate([d2z[:0:-1], d2z]) * 1e3, 0.0, d["source"],
    )  # fmt: skip
