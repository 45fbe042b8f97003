"""The quadrotor of the second seed (the quadrotor paper): a MultibodyPlant rigid body with
four BLDC motor/propeller rotors (§II) and the eigenaxis quaternion attitude controller (§III).

Functional core: :mod:`~dqdrake.quadrotor.parameters`, :mod:`~dqdrake.quadrotor.mixing`
(Eq. 16), :mod:`~dqdrake.quadrotor.motor` (Eqs. 5-8), :mod:`~dqdrake.quadrotor.control_law`
(Eqs. 21-32). Systems: :mod:`~dqdrake.quadrotor.plant` (motors, rotor aerodynamics),
:mod:`~dqdrake.quadrotor.controller` (the law), and the
:class:`~dqdrake.quadrotor.station.QuadrotorStation` that composes the vehicle's truth side.
Its flight computer is :class:`dqdrake.quadrotor.flight_computer.QuadrotorFlightComputer`; the
scenarios (``kind: quadrotor``) are :mod:`dqdrake.quadrotor.scenario`.
"""

from dqdrake.quadrotor.controller import REFERENCE_SIZE, AttitudePositionControl, ControlLaw
from dqdrake.quadrotor.flight_computer import QuadrotorFlightComputer
from dqdrake.quadrotor.parameters import N_ROTORS, QuadrotorParameters
from dqdrake.quadrotor.plant import AirframeState, BldcMotors, RotorAerodynamics
from dqdrake.quadrotor.station import QuadrotorInitialState, QuadrotorStation

__all__ = [
    "N_ROTORS",
    "REFERENCE_SIZE",
    "AirframeState",
    "AttitudePositionControl",
    "BldcMotors",
    "ControlLaw",
    "QuadrotorFlightComputer",
    "QuadrotorInitialState",
    "QuadrotorParameters",
    "QuadrotorStation",
    "RotorAerodynamics",
]
