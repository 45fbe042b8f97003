# A large initial error, where the DQ-MEKF's linearisation is strained: the Case 1 bench at
# 10 Hz started 60 deg and 10 m from the truth, P_tilde_0 widened to cover it (sigma 0.25
# per quaternion component, 3 per dual component: the error is about 2 sigma).
kind: filter_bench
name: filter_bench_60deg_10m_10hz_ukf
description: "60 deg and 10 m initial error, pose at 10 Hz: DQ-MEKF vs DQ-UKF"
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
initial_estimate:             # the truth turned 60 deg about [1, -1, 2] / sqrt(6), 10 m off
  q_BI: [0.4469, 0.2586, -0.0482, 0.8550]
  r_BI_I: [5.4744, -5.9575, -0.9887]
filters:
  - name: dq_mekf
    kind: dq_mekf
    measurement: attitude_position
    P_tilde_0: [0.0625, 0.0625, 0.0625, 0.0625, 9.0, 9.0, 9.0, 9.0,
                0, 1.0e-9, 1.0e-9, 1.0e-9, 0, 1.0e-9, 1.0e-9, 1.0e-9]
    Q: [0, 0, 0, 0, 0, 0, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4]
    R: [1.0e-6, 1.0e-6, 1.0e-6, 1.0e-6, 2.5e-6, 2.5e-6, 2.5e-6]
  # The unscented filter on the same error state, with the same P, Q and R (alpha, beta,
  # kappa: the defaults 1, 2, 0).
  - name: dq_ukf
    kind: dq_ukf
    measurement: attitude_position
    P_tilde_0: [0.0625, 0.0625, 0.0625, 0.0625, 9.0, 9.0, 9.0, 9.0,
                0, 1.0e-9, 1.0e-9, 1.0e-9, 0, 1.0e-9, 1.0e-9, 1.0e-9]
    Q: [0, 0, 0, 0, 0, 0, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4, 1.0e-4]
    R: [1.0e-6, 1.0e-6, 1.0e-6, 1.0e-6, 2.5e-6, 2.5e-6, 2.5e-6]
settle_time: 20.0
convergence:                 # errors that stay below these from the convergence time on
  attitude_deg: 1.0
  position_mm: 20.0
simulation:
  duration: 120.0
  integrator: runge_kutta3
  accuracy: 1.0e-10
  max_step: 0.01
  log_period: 0.01
