# Automatic mass balancing of the upper stage on the 3-DOF platform (beyond the dissertation:
# its future work proposes automating the manual balancing done before each experiment).
# Three 1 kg balance masses on lead-screw slides along I_S, J_S, K_S (+-50 mm, 5 mm/s; not
# in the dissertation) start at home with the centre of mass 27 um from CR, as after a coarse
# manual balance. Each iteration holds the stage at 10 deg of roll (odd iterations) or pitch
# (even ones) with the wheels (all four units), takes the rate gyros' bias (and from the
# second hold on its drift) from the held stage, releases it for
# up to 30 s (or 10 deg of turn) with the wheels held, estimates the offset by least squares
# on the free motion (the IMU's attitude, the gyros' rates, the wheels' momentum), and moves
# the slides against it. After four iterations the stage is held level.
kind: balancing
name: platform_3dof_balancing
description: "Automatic mass balancing: least squares on the free motion, three slides"
seed: 1
configuration: 3dof
platform:
  vscmg_elevation_deg: -35.26      # the pyramid of Wie (beta = 54.74 deg); see parameters.py
  r_s_CR_S: [20.0e-6, -15.0e-6, 10.0e-6]
  balance_mass: 1.0
initial_state:
  euler_deg: [0.0, 0.0, 0.0]
  omega_deg_s: [0.0, 0.0, 0.0]
  r_CR_OI_I: [0.0, 0.0, -1.2]
  gamma_deg: [0.0, 0.0, 0.0, 0.0]
  Omega_rpm: [0.0, 0.0, 0.0, 0.0]
balancing:
  iterations: 4
  tilt_deg: 10.0
  release_s: 30.0
  max_deviation_deg: 10.0
  window_s: 4.0
  capture_min_s: 8.0
simulation:
  duration: 240.0
  log_period: 0.02
