name: deep_fraction_tiny_stiffness_scale0.001_seed4
seed: 4
time:
  dt: {rayleigh_fraction: 0.2}
  end: 3.0
  v_check: 0.5
species:
  - {name: pp, density: 650}
particles:
  - species: pp
    mass: 0.0166
    radius: {classes: {diameter: [0.0036, 0.004, 0.0044], volume_fraction: [0.3, 0.4, 0.3]}}
    region: {min: [-0.03, -0.03, 0.0], max: [0.03, 0.03, 0.04], cylinder_radius: 0.03}
    insert: {start: 0, interval: 0.01, duration: 0.3, fill_floor: true, fill_solid_fraction: 0.57, fill_radius: 0.03, fill_length: 0.04, wall_margin: 0.001, max_drop_height: 0.02}
contact:
  - {model: hertz, E: 1.325e9, G: 4.0e8, nu: 0.25, moduli_mode: material_with_nu, stiffness_scale: 0.001, restitution: 0.5}
  - {model: mindlin, mu_s: 0.8}
  - {model: rolling, mu_r: 0.4}
geometry:
  - {model: cylinder_shell, name: vessel, radius: 0.03, z_min: 0.0, z_max: 0.04}
  - {model: hsbr_agitator, name: agitator, rpm: 40, start_time: 0.3, spin_up: 0.1, shaft_diameter: 0.01, vessel_radius: 0.03, length: 0.04, tip_clearance: 0.009, end_gap: 0.001, blade_widths: [0.018, 0.018], blade_thickness: 0.003}
observers:
  - {model: lacey, name: lacey_axial, mode: axial, label_source: axial_split, t_label: 0.4, interval: 0.05, bins: 4, split_range: [0, 0.04]}
  - {model: lacey, name: lacey_radial, mode: cross_section, label_source: radial_split, t_label: 0.4, interval: 0.05, bins: 16, split_range: [0, 0.04]}
  - {model: cycle_time, name: cycle_time, t_label: 0.4, interval: 0.01, d_large: 0.004}
  - {model: cycle_dispersion, name: cycle_dispersion, t_label: 0.4, interval: 0.01, d_large: 0.004}
  - {model: einstein_dispersion, name: einstein, t_label: 0.4, interval: 0.01, d_large: 0.004, einstein_dt: 0.2, alpha_range: [0.05, 0.5], length: 0.04}
  - {model: diffusion_model, name: diffusion_model, lacey: lacey_axial, dispersion: [einstein, cycle_dispersion], length: 0.04}
  - {model: cg_angular_velocity, name: cg, t_label: 0.4, interval: 0.05, radius: 0.03, length: 0.04, r_exclude: 0.005, cells: 20}
  - {model: power_draw, interval: 0.01, average_from: 0.4}
  - {model: h5md_writer, interval: 0.05, fields: [position, velocity, radius, species, id], label_time: 0.4}
checkpoint: {wall_minutes: 1, at_end: false}
checks:
  abort_overlap: 3.0
  phases: [{name: filling, until: 0.4}, {name: production}]
