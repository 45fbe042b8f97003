"""Running a scenario: simulator set-up, progress, clean stops, logs and metrics."""

from __future__ import annotations

import dataclasses as dc
import math
import time
from collections.abc import Callable

import numpy as np
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
from pydrake.systems.framework import Diagram, EventStatus

from dqdrake.analysis import pose_tracking_metrics, tracking_errors
from dqdrake.analysis.identification import min_singular_value
from dqdrake.analysis.metrics import steady_state_metrics
from dqdrake.scenario.kinds import kind_of
from dqdrake.scenario.schema import FIXED_STEP_INTEGRATORS, InertiaFree, Scenario

ProgressCallback = Callable[[float, float], None]
CHECK_PERIOD = 0.01  # [s] of simulated time between the monitor's checks


@dc.dataclass
class SimulationResult:
    """What a run produced: status, timing, metrics, and logs as {name: (times, data (N, n))}."""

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
        """The summary.json of DESIGN.md."""
        return {
            "scenario": self.scenario,
            "seed": self.seed,
            "status": self.status,
            "reason": self.reason,
            "sim_time_s": self.sim_time_s,
            "wall_time_s": self.wall_time_s,
            "metrics": self.metrics,
        }


def _state_monitor(
    diagram: Diagram, stop_check: Callable | None = None
) -> tuple[Callable, list[str]]:
    """A Simulator monitor that stops the run on a non-finite continuous or discrete state
    (a diverged filter), or when ``stop_check(context)`` gives a reason, recording why."""
    reasons: list[str] = []
    last_check = [-np.inf]

    def monitor(context) -> EventStatus:
        # Checked every CHECK_PERIOD of simulated time, not at every step of a 1 ms plant.
        if context.get_time() < last_check[0] + CHECK_PERIOD:
            return EventStatus.Succeeded()
        last_check[0] = context.get_time()
        x = context.get_continuous_state_vector().CopyToVector()
        discrete = context.get_discrete_state()
        finite = np.all(np.isfinite(x)) and all(
            np.all(np.isfinite(discrete.get_vector(i).get_value()))
            for i in range(discrete.num_groups())
        )
        if not finite:
            reasons.append(f"stopped at t={context.get_time():.2f} s: non-finite state")
            return EventStatus.ReachedTermination(diagram, reasons[-1])
        if stop_check is not None:
            reason = stop_check(context)
            if reason is not None:
                reasons.append(f"stopped at t={context.get_time():.2f} s: {reason}")
                return EventStatus.ReachedTermination(diagram, reasons[-1])
        return EventStatus.Succeeded()

    return monitor, reasons


IDENTIFIED_THRESHOLD = 1e-3


def _finite_or_none(value: float | None) -> float | None:
    return value if value is not None and math.isfinite(value) else None


INERTIA_NAMES = ("I11", "I12", "I13", "I22", "I23", "I33")


def loop_metrics(
    scenario: Scenario, loop, logs: dict, times: np.ndarray
) -> dict[str, float | None]:
    """One loop's tracking metrics (prefixed with its branch name), adding its ``error_*``
    logs."""
    p = f"{loop.name}_" if loop.name else ""
    with np.errstate(over="ignore", invalid="ignore"):
        errors = tracking_errors(
            logs[f"{p}pose"],
            logs[f"{p}dual_velocity"],
            logs["reference_pose"],
            logs["reference_dual_velocity"],
        )
        metrics = pose_tracking_metrics(errors, logs[f"{p}dual_force"])
        metrics["delta_v_m_s"] = float(logs[f"{p}delta_v"][-1, 0])
        if scenario.steady_state_after > 0.0:
            if times[-1] >= scenario.steady_state_after:
                metrics.update(
                    steady_state_metrics(
                        errors, logs[f"{p}dual_force"], times, scenario.steady_state_after
                    )
                )
        if f"{p}mass_inertia_estimate" in logs:
            metrics.update(identification_metrics(scenario, loop, logs, p))
    logs.update({f"{p}error_{k}": v for k, v in errors.items()})
    return {p + k: v for k, v in metrics.items()}


def identification_metrics(
    scenario: Scenario, loop, logs: dict, prefix: str = ""
) -> dict[str, float | None]:
    """Proposition 4's diagnostic and the final mass/inertia estimates (Eqs. 160, 168).

    The estimates are reported as identified only when the law adapts and the reference
    excites all seven entries of v(M) (minimum singular value of Eq. 168 above
    ``IDENTIFIED_THRESHOLD``); otherwise they are null: Theorem 3 then only guarantees that
    they stay bounded (and the nonadaptive law of Eq. 166 is given the truth).
    """
    e = scenario.environment
    model = {
        "gravity": e is not None and e.gravity,
        "j2": e is not None and e.j2,
        "gravity_gradient": e is not None and e.gravity_gradient,
    }
    sigma = min_singular_value(
        logs["reference_pose"],
        logs["reference_dual_velocity"],
        logs["reference_dual_acceleration"],
        **model,
    )
    v_M = logs[f"{prefix}mass_inertia_estimate"][-1]
    adaptive = isinstance(loop.controller, InertiaFree) and loop.controller.adaptive
    identified = adaptive and sigma > IDENTIFIED_THRESHOLD
    metrics: dict[str, float | None] = {"identification_min_singular_value": sigma}
    metrics["identified_mass_kg"] = float(v_M[6]) if identified else None
    for name, value in zip(INERTIA_NAMES, v_M[:6], strict=True):
        metrics[f"identified_{name}_kg_m2"] = float(value) if identified else None
    return metrics


def simulate(
    scenario,
    duration: float | None = None,
    progress: ProgressCallback | None = None,
) -> SimulationResult:
    """Build, initialise and run ``scenario``; never writes files.

    A run that fails (non-finite state, overflow, integrator failure) returns with status
    "stopped", the reason, and the logs and metrics up to the last finite sample.

    The run starts at the initial context's time (0 unless the kind sets another) and lasts
    ``duration`` (default ``scenario.simulation.duration``); ``progress(t, t_final)`` is called
    about a hundred times along the run.
    """
    kind = kind_of(scenario)
    kind.validate(scenario)
    t_final = float(duration if duration is not None else scenario.simulation.duration)
    if not t_final > 0.0:
        raise ValueError(f"duration must be positive, got {t_final}")
    diagram = kind.build_diagram(scenario)
    context = kind.create_context(scenario, diagram)
    simulator = Simulator(diagram, context)
    sim = scenario.simulation
    ResetIntegratorFromFlags(simulator, sim.integrator, sim.max_step)
    integrator = simulator.get_mutable_integrator()
    if sim.integrator in FIXED_STEP_INTEGRATORS:
        integrator.set_fixed_step_mode(True)
    else:
        integrator.set_target_accuracy(sim.accuracy)
    monitor, reasons = _state_monitor(
        diagram, kind.stop_check(diagram) if kind.stop_check else None
    )
    simulator.set_monitor(monitor)
    simulator.Initialize()

    t_start = context.get_time()
    wall_start = time.perf_counter()
    chunks = 100
    for k in range(1, chunks + 1):
        try:
            status = simulator.AdvanceTo(t_start + t_final * k / chunks)
        except (RuntimeError, ArithmeticError) as error:
            reasons.append(f"simulation failed at t={context.get_time():.2f} s: {error}")
            break
        if progress is not None:
            progress(context.get_time() - t_start, t_final)
        if status.reason() != status.ReturnReason.kReachedBoundaryTime:
            break
    wall_time = time.perf_counter() - wall_start
    if not reasons:
        # A failed step leaves the context at a trial state: log nothing from it.
        diagram.ForcedPublish(context)

    logs: dict[str, np.ndarray] = {}
    times = np.zeros(0)
    for system in diagram.GetSystems():
        if system.get_name().startswith("log_"):
            log = system.FindLog(context)
            times = log.sample_times().copy()
            logs[system.get_name()[4:]] = log.data().T.copy()

    metrics: dict[str, float | None] = {}
    finite = np.all(np.isfinite(np.hstack(list(logs.values()))), axis=1)
    n = len(times) if finite.all() else int(np.argmin(finite))
    if n > 0:
        logs = {k: v[:n] for k, v in logs.items()}
        times = times[:n]
        metrics = kind.metrics(scenario, logs, times)
    return SimulationResult(
        scenario=scenario.name,
        seed=scenario.seed,
        status="stopped" if reasons else "completed",
        reason=reasons[-1] if reasons else None,
        sim_time_s=float(context.get_time()),
        wall_time_s=round(wall_time, 3),
        metrics={
            k: (v if v is not None and math.isfinite(v) else None) for k, v in metrics.items()
        },
        logs=logs,
        times=times,
        diagram=diagram,
    )
