# The distributed run's end-to-end scene (ctest mpi_run_bitwise_npN): a polydisperse bed settling
# under 3 g into a cylinder while the analytic two-blade agitator turns through it, with the
# stirred bed's observers (labels, Lacey, cycle time, CG angular velocity, power draw, the
# trajectory). `mpirun -np N gmix run` must write results.h5 and trajectory.h5 equal to the
# serial run's, whatever N.
name: mpi_bed_observed
seed: 5
time: {dt: 2.0e-5, steps: 2500}
gravity: [0, -30.0, 0]
species: [{name: pp, density: 640}]
particles:
  - {species: pp, count: 2500, radius: {uniform: [0.00145, 0.00175]}, placement: random,
     velocity_spread: 0.05,
     region: {min: [-0.048, -0.048, 0.001], max: [0.048, 0.0, 0.06], cylinder_radius: 0.048}}
contact:
  - {model: hertz, E: 1.325e9, nu: 0.25, moduli_mode: material_E_nu, stiffness_scale: 1.0e-3, restitution: 0.5}
  - {model: mindlin, mu_s: 0.8}
  - {model: rolling, mu_r: 0.4}
geometry:
  - {model: cylinder_shell, name: vessel, radius: 0.05, z_min: 0.0, z_max: 0.062}
  - model: hsbr_agitator
    name: agitator
    rpm: 120
    shaft_diameter: 0.012
    length: 0.062
    vessel_radius: 0.05
    gap_check: off
    blades:
      - {angle_deg: 200, z: [0.02, 0.035], r_in: 0.005, r_out: 0.046, thickness: 0.003}
      - {angle_deg: 300, z: [0.02, 0.035], r_in: 0.005, r_out: 0.046, thickness: 0.003}
neighbor: {skin: 0.0006, sort_every: 5}
observers:
  - {model: mixing_labels, name: labels, time: 0.02, interval: 0.002}
  - {model: lacey, name: lacey_axial, mode: axial, label_source: column, label_column: label_axial, interval: 0.002}
  - {model: lacey, name: lacey_radial, mode: cross_section, label_source: column, label_column: label_radial, interval: 0.002}
  - {model: cycle_time, name: cycle_time, interval: 0.002, d_large: 0.0032}
  - {model: cg_angular_velocity, name: cg, interval: 0.002, window: [0, 120], radius: 0.05, length: 0.062, r_exclude: 0.006}
  - {model: power_draw, interval: 0.001, average_from: 0.02}
  - {model: h5md_writer, interval: 0.01, fields: [position, velocity, radius, species, id, labels]}
checks:
  abort_overlap: 3.0
  phases: [{name: falling, until: 0.02}, {name: settling}]
