# A VSCMG failure over the §6.7.1 attitude loop (3-DOF platform, the IMU straight to the
# inertia-free controller, VSCMG steering): in 30% of the runs one of the three operating
# units (1-3) is off for the whole run, known to the allocator (the operational flags are
# what the plant's command shaper and the allocator both use), plus dispersed initial attitude
# and centre of mass, and one noise scale on the IMU.
name: platform_3dof_vscmg_failure
description: "§6.7.1 attitude loop with a VSCMG failure in 30% of the runs"
scenario: ../scenarios/platform_3dof_vscmg_imu_attitude_tracking.yaml
runs: 40
base_seed: 31
dispersions:
  - path: actuators.operational
    failure: {probability: 0.3, choices: [0, 1, 2], value: 0.0}
  - path: initial_state.euler_deg
    normal_sigma: [1.0, 0.5, 0.5]
  - path: platform.r_s_CR_S
    uniform_half_width: [1.0e-5, 1.0e-5, 1.0e-5]
  - paths: [sensors.imu.gyro_sigma_deg_s, sensors.imu.accel_sigma]
    uniform_half_width: 0.25
    operation: multiply
