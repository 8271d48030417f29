"""The compiled inner loop of the ForestCellSpace atomic model: the burning front and its events.

Per cell the model keeps its arrival time (float64, or float32) and one byte of phase
(``UNBURNED``, ``NONFLAMMABLE``, ``BURNING``, ``ASH``), beside the landscape's class index
(``rates.py``), which gives the row of the cell's rates and delays in the tables of the weather in
force.

The front is a binary min-heap over the burning cells, one entry per cell, keyed by the time of
the cell's next event. Why a heap over cells: with per-cell rates the messages toward one
direction no longer leave in the order their cells were ignited, so no fixed set of FIFO queues
can be sorted (the eight queues of the uniform model gave 6,234 wrong cells of 6,400 on an
80 x 80 patchwork); a heap is exact whatever the rates, and one entry per cell (not per message)
keeps it small and lets a cell's eight departures be recomputed from its class instead of stored.
A calendar or radix queue would pay only with a known spread of delays, which a patchwork of
fuels from grass to timber litter does not have.

A cell's event is one of:

* a *useful* message: the earliest departure, after the current time, toward a neighbour still
  unburned; its neighbours reached at that time are ignited;
* its *last* message, when no useful one is left: the cell turns to Ash.

Messages toward neighbours already burning, burnt or nonflammable are skipped: such a message
changes nothing but the count of messages sent, which the maps show, and that count is exact
without the events: a burning cell has sent, at time t, the messages whose departure is at or
before t (``messages_sent``). A neighbour once ignited is never unburned again, so a skip decided
now stays right. The cell stays on the heap until its last departure, so the time it turns to
Ash, and the model's end time, are those of the modular form.

A departure is ``t_ref + distance / rate`` as in ``spread.py``, operation for operation: for a cell
ignited under the weather in force, ``t_ref`` is its ignition and ``distance / rate`` the class's
delay (the same float64 division); after a weather change (``change_rates``, spec eq. 5) each
entry keeps, per direction, the distance still to go at the change (``aux_val``), or, for a
message already gone, its departure (bit set in ``aux_done``). Entries carry their own float64
``t_ref``, so that storing arrival times in float32 rounds the output and never the fire.
"""

from __future__ import annotations

import numpy as np
from numba import njit

UNBURNED = 0
NONFLAMMABLE = 1
BURNING = 2
ASH = 3

#: Status of a run: it stopped at the time limit, or the heap must grow before it can go on.
DONE = 0
NEED_ROOM = 1

#: counters[SIZE]: entries on the heap; [IGNITED]: cells ignited; [LARGEST]: largest heap size so far.
SIZE = 0
IGNITED = 1
LARGEST = 2

_D_ROW = np.array([-1, -1, 0, 1, 1, 1, 0, -1], dtype=np.int64)
_D_COL = np.array([0, 1, 1, 1, 0, -1, -1, -1], dtype=np.int64)


@njit(cache=True, inline="always")
def _departure(i, k, t_ref, aux, delays, rates, aux_val, aux_done):
    """When the message of a cell of class ``k`` toward direction ``i`` leaves (spec eqs. 4 and 5)."""
    if aux < 0:
        return t_ref + delays[k, i]
    if aux_done[aux] >> i & 1:
        return aux_val[aux, i]
    rate = rates[k, i]
    return t_ref + aux_val[aux, i] / rate if rate > 0.0 else np.inf


@njit(cache=True, inline="always")
def _next_key(cell, t_ref, aux, t, strict, rows, cols, phase, classes, delays, rates, aux_val, aux_done):
    """Time of the cell's next event after ``t`` (at or after, unless ``strict``): its earliest
    departure toward an unburned neighbour, else its last departure; -inf if it has none left."""
    row = cell // cols
    col = cell - row * cols
    k = classes[cell]
    best = np.inf
    last = -np.inf
    for i in range(8):
        r = row + _D_ROW[i]
        c = col + _D_COL[i]
        if 0 <= r < rows and 0 <= c < cols:
            dep = _departure(i, k, t_ref, aux, delays, rates, aux_val, aux_done)
            if dep > last:
                last = dep
            if dep < best and (dep > t or (not strict and dep == t)) and phase[r * cols + c] == UNBURNED:
                best = dep
    if best < np.inf:
        return best
    if last > t or (not strict and last == t):
        return last
    return -np.inf


@njit(cache=True, inline="always")
def _sift_up(pos, h_key, h_tref, h_cell, h_aux):
    key, tref, cell, aux = h_key[pos], h_tref[pos], h_cell[pos], h_aux[pos]
    while pos > 0:
        parent = (pos - 1) >> 1
        if h_key[parent] <= key:
            break
        h_key[pos], h_tref[pos], h_cell[pos], h_aux[pos] = h_key[parent], h_tref[parent], h_cell[parent], h_aux[parent]
        pos = parent
    h_key[pos], h_tref[pos], h_cell[pos], h_aux[pos] = key, tref, cell, aux


@njit(cache=True, inline="always")
def _sift_down(pos, size, h_key, h_tref, h_cell, h_aux):
    key, tref, cell, aux = h_key[pos], h_tref[pos], h_cell[pos], h_aux[pos]
    while True:
        child = 2 * pos + 1
        if child >= size:
            break
        if child + 1 < size and h_key[child + 1] < h_key[child]:
            child += 1
        if h_key[child] >= key:
            break
        h_key[pos], h_tref[pos], h_cell[pos], h_aux[pos] = h_key[child], h_tref[child], h_cell[child], h_aux[child]
        pos = child
    h_key[pos], h_tref[pos], h_cell[pos], h_aux[pos] = key, tref, cell, aux


@njit(cache=True)
def heapify(size, h_key, h_tref, h_cell, h_aux):
    for pos in range(size // 2 - 1, -1, -1):
        _sift_down(pos, size, h_key, h_tref, h_cell, h_aux)


@njit(cache=True, inline="always")
def ignite(cell, t, rows, cols, arrival, phase, classes, delays, rates, aux_val, aux_done,
           h_key, h_tref, h_cell, h_aux, counters):  # fmt: skip
    """Ignite ``cell`` at ``t`` if it is unburned (the heap must have room for one entry)."""
    if phase[cell] != UNBURNED:
        return
    arrival[cell] = t
    counters[IGNITED] += 1
    phase[cell] = BURNING
    key = _next_key(cell, t, -1, t, False, rows, cols, phase, classes, delays, rates, aux_val, aux_done)
    if key == -np.inf:
        phase[cell] = ASH  # a cell with no neighbour has nothing to send
        return
    size = counters[SIZE]
    h_key[size], h_tref[size], h_cell[size], h_aux[size] = key, t, cell, -1
    _sift_up(size, h_key, h_tref, h_cell, h_aux)
    counters[SIZE] = size + 1
    if size + 1 > counters[LARGEST]:
        counters[LARGEST] = size + 1


@njit(cache=True)
def run_events(t_limit, at_least_one, rows, cols, arrival, phase, classes, delays, rates, aux_val, aux_done,
               h_key, h_tref, h_cell, h_aux, counters, result):  # fmt: skip
    """Run every event before ``t_limit`` (and, with ``at_least_one``, the next one whatever its
    time). ``result`` gets [events run, time of the last]. Returns DONE, or NEED_ROOM when the
    heap might overflow."""
    capacity = h_key.shape[0]
    sent = 0
    last = -np.inf
    while counters[SIZE] > 0:
        t = h_key[0]
        if t == np.inf or (t >= t_limit and not (at_least_one and sent == 0)):
            break
        if counters[SIZE] + 8 > capacity:
            result[0] = sent
            result[1] = last
            return NEED_ROOM
        cell, t_ref, aux = h_cell[0], h_tref[0], h_aux[0]
        row = cell // cols
        col = cell - row * cols
        k = classes[cell]
        for i in range(8):
            r = row + _D_ROW[i]
            c = col + _D_COL[i]
            if 0 <= r < rows and 0 <= c < cols:
                neighbour = r * cols + c
                if phase[neighbour] == UNBURNED and _departure(i, k, t_ref, aux, delays, rates, aux_val,
                                                               aux_done) == t:  # fmt: skip
                    # New entries have keys >= t: the cell being run stays at the top.
                    ignite(neighbour, t, rows, cols, arrival, phase, classes, delays, rates, aux_val, aux_done,
                           h_key, h_tref, h_cell, h_aux, counters)  # fmt: skip
        key = _next_key(cell, t_ref, aux, t, True, rows, cols, phase, classes, delays, rates, aux_val, aux_done)
        size = counters[SIZE]
        if key == -np.inf:
            phase[cell] = ASH
            size -= 1
            h_key[0], h_tref[0], h_cell[0], h_aux[0] = h_key[size], h_tref[size], h_cell[size], h_aux[size]
            counters[SIZE] = size
        else:
            h_key[0] = key
        _sift_down(0, size, h_key, h_tref, h_cell, h_aux)
        sent += 1
        last = t
    result[0] = sent
    result[1] = last
    return DONE


@njit(cache=True)
def change_rates(t_change, distances, old_delays, old_rates, old_val, old_done, new_delays, new_rates, new_val,
                 new_done, rows, cols, phase, classes, h_key, h_tref, h_cell, h_aux, size):  # fmt: skip
    """A weather change at ``t_change``: each message not yet gone keeps the distance still to go
    (spec eq. 5) and goes on at the new rate. Entry e's distances go to row e of ``new_val``."""
    for e in range(size):
        cell, t_ref, aux = h_cell[e], h_tref[e], h_aux[e]
        row = cell // cols
        col = cell - row * cols
        k = classes[cell]
        done = 0
        for i in range(8):
            r = row + _D_ROW[i]
            c = col + _D_COL[i]
            if 0 <= r < rows and 0 <= c < cols:
                dep = _departure(i, k, t_ref, aux, old_delays, old_rates, old_val, old_done)
                if dep <= t_change:  # gone at or before the change (the modular cell sends it first)
                    done |= 1 << i
                    new_val[e, i] = dep
                else:
                    dist = distances[i] if aux < 0 else old_val[aux, i]
                    left = dist - old_rates[k, i] * (t_change - t_ref)
                    new_val[e, i] = left if left > 0.0 else 0.0
        new_done[e] = done
        h_aux[e] = e
        h_tref[e] = t_change
    for e in range(size):
        key = _next_key(h_cell[e], t_change, e, t_change, False, rows, cols, phase, classes, new_delays, new_rates,
                        new_val, new_done)  # fmt: skip
        h_key[e] = key if key != -np.inf else t_change  # nothing left to send: Ash at the change
    heapify(size, h_key, h_tref, h_cell, h_aux)


@njit(cache=True)
def messages_sent(t, rows, cols, classes, delays, rates, aux_val, aux_done, h_tref, h_cell, h_aux, size,
                  out_cells, out_sent):  # fmt: skip
    """For each burning cell (heap entry), how many of its 8 messages have left by ``t``, a message
    to outside the grid counting as sent (as in the modular form). Returns the time the last of
    them left (-inf if none): the skipped messages are transitions of the modular form too."""
    latest = -np.inf
    for e in range(size):
        cell, t_ref, aux = h_cell[e], h_tref[e], h_aux[e]
        row = cell // cols
        col = cell - row * cols
        k = classes[cell]
        sent = 0
        for i in range(8):
            r = row + _D_ROW[i]
            c = col + _D_COL[i]
            if not (0 <= r < rows and 0 <= c < cols):
                sent += 1
            else:
                dep = _departure(i, k, t_ref, aux, delays, rates, aux_val, aux_done)
                if dep <= t and dep < np.inf:  # a message that never leaves is not sent, even at t = inf
                    sent += 1
                    if dep > latest:
                        latest = dep
        out_cells[e] = cell
        out_sent[e] = sent
    return latest
