"""The coupled form on the 16- and 24-neighbourhoods: the cells' ports, one coupling per open move (the
move-path rule), and the fire against the oracle (``tests/forest/oracle.py``), which has its own geometry of
the moves and finds the cells a move crosses by sampling its segment.

Wrong implementations these tests catch (each tried by patching ``forest/spread.py`` or ``forest/cell.py``
by hand, running this module and reverting; nothing of it committed):

- **no move-path rule** (``open_move_masks`` opening every move that lands inside the grid): the knight's
  and two-cell moves jump a one-cell nonflammable line; 7 tests fail, ``test_diagonal_line_is_not_crossed``,
  ``test_couplings_are_the_open_moves`` and ``test_roads_holes_and_several_ignitions`` for 16 and 24 (the
  fire burns beyond the line, where the oracle does not), and ``test_closed_moves_count_as_sent``;
- **a move coupled to the wrong port of its neighbour** (the move's own port in place of the way back's,
  which gives the same fire, as a cell takes the earliest message on any port):
  ``test_couplings_are_the_open_moves`` fails for 8, 16 and 24.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from firedevs.devs import CouplingKind
from firedevs.fire import COMPASS, Neighbourhood, move_name, neighbour_bearings_deg
from firedevs.forest.cell import (
    CELL_CLASSES,
    Burning,
    ForestCell,
    ForestCellSpace,
    KnightForestCell,
    SquareForestCell,
)
from firedevs.forest.scenario import Form, Grid, Ignition, Scenario, Terrain
from firedevs.gis import NO_FUEL, Landscape, SlopeUnits
from tests.forest import landscapes
from tests.forest.landscapes import on_landscape, weather_entries
from tests.forest.oracle import crossed_cells, moves
from tests.forest.oracle_checks import assert_heterogeneous, assert_matches_oracle

LARGER = pytest.mark.parametrize("neighbourhood", [Neighbourhood.KNIGHT_16, Neighbourhood.SQUARE_24],
                                 ids=lambda n: str(int(n)))  # fmt: skip
EVERY = pytest.mark.parametrize("neighbourhood", list(Neighbourhood), ids=lambda n: str(int(n)))
#: The 16 points of the compass, clockwise from north, 22.5 degrees apart.
SIXTEEN_POINTS = ("N", "NNE", "NE", "ENE", "E", "ESE", "SE", "SSE", "S", "SSW", "SW", "WSW", "W", "WNW", "NW", "NNW")


def test_the_8_neighbourhood_keeps_the_spec_ports() -> None:
    assert [p.name for p in ForestCell._class_in_ports] == [
        "InN", "InNE", "InE", "InSE", "InS", "InSW", "InW", "InNW", "InIgn", "InPar", "InRot"
    ]  # fmt: skip
    assert [p.name for p in ForestCell._class_out_ports] == [
        "OutN", "OutNE", "OutE", "OutSE", "OutS", "OutSW", "OutW", "OutNW", "OutPar"
    ]  # fmt: skip


@EVERY
def test_one_port_each_way_per_move_named_after_its_bearing(neighbourhood: Neighbourhood) -> None:
    """Each larger neighbourhood adds to the spec's ports one input and one output per move it adds; a move's
    name is the compass point of its bearing (the nearest of 16 for a knight's move), with 2 for two cells."""
    cls = CELL_CLASSES[neighbourhood]
    count = int(neighbourhood)
    assert len(cls._class_in_ports) == count + 3 and len(cls._class_out_ports) == count + 1
    assert ForestCell._class_in_ports == cls._class_in_ports[:11]  # the spec's first, at the spec's indices
    assert ForestCell._class_out_ports == cls._class_out_ports[:9]
    for (d_row, d_col), bearing, port_in, port_out in zip(moves(neighbourhood), neighbour_bearings_deg(neighbourhood),
                                                          cls.move_in_ports, cls.move_out_ports, strict=True):  # fmt: skip
        name = port_out.name.removeprefix("Out")
        assert port_in.name == f"In{name}"
        point = name.removesuffix("2")
        assert point in SIXTEEN_POINTS
        off_by = abs((SIXTEEN_POINTS.index(point) * 22.5 - bearing + 180.0) % 360.0 - 180.0)
        assert off_by < 11.25 / 2, (d_row, d_col, name)  # the knight's bearings are 3.4 degrees off theirs
        two_cells = max(abs(d_row), abs(d_col)) == 2 and abs(d_row * d_col) != 2
        assert name.endswith("2") == two_cells and (point in COMPASS or not two_cells)
    assert issubclass(SquareForestCell, KnightForestCell) and issubclass(KnightForestCell, ForestCell)


def _barred_landscape() -> Scenario:
    """A 9 x 11 grid with nonflammable cells where the moves' paths cross them: a one-cell road with a
    gap, and a lone cell."""
    nonflammable = tuple((4, c) for c in range(11) if c not in (7,)) + ((1, 2),)
    return Scenario(name="barred", grid=Grid(9, 11, 2.0), fuel_model=1, moisture=landscapes.MOISTURE,
                    terrain=Terrain(0.0, 0.0), weather=weather_entries((0.0, 1.0, 30.0)),
                    ignitions=(Ignition(7, 3, 0.0),), nonflammable=nonflammable)  # fmt: skip


@EVERY
def test_couplings_are_the_open_moves(neighbourhood: Neighbourhood) -> None:
    """Between cells, one coupling per move that lands inside the grid and whose path (found by the
    oracle's sampling) crosses no nonflammable cell, from the move's out port to the in port of the way back."""
    scenario = replace(_barred_landscape(), neighbourhood=neighbourhood)
    space = ForestCellSpace(scenario)
    rows, cols = scenario.grid.rows, scenario.grid.cols
    blocked = scenario.cell_landscape().nonflammable()
    expected = set()
    for row in range(rows):
        for col in range(cols):
            for d_row, d_col in moves(neighbourhood):
                r, c = row + d_row, col + d_col
                inside = 0 <= r < rows and 0 <= c < cols
                if inside and not any(blocked[row + p, col + q] for p, q in crossed_cells(d_row, d_col)):
                    expected.add((f"c{row}_{col}", f"Out{move_name(d_row, d_col)}",
                                  f"c{r}_{c}", f"In{move_name(-d_row, -d_col)}"))  # fmt: skip
    found = {(c.src.name, c.src_port.name, c.dst.name, c.dst_port.name)
             for c in space.couplings() if c.kind is CouplingKind.IC}  # fmt: skip
    assert found == expected
    if neighbourhood is not Neighbourhood.MOORE_8:
        assert ("c5_3", "OutNNE", "c3_4", "InSSW") not in found  # would jump the road
    if neighbourhood is Neighbourhood.SQUARE_24:
        assert ("c5_7", "OutN2", "c3_7", "InS2") in found  # through the road's gap


@EVERY
def test_diagonal_line_is_not_crossed(neighbourhood: Neighbourhood) -> None:
    """A one-cell nonflammable line from corner to corner, 4-connected (a staircase, as `gis.barrier_mask`
    rasterizes a diagonal barrier): the fire lit below it burns all of its side, as the oracle says, and
    nothing above it. Catches a coupled form without the move-path rule: a knight's move from (r + 1, r)
    to (r - 1, r + 1) jumps the staircase (its path crosses (r, r) and (r, r + 1)), and so does a move
    two cells along a diagonal."""
    side = 16
    line = tuple((r, r) for r in range(side)) + tuple((r, r + 1) for r in range(side - 1))
    scenario = Scenario(name="diagonal", grid=Grid(side, side, 1.0), fuel_model=3, moisture=landscapes.MOISTURE,
                        terrain=Terrain(0.0, 0.0), weather=weather_entries((0.0, 4.0, 225.0), (20.0, 6.0, 200.0)),
                        ignitions=(Ignition(12, 2, 0.0),), nonflammable=line, neighbourhood=neighbourhood)  # fmt: skip
    arrival = assert_matches_oracle(scenario, Form.COUPLED)
    row, col = np.mgrid[0:side, 0:side]
    below, above = row > col, col > row + 1
    assert not np.isnan(arrival[below]).any()
    assert np.isnan(arrival[above]).all()


@LARGER
def test_patchwork_with_wind_shifts(neighbourhood: Neighbourhood) -> None:
    """A 20 x 22 patchwork of six fuels on a slope, the wind turning twice mid-fire."""
    land = landscapes.landscape(20, 22, 5.0, np.random.default_rng(16), codes=(1, 3, 8, 102, 145, 165), patches=9,
                                max_slope_deg=30.0)  # fmt: skip
    scenario = replace(on_landscape(land, weather_entries((0.0, 2.0, 0.0), (300.0, 5.0, 100.0), (700.0, 1.0, 250.0)),
                                    (Ignition(10, 11, 0.0),)), neighbourhood=neighbourhood)  # fmt: skip
    assert_heterogeneous(scenario)
    arrival = assert_matches_oracle(scenario, Form.COUPLED)
    assert np.nanmin(arrival) < 300.0 < np.nanmax(arrival)


@LARGER
def test_roads_holes_and_several_ignitions(neighbourhood: Neighbourhood) -> None:
    """Two one-cell roads (urban NB1 and no data) with gaps, nodata holes, three ignitions and a wind change:
    the knight's and two-cell moves may cross a road only through its gaps."""
    rows, cols = 22, 24
    fuel = landscapes.patchwork(rows, cols, (1, 2, 102, 122), 6, np.random.default_rng(5))
    fuel[7, :] = 91
    fuel[7, 15:17] = 1
    fuel[15, :] = NO_FUEL
    fuel[15, 3:4] = 102
    landscapes.add_holes(fuel, np.random.default_rng(6), 3, max_radius=1.5)
    land = Landscape(fuel=fuel, slope=np.full((rows, cols), 8.0, np.float32),
                     aspect_deg=landscapes.smooth_field(rows, cols, 0.0, 360.0, np.random.default_rng(7)),
                     slope_units=SlopeUnits.DEGREES, cell_size_m=2.0)  # fmt: skip
    cells = landscapes.flammable_cells(land)
    ignitions = (Ignition(2, 3, 0.0), Ignition(*cells[-1], 60.0), Ignition(*cells[len(cells) // 2], 150.0))
    scenario = replace(on_landscape(land, weather_entries((0.0, 3.0, 0.0), (100.0, 3.0, 180.0)), ignitions),
                       neighbourhood=neighbourhood)  # fmt: skip
    assert_heterogeneous(scenario)
    arrival = assert_matches_oracle(scenario, Form.COUPLED)
    assert np.isnan(arrival[7, :15]).all() and np.isnan(arrival[15, 4:]).all()


def test_closed_moves_count_as_sent() -> None:
    """A cell whose knight's moves cross a nonflammable cell has those moves closed: its mask (the moves it
    will send) lacks them, and once burning it counts them as sent, as a move out of the grid."""
    scenario = replace(_barred_landscape(), neighbourhood=Neighbourhood.KNIGHT_16)
    space = ForestCellSpace(scenario)
    cell = space.cells[5 * 11 + 3]  # just below the road, which runs along row 4
    names = [move_name(*m) for m in moves(Neighbourhood.KNIGHT_16)]
    closed = {names[i] for i in range(16) if not cell.mask >> i & 1}
    # NNE and NNW cross the road to row 3; ENE and WNW land on it after crossing (4, 4) and (4, 2). N, NE
    # and NW land on the road: open (their messages arrive and change nothing).
    assert closed == {"NNE", "ENE", "WNW", "NNW"}
    burning = Burning(0.0, None, list(space.cells[0].context.distances), cell.mask)
    assert burning.messages_sent() == 4
