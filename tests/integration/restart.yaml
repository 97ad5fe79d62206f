# Restart exactness scene (ctest checkpoint_restart): a small HSBR bed that is still being filled
# (insertion state), stirred by the agitator (geometry phase, wall contacts), with friction and
# rolling (contact history) and every checkpointable observer composed. A run of N steps, a run
# stopped and restarted, and a run interrupted by SIGTERM and restarted must agree bitwise.
name: restart
seed: 7
time: {dt: 5.0e-5, end: 0.3, v_check: 0.5}
species: [{name: pp, density: 649.1}]
particles:
  - species: pp
    count: 1200
    radius: {uniform: [0.0022, 0.0028]}
    region: {min: [-0.067, -0.067, 0.0], max: [0.067, 0.067, 0.15], cylinder_radius: 0.067}
    insert: {start: 0, interval: 0.01, duration: 0.12, fill_floor: true, fill_solid_fraction: 0.57,
             fill_radius: 0.067, fill_length: 0.15, wall_margin: 0.0015, max_drop_height: 0.02}
contact:
  - {model: hertz, E: 1.325e9, G: 4.0e8, nu: 0.25, moduli_mode: material_with_nu, stiffness_scale: 1.0e-3, restitution: 0.5}
  - {model: mindlin, mu_s: 0.8}
  - {model: rolling, mu_r: 0.4}
geometry:
  - {model: cylinder_shell, name: vessel, radius: 0.067, z_min: 0.0, z_max: 0.15}
  - {model: hsbr_agitator, name: agitator, rpm: 60, shaft_diameter: 0.02, vessel_radius: 0.067, tip_clearance: 0.007,
     blade_thickness: 0.003, blade_pair_spacing_deg: 90, blade_position_offset_deg: 180}
neighbor: {sort_every: 3}
observers:
  - {model: lacey, name: lacey_axial, mode: axial, label_source: axial_split, t_label: 0.15, interval: 0.01, fit: false}
  - {model: lacey, name: lacey_radial, mode: cross_section, label_source: radial_split, t_label: 0.15, interval: 0.01, fit: false}
  - {model: cycle_time, name: cycle_time, t_label: 0.15, interval: 0.005, size_class: all}
  - {model: cycle_dispersion, name: cycle_dispersion, t_label: 0.15, interval: 0.005, size_class: all}
  - {model: einstein_dispersion, name: einstein, t_label: 0.15, interval: 0.005, size_class: all, einstein_dt: 0.05, alpha_range: [0.01, 0.1]}
  - {model: cg_angular_velocity, name: cg, t_label: 0.15, interval: 0.01, window: [0, 1], radius: 0.067, length: 0.15, r_exclude: 0.01}
  - {model: power_draw, interval: 0.002}
  - {model: energy, interval: 0.01}
  - {model: h5md_writer, interval: 0.01, fields: [position, velocity, angular_velocity, radius, species, id, labels], label_time: 0.15}
checkpoint: {at_end: true}
checks: {warn_overlap: 1.0, abort_overlap: 3.0}
