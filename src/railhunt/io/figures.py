"""What every figure of railhunt shares: matplotlib without a display, labelled axes, a title, PNG and SVG files.

The ``plot_*`` functions of :mod:`railhunt.io.plots` and its sibling modules draw their content and end with
:func:`finish`, which labels the axes, adds the title, lays the figure out and writes it with :func:`save`.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

__all__ = ["save", "finish"]


def save(fig, stem: Path) -> list[Path]:
    """Write ``stem``.png and ``stem``.svg and close the figure.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    stem : Path
        The path without its suffix.

    Returns
    -------
    list of Path
        The PNG and the SVG.
    """
    paths = [stem.with_suffix(".png"), stem.with_suffix(".svg")]
    fig.savefig(paths[0], dpi=110)
    fig.savefig(paths[1])
    plt.close(fig)
    return paths


def finish(
    fig,
    stem: Path,
    title: str,
    ax=None,
    *,
    xlabel: str | None = None,
    ylabel: str | None = None,
    grid: bool = True,
    legend: float | None = None,
    fontsize: float = 10,
    rect: tuple | None = None,
) -> list[Path]:
    """Label ``ax``, give the figure its title, lay it out and :func:`save` it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The drawn figure.
    stem : Path
        The path without its suffix.
    title : str
        The title: of ``ax`` when given, else of the whole figure (none when empty).
    ax : matplotlib.axes.Axes, optional
        The axes to label; without it only the title, the layout and the files.
    xlabel, ylabel : str, optional
        Axis labels of ``ax``.
    grid : bool, optional
        Draw a light grid on ``ax``.
    legend : float, optional
        Font size of a legend of ``ax`` (no legend when None).
    fontsize : float, optional
        Font size of the title.
    rect : tuple, optional
        The ``rect`` of :meth:`matplotlib.figure.Figure.tight_layout` (room left for a figure legend).

    Returns
    -------
    list of Path
        ``stem``.png and ``stem``.svg.
    """
    if ax is not None:
        if xlabel is not None:
            ax.set_xlabel(xlabel)
        if ylabel is not None:
            ax.set_ylabel(ylabel)
        if grid:
            ax.grid(alpha=0.3)
        if legend is not None:
            ax.legend(fontsize=legend)
        if title:
            ax.set_title(title, fontsize=fontsize)
    elif title:
        fig.suptitle(title, fontsize=fontsize)
    fig.tight_layout(**({} if rect is None else {"rect": rect}))
    return save(fig, stem)
