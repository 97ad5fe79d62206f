# A tiny accuracy study (the workflow of configs/accuracy/accuracy.yaml on the small stirred bed
# of study_tiny_scene.yaml): the reference with 2 seeds, then the time step and rolling friction
# one at a time. Tests the map tool and gmix check's quote, not physics; about a minute.
#   gmix study configs/examples/accuracy_tiny.yaml --cores 2 --out out/accuracy_tiny
#   apps/tools/accuracy_map.py out/accuracy_tiny out/accuracy_tiny/map
study: accuracy_tiny
description: study_tiny_scene at 40 % / 60 rpm, 0.6 s of production; one setting at a time
base: study_tiny_scene.yaml
axes:
  dt: [0.2, 0.1]
  mu_r: [0.4, 0.0]
  seed: [1, 2]
matrix:
  - {dt: [0.2], mu_r: [0.4], seed: [1, 2]}
  - {dt: [0.1], mu_r: [0.4], seed: [1]}
  - {dt: [0.2], mu_r: [0.0], seed: [1]}
set:
  time.end: 1.0
  time.dt.rayleigh_fraction: "{dt}"
  contact.2.mu_r: "{mu_r}"
  geometry.agitator.rpm: 60
threads: 1
throughput: {particle_steps_per_second: 3.0e6, source: "study_tiny_scene on one core of the development machine, 2026-12-16"}
reports: false
