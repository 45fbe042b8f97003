"""The seed's §3.3.1 rigid body and its desired motion, shared by the control and analysis
tests: mass 1 kg, inertia diag(1, 0.63, 0.85) kg m², and w^D_{D/I} with amplitudes 0.1, 0.2,
0.3 (rad/s, and -0.1, -0.2, -0.3 m/s), 0.1 Hz, the phases of
scenarios/rigid_body_sinusoidal_tracking.yaml."""

import numpy as np

from dqdrake.control import SinusoidalDualVelocity

MASS, INERTIA = 1.0, np.diag([1.0, 0.63, 0.85])
PROFILE = SinusoidalDualVelocity(
    omega_amplitude=np.array([0.1, 0.2, 0.3]),
    omega_frequency=np.full(3, 0.1),
    omega_phase=np.radians([0.0, 45.0, 90.0]),
    v_amplitude=-np.array([0.1, 0.2, 0.3]),
    v_frequency=np.full(3, 0.1),
    v_phase=np.radians([30.0, 60.0, 90.0]),
)
