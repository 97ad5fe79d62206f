name: target_recovery_scale5_drum_seed2
seed: 2
time:
  dt: {rayleigh_fraction: 0.2}
  end: 5.0
  v_check: 0.5
species:
  - {name: pp, density: 642.9}
particles:
  - species: pp
    solid_volume: 6.293867e-05
    radius:
      psd: {d: [506.0e-6, 712.7e-6, 904.6e-6, 1123.0e-6, 1345.0e-6], Q3: [0.10, 0.25, 0.50, 0.75, 0.90], size_scale: 5, lower_tail: linear, upper_tail: point_mass, conversion: exact}
    region: {min: [-0.05000, -0.05000, 0.0], max: [0.05000, 0.05000, 0.04], cylinder_radius: 0.05000}
    insert: {start: 0, interval: 0.01, duration: 0.5, fill_floor: true, fill_solid_fraction: 0.5724, fill_radius: 0.05000, fill_length: 0.04, wall_margin: 0.0015, max_drop_height: 0.02}
contact:
  - {model: hertz_mindlin_rolling, E: 1.325e9, G: 4.0e8, nu: 0.25, moduli_mode: material_with_nu, stiffness_scale: 1.0e-3, restitution: 0.5, mu_s: 0.55, mu_r: 0.22}
geometry:
  - {model: cylinder_shell, name: drum, radius: 0.05000, z_min: 0.0, z_max: 0.04, motion: {rpm_schedule: {t: [0.8, 1.3], rpm: [0, 15]}}}
observers:
  - {model: drum_angle, name: drum, axis: [0, 0, 1], center: [0, 0, 0], interval: 0.1, average_from: 2.0}
  - {model: progress}
checkpoint: {wall_minutes: 10, at_end: false}
checks:
  abort_overlap: 3.0
  phases: [{name: filling, until: 0.8}, {name: spin_up, until: 2.0}, {name: flowing}]
