name: paper_scale5_fill40_rpm40_seed3
seed: 3
time:
  dt: {rayleigh_fraction: 0.2}
  end: 18.0
  v_check: 0.5
species:
  - {name: pp, density: 642.9}
particles:
  - species: pp
    mass: 0.311386
    radius:
      psd:
        d: [506.0e-6, 712.7e-6, 904.6e-6, 1123.0e-6, 1345.0e-6]
        Q3: [0.10, 0.25, 0.50, 0.75, 0.90]
        size_scale: 5
        lower_tail: linear
        upper_tail: point_mass
        conversion: exact
    region: {min: [-0.067, -0.067, 0.0], max: [0.067, 0.067, 0.15], cylinder_radius: 0.067}
    insert: {start: 0, interval: 0.01, duration: 2.0, fill_floor: true, fill_solid_fraction: 0.5724, fill_radius: 0.067, fill_length: 0.15, wall_margin: 0.0015, max_drop_height: 0.02}
contact:
  - {model: hertz_mindlin_rolling, E: 1.325e9, G: 4.0e8, nu: 0.25, moduli_mode: material_with_nu, stiffness_scale: 1.0e-3, restitution: 0.5, mu_s: 0.3731, mu_r: 0.5573}
geometry:
  - {model: cylinder_shell, name: vessel, radius: 0.067, z_min: 0.0, z_max: 0.15}
  - {model: hsbr_agitator, name: agitator, rpm: 40, start_time: 2.0, spin_up: 1.0, shaft_diameter: 0.02, vessel_radius: 0.067, tip_clearance: 0.007, end_gap: 0.0008, blade_thickness: 0.003, blade_edge_radius: 0.0015, blade_pair_spacing_deg: 90, blade_position_offset_deg: 180}
observers:
  - {model: mixing_labels, name: labels, time: 3.0, interval: 0.1}
  - {model: lacey, name: lacey_axial, mode: axial, label_source: column, label_column: label_axial, interval: 0.1}
  - {model: lacey, name: lacey_radial, mode: cross_section, label_source: column, label_column: label_radial, interval: 0.1}
  - {model: cycle_time, name: cycle_time, interval: 0.02, d_large: 5.6150e-03}
  - {model: cycle_dispersion, name: cycle_dispersion, interval: 0.02, d_large: 5.6150e-03}
  - {model: einstein_dispersion, name: einstein, interval: 0.02, d_large: 5.6150e-03, einstein_dt: 2.5, alpha_range: [0.5, 5.0]}
  - {model: cg_angular_velocity, name: cg, interval: 0.1, window: [0, 120], radius: 0.067, length: 0.15, r_exclude: 0.01}
  - {model: diffusion_model, name: diffusion_model, lacey: lacey_axial, dispersion: [einstein, cycle_dispersion]}
  - {model: power_draw, interval: 0.01, average_from: 3.0}
  - {model: energy, interval: 0.1}
  - {model: h5md_writer, interval: 1.0, fields: [position, velocity, radius, species, id, labels]}
  - {model: progress}
checkpoint: {wall_minutes: 10, at_end: true}
checks:
  abort_overlap: 3.0
  phases: [{name: filling, until: 2.0}, {name: settling, until: 3.0}, {name: production}]
