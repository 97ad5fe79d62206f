# The stirred bed of the hard-case stability tests (hard_cases.sh): 600 spheres of 2.8-3.2 mm
# (the size of scale-5 HSBR particles) with the HSBR material and contact laws in a 60 mm x
# 40 mm vessel with four rounded blades, stirred from the start. hard_cases.sh runs it at the
# edges of the accuracy map: the stiffest contacts at the largest step the time-step advisor
# allows, the softest contacts at the highest speed, and a start from deep overlaps.
name: hard_bed
seed: 5
time: {dt: {rayleigh_fraction: 0.2}, end: 0.4, v_check: 0.5}
species: [{name: pp, density: 642.9}]
particles:
  - {species: pp, placement: random, count: 600, radius: {uniform: [0.0014, 0.0016]},
     region: {min: [-0.03, -0.03, 0.0], max: [0.03, -0.004, 0.04], cylinder_radius: 0.03}}
contact:
  - {model: hertz, E: 1.325e9, G: 4.0e8, nu: 0.25, moduli_mode: material_with_nu, stiffness_scale: 1.0e-3, restitution: 0.5}
  - {model: mindlin, mu_s: 0.8}
  - {model: rolling, mu_r: 0.4}
geometry:
  - {model: cylinder_shell, name: vessel, radius: 0.03, z_min: 0.0, z_max: 0.04}
  - model: hsbr_agitator
    name: agitator
    rpm: 60
    shaft_diameter: 0.01
    length: 0.04
    vessel_radius: 0.03
    gap_check: off
    blades:
      - {angle_deg: 250, z: [0.002, 0.018], r_in: 0.004, r_out: 0.025, thickness: 0.003}
      - {angle_deg: 290, z: [0.022, 0.038], r_in: 0.004, r_out: 0.025, thickness: 0.003}
      - {angle_deg: 70, z: [0.002, 0.018], r_in: 0.004, r_out: 0.025, thickness: 0.003}
      - {angle_deg: 110, z: [0.022, 0.038], r_in: 0.004, r_out: 0.025, thickness: 0.003}
observers:
  - {model: energy, every: 1}
  - {model: power_draw, every: 1}
  - {model: h5md_writer, interval: 0.02, fields: [position, velocity, radius, id]}
checks:
  abort_overlap: 1.5
