# The stirred bed of agitator_analytic.yaml with its agitator as an STL mesh
# (agitator_small.stl: the four blades as boxes, a 96-facet shaft), turned by the mesh
# plugin's motion: at the same 40 rpm. See agitator_analytic.yaml.
name: agitator_mesh
seed: 3
time: {dt: {rayleigh_fraction: 0.2}, end: 1.0}
species: [{name: pp, density: 650}]
particles:
  - {species: pp, placement: random, count: 600, radius: {uniform: [0.0014, 0.0016]},
     region: {min: [-0.03, -0.03, 0.0], max: [0.03, -0.008, 0.04], cylinder_radius: 0.03}}
contact:
  - {model: hertz_mindlin_rolling, E: 1.0e7, stiffness_scale: 1.0, nu: 0.3, restitution: 0.5, mu_s: 0.5, mu_r: 0.05}
geometry:
  - {model: cylinder_shell, name: vessel, radius: 0.03, z_min: 0.0, z_max: 0.04}
  - {model: mesh, name: agitator, file: agitator_small.stl, motion: {axis: [0, 0, 1], rpm: 40},
     side_memory: false}   # as the analytic agitator of agitator_analytic.yaml
observers:
  - {model: power_draw, every: 10}
  - {model: progress, interval: 0.25}
