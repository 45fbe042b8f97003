# The quadrotor paper, §III-D: the eigenaxis error (Eq. 32) against Euler-angle errors on the same large
# yaw-plus-tilt manoeuvre. A constant target acceleration [5, 3, 0] m/s^2 (a 30.7 deg tilt,
# Eqs. 21-22) and heading 150 deg (Eq. 23), composed tilt first (24); thrust holds the
# vertical component (26); no position feedback (the vehicle accelerates away horizontally).
# Equal axis dynamics (the same kp, kd per unit inertia on every axis, gyroscopic moments and
# the rotors' yaw reaction cancelled): the eigenaxis controller turns about a fixed axis.
kind: quadrotor
name: quadrotor_large_reorientation
description: >-
  From level hover to a 30.7 deg tilt and 150 deg heading (one 151 deg rotation): eigenaxis
  controller vs Euler-angle-error controller with equal axis PD dynamics (omega_n = 1.5 rad/s,
  zeta = 1); eigenaxis stays within 2 deg of its initial axis and travels the shorter path.
seed: 1
vehicle:
  mass: 1.2
  inertia: [0.013, 0.013, 0.023]
  arm_length: 0.23
  rotor_mass: 0.035
  rotor_inertia: 2.5e-5
  omega_0: 560.0
  n: 0.0105
  c: 0.016
  omega_max: 1100.0
  tau_up: 0.040
  tau_down: 0.070
  g: 9.81
initial_state:
  r_BI_I: [0.0, 0.0, 10.0]
  q_BI: [1.0, 0.0, 0.0, 0.0]
  omega_BI_B: [0.0, 0.0, 0.0]
  v_BI_I: [0.0, 0.0, 0.0]
reference: !AccelerationTarget
  acceleration: [5.0, 3.0, 0.0]
  yaw_deg: 150.0
  threshold_deg: 1.0
controllers:
  - name: eigenaxis
    attitude_error: eigenaxis
    composition: tilt_first
    thrust_law: vertical
    kp_position: [1.0, 1.0, 1.0]
    kd_position: [2.0, 2.0, 2.0]
    kp_attitude: [2.25, 2.25, 2.25]
    kd_attitude: [3.0, 3.0, 3.0]
    gyroscopic_compensation: true
    yaw_reaction_compensation: true
  - name: euler
    attitude_error: euler
    composition: tilt_first
    thrust_law: vertical
    kp_position: [1.0, 1.0, 1.0]
    kd_position: [2.0, 2.0, 2.0]
    kp_attitude: [2.25, 2.25, 2.25]
    kd_attitude: [3.0, 3.0, 3.0]
    gyroscopic_compensation: true
    yaw_reaction_compensation: true
control_rate_hz: 200.0
simulation:
  duration: 8.0
  integrator: runge_kutta3
  accuracy: 1.0e-4
  max_step: 0.01
  log_period: 0.01
