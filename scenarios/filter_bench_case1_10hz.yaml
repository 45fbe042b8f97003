# Seed §4.6.1 (Case 1, Table 6): the DQ-MEKF, QV-AEKF and SQV-AEKF without velocity
# measurements, fed the same attitude + position measurements (Eq. 137) at 10 Hz, started from
# the Table 4 estimate and tuned with Table 5. The truth is a simulated 5-DOF-like motion (the
# seed's VICON logs are not published): at rest at t = 0, then yawing, rocking and translating.
kind: filter_bench
name: filter_bench_case1_10hz
description: "§4.6.1 / Table 6: DQ-MEKF vs QV-AEKF vs SQV-AEKF, velocity-free, pose at 10 Hz"
seed: 1
truth:
  q_DI_0: [0.7987, -0.0221, -0.0195, 0.6009]   # Table 4, a posteriori guess
  r_DI_I_0: [-0.5256, 2.0425, -0.9887]
  omega_amplitude: [0.05, 0.05, 0.15]           # rad/s
  omega_frequency_hz: [0.05, 0.04, 0.02]
  omega_phase_deg: [-90.0, -90.0, -90.0]        # w(0) = 0
  v_amplitude: [0.08, 0.08, 0.0]                # m/s
  v_frequency_hz: [0.02, 0.03, 0.0]
  v_phase_deg: [-90.0, -90.0, 0.0]
pose_sensor:
  rate_hz: 10.0
  sigma_q: 1.0e-3
  sigma_r: 1.58e-3            # R = 2.5e-6 m^2
initial_estimate:             # Table 4
  q_BI: [0.7071, 0.0, 0.0, 0.7071]
  r_BI_I: [0.0, 0.0, -1.4]
filters:
  - name: dq_mekf
    kind: dq_mekf
    measurement: attitude_position
    P_tilde_0: [0.0069, 0.0069, 0.0069, 0.0069, 0.69, 0.69, 0.69, 0.69,
                0, 1.0e-9, 1.0e-9, 1.0e-9, 0, 1.0e-9, 1.0e-9, 1.0e-9]
    Q: [0, 0, 0, 0, 0, 0, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4]
    R: [1.0e-6, 1.0e-6, 1.0e-6, 1.0e-6, 2.5e-6, 2.5e-6, 2.5e-6]
  # The same Table 5 uncertainty in the additive filters' error states: vec(dq_r) 0.0069,
  # r^B = 2 q_d q_r* hence 4 x 0.69, the biases 1e-9.
  - name: qv_aekf
    kind: qv_aekf
    P_0: [0.0069, 0.0069, 0.0069, 2.76, 2.76, 2.76, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9]
    Q: [0, 0, 0, 0, 0, 0, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4]
    R: [1.0e-6, 1.0e-6, 1.0e-6, 1.0e-6, 2.5e-6, 2.5e-6, 2.5e-6]
  - name: sqv_aekf
    kind: sqv_aekf
    P_0: [0.0069, 0.0069, 0.0069, 2.76, 2.76, 2.76, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9, 1.0e-9]
    Q: [0, 0, 0, 0, 0, 0, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4]
    R: [1.0e-6, 1.0e-6, 1.0e-6, 1.0e-6, 2.5e-6, 2.5e-6, 2.5e-6]
settle_time: 20.0
simulation:
  duration: 120.0
  integrator: runge_kutta3
  accuracy: 1.0e-10
  max_step: 0.01
  log_period: 0.01
