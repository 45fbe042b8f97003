# Seed §6.7.3: attitude tracking on the 3-DOF platform (the lower stage on the floor) with the
# cold-gas thrusters. The DQ-MEKF of §4.5 merges VICON at 1 Hz, the rate gyros and the IMU's
# accelerometer at 100 Hz (Table 16 covariances). The controller (K_r = 0.3, K_q = 0.1,
# K_v = 25, K_omega = 15, K_i = 1e5, v(M_hat)(0) of §6.7.3) is off for the first 20 s, holds
# the zero attitude until 40 s, then tracks the §6.7.1 sinusoid; f_c = 0 (§6.6) and the
# torque goes through the LP and the PWM + Schmitt trigger. The run starts at the upper
# stage's levitation (13.10 s) with the platform's and the filter's state of that instant,
# r^S_s/CR = [5e-6, 5e-6, 0] m, and ends at 200 s.
kind: platform
name: platform_3dof_thrusters_attitude_tracking
description: "§6.7.3: 3-DOF attitude tracking with thrusters, DQ-MEKF on VICON 1 Hz + gyros + IMU"
seed: 1
start_time: 13.1
configuration: 3dof
initial_state:                     # the experiment at 13.10 s
  euler_deg: [-2.3268, 0.0838, -1.2606]
  omega_deg_s: [0.0, 0.0, 0.0]
  r_CR_OI_I: [-0.4686, 2.2191, -0.9931]
reference: !EulerSinusoidReference
  amplitude_deg: [30.0, 0.0, 5.0]
  period: [100.0, 0.0, 50.0]
  start: 40.0
  r_I: [-0.4686, 2.2191, 0.0]
sensors:
  vicon: {rate_hz: 1.0}
estimator: !DqMekfImuEstimator     # its state at 13.10 s (§6.7.3), Table 16 covariances
  q_SI_0: [0.99973, -0.01227, -0.00217, -0.01943]   # psi, theta, phi = -2.2239, -0.2760, -1.4014
  r_CR_OI_I_0: [-0.4711, 2.2191, -0.9959]
  b_omega_deg_s: [-0.9896, 1.3004, 0.9493]
  b_v: [-0.00197, -0.00079, 0.00059]             # -R_S<-I v_hat^I, v_hat^I = [2.0, 0.7, -0.6] mm/s
  b_n: [0.0014, 0.0261, 0.0005]
  P_tilde_0: [0.0069, 0.0069, 0.0069, 0.0069, 0.69, 0.69, 0.69, 0.69,
              0, 2.0e-6, 2.0e-6, 2.0e-6, 0, 1.0e-9, 1.0e-9, 1.0e-9, 0, 1.6e-5, 1.6e-5, 1.6e-5]
  Q: [7.0e-7, 7.0e-7, 7.0e-7, 0, 0, 0, 2.0e-6, 2.0e-6, 2.0e-6,
      2.0e-7, 2.0e-7, 2.0e-7, 1.6e-5, 1.6e-5, 1.6e-5]
  R: [1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 2.5e-7, 2.5e-7, 2.5e-7, 2.5e-7]
controller:                        # §6.7.3
  K_r: 0.3
  K_q: 0.1
  K_v: 25.0
  K_omega: 15.0
  K_i: 1.0e+5
  v_M_0: [12.2012, -0.0899, -0.0469, 12.9943, -0.4187, 16.2764, 410.0]
controller_on_after: 20.0
actuators: !ThrusterAllocation     # §6.4-§6.5: w = 1, T_max,LP = 1.5 T_max, T_on/T_off
  weights: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
  lp_margin: 1.5
  policy: least_violation
  solver: clp
  T_on: 0.1
  T_off: 0.075
transients: [[20.0, 30.0], [40.0, 50.0]]
estimation_settle: 20.0
# A 2 ms plant step: the 1 ms step gives the same metrics to 0.1% (§6.7.4 measured), at
# half the cost; the valves' lag and the PWM edges are exact at either step.
plant_time_step: 0.002
simulation:
  duration: 186.9                  # to the experiment's 200 s
  integrator: runge_kutta3
  accuracy: 1.0e-4
  max_step: 0.01
  log_period: 0.02
