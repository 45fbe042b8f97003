"""What every part of the platform's on-board computer shares: its 100 Hz cycle
(``CONTROL_PERIOD``, seed §6.7), the holds that read a signal once per cycle, and the wiring
of ports by name (a part's input ports are named as the station's outputs it reads, its outputs
as the station's inputs)."""

from pydrake.systems.framework import (
    DiagramBuilder,
    OutputPort,
)
from pydrake.systems.primitives import ZeroOrderHold

from dqdrake.systems import hold_first_sample

CONTROL_PERIOD = 0.01  # the on-board computer's cycle [s] (§6.7: 100 Hz)


def input_names(system) -> tuple[str, ...]:
    return tuple(system.get_input_port(i).get_name() for i in range(system.num_input_ports()))


def on_board_hold(builder: DiagramBuilder, name: str, source: OutputPort, sink) -> None:
    """``source`` -> a ZeroOrderHold ``<name>_hold`` at the 100 Hz cycle, holding its t0 sample
    from the start -> ``sink`` (an input port)."""
    hold = builder.AddNamedSystem(
        f"{name}_hold", hold_first_sample(ZeroOrderHold(CONTROL_PERIOD, source.size()))
    )
    builder.Connect(source, hold.get_input_port())
    builder.Connect(hold.get_output_port(), sink)


def connect_by_name(builder: DiagramBuilder, source, sink, names) -> None:
    """Connect ``source``'s output port to ``sink``'s input port of the same name, for each
    of ``names`` (e.g. a flight computer's ``measurements`` from a station, its ``commands``
    to the station)."""
    for name in names:
        builder.Connect(source.GetOutputPort(name), sink.GetInputPort(name))
