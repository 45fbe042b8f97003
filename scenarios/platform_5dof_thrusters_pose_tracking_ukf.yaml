# §6.7.4's pose tracking on the 5-DOF platform with the cold-gas thrusters, navigated by the
# unscented filter instead of the DQ-MEKF (beyond the seed: its §7.1 lists an unscented filter
# as future work). Everything else is platform_5dof_thrusters_pose_tracking.yaml's: the same
# experiment, seed, reference, controller, thrusters and floor, and the filter's same initial
# state and Table 16 covariances (P_tilde_0, Q and R in the DQ-MEKF-IMU's order); the unscented
# transform has its defaults (alpha 1, beta 2, kappa 0: 31 sigma points at sqrt(15) sigma).
kind: platform
name: platform_5dof_thrusters_pose_tracking_ukf
description: "§6.7.4 with the DQ-UKF: 5-DOF pose tracking with thrusters, the unscented filter on VICON 10 Hz + gyros + IMU"
seed: 1
start_time: 17.5
configuration: 5dof
initial_state:                     # the experiment at 17.50 s
  euler_deg: [-90.4911, 1.4355, -0.3164]
  omega_deg_s: [0.3462, 0.1096, 0.1624]
  r_CR_OI_I: [3.0043, 2.1512, -1.0060]
  v_CR_I_I: [0.0, 0.0, 0.0]
reference: !FivePhasePoseReference
  centre: [1.803, 2.151]
  radius: 1.2
  filter_only: 20.0
  hold: 20.0
  arc: 60.0
  line: 60.0
  final_hold: 20.0
sensors:
  vicon: {rate_hz: 10.0}
estimator: !DqUkfImuEstimator      # its state at 17.50 s (§6.7.4), Table 16 covariances
  q_SI_0: [0.70401, 0.00686, 0.01063, -0.71008]   # psi, theta, phi = -90.4954, 1.4158, -0.3118
  r_CR_OI_I_0: [3.0040, 2.1523, -1.0066]
  b_omega_deg_s: [-0.9027, 0.8736, 0.7450]
  b_v: [-0.01214, 0.00111, -0.00309]             # -R_S<-I v_hat^I, v_hat^I = [-1.2, -12.2, 2.8] mm/s
  b_n: [-0.0096, 0.0171, -0.0015]
  P_tilde_0: [0.0069, 0.0069, 0.0069, 0.0069, 0.69, 0.69, 0.69, 0.69,
              0, 2.0e-6, 2.0e-6, 2.0e-6, 0, 1.0e-9, 1.0e-9, 1.0e-9, 0, 1.6e-5, 1.6e-5, 1.6e-5]
  Q: [7.0e-7, 7.0e-7, 7.0e-7, 0, 0, 0, 2.0e-6, 2.0e-6, 2.0e-6,
      2.0e-7, 2.0e-7, 2.0e-7, 1.6e-5, 1.6e-5, 1.6e-5]
  R: [1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 2.5e-7, 2.5e-7, 2.5e-7, 2.5e-7]
  alpha: 1.0
  beta: 2.0
  kappa: 0.0
controller:                        # §6.7.4
  K_r: 0.74
  K_q: 0.2
  K_v: 84.37
  K_omega: 15.0
  K_i: 500.0
  v_M_0: [0, 0, 0, 0, 0, 0, 0]
controller_on_after: 20.0
actuators: !ThrusterAllocation     # §6.4-§6.5: w = 1, T_max,LP = 1.5 T_max, T_on/T_off
  weights: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  lp_margin: 1.5
  policy: least_violation
  solver: clp
  T_on: 0.1
  T_off: 0.075
floor:
  slope: [0.25e-3, -0.2e-3]
transients: [[20.0, 30.0], [40.0, 60.0], [100.0, 120.0], [160.0, 175.0]]
estimation_settle: 20.0
# A 2 ms plant step: the 1 ms step gives the same metrics to 0.1% (§6.7.4 measured), at
# half the cost; the valves' lag and the PWM edges are exact at either step.
plant_time_step: 0.002
simulation:
  duration: 162.5                  # to the experiment's 180 s
  integrator: runge_kutta3
  accuracy: 1.0e-4
  max_step: 0.01
  log_period: 0.02
