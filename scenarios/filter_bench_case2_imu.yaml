# Seed §4.6.2 (Case 2): the DQ-MEKF with rate-gyro and accelerometer measurements (§4.5),
# pose (Eq. 130) at 1 Hz, gyro and accelerometer at 100 Hz with the Table 3 noise and the
# biases of the Table 8 a posteriori guess; Table 8 initial estimate (17 deg and 2.3 m off),
# Table 9 tuning. The truth is the simulated 5-DOF-like motion of the Case 1 benches.
kind: filter_bench
name: filter_bench_case2_imu
description: "§4.6.2: DQ-MEKF with gyro + accelerometer (§4.5), pose at 1 Hz, IMU at 100 Hz"
seed: 1
truth:
  q_DI_0: [0.7987, -0.0221, -0.0195, 0.6009]   # Table 8, a posteriori guess
  r_DI_I_0: [-0.5256, 2.0425, -0.9887]
  omega_amplitude: [0.05, 0.05, 0.15]
  omega_frequency_hz: [0.05, 0.04, 0.02]
  omega_phase_deg: [-90.0, -90.0, -90.0]
  v_amplitude: [0.08, 0.08, 0.0]
  v_frequency_hz: [0.02, 0.03, 0.0]
  v_phase_deg: [-90.0, -90.0, 0.0]
pose_sensor:                  # VICON, Table 3
  rate_hz: 1.0
  sigma_q: 7.0e-5
  sigma_r: 1.0e-3
imu:                          # Table 3 and §4.6
  rate_hz: 100.0
  c: 9.8
  r_AB_B: [0.113, -0.016, -0.089]
  g_I: [0.0, 0.0, 9.81]
  gyro_sigma_deg_s: 0.027
  gyro_bias_deg_s: [-0.7583, 1.044, 0.6717]
  accel_sigma: 1.5e-3
  accel_bias: [0.0251, 0.0160, 0.0005]
initial_estimate:             # Table 8
  q_BI: [0.6947, -0.0004, 0.0247, 0.7189]
  r_BI_I: [0.0, 0.0, 0.0]
  b_omega_deg_s: [-1.0, 1.0, 1.0]
filters:
  - name: dq_mekf_imu
    kind: dq_mekf_imu
    measurement: pose
    P_tilde_0: [0.0069, 0.0069, 0.0069, 0.0069, 0.69, 0.69, 0.69, 0.69,
                0, 2.0e-6, 2.0e-6, 2.0e-6, 0, 1.0e-9, 1.0e-9, 1.0e-9, 0, 1.6e-5, 1.6e-5, 1.6e-5]
    Q: [7.0e-7, 7.0e-7, 7.0e-7, 0, 0, 0, 2.0e-6, 2.0e-6, 2.0e-6,
        1.9e-5, 1.9e-5, 1.9e-5, 1.6e-5, 1.6e-5, 1.6e-5]
    R: [1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 2.5e-7, 2.5e-7, 2.5e-7, 2.5e-7]
settle_time: 80.0             # §4.6.2 reports the RMS errors after 80 s
simulation:
  duration: 180.0
  integrator: runge_kutta3
  accuracy: 1.0e-10
  max_step: 0.01
  log_period: 0.01
