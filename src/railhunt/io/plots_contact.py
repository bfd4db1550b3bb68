"""Figures of the wheel-rail contact: profiles, Delta r, contact angles and positions, conicity, quasi-linear study."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from railhunt.io.figures import finish, plt

__all__ = ["plot_profiles", "plot_contact", "plot_conicity", "plot_quasilinear"]


def plot_profiles(track, stem: Path, title: str = "") -> list[Path]:
    """Left wheel (centred wheelset) over the left rail in the track frame, mm.

    Parameters
    ----------
    track : railhunt.contact.track.Track
        The wheel and rail profiles placed in the track frame (SI; drawn in mm).
    stem, title
        As for :func:`railhunt.io.figures.finish`.

    Returns
    -------
    list of pathlib.Path
        The drawing of both profiles together, as ``stem``.png and ``stem``.svg at once.
    """
    fig, ax = plt.subplots(figsize=(7, 4))
    w = track.wheel_left
    ax.plot(track.rail_y * 1e3, track.rail_z * 1e3, "k", lw=1.2, label=f"rail {track.rail.name}")
    y = (track.offset_left + w.y) * 1e3
    ax.plot(y, -w.z * 1e3, "C0", lw=1.2, label=f"wheel {w.name} (radius increase drawn downward)")
    ax.plot(*(np.array(track.gauge_point) * 1e3), "C3o", ms=4, label="gauge point (14 mm below top)")
    ax.set_aspect("equal")
    labels = {"xlabel": "y in the track frame (mm)", "ylabel": "z (mm)"}
    return finish(fig, stem, title or "profiles", ax, **labels, grid=False, legend=8)


def plot_contact(table, stem: Path, title: str = "") -> list[Path]:
    """Delta r, contact angles, contact positions on the rails and roll against y.

    Parameters
    ----------
    table : ContactTable or ContactTableFile
        Contact geometry against lateral displacement (SI; drawn in mm, deg and mrad); a table file has no
        gauge, so its contact positions are drawn from the wheelset centre.
    stem, title
        As for :func:`railhunt.io.figures.finish`.

    Returns
    -------
    list of pathlib.Path
        Four panels against y (``stem``.png and ``stem``.svg).
    """
    y = table.y * 1e3
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    axes[0, 0].plot(y, table.delta_r * 1e3, "k")
    axes[0, 0].set_ylabel("Delta r (mm)")
    axes[0, 1].plot(y, np.degrees(table.contact_angle_left), label="left")
    axes[0, 1].plot(y, np.degrees(table.contact_angle_right), label="right")
    axes[0, 1].set_ylabel("contact angle (deg)")
    axes[0, 1].legend(fontsize=8)
    if "gauge" in table.info:
        axes[1, 0].plot(y, (table.contact_y_left - table.info["gauge"] / 2) * 1e3, ".", ms=2, label="left")
        axes[1, 0].plot(y, (-table.contact_y_right - table.info["gauge"] / 2) * 1e3, ".", ms=2, label="right")
        axes[1, 0].set_ylabel("contact on rail from gauge line (mm, outward)")
    else:  # a table file: no gauge, the contact positions e_left, e_right from the wheelset centre
        axes[1, 0].plot(y, table.contact_y_left * 1e3 - y, ".", ms=2, label="left")
        axes[1, 0].plot(y, y - table.contact_y_right * 1e3, ".", ms=2, label="right")
        axes[1, 0].set_ylabel("contact from the wheelset centre (mm, outward)")
    axes[1, 0].legend(fontsize=8)
    axes[1, 1].plot(y, table.roll * 1e3, "k")
    axes[1, 1].set_ylabel("roll (mrad)")
    for a, b in table.two_point_contact:
        for ax in axes.flat:
            ax.axvspan(a * 1e3, b * 1e3, color="C3", alpha=0.15, lw=0)
    for ax in axes[1]:
        ax.set_xlabel("lateral displacement y (mm)")
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    return finish(fig, stem, title or "contact geometry (shaded: two-point contact or contact jump)")


def plot_conicity(curves, stem: Path, title: str = "", reference=None) -> list[Path]:
    """tan(gamma_e) against amplitude for one or more ConicityCurve; ``reference`` = (amplitude, value).

    Parameters
    ----------
    curves : ConicityCurve or sequence of ConicityCurve
        Equivalent conicity against amplitude (m; drawn in mm).
    stem, title
        As for :func:`railhunt.io.figures.finish`.
    reference : tuple of (array_like, array_like), optional
        Reference amplitudes (m) and conicities drawn as dots.

    Returns
    -------
    list of pathlib.Path
        ``stem``.png and ``stem``.svg, the conicity curves.
    """
    fig, ax = plt.subplots(figsize=(7, 4))
    for c in curves if isinstance(curves, list | tuple) else [curves]:
        ax.plot(c.amplitude * 1e3, c.conicity, "-", label=c.method)
    if reference is not None:
        ax.plot(np.asarray(reference[0]) * 1e3, reference[1], "k.", ms=4, label="reference")
    labels = {"xlabel": r"amplitude $\hat y$ (mm)", "ylabel": r"equivalent conicity $\tan\gamma_e$ (1)"}
    return finish(fig, stem, title or "equivalent conicity (EN 15302)", ax, **labels, legend=8)


def plot_quasilinear(result, stem: Path, title: str = "") -> list[Path]:
    """Linear critical speed and conicity against amplitude.

    Parameters
    ----------
    result : QuasiLinearResult
        Critical speed (m/s) and conicity against amplitude (m; drawn in mm).
    stem, title
        As for :func:`railhunt.io.figures.finish`.

    Returns
    -------
    list of pathlib.Path
        Speed on the left axis, conicity on the right: ``stem``.png and ``stem``.svg.
    """
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(result.amplitude * 1e3, result.critical_speed, "k.-")
    ax2 = ax.twinx()
    ax2.plot(result.amplitude * 1e3, result.conicity, "C0--")
    ax2.set_ylabel(r"$\tan\gamma_e$ (1)", color="C0")
    labels = {"xlabel": r"amplitude $\hat y$ (mm)", "ylabel": "linear critical speed (m/s)"}
    return finish(fig, stem, title or f"{result.model}: quasi-linear critical speed", ax, **labels)
