"""The wheel-rail kernel's call of its creep law: the options bound once, the laws' own arithmetic.

:class:`WheelRail <railhunt.nonlinear.wheelrail.WheelRail>` calls its law two or more times per evaluation (the
normal forces' fixed point). Through the laws' keywords each call merges the options and the coefficients into new
dicts and converts its operands; :class:`LawCall` binds the options once, packs the operands once per evaluation
and calls the laws' compiled arithmetic (:mod:`railhunt.nonlinear.compiled`) positionally. The arithmetic is the
laws' own, operation for operation, so the forces are the same numbers as the keyword call's.
"""

from __future__ import annotations

import numpy as np

from railhunt.nonlinear.creep import LAWS, polach_creepage
from railhunt.nonlinear.creepkernel import NO_ROWS, AtRows, compiled, law_constants, polach_spin_factor

__all__ = ["LawCall", "KeywordCall", "law_call"]

#: The options each law's bound call accepts (others go through the law's keywords, which check them).
_OPTIONS = {
    "linear": frozenset(),
    "she": frozenset(),
    "polach": frozenset({"k_a", "k_s", "semi_axes", "friction_ratio", "friction_decay"}),
}


class LawCall:
    """A creep law with its options bound, called on the kernel's arrays.

    Parameters
    ----------
    law : str
        ``"linear"``, ``"she"`` or ``"polach"``.
    options : dict
        The law's options (for Polach: ``k_a``, ``k_s``, ``semi_axes``, ``friction_ratio``, ``friction_decay``).
    mu : float
        Coefficient of friction.

    Attributes
    ----------
    law : str
        The law's name.
    semi_axes : tuple or None
        Polach's semi-axes (the spin formula), m.
    """

    def __init__(self, law: str, options: dict, mu: float):
        self.law = law
        self.mu = float(mu)
        self.semi_axes = options.get("semi_axes") if law == "polach" else None
        self.k_a = options.get("k_a", 1.0)
        self.k_s = options.get("k_s", 1.0)
        self.friction_ratio = options.get("friction_ratio", 1.0)
        self.friction_decay = options.get("friction_decay", 0.0)
        self.falling = self.friction_ratio != 1.0 and self.friction_decay != 0.0
        self._spin_factor = None if self.semi_axes is None else polach_spin_factor(self.semi_axes)

    def constants(self, shape) -> dict:
        """:func:`~railhunt.nonlinear.creepkernel.law_constants` of this law at ``shape``."""
        return law_constants(shape, self.mu)

    def prepare(self, xi_x, xi_y, phi, c, v, co):
        """What every call at these creepages and coefficients ``co`` shares, packed once (compiled ``pack``): the
        operands, Polach's creepage (with the semi-axes), the speed, the coefficients' rows at the contact point."""
        shape = xi_x.shape
        x = xi_x.reshape(-1)
        if type(co) is AtRows:
            point, rw, spin = True, co.rows, co.spin
            f11 = f22 = f23 = f33 = x  # (unused)
        else:
            point, rw = False, NO_ROWS
            f11, f22 = co["f11"].reshape(-1), co["f22"].reshape(-1)
            f23 = co["f23"].reshape(-1) if "f23" in co else np.zeros(x.size)
            spin = "f33" in co
            f33 = co["f33"].reshape(-1) if spin else x
        semi = self.semi_axes is not None
        a, factor = self._spin_factor if semi else (0.0, 0.0)
        P = compiled().pack(x, xi_y.reshape(-1), phi.reshape(-1), f11, f22, f23, f33, c["mu"].reshape(-1), semi, a,
                            factor)  # fmt: skip
        speed = float(np.mean(v)) if self.falling else 0.0
        return shape, P, rw, point, spin, speed

    def __call__(self, xi_x, xi_y, phi, N, co, c, prepared, lateral_only):
        """(Fx, Fy, Mz) at the normal forces N, the creepages and coefficients ``co`` (f11, f22, f23, f33 by name, or
        :class:`~railhunt.nonlinear.creepkernel.AtRows`: at N) that :meth:`prepare` packed in ``prepared``; with
        ``lateral_only`` Fx and Mz may be None. The kernel's operands (float64 arrays of one shape, contiguous) go to
        the compiled law flat, without checks."""
        shape, P, rw, point, spin, speed = prepared
        n = N.reshape(-1)
        cm = compiled()
        if self.law == "polach":
            Fx, Fy, Mz = cm.polach_packed(
                P, n, rw, float(self.k_a), float(self.k_s), self.semi_axes is not None, self.falling,
                float(self.friction_ratio), float(self.friction_decay), speed, spin, lateral_only, point,
            )  # fmt: skip
        elif self.law == "she":
            Fx, Fy, Mz = cm.she_packed(P, n, rw, spin, lateral_only, point)
        else:
            Fx, Fy, Mz = cm.kalker_packed(P, n, rw, spin, lateral_only, point)
            if lateral_only:
                return Fx.reshape(shape), Fy.reshape(shape), None
        if lateral_only:
            return None, Fy.reshape(shape), None
        return Fx.reshape(shape), Fy.reshape(shape), Mz.reshape(shape)


class KeywordCall:
    """A creep law called by its keywords (options that :class:`LawCall` does not bind), as :class:`LawCall`.

    Parameters
    ----------
    law : str
        The law's name (:data:`~railhunt.nonlinear.creep.LAWS`).
    options : dict
        The law's keyword options; ``mu`` is the friction coefficient's.
    mu : float
        Coefficient of friction.

    Attributes
    ----------
    law : str
        The law's name.
    """

    def __init__(self, law: str, options: dict, mu: float):
        self.law = law
        self._fn = LAWS[law]
        self._options = {**options, "mu": float(mu)}

    def constants(self, shape) -> None:
        """None: the keyword call takes the laws' scalars."""
        return None

    def prepare(self, xi_x, xi_y, phi, c, v, co=None):
        """The options of every call at these creepages (Polach's creepage and the speed) and of the first."""
        opts = self._options
        if self.law != "polach":
            return opts, opts
        if opts.get("friction_ratio", 1.0) != 1.0:
            opts = {**opts, "speed": float(np.mean(v))}
        opts = {**opts, "creepage": polach_creepage(xi_x, xi_y, phi, opts.get("semi_axes"))}
        return opts, {**opts, "lateral_only": True}

    def __call__(self, xi_x, xi_y, phi, N, co, c, prepared, lateral_only):
        """(Fx, Fy, Mz) by the law's keywords (Polach's Fx and Mz None with ``lateral_only``)."""
        if type(co) is AtRows:
            co = co.coefficients(N)
        return self._fn(xi_x, xi_y, phi, N, **co, **prepared[1 if lateral_only else 0])


def law_call(law: str, options: dict, mu: float) -> LawCall | KeywordCall:
    """The bound call of ``law`` with ``options``, or its keyword call where an option is not one the bound call
    takes (the law's keywords then accept or refuse it).

    Parameters
    ----------
    law : str
        The law's name.
    options : dict
        The law's options.
    mu : float
        Coefficient of friction.

    Returns
    -------
    LawCall or KeywordCall
    """
    if law not in _OPTIONS or set(options) - _OPTIONS[law]:
        return KeywordCall(law, options, mu)
    return LawCall(law, options, mu)
