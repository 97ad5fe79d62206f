# A small stirred bed with the analytic agitator (hsbr_agitator with a blade table, sharp
# blades): 60 mm vessel, 40 mm long, four blades, 600 spheres of 2.8-3.2 mm poured from below
# the shaft, 40 rpm from the start. agitator_mesh.yaml is the same scene with the agitator as
# an STL mesh (agitator_small.stl, written by
#   apps/tools/make_agitator_stl.py configs/examples/agitator_analytic.yaml \
#       configs/examples/agitator_small.stl --shaft-segments 96
# ). From the same start state the two give the same shaft torque to ~1e-13 for as long as no
# particle touches the (faceted) shaft (ctest agitator_mesh; docs/geometry.md).
name: agitator_analytic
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
  - model: hsbr_agitator
    name: agitator
    rpm: 40
    shaft_diameter: 0.01
    length: 0.04
    vessel_radius: 0.03
    blade_edge_radius: 0      # sharp, as a mesh of boxes is
    side_memory: false        # nearest-face distance, as the mesh
    gap_check: off
    blades:
      - {angle_deg: 250, z: [0.002, 0.018], r_in: 0.004, r_out: 0.025, thickness: 0.003}
      - {angle_deg: 290, z: [0.022, 0.038], r_in: 0.004, r_out: 0.025, thickness: 0.003}
      - {angle_deg: 70, z: [0.002, 0.018], r_in: 0.004, r_out: 0.025, thickness: 0.003}
      - {angle_deg: 110, z: [0.022, 0.038], r_in: 0.004, r_out: 0.025, thickness: 0.003}
observers:
  - {model: power_draw, every: 10}
  - {model: progress, interval: 0.25}
