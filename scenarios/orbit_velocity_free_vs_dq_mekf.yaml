# Seed §4.7: the §3.3.2 proximity scenario under realistic conditions, flown by two branches
# that share the reference and the sensor noise: the velocity-free controller (Eq. 82) fed the
# 10 Hz pose measurements through a zero-order hold, and the velocity-feedback controller
# (Eq. 79) fed by the velocity-free DQ-MEKF of §4.4 (Table 10 covariances, Table 11 guess).
# Pose measurements of q_BD at 10 Hz with AWGN (1e-4 per component, renormalised; 1.7e-3 m on
# r^B_B/D); controllers at 100 Hz; each control force and torque component saturated at 5.
kind: orbit
name: orbit_velocity_free_vs_dq_mekf
description: >-
  §4.7: velocity-free control vs velocity feedback + DQ-MEKF on noisy 10 Hz pose measurements,
  100 Hz control saturated at 5 N / 5 N m, Molniya ellipse tracking (kp = 0.2, kd = 0.4).
seed: 1
body:
  mass: 100.0
  inertia: [[22.0, 0.2, 0.5], [0.2, 20.0, 0.4], [0.5, 0.4, 23.0]]
initial_state:                # Table 11, true state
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
pose_sensor:
  rate_hz: 10.0
  sigma_q: 1.0e-4
  sigma_r: 1.7e-3
  position_frame: body
control_rate_hz: 100.0
control_limit: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]
branches:
  - name: velocity_free
    controller: !VelocityFree
      kp: 0.2
      kd: 0.4
      kf: 10.0
      filter_initial_state: pose_error
  - name: dq_mekf
    controller: !VelocityFeedback
      kp: 0.2
      kd: 0.4
    estimator:                # Tables 10 and 11
      rate_hz: 100.0
      P_tilde_0: [0.0069, 0.0069, 0.0069, 0.0069, 0.69, 0.69, 0.69, 0.69,
                  0, 1.0e-9, 1.0e-9, 1.0e-9, 0, 1.0e-9, 1.0e-9, 1.0e-9]
      Q: [0, 0, 0, 0, 0, 0, 1.0e-6, 1.0e-6, 1.0e-6, 1.0e-4, 1.0e-4, 1.0e-4]
      R: [1.0e-8, 1.0e-8, 1.0e-8, 1.0e-8, 2.5e-6, 2.5e-6, 2.5e-6, 2.5e-6]
      q_BD_0: [0.3320, 0.4618, 0.1917, 0.7999]
      r_BD_B_0: [5.0, 5.0, 5.0]
      b_omega_0: [0.0, 0.0, 0.0]
      b_v_0: [0.0, 0.0, 0.0]
steady_state_after: 1500.0
simulation:
  duration: 2000.0
  integrator: runge_kutta3
  accuracy: 1.0e-6
  max_step: 0.01
  log_period: 0.1
