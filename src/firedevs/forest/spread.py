"""What both forms compute alike: a cell's site and spread answer, distances and delays.

Both forms call these same functions, in the same order of operations, so that they give the
same arrival times to the last bits: a message toward neighbour i leaves at
``t_ref + distance_i / rate_i``, where ``t_ref`` is the time of ignition or of the last weather
change and ``distance_i`` the distance still to go at ``t_ref`` (the spec's eqs. 4 and 5).
"""

from __future__ import annotations

import dataclasses
import math

from firedevs.fire import NEIGHBOUR_OFFSETS, Neighbourhood, neighbour_distances_m, neighbour_offsets
from firedevs.forest.scenario import WeatherEntry
from firedevs.gis import move_path_cells

#: (d_row, d_col) of the neighbours N, NE, E, SE, S, SW, W, NW.
OFFSETS = NEIGHBOUR_OFFSETS
#: For each direction, the direction of the way back (N <-> S, NE <-> SW, ...).
OPPOSITE = (4, 5, 6, 7, 0, 1, 2, 3)


@dataclasses.dataclass(frozen=True)
class SiteClass:
    """A cell's own parameters as the GIS interface gives them: its fuel model code, slope and aspect
    (``index``: the row of its class in the landscape's rates table). One object per class."""

    index: int
    fuel_code: int
    slope_deg: float
    aspect_deg: float


@dataclasses.dataclass(frozen=True)
class SpreadAnswer:
    """What the Rothermel model answers a cell: the head fire's rate, direction and ellipse ratio,
    and the rates (m/s) toward N, NE, E, SE, S, SW, W, NW (spec eqs. 1-2)."""

    ros_max_mps: float
    direction_deg: float
    length_to_breadth: float
    rates_mps: tuple[float, ...]


@dataclasses.dataclass(frozen=True)
class WeatherChange:
    """A weather entry coming into force, as the GIS interface sends it."""

    index: int
    entry: WeatherEntry

    @property
    def time_s(self) -> float:
        return self.entry.time_s


def distances_m(cell_size_m: float) -> tuple[float, ...]:
    """Centre-to-centre distances to the 8 neighbours: the side, or the side times sqrt(2)."""
    return tuple(float(d) for d in neighbour_distances_m(cell_size_m))


def move_paths(neighbourhood: Neighbourhood) -> tuple[tuple[tuple[int, int], ...], ...]:
    """For each move of the neighbourhood (in the order of `neighbour_offsets`), the cells between its ends
    that its centre-to-centre segment crosses (`firedevs.gis.move_path_cells`; none for the 8 neighbours).

    The move-path rule of both forms: a move is open only when none of these cells is nonflammable; a move
    closed so is treated as a move to outside the grid (no message arrives, the move counts as sent). With
    it, no move crosses a barrier rasterized by `firedevs.gis.barrier_mask` (docs/farsite.md)."""
    return tuple(move_path_cells(d_row, d_col) for d_row, d_col in neighbour_offsets(neighbourhood))


def message_time(t_ref: float, distance_m: float, rate_mps: float) -> float:
    """When the fire reaches a neighbour's centre: t_ref + distance / rate (spec eqs. 4 and 5)."""
    return t_ref + distance_m / rate_mps if rate_mps > 0.0 else math.inf


def neighbour_mask(row: int, col: int, rows: int, cols: int) -> int:
    """Bit i set when the neighbour in direction i is inside the grid."""
    mask = 0
    for i, (d_row, d_col) in enumerate(OFFSETS):
        if 0 <= row + d_row < rows and 0 <= col + d_col < cols:
            mask |= 1 << i
    return mask


def remaining_distance(distance_m: float, rate_mps: float, t_ref: float, t_now: float) -> float:
    """Distance still to go at ``t_now`` of a message that had ``distance_m`` to go at ``t_ref``
    at ``rate_mps`` (the spec's Delta d_i of eq. 5), never below 0."""
    return max(distance_m - rate_mps * (t_now - t_ref), 0.0)
