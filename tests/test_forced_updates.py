"""Every stateful dqdrake LeafSystem of every shipped diagram answers Drake's forced update with
the step of its periodic event, so that a unit test can step it alone (default context,
``FixValue``, forced update, ``Eval``), as Drake's ZeroOrderHold or a discrete MultibodyPlant.

Each diagram runs to an even second T at least 1 s after its start (a sample instant of every
rate the scenarios use: 100, 10, 1, 0.5 Hz); then each system, alone, from its state and its
inputs at T, is (a) stepped by ``ExecuteForcedEvents`` and (b) simulated just past T by its own
Simulator (past T + latency for a sensor that delivers late), which runs its periodic events at
T. The two states must be equal to the bit."""

from pathlib import Path

import numpy as np
import pytest
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import Diagram

from dqdrake.scenario import build_diagram, load_scenario, simulator_config

ROOT = Path(__file__).parents[1]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))


def _leaves(system):
    if isinstance(system, Diagram):
        for child in system.GetSystems():
            yield from _leaves(child)
    elif type(system).__module__.startswith("dqdrake"):
        yield system


def _state(context) -> list:
    discrete = [context.get_discrete_state(i).CopyToVector()
                for i in range(context.num_discrete_state_groups())]  # fmt: skip
    abstract = [repr(context.get_abstract_state(i).get_value())
                for i in range(context.num_abstract_states())]  # fmt: skip
    return discrete + abstract


def _equal(a: list, b: list) -> bool:
    return len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


def stepped_alone(leaf, context, t: float):
    """(forced, periodic, before): the states of ``leaf`` alone from its in-diagram
    ``context`` at time ``t``."""
    alone = leaf.CreateDefaultContext()
    alone.SetTimeStateAndParametersFrom(context)
    for i in range(leaf.num_input_ports()):
        port = leaf.get_input_port(i)
        if port.HasValue(context):
            port.FixValue(alone, port.Eval(context))
    forced = alone.Clone()
    leaf.ExecuteForcedEvents(forced)
    periodic = Simulator(leaf, alone.Clone())
    periodic.AdvanceTo(t + getattr(leaf, "latency", 0.0) + 1e-9)
    return _state(forced), _state(periodic.get_context()), _state(alone)


def forced_and_periodic_steps(path: Path) -> list[tuple[str, str, bool, bool]]:
    """(system name, class, forced == periodic, moved at t) for each stateful dqdrake system
    of the scenario's diagram."""
    scenario = load_scenario(path)
    diagram = build_diagram(scenario)
    simulator = Simulator(diagram)
    ApplySimulatorConfig(simulator_config(scenario), simulator)
    t = 2.0 * np.ceil((simulator.get_context().get_time() + 1.0) / 2.0)
    simulator.AdvanceTo(t)  # the events at exactly t have not run
    root = simulator.get_context()
    rows = []
    for leaf in _leaves(diagram):
        context = leaf.GetMyContextFromRoot(root)
        if context.num_discrete_state_groups() or context.num_abstract_states():
            forced, periodic, before = stepped_alone(leaf, context, t)
            rows.append((leaf.get_name(), type(leaf).__name__, _equal(forced, periodic),
                         not _equal(before, periodic)))  # fmt: skip
    return rows


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_the_forced_update_is_the_periodic_step(path):
    rows = forced_and_periodic_steps(path)
    assert all(same for _, _, same, _ in rows), [r for r in rows if not r[2]]
    # Most of them moved at t: the comparison has teeth (a forced update that does nothing
    # differs from their periodic step).
    assert sum(moved for *_, moved in rows) >= len(rows) / 2, rows


def test_the_main_jobs_seven_stateful_systems_are_all_checked():
    rows = forced_and_periodic_steps(
        ROOT / "scenarios" / "platform_5dof_thrusters_pose_tracking.yaml"
    )
    classes = {cls for _, cls, _, moved in rows if moved}
    expected = {"ImuSamples", "BiasedSensor", "PoseSensor", "DqMekfImu",
                "SampledInertiaFreePoseTracker", "ThrusterAllocator", "PwmSchmitt"}  # fmt: skip
    assert classes >= expected, rows
