"""The platform's on-board computer (seed §6.6-§6.7): :class:`PlatformFlightComputer`,
navigation, control law and actuation wired at 100 Hz, and :func:`connect_platform_loop`,
which wires it between a :class:`~dqdrake.platform.PlatformStation` and the reference."""

from pydrake.systems.framework import (
    Diagram,
    DiagramBuilder,
)

from dqdrake.control import InertiaFree
from dqdrake.platform.actuation import make_actuation
from dqdrake.platform.control_law import REFERENCE_INPUTS, PlatformControlLaw
from dqdrake.platform.navigation import PlatformNavigation
from dqdrake.platform.on_board import connect_by_name
from dqdrake.platform.parameters import PlatformParameters
from dqdrake.platform.station import PlatformSensorsConfig, connect_unused_commands


def connect_platform_loop(builder: DiagramBuilder, reference, station, computer) -> None:
    """Wire a :class:`PlatformFlightComputer` between its station and the reference: the
    station's ``measurements`` into the computer, the reference's pose, dual velocity and
    dual acceleration into its ``reference_*`` inputs, its ``commands`` into the station, and
    the station's other commands held (:func:`connect_unused_commands`)."""
    connect_by_name(builder, station, computer, computer.measurements)
    for port in ("pose", "dual_velocity", "dual_acceleration"):
        builder.Connect(reference.GetOutputPort(port), computer.GetInputPort(f"reference_{port}"))
    connect_by_name(builder, computer, station, computer.commands)
    connect_unused_commands(builder, station, computer.commands)


class PlatformFlightComputer(Diagram):
    """The on-board computer of a platform experiment: :class:`PlatformNavigation`, then
    :class:`PlatformControlLaw`, then the actuation (:class:`ThrusterActuation` or
    :class:`VscmgActuation`).

    .. pydrake_system::

        name: PlatformFlightComputer
        input_ports:
        - <the station's measurement ports the estimator and the actuation read>
        - reference_pose
        - reference_dual_velocity
        - reference_dual_acceleration
        output_ports:
        - <the commands: valve_command, or gimbal_rate_command and wheel_acceleration_command>
        - <every output of the navigation, the law and the actuation but the commands>

    Inputs are named as the station's outputs (``measurements``: their names) and as a
    :class:`dqdrake.platform.PlatformReference`'s, prefixed ``reference_``; outputs as the
    station's inputs (``commands``), plus what the parts report (the estimator's outputs,
    ``dual_force``, ``mass_inertia_estimate``, ``force_torque_command``, the LP status, ...).
    Subsystems: ``navigation``, ``control_law``, ``actuation``. Attributes: ``measurements``
    (navigation's and actuation's) and ``commands`` (actuation's), the station's port names
    it reads and drives (:func:`connect_platform_loop` wires them). ``controller``: a checked
    :class:`~dqdrake.control.InertiaFree` (e.g. :func:`~dqdrake.platform.control_law.platform_law`);
    ``on_after`` [s]: when the controller is switched on (no command before, the adaptation
    frozen).
    """

    def __init__(
        self,
        estimator,
        controller: InertiaFree,
        actuators,
        configuration: str,
        sensors: PlatformSensorsConfig | None = None,
        parameters: PlatformParameters | None = None,
        plant_time_step: float = 1e-3,
        on_after: float = 0.0,
    ) -> None:
        super().__init__()
        parameters = parameters or PlatformParameters()
        builder = DiagramBuilder()
        navigation = builder.AddNamedSystem(
            "navigation", PlatformNavigation(estimator, sensors, parameters)
        )
        law = builder.AddNamedSystem("control_law", PlatformControlLaw(controller, on_after))
        actuation = builder.AddNamedSystem(
            "actuation",
            make_actuation(actuators, parameters, configuration, on_after, plant_time_step),
        )
        for port in ("pose", "dual_velocity"):
            builder.Connect(navigation.GetOutputPort(port), law.GetInputPort(port))
        builder.Connect(law.GetOutputPort("dual_force"), actuation.GetInputPort("dual_force"))
        for port in ("q_SI", "omega_SI_S"):
            if actuation.HasInputPort(port):
                builder.Connect(navigation.GetOutputPort(port), actuation.GetInputPort(port))
        if actuation.HasInputPort("pose"):  # the plume keep-out: the estimate, height included
            estimate = "pose_estimate" if navigation.HasOutputPort("pose_estimate") else "pose"
            builder.Connect(navigation.GetOutputPort(estimate), actuation.GetInputPort("pose"))
        # The station's measurements (the actuation's encoder and Hall ports too) and the
        # reference are the computer's inputs.
        self.measurements = navigation.measurements + actuation.measurements
        self.commands = actuation.commands
        for name in self.measurements:
            part = navigation if navigation.HasInputPort(name) else actuation
            builder.ExportInput(part.GetInputPort(name), name)
        for name, _ in REFERENCE_INPUTS:
            builder.ExportInput(law.GetInputPort(name), name)
        for part, skip in ((navigation, ("pose", "dual_velocity", "q_SI", "omega_SI_S")),
                           (law, ()), (actuation, ())):  # fmt: skip
            for i in range(part.num_output_ports()):
                port = part.get_output_port(i)
                if port.get_name() not in skip:
                    builder.ExportOutput(port, port.get_name())
        builder.BuildInto(self)
