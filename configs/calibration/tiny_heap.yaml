# A tiny static-angle-of-repose test for the calibration smoke test (seconds): 3 mm spheres
# poured into a 24 mm cylinder on a floor, the cylinder lifted at 0.1 m/s from t = 0.4 s.
# The real tests are heap_scale{3,5}.yaml (docs/calibration.md).
name: tiny_heap
seed: 1
time:
  dt: {rayleigh_fraction: 0.2}
  end: 1.0
  v_check: 1.0
gravity: [0, 0, -9.81]
species:
  - {name: pp, density: 650}
particles:
  - species: pp
    solid_volume: 5.2e-6
    radius: {classes: {diameter: [0.0028, 0.0032], volume_fraction: [0.5, 0.5]}}
    region: {min: [-0.012, -0.012, 0.0], max: [0.012, 0.012, 0.06], cylinder_radius: 0.012}
contact:
  - {model: hertz_mindlin_rolling, E: 1.325e9, G: 4.0e8, nu: 0.25, moduli_mode: material_with_nu, stiffness_scale: 1.0e-3, restitution: 0.5,
     mu_s: 0.5, mu_r: 0.2}
geometry:
  - {model: plane, name: floor, point: [0, 0, 0], normal: [0, 0, 1]}
  - {model: cylinder_shell, name: cup, radius: 0.012, z_min: 0.0, z_max: 0.06, end_plates: false,
     motion: {velocity_schedule: {t: [0.4, 0.42], vz: [0, 0.1]}}}
observers:
  - {model: heap_angle, name: heap, center: [0, 0, 0], sectors: 4, interval: 0.1, from: 0.4}
checks: {abort_overlap: 3.0}
