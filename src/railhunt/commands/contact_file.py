"""``railhunt contact --contact-table FILE.csv``: a user's contact table read, completed, summarised, written back.

The table is read by :func:`railhunt.contact.tablefile.read_contact_table`: its optional columns are
completed where they can be (the contact positions from ``--half-gauge``, the roll from the two rolling
radii, the ellipse's normal force from ``--wheel-load``), and the summary says per column where each came
from. The summary is the one of a profile pair where it applies (:func:`contact_summary`): the centred
radii and angles, the equivalent conicity at the amplitudes of :data:`AMPLITUDES` after EN 15302 (Annex B,
the integration of the table's Delta r = r_left - r_right), and Delta r, the contact angles and the roll
every millimetre. ``--out DIR`` writes ``contact_table.csv`` in the same format (every column the table
has, given or completed; a table without the ellipse's columns stays without them: they need the profiles'
curvatures), so that ``railhunt contact --contact-table DIR/contact_table.csv`` reads its own output back.
"""

from __future__ import annotations

import argparse
import math

from railhunt.errors import RailhuntError

__all__ = [
    "AMPLITUDES",
    "PROFILE_OPTIONS",
    "GivenOption",
    "refuse_profile_options",
    "contact_summary",
    "print_summary",
    "run_table",
]

#: Amplitudes (m) of the equivalent conicity in the summary: EN 15302's range, 3 mm its reference value.
AMPLITUDES = (0.001, 0.002, 0.003, 0.004, 0.005, 0.006)

#: The options that describe a wheel/rail pair: a table has no profiles to apply them to.
PROFILE_OPTIONS = (
    "--wheel", "--rail", "--inclination", "--gauge", "--flange-back", "--radius", "--mirror-wheel",
    "--mirror-rail", "--y-max", "--step",
)  # fmt: skip


class GivenOption(argparse.Action):
    """An option's value, and its name added to ``namespace.given_options`` (to refuse it where it does not apply).

    Parameters
    ----------
    *args, **kwargs
        As for :class:`argparse.Action`.
    """

    def __call__(self, parser, namespace, values, option_string=None):  # noqa: D102
        setattr(namespace, self.dest, True if self.nargs == 0 else values)
        namespace.given_options = (*getattr(namespace, "given_options", ()), option_string)


def refuse_profile_options(args, source: str) -> None:
    """Refuse, in one line, an option of a wheel/rail pair given with a table (``source`` names the table's option).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments whose pair options were declared with :class:`GivenOption`.
    source : str
        The option that gave the table, e.g. ``--contact-table``.
    """
    for name in getattr(args, "given_options", ()):
        if name in PROFILE_OPTIONS:
            raise RailhuntError(
                f"{name}: describes a wheel/rail pair; {source} FILE.csv is a table of the contact itself "
                "(give either the profiles or the table)"
            )


def contact_summary(y, r_left, r_right, delta_left, delta_right, roll) -> dict:
    """The centred radii and angles and the EN 15302 equivalent conicity of a contact table.

    Parameters
    ----------
    y : numpy.ndarray
        Lateral displacement, increasing, m.
    r_left, r_right, delta_left, delta_right, roll : numpy.ndarray
        Rolling radii (m), contact angles (rad) and roll (rad) at each y.

    Returns
    -------
    dict
        ``centred``: each quantity at y = 0 (linear interpolation, SI); ``conicity``: amplitude (m) ->
        tan(gamma_e) by EN 15302's integration of Delta r = r_left - r_right, None where the oscillation
        leaves the table.
    """
    import numpy as np

    from railhunt.contact.conicity import equivalent_conicity

    names = ("rolling_radius_left", "rolling_radius_right", "contact_angle_left", "contact_angle_right", "roll")
    values = (r_left, r_right, delta_left, delta_right, roll)
    centred = {k: float(np.interp(0.0, y, v)) for k, v in zip(names, values)}
    delta_r = np.asarray(r_left, dtype=float) - np.asarray(r_right, dtype=float)
    conicity = {}
    for a in AMPLITUDES:
        try:
            conicity[a] = float(equivalent_conicity((y, delta_r), [a]).conicity[0])
        except RailhuntError:  # the oscillation of amplitude a leaves the table
            conicity[a] = None
    return {"centred": centred, "conicity": conicity}


def print_summary(summary: dict) -> None:
    """Print the centred contact and the equivalent conicity of :func:`contact_summary`.

    Parameters
    ----------
    summary : dict
        What :func:`contact_summary` returned.
    """
    c = summary["centred"]
    print(
        f"centred (y = 0): r_left {c['rolling_radius_left']:.6f} m, r_right {c['rolling_radius_right']:.6f} m, "
        f"delta_left {math.degrees(c['contact_angle_left']):.3f} deg, "
        f"delta_right {math.degrees(c['contact_angle_right']):.3f} deg"
    )
    cells = [f"{a * 1e3:g} mm " + ("outside the table" if g is None else f"{g:.4f}")
             for a, g in summary["conicity"].items()]  # fmt: skip
    print("equivalent conicity (EN 15302, integration of Delta r): " + ", ".join(cells))


def _provenance_lines(table) -> list[str]:
    """One line per origin: the columns of the file that came from it (f11, f22, f23 are no columns)."""
    origin: dict[str, list[str]] = {}
    for column, where in table.provenance.items():
        if column not in ("f11", "f22", "f23"):
            origin.setdefault(where, []).append(column)
    return [f"  {', '.join(columns)} ({where})" for where, columns in origin.items()]


def run_table(args) -> int:
    """``railhunt contact --contact-table FILE.csv``: read, complete, summarise and (``--out``) write the table.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of ``railhunt contact``.

    Returns
    -------
    int
        The exit status, 0.
    """
    import numpy as np

    from railhunt.commands.common import files_in, print_json, print_written
    from railhunt.contact.tablefile import file_columns, read_contact_table

    refuse_profile_options(args, "--contact-table")
    e = args.half_gauge  # checked against the limits table's half-gauge row before the command runs
    table = read_contact_table(
        args.contact_table,
        half_gauge=e,
        shear_modulus=args.shear_modulus,
        wheel_load=args.wheel_load,
        sources={"half_gauge": f"option: --half-gauge {e:g} m" if e is not None else None,
                 "wheel_load": f"--wheel-load {args.wheel_load / 1e3:g} kN"},
    )  # fmt: skip
    y = table.y
    summary = contact_summary(y, table.rolling_radius_left, table.rolling_radius_right, table.contact_angle_left,
                              table.contact_angle_right, table.roll)  # fmt: skip
    names, values = file_columns(table)
    data = {
        **table.to_dict(),
        "centred": summary["centred"],
        "conicity": {f"{a * 1e3:g}mm": g for a, g in summary["conicity"].items()},
        "columns": {n: v.tolist() for n, v in zip(names, values)},
    }
    written = []
    if args.out:
        from railhunt.io.output import output_folder, write_csv, write_json
        from railhunt.io.plots_contact import plot_contact

        with output_folder(args.out) as tmp:
            write_csv(tmp / "contact_table.csv", names, values)
            write_json(tmp / "contact.json", data)
            plot_contact(table, tmp / "contact", f"contact table {table.name}")
            written = files_in(args.out, tmp)
    if args.json:
        print_json(data)
        return 0
    print(f"contact table {table.name}: {y.size} rows, y {y[0] * 1e3:g} to {y[-1] * 1e3:g} mm")
    print("\n".join(_provenance_lines(table)))
    print_summary(summary)
    if table.coefficients is not None:
        f = table.coefficients
        print(
            f"creep coefficients at y = 0 under the table's normal force (G = {args.shear_modulus / 1e9:g} GPa, "
            f"mean of the wheels): f11 {f['f11'] / 1e6:.4g} MN, f22 {f['f22'] / 1e6:.4g} MN, "
            f"f23 {f['f23'] / 1e3:.4g} kN m"
        )
    print(f"{'y (mm)':>7} {'dr (mm)':>9} {'delta_l':>8} {'delta_r':>8} {'roll':>9}  (deg, mrad)")
    for mm in range(math.ceil(y[0] * 1e3 - 1e-9), math.floor(y[-1] * 1e3 + 1e-9) + 1):
        at = {k: float(np.interp(mm * 1e-3, y, table.columns[k])) for k in ("r_left", "r_right", "delta_left",
                                                                             "delta_right", "roll")}  # fmt: skip
        print(
            f"{mm:7d} {(at['r_left'] - at['r_right']) * 1e3:9.4f} {math.degrees(at['delta_left']):8.3f} "
            f"{math.degrees(at['delta_right']):8.3f} {at['roll'] * 1e3:9.4f}"
        )
    print_written(written)
    return 0
