# Automatic mass balancing over the initial offset: each run draws the upper stage's centre
# of mass within +-25 um of CR per axis (a coarse manual balance; the sensors' noise differs
# too) and balances it with the shipped procedure. The campaign's report gives the residual
# offset's percentiles (final_residual_offset_um) and the estimates' errors per iteration; a
# run that ends at a wheel over its speed limit (the wheels hold the offset's gravity torque
# while the stage is held) is counted as stopped.
name: platform_3dof_balancing_offset
description: "Automatic mass balancing over the initial centre-of-mass offset"
scenario: ../scenarios/platform_3dof_balancing.yaml
runs: 16
base_seed: 101
overrides:
  platform.r_s_CR_S: [0.0, 0.0, 0.0]
dispersions:
  - path: platform.r_s_CR_S
    uniform_half_width: [25.0e-6, 25.0e-6, 25.0e-6]
