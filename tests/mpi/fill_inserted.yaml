# The distributed run's insertion scene (ctest mpi_run_insert_npN): a polydisperse bed poured in
# batches into a cylinder (random candidates tested against every particle already there and
# the walls) while the analytic two-blade agitator turns, then settling, with the labels, the
# Lacey index, the power draw, the energy and the trajectory. `mpirun -np N gmix run` must
# insert the same particles as the serial run, with the same ids, and write results.h5 and
# trajectory.h5 equal to its, whatever N (ctest mpi_checkpoint continues it on other counts).
name: mpi_fill_inserted
seed: 7
time: {dt: 2.0e-5, steps: 2500}
gravity: [0, -30.0, 0]
species: [{name: pp, density: 640}]
particles:
  - {species: pp, count: 2000, radius: {uniform: [0.00145, 0.00175]}, placement: random,
     region: {min: [-0.048, -0.048, 0.001], max: [0.048, 0.048, 0.061], cylinder_radius: 0.048},
     insert: {start: 0, interval: 0.002, duration: 0.02, fill_floor: true, fill_solid_fraction: 0.55,
              fill_radius: 0.05, fill_length: 0.062, wall_margin: 0.0005, max_drop_height: 0.015}}
contact:
  - {model: hertz_mindlin_rolling, E: 1.325e9, nu: 0.25, moduli_mode: material_E_nu, stiffness_scale: 1.0e-3,
     restitution: 0.5, mu_s: 0.8, mu_r: 0.4}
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
  - {model: mixing_labels, name: labels, time: 0.03, interval: 0.002}
  - {model: lacey, name: lacey_axial, mode: axial, label_source: column, label_column: label_axial, interval: 0.002}
  - {model: power_draw, interval: 0.001, average_from: 0.03}
  - {model: energy, interval: 0.005}   # the contact energy: an exact sum over the processes
  - {model: h5md_writer, interval: 0.01, fields: [position, velocity, radius, species, id, labels]}
checks:
  abort_overlap: 3.0
  phases: [{name: filling, until: 0.02}, {name: settling}]
