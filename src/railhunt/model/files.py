"""Reading a user's input file: its text, or one clear error naming the file and the reason.

Parameter files (TOML), wheel and rail profiles, Delta r tables, track spectra and acceleration
signals (CSV) are read through :func:`read_text`: a folder, a missing or unreadable file and a
file that is not UTF-8 text each give one line naming the file, raised as the caller's
:class:`~railhunt.errors.RailhuntError` (or subclass), never a traceback. :func:`csv_rows` splits
CSV text into its non-blank rows with their line numbers, for messages that name the line.
"""

from __future__ import annotations

import csv
from pathlib import Path

from railhunt.errors import RailhuntError

__all__ = ["read_text", "csv_rows"]


def read_text(path, what: str, kind: str, error: type[RailhuntError] = RailhuntError) -> str:
    """The text of a user's file (UTF-8, a byte-order mark dropped), or one error line naming it.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    what : str
        What the file is, for the messages (``"parameter file"``, ``"the profile"``).
    kind : str
        The format expected (``"TOML"``, ``"CSV"``), for the message about a folder.
    error : type, optional
        The :class:`~railhunt.errors.RailhuntError` subclass raised.

    Returns
    -------
    str
        The file's text.

    Raises
    ------
    RailhuntError
        (``error``) If the path is a folder, cannot be read, or is not UTF-8 text.

    Examples
    --------
    >>> read_text("no/such.csv", "signal file", "CSV")
    Traceback (most recent call last):
    ...
    railhunt.errors.RailhuntError: cannot read signal file 'no/such.csv': No such file or directory
    """
    path = Path(path)
    if path.is_dir():
        raise error(f"{what} {str(path)!r} is a folder, not a {kind} file")
    try:
        return path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError:
        raise error(f"{what} {str(path)!r} is not a text file in UTF-8") from None
    except OSError as exc:
        raise error(f"cannot read {what} {str(path)!r}: {exc.strerror or exc}") from None


def csv_rows(text: str) -> list[tuple[int, list[str]]]:
    """The non-blank rows of CSV ``text`` with their line numbers (from 1).

    Parameters
    ----------
    text : str
        CSV text, as :func:`read_text` returns it.

    Returns
    -------
    list of (int, list of str)
        Line number and cells of every row that has a non-blank cell.

    Examples
    --------
    >>> csv_rows("t,a\\n\\n0,1\\n")
    [(1, ['t', 'a']), (3, ['0', '1'])]
    """
    return [(k, r) for k, r in enumerate(csv.reader(text.splitlines()), start=1) if r and any(c.strip() for c in r)]
