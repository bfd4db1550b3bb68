"""One way to name a contact on every command: ``--wheel``/``--rail`` or ``--contact-table FILE.csv``.

Every command that takes a wheel-rail contact declares it with :func:`add_contact_options` and reads it
with :func:`contact_from_args`:

- no option: conical wheels (the model's conicity ``gamma``);
- ``--wheel S1002 --rail 60E1``: the contact geometry of a wheel and a rail profile, each a shipped name or
  a CSV file of a measured profile (``y,z`` in m; a path may hold ``/``; ``--rail`` defaults to 60E1);
- ``--contact-table FILE.csv``: a contact table (``y,r_left,r_right,delta_left,delta_right``, ...),
  the format ``railhunt contact --out`` writes.

The old spelling ``--contact S1002/60E1`` still works, with a deprecation warning on stderr and in the
notes of every output; ``--contact conical`` is the default, the absence of ``--wheel``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from railhunt.commands.common import quantity
from railhunt.errors import RailhuntError

__all__ = ["ChosenContact", "add_contact_options", "apply_contact", "contact_from_args", "profile_from_option"]

length = quantity("m", "length")

#: The deprecation warning of ``--contact WHEEL/RAIL``.
DEPRECATED = "--contact WHEEL/RAIL is deprecated: write --wheel {wheel} --rail {rail}"


@dataclass(frozen=True)
class ChosenContact:
    """The contact a command was given.

    Attributes
    ----------
    kind : str
        ``"conical"`` (no option), ``"profiles"`` (``--wheel``/``--rail``) or ``"table"``
        (``--contact-table``).
    label : str
        How titles and reports name it: ``conical``, ``WHEEL/RAIL`` or the table's path.
    table : ContactTable, ContactTableFile or None
        The rigid contact geometry from the profiles, or the table read from the file; None when conical.
    wheel, rail : str or None
        The profiles as given (a name or a path), with ``--wheel``/``--rail``.
    """

    kind: str
    label: str
    table: Any = None
    wheel: str | None = None
    rail: str | None = None

    def to_dict(self) -> dict:
        """The kind, label and profiles (the table itself is left out)."""
        return {"kind": self.kind, "label": self.label, "wheel": self.wheel, "rail": self.rail}


def add_contact_options(p, *, linearised: bool = False, radius_alias: bool = True) -> None:
    """Declare the contact options of a command: ``--wheel``, ``--rail``, ``--contact-table`` and the track's.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The subcommand's parser.
    linearised : bool, optional
        Also ``--amplitude`` and ``--contact-gravity``: a linear command linearises the contact at an
        amplitude (``critical-speed``, ``quasi-linear``).
    radius_alias : bool, optional
        Also accept ``--radius`` for ``--rolling-radius`` (False where ``--radius`` is the curve's, in
        ``railhunt curving``).
    """
    g = p.add_argument_group("wheel-rail contact (default: conical wheels, the model's gamma)")
    g.add_argument("--wheel", metavar="WHEEL", help="wheel profile: S1002 or a CSV file (y,z in m) of a measured one")
    g.add_argument("--rail", metavar="RAIL", help="rail profile with --wheel: 60E1 (default) or a CSV file (y,z in m)")
    g.add_argument(
        "--contact-table",
        metavar="FILE.csv",
        help="contact table: y,r_left,r_right,delta_left,delta_right[,e_*,roll,...] (as railhunt contact --out writes)",
    )
    g.add_argument("--contact", metavar="WHEEL/RAIL", help="deprecated: write --wheel WHEEL --rail RAIL")
    g.add_argument("--inclination", default="1/40", help="rail inclination with --wheel, e.g. 1/40, 1/20, 0 (1/40)")
    g.add_argument("--gauge", type=length, default=1.435, help="track gauge (1.435 m)")
    g.add_argument("--flange-back", type=length, default=1.360, help="flange-back spacing (1.360 m)")
    names = ("--rolling-radius", "--radius") if radius_alias else ("--rolling-radius",)
    g.add_argument(
        *names, dest="radius", type=length, help="nominal rolling radius with --wheel (default: the model's)"
    )
    g.add_argument("--mirror-wheel", action="store_true", help="mirror a measured wheel profile (negate its y)")
    g.add_argument("--mirror-rail", action="store_true", help="mirror a measured rail profile (negate its y)")
    if linearised:
        g.add_argument("--amplitude", type=length, default=0.003, help="amplitude of the linearisation (3 mm)")
        g.add_argument(
            "--contact-gravity",
            action="store_true",
            help="also take the gravitational stiffness c_g from the contact angles (default: only for a "
            "Kalker-law model)",
        )


def profile_from_option(name: str, kind: str, mirror: bool = False):
    """A wheel or rail profile from an option: a shipped name, or a CSV file (any path, ``/`` included).

    Parameters
    ----------
    name : str
        ``S1002``, ``60E1``, ... or the path of a CSV file (``y,z`` in m).
    kind : {"wheel", "rail"}
        Which profile.
    mirror : bool, optional
        Negate the lateral coordinate of a measured profile.

    Returns
    -------
    Profile
        The profile, m.
    """
    from railhunt.contact.profiles import rail_profile, read_profile, wheel_profile

    if Path(str(name)).suffix.lower() == ".csv":
        return read_profile(name, kind, mirror=mirror)
    return wheel_profile(name) if kind == "wheel" else rail_profile(name)


def _normalise(args) -> None:
    """Fold the deprecated ``--contact WHEEL/RAIL`` into ``--wheel``/``--rail`` (a warning) and check the mix."""
    from railhunt.commands.common import warn

    old = getattr(args, "contact", None)
    wheel, rail, table = getattr(args, "wheel", None), getattr(args, "rail", None), getattr(args, "contact_table", None)
    if old not in (None, "conical"):
        if wheel or rail:
            raise RailhuntError(f"--contact {old}: deprecated spelling of --wheel/--rail; give only --wheel/--rail")
        if old.count("/") != 1 or not all(old.split("/")):
            raise RailhuntError(
                f"--contact: write WHEEL/RAIL, e.g. S1002/60E1, not {old!r} (better: --wheel WHEEL --rail RAIL, "
                "which take a file path; --contact is deprecated)"
            )
        args.wheel, args.rail = wheel, rail = old.split("/")
        if table:
            raise RailhuntError("--contact-table: give either --wheel/--rail or --contact-table FILE.csv, not both")
        warn(DEPRECATED.format(wheel=wheel, rail=rail))
    if rail and not wheel:
        raise RailhuntError(f"--rail {rail}: needs --wheel (the wheel profile, S1002 or a CSV file)")
    if wheel and table:
        raise RailhuntError("--contact-table: give either --wheel/--rail or --contact-table FILE.csv, not both")
    if not wheel:
        for flag in ("mirror_wheel", "mirror_rail"):
            if getattr(args, flag, False):
                raise RailhuntError(f"--{flag.replace('_', '-')}: needs --wheel (a measured profile to mirror)")
    if wheel and not rail:
        args.rail = "60E1"
    args.contact = table or (f"{args.wheel}/{args.rail}" if wheel else "conical")  # the label titles print


def contact_from_args(
    args, model=None, params=None, *, radius: float | None = None, half_gauge: float | None = None,
    y_max: float = 0.010,
) -> ChosenContact:  # fmt: skip
    """The contact the options name: conical wheels, the geometry of two profiles, or a table file.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`add_contact_options`; ``args.contact`` becomes the label (the deprecated
        ``--contact WHEEL/RAIL`` is read as ``--wheel``/``--rail`` with a warning).
    model : Model, optional
        The vehicle model: the leading wheelset's rolling radius and half gauge when ``radius``/``half_gauge``
        are not given.
    params : Parameters, optional
        Its parameters.
    radius : float, optional
        Nominal rolling radius of the profiles' table when ``--radius`` is absent, m (default: the model's
        ``r0``, else 0.46 m).
    half_gauge : float, optional
        Half the distance of the contact points, m, for a table file (default: the model's).
    y_max : float, optional
        Range +-y_max of the profiles' table, m.

    Returns
    -------
    ChosenContact
        What was chosen and its table (None for conical wheels).
    """
    _normalise(args)
    table_file = getattr(args, "contact_table", None)
    if getattr(args, "shear_modulus", None) is not None and not table_file:
        raise RailhuntError("--shear-modulus: needs --contact-table FILE.csv with the ellipse and Kalker's columns")
    if not args.wheel and not table_file:
        return ChosenContact("conical", "conical")
    if args.wheel:
        from railhunt.contact.geometry import contact_table

        r0 = getattr(args, "radius", None) or radius or _model_value(model, params, "rolling_radius", "r0", 0.46)
        table = contact_table(
            profile_from_option(args.wheel, "wheel", getattr(args, "mirror_wheel", False)),
            profile_from_option(args.rail, "rail", getattr(args, "mirror_rail", False)),
            inclination=args.inclination, gauge=args.gauge, flange_back=args.flange_back, radius=r0, y_max=y_max,
        )  # fmt: skip
        return ChosenContact("profiles", args.contact, table, args.wheel, args.rail)
    from railhunt.contact.tablefile import read_contact_table

    e0 = half_gauge or _model_value(model, params, "half_gauge", "e0", None)
    if e0 is None:
        raise RailhuntError("--contact-table: the model names no half gauge (e0) to complete the table with")
    Q = _model_value(model, params, "wheel_load", "Q", None)
    table = read_contact_table(
        table_file, half_gauge=e0, shear_modulus=getattr(args, "shear_modulus", None), wheel_load=Q
    )
    return ChosenContact("table", table_file, table)


def apply_contact(args, model, params):
    """``params`` with the contact's linearised values when one is named (else unchanged), and those values.

    With ``--wheel``/``--rail`` (or the deprecated ``--contact WHEEL/RAIL``) the conicity, Kalker's
    coefficients and c_g come from the profiles' geometry at ``--amplitude``
    (:func:`railhunt.contact.linear.model_overrides`); with ``--contact-table FILE.csv`` the conicity is
    EN 15302's of the table's Delta r = r_left - r_right at ``--amplitude``, and Kalker's coefficients are
    the table's where it gives them with ``--shear-modulus``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`~railhunt.commands.contact_options.add_contact_options`.
    model : Model
        The vehicle model (its leading wheelset's rolling radius and half gauge).
    params : Parameters
        The parameter set to update.

    Returns
    -------
    params : Parameters
        The parameters with the contact's values (conicity, creep coefficients, ... in SI).
    overrides : dict
        The values that were set (empty for conical wheels).
    """
    chosen = contact_from_args(args, model, params, y_max=getattr(args, "y_max", 0.010))
    if chosen.kind == "conical":
        return params, {}
    from railhunt.contact.linear import model_overrides  # SciPy: only when a contact is given

    gravity = True if getattr(args, "contact_gravity", False) else None
    if chosen.kind == "profiles":
        over = model_overrides(chosen.table, args.amplitude, params, gravity=gravity)
    else:
        over = chosen.table.model_overrides(args.amplitude, params)
    return params.updated(over, f"contact {chosen.label}"), over


def _model_value(model, params, role: str, name: str, default):
    """The leading wheelset's value of a contact role (by metadata), else the parameter ``name``, else default."""
    if model is not None and params is not None:
        try:
            from railhunt.nonlinear.vehicle import wheelset_parameters

            return float(wheelset_parameters(model, params)[role][0])
        except (RailhuntError, KeyError, IndexError, AttributeError, TypeError):
            pass
    if params is not None and name in set(params):
        return float(params[name])
    return default
