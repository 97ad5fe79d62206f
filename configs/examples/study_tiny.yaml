# A tiny study: 2 fills x 2 speeds x 2 seeds of a small stirred bed (study_tiny_scene.yaml),
# about 10 s per case. gmix study configs/examples/study_tiny.yaml --cores 2
study: study_tiny
description: 2 fills x 2 speeds x 2 seeds of a 60 mm stirred bed (workflow test, not physics)
base: study_tiny_scene.yaml
axes:
  fill: [0.3, 0.5]          # bulk volume / vessel volume
  rpm: [30, 60]
  seed: [1, 2]
set:
  particles.0.mass: "{fill} * 1.131e-4 * 368.0"   # kg = fill x V_v x rho_b
  geometry.agitator.rpm: "{rpm}"
threads: 1
throughput: {particle_steps_per_second: 3.0e6, source: "study_tiny_scene on one core of the development machine, 2026-12-16"}
slurm: {time_factor: 3, min_minutes: 2}
figures:                  # two sets: against speed per fill, and against fill per speed
  - {x: rpm, group: fill, froude: {radius: 0.03}}
  - {x: fill, group: rpm, name: vs_fill, errors: pooled}   # error bars from the pooled seed spread
reports: true
protocol: {windows: [0.3, 0.6], where: {rpm: 60}}   # the short-run protocol on the 60 rpm cases
