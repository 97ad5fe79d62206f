# A tiny dynamic-angle-of-repose test for the calibration smoke test (seconds): 3 mm spheres
# filling 35 % of a 40 mm drum, 12 mm long, turning at 20 rpm from t = 0.5 s.
# The real tests are drum_scale{3,5}.yaml (docs/calibration.md).
name: tiny_drum
seed: 1
time:
  dt: {rayleigh_fraction: 0.2}
  end: 1.5
  v_check: 0.5
species:
  - {name: pp, density: 650}
particles:
  - species: pp
    solid_volume: 3.0e-6
    radius: {classes: {diameter: [0.0028, 0.0032], volume_fraction: [0.5, 0.5]}}
    region: {min: [-0.02, -0.02, 0.0], max: [0.02, 0.02, 0.012], cylinder_radius: 0.02}
    insert: {start: 0, interval: 0.01, duration: 0.2, fill_floor: true, fill_solid_fraction: 0.57,
             fill_radius: 0.02, fill_length: 0.012, wall_margin: 0.001, max_drop_height: 0.01}
contact:
  - {model: hertz_mindlin_rolling, E: 1.325e9, G: 4.0e8, nu: 0.25, moduli_mode: material_with_nu, stiffness_scale: 1.0e-3, restitution: 0.5,
     mu_s: 0.5, mu_r: 0.2}
geometry:
  - {model: cylinder_shell, name: drum, radius: 0.02, z_min: 0.0, z_max: 0.012,
     motion: {rpm_schedule: {t: [0.3, 0.5], rpm: [0, 20]}}}
observers:
  - {model: drum_angle, name: drum, axis: [0, 0, 1], interval: 0.05, average_from: 0.8}
checks: {abort_overlap: 3.0}
