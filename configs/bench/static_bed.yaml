# Benchmark scene 'static_bed' (gmix bench scenes): the peers' micro-scene (the peers' folder, --data),
# a settled bed of 84 460 spheres (5 size classes, 1.518-4.035 mm) in a static horizontal
# cylinder, no agitator. The start state is the peers' file common/bed_static.data.gz (the bench
# command unpacks it and sets particles.0.file). Same contact law (Hertz E 1.325e6 Pa, nu 0.25,
# G = E/(2(1+nu)), COR 0.5, mu_s 0.8, mu_r 0.4; walls the same), gravity along -y, dt 2e-5 s,
# skin 0.5 mm, histories from zero.
name: bench_static_bed
time: {dt: 2.0e-5, steps: 2200}
gravity: [0, -9.81, 0]
species: [{name: pp, density: 640}]
particles:
  - {species: pp, placement: file, file: bed_static.data}
contact:
  - {model: hertz_mindlin_rolling, E: 1.325e9, nu: 0.25, moduli_mode: material_E_nu, stiffness_scale: 1.0e-3,
     restitution: 0.5, mu_s: 0.8, mu_r: 0.4}
geometry:
  - {model: cylinder_shell, name: vessel, radius: 0.067, z_min: 0.0, z_max: 0.15}
neighbor: {skin: 0.0005}
# The peers' start states hold a few deeply overlapping pairs (up to 0.93 R* in spun_hsbr.data: a
# small sphere squeezed against a large one); the peers have no overlap check, so ours is raised.
checks: {warn_overlap: 1.0, abort_overlap: 3.0}
