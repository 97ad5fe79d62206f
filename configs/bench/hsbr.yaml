# Benchmark scene 'hsbr' (gmix bench scenes): the peers' HSBR scene (the peers' folder, --data),
# 84 460 spheres at 40 % fill, 40 rpm, started from the peers' state data/spun_hsbr.data.gz (0.1 s
# after the start of rotation; the agitator angle then is 24 deg, data/spun_hsbr.angle). Shaft
# r = 10 mm, 14 blades (common/blades.txt angles + 24 deg: radial 9-63 mm, 3 mm thick), vessel R = 67 mm,
# z in [0, 0.15] m with end plates; contact law, gravity, dt and skin as static_bed.yaml.
name: bench_hsbr
time: {dt: 2.0e-5, steps: 2200}
gravity: [0, -9.81, 0]
species: [{name: pp, density: 640}]
particles:
  - {species: pp, placement: file, file: spun_hsbr.data}
contact:
  - {model: hertz_mindlin_rolling, E: 1.325e9, nu: 0.25, moduli_mode: material_E_nu, stiffness_scale: 1.0e-3,
     restitution: 0.5, mu_s: 0.8, mu_r: 0.4}
geometry:
  - {model: cylinder_shell, name: vessel, radius: 0.067, z_min: 0.0, z_max: 0.15}
  - model: hsbr_agitator
    name: agitator
    rpm: 40
    shaft_diameter: 0.02
    length: 0.15
    blade_edge_radius: 0      # the peers' sharp blades, so that the comparison stays exact
    side_memory: false        # the peers' nearest-face distance
    gap_check: off            # the peers' 4 mm tip gap is a pinch band for these particles
    blades:
      - {angle_deg: 24, z: [0.002000, 0.017000], r_in: 0.009, r_out: 0.063, thickness: 0.003}
      - {angle_deg: 114, z: [0.002000, 0.017000], r_in: 0.009, r_out: 0.063, thickness: 0.003}
      - {angle_deg: 114, z: [0.019667, 0.039667], r_in: 0.009, r_out: 0.063, thickness: 0.003}
      - {angle_deg: 204, z: [0.019667, 0.039667], r_in: 0.009, r_out: 0.063, thickness: 0.003}
      - {angle_deg: 204, z: [0.042333, 0.062333], r_in: 0.009, r_out: 0.063, thickness: 0.003}
      - {angle_deg: 294, z: [0.042333, 0.062333], r_in: 0.009, r_out: 0.063, thickness: 0.003}
      - {angle_deg: 294, z: [0.065000, 0.085000], r_in: 0.009, r_out: 0.063, thickness: 0.003}
      - {angle_deg: 24, z: [0.065000, 0.085000], r_in: 0.009, r_out: 0.063, thickness: 0.003}
      - {angle_deg: 24, z: [0.087667, 0.107667], r_in: 0.009, r_out: 0.063, thickness: 0.003}
      - {angle_deg: 114, z: [0.087667, 0.107667], r_in: 0.009, r_out: 0.063, thickness: 0.003}
      - {angle_deg: 114, z: [0.110333, 0.130333], r_in: 0.009, r_out: 0.063, thickness: 0.003}
      - {angle_deg: 204, z: [0.110333, 0.130333], r_in: 0.009, r_out: 0.063, thickness: 0.003}
      - {angle_deg: 204, z: [0.133000, 0.148000], r_in: 0.009, r_out: 0.063, thickness: 0.003}
      - {angle_deg: 294, z: [0.133000, 0.148000], r_in: 0.009, r_out: 0.063, thickness: 0.003}
neighbor: {skin: 0.0005}
# The peers' start states hold a few deeply overlapping pairs (up to 0.93 R* in spun_hsbr.data: a
# small sphere squeezed against a large one); the peers have no overlap check, so ours is raised.
checks: {warn_overlap: 1.0, abort_overlap: 3.0}
