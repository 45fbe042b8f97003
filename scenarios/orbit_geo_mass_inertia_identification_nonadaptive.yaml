# Seed §5.3.2, the comparison run: the same manoeuvre with the nonadaptive law (Eq. 166), which
# is given the true mass and inertia (the seed's delta-v baseline, 16.0103 m/s). T is the
# unperturbed Hill frame (two-body target orbit); D starts on T and moves along a train of triangle waves designed from the
# structure of W(t) (Eq. 167): one on v_y (m), then two rounds of waves on omega_y, omega_x,
# omega_z (the inertia entries); the disturbance is known (zero), as Proposition 4 assumes.
kind: orbit
name: orbit_geo_mass_inertia_identification_nonadaptive
description: >-
  The GEO identification manoeuvre flown by the nonadaptive law (Eq. 166) with the true mass
  and inertia, along triangle waves of the desired frame on v_y, then twice on omega_y,
  omega_x and omega_z.
seed: 1
body:
  mass: 100.0
  inertia: [[22.0, 0.2, 0.5], [0.2, 20.0, 0.4], [0.5, 0.4, 23.0]]
initial_state:
  q_BD: [1.0, 0.0, 0.0, 0.0]
  r_BD_B: [0.0, 0.0, 0.0]
  omega_BD_B: [0.0, 0.0, 0.0]
  v_BD_B: [0.0, 0.0, 0.0]
reference: !OrbitalReference
  orbit: geo
  j2: false
  q_DT_0: [1.0, 0.0, 0.0, 0.0]
  r_DT_T_0: [0.0, 0.0, 0.0]
  # 4 m/s on v_y over 225 s (0.071 m/s^2, the seed's 16 m/s of delta-v), then 0.5 rad/s
  # waves, 5 per 112.5 s segment (0.089 rad/s^2, about 2 N m).
  relative_motion: !TriangleWaveIdentification {v_segment: 225.0, v_amplitude: 4.0,
    v_periods: 1, omega_segment: 112.5, omega_amplitude: 0.5, omega_periods: 5, rounds: 2}
environment:
  gravity: true
  j2: true
  gravity_gradient: true
  f_d: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
controller: !InertiaFree
  adaptive: false
  K_r: [0.1, 0.1, 0.1]
  K_q: [0.25, 0.25, 0.25]
  K_v: [15.0, 15.0, 15.0]
  K_omega: [15.0, 15.0, 15.0]
  K_i: [100.0, 100.0, 100.0, 100.0, 100.0, 100.0, 100.0]
  K_f: [0.8, 0.8, 0.8]
  K_tau: [0.8, 0.8, 0.8]
  v_M_0: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  f_d_0: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  adapt_disturbance: false
simulation:
  duration: 900.0
  integrator: runge_kutta5
  accuracy: 1.0e-8
  # Steps end at the 0.5 s log samples; measured, max_step 1, 2 and 5 s give the same
  # estimates to 1e-6 kg m^2 and delta-v to 1e-9 m/s.
  max_step: 1.0
  log_period: 0.5
