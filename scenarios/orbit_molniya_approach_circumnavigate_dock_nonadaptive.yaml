# Seed §5.3.1: approach (-30 -> -20 m along J_T at 0.025 m/s), one circumnavigation of radius
# 20 m in the J_T-K_T plane at the mean motion, docking (-20 m -> contact) around a target in
# a Molniya orbit, with the nonadaptive controller of Eq. (166): the true mass, inertia and
# disturbance are known.
kind: orbit
name: orbit_molniya_approach_circumnavigate_dock_nonadaptive
description: >-
  Approach, circumnavigate and dock with a target in a Molniya orbit (gravity, J2, gravity
  gradient, 0.005 N / 0.005 N m disturbance), nonadaptive controller (Eq. 166) knowing the
  true mass, inertia and disturbance.
seed: 1
body:
  mass: 100.0
  inertia: [[22.0, 0.2, 0.5], [0.2, 20.0, 0.4], [0.5, 0.4, 23.0]]
initial_state:
  q_BD: [0.3320, 0.4618, 0.1917, 0.7999]
  r_BD_B: [2.0, 2.0, 2.0]
  omega_BD_B: [0.1, 0.1, 0.1]
  v_BD_B: [0.1, 0.1, 0.1]
reference: !OrbitalReference
  orbit: molniya
  j2: true
  # I_D along r_D/T = -J_T, K_D = K_T: D is T turned by -90 deg about K_T.
  q_DT_0: [0.7071067811865476, 0.0, 0.0, -0.7071067811865476]
  r_DT_T_0: [0.0, -30.0, 0.0]
  relative_motion: !ApproachCircumnavigateDock {start: 30.0, radius: 20.0, speed: 0.025,
    dock_end: 0.0}
environment:
  gravity: true
  j2: true
  gravity_gradient: true
  f_d: [0.005, 0.005, 0.005, 0.005, 0.005, 0.005]
controller: !InertiaFree
  adaptive: false
  K_r: [0.1, 0.1, 0.1]
  K_q: [0.25, 0.25, 0.25]
  K_v: [15.0, 15.0, 15.0]
  K_omega: [15.0, 15.0, 15.0]
  K_i: [100.0, 100.0, 100.0, 100.0, 100.0, 100.0, 100.0]
  K_f: [0.8, 0.8, 0.8]
  K_tau: [0.8, 0.8, 0.8]
  v_M_0: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  f_d_0: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
simulation:
  duration: 38135.5
  integrator: runge_kutta5
  accuracy: 1.0e-8
  max_step: 10.0
  log_period: 5.0
