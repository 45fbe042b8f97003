"""Every output port of every system in every shipped scenario declares what it reads: along a
short run, each vector output's cached value equals its value recomputed in a copy of the
context with caching disabled. A port whose ``prerequisites_of_calc`` misses something it
reads (the time, a state, an input) keeps a stale value here and fails.

And every output port declared in the package names its prerequisites (the default, "all
sources", hides what a port reads and makes it recompute at every time step)."""

import ast
from pathlib import Path

import numpy as np
import pytest
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import Diagram, PortDataType

from dqdrake.scenario import build_diagram, load_scenario, simulator_config, start_time

ROOT = Path(__file__).parents[2]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))
# Inside sensor and on-board periods, on their instants, and after several plant steps.
CHECK_TIMES = (0.0, 0.013, 0.1, 0.2371, 0.31)  # [s] after the start


def leaf_systems(diagram: Diagram, path: str = ""):
    for system in diagram.GetSystems():
        name = f"{path}/{system.get_name()}"
        if isinstance(system, Diagram):
            yield from leaf_systems(system, name)
        else:
            yield name, system


def stale_outputs(diagram: Diagram, root) -> dict[str, float]:
    """{system/port: max |cached - recomputed|} over the vector outputs that differ."""
    fresh = root.Clone()
    fresh.DisableCaching()
    stale = {}
    for name, system in leaf_systems(diagram):
        cached_context = system.GetMyContextFromRoot(root)
        fresh_context = system.GetMyContextFromRoot(fresh)
        for i in range(system.num_output_ports()):
            port = system.get_output_port(i)
            if port.get_data_type() != PortDataType.kVectorValued:
                continue
            cached, recomputed = port.Eval(cached_context), port.Eval(fresh_context)
            if not np.array_equal(cached, recomputed):
                stale[f"{name}:{port.get_name()}"] = float(np.max(np.abs(cached - recomputed)))
    return stale


def check_along_run(diagram, scenario) -> dict[str, float]:
    simulator = Simulator(diagram)
    ApplySimulatorConfig(simulator_config(scenario), simulator)
    t0 = start_time(scenario)
    simulator.get_mutable_context().SetTime(t0)
    simulator.Initialize()
    stale = {}
    for t in CHECK_TIMES:
        simulator.AdvanceTo(t0 + t)
        # A first evaluation fills the caches; the copy's recomputation is the reference.
        stale.update(stale_outputs(diagram, simulator.get_context()))
    return stale


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_no_output_is_stale(path):
    scenario = load_scenario(path)
    assert check_along_run(build_diagram(scenario), scenario) == {}


def undeclared_output_ports(source: str) -> list[tuple[int, str]]:
    """(line, port name) of each Declare{Vector,Abstract}OutputPort call in ``source``
    without prerequisites (neither the keyword nor the fourth positional argument)."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and node.func.attr in ("DeclareVectorOutputPort", "DeclareAbstractOutputPort")
            and "prerequisites_of_calc" not in {k.arg for k in node.keywords}
            and len(node.args) < 4
        ):
            found.append((node.lineno, ast.unparse(node.args[0]) if node.args else "?"))
    return found


def test_undeclared_output_ports_are_found():
    source = (
        "self.DeclareVectorOutputPort('a', 3, calc)\n"
        "self.DeclareVectorOutputPort('b', 3, calc, {self.time_ticket()})\n"
        "self.DeclareAbstractOutputPort('c', alloc, calc, prerequisites_of_calc={t})\n"
    )
    assert undeclared_output_ports(source) == [(1, "'a'")]


def test_every_output_port_declares_its_prerequisites():
    undeclared = [
        f"{path.relative_to(ROOT)}:{line} {name}"
        for path in sorted((ROOT / "src").rglob("*.py"))
        for line, name in undeclared_output_ports(path.read_text())
    ]
    assert undeclared == []
