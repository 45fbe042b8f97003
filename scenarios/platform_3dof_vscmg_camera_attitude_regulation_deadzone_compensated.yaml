# §6.7.2 as in platform_3dof_vscmg_camera_attitude_regulation.yaml,
# with the gimbal-rate deadzone compensated (the seed's future-work item, §10.2): a
# gimbal command below the 4 deg/s deadzone is owed and issued as 4 deg/s pulses of one
# 10 ms cycle, so the issued gimbal angle follows the command to 0.04 deg and no issued
# rate falls inside the deadzone. Everything else is the as-flown scenario's. Without it
# the deadzone freezes the gimbals wherever the Eq. (223) weighting makes their commands
# small: next to singular configurations, which they then cannot leave.
# Seed §6.7.2: attitude regulation relative to a target object on the 3-DOF platform with
# VSCMGs 1-3. The camera measures q_ST at 10 Hz; the rate gyros (100 Hz, through a 4th-order
# Butterworth filter) measure omega^S_S/I = omega^S_S/T while the target is still; a Q-MEKF
# (Tables 13-14) merges them and feeds the inertia-free controller (K_r = 0.3, K_q = 0.1,
# K_v = 25, K_omega = 15, K_i = 1e5, v(M_hat)(0) of §6.7.2), which holds q_DT = (psi, theta,
# phi) = (-2, 8, -90) deg from 20 s on. During the first 20 s the wheels spin up to 1800 rpm.
# The target is turned by -3 deg in psi and theta at 42 s, back at 68 s, and again at 92 s
# (the seed says "slowly": here over 4 s each). The target's attitude in I is chosen so
# that the platform starts level (the seed gives only q_ST(0)). The run starts when the upper
# stage is levitated (about 16 s): resting on its support before, the platform did not turn
# under the wheels' spin-up reaction; the wheels then spin at 16/20 of 1800 rpm.
kind: platform
name: platform_3dof_vscmg_camera_attitude_regulation_deadzone_compensated
description: "deadzone-compensated gimbals; §6.7.2: 3-DOF attitude regulation relative to a target, camera + gyros -> Q-MEKF, VSCMGs"
seed: 1
start_time: 16.0
configuration: 3dof
platform:
  vscmg_elevation_deg: -35.26      # the pyramid of Wie (beta = 54.74 deg); see parameters.py
initial_state:                     # §6.7.2: S relative to T (-1.5, 7.8, -89.5) deg, level in I
  euler_deg: [0.0, 0.0, 0.0]
  omega_deg_s: [0.0, 0.0, 0.0]
  r_CR_OI_I: [0.0, 0.0, -1.2]
  gamma_deg: [3.57, 359.82, 124.76, 0.0]
  Omega_rpm: [1440.0, 1440.0, 1440.0, 0.0]
reference: !EulerSinusoidReference  # constant q_DT
  amplitude_deg: [0.0, 0.0, 0.0]
  period: [0.0, 0.0, 0.0]
  hold_deg: [-2.0, 8.0, -90.0]
sensors:
  rate_gyros: {filter_cutoff_hz: 10.0}
  vision:
    rate_hz: 10.0
    target_euler_deg: [-7.7867, -1.5678, 89.5044]   # q_TI = q_ST(0)*: S level at t = 0
    rotation_times: [42.0, 68.0, 92.0]
    rotations_deg: [[-3.0, -3.0, 0.0], [3.0, 3.0, 0.0], [-3.0, -3.0, 0.0]]
    rotation_duration: 4.0
estimator: !QMekfEstimator         # Tables 13-14 (R: the vector part's 1e-6 for all four)
  q_ST_0: [0.7061, -0.7044, 0.0616, 0.0370]
  b_omega_deg_s: [-1.0, 1.0, 1.0]
  P_0: [0.0069, 0.0069, 0.0069, 2.0e-6, 2.0e-6, 2.0e-6]
  Q: [7.0e-7, 7.0e-7, 7.0e-7, 2.0e-9, 2.0e-9, 2.0e-9]
  R: [1.0e-6, 1.0e-6, 1.0e-6, 1.0e-6]
controller:                        # §6.7.2
  K_r: 0.3
  K_q: 0.1
  K_v: 25.0
  K_omega: 15.0
  K_i: 1.0e+5
  v_M_0: [8.5408, -0.0629, -0.0328, 9.0960, -0.2931, 11.3935, 287.0]
controller_on_after: 20.0
actuators: !VscmgAllocation
  mode: vscmg
  w1: 0.01
  w2: 0.01
  k2: 0.0
  operational: [1, 1, 1, 0]
  deadzone_compensation_deg_s: 4.0
  spin_up_rpm: 1800.0
  spin_up_acceleration: 9.42       # 1800 rpm in 20 s
transients: [[20.0, 35.0], [42.0, 56.0], [68.0, 82.0], [92.0, 106.0]]
estimation_settle: 20.0
# The plant continuous under a fixed-step RK3 at 2 ms: the cluster's momentum drifts
# 1.3e-10 over 200 s, where the 1 ms discrete plant's drifts 1.1e-3
# (benchmarks/studies/plant_integration.py); the metrics against a converged run: the
# documentation's results, "The plant's step".
plant_integration: continuous
plant_time_step: 0.002
simulation:
  duration: 104.0                  # to 120 s
  integrator: runge_kutta3
  max_step: 0.002
  fixed_step: true
  log_period: 0.02
