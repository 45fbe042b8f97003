# As platform_5dof_nees.yaml, with the filter's VICON covariance R (Eq. 130, 8 dual-quaternion
# components) matched to the simulated VICON: the real part sigma_q^2 = 1.44e-6; the dual part
# 1/2 (r q + ...) carries 1/2 sigma_r and 1/2 |r| sigma_q with |r| = 3.7 m, about
# (0.75e-3)^2 + (2.2e-3)^2 = 5.5e-6 (the correlation between the parts is not in a diagonal R).
name: platform_5dof_nees_matched
description: "DQ-MEKF NEES over 50 runs of 10 s of §6.7.4, R matched to the simulated VICON"
scenario: ../scenarios/platform_5dof_thrusters_pose_tracking.yaml
runs: 50
base_seed: 9
duration: 10.0
nees:
  settle: 1.0
overrides:
  estimator.R: [1.44e-6, 1.44e-6, 1.44e-6, 1.44e-6, 5.5e-6, 5.5e-6, 5.5e-6, 5.5e-6]
dispersions:
  - path: initial_state.euler_deg
    normal_sigma: [0.2, 0.2, 0.2]
  - path: initial_state.r_CR_OI_I
    normal_sigma: [0.002, 0.002, 0.0]
  - path: initial_state.omega_deg_s
    normal_sigma: [0.02, 0.02, 0.02]
