# Seed §3.3.1: a free rigid body tracks a demanding sinusoidal pose reference with the
# velocity-feedback pose-tracking controller of Theorem 1 (Eq. 79). Figures 7-9 of the seed.
kind: orbit
name: rigid_body_sinusoidal_tracking
description: >-
  Rigid body (m = 1 kg, I = diag(1, 0.63, 0.85) kg m^2), no external forces, tracking a
  sinusoidal dual velocity reference with velocity feedback (kp = 0.2, kd = 0.4).
seed: 1
body:
  mass: 1.0
  inertia: [[1.0, 0.0, 0.0], [0.0, 0.63, 0.0], [0.0, 0.0, 0.85]]
initial_state:
  q_BD: [0.3320, 0.4618, 0.1917, 0.7999]
  r_BD_B: [20.0, 20.0, 10.0]
  omega_BD_B: [-0.1, 0.2, -0.3]
  v_BD_B: [0.1, -0.2, 0.3]
reference: !SinusoidalReference
  q_DI_0: [1.0, 0.0, 0.0, 0.0]
  r_DI_I_0: [0.0, 0.0, 0.0]
  omega_amplitude: [0.1, 0.2, 0.3]
  omega_frequency_hz: [0.1, 0.1, 0.1]
  omega_phase_deg: [0.0, 45.0, 90.0]
  v_amplitude: [-0.1, -0.2, -0.3]
  v_frequency_hz: [0.1, 0.1, 0.1]
  v_phase_deg: [30.0, 60.0, 90.0]
controller: !VelocityFeedback
  kp: 0.2
  kd: 0.4
simulation:
  duration: 300.0
  integrator: runge_kutta5
  accuracy: 1.0e-8
  max_step: 0.1
  log_period: 0.05
