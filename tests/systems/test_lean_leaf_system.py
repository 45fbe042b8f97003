"""LeanLeafSystem: the simulator's witness query of a Python system stays in C++ (pybind11
looks the override up once per class, not at every query), a subclass with witness functions
still gives them, every instantiation is a LeafSystem of its scalar, and every Python system
of the package derives from it."""

import ast
from pathlib import Path

import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.symbolic import Expression
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import (
    DiagramBuilder,
    LeafSystem,
    LeafSystem_,
    PublishEvent,
    WitnessFunctionDirection,
)

from dqdrake.systems import LeanLeafSystem, LeanLeafSystem_
from tests.override_lookups import counting_lookups

SOURCE = Path(__file__).parents[2] / "src" / "dqdrake"


def lookups_per_query(base, queries: int = 20) -> float:
    """How often pybind11 looks DoGetWitnessFunctions up on a system of class ``base`` per
    witness query of its diagram (counted by the system's attribute access)."""

    Counting = counting_lookups(base, "DoGetWitnessFunctions")
    builder = DiagramBuilder()
    builder.AddSystem(Counting())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    for _ in range(queries):
        assert diagram.GetWitnessFunctions(context) == []
    return Counting.lookups / queries


def test_the_witness_query_of_a_lean_system_does_not_look_up_its_override_each_time():
    assert lookups_per_query(LeafSystem) == 1.0  # pydrake's base: at every query
    assert lookups_per_query(LeanLeafSystem) <= 1 / 20  # once for the class


class Bouncer(LeanLeafSystem):
    """A witness (x(t) = 0.25 - t) and its publish event: the override is still asked."""

    def __init__(self) -> None:
        super().__init__()
        self.crossings = []
        self._witness = self.MakeWitnessFunction(
            "crossing",
            WitnessFunctionDirection.kPositiveThenNonPositive,
            lambda context: 0.25 - context.get_time(),
            PublishEvent(lambda context, event: self.crossings.append(context.get_time())),
        )

    def DoGetWitnessFunctions(self, context):
        return [self._witness]


def test_a_lean_system_with_witness_functions_gives_them_to_the_simulator():
    builder = DiagramBuilder()
    builder.AddSystem(Bouncer())
    diagram = builder.Build()
    system = diagram.GetSystems()[0]
    assert len(diagram.GetWitnessFunctions(diagram.CreateDefaultContext())) == 1
    simulator = Simulator(diagram)
    simulator.get_mutable_context().SetAccuracy(1e-10)
    simulator.get_mutable_integrator().set_maximum_step_size(0.1)
    simulator.AdvanceTo(0.5)
    assert system.crossings == [pytest.approx(0.25, abs=1e-6)]


@pytest.mark.parametrize("T", [float, AutoDiffXd, Expression])
def test_each_instantiation_is_a_leaf_system_of_its_scalar(T):
    assert issubclass(LeanLeafSystem_[T], LeafSystem_[T])
    system = LeanLeafSystem_[T]()
    assert system.GetWitnessFunctions(system.CreateDefaultContext()) == []
    assert LeanLeafSystem is LeanLeafSystem_[float]


def _direct_leaf_system_bases():
    """(file, class) of each class in the package whose base is pydrake's LeafSystem itself."""
    found = []
    for path in sorted(SOURCE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ClassDef):
                for base in node.bases:
                    name = base.value if isinstance(base, ast.Subscript) else base
                    if isinstance(name, ast.Name) and name.id in ("LeafSystem", "LeafSystem_"):
                        found.append((path.relative_to(SOURCE).as_posix(), node.name))
    return found


def test_every_python_system_of_the_package_derives_from_the_lean_base():
    assert _direct_leaf_system_bases() == []
