name: target_recovery_scale5_heap_seed1
seed: 1
time:
  dt: {rayleigh_fraction: 0.2}
  end: 4.0
  v_check: 1.0
gravity: [0, 0, -9.81]
species:
  - {name: pp, density: 642.9}
particles:
  - species: pp
    solid_volume: 9.710537e-05
    radius:
      psd: {d: [506.0e-6, 712.7e-6, 904.6e-6, 1123.0e-6, 1345.0e-6], Q3: [0.10, 0.25, 0.50, 0.75, 0.90], size_scale: 5, lower_tail: linear, upper_tail: point_mass, conversion: exact}
    region: {min: [-0.03000, -0.03000, 0.0], max: [0.03000, 0.03000, 0.20000], cylinder_radius: 0.03000}
contact:
  - {model: hertz_mindlin_rolling, E: 1.325e9, G: 4.0e8, nu: 0.25, moduli_mode: material_with_nu, stiffness_scale: 1.0e-3, restitution: 0.5, mu_s: 0.55, mu_r: 0.22}
geometry:
  - {model: plane, name: floor, point: [0, 0, 0], normal: [0, 0, 1]}
  - {model: cylinder_shell, name: cup, radius: 0.03000, z_min: 0.0, z_max: 0.20000, end_plates: false, motion: {velocity_schedule: {t: [1.0, 1.05], vz: [0, 0.03]}}}
observers:
  - {model: heap_angle, name: heap, center: [0, 0, 0], interval: 0.1, from: 1.0}
  - {model: progress}
checkpoint: {wall_minutes: 10, at_end: false}
checks:
  abort_overlap: 3.0
  phases: [{name: pouring, until: 1.0}, {name: lifting, until: 3.5}, {name: heap}]
