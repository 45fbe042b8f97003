# Seed §3.3.2: a chaser (m = 100 kg) tracks an ellipse around a target in a Molniya orbit
# (Table 2) while the target frame follows the orbit; velocity-feedback controller, Eq. (79).
# Gravity, J2, gravity gradient and a constant disturbance act on the chaser and are known
# to the controller (Chapter 3, assumption iii).
kind: orbit
name: orbit_molniya_ellipse_tracking
description: >-
  Chaser tracking a 10 m x 20 m ellipse at the mean motion around a target in a Molniya orbit
  (gravity, J2, gravity gradient, 0.005 N / 0.005 N m disturbance), velocity feedback (kp = 0.2,
  kd = 4).
seed: 1
body:
  mass: 100.0
  inertia: [[22.0, 0.2, 0.5], [0.2, 20.0, 0.4], [0.5, 0.4, 23.0]]
initial_state:
  q_BD: [0.3320, 0.4618, 0.1917, 0.7999]
  r_BD_B: [5.0, 5.0, 5.0]
  omega_BD_B: [0.1, 0.1, 0.1]
  v_BD_B: [0.1, 0.1, 0.1]
reference: !OrbitalReference
  orbit: molniya
  j2: true
  q_DT_0: [1.0, 0.0, 0.0, 0.0]
  r_DT_T_0: [10.0, 0.0, 0.0]
  relative_motion: !Ellipse {a_e: 10.0, b_e: 20.0}
environment:
  gravity: true
  j2: true
  gravity_gradient: true
  f_d: [0.005, 0.005, 0.005, 0.005, 0.005, 0.005]
  known: true
controller: !VelocityFeedback
  kp: 0.2
  kd: 4.0
simulation:
  duration: 36930.0
  integrator: runge_kutta5
  accuracy: 1.0e-8
  max_step: 10.0
  log_period: 5.0
