# Filter consistency: the DQ-MEKF's pose NEES, e^T P^-1 e with e = vec(dq)
# of the pose error (Eq. 151) and P its 6x6 block, averaged over 50 runs of the first 10 s of
# the §6.7.4 experiment (17.5 s to 27.5 s), against the 95% band of chi-square(6 M)/M.
# The filter keeps the seed's Table 16 tuning: R = 1e-9 on the attitude part, while the
# simulated VICON has sigma_q = 1.2e-3 per quaternion component (variance 1.44e-6).
# platform_5dof_nees_matched.yaml gives the filter the simulated sensors' R instead.
name: platform_5dof_nees
description: "DQ-MEKF NEES over 50 runs of 10 s of §6.7.4, the seed's Table 16 tuning"
scenario: ../scenarios/platform_5dof_thrusters_pose_tracking.yaml
runs: 50
base_seed: 9
duration: 10.0
nees:
  settle: 1.0                                # the band fraction is also given from 1 s on
dispersions:
  - path: initial_state.euler_deg
    normal_sigma: [0.2, 0.2, 0.2]
  - path: initial_state.r_CR_OI_I
    normal_sigma: [0.002, 0.002, 0.0]
  - path: initial_state.omega_deg_s
    normal_sigma: [0.02, 0.02, 0.02]
