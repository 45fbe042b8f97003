# Seed §6.7.1: attitude tracking on the 3-DOF platform with VSCMGs 1-3 (unit 4 off) and the
# Crossbow IMU at 100 Hz, whose Butterworth-filtered attitude and rate go straight to the
# inertia-free controller (K_r = K_q = 0.1, K_v = K_omega = 15, K_i = 1e4, gravity terms off,
# §6.6). The torque is allocated at 100 Hz in VSCMG mode with w1 = w2 = 0.01 and no
# equalization, from the gimbal encoders and Hall sensors. The reference is
# psi = 30 sin(2 pi t / 100) deg, theta = 0, phi = 5 sin(2 pi t / 50) deg.
kind: platform
name: platform_3dof_vscmg_imu_attitude_tracking
description: "§6.7.1: 3-DOF attitude tracking with VSCMGs 1-3 and the IMU straight into the law"
seed: 1
configuration: 3dof
platform:
  vscmg_elevation_deg: -35.26      # the pyramid of Wie (beta = 54.74 deg); see parameters.py
initial_state:                     # §6.7.1
  euler_deg: [-6.1477, 0.3568, 1.4642]
  omega_deg_s: [0.9225, -0.1146, -0.2578]          # [0.0161, -0.0020, -0.0045] rad/s
  r_CR_OI_I: [0.0, 0.0, -1.2]
  gamma_deg: [183.25, 359.37, 124.90, 0.0]
  Omega_rpm: [1797.0, 1775.0, 1791.0, 0.0]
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
transients: [[0.0, 60.0]]        # the 8.7 deg initial yaw error falls by e in about 20 s
# The plant continuous under a fixed-step RK3 at 2 ms: the cluster's momentum drifts
# 1.3e-10 over 200 s, where the 1 ms discrete plant's drifts 1.1e-3
# (benchmarks/studies/plant_integration.py); the metrics against a converged run: the
# documentation's results, "The plant's step".
plant_integration: continuous
plant_time_step: 0.002
simulation:
  duration: 200.0
  integrator: runge_kutta3
  max_step: 0.002
  fixed_step: true
  log_period: 0.02
