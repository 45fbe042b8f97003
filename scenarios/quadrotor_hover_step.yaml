# The quadrotor paper (BLDC actuators, eigenaxis attitude control): hover, then two horizontal
# position steps. Position loop -> t = [x'', y'', g + z''] (Eq. 21) -> tilt (22) and heading
# (23) quaternions composed tilt first (24), thrust |t| m (25), error quaternion (27) and
# eigenaxis error (32) into equal axis PD controllers. The seed prints no vehicle numbers: the
# values below are chosen (see dqdrake.quadrotor.parameters).
kind: quadrotor
name: quadrotor_hover_step
description: >-
  Quadrotor (1.2 kg, l = 0.23 m, BLDC rotors with tau_up = 40 ms, tau_down = 70 ms) holding
  hover at 1 m, then stepping 2 m along x at t = 1 s and 1.5 m along y at t = 8 s with the
  eigenaxis controller; each step must settle within 0.05 m before the next, with the altitude
  held within 0.05 m.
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
  r_BI_I: [0.0, 0.0, 1.0]
  q_BI: [1.0, 0.0, 0.0, 0.0]
  omega_BI_B: [0.0, 0.0, 0.0]
  v_BI_I: [0.0, 0.0, 0.0]
reference: !PositionSteps
  position_0: [0.0, 0.0, 1.0]
  yaw_0_deg: 0.0
  steps:
    - {time: 1.0, position: [2.0, 0.0, 1.0], yaw_deg: 0.0}
    - {time: 8.0, position: [2.0, 1.5, 1.0], yaw_deg: 0.0}
  tolerance_m: 0.05
  altitude_tolerance_m: 0.05
controllers:
  - name: ""
    attitude_error: eigenaxis
    composition: tilt_first
    thrust_law: magnitude
    kp_position: [1.44, 1.44, 1.44]
    kd_position: [2.4, 2.4, 2.4]
    kp_attitude: [36.0, 36.0, 36.0]
    kd_attitude: [12.0, 12.0, 12.0]
    gyroscopic_compensation: true
    yaw_reaction_compensation: true
control_rate_hz: 200.0
simulation:
  duration: 15.0
  integrator: runge_kutta3
  accuracy: 1.0e-4
  max_step: 0.01
  log_period: 0.01
