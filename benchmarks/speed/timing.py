"""The timing helpers the speed benchmarks share.

- ``machine_load()``: the load averages, printed before a measurement (a timing taken while
  other work loads the machine is not a measurement).
- ``median_us`` and ``interleaved_medians_us``: the median time of one call [us]; interleaved,
  the calls of several steps take turns, so a drift of the machine's speed reaches all alike.
- ``advance_cpu_s``: the CPU time of ``Simulator.AdvanceTo`` alone (no build, no metrics).
- ``paired_rounds``: simulators advanced in turn, a chunk of simulated time each, round after
  round, in this process, and each one's real-time factor per round; ``paired_advance``: their
  medians and the medians of the per-round ratios to the first's (the reference). Ratios are
  taken round by round, a fraction of a second apart: this machine's speed drifts by tens of
  percent within minutes, so figures taken apart do not make a ratio.
- ``quartiles``: the first quartile, the median and the third quartile of a list.
"""

from __future__ import annotations

import os
import statistics
import time


def machine_load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"load average {one:.2f}, {five:.2f}, {fifteen:.2f} ({os.cpu_count()} cores)"


def median_us(step, repeat: int, *args) -> float:
    """The median time of ``step(*args)`` over ``repeat`` calls [us]."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        step(*args)
        times.append(time.perf_counter() - start)
    return 1e6 * statistics.median(times)


def interleaved_medians_us(steps: dict, repeat: int) -> dict[str, float]:
    """The median time of each step [us], the steps timed one call each in turn."""
    times = {name: [] for name in steps}
    for _ in range(repeat):
        for name, step in steps.items():
            start = time.perf_counter()
            step()
            times[name].append(time.perf_counter() - start)
    return {name: 1e6 * statistics.median(t) for name, t in times.items()}


def advance_cpu_s(simulator, duration: float) -> float:
    """CPU seconds of advancing ``simulator`` (initialized) by ``duration`` simulated seconds."""
    t0 = simulator.get_context().get_time()
    start = time.process_time()
    simulator.AdvanceTo(t0 + duration)
    return time.process_time() - start


def paired_rounds(simulators: dict, chunk: float, rounds: int) -> dict[str, list[float]]:
    """Each simulator (initialized) advanced by ``chunk`` simulated seconds in turn, ``rounds``
    times: {name: its real-time factor in each round}."""
    rtf = {name: [] for name in simulators}
    for _ in range(rounds):
        for name, simulator in simulators.items():
            rtf[name].append(chunk / advance_cpu_s(simulator, chunk))
    return rtf


def quartiles(values) -> tuple[float, float, float]:
    """(first quartile, median, third quartile)."""
    q1, median, q3 = statistics.quantiles(values, n=4)
    return q1, median, q3


def paired_advance(simulators: dict, chunk: float, rounds: int) -> dict[str, tuple[float, float]]:
    """:func:`paired_rounds`, summarised: {name: (median real-time factor, median per-round
    ratio of its factor to the first simulator's)}."""
    rtf = paired_rounds(simulators, chunk, rounds)
    reference = next(iter(rtf.values()))
    return {
        name: (
            statistics.median(values),
            statistics.median([a / b for a, b in zip(values, reference, strict=True)]),
        )
        for name, values in rtf.items()
    }
