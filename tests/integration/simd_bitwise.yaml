# Instruction-set test scene (ctest simd_bitwise): the thread-count scene with the fused
# hertz_mindlin_rolling, whose particle pairs run in one vectorised pass. A lattice bed below
# the shaft settles under gravity while a blade pair turns above it.
name: simd_bitwise
seed: 3
time: {dt: 2.0e-5, steps: 800}
gravity: [0, -9.81, 0]
species: [{name: pp, density: 640}]
particles:
  - {species: pp, count: 20000, radius: 0.0012, placement: lattice, velocity_spread: 0.02,
     region: {min: [-0.066, -0.066, 0.001], max: [0.066, -0.012, 0.128], cylinder_radius: 0.066}}
contact:
  - {model: hertz_mindlin_rolling, E: 1.325e9, nu: 0.25, moduli_mode: material_E_nu,
     stiffness_scale: 1.0e-3, restitution: 0.5, mu_s: 0.8, mu_r: 0.4, simd: auto}
geometry:
  - {model: cylinder_shell, name: vessel, radius: 0.067, z_min: 0.0, z_max: 0.15}
  - model: hsbr_agitator
    name: agitator
    rpm: 40
    shaft_diameter: 0.02
    blades:
      - {angle_deg: 250, z: [0.1262, 0.148], r_in: 0.009, r_out: 0.063, thickness: 0.003}
      - {angle_deg: 340, z: [0.1262, 0.148], r_in: 0.009, r_out: 0.063, thickness: 0.003}
neighbor: {skin: 0.0005, sort_every: 5}
checks: {warn_overlap: 1.0, abort_overlap: 3.0}
