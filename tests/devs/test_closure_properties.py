"""Closure under coupling on random models: the closed form against the hierarchical simulation.

The oracle is the simulator running the hierarchy itself (another code path: the simulator's own
routes, heap and bags, not the closure's). Random models are nested coupled models of rule-driven
atomics (``RuleAtomic``) with random EIC, IC (feedback loops included) and EOC, random non-dyadic
time advances, random start times and random injected inputs.

Bounded by construction: every atomic has a budget of internal events (``RuleSpec.budget``) that
external input never refills, so a run has at most ``sum(budgets)`` internal events and at most
``sum(budgets) + len(inputs)`` steps, whatever Hypothesis draws (``simulate`` runs with that step
limit plus one and asserts the limit was not reached, so a wrong closure fails rather than hangs).

Properties, and the wrong changes of ``closure.py`` each one catches. Each change marked [checked]
was applied to a copy of closure.py, the tests run, seen to fail, and the change reverted.

1. ``test_closed_form_agrees_with_hierarchical_simulation`` (floats, start times from 0 to 1e4):
   outputs as multisets at equal times (one ulp of the time apart counts as equal, see the closure
   module on rounding), states, and transition counts agree; and exactly when the closed model
   reports no inexact event. Catches:
   - components' elapsed times taken on the closed model's own clock from 0, not the simulator's
     (``_anchor`` keeping ``time_last = 0``) [checked];
   - no anchoring at all: component times on a clock from 0 (``_anchor(s, 0)``) [checked];
   - dropping confluent transitions (an imminent component with input takes ``delta_int``, its
     input lost) [checked];
   - routing EIC input only to the first receiver of a port [checked];
   - firing only the first imminent component, Classic-like (the others are lost) [checked].
2. ``test_closed_form_is_exact_with_fraction_times``: with ``fractions.Fraction`` times (exact
   arithmetic), outputs with their times, states and counts are equal exactly. Catches all of the
   above [checked], and ``ta`` computed from a float clock instead of the moving component's own
   time advance (``ta`` without its first rule: Fraction times turn into floats) [checked].
3. ``test_closing_models_that_contain_closed_models``: closing inner coupled models, and then the
   whole, changes nothing. Catches, besides the above, a closed component driven through
   ``delta_ext`` with ``e`` (reading its own ``time_last``, which no simulator sets) instead of
   ``_step`` with the outer closed model's times [checked].

Delivering an empty bag as an event inside the closed model is caught here too (both properties
above fail: checked), and in test_closure.py the regression tests catch it [checked] and
keeping a guessed input time uncorrected [checked] (``..._rounding_tie_is_corrected``).
Not caught, and equivalent here: ``ta`` as ``next - clock`` instead of ``time_until(clock, next)``.
Both land ``clock + ta`` on ``next`` whenever a float sum can; where none can, the first lands one
ulp early, ``time_until`` one ulp late, both within the tolerance. ``time_until`` is kept so that the
simulator never runs ahead of a component (an early landing could make an elapsed time negative).

Components with two or more output ports also output empty bags (on every other transition): an empty
bag is no event in Parallel DEVS, for the hierarchy's simulator and for the closure alike, and a closure
that delivered one would give its receivers an extra external or confluent transition (``len(x)`` enters
their state). ``test_closure.py`` checks them against Parallel DEVS directly too.
"""

from __future__ import annotations

import dataclasses
import math
from collections import Counter
from fractions import Fraction
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from firedevs.devs import INFINITY, Atomic, Coupled, Inputs, Model, Simulator, iter_atomics
from firedevs.devs.closure import ClosedModel, close

# Time advances: decimals k/10 (non-dyadic, and sums that meet: 0.1 + 0.1 + 0.1 + 0.1 == 0.4 but
# 0.1 + 0.2 != 0.3), sevenths, zero (zero-time chains), and arbitrary floats.
FLOAT_DELAYS = st.one_of(
    st.integers(0, 30).map(lambda k: k / 10),
    st.integers(1, 20).map(lambda k: k / 7),
    st.floats(min_value=1e-3, max_value=3.0, allow_nan=False, allow_infinity=False),
)
# Start times are not negative: the simulator marks a collected heap entry with the time -1.0, so
# a model with two entries at the real time -1.0 fires twice there (a defect of the simulator, not
# of the closure, reported to its owner); test_closure.py has a closed model started at -7/3.
FLOAT_STARTS = st.one_of(
    st.just(0.0),
    st.integers(0, 50).map(lambda k: k / 10),
    st.floats(min_value=0.0, max_value=1e4, allow_nan=False, allow_infinity=False),
)
FRACTION_DELAYS = st.fractions(min_value=0, max_value=3, max_denominator=12)
FRACTION_STARTS = st.fractions(min_value=0, max_value=100, max_denominator=12)


@dataclasses.dataclass(frozen=True)
class RuleSpec:
    """A random but deterministic atomic model: its time advances, output and reaction rules."""

    name: str
    n_in: int
    n_out: int
    delays: tuple[Any, ...]
    ext_weight: int
    budget: int  # internal (and confluent) transitions before it passivates for good


class RuleAtomic(Atomic):
    """State (fired, phase, received, elapsed): ``ta`` cycles through ``delays`` by phase until
    ``fired`` reaches the budget; input resets the phase and enters ``received``; ``elapsed`` sums
    the elapsed times of external transitions, so that a wrong ``e`` shows in the state."""

    __slots__ = ("spec",)

    def __init__(self, spec: RuleSpec) -> None:
        super().__init__(spec.name, (0, 0, 0, spec.delays[0] * 0))
        self.spec = spec
        for k in range(spec.n_in):
            self.add_in_port(f"in{k}")
        for k in range(spec.n_out):
            self.add_out_port(f"out{k}")

    def ta(self, s: tuple) -> Any:
        fired, phase, _, _ = s
        if fired >= self.spec.budget:
            return INFINITY
        return self.spec.delays[phase % len(self.spec.delays)]

    def delta_int(self, s: tuple) -> tuple:
        fired, phase, received, elapsed = s
        return (fired + 1, phase + 1, received, elapsed)

    def delta_ext(self, s: tuple, e: Any, x: Inputs) -> tuple:
        fired, phase, received, elapsed = s
        got = sum(sum(bag) for bag in x.values())
        return (fired, (phase + got) % 3, received + self.spec.ext_weight * got + len(x), elapsed + e)

    def delta_conf(self, s: tuple, x: Inputs) -> tuple:
        # Not the default (delta_ext after delta_int): a closure that splits a confluent
        # transition into its two halves gives another state.
        fired, phase, received, elapsed = s
        got = sum(sum(bag) for bag in x.values())
        return (fired + 1, phase + 2, received + 100 + got, elapsed)

    def output(self, s: tuple) -> dict:
        if not self._out_ports:
            return {}
        fired, phase, received, _ = s
        ports = self._out_ports
        out = {ports[phase % len(ports)]: [(fired + received) % 7]}
        if len(ports) > 1 and (fired + phase) % 2:
            out[ports[(phase + 1) % len(ports)]] = []  # an empty bag: no event, in the hierarchy as closed
        return out


@dataclasses.dataclass(frozen=True)
class CoupledSpec:
    name: str
    n_in: int
    n_out: int
    components: tuple[Any, ...]  # RuleSpec or CoupledSpec
    # (src, src_port, dst, dst_port) with src/dst an index into components or -1 for self
    couplings: tuple[tuple[int, int, int, int], ...]
    close_it: bool


def build(spec: Any, close_inner: bool = False) -> Model:
    """The model of ``spec``; with ``close_inner``, inner coupled models marked ``close_it`` are closed."""
    if isinstance(spec, RuleSpec):
        return RuleAtomic(spec)
    coupled = Coupled(spec.name)
    for k in range(spec.n_in):
        coupled.add_in_port(f"in{k}")
    for k in range(spec.n_out):
        coupled.add_out_port(f"out{k}")
    members = []
    for component in spec.components:
        model = build(component, close_inner)
        if close_inner and isinstance(component, CoupledSpec) and component.close_it:
            model = close(model)
        members.append(coupled.add_component(model))
    for src, src_port, dst, dst_port in dict.fromkeys(spec.couplings):  # each drawn coupling once
        source = coupled if src < 0 else members[src]
        target = coupled if dst < 0 else members[dst]
        sp = source.in_ports[src_port] if src < 0 else source.out_ports[src_port]
        dp = target.out_ports[dst_port] if dst < 0 else target.in_ports[dst_port]
        coupled.connect(source, sp, target, dp)
    return coupled


def budget_of(spec: Any) -> int:
    if isinstance(spec, RuleSpec):
        return spec.budget
    return sum(budget_of(component) for component in spec.components)


@st.composite
def rule_specs(draw: st.DrawFn, name: str, delays: st.SearchStrategy) -> RuleSpec:
    return RuleSpec(
        name=name,
        n_in=draw(st.integers(1, 2)),
        n_out=draw(st.integers(0, 2)),
        delays=tuple(draw(st.lists(delays, min_size=1, max_size=3))),
        ext_weight=draw(st.integers(0, 3)),
        budget=draw(st.integers(1, 6)),
    )


@st.composite
def coupled_specs(draw: st.DrawFn, delays: st.SearchStrategy, name: str = "root", depth: int = 0) -> CoupledSpec:
    n_components = draw(st.integers(1, 4))
    components: list[Any] = []
    for k in range(n_components):
        child = f"{name}_{k}"
        if depth < 3 and draw(st.booleans()) and draw(st.booleans()):
            components.append(draw(coupled_specs(delays, child, depth + 1)))
        else:
            components.append(draw(rule_specs(child, delays)))
    n_in, n_out = draw(st.integers(1, 2)), draw(st.integers(1, 2))
    couplings = []
    for _ in range(draw(st.integers(1, 8))):
        kind = draw(st.sampled_from(["eic", "ic", "eoc"]))
        dst = draw(st.integers(0, n_components - 1))
        if kind == "eic":
            couplings.append((-1, draw(st.integers(0, n_in - 1)), dst, draw(st.integers(0, components[dst].n_in - 1))))
            continue
        src = draw(st.integers(0, n_components - 1))
        if components[src].n_out == 0:
            continue
        src_port = draw(st.integers(0, components[src].n_out - 1))
        if kind == "eoc":
            couplings.append((src, src_port, -1, draw(st.integers(0, n_out - 1))))
        elif src != dst:
            couplings.append((src, src_port, dst, draw(st.integers(0, components[dst].n_in - 1))))
    return CoupledSpec(name, n_in, n_out, tuple(components), tuple(couplings), draw(st.booleans()))


@dataclasses.dataclass(frozen=True)
class Run:
    outputs: list[tuple[Any, str, Any]]
    states: dict[str, Any]
    counts: tuple[int, int, int, int]
    inexact: int = 0  # events a closed model could not place exactly at its simulator's time


def simulate(model: Model, spec: CoupledSpec, start: Any, inputs: list[tuple[Any, int, int]], until: Any) -> Run:
    """Run ``model`` (built from ``spec``) from ``start`` with ``inputs`` at ``start + offset``."""
    sim = Simulator(model, start_time=start)
    for offset, port, value in inputs:
        sim.inject(model.in_ports[port % len(model.in_ports)], value, start + offset)
    step_limit = budget_of(spec) + len(inputs)  # each step has an internal event or an input
    stats = sim.run(until=start + until, max_steps=step_limit + 1)
    assert stats.steps <= step_limit, f"{stats.steps} steps: the model is not bounded by its budgets"
    outputs = [(event.time, event.port, event.value) for event in sim.outputs]
    if isinstance(model, ClosedModel):
        return Run(outputs, model.component_states(), model.transition_counts(), model.inexact_event_times())
    states = {atomic.path: atomic.state for atomic in iter_atomics(model)}
    counts = (stats.internal_transitions, stats.external_transitions, stats.confluent_transitions, stats.messages)
    # Components closed inside the hierarchy report the states of their own innermost atomics
    # (their transitions are not the simulator's: only a fully closed model's counts compare).
    for atomic in iter_atomics(model):
        if isinstance(atomic, ClosedModel):
            states.pop(atomic.path)
            states.update(atomic.component_states())
    return Run(outputs, states, counts)


def assert_same_outputs_within_an_ulp(got: list[tuple[Any, str, Any]], expected: list[tuple[Any, str, Any]]) -> None:
    """The same multiset of (port, value) events, each at the expected time or one ulp of it away:
    with rounded floats a closed model can place an event one ulp off (see the closure module);
    any other difference is a different output. For each (port, value), the times sorted and
    paired in order: if any pairing within one ulp exists, this one is."""
    by_event: dict[tuple[str, Any], list[list[float]]] = {}
    for k, run in enumerate((got, expected)):
        for time, port, value in run:
            by_event.setdefault((port, value), [[], []])[k].append(time)
    for event, (got_times, expected_times) in by_event.items():
        assert len(got_times) == len(expected_times), (event, got_times, expected_times)
        for g, e in zip(sorted(got_times), sorted(expected_times)):
            assert abs(g - e) <= math.ulp(e), (event, g, e)


def assert_same_states_within_ulps(got: dict[str, Any], expected: dict[str, Any], spec: CoupledSpec, start: float, inputs: list) -> None:
    """Integer parts equal; ``elapsed`` within ``4 n`` ulps of the latest time, ``n`` bounding the
    external transitions of one atomic (every output and input can reach it): each elapsed time
    is a difference of two times that may each be one ulp off, and the sum rounds once per term.
    Narrower than any wrong elapsed time of a mutation (off by a time advance, >= 1e-3, or by the
    start time), which is thousands of ulps of a time below 1.1e4 (ulp 1.8e-12)."""
    n = budget_of(spec) + len(inputs)
    latest = abs(start) + 6.0 + 3.0 * budget_of(spec)  # the latest input, then every internal event
    assert got.keys() == expected.keys()
    for path, state in expected.items():
        assert got[path][:3] == state[:3], path
        assert got[path][3] == pytest.approx(state[3], rel=0, abs=4 * n * math.ulp(latest)), path


FLOAT_INPUTS = st.lists(
    st.tuples(st.one_of(st.integers(0, 60).map(lambda k: k / 10), FLOAT_DELAYS), st.integers(0, 1), st.integers(0, 9)),
    max_size=6,
)
FRACTION_INPUTS = st.lists(st.tuples(st.fractions(0, 6, max_denominator=12), st.integers(0, 1), st.integers(0, 9)), max_size=6)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    spec=coupled_specs(FLOAT_DELAYS),
    start=FLOAT_STARTS,
    inputs=FLOAT_INPUTS,
    until=st.sampled_from([5.0, 12.5, INFINITY]),
)
def test_closed_form_agrees_with_hierarchical_simulation(spec: CoupledSpec, start: float, inputs: list, until: float) -> None:
    expected = simulate(build(spec), spec, start, inputs, until)
    got = simulate(close(build(spec)), spec, start, inputs, until)
    assert_same_outputs_within_an_ulp(got.outputs, expected.outputs)
    assert_same_states_within_ulps(got.states, expected.states, spec, start, inputs)
    assert got.counts == expected.counts
    if got.inexact == 0:  # every event on the simulator's time: then equal to the bit
        assert Counter(got.outputs) == Counter(expected.outputs)
        assert got.states == expected.states


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    spec=coupled_specs(FRACTION_DELAYS),
    start=FRACTION_STARTS,
    inputs=FRACTION_INPUTS,
    until=st.sampled_from([Fraction(5), Fraction(25, 2), INFINITY]),
)
def test_closed_form_is_exact_with_fraction_times(spec: CoupledSpec, start: Fraction, inputs: list, until: Any) -> None:
    expected = simulate(build(spec), spec, start, inputs, until)
    got = simulate(close(build(spec)), spec, start, inputs, until)
    assert all(type(time) is Fraction for time, _, _ in expected.outputs)  # the oracle stayed exact
    # Equal times, exactly; the order of values inside one instant's bags may differ.
    assert Counter(got.outputs) == Counter(expected.outputs)
    assert [time for time, _, _ in got.outputs] == [time for time, _, _ in expected.outputs]
    assert got.states == expected.states
    assert got.counts == expected.counts


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(spec=coupled_specs(FLOAT_DELAYS), start=FLOAT_STARTS, inputs=FLOAT_INPUTS)
def test_closing_models_that_contain_closed_models(spec: CoupledSpec, start: float, inputs: list) -> None:
    plain = simulate(build(spec), spec, start, inputs, INFINITY)
    partly_closed = simulate(build(spec, close_inner=True), spec, start, inputs, INFINITY)
    fully_closed = simulate(close(build(spec, close_inner=True)), spec, start, inputs, INFINITY)
    for run in (partly_closed, fully_closed):
        assert_same_outputs_within_an_ulp(run.outputs, plain.outputs)
        assert_same_states_within_ulps(run.states, plain.states, spec, start, inputs)
    assert fully_closed.counts == plain.counts
    if fully_closed.inexact == 0:
        assert Counter(fully_closed.outputs) == Counter(plain.outputs)
        assert fully_closed.states == plain.states
