"""The chaser's flight computers (seed Chapters 3-5 and §4.7): the on-board side of a closed
loop around a :class:`dqdrake.orbit.ChaserStation`, one subdiagram per estimator/controller
choice, whose output is the control dual force f_c the station takes.

- :class:`TruthFlightComputer`: the controller alone on the true pose and dual velocity (the
  Chapter 3 and 5 loops, which assume both known).
- :class:`HeldPoseFlightComputer`: the velocity-free law (Theorem 2) on the pose measurements
  held between samples (§4.7).
- :class:`DqMekfFlightComputer`: the velocity-free DQ-MEKF (§4.4) estimating q_BD and w^B_B/D
  from the pose measurements, feeding the velocity-feedback law (Theorem 1, §4.7).

Each ends with the same actuation chain: the known-environment compensation of the Chapter 3
laws (their assumption iii: f_c = f^B - the environment's dual force, which the station gives
at ``environment_dual_force``), then an optional hold at the control rate (the control is
computed at the rate and held: a ZeroOrderHold), then an optional per-component limit (a
Saturation).

:class:`DqMekfEstimator` is the configuration of the on-board DQ-MEKF (a scenario's
``estimator:`` section); this module is loaded by ``yaml_load_typed``, so its annotations are
real types.
"""

import dataclasses as dc
from typing import Union

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder, System
from pydrake.systems.primitives import Adder, Demultiplexer, Gain, Saturation, ZeroOrderHold

from dqdrake.algebra import dq_from_pose
from dqdrake.config import (
    ConfigError,
    covariance_diagonal,
    positive,
    unit_quaternion,
    vector,
)
from dqdrake.control.inertia_free_tracker import InertiaFree, InertiaFreePoseTracker
from dqdrake.control.velocity_feedback import VelocityFeedback, VelocityFeedbackPoseTracker
from dqdrake.control.velocity_free import VelocityFree, VelocityFreePoseTracker
from dqdrake.estimation import DqMekf, initial_covariance
from dqdrake.orbit.chaser_plant import RigidBody
from dqdrake.orbit.environment_system import OrbitalEnvironmentConfig
from dqdrake.orbit.inertial_from_relative import InertialFromRelative
from dqdrake.systems import hold_first_sample

ControllerConfig = Union[VelocityFeedback, VelocityFree, InertiaFree]  # noqa: UP007
REFERENCE_PORTS = ("reference_pose", "reference_dual_velocity", "reference_dual_acceleration")
ESTIMATE_PORTS = ("mass_inertia_estimate", "disturbance_estimate")


@dc.dataclass
class DqMekfEstimator:
    """A velocity-free DQ-MEKF (§4.4) estimating q_BD and w^B_B/D = -b from the pose sensor's
    q_BD measurements (Eq. 130), for a velocity-feedback controller (§4.7). Covariance
    diagonals: P_tilde_0 (16, Eq. 128), Q (12, Eq. 127), R (8); the initial guess q_BD_0,
    r_BD_B_0 [m], b_omega_0 [rad/s], b_v_0 [m/s] (Table 11); the filter's rate [Hz]."""

    rate_hz: float = 100.0
    P_tilde_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    Q: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    R: np.ndarray = dc.field(default_factory=lambda: np.zeros(0))
    q_BD_0: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))
    r_BD_B_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_omega_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    b_v_0: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))

    def check(self, path: str = "estimator") -> None:
        """Raise ConfigError naming ``<path>.<field>`` unless every field is valid; makes the
        arrays numpy and q_BD_0 unit."""
        positive(self.rate_hz, f"{path}.rate_hz")
        self.P_tilde_0 = covariance_diagonal(self.P_tilde_0, 16, f"{path}.P_tilde_0")
        self.Q = covariance_diagonal(self.Q, 12, f"{path}.Q")
        self.R = covariance_diagonal(self.R, 8, f"{path}.R")
        self.q_BD_0 = unit_quaternion(self.q_BD_0, f"{path}.q_BD_0")
        for field in ("r_BD_B_0", "b_omega_0", "b_v_0"):
            setattr(self, field, vector(getattr(self, field), 3, f"{path}.{field}"))


def relative_pose_filter(e: DqMekfEstimator) -> DqMekf:
    """The velocity-free DQ-MEKF of q_BD (§4.4, §4.7) of a checked :class:`DqMekfEstimator`."""
    q_hat_0 = dq_from_pose(e.q_BD_0, r_B=e.r_BD_B_0)
    return DqMekf(
        q_hat_0,
        np.concatenate((e.b_omega_0, e.b_v_0)),
        initial_covariance(q_hat_0, np.diag(e.P_tilde_0)),
        np.diag(e.Q),
        np.diag(e.R),
        period=1.0 / e.rate_hz,
        measurement="pose",
    )


def pose_tracker(
    controller: ControllerConfig,
    body: RigidBody,
    environment: OrbitalEnvironmentConfig | None = None,
    initial_pose_error: np.ndarray | None = None,
    filter_period: float | None = None,
) -> System:
    """The tracking controller of a configuration for ``body``: Eq. (79), Eq. (82) (its
    filter at q_BD(0) = ``initial_pose_error`` for ``filter_initial_state: pose_error``, and
    sampled every ``filter_period`` for ``filter: zoh``) or Eq. (158)/(166) (the nonadaptive
    law handed the true f_d of ``environment``). The configurations are taken as checked."""
    if isinstance(controller, VelocityFeedback):
        return VelocityFeedbackPoseTracker.from_config(controller, body.mass, body.inertia)
    if isinstance(controller, VelocityFree):
        return VelocityFreePoseTracker.from_config(
            controller, body.mass, body.inertia, initial_pose_error, filter_period
        )
    if isinstance(controller, InertiaFree):
        f_d = environment.f_d if environment is not None else None
        return InertiaFreePoseTracker.from_config(controller, body.mass, body.inertia, f_d)
    raise TypeError(f"no pose tracker for {type(controller).__name__}")


def compensates_environment(
    controller: ControllerConfig, environment: OrbitalEnvironmentConfig | None
) -> bool:
    """Whether f_c = f^B - the environment (the Chapter 3 laws with a known environment; the
    inertia-free law models gravity itself)."""
    return environment is not None and environment.known and not isinstance(controller, InertiaFree)


class _ChaserFlightComputer(Diagram):
    """The part every chaser flight computer shares: the controller's reference inputs, the
    actuation chain and the exported outputs."""

    def _finish(
        self,
        builder: DiagramBuilder,
        controller: System,
        config: ControllerConfig,
        environment: OrbitalEnvironmentConfig | None,
        control_rate_hz: float,
        control_limit: np.ndarray | None,
        name: str,
        also_referenced: tuple[System, ...] = (),
    ) -> None:
        for port in REFERENCE_PORTS:
            builder.ExportInput(controller.GetInputPort(port), port)
            for system in also_referenced:
                if system.HasInputPort(port):
                    builder.ConnectInput(port, system.GetInputPort(port))
        control = controller.GetOutputPort("dual_force")
        if compensates_environment(config, environment):
            # Assumption iii of Chapter 3: f_c = f^B - (known external dual force).
            negate = builder.AddNamedSystem("negate_known", Gain(-1.0, 6))
            builder.ExportInput(negate.get_input_port(), "environment_dual_force")
            compensated = builder.AddNamedSystem("control_force", Adder(2, 6))
            builder.Connect(control, compensated.get_input_port(0))
            builder.Connect(negate.get_output_port(), compensated.get_input_port(1))
            control = compensated.get_output_port()
        positive(control_rate_hz, "control_rate_hz", allow_zero=True)
        if control_rate_hz > 0.0:
            hold = builder.AddNamedSystem("control_hold", ZeroOrderHold(1.0 / control_rate_hz, 6))
            builder.Connect(control, hold.get_input_port())
            control = hold.get_output_port()
        if control_limit is not None:
            limit = vector(control_limit, 6, "control_limit")
            if np.any(limit <= 0.0):
                raise ConfigError("control_limit must be six positive bounds [f (3), tau (3)]")
            saturation = builder.AddNamedSystem("control_limit", Saturation(-limit, limit))
            builder.Connect(control, saturation.get_input_port())
            control = saturation.get_output_port()
        builder.ExportOutput(control, "dual_force")
        for port in ESTIMATE_PORTS:
            if controller.HasOutputPort(port):
                builder.ExportOutput(controller.GetOutputPort(port), port)
        builder.BuildInto(self)
        self.set_name(name)


_ACTUATION_DOC = """
    ``environment_dual_force`` exists when the controller compensates a known environment
    (a Chapter 3 law with ``environment.known``) and must then be connected to the station's
    port of that name. ``dual_force`` is f_c (6): the law's output minus the known
    environment, held at ``control_rate_hz`` (> 0) and limited per component to
    +-``control_limit`` [N, N m] when given."""


class TruthFlightComputer(_ChaserFlightComputer):
    """The controller alone, on the true pose and dual velocity (Chapters 3 and 5).

    .. pydrake_system::

        name: TruthFlightComputer
        input_ports:
        - pose
        - dual_velocity
        - reference_pose
        - reference_dual_velocity
        - reference_dual_acceleration
        - environment_dual_force
        output_ports:
        - dual_force
        - mass_inertia_estimate
        - disturbance_estimate

    ``pose`` q_BI (8) and ``dual_velocity`` w^B_B/I (6) are the station's truth ports
    (``dual_velocity`` only for the laws that use it, not the velocity-free one); the reference
    ports carry q_DI, w^D_D/I and its derivative. ``mass_inertia_estimate`` and
    ``disturbance_estimate`` exist for the inertia-free law (v(M_hat), f_d_hat).
    """

    __doc__ += _ACTUATION_DOC

    def __init__(
        self,
        controller: ControllerConfig,
        body: RigidBody,
        environment: OrbitalEnvironmentConfig | None = None,
        control_rate_hz: float = 0.0,
        control_limit: np.ndarray | None = None,
        initial_pose_error: np.ndarray | None = None,
        name: str = "flight_computer",
    ) -> None:
        super().__init__()
        builder = DiagramBuilder()
        tracker = builder.AddNamedSystem(
            "controller", pose_tracker(controller, body, environment, initial_pose_error)
        )
        for port in ("pose", "dual_velocity"):
            if tracker.HasInputPort(port):
                builder.ExportInput(tracker.GetInputPort(port), port)
        self._finish(
            builder, tracker, controller, environment, control_rate_hz, control_limit, name
        )


class HeldPoseFlightComputer(_ChaserFlightComputer):
    """The velocity-free law (Theorem 2) on held pose measurements (§4.7).

    .. pydrake_system::

        name: HeldPoseFlightComputer
        input_ports:
        - pose_measurement
        - reference_pose
        - reference_dual_velocity
        - reference_dual_acceleration
        - environment_dual_force
        output_ports:
        - dual_force
        - measured_relative_pose

    ``pose_measurement`` is the station's [k, q_BD (8)]; a ZeroOrderHold at the sensor's rate
    ``measurement_rate_hz`` (starting with the sample taken at the start) holds it, and
    q_BI = q_DI q_BD (Eq. 54) of the held q_BD (``measured_relative_pose``) feeds the law.
    With ``filter: zoh`` the law's filter is sampled at the sensor's rate and takes q_BI of
    the measurement itself, which shows sample k at its instant (the hold still shows k - 1
    there), so it steps with sample k when the hold takes it.
    """

    __doc__ += _ACTUATION_DOC

    def __init__(
        self,
        controller: VelocityFree,
        body: RigidBody,
        measurement_rate_hz: float,
        environment: OrbitalEnvironmentConfig | None = None,
        control_rate_hz: float = 0.0,
        control_limit: np.ndarray | None = None,
        initial_pose_error: np.ndarray | None = None,
        name: str = "flight_computer",
    ) -> None:
        super().__init__()
        if not isinstance(controller, VelocityFree):
            raise ConfigError(
                f"controller !{type(controller).__name__} needs the dual velocity: on pose "
                "measurements alone use !VelocityFree (or a DqMekfFlightComputer)"
            )
        positive(measurement_rate_hz, "measurement_rate_hz")
        period = 1.0 / measurement_rate_hz
        builder = DiagramBuilder()
        tracker = builder.AddNamedSystem(
            "controller",
            pose_tracker(controller, body, environment, initial_pose_error, filter_period=period),
        )
        hold = builder.AddNamedSystem("pose_hold", hold_first_sample(ZeroOrderHold(period, 9)))
        measured = builder.AddNamedSystem("measured_pose", Demultiplexer([1, 8]))
        inertial = builder.AddNamedSystem("inertial_from_relative", InertialFromRelative())
        builder.ExportInput(hold.get_input_port(), "pose_measurement")
        builder.Connect(hold.get_output_port(), measured.get_input_port())
        builder.Connect(measured.get_output_port(1), inertial.GetInputPort("relative_pose"))
        builder.Connect(inertial.GetOutputPort("pose"), tracker.GetInputPort("pose"))
        builder.ExportOutput(measured.get_output_port(1), "measured_relative_pose")
        referenced: tuple[System, ...] = (inertial,)
        if tracker.HasInputPort("sampled_pose"):
            sample = builder.AddNamedSystem("sampled_pose", Demultiplexer([1, 8]))
            sampled = builder.AddNamedSystem("inertial_from_sample", InertialFromRelative())
            builder.ConnectInput("pose_measurement", sample.get_input_port())
            builder.Connect(sample.get_output_port(1), sampled.GetInputPort("relative_pose"))
            builder.Connect(sampled.GetOutputPort("pose"), tracker.GetInputPort("sampled_pose"))
            referenced += (sampled,)
        self._finish(
            builder,
            tracker,
            controller,
            environment,
            control_rate_hz,
            control_limit,
            name,
            also_referenced=referenced,
        )


class DqMekfFlightComputer(_ChaserFlightComputer):
    """The velocity-free DQ-MEKF feeding the velocity-feedback law (§4.7).

    .. pydrake_system::

        name: DqMekfFlightComputer
        input_ports:
        - pose_measurement
        - reference_pose
        - reference_dual_velocity
        - reference_dual_acceleration
        - environment_dual_force
        output_ports:
        - dual_force
        - estimated_relative_pose
        - estimated_relative_velocity

    ``pose_measurement`` is the station's [k, q_BD (8)]; the filter (``estimator``) estimates
    q_BD (``estimated_relative_pose``) and w^B_B/D (``estimated_relative_velocity``), and
    q_BI, w^B_B/I (Eqs. 54-55) of the estimates feed the law.
    """

    __doc__ += _ACTUATION_DOC

    def __init__(
        self,
        controller: VelocityFeedback,
        estimator: DqMekfEstimator,
        body: RigidBody,
        environment: OrbitalEnvironmentConfig | None = None,
        control_rate_hz: float = 0.0,
        control_limit: np.ndarray | None = None,
        name: str = "flight_computer",
    ) -> None:
        super().__init__()
        if not isinstance(controller, VelocityFeedback):
            raise ConfigError(
                f"the estimator feeds a !VelocityFeedback controller, got "
                f"!{type(controller).__name__}"
            )
        builder = DiagramBuilder()
        tracker = builder.AddNamedSystem("controller", pose_tracker(controller, body))
        mekf = builder.AddNamedSystem("estimator", relative_pose_filter(estimator))
        inertial = builder.AddNamedSystem("inertial_from_relative", InertialFromRelative())
        builder.ExportInput(mekf.GetInputPort("pose_measurement"), "pose_measurement")
        for port, target in (
            ("pose_estimate", "relative_pose"),
            ("dual_velocity_estimate", "relative_dual_velocity"),
        ):
            builder.Connect(mekf.GetOutputPort(port), inertial.GetInputPort(target))
        for port in ("pose", "dual_velocity"):
            builder.Connect(inertial.GetOutputPort(port), tracker.GetInputPort(port))
        builder.ExportOutput(mekf.GetOutputPort("pose_estimate"), "estimated_relative_pose")
        builder.ExportOutput(
            mekf.GetOutputPort("dual_velocity_estimate"), "estimated_relative_velocity"
        )
        self._finish(
            builder,
            tracker,
            controller,
            environment,
            control_rate_hz,
            control_limit,
            name,
            also_referenced=(inertial,),
        )


def connect_chaser_loop(builder: DiagramBuilder, reference: System, station: System, computer):
    """Wire a chaser flight computer between its station and the reference: the station's
    ``pose``, ``dual_velocity``, ``pose_measurement`` and ``environment_dual_force`` into the
    computer's inputs of those names (those it has), the reference's pose, dual velocity and
    dual acceleration into its ``reference_*`` inputs, the reference pose into the station's
    pose sensor (``reference_pose``, when it has one), and the computer's ``dual_force`` into
    the station."""
    for port in ("pose", "dual_velocity", "pose_measurement", "environment_dual_force"):
        if computer.HasInputPort(port):
            builder.Connect(station.GetOutputPort(port), computer.GetInputPort(port))
    for port in ("pose", "dual_velocity", "dual_acceleration"):
        builder.Connect(reference.GetOutputPort(port), computer.GetInputPort(f"reference_{port}"))
    if station.HasInputPort("reference_pose"):
        builder.Connect(reference.GetOutputPort("pose"), station.GetInputPort("reference_pose"))
    builder.Connect(computer.GetOutputPort("dual_force"), station.GetInputPort("dual_force"))
