# The §6.7.1 attitude loop with the gimbal deadzone compensated, over the centre-of-mass
# offset: the seed (§6.7.1) notes that moving the upper stage's centre of mass by as little as
# 5e-6 m gives a completely different pattern of singularities, so the +-1 deg result of one
# run says little alone. Each run draws r_s/CR within +-5e-6 m of the seed's [5e-6, 5e-6, 0] m
# per axis (the sensors' noise differs too). Point `scenario` at the as-flown file to compare.
name: platform_3dof_vscmg_cm_offset
description: "§6.7.1, deadzone compensated, over the centre-of-mass offset"
scenario: ../scenarios/platform_3dof_vscmg_imu_attitude_tracking_deadzone_compensated.yaml
runs: 16
base_seed: 67
dispersions:
  - path: platform.r_s_CR_S
    uniform_half_width: [5.0e-6, 5.0e-6, 5.0e-6]
