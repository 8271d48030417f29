"""The elliptical fire shape and its decomposition onto the neighbours of a square cell (spec section 4.3.2).

The spec decomposes onto the 8 neighbours (Moore), in the fixed compass order N, NE, E, SE, S, SW, W, NW.
On a raster, row 0 is the north edge and column 0 the west edge, so the N neighbour of (row, col) is
(row - 1, col); `NEIGHBOUR_OFFSETS` gives (d_row, d_col) in the same order.  `Neighbourhood` adds the larger
neighbourhoods of FARSITE-like raster models (moves from centre to centre to the cells at a knight's move,
16, and to every cell of the 5 x 5 square, 24), whose directions shrink the 8-neighbourhood's orientation
error; every function taking a ``neighbourhood`` gives its directions in the order of `neighbour_offsets`.
"""

from __future__ import annotations

import enum
import functools
import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from firedevs import units
from firedevs.fire._checks import checked
from firedevs.fire.errors import FireInputError, OutOfRangeError

Array = NDArray[np.float64]

COMPASS = ("N", "NE", "E", "SE", "S", "SW", "W", "NW")
COMPASS_BEARINGS_DEG = np.array([0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0])
NEIGHBOUR_OFFSETS = ((-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1))


class Neighbourhood(enum.IntEnum):
    """The cells a cell spreads to, by their count: 8 (Moore, the spec's), 16 (and the knight's moves),
    24 (every other cell of the 5 x 5 square around it)."""

    MOORE_8 = 8
    KNIGHT_16 = 16
    SQUARE_24 = 24


def neighbourhood_of(count: object) -> Neighbourhood:
    """The `Neighbourhood` of ``count`` cells (8, 16 or 24), or ``count`` itself when it is a member; anything
    else (12, 8.0, "16", True) raises `FireInputError` ("neighbourhood") naming it and the counts allowed."""
    if isinstance(count, Neighbourhood):
        return count
    counts = tuple(int(member) for member in Neighbourhood)
    # Only an int: 16.0 == 16 in Python, but a float (or a text) count is a mistake in a file.
    if not isinstance(count, int) or count not in counts:
        raise FireInputError("neighbourhood", f"must be one of {', '.join(map(str, counts))} (the cells a burning "
                                              f"cell spreads to), got {count!r}")  # fmt: skip
    return Neighbourhood(count)


#: The knight's moves (d_row, d_col), row 0 north, by the 16-point compass point nearest their bearing
#: (3.4 degrees off it: atan(1/2) = 26.57 degrees against NNE's 22.5).
_KNIGHT_MOVE_NAMES = {
    (-2, 1): "NNE", (-1, 2): "ENE", (1, 2): "ESE", (2, 1): "SSE",
    (2, -1): "SSW", (1, -2): "WSW", (-1, -2): "WNW", (-2, -1): "NNW",
}  # fmt: skip


def move_name(d_row: int, d_col: int) -> str:
    """A move's name, the one its ports bear after In/Out in the coupled form: the compass point for the 8
    neighbours (N, NE, ...) and the knight's moves (NNE, ENE, ...), the compass point and 2 for a move two
    cells along one of the 8 rays (N2, NE2, ...). Any other move raises `FireInputError` ("move")."""
    if (d_row, d_col) in _KNIGHT_MOVE_NAMES:
        return _KNIGHT_MOVE_NAMES[(d_row, d_col)]
    step = max(abs(d_row), abs(d_col))
    if step not in (1, 2) or d_row % step or d_col % step:
        raise FireInputError("move", f"must be one of the 24 moves to the 5 x 5 square around a cell, "
                                     f"got {(d_row, d_col)}")  # fmt: skip
    name = COMPASS[NEIGHBOUR_OFFSETS.index((d_row // step, d_col // step))]
    return name if step == 1 else f"{name}2"


def _in_neighbourhood(d_row: int, d_col: int, neighbourhood: Neighbourhood) -> bool:
    steps = {abs(d_row), abs(d_col)}
    if neighbourhood is Neighbourhood.MOORE_8:
        return max(steps) == 1
    if neighbourhood is Neighbourhood.KNIGHT_16:
        return max(steps) == 1 or steps == {1, 2}
    return max(steps) <= 2 and steps != {0}


def _bearing_deg(d_row: int, d_col: int) -> float:
    """Bearing of a move, degrees clockwise from north; exact on the 8 compass directions."""
    if d_row == 0 or d_col == 0 or abs(d_row) == abs(d_col):
        # atan2 of (1, 1) is pi/4 rounded: these bearings are multiples of 45 degrees, so give them exactly.
        unit = ((d_row > 0) - (d_row < 0), (d_col > 0) - (d_col < 0))
        return float(COMPASS_BEARINGS_DEG[NEIGHBOUR_OFFSETS.index(unit)])
    return math.degrees(math.atan2(d_col, -d_row)) % 360.0


@functools.cache
def neighbour_offsets(neighbourhood: Neighbourhood = Neighbourhood.MOORE_8) -> tuple[tuple[int, int], ...]:
    """(d_row, d_col) of the neighbourhood's moves, clockwise by bearing from north, the nearer first on a
    shared bearing (so the 8-neighbourhood gives `NEIGHBOUR_OFFSETS`, and each neighbourhood starts with N)."""
    moves = [(r, c) for r in range(-2, 3) for c in range(-2, 3) if _in_neighbourhood(r, c, Neighbourhood(neighbourhood))]
    return tuple(sorted(moves, key=lambda m: (_bearing_deg(*m), m[0] * m[0] + m[1] * m[1])))


def neighbour_bearings_deg(neighbourhood: Neighbourhood = Neighbourhood.MOORE_8) -> Array:
    """Bearings (degrees clockwise from north) of the neighbourhood's moves, shape (K,)."""
    return np.array([_bearing_deg(*m) for m in neighbour_offsets(neighbourhood)])


def opposite_directions(neighbourhood: Neighbourhood = Neighbourhood.MOORE_8) -> tuple[int, ...]:
    """For each move, the index of the move back (N <-> S, NNE <-> SSW, ...)."""
    offsets = neighbour_offsets(neighbourhood)
    return tuple(offsets.index((-r, -c)) for r, c in offsets)


def length_to_breadth_ratio(effective_wind_mps: ArrayLike) -> Array:
    """lw = 0.936 e^(0.2566 v) + 0.461 e^(-0.1548 v) - 0.397, v the effective midflame wind in m/s (spec eq. 3;
    Anderson 1983, USDA FS Research Paper INT-305, in SI)."""
    v = np.asarray(effective_wind_mps, dtype=float)
    return 0.936 * np.exp(0.2566 * v) + 0.461 * np.exp(-0.1548 * v) - 0.397


def eccentricity(length_to_breadth: ArrayLike) -> Array:
    """epsilon = sqrt(lw^2 - 1) / lw (spec eq. 2); lw below 1 (a rounding of eq. 3 near v = 0) counts as 1."""
    lw = np.maximum(np.asarray(length_to_breadth, dtype=float), 1.0)
    return np.sqrt(lw**2 - 1.0) / lw


def spread_rate_at_angle(ros_max_mps: ArrayLike, eccentricity_: ArrayLike, theta_deg: ArrayLike) -> Array:
    """R(theta) = R_max (1 - epsilon) / (1 - epsilon cos theta), theta measured from the direction of maximum
    spread, from the ignition point (spec eq. 1)."""
    e = np.asarray(eccentricity_, dtype=float)
    theta = units.deg_to_rad(theta_deg)
    return np.asarray(ros_max_mps, dtype=float) * (1.0 - e) / (1.0 - e * np.cos(theta))


def neighbour_angles_deg(
    direction_max_deg: ArrayLike, neighbourhood: Neighbourhood = Neighbourhood.MOORE_8
) -> Array:
    """Angle theta of each neighbour from the direction of maximum spread, in (-180, 180], shape (..., K)."""
    d = np.asarray(direction_max_deg, dtype=float)[..., None]
    theta = np.mod(neighbour_bearings_deg(neighbourhood) - d + 180.0, 360.0) - 180.0
    return np.where(theta == -180.0, 180.0, theta)


def neighbour_rates(
    ros_max_mps: ArrayLike,
    direction_max_deg: ArrayLike,
    length_to_breadth: ArrayLike,
    neighbourhood: Neighbourhood = Neighbourhood.MOORE_8,
) -> Array:
    """Spread rates (m/s) toward the neighbours (N, NE, E, SE, S, SW, W, NW for the 8), shape (..., K)
    (spec eqs. 1-2): the ellipse's rate along each move's bearing.

    Inputs broadcast together: scalars give shape (K,), rasters of shape (rows, cols) give (rows, cols, K).
    `length_to_breadth` is the caller's ratio, e.g. from `length_to_breadth_ratio` or an override.
    """
    ros = checked("ros_max_mps", ros_max_mps, low=0.0)
    lw = checked("length_to_breadth", length_to_breadth, low=1.0)
    e = eccentricity(lw)[..., None]
    return spread_rate_at_angle(ros[..., None], e, neighbour_angles_deg(direction_max_deg, neighbourhood))


def neighbour_distances_m(cell_size_m: float, neighbourhood: Neighbourhood = Neighbourhood.MOORE_8) -> Array:
    """Centre-to-centre distances d_i (m) to the neighbours of a square cell of side `cell_size_m`, shape (K,):
    the side times sqrt(d_row^2 + d_col^2) (1 on the axes, sqrt(2) on the diagonals, sqrt(5) a knight's move)."""
    side = checked("cell_size_m", cell_size_m, low=0.0)
    if side <= 0.0:
        raise OutOfRangeError("cell_size_m", f"must be positive, got {float(side):g}")
    in_sides = np.sqrt(np.array([float(r * r + c * c) for r, c in neighbour_offsets(neighbourhood)]))
    return float(side) * in_sides


def neighbour_delays(
    rates_mps: ArrayLike, cell_size_m: float, neighbourhood: Neighbourhood = Neighbourhood.MOORE_8
) -> Array:
    """Delays t_i = d_i / R_i (s) to reach the neighbours' centres (spec eq. 4), shape of `rates_mps`;
    infinite where the rate is 0."""
    rates = checked("rates_mps", rates_mps, low=0.0)
    d = neighbour_distances_m(cell_size_m, neighbourhood)
    with np.errstate(divide="ignore"):
        return np.where(rates > 0.0, d / np.where(rates > 0.0, rates, 1.0), np.inf)
