"""Per-cell spread rates of a landscape: one table row per site class, shared by both forms.

A cell's neighbour rates (8, or 16 or 24 with a larger `Neighbourhood`) depend on its fuel, slope and aspect and on the weather in force
(moisture is uniform). Cells are therefore classified by their distinct (fuel, slope, aspect)
triple, a *site class*, and the Rothermel model (``firedevs.fire.surface_fire_grid`` and the
elliptical decomposition, checked against behave) is evaluated once per class and per weather
entry. The weather stream is known in advance, so the whole table is computed when the model is
built; both forms read the same float64 numbers from it (the coupled cells through the Rothermel
atomic's answers, the atomic form directly), which is what lets them agree to the bit.

Why classes rather than rates per burning cell: the fire package is vectorised numpy, not
callable from the compiled front, and calling it per ignition would cost microseconds per cell.
Integer layers (LANDFIRE, .lcp) have few distinct triples (at most 53 fuels x 91 slopes x 360
aspects); the table then costs 8 K bytes (K moves: 64 for the 8 neighbours) per class and weather entry and the grid one class index
per cell (uint16 when there are at most 65,535 classes, else uint32), which stands in for the
fuel, slope and aspect layers as the model's landscape layer.

Nothing is quantised: float slope or aspect layers are classified by their exact values. When a
landscape has more than `MAX_CLASSES` distinct triples among its flammable cells (a float layer
straight from a DEM), the table would approach K floats per cell, so building refuses it with an
error that says so and how to round the layers; it is never rounded silently.

Nonflammable cells (`Landscape.nonflammable`: no fuel, codes 91-99) get the class `NO_CLASS`
and never burn. A class whose fuel gives no spread (moisture above extinction) has rates of 0:
such a cell can be reached but passes the fire on to no neighbour.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from firedevs import units
from firedevs.errors import InvalidInputError
from firedevs.fire import Neighbourhood, neighbour_distances_m, neighbour_offsets, surface_fire_grid
from firedevs.forest.scenario import Scenario
from firedevs.gis import Landscape, SlopeUnits

#: Most distinct (fuel, slope, aspect) triples a landscape may have among its flammable cells:
#: 2^20, a table of 64 MiB per weather entry; integer layers stay far below it.
MAX_CLASSES = 2**20
#: Rows of the grid classified at a time, so that temporaries stay small on 10^8-cell grids.
_CHUNK_CELLS = 1 << 22


@dataclass(frozen=True, eq=False, slots=True)
class LandscapeRates:
    """Site classes of a landscape and their fire behaviour under each weather entry.

    ``classes``: per cell (row-major, flat), its class, or `no_class` for nonflammable cells (a
    broadcast view when every cell is of one class). ``fuel_code`` and ``site_deg`` (2, classes:
    slope, aspect; ``slope_deg`` and ``aspect_deg`` are its rows): per class, its triple. ``rates_mps``:
    (weather entries, classes, K) rates toward the K moves of ``neighbourhood`` in the order of
    ``offsets`` (N, NE, E, SE, S, SW, W, NW for the 8; spec eqs. 1-2); ``head_fire`` (3, weather
    entries, classes; ``ros_max_mps``, ``direction_deg`` and ``length_to_breadth`` are its planes): the
    head fire of each class. ``distances_m``: the K centre-to-centre distances. The per-class values
    share arrays by dtype because each numpy array costs ~110 bytes of header, the model's largest
    fixed cost at small grids after the simulator.
    """

    classes: np.ndarray
    fuel_code: np.ndarray
    site_deg: np.ndarray
    rates_mps: np.ndarray
    head_fire: np.ndarray
    distances_m: np.ndarray
    neighbourhood: Neighbourhood = Neighbourhood.MOORE_8

    @property
    def slope_deg(self) -> np.ndarray:
        return self.site_deg[0]

    @property
    def aspect_deg(self) -> np.ndarray:
        return self.site_deg[1]

    @property
    def ros_max_mps(self) -> np.ndarray:
        return self.head_fire[0]

    @property
    def direction_deg(self) -> np.ndarray:
        return self.head_fire[1]

    @property
    def length_to_breadth(self) -> np.ndarray:
        return self.head_fire[2]

    @property
    def offsets(self) -> tuple[tuple[int, int], ...]:
        """(d_row, d_col) of the K moves, in the order of the rates' last axis."""
        return neighbour_offsets(self.neighbourhood)

    @property
    def no_class(self) -> int:
        """The class value of a nonflammable cell: the largest value of the index's dtype."""
        return int(np.iinfo(self.classes.dtype).max)

    @property
    def class_count(self) -> int:
        return int(self.fuel_code.shape[0])

    def mark_nonflammable(self, out: np.ndarray, value: float) -> None:
        """Write ``value`` into the flat per-cell array ``out`` at the nonflammable cells, a chunk of
        cells at a time: no temporary of a byte per cell beside the model's own arrays."""
        if self.classes.strides == (0,):
            if self.classes.size and int(self.classes[0]) == self.no_class:
                out[:] = value
            return
        for start in range(0, self.classes.size, _CHUNK_CELLS):
            stop = start + _CHUNK_CELLS
            part = out[start:stop]
            part[self.classes[start:stop] == self.no_class] = value


def _slope_deg(landscape: Landscape, slope: np.ndarray) -> np.ndarray:
    if landscape.slope_units is SlopeUnits.PERCENT:
        return units.slope_percent_to_degrees(slope)
    return np.asarray(slope, dtype=np.float64)


def _row_chunks(landscape: Landscape) -> list[slice]:
    step = max(1, _CHUNK_CELLS // landscape.cols)
    return [slice(start, min(start + step, landscape.rows)) for start in range(0, landscape.rows, step)]


def _is_constant(layer: np.ndarray) -> bool:
    return all(stride == 0 for stride in layer.strides)


def _distinct(layer: np.ndarray, chunks: list[slice], flammable: list[np.ndarray]) -> np.ndarray:
    """Sorted distinct values of ``layer`` over the flammable cells."""
    if _is_constant(layer):
        return layer[:1, 0].copy() if any(mask.any() for mask in flammable) else layer[:0, 0].copy()
    found = np.empty(0, dtype=layer.dtype)
    for rows, mask in zip(chunks, flammable, strict=True):
        found = np.union1d(found, np.unique(layer[rows][mask]))
    return found


def _too_many(count: int, what: str) -> InvalidInputError:
    return InvalidInputError(
        f"landscape: {count} distinct {what} among the flammable cells, more than the {MAX_CLASSES} site classes "
        "the rates table holds (the model computes the fire behaviour once per distinct (fuel, slope, aspect)); "
        "round the slope and aspect layers, e.g. to whole degrees as .lcp files store them"
    )


def classify(landscape: Landscape) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(classes per cell, fuel code, slope, aspect per class) of the landscape's flammable cells.

    Classes are numbered in the sorted order of their (fuel, slope, aspect) triples, so that the
    numbering depends on the landscape only. Works in chunks of rows: no temporary of the grid's size.
    """
    chunks = _row_chunks(landscape)
    fuel, slope, aspect = landscape.fuel, landscape.slope, landscape.aspect_deg
    nonflammable = landscape.nonflammable()  # one bool per cell, for the time of the build
    flammable = [~nonflammable[rows] for rows in chunks]
    del nonflammable
    values = []
    for name, layer in (("fuel codes", fuel), ("slopes", slope), ("aspects", aspect)):
        distinct = _distinct(np.asarray(layer), chunks, flammable)
        if distinct.size > MAX_CLASSES:
            raise _too_many(int(distinct.size), name)
        values.append(distinct)
    sizes = [max(int(v.size), 1) for v in values]
    cells = landscape.rows * landscape.cols

    def keys(rows: slice, mask: np.ndarray) -> np.ndarray:
        f, s, a = (np.searchsorted(v, np.asarray(layer[rows])[mask]) for v, layer in zip(values, (fuel, slope, aspect)))
        return (f.astype(np.int64) * sizes[1] + s) * sizes[2] + a  # < 2^60: each size is at most 2^20

    if sizes == [1, 1, 1]:
        table_keys = np.zeros(1 if values[0].size else 0, dtype=np.int64)
    else:
        table_keys = np.empty(0, dtype=np.int64)
        for rows, mask in zip(chunks, flammable, strict=True):
            table_keys = np.union1d(table_keys, np.unique(keys(rows, mask)))
            if table_keys.size > MAX_CLASSES:
                raise _too_many(int(table_keys.size), "(fuel, slope, aspect) triples")
    dtype = np.uint16 if table_keys.size < np.iinfo(np.uint16).max else np.uint32
    no_class = np.iinfo(dtype).max
    if table_keys.size <= 1 and all(mask.all() for mask in flammable):
        classes = np.broadcast_to(dtype(0), (cells,))  # one class everywhere: no memory per cell
    else:
        classes = np.empty(cells, dtype=dtype)
        flat = classes.reshape(landscape.rows, landscape.cols)
        for rows, mask in zip(chunks, flammable, strict=True):
            block = np.full(mask.shape, no_class, dtype=dtype)
            block[mask] = np.searchsorted(table_keys, keys(rows, mask))
            flat[rows] = block
    a_index = table_keys % sizes[2]
    s_index = table_keys // sizes[2] % sizes[1]
    f_index = table_keys // (sizes[2] * sizes[1])
    return classes, values[0][f_index], values[1][s_index], values[2][a_index]


def landscape_rates(scenario: Scenario) -> LandscapeRates:
    """Classify the scenario's landscape and compute every class's rates under every weather entry."""
    landscape = scenario.cell_landscape()
    classes, fuel_code, slope, aspect = classify(landscape)
    count = fuel_code.shape[0]
    site_deg = np.empty((2, count))
    site_deg[0], site_deg[1] = _slope_deg(landscape, slope), aspect
    slope_deg, aspect_deg = site_deg
    weather = scenario.weather
    options = scenario.spread_options()
    neighbourhood = scenario.neighbourhood
    rates = np.zeros((len(weather), count, len(neighbour_offsets(neighbourhood))))
    head_fire = np.zeros((3, len(weather), count))
    ros, direction, lw = head_fire
    lw[...] = 1.0
    if count:
        for k, entry in enumerate(weather):
            moisture = scenario.moisture if entry.moisture is None else entry.moisture  # the entry's own, if any
            fire = surface_fire_grid(fuel_code, moisture, entry.wind_speed_mps, entry.wind_from_deg,
                                     slope_deg, aspect_deg, options)  # fmt: skip
            rates[k] = fire.neighbour_rates(neighbourhood)
            ros[k], direction[k], lw[k] = fire.ros_max_mps, fire.direction_deg, fire.length_to_breadth
            bad = ~np.isfinite(rates[k]).all(axis=1)
            if bad.any():
                c = int(np.argmax(bad))
                raise InvalidInputError(
                    f"the weather at {entry.time_s:g} s (wind {entry.wind_speed_mps:g} m/s from "
                    f"{entry.wind_from_deg:g} deg) gives no finite spread on fuel {int(fuel_code[c])}, "
                    f"slope {float(slope_deg[c]):g} deg, aspect {float(aspect_deg[c]):g} deg"
                )
    return LandscapeRates(
        classes=classes,
        fuel_code=fuel_code,
        site_deg=site_deg,
        rates_mps=rates,
        head_fire=head_fire,
        distances_m=neighbour_distances_m(landscape.cell_size_m, neighbourhood),
        neighbourhood=neighbourhood,
    )
