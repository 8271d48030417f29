"""Scenario files (TOML text) shared by the tests of the scenario loader and of the command line."""

from __future__ import annotations

from pathlib import Path

#: A valid uniform 20 x 20 scenario of every table: the loader's tests change one line of it at a time.
VALID = """\
name = "tiny"

[grid]
rows = 20
cols = 20
cell_size_m = 2.0

[fuel]
model = 1

[moisture]
dead_1h = 0.03
dead_10h = 0.04
dead_100h = 0.05
live_herb = 0.7
live_woody = 1.0

[terrain]
slope_deg = 10.0
aspect_deg = 45.0

[[weather]]
time_s = 0.0
wind_speed_mps = 1.0
wind_from_deg = 0.0

[[weather]]
time_s = 100.0
wind_speed_mps = 2.0
wind_from_deg = 90.0

[[weather]]
time_s = 200.0
wind_speed_mps = 0.5
wind_from_deg = 270.0

[[ignition]]
row = 10
col = 10
time_s = 0.0

[[ignition]]
row = 3
col = 4
time_s = 50.0

[nonflammable]
cells = [[0, 0], [5, 5]]

[run]
until_s = 1000.0
report_times_s = [100.0, 500.0]
length_to_breadth = 1.5
"""


def landscape_keys(folder: str = "") -> str:
    """The [landscape] table's keys for the fuel.tif, slope.tif (in degrees) and aspect.tif that
    tests/gis/rasters.py's `write_layers` writes, in ``folder`` (relative to the scenario file)."""
    return (f'fuel = "{folder}fuel.tif"\nslope = "{folder}slope.tif"\nslope_units = "degrees"\n'
            f'aspect = "{folder}aspect.tif"\n')  # fmt: skip


def on_the_map(landscape: str = landscape_keys(), run: str = "") -> str:
    """A scenario on the map: the [landscape] keys ``landscape`` (a 4 x 5 grid of tests/gis/rasters.py's
    30 m cells in UTM 13N), an ignition by map coordinates, x 651075 and y 4511640, 75 m east and 60 m south
    of the north-west corner (row 2, col 2); then ``run`` (a [run] table, or nothing)."""
    return f"""\
name = "on-the-map"

[landscape]
{landscape}
[moisture]
dead_1h = 0.06
dead_10h = 0.07
dead_100h = 0.08
live_herb = 0.6
live_woody = 0.9

[[weather]]
time_s = 0.0
wind_speed_mps = 2.0
wind_from_deg = 270.0

[[ignition]]
x = 651075.0
y = 4511640.0
time_s = 0.0
{run}"""


def edited(path: Path, old: str, new: str) -> Path:
    """``path`` with its one ``old`` replaced by ``new`` (``old`` must stand in it exactly once)."""
    text = path.read_text()
    assert text.count(old) == 1, old
    path.write_text(text.replace(old, new))
    return path
