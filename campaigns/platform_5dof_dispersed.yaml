# Monte Carlo over the §6.7.4 experiment (5-DOF pose tracking with the thrusters, the DQ-MEKF
# on VICON + rate gyros + IMU): the full run, 17.5 s to 180 s of the experiment's clock.
# Every run has its own sensor-noise seed (derived from base_seed and the run index) and
# draws of the entries below; run r is reproduced alone with
#   dqdrake montecarlo campaigns/platform_5dof_dispersed.yaml --reproduce r
# In 10% of the runs one thruster produces nothing while the LP still counts on it
# (thruster_health); see campaigns/platform_3dof_vscmg_failure.yaml for a VSCMG failure.
name: platform_5dof_dispersed
description: "§6.7.4 pose tracking, dispersed initial state/estimate, CoM offset, thrust, noise"
scenario: ../scenarios/platform_5dof_thrusters_pose_tracking.yaml
runs: 100
base_seed: 2024
dispersions:
  - path: initial_state.euler_deg            # truth at the start [deg], added
    normal_sigma: [0.5, 0.5, 0.5]
  - path: initial_state.omega_deg_s          # [deg/s]
    normal_sigma: [0.05, 0.05, 0.05]
  - path: initial_state.r_CR_OI_I            # [m]; z is the bearing's height: kept
    normal_sigma: [0.005, 0.005, 0.0]
  - path: estimator.q_SI_0                   # the guess turned by N(0, 0.004^2) rad per axis
    normal_sigma: 0.004
    operation: rotate
  - path: estimator.r_CR_OI_I_0              # [m]
    normal_sigma: [0.003, 0.003, 0.0]
  - path: platform.r_s_CR_S                  # upper stage's centre of mass from CR [m]
    uniform_half_width: [1.0e-4, 1.0e-4, 1.0e-4]
  - path: platform.thrust_factor             # actual / measured thrust (1.1), all thrusters
    normal_sigma: 0.02
  - paths: [sensors.imu.gyro_sigma_deg_s, sensors.imu.accel_sigma, sensors.rate_gyros.sigma_deg_s,
            sensors.vicon.sigma_q, sensors.vicon.sigma_r]
    uniform_half_width: 0.25                 # one noise scale per run: sigma * U(0.75, 1.25)
    operation: multiply
  - path: thruster_health                    # one thruster failed (closed) in 10% of the runs
    failure: {probability: 0.1, choices: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11], value: 0.0}
