kind: spring_mass
name: spring_mass
mass: 2.0
stiffness: 8.0            # omega = 2 rad/s
x_0: [0.1, 0.0]
simulation:
  duration: 3.0
  integrator: runge_kutta5
  accuracy: 1.0e-12
  max_step: 0.01
