# §6.7.1 as flown (attitude tracking on the 3-DOF platform with VSCMGs 1-3 and the IMU straight
# into the law; see platform_3dof_vscmg_imu_attitude_tracking.yaml), after automatic mass
# balancing instead of the manual balance: the upper stage carries the three 1 kg balance
# masses, starts from the coarse offset r_s/CR = [20, -15, 10] um of
# platform_3dof_balancing.yaml, and its slides sit where that run (seed 1) left them:
# r_s/CR = [0.14, 0.04, -0.38] um (the manual balance of the dissertation's simulation:
# [5, 5, 0] um). A test checks that the balancing run still ends here. Everything else is the
# as-flown scenario's.
kind: platform
name: platform_3dof_vscmg_imu_attitude_tracking_balanced
description: "§6.7.1 after automatic mass balancing (residual 0.4 um instead of the manual 7 um)"
seed: 1
configuration: 3dof
platform:
  vscmg_elevation_deg: -35.26      # the pyramid of Wie (beta = 54.74 deg); see parameters.py
  r_s_CR_S: [20.0e-6, -15.0e-6, 10.0e-6]
  balance_mass: 1.0
initial_state:                     # §6.7.1
  euler_deg: [-6.1477, 0.3568, 1.4642]
  omega_deg_s: [0.9225, -0.1146, -0.2578]          # [0.0161, -0.0020, -0.0045] rad/s
  r_CR_OI_I: [0.0, 0.0, -1.2]
  gamma_deg: [183.25, 359.37, 124.90, 0.0]
  Omega_rpm: [1797.0, 1775.0, 1791.0, 0.0]
  balance_mass_position_m: [-2.661206008686e-03, 2.015256397272e-03, -1.390668783377e-03]
reference: !EulerSinusoidReference
  amplitude_deg: [30.0, 0.0, 5.0]
  period: [100.0, 0.0, 50.0]
  start: 0.0
estimator: !ImuDirect {}
controller:                        # §6.7.1
  K_r: 0.1
  K_q: 0.1
  K_v: 15.0
  K_omega: 15.0
  K_i: 1.0e+4
  v_M_0: [12.0534, 0.5348, 2.1950, 13.0253, 1.5343, 25.5473, 525.6481]
controller_on_after: 0.0
actuators: !VscmgAllocation
  mode: vscmg
  w1: 0.01
  w2: 0.01
  k2: 0.0
  operational: [1, 1, 1, 0]
transients: [[0.0, 60.0]]
plant_integration: continuous
plant_time_step: 0.002
simulation:
  duration: 200.0
  integrator: runge_kutta3
  max_step: 0.002
  fixed_step: true
  log_period: 0.02
