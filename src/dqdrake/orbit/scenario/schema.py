"""The schema of a closed-loop scenario (``kind: orbit``): a rigid body or an orbiting chaser
tracking a reference (seed Chapters 3-5, §4.7).

A scenario file is one :class:`OrbitScenario`, loaded with ``yaml_load_typed``. Each section is the
configuration of its model: ``body`` of the chaser plant, ``initial_state`` of the station,
``reference`` of the sinusoidal or orbital reference, ``environment`` of the orbital
environment, ``pose_sensor`` of the pose sensor, ``controller`` of the tracking law,
``estimator`` of the on-board DQ-MEKF. Choices between models are tagged unions, e.g.
``controller: !VelocityFree {kp: 0.2, kd: 0.4, kf: 10.0}``. Angles given in degrees end in
``_deg``; everything else is SI.
"""

import dataclasses as dc
from typing import Optional, Union

import numpy as np

from dqdrake.config import ConfigError, identifier, positive, vector
from dqdrake.control.reference import SinusoidalReference
from dqdrake.control.velocity_feedback import VelocityFeedback
from dqdrake.control.velocity_free import VelocityFree
from dqdrake.orbit.chaser_plant import RigidBody
from dqdrake.orbit.environment_system import OrbitalEnvironmentConfig
from dqdrake.orbit.flight_computer import ControllerConfig, DqMekfEstimator
from dqdrake.orbit.station import RelativeInitialState
from dqdrake.orbit.target_reference import OrbitalReference
from dqdrake.scenario.header import ScenarioHeader
from dqdrake.scenario.simulation_config import Simulation
from dqdrake.sensors.pose_sensor import PoseSensorConfig


@dc.dataclass
class Branch:
    """One closed loop of a comparison scenario: its own chaser, sensors, estimator and
    controller, sharing the reference (and the sensor noise) with the other branches.
    ``name`` prefixes its logs and metrics."""

    name: str = ""
    controller: ControllerConfig = dc.field(default_factory=VelocityFeedback)
    estimator: Optional[DqMekfEstimator] = None  # noqa: UP045


@dc.dataclass
class OrbitScenario(ScenarioHeader):
    """A closed loop: ``control_rate_hz`` > 0 computes f_c at that rate and holds it;
    ``control_limit`` bounds each of its six components [N, N m]; ``branches`` fly several
    loops side by side (each then has its controller and estimator); ``steady_state_after``
    [s] > 0 adds the §4.7 steady-state metrics."""

    kind: str = "orbit"
    body: RigidBody = dc.field(default_factory=RigidBody)
    initial_state: RelativeInitialState = dc.field(default_factory=RelativeInitialState)
    reference: Union[SinusoidalReference, OrbitalReference] = dc.field(  # noqa: UP007
        default_factory=SinusoidalReference
    )
    environment: Optional[OrbitalEnvironmentConfig] = None  # noqa: UP045
    controller: ControllerConfig = dc.field(default_factory=VelocityFeedback)
    pose_sensor: Optional[PoseSensorConfig] = None  # noqa: UP045
    estimator: Optional[DqMekfEstimator] = None  # noqa: UP045
    control_rate_hz: float = 0.0
    control_limit: Optional[np.ndarray] = None  # noqa: UP045
    branches: list[Branch] = dc.field(default_factory=list)
    steady_state_after: float = 0.0
    simulation: Simulation = dc.field(default_factory=Simulation)

    def loops(self) -> list[Branch]:
        """The closed loops: the branches, or one unnamed loop of controller and estimator."""
        return self.branches or [Branch("", self.controller, self.estimator)]


LOOP_KEYS = ("name", "body", "initial_state", "reference", "controller", "simulation")


def required_keys_of(raw: dict) -> tuple[str, ...]:
    """The required keys: branches carry their own controllers."""
    return tuple(k for k in LOOP_KEYS if not (k == "controller" and "branches" in raw))


def validate(scenario: OrbitScenario) -> OrbitScenario:
    """Check every section (each one's ``check``) and what ties them together; returns the
    scenario with arrays as numpy and quaternions unit."""
    scenario.check_header(start_time_allowed=False)
    scenario.body.check("body")
    scenario.initial_state.check("initial_state")
    scenario.reference.check("reference")
    if scenario.environment is not None:
        scenario.environment.check("environment")
        if not isinstance(scenario.reference, OrbitalReference):
            raise ConfigError("environment needs an orbital reference (!OrbitalReference)")

    names = [b.name for b in scenario.branches]
    for i, branch in enumerate(scenario.branches):
        identifier(branch.name, f"branches[{i}].name")
        if names.count(branch.name) > 1:
            raise ConfigError(f"branches[{i}].name {branch.name!r} is used twice")
    if scenario.pose_sensor is not None:
        scenario.pose_sensor.check("pose_sensor")
    for i, loop in enumerate(scenario.loops()):
        where = f"branches[{i}]." if scenario.branches else ""
        loop.controller.check(f"{where}controller")
        if loop.estimator is not None:
            loop.estimator.check(f"{where}estimator")
            if scenario.pose_sensor is None:
                raise ConfigError(f"{where}estimator needs a pose_sensor to feed it")
            if not isinstance(loop.controller, VelocityFeedback):
                raise ConfigError(
                    f"{where}estimator feeds a !VelocityFeedback controller, got "
                    f"!{type(loop.controller).__name__}"
                )
        elif scenario.pose_sensor is not None and not isinstance(loop.controller, VelocityFree):
            raise ConfigError(
                f"{where}controller !{type(loop.controller).__name__} needs the dual velocity: "
                "with a pose_sensor, give it an estimator (or use !VelocityFree)"
            )
        if (
            isinstance(loop.controller, VelocityFree)
            and loop.controller.filter == "zoh"
            and scenario.pose_sensor is None
        ):
            raise ConfigError(
                f"{where}controller.filter zoh samples the pose measurements at their rate: "
                "give a pose_sensor (or use filter: continuous)"
            )
    positive(scenario.control_rate_hz, "control_rate_hz", allow_zero=True)
    if scenario.control_limit is not None:
        limit = vector(scenario.control_limit, 6, "control_limit")
        if np.any(limit <= 0.0):
            raise ConfigError("control_limit must be six positive bounds [f (3) N, tau (3) N m]")
        scenario.control_limit = limit
    positive(scenario.steady_state_after, "steady_state_after", allow_zero=True)
    scenario.simulation.check("simulation")
    return scenario
