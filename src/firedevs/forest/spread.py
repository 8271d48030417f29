"""What both forms compute alike: a cell's site and spread answer, distances and delays.

Both forms call these same functions, in the same order of operations, so that they give the
same arrival times to the last bits: a message toward neighbour i leaves at
``t_ref + distance_i / rate_i``, where ``t_ref`` is the time of ignition or of the last weather
change and ``distance_i`` the distance still to go at ``t_ref`` (the spec's eqs. 4 and 5).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from firedevs.errors import InvalidInputError
from firedevs.fire import Neighbourhood, neighbour_offsets
from firedevs.forest.scenario import WeatherEntry
from firedevs.gis import move_path_cells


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
    and the rates (m/s) along each move of the neighbourhood, in the order of `neighbour_offsets`
    (for the 8-neighbourhood N, NE, E, SE, S, SW, W, NW; spec eqs. 1-2)."""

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


def open_move_masks(nonflammable: np.ndarray, neighbourhood: Neighbourhood) -> np.ndarray:
    """Per cell (row-major, shape (rows * cols,), uint32), bit i set when move i of the neighbourhood (in the
    order of `neighbour_offsets`) is open: it lands inside the grid and, by the move-path rule (`move_paths`),
    none of the cells its path crosses is nonflammable. ``nonflammable``: bool, shape (rows, cols).

    A closed move is a move to outside the grid: no coupling, no message, and it counts as sent. The cell it
    lands on may itself be nonflammable (such a move stays open: its message arrives and changes nothing)."""
    nonflammable = np.asarray(nonflammable, dtype=bool)
    if nonflammable.ndim != 2:
        raise InvalidInputError(f"open_move_masks: expected a (rows, cols) layer, got shape {nonflammable.shape}")
    offsets = neighbour_offsets(neighbourhood)
    if len(offsets) > 32:
        raise InvalidInputError(f"open_move_masks: {len(offsets)} moves do not fit the 32 bits of a mask")
    rows, cols = nonflammable.shape
    row = np.arange(rows)[:, None]
    col = np.arange(cols)[None, :]
    reach = 2  # no move goes further than two cells along either axis
    padded = np.pad(nonflammable, reach, constant_values=True)
    masks = np.zeros((rows, cols), dtype=np.uint32)
    for i, ((d_row, d_col), path) in enumerate(zip(offsets, move_paths(neighbourhood), strict=True)):
        if max(abs(d_row), abs(d_col)) > reach:
            raise InvalidInputError(f"open_move_masks: move {(d_row, d_col)} reaches past {reach} cells")
        is_open = (0 <= row + d_row) & (row + d_row < rows) & (0 <= col + d_col) & (col + d_col < cols)
        for p_row, p_col in path:  # inside the grid whenever the move's end is (its bounding box)
            is_open = is_open & ~padded[reach + p_row : reach + p_row + rows, reach + p_col : reach + p_col + cols]
        masks |= is_open.astype(np.uint32) << np.uint32(i)
    return masks.ravel()


def remaining_distance(distance_m: float, rate_mps: float, t_ref: float, t_now: float) -> float:
    """Distance still to go at ``t_now`` of a message that had ``distance_m`` to go at ``t_ref``
    at ``rate_mps`` (the spec's Delta d_i of eq. 5), never below 0."""
    return max(distance_m - rate_mps * (t_now - t_ref), 0.0)
