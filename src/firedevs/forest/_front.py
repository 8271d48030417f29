"""The compiled inner loop of the ForestCellSpace atomic model: the burning front and its events.

Each cell sends to the K moves of the scenario's neighbourhood (8, 16 or 24, ``firedevs.fire.
Neighbourhood``): a move reaches a cell only when its end is inside the grid and none of the cells its
segment crosses is nonflammable (the move-path rule, ``spread.move_paths``); a move that does not is
treated as a move to outside the grid (it sends nothing, and counts as sent in ``messages_sent``).
The front is compiled once per K (``FRONTS``), K a constant in its loops.

Per cell the model keeps one slot, a float64 (or float32), beside the landscape's class index
(``rates.py``, the row of the cell's rates in the table of the weather in force): an ignited cell's
arrival time, >= 0; while unburned, NaN or minus the earliest message on its way (a claim, below);
``NONFLAMMABLE`` (-inf). There is no phase per cell: the fire only asks whether a cell is unburned or
nonflammable, which the slot says, and an ignited cell is burning while it is on the heap or the
smouldering list, Ash once it has left them (``CellSpaceState`` tells the maps).

The front is a 4-ary min-heap over burning cells, one entry per cell, keyed by the time of the
cell's next *useful* message: its earliest departure, after the current time, toward a neighbour
still unburned. Popping it ignites the unburned neighbours due then and re-keys the cell. Why a
heap over cells: with per-cell rates the messages toward one direction no longer leave in the
order their cells were ignited, so no fixed set of FIFO queues can be sorted (the eight queues of
the uniform model gave 6,234 wrong cells of 6,400 on an 80 x 80 patchwork); a heap is exact
whatever the rates, and one entry per cell (not per message) keeps it small and lets a cell's
K departures be recomputed from its class instead of stored. A calendar or radix queue pays
only with a known spread of delays, which a patchwork of fuels from grass to timber litter does
not have. Four children per node halve the depth of a binary heap; the four keys share a cache line.

Messages toward neighbours already burning, burnt or nonflammable are never events: such a
message changes nothing but the count of messages sent, which the maps show, and that count is
exact without the events: a burning cell has sent, at time t, the messages whose departure is at
or before t (``messages_sent``). A neighbour once ignited is never unburned again, so a skip
decided now stays right. A cell with no useful message left *smoulders*: it leaves the heap for an
unordered list, still burning, and turns to Ash at its last departure, which ``settle`` applies
when the time is known to have passed it (a map, the end, or a full list, which ``run_events``
settles at the time of the event it is about to run, and which grows only when settling leaves too
little of it free, ``list_too_full``); the model's end time
counts these transitions too (``end_time_s`` in ``cellspace.py``). So a cell costs fewer than K
heap events: 1.86 per ignition on a uniform landscape, 1.09 on the 53-fuel patchwork (1,000 x 1,000
cells, measured with the claims, docs/performance.md), where most events would otherwise find that
their target was ignited meanwhile by a faster neighbour and only re-key the cell.

Most of those are cut by *claims* (``_claim``), Dijkstra's tentative distances kept in the slot
an unburned cell has for its arrival time: a message is kept as useful only when no kept message
reaches its target earlier, and the earliest kept is written, negated, in the target's slot (NaN: none). A
message dropped so would have found its target burning (the earliest one, never dropped, lights it
first), so the fire is the same to the bit; a cell then leaves the heap as soon as its remaining
messages are all beaten. Measured (docs/performance.md): 1.5 times the ignitions per CPU second on
the 53-fuel patchwork, 1.26 times on the uniform fire, for no byte more. A weather change forgets
the claims (departures change) and claims anew; ``CellSpaceState.arrival`` reads NaN for every
cell not ignited. What claims cannot cut is a message beaten by one claimed later (a faster
neighbour ignited after it was keyed): that needs the heap entries of a newly ignited cell's
burning neighbours, a heap position per cell.

A departure is ``t_ref + distance / rate`` as in ``spread.py``, operation for operation: for a cell
ignited under the weather in force, ``t_ref`` is its ignition and ``distance / rate`` the class's
delay (the same float64 division); after a weather change (``change_rates``, spec eq. 5) ``t_ref``
is the change's time and each cell burning then keeps a row of the distances still to go per
direction (``aux_val``), or, for a message already gone, its departure (bit i set in ``aux_done``, an
unsigned integer of at least K bits). An entry is three 8-byte words: on the heap (key, ref, cell and
class), on the smouldering list (last departure, ref, cell and class), ``ref`` being the float64
``t_ref`` or the row kept at the last change (``_kept_row``). Entries carry their own float64 times,
so that storing arrival times in float32 rounds the output and never the fire.

At 10^8 cells an ignition costs twice its time at 4 x 10^6 (cache misses on the per-cell arrays and
the rates table): each event prefetches what the likely next one (the top's smallest child) reads.

Compiled without numba's runtime (``_nrt=False``): the front allocates nothing, and the runtime's
atomic reference counts on the arrays handed between the inlined helpers took half the time.
"""

from __future__ import annotations

import hashlib
from typing import Any, NamedTuple

import numpy as np

from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

from firedevs.errors import ModelError
from firedevs.fire import Neighbourhood, neighbour_offsets
from firedevs.forest.spread import move_paths

#: The slot of a nonflammable cell. An ignited cell's slot is its arrival time, >= 0 with the sign bit
#: clear; an unburned cell's is NaN, or minus its claim (``_claim``; -0.0 for a claim at 0 s).
NONFLAMMABLE = -np.inf

#: Status of a run: it stopped at the time limit, or the heap or the smouldering list must grow; (inside
#: ``_run_events``) the list must be settled.
DONE = 0
NEED_ROOM = 1
LIST_FULL = 2

#: counters[SIZE]: heap entries; [IGNITED]: cells ignited; [LARGEST]: most burning cells at once
#: (heap and smouldering); [SMOULDERING]: entries of the smouldering list; [EVENTS]: events run by the
#: last ``run_events``.
SIZE = 0
IGNITED = 1
LARGEST = 2
SMOULDERING = 3
EVENTS = 4
COUNTERS = 5
#: marks[ASH]: the latest time a smouldering cell turned to Ash (a transition of the model); [LAST_EVENT]:
#: the time of the last event ``run_events`` ran. (Two arrays, ints and floats, where there were three:
#: each numpy array costs ~110 bytes of header.)
ASH = 0
LAST_EVENT = 1
MARKS = 2

#: An entry's cell and class share one int64: cell | class << _CLASS_SHIFT (a grid has fewer than
#: 2^31 cells, a landscape fewer than 2^32 classes), so that running an entry reads no class index.
_CLASS_SHIFT = 31
_CELL_MASK = (1 << _CLASS_SHIFT) - 1
#: The most cells and site classes the packing allows (checked by ``cellspace.CellSpaceState``).
MAX_CELLS = 1 << _CLASS_SHIFT
MAX_CLASSES = 1 << 32


def _move_table(neighbourhood: Neighbourhood) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """The moves of ``neighbourhood`` as the front reads them: (d_row, d_col) of each move (arrays of
    K), the cells each move's segment crosses (``spread.move_paths``: P per move, P the most of any
    move, padded with (0, 0), the sender itself, which is burning whenever it sends and so never
    nonflammable; move i's are entries i P to (i + 1) P - 1 of two arrays of K P), and P."""
    offsets, paths = neighbour_offsets(neighbourhood), move_paths(neighbourhood)
    per_move = max(len(path) for path in paths)
    padded = [path + ((0, 0),) * (per_move - len(path)) for path in paths]
    cells = np.array([cell for path in padded for cell in path], dtype=np.int64).reshape(-1, 2)
    moves = np.array(offsets, dtype=np.int64)
    return moves[:, 0].copy(), moves[:, 1].copy(), cells[:, 0].copy(), cells[:, 1].copy(), per_move


# Module constants, which numba compiles into the front as constant data. Read from global arrays
# chosen by a constant K, the 8-neighbour loops are as fast as with the 8 moves written out; the moves
# passed in as tuples cost 10 %, as arrays 13 % (CPU time of the uniform 2,000 x 2,000 fire, measured
# side by side). One table per member of Neighbourhood: `_moves` and `_cells_per_path` know no other.
_D_ROW_8, _D_COL_8, _PATH_ROW_8, _PATH_COL_8, _PATH_8 = _move_table(Neighbourhood.MOORE_8)
_D_ROW_16, _D_COL_16, _PATH_ROW_16, _PATH_COL_16, _PATH_16 = _move_table(Neighbourhood.KNIGHT_16)
_D_ROW_24, _D_COL_24, _PATH_ROW_24, _PATH_COL_24, _PATH_24 = _move_table(Neighbourhood.SQUARE_24)
if sorted(int(n) for n in Neighbourhood) != [8, 16, 24]:
    raise ModelError(f"the front has move tables for 8, 16 and 24 moves, not for {list(Neighbourhood)}")

_JIT = {"cache": True, "_nrt": False}
_INLINE = {"cache": True, "inline": "always", "_nrt": False}


@intrinsic
def _prefetch(typingctx, array, index):
    """Ask the CPU to bring ``array[index]`` (C-contiguous) into its caches, for reading (LLVM's
    prefetch: a hint with no effect on any result; an index outside the array is allowed, since a
    prefetch never faults)."""

    def codegen(context, builder, signature, args):
        data = context.make_array(signature.args[0])(context, builder, args[0]).data
        pointer = builder.bitcast(builder.gep(data, [args[1]]), ir.IntType(8).as_pointer())
        i32 = ir.IntType(32)
        function = cgutils.get_or_insert_function(
            builder.module, ir.FunctionType(ir.VoidType(), [pointer.type, i32, i32, i32]), "llvm.prefetch.p0")
        builder.call(function, [pointer, i32(0), i32(3), i32(1)])
        return context.get_dummy_value()

    return types.void(array, types.intp), codegen


@njit(**_INLINE)
def _ignited(slot):
    """Whether a cell whose slot holds ``slot`` has been ignited (burning or Ash): an arrival time, >= 0
    with the sign bit clear (-0.0 is a claim at 0 s)."""
    return slot > 0.0 or (slot == 0.0 and not np.signbit(slot))


@njit(**_INLINE)
def _unburned(slot):
    """Whether a cell whose slot holds ``slot`` is unburned (NaN, or a claim: negative, or -0.0)."""
    return not _ignited(slot) and slot != NONFLAMMABLE


@njit(**_JIT)
def arrival_times(slots, arrival):
    """``arrival`` (of the slots' dtype): the cells' arrival times, NaN where not ignited."""
    for j in range(slots.shape[0]):
        arrival[j] = slots[j] if _ignited(slots[j]) else np.nan


@njit(**_JIT)
def settled_phases(slots, phases, unburned, nonflammable, ignited):
    """``phases`` (uint8): per cell ``unburned``, ``nonflammable`` or ``ignited`` (burning or Ash) as its
    slot says, in one pass; the caller then writes the burning cells' own phases (``messages_sent``)."""
    for j in range(slots.shape[0]):
        slot = slots[j]
        phases[j] = ignited if _ignited(slot) else (nonflammable if slot == NONFLAMMABLE else unburned)


@njit(**_INLINE)
def _departure(i, k, ref, tables):
    """When the message of a cell of class ``k`` toward direction ``i`` leaves (spec eqs. 4 and 5), the
    cell's entry holding ``ref`` (see ``_kept_row``)."""
    distances, rates, aux_val, aux_done, t_change = tables
    rate = rates[k, i]
    if ref >= 0.0:
        # The delay d_i / R_i (spec eq. 4) divided here rather than read from a table of the
        # quotients: the same float64 division, 64 bytes per site class fewer, no slower (measured).
        return ref + distances[i] / rate if rate > 0.0 else np.inf
    aux = _kept_row(ref)
    if aux_done[aux] >> i & 1:
        return aux_val[aux, i]
    return t_change + aux_val[aux, i] / rate if rate > 0.0 else np.inf


@njit(**_INLINE)
def _kept_row(ref):
    """The row of the kept distances of an entry whose ``ref`` is negative, -1 - row. An entry's ``ref``
    is either its cell's t_ref, a time >= 0 (``CellSpaceState.ignite`` checks the igniter's; the front's
    own are departures, later than their sender's), or, for a cell
    burning at the last weather change, whose t_ref is that change's time, -1 - its row there: one
    float64 for both (exact for any row below 2^53), so that an entry holds no separate row."""
    return np.int64(-1.0 - ref)


@njit(**_INLINE)
def _kept_ref(row):
    """The ``ref`` of an entry kept at row ``row`` of a weather change (``_kept_row``)."""
    return -1.0 - row


@njit(**_INLINE)
def _moves(n_moves):
    """The arrays of ``_move_table`` for the neighbourhood of ``n_moves`` moves (a constant where compiled)."""
    if n_moves == 8:
        return _D_ROW_8, _D_COL_8, _PATH_ROW_8, _PATH_COL_8
    if n_moves == 16:
        return _D_ROW_16, _D_COL_16, _PATH_ROW_16, _PATH_COL_16
    return _D_ROW_24, _D_COL_24, _PATH_ROW_24, _PATH_COL_24


@njit(**_INLINE)
def _cells_per_path(n_moves):
    """P of ``_move_table``, apart from the arrays so that it folds to a constant where compiled (read
    from the same tuple as the arrays it did not, and without ``_open_target``'s early return for P = 0
    the empty loop was not removed either: each cost the 8-neighbour loops 5 to 6 %, measured)."""
    if n_moves == 8:
        return _PATH_8
    if n_moves == 16:
        return _PATH_16
    return _PATH_24


@njit(**_INLINE)
def _open_target(row, col, i, rows, cols, n_moves, slots):
    """The cell that move ``i`` from (row, col) lands on, or -1 when the move is closed: its end outside
    the grid, or a nonflammable cell among those its segment crosses (the move-path rule,
    ``spread.move_paths``). The one place every loop over a cell's moves asks it."""
    d_row, d_col, path_row, path_col = _moves(n_moves)
    r = row + d_row[i]
    c = col + d_col[i]
    if not (0 <= r < rows and 0 <= c < cols):
        return -1
    per_move = _cells_per_path(n_moves)
    if per_move == 0:  # the 8 neighbours: this returns before any loop is compiled
        return r * cols + c
    for p in range(i * per_move, (i + 1) * per_move):
        if slots[(row + path_row[p]) * cols + col + path_col[p]] == NONFLAMMABLE:
            return -1
    return r * cols + c


@njit(**_INLINE)
def _claim(neighbour, dep, slots):
    """Whether a message reaching the unburned ``neighbour`` at ``dep`` (finite, >= 0) may still ignite
    it, that is whether no message kept so far reaches it earlier; if so, it is kept, and the earliest
    kept is recorded, negated, in the neighbour's slot (NaN: none), rounded up when the slot is float32.
    Exact: a message is dropped only when a kept one arrives strictly earlier, and the earliest kept
    one is never dropped (its departure is not above the recorded time), so it ignites the neighbour."""
    known = -slots[neighbour]
    if dep > known:  # False when known is NaN
        return False
    if not dep >= known:
        slots[neighbour] = -dep  # -0.0 for a claim at 0 s: still unburned (``_unburned``)
        if -slots[neighbour] < dep:
            # float32 rounded it down (a dropped message must arrive later than the record): dep times
            # 1 + 2^-23 is at least the next float32 above dep, whose ulp is at most dep 2^-23 for a
            # normal float32 (dep >= 2^-126 s, far below any delay), so it rounds to a float32 >= dep.
            # (np.nextafter would step in float64 and round back.)
            slots[neighbour] = -(dep * (1.0 + 2.0**-23))
        if slots[neighbour] == NONFLAMMABLE:
            # Beyond float32's range (3.4e38 s) the claim would read as nonflammable: record none (a
            # claim only ever drops messages, so recording none keeps the fire exact).
            slots[neighbour] = np.nan
    return True


@njit(**_INLINE)
def _next(cell, k, ref, t, rows, cols, n_moves, tables, slots):
    """(earliest departure at or after ``t`` toward an unburned neighbour (inf if none), last departure
    of all (-inf if the cell has no open move)) of ``cell``, of class ``k``."""
    row = cell // cols
    col = cell - row * cols
    useful = np.inf
    last = -np.inf
    for i in range(n_moves):
        neighbour = _open_target(row, col, i, rows, cols, n_moves, slots)
        if neighbour >= 0:
            dep = _departure(i, k, ref, tables)
            if dep > last:
                last = dep
            if (dep >= t and dep < np.inf and _unburned(slots[neighbour])
                    and _claim(neighbour, dep, slots) and dep < useful):  # fmt: skip
                useful = dep
    return useful, last


@njit(**_INLINE)
def _sift_up(pos, heap):
    h_key, h_ref, h_cell = heap
    key, ref, cell = h_key[pos], h_ref[pos], h_cell[pos]
    while pos > 0:
        parent = (pos - 1) >> 2
        if h_key[parent] <= key:
            break
        h_key[pos], h_ref[pos], h_cell[pos] = h_key[parent], h_ref[parent], h_cell[parent]
        pos = parent
    h_key[pos], h_ref[pos], h_cell[pos] = key, ref, cell


@njit(**_INLINE)
def _sift_down(pos, size, heap):
    h_key, h_ref, h_cell = heap
    key, ref, cell = h_key[pos], h_ref[pos], h_cell[pos]
    while True:
        first = 4 * pos + 1
        if first >= size:
            break
        child = first
        best = h_key[first]
        for other in range(first + 1, min(first + 4, size)):
            if h_key[other] < best:
                best = h_key[other]
                child = other
        if best >= key:
            break
        h_key[pos], h_ref[pos], h_cell[pos] = best, h_ref[child], h_cell[child]
        pos = child
    h_key[pos], h_ref[pos], h_cell[pos] = key, ref, cell


@njit(**_INLINE)
def _count_burning(counters):
    burning = counters[SIZE] + counters[SMOULDERING]
    if burning > counters[LARGEST]:
        counters[LARGEST] = burning


@njit(**_INLINE)
def _place(cell, k, ref, useful, last, t, heap, smoulder, counters):
    """A cell not on the heap goes where its next event says: the heap, the smouldering list, or
    neither (Ash: every message gone, or a cell with no open move)."""
    packed = cell | np.int64(k) << _CLASS_SHIFT
    if useful < np.inf:
        size = counters[SIZE]
        heap[0][size], heap[1][size], heap[2][size] = useful, ref, packed
        _sift_up(size, heap)
        counters[SIZE] = size + 1
    elif last > t:
        n = counters[SMOULDERING]
        smoulder[0][n], smoulder[1][n], smoulder[2][n] = last, ref, packed
        counters[SMOULDERING] = n + 1
    _count_burning(counters)


@njit(**_INLINE)
def ignite(cell, t, rows, cols, n_moves, slots, classes, tables, heap, smoulder, counters):
    """Ignite ``cell`` at ``t`` (>= 0) if it is unburned (the heap and the list must have room for one entry)."""
    if not _unburned(slots[cell]):
        return
    t = t + 0.0  # an ignition at -0.0 would read as a claim (``_unburned``), and its ref as a kept row
    slots[cell] = t
    counters[IGNITED] += 1
    k = classes[cell]
    useful, last = _next(cell, k, t, t, rows, cols, n_moves, tables, slots)
    _place(cell, k, t, useful, last, t, heap, smoulder, counters)


@njit(**_INLINE)
def _run_events(t_limit, at_least_one, rows, cols, n_moves, slots, classes, tables, heap, smoulder,
               counters, marks):  # fmt: skip
    """Run every event before ``t_limit`` (and, with ``at_least_one``, the next one whatever its
    time). ``counters[EVENTS]`` and ``marks[LAST_EVENT]`` get the events run and the time of the last.
    Returns DONE, or NEED_ROOM when the heap or the smouldering list, settled, is too full
    (``list_too_full``). The list is settled here, at the time of the event about to run, outside the
    loop over events (``_run_until_full``), whose code stays free of calls: a return to the caller per
    settle would cost more than the settle itself while the list is short."""
    events = 0
    last_event = -np.inf
    while True:
        status = _run_until_full(t_limit, at_least_one and events == 0, rows, cols, n_moves, slots, classes,
                                 tables, heap, smoulder, counters, marks)  # fmt: skip
        if counters[EVENTS]:
            events += counters[EVENTS]
            last_event = marks[LAST_EVENT]
        if status != LIST_FULL:
            break
        settle(heap[0][0], smoulder, counters, marks)
        if _list_too_full(counters[SMOULDERING], n_moves, smoulder[0].shape[0]):
            status = NEED_ROOM
            break
    counters[EVENTS] = events
    marks[LAST_EVENT] = last_event
    return status


@njit(**_INLINE)
def _run_until_full(t_limit, at_least_one, rows, cols, n_moves, slots, classes, tables, heap, smoulder,
                    counters, marks):  # fmt: skip
    """``_run_events`` until the heap (NEED_ROOM) or the smouldering list (LIST_FULL) may overflow."""
    h_key, h_ref, h_cell = heap
    heap_capacity = h_key.shape[0]
    smoulder_capacity = smoulder[0].shape[0]
    # An event ignites at most one cell per move (each an entry of the heap or the list), and its
    # own cell may join the list.
    room = n_moves
    sent = 0
    last_event = -np.inf
    while counters[SIZE] > 0:
        t = h_key[0]
        if t >= t_limit and not (at_least_one and sent == 0):
            break
        if counters[SIZE] + room > heap_capacity:
            counters[EVENTS] = sent
            marks[LAST_EVENT] = last_event
            return NEED_ROOM
        if counters[SMOULDERING] + room + 1 > smoulder_capacity:
            counters[EVENTS] = sent
            marks[LAST_EVENT] = last_event
            return LIST_FULL
        packed, ref = h_cell[0], h_ref[0]
        cell = packed & _CELL_MASK
        k = packed >> _CLASS_SHIFT
        # The smallest child of the top is likely the next event: fetch what it will read while this
        # one runs (its neighbours' slots, its rates row).
        size = counters[SIZE]
        if size > 1:
            child = 1
            for other in range(2, min(5, size)):
                if h_key[other] < h_key[child]:
                    child = other
            ahead = h_cell[child] & _CELL_MASK
            for d in (-cols, 0, cols):
                _prefetch(slots, ahead + d)
            _prefetch(tables[1], (h_cell[child] >> _CLASS_SHIFT) * n_moves)
        row = cell // cols
        col = cell - row * cols
        # One pass: send the messages due at t, and find the next useful one (as _next, but strictly after t).
        # Igniting a neighbour changes no other direction's neighbour.
        useful = np.inf
        last = -np.inf
        for i in range(n_moves):
            neighbour = _open_target(row, col, i, rows, cols, n_moves, slots)
            if neighbour >= 0:
                dep = _departure(i, k, ref, tables)
                if dep > last:
                    last = dep
                if _unburned(slots[neighbour]):
                    if dep == t:
                        # New entries have keys >= t: the cell being run stays at the top.
                        ignite(neighbour, t, rows, cols, n_moves, slots, classes, tables, heap, smoulder,
                               counters)  # fmt: skip
                    elif t < dep < np.inf and _claim(neighbour, dep, slots) and dep < useful:
                        useful = dep
        if useful < np.inf:
            h_key[0] = useful
            _sift_down(0, counters[SIZE], heap)
        else:
            size = counters[SIZE] - 1
            h_key[0], h_ref[0], h_cell[0] = h_key[size], h_ref[size], h_cell[size]
            counters[SIZE] = size
            _sift_down(0, size, heap)
            _place(cell, k, ref, useful, last, t, heap, smoulder, counters)
        sent += 1
        last_event = t
    counters[EVENTS] = sent
    marks[LAST_EVENT] = last_event
    return DONE


#: The smouldering list, once settled, must have 1/LIST_SLACK of its capacity free (beyond an event's
#: entries), or it is grown: settling reads every entry, so this bounds its cost to LIST_SLACK reads per
#: entry added, and the list's unused capacity to 1/LIST_SLACK of it after the settle that grows it. A
#: short list (below SHORT_LIST entries, 96 KB) is kept 1/SHORT_LIST_SLACK free instead: its unused
#: capacity is then a visible share of a small grid's bytes (paper-60: 0.2 B/cell between 1/5 and 1/8),
#: and settling it costs microseconds either way; a long one 1/5 free, which on the 9 x 10^6-cell
#: patchwork cost 2 to 4 % less CPU time than 1/8 (side by side, docs/performance.md).
LIST_SLACK = 5
SHORT_LIST = 4096
SHORT_LIST_SLACK = 8


def list_too_full(count: int, room: int, capacity: int) -> bool:
    """Whether a settled smouldering list of ``count`` entries in ``capacity`` must grow before an event
    that may add ``room`` + 1 entries (plain Python, for the caller; compiled as ``_list_too_full``)."""
    slack = SHORT_LIST_SLACK if capacity < SHORT_LIST else LIST_SLACK
    return slack * (count + room + 1) > (slack - 1) * capacity


_list_too_full = njit(**_INLINE)(list_too_full)


@njit(**_JIT)
def settle(t, smoulder, counters, marks):
    """Smouldering cells whose last message has left by ``t`` turn to Ash, that is leave the list;
    ``marks[ASH]`` keeps the latest such time (a transition of the model)."""
    s_last, s_ref, s_cell = smoulder
    n = counters[SMOULDERING]
    j = 0
    while j < n:
        if s_last[j] <= t and s_last[j] < np.inf:  # a message that never leaves keeps its cell burning
            if s_last[j] > marks[ASH]:
                marks[ASH] = s_last[j]
            n -= 1
            s_last[j], s_ref[j], s_cell[j] = s_last[n], s_ref[n], s_cell[n]
        else:
            j += 1
    counters[SMOULDERING] = n


@njit(**_INLINE)
def _keep_distances(e, t_change, packed, ref, distances, rows, cols, n_moves, slots, old_tables, new_val,
                    new_done):  # fmt: skip
    """Row ``e`` of the new distances of an entry at a weather change (spec eq. 5)."""
    old_rates, old_val = old_tables[1], old_tables[2]
    cell = packed & _CELL_MASK
    k = packed >> _CLASS_SHIFT
    row = cell // cols
    col = cell - row * cols
    t_ref = ref if ref >= 0.0 else old_tables[4]
    done = 0
    for i in range(n_moves):
        if _open_target(row, col, i, rows, cols, n_moves, slots) >= 0:
            dep = _departure(i, k, ref, old_tables)
            if dep <= t_change:  # gone at or before the change (the modular cell sends it first)
                done |= 1 << i
                new_val[e, i] = dep
            else:
                dist = distances[i] if ref >= 0.0 else old_val[_kept_row(ref), i]
                left = dist - old_rates[k, i] * (t_change - t_ref)
                new_val[e, i] = left if left > 0.0 else 0.0
    new_done[e] = done


@njit(**_INLINE)
def _change_rates(t_change, distances, old_tables, new_tables, rows, cols, n_moves, slots, heap, smoulder, cells,
                  counters, marks):  # fmt: skip
    """A weather change at ``t_change`` (``new_tables[4]``): each message not yet gone keeps the distance
    still to go (spec eq. 5) and goes on at the new rate. Every burning cell (heap and smouldering list,
    whose cells ``cells`` has room for, and each array room for all of them) gets row e of the new
    tables' distances and is placed anew in the same arrays: every entry is read before any is placed."""
    new_val, new_done = new_tables[2], new_tables[3]
    e = 0
    for j in range(counters[SIZE]):
        _keep_distances(e, t_change, heap[2][j], heap[1][j], distances, rows, cols, n_moves, slots, old_tables,
                        new_val, new_done)  # fmt: skip
        cells[e] = heap[2][j]
        e += 1
    for j in range(counters[SMOULDERING]):
        _keep_distances(e, t_change, smoulder[2][j], smoulder[1][j], distances, rows, cols, n_moves, slots,
                        old_tables, new_val, new_done)  # fmt: skip
        cells[e] = smoulder[2][j]
        e += 1
    counters[SIZE] = 0
    counters[SMOULDERING] = 0
    # The earliest messages recorded in unburned cells (``_claim``) were those of the old rates: forget
    # them (every such cell neighbours a burning one) before the new departures are claimed.
    d_row, d_col, _, _ = _moves(n_moves)
    for j in range(e):
        cell = cells[j] & _CELL_MASK
        row = cell // cols
        col = cell - row * cols
        for i in range(n_moves):
            r = row + d_row[i]
            c = col + d_col[i]
            if 0 <= r < rows and 0 <= c < cols and _unburned(slots[r * cols + c]):
                slots[r * cols + c] = np.nan
    for j in range(e):
        cell = cells[j] & _CELL_MASK
        k = cells[j] >> _CLASS_SHIFT
        ref = _kept_ref(j)
        useful, last = _next(cell, k, ref, t_change, rows, cols, n_moves, new_tables, slots)
        if useful == np.inf and last <= t_change and last > marks[ASH]:
            marks[ASH] = last  # its last message left at the change: Ash then
        _place(cell, k, ref, useful, last, t_change, heap, smoulder, counters)


@njit(**_INLINE)
def _sent_by(t, rows, cols, n_moves, slots, tables, s_ref, s_cell, count, out_cells, out_sent, e, latest):
    for j in range(count):
        ref, packed = s_ref[j], s_cell[j]
        cell = packed & _CELL_MASK
        k = packed >> _CLASS_SHIFT
        row = cell // cols
        col = cell - row * cols
        sent = 0
        for i in range(n_moves):
            if _open_target(row, col, i, rows, cols, n_moves, slots) < 0:
                sent += 1
            else:
                dep = _departure(i, k, ref, tables)
                if dep <= t and dep < np.inf:  # a message that never leaves is not sent, even at t = inf
                    sent += 1
                    if dep > latest:
                        latest = dep
        out_cells[e] = cell
        out_sent[e] = sent
        e += 1
    return e, latest


@njit(**_INLINE)
def _messages_sent(t, rows, cols, n_moves, slots, tables, heap, smoulder, counters, out_cells, out_sent):
    """For each burning cell (heap, then smouldering list), how many of its K messages have left by
    ``t``, a message to outside the grid or along a closed move counting as sent (as in the modular
    form). Returns the time the last of them left (-inf if none): the skipped messages are
    transitions of the modular form too."""
    e, latest = _sent_by(t, rows, cols, n_moves, slots, tables, heap[1], heap[2], counters[SIZE], out_cells,
                         out_sent, 0, -np.inf)  # fmt: skip
    e, latest = _sent_by(t, rows, cols, n_moves, slots, tables, smoulder[1], smoulder[2], counters[SMOULDERING],
                         out_cells, out_sent, e, latest)  # fmt: skip
    return latest


class Front(NamedTuple):
    """The front's entry points compiled for one neighbourhood (its count of moves a constant in them)."""

    ignite_cell: Any
    run_events: Any
    change_rates: Any
    messages_sent: Any


def _tables_fingerprint(n_moves: int) -> int:
    """A 60-bit digest of the move tables of ``n_moves`` moves (``_move_table``)."""
    d_row, d_col, path_row, path_col, per_move = _move_table(Neighbourhood(n_moves))
    digest = hashlib.sha256(b"".join(a.tobytes() for a in (d_row, d_col, path_row, path_col)) + bytes([per_move]))
    return int.from_bytes(digest.digest()[:8], "little") >> 4


def _compiled(n_moves: int) -> Front:
    """The entry points for ``n_moves`` moves: wrappers whose ``n_moves`` is a constant, so that numba
    compiles one version of the loops per neighbourhood (and caches each: the closure's value is part
    of the cache's key).

    The move tables are module globals computed from other modules (``fire.neighbour_offsets``,
    ``spread.move_paths``), which numba freezes into the code it caches on disk, keyed on this file
    only: each wrapper also closes over the tables' fingerprint, so that changed tables make a new
    cache key and a fresh compilation instead of a stale front beside an up-to-date coupled form."""
    fingerprint = _tables_fingerprint(n_moves)

    @njit(**_JIT)
    def ignite_cell(cell, t, rows, cols, slots, classes, tables, heap, smoulder, counters):
        fingerprint  # noqa: B018 - a free variable: part of numba's cache key (see above)
        ignite(cell, t, rows, cols, n_moves, slots, classes, tables, heap, smoulder, counters)

    @njit(**_JIT)
    def run_events(t_limit, at_least_one, rows, cols, slots, classes, tables, heap, smoulder, counters, marks):
        fingerprint  # noqa: B018
        return _run_events(t_limit, at_least_one, rows, cols, n_moves, slots, classes, tables, heap,
                           smoulder, counters, marks)  # fmt: skip

    @njit(**_JIT)
    def change_rates(t_change, distances, old_tables, new_tables, rows, cols, slots, heap, smoulder, cells, counters,
                     marks):  # fmt: skip
        fingerprint  # noqa: B018
        _change_rates(t_change, distances, old_tables, new_tables, rows, cols, n_moves, slots, heap, smoulder, cells,
                      counters, marks)  # fmt: skip

    @njit(**_JIT)
    def messages_sent(t, rows, cols, slots, tables, heap, smoulder, counters, out_cells, out_sent):
        fingerprint  # noqa: B018
        return _messages_sent(t, rows, cols, n_moves, slots, tables, heap, smoulder, counters, out_cells, out_sent)

    return Front(ignite_cell, run_events, change_rates, messages_sent)


#: The compiled front of each neighbourhood, by its count of moves.
FRONTS = {int(neighbourhood): _compiled(int(neighbourhood)) for neighbourhood in Neighbourhood}
