"""Generator, processor, transducer: a job queue observed by an experimental frame.

The classic first DEVS example (Zeigler, Praehofer and Kim, *Theory of Modeling and Simulation*,
2nd ed., 2000, the "ef-p" model): a generator sends jobs to a processor that serves them one at a
time from a FIFO queue; a transducer watches the jobs arrive and leave, and at the end of its
observation time stops the generator and reports the throughput and the mean turnaround time.
The generator and the transducer form the experimental frame, a coupled model; the frame and the
processor form the whole model.

The model is simulated as a hierarchy, then closed under coupling into one atomic model with
``close()`` and simulated again: the two runs give the same outputs. Every time in the model is a
multiple of 1/4, so that every sum and difference of times is exact in floating point and the two
runs can be compared with ``==``.

Run it with ``python examples/gpt.py``; ``examples/gpt.out`` is what it prints.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

from firedevs.devs import INFINITY, Atomic, Coupled, InPort, Inputs, Outputs, OutPort, Simulator, close

#: Times between two jobs, seconds, taken in turn (dyadic, so that their sums are exact).
INTERARRIVAL_TIMES_S = (1.0, 1.0, 0.5, 2.0, 0.25, 1.5)
SERVICE_TIME_S = 1.0
OBSERVATION_TIME_S = 20.0


@dataclasses.dataclass(frozen=True)
class GeneratorState:
    next_job: int
    sigma: float  # time to the next job, seconds; INFINITY once stopped


class Generator(Atomic):
    """Sends job 0, 1, 2, ... on ``out``, spaced by ``INTERARRIVAL_TIMES_S`` in turn, until stopped."""

    out = OutPort(int)
    stop = InPort(bool)

    def __init__(self, name: str) -> None:
        super().__init__(name, GeneratorState(next_job=0, sigma=INTERARRIVAL_TIMES_S[0]))

    def ta(self, s: GeneratorState) -> float:
        return s.sigma

    def output(self, s: GeneratorState) -> Outputs:
        return {self.out: [s.next_job]}

    def delta_int(self, s: GeneratorState) -> GeneratorState:
        job = s.next_job + 1
        return GeneratorState(job, INTERARRIVAL_TIMES_S[job % len(INTERARRIVAL_TIMES_S)])

    def delta_ext(self, s: GeneratorState, e: float, x: Inputs) -> GeneratorState:
        return GeneratorState(s.next_job, INFINITY)  # any input on ``stop`` stops it


@dataclasses.dataclass(frozen=True)
class ProcessorState:
    queue: tuple[int, ...]  # the job in service first
    remaining: float  # service time left for the job in service, seconds


class Processor(Atomic):
    """Serves the jobs received on ``in`` one at a time, first come first served, each for
    ``SERVICE_TIME_S``, and sends each job it has finished on ``done``."""

    in_ = InPort(int, name="in")
    done = OutPort(int)

    def __init__(self, name: str) -> None:
        super().__init__(name, ProcessorState(queue=(), remaining=INFINITY))

    def ta(self, s: ProcessorState) -> float:
        return s.remaining

    def output(self, s: ProcessorState) -> Outputs:
        return {self.done: [s.queue[0]]}

    def delta_int(self, s: ProcessorState) -> ProcessorState:
        waiting = s.queue[1:]
        return ProcessorState(waiting, SERVICE_TIME_S if waiting else INFINITY)

    def delta_ext(self, s: ProcessorState, e: float, x: Inputs) -> ProcessorState:
        arrivals = tuple(x[self.in_])
        if s.queue:
            return ProcessorState(s.queue + arrivals, s.remaining - e)
        return ProcessorState(arrivals, SERVICE_TIME_S)
    # The default confluent transition, delta_ext(delta_int(s), 0, x), is the right one: the job
    # finishing leaves before the jobs arriving at the same time join the queue.


@dataclasses.dataclass(frozen=True)
class Statistics:
    arrived: int
    solved: int
    throughput_per_s: float  # jobs solved per second of observation
    mean_turnaround_s: float  # from arrival to departure, over the jobs solved


@dataclasses.dataclass(frozen=True)
class TransducerState:
    clock: float  # seconds since the start of the observation
    arrival_time: Mapping[int, float]  # of every job seen arriving
    turnarounds: tuple[float, ...]  # of the jobs solved, seconds
    observing: bool


class Transducer(Atomic):
    """Watches jobs arrive (``arrived``) and leave (``solved``) for ``OBSERVATION_TIME_S``, then
    sends ``stop`` and its ``Statistics`` on ``report``, and ignores what comes after."""

    arrived = InPort(int)
    solved = InPort(int)
    stop = OutPort(bool)
    report = OutPort(Statistics)

    def __init__(self, name: str) -> None:
        super().__init__(name, TransducerState(clock=0.0, arrival_time={}, turnarounds=(), observing=True))

    def ta(self, s: TransducerState) -> float:
        return OBSERVATION_TIME_S - s.clock if s.observing else INFINITY

    def output(self, s: TransducerState) -> Outputs:
        turnarounds = s.turnarounds
        mean = sum(turnarounds) / len(turnarounds) if turnarounds else 0.0
        statistics = Statistics(len(s.arrival_time), len(turnarounds), len(turnarounds) / OBSERVATION_TIME_S, mean)
        return {self.stop: [True], self.report: [statistics]}

    def delta_int(self, s: TransducerState) -> TransducerState:
        return dataclasses.replace(s, clock=OBSERVATION_TIME_S, observing=False)

    def delta_ext(self, s: TransducerState, e: float, x: Inputs) -> TransducerState:
        if not s.observing:
            return s
        clock = s.clock + e
        arrival_time = dict(s.arrival_time)
        for job in x.get(self.arrived, ()):
            arrival_time[job] = clock
        turnarounds = s.turnarounds + tuple(clock - arrival_time[job] for job in x.get(self.solved, ()))
        return TransducerState(clock, arrival_time, turnarounds, observing=True)


def build() -> Coupled:
    """The whole model, ``efp``: the experimental frame ``ef`` (generator and transducer) and the
    processor. Its outputs: each job solved, on ``solved``, and the transducer's ``report``."""
    ef = Coupled("ef")
    genr, transd = Generator("genr"), Transducer("transd")
    ef.add_components(genr, transd)
    ef.add_in_port("solved", int)
    ef.add_out_port("job", int)
    ef.add_out_port("report", Statistics)
    ef.connect(ef, "solved", transd, transd.solved)  # EIC
    ef.connect(genr, genr.out, transd, transd.arrived)  # IC
    ef.connect(transd, transd.stop, genr, genr.stop)  # IC
    ef.connect(genr, genr.out, ef, "job")  # EOC
    ef.connect(transd, transd.report, ef, "report")  # EOC

    efp = Coupled("efp")
    proc = Processor("proc")
    efp.add_components(ef, proc)
    efp.add_out_port("solved", int)
    efp.add_out_port("report", Statistics)
    efp.connect(ef, "job", proc, proc.in_)
    efp.connect(proc, proc.done, ef, "solved")
    efp.connect(proc, proc.done, efp, "solved")
    efp.connect(ef, "report", efp, "report")
    return efp


def main() -> None:
    hierarchy = Simulator(build())
    hierarchy.run()
    print(f"hierarchical model: {len(hierarchy.outputs)} outputs")
    for event in hierarchy.outputs:
        print(f"  t = {event.time:6.2f}  {event.port:<7} {event.value}")

    # Closed from a model built afresh, so that it starts from the initial states too.
    closed = Simulator(close(build()))
    closed.run()
    print(f"closed model, one atomic: {len(closed.outputs)} outputs, identical: {closed.outputs == hierarchy.outputs}")


if __name__ == "__main__":
    main()
