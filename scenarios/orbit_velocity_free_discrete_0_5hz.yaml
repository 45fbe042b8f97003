# Beyond the seed (its §7.1 item 7): the §4.7 scenario (the §3.3.2 Molniya ellipse, noisy
# relative pose, 100 Hz control saturated at 5 N / 5 N m) with the pose measurements at
# 0.5 Hz, flown by three velocity-free branches that share the reference and the sensor noise:
# - continuous: Eq. (82) as in §4.7, its filter integrated on the held measurements;
# - zoh: the same gains, the filter's exact zero-order-hold discretisation at the sensor rate;
# - zoh_inertia_scaled: the zoh filter with 8x8 gains scaled per axis by the inertia,
#   K = (k / J_bar) blkdiag(J_bar, J, m I4), J_bar = tr(J) / 3, k = kp = 0.2 and kd = 0.4: in
#   the linearisation every axis then has the closed-loop poles the scalar gains give the
#   rotation (omega_n = 0.068 rad/s, zeta = 0.14; the scalar gains leave the translation at
#   0.032 rad/s, zeta = 0.063). K_p[0][0] = kp >= lambda_max(K_p[1..3][1..3]) / 2 = 0.107.
kind: orbit
name: orbit_velocity_free_discrete_0_5hz
description: >-
  Velocity-free control with 0.5 Hz pose measurements: continuous filter vs its zero-order-hold
  discretisation vs inertia-scaled 8x8 gains (§4.7 scenario, kp = 0.2, kd = 0.4, kf = 10).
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
  rate_hz: 0.5
  sigma_q: 1.0e-4
  sigma_r: 1.7e-3
  position_frame: body
control_rate_hz: 100.0
control_limit: [5.0, 5.0, 5.0, 5.0, 5.0, 5.0]
branches:
  - name: continuous
    controller: !VelocityFree
      kp: 0.2
      kd: 0.4
      kf: 10.0
      filter_initial_state: pose_error
  - name: zoh
    controller: !VelocityFree
      kp: 0.2
      kd: 0.4
      kf: 10.0
      filter_initial_state: pose_error
      filter: zoh
  - name: zoh_inertia_scaled
    controller: !VelocityFree
      kp: [[0.2, 0, 0, 0, 0, 0, 0, 0],
           [0, 0.203077, 0.00184615, 0.00461538, 0, 0, 0, 0],
           [0, 0.00184615, 0.184615, 0.00369231, 0, 0, 0, 0],
           [0, 0.00461538, 0.00369231, 0.212308, 0, 0, 0, 0],
           [0, 0, 0, 0, 0.923077, 0, 0, 0],
           [0, 0, 0, 0, 0, 0.923077, 0, 0],
           [0, 0, 0, 0, 0, 0, 0.923077, 0],
           [0, 0, 0, 0, 0, 0, 0, 0.923077]]
      kd: [[0.4, 0, 0, 0, 0, 0, 0, 0],
           [0, 0.406154, 0.00369231, 0.00923077, 0, 0, 0, 0],
           [0, 0.00369231, 0.369231, 0.00738462, 0, 0, 0, 0],
           [0, 0.00923077, 0.00738462, 0.424615, 0, 0, 0, 0],
           [0, 0, 0, 0, 1.84615, 0, 0, 0],
           [0, 0, 0, 0, 0, 1.84615, 0, 0],
           [0, 0, 0, 0, 0, 0, 1.84615, 0],
           [0, 0, 0, 0, 0, 0, 0, 1.84615]]
      kf: 10.0
      filter_initial_state: pose_error
      filter: zoh
steady_state_after: 1500.0
simulation:
  duration: 2000.0
  integrator: runge_kutta3
  accuracy: 1.0e-6
  max_step: 0.01
  log_period: 0.1
