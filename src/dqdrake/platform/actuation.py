"""The platform's actuation (seed §6.3-§6.5): the thruster LP + PWM/Schmitt
(:class:`ThrusterActuation`) or the VSCMG steering + wheel spin-up (:class:`VscmgActuation`),
each a subdiagram whose outputs are the station's command inputs."""

import numpy as np
from pydrake.systems.framework import (
    Diagram,
    DiagramBuilder,
)
from pydrake.systems.primitives import Demultiplexer

from dqdrake.platform.allocation import (
    PwmSchmitt,
    ThrusterAllocation,
    ThrusterAllocator,
    VscmgAllocation,
    VscmgAllocator,
)
from dqdrake.platform.control_interface import AllocationCommand, WheelSpinUp
from dqdrake.platform.parameters import PlatformParameters
from dqdrake.units import RPM


class ThrusterActuation(Diagram):
    """The control dual force to valve commands (§6.4-§6.6): the allocators' command u, the
    LP at its rate, then PWM + Schmitt trigger.

    .. pydrake_system::

        name: ThrusterActuation
        input_ports:
        - dual_force
        - q_SI
        output_ports:
        - valve_command
        - force_torque_command
        - thrust_command
        - lp_status
        - first_infeasible_time
        - duty_cycle

    ``dual_force``: f^S_c = [f, tau] (6); ``q_SI``: the on-board attitude (4); with a plume
    ``keep_out`` also ``pose``, the estimated pose (8, CR's height included), and the output
    ``plume_hits`` (:class:`ThrusterAllocator`). The command is zero before ``on_after`` [s];
    ``plant_time_step``: the valves' sampling step (the open fraction of each step is
    commanded; 0: a continuous plant, 0/1 commands).

    Attributes: ``measurements``, the station's output ports it reads (none); ``commands``, its
    outputs that are the station's inputs (``valve_command``), each of the same name.
    """

    def __init__(
        self,
        actuators: ThrusterAllocation | None = None,
        parameters: PlatformParameters | None = None,
        configuration: str = "5dof",
        on_after: float = 0.0,
        plant_time_step: float = 1e-3,
    ) -> None:
        super().__init__()
        a = actuators or ThrusterAllocation()
        p = parameters or PlatformParameters()
        builder = DiagramBuilder()
        command = builder.AddNamedSystem(
            "allocation_command", AllocationCommand(configuration, on_after)
        )
        T_max = np.asarray(p.T_max, float)
        keep_out = a.keep_out if a.keep_out is not None and a.keep_out.enforce else None
        allocator = builder.AddNamedSystem(
            "thruster_allocator", ThrusterAllocator.from_config(a, p, configuration)
        )
        pwm = builder.AddNamedSystem(
            "pwm_schmitt",
            PwmSchmitt(T_max, a.T_on, a.T_off, a.carrier_hz,
                       step=plant_time_step if plant_time_step > 0.0 else None),
        )  # fmt: skip
        builder.ExportInput(command.GetInputPort("dual_force"), "dual_force")
        builder.ExportInput(command.GetInputPort("q_SI"), "q_SI")
        builder.ConnectInput("q_SI", allocator.GetInputPort("q_SI"))
        if keep_out is not None:
            builder.ExportInput(allocator.GetInputPort("pose"), "pose")
            builder.ExportOutput(allocator.GetOutputPort("plume_hits"), "plume_hits")
        builder.Connect(command.GetOutputPort("force_torque_command"),
                        allocator.GetInputPort("force_torque_command"))  # fmt: skip
        builder.Connect(allocator.GetOutputPort("thrust_command"), pwm.get_input_port())
        builder.ExportOutput(pwm.GetOutputPort("valve_command"), "valve_command")
        builder.ExportOutput(command.GetOutputPort("force_torque_command"), "force_torque_command")
        for port in ("thrust_command", "lp_status", "first_infeasible_time"):
            builder.ExportOutput(allocator.GetOutputPort(port), port)
        builder.ExportOutput(pwm.GetOutputPort("duty_cycle"), "duty_cycle")
        builder.BuildInto(self)
        self.measurements, self.commands = (), ("valve_command",)


class VscmgActuation(Diagram):
    """The control torque to gimbal-rate and wheel-acceleration commands (§6.3, §6.6): the
    steering law at its rate on the measured gimbal angles and wheel speeds, after the wheel
    spin-up (§6.7.2) when there is one.

    .. pydrake_system::

        name: VscmgActuation
        input_ports:
        - dual_force
        - q_SI
        - omega_SI_S
        - gamma_measurement
        - Omega_measurement
        output_ports:
        - gimbal_rate_command
        - wheel_acceleration_command
        - force_torque_command
        - allocation_diagnostics

    ``dual_force``: f^S_c (6); ``q_SI`` (4) and ``omega_SI_S`` (3): the on-board attitude and
    rate; ``gamma_measurement``, ``Omega_measurement``: the station's encoders and Hall sensors
    [k, z (4)]. The torque is zero before ``on_after`` [s], when the spin-up (if any) ends.

    Attributes: ``measurements``, the station's output ports it reads (``gamma_measurement``,
    ``Omega_measurement``); ``commands``, its outputs that are the station's inputs
    (``gimbal_rate_command``, ``wheel_acceleration_command``), each of the same name.
    """

    def __init__(
        self,
        actuators: VscmgAllocation | None = None,
        parameters: PlatformParameters | None = None,
        configuration: str = "3dof",
        on_after: float = 0.0,
    ) -> None:
        super().__init__()
        a = actuators or VscmgAllocation()
        p = parameters or PlatformParameters()
        builder = DiagramBuilder()
        command = builder.AddNamedSystem(
            "allocation_command", AllocationCommand(configuration, on_after)
        )
        allocator = builder.AddNamedSystem(
            "vscmg_allocator",
            VscmgAllocator.from_config(a, p, configuration),
        )
        builder.ExportInput(command.GetInputPort("dual_force"), "dual_force")
        builder.ExportInput(command.GetInputPort("q_SI"), "q_SI")
        builder.ConnectInput("q_SI", allocator.GetInputPort("q_SI"))
        builder.ExportInput(allocator.GetInputPort("omega_SI_S"), "omega_SI_S")
        builder.Connect(command.GetOutputPort("torque_command"),
                        allocator.GetInputPort("torque_command"))  # fmt: skip
        measured = {}
        for port in ("gamma", "Omega"):
            split = builder.AddNamedSystem(f"{port}_value", Demultiplexer([1, 4]))
            builder.ExportInput(split.get_input_port(), f"{port}_measurement")
            measured[port] = split.get_output_port(1)
            builder.Connect(measured[port], allocator.GetInputPort(port))
        commands = allocator
        if a.spin_up_rpm > 0.0:
            operational = np.asarray(a.operational, float)
            commands = builder.AddNamedSystem(
                "wheel_spin_up",
                WheelSpinUp(on_after, a.spin_up_rpm * RPM * operational, a.spin_up_acceleration),
            )
            for port in ("gimbal_rate_command", "wheel_acceleration_command"):
                builder.Connect(allocator.GetOutputPort(port), commands.GetInputPort(port))
            builder.Connect(measured["Omega"], commands.GetInputPort("Omega"))
        for port in ("gimbal_rate_command", "wheel_acceleration_command"):
            builder.ExportOutput(commands.GetOutputPort(port), port)
        builder.ExportOutput(command.GetOutputPort("force_torque_command"), "force_torque_command")
        builder.ExportOutput(allocator.GetOutputPort("diagnostics"), "allocation_diagnostics")
        builder.BuildInto(self)
        self.measurements = ("gamma_measurement", "Omega_measurement")
        self.commands = ("gimbal_rate_command", "wheel_acceleration_command")


def make_actuation(
    actuators,
    parameters: PlatformParameters,
    configuration: str,
    on_after: float,
    plant_time_step: float,
) -> Diagram:
    """:class:`ThrusterActuation` or :class:`VscmgActuation`, by the type of ``actuators``."""
    if isinstance(actuators, ThrusterAllocation):
        return ThrusterActuation(actuators, parameters, configuration, on_after, plant_time_step)
    if isinstance(actuators, VscmgAllocation):
        return VscmgActuation(actuators, parameters, configuration, on_after)
    raise TypeError(f"unknown actuators {type(actuators).__name__}")
