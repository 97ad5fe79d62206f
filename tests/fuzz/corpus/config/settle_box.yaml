# About 2,000 polydisperse glass spheres fall into a closed box and come to rest.
# Run:  gmix run configs/examples/settle_box.yaml
name: settle_box
description: 2000 glass spheres (r 1.5-2.5 mm) settle under gravity in a 6 x 15 x 6 cm box
seed: 7
time:
  dt: 1.0e-5          # s
  end: 1.0            # s
gravity: [0, -9.81, 0]
species:
  - {name: glass, density: 2500}     # kg/m^3
particles:
  - species: glass
    count: 2000
    radius: {uniform: [1.5e-3, 2.5e-3]}   # m
    placement: random
    region: {min: [0.0, 0.03, 0.0], max: [0.06, 0.14, 0.06]}   # m
contact:
  model: linear_spring_dashpot
  tc_ref: 3.0e-4      # s, collision time of two median spheres
  restitution: 0.5
  mu_s: 0.5
geometry:
  - {model: box, name: container, min: [0, 0, 0], max: [0.06, 0.15, 0.06]}
integrator:
  model: velocity_verlet
observers:
  - {model: energy, every: 1000}
  - {model: progress}
