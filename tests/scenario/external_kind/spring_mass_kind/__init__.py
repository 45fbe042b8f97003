"""A scenario kind that dqdrake does not ship: a mass on a spring, x'' = -(k / m) x, as a user's
own package would add it (its entry point is in the dist-info folder beside this package)."""

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LinearSystem

from dqdrake.config import positive, vector
from dqdrake.scenario import ScenarioHeader, ScenarioKind, Simulation
from dqdrake.systems import add_logs, add_run_monitor


@dc.dataclass
class SpringMassScenario(ScenarioHeader):
    kind: str = "spring_mass"
    mass: float = 1.0
    stiffness: float = 1.0
    x_0: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0]))
    simulation: Simulation = dc.field(default_factory=Simulation)


def validate(s: SpringMassScenario) -> SpringMassScenario:
    s.check_header()
    positive(s.mass, "mass")
    positive(s.stiffness, "stiffness")
    s.x_0 = vector(s.x_0, 2, "x_0")
    s.simulation.check("simulation")
    return s


def build_diagram(s: SpringMassScenario):
    builder = DiagramBuilder()
    A = np.array([[0.0, 1.0], [-s.stiffness / s.mass, 0.0]])
    plant = builder.AddNamedSystem(
        "spring_mass", LinearSystem(A, np.zeros((2, 0)), np.eye(2), np.zeros((2, 0)))
    )
    plant.configure_default_state(s.x_0)  # the default context starts at x_0
    add_logs(builder, {"state": plant.get_output_port()}, s.simulation.log_period)
    add_run_monitor(builder, {"state": plant.get_output_port()}, s.simulation.log_period)
    return builder.Build()


def metrics(s: SpringMassScenario, logs: dict, times) -> dict:
    x, v = logs["state"][-1]
    energy = 0.5 * s.mass * v**2 + 0.5 * s.stiffness * x**2
    energy_0 = 0.5 * s.mass * s.x_0[1] ** 2 + 0.5 * s.stiffness * s.x_0[0] ** 2
    return {"final_position_m": float(x), "energy_drift_j": float(energy - energy_0)}


def write_outputs(result, s, out_dir, plots, replay) -> None:
    """No plots: summary.json and log.npz are the CLI's."""


SPRING_MASS = ScenarioKind(
    name="spring_mass",
    schema=SpringMassScenario,
    required_keys=("kind", "name", "simulation"),
    validate=validate,
    build_diagram=build_diagram,
    metrics=metrics,
    write_outputs=write_outputs,
)
