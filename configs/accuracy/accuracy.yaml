# What accuracy costs, measured on the study's answers: the HSBR at 40 % fill and 40 rpm with the
# demo's fidelity (size scale 5, no particles below d10, 1 s filling, 0.3 s settling) and 8 s of
# production, varied one setting at a time around the reference (0.2 x Rayleigh, stiffness_scale
# 1e-3, scale 5, rolling resistance, tangential dashpot, wall friction = particle friction), with
# three seeds at the reference for the noise floor. 8 s is too short for the axial mixing time:
# the map covers tm_xy, the cycle times, D, the power and the overlaps (docs/accuracy.md).
# Run: gmix study configs/accuracy/accuracy.yaml --cores 2; then
#      apps/tools/accuracy_map.py out/accuracy docs/results/accuracy
study: accuracy
description: HSBR 40 %/40 rpm, scale 5, 8 s of production; one setting at a time around the reference
base: ../hsbr/demo.yaml
axes:
  dt: [0.2, 0.1, 0.3]                 # x the Rayleigh time of the smallest particle
  kappa: [1.0e-3, 1.0e-4, 1.0e-2]     # stiffness_scale on E and G
  scale: [5, 7, 3]                    # particle size scale
  mu_r: [0.4, 0.0]                    # rolling friction (0: no rolling torque)
  tdamp: [true, false]                # tangential dashpot
  wall_mu: [0.8, 0.4]                 # sliding friction on the vessel and agitator
  seed: [1, 2, 3]
matrix:
  - {dt: [0.2], kappa: [1.0e-3], scale: [5], mu_r: [0.4], tdamp: [true], wall_mu: [0.8], seed: [1, 2, 3]}
  - {dt: [0.1, 0.3], kappa: [1.0e-3], scale: [5], mu_r: [0.4], tdamp: [true], wall_mu: [0.8], seed: [1]}
  - {dt: [0.2], kappa: [1.0e-4, 1.0e-2], scale: [5], mu_r: [0.4], tdamp: [true], wall_mu: [0.8], seed: [1]}
  - {dt: [0.2], kappa: [1.0e-3], scale: [7], mu_r: [0.4], tdamp: [true], wall_mu: [0.8], seed: [1]}
  - {dt: [0.2], kappa: [1.0e-3], scale: [5], mu_r: [0.0], tdamp: [true], wall_mu: [0.8], seed: [1]}
  - {dt: [0.2], kappa: [1.0e-3], scale: [5], mu_r: [0.4], tdamp: [false], wall_mu: [0.8], seed: [1]}
  - {dt: [0.2], kappa: [1.0e-3], scale: [5], mu_r: [0.4], tdamp: [true], wall_mu: [0.4], seed: [1]}
set:
  time.end: 9.3                                     # s = t_L (1.3 s) + 8 s of production
  time.dt.rayleigh_fraction: "{dt}"
  time.dt_check: warn                               # 0.3 x Rayleigh fails the advisor: run it anyway
  contact.0.stiffness_scale: "{kappa}"
  contact.0.tangential_damping: "{tdamp}"
  contact.0.pairs: "[{{species: [pp, wall], mu_s: {wall_mu}}}]"
  contact.0.mu_s: 0.8                               # the map was measured at the scale-3 friction
  contact.0.mu_r: "{mu_r}"
  species: "[{{name: pp, density: 642.9}}, {{name: wall, density: 642.9}}]"
  geometry.0.species: wall
  geometry.1.species: wall
  particles.0.radius.psd.size_scale: "{scale}"
  observers.cycle_time.d_large: "{scale} * 1.123e-3"         # m: d_v75 at this scale
  observers.cycle_dispersion.d_large: "{scale} * 1.123e-3"
  observers.einstein.d_large: "{scale} * 1.123e-3"
  observers.einstein.einstein_dt: 1.5                      # s: Einstein window for 8 s
  observers.einstein.alpha_range: [0.25, 2.5]
  observers.h5md_writer.interval: 1.0                         # s between trajectory frames
  checkpoint.wall_minutes: 10
keep: ../../docs/results/accuracy       # each finished case's config, summary and attempts
threads: 1
throughput: {particle_steps_per_second: 3.5e6, source: "the accuracy study, one case per core: 3.44e9 particle-steps in 978 s of CPU, 2026-12-17"}
reports: false
