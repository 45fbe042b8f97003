"""A platform run that also reads the DQ-MEKF's full pose covariance (for the NEES study).

Input: a scenario whose diagram has an ``estimator`` subsystem (the DQ-MEKF of §4.5), and an
optional duration.
Output: ``(result, P)``: the :class:`~dqdrake.scenario.SimulationResult` that
:func:`dqdrake.scenario.simulate` gives for the same scenario (same simulator set-up, stop
checks, logs and metrics), and the 6x6 covariance of the pose error vec(q_hat* q) (Eq. 151) at
each logged sample, (N, 6, 6).

The loggers carry only the covariance's diagonal, and NEES needs its off-diagonal terms: the
dual part of the error, 1/2 (delta r + delta theta x r), couples the attitude error to a
position of metres. A simulator monitor, called after every step, copies the estimator's P
whenever its state changes; the logged sample at t_k is the state seen at the end of the
step reaching t_k, before that instant's update, which is the last copy made at or before t_k.
The copies' q_hat are checked against the logged ``pose_estimate``.
"""

from __future__ import annotations

import math
import time

import numpy as np
from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator

from dqdrake.scenario.kinds import kind_of
from dqdrake.scenario.schema import FIXED_STEP_INTEGRATORS
from dqdrake.scenario.simulate import SimulationResult, _state_monitor

POSE_DOF = 6


def simulate_with_pose_covariance(scenario, duration: float | None = None):
    """:func:`dqdrake.scenario.simulate` plus the estimator's pose covariance at the log
    samples (see the module docstring)."""
    kind = kind_of(scenario)
    kind.validate(scenario)
    t_final = float(duration if duration is not None else scenario.simulation.duration)
    if not t_final > 0.0:
        raise ValueError(f"duration must be positive, got {t_final}")
    diagram = kind.build_diagram(scenario)
    if not diagram.HasSubsystemNamed("estimator"):
        raise ValueError(f"{scenario.name}: the NEES study needs a DQ-MEKF estimator")
    estimator = diagram.GetSubsystemByName("estimator")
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
    copies_t: list[float] = []
    copies: list[tuple[np.ndarray, np.ndarray]] = []
    last = [None]

    def probe(root_context):
        x = estimator.GetMyContextFromRoot(root_context).get_discrete_state(0).get_value()
        if last[0] is None or not np.array_equal(x, last[0]):
            last[0] = x.copy()
            e = estimator._unpack(last[0])
            copies_t.append(root_context.get_time())
            copies.append((e.q_hat.copy(), e.P[:POSE_DOF, :POSE_DOF].copy()))
        return monitor(root_context)

    simulator.set_monitor(probe)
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
        if status.reason() != status.ReturnReason.kReachedBoundaryTime:
            break
    wall_time = time.perf_counter() - wall_start
    if not reasons:
        diagram.ForcedPublish(context)
        probe(context)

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
    P = np.zeros((0, POSE_DOF, POSE_DOF))
    if n > 0:
        logs = {k: v[:n] for k, v in logs.items()}
        times = times[:n]
        P = _covariances_at(times, np.array(copies_t), copies, logs["pose_estimate"])
        metrics = kind.metrics(scenario, logs, times)
    result = SimulationResult(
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
    return result, P


def _covariances_at(times, copy_times, copies, pose_estimate) -> np.ndarray:
    """The last copy at or before each sample time, checked against the logged estimate."""
    index = np.searchsorted(copy_times, times, side="right") - 1
    if np.any(index < 0):
        raise RuntimeError("the estimator's state was not read before the first log sample")
    q_hat = np.array([copies[i][0] for i in index])
    if not np.array_equal(q_hat, pose_estimate):
        bad = int(np.argmax(np.any(q_hat != pose_estimate, axis=1)))
        raise RuntimeError(
            f"the probed estimator state differs from the logged pose_estimate at t = "
            f"{times[bad]:.4f} s: the probe misses a state change"
        )
    return np.array([copies[i][1] for i in index])
