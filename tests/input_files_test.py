"""Every reader of a user's file gives one RailhuntError line naming the file, never a traceback."""

from __future__ import annotations

import pytest

from railhunt.comfort.indices import read_signal
from railhunt.contact.conicity import read_delta_r
from railhunt.contact.profiles import read_profile
from railhunt.errors import ParameterError, RailhuntError
from railhunt.model.files import csv_rows, read_text
from railhunt.model.parameters import read_toml
from railhunt.response.spectra import read_psd

READERS = {
    "signal file": read_signal,
    "the Delta r table": read_delta_r,
    "the profile": lambda p: read_profile(p, "wheel"),
    "PSD file": read_psd,
    "parameter file": read_toml,
}


@pytest.mark.parametrize("what", READERS)
def test_a_folder_a_missing_file_and_utf16_are_one_line_each(tmp_path, what):
    read = READERS[what]
    utf16 = tmp_path / "utf16.csv"
    utf16.write_text("t,a\n0,1\n0.01,2\n0.02,3\n", encoding="utf-16")
    cases = {
        tmp_path: "is a folder",
        tmp_path / "absent.csv": "cannot read",
        utf16: "is not a text file in UTF-8",
    }
    for path, reason in cases.items():
        with pytest.raises(RailhuntError) as err:
            read(path)
        message = str(err.value)
        assert what in message and repr(str(path)) in message and reason in message, message
        assert "\n" not in message


def test_parameter_files_raise_parameter_errors_and_a_bom_is_dropped(tmp_path):
    with pytest.raises(ParameterError):
        read_toml(tmp_path)
    bom = tmp_path / "bom.csv"
    bom.write_bytes("\ufeffy,z\n".encode())
    assert read_text(bom, "the profile", "CSV") == "y,z\n"


def test_csv_rows_keep_the_line_numbers_of_the_file():
    assert csv_rows("w,s\n\n1,2\n , \n3,4") == [(1, ["w", "s"]), (3, ["1", "2"]), (5, ["3", "4"])]
