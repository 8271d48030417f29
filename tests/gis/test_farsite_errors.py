"""A FARSITE fuel moisture file (.fms) without a moisture line is named as the file at fault (was
"project.input: FUEL_MOISTURES_DATA gives no moisture for fuel model 1", a switch the project never wrote)."""

from __future__ import annotations

from pathlib import Path

import pytest

from firedevs.errors import DataFileError
from firedevs.gis import read_farsite_input

RAWS = "RAWS_ELEVATION: 500\nRAWS_UNITS: English\nRAWS: 2\n2013 4 26 1200 77 25 0.00 3 0 25\n2013 4 26 1300 77 25 0.00 3 0 25\n"


@pytest.mark.parametrize("text", ["", "# only a comment\n\n"])
def test_an_fms_file_without_lines_is_named(tmp_path: Path, text: str) -> None:
    (tmp_path / "weather.raws").write_text(RAWS)
    (tmp_path / "moist.fms").write_text(text)
    path = tmp_path / "project.input"
    path.write_text("FARSITE_START_TIME: 04 26 1200\nFARSITE_END_TIME: 04 26 1300\nFARSITE_TIMESTEP: 60\n"
                    "FUEL_MOISTURE_FILE: moist.fms\nRAWS_FILE: weather.raws\n")  # fmt: skip
    with pytest.raises(DataFileError, match=r"moist.fms: expected fuel moisture lines .*, found none"):
        read_farsite_input(path)
