"""The quadrotor of seed 001: a MultibodyPlant rigid body with four BLDC motor/propeller
rotors (§II) and the eigenaxis quaternion attitude controller (§III).

Functional core: :mod:`~dqdrake.quadrotor.parameters`, :mod:`~dqdrake.quadrotor.mixing`
(Eq. 16), :mod:`~dqdrake.quadrotor.motor` (Eqs. 5-8), :mod:`~dqdrake.quadrotor.control`
(Eqs. 21-32), :mod:`~dqdrake.quadrotor.metrics`. Systems: :mod:`~dqdrake.quadrotor.plant`,
:mod:`~dqdrake.quadrotor.controller`. Scenarios (``kind: quadrotor``):
:mod:`~dqdrake.quadrotor.scenario`.
"""
