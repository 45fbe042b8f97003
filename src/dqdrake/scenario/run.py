"""Running a scenario: Drake's Simulator on the scenario's diagram from its default context,
with progress, clean stops, logs and metrics.

``simulate`` does nothing a script could not: it builds the diagram, applies the scenario's
``SimulatorConfig`` (which sets the start time) and advances once to the end. The diagram stops
itself (its RunMonitor), so the same logs come from

    sim = Simulator(build_diagram(s))
    ApplySimulatorConfig(simulator_config(s), sim)
    sim.AdvanceTo(start_time(s) + s.simulation.duration)
"""

from __future__ import annotations

import dataclasses as dc
import math
import time
from collections.abc import Callable

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorStatus
from pydrake.systems.framework import Diagram, EventStatus

from dqdrake.scenario.limits import check_run_length
from dqdrake.scenario.registry import kind_of
from dqdrake.scenario.simulation_config import simulator_config
from dqdrake.systems.logs import collect_logs, finite_prefix_length, log_final_sample

ProgressCallback = Callable[[float, float, float], None]
INTERRUPTED = "interrupted"


@dc.dataclass
class SimulationResult:
    """What a run produced: status, timing, metrics, and logs as {name: data (N, n)} at
    ``times`` (N)."""

    scenario: str
    seed: int
    status: str
    reason: str | None
    sim_time_s: float
    wall_time_s: float
    metrics: dict[str, float | None]
    logs: dict[str, np.ndarray]
    times: np.ndarray
    diagram: Diagram = dc.field(repr=False)

    def summary(self) -> dict:
        """The summary.json of every run."""
        return {
            "scenario": self.scenario,
            "seed": self.seed,
            "status": self.status,
            "reason": self.reason,
            "sim_time_s": self.sim_time_s,
            "wall_time_s": self.wall_time_s,
            "metrics": self.metrics,
        }


def _monitor(
    progress: ProgressCallback | None,
    stop_requested: Callable[[], bool] | None,
    t_start: float,
    t_end: float,
):
    """A Simulator monitor: ``progress(t, t_start, t_end)`` at each percent of the run, and a
    termination as soon as ``stop_requested()`` is true."""
    step = (t_end - t_start) / 100.0
    next_report = [t_start + step]

    def monitor(context) -> EventStatus:
        if stop_requested is not None and stop_requested():
            return EventStatus.ReachedTermination(None, INTERRUPTED)
        t = context.get_time()
        if progress is not None and t >= next_report[0]:
            next_report[0] = t + step
            progress(t, t_start, t_end)
        return EventStatus.Succeeded()

    return monitor


def with_duration(scenario, duration: float):
    """A copy of a loaded (checked) scenario lasting ``duration`` [s]; only the new duration is
    checked: positive, finite, and a run that can finish."""
    simulation = dc.replace(scenario.simulation, duration=float(duration))
    scenario = dc.replace(scenario, simulation=simulation)
    simulation.check("simulation")
    check_run_length(scenario)
    return scenario


def simulate(
    scenario,
    duration: float | None = None,
    progress: ProgressCallback | None = None,
    stop_requested: Callable[[], bool] | None = None,
) -> SimulationResult:
    """Build and run ``scenario`` from its diagram's default context; never writes files.

    The run starts at the scenario's start time and lasts ``duration`` (default
    ``scenario.simulation.duration``); ``progress(t, t_start, t_end)`` is called about a
    hundred times along it, on the scenario's clock. A run that the diagram stops (non-finite
    signal, a limit) or that fails (overflow, integrator failure) returns with status
    "stopped", the reason, and the logs and metrics up to the last finite sample; one whose
    ``stop_requested()`` turns true (e.g. on Ctrl-C) returns at once with status
    "interrupted" and everything up to that time.
    """
    kind = kind_of(scenario)
    if duration is not None:
        scenario = with_duration(scenario, duration)
    t_final = float(scenario.simulation.duration)
    diagram = kind.build_diagram(scenario)
    simulator = Simulator(diagram)
    ApplySimulatorConfig(simulator_config(scenario), simulator)
    context = simulator.get_context()
    t_start = context.get_time()
    if progress is not None or stop_requested is not None:
        simulator.set_monitor(_monitor(progress, stop_requested, t_start, t_start + t_final))

    reason = None
    interrupted = False
    wall_start = time.perf_counter()
    try:
        # Overflow is reported by the run monitor, which names the non-finite signal.
        with np.errstate(over="ignore", invalid="ignore"):
            status = simulator.AdvanceTo(t_start + t_final)
        if status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition:
            interrupted = status.message() == INTERRUPTED
            reason = (
                f"interrupted at t={status.return_time():.2f} s"
                if interrupted
                else f"stopped at t={status.return_time():.2f} s: {status.message()}"
            )
    except (RuntimeError, ArithmeticError) as error:
        reason = f"simulation failed at t={context.get_time():.2f} s: {error}"
    if reason is not None:
        # The loggers' last period ended before the stop: add the state where it stopped.
        try:
            log_final_sample(diagram, context)
        except (RuntimeError, ArithmeticError):
            pass
    wall_time = time.perf_counter() - wall_start
    if progress is not None:
        progress(context.get_time(), t_start, t_start + t_final)

    times, logs = collect_logs(diagram, context)
    metrics: dict[str, float | None] = {}
    n = finite_prefix_length(logs)
    logs = {k: v[:n] for k, v in logs.items()}
    times = times[:n]
    if n > 0:
        metrics = kind.metrics(scenario, logs, times)
    return SimulationResult(
        scenario=scenario.name,
        seed=scenario.seed,
        status=INTERRUPTED if interrupted else "stopped" if reason else "completed",
        reason=reason,
        sim_time_s=float(context.get_time()),
        wall_time_s=round(wall_time, 3),
        metrics={
            k: (v if v is not None and math.isfinite(v) else None) for k, v in metrics.items()
        },
        logs=logs,
        times=times,
        diagram=diagram,
    )
