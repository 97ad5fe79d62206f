# Scale-consistent friction (docs/calibration.md): the mu_s and mu_r that give the size-scale-5
# bed the angles of repose the paper's friction (mu_s 0.8, mu_r 0.4) gives the size-scale-3 bed,
# in the same vessels: a lifted cylinder (static angle) and a rotating drum at 15 rpm (dynamic).
# The targets are measured here (3 seeds at scale 3); the scale-5 design is a 3 x 3 grid with
# 2 seeds per point, shared with recovery_scale5.yaml through the kept runs.
# gmix calibrate configs/calibration/scale5_from_scale3.yaml --cores 2   (--table-only: its cost)
calibration: scale5_from_scale3
description: friction at size scale 5 that reproduces the scale-3 angles of repose
parameters:
  mu_s: {key: contact.hertz_mindlin_rolling.mu_s, range: [0.3, 1.0]}
  mu_r: {key: contact.hertz_mindlin_rolling.mu_r, range: [0.05, 0.6]}
tests:
  heap: {config: heap_scale5.yaml, answer: heap_angle}
  drum: {config: drum_scale5.yaml, answer: drum_angle}
design: {grid: [3, 3], seeds: [1, 2]}
surface: quadratic
targets:
  heap: {measure: {config: heap_scale3.yaml, seeds: [1, 2, 3]}}
  drum: {measure: {config: drum_scale3.yaml, seeds: [1, 2, 3]}}
threads: 1
throughput: {particle_steps_per_second: 4.0e6, source: "the HSBR at scale 5, one case per core, fused pass, 2026-12-21"}
keep: ../../docs/results/calibration
