"""The ``simulation:`` section every scenario has, and the pydrake ``SimulatorConfig`` it
stands for."""

import dataclasses as dc

from pydrake.systems.analysis import SimulatorConfig

from dqdrake.config import one_of, positive

FIXED_STEP_INTEGRATORS = ("explicit_euler", "runge_kutta2")
INTEGRATORS = (
    *FIXED_STEP_INTEGRATORS,
    "runge_kutta3",
    "runge_kutta5",
    "bogacki_shampine3",
    "radau3",
    "implicit_euler",
)


@dc.dataclass
class Simulation:
    """How long and how to integrate: duration [s], a Drake integrator, its target accuracy
    (error-controlled integrators), its step bound [s], whether that bound is a fixed step
    (no error control; always for explicit_euler and runge_kutta2) and the loggers' period
    [s]."""

    duration: float = 10.0
    integrator: str = "runge_kutta3"
    accuracy: float = 1e-8
    max_step: float = 0.1
    fixed_step: bool = False
    log_period: float = 0.02

    def check(self, path: str = "simulation") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is valid."""
        for name in ("duration", "accuracy", "max_step", "log_period"):
            positive(getattr(self, name), f"{path}.{name}")
        one_of(self.integrator, INTEGRATORS, f"{path}.integrator")


def start_time(scenario) -> float:
    """When a scenario's run starts [s]: its ``start_time`` field if it has one, else 0."""
    return float(getattr(scenario, "start_time", 0.0))


def simulator_config(scenario) -> SimulatorConfig:
    """The pydrake ``SimulatorConfig`` of a scenario (apply it with ``ApplySimulatorConfig``;
    it also sets the context's time to the scenario's start time)."""
    sim = scenario.simulation
    return SimulatorConfig(
        integration_scheme=sim.integrator,
        max_step_size=sim.max_step,
        accuracy=sim.accuracy,
        use_error_control=not (sim.fixed_step or sim.integrator in FIXED_STEP_INTEGRATORS),
        start_time=start_time(scenario),
    )
